/* app.h - the regolith program: command line, running scenes, progress, frames. */
#ifndef APP_H
#define APP_H

#include <signal.h>

#include "scene.h"

typedef struct {
    const char *scene_path;
    const char *out_dir;        /* -o DIR; NULL: frames/<scene name> */
    const char *sets[256];
    int n_sets;
    int quiet;
    int unsafe;
    int no_render;
    int threads;                /* --threads N: 0 = automatic */
} app_options;

/* Set by the SIGINT handler; read by the run loops. A signal handler can only talk to the
 * program through a variable of this type, so this is the one piece of global state. */
extern volatile sig_atomic_t app_interrupted;

/* SIGINT and SIGTERM set app_interrupted (app_signal.c). */
void app_catch_interrupts(void);

int app_run(const app_options *o, const scene *s);
int app_check(const app_options *o, const scene *s);

/* The output folder: -o DIR, else frames/<scene name>. */
void app_out_dir(const app_options *o, const scene *s, char *buf, size_t n);

#endif
