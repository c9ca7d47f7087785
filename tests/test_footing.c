/* test_footing.c - the strip footing's bearing capacity (scenes/gallery/footing.scene, the
 * card's keys: a force servo with a rising target, the body probe's bearing capacity at a
 * settlement of B/10) at a coarse size, and the bearing capacity equation it is read against
 * (src/core/bearing.h):
 *
 * - The factors against the published tables: N_c, N_q and Vesic's (1973) N_gamma as Vesic
 *   tabulates them (reproduced in Das, Principles of Foundation Engineering, Table 3.3), and
 *   Meyerhof's (1963) and Brinch Hansen's (1970) N_gamma as Bowles (Foundation Analysis and
 *   Design, 1996, Table 4-4) does, at 20, 30 and 40 deg. A factor off by two, or one source's
 *   form given for another's, fails here.
 * - The footing on a coarse Earth bed (cohesionless: no van der Waals, c = 0): the servo loads
 *   it until it plunges by B/10; the probe's q_ult is the largest bearing pressure up to the
 *   first sample at a settlement of B/10 (recomputed here from the pressure and settlement
 *   series, so a probe reading another settlement or never stopping fails); and the capacity,
 *   the mean of two seeds, lies in Terzaghi's (1943) bracket for a loose bed: above local shear
 *   (c* = 2c/3, tan phi* = (2/3) tan phi, the lowest of the three N_gamma) and below general
 *   shear (the largest), with the bed's phi.
 *
 * The coarse size: 2-3 mm grains (mean diameter d = 5 mm), the card's box (0.225 m wide, 5 B;
 * the bed 0.1125 m deep, 2.5 B) and footing (B = 45 mm = 9 d), ~950 grains, the card's
 * material (kn = 2e8 Pa). At B = 9 d the footing still fails by shear under it, but in steps:
 * the load-settlement curve is a staircase of holds and slips a few tenths of a millimetre
 * long (at 15 d, the card, it is smooth), so one seed's q_ult scatters far more than the
 * card's. Measured while writing this test (9 seeds, 1-9, the load at B/10): 23 to 84 kPa,
 * mean 53, standard deviation 23 kPa (43 %); the coarse bed is also denser than the card's
 * (e = 0.30-0.32 against 0.35).
 *
 * The bed's phi: the quick shear box of the same bed (`regolith strength FILE --quick
 * --stress="1000 3000 10000"` on the scene below at seeds 2-9; seed 1's sample did not come to
 * rest under the lid), the line through the origin (c = 0: no adhesion on Earth) of those 8
 * seeds' 24 points: phi = 47.4 deg, the seeds' standard deviation 7.1 deg, the mean's standard
 * error 2.5 deg. One quick box of 85 grains at this size reads anywhere from 36 to 58 deg
 * (seeds 4 and 6; its sample consolidates to e = 0.21-0.27, denser than the bed), so the test
 * does not measure phi itself: a single reading would move the bracket's upper end by a
 * factor of ten or more. The bracket's ends
 * are taken at phi -+ 2 standard errors (42.4 and 52.4 deg): 10 kPa to 0.9 MPa for this bed.
 *
 * What the bracket catches, and what not: a footing that is not loaded (q_ult empty, or the
 * seating load), a capacity read at B/100 (about 6 kPa here: below local shear); not an
 * N_gamma off by two, which the tables above catch: at this size the general-shear equation
 * itself is not met (the coarse bed's 53 kPa is a quarter of it at phi = 47.4 deg: the loose
 * bed's punching and local shear, docs/gallery.md "Footing"), so no check closer than
 * Terzaghi's bracket is honest here. */
#include "test_util.h"

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "bearing.h"

static char tmp[256], scene_path[400];
static char out[65536];
#define run(...) test_run(out, sizeof out, __VA_ARGS__)

#define B_WIDTH    0.045  /* m, the footing (body 1's points) */
#define SETTLEMENT 0.0045 /* m, B/10: the probe's criterion */
#define SEATING    1000.0 /* Pa, the servo's first target */
#define RHO_S      3100.0 /* kg/m^3, the grains */
#define PHI_BED    47.4   /* deg, the bed's quick shear box (above) */
#define PHI_BED_SE 2.5    /* deg, its standard error over 8 seeds */

/* The card's scene at the coarse size, on Earth only. */
static const char footing_scene[] =
    "[scene]\nname = footing_test\ntype = free\nseed = 7\n"
    "[environment]\npreset = earth\n"
    "[material]\ndensity = 3100\nkn = 2e8\nmu = 0.8\nbeta = 2\nzeta_n = 0.3\n"
    "local_damping = 0\n"
    "[bed]\nregion = 0.001 0.001 0.224 0.26\nradius_min = 2.0e-3\nradius_max = 3.0e-3\n"
    "count = 1300\nsettle_time = 1.0\nremove = -1 0.1125 1 1\n"
    "[wall]\npoints = 0 0.27  0 0  0.225 0  0.225 0.27\nmu = 0.5\n"
    "[body]\nshape = polyline\npoints = 0.09 0  0.135 0  0.135 0.015  0.09 0.015  0.09 0\n"
    "above_bed = 0.0005\ndrive = force\npressure = 1000\npressure_rate = 2e5\n"
    "max_speed = 0.02\npress_depth = 0.009\nmu = 0.8\n"
    "[probe]\nname = pressure\ntype = body\nbody = 1\nmeasure = pressure\n"
    "[probe]\nname = settlement\ntype = body\nbody = 1\nmeasure = sinkage\n"
    "[probe]\nname = target\ntype = body\nbody = 1\nmeasure = target\n"
    "[probe]\nname = q_ult\ntype = body\nbody = 1\nmeasure = bearing\nsettlement = 0.0045\n"
    "[run]\nduration = 0.6\ndt_safety = 1.0\noutput_every = 1000000\ntrajectory = off\n"
    "[render]\ntime_interval = 0.0025\n";

static int setup(void **state) {
    (void)state;
    if (test_dir_make(tmp, sizeof tmp, "test_footing")) return -1;
    snprintf(scene_path, sizeof scene_path, "%s",
             test_dir_file(tmp, "footing.scene", footing_scene));
    return 0;
}

static int teardown(void **state) {
    (void)state;
    return test_dir_remove(tmp);
}

/* The factors at phi against the tables (one decimal: half a unit of the last digit). */
static void factors_at(double phi, double nc, double nq, double v, double m, double h) {
    bearing_factors f;
    bearing_factors_at(phi, &f);
    assert_close(f.n_c, nc, 0.05);
    assert_close(f.n_q, nq, 0.05);
    assert_close(f.n_g_vesic, v, 0.05);
    assert_close(f.n_g_meyerhof, m, 0.05);
    assert_close(f.n_g_hansen, h, 0.05);
}

static void factors_match_tables(void **st) {
    (void)st;
    factors_at(20, 14.8, 6.4, 5.4, 2.9, 2.9);
    factors_at(30, 30.1, 18.4, 22.4, 15.7, 15.1);
    factors_at(40, 75.3, 64.2, 109.4, 93.7, 79.5);
    /* phi -> 0: Prandtl's cohesive N_c = 2 + pi */
    bearing_factors f;
    bearing_factors_at(1e-9, &f);
    assert_close(f.n_c, 2 + M_PI, 1e-6);
    /* the equation: c N_c + gamma B N_gamma / 2, and local shear with c* = 2c/3 and
     * tan phi* = 2 tan phi / 3 (phi = 30 deg: phi* = 21.05 deg, N_c 15.8, Vesic N_gamma 6.2) */
    bearing_capacity q;
    bearing_surface(1000, 30, 20000, 0.1, &q);
    assert_close(q.vesic, 1000 * 30.14 + 1000 * 22.40, 10);
    assert_close(q.hansen, q.low, 0);
    assert_close(q.vesic, q.high, 0);
    bearing_factors l;
    bearing_factors_at(atan(2 * tan(M_PI / 6) / 3) * 180 / M_PI, &l);
    assert_close(q.local, 2000.0 / 3 * l.n_c + 1000 * l.n_g_vesic, 1e-6);
    assert_true(q.local_low < q.local && q.local < q.low);
}

typedef struct {
    double q_ult;    /* the probe's */
    double q_series; /* recomputed from the pressure and settlement series */
    double void_ratio;
} footing_run;

/* Run the footing at seed, read probes.csv and the bed's void ratio from the log. */
static footing_run run_footing(int seed) {
    char dir[400];
    snprintf(dir, sizeof dir, "%s/seed%d", tmp, seed);
    int rc = run("./regolith run %s --no-render -o %s --set scene.seed=%d", scene_path, dir, seed);
    if (rc != 0) {
        print_error("the footing run failed (exit %d):\n%s\n", rc, out);
        fail();
    }
    footing_run r = {NAN, NAN, NAN};
    const char *v = strstr(out, "void ratio ");
    assert_non_null(v);
    r.void_ratio = atof(v + strlen("void ratio "));
    char line[512];
    FILE *f = test_open_probes(dir, "time,environment,pressure,settlement,target,q_ult\n");
    double best = -INFINITY;
    int reached = 0;
    while (fgets(line, sizeof line, f)) {
        double t, p, s, tg;
        char env[32], q[64] = "";
        int n = sscanf(line, "%lf,%31[^,],%lf,%lf,%lf,%63s", &t, env, &p, &s, &tg, q);
        assert_true(n >= 5);
        if (!reached) {
            if (p > best) best = p;
            if (s >= SETTLEMENT) reached = 1, r.q_series = best;
        }
        if (n == 6 && q[0]) r.q_ult = atof(q);
    }
    fclose(f);
    return r;
}

static void footing_between_local_and_general(void **st) {
    (void)st;
    /* the card's seed and the next (83 and 74 kPa: the upper half of the nine seeds' 23-84;
     * the bracket's lower end, 10 kPa, is below all nine) */
    static const int seeds[2] = {7, 8};
    double sum = 0, e = 0;
    for (int k = 0; k < 2; k++) {
        footing_run r = run_footing(seeds[k]);
        /* it plunged by B/10 within the run, under a load the servo raised */
        if (!isfinite(r.q_ult) || !(r.q_ult > 3 * SEATING)) {
            print_error("seed %d: q_ult %g Pa: the footing did not reach B/10 under a rising "
                        "load\n",
                        seeds[k], r.q_ult);
            fail();
        }
        /* the probe's criterion: the largest pressure up to the first sample at B/10 */
        assert_close(r.q_ult, r.q_series, 1e-9 * r.q_series);
        sum += r.q_ult, e += r.void_ratio;
    }
    const double q = sum / 2, gamma = RHO_S / (1 + e / 2) * 9.81;
    bearing_capacity lo, hi;
    bearing_surface(0, PHI_BED - 2 * PHI_BED_SE, gamma, B_WIDTH, &lo);
    bearing_surface(0, PHI_BED + 2 * PHI_BED_SE, gamma, B_WIDTH, &hi);
    if (!(q >= lo.local_low && q <= hi.high)) {
        print_error("q_ult %.4g Pa (two seeds' mean; gamma %.4g N/m^3) outside Terzaghi's "
                    "bracket %.4g (local shear, phi %.1f) to %.4g Pa (general, phi %.1f)\n",
                    q, gamma, lo.local_low, PHI_BED - 2 * PHI_BED_SE, hi.high,
                    PHI_BED + 2 * PHI_BED_SE);
        fail();
    }
    printf("footing: q_ult %.1f kPa (two seeds), Terzaghi's bracket %.1f to %.1f kPa\n", q / 1e3,
           lo.local_low / 1e3, hi.high / 1e3);
}

int main(void) {
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(factors_match_tables),
        cmocka_unit_test(footing_between_local_and_general),
    };
    return cmocka_run_group_tests(tests, setup, teardown);
}
