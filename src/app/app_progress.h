/* app_progress.h - one progress line on stderr for a run of one or several tests at once:
 * phase, axial strain, particle-steps per second and time left. */
#ifndef APP_PROGRESS_H
#define APP_PROGRESS_H

#define APP_PROGRESS_MAX 64

typedef struct {
    const char *phase;
    double fraction;        /* 0..1 of this test's expected work */
    double strain;          /* axial strain (biaxial) or simulated time fraction */
    long steps;
    int done;
} app_task_progress;

typedef struct {
    int quiet;
    int tty;                /* stderr is a terminal */
    char label[64];
    int n;
    app_task_progress task[APP_PROGRESS_MAX];
    int particles;
    double start, last_print;
    int printed;
} app_progress;

void app_progress_init(app_progress *p, const char *label, int n_tasks, int particles, int quiet);
/* Update task k (thread-safe: callers hold no lock; printing is serialised inside). */
void app_progress_update(app_progress *p, int k, const char *phase, double fraction,
                         double strain, long steps);
void app_progress_finish(app_progress *p);
double app_now(void);

#endif
