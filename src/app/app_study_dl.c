/* app_study_dl.c - see app_study_dl.h. */
#include "app_study_dl.h"

#include <dlfcn.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#ifndef REGOLITH_RENDER_SO_PATH
#define REGOLITH_RENDER_SO_PATH "build/regolith_render.so"
#endif

int app_study_gfx_load(app_study_gfx *g, char *err, size_t errlen) {
    memset(g, 0, sizeof *g);
    const char *path = getenv("REGOLITH_RENDER_SO");
    if (!path || !*path) path = REGOLITH_RENDER_SO_PATH;
    void *h = dlopen(path, RTLD_NOW | RTLD_LOCAL);
    if (!h) {
        snprintf(err, errlen, "cannot load the renderer %s (make builds it): %s", path, dlerror());
        return -1;
    }
    /* POSIX: a function pointer is read from dlsym's object pointer through memcpy. */
#define SYM(field, name)                                                                  \
    do {                                                                                  \
        void *s = dlsym(h, name);                                                         \
        if (!s) {                                                                         \
            snprintf(err, errlen, "the renderer %s has no %s", path, name);               \
            return -1;                                                                    \
        }                                                                                 \
        memcpy(&g->field, &s, sizeof g->field);                                           \
    } while (0)
    SYM(config_defaults, "render_config_defaults");
    SYM(create, "render_create");
    SYM(destroy, "render_destroy");
    SYM(desc_init, "chart_desc_init");
    SYM(series_init, "chart_series_init");
    SYM(figure_png, "chart_figure_render_png");
#undef SYM
    return 0; /* the handle stays open for the life of the process */
}
