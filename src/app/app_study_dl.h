/* app_study_dl.h - the chart functions of the renderer plugin, for `regolith chart`.
 *
 * `regolith` does not link the renderer (app_render_dl.c explains why: OSMesa's LLVM); the
 * study's charts are drawn by the same plugin, build/regolith_render.so, loaded here with
 * dlopen at the first call (the path as app_render_dl.c finds it: $REGOLITH_RENDER_SO, else
 * the one the Makefile bakes in). */
#ifndef APP_STUDY_DL_H
#define APP_STUDY_DL_H

#include <stddef.h>

#include "chart.h"
#include "render.h"

typedef struct {
    void (*config_defaults)(render_config *);
    render_ctx *(*create)(const render_config *, char *, size_t);
    void (*destroy)(render_ctx *);
    void (*desc_init)(chart_desc *);
    void (*series_init)(chart_series *);
    int (*figure_png)(render_ctx *, const chart_figure *, int, int, const char *, char *, size_t);
} app_study_gfx;

/* Fill g with the plugin's functions. Returns 0, or -1 with a message naming the file. */
int app_study_gfx_load(app_study_gfx *g, char *err, size_t errlen);

#endif
