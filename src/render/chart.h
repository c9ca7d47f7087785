/* chart.h - charts drawn by regolith's own renderer: line/scatter charts with linear or log
 * axes, nice ticks, units, a legend, error bars, labelled reference lines and labelled boxes
 * (e.g. a table's ranges), one chart or a grid of them per PNG.
 *
 * The frame's live plot panel draws through the same code (chart_draw.h), so there is one
 * plotting path. Text may use _{sub} and ^{sup}: "ε_{a} (%)", "σ_{3} (kPa)".
 *
 * ---- Functions ----------------------------------------------------------------------------
 * chart_desc_init(d)         zero d and set defaults (auto ranges, linear axes, legend auto)
 * chart_series_init(s)       zero s and set defaults (line on, no markers, palette colour)
 * chart_render_png(ctx, d, w, h, path, err, errlen)
 *                            draw one chart at w x h pixels and write it as a PNG (atomic)
 * chart_figure_render_png(ctx, fig, w, h, path, err, errlen)
 *                            a rows x cols grid of charts with an optional overall title
 * chart_nice_ticks(...)      the tick positions an axis would use (exposed for tests)
 * All return 0 or -1 with a message in err. ctx comes from render_create (any size: the
 * chart's w x h need not match cfg.width x cfg.height).
 *
 * ---- Example ------------------------------------------------------------------------------
 *   double x[] = {1e-5, 1e-4, 1e-3}, y[] = {0.2, 0.5, 2.1};
 *   chart_desc d; chart_desc_init(&d);
 *   d.title = "Loading rate"; d.x.label = "inertial number I"; d.x.log = 1;
 *   d.y.label = "error in φ_{peak} (°)";
 *   chart_series_init(&d.series[0]);
 *   d.series[0].label = "biaxial, 4000 disks"; d.series[0].x = x; d.series[0].y = y;
 *   d.series[0].n = 3; d.series[0].marker = CHART_MARKER_CIRCLE;
 *   d.n_series = 1;
 *   d.refs[0] = (chart_ref){.vertical = 0, .value = 1.0, .label = "1° tolerance"};
 *   d.n_refs = 1;
 *   chart_render_png(ctx, &d, 800, 500, "frames/study/rate.png", err, sizeof err);
 */
#ifndef CHART_H
#define CHART_H

#include <stddef.h>

#include "render.h"

#define CHART_MAX_SERIES 12
#define CHART_MAX_REFS 8
#define CHART_MAX_BOXES 8

typedef enum {
    CHART_MARKER_NONE = 0,
    CHART_MARKER_CIRCLE,
    CHART_MARKER_SQUARE,
    CHART_MARKER_DIAMOND,
    CHART_MARKER_TRIANGLE,
    CHART_MARKER_OPEN_CIRCLE,
    CHART_MARKER_OPEN_SQUARE
} chart_marker;

typedef enum {
    CHART_LEGEND_AUTO = 0,  /* the inside corner covering the fewest points */
    CHART_LEGEND_NONE,
    CHART_LEGEND_UPPER_LEFT,
    CHART_LEGEND_UPPER_RIGHT,
    CHART_LEGEND_LOWER_LEFT,
    CHART_LEGEND_LOWER_RIGHT,
    CHART_LEGEND_OUTSIDE_RIGHT, /* a column right of the axes */
    CHART_LEGEND_ABOVE          /* one row above the axes, centred (never covers data) */
} chart_legend;

typedef struct {
    const char *label; /* with units, e.g. "q (kPa)" */
    int log;           /* 1: log10 scale (non-positive values are skipped) */
    int fixed;         /* 1: use [min, max]; 0: fit the data (and refs and boxes) */
    double min, max;
    int from_zero;     /* auto range includes 0 (linear only) */
} chart_axis;

typedef struct {
    const char *label;         /* legend text; NULL or "" = not in the legend */
    unsigned colour;           /* 0xRRGGBB; CHART_AUTO_COLOUR = palette by index */
    int n;
    const double *x, *y;
    const double *yerr;        /* optional symmetric error bars (same length), or NULL */
    const double *xerr;
    int line;                  /* 1 solid, 2 dashed, 0 none */
    float line_width;          /* pixels at 720 p (scaled with the picture); 0 = default */
    chart_marker marker;
    float marker_size;         /* 0 = default */
    int mark_last;             /* 1: emphasise the last point (the "current" point) */
} chart_series;

#define CHART_AUTO_COLOUR 0xFFFFFFFFu

typedef struct {
    int vertical;      /* 1: x = value; 0: y = value */
    double value;
    const char *label; /* drawn beside the line, inside the axes */
    unsigned colour;   /* 0 = dark grey */
    int solid;         /* 0 = dashed (the default), 1 = solid */
} chart_ref;

typedef struct {
    double x0, x1, y0, y1; /* data coordinates */
    const char *label;     /* drawn inside the box, top left */
    unsigned colour;       /* 0 = palette grey */
} chart_box;

typedef struct {
    const char *title;
    chart_axis x, y;
    int n_series;
    chart_series series[CHART_MAX_SERIES];
    int n_refs;
    chart_ref refs[CHART_MAX_REFS];
    int n_boxes;
    chart_box boxes[CHART_MAX_BOXES];
    chart_legend legend;
    const char *note; /* optional small text under the title (e.g. the reference run) */
    int grid;         /* 1 (default): light grid lines at the major ticks */
} chart_desc;

typedef struct {
    const char *title; /* overall title, may be NULL */
    int rows, cols;
    const chart_desc *charts; /* rows * cols, row-major; a chart with no series and no title
                                 leaves its cell empty */
} chart_figure;

void chart_desc_init(chart_desc *d);
void chart_series_init(chart_series *s);
int chart_render_png(render_ctx *ctx, const chart_desc *d, int w, int h, const char *path,
                     char *err, size_t errlen);
int chart_figure_render_png(render_ctx *ctx, const chart_figure *fig, int w, int h,
                            const char *path, char *err, size_t errlen);

/* Ticks for [lo, hi] with about `target` intervals: linear 1-2-5 steps, or for log axes the
 * decades (and 2, 5 between them when there are few decades). Writes up to max values into
 * ticks, returns how many. *step gets the linear step (0 for log). */
int chart_nice_ticks(double lo, double hi, int log, int target, double *ticks, int max,
                     double *step);

#endif
