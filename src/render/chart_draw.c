/* chart_draw.c - draws one chart_desc into a rectangle of the canvas. The frame's live plot
 * and chart_render_png both come here: one plotting code path.
 *
 * Layout, outside in: title (and note) on top; y label turned 90 degrees on the left, then
 * tick labels; x tick labels and the x label below; an optional legend column on the right.
 * The plot area is what remains. Labels placed inside the plot area (reference lines, boxes)
 * are kept from overlapping one another by trying a few positions. */
#include "chart_draw.h"

#include <math.h>
#include <stdio.h>
#include <string.h>

#include "chart_axis.h"

#define MAX_TICKS 32
#define MAX_PLACED 48

typedef struct {
    float x0, y0, x1, y1;
} box2;

typedef struct {
    float px0, py0, px1, py1; /* plot area, pixels */
    double xlo, xhi, ylo, yhi;
    int xlog, ylog;
    box2 placed[MAX_PLACED];
    int n_placed;
} frame2;

static double tr(double v, int lg) { return lg ? log10(v) : v; }

static float map_x(const frame2 *f, double x) {
    double a = tr(f->xlo, f->xlog), b = tr(f->xhi, f->xlog);
    return (float)(f->px0 + (tr(x, f->xlog) - a) / (b - a) * (f->px1 - f->px0));
}

static float map_y(const frame2 *f, double y) {
    double a = tr(f->ylo, f->ylog), b = tr(f->yhi, f->ylog);
    return (float)(f->py1 - (tr(y, f->ylog) - a) / (b - a) * (f->py1 - f->py0));
}

/* Tick label style for chart_tick_label: 0 linear, 1 log with plain numbers, 2 log with
 * powers of ten (when any decade is outside 0.001..10000, all use the power form). */
static int label_mode(int lg, double lo, double hi) {
    if (!lg) return 0;
    return (log10(lo) < -3.01 || log10(hi) > 4.01) ? 2 : 1;
}

static int ok_val(double v, int lg) { return isfinite(v) && (!lg || v > 0); }

static render_rgba series_colour(const chart_series *s, int i) {
    return s->colour == CHART_AUTO_COLOUR ? render_palette(i) : render_hex(s->colour, 1);
}

static int overlaps(const frame2 *f, box2 b) {
    for (int i = 0; i < f->n_placed; i++) {
        const box2 *o = &f->placed[i];
        if (b.x0 < o->x1 && b.x1 > o->x0 && b.y0 < o->y1 && b.y1 > o->y0) return 1;
    }
    return 0;
}

static void place(frame2 *f, box2 b) {
    if (f->n_placed < MAX_PLACED) f->placed[f->n_placed++] = b;
}

/* Data points (and segment midpoints) of all series inside b, with a margin. */
static long count_points(const chart_desc *d, const frame2 *f, box2 b, float margin) {
    long cnt = 0;
    for (int s = 0; s < d->n_series; s++) {
        const chart_series *se = &d->series[s];
        if (!se->x || !se->y) continue;
        float lx = 0, ly = 0;
        int have = 0;
        for (int i = 0; i < se->n; i++) {
            if (!ok_val(se->x[i], f->xlog) || !ok_val(se->y[i], f->ylog)) {
                have = 0;
                continue;
            }
            float px = map_x(f, se->x[i]), py = map_y(f, se->y[i]);
            if (px >= b.x0 - margin && px <= b.x1 + margin && py >= b.y0 - margin &&
                py <= b.y1 + margin)
                cnt++;
            if (have) {
                float qx = 0.5f * (px + lx), qy = 0.5f * (py + ly);
                if (qx >= b.x0 && qx <= b.x1 && qy >= b.y0 && qy <= b.y1) cnt++;
            }
            lx = px, ly = py, have = 1;
        }
    }
    return cnt;
}

static void data_extent(const chart_desc *d, int axis, int lg, double *mn, double *mx) {
    double lo = INFINITY, hi = -INFINITY;
    for (int s = 0; s < d->n_series; s++) {
        const chart_series *se = &d->series[s];
        const double *v = axis ? se->y : se->x;
        const double *e = axis ? se->yerr : se->xerr;
        if (!v) continue;
        for (int i = 0; i < se->n; i++) {
            double a = v[i], b = v[i];
            if (e && isfinite(e[i])) a -= fabs(e[i]), b += fabs(e[i]);
            if (ok_val(a, lg) && a < lo) lo = a;
            if (ok_val(b, lg) && b > hi) hi = b;
            if (!ok_val(a, lg) && ok_val(v[i], lg) && v[i] < lo) lo = v[i];
        }
    }
    for (int r = 0; r < d->n_refs; r++)
        if ((d->refs[r].vertical ? 0 : 1) == axis && ok_val(d->refs[r].value, lg)) {
            if (d->refs[r].value < lo) lo = d->refs[r].value;
            if (d->refs[r].value > hi) hi = d->refs[r].value;
        }
    for (int b = 0; b < d->n_boxes; b++) {
        double a0 = axis ? d->boxes[b].y0 : d->boxes[b].x0;
        double a1 = axis ? d->boxes[b].y1 : d->boxes[b].x1;
        if (ok_val(a0, lg) && a0 < lo) lo = a0;
        if (ok_val(a1, lg) && a1 < lo) lo = a1;
        if (ok_val(a0, lg) && a0 > hi) hi = a0;
        if (ok_val(a1, lg) && a1 > hi) hi = a1;
    }
    *mn = lo;
    *mx = hi;
}

static void draw_marker(render_ctx *ctx, float x, float y, chart_marker m, float size,
                        render_rgba c) {
    float ring = size * 0.45f;
    if (ring < 1.2f) ring = 1.2f;
    switch (m) {
    case CHART_MARKER_NONE: break;
    case CHART_MARKER_CIRCLE: render_marker(ctx, x, y, size, RENDER_CAP_ROUND, c, 0); break;
    case CHART_MARKER_SQUARE: render_marker(ctx, x, y, size, RENDER_CAP_BUTT, c, 0); break;
    case CHART_MARKER_DIAMOND: render_marker(ctx, x, y, size, RENDER_CAP_DIAMOND, c, 0); break;
    case CHART_MARKER_TRIANGLE: render_marker(ctx, x, y, size, RENDER_CAP_TRIANGLE, c, 0); break;
    case CHART_MARKER_OPEN_CIRCLE:
        render_marker(ctx, x, y, size, RENDER_CAP_ROUND, c, ring);
        break;
    case CHART_MARKER_OPEN_SQUARE: render_marker(ctx, x, y, size, RENDER_CAP_BUTT, c, ring); break;
    }
}

/* Legend entry sample: a short line and/or a marker. */
static void legend_sample(render_ctx *ctx, const chart_series *s, render_rgba c, float x, float y,
                          float len, float lw, float ms) {
    if (s->line)
        render_seg(ctx, x, y, x + len, y, 0.5f * lw, c, RENDER_CAP_BUTT, 0,
                   s->line == 2 ? 3.0f * lw + 4 : 0);
    if (s->marker) draw_marker(ctx, x + 0.5f * len, y, s->marker, ms, c);
}

static int in_legend(const chart_series *s) { return s->label && s->label[0] && s->n >= 0; }

int chart_draw(render_ctx *ctx, const chart_desc *d, float x, float y, float w, float h,
               float fp) {
    return chart_draw_aligned(ctx, d, x, y, w, h, fp, NULL);
}

/* What the drawing stages of one chart share: the context, the text sizes, line widths and
 * inks, all following the font size fp. */
typedef struct {
    render_ctx *ctx;
    float fp, sc, small, sasc, slh;
    float lw_def, ms_def, sample_len;
    render_rgba ink, grey;
} chart_style;

/* Boxes (under the data) and reference lines, inside the clip. */
static void draw_boxes_refs(const chart_style *st, const chart_desc *d, const frame2 *f) {
    render_ctx *ctx = st->ctx;
    const float sc = st->sc;
    for (int b = 0; b < d->n_boxes; b++) {
        const chart_box *bx = &d->boxes[b];
        render_rgba c = bx->colour ? render_hex(bx->colour, 1) : render_hex(0x777777, 1);
        float X0 = map_x(f, fmin(bx->x0, bx->x1)), X1 = map_x(f, fmax(bx->x0, bx->x1));
        float Y0 = map_y(f, fmax(bx->y0, bx->y1)), Y1 = map_y(f, fmin(bx->y0, bx->y1));
        render_rgba fill = c;
        fill.a = 0.12f;
        render_rect_fill(ctx, X0, Y0, X1, Y1, fill);
        render_rect_stroke(ctx, X0, Y0, X1, Y1, 1.5f * sc, c);
    }
    for (int r = 0; r < d->n_refs; r++) {
        const chart_ref *rf = &d->refs[r];
        if (!ok_val(rf->value, rf->vertical ? f->xlog : f->ylog)) continue;
        render_rgba c = rf->colour ? render_hex(rf->colour, 1) : render_hex(0x444444, 1);
        float dash = rf->solid ? 0 : 7.0f * sc + 2;
        if (rf->vertical) {
            float gx = map_x(f, rf->value);
            render_seg(ctx, gx, f->py0, gx, f->py1, 0.6f * sc + 0.2f, c, RENDER_CAP_BUTT, 0, dash);
        } else {
            float gy = map_y(f, rf->value);
            render_seg(ctx, f->px0, gy, f->px1, gy, 0.6f * sc + 0.2f, c, RENDER_CAP_BUTT, 0, dash);
        }
    }
}

/* The series: error bars, lines, markers, inside the clip. */
static void draw_series(const chart_style *st, const chart_desc *d, const frame2 *f) {
    render_ctx *ctx = st->ctx;
    const float sc = st->sc, lw_def = st->lw_def, ms_def = st->ms_def;
    for (int s = 0; s < d->n_series; s++) {
        const chart_series *se = &d->series[s];
        if (!se->x || !se->y || se->n <= 0) continue;
        render_rgba c = series_colour(se, s);
        float lw = se->line_width > 0 ? se->line_width * sc : lw_def;
        float ms = se->marker_size > 0 ? se->marker_size * sc : ms_def;
        if (se->yerr || se->xerr) {
            for (int i = 0; i < se->n; i++) {
                if (!ok_val(se->x[i], f->xlog) || !ok_val(se->y[i], f->ylog)) continue;
                float px = map_x(f, se->x[i]), py = map_y(f, se->y[i]);
                float cap = 1.6f * ms;
                if (se->yerr && isfinite(se->yerr[i])) {
                    double lo = se->y[i] - fabs(se->yerr[i]), hi = se->y[i] + fabs(se->yerr[i]);
                    float ylo = ok_val(lo, f->ylog) ? map_y(f, lo) : f->py1 + 2;
                    float yhi = map_y(f, hi);
                    render_seg(ctx, px, ylo, px, yhi, 0.4f * lw, c, RENDER_CAP_BUTT, 0, 0);
                    render_seg(ctx, px - cap, ylo, px + cap, ylo, 0.4f * lw, c, RENDER_CAP_BUTT, 0,
                               0);
                    render_seg(ctx, px - cap, yhi, px + cap, yhi, 0.4f * lw, c, RENDER_CAP_BUTT, 0,
                               0);
                }
                if (se->xerr && isfinite(se->xerr[i])) {
                    double lo = se->x[i] - fabs(se->xerr[i]), hi = se->x[i] + fabs(se->xerr[i]);
                    float xlo = ok_val(lo, f->xlog) ? map_x(f, lo) : f->px0 - 2;
                    float xhi = map_x(f, hi);
                    render_seg(ctx, xlo, py, xhi, py, 0.4f * lw, c, RENDER_CAP_BUTT, 0, 0);
                    render_seg(ctx, xlo, py - cap, xlo, py + cap, 0.4f * lw, c, RENDER_CAP_BUTT, 0,
                               0);
                    render_seg(ctx, xhi, py - cap, xhi, py + cap, 0.4f * lw, c, RENDER_CAP_BUTT, 0,
                               0);
                }
            }
        }
        if (se->line) {
            int have = 0;
            float lx = 0, ly = 0;
            float dash = se->line == 2 ? 3.0f * lw + 4 : 0;
            for (int i = 0; i < se->n; i++) {
                if (!ok_val(se->x[i], f->xlog) || !ok_val(se->y[i], f->ylog)) {
                    have = 0;
                    continue;
                }
                float px = map_x(f, se->x[i]), py = map_y(f, se->y[i]);
                if (have) render_seg(ctx, lx, ly, px, py, 0.5f * lw, c, RENDER_CAP_ROUND, 0, dash);
                lx = px, ly = py, have = 1;
            }
        }
        if (se->marker) {
            for (int i = 0; i < se->n; i++) {
                if (!ok_val(se->x[i], f->xlog) || !ok_val(se->y[i], f->ylog)) continue;
                draw_marker(ctx, map_x(f, se->x[i]), map_y(f, se->y[i]), se->marker, ms, c);
            }
        }
    }
}

/* Where series se's current point is drawn; 0 when it has none inside the plot. */
static int current_point(const chart_series *se, const frame2 *f, float *px, float *py) {
    if (!se->mark_last || !se->x || !se->y || se->n <= 0) return 0;
    const int i = se->n - 1;
    if (!ok_val(se->x[i], f->xlog) || !ok_val(se->y[i], f->ylog)) return 0;
    *px = map_x(f, se->x[i]), *py = map_y(f, se->y[i]);
    return !(*px < f->px0 - 1 || *px > f->px1 + 1 || *py < f->py0 - 1 || *py > f->py1 + 1);
}

/* White halos behind the current points, under the curves: they part a dot from the grid and
 * the boxes, while every curve, its own included, runs on to its dot (a halo over the curves
 * hid the last few pixels of each, so a curve seemed to end short of the value it ends on). */
static void draw_current_halos(const chart_style *st, const chart_desc *d, const frame2 *f) {
    float px, py;
    for (int s = 0; s < d->n_series; s++)
        if (current_point(&d->series[s], f, &px, &py))
            render_marker(st->ctx, px, py, 1.9f * st->ms_def + 1.5f * st->sc, RENDER_CAP_ROUND,
                          render_hex(0xFFFFFF, 1), 0);
}

/* The current points, unclipped so that one on the axis end shows whole. */
static void draw_current_points(const chart_style *st, const chart_desc *d, const frame2 *f) {
    float px, py;
    for (int s = 0; s < d->n_series; s++)
        if (current_point(&d->series[s], f, &px, &py))
            render_marker(st->ctx, px, py, 1.45f * st->ms_def, RENDER_CAP_ROUND,
                          series_colour(&d->series[s], s), 0);
}

/* Labels of boxes (top-left inside, moved if they would collide) and reference lines, inside
 * the plot area, kept apart. */
static void draw_labels(const chart_style *st, const chart_desc *d, frame2 *f) {
    render_ctx *ctx = st->ctx;
    const float fp = st->fp, small = st->small, sasc = st->sasc, slh = st->slh;
    for (int b = 0; b < d->n_boxes; b++) {
        const chart_box *bx = &d->boxes[b];
        if (!bx->label || !bx->label[0]) continue;
        render_rgba c = bx->colour ? render_hex(bx->colour, 1) : render_hex(0x555555, 1);
        c = render_mix(c, render_hex(0, 1), 0.25f);
        float X0 = map_x(f, fmin(bx->x0, bx->x1)), X1 = map_x(f, fmax(bx->x0, bx->x1));
        float Y0 = map_y(f, fmax(bx->y0, bx->y1)), Y1 = map_y(f, fmin(bx->y0, bx->y1));
        if (X0 < f->px0) X0 = f->px0;
        if (Y0 < f->py0) Y0 = f->py0;
        if (X1 > f->px1) X1 = f->px1;
        if (Y1 > f->py1) Y1 = f->py1;
        float tw = render_text_width(ctx, small, bx->label), m = 0.3f * fp;
        float cand[6][2] = {{X0 + m, Y0 + m},          {X1 - m - tw, Y0 + m},
                            {X0 + m, Y1 - m - slh},    {X1 - m - tw, Y1 - m - slh},
                            {X0 + m, Y0 - slh - m},    {X0 + m, Y1 + m}};
        int pick = 0;
        for (int k = 0; k < 6; k++) {
            box2 bb = {cand[k][0], cand[k][1], cand[k][0] + tw, cand[k][1] + slh};
            if (bb.x0 >= f->px0 && bb.x1 <= f->px1 && bb.y0 >= f->py0 && bb.y1 <= f->py1 &&
                !overlaps(f, bb)) {
                pick = k;
                break;
            }
        }
        box2 bb = {cand[pick][0], cand[pick][1], cand[pick][0] + tw, cand[pick][1] + slh};
        place(f, bb);
        render_rect_fill(ctx, bb.x0 - 2, bb.y0, bb.x1 + 2, bb.y1, render_hex(0xFFFFFF, 0.7f));
        render_text(ctx, bb.x0, bb.y0, small, 0, 1, 0, c, bx->label);
    }
    for (int r = 0; r < d->n_refs; r++) {
        const chart_ref *rf = &d->refs[r];
        if (!rf->label || !rf->label[0]) continue;
        if (!ok_val(rf->value, rf->vertical ? f->xlog : f->ylog)) continue;
        render_rgba c = rf->colour ? render_hex(rf->colour, 1) : render_hex(0x444444, 1);
        float tw = render_text_width(ctx, small, rf->label), m = 0.3f * fp;
        if (rf->vertical) {
            float gx = map_x(f, rf->value);
            /* Turned text right of the line, from the top; else left of it. */
            float ys[3] = {f->py0 + m + tw, f->py1 - m, 0.5f * (f->py0 + f->py1 + tw)};
            float xs[2] = {gx + m, gx - m - slh};
            long best = -1;
            box2 pick = {0, 0, 0, 0};
            for (int k = 0; k < 6; k++) {
                float tx = xs[k / 3], ty = ys[k % 3];
                box2 bb = {tx, ty - tw, tx + slh, ty};
                if (bb.x1 > f->px1 || bb.x0 < f->px0 || overlaps(f, bb)) continue;
                long cnt = count_points(d, f, bb, 2);
                if (best < 0 || cnt < best) best = cnt, pick = bb;
            }
            if (best >= 0) {
                place(f, pick);
                render_rect_fill(ctx, pick.x0, pick.y0 - 2, pick.x1, pick.y1 + 2,
                                 render_hex(0xFFFFFF, 0.75f));
                render_text(ctx, pick.x0 + sasc, pick.y1, small, 0, 0, 1, c, rf->label);
            }
        } else {
            float gy = map_y(f, rf->value);
            float xs[3] = {f->px1 - m - tw, f->px0 + m, 0.5f * (f->px0 + f->px1 - tw)};
            float ys[2] = {gy - m - slh, gy + m};
            long best = -1;
            box2 pick = {0, 0, 0, 0};
            for (int k = 0; k < 6; k++) { /* the free place covering the fewest points */
                float tx = xs[k % 3], ty = ys[k / 3];
                box2 bb = {tx, ty, tx + tw, ty + slh};
                if (bb.y0 < f->py0 || bb.y1 > f->py1 || overlaps(f, bb)) continue;
                long cnt = count_points(d, f, bb, 2);
                if (best < 0 || cnt < best) best = cnt, pick = bb;
            }
            if (best >= 0) {
                place(f, pick);
                render_rect_fill(ctx, pick.x0 - 2, pick.y0, pick.x1 + 2, pick.y1,
                                 render_hex(0xFFFFFF, 0.75f));
                render_text(ctx, pick.x0, pick.y0, small, 0, 1, 0, c, rf->label);
            }
        }
    }

}

/* The ticks of one chart, with their labels' format. */
typedef struct {
    double xt[MAX_TICKS], yt[MAX_TICKS], xstep, ystep;
    int nxt, nyt, xmode, ymode;
} chart_ticks;

/* Frame and ticks, then minor ticks on log axes (2..9 within each decade) when decades are far
 * enough apart, then the axis labels. */
static void draw_frame(const chart_style *st, const chart_desc *d, const frame2 *f,
                       const chart_ticks *tk, float x, float pad) {
    render_ctx *ctx = st->ctx;
    const float fp = st->fp, sc = st->sc, small = st->small, slh = st->slh;
    const render_rgba ink = st->ink, grey = st->grey;
    const double *xt = tk->xt, *yt = tk->yt, xstep = tk->xstep, ystep = tk->ystep;
    const int nxt = tk->nxt, nyt = tk->nyt, xmode = tk->xmode, ymode = tk->ymode;
    char lab[64];
    float fw = 1.0f * sc + 0.2f;
    render_rect_stroke(ctx, f->px0, f->py0, f->px1, f->py1, fw, grey);
    float tl = 0.35f * fp;
    for (int i = 0; i < nxt; i++) {
        float gx = map_x(f, xt[i]);
        render_seg(ctx, gx, f->py1, gx, f->py1 + tl, 0.5f * fw, grey, RENDER_CAP_BUTT, 0, 0);
        chart_tick_label(xt[i], xmode, xstep, lab, sizeof lab);
        render_text(ctx, gx, f->py1 + tl + 0.15f * fp, small, 1, 1, 0, ink, lab);
    }
    for (int i = 0; i < nyt; i++) {
        float gy = map_y(f, yt[i]);
        render_seg(ctx, f->px0 - tl, gy, f->px0, gy, 0.5f * fw, grey, RENDER_CAP_BUTT, 0, 0);
        chart_tick_label(yt[i], ymode, ystep, lab, sizeof lab);
        render_text(ctx, f->px0 - tl - 0.2f * fp, gy, small, 2, 2, 0, ink, lab);
    }
    for (int ax = 0; ax < 2; ax++) {
        int lg = ax ? f->ylog : f->xlog;
        if (!lg) continue;
        double lo = ax ? f->ylo : f->xlo, hi = ax ? f->yhi : f->xhi;
        float span = ax ? f->py1 - f->py0 : f->px1 - f->px0;
        if (span / (log10(hi) - log10(lo)) < 3.0f * fp) continue;
        for (int k = (int)floor(log10(lo)); k <= (int)ceil(log10(hi)); k++)
            for (int m = 2; m <= 9; m++) {
                double v = m * pow(10.0, k);
                if (v < lo || v > hi) continue;
                if (ax) {
                    float gy = map_y(f, v);
                    render_seg(ctx, f->px0 - 0.55f * tl, gy, f->px0, gy, 0.4f * fw, grey, 0, 0, 0);
                } else {
                    float gx = map_x(f, v);
                    render_seg(ctx, gx, f->py1, gx, f->py1 + 0.55f * tl, 0.4f * fw, grey, 0, 0, 0);
                }
            }
    }
    if (d->x.label && d->x.label[0]) {
        float xp = fp;
        float tw = render_text_width(ctx, xp, d->x.label);
        if (tw > f->px1 - f->px0) xp *= (f->px1 - f->px0) / tw;
        const float ty = f->py1 + tl + 0.15f * fp + slh + 0.15f * fp;
        render_text(ctx, 0.5f * (f->px0 + f->px1), ty, xp, 1, 1, 0, ink, d->x.label);
    }
    if (d->y.label && d->y.label[0]) {
        float yp = fp;
        float tw = render_text_width(ctx, yp, d->y.label);
        if (tw > f->py1 - f->py0) yp *= (f->py1 - f->py0) / tw;
        render_text(ctx, x + pad, 0.5f * (f->py0 + f->py1), yp, 1, 1, 1, ink, d->y.label);
    }

}

/* The legend: a row above the axes, a column outside right, or a box in the corner that
 * covers the fewest data points (and placed labels). */
static void draw_legend(const chart_style *st, const chart_desc *d, const frame2 *f, float x,
                        float pad, float leg_w, int n_leg, float above_y, float above_w) {
    render_ctx *ctx = st->ctx;
    const float fp = st->fp, sc = st->sc, small = st->small, slh = st->slh;
    const float lw_def = st->lw_def, ms_def = st->ms_def, sample_len = st->sample_len;
    const render_rgba ink = st->ink;
    if (n_leg && d->legend == CHART_LEGEND_ABOVE) {
        float ex = 0.5f * (f->px0 + f->px1) - 0.5f * above_w;
        if (ex < x + pad) ex = x + pad;
        for (int s = 0; s < d->n_series; s++) {
            const chart_series *se = &d->series[s];
            if (!in_legend(se)) continue;
            render_rgba c = series_colour(se, s);
            float lw = se->line_width > 0 ? se->line_width * sc : lw_def;
            float ms = se->marker_size > 0 ? se->marker_size * sc : ms_def;
            legend_sample(ctx, se, c, ex, above_y, sample_len, lw, ms);
            float tw = render_text(ctx, ex + sample_len + 0.4f * fp, above_y, small, 0, 2, 0, ink,
                                   se->label);
            ex += sample_len + 0.4f * fp + tw + 1.2f * fp;
        }
    } else if (n_leg && d->legend != CHART_LEGEND_NONE) {
        float row = 1.35f * slh;
        float bw = leg_w + 0.4f * fp, bh = n_leg * row + 0.5f * fp;
        float bx = 0, by = 0;
        int where = d->legend;
        if (where == CHART_LEGEND_OUTSIDE_RIGHT) {
            bx = f->px1 + pad;
            by = f->py0;
        } else {
            float m = 0.4f * fp;
            float cx[4] = {f->px0 + m, f->px1 - m - bw, f->px0 + m, f->px1 - m - bw};
            float cy[4] = {f->py0 + m, f->py0 + m, f->py1 - m - bh, f->py1 - m - bh};
            int k = 1;
            if (where == CHART_LEGEND_AUTO) {
                /* The corner covering the fewest data points (and placed labels). */
                long best = -1;
                static const int order[4] = {1, 0, 3, 2};
                for (int oi = 0; oi < 4; oi++) {
                    int c = order[oi];
                    long cnt = 0;
                    box2 bb = {cx[c], cy[c], cx[c] + bw, cy[c] + bh};
                    for (int s = 0; s < d->n_series; s++) {
                        const chart_series *se = &d->series[s];
                        if (!se->x || !se->y) continue;
                        for (int i = 0; i < se->n; i++) {
                            if (!ok_val(se->x[i], f->xlog) || !ok_val(se->y[i], f->ylog)) continue;
                            float px = map_x(f, se->x[i]), py = map_y(f, se->y[i]);
                            if (px >= bb.x0 - 3 && px <= bb.x1 + 3 && py >= bb.y0 - 3 &&
                                py <= bb.y1 + 3)
                                cnt++;
                            /* A segment crossing the box counts too (sampled at its middle). */
                            if (i > 0 && ok_val(se->x[i - 1], f->xlog) &&
                                ok_val(se->y[i - 1], f->ylog)) {
                                float qx = 0.5f * (px + map_x(f, se->x[i - 1]));
                                float qy = 0.5f * (py + map_y(f, se->y[i - 1]));
                                if (qx >= bb.x0 && qx <= bb.x1 && qy >= bb.y0 && qy <= bb.y1)
                                    cnt++;
                            }
                        }
                    }
                    if (overlaps(f, bb)) cnt += 1000;
                    if (best < 0 || cnt < best) best = cnt, k = c;
                }
            } else {
                k = where == CHART_LEGEND_UPPER_LEFT    ? 0
                    : where == CHART_LEGEND_UPPER_RIGHT ? 1
                    : where == CHART_LEGEND_LOWER_LEFT  ? 2
                                                        : 3;
            }
            bx = cx[k];
            by = cy[k];
            render_rect_fill(ctx, bx, by, bx + bw, by + bh, render_hex(0xFFFFFF, 0.88f));
            render_rect_stroke(ctx, bx, by, bx + bw, by + bh, 0.8f * sc + 0.2f,
                               render_hex(0xBBBBBB, 1));
        }
        float ry = by + 0.25f * fp + 0.5f * row;
        for (int s = 0; s < d->n_series; s++) {
            const chart_series *se = &d->series[s];
            if (!in_legend(se)) continue;
            render_rgba c = series_colour(se, s);
            float lw = se->line_width > 0 ? se->line_width * sc : lw_def;
            float ms = se->marker_size > 0 ? se->marker_size * sc : ms_def;
            legend_sample(ctx, se, c, bx + 0.4f * fp, ry, sample_len - 0.4f * fp, lw, ms);
            render_text(ctx, bx + sample_len + 0.4f * fp, ry, small, 0, 2, 0, ink, se->label);
            ry += row;
        }
    }
}

int chart_draw_aligned(render_ctx *ctx, const chart_desc *d, float x, float y, float w, float h,
                       float fp, float *left_io) {
    const render_rgba ink = render_hex(0x222222, 1), grey = render_hex(0x555555, 1);
    const render_rgba gridc = render_hex(0xE4E4E4, 1);
    float sc = fp / 16.0f; /* line widths scale with the text */
    float pad = 0.5f * fp;
    float small = 0.85f * fp;
    float asc, desc, sasc, sdesc;
    render_text_metrics(ctx, fp, &asc, &desc);
    render_text_metrics(ctx, small, &sasc, &sdesc);
    float lh = asc + desc, slh = sasc + sdesc;

    float top = y + pad * 0.5f;
    if (d->title && d->title[0]) {
        float tp = 1.05f * fp;
        float tw = render_text_width(ctx, tp, d->title);
        if (tw > w - 2 * pad) tp *= (w - 2 * pad) / tw;
        render_text(ctx, x + 0.5f * w, top, tp, 1, 1, 0, ink, d->title);
        top += tp * 1.25f;
    }
    if (d->note && d->note[0]) {
        float np = 0.8f * fp;
        float nw = render_text_width(ctx, np, d->note);
        if (nw > w - 2 * pad) np *= (w - 2 * pad) / nw;
        render_text(ctx, x + 0.5f * w, top, np, 1, 1, 0, grey, d->note);
        top += np * 1.3f;
    }

    /* Legend column outside (measured first: it narrows the plot). */
    float lw_def = 2.0f * sc, ms_def = 3.5f * sc;
    float sample_len = 2.2f * fp;
    float leg_w = 0;
    int n_leg = 0;
    for (int s = 0; s < d->n_series; s++)
        if (in_legend(&d->series[s])) {
            float tw = render_text_width(ctx, small, d->series[s].label);
            if (tw > leg_w) leg_w = tw;
            n_leg++;
        }
    leg_w += sample_len + 0.9f * fp;
    /* A legend row above the axes. */
    float above_y = 0, above_w = 0;
    if (d->legend == CHART_LEGEND_ABOVE && n_leg) {
        for (int s2 = 0; s2 < d->n_series; s2++)
            if (in_legend(&d->series[s2]))
                above_w += sample_len + 0.4f * fp +
                           render_text_width(ctx, small, d->series[s2].label) + 1.2f * fp;
        above_y = top + 0.5f * slh;
        top += 1.3f * slh;
    }
    top += 0.4f * slh; /* room for the top tick label's half height */
    float right = x + w - pad;
    if (d->legend == CHART_LEGEND_OUTSIDE_RIGHT && n_leg) right -= leg_w + pad;

    float bottom = y + h - pad * 0.5f;
    if (d->x.label && d->x.label[0]) bottom -= lh;
    bottom -= slh + 0.5f * fp; /* tick labels + tick length */

    /* Y ticks depend only on the plot height. */
    frame2 f;
    memset(&f, 0, sizeof f);
    f.xlog = d->x.log ? 1 : 0;
    f.ylog = d->y.log ? 1 : 0;
    double mn, mx;
    int ytarget = (int)((bottom - top) / (2.6f * slh));
    if (ytarget < 2) ytarget = 2;
    if (ytarget > 8) ytarget = 8;
    data_extent(d, 1, f.ylog, &mn, &mx);
    chart_axis_fit(&d->y, mn, mx, ytarget, &f.ylo, &f.yhi);
    double yt[MAX_TICKS], ystep;
    int nyt = chart_nice_ticks(f.ylo, f.yhi, f.ylog, ytarget, yt, MAX_TICKS, &ystep);
    int ymode = label_mode(f.ylog, f.ylo, f.yhi), xmode = 0;
    char lab[64];
    float ytw = 0;
    for (int i = 0; i < nyt; i++) {
        chart_tick_label(yt[i], ymode, ystep, lab, sizeof lab);
        float tw = render_text_width(ctx, small, lab);
        if (tw > ytw) ytw = tw;
    }
    float left = x + pad;
    if (d->y.label && d->y.label[0]) left += lh;
    left += ytw + 0.6f * fp;
    if (left_io) {
        if (x + *left_io > left) left = x + *left_io;
        *left_io = left - x;
    }
    f.px0 = left;
    f.px1 = right;
    f.py0 = top;
    f.py1 = bottom;
    if (f.px1 - f.px0 < 10 || f.py1 - f.py0 < 10) return -1;

    /* X ticks: fewer if their labels would touch. */
    data_extent(d, 0, f.xlog, &mn, &mx);
    double xt[MAX_TICKS], xstep = 0;
    int nxt = 0;
    for (int target = (int)((f.px1 - f.px0) / (4.5f * fp)); target >= 1; target--) {
        int tg = target < 2 ? 2 : target > 10 ? 10 : target;
        chart_axis_fit(&d->x, mn, mx, tg, &f.xlo, &f.xhi);
        nxt = chart_nice_ticks(f.xlo, f.xhi, f.xlog, tg, xt, MAX_TICKS, &xstep);
        xmode = label_mode(f.xlog, f.xlo, f.xhi);
        float need = 0;
        for (int i = 0; i < nxt; i++) {
            chart_tick_label(xt[i], xmode, xstep, lab, sizeof lab);
            need += render_text_width(ctx, small, lab) + 0.8f * fp;
        }
        if (need <= f.px1 - f.px0 || target <= 2) break;
    }
    if (nxt > 0) {
        /* The last tick label is centred on its tick: keep its right half inside. */
        chart_tick_label(xt[nxt - 1], xmode, xstep, lab, sizeof lab);
        float half = 0.5f * render_text_width(ctx, small, lab) + 2;
        if (map_x(&f, xt[nxt - 1]) + half > x + w) f.px1 = x + w - half;
    }

    /* Grid, then the plot's content clipped to the plot area, then the frame and ticks. */
    render_rect_fill(ctx, f.px0, f.py0, f.px1, f.py1, render_hex(0xFFFFFF, 1));
    if (d->grid) {
        for (int i = 0; i < nxt; i++) {
            float gx = map_x(&f, xt[i]);
            render_seg(ctx, gx, f.py0, gx, f.py1, 0.5f * sc, gridc, RENDER_CAP_BUTT, 0, 0);
        }
        for (int i = 0; i < nyt; i++) {
            float gy = map_y(&f, yt[i]);
            render_seg(ctx, f.px0, gy, f.px1, gy, 0.5f * sc, gridc, RENDER_CAP_BUTT, 0, 0);
        }
    }
    render_clip(ctx, f.px0, f.py0, f.px1, f.py1);

    chart_style st = {ctx, fp, sc, small, sasc, slh, lw_def, ms_def, sample_len, ink, grey};
    draw_boxes_refs(&st, d, &f);
    draw_current_halos(&st, d, &f);
    draw_series(&st, d, &f);
    render_noclip(ctx);
    draw_current_points(&st, d, &f);
    draw_labels(&st, d, &f);
    chart_ticks tk;
    memcpy(tk.xt, xt, sizeof xt);
    memcpy(tk.yt, yt, sizeof yt);
    tk.xstep = xstep;
    tk.ystep = ystep;
    tk.nxt = nxt;
    tk.nyt = nyt;
    tk.xmode = xmode;
    tk.ymode = ymode;
    draw_frame(&st, d, &f, &tk, x, pad);
    draw_legend(&st, d, &f, x, pad, leg_w, n_leg, above_y, above_w);
    return 0;
}
