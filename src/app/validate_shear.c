/* validate_shear.c - the shear box card (scenes/gallery/shear.scene) over seeds: the trench's
 * bed, deposited at each seed, cut into the box and sheared at three normal stresses on each
 * world, as `regolith strength` does for the card; its checks at every seed and c and phi's
 * spread over the seeds.
 *
 * The box is the quick one (`--quick`: 12 by 6 largest grains, sheared at I = 5e-4 to 15 %,
 * docs/strength.md), not the card's 20 by 10 at I = 2.5e-4: the full box is about 290 CPU-s a
 * card, the quick one a fifth of it, and five seeds of the full one would be a third of make
 * validate. The quick box may read a few degrees high (docs/strength.md); the checks below are
 * the card's, unchanged.
 *
 * The law: tau = c + sigma_n tan(phi) (Mohr-Coulomb), fitted at three stresses per world. The
 * card's checks (app_strength_checks.c), at every seed: Earth's c = 0 within two standard
 * errors of the fit (no adhesion); the Moon's c above zero by more than two (van der Waals); the
 * Moon's phi within Davis's (1968) plane-strain bounds of the biaxial test at the bed's void
 * ratio, atan(sin 56.5) to 56.5 deg, widened by two standard errors, and the Earth's within
 * those of the Earth's biaxial test at the e its box consolidates to (0.30: 35.8 deg). Three
 * points leave the fit
 * one degree of freedom: its standard error is a poor estimate of the box's uncertainty, which
 * is the seeds' scatter (each seed is another bed, another cut, another box). Over the seeds:
 * Earth's mean c is zero within two standard errors of the seeds' mean, the Moon's above zero by
 * two, each world's mean phi within its Davis bounds widened by two standard errors of the mean;
 * the seeds' standard deviations of c and phi beside the fits' mean standard error (reported).
 *
 * The seeds are the trench_repose study's, 11 to 15 (the card's own seed is 11): the same beds
 * the trench card slumps or stands on. The quick plan (make test) is one seed of a 400-grain
 * bed settled 0.3 s (the card's [snapshot] bed) sheared at 5, 10 and 20 kPa: plumbing, not
 * physics. */
#include <cJSON.h>
#include <math.h>
#include <stdio.h>
#include <string.h>

#include "validate.h"

#define SCENE "scenes/gallery/shear.scene"
#define BIAXIAL_PHI 56.5 /* the biaxial envelope at the bed's void ratio (docs/strength.md) */
#define BIAXIAL_PHI_EARTH                                                                          \
    35.8 /* the Earth's, without adhesion, at the e its box consolidates to (0.30) */
#define MAXS 16

static const char *const c_earth = "Earth: no cohesion",
                         *const c_moon = "Moon: a cohesion (beyond 2 standard errors of 0)",
                         *const phi_moon = "Moon: friction angle on the box's plane",
                         *const phi_earth = "Earth: friction angle on the box's plane";

static int plan(val_plan *p, int quick, char *err, size_t n) {
    (void)err, (void)n;
    const unsigned ns = quick ? 1 : 5;
    for (unsigned s = 11; s < 11 + ns; s++) {
        char label[32];
        snprintf(label, sizeof label, "s%u", s);
        val_run *r = val_add_strength(p, SCENE, label, s, "", NAN);
        /* no cache: each seed is measured (the stamps resume), and --fresh means fresh */
        if (!r || val_arg(r, "--quick") || val_arg(r, "--cache=")) return -1;
        /* the quick plan's stresses are ten times the card's: the box shears at a speed
         * proportional to sqrt(sigma) (its inertial number), so three tests take seconds */
        if (quick && (val_set(r, "bed.count=400") || val_set(r, "bed.settle_time=0.3") ||
                      val_arg(r, "--stress=5000 10000 20000")))
            return -1;
    }
    return 0;
}

/* c, its standard error, phi and its standard error of one world from strength.json. */
static void envelope(const cJSON *j, const char *env, double v[4]) {
    v[0] = v[1] = v[2] = v[3] = NAN;
    const cJSON *e;
    cJSON_ArrayForEach(e, cJSON_GetObjectItem(j, "environments")) {
        const cJSON *name = cJSON_GetObjectItem(e, "env");
        if (!cJSON_IsString(name) || strcmp(name->valuestring, env)) continue;
        static const char *const key[4] = {"cohesion", "cohesion_se", "friction_angle",
                                           "friction_angle_se"};
        for (int k = 0; k < 4; k++) {
            const cJSON *x = cJSON_GetObjectItem(e, key[k]);
            v[k] = cJSON_IsNumber(x) ? x->valuedouble : NAN;
        }
    }
}

typedef struct {
    double ce[MAXS], cse[MAXS], pe[MAXS], pse[MAXS]; /* Earth: c, se, phi, se */
    double cm[MAXS], csm[MAXS], pm[MAXS], psm[MAXS]; /* the Moon */
} seeds;

/* The card's four checks at one seed; returns how many passed. */
static int card_checks(val_out *o, const val_run *r, val_result *res) {
    const char *where = val_text(o, "quick box, seed %u", r->seed);
    static const char *const names[4] = {c_earth, c_moon, phi_moon, phi_earth};
    int passed = 0;
    for (int k = 0; k < 4; k++) {
        val_card c;
        if (!res->ok || val_card_check(res, names[k], &c)) {
            val_check_missing(o, r, where, names[k], res->ok ? "not in checks.json" : "the box failed");
            continue;
        }
        if (k == 1) /* one-sided: above 2 standard errors */
            passed += val_check_range(o, r, where, names[k], c.value, c.tolerance, INFINITY,
                                      c.formula);
        else passed += val_check_tol(o, r, where, names[k], c.value, c.expect, c.tolerance, c.formula);
    }
    return passed;
}

static void chart(val_out *o, const val_plan *p, const seeds *v, double lo, double hi) {
    val_chart_title(o, "Shear box (quick) over seeds: c and φ of tau = c + σ tan φ, Earth and Moon");
    double *x = val_array(o, p->n);
    if (!x) return;
    for (int i = 0; i < p->n; i++) x[i] = p->runs[i].seed;
    chart_desc *d = val_chart(o);
    if (!d) return;
    d->title = "cohesion, ± 1 standard error of the 3-point fit";
    d->x.label = "seed";
    d->y.label = "c (Pa)";
    d->series[0] = (chart_series){.label = "Earth (no adhesion)", .colour = 0x0072B2,
                                  .marker = CHART_MARKER_CIRCLE, .x = x, .y = v->ce,
                                  .yerr = v->cse, .n = p->n};
    d->series[1] = (chart_series){.label = "Moon (van der Waals)", .colour = 0xD55E00,
                                  .marker = CHART_MARKER_SQUARE, .x = x, .y = v->cm,
                                  .yerr = v->csm, .n = p->n};
    d->n_series = 2;
    d->refs[0] = (chart_ref){.value = 0, .label = "c = 0"};
    d->n_refs = 1;
    d->legend = CHART_LEGEND_ABOVE;
    d = val_chart(o);
    if (!d) return;
    d->title = "friction angle, ± 1 standard error of the 3-point fit";
    d->x.label = "seed";
    d->y.label = "φ (°)";
    d->series[0] = (chart_series){.label = "Earth", .colour = 0x0072B2,
                                  .marker = CHART_MARKER_CIRCLE, .x = x, .y = v->pe,
                                  .yerr = v->pse, .n = p->n};
    d->series[1] = (chart_series){.label = "Moon", .colour = 0xD55E00,
                                  .marker = CHART_MARKER_SQUARE, .x = x, .y = v->pm,
                                  .yerr = v->psm, .n = p->n};
    d->n_series = 2;
    /* each world's Davis band: atan(sin phi) to phi of its biaxial test at its box's e */
    d->refs[0] = (chart_ref){.value = lo, .label = "Moon, Davis: atan(sin 56.5°)"};
    d->refs[1] = (chart_ref){.value = hi, .label = "Moon, biaxial φ = 56.5°"};
    d->refs[2] = (chart_ref){.value = atan(sin(BIAXIAL_PHI_EARTH * M_PI / 180)) * 180 / M_PI,
                             .label = "Earth, Davis: atan(sin 35.8°)"};
    d->refs[3] = (chart_ref){.value = BIAXIAL_PHI_EARTH, .label = "Earth, biaxial φ = 35.8°"};
    d->n_refs = 4;
    d->legend = CHART_LEGEND_ABOVE;
}

/* The mean of the finite values, their sd, and the mean of the matching standard errors. */
static int spread(const double *v, const double *se, int n, double *mean, double *sd,
                  double *mean_se) {
    const int k = val_mean_sd(v, n, mean, sd);
    double m, s;
    val_mean_sd(se, n, &m, &s);
    *mean_se = m;
    if (k < 2) *sd = NAN;
    return k;
}

static int law(const val_plan *p, val_result *res, val_out *o, char *err, size_t n) {
    if (p->n > MAXS) return snprintf(err, n, "shear: %d runs, at most %d", p->n, MAXS), -1;
    seeds *v = (seeds *)val_array(o, (int)(sizeof(seeds) / sizeof(double)) + 1);
    if (!v) return snprintf(err, n, "shear: out of memory"), -1;
    val_csv(o, "seed,c_earth_pa,c_earth_se,phi_earth_deg,phi_earth_se,c_moon_pa,c_moon_se,"
               "phi_moon_deg,phi_moon_se");
    int passed = 0;
    for (int i = 0; i < p->n; i++) {
        cJSON *j = res[i].ok ? val_run_json(&res[i], "strength.json") : NULL;
        double e[4], m[4];
        envelope(j, "earth", e);
        envelope(j, "moon", m);
        cJSON_Delete(j);
        v->ce[i] = e[0], v->cse[i] = e[1], v->pe[i] = e[2], v->pse[i] = e[3];
        v->cm[i] = m[0], v->csm[i] = m[1], v->pm[i] = m[2], v->psm[i] = m[3];
        val_csv(o, "%u,%.5g,%.4g,%.4g,%.3g,%.5g,%.4g,%.4g,%.3g", p->runs[i].seed, e[0], e[1],
                e[2], e[3], m[0], m[1], m[2], m[3]);
        passed += card_checks(o, &p->runs[i], &res[i]);
    }
    double mce, sce, ece, mcm, scm, ecm, mpe, spe, epe, mpm, spm, epm;
    const int k = spread(v->ce, v->cse, p->n, &mce, &sce, &ece);
    spread(v->cm, v->csm, p->n, &mcm, &scm, &ecm);
    spread(v->pe, v->pse, p->n, &mpe, &spe, &epe);
    spread(v->pm, v->psm, p->n, &mpm, &spm, &epm);
    val_csv(o, "%s", "");
    val_csv(o, "over_seeds,seeds,mean,sd,mean_fit_se,sd_over_fit_se");
    val_csv(o, "c_earth_pa,%d,%.5g,%.4g,%.4g,%.3g", k, mce, sce, ece, sce / ece);
    val_csv(o, "phi_earth_deg,%d,%.4g,%.3g,%.3g,%.3g", k, mpe, spe, epe, spe / epe);
    val_csv(o, "c_moon_pa,%d,%.5g,%.4g,%.4g,%.3g", k, mcm, scm, ecm, scm / ecm);
    val_csv(o, "phi_moon_deg,%d,%.4g,%.3g,%.3g,%.3g", k, mpm, spm, epm, spm / epm);
    const double lo = atan(sin(BIAXIAL_PHI * M_PI / 180)) * 180 / M_PI, hi = BIAXIAL_PHI;
    const double root = sqrt(k > 0 ? k : 1);
    const val_run over = val_over_seeds("", NAN);
    const char *where = val_text(o, "quick box, mean of %d seeds", k);
    int mean_pass = 0;
    mean_pass += val_check_tol(o, &over, where, "Earth: no cohesion, the seeds' mean", mce, 0,
                               2 * sce / root,
                               "no adhesion on Earth: mean c = 0 within 2 standard errors of the "
                               "seeds' mean (their scatter, not the fits')");
    mean_pass += val_check_range(o, &over, where, "Moon: a cohesion, the seeds' mean", mcm,
                                 2 * scm / root, INFINITY,
                                 "van der Waals: mean c above 0 by 2 standard errors of the "
                                 "seeds' mean");
    mean_pass += val_check_range(
        o, &over, where, "Moon: friction angle, the seeds' mean", mpm, lo - 2 * spm / root,
        hi + 2 * spm / root,
        val_text(o, "Davis 1968: atan(sin phi) to phi of the biaxial test at e0 = 0.325 (%.1f to "
                    "%.1f deg), widened by 2 standard errors of the seeds' mean", lo, hi));
    const double lo_e = atan(sin(BIAXIAL_PHI_EARTH * M_PI / 180)) * 180 / M_PI;
    mean_pass += val_check_range(
        o, &over, where, "Earth: friction angle, the seeds' mean", mpe, lo_e - 2 * spe / root,
        BIAXIAL_PHI_EARTH + 2 * spe / root,
        val_text(o, "Davis 1968: atan(sin phi) to phi of the Earth's biaxial test at e0 = 0.30 "
                    "(%.1f to %.1f deg), widened by 2 standard errors of the seeds' mean", lo_e,
                 BIAXIAL_PHI_EARTH));
    val_robust(o,
               "quick box, %d seeds: the card's checks %d of %d; Earth c = %.0f ± %.0f Pa, φ = "
               "%.1f ± %.1f°; Moon c = %.0f ± %.0f Pa, φ = %.1f ± %.1f° (mean ± sd); the seeds' "
               "sd of c is %.1f (Earth) and %.1f (Moon) times the fits' standard error; the "
               "means %d of 4",
               p->n, passed, 4 * p->n, mce, sce, mpe, spe, mcm, scm, mpm, spm, sce / ece,
               scm / ecm, mean_pass);
    chart(o, p, v, lo, hi);
    return 0;
}

const val_study val_study_shear = {
    "shear", "shear", "shear box (quick) at five seeds: c and phi of the trench's bed", plan,
    law};
