/* validate_hopper_clog.c - where the hopper's outlet clogs, on Earth, on the Moon without
 * adhesion and on the Moon with it (scenes/validate/hopper_clog.scene), over the outlet width D
 * at five seeds.
 *
 * The physics. A cohesionless bed clogs when an arch of a few grains spans the outlet: that is
 * geometry (D / d, the grains' shape and friction), the same on every world, reached in
 * gravity-scaled time (Zuriguel 2014, Pap. Phys. 6, 060014; the hopper study: 8-12 d for these
 * angular grains). With adhesion two grains in contact are held together by
 *     Fv0 = A B / (6 pi D0^3),  B = beta r,  r = 2 ri rj / (ri + rj)       (docs/model.md)
 * and the ratio of that pull-off to a grain's weight, the Bond number Bo = Fv0 / (m g), sets how
 * wide an arch holds. Jenike's arching criterion for a plane (slot) hopper (Jenike 1964, Univ.
 * Utah Eng. Exp. Stn. Bull. 123; the engineering form in Tardos, "Stresses in bins and
 * hoppers", ERPT 1999) gives the narrowest outlet through which an arch breaks under its own
 * weight, B_min = H(theta) f_c / (rho_b g), f_c the bed's unconfined yield strength and H close
 * to 1 for a plane hopper; in 2D f_c grows as Fv0 / d, so B_min / d grows as Bo.
 *
 * What is run: the shallow silo of the scene (funnel 10 d tall at 45 degrees, 8 cm of fill),
 * each world depositing its own bed under its own gravity and adhesion (settle = each). The
 * adhesion-free worlds alone at D = 8-24 d (where they clog) for 1 s, all three at 32-64 d
 * (where the adhesion's clogging width lies) for 0.5 s; 48 and 64 d again with a fill twice as
 * deep, to see whether the head decides the outcome.
 *
 * Outcome of one world: clogged when its flow through the outlet is zero from some time t_c to
 * the end of the run (at least 0.05 s) and less than half its bed has passed; t_c within the
 * world's window, the run's length on the Moon and the same gravity-scaled time on Earth
 * (0.406 of it).
 * Otherwise it flows (still flowing at the end, or emptied down to what the funnel holds). */
#include <cJSON.h>
#include <math.h>
#include <stdio.h>
#include <string.h>

#include "validate.h"

#define SCENE "scenes/validate/hopper_clog.scene"
#define D_MEAN 3.0e-3                             /* radii uniform in 1-2 mm */
#define R2_MEAN (7.0 / 3.0 * 1e-6)                /* <r^2> of radii uniform in 1-2 mm, m^2 */
#define RHO_S 3100.0
#define M_GRAIN (RHO_S * M_PI * R2_MEAN)          /* kg per m of thickness */
#define RATIO 0.40637                             /* sqrt(1.62 / 9.81) */
#define N_PER_AREA (6000.0 / 0.0975)              /* the gallery bed's lattice density, 1/m^2 */
#define FUNNEL 0.03                               /* the funnel's height (m) */
#define DUR 0.5
/* the Moon preset (src/core/scene_defaults.c) and the material's beta */
#define HAMAKER 4.3e-20
#define D0 10e-9
#define BETA 2.0

enum { P_DD, P_ARMS, P_FILL, P_DUR };
enum { ARM_EARTH, ARM_MOON0, ARM_MOON, N_ARM };
static const char *const arm_env[N_ARM] = {"earth", "moon_no_vdw", "moon"};
static const char *const arm_name[N_ARM] = {"Earth", "Moon without adhesion", "Moon with adhesion"};

/* One run: the outlet dd grain diameters wide, `arms` 2 (the adhesion-free worlds) or 3, the
 * lattice fill `fill` metres above the funnel. */
static int add(val_plan *p, double dd, unsigned seed, int arms, double fill, double dur,
               const char *tag) {
    char label[64];
    snprintf(label, sizeof label, "D%gd%s_s%u", dd, tag, seed);
    val_run *r = val_add(p, SCENE, label, seed, "D/d", dd);
    if (!r) return -1;
    const double h = 0.5 * dd * D_MEAN, S = h + FUNNEL, y0 = 0.08 + FUNNEL, top = y0 + fill;
    const double bin = S + 0.1, g = h + 0.005;
    const double area = 0.5 * (2 * S + 2 * h) * FUNNEL + 2 * S * fill;
    r->param[P_DD] = dd;
    r->param[P_ARMS] = arms;
    r->param[P_FILL] = fill;
    r->param[P_DUR] = dur;
    int rc = 0;
    if (arms == 2) rc |= val_set(r, "scene.compare=earth moon_no_vdw");
    rc |= val_set(r, "bed.polygon=%.5g %.5g %.5g 0.08 %.5g 0.08 %.5g %.5g %.5g %.5g %.5g %.5g", -S,
                  y0, -h, h, S, y0, S, top, -S, top);
    /* the gallery bed's lattice density, less 7 %: the narrow funnel's edges hold fewer sites */
    rc |= val_set(r, "bed.count=%d", (int)lround(0.93 * N_PER_AREA * area));
    rc |= val_set(r, "wall.1.points=%.5g %.5g %.5g %.5g %.5g 0.08", -S, top + 0.05, -S, y0, -h);
    rc |= val_set(r, "wall.2.points=%.5g %.5g %.5g %.5g %.5g 0.08", S, top + 0.05, S, y0, h);
    rc |= val_set(r, "wall.3.from=%.5g 0.08", -g);
    rc |= val_set(r, "wall.3.to=%.5g 0.08", g);
    rc |= val_set(r, "wall.4.points=%.5g 0.05 %.5g 0 %.5g 0 %.5g 0.05", -bin, -bin, bin, bin);
    rc |= val_set(r, "probe.1.from=%.5g 0.07", g);
    rc |= val_set(r, "probe.1.to=%.5g 0.07", -g);
    /* the wide outlets' dense stream lands in the shallow bin in a crowd: 15 % of a radius of
     * overlap there on Earth at 48 d (seed 4) and 64 d (seed 2), against the scene's 0.15, as in
     * the hopper study at 30 d; in the silo, where the outcome is decided, the grains do not
     * meet that fast. The limit is the blow-up detector's, not a physics parameter: the bin
     * lies below the counting line */
    if (dd >= 48) rc |= val_set(r, "run.overlap_limit=0.2");
    rc |= val_set(r, "run.duration=%g", dur);
    return rc ? -1 : 0;
}

static int plan(val_plan *p, int quick, char *err, size_t n) {
    (void)err, (void)n;
    if (quick) return add(p, 24, 1, 3, 0.04, 0.25, "");
    static const double narrow[] = {8, 12, 16, 24}, wide[] = {32, 40, 48, 64};
    for (unsigned s = 1; s <= 5; s++) {
        /* the adhesion-free worlds alone, watched twice as long: an arch at these widths forms
         * after tens to hundreds of grains (0.14-0.44 s in 0.5 s runs), and each run costs a
         * ninth of an adhesion run's */
        for (int i = 0; i < 4; i++)
            if (add(p, narrow[i], s, 2, 0.08, 2 * DUR, "")) return -1;
        for (int i = 0; i < 4; i++)
            if (add(p, wide[i], s, 3, 0.08, DUR, "")) return -1;
    }
    /* twice the fill at the two outlets that bracket the adhesion's clogging width */
    return add(p, 48, 1, 3, 0.16, DUR, "_deep") || add(p, 64, 1, 3, 0.16, DUR, "_deep") ? -1 : 0;
}

/* --- one world's outcome ------------------------------------------------------------------ */

typedef struct {
    int have;       /* the world ran and left its flow */
    double bed;     /* its bed's mass, N m_grain (kg per m) */
    double mass;    /* passed through the outlet by the window's end */
    double frac;    /* mass / bed */
    double t_stop;  /* from then on nothing flows to the end; NaN if it flows at the end */
    int clog;       /* clogged within the window */
} arm_out;

static int particles_of(const val_result *r, const char *env) {
    const cJSON *es = r->summary ? cJSON_GetObjectItem(r->summary, "environments") : NULL;
    const cJSON *e;
    cJSON_ArrayForEach(e, es) {
        const cJSON *nm = cJSON_GetObjectItem(e, "environment"), *np = cJSON_GetObjectItem(e, "particles");
        if (cJSON_IsString(nm) && !strcmp(nm->valuestring, env) && cJSON_IsNumber(np))
            return np->valueint;
    }
    return 0;
}

static void outcome(val_result *r, int arm, double dur, arm_out *a) {
    memset(a, 0, sizeof *a);
    a->t_stop = NAN;
    const double *t, *v;
    const int n = r->ok ? val_run_probe(r, arm_env[arm], "flow", &t, &v) : -1;
    const int np = particles_of(r, arm_env[arm]);
    if (n < 2 || np <= 0) return;
    const double tw = arm == ARM_EARTH ? dur * RATIO : dur;
    a->have = 1;
    a->bed = np * M_GRAIN;
    for (int i = 1; i < n && t[i] <= tw + 1e-9; i++)
        a->mass += 0.5 * (v[i] + v[i - 1]) * (t[i] - t[i - 1]);
    a->frac = a->mass / a->bed;
    int last = n - 1;
    while (last >= 0 && v[last] == 0.0) last--;
    if (last < n - 1 && t[n - 1] - t[last + 1] >= 0.05) a->t_stop = t[last + 1];
    a->clog = isfinite(a->t_stop) && a->t_stop <= tw && a->frac < 0.5;
}

/* --- the grid of outcomes ------------------------------------------------------------------ */

#define MAX_D 10
#define MAX_S 6
#define MAX_DEEP 2

typedef struct {
    double dd[MAX_D];
    int n_d;
    unsigned seed[MAX_S];
    int n_s;
    arm_out a[N_ARM][MAX_D][MAX_S];
    const val_run *run[MAX_D][MAX_S];
    arm_out deep[MAX_DEEP][N_ARM]; /* the deep fill's runs */
    const val_run *deep_run[MAX_DEEP];
    int n_deep;
    double fill;            /* the grid's fill (m) */
    double dur[MAX_D];      /* the run's length at each outlet (s): the Moon's window */
} clog_data;

static int slot_d(clog_data *h, double x) {
    for (int i = 0; i < h->n_d; i++)
        if (h->dd[i] == x) return i;
    if (h->n_d == MAX_D) return -1;
    int i = h->n_d++;
    while (i > 0 && h->dd[i - 1] > x) h->dd[i] = h->dd[i - 1], i--; /* sorted */
    h->dd[i] = x;
    return i;
}

static int slot_s(clog_data *h, unsigned s) {
    for (int i = 0; i < h->n_s; i++)
        if (h->seed[i] == s) return i;
    if (h->n_s == MAX_S) return -1;
    h->seed[h->n_s] = s;
    return h->n_s++;
}

static void collect(const val_plan *p, val_result *res, clog_data *h) {
    memset(h, 0, sizeof *h);
    for (int i = 0; i < p->n; i++)
        if (p->runs[i].param[P_FILL] < 0.1) slot_d(h, p->runs[i].param[P_DD]);
    for (int i = 0; i < p->n; i++) {
        const val_run *r = &p->runs[i];
        const int arms = (int)r->param[P_ARMS];
        if (r->param[P_FILL] >= 0.1) { /* a deep fill */
            if (h->n_deep == MAX_DEEP) continue;
            const int j = h->n_deep++;
            h->deep_run[j] = r;
            for (int k = 0; k < arms; k++) outcome(&res[i], k, r->param[P_DUR], &h->deep[j][k]);
            continue;
        }
        const int a = slot_d(h, r->param[P_DD]), s = slot_s(h, r->seed);
        if (a < 0 || s < 0) continue;
        h->run[a][s] = r;
        h->fill = r->param[P_FILL];
        h->dur[a] = r->param[P_DUR];
        for (int k = 0; k < arms; k++) outcome(&res[i], k, r->param[P_DUR], &h->a[k][a][s]);
    }
}

/* The bracket of one arm at one seed: the widest outlet that clogged (0: none) and the narrowest
 * wider one that flowed (INFINITY: none). */
static void bracket(const clog_data *h, int arm, int s, double *wc, double *wf) {
    *wc = 0;
    *wf = INFINITY;
    for (int a = 0; a < h->n_d; a++)
        if (h->a[arm][a][s].have && h->a[arm][a][s].clog) *wc = h->dd[a];
    for (int a = h->n_d - 1; a >= 0; a--)
        if (h->a[arm][a][s].have && !h->a[arm][a][s].clog && h->dd[a] > *wc) *wf = h->dd[a];
}

/* The clogging width of a bracket: its midpoint when both ends were run, NaN otherwise. */
static double width_of(double wc, double wf) {
    return wc > 0 && isfinite(wf) ? 0.5 * (wc + wf) : NAN;
}

/* Fv0 of two grains of radius r (B = beta 2 r r / (r + r) = beta r) and the Bond number
 * Fv0 / (m g) with m = rho pi r2 (r2: the grain's r^2, or the bed's mean <r^2>). */
static double bond(double r, double r2, double g, double *fv0) {
    *fv0 = HAMAKER * BETA * r / (6.0 * M_PI * D0 * D0 * D0);
    return *fv0 / (RHO_S * M_PI * r2 * g);
}

/* --- checks ---------------------------------------------------------------------------------- */

/* Per seed: the Moon with adhesion still clogs at an outlet where the adhesion-free Moon
 * flows. */
static void seed_checks(val_out *o, const clog_data *h, double bo, int *pass, int *run) {
    for (int s = 0; s < h->n_s; s++) {
        const val_run *r0 = NULL;
        for (int a = 0; a < h->n_d && !r0; a++) r0 = h->run[a][s];
        if (!r0) continue;
        val_run sr = *r0; /* the check belongs to the seed, not to one outlet */
        sr.var[0] = 0;
        char where[80];
        snprintf(where, sizeof where, "seed %u", h->seed[s]);
        double wc[N_ARM], wf[N_ARM];
        for (int k = 0; k < N_ARM; k++) bracket(h, k, s, &wc[k], &wf[k]);
        const char *name = "Moon with adhesion clogs where the adhesion-free Moon flows";
        if (!(wc[ARM_MOON] > 0) || !isfinite(wf[ARM_MOON0]))
            val_check_missing(o, &sr, where, name,
                              "an arm has no clogged (with adhesion) or no flowing (without) outlet");
        else
            *pass += val_check_range(
                o, &sr, where, name, wc[ARM_MOON], wf[ARM_MOON0], 1000, /* no upper bound */
                val_text(o, "cohesion, Bond number Fv0 / (m g) = %.0f: an arch of bound grains holds "
                            "over a wider span (Jenike: B_min / d grows with Bo); the widest clogged "
                            "outlet with adhesion at least the narrowest flowing one without", bo));
        (*run)++;
    }
}

/* Over the seeds: the two adhesion-free worlds clog at the same width (geometry). Each seed's
 * width is its bracket's midpoint; clogging is a matter of chance near that width (an arch forms
 * or not, Zuriguel 2014: there is no sharp critical width), so the seeds scatter. */
static int geometry_check(val_out *o, const clog_data *h, int *run) {
    double mean[2], se[2], half[2];
    int m[2];
    for (int w = 0; w < 2; w++) {
        const int k = w ? ARM_MOON0 : ARM_EARTH;
        double v[MAX_S], sd, hb = 0;
        m[w] = 0;
        for (int s = 0; s < h->n_s; s++) {
            double wc, wf;
            bracket(h, k, s, &wc, &wf);
            const double x = width_of(wc, wf);
            if (isfinite(x)) v[m[w]] = x, hb += 0.5 * (wf - wc), m[w]++;
        }
        val_mean_sd(v, m[w], &mean[w], &sd);
        se[w] = m[w] > 1 ? sd / sqrt(m[w]) : NAN;
        half[w] = m[w] ? hb / m[w] : NAN;
    }
    if (h->n_s < 2) return 0; /* one seed has no scatter to compare with */
    (*run)++;
    const val_run over = val_over_seeds("", NAN);
    const char *name = "cohesionless clogging width, Moon over Earth (geometry): seeds' means";
    const char *where = val_text(o, "means of %d (Moon) and %d (Earth) seeds", m[1], m[0]);
    if (m[0] < 2 || m[1] < 2) {
        val_check_missing(o, &over, where, name,
                          "fewer than two seeds bracketed a clogging width on a world");
        return 0;
    }
    return val_check_tol(o, &over, where, name, mean[1], mean[0],
                         2.0 * sqrt(se[0] * se[0] + se[1] * se[1]) + 0.5 * (half[0] + half[1]),
                         "a cohesionless arch is geometry (D / d), independent of g and reached in "
                         "gravity-scaled time; +- 2 standard errors of the seeds' scatter and the "
                         "grid's half-step (each seed's width is its bracket's midpoint)");
}

/* The deep fills: the same outcome as the shallow fill at their outlet and seed, on every world;
 * the Moon's outcomes with adhesion into a line for the summary. */
static int deep_checks(val_out *o, const clog_data *h, int *run, char *line, size_t n) {
    int pass = 0;
    size_t u = 0;
    line[0] = 0;
    for (int j = 0; j < h->n_deep; j++) {
        const val_run *r = h->deep_run[j];
        const double dd = r->param[P_DD];
        int a = 0, s = 0;
        while (a < h->n_d && h->dd[a] != dd) a++;
        while (s < h->n_s && h->seed[s] != r->seed) s++;
        if (a == h->n_d || s == h->n_s) continue;
        for (int k = 0; k < N_ARM; k++) {
            const arm_out *d = &h->deep[j][k], *f = &h->a[k][a][s];
            char where[120];
            snprintf(where, sizeof where, "%s, D = %g d, seed %u, fill 16 cm against 8 cm",
                     arm_name[k], dd, r->seed);
            const char *name = "clogged (1) or flowing (0): twice the fill gives the same outcome";
            (*run)++;
            if (!d->have || !f->have) {
                val_check_missing(o, r, where, name, "a run failed (see its log.txt)");
                continue;
            }
            pass += val_check_tol(o, r, where, name, d->clog, f->clog, 0,
                                  "the shallow silo's premise: an arch forms at the outlet and the "
                                  "head above it does not decide it (Beverloo; Janssen); one outlet, "
                                  "one seed: near the clogging width chance alone can flip it");
            if (k == ARM_MOON && u < n)
                u += (size_t)snprintf(line + u, n - u, "%s%g d %s, %s with 8 cm", u ? "; " : "", dd,
                                      d->clog ? "clogs" : "flows", f->clog ? "clogs" : "flows");
        }
    }
    return pass;
}

/* --- chart ----------------------------------------------------------------------------------- */

static const unsigned arm_colour[N_ARM] = {0x1f5fa8, 0xe08a1e, 0xc0392b};
static const chart_marker arm_marker[N_ARM] = {CHART_MARKER_CIRCLE, CHART_MARKER_OPEN_SQUARE,
                                               CHART_MARKER_DIAMOND};

static void chart(val_out *o, const clog_data *h, const double *width) {
    val_chart_title(o, val_text(o, "Hopper clogging over the outlet width D (shallow silo, %d seed%s)",
                                h->n_s, h->n_s == 1 ? "" : "s"));
    chart_desc *c = val_chart(o), *q = val_chart(o);
    if (!c || !q) return;
    c->title = "the bed through the outlet in the world's window";
    /* the windows, one group of outlets per run length */
    char note[200] = "the Moon's window:";
    size_t u = strlen(note);
    for (int a = 0; a < h->n_d && u < sizeof note; a++) {
        int b = a;
        while (b + 1 < h->n_d && h->dur[b + 1] == h->dur[a]) b++;
        u += (size_t)snprintf(note + u, sizeof note - u, "%s %g s at %g-%g d", a ? "," : "",
                              h->dur[a], h->dd[a], h->dd[b]);
        a = b;
    }
    if (u < sizeof note) snprintf(note + u, sizeof note - u, "; the Earth's 0.406 of it");
    c->note = val_text(o, "%s", note);
    c->x.label = "outlet width D / d";
    c->y.label = "fraction of the bed through the outlet";
    c->x.fixed = 1, c->x.min = 0, c->x.max = 70;
    c->y.fixed = 1, c->y.min = 0, c->y.max = 1.05;
    c->legend = CHART_LEGEND_ABOVE;
    q->title = "outlets that clogged, of the seeds";
    q->x.label = "outlet width D / d";
    q->y.label = "fraction of seeds clogged";
    q->x.fixed = 1, q->x.min = 0, q->x.max = 70;
    q->y.fixed = 1, q->y.min = -0.05, q->y.max = 1.05;
    q->legend = CHART_LEGEND_ABOVE;
    const int m = h->n_d * h->n_s;
    for (int k = 0; k < N_ARM; k++) {
        double *x = val_array(o, m), *y = val_array(o, m), *px = val_array(o, h->n_d),
               *py = val_array(o, h->n_d);
        if (!x || !y || !px || !py) return;
        int j = 0, jp = 0;
        for (int a = 0; a < h->n_d; a++) {
            int ran = 0, clogged = 0;
            for (int s = 0; s < h->n_s; s++) {
                const arm_out *w = &h->a[k][a][s];
                if (!w->have) continue;
                /* the seeds and worlds side by side, 0.5 d apart */
                x[j] = h->dd[a] + 0.5 * (s - 0.5 * (h->n_s - 1)) + 0.25 * (k - 1);
                y[j++] = fmin(w->frac, 1.0);
                ran++, clogged += w->clog;
            }
            if (ran) px[jp] = h->dd[a], py[jp++] = (double)clogged / ran;
        }
        c->series[k] = (chart_series){.label = arm_name[k], .colour = arm_colour[k], .n = j, .x = x,
                                      .y = y, .line = 0, .marker = arm_marker[k], .marker_size = 6};
        q->series[k] = (chart_series){.label = arm_name[k], .colour = arm_colour[k], .n = jp,
                                      .x = px, .y = py, .line = 1, .marker = arm_marker[k],
                                      .marker_size = 6};
        if (isfinite(width[k]))
            q->refs[q->n_refs++] = (chart_ref){
                .vertical = 1, .value = width[k], .colour = arm_colour[k],
                .label = val_text(o, "%s: %.0f d", k == ARM_EARTH ? "Earth" : k == ARM_MOON0 ? "no adh." : "adhesion", width[k])};
    }
    c->n_series = q->n_series = N_ARM;
    c->refs[0] = (chart_ref){.value = 0.5, .label = "half the bed", .colour = 0x777777};
    c->n_refs = 1;
}

/* --- the law --------------------------------------------------------------------------------- */

static void csv_rows(val_out *o, const clog_data *h) {
    val_csv(o, "D_over_d,seed,fill_m,world,bed_kg_m,passed_kg_m,fraction_passed,t_stop_s,clogged");
    for (int a = 0; a < h->n_d; a++)
        for (int s = 0; s < h->n_s; s++)
            for (int k = 0; k < N_ARM; k++) {
                const arm_out *u = &h->a[k][a][s];
                if (u->have)
                    val_csv(o, "%g,%u,%g,%s,%.4g,%.4g,%.3f,%.3g,%d", h->dd[a], h->seed[s],
                            h->fill, arm_env[k], u->bed, u->mass, u->frac, u->t_stop, u->clog);
            }
    for (int j = 0; j < h->n_deep; j++)
        for (int k = 0; k < N_ARM; k++) {
            const arm_out *u = &h->deep[j][k];
            const val_run *r = h->deep_run[j];
            if (u->have)
                val_csv(o, "%g,%u,%g,%s,%.4g,%.4g,%.3f,%.3g,%d", r->param[P_DD], r->seed,
                        r->param[P_FILL], arm_env[k], u->bed, u->mass, u->frac, u->t_stop, u->clog);
        }
}

/* Per arm and seed the bracket, and per arm the seeds' mean and spread of the clogging width
 * (width[k], NaN when no seed bracketed it); a line for the robustness text. */
static void widths(val_out *o, const clog_data *h, double *width, char *line, size_t n) {
    val_csv(o, "%s", "");
    val_csv(o, "world,seed,widest_clogged_d,narrowest_flowing_d,clogging_width_d");
    size_t u = 0;
    line[0] = 0;
    for (int k = 0; k < N_ARM; k++) {
        double v[MAX_S], sd, lo = INFINITY, hi = 0;
        int m = 0;
        for (int s = 0; s < h->n_s; s++) {
            double wc, wf;
            bracket(h, k, s, &wc, &wf);
            const double w = width_of(wc, wf);
            val_csv(o, "%s,%u,%g,%g,%g", arm_env[k], h->seed[s], wc, wf, w);
            if (isfinite(w)) v[m++] = w, lo = fmin(lo, wc), hi = fmax(hi, wf);
        }
        width[k] = NAN;
        const int used = val_mean_sd(v, m, &width[k], &sd);
        val_csv(o, "%s,mean,,,%.4g", arm_env[k], width[k]);
        if (u >= n) continue;
        if (used > 0) {
            u += (size_t)snprintf(line + u, n - u, "%s%s %.0f", u ? "; " : "", arm_name[k], width[k]);
            if (used > 1 && u < n) u += (size_t)snprintf(line + u, n - u, " +- %.0f", sd);
            if (u < n)
                u += (size_t)snprintf(line + u, n - u, " d (%d/%d seeds, %.0f-%.0f)", used, h->n_s,
                                      lo, hi);
            continue;
        }
        /* no bracket: it clogged at every outlet run, or flowed at every one */
        double dmin = INFINITY, dmax = 0;
        int clogged = 0, ran = 0;
        for (int a = 0; a < h->n_d; a++)
            for (int s = 0; s < h->n_s; s++)
                if (h->a[k][a][s].have) {
                    dmin = fmin(dmin, h->dd[a]), dmax = fmax(dmax, h->dd[a]);
                    clogged += h->a[k][a][s].clog, ran++;
                }
        if (!ran)
            u += (size_t)snprintf(line + u, n - u, "%s%s not run", u ? "; " : "", arm_name[k]);
        else
            u += (size_t)snprintf(line + u, n - u, "%s%s %s at every outlet run (%.0f-%.0f d)",
                                  u ? "; " : "", arm_name[k], clogged == ran ? "clogs" : clogged ? "not bracketed" : "flows",
                                  dmin, dmax);
    }
}

static int law(const val_plan *p, val_result *res, val_out *o, char *err, size_t n) {
    (void)err, (void)n;
    static clog_data h;
    collect(p, res, &h);
    double fv0, fv_s, fv_l;
    const double bo = bond(1.5e-3, R2_MEAN, 1.62, &fv0), bo_s = bond(1e-3, 1e-6, 1.62, &fv_s),
                 bo_l = bond(2e-3, 4e-6, 1.62, &fv_l);
    csv_rows(o, &h);
    double width[N_ARM];
    char line[600];
    widths(o, &h, width, line, sizeof line);
    val_csv(o, "%s", "");
    val_csv(o, "quantity,value");
    val_csv(o, "Fv0 mean pair (N/m),%.4g", fv0);
    val_csv(o, "Bond number Fv0/(m g) mean grain Moon,%.4g", bo);
    val_csv(o, "Bond number smallest pair,%.4g", bo_s);
    val_csv(o, "Bond number largest pair,%.4g", bo_l);
    int pc = 0, nc = 0, ng = 0, nd = 0;
    seed_checks(o, &h, bo, &pc, &nc);
    const int pg = geometry_check(o, &h, &ng);
    char deep[200];
    const int pd = deep_checks(o, &h, &nd, deep, sizeof deep);
    val_robust(o, "clogging width %s; Bo = %.0f (Fv0 = %.1f N/m); adhesion clogs where the "
                  "Moon without it flows: %d of %d seeds; Earth = Moon without adhesion: %d of %d; "
                  "twice the fill, same outcome: %d of %d (adhesion, seed 1: %s)",
               line, bo, fv0, pc, nc, pg, ng, pd, nd, deep[0] ? deep : "not run");
    chart(o, &h, width);
    return 0;
}

const val_study val_study_hopper_clog = {
    "hopper_clog", "hopper",
    "hopper clogging over D = 8-64 d: Earth, the Moon without and with adhesion (Bond number)",
    plan, law};
