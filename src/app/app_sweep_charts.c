/* app_sweep_charts.c - the charts of `regolith sweep`, drawn by regolith's own renderer
 * (chart.h). The renderer is the plugin regolith_render.so, loaded here only when the charts
 * are drawn (app_plugin.h explains why regolith does not link it). */
#include <math.h>
#include <stdarg.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "app_plugin.h"
#include "app_sweep.h"
#include "chart.h"
#include "render.h"

/* The plugin's functions (app_plugin.h), copied into the drawer. */
typedef app_plugin gfx;

static int gfx_load(gfx *g, char *err, size_t n) {
    const app_plugin *p = app_plugin_get(err, n);
    if (!p) return -1;
    *g = *p;
    return 0;
}

/* One colour and marker per environment, the same in every chart. */
static const unsigned env_colour[SWEEP_N_ENV] = {0x1f5fa8, 0xc0392b, 0xe08a1e, 0x2e9e57};
static const chart_marker env_marker[SWEEP_N_ENV] = {CHART_MARKER_CIRCLE, CHART_MARKER_SQUARE,
                                                     CHART_MARKER_TRIANGLE, CHART_MARKER_DIAMOND};

int app_sweep_centre(const sweep_plan *pl, sweep_env env) {
    for (int i = 0; i < pl->n_points; i++) {
        const sweep_point *p = &pl->points[i];
        if (p->env == env && p->mu == pl->mu0 && p->beta == pl->beta0 &&
            p->micro_separation == pl->d0 && p->void_ratio == pl->e0 && !*p->label)
            return i;
    }
    return -1;
}

/* Text kept alive until the chart is drawn. */
typedef struct {
    char s[64][160];
    int n;
} texts;

static const char *tx(texts *t, const char *fmt, ...) __attribute__((format(printf, 2, 3)));
static const char *tx(texts *t, const char *fmt, ...) {
    if (t->n >= 64) return "";
    char *s = t->s[t->n++];
    va_list ap;
    va_start(ap, fmt);
    vsnprintf(s, sizeof t->s[0], fmt, ap);
    va_end(ap);
    return s;
}

typedef struct {
    gfx g;
    render_ctx *ctx;
    const sweep_spec *sp;
    const sweep_plan *pl;
    const sweep_test_result *res;
    const sweep_point_result *pr;
    const char *dir;
    char *written;
    size_t wlen;
    char note[200];
} drawer;

static int draw(drawer *d, const chart_figure *fig, int w, int h, const char *name, char *err,
                size_t n) {
    char path[1200];
    snprintf(path, sizeof path, "%s/%s", d->dir, name);
    if (d->g.figure_png(d->ctx, fig, w, h, path, err, n)) return -1;
    size_t l = strlen(d->written);
    snprintf(d->written + l, d->wlen - l, "%s%s", l ? " " : "", name);
    return 0;
}

/* --- strength against one factor --------------------------------------------------------- */

typedef enum { F_MU, F_BETA, F_VOID, F_D } factor;

static double fval(const sweep_point *p, factor f) {
    return f == F_MU     ? p->mu
           : f == F_BETA ? p->beta
           : f == F_VOID ? p->void_ratio
                         : p->micro_separation * 1e9;
}

/* On factor f's line: the other three at the centre. */
static int on_line(const sweep_plan *pl, const sweep_point *p, factor f) {
    if (*p->label) return 0;
    return (f == F_MU || p->mu == pl->mu0) && (f == F_BETA || p->beta == pl->beta0) &&
           (f == F_VOID || p->void_ratio == pl->e0) && (f == F_D || p->micro_separation == pl->d0);
}

static int factor_chart(drawer *d, factor f, char *err, size_t n) {
    const sweep_plan *pl = d->pl;
    static double x[SWEEP_N_ENV][2][SWEEP_MAX_POINTS], y[SWEEP_N_ENV][2][SWEEP_MAX_POINTS];
    int cnt[SWEEP_N_ENV] = {0};
    int longest = 0;
    for (int k = 0; k < d->sp->n_env; k++) {
        const sweep_env env = d->sp->env[k];
        /* the line's points, sorted by the factor */
        int idx[SWEEP_MAX_POINTS], m = 0;
        for (int i = 0; i < pl->n_points; i++) {
            const sweep_point *p = &pl->points[i];
            if (p->env != env || !on_line(pl, p, f) || !d->pr[i].ok) continue;
            if (f == F_D && !sweep_env_vdw(env)) continue;
            int j = m++;
            while (j > 0 && fval(&pl->points[idx[j - 1]], f) > fval(p, f)) {
                idx[j] = idx[j - 1];
                j--;
            }
            idx[j] = i;
        }
        for (int j = 0; j < m; j++) {
            const sweep_point *p = &pl->points[idx[j]];
            x[k][0][j] = x[k][1][j] = fval(p, f);
            y[k][0][j] = d->pr[idx[j]].env.friction_angle_deg;
            y[k][1][j] = d->pr[idx[j]].env.cohesion / 1e3;
        }
        cnt[k] = m;
        if (m > longest) longest = m;
    }
    if (longest < 2) return 0; /* no line to draw */
    static const char *const xlabel[] = {"interparticle friction μ",
                                         "shape parameter β (contact width B = β r)",
                                         "initial void ratio e_{0}", "micro-separation D (nm)"};
    static const char *const file[] = {"strength_vs_mu.png", "strength_vs_beta.png",
                                       "strength_vs_void_ratio.png",
                                       "strength_vs_micro_separation.png"};
    texts t;
    t.n = 0;
    chart_desc c[2];
    for (int a = 0; a < 2; a++) {
        d->g.desc_init(&c[a]);
        c[a].x.label = xlabel[f];
        c[a].y.label = a == 0 ? "peak friction angle φ (°)" : "apparent cohesion c (kPa)";
        c[a].title = a == 0 ? "Friction angle" : "Cohesion";
        c[a].legend = CHART_LEGEND_NONE;
        if (a == 1) c[a].y.from_zero = 1;
        int s = 0;
        for (int k = 0; k < d->sp->n_env; k++) {
            if (cnt[k] == 0) continue;
            chart_series *se = &c[a].series[s++];
            d->g.series_init(se);
            se->label = a == 0 ? sweep_env_title(d->sp->env[k]) : NULL;
            se->colour = env_colour[d->sp->env[k]];
            se->marker = env_marker[d->sp->env[k]];
            se->x = x[k][a];
            se->y = y[k][a];
            se->n = cnt[k];
            se->line = 1;
            se->marker_size = 5.0f;
        }
        c[a].n_series = s;
    }
    c[0].legend = CHART_LEGEND_AUTO;
    /* where the other factors stand */
    const sweep_plan *p = pl;
    const char *fixed;
    if (f == F_MU) fixed = tx(&t, "β = %g, e_{0} = %g", p->beta0, p->e0);
    else if (f == F_BETA) fixed = tx(&t, "μ = %g, e_{0} = %g", p->mu0, p->e0);
    else if (f == F_VOID) fixed = tx(&t, "μ = %g, β = %g", p->mu0, p->beta0);
    else fixed = tx(&t, "μ = %g, β = %g, e_{0} = %g", p->mu0, p->beta0, p->e0);
    const char *title = tx(&t, "Peak strength against %s (%s; %s)",
                           f == F_MU     ? "μ"
                           : f == F_BETA ? "β"
                           : f == F_VOID ? "void ratio"
                                         : "D",
                           fixed, d->note);
    chart_figure fig = {title, 1, 2, c};
    return draw(d, &fig, 1100, 520, file[f], err, n);
}

/* --- Earth against Moon: the curves ------------------------------------------------------- */

static int curves_chart(drawer *d, char *err, size_t n) {
    const sweep_plan *pl = d->pl;
    const int pe = app_sweep_centre(pl, SWEEP_EARTH), pm = app_sweep_centre(pl, SWEEP_MOON);
    if (pe < 0 || pm < 0) return 0;
    /* the test at the compared stress */
    double s3 = d->sp->compare_confining;
    if (!(s3 > 0)) {
        s3 = INFINITY;
        for (int k = 0; k < pl->points[pe].n_tests; k++)
            s3 = fmin(s3, pl->tests[pl->points[pe].test[k]].cfg.sigma3);
    }
    int te = -1, tm = -1;
    for (int k = 0; k < pl->points[pe].n_tests; k++)
        if (pl->tests[pl->points[pe].test[k]].cfg.sigma3 == s3) te = pl->points[pe].test[k];
    for (int k = 0; k < pl->points[pm].n_tests; k++)
        if (pl->tests[pl->points[pm].test[k]].cfg.sigma3 == s3) tm = pl->points[pm].test[k];
    if (te < 0 || tm < 0 || !d->res[te].ok || !d->res[tm].ok) return 0;
    const int tt[2] = {te, tm};
    const sweep_env ee[2] = {SWEEP_EARTH, SWEEP_MOON};
    double *buf[2][3];
    for (int i = 0; i < 2; i++) {
        const sweep_test_result *r = &d->res[tt[i]];
        for (int a = 0; a < 3; a++) {
            buf[i][a] = malloc((size_t)(r->n_rows ? r->n_rows : 1) * sizeof(double));
            if (!buf[i][a]) {
                for (int b = 0; b <= i; b++)
                    for (int c2 = 0; c2 < 3; c2++)
                        if (b < i || c2 < a) free(buf[b][c2]);
                return snprintf(err, n, "out of memory"), -1;
            }
        }
        for (int j = 0; j < r->n_rows; j++) {
            buf[i][0][j] = 100.0 * r->rows[j].axial_strain;
            buf[i][1][j] = r->rows[j].q / 1e3;
            buf[i][2][j] = 100.0 * r->rows[j].volumetric_strain;
        }
    }
    texts t;
    t.n = 0;
    chart_desc c[2];
    for (int a = 0; a < 2; a++) {
        d->g.desc_init(&c[a]);
        c[a].x.label = "axial strain ε_{a} (%)";
        c[a].y.label = a == 0 ? "deviator stress q = σ_{1} - σ_{3} (kPa)"
                              : "volumetric strain ε_{v} (%, compression +)";
        c[a].title = a == 0 ? "Deviator stress" : "Volumetric strain (dilation below 0)";
        c[a].x.from_zero = 1;
        if (a == 0) c[a].y.from_zero = 1;
        for (int i = 0; i < 2; i++) {
            chart_series *se = &c[a].series[i];
            d->g.series_init(se);
            const sweep_test_result *r = &d->res[tt[i]];
            se->label = tx(&t, "%s: peak q %.1f kPa, ψ_{max} %.1f°", sweep_env_title(ee[i]),
                           r->sum.peak_q / 1e3, r->sum.max_dilatancy_deg);
            se->colour = env_colour[ee[i]];
            se->x = buf[i][0];
            se->y = buf[i][1 + a];
            se->n = r->n_rows;
            se->line = 1;
            se->line_width = 2.0f;
        }
        c[a].n_series = 2;
        c[a].legend = a == 0 ? CHART_LEGEND_LOWER_RIGHT : CHART_LEGEND_NONE;
        if (a == 1) {
            c[a].refs[0] = (chart_ref){
                .vertical = 0, .value = 0.0, .label = NULL, .colour = 0x888888, .solid = 1};
            c[a].n_refs = 1;
        }
    }
    const char *title =
        tx(&t, "Earth against Moon at σ_{3} = %g kPa (μ = %g, β = %g, e_{0} = %g, %d disks)",
           s3 / 1e3, pl->mu0, pl->beta0, pl->e0, pl->tests[te].cfg.particles);
    chart_figure fig = {title, 1, 2, c};
    int rc = draw(d, &fig, 1100, 520, "earth_vs_moon_curves.png", err, n);
    for (int i = 0; i < 2; i++)
        for (int a = 0; a < 3; a++) free(buf[i][a]);
    return rc;
}

/* --- Mohr-Coulomb envelopes ------------------------------------------------------------- */

static int envelope_chart(drawer *d, char *err, size_t n) {
    const sweep_plan *pl = d->pl;
    static double ps[SWEEP_N_ENV][SCENE_MAX_CONFINING], pt[SWEEP_N_ENV][SCENE_MAX_CONFINING];
    static double ls[SWEEP_N_ENV][2], lt[SWEEP_N_ENV][2];
    texts t;
    t.n = 0;
    chart_desc c;
    d->g.desc_init(&c);
    c.title = tx(&t, "Mohr-Coulomb envelopes at the peak (μ = %g, β = %g, e_{0} = %g; %s)", pl->mu0,
                 pl->beta0, pl->e0, d->note);
    c.x.label = "s = (σ_{1} + σ_{3}) / 2 (kPa)";
    c.y.label = "t = (σ_{1} - σ_{3}) / 2 (kPa)";
    c.x.from_zero = c.y.from_zero = 1;
    c.legend = CHART_LEGEND_UPPER_LEFT;
    int s = 0;
    for (int k = 0; k < d->sp->n_env; k++) {
        const sweep_env env = d->sp->env[k];
        const int p = app_sweep_centre(pl, env);
        if (p < 0 || !d->pr[p].ok) continue;
        const sweep_point *pt0 = &pl->points[p];
        double smax = 0.0;
        for (int j = 0; j < pt0->n_tests; j++) {
            const bx_summary *su = &d->res[pt0->test[j]].sum;
            ps[k][j] = su->peak_s / 1e3;
            pt[k][j] = su->peak_t / 1e3;
            smax = fmax(smax, ps[k][j]);
        }
        const double phi = d->pr[p].env.friction_angle_deg * M_PI / 180.0,
                     coh = d->pr[p].env.cohesion / 1e3;
        ls[k][0] = 0.0;
        ls[k][1] = 1.05 * smax;
        lt[k][0] = coh * cos(phi);
        lt[k][1] = ls[k][1] * sin(phi) + coh * cos(phi);
        chart_series *m = &c.series[s++];
        d->g.series_init(m);
        m->colour = env_colour[env];
        m->marker = env_marker[env];
        m->x = ps[k];
        m->y = pt[k];
        m->n = pt0->n_tests;
        m->line = 0;
        m->marker_size = 6.0f;
        chart_series *l = &c.series[s++];
        d->g.series_init(l);
        l->label = tx(&t, "%s: φ = %.1f°, c = %.2f kPa", sweep_env_title(env),
                      d->pr[p].env.friction_angle_deg, coh);
        l->colour = env_colour[env];
        l->x = ls[k];
        l->y = lt[k];
        l->n = 2;
        l->line = env == SWEEP_EARTH || env == SWEEP_MOON ? 1 : 2;
    }
    if (s == 0) return 0;
    c.n_series = s;
    c.note = "markers: each test's peak (one per confining stress); lines: the fit t = s sin φ + c "
             "cos φ, least squares weighted by 1/s²";
    chart_figure fig = {NULL, 1, 1, &c};
    return draw(d, &fig, 860, 620, "envelopes.png", err, n);
}

/* --- the strength map with Table 1 ------------------------------------------------------ */

static int map_chart(drawer *d, char *err, size_t n) {
    const sweep_plan *pl = d->pl;
    static double x[CHART_MAX_SERIES][SWEEP_MAX_POINTS], y[CHART_MAX_SERIES][SWEEP_MAX_POINTS];
    texts t;
    t.n = 0;
    chart_desc c;
    d->g.desc_init(&c);
    c.title = tx(&t, "Strength reached (%s) and Table 1: lunar regolith by depth", d->note);
    c.x.label = "peak friction angle φ (°)";
    c.y.label = "apparent cohesion c (kPa)";
    c.y.from_zero = 1;
    c.legend = CHART_LEGEND_OUTSIDE_RIGHT;
    /* Table 1 of Jiang et al. (2013), ranges */
    static const struct { double c0, c1, p0, p1; const char *label;
    } tab[4] = {{0.44, 0.62, 41, 43, "0-15 cm"},
                {0.74, 1.1, 44, 47, "0-30 cm"},
                {2.4, 3.8, 52, 55, "30-60 cm"},
                {1.3, 1.9, 48, 51, "0-60 cm"}};
    static const unsigned box_colour[4] = {0x7f7f7f, 0x8e6c3a, 0x5b4a8a, 0x3a7f8e};
    for (int b = 0; b < 4; b++)
        c.boxes[b] =
            (chart_box){tab[b].p0, tab[b].p1, tab[b].c0, tab[b].c1, tab[b].label, box_colour[b]};
    c.n_boxes = 4;
    /* Labelled points (mode = points, e.g. the Table 1 search): one series per label;
     * the others: one series per environment. */
    int s = 0;
    char seen[CHART_MAX_SERIES][48];
    int n_seen = 0;
    for (int i = 0; i < pl->n_points && s < CHART_MAX_SERIES; i++) {
        const sweep_point *p = &pl->points[i];
        if (!*p->label || !d->pr[i].ok) continue;
        int k;
        for (k = 0; k < n_seen; k++)
            if (!strcmp(seen[k], p->label)) break;
        if (k < n_seen) continue;
        snprintf(seen[n_seen++], sizeof seen[0], "%s", p->label);
        chart_series *se = &c.series[s];
        d->g.series_init(se);
        int m = 0;
        for (int j = i; j < pl->n_points; j++)
            if (!strcmp(pl->points[j].label, p->label) && d->pr[j].ok) {
                x[s][m] = d->pr[j].env.friction_angle_deg;
                y[s][m] = d->pr[j].env.cohesion / 1e3;
                m++;
            }
        se->label = tx(&t, "%s (%s)", p->label, sweep_env_title(p->env));
        se->x = x[s];
        se->y = y[s];
        se->n = m;
        se->line = 0;
        se->marker = (chart_marker)(CHART_MARKER_CIRCLE + s % 4);
        se->marker_size = 6.0f;
        s++;
    }
    /* The Moon's points by the line they lie on (which parameters reach which depth), the
     * other environments' points one series each, open markers. */
    static const chart_marker fmark[] = {CHART_MARKER_DIAMOND,     CHART_MARKER_CIRCLE,
                                         CHART_MARKER_TRIANGLE,    CHART_MARKER_SQUARE,
                                         CHART_MARKER_OPEN_CIRCLE, CHART_MARKER_CIRCLE};
    for (int k = 0; k < d->sp->n_env && s < CHART_MAX_SERIES; k++) {
        const sweep_env env = d->sp->env[k];
        const int by_factor = env == SWEEP_MOON;
        for (int f = SWEEP_F_CENTRE;
             f <= (by_factor ? SWEEP_F_FULL : SWEEP_F_CENTRE) && s < CHART_MAX_SERIES; f++) {
            int m = 0;
            double lo = INFINITY, hi = -INFINITY;
            for (int i = 0; i < pl->n_points; i++) {
                const sweep_point *p = &pl->points[i];
                if (p->env != env || *p->label || !d->pr[i].ok) continue;
                if (by_factor && (int)p->factor != f) continue;
                x[s][m] = d->pr[i].env.friction_angle_deg;
                y[s][m] = d->pr[i].env.cohesion / 1e3;
                m++;
                const double v = f == SWEEP_F_MU ? p->mu : f == SWEEP_F_BETA ? p->beta
                               : f == SWEEP_F_VOID ? p->void_ratio : p->micro_separation * 1e9;
                lo = fmin(lo, v);
                hi = fmax(hi, v);
            }
            if (!m) continue;
            chart_series *se = &c.series[s];
            d->g.series_init(se);
            if (!by_factor)
                se->label = tx(&t, "%s (%d points)", sweep_env_title(env), m);
            else if (f == SWEEP_F_CENTRE)
                se->label =
                    tx(&t, "Moon, centre: μ %g, β %g, e_{0} %g", pl->mu0, pl->beta0, pl->e0);
            else if (f == SWEEP_F_FULL)
                se->label = tx(&t, "Moon (%d points)", m);
            else if (lo < hi)
                se->label = tx(&t, "Moon, %s = %g to %g",
                               f == SWEEP_F_MU     ? "μ"
                               : f == SWEEP_F_BETA ? "β"
                               : f == SWEEP_F_VOID ? "e_{0}"
                                                   : "D (nm)",
                               lo, hi);
            else
                se->label = tx(&t, "Moon, %s = %g",
                               f == SWEEP_F_MU     ? "μ"
                               : f == SWEEP_F_BETA ? "β"
                               : f == SWEEP_F_VOID ? "e_{0}"
                                                   : "D (nm)",
                               lo);
            se->colour = env_colour[env];
            se->marker = by_factor ? fmark[f] : env == SWEEP_MOON_NO_VDW ? CHART_MARKER_OPEN_SQUARE
                                                                         : CHART_MARKER_OPEN_CIRCLE;
            se->marker_size = by_factor ? 6.0f : 5.0f;
            se->x = x[s];
            se->y = y[s];
            se->n = m;
            se->line = 0;
            s++;
        }
    }
    if (s == 0) return 0;
    c.n_series = s;
    c.note =
        "boxes: Table 1 ranges of real lunar regolith (Jiang et al. 2013, after Mitchell et al.); "
        "markers: one sweep point each";
    chart_figure fig = {NULL, 1, 1, &c};
    return draw(d, &fig, 1100, 620, "strength_map.png", err, n);
}

int app_sweep_charts(const sweep_spec *sp, const sweep_plan *pl, const sweep_test_result *res,
                     const sweep_point_result *pr, const char *dir, char *written, size_t wlen,
                     char *err, size_t n) {
    static drawer d;
    memset(&d, 0, sizeof d);
    written[0] = 0;
    if (gfx_load(&d.g, err, n)) return -1;
    render_config cfg;
    app_plugin_config_defaults(&d.g, &cfg);
    cfg.width = 1200;
    cfg.height = 640;
    cfg.png_level = 9; /* charts are small flat pictures: the smallest files (they are committed) */
    cfg.gl_threads = 1;
    d.ctx = d.g.create(&cfg, err, n);
    if (!d.ctx) return -1;
    d.sp = sp;
    d.pl = pl;
    d.res = res;
    d.pr = pr;
    d.dir = dir;
    d.written = written;
    d.wlen = wlen;
    const bx_config *c0 = &pl->tests[0].cfg;
    double lo = INFINITY, hi = 0;
    for (int k = 0; k < sp->base.n_confining; k++) {
        lo = fmin(lo, sp->base.confining[k]);
        hi = fmax(hi, sp->base.confining[k]);
    }
    snprintf(d.note, sizeof d.note, "%d disks, σ_{3} = %g-%g kPa", c0->particles, lo / 1e3,
             hi / 1e3);
    int rc = 0;
    for (int f = F_MU; f <= F_D && !rc; f++) rc = factor_chart(&d, (factor)f, err, n);
    if (!rc) rc = curves_chart(&d, err, n);
    if (!rc) rc = envelope_chart(&d, err, n);
    if (!rc) rc = map_chart(&d, err, n);
    d.g.destroy(d.ctx);
    return rc;
}
