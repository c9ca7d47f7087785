/* chart_draw.h - the one plotting code path: draw a chart_desc into a rectangle of the
 * current picture (between render_begin and render_end). fp is the text size in pixels
 * (tick labels and the legend use 0.85 fp). Returns -1 if the rectangle is too small. */
#ifndef CHART_DRAW_H
#define CHART_DRAW_H

#include "chart.h"
#include "render_internal.h"

int chart_draw(render_ctx *ctx, const chart_desc *d, float x, float y, float w, float h, float fp);
/* The same, with the plot area's left edge at least *left_io from x; *left_io gets the
 * offset used. Stacked charts measure first (render_mark / render_rollback), then draw with
 * the largest offset, so their y axes line up. */
int chart_draw_aligned(render_ctx *ctx, const chart_desc *d, float x, float y, float w, float h,
                       float fp, float *left_io);

#endif
