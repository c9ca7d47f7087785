/* validate_footing.c - the bearing capacity of a strip footing (scenes/gallery/footing.scene)
 * at three cohesion levels, two footing widths, on Earth, on the Moon and on the Moon without
 * van der Waals, against the bearing capacity equation with the bed's own measured strength.
 *
 * The law (plane strain, a surface footing: no overburden term):
 *     q_ult = c N_c + (1/2) gamma B N_gamma
 *     N_q = e^(pi tan phi) tan^2(45 + phi/2)   (Prandtl 1921, Reissner 1924)
 *     N_c = (N_q - 1) cot phi                  (Prandtl)
 *     N_gamma = 2 (N_q + 1) tan phi            Vesic 1973
 *             = (N_q - 1) tan(1.4 phi)         Meyerhof 1963
 *             = 1.5 (N_q - 1) tan phi          Brinch Hansen 1970
 * and, for a loose bed that fails in local shear, Terzaghi's (1943) reduced strength
 * c* = 2 c / 3, tan phi* = 2 tan phi / 3 in the same equation (Vesic's N_gamma): the lower end
 * of the bracket a loose bed is expected in. c and phi are the bed's, measured by direct shear
 * (`regolith strength`, the quick protocol, a run of its own per world, cohesion level and bed:
 * val_add_strength) on the same scene at 1, 3 and 10 kPa: the normal
 * stresses of the footing's failure zone, from the overburden beside it to a fraction of the
 * capacity; gamma = rho_s / (1 + e_bed) g with the bed's own void ratio.
 *
 * Runs: B = 45 mm at micro_separation 1e-8 (shipped; Earth, Moon, Moon without adhesion),
 * 1.25e-8 and 1.5e-8 (Earth, Moon); B = 60 mm at 1e-8 (the box, bed and footing scaled by
 * 4/3, not the grains); B = 45 mm at half the ramp and half the speed cap (rate independence);
 * B = 45 mm on the bed compacted to e = 0.24 ([bed] void_ratio), the calibration's density,
 * where the calibrated biaxial envelope (docs/model.md) gives a second, independent prediction.
 * The quick plan (make test) runs one coarse bed and checks only that the footing reached its
 * settlement criterion: the strength measurement is minutes, not seconds. */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include <cJSON.h>

#include "bearing.h"
#include "validate.h"

#define SCENE "scenes/gallery/footing.scene"
#define RHO_S 3100.0 /* the grains' density in the scene (kg/m^3) */
/* The calibrated envelopes (docs/model.md: 6000-disk biaxial samples at e = 0.23, 2.5-20 kPa):
 * the Earth's (no van der Waals, so the Moon without it too) and the Moon's. */
#define CAL_PHI_EARTH 44.7
#define CAL_PHI_MOON 45.83
#define CAL_C_MOON 1023.0

enum { P_B, P_D, P_SLOW, P_WORLDS, P_DENSE, P_BOX, P_WORLD };
#define DENSE_E 0.24 /* the calibration's samples' void ratio, 0.23, within the compaction's 0.01 */
static const char *const worlds[3] = {"earth", "moon", "moon_no_vdw"};
static const double g_of[3] = {9.81, 1.62, 1.62};

static int add(val_plan *p, const char *label, double B, double D, int n_worlds, int slow,
               int dense, int quick) {
    val_run *r = val_add(p, SCENE, label, 7, "B", B);
    if (!r) return -1;
    r->param[P_B] = B, r->param[P_D] = D, r->param[P_SLOW] = slow, r->param[P_WORLDS] = n_worlds;
    r->param[P_DENSE] = dense;
    int rc = val_set(r, "scene.compare=%s", n_worlds == 3 ? "earth moon moon_no_vdw" : "earth moon");
    rc |= val_set(r, "environment.micro_separation=%g", D);
    if (quick) { /* 2-3 mm grains (B = 9 diameters), loaded fast: plumbing, not physics */
        rc |= val_set(r, "bed.radius_min=2e-3");
        rc |= val_set(r, "bed.radius_max=3e-3");
        rc |= val_set(r, "bed.count=1300");
        rc |= val_set(r, "run.duration=0.2");
        rc |= val_set(r, "body.1.pressure_rate=5e5"); /* to 100 kPa in 0.2 s */
        rc |= val_set(r, "body.1.max_speed=0.04");
    }
    if (B > 0.05) { /* the 60 mm footing: everything but the grains scaled by 4/3 */
        rc |= val_set(r, "bed.region=0.001 0.001 0.299 0.34");
        rc |= val_set(r, "bed.count=5200");
        rc |= val_set(r, "bed.remove=-1 0.15 1 1");
        rc |= val_set(r, "wall.1.points=0 0.35 0 0 0.3 0 0.3 0.35");
        rc |= val_set(r, "body.1.points=0.12 0 0.18 0 0.18 0.015 0.12 0.015 0.12 0");
        rc |= val_set(r, "probe.4.settlement=0.006");
        rc |= val_set(r, "body.1.press_depth=0.012");
        rc |= val_set(r, "run.duration=0.6");
    }
    if (dense) { /* compacted to the calibration's density: a capacity of some 100-200 kPa, so
                  * the ramp is five times faster to reach it in the same 0.2 s */
        rc |= val_set(r, "bed.void_ratio=%g", DENSE_E);
        rc |= val_set(r, "body.1.pressure_rate=1e6");
        rc |= val_set(r, "run.duration=0.4");
    }
    if (slow) {
        rc |= val_set(r, "body.1.pressure_rate=1e5");
        rc |= val_set(r, "body.1.max_speed=0.01");
        rc |= val_set(r, "run.duration=0.9");
    }
    return rc;
}

/* The shear box of the 45 mm scene's bed (whose material and deposition the 60 mm one shares)
 * in world w at micro_separation D: a `regolith strength` run, the quick box at 1, 3, 10 kPa. */
static int add_box(val_plan *p, int w, double D, int dense, int quick) {
    char label[64];
    snprintf(label, sizeof label, "box_%s_d%.2f%s", worlds[w], D * 1e8, dense ? "_dense" : "");
    val_run *r = val_add_strength(p, SCENE, label, 7, "D", D);
    if (!r) return -1;
    r->param[P_D] = D, r->param[P_DENSE] = dense, r->param[P_BOX] = 1, r->param[P_WORLD] = w;
    int rc = val_set(r, "environment.micro_separation=%g", D);
    if (quick) { /* the quick plan's coarse bed */
        rc |= val_set(r, "bed.radius_min=2e-3");
        rc |= val_set(r, "bed.radius_max=3e-3");
        rc |= val_set(r, "bed.count=1300");
    }
    if (dense) rc |= val_set(r, "bed.void_ratio=%g", DENSE_E);
    rc |= val_arg(r, "--env=%s", worlds[w]);
    rc |= val_arg(r, "--stress=1000 3000 10000");
    rc |= val_arg(r, "--quick");
    return rc;
}

/* The Earth and the Moon without adhesion have no van der Waals: their strength is the same at
 * every D, measured once, at the shipped 10 nm. */
static double box_d(int w, double D) { return w == 1 ? D : 1e-8; }

static int plan(val_plan *p, int quick, char *err, size_t n) {
    (void)err, (void)n;
    if (quick) /* the footing, and the Earth's box: the plumbing of both, in seconds */
        return add(p, "b45_quick", 0.045, 1e-8, 2, 0, 0, 1) || add_box(p, 0, 1e-8, 0, 1) ? -1 : 0;
    if (add(p, "b45_d1.00", 0.045, 1e-8, 3, 0, 0, 0) ||
        add(p, "b45_d1.25", 0.045, 1.25e-8, 2, 0, 0, 0) ||
        add(p, "b45_d1.50", 0.045, 1.5e-8, 2, 0, 0, 0) ||
        add(p, "b60_d1.00", 0.06, 1e-8, 2, 0, 0, 0) ||
        add(p, "b45_d1.00_slow", 0.045, 1e-8, 2, 1, 0, 0) ||
        add(p, "b45_d1.00_dense", 0.045, 1e-8, 3, 0, 1, 0))
        return -1;
    /* one box per world, cohesion level and bed the footings need */
    const int n_sim = p->n;
    for (int i = 0; i < n_sim; i++)
        for (int w = 0; w < (int)p->runs[i].param[P_WORLDS]; w++) {
            const double D = box_d(w, p->runs[i].param[P_D]);
            const int dense = (int)p->runs[i].param[P_DENSE];
            int have = 0;
            for (int j = n_sim; j < p->n; j++)
                have |= p->runs[j].param[P_WORLD] == w && p->runs[j].param[P_D] == D &&
                        p->runs[j].param[P_DENSE] == dense;
            if (!have && add_box(p, w, D, dense, 0)) return -1;
        }
    return 0;
}

typedef struct {
    double c, phi, gamma;                /* Pa, deg, N/m^3 */
    double q_v, q_m, q_h, q_local;       /* the predictions (Pa) */
} prediction;

/* The bearing capacity equation (bearing.h) for B with c, phi (deg), gamma. */
static void predict(double c, double phi_deg, double gamma, double B, prediction *o) {
    bearing_capacity q;
    bearing_surface(c, phi_deg, gamma, B, &q);
    o->c = c, o->phi = phi_deg, o->gamma = gamma;
    o->q_v = q.vesic, o->q_m = q.meyerhof, o->q_h = q.hansen, o->q_local = q.local;
}

/* The bed's strength as its box run measured it (strength.json). */
typedef struct {
    double cohesion, cohesion_se, friction_angle, friction_angle_se, bed_void_ratio;
} bed_strength_t;

static double jnum(const cJSON *j, const char *k) {
    const cJSON *v = cJSON_GetObjectItemCaseSensitive(j, k);
    return cJSON_IsNumber(v) ? v->valuedouble : NAN;
}

/* The box run of world w at micro_separation D on the (dense) bed: 0, or -1 with err. */
static int bed_strength(const val_plan *p, const val_result *res, int w, double D, int dense,
                        bed_strength_t *st, char *err, size_t n) {
    for (int i = 0; i < p->n; i++) {
        const val_run *r = &p->runs[i];
        if (!r->param[P_BOX] || r->param[P_WORLD] != w || r->param[P_D] != D ||
            r->param[P_DENSE] != dense)
            continue;
        cJSON *j = res[i].ok ? val_run_json(&res[i], "strength.json") : NULL;
        const cJSON *e =
            j ? cJSON_GetArrayItem(cJSON_GetObjectItemCaseSensitive(j, "environments"), 0) : NULL;
        if (e) {
            st->cohesion = jnum(e, "cohesion"), st->cohesion_se = jnum(e, "cohesion_se");
            st->friction_angle = jnum(e, "friction_angle");
            st->friction_angle_se = jnum(e, "friction_angle_se");
            st->bed_void_ratio = jnum(e, "bed_void_ratio");
        }
        cJSON_Delete(j);
        if (e) return 0;
        return snprintf(err, n, "the shear box %s left no strength", r->label), -1;
    }
    return snprintf(err, n, "no shear box for %s at D = %g m", worlds[w], D), -1;
}

/* The load-settlement curves of the first run (the shipped footing), one per world. */
static int curves_chart(const val_plan *p, val_result *res, val_out *o) {
    static const unsigned colour[3] = {0x0072B2, 0xD55E00, 0x999999};
    static const char *const label[3] = {"Earth", "Moon", "Moon, no cohesion"};
    chart_desc *c = val_chart(o);
    if (!c || p->n < 1) return c ? 0 : -1;
    c->title = val_text(o, "load-settlement curves, %s", p->runs[0].label);
    c->x.label = "settlement (mm)";
    c->y.label = "bearing pressure (kPa)";
    for (int w = 0; w < (int)p->runs[0].param[P_WORLDS]; w++) {
        const double *t, *s, *q;
        const int m = val_run_probe(&res[0], worlds[w], "settlement", &t, &s);
        if (m <= 0 || val_run_probe(&res[0], worlds[w], "pressure", &t, &q) != m) continue;
        double *x = val_array(o, m), *y = val_array(o, m);
        if (!x || !y) return -1;
        for (int k = 0; k < m; k++) x[k] = 1e3 * s[k], y[k] = 1e-3 * q[k];
        c->series[c->n_series++] =
            (chart_series){.label = label[w], .colour = colour[w], .n = m, .x = x, .y = y, .line = 1};
    }
    return 0;
}

static int law(const val_plan *p, val_result *res, val_out *o, char *err, size_t n) {
    val_csv(o, "case,micro_separation,world,B,c,c_se,phi,phi_se,gamma,q_vesic,q_meyerhof,"
               "q_hansen,q_local,q_measured,measured_over_meyerhof,q_cal_low,q_cal_high");
    enum { MAXP = 16 };
    double *xs = val_array(o, MAXP), *xe = val_array(o, MAXP), *ys = val_array(o, MAXP);
    int wof[MAXP], np = 0;
    for (int i = 0; i < p->n; i++) {
        const val_run *r = &p->runs[i];
        if (r->param[P_BOX]) continue; /* read with the footings that need them */
        const double B = r->param[P_B], D = r->param[P_D];
        for (int w = 0; w < (int)r->param[P_WORLDS]; w++) {
            char where[96];
            snprintf(where, sizeof where, "%s, B = %g mm, D = %g m", worlds[w], B * 1e3, D);
            const double q = res[i].ok ? val_run_probe_last(&res[i], worlds[w], "q_ult") : NAN;
            if (p->quick) { /* the footing reached B/10 (q_ult is empty until it does) */
                val_check_range(o, r, where, "the footing plunges by B/10", q, 0, INFINITY,
                                "q_ult is read at a settlement of B/10: empty if not reached");
                bed_strength_t st;
                char why[200];
                if (w != 0) continue;
                /* the box's plumbing: a friction angle read back from its run (its c, from
                 * three points at 1-10 kPa on 100 coarse grains, scatters by 100-200 Pa) */
                if (bed_strength(p, res, 0, 1e-8, 0, &st, why, sizeof why))
                    val_check_missing(o, r, where, "Earth's bed: a frictional angle", why);
                else
                    val_check_range(o, r, where, "Earth's bed: a frictional angle",
                                    st.friction_angle, 25.0, 65.0,
                                    "the quick box's tau = c + sigma tan phi on the coarse bed: "
                                    "above the disks' repose angle (25 deg, the trench's slope) "
                                    "and below 65 deg");
                continue;
            }
            if (!res[i].ok) {
                val_check_missing(o, r, where, "q_ult within the N_gamma spread", "the run failed");
                continue;
            }
            bed_strength_t st;
            char why[200];
            if (bed_strength(p, res, w, box_d(w, D), (int)r->param[P_DENSE], &st, why,
                             sizeof why)) {
                val_check_missing(o, r, where, "q_ult within the N_gamma spread", why);
                continue;
            }
            prediction pr, pc, pp;
            const double gamma = RHO_S / (1 + st.bed_void_ratio) * g_of[w];
            predict(st.cohesion, st.friction_angle, gamma, B, &pr);
            /* the strength's standard errors carried through (Vesic's form, first order, c and
             * phi independent): part of the tolerance beside the factors' own spread */
            predict(st.cohesion + st.cohesion_se, st.friction_angle, gamma, B, &pc);
            predict(st.cohesion, st.friction_angle + st.friction_angle_se, gamma, B, &pp);
            const double se = hypot(pc.q_v - pr.q_v, pp.q_v - pr.q_v);
            /* the dense bed beside the calibrated biaxial envelope of the same density */
            prediction cal = {0};
            const int dense = r->param[P_DENSE] > 0;
            if (dense) predict(w == 1 ? CAL_C_MOON : 0.0, w == 1 ? CAL_PHI_MOON : CAL_PHI_EARTH,
                               gamma, B, &cal);
            const double lo = fmin(cal.q_h, fmin(cal.q_m, cal.q_v)),
                         hi = fmax(cal.q_h, fmax(cal.q_m, cal.q_v));
            val_csv(o, "%s,%g,%s,%g,%.5g,%.3g,%.4g,%.3g,%.5g,%.5g,%.5g,%.5g,%.5g,%.5g,%.4g,%.5g,%.5g",
                    r->label, D, worlds[w], B, pr.c, st.cohesion_se, pr.phi,
                    st.friction_angle_se, gamma, pr.q_v, pr.q_m, pr.q_h, pr.q_local, q,
                    q / pr.q_m, dense ? lo : NAN, dense ? hi : NAN);
            if (dense && D == 1e-8)
                val_check_range(o, r, where, "dense bed: q_ult within the calibration's spread", q,
                                lo, hi,
                                "c N_c + gamma B N_gamma / 2 with the 6000-disk biaxial envelope "
                                "at e = 0.23 (docs/model.md), N_gamma Hansen to Vesic");
            if (r->param[P_SLOW] > 0) continue; /* the rate case is compared in the CSV */
            val_check_range(o, r, where, "q_ult within the N_gamma spread", q,
                            fmin(pr.q_h, fmin(pr.q_m, pr.q_v)) - se,
                            fmax(pr.q_h, fmax(pr.q_m, pr.q_v)) + se,
                            "c N_c + gamma B N_gamma / 2 with the bed's c, phi: N_gamma of Brinch "
                            "Hansen 1970, Meyerhof 1963, Vesic 1973 (the factors' own spread), "
                            "widened by the strength's standard errors carried through");
            val_check_range(o, r, where, "q_ult between local and general shear", q,
                            fmin(pr.q_local, pr.q_v), fmax(pr.q_local, pr.q_v),
                            "Terzaghi 1943: a loose bed between local shear (2c/3, tan phi "
                            "2/3) and general shear (Vesic N_gamma)");
            if (np < MAXP) {
                const double a = fmin(pr.q_h, fmin(pr.q_m, pr.q_v)),
                             b = fmax(pr.q_h, fmax(pr.q_m, pr.q_v));
                xs[np] = 0.5 * (a + b) / 1e3, xe[np] = 0.5 * (b - a) / 1e3;
                ys[np] = q / 1e3, wof[np++] = w;
            }
        }
    }
    val_robust(o, "measured q_ult beside c N_c + gamma B N_gamma / 2 with the bed's measured c "
                  "and phi, at three cohesion levels and two widths");
    val_chart_title(o, "Bearing capacity of a strip footing: measured against predicted");
    if (curves_chart(p, res, o)) return snprintf(err, n, "out of memory for the chart"), -1;
    if (p->quick || np == 0) return 0;
    chart_desc *c = val_chart(o);
    c->title = "q_ult: measured against the N_gamma spread";
    c->x.label = "predicted q_ult (kPa): the three N_gamma's span";
    c->y.label = "measured q_ult at B/10 (kPa)";
    c->x.log = c->y.log = 1; /* the predictions span three decades, the measurements one */
    static const unsigned colour[3] = {0x0072B2, 0xD55E00, 0x999999};
    static const char *const label[3] = {"Earth", "Moon", "Moon, no cohesion"};
    double hi = 0;
    for (int k = 0; k < np; k++) hi = fmax(hi, fmax(xs[k] + xe[k], ys[k]));
    for (int w = 0; w < 3; w++) {
        double *x = val_array(o, np), *e = val_array(o, np), *y = val_array(o, np);
        int m = 0;
        for (int k = 0; k < np; k++)
            if (wof[k] == w) x[m] = xs[k], e[m] = xe[k], y[m++] = ys[k];
        if (m == 0) continue;
        c->series[c->n_series++] = (chart_series){.label = label[w], .colour = colour[w], .n = m,
                                                  .x = x, .y = y, .xerr = e,
                                                  .marker = CHART_MARKER_CIRCLE};
    }
    double *lx = val_array(o, 2), *ly = val_array(o, 2);
    lx[0] = ly[0] = 1.0;
    lx[1] = ly[1] = 1.05 * hi;
    c->series[c->n_series++] = (chart_series){.label = "measured = predicted", .colour = 0x333333,
                                              .n = 2, .x = lx, .y = ly, .line = 2};
    return 0;
}

const val_study val_study_footing = {
    "footing", "footing",
    "bearing capacity of a strip footing against c N_c + gamma B N_gamma / 2 (measured c, phi)",
    plan, law};
