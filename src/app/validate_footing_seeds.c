/* validate_footing_seeds.c - the footing card (scenes/gallery/footing.scene: B = 45 mm on the
 * loose bed of 2900 grains, Earth beside the Moon) at five seeds, only the seed changed: q_ult
 * at a settlement of B/10 on each world, the card's checks at every seed, the seeds' mean and
 * spread, and the Moon/Earth ratio.
 *
 * The law and its prediction are the card's: q_ult = c N_c + gamma B N_gamma / 2 with the
 * bed's own shear-box c and phi (validate_footing.c measures them; the card's [check]s carry
 * the prediction: Earth 173-246 kPa, the Moon 51.3-52.2 kPa, each widened by c and phi's
 * standard errors carried through). At every seed each world's q_ult against the card's check,
 * as the run wrote it. Over the seeds, the mean against the same band widened by two standard
 * errors of the mean (the seeds' sd over sqrt(n)): the footing on a loose bed fails by punching
 * (local shear, Terzaghi 1943), so the Earth is expected far below the general-shear band, as
 * the card shows; a failing check says so. The Moon/Earth ratio of q_ult is reported with its
 * spread, not checked: the bearing capacity equation predicts it only through c and phi, which
 * the Earth's check already tests.
 *
 * Seeds 1 to 5: not the card's 7, which the footing study runs. The quick plan (make test) is
 * the footing study's coarse bed (1300 grains of 2-3 mm, 0.2 s): the footing reaches B/10 on
 * each world (plumbing, not physics). */
#include <math.h>
#include <stdio.h>

#include "validate.h"

#define SCENE "scenes/gallery/footing.scene"
#define MAXS 16

static const char *const world[2] = {"earth", "moon"};
static const char *const world_name[2] = {"Earth", "Moon"};
static const char *const card_check[2] = {"Earth: q_ult within the N_gamma spread",
                                          "Moon: q_ult within the N_gamma spread"};

static int plan(val_plan *p, int quick, char *err, size_t n) {
    (void)err, (void)n;
    const unsigned ns = quick ? 1 : 5;
    for (unsigned s = 1; s <= ns; s++) {
        char label[32];
        snprintf(label, sizeof label, "s%u", s);
        val_run *r = val_add(p, SCENE, label, s, "", NAN);
        if (!r) return -1;
        if (quick && (val_set(r, "bed.radius_min=2e-3") || val_set(r, "bed.radius_max=3e-3") ||
                      val_set(r, "bed.count=1300") || val_set(r, "run.duration=0.2") ||
                      val_set(r, "body.1.pressure_rate=5e5") ||
                      val_set(r, "body.1.max_speed=0.04")))
            return -1;
    }
    return 0;
}

typedef struct {
    double q[2][MAXS], ratio[MAXS];
    double expect[2], tol[2]; /* the card's, from the first run that has them */
} table;

static void chart(val_out *o, const val_plan *p, table *t) {
    val_chart_title(o, "Footing over seeds: q_ult at B/10, Earth and Moon");
    chart_desc *d = val_chart(o);
    if (!d) return;
    d->title = "q_ult at a settlement of B/10 = 4.5 mm";
    d->x.label = "seed";
    d->y.label = "q_ult (kPa)";
    d->y.log = 1; /* the Earth's predicted band is 4 times the Moon's, the measured half */
    d->legend = CHART_LEGEND_ABOVE;
    double *x = val_array(o, p->n);
    if (!x) return;
    for (int i = 0; i < p->n; i++) x[i] = p->runs[i].seed;
    static const unsigned colour[2] = {0x0072B2, 0xD55E00};
    static const chart_marker mark[2] = {CHART_MARKER_CIRCLE, CHART_MARKER_SQUARE};
    for (int w = 0; w < 2; w++) {
        double *y = val_array(o, p->n);
        if (!y) return;
        for (int i = 0; i < p->n; i++) y[i] = t->q[w][i] / 1e3;
        d->series[d->n_series++] = (chart_series){.label = val_text(o, "%s, measured", world_name[w]),
                                                  .colour = colour[w], .marker = mark[w], .x = x,
                                                  .y = y, .n = p->n};
        if (!isfinite(t->expect[w])) continue;
        d->boxes[d->n_boxes++] = (chart_box){
            .x0 = 0.5, .x1 = p->n + 0.5, .y0 = (t->expect[w] - t->tol[w]) / 1e3,
            .y1 = (t->expect[w] + t->tol[w]) / 1e3,
            .label = val_text(o, "%s: predicted (the card's band)", world_name[w]),
            .colour = colour[w]};
    }
    d->x.fixed = 1, d->x.min = 0.5, d->x.max = p->n + 0.5;
}

static int law(const val_plan *p, val_result *res, val_out *o, char *err, size_t n) {
    if (p->n > MAXS) return snprintf(err, n, "footing_seeds: %d runs, at most %d", p->n, MAXS), -1;
    table *t = (table *)val_array(o, (int)(sizeof(table) / sizeof(double)) + 1);
    if (!t) return snprintf(err, n, "footing_seeds: out of memory"), -1;
    t->expect[0] = t->expect[1] = t->tol[0] = t->tol[1] = NAN;
    val_csv(o, "seed,q_ult_earth_pa,q_ult_moon_pa,moon_over_earth");
    int pass[2] = {0, 0};
    for (int i = 0; i < p->n; i++) {
        const val_run *r = &p->runs[i];
        for (int w = 0; w < 2; w++) {
            const char *where = val_text(o, "%s, seed %u", world[w], r->seed);
            t->q[w][i] = res[i].ok ? val_run_probe_last(&res[i], world[w], "q_ult") : NAN;
            if (p->quick) { /* the coarse bed: the footing reached B/10 (q_ult is empty before) */
                val_check_range(o, r, where, "the footing plunges by B/10", t->q[w][i], 0,
                                INFINITY, "q_ult is read at a settlement of B/10: empty if not reached");
                continue;
            }
            val_card c;
            if (!res[i].ok || val_card_check(&res[i], card_check[w], &c)) {
                val_check_missing(o, r, where, card_check[w],
                                  res[i].ok ? "not in checks.json" : "the run failed");
                continue;
            }
            if (!isfinite(t->expect[w])) t->expect[w] = c.expect, t->tol[w] = c.tolerance;
            pass[w] += val_check_tol(o, r, where, card_check[w], c.value, c.expect, c.tolerance,
                                     c.formula);
        }
        t->ratio[i] = t->q[1][i] / t->q[0][i];
        val_csv(o, "%u,%.6g,%.6g,%.4g", r->seed, t->q[0][i], t->q[1][i], t->ratio[i]);
    }
    double m[3], sd[3];
    int k[3];
    for (int w = 0; w < 3; w++) {
        k[w] = val_mean_sd(w < 2 ? t->q[w] : t->ratio, p->n, &m[w], &sd[w]);
        if (k[w] < 2) sd[w] = NAN;
    }
    val_csv(o, "%s", "");
    val_csv(o, "over_seeds,seeds,mean,sd,sd_over_mean");
    val_csv(o, "q_ult_earth_pa,%d,%.6g,%.4g,%.3g", k[0], m[0], sd[0], sd[0] / m[0]);
    val_csv(o, "q_ult_moon_pa,%d,%.6g,%.4g,%.3g", k[1], m[1], sd[1], sd[1] / m[1]);
    val_csv(o, "moon_over_earth,%d,%.4g,%.3g,%.3g", k[2], m[2], sd[2], sd[2] / m[2]);
    int mean_pass[2] = {0, 0};
    if (!p->quick)
        for (int w = 0; w < 2; w++) {
            const val_run over = val_over_seeds("", NAN);
            const double se = sd[w] / sqrt(k[w] > 0 ? k[w] : 1);
            mean_pass[w] = val_check_tol(
                o, &over, val_text(o, "%s, mean of %d seeds", world[w], k[w]),
                val_text(o, "%s: the seeds' mean q_ult within the N_gamma spread", world_name[w]),
                m[w], t->expect[w], t->tol[w] + 2 * se,
                "c N_c + gamma B N_gamma / 2 with the bed's shear-box c, phi (the card's band), "
                "widened by 2 standard errors of the seeds' mean");
        }
    if (p->quick) val_robust(o, "quick plan (a coarse bed): the footing reaches B/10, no physics");
    else val_robust(o,
               "%d seeds: Earth's q_ult %.1f ± %.1f kPa (mean ± sd), in the predicted band at %d "
               "of %d (mean: %s); the Moon's %.1f ± %.1f kPa, %d of %d (mean: %s); Moon/Earth "
               "%.2f ± %.2f",
               p->n, m[0] / 1e3, sd[0] / 1e3, pass[0], p->n, mean_pass[0] ? "pass" : "fails",
               m[1] / 1e3, sd[1] / 1e3, pass[1], p->n, mean_pass[1] ? "pass" : "fails", m[2],
               sd[2]);
    chart(o, p, t);
    return 0;
}

const val_study val_study_footing_seeds = {
    "footing_seeds", "footing", "the shipped strip footing at five seeds: q_ult at B/10", plan,
    law};
