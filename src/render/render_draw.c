/* render_draw.c - the 2D canvas: primitives appended to instance arrays in paint order (see
 * render_internal.h), text with _{sub}/^{sup} markup, clipping, colour maps and palettes. */
#include "render_internal.h"

#include <math.h>
#include <stdlib.h>
#include <string.h>

static float *push(render_ctx *ctx, int kind) {
    render_array *a = &ctx->arr[kind];
    if (a->n == a->cap) {
        int nc = a->cap ? 2 * a->cap : 1024;
        float *nd = realloc(a->data, (size_t)nc * (size_t)a->floats * sizeof(float));
        if (!nd) {
            ctx->oom = 1;
            return NULL;
        }
        a->data = nd;
        a->cap = nc;
    }
    /* Extend the last command if it is the same kind with the same clip, else start one.
     * Text has its own command list, replayed after all shapes: text is always on top, and
     * a frame costs a few draw calls instead of one per label (llvmpipe's per-draw cost is
     * a good part of a millisecond). */
    int tl = kind == RENDER_KIND_TEXT;
    render_cmd **cmds = tl ? &ctx->tcmds : &ctx->cmds;
    int *ncmd = tl ? &ctx->n_tcmds : &ctx->n_cmds, *capc = tl ? &ctx->cap_tcmds : &ctx->cap_cmds;
    render_cmd *last = *ncmd ? &(*cmds)[*ncmd - 1] : NULL;
    if (!last || last->kind != kind || last->clip != ctx->clip ||
        (ctx->clip && (last->cx != ctx->cx || last->cy != ctx->cy || last->cw != ctx->cw ||
                       last->ch != ctx->ch))) {
        if (*ncmd == *capc) {
            int nc = *capc ? 2 * *capc : 64;
            render_cmd *nb = realloc(*cmds, (size_t)nc * sizeof *nb);
            if (!nb) {
                ctx->oom = 1;
                return NULL;
            }
            *cmds = nb;
            *capc = nc;
        }
        last = &(*cmds)[(*ncmd)++];
        last->kind = kind;
        last->first = a->n;
        last->count = 0;
        last->clip = ctx->clip;
        last->cx = ctx->cx;
        last->cy = ctx->cy;
        last->cw = ctx->cw;
        last->ch = ctx->ch;
    }
    last->count++;
    return a->data + (size_t)(a->n++) * (size_t)a->floats;
}

render_rgba render_hex(unsigned rgb, float a) {
    render_rgba c = {(float)((rgb >> 16) & 255) / 255.0f, (float)((rgb >> 8) & 255) / 255.0f,
                     (float)(rgb & 255) / 255.0f, a};
    return c;
}

render_rgba render_mix(render_rgba a, render_rgba b, float t) {
    render_rgba c = {a.r + (b.r - a.r) * t, a.g + (b.g - a.g) * t, a.b + (b.b - a.b) * t,
                     a.a + (b.a - a.a) * t};
    return c;
}

void render_seg(render_ctx *ctx, float x1, float y1, float x2, float y2, float hw, render_rgba c,
                int cap, float ring, float dash) {
    float *f = push(ctx, RENDER_KIND_SEG);
    if (!f) return;
    f[0] = x1, f[1] = y1, f[2] = x2, f[3] = y2;
    f[4] = c.r, f[5] = c.g, f[6] = c.b, f[7] = c.a;
    f[8] = hw, f[9] = (float)cap, f[10] = ring, f[11] = dash;
}

void render_line(render_ctx *ctx, float x1, float y1, float x2, float y2, float width,
                 render_rgba c) {
    render_seg(ctx, x1, y1, x2, y2, 0.5f * width, c, RENDER_CAP_ROUND, 0, 0);
}

void render_rect_fill(render_ctx *ctx, float x0, float y0, float x1, float y1, render_rgba c) {
    float ym = 0.5f * (y0 + y1);
    render_seg(ctx, x0, ym, x1, ym, 0.5f * fabsf(y1 - y0), c, RENDER_CAP_BUTT, 0, 0);
}

void render_rect_stroke(render_ctx *ctx, float x0, float y0, float x1, float y1, float width,
                        render_rgba c) {
    /* One rectangle drawn as an outline ring centred on the given edges. */
    float ym = 0.5f * (y0 + y1);
    float hw = 0.5f * fabsf(y1 - y0) + 0.5f * width;
    float dx = 0.5f * width;
    render_seg(ctx, x0 - dx, ym, x1 + dx, ym, hw, c, RENDER_CAP_BUTT, width, 0);
}

void render_marker(render_ctx *ctx, float x, float y, float size, int shape, render_rgba c,
                   float ring) {
    if (shape == RENDER_CAP_BUTT)
        render_seg(ctx, x - size * 0.85f, y, x + size * 0.85f, y, size * 0.85f, c, shape, ring, 0);
    else if (shape == RENDER_CAP_DIAMOND)
        render_seg(ctx, x, y, x, y, size * 1.2f, c, shape, ring, 0);
    else if (shape == RENDER_CAP_TRIANGLE)
        render_seg(ctx, x, y + size * 0.2f, x, y + size * 0.2f, size * 1.15f, c, shape, ring, 0);
    else
        render_seg(ctx, x, y, x, y, size, c, RENDER_CAP_ROUND, ring, 0);
}

void render_disk(render_ctx *ctx, float x, float y, float r, float theta, render_rgba c,
                 int mark) {
    float *f = push(ctx, RENDER_KIND_DISK);
    if (!f) return;
    f[0] = x, f[1] = y, f[2] = r, f[3] = theta;
    f[4] = c.r, f[5] = c.g, f[6] = c.b, f[7] = mark ? 1.0f : 0.0f;
}

void render_clip(render_ctx *ctx, float x0, float y0, float x1, float y1) {
    int ix0 = (int)floorf(x0), iy0 = (int)floorf(y0);
    int ix1 = (int)ceilf(x1), iy1 = (int)ceilf(y1);
    if (ix0 < 0) ix0 = 0;
    if (iy0 < 0) iy0 = 0;
    if (ix1 > ctx->w) ix1 = ctx->w;
    if (iy1 > ctx->h) iy1 = ctx->h;
    ctx->clip = 1;
    ctx->cx = ix0;
    ctx->cy = iy0; /* pixel rows map straight to window rows (render_gl.c) */
    ctx->cw = ix1 > ix0 ? ix1 - ix0 : 0;
    ctx->ch = iy1 > iy0 ? iy1 - iy0 : 0;
}

void render_noclip(render_ctx *ctx) { ctx->clip = 0; }

void render_mark(const render_ctx *ctx, render_mark_t *m) {
    for (int k = 0; k < RENDER_KIND_N; k++) m->n[k] = ctx->arr[k].n;
    m->n_cmds = ctx->n_cmds;
    m->n_tcmds = ctx->n_tcmds;
    m->cmd_count = ctx->n_cmds ? ctx->cmds[ctx->n_cmds - 1].count : 0;
    m->tcmd_count = ctx->n_tcmds ? ctx->tcmds[ctx->n_tcmds - 1].count : 0;
}

void render_rollback(render_ctx *ctx, const render_mark_t *m) {
    for (int k = 0; k < RENDER_KIND_N; k++) ctx->arr[k].n = m->n[k];
    ctx->n_cmds = m->n_cmds;
    ctx->n_tcmds = m->n_tcmds;
    if (ctx->n_cmds) ctx->cmds[ctx->n_cmds - 1].count = m->cmd_count;
    if (ctx->n_tcmds) ctx->tcmds[ctx->n_tcmds - 1].count = m->tcmd_count;
}

/* ---- text ---- */

static int font_px(float px) {
    int p = (int)lroundf(px);
    return p < 4 ? 4 : p;
}

/* Walks the markup; emit = 0 only measures. Sub/superscripts are 70% size, lowered 0.25 em or
 * raised 0.38 em. */
static float layout(render_ctx *ctx, float px, const char *s, int emit, float ax, float ay,
                    float cs, float sn, float ox, render_rgba c) {
    float pen = 0;
    int mode = 0; /* 0 normal, 1 sub, 2 sup */
    while (*s) {
        if ((s[0] == '_' || s[0] == '^') && s[1] == '{') {
            mode = s[0] == '_' ? 1 : 2;
            s += 2;
            continue;
        }
        if (mode && s[0] == '}') {
            mode = 0;
            s++;
            continue;
        }
        unsigned cp = text_utf8_next(&s);
        int p = font_px(mode ? px * 0.7f : px);
        float dy = mode == 1 ? 0.25f * px : mode == 2 ? -0.38f * px : 0.0f;
        const text_glyph *g = text_font_glyph(ctx->font, cp, p);
        if (!g) continue;
        if (emit && g->w > 0) {
            float *f = push(ctx, RENDER_KIND_TEXT);
            if (!f) return pen;
            f[0] = ox + roundf(pen) + g->x0, f[1] = roundf(dy) + g->y0, f[2] = g->w, f[3] = g->h;
            f[4] = ax, f[5] = ay, f[6] = cs, f[7] = sn;
            f[8] = g->u0, f[9] = g->v0, f[10] = g->u1, f[11] = g->v1;
            f[12] = c.r, f[13] = c.g, f[14] = c.b, f[15] = c.a;
        }
        pen += g->advance;
    }
    return pen;
}

float render_text_width(render_ctx *ctx, float px, const char *s) {
    render_rgba none = {0, 0, 0, 0};
    return layout(ctx, px, s, 0, 0, 0, 1, 0, 0, none);
}

void render_text_metrics(render_ctx *ctx, float px, float *ascent, float *descent) {
    text_font_metrics(ctx->font, font_px(px), ascent, descent);
}

float render_text(render_ctx *ctx, float x, float y, float px, int align, int valign, int rotate,
                  render_rgba c, const char *s) {
    float w = render_text_width(ctx, px, s);
    float asc, desc;
    render_text_metrics(ctx, px, &asc, &desc);
    /* Cap height of DejaVu is ~0.73 em: "middle" centres capitals, which reads best. */
    float base = valign == 1 ? asc * 0.92f : valign == 2 ? 0.36f * px : valign == 3 ? -desc : 0;
    float ox = align == 1 ? -0.5f * w : align == 2 ? -w : 0;
    ox = roundf(ox);
    if (!rotate) {
        layout(ctx, px, s, 1, roundf(x), roundf(y + base), 1, 0, ox, c);
    } else {
        /* Baseline runs upwards; "base" shifts the text to the right of x. */
        layout(ctx, px, s, 1, roundf(x + base), roundf(y), 0, 1, ox, c);
    }
    return w;
}

/* ---- colours ---- */

/* ColorBrewer RdBu (9 classes; Paul Tol's "BuRd"), listed as colour-blind safe: negative
 * (clockwise) blue, zero white-grey, positive (counter-clockwise) red. */
render_rgba render_diverging(double t) {
    static const unsigned stops[9] = {0x2166AC, 0x4393C3, 0x92C5DE, 0xD1E5F0, 0xF7F7F7,
                                      0xFDDBC7, 0xF4A582, 0xD6604D, 0xB2182B};
    if (!(t >= -1.0)) t = -1.0; /* also catches NaN */
    if (t > 1.0) t = 1.0;
    double u = (t + 1.0) * 4.0;
    int i = (int)u;
    if (i > 7) i = 7;
    float f = (float)(u - i);
    return render_mix(render_hex(stops[i], 1), render_hex(stops[i + 1], 1), f);
}

/* Okabe & Ito's colour-blind-safe set (yellow left out: unreadable on white), then Tol's. */
render_rgba render_palette(int i) {
    static const unsigned pal[12] = {0x0072B2, 0xD55E00, 0x009E73, 0xE69F00,
                                     0xCC79A7, 0x56B4E9, 0x000000, 0x882255,
                                     0x117733, 0x999933, 0x44AA99, 0x999999};
    if (i < 0) i = -i;
    return render_hex(pal[i % 12], 1);
}
