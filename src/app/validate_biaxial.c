/* validate_biaxial.c - the biaxial card (scenes/gallery/biaxial.scene, make demo's scene:
 * 2000 disks, Earth beside the Moon) over seeds and over its law's variable, the confining
 * stress sigma3.
 *
 * The law: Mohr-Coulomb, the peak deviator stress at sigma3 of an envelope (phi, c)
 *     q = 2 (c cos phi + sigma3 sin phi) / (1 - sin phi)
 * with the card's envelopes, fitted on samples of the card's size at seeds 2 to 5 (each at
 * 2.5, 5 and 10 kPa): the Earth phi = 43.64 +- 1.08 deg, c = 0.51 +- 0.42 kPa, the Moon
 * 48.40 +- 0.64 deg, 0.99 +- 0.32 kPa. The seeds here are 6 to 10: neither the scene's seed 1 nor
 * the envelopes' seeds, so every run is a new sample the envelopes did not see.
 *
 * Runs: the card at sigma3 = 5 kPa at seeds 6-10; at 2.5 and 10 kPa at seeds 6 and 7 (the
 * same samples, so that those two seeds each give a whole envelope, as the fit's seeds did).
 * Checks:
 *   - at 5 kPa, each seed: the card's three checks as the run wrote them (Earth's peak q,
 *     the Moon's, the Moon less the Earth), their tolerance the card's: two standard
 *     deviations of a new test, the envelope's error at sigma3 and the fit seeds' own scatter
 *     there (1.0 kPa on Earth, 2.5 kPa on the Moon) in quadrature;
 *   - at 2.5 and 10 kPa, each seed: the same three against the envelopes at that sigma3, the
 *     tolerance made the same way, the seeds' scatter taken in proportion to q (a sample's
 *     strength varies in tan phi, which scales with the stress);
 *   - at each sigma3, the seeds' mean: the envelope's q within two standard errors, the mean's
 *     (the seeds' sd over sqrt(n)) and the envelope's error at sigma3 in quadrature;
 *   - over sigma3, the law itself: q against sigma3 is a straight line, q = a + b sigma3 with
 *     sin phi = b / (2 + b) and c = a (1 - sin phi) / (2 cos phi); phi and c fitted from all the
 *     runs of each world, against the card's envelope within two standard errors, the fit's and
 *     the envelope's in quadrature.
 * The quick plan (make test) is one seed at 5 and 10 kPa of the card's [snapshot] sample (300
 * disks to 0.4 % strain, a second each): plumbing, not physics. */
#include <math.h>
#include <stdio.h>
#include <string.h>

#include "bx_check.h"
#include "validate.h"

#define SCENE "scenes/gallery/biaxial.scene"
#define MAXR 32

/* The card's envelopes and the fit seeds' scatter at 5 kPa (the scene's comment). */
typedef struct {
    const char *name, *card_check;
    double phi, phi_se, c, c_se; /* deg, Pa */
    double seed_sd_5kpa;         /* Pa */
} envelope;
static const envelope env[2] = {
    {"Earth", "Earth: peak deviator stress (Mohr-Coulomb)", 43.64, 1.08, 510, 420, 1000},
    {"Moon", "Moon: peak deviator stress (Mohr-Coulomb)", 48.40, 0.64, 990, 320, 2500},
};
static const char *const diff_check = "Moon less Earth: what the adhesion adds to the peak";

static int add(val_plan *p, double s3_kpa, unsigned seed, int quick) {
    char label[32];
    snprintf(label, sizeof label, "s3_%gkPa_s%u", s3_kpa, seed);
    val_run *r = val_add(p, SCENE, label, seed, "sigma3 (kPa)", s3_kpa);
    if (!r || val_set(r, "biaxial.confining=%g", s3_kpa * 1e3)) return -1;
    if (quick && (val_set(r, "sample.particles=300") || val_set(r, "sample.void_ratio=0.26") ||
                  val_set(r, "run.dt_safety=0.5") || val_set(r, "biaxial.max_axial_strain=0.004")))
        return -1;
    return 0;
}

static int plan(val_plan *p, int quick, char *err, size_t n) {
    (void)err, (void)n;
    if (quick) return add(p, 5, 6, 1) || add(p, 10, 6, 1) ? -1 : 0;
    for (unsigned s = 6; s <= 10; s++)
        if (add(p, 5, s, 0)) return -1;
    for (unsigned s = 6; s <= 7; s++)
        if (add(p, 2.5, s, 0) || add(p, 10, s, 0)) return -1;
    return 0;
}

/* The envelope's q at sigma3 (Pa) and the standard deviation of a new test there: the
 * envelope's error and the seeds' scatter (in proportion to q) in quadrature. */
static double expect_q(int w, double s3, double *sd_env, double *sd_seed) {
    const envelope *e = &env[w];
    const double q = bx_check_mc_peak_q(s3, e->phi, e->c);
    *sd_env = bx_check_mc_peak_q_scatter(s3, e->phi, e->c, e->phi_se, e->c_se);
    *sd_seed = e->seed_sd_5kpa * q / bx_check_mc_peak_q(5000, e->phi, e->c);
    return q;
}

/* phi (deg) and c (Pa) of q = a + b sigma3 fitted over the finite points, with standard
 * errors from the residuals (first order: sin phi = b / (2 + b), c = a (1 - sin phi) /
 * (2 cos phi)). Returns the points used. */
static int fit_envelope(const double *s3, const double *q, int n, double out[4]) {
    double sx = 0, sy = 0, sxx = 0, sxy = 0;
    int k = 0;
    for (int i = 0; i < n; i++)
        if (isfinite(q[i])) sx += s3[i], sy += q[i], sxx += s3[i] * s3[i], sxy += s3[i] * q[i], k++;
    out[0] = out[1] = out[2] = out[3] = NAN;
    const double d = k * sxx - sx * sx;
    if (k < 3 || d <= 0) return k;
    const double b = (k * sxy - sx * sy) / d, a = (sy - b * sx) / k;
    double ss = 0;
    for (int i = 0; i < n; i++)
        if (isfinite(q[i])) ss += pow(q[i] - a - b * s3[i], 2);
    const double s2 = ss / (k - 2), se_b = sqrt(s2 * k / d), se_a = sqrt(s2 * sxx / d);
    const double sp = b / (2 + b), phi = asin(sp), dphi_db = 2 / ((2 + b) * (2 + b) * cos(phi));
    const double m = (1 - sp) / (2 * cos(phi));
    out[0] = phi * 180 / M_PI, out[1] = dphi_db * se_b * 180 / M_PI;
    out[2] = a * m, out[3] = se_a * m; /* c's error from a alone: b's share is second order */
    return k;
}

typedef struct {
    double q[3][MAXR]; /* Earth, Moon, Moon - Earth per run (Pa) */
    double s3[MAXR];   /* Pa */
} table;

/* One world's (or the difference's) check at one run. w: 0 Earth, 1 Moon, 2 the difference. */
static int run_check(val_out *o, const val_run *r, val_result *res, int w, double q) {
    const char *names[3] = {env[0].card_check, env[1].card_check, diff_check};
    const double s3 = r->value * 1e3;
    const char *where = val_text(o, "sigma3 = %g kPa, seed %u", r->value, r->seed);
    if (!res->ok) return val_check_missing(o, r, where, names[w], "the run failed"), 0;
    if (s3 == 5000) { /* the card's own check, as the run wrote it */
        val_card c;
        if (val_card_check(res, names[w], &c))
            return val_check_missing(o, r, where, names[w], "not in checks.json"), 0;
        return val_check_tol(o, r, where, names[w], c.value, c.expect, c.tolerance, c.formula);
    }
    double ee[2], ss[2], qe[2];
    for (int k = 0; k < 2; k++) qe[k] = expect_q(k, s3, &ee[k], &ss[k]);
    const double expect = w < 2 ? qe[w] : qe[1] - qe[0];
    const double sd = w < 2 ? hypot(ee[w], ss[w])
                            : sqrt(ee[0] * ee[0] + ee[1] * ee[1] + ss[0] * ss[0] + ss[1] * ss[1]);
    return val_check_tol(
        o, r, where, names[w], q, expect, 2 * sd,
        val_text(o,
                 "q = 2 (c cos phi + sigma3 sin phi) / (1 - sin phi) at sigma3 = %g kPa, the "
                 "card's 2000-disk envelope%s; +- 2 sd of a new test (the envelope's error, the "
                 "fit seeds' scatter in proportion to q)",
                 r->value, w == 2 ? "s' difference" : ""));
}

/* The seeds' mean at one sigma3 against the envelope: returns the verdict; *m and *sd out. */
static int mean_check(val_out *o, const table *t, int n, double s3, int w, double *m,
                      double *sd) {
    double v[MAXR];
    int k = 0;
    for (int i = 0; i < n; i++)
        if (t->s3[i] == s3) v[k++] = t->q[w][i];
    const int used = val_mean_sd(v, k, m, sd);
    double ee[2], ss[2], qe[2];
    for (int j = 0; j < 2; j++) qe[j] = expect_q(j, s3, &ee[j], &ss[j]);
    const double expect = w < 2 ? qe[w] : qe[1] - qe[0];
    const double e_env = w < 2 ? ee[w] : hypot(ee[0], ee[1]);
    const double se = used > 1 ? *sd / sqrt(used) : NAN;
    static const char *const what[3] = {"Earth: the seeds' mean peak q", "Moon: the seeds' mean peak q",
                                        "Moon less Earth: the seeds' mean"};
    const val_run over = val_over_seeds("sigma3 (kPa)", s3 / 1e3);
    return val_check_tol(o, &over, val_text(o, "sigma3 = %g kPa, mean of %d seeds", s3 / 1e3, used),
                         what[w], *m, expect, 2 * hypot(se, e_env),
                         "Mohr-Coulomb with the card's envelope; +- 2 standard errors: the "
                         "seeds' mean's and the envelope's at sigma3, in quadrature");
}

static void chart(val_out *o, const table *t, int n) {
    val_chart_title(o, "Biaxial test over seeds and confining stress: peak q against Mohr-Coulomb");
    chart_desc *d = val_chart(o);
    if (!d) return;
    d->title = "peak deviator stress, each run, and the card's envelopes";
    d->x.label = "confining stress σ_{3} (kPa)";
    d->y.label = "peak q (kPa)";
    d->x.fixed = 1, d->x.min = 0, d->x.max = 11;
    d->y.from_zero = 1;
    d->legend = CHART_LEGEND_UPPER_LEFT;
    static const unsigned colour[2] = {0x0072B2, 0xD55E00};
    static const chart_marker mark[2] = {CHART_MARKER_CIRCLE, CHART_MARKER_SQUARE};
    for (int w = 0; w < 2; w++) {
        double *x = val_array(o, n), *y = val_array(o, n), *lx = val_array(o, 2),
               *ly = val_array(o, 2);
        if (!x || !y || !lx || !ly) return;
        for (int i = 0; i < n; i++) x[i] = t->s3[i] / 1e3, y[i] = t->q[w][i] / 1e3;
        for (int k = 0; k < 2; k++)
            lx[k] = k ? 11 : 0, ly[k] = bx_check_mc_peak_q(lx[k] * 1e3, env[w].phi, env[w].c) / 1e3;
        d->series[d->n_series++] = (chart_series){.label = val_text(o, "%s, each run", env[w].name),
                                                  .colour = colour[w], .marker = mark[w],
                                                  .x = x, .y = y, .n = n};
        d->series[d->n_series++] = (chart_series){
            .label = val_text(o, "%s envelope, φ = %.1f°, c = %.2f kPa", env[w].name, env[w].phi,
                              env[w].c / 1e3),
            .colour = colour[w], .x = lx, .y = ly, .n = 2, .line = 2};
    }
}

static int law(const val_plan *p, val_result *res, val_out *o, char *err, size_t n) {
    if (p->n > MAXR) return snprintf(err, n, "biaxial: %d runs, at most %d", p->n, MAXR), -1;
    table *t = (table *)val_array(o, (int)(sizeof(table) / sizeof(double)) + 1);
    if (!t) return snprintf(err, n, "biaxial: out of memory"), -1;
    val_csv(o, "sigma3_kpa,seed,q_earth_pa,q_moon_pa,q_moon_minus_earth_pa,q_mc_earth_pa,"
               "q_mc_moon_pa");
    int pass5[3] = {0, 0, 0}, n5 = 0, pass_other = 0, n_other = 0;
    for (int i = 0; i < p->n; i++) {
        const val_run *r = &p->runs[i];
        t->s3[i] = r->value * 1e3;
        for (int w = 0; w < 3; w++) {
            val_card c;
            t->q[w][i] = res[i].ok && !val_card_check(&res[i], w < 2 ? env[w].card_check : diff_check, &c)
                             ? c.value
                             : NAN;
        }
        double e0, s0;
        val_csv(o, "%g,%u,%.6g,%.6g,%.6g,%.6g,%.6g", r->value, r->seed, t->q[0][i], t->q[1][i],
                t->q[2][i], expect_q(0, t->s3[i], &e0, &s0), expect_q(1, t->s3[i], &e0, &s0));
        for (int w = 0; w < 3; w++) {
            const int ok = run_check(o, r, &res[i], w, t->q[w][i]);
            if (t->s3[i] == 5000) pass5[w] += ok;
            else pass_other += ok, n_other++;
        }
        n5 += t->s3[i] == 5000;
    }
    val_csv(o, "%s", "");
    val_csv(o, "over_seeds,sigma3_kpa,seeds_mean_pa,seeds_sd_pa");
    static const double s3s[3] = {2500, 5000, 10000};
    double m5[3] = {NAN, NAN, NAN}, sd5[3] = {NAN, NAN, NAN};
    int mean_pass = 0, n_means = 0;
    for (int j = 0; j < 3; j++)
        for (int w = 0; w < 3; w++) {
            double m, sd;
            int any = 0;
            for (int i = 0; i < p->n; i++) any |= t->s3[i] == s3s[j];
            if (!any) continue;
            mean_pass += mean_check(o, t, p->n, s3s[j], w, &m, &sd), n_means++;
            static const char *const col[3] = {"q_earth", "q_moon", "q_moon_minus_earth"};
            val_csv(o, "%s,%g,%.6g,%.4g", col[w], s3s[j] / 1e3, m, sd);
            if (s3s[j] == 5000) m5[w] = m, sd5[w] = sd;
        }
    /* the law over sigma3: each world's envelope fitted from these runs */
    val_csv(o, "%s", "");
    val_csv(o, "envelope,runs,phi_deg,phi_se,c_pa,c_se,card_phi_deg,card_phi_se,card_c_pa,card_c_se");
    double fit[2][4];
    int law_pass = 0;
    for (int w = 0; w < 2; w++) {
        const int k = fit_envelope(t->s3, t->q[w], p->n, fit[w]);
        const envelope *e = &env[w];
        val_csv(o, "%s,%d,%.4g,%.3g,%.5g,%.4g,%g,%g,%g,%g", e->name, k, fit[w][0], fit[w][1],
                fit[w][2], fit[w][3], e->phi, e->phi_se, e->c, e->c_se);
        const val_run over = val_over_seeds("", NAN);
        const char *where = val_text(o, "%s, fitted over %d runs at 2.5-10 kPa", e->name, k);
        law_pass += val_check_tol(o, &over, where, val_text(o, "%s: friction angle of the runs' envelope", e->name),
                                  fit[w][0], e->phi, 2 * hypot(fit[w][1], e->phi_se),
                                  "q = a + b sigma3, sin phi = b / (2 + b): the card's envelope's "
                                  "phi within 2 standard errors, the fit's and the envelope's");
        law_pass += val_check_tol(o, &over, where, val_text(o, "%s: cohesion of the runs' envelope", e->name),
                                  fit[w][2], e->c, 2 * hypot(fit[w][3], e->c_se),
                                  "c = a (1 - sin phi) / (2 cos phi): the card's envelope's c "
                                  "within 2 standard errors, the fit's and the envelope's");
    }
    val_robust(o,
               "at 5 kPa, %d seeds: Earth %d of %d, Moon %d of %d, Moon − Earth %d of %d (mean "
               "%.1f ± %.1f, %.1f ± %.1f, %.1f ± %.1f kPa, ± sd); at 2.5 and 10 kPa %d of %d; "
               "the seeds' means %d of %d; the runs' envelope φ = %.1f ± %.1f° (Earth), %.1f ± "
               "%.1f° (Moon): %d of 4",
               n5, pass5[0], n5, pass5[1], n5, pass5[2], n5, m5[0] / 1e3, sd5[0] / 1e3,
               m5[1] / 1e3, sd5[1] / 1e3, m5[2] / 1e3, sd5[2] / 1e3, pass_other, n_other,
               mean_pass, n_means, fit[0][0], fit[0][1], fit[1][0], fit[1][1], law_pass);
    chart(o, t, p->n);
    return 0;
}

const val_study val_study_biaxial = {
    "biaxial", "biaxial",
    "biaxial test: peak q at five new seeds and at 2.5-10 kPa against Mohr-Coulomb", plan, law};
