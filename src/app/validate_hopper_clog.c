/* validate_hopper_clog.c - where the hopper's outlet clogs, on Earth, on the Moon without
 * adhesion and on the Moon with it (scenes/validate/hopper_clog.scene), over the outlet width D
 * at three seeds.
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
 * each world depositing its own bed under its own gravity and adhesion (settle = each), 0.5 s.
 * The adhesion-free worlds at D = 8, 12, 16 d (where they clog), all three at 24-64 d (where
 * the adhesion's clogging width lies); one run at 48 d with a fill twice as deep, to see that
 * the head does not decide the outcome.
 *
 * Outcome of one world: clogged when its flow through the outlet is zero from some time t_c to
 * the end of the run (at least 0.05 s) and less than half its bed has passed; t_c within the
 * world's window, 0.5 s on the Moon and the same gravity-scaled time on Earth (0.5 x 0.406 s).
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

enum { P_DD, P_ARMS, P_FILL };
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
    rc |= val_set(r, "run.duration=%g", dur);
    return rc ? -1 : 0;
}

static int plan(val_plan *p, int quick, char *err, size_t n) {
    (void)err, (void)n;
    if (quick) return add(p, 24, 1, 3, 0.04, 0.25, "");
    static const double narrow[] = {8, 12, 16}, wide[] = {24, 32, 40, 48, 64};
    for (unsigned s = 1; s <= 3; s++) {
        for (int i = 0; i < 3; i++)
            if (add(p, narrow[i], s, 2, 0.08, DUR, "")) return -1;
        for (int i = 0; i < 5; i++)
            if (add(p, wide[i], s, 3, 0.08, DUR, "")) return -1;
    }
    return add(p, 48, 1, 3, 0.16, DUR, "_deep");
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
#define MAX_S 4

typedef struct {
    double dd[MAX_D];
    int n_d;
    unsigned seed[MAX_S];
    int n_s;
    arm_out a[N_ARM][MAX_D][MAX_S];
    const val_run *run[MAX_D][MAX_S];
    arm_out deep[N_ARM];    /* the deep fill's run */
    const val_run *deep_run;
    double deep_dd;
    double fill;            /* the grid's fill (m) */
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
        if (r->param[P_FILL] >= 0.1) { /* the deep fill */
            h->deep_run = r;
            h->deep_dd = r->param[P_DD];
            for (int k = 0; k < arms; k++) outcome(&res[i], k, DUR, &h->deep[k]);
            continue;
        }
        const int a = slot_d(h, r->param[P_DD]), s = slot_s(h, r->seed);
        if (a < 0 || s < 0) continue;
        h->run[a][s] = r;
        h->fill = r->param[P_FILL];
        const double dur = p->quick ? 0.25 : DUR;
        for (int k = 0; k < arms; k++) outcome(&res[i], k, dur, &h->a[k][a][s]);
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

/* Per seed: the Moon with adhesion still clogs at an outlet where the adhesion-free Moon flows;
 * and the two adhesion-free worlds clog at the same width (geometry), each known to its
 * bracket. */
static void seed_checks(val_out *o, const clog_data *h, double bo, int quick, int *pass, int *run,
                        int *pass_g, int *run_g) {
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
                o, &sr, where, name, wc[ARM_MOON], wf[ARM_MOON0], 1e9,
                val_text(o, "cohesion, Bond number Fv0 / (m g) = %.0f: an arch of bound grains holds "
                            "over a wider span (Jenike: B_min / d grows with Bo); the widest clogged "
                            "outlet with adhesion at least the narrowest flowing one without", bo));
        (*run)++;
        if (quick) continue; /* one outlet cannot bracket a width */
        const char *gname = "cohesionless clogging width, Moon over Earth (geometry)";
        const double we = width_of(wc[ARM_EARTH], wf[ARM_EARTH]),
                     wm = width_of(wc[ARM_MOON0], wf[ARM_MOON0]);
        if (!isfinite(we) || !isfinite(wm))
            val_check_missing(o, &sr, where, gname,
                              "an adhesion-free world did not both clog and flow on the grid");
        else
            *pass_g += val_check_tol(
                o, &sr, where, gname, wm, we,
                0.5 * (wf[ARM_EARTH] - wc[ARM_EARTH]) + 0.5 * (wf[ARM_MOON0] - wc[ARM_MOON0]),
                "a cohesionless arch is geometry (D / d), independent of g and reached in "
                "gravity-scaled time; each width is the midpoint of its bracket, +- the two "
                "brackets' half-widths (the grid's resolution)");
        (*run_g)++;
    }
}

/* The deep fill: the same outcome as the shallow fill at its outlet and seed, on every world. */
static int deep_check(val_out *o, const clog_data *h, int *run) {
    if (!h->deep_run) return 0;
    int a = 0, s = 0;
    while (a < h->n_d && h->dd[a] != h->deep_dd) a++;
    while (s < h->n_s && h->seed[s] != h->deep_run->seed) s++;
    if (a == h->n_d || s == h->n_s) return 0;
    int pass = 0;
    for (int k = 0; k < N_ARM; k++) {
        const arm_out *d = &h->deep[k], *f = &h->a[k][a][s];
        char where[120];
        snprintf(where, sizeof where, "%s, D = %g d, seed %u, fill 16 cm against 8 cm", arm_name[k],
                 h->deep_dd, h->deep_run->seed);
        const char *name = "clogged (1) or flowing (0): twice the fill gives the same outcome";
        (*run)++;
        if (!d->have || !f->have) {
            val_check_missing(o, h->deep_run, where, name, "a run failed (see its log.txt)");
            continue;
        }
        pass += val_check_tol(o, h->deep_run, where, name, d->clog, f->clog, 0,
                              "the shallow silo's premise: an arch forms at the outlet and the "
                              "head above it does not decide it (Beverloo; Janssen); one outlet, "
                              "one seed: near the clogging width chance alone can flip it");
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
    c->title = "the bed discharged in the window (0.5 s Moon, 0.2 s Earth)";
    c->x.label = "outlet width D / d";
    c->y.label = "fraction of the bed through the outlet";
    c->x.log = 1;
    c->y.fixed = 1, c->y.min = 0, c->y.max = 1.05;
    c->legend = CHART_LEGEND_ABOVE;
    q->title = "outlets that clogged, of the seeds";
    q->x.label = "outlet width D / d";
    q->y.label = "fraction of seeds clogged";
    q->x.log = 1;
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
                const arm_out *u = &h->a[k][a][s];
                if (!u->have) continue;
                /* the seeds side by side: 3 % of D apart on the log axis */
                x[j] = h->dd[a] * (1.0 + 0.03 * (s - 0.5 * (h->n_s - 1)) + 0.012 * (k - 1));
                y[j++] = fmin(u->frac, 1.0);
                ran++, clogged += u->clog;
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
    for (int k = 0; h->deep_run && k < N_ARM; k++) {
        const arm_out *u = &h->deep[k];
        if (u->have)
            val_csv(o, "%g,%u,%g,%s,%.4g,%.4g,%.3f,%.3g,%d", h->deep_dd, h->deep_run->seed,
                    h->deep_run->param[P_FILL], arm_env[k], u->bed, u->mass, u->frac, u->t_stop, u->clog);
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
                u += (size_t)snprintf(line + u, n - u, " d (%d of %d seeds bracketed, %.0f-%.0f d)",
                                      used, h->n_s, lo, hi);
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
    int pc = 0, nc = 0, pg = 0, ng = 0, nd = 0;
    seed_checks(o, &h, bo, p->quick, &pc, &nc, &pg, &ng);
    const int pd = deep_check(o, &h, &nd);
    val_robust(o, "clogging width: %s; Bo = %.0f (Fv0 = %.1f N/m); adhesion clogs where the "
                  "adhesion-free Moon flows at %d of %d seeds; Earth and Moon without adhesion "
                  "agree at %d of %d; twice the fill, same outcome %d of %d",
               line, bo, fv0, pc, nc, pg, ng, pd, nd);
    chart(o, &h, width);
    return 0;
}

const val_study val_study_hopper_clog = {
    "hopper_clog", "hopper",
    "hopper clogging over D = 8-64 d: Earth, the Moon without and with adhesion (Bond number)",
    plan, law};
