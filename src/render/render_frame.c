/* render_frame.c - one simulation frame: the layout and everything drawn in it.
 *
 *   +----------------------------------------------------------------------+
 *   |                              title                                   |
 *   |  Earth  g = 9.81 m/s², vdW off   Moon  g = 1.62 m/s², vdW on  | q(εa) |
 *   |  σ3 = 100 kPa  εa = 3.2 %  ...  σ3 = 100 kPa  ...             |       |
 *   |  +-------------+                 +-------------+              | εv(εa)|
 *   |  |   grains,   |                 |             |              |       |
 *   |  |   chains,   |                 |             |              |legend |
 *   |  |   walls     |                 |             |              |c. bar |
 *   |  +-------------+                 +-------------+              |       |
 *   +----------------------------------------------------------------------+
 *
 * Panels side by side share one world scale (the smallest that fits every panel's view box)
 * and the same colour scales; the side column holds the live plot (drawn by the chart code),
 * the legend and the colour bar. All sizes derive from one text size fp (16 px at 720 rows),
 * so a 400 x 240 snapshot and a 1920 x 1080 frame have the same proportions.
 */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "chart_axis.h"
#include "chart_draw.h"
#include "render_internal.h"

#define SAND 0xD9C7A3u
#define PANEL_BG 0xF7F5F0u
#define INK 0x222222u
#define SOFT_INK 0x4A4A4Au
#define WALL 0x2F3A45u
#define CHAIN_STRONG 0x151515u
#define CHAIN_WEAK 0x555555u
#define CHAIN_TENSION 0x009E73u /* Okabe-Ito bluish green: apart from the red-blue map */
#define BODY 0x56606Bu          /* rigid bodies: steel grey, apart from sand, walls and the map */
#define BODY_EDGE 0x1F252Bu

typedef struct {
    double x0, y0, x1, y1; /* world window */
    float ox, oy;          /* pixel position of (x0, y1), the top-left corner */
    float pw, ph;          /* pixel size */
    double s;              /* pixels per metre */
    float r_mean;          /* mean disk radius in pixels */
    render_rgba colour;    /* the panel's colour (its curves, its name) */
} panel_view;

static int has_word(const char *s, const char *w) {
    size_t n = strlen(w);
    for (; *s; s++) {
        size_t i = 0;
        while (i < n && s[i] && (s[i] | 32) == w[i]) i++;
        if (i == n) return 1;
    }
    return 0;
}

/* Earth blue, Moon vermillion (Okabe-Ito), others from the palette. */
static render_rgba panel_colour(const snap_panel *p, int i) {
    if (has_word(p->env_name, "moon") || has_word(p->env_name, "lunar"))
        return render_hex(0xD55E00, 1);
    if (has_word(p->env_name, "earth")) return render_hex(0x0072B2, 1);
    return render_palette(i == 0 ? 0 : i + 1);
}

/* The world window: the panel's view box, or (free scenes without one) its content's extent
 * with a margin. */
static void world_window(const snap_panel *p, double *x0, double *y0, double *x1, double *y1) {
    if (p->view_xmax > p->view_xmin && p->view_ymax > p->view_ymin) {
        *x0 = p->view_xmin, *y0 = p->view_ymin, *x1 = p->view_xmax, *y1 = p->view_ymax;
        return;
    }
    double a = INFINITY, b = INFINITY, c = -INFINITY, d = -INFINITY;
    for (int i = 0; i < p->n_disks; i++) {
        const snap_disk *k = &p->disks[i];
        a = fmin(a, k->x - k->r), b = fmin(b, k->y - k->r);
        c = fmax(c, k->x + k->r), d = fmax(d, k->y + k->r);
    }
    for (int i = 0; i < p->n_walls; i++) {
        const snap_wall *w = &p->walls[i];
        a = fmin(a, fmin(w->x1, w->x2)), b = fmin(b, fmin(w->y1, w->y2));
        c = fmax(c, fmax(w->x1, w->x2)), d = fmax(d, fmax(w->y1, w->y2));
    }
    for (int i = 0; i < p->n_bodies; i++) {
        const snap_rbody *o = &p->bodies[i];
        if (o->shape == 0) {
            a = fmin(a, o->x - o->r), b = fmin(b, o->y - o->r);
            c = fmax(c, o->x + o->r), d = fmax(d, o->y + o->r);
        }
        for (int k = 0; k < o->n_pts; k++)
            a = fmin(a, o->px[k]), b = fmin(b, o->py[k]), c = fmax(c, o->px[k]),
            d = fmax(d, o->py[k]);
    }
    if (p->periodic) {
        a = fmin(a, p->cell_xmin), b = fmin(b, p->cell_ymin);
        c = fmax(c, p->cell_xmax), d = fmax(d, p->cell_ymax);
    }
    if (!(c > a)) a = -1, c = 1;
    if (!(d > b)) b = -1, d = 1;
    double m = 0.05 * fmax(c - a, d - b);
    *x0 = a - m, *y0 = b - m, *x1 = c + m, *y1 = d + m;
}

static float fmt_px(float px, float min_px, float avail, render_ctx *ctx, const char *s) {
    float w = render_text_width(ctx, px, s);
    if (w > avail && w > 0) px *= avail / w;
    return px < min_px ? min_px : px;
}

static void fmt_stress(char *b, size_t n, double pa) {
    double k = pa / 1000.0;
    if (fabs(k) >= 100) snprintf(b, n, "%.0f kPa", k);
    else if (fabs(k) >= 10) snprintf(b, n, "%.1f kPa", k);
    else snprintf(b, n, "%.2f kPa", k);
}

static int is_biaxial(const snap_frame *f, const snap_panel *p) {
    return f->has_plot || p->sigma3 > 0;
}

/* ---- world panel ---- */

/* Fill the closed outline (x, y)[0..n) (pixels) by a horizontal stroke along each pixel row's
 * centre between the row's even-odd crossings (the canvas has segments and disks, no
 * polygons); 1.25 px half-width, so the antialiased edges of one row's stroke fall on its
 * neighbours, which are covered by their own. */
static void fill_outline(render_ctx *ctx, const float *x, const float *y, int n, render_rgba c) {
    float y0 = y[0], y1 = y[0];
    for (int k = 1; k < n; k++) y0 = fminf(y0, y[k]), y1 = fmaxf(y1, y[k]);
    float xs[SNAP_BODY_MAX_PTS];
    for (float yy = floorf(y0) + 0.5f; yy < y1; yy += 1.0f) {
        int m = 0;
        for (int k = 0; k < n; k++) {
            const int l = (k + 1) % n;
            if ((y[k] <= yy) == (y[l] <= yy)) continue;
            xs[m++] = x[k] + (yy - y[k]) * (x[l] - x[k]) / (y[l] - y[k]);
        }
        for (int a = 1; a < m; a++) /* insertion sort: a handful of crossings */
            for (int b = a; b > 0 && xs[b - 1] > xs[b]; b--) {
                const float t = xs[b];
                xs[b] = xs[b - 1];
                xs[b - 1] = t;
            }
        for (int a = 0; a + 1 < m; a += 2)
            render_seg(ctx, xs[a], yy, xs[a + 1], yy, 1.25f, c, RENDER_CAP_BUTT, 0, 0);
    }
}

/* Rigid bodies, over the grains: a disk filled (with the grains' rotation mark when those are
 * drawn), a closed outline filled, an open polyline as thick segments with round joints, each
 * in the body's colour with a darker rim so a body reads apart from the walls. */
static void draw_bodies(render_ctx *ctx, const snap_panel *p, const panel_view *v, int mark) {
    const double s = v->s;
    const render_rgba fill = render_hex(BODY, 1), edge = render_hex(BODY_EDGE, 1);
    const float rim = 0.8f + 0.0015f * ctx->h;
    for (int i = 0; i < p->n_bodies; i++) {
        const snap_rbody *o = &p->bodies[i];
        if (o->shape == 0) {
            const float X = (float)(v->ox + (o->x - v->x0) * s),
                        Y = (float)(v->oy + (v->y1 - o->y) * s);
            render_disk(ctx, X, Y, (float)(o->r * s) + rim, 0, edge, 0);
            render_disk(ctx, X, Y, (float)(o->r * s), o->theta, fill, mark);
            continue;
        }
        float X[SNAP_BODY_MAX_PTS], Y[SNAP_BODY_MAX_PTS];
        for (int k = 0; k < o->n_pts; k++) {
            X[k] = (float)(v->ox + (o->px[k] - v->x0) * s);
            Y[k] = (float)(v->oy + (v->y1 - o->py[k]) * s);
        }
        /* closed: filled, a thin rim; open: a thick stroke over a wider rim */
        const float hw = o->closed ? 0.5f * rim : fmaxf(0.35f * v->r_mean, 1.2f + 0.002f * ctx->h);
        if (o->closed && o->n_pts > 0) fill_outline(ctx, X, Y, o->n_pts, fill);
        const int ne = o->closed ? o->n_pts : o->n_pts - 1;
        for (int pass = o->closed; pass < 2; pass++)
            for (int k = 0; k < ne; k++) {
                const int l = (k + 1) % o->n_pts;
                render_seg(ctx, X[k], Y[k], X[l], Y[l], pass == 0 ? hw + rim : hw,
                           pass == 0 || o->closed ? edge : fill, RENDER_CAP_ROUND, 0, 0);
            }
    }
}

static void draw_panel(render_ctx *ctx, const snap_frame *f, const snap_panel *p,
                       const panel_view *v) {
    const render_config *cfg = &ctx->cfg;
    unsigned L = cfg->layers;
    float X0 = v->ox, Y0 = v->oy, X1 = v->ox + v->pw, Y1 = v->oy + v->ph;
    render_rect_fill(ctx, X0, Y0, X1, Y1, render_hex(PANEL_BG, 1));
    render_clip(ctx, X0, Y0, X1, Y1);
    const double s = v->s;
#define WX(x) ((float)(v->ox + ((x) - v->x0) * s))
#define WY(y) ((float)(v->oy + (v->y1 - (y)) * s))
    if (L & RENDER_LAYER_DISKS) {
        int mark = (L & RENDER_LAYER_ROTATION) != 0;
        render_rgba sand = render_hex(SAND, 1);
        for (int i = 0; i < p->n_disks; i++) {
            const snap_disk *k = &p->disks[i];
            render_rgba c = sand;
            if (cfg->colouring == RENDER_COLOUR_ROTATION)
                c = render_diverging(k->theta / cfg->rotation_range);
            else if (cfg->colouring == RENDER_COLOUR_ROTATION_INCREMENT)
                c = render_diverging(k->dtheta / cfg->increment_range);
            render_disk(ctx, WX(k->x), WY(k->y), (float)(k->r * s), k->theta, c, mark);
        }
    }
    if ((L & RENDER_LAYER_CHAINS) && p->n_chains) {
        double mean = p->mean_fn;
        if (!(mean > 0)) {
            double sum = 0;
            int n = 0;
            for (int i = 0; i < p->n_chains; i++)
                if (p->chains[i].fn > 0) sum += p->chains[i].fn, n++;
            mean = n ? sum / n : 1;
        }
        /* Width proportional to fn / mean: 0.32 disk radii at the mean (half-width 0.16),
         * capped at one radius, so chains stay thinner than the grains they join.
         * Weak (below the mean) first and faint, the strong network on top, tension last. */
        float base = 0.16f * v->r_mean * (float)cfg->chain_scale;
        float cap = 0.5f * v->r_mean * (float)cfg->chain_scale;
        if (base < 0.3f) base = 0.3f;
        if (cap < 1.0f) cap = 1.0f;
        render_rgba weak = render_hex(CHAIN_WEAK, 0.45f), strong = render_hex(CHAIN_STRONG, 0.9f);
        render_rgba tens = render_hex(CHAIN_TENSION, 1);
        /* Grains under 2.5 px: the weak network is only noise at that scale (and hides the
         * colouring), so only the strong network and tension are drawn. */
        int first_pass = v->r_mean < 2.5f ? 1 : 0;
        for (int pass = first_pass; pass < 3; pass++) {
            for (int i = 0; i < p->n_chains; i++) {
                const snap_chain *c = &p->chains[i];
                int kind = c->fn < 0 ? 2 : c->fn > mean ? 1 : 0;
                if (kind != pass) continue;
                float hw = base * (float)(fabs(c->fn) / mean);
                if (kind == 2 && hw < 0.12f * v->r_mean)
                    hw = 0.12f * v->r_mean; /* rare: keep visible */
                if (kind == 2 && hw < 0.6f) hw = 0.6f;
                if (hw > cap) hw = cap;
                if (hw < 0.15f) hw = 0.15f;
                render_seg(ctx, WX(c->x1), WY(c->y1), WX(c->x2), WY(c->y2), hw,
                           kind == 2 ? tens : kind == 1 ? strong : weak, RENDER_CAP_ROUND, 0, 0);
            }
        }
    }
    if (L & RENDER_LAYER_WALLS) {
        if (p->periodic) {
            float dash = 2.2f * (float)ctx->h / 180.0f + 2;
            render_rgba c = render_hex(0x666666, 0.9f);
            float hw = 0.6f + 0.002f * ctx->h;
            float a = WX(p->cell_xmin), b = WY(p->cell_ymax), cx = WX(p->cell_xmax),
                  d = WY(p->cell_ymin);
            render_seg(ctx, a, b, cx, b, hw, c, RENDER_CAP_BUTT, 0, dash);
            render_seg(ctx, a, d, cx, d, hw, c, RENDER_CAP_BUTT, 0, dash);
            render_seg(ctx, a, b, a, d, hw, c, RENDER_CAP_BUTT, 0, dash);
            render_seg(ctx, cx, b, cx, d, hw, c, RENDER_CAP_BUTT, 0, dash);
        }
        float hw = 0.8f + 0.0025f * ctx->h;
        for (int i = 0; i < p->n_walls; i++) {
            const snap_wall *w = &p->walls[i];
            render_seg(ctx, WX(w->x1), WY(w->y1), WX(w->x2), WY(w->y2), hw, render_hex(WALL, 1),
                       RENDER_CAP_ROUND, 0, 0);
        }
    }
    if ((L & RENDER_LAYER_WALLS) && p->n_bodies)
        draw_bodies(ctx, p, v, (L & RENDER_LAYER_ROTATION) != 0);
#undef WX
#undef WY
    render_noclip(ctx);
    float bw = 0.8f + 0.002f * ctx->h;
    render_rect_stroke(ctx, X0, Y0, X1, Y1, bw,
                       f->n_panels > 1 ? v->colour : render_hex(0x999999, 1));
}

/* The label block above a panel: the environment's name, gravity and van der Waals, and the
 * state (confining stress, axial strain, mobilised friction angle; time and step for free
 * scenes). Three forms, the first that fits at >= 85 % of the text size: long on two lines,
 * short on two lines, short on three lines (which always fits, scaled if need be). */
typedef struct {
    const char *name;
    char env[2][128];   /* long, short */
    char state[2][192]; /* long, short */
} label_text;

static void label_texts(const snap_frame *f, const snap_panel *p, label_text *t) {
    char s3[32];
    t->name = p->env_name[0] ? p->env_name : "world";
    snprintf(t->env[0], sizeof t->env[0], "g = %.2f m/s\xc2\xb2  \xc2\xb7  van der Waals %s",
             p->gravity, p->vdw_on ? "on" : "off");
    snprintf(t->env[1], sizeof t->env[1], "g = %.2f m/s\xc2\xb2, vdW %s", p->gravity,
             p->vdw_on ? "on" : "off");
    if (is_biaxial(f, p)) {
        fmt_stress(s3, sizeof s3, p->sigma3);
        /* At the start of the test phi is a rounding residue either side of zero: no "-0.0". */
        const double phi = fabs(p->phi_mobilized_deg) < 0.05 ? 0.0 : p->phi_mobilized_deg;
        snprintf(t->state[0], sizeof t->state[0],
                 "\xcf\x83_{3} = %s   \xce\xb5_{a} = %.2f %%   \xcf\x86_{mob} = %.1f\xc2\xb0", s3,
                 100.0 * p->axial_strain, phi);
        snprintf(t->state[1], sizeof t->state[1],
                 "\xcf\x83_{3} %s  \xce\xb5_{a} %.2f %%  \xcf\x86 %.1f\xc2\xb0", s3,
                 100.0 * p->axial_strain, phi);
    } else {
        const char *gr = p->n_disks == 1 ? "grain" : "grains";
        snprintf(t->state[0], sizeof t->state[0], "t = %.4g s   step %ld   %d %s", p->time,
                 p->step, p->n_disks, gr);
        snprintf(t->state[1], sizeof t->state[1], "t = %.3g s  %d %s", p->time, p->n_disks, gr);
    }
}

/* Widest line of a form at text size px. */
static float label_width(render_ctx *ctx, const label_text *t, int form, float px) {
    int sh = form > 0;
    float nw = render_text_width(ctx, 1.1f * px, t->name), gap = 0.6f * px;
    float ew = render_text_width(ctx, px, t->env[sh]),
          sw = render_text_width(ctx, px, t->state[sh]);
    float l1 = form == 2 ? fmaxf(nw, ew) : nw + gap + ew;
    return fmaxf(l1, sw);
}

/* Scale (<= 1) at which every line of a form fits width w. Glyph advances are whole pixels
 * at each size, so the width is measured again at the integer size actually used. */
static float label_scale(render_ctx *ctx, const label_text *t, int form, float w, float fp) {
    float full = label_width(ctx, t, form, fp);
    if (full <= w) return 1;
    float px = floorf(fp * w / full);
    while (px > 5 && label_width(ctx, t, form, px) > w) px -= 1;
    return px / fp;
}

static int label_form(render_ctx *ctx, const label_text *t, float w, float fp, int max_form) {
    for (int form = 0; form < max_form; form++)
        if (label_scale(ctx, t, form, w, fp) >= 0.85f) return form;
    return max_form;
}

static void draw_panel_labels(render_ctx *ctx, const label_text *t, int form, const panel_view *v,
                              float x, float y, float w, float fp) {
    float sc = label_scale(ctx, t, form, w, fp);
    float px = fp * sc;
    if (px < 5) px = 5;
    int sh = form > 0;
    float asc, desc;
    render_text_metrics(ctx, px, &asc, &desc);
    float line = (asc + desc) * 1.05f;
    render_rgba name_c = render_mix(v->colour, render_hex(0, 1), 0.15f);
    render_rgba soft = render_hex(SOFT_INK, 1), ink = render_hex(INK, 1);
    float cx = x + 0.5f * w;
    if (form < 2) {
        float nw = render_text_width(ctx, 1.1f * px, t->name), gap = 0.6f * px;
        float ew = render_text_width(ctx, px, t->env[sh]);
        float tx = cx - 0.5f * (nw + gap + ew);
        render_text(ctx, tx, y + asc, 1.1f * px, 0, 0, 0, name_c, t->name);
        render_text(ctx, tx + nw + gap, y + asc, px, 0, 0, 0, soft, t->env[sh]);
        render_text(ctx, cx, y + line + asc, px, 1, 0, 0, ink, t->state[sh]);
    } else {
        render_text(ctx, cx, y + asc, 1.1f * px, 1, 0, 0, name_c, t->name);
        render_text(ctx, cx, y + line + asc, px, 1, 0, 0, soft, t->env[1]);
        render_text(ctx, cx, y + 2 * line + asc, px, 1, 0, 0, ink, t->state[1]);
    }
}

/* ---- legend and colour bar ---- */

typedef struct {
    int chains, weak, tension, walls, periodic, marks, bodies;
} legend_items;

static int legend_rows(const legend_items *it) {
    return it->chains * (1 + it->weak) + it->tension + it->walls + it->periodic + it->marks +
           it->bodies;
}

static float legend_width(render_ctx *ctx, const legend_items *it, float sp) {
    const char *texts[] = {"contact force above the mean", "contact force below the mean",
                           "tension (van der Waals)", "wall / platen", "periodic cell",
                           "grain (the line turns with it)"};
    float w = 0;
    for (int i = 0; i < 6; i++) {
        float t = render_text_width(ctx, sp, texts[i]);
        if (t > w) w = t;
    }
    (void)it;
    return w + 3.2f * sp;
}

static float draw_legend(render_ctx *ctx, const legend_items *it, float x, float y, float w,
                         float sp, float r_demo) {
    float asc, desc;
    render_text_metrics(ctx, sp, &asc, &desc);
    float row = 1.45f * (asc + desc);
    float sx = x, sl = 2.2f * sp, tx = x + sl + 0.6f * sp;
    float cy = y + 0.5f * row;
    render_rgba ink = render_hex(INK, 1);
    float hw_mean = 0.12f * sp;
    if (it->chains) {
        render_seg(ctx, sx, cy, sx + sl, cy, 1.4f * hw_mean, render_hex(CHAIN_STRONG, 0.9f),
                   RENDER_CAP_ROUND, 0, 0);
        render_text(ctx, tx, cy, sp, 0, 2, 0, ink, "contact force above the mean");
        cy += row;
    }
    if (it->chains && it->weak) {
        render_seg(ctx, sx, cy, sx + sl, cy, 0.5f * hw_mean, render_hex(CHAIN_WEAK, 0.6f),
                   RENDER_CAP_ROUND, 0, 0);
        render_text(ctx, tx, cy, sp, 0, 2, 0, ink, "contact force below the mean");
        cy += row;
    }
    if (it->tension) {
        render_seg(ctx, sx, cy, sx + sl, cy, 1.0f * hw_mean, render_hex(CHAIN_TENSION, 1),
                   RENDER_CAP_ROUND, 0, 0);
        render_text(ctx, tx, cy, sp, 0, 2, 0, ink, "tension (van der Waals)");
        cy += row;
    }
    if (it->walls) {
        render_seg(ctx, sx, cy - 0.25f * sp, sx + sl, cy - 0.25f * sp, 0.12f * sp + 0.6f,
                   render_hex(WALL, 1), RENDER_CAP_ROUND, 0, 0);
        render_disk(ctx, sx + 0.3f * sl, cy + 0.05f * sp, 0.3f * sp, 0, render_hex(SAND, 1), 0);
        render_disk(ctx, sx + 0.7f * sl, cy + 0.05f * sp, 0.3f * sp, 0, render_hex(SAND, 1), 0);
        render_text(ctx, tx, cy, sp, 0, 2, 0, ink, "wall / platen");
        cy += row;
    }
    if (it->periodic) {
        render_seg(ctx, sx, cy, sx + sl, cy, 0.1f * sp + 0.5f, render_hex(0x666666, 0.9f),
                   RENDER_CAP_BUTT, 0, 0.45f * sp + 2);
        render_text(ctx, tx, cy, sp, 0, 2, 0, ink, "periodic cell");
        cy += row;
    }
    if (it->bodies) {
        render_disk(ctx, sx + 0.5f * sl, cy, 0.42f * sp + 1, 0, render_hex(BODY_EDGE, 1), 0);
        render_disk(ctx, sx + 0.5f * sl, cy, 0.42f * sp, 0, render_hex(BODY, 1), 0);
        render_text(ctx, tx, cy, sp, 0, 2, 0, ink, "rigid body");
        cy += row;
    }
    if (it->marks) {
        float r = r_demo;
        render_disk(ctx, sx + 0.5f * sl, cy, r, 0.6f, render_hex(SAND, 1), 1);
        render_text(ctx, tx, cy, sp, 0, 2, 0, ink, "grain (the line turns with it)");
        cy += row;
    }
    (void)w;
    return cy - 0.5f * row - y;
}

static float colourbar_height(render_ctx *ctx, float sp) {
    float asc, desc;
    render_text_metrics(ctx, sp, &asc, &desc);
    return 3.0f * (asc + desc) + 0.9f * sp + 0.4f * sp;
}

static void draw_colourbar(render_ctx *ctx, float x, float y, float w, float sp) {
    const render_config *cfg = &ctx->cfg;
    int incr = cfg->colouring == RENDER_COLOUR_ROTATION_INCREMENT;
    double R = incr ? cfg->increment_range : cfg->rotation_range;
    float asc, desc;
    render_text_metrics(ctx, sp, &asc, &desc);
    float lh = asc + desc;
    const char *title = incr ? "rotation over the last interval \xce\x94\xce\xb8 (rad)"
                             : "accumulated rotation \xce\xb8 (rad)";
    float tp = fmt_px(sp, 0.6f * sp, w, ctx, title);
    render_text(ctx, x + 0.5f * w, y, tp, 1, 1, 0, render_hex(INK, 1), title);
    float by = y + 1.2f * lh, bh = 0.9f * sp;
    int K = 96;
    for (int i = 0; i < K; i++) {
        float a = x + w * i / K, b = x + w * (i + 1) / K;
        double t = -1.0 + 2.0 * (i + 0.5) / K;
        render_rect_fill(ctx, a, by, b + 0.6f, by + bh, render_diverging(t));
    }
    render_rect_stroke(ctx, x, by, x + w, by + bh, 1.0f, render_hex(0x777777, 1));
    /* Five ticks if their labels fit side by side, else the ends and zero. */
    char labs[5][32];
    float need = 0;
    for (int i = 0; i <= 4; i++) {
        double v = -R + R * i / 2.0;
        if (fabs(v) < 1e-12 * R) snprintf(labs[i], sizeof labs[i], "0");
        else snprintf(labs[i], sizeof labs[i], "%s%.3g", v < 0 ? "\xe2\x88\x92" : "+", fabs(v));
        need += render_text_width(ctx, sp, labs[i]) + 0.8f * sp;
    }
    int step = need <= w ? 1 : 2;
    for (int i = 0; i <= 4; i += step) {
        float tx = x + w * i / 4.0f;
        render_seg(ctx, tx, by + bh, tx, by + bh + 0.3f * sp, 0.5f, render_hex(0x555555, 1),
                   RENDER_CAP_BUTT, 0, 0);
        int al = i == 0 ? 0 : i == 4 ? 2 : 1;
        float ax = i == 0 ? x : i == 4 ? x + w : tx;
        render_text(ctx, ax, by + bh + 0.35f * sp, sp, al, 1, 0, render_hex(INK, 1), labs[i]);
    }
    float cy = by + bh + 0.35f * sp + lh;
    float dp = 0.9f * sp;
    float both = render_text_width(ctx, dp, "clockwise") +
                 render_text_width(ctx, dp, "counter-clockwise") + sp;
    if (both > w) dp *= w / both;
    render_text(ctx, x, cy, dp, 0, 1, 0, render_hex(0x2166AC, 1), "clockwise");
    render_text(ctx, x + w, cy, dp, 2, 1, 0, render_hex(0xB2182B, 1), "counter-clockwise");
}

/* ---- live plot ---- */

static int draw_plot(render_ctx *ctx, const snap_frame *f, const panel_view *views, float x,
                     float y, float w, float h, float fp) {
    size_t need = 0;
    for (int i = 0; i < f->n_panels; i++)
        need += 3 * (size_t)(f->curve[i].n > 0 ? f->curve[i].n : 0);
    if (need > ctx->scratch_cap) {
        double *nb = realloc(ctx->scratch, need * sizeof(double));
        if (!nb) return -1;
        ctx->scratch = nb;
        ctx->scratch_cap = need;
    }
    chart_desc q, ev;
    chart_desc_init(&q);
    chart_desc_init(&ev);
    q.y.label = "q = \xcf\x83_{1} \xe2\x88\x92 \xcf\x83_{3} (kPa)";
    q.y.from_zero = 1;
    /* The legend sits above the q chart, where it never covers a curve. */
    q.legend = CHART_LEGEND_ABOVE;
    ev.y.label = "volumetric strain \xce\xb5_{v} (%)";
    ev.y.from_zero = 1;
    ev.x.label = q.x.label = "axial strain \xce\xb5_{a} (%)";
    ev.note = NULL;
    if (f->plot_strain_max > 0) {
        q.x.fixed = ev.x.fixed = 1;
        q.x.min = ev.x.min = 0;
        q.x.max = ev.x.max = 100.0 * f->plot_strain_max;
    }
    double *sp = ctx->scratch;
    for (int i = 0; i < f->n_panels; i++) {
        const snap_curve *c = &f->curve[i];
        int n = c->n > 0 ? c->n : 0;
        double *xs = sp, *qs = sp + n, *es = sp + 2 * n;
        sp += 3 * n;
        for (int k = 0; k < n; k++) {
            xs[k] = 100.0 * c->axial_strain[k];
            qs[k] = c->q[k] / 1000.0;
            es[k] = 100.0 * c->volumetric_strain[k];
        }
        unsigned col = ((unsigned)lroundf(views[i].colour.r * 255) << 16) |
                       ((unsigned)lroundf(views[i].colour.g * 255) << 8) |
                       (unsigned)lroundf(views[i].colour.b * 255);
        chart_series *a = &q.series[q.n_series++], *b = &ev.series[ev.n_series++];
        a->label = c->label[0] ? c->label : f->panel[i].env_name;
        b->label = a->label;
        a->colour = b->colour = col;
        a->x = b->x = xs;
        a->y = qs;
        b->y = es;
        a->n = b->n = n;
        a->mark_last = b->mark_last = 1;
        a->line_width = b->line_width = 2.2f;
    }
    /* Axes that only grow during a run, so an animation's axes do not jump from frame to
     * frame: the ranges seen so far are kept in the context, and forgotten when the frame
     * index does not increase (a new run, or the same frame drawn again). */
    if (!ctx->plot_valid || f->frame_index <= ctx->plot_last_index) {
        ctx->plot_valid = 1;
        ctx->q_lo = ctx->ev_lo = INFINITY;
        ctx->q_hi = ctx->ev_hi = -INFINITY;
    }
    ctx->plot_last_index = f->frame_index;
    for (int i = 0; i < q.n_series; i++)
        for (int k = 0; k < q.series[i].n; k++) {
            double a = q.series[i].y[k], b = ev.series[i].y[k];
            if (isfinite(a)) ctx->q_lo = fmin(ctx->q_lo, a), ctx->q_hi = fmax(ctx->q_hi, a);
            if (isfinite(b)) ctx->ev_lo = fmin(ctx->ev_lo, b), ctx->ev_hi = fmax(ctx->ev_hi, b);
        }
    if (ctx->q_hi >= ctx->q_lo) {
        /* Before q rises the axis spans at least 1 kPa, not the servo residue's 0.0005. */
        chart_axis_fit(&q.y, ctx->q_lo, fmax(ctx->q_hi, 1.0), 5, &q.y.min, &q.y.max);
        chart_axis_fit(&ev.y, ctx->ev_lo, ctx->ev_hi, 5, &ev.y.min, &ev.y.max);
        q.y.fixed = ev.y.fixed = 1;
    }
    ev.legend = CHART_LEGEND_NONE; /* one legend (in the q chart) is enough */
    ev.refs[0] =
        (chart_ref){0, 0.0, "\xe2\x86\x91 compaction   \xe2\x86\x93 dilation", 0x888888, 1};
    ev.n_refs = 1;
    float gap = 0.3f * fp;
    float h1 = 0.5f * (h - gap);
    /* Measure both, roll back, draw both with the wider left margin: aligned y axes. */
    render_mark_t mk;
    render_mark(ctx, &mk);
    float l1 = 0, l2 = 0;
    int fits = !chart_draw_aligned(ctx, &q, x, y, w, h1, fp, &l1) &&
               !chart_draw_aligned(ctx, &ev, x, y + h1 + gap, w, h1, fp, &l2);
    render_rollback(ctx, &mk);
    if (!fits) return 0; /* too small a picture for the plot: leave it out, draw the rest */
    float left = fmaxf(l1, l2);
    if (chart_draw_aligned(ctx, &q, x, y, w, h1, fp, &left)) return -1;
    if (chart_draw_aligned(ctx, &ev, x, y + h1 + gap, w, h1, fp, &left)) return -1;
    return 0;
}

/* A panel's colour as the charts take it, 0xRRGGBB. */
static unsigned view_hex(const panel_view *v) {
    return ((unsigned)lroundf(v->colour.r * 255) << 16) |
           ((unsigned)lroundf(v->colour.g * 255) << 8) | (unsigned)lroundf(v->colour.b * 255);
}

/* Room for one panel's envelope in the chart: its points (x, y) and its line's two ends. */
#define ENV_XY (2 * SNAP_MAX_POINTS + 4)

/* The envelopes' chart (a shear box card's closing frames, snap_envelope): each panel's peak
 * points and its fitted line tau = c + sigma tan(phi), from sigma = 0 (the intercept is c) to
 * past its largest stress, in the panel's colour, c and phi in the legend at the upper left.
 * The points and lines rise from the lower left to the upper right, so the legend would cover
 * the highest point: the y axis reaches a half again above the data, and the legend's rows sit
 * in that headroom. */
static void envelope_chart(const snap_frame *f, const panel_view *views,
                           double xy[SNAP_MAX_PANELS][ENV_XY], chart_desc *d) {
    chart_desc_init(d);
    d->x.label = "normal stress \xcf\x83_{n} on the plane (kPa)";
    d->y.label = "peak \xcf\x84 (kPa)";
    d->x.from_zero = d->y.from_zero = 1;
    d->legend = CHART_LEGEND_UPPER_LEFT;
    double lo = 0, hi = 0;
    for (int i = 0; i < f->n_panels; i++) {
        const snap_envelope *e = &f->envelope[i];
        const int n = e->n < SNAP_MAX_POINTS ? e->n : SNAP_MAX_POINTS;
        if (n < 1 || d->n_series + 2 > CHART_MAX_SERIES) continue;
        double *px = xy[i], *py = px + SNAP_MAX_POINTS, *lx = py + SNAP_MAX_POINTS, *ly = lx + 2;
        double smax = 0;
        for (int k = 0; k < n; k++) {
            px[k] = e->sigma[k];
            py[k] = e->tau[k];
            smax = fmax(smax, px[k]);
        }
        lx[0] = 0;
        lx[1] = 1.1 * smax;
        const double t = tan(e->phi_deg * M_PI / 180.0);
        ly[0] = e->c;
        ly[1] = e->c + t * lx[1];
        for (int k = 0; k < n; k++) hi = fmax(hi, py[k]);
        lo = fmin(lo, fmin(ly[0], ly[1]));
        hi = fmax(hi, fmax(ly[0], ly[1]));
        chart_series *pt = &d->series[d->n_series++], *ln = &d->series[d->n_series++];
        pt->label = e->label;
        pt->colour = ln->colour = view_hex(&views[i]);
        pt->x = px;
        pt->y = py;
        pt->n = n;
        pt->line = 0;
        pt->marker = i == 0 ? CHART_MARKER_CIRCLE : CHART_MARKER_SQUARE;
        pt->marker_size = 6.0f;
        ln->x = lx;
        ln->y = ly;
        ln->n = 2;
        ln->line = 2;
        ln->line_width = 1.6f;
    }
    if (hi > lo) {
        chart_axis_fit(&d->y, lo, hi + 0.5 * (hi - lo), 5, &d->y.min, &d->y.max);
        d->y.fixed = 1;
    }
}

/* The live plot of a free scene: its probes (snap_frame series), one chart each, stacked,
 * one curve per panel in the panel's colour, against time. The axes only grow during a run,
 * as the biaxial plot's do. */
/* The probes' curves, one chart per probe: stacked in the side column (their y axes aligned),
 * or side by side in the band under the panels (across); the envelopes' chart after them when
 * the frame has one. */
static int draw_series_plot(render_ctx *ctx, const snap_frame *f, const panel_view *views, float x,
                            float y, float w, float h, float fp, int across) {
    const int ns = f->n_series < SNAP_MAX_SERIES ? f->n_series : SNAP_MAX_SERIES;
    const int nd = ns + (f->has_envelope ? 1 : 0); /* the charts drawn */
    size_t need = 0;
    for (int k = 0; k < ns; k++)
        for (int i = 0; i < f->n_panels; i++)
            need += 2 * (size_t)(f->series[k][i].n > 0 ? f->series[k][i].n : 0);
    if (need > ctx->scratch_cap) {
        double *nb = realloc(ctx->scratch, need * sizeof(double));
        if (!nb) return -1;
        ctx->scratch = nb;
        ctx->scratch_cap = need;
    }
    if (!ctx->plot_valid || f->frame_index <= ctx->plot_last_index) {
        ctx->plot_valid = 1;
        for (int k = 0; k < SNAP_MAX_SERIES; k++) ctx->s_lo[k] = INFINITY, ctx->s_hi[k] = -INFINITY;
    }
    ctx->plot_last_index = f->frame_index;
    chart_desc d[SNAP_MAX_SERIES + 1];
    double env_xy[SNAP_MAX_PANELS][ENV_XY];
    double *sp = ctx->scratch;
    for (int k = 0; k < ns; k++) {
        chart_desc_init(&d[k]);
        d[k].y.label = f->series_label[k];
        const char *xl = f->plot_x_label[0] ? f->plot_x_label : "time (s)";
        d[k].x.label = k == ns - 1 || across ? xl : "";
        /* across, the environments' key sits in the band's legend (draw_band): the charts
         * keep one height */
        d[k].legend = k == 0 && !across ? CHART_LEGEND_ABOVE : CHART_LEGEND_NONE;
        if (f->plot_time_max > 0) {
            d[k].x.fixed = 1;
            d[k].x.min = 0;
            d[k].x.max = f->plot_time_max;
        }
        for (int i = 0; i < f->n_panels; i++) {
            const snap_series *c = &f->series[k][i];
            const int n = c->n > 0 ? c->n : 0;
            double *xs = sp, *ys = sp + n;
            sp += 2 * n;
            for (int j = 0; j < n; j++) {
                xs[j] = c->t[j];
                ys[j] = c->v[j];
                if (isfinite(ys[j]))
                    ctx->s_lo[k] = fmin(ctx->s_lo[k], ys[j]),
                    ctx->s_hi[k] = fmax(ctx->s_hi[k], ys[j]);
            }
            chart_series *a = &d[k].series[d[k].n_series++];
            a->label = f->panel[i].env_name;
            a->colour = view_hex(&views[i]);
            a->x = xs;
            a->y = ys;
            a->n = n;
            a->mark_last = 1;
            a->line_width = 2.2f;
        }
        if (ctx->s_hi[k] >= ctx->s_lo[k]) {
            double lo = ctx->s_lo[k], hi = ctx->s_hi[k];
            if (hi - lo < 1e-9 * fmax(1.0, fabs(hi))) lo -= 0.5, hi += 0.5; /* a flat curve */
            chart_axis_fit(&d[k].y, lo, hi, 5, &d[k].y.min, &d[k].y.max);
            /* a quantity that does not go below zero (a flow, a depth) gets no axis below it:
             * the fit's margin would open a band of negative values (down to -20 under a flow
             * of 80) that the curve never enters; under 1 % of the top is a residue */
            if (d[k].y.min < 0 && lo > -0.01 * hi && hi > 0) d[k].y.min = 0;
            d[k].y.fixed = 1;
        }
    }
    if (f->has_envelope) envelope_chart(f, views, env_xy, &d[ns]);
    if (across) {
        const float gap = 1.2f * fp, wk = (w - gap * (nd - 1)) / nd;
        render_mark_t mk;
        render_mark(ctx, &mk);
        int fits = 1;
        for (int k = 0; k < nd && fits; k++)
            fits = !chart_draw(ctx, &d[k], x + k * (wk + gap), y, wk, h, fp);
        render_rollback(ctx, &mk);
        if (!fits) return 0; /* too small a picture for the plots: leave them out */
        for (int k = 0; k < nd; k++)
            if (chart_draw(ctx, &d[k], x + k * (wk + gap), y, wk, h, fp)) return -1;
        return 0;
    }
    const float gap = 0.3f * fp, hk = (h - gap * (nd - 1)) / nd;
    /* Measure all, roll back, draw all with the widest left margin: aligned y axes. */
    render_mark_t mk;
    render_mark(ctx, &mk);
    float left = 0;
    int fits = 1;
    for (int k = 0; k < nd && fits; k++) {
        float l = 0;
        fits = !chart_draw_aligned(ctx, &d[k], x, y + k * (hk + gap), w, hk, fp, &l);
        left = fmaxf(left, l);
    }
    render_rollback(ctx, &mk);
    if (!fits) return 0; /* too small a picture for the plot: leave it out, draw the rest */
    for (int k = 0; k < nd; k++)
        if (chart_draw_aligned(ctx, &d[k], x, y + k * (hk + gap), w, hk, fp, &left)) return -1;
    return 0;
}

/* ---- the frame ---- */

static float base_font(int w, int h) {
    float fp = (float)h / 45.0f;
    if ((float)w / 80.0f < fp) fp = (float)w / 80.0f;
    if (fp < 7) fp = 7;
    if (fp > 40) fp = 40;
    return roundf(fp);
}

/* ---- the frame's layout, in stages ---- */

/* Where everything of one frame goes: the text sizes, the title band's height, the side
 * column's width and each world panel's window, scale, label and label box. */
typedef struct {
    float fp, sp, m, line; /* label text size, small text size, margin, line height */
    float top;             /* bottom of the title band */
    float side_w;          /* width of the side column (plot, legend, colour bar); 0: none */
    float wx0, wx1;        /* the world area's horizontal extent */
    float bottom;          /* the world area's bottom */
    float label_h;         /* height of the label block above the panels */
    int n, want_plot, want_bar;
    int across;            /* the probes' charts side by side in a band under the panels */
    float band_y, band_h;  /* that band */
    legend_items it;
    panel_view views[SNAP_MAX_PANELS];
    label_text lt[SNAP_MAX_PANELS];
    int form[SNAP_MAX_PANELS];
    float lx[SNAP_MAX_PANELS], lw[SNAP_MAX_PANELS]; /* label boxes */
} frame_layout;

/* Title and caption, centred; returns the y below them. */
static float draw_title_band(render_ctx *ctx, const snap_frame *f, const frame_layout *lay) {
    const render_config *cfg = &ctx->cfg;
    float W = (float)cfg->width, fp = lay->fp, m = lay->m;
    float top = m;
    if (!(cfg->layers & RENDER_LAYER_LABELS)) return top;
    if (f->title[0]) {
        float tp = fmt_px(1.3f * fp, 0.7f * fp, W - 2 * m, ctx, f->title);
        float ta, td;
        render_text_metrics(ctx, tp, &ta, &td);
        render_text(ctx, 0.5f * W, top + ta, tp, 1, 0, 0, render_hex(0x111111, 1), f->title);
        top += (ta + td) * 1.15f;
    }
    const char *caption = f->caption[0] ? f->caption : cfg->caption;
    if (caption[0]) {
        /* the scene's caption (or the frame's own): a line under the title, in the label size */
        float cp = fmt_px(fp, 0.6f * fp, W - 2 * m, ctx, caption);
        float ca, cd;
        render_text_metrics(ctx, cp, &ca, &cd);
        render_text(ctx, 0.5f * W, top + ca, cp, 1, 0, 0, render_hex(0x444444, 1), caption);
        top += (ca + cd) * 1.2f;
    }
    return top;
}

/* What the legend needs: the items some panel draws. */
static legend_items legend_needs(const snap_frame *f, unsigned L) {
    legend_items it = {0};
    if (!(L & RENDER_LAYER_LEGEND)) return it;
    for (int i = 0; i < f->n_panels; i++) {
        const snap_panel *p = &f->panel[i];
        if ((L & RENDER_LAYER_CHAINS) && p->n_chains) it.chains = it.weak = 1;
        if (L & RENDER_LAYER_CHAINS) {
            if (p->vdw_on) it.tension = 1;
            for (int k = 0; k < p->n_chains && !it.tension; k++)
                if (p->chains[k].fn < 0) it.tension = 1;
        }
        if ((L & RENDER_LAYER_WALLS) && p->n_walls) it.walls = 1;
        if ((L & RENDER_LAYER_WALLS) && p->periodic) it.periodic = 1;
        if ((L & RENDER_LAYER_WALLS) && p->n_bodies) it.bodies = 1;
        if ((L & RENDER_LAYER_ROTATION) && (L & RENDER_LAYER_DISKS) && p->n_disks) it.marks = 1;
    }
    return it;
}

/* The side column's width: a third of the frame for a plot, at least the legend's and the
 * colour bar's, at most half the frame. */
static float side_width(render_ctx *ctx, const frame_layout *lay) {
    float W = (float)ctx->cfg.width, side_w = 0;
    if (lay->want_plot) side_w = 0.34f * W;
    if (legend_rows(&lay->it))
        side_w = fmaxf(side_w, legend_width(ctx, &lay->it, lay->sp) + 2 * lay->m);
    if (lay->want_bar) side_w = fmaxf(side_w, 18.0f * lay->sp);
    return side_w > 0.5f * W ? 0.5f * W : side_w;
}

/* Place the panels for a label block of `lines` lines: one scale for all, the largest that
 * fits every panel's window, the group centred in the world area (side by side, or with
 * [render] panels = stacked one above the next, each with its labels, each the area's width).
 * Returns -1 if nothing fits, else 1 if a label would need a third line to be drawn at >= 85 %
 * size, else 0. */
static int place_panels(render_ctx *ctx, const snap_frame *f, frame_layout *lay, int lines) {
    const unsigned L = ctx->cfg.layers;
    const float fp = lay->fp;
    const int n = lay->n, stack = ctx->cfg.stacked && n > 1;
    float gap = 1.2f * fp;
    float cw = stack ? lay->wx1 - lay->wx0 : (lay->wx1 - lay->wx0 - gap * (n - 1)) / n;
    lay->label_h = (L & RENDER_LAYER_LABELS) ? lines * lay->line + 0.3f * fp : 0;
    float wy0 = lay->top + lay->label_h, wy1 = lay->bottom;
    float chh = wy1 - wy0;
    float ch1 = stack ? (chh - (n - 1) * (lay->label_h + gap)) / n : chh; /* one panel's height */
    double s = INFINITY;
    for (int i = 0; i < n; i++) {
        panel_view *v = &lay->views[i];
        world_window(&f->panel[i], &v->x0, &v->y0, &v->x1, &v->y1);
        double si = fmin(cw / (v->x1 - v->x0), ch1 / (v->y1 - v->y0));
        if (si < s) s = si;
        v->colour = panel_colour(&f->panel[i], i);
    }
    if (!(s > 0) || cw < 4 || ch1 < 4) return -1;
    float maxph = 0, totw = 0;
    for (int i = 0; i < n; i++) {
        lay->views[i].pw = (float)((lay->views[i].x1 - lay->views[i].x0) * s);
        lay->views[i].ph = (float)((lay->views[i].y1 - lay->views[i].y0) * s);
        maxph = fmaxf(maxph, lay->views[i].ph);
        totw += lay->views[i].pw;
    }
    /* Centre the group of panels in the world area, spreading spare width into the gaps. */
    float spare = (lay->wx1 - lay->wx0) - totw - gap * (n - 1);
    float g2 = gap + (n > 1 ? fminf(spare / (n + 1), 3 * fp) : 0);
    float cx = lay->wx0 + 0.5f * ((lay->wx1 - lay->wx0) - totw - g2 * (n - 1));
    float oy = wy0 + 0.5f * (chh - maxph);
    if (stack) {
        float toth = (n - 1) * (lay->label_h + gap);
        for (int i = 0; i < n; i++) toth += lay->views[i].ph;
        oy = wy0 + 0.5f * (chh - toth);
    }
    for (int i = 0; i < n; i++) {
        panel_view *v = &lay->views[i];
        v->s = s;
        if (stack) {
            v->ox = lay->wx0 + 0.5f * (cw - v->pw);
            v->oy = oy;
            oy += v->ph + lay->label_h + gap;
        } else {
            v->ox = cx;
            v->oy = oy + (maxph - v->ph);
            cx += v->pw + g2;
        }
        double rs = 0;
        const snap_panel *p = &f->panel[i];
        for (int k = 0; k < p->n_disks; k++) rs += p->disks[k].r;
        v->r_mean = p->n_disks ? (float)(rs / p->n_disks * s) : 3.0f;
    }
    /* Each label may use its panel's share of the width (up to the middle of the gaps),
     * kept inside the world area. */
    int need3 = 0;
    for (int i = 0; i < n; i++) {
        const panel_view *v = &lay->views[i];
        float left = i == 0 || stack ? lay->wx0 : v->ox - 0.5f * g2 + 0.6f * fp;
        float right = i == n - 1 || stack ? lay->wx1 : v->ox + v->pw + 0.5f * g2 - 0.6f * fp;
        float c = v->ox + 0.5f * v->pw;
        float half = fminf(c - left, right - c);
        if (half < 0.5f * v->pw) half = 0.5f * v->pw;
        lay->lw[i] = 2 * half;
        lay->lx[i] = c - half;
        lay->form[i] = label_form(ctx, &lay->lt[i], lay->lw[i], fp, lines == 2 ? 1 : 2);
        if (lines == 2 && lay->form[i] == 1 &&
            label_scale(ctx, &lay->lt[i], 1, lay->lw[i], fp) < 0.85f)
            need3 = 1;
    }
    return need3;
}

/* Tall samples leave width unused beside the panels: give it to the plot column. */
static void widen_side_column(render_ctx *ctx, frame_layout *lay) {
    const float W = (float)ctx->cfg.width, fp = lay->fp;
    const int n = lay->n;
    panel_view *views = lay->views;
    float used = views[n - 1].ox + views[n - 1].pw - views[0].ox;
    if (ctx->cfg.layers & RENDER_LAYER_LABELS) { /* labels wider than their panel (centred on it) */
        for (int e = 0; e < n; e += n - 1 > 0 ? n - 1 : 1) {
            float sc = label_scale(ctx, &lay->lt[e], lay->form[e], lay->lw[e], fp);
            float over =
                0.5f * (label_width(ctx, &lay->lt[e], lay->form[e], fp * sc) - views[e].pw);
            if (over > 0) used += over;
            if (n == 1) used += over > 0 ? over : 0;
        }
    }
    float extra = (lay->wx1 - lay->wx0) - used - 2 * fp;
    if (lay->side_w + extra > 0.46f * W) extra = 0.46f * W - lay->side_w;
    if (extra > 0) {
        lay->side_w += extra;
        for (int i = 0; i < n; i++) {
            views[i].ox -= 0.5f * extra;
            lay->lx[i] -= 0.5f * extra;
        }
    }
}

/* Place the panels with two label lines, or three if a label does not fit in two. */
static int place_labelled(render_ctx *ctx, const snap_frame *f, frame_layout *lay) {
    for (int lines = 2; lines <= 3; lines++) {
        int r = place_panels(ctx, f, lay, lines);
        if (r < 0) return -1;
        if (!r || !(ctx->cfg.layers & RENDER_LAYER_LABELS)) break;
    }
    return 0;
}

/* Wide worlds beside a column of probe charts leave the frame's lower half empty: then the
 * panels take the whole width, top-aligned, and the charts a band under them side by side,
 * when that draws the grains at least a quarter larger. Returns 1 if it did. */
static int try_across(render_ctx *ctx, const snap_frame *f, frame_layout *lay) {
    if (!lay->want_plot || f->has_plot || f->n_series < 1) return 0;
    const float W = (float)ctx->cfg.width, H = (float)ctx->cfg.height, fp = lay->fp;
    frame_layout *alt = malloc(sizeof *alt); /* a few kB: not on the stack twice */
    if (!alt) return 0;
    *alt = *lay;
    alt->side_w = 0;
    alt->wx1 = W - lay->m;
    alt->bottom = H - lay->m - fmaxf(0.36f * H, 9 * fp);
    int use = !place_labelled(ctx, f, alt) && alt->views[0].s > 1.25 * lay->views[0].s;
    if (use) {
        float wy0 = alt->top + alt->label_h, low = wy0;
        float shift = INFINITY;
        for (int i = 0; i < alt->n; i++) shift = fminf(shift, alt->views[i].oy - wy0);
        for (int i = 0; i < alt->n; i++) {
            alt->views[i].oy -= shift;
            low = fmaxf(low, alt->views[i].oy + alt->views[i].ph);
        }
        alt->across = 1;
        alt->band_y = low + 0.8f * fp;
        alt->band_h = H - lay->m - alt->band_y;
        *lay = *alt;
    }
    free(alt);
    return use;
}

/* The whole layout: title band, side column, panels (two passes: two label lines, then
 * three if a label does not fit). */
static int layout_frame(render_ctx *ctx, const snap_frame *f, frame_layout *lay, char *err,
                        size_t errlen) {
    const render_config *cfg = &ctx->cfg;
    const unsigned L = cfg->layers;
    const int W = cfg->width, H = cfg->height;
    lay->fp = base_font(W, H);
    lay->sp = roundf(0.85f * lay->fp);
    lay->m = 0.6f * lay->fp;
    float asc, desc;
    render_text_metrics(ctx, lay->fp, &asc, &desc);
    lay->line = (asc + desc) * 1.05f;
    lay->top = draw_title_band(ctx, f, lay);
    lay->it = legend_needs(f, L);
    lay->want_plot = (L & RENDER_LAYER_PLOT) && (f->has_plot || f->n_series > 0);
    lay->want_bar = (L & RENDER_LAYER_COLORBAR) && cfg->colouring != RENDER_COLOUR_PLAIN &&
                    (L & RENDER_LAYER_DISKS);
    lay->side_w = side_width(ctx, lay);
    lay->n = f->n_panels;
    lay->wx0 = lay->m;
    lay->wx1 = W - lay->m - (lay->side_w > 0 ? lay->side_w + lay->m : 0);
    lay->bottom = H - lay->m;
    for (int i = 0; i < lay->n; i++) label_texts(f, &f->panel[i], &lay->lt[i]);
    if (place_labelled(ctx, f, lay)) {
        if (err && errlen)
            snprintf(err, errlen, "render: %dx%d pixels is too small for this frame", W, H);
        return -1;
    }
    if (!try_across(ctx, f, lay) && lay->want_plot && lay->side_w > 0) widen_side_column(ctx, lay);
    for (int i = 0; i < lay->n; i++)
        if (lay->views[i].r_mean < 2.5f) lay->it.weak = 0; /* not drawn at that size (draw_panel) */
    return 0;
}

/* Side column: plot, legend, colour bar, top to bottom. */
static int draw_side_column(render_ctx *ctx, const snap_frame *f, const frame_layout *lay,
                            char *err, size_t errlen) {
    const float W = (float)ctx->cfg.width, H = (float)ctx->cfg.height;
    const float fp = lay->fp, sp = lay->sp, m = lay->m, side_w = lay->side_w;
    const int n_leg = legend_rows(&lay->it);
    float sx = W - m - side_w, sy = lay->top, sh = H - m - lay->top;
    float leg_h = 0, bar_h = 0;
    float sa, sd;
    render_text_metrics(ctx, sp, &sa, &sd);
    if (n_leg) leg_h = n_leg * 1.45f * (sa + sd) + 0.5f * fp;
    if (lay->want_bar) bar_h = colourbar_height(ctx, sp) + 0.5f * fp;
    float plot_h = sh - leg_h - bar_h;
    if (lay->want_plot && plot_h > 6 * fp) {
        if (f->has_plot ? draw_plot(ctx, f, lay->views, sx, sy, side_w, plot_h, fp)
                        : draw_series_plot(ctx, f, lay->views, sx, sy, side_w, plot_h, fp, 0)) {
            if (err && errlen)
                snprintf(err, errlen, "render: plot panel does not fit (%dx%d)", (int)W, (int)H);
            return -1;
        }
        sy += plot_h;
    }
    /* Without a plot the legend and colour bar sit at the top of the column. */
    if (n_leg) {
        draw_legend(ctx, &lay->it, sx + m + 0.2f * fp, sy + 0.5f * fp, side_w - 2 * m, sp,
                    0.55f * sp);
        sy += leg_h;
    }
    if (lay->want_bar) draw_colourbar(ctx, sx + 1.2f * m, sy + 0.3f * fp, side_w - 2.4f * m, sp);
    return 0;
}

/* The band under the panels (across): the probes' charts side by side, the legend at the
 * right. */
static int draw_band(render_ctx *ctx, const snap_frame *f, const frame_layout *lay, char *err,
                     size_t errlen) {
    const float W = (float)ctx->cfg.width, m = lay->m, fp = lay->fp, sp = lay->sp;
    float asc, desc;
    render_text_metrics(ctx, sp, &asc, &desc);
    const float row = 1.45f * (asc + desc), sl = 2.2f * sp;
    float leg_w = legend_rows(&lay->it) ? legend_width(ctx, &lay->it, sp) : 0;
    for (int i = 0; i < lay->n; i++)
        leg_w = fmaxf(leg_w, sl + 0.6f * sp + render_text_width(ctx, sp, f->panel[i].env_name));
    leg_w += 2 * m;
    if (draw_series_plot(ctx, f, lay->views, m, lay->band_y, W - 2 * m - leg_w, lay->band_h, fp,
                         1)) {
        if (err && errlen)
            snprintf(err, errlen, "render: plot band does not fit (%dx%d)", ctx->cfg.width,
                     ctx->cfg.height);
        return -1;
    }
    /* the key: each environment's curve colour, then the legend's items */
    const float lx = W - leg_w + 0.2f * fp;
    float ly = lay->band_y + 1.5f * fp;
    for (int i = 0; i < lay->n; i++, ly += row) {
        const float cy = ly + 0.5f * row;
        render_seg(ctx, lx, cy, lx + sl, cy, 1.1f, lay->views[i].colour, RENDER_CAP_ROUND, 0, 0);
        render_text(ctx, lx + sl + 0.6f * sp, cy, sp, 0, 2, 0, render_hex(INK, 1),
                    f->panel[i].env_name);
    }
    if (legend_rows(&lay->it))
        draw_legend(ctx, &lay->it, lx, ly + 0.5f * row, leg_w - 2 * m, sp, 0.55f * sp);
    return 0;
}

int render_frame(render_ctx *ctx, const snap_frame *f, char *err, size_t errlen) {
    double t0 = render_now_ms();
    const render_config *cfg = &ctx->cfg;
    if (f->n_panels < 1 || f->n_panels > SNAP_MAX_PANELS) {
        if (err && errlen) snprintf(err, errlen, "render: frame has %d panels (1..%d)",
                                    f->n_panels, SNAP_MAX_PANELS);
        return -1;
    }
    if (render_begin(ctx, cfg->width, cfg->height, render_hex(0xFFFFFF, 1), err, errlen)) return -1;
    frame_layout lay;
    memset(&lay, 0, sizeof lay);
    if (layout_frame(ctx, f, &lay, err, errlen)) return -1;
    for (int i = 0; i < lay.n; i++) {
        draw_panel(ctx, f, &f->panel[i], &lay.views[i]);
        if (cfg->layers & RENDER_LAYER_LABELS)
            draw_panel_labels(ctx, &lay.lt[i], lay.form[i], &lay.views[i], lay.lx[i],
                              lay.views[i].oy - lay.label_h, lay.lw[i], lay.fp);
    }
    if (lay.across && draw_band(ctx, f, &lay, err, errlen)) return -1;
    if (!lay.across && lay.side_w > 0 && draw_side_column(ctx, f, &lay, err, errlen)) return -1;
    if (render_end(ctx, err, errlen)) return -1;
    ctx->last_draw_ms = render_now_ms() - t0;
    return 0;
}
