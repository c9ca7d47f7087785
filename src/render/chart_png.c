/* chart_png.c - charts and grids of charts as PNG files (white background, text sized to the
 * picture, written atomically through the render context). */
#include <math.h>
#include <stdio.h>

#include "chart_draw.h"

static float chart_font(int w, int h) {
    /* 16 px text at 720 rows, never under 9 px: readable on a projector and in a README. */
    float fp = (float)(h < w ? h : w) / 45.0f;
    if (fp < 9) fp = 9;
    if (fp > 40) fp = 40;
    return roundf(fp);
}

int chart_render_png(render_ctx *ctx, const chart_desc *d, int w, int h, const char *path,
                     char *err, size_t errlen) {
    chart_figure fig = {NULL, 1, 1, d};
    return chart_figure_render_png(ctx, &fig, w, h, path, err, errlen);
}

int chart_figure_render_png(render_ctx *ctx, const chart_figure *fig, int w, int h,
                            const char *path, char *err, size_t errlen) {
    if (fig->rows < 1 || fig->cols < 1 || fig->rows * fig->cols > 64 || !fig->charts) {
        if (err && errlen) snprintf(err, errlen, "chart: bad grid %dx%d", fig->rows, fig->cols);
        return -1;
    }
    if (render_begin(ctx, w, h, render_hex(0xFFFFFF, 1), err, errlen)) return -1;
    float fp = chart_font(w / fig->cols, h / fig->rows * 2 > h ? h : h / fig->rows * 2);
    if (fig->rows * fig->cols > 1) {
        float cell_fp = chart_font(w / fig->cols, h / fig->rows);
        fp = 0.5f * (fp + cell_fp) * 1.0f;
        if (fp > chart_font(w, h)) fp = chart_font(w, h);
    }
    float top = 0;
    if (fig->title && fig->title[0]) {
        float tp = 1.3f * chart_font(w, h);
        float tw = render_text_width(ctx, tp, fig->title);
        if (tw > w - 20) tp *= (float)(w - 20) / tw;
        render_text(ctx, 0.5f * w, 0.4f * tp, tp, 1, 1, 0, render_hex(0x111111, 1), fig->title);
        top = 1.6f * tp;
    }
    float cw = (float)w / fig->cols, ch = ((float)h - top) / fig->rows;
    for (int r = 0; r < fig->rows; r++)
        for (int c = 0; c < fig->cols; c++) {
            const chart_desc *d = &fig->charts[r * fig->cols + c];
            if (d->n_series == 0 && !(d->title && d->title[0])) continue;
            if (chart_draw(ctx, d, c * cw, top + r * ch, cw, ch, fp)) {
                if (err && errlen)
                    snprintf(err, errlen, "chart: %dx%d pixels is too small for chart %d,%d", w,
                             h, r, c);
                return -1;
            }
        }
    if (render_end(ctx, err, errlen)) return -1;
    return render_write_png(ctx, path, err, errlen);
}
