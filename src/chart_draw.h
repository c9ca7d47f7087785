/* chart_draw.h - the one plotting code path: draw a chart_desc into a rectangle of the
 * current picture (between render_begin and render_end). fp is the text size in pixels
 * (tick labels and the legend use 0.85 fp). Returns -1 if the rectangle is too small. */
#ifndef CHART_DRAW_H
#define CHART_DRAW_H

#include "chart.h"
#include "render_internal.h"

int chart_draw(render_ctx *ctx, const chart_desc *d, float x, float y, float w, float h, float fp);

#endif
