/* validate_trench_threshold.c - the trench at its threshold: the critical height of a vertical
 * cut found by a gravity ramp (scenes/field/trench_ramp.scene, [run] gravity_ramp: a centrifuge), at
 * four cohesion levels (van der Waals' micro-separation D: the pull-off Fv0 = A B / (6 pi D^3)
 * falls as D^-3) and with the bed loose (as deposited, e ~ 0.35) and dense (compacted to the
 * biaxial calibration's e = 0.23), beside the continuum prediction from the same bed's strength.
 *
 * The laws (Rankine; Terzaghi 1943, Theoretical Soil Mechanics, ch. 10; Craig, Soil Mechanics,
 * "vertical cuts"): a Mohr-Coulomb soil (c, phi, unit weight gamma) stands in a vertical cut up
 * to
 *     H_c = (4 c / gamma) tan(45 deg + phi / 2)       (no tension crack: the upper bound)
 *     H_c = (2 c / gamma) tan(45 deg + phi / 2)       (a tension crack through the active zone)
 * c and phi from the direct shear test of the same bed (`regolith strength`, the quick box: the
 * budget), each bed's boxes runs of their own (val_add_strength), so that they go two at a time
 * and shard like the ramps: BLOCKS samples, each cut from the floor up in the part of a bed
 * that stands beside the cut (--block=1: the ramp's 0.24 m bed holds one block there), one
 * from the ramp's own bed and the others from the same bed deposited at the next seeds
 * (independent replicates), each at four normal stresses gamma H {0.1, 0.3, 0.6, 1} with H the
 * pilot
 * threshold below (set before the runs: the stresses are the test's design, not fitted to
 * its result), pooled into one least-squares fit whose standard errors carry the blocks'
 * scatter. gamma = rho_s / (1 + e_bed) g_moon with the bed's own interior void ratio.
 *
 * The ramp's ramp.csv gives the standing block's void ratio as the ramp starts and at the
 * sample before the failure: the state that fails, set beside the boxes' consolidated samples
 * (checked within 0.01; their e as cut is in the table). The dense bed's samples are compacted
 * to the bed's target void ratio in the box (shear_box.c, compact_in_box).
 *
 * The ramp's H_c is H n_fail (H_c ~ 1 / g when c and phi do not depend on g, as van der Waals'
 * do not). One more run repeats one wall at half the ramp rate: the rate-independence the
 * quasi-static claim rests on. */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <cJSON.h>

#include "strength.h"
#include "validate.h"

#define SCENE        "scenes/field/trench_ramp.scene"
#define E_DENSE      0.23 /* the biaxial calibration's void ratio */
#define G_MOON       1.62
#define STRESS_FLOOR 80.0 /* Pa: above the quick box's upper half's weight (60 Pa, x 1.1) */
#define SEED0        11 /* the ramp scene's own seed: the first replicate is its bed */
#define BLOCKS       3  /* replicate samples per bed: seeds SEED0, SEED0 + 1, ... */
#define N_STRESS     4
#define RATE_SLOW    0.5  /* the ramp rate of the rate-independence run (the scene's: 1) */
/* The biaxial calibration of this material at this state (mu 0.8, beta 2, D = 10 nm, e = 0.23;
 * 6000 disks at sigma3 = 2.5-20 kPa: frames/readme/paper_table1_strength.csv, the 0-30 cm row,
 * docs/paper_study.md). The dense bed at the shipped cohesion is that state, and its wall fails
 * at gamma H_c ~ 11 kPa, inside the calibration's range: the calibration's c and phi tested in
 * the field. */
#define CAL_C   1025.47
#define CAL_PHI 45.82

static const double MICRO[] = {1.0e-8, 1.25e-8, 1.5e-8, 2.0e-8};
#define N_MICRO (int)(sizeof MICRO / sizeof MICRO[0])
/* The pilot thresholds (m, at the Moon's g): this study's ramps as first run, loose then dense,
 * per MICRO. They only place the boxes' normal stresses over the wall's own range
 * (gamma H_c / 10 to gamma H_c); the law reports where the measured gamma H_c falls. */
static const double PILOT_HC[2][N_MICRO] = {{0.80, 0.62, 0.20, 0.079}, {2.74, 1.37, 0.80, 0.27}};
static const double STRESS_F[N_STRESS] = {0.1, 0.3, 0.6, 1.0};

enum { P_D, P_DENSE, P_RATE, P_BOX, P_BLOCK, P_TOP };

static int add(val_plan *p, double D, int dense, double rate, int quick) {
    char label[64];
    snprintf(label, sizeof label, "D%g_%s%s", D * 1e9, dense ? "dense" : "loose",
             rate != 1.0 ? "_slow" : "");
    val_run *r = val_add(p, SCENE, label, 11, "D_nm", D * 1e9);
    if (!r) return -1;
    r->param[P_D] = D;
    r->param[P_DENSE] = dense;
    r->param[P_RATE] = rate;
    int rc = val_set(r, "environment.micro_separation=%g", D);
    if (dense) rc |= val_set(r, "bed.void_ratio=%g", E_DENSE);
    if (rate != 1.0) rc |= val_set(r, "run.gravity_ramp=%g", rate);
    if (quick) { /* a 6 cm wall of 560 grains */
        rc |= val_set(r, "bed.count=565");
        rc |= val_set(r, "bed.region=0.001 0.001 0.239 0.14");
        rc |= val_set(r, "run.ramp_start=1");
        rc |= val_set(r, "probe.1.range=0.095 0.12"); /* the wedge of a 6 cm wall */
        rc |= val_set(r, "probe.1.bins=5");
        rc |= val_set(r, "run.ramp_hold=0.15");
    }
    return rc;
}

/* The stresses of a bed's boxes: gamma H_pilot x STRESS_F, at least STRESS_FLOOR x (1, 1.5, 2,
 * 2.5), rounded to the pascal (a stable cache key). */
static void box_stresses(int dense, int k, double *sig) {
    const double gamma = 3100.0 / (1.0 + (dense ? E_DENSE : 0.35)) * G_MOON;
    for (int j = 0; j < N_STRESS; j++)
        sig[j] =
            round(fmax(STRESS_F[j] * gamma * PILOT_HC[dense][k], STRESS_FLOOR * (1 + 0.5 * j)));
}

/* One block of a bed's shear box: `regolith strength` of the ramp's scene with the run's own
 * bed (the same overrides but the ramp's), on the Moon, the quick box. */
static int add_box(val_plan *p, int k, int dense, int block, int quick) {
    const double D = quick ? 2.0e-8 : MICRO[k];
    char label[64];
    snprintf(label, sizeof label, "box_D%g_%s_s%d", D * 1e9, dense ? "dense" : "loose",
             SEED0 + block - 1);
    val_run *r = val_add_strength(p, SCENE, label, 11, "D_nm", D * 1e9);
    if (!r) return -1;
    r->param[P_D] = D, r->param[P_DENSE] = dense, r->param[P_RATE] = 1.0;
    r->param[P_BOX] = 1, r->param[P_BLOCK] = block;
    int rc = val_set(r, "environment.micro_separation=%g", D);
    if (dense) rc |= val_set(r, "bed.void_ratio=%g", E_DENSE);
    double sig[N_STRESS];
    if (quick) { /* the quick wall's bed, on Earth (c = 0: a check that can fail, in seconds) */
        rc |= val_set(r, "bed.count=565");
        rc |= val_set(r, "bed.region=0.001 0.001 0.239 0.14");
        rc |= val_arg(r, "--env=earth");
        rc |= val_arg(r, "--stress=500 1000 2000");
    } else {
        box_stresses(dense, k, sig);
        r->param[P_TOP] = sig[N_STRESS - 1];
        rc |= val_arg(r, "--env=moon");
        rc |= val_arg(r, "--stress=%g %g %g %g", sig[0], sig[1], sig[2], sig[3]);
        rc |= val_arg(r, "--block=1");
        if (block > 1) rc |= val_set(r, "scene.seed=%d", SEED0 + block - 1);
    }
    rc |= val_arg(r, "--quick");
    return rc;
}

static int plan(val_plan *p, int quick, char *err, size_t n) {
    if (quick) return add(p, 2.0e-8, 0, 1.0, 1) || add_box(p, 0, 0, 1, 1) ? -1 : 0;
    for (int dense = 0; dense < 2; dense++)
        for (int k = 0; k < N_MICRO; k++)
            if (add(p, MICRO[k], dense, 1.0, 0)) return -1;
    if (add(p, 1.5e-8, 0, RATE_SLOW, 0)) return -1;
    for (int dense = 0; dense < 2; dense++)
        for (int k = 0; k < N_MICRO; k++)
            for (int b = 1; b <= BLOCKS; b++)
                if (add_box(p, k, dense, b, 0)) return -1;
    return 0;
}

/* The Moon's row of a run's ramp.csv: H, whether it failed, n_fail and H_c, and the void
 * ratios of the standing block, its wedge and the block behind it, at the start and at the
 * sample before the failure. */
typedef struct {
    int ok, failed;
    double H, n_fail, hc, e[8];
} ramp_row;
enum {
    E_START,
    E_BEFORE,
    E_FAIL,
    E_WEDGE_START,
    E_WEDGE_BEFORE,
    E_WEDGE_FAIL,
    E_BACK_START,
    E_BACK_BEFORE
};

static ramp_row read_ramp(const val_result *res) {
    ramp_row rr = {0, 0, NAN, NAN, NAN, {NAN, NAN, NAN, NAN, NAN, NAN, NAN, NAN}};
    char path[1200], line[512];
    snprintf(path, sizeof path, "%s/ramp.csv", res->dir);
    FILE *f = fopen(path, "r");
    if (!f) return rr;
    /* environment,g,ramp_start,ramp_rate,ramp_hold,drop,H,failed,t_fail,n_fail,g_fail,H_c,
     * e_start,e_before,e_fail,e_wedge_start,e_wedge_before,e_wedge_fail,e_back_start,
     * e_back_before */
    while (fgets(line, sizeof line, f)) {
        if (strncmp(line, "moon,", 5)) continue;
        double v[19];
        int k = 0;
        for (char *q = line + 4; q && k < 19; q = strchr(q + 1, ','))
            v[k++] = q[1] == ',' || q[1] == '\n' ? NAN : strtod(q + 1, NULL);
        if (k < 7) break;
        rr.ok = 1;
        rr.H = v[5];
        rr.failed = v[6] == 1.0;
        if (rr.failed && k >= 11) rr.n_fail = v[8], rr.hc = v[10];
        for (int j = 0; j < 8 && 11 + j < k; j++) rr.e[j] = v[11 + j];
    }
    fclose(f);
    return rr;
}

/* A bed's strength: the points of its BLOCKS boxes (strength.json of each box run) pooled. */
typedef struct {
    int blocks, n; /* boxes read, points pooled */
    double sigma[BLOCKS * N_STRESS], tau[BLOCKS * N_STRESS];
    double c, c_se, phi, phi_se; /* the pooled fit */
    double e_box, e_lo, e_hi;    /* the consolidated samples' mean and range */
    double e_cut;                /* the samples' mean as cut from their beds */
    double e_bed, gamma, top;    /* the scene's bed (its interior), its unit weight, the highest
                                  * stress asked */
    char why[200];
} pooled;

static double jnum(const cJSON *j, const char *k) {
    const cJSON *v = cJSON_GetObjectItemCaseSensitive(j, k);
    return cJSON_IsNumber(v) ? v->valuedouble : NAN;
}

/* own: the box of the ramp's own bed (its seed), whose bed's e and unit weight are the wall's */
static void pool_box(const val_result *res, int own, pooled *pl) {
    cJSON *j = res->ok ? val_run_json(res, "strength.json") : NULL;
    const cJSON *e =
        j ? cJSON_GetArrayItem(cJSON_GetObjectItemCaseSensitive(j, "environments"), 0) : NULL;
    if (!e) {
        snprintf(pl->why, sizeof pl->why, "the box %s left no strength.json", res->run->label);
        cJSON_Delete(j);
        return;
    }
    pl->blocks++;
    pl->e_cut += jnum(e, "placed_void_ratio");
    if (own) pl->e_bed = jnum(e, "bed_void_ratio"), pl->gamma = jnum(e, "gamma");
    const cJSON *pt;
    cJSON_ArrayForEach(pt, cJSON_GetObjectItemCaseSensitive(e, "points")) {
        if (pl->n == BLOCKS * N_STRESS) break;
        pl->sigma[pl->n] = jnum(pt, "sigma_n");
        pl->tau[pl->n] = jnum(pt, "tau_peak");
        const double ev = jnum(pt, "void_ratio");
        pl->e_box += ev;
        pl->e_lo = fmin(pl->e_lo, ev), pl->e_hi = fmax(pl->e_hi, ev);
        pl->n++;
    }
    cJSON_Delete(j);
}

/* The boxes of ramp run r's bed (the same D and bed; the slow ramp shares the 15 nm loose
 * bed), pooled into one fit: its standard errors come from the residuals of every sample's
 * points, so they carry the scatter from one sample to the next (beds of three seeds). 0, or -1
 * with pl->why. */
static int bed_strength(const val_plan *p, const val_result *res, const val_run *r, pooled *pl) {
    memset(pl, 0, sizeof *pl);
    pl->e_lo = INFINITY, pl->e_hi = -INFINITY;
    pl->e_bed = pl->gamma = NAN;
    for (int i = 0; i < p->n; i++) {
        const val_run *b = &p->runs[i];
        if (!b->param[P_BOX] || b->param[P_D] != r->param[P_D] ||
            b->param[P_DENSE] != r->param[P_DENSE])
            continue;
        pl->top = b->param[P_TOP];
        pool_box(&res[i], b->param[P_BLOCK] == 1, pl);
    }
    if (pl->n < 3) {
        if (!pl->why[0]) snprintf(pl->why, sizeof pl->why, "fewer than 3 shear box points");
        return -1;
    }
    if (!(pl->gamma > 0))
        return snprintf(pl->why, sizeof pl->why, "the box of the ramp's own bed is missing"), -1;
    pl->e_box /= pl->n;
    pl->e_cut /= pl->blocks;
    if (strength_fit(pl->sigma, pl->tau, pl->n, &pl->c, &pl->c_se, &pl->phi, &pl->phi_se))
        return snprintf(pl->why, sizeof pl->why, "the pooled fit failed"), -1;
    return 0;
}

typedef struct {
    double rankine, tension, rel_se;
} prediction;

/* The predictions and their relative standard error from c's and phi's:
 * d ln H = dc / c + (d phi / 2) / (sin(45 + phi/2) cos(45 + phi/2)); gamma = rho_s / (1 + e)
 * g_moon with the bed's own e, not the box's. */
static prediction predict(const pooled *pl) {
    prediction q;
    const double a = (45.0 + 0.5 * pl->phi) * M_PI / 180.0, K = tan(a);
    q.rankine = 4.0 * pl->c / pl->gamma * K;
    q.tension = 2.0 * pl->c / pl->gamma * K;
    const double dphi = 0.5 * pl->phi_se * M_PI / 180.0 / (sin(a) * cos(a));
    q.rel_se = pl->c > 0 ? hypot(pl->c_se / pl->c, dphi) : INFINITY;
    return q;
}

static void chart(val_out *o, const double *pr, const double *pse, const double *sim,
                  const int *dense, int m, double cal_pred, double cal_sim) {
    chart_desc *c = val_chart(o);
    if (!c) return;
    c->title = "Trench: critical height, simulated (gravity ramp) against Rankine";
    c->x.label = "Rankine (4c/gamma) tan(45+phi/2), c and phi pooled over 3 shear boxes of the bed, "
                 "+- 1 s.e. (m)";
    c->y.label = "simulated H_c at the Moon's g (m)";
    c->x.log = c->y.log = 1;
    double *x[2], *y[2], *xe[2], *lx = val_array(o, 2), *l1 = val_array(o, 2),
                                 *lh = val_array(o, 2);
    int cnt[2] = {0, 0};
    for (int b = 0; b < 2; b++)
        x[b] = val_array(o, m), y[b] = val_array(o, m), xe[b] = val_array(o, m);
    if (!lx || !l1 || !lh || !x[0] || !x[1] || !y[0] || !y[1] || !xe[0] || !xe[1]) return;
    double lo = INFINITY, hi = 0;
    for (int i = 0; i < m; i++) {
        if (!(pr[i] > 0) || !(sim[i] > 0)) continue;
        /* one standard error of the prediction, capped below the point on the log axis */
        xe[dense[i]][cnt[dense[i]]] = fmin(pse[i], 0.9 * pr[i]);
        x[dense[i]][cnt[dense[i]]] = pr[i];
        y[dense[i]][cnt[dense[i]]++] = sim[i];
        lo = fmin(lo, fmin(pr[i], sim[i]));
        hi = fmax(hi, fmax(pr[i], sim[i]));
    }
    if (!(hi > 0)) return;
    lx[0] = lo / 1.5, lx[1] = hi * 1.5;
    l1[0] = lx[0], l1[1] = lx[1];
    lh[0] = 0.5 * lx[0], lh[1] = 0.5 * lx[1];
    c->series[0] = (chart_series){
        .label = "simulated = Rankine", .x = lx, .y = l1, .n = 2, .line = 1, .colour = 0x555555};
    c->series[1] = (chart_series){.label = "tension-crack bound (half)",
                                  .x = lx,
                                  .y = lh,
                                  .n = 2,
                                  .line = 2,
                                  .colour = 0x999999};
    c->series[2] = (chart_series){.label = "loose bed (e ~ 0.35)",
                                  .x = x[0],
                                  .y = y[0],
                                  .n = cnt[0],
                                  .marker = CHART_MARKER_CIRCLE,
                                  .xerr = xe[0],
                                  .colour = 0xc05020};
    c->series[3] = (chart_series){.label = "dense bed (e = 0.23)",
                                  .x = x[1],
                                  .y = y[1],
                                  .n = cnt[1],
                                  .marker = CHART_MARKER_SQUARE,
                                  .xerr = xe[1],
                                  .colour = 0x2060c0};
    double *cx = val_array(o, 1), *cy = val_array(o, 1);
    int ns = 4;
    if (cx && cy && cal_pred > 0 && cal_sim > 0) {
        cx[0] = cal_pred, cy[0] = cal_sim;
        c->series[ns++] =
            (chart_series){.label = "dense, 10 nm: Rankine of the biaxial calibration",
                           .x = cx,
                           .y = cy,
                           .n = 1,
                           .marker = CHART_MARKER_DIAMOND,
                           .marker_size = 8,
                           .colour = 0x208040};
    }
    c->n_series = ns;
    c->legend = CHART_LEGEND_UPPER_LEFT;
}

/* The quick plan has no shear box: its chart is the ramp's H_c against the cohesion. */
static void quick_chart(val_out *o, const val_plan *p, const double *sim) {
    chart_desc *c = val_chart(o);
    double *x = val_array(o, p->n), *y = val_array(o, p->n);
    if (!c || !x || !y) return;
    c->title = "Trench (quick): critical height by the gravity ramp";
    c->x.label = "van der Waals micro-separation D (nm)";
    c->y.label = "simulated H_c at the Moon's g (m)";
    c->y.from_zero = 1;
    int m = 0;
    for (int i = 0; i < p->n; i++)
        if (!p->runs[i].param[P_BOX]) x[m] = p->runs[i].param[P_D] * 1e9, y[m++] = sim[i];
    c->series[0] = (chart_series){.label = "loose bed",
                                  .x = x,
                                  .y = y,
                                  .n = m,
                                  .marker = CHART_MARKER_CIRCLE,
                                  .colour = 0xc05020};
    c->n_series = 1;
}

/* The quick plan: the ramp's own check, and the Earth's box (no adhesion: c = 0). */
static int quick_law(const val_plan *p, val_result *res, val_out *o, double *sim) {
    int pass = 0, run = 0;
    for (int i = 0; i < p->n; i++) {
        const val_run *r = &p->runs[i];
        sim[i] = NAN;
        if (r->param[P_BOX]) {
            pooled pl;
            run++;
            if (bed_strength(p, res, r, &pl)) {
                val_check_missing(o, r, "Earth, the quick bed", "Earth: no cohesion", pl.why);
                continue;
            }
            val_csv(
                o,
                "%.6g,loose,box,%.4f,,,,,,,%.4f,%.4f,%.4f,%d,%d,%.6g,%.6g,%.4g,%.4g,%.6g,,,,,,,,,,%.4f",
                r->param[P_D] * 1e9, pl.e_bed, pl.e_box, pl.e_lo, pl.e_hi, pl.blocks, pl.n, pl.c,
                pl.c_se, pl.phi, pl.phi_se, pl.gamma, pl.e_cut);
            pass += val_check_tol(o, r, "Earth, the quick bed", "Earth: no cohesion", pl.c, 0.0,
                                  2.0 * pl.c_se,
                                  "tau = c + sigma tan phi over the box's points: no adhesion, "
                                  "c = 0 within 2 standard errors of the fit");
            continue;
        }
        const ramp_row rr = read_ramp(&res[i]);
        run++;
        if (!res[i].ok || !rr.ok || !rr.failed) {
            val_check_missing(o, r, "the quick wall", "Moon: the wall fails under the ramp",
                              !res[i].ok ? "the run failed" : "the wall did not fail");
            continue;
        }
        sim[i] = rr.hc;
        pass += val_check_range(o, r, "the quick wall", "Moon: the wall fails under the ramp",
                                rr.n_fail, 0.25, 50.0,
                                "a cohesive wall stands at first and fails once g has risen "
                                "enough: 0.25 < n_fail (the start) and below the cap");
        val_csv(o, "%.6g,loose,%.6g,,%.5f,%.5f,,,,,,,,,,,,,,,%.6g,%.6g,%.6g,,,,,,,",
                r->param[P_D] * 1e9, r->param[P_RATE], rr.e[E_START], rr.e[E_BEFORE], rr.H,
                rr.n_fail, rr.hc);
    }
    val_robust(o, "%d of %d quick checks pass", pass, run);
    return 0;
}

static int law(const val_plan *p, val_result *res, val_out *o, char *err, size_t n) {
    val_csv(o, "micro_separation_nm,bed,ramp_rate,e_bed,e_wall_start,e_wall_fail,e_wedge_start,"
               "e_wedge_fail,e_back_start,e_back_fail,e_box,e_box_min,"
               "e_box_max,blocks,points,c_Pa,c_se_Pa,phi_deg,phi_se_deg,gamma_N_m3,H_m,n_fail,"
               "Hc_sim_m,Hc_rankine_m,Hc_tension_m,ratio_rankine,ratio_tension,sigma_top_Pa,"
               "gamma_Hc_Pa,e_box_cut");
    double *pr = val_array(o, p->n), *pse = val_array(o, p->n), *sim = val_array(o, p->n);
    int *dense = calloc((size_t)p->n + 1, sizeof *dense), pass = 0, run = 0, i_cal = -1, m = 0;
    double hc_fast = NAN, hc_slow = NAN, gamma_cal = NAN, cal_pred = NAN;
    if (!pr || !pse || !sim || !dense) return free(dense), snprintf(err, n, "out of memory"), -1;
    if (p->quick) {
        quick_law(p, res, o, sim);
        quick_chart(o, p, sim);
        return free(dense), 0;
    }
    for (int i = 0; i < p->n; i++) {
        const val_run *r = &p->runs[i];
        if (r->param[P_BOX]) continue; /* the boxes are read with their ramp's bed */
        char where[96];
        snprintf(where, sizeof where, "D = %g nm, %s bed%s", r->param[P_D] * 1e9,
                 r->param[P_DENSE] ? "dense" : "loose", r->param[P_RATE] != 1.0 ? ", slow" : "");
        dense[m] = (int)r->param[P_DENSE];
        pr[m] = sim[m] = NAN;
        const ramp_row rr = read_ramp(&res[i]);
        pooled pl;
        const int have_box = bed_strength(p, res, r, &pl) == 0;
        if (!res[i].ok || !rr.ok || !rr.failed || !have_box) {
            const char *why = !res[i].ok  ? "the run failed"
                              : !have_box ? pl.why
                                          : "the wall did not fail within the ramp";
            val_check_missing(o, r, where, "H_c between the tension-crack and Rankine heights",
                              why);
            val_check_missing(o, r, where, "the box's sample is the wall's state", why);
            run += 2;
            m++;
            continue;
        }
        sim[m] = rr.hc;
        if (r->param[P_D] == 1.5e-8 && !r->param[P_DENSE])
            *(r->param[P_RATE] == 1.0 ? &hc_fast : &hc_slow) = rr.hc;
        const prediction q = predict(&pl);
        pr[m] = q.rankine;
        pse[m] = q.rankine * q.rel_se;
        if (r->param[P_D] == 1.0e-8 && r->param[P_DENSE]) i_cal = m, gamma_cal = pl.gamma;
        val_csv(o,
                "%.6g,%s,%.6g,%.4f,%.4f,%.4f,%.4f,%.4f,%.4f,%.4f,%.4f,%.4f,%.4f,%d,%d,%.6g,%.6g,"
                "%.4g,%.4g,%.6g,%.6g,%.6g,%.6g,%.6g,%.6g,%.4g,%.4g,%.6g,%.6g,%.4f",
                r->param[P_D] * 1e9, dense[m] ? "dense" : "loose", r->param[P_RATE], pl.e_bed,
                rr.e[E_START], rr.e[E_BEFORE], rr.e[E_WEDGE_START], rr.e[E_WEDGE_BEFORE],
                rr.e[E_BACK_START], rr.e[E_BACK_BEFORE], pl.e_box, pl.e_lo, pl.e_hi, pl.blocks,
                pl.n, pl.c, pl.c_se, pl.phi, pl.phi_se, pl.gamma, rr.H, rr.n_fail, rr.hc, q.rankine,
                q.tension, rr.hc / q.rankine, rr.hc / q.tension, pl.top, pl.gamma * rr.hc,
                pl.e_cut);
        /* The continuum brackets the cut between the tension-crack height (2c/gamma) K and
         * Rankine's (4c/gamma) K; widened by two standard errors of the prediction from the
         * pooled fit. */
        const double u = 2.0 * q.rel_se;
        run += 2;
        pass += val_check_range(o, r, where, "H_c between the tension-crack and Rankine heights",
                                rr.hc, q.tension * fmax(0.0, 1.0 - u), q.rankine * (1.0 + u),
                                "(2c/gamma) K <= H_c <= (4c/gamma) K, K = tan(45 + phi/2), c and "
                                "phi pooled over the same bed's shear boxes; +- 2 standard errors "
                                "of the fit");
        pass += val_check_tol(o, r, where, "the box's sample is the wall's state", pl.e_box,
                              rr.e[E_START], 0.01,
                              "mean void ratio of the boxes' consolidated samples (the state they "
                              "are sheared from; a dense bed's compacted in the box to the bed's "
                              "target) against the standing block's as the ramp starts to load it "
                              "(the state the wall is sheared from; ramp.csv follows it to the "
                              "failure); 0.01: the tolerance the strength is asked for");
        m++;
    }
    if (i_cal >= 0) {
        /* The onset of creep lies 20 % below the failure the ramp reports, and the ramp rate
         * adds 6 % (the rate check): a quarter either way is what the threshold itself means. */
        const double K = tan((45.0 + 0.5 * CAL_PHI) * M_PI / 180.0),
                     pred = 4.0 * CAL_C / gamma_cal * K;
        cal_pred = pred;
        run++;
        pass += val_check_tol(o, &p->runs[i_cal], "D = 10 nm, dense bed (e = 0.23)",
                              "H_c against Rankine with the biaxial calibration's c and phi",
                              sim[i_cal], pred, 0.25 * pred,
                              "(4c/gamma) tan(45 + phi/2), c = 1025 Pa, phi = 45.8 deg (6000 "
                              "disks, e = 0.23, 2.5-20 kPa); +- 25 %: the threshold's own spread "
                              "(creep onset 20 % below, rate 6 %)");
    }
    const val_run *slow = NULL;
    for (int i = 0; i < p->n; i++)
        if (!p->runs[i].param[P_BOX] && p->runs[i].param[P_RATE] != 1.0) slow = &p->runs[i];
    if (slow) {
        run++;
        pass += val_check_tol(o, slow, "D = 15 nm, loose bed", "H_c independent of the ramp rate",
                              hc_slow / hc_fast, 1.0, 0.1,
                              "quasi-static: H_c at rate 0.5/s over rate 1/s = 1; tolerance "
                              "twice the detection lag's share (the crest falls ramp_drop in "
                              "~0.05 s, in which g rises 5 % at 1/s)");
    }
    val_robust(o, "%d of %d trench thresholds pass", pass, run);
    chart(o, pr, pse, sim, dense, m, cal_pred, i_cal >= 0 ? sim[i_cal] : NAN);
    free(dense);
    return 0;
}

const val_study val_study_trench_threshold = {
    "trench_threshold", "trench",
    "the trench's critical height by a gravity ramp at four cohesion levels, loose and dense, "
    "against Rankine and the tension-crack bound from the same bed's shear box",
    plan, law};
