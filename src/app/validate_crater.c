/* validate_crater.c - the crater card's law over its range: gravity-regime pi-scaling
 * (Holsapple 1993; Housen, Schmidt and Holsapple 1983), fitted on Earth over impact speeds and
 * projectile sizes, then used to predict the Moon's crater.
 *
 * The law. In the gravity regime (the bed's weight, not its strength, stops the excavation) a
 * crater's size depends on the impactor through one coupling parameter C = a U^mu (a its
 * radius, U its speed; Holsapple and Schmidt 1987) and on g. In 2D the impactor is a cylinder
 * of radius a, per unit length, and dimensional analysis of R = f(a U^mu, g) gives, as in 3D,
 *     R / a = K (g a / U^2)^(-b),   b = mu / (2 + mu),
 * the same for the depth. What 2D changes is mu's range: momentum scaling (C^2 ~ a^2 U, the
 * momentum per length) is mu = 1/2, energy scaling (a^2 U^2) mu = 1, so b runs from 1/5 to 1/3
 * (in 3D from 1/7 to 1/4: mu = 1/3 to 2/3; dry sand's mu = 0.41, b = 0.17). The study fits
 * ln(R/a) against ln(pi_2), pi_2 = g a / U^2, over the Earth's runs, checks that the fitted b
 * lies in the 2D range, and predicts each Moon run (R ~ g^(-b) at the same U and a): the
 * Moon's pi_2 is 1.62/9.81 of the Earth's, outside the fitted range, so this is a
 * prediction. Its tolerance is two standard deviations of a new observation about the fitted
 * line (the residual scatter of the Earth's seeds and geometries, and the fit's own
 * uncertainty extrapolated to the Moon's pi_2). The ejecta curtain's reach scales as the
 * crater in the gravity regime (a grain leaves at sqrt(g R) f(x / R) and lands v^2 / g ~ R
 * away), so the curtain's Moon/Earth ratio is predicted as (9.81/1.62)^b as well.
 *
 * Radius and depth come from the card's own probes: crater_width / 2 (the depression around
 * the deepest point, where the surface dropped by more than a mean grain diameter, 5 mm
 * bins) and crater_depth (the deepest drop, under the projectile, which stays in its crater).
 * The card runs without van der Waals (gravity alone); a third arm runs both worlds with the
 * lunar adhesion at U = 4 m/s (five seeds): cohesion is a strength term (Y / (rho g a) against
 * U^2 / (g a)), so it is checked against the same gravity-regime prediction, to say whether it
 * moves the crater away from it. */
#include <math.h>
#include <stdio.h>
#include <string.h>

#include "validate.h"

#define SCENE "scenes/gallery/crater.scene"
#define G_E   9.81
#define G_M   1.62
#define B_MIN 0.2       /* 2D momentum scaling, mu = 1/2 */
#define B_MAX (1.0 / 3) /* 2D energy scaling, mu = 1 */

enum { P_U, P_A, P_VDW };

static int add(val_plan *p, double U, double a, int vdw, unsigned seed, int quick) {
    char label[64];
    snprintf(label, sizeof label, "U%g_a%g%s_s%u", U, a * 1e3, vdw ? "_vdw" : "", seed);
    val_run *r = val_add(p, SCENE, label, seed, "U (m/s)", U);
    if (!r) return -1;
    r->param[P_U] = U, r->param[P_A] = a, r->param[P_VDW] = vdw;
    int rc = val_set(r, "body.1.velocity=0 %g", -U);
    if (a != 0.012) rc |= val_set(r, "body.1.radius=%g", a);
    if (vdw) rc |= val_set(r, "environment.vdw=on");
    if (quick) { /* the card's [snapshot] bed, 2 cm deep, and a short run */
        rc |= val_set(r, "bed.count=250");
        rc |= val_set(r, "bed.settle_time=0.3");
        rc |= val_set(r, "run.duration=0.3");
    }
    return rc;
}

static int plan(val_plan *p, int quick, char *err, size_t n) {
    (void)err, (void)n;
    static const unsigned seeds[] = {11, 12, 13, 14, 15};
    const int ns = quick ? 1 : 5;
    if (quick) return add(p, 1, 0.012, 0, 11, 1) || add(p, 2, 0.012, 0, 11, 1);
    static const double U[] = {2, 3, 4};
    for (int s = 0; s < ns; s++) {
        for (int i = 0; i < 3; i++)
            if (add(p, U[i], 0.012, 0, seeds[s], 0)) return -1;
        if (add(p, 3, 0.008, 0, seeds[s], 0)) return -1; /* a second projectile size */
    }
    /* adhesion binds the step (3 Fv0 / D, dem_timestep.c): each run costs 1.6 of the others
     * (36 against 23 CPU-seconds, `make validate`'s cost.csv); the same five seeds */
    for (int s = 0; s < ns; s++)
        if (add(p, 4, 0.012, 1, seeds[s], 0)) return -1;
    return 0;
}

/* One run's two worlds. */
typedef struct {
    double U, a, pi_e, pi_m;
    double R_e, R_m, d_e, d_m, c_e, c_m;
    int vdw, ok;
    unsigned seed;
} crater_row;

static void measure(val_result *r, crater_row *c) {
    const val_run *run = r->run;
    c->U = run->param[P_U], c->a = run->param[P_A], c->vdw = (int)run->param[P_VDW];
    c->seed = run->seed;
    c->pi_e = G_E * c->a / (c->U * c->U), c->pi_m = G_M * c->a / (c->U * c->U);
    c->ok = r->ok;
    c->R_e = c->R_m = c->d_e = c->d_m = c->c_e = c->c_m = NAN;
    if (!r->ok) return;
    c->R_e = 0.5 * val_run_probe_last(r, "earth", "crater_width");
    c->R_m = 0.5 * val_run_probe_last(r, "moon", "crater_width");
    c->d_e = val_run_probe_last(r, "earth", "crater_depth");
    c->d_m = val_run_probe_last(r, "moon", "crater_depth");
    c->c_e = val_run_probe_last(r, "earth", "curtain");
    c->c_m = val_run_probe_last(r, "moon", "curtain");
}

/* ln(y/a) = lnK - b ln(pi_2) by least squares over the Earth's runs without adhesion, with
 * what a prediction at another pi_2 needs: the residual variance s2, the points' mean x and
 * their spread Sxx, and b's standard error. */
typedef struct {
    double lnK, b, se_b, s2, xm, sxx;
    int n;
} pi_fit;

static int fit(const crater_row *c, int n, int depth, pi_fit *f) {
    double x[256], y[256];
    int m = 0;
    for (int i = 0; i < n && m < 256; i++) {
        const double v = depth ? c[i].d_e : c[i].R_e;
        if (c[i].vdw || !c[i].ok || !(v > 0)) continue;
        x[m] = log(c[i].pi_e), y[m] = log(v / c[i].a), m++;
    }
    f->n = m;
    f->lnK = f->b = f->se_b = f->s2 = f->xm = f->sxx = NAN;
    if (m < 2) return -1;
    double a0, slope;
    val_fit_line(x, y, m, &a0, &slope, NULL);
    f->lnK = a0, f->b = -slope;
    double sx = 0, ss = 0, sxx = 0;
    for (int i = 0; i < m; i++) sx += x[i];
    f->xm = sx / m;
    for (int i = 0; i < m; i++) {
        const double e = y[i] - (a0 + slope * x[i]);
        ss += e * e;
        sxx += (x[i] - f->xm) * (x[i] - f->xm);
    }
    f->s2 = m > 2 ? ss / (m - 2) : NAN, f->sxx = sxx; /* two points: no scatter to tell */
    f->se_b = sxx > 0 ? sqrt(f->s2 / sxx) : NAN;
    return 0;
}

/* The fit's prediction of y (not ln) at pi_2, and the standard deviation in ln of a new
 * observation there: s^2 (1 + 1/n + (x - xm)^2 / Sxx). */
static double predict(const pi_fit *f, double a, double pi2, double *sd_ln) {
    const double x = log(pi2);
    *sd_ln = sqrt(f->s2 * (1.0 + 1.0 / f->n + (x - f->xm) * (x - f->xm) / f->sxx));
    return a * exp(f->lnK - f->b * x);
}

/* A Moon run's measured value against the prediction, within two standard deviations. */
static int check_pred(val_out *o, const val_run *run, const char *where, const char *name,
                      double measured, const pi_fit *f, double a, double pi2, const char *what) {
    double sd;
    const double pred = predict(f, a, pi2, &sd);
    return val_check_range(
        o, run, where, name, measured, pred * exp(-2 * sd), pred * exp(2 * sd),
        val_text(o,
                 "pi-scaling %s/a = K pi_2^-b, b = %.3f fitted on %d Earth runs, at the Moon's "
                 "pi_2 = %.3g; range 2 sd of a new run (seeds' scatter, fit's error): "
                 "+-%.0f %%",
                 what, f->b, f->n, pi2, 100 * (exp(2 * sd) - 1)));
}

/* A run's checks: the Moon's radius, depth and curtain against the prediction; pass[k] is
 * incremented for each that passes. */
static void run_checks(val_out *o, const val_run *run, const crater_row *c, const pi_fit *fr,
                       const pi_fit *fd, int pass[3]) {
    char where[120];
    snprintf(where, sizeof where, "U = %g m/s, a = %g mm%s, seed %u", c->U, c->a * 1e3,
             c->vdw ? ", with adhesion" : "", c->seed);
    static const char *const names[2][3] = {
        {"Moon's crater radius, predicted from the Earth's fit",
         "Moon's crater depth, predicted from the Earth's fit",
         "curtain Moon over Earth, predicted (9.81/1.62)^b"},
        {"Moon with adhesion: crater radius against the gravity-regime prediction",
         "Moon with adhesion: crater depth against the gravity-regime prediction",
         "Moon with adhesion: curtain over Earth's, against (9.81/1.62)^b"}};
    const char *const *nm = names[c->vdw];
    if (!c->ok || fr->n < 2 || fd->n < 2) {
        for (int k = 0; k < 3; k++)
            val_check_missing(o, run, where, nm[k],
                              c->ok ? "too few Earth runs to fit" : "the run failed");
        return;
    }
    pass[0] += check_pred(o, run, where, nm[0], c->R_m, fr, c->a, c->pi_m, "R");
    pass[1] += check_pred(o, run, where, nm[1], c->d_m, fd, c->a, c->pi_m, "d");
    /* the curtain: the ratio of the reaches against the ratio of the radii the fit gives,
     * within the same prediction's range (the reach of a grain is in units of R) */
    double sd;
    predict(fr, c->a, c->pi_m, &sd);
    const double r = pow(G_E / G_M, fr->b);
    pass[2] += val_check_range(
        o, run, where, nm[2], c->c_m / c->c_e, r * exp(-2 * sd), r * exp(2 * sd),
        val_text(o,
                 "gravity-regime ejecta: reach ~ R (Housen et al. 1983), so the ratio is "
                 "R's, (9.81/1.62)^%.3f; range as the radius' prediction",
                 fr->b));
}

/* One panel: y/a (radius or depth) against pi_2 on log axes, every run a point, the Earth's
 * fit drawn over both worlds' pi_2 with its two-sd band. */
static void panel(val_out *o, const crater_row *c, int n, int depth, const pi_fit *f) {
    chart_desc *d = val_chart(o);
    if (!d) return;
    d->title = depth ? "crater depth" : "crater radius";
    d->x.label = "π_{2} = g a / U^{2}";
    d->y.label = depth ? "depth / a" : "R / a";
    d->x.log = d->y.log = 1;
    d->legend = CHART_LEGEND_LOWER_LEFT;
    static const char *const lab[4] = {"Earth (the fit's points)", "Moon (predicted)",
                                       "Earth, adhesion on", "Moon, adhesion on"};
    static const unsigned col[4] = {0x0072B2, 0xD55E00, 0x0072B2, 0xD55E00};
    static const chart_marker mk[4] = {CHART_MARKER_CIRCLE, CHART_MARKER_SQUARE,
                                       CHART_MARKER_OPEN_CIRCLE, CHART_MARKER_OPEN_SQUARE};
    for (int k = 0; k < 4; k++) {
        double *x = val_array(o, n), *y = val_array(o, n);
        if (!x || !y) return;
        int m = 0;
        for (int i = 0; i < n; i++) {
            if (c[i].vdw != (k >= 2)) continue;
            const int moon = k % 2;
            const double v = depth ? (moon ? c[i].d_m : c[i].d_e) : (moon ? c[i].R_m : c[i].R_e);
            if (!(v > 0)) continue;
            x[m] = moon ? c[i].pi_m : c[i].pi_e, y[m] = v / c[i].a, m++;
        }
        if (!m) continue;
        d->series[d->n_series++] = (chart_series){
            .label = lab[k], .colour = col[k], .marker = mk[k], .x = x, .y = y, .n = m};
    }
    if (f->n < 2) return;
    double lo = INFINITY, hi = 0;
    for (int i = 0; i < n; i++) {
        if (c[i].pi_m < lo) lo = c[i].pi_m;
        if (c[i].pi_e > hi) hi = c[i].pi_e;
    }
    enum { NP = 24 };
    double *x = val_array(o, NP), *y[3] = {val_array(o, NP), val_array(o, NP), val_array(o, NP)};
    if (!x || !y[0] || !y[1] || !y[2]) return;
    for (int j = 0; j < NP; j++) {
        x[j] = lo * pow(hi / lo, j / (NP - 1.0));
        double sd;
        const double v = predict(f, 1.0, x[j], &sd);
        y[0][j] = v, y[1][j] = v * exp(-2 * sd), y[2][j] = v * exp(2 * sd);
    }
    for (int k = 0; k < 3; k++) {
        d->series[d->n_series++] =
            (chart_series){.label = k ? (k == 1 ? "± 2 sd of a new run" : "")
                                      : val_text(o, "Earth's fit, b = %.3f ± %.3f", f->b, f->se_b),
                           .colour = 0x555555,
                           .line = k ? 2 : 1,
                           .x = x,
                           .y = y[k],
                           .n = NP};
    }
}

/* The curtain's Moon/Earth ratio against U, with the ratio the fit predicts. */
static void curtain_panel(val_out *o, const crater_row *c, int n, const pi_fit *f) {
    chart_desc *d = val_chart(o);
    if (!d) return;
    d->title = "ejecta curtain, Moon over Earth";
    d->x.label = "impact speed U (m/s)";
    d->y.label = "90th-percentile reach, Moon / Earth";
    d->y.from_zero = 1;
    d->legend = CHART_LEGEND_LOWER_RIGHT;
    static const char *const lab[3] = {"a = 12 mm", "a = 8 mm", "adhesion on"};
    static const chart_marker mk[3] = {CHART_MARKER_CIRCLE, CHART_MARKER_TRIANGLE,
                                       CHART_MARKER_OPEN_SQUARE};
    for (int k = 0; k < 3; k++) {
        double *x = val_array(o, n), *y = val_array(o, n);
        if (!x || !y) return;
        int m = 0;
        for (int i = 0; i < n; i++) {
            const int kind = c[i].vdw ? 2 : c[i].a < 0.01 ? 1 : 0;
            if (kind != k || !(c[i].c_e > 0) || !isfinite(c[i].c_m)) continue;
            x[m] = c[i].U, y[m] = c[i].c_m / c[i].c_e, m++;
        }
        if (!m) continue;
        d->series[d->n_series++] = (chart_series){
            .label = lab[k], .colour = 0xD55E00, .marker = mk[k], .x = x, .y = y, .n = m};
    }
    if (f->n >= 2)
        d->refs[d->n_refs++] =
            (chart_ref){.value = pow(G_E / G_M, f->b),
                        .label = val_text(o, "pi-scaling: (9.81/1.62)^{%.2f} = %.2f", f->b,
                                          pow(G_E / G_M, f->b))};
    d->refs[d->n_refs++] =
        (chart_ref){.value = G_E / G_M, .label = "9.81/1.62 = 6.06 (same launch speeds)"};
}

static int law(const val_plan *p, val_result *res, val_out *o, char *err, size_t n) {
    static crater_row c[256];
    if (p->n > 256) {
        snprintf(err, n, "crater: %d runs, at most 256", p->n);
        return -1;
    }
    for (int i = 0; i < p->n; i++) measure(&res[i], &c[i]);
    pi_fit fr, fd;
    fit(c, p->n, 0, &fr);
    fit(c, p->n, 1, &fd);
    val_csv(o, "U_m_s,a_m,adhesion,seed,pi2_earth,pi2_moon,R_earth_m,R_moon_m,depth_earth_m,"
               "depth_moon_m,curtain_earth_m,curtain_moon_m");
    for (int i = 0; i < p->n; i++)
        val_csv(o, "%g,%g,%d,%u,%.5g,%.5g,%.5g,%.5g,%.5g,%.5g,%.5g,%.5g", c[i].U, c[i].a,
                c[i].vdw, c[i].seed, c[i].pi_e, c[i].pi_m, c[i].R_e, c[i].R_m, c[i].d_e, c[i].d_m,
                c[i].c_e, c[i].c_m);
    val_csv(o, "%s", "");
    val_csv(o, "fit,points,b,se_b,K,residual_sd_ln,moon_over_earth_predicted");
    val_csv(o, "radius,%d,%.4g,%.2g,%.4g,%.3g,%.4g", fr.n, fr.b, fr.se_b, exp(fr.lnK), sqrt(fr.s2),
            pow(G_E / G_M, fr.b));
    val_csv(o, "depth,%d,%.4g,%.2g,%.4g,%.3g,%.4g", fd.n, fd.b, fd.se_b, exp(fd.lnK), sqrt(fd.s2),
            pow(G_E / G_M, fd.b));
    /* the exponents against 2D's range, momentum to energy scaling */
    const char *fb = "2D point source: b = mu / (2 + mu), mu from 1/2 (momentum) to 1 (energy)";
    int pass_b = 0;
    if (fr.n >= 2) {
        pass_b += val_check_range(o, NULL, val_text(o, "fit over %d Earth runs", fr.n),
                                  "exponent b of the crater radius", fr.b, B_MIN, B_MAX, fb);
        pass_b += val_check_range(o, NULL, val_text(o, "fit over %d Earth runs", fd.n),
                                  "exponent b of the crater depth", fd.b, B_MIN, B_MAX, fb);
    } else {
        val_check_missing(o, NULL, "fit", "exponent b of the crater radius", "too few runs");
        val_check_missing(o, NULL, "fit", "exponent b of the crater depth", "too few runs");
    }
    int pass[2][3] = {{0}}, tried[2] = {0, 0};
    for (int i = 0; i < p->n; i++) {
        run_checks(o, &p->runs[i], &c[i], &fr, &fd, pass[c[i].vdw]);
        tried[c[i].vdw]++;
    }
    val_robust(o,
               "b = %.2f (radius), %.2f (depth), 2D range 0.20-0.33: %d of 2; the Moon's "
               "crater as predicted from the Earth's: radius %d of %d runs, depth %d of %d, "
               "curtain %d of %d; with adhesion: radius %d of %d, depth %d of %d",
               fr.b, fd.b, pass_b, pass[0][0], tried[0], pass[0][1], tried[0], pass[0][2], tried[0],
               pass[1][0], tried[1], pass[1][1], tried[1]);
    val_chart_title(o, p->quick ? "Crater: gravity-regime pi-scaling (the quick form: two "
                                  "speeds, one seed, a 2 cm bed)"
                                : "Crater: gravity-regime pi-scaling fitted on Earth (U = 2-4 "
                                  "m/s, a = 8 and 12 mm, 5 seeds), the Moon predicted");
    panel(o, c, p->n, 0, &fr);
    panel(o, c, p->n, 1, &fd);
    curtain_panel(o, c, p->n, &fr);
    return 0;
}

const val_study val_study_crater = {
    "crater", "crater", "crater: pi-scaling fitted on Earth, the Moon predicted", plan, law};
