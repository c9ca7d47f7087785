/* test_biaxial.c - a small biaxial test has the expected shape (q rises to a peak, the
 * sample dilates, sigma3 is held within 1 %), reaches its void ratio, agrees with the
 * Love-Weber stress, and is deterministic: the same run twice gives the same bytes (one
 * against two threads: tests/test_determinism.c). */
#include "test_util.h"

#include <string.h>

#include "bx_strength.h"
#include "bx_test.h"

static bx_config small(void) {
    bx_config c;
    bx_config_defaults(&c);
    c.particles = 300;
    c.void_ratio = 0.24;
    c.sigma3 = 10e3;
    c.strain_rate = 2.0;
    c.max_axial_strain = 0.06;
    c.output_every = 1000;
    c.seed = 5;
    /* A gentler material than the calibrated one: 300 grains of that fail in a few large slips
     * whose transients no servo follows within 1 % (the shipped 3000-grain scenes hold it;
     * their max_servo_error is in summary.json and README.md). */
    c.mat.mu = 0.5;
    c.mat.beta = 1.0;
    return c;
}

static bx_result first; /* shared by the determinism tests */

static void shape_of_a_small_test(void **state) {
    (void)state;
    bx_config c = small();
    int rc = bx_run(&c, &first, NULL, NULL, 0);
    if (rc) print_error("%s\n", first.err);
    assert_int_equal(rc, 0);
    /* void ratio reached */
    assert_close(first.void_ratio_initial, c.void_ratio, c.void_ratio_tolerance);
    /* Love-Weber stress of the consolidated sample agrees with the walls within 0.5 % */
    assert_rel(first.love_weber_sigma1, c.sigma3, 0.005);
    assert_rel(first.love_weber_sigma3, c.sigma3, 0.005);
    /* sigma3 held within 1 % on every row */
    assert_lt(first.max_servo_error, 0.01);
    for (int i = 0; i < first.n_rows; i++) assert_rel(first.rows[i].sigma3, c.sigma3, 0.01);
    bx_summary s;
    bx_summarize(first.rows, first.n_rows, c.sigma3, first.void_ratio_initial, &s);
    /* q rises to a peak well inside the test, then does not exceed it */
    assert_true(s.peak_axial_strain > 0.002 && s.peak_axial_strain < 0.9 * c.max_axial_strain);
    assert_true(s.peak_q > 2.0 * c.sigma3);
    const bx_row *r0 = &first.rows[0];
    assert_close(r0->q, 0.0, 0.02 * c.sigma3); /* starts isotropic */
    /* dilation follows: the volume grows (eps_v falls) from the peak to the end */
    int ip = 0;
    for (int i = 0; i < first.n_rows; i++)
        if (first.rows[i].q == s.peak_q) ip = i;
    const bx_row *end = &first.rows[first.n_rows - 1];
    assert_lt(end->volumetric_strain, first.rows[ip].volumetric_strain - 0.002);
    assert_true(s.max_dilatancy_deg > 2.0);
    assert_true(end->axial_strain >= c.max_axial_strain);
    /* mobilised friction angle is consistent with the stresses */
    assert_close(sin(s.peak_phi_deg * M_PI / 180), s.peak_t / s.peak_s, 1e-12);
}

static void same_run_same_bytes(void **state) {
    (void)state;
    bx_config c = small();
    bx_result again;
    assert_int_equal(bx_run(&c, &again, NULL, NULL, 0), 0);
    assert_int_equal(again.n_rows, first.n_rows);
    assert_memory_equal(again.rows, first.rows, (size_t)first.n_rows * sizeof *first.rows);
    bx_result_free(&again);
}

/* Mohr-Coulomb: t = s sin(phi) + c cos(phi) recovers the line it was given (weighted and not),
 * and the weighted fit follows the precise low-stress points where noise at high stress
 * would move the unweighted one. */
static void mohr_coulomb_fit(void **state) {
    (void)state;
    const double phi = 44.0 * M_PI / 180, coh = 900.0;
    double s[4], t[4];
    for (int i = 0; i < 4; i++) {
        s[i] = 5e3 * (i + 1);
        t[i] = s[i] * sin(phi) + coh * cos(phi);
    }
    bx_envelope e;
    assert_int_equal(bx_mohr_coulomb(s, t, 4, &e), 0);
    assert_close(e.friction_angle_deg, 44.0, 1e-9);
    assert_close(e.cohesion, 900.0, 1e-6);
    assert_close(e.fit_r2, 1.0, 1e-12);
    assert_int_equal(bx_mohr_coulomb_unweighted(s, t, 4, &e), 0);
    assert_close(e.friction_angle_deg, 44.0, 1e-9);
    assert_close(e.cohesion, 900.0, 1e-6);
    /* scatter proportional to s: +-2 % of t at each point, alternating */
    double tn[4];
    for (int i = 0; i < 4; i++) tn[i] = t[i] * (1 + (i % 2 ? 0.02 : -0.02));
    bx_envelope w, u;
    assert_int_equal(bx_mohr_coulomb(s, tn, 4, &w), 0);
    assert_int_equal(bx_mohr_coulomb_unweighted(s, tn, 4, &u), 0);
    assert_lt(fabs(w.cohesion - 900.0), fabs(u.cohesion - 900.0));
    t[1] += 100;
    assert_int_equal(bx_mohr_coulomb(s, t, 4, &e), 0);
    assert_true(e.fit_r2 < 1.0);
    assert_int_equal(bx_mohr_coulomb(s, t, 1, &e), -1);
}

/* Strong adhesion (D = 7.5 nm, Fv0 2.4 times the calibrated) on 400 disks at 2.5 kPa: packed
 * with it, the sample is at e = 0.2345 (measured) when the decaying friction has reached zero
 * and the compaction's usual time is up, just above e0 = 0.23. */
static bx_config sticky_sample(void) {
    bx_config c;
    bx_config_defaults(&c);
    c.particles = 400;
    c.void_ratio = 0.23;
    c.sigma3 = 2500;
    c.env.gy = -1.62;
    c.env.vdw = 1;
    c.env.hamaker = 4.3e-20;
    c.env.micro_separation = 7.5e-9;
    c.prep_only = 1;
    return c;
}

/* Prepare c (prep_only) and assert it reached its void ratio within its tolerance; returns
 * the void ratio reached. */
static double prepares_to_e0(const bx_config *c) {
    bx_result r;
    int rc = bx_run(c, &r, NULL, NULL, 0);
    if (rc)
        print_error("prepare_vdw %d, D %g m: %s\n", c->prepare_vdw, c->env.micro_separation, r.err);
    assert_int_equal(rc, 0);
    assert_close(r.void_ratio_initial, c->void_ratio, c->void_ratio_tolerance);
    const double e = r.void_ratio_initial;
    bx_result_free(&r);
    return e;
}

/* That state is accepted when it is within the tolerance of e0 (0.2345 against 0.23 +-
 * 0.005): the preparation does not demand the compaction's inner target e0 + 0.3 tol when no
 * friction is left to lower. */
static void frictionless_rest_within_tolerance(void **state) {
    (void)state;
    bx_config c = sticky_sample();
    assert_true(prepares_to_e0(&c) > c.void_ratio + 0.3 * c.void_ratio_tolerance);
}

/* A frictionless compaction that is still creeping denser when the friction has run out is
 * waited for, not stopped: with a tolerance of 0.003 the same sample, at e = 0.2345 at that
 * point, goes on to 0.23 +- 0.003 (it used to be reported as "come to rest at 0.2345"; it
 * takes 357,000 steps in all). And [sample] prepare_vdw = 0 (packed without adhesion, then
 * consolidated with it) reaches the same void ratio. */
static void compaction_waits_while_creeping(void **state) {
    (void)state;
    bx_config c = sticky_sample();
    c.void_ratio_tolerance = 0.003;
    for (int k = 0; k < 2; k++) {
        c.prepare_vdw = k == 0;
        prepares_to_e0(&c);
    }
}

/* Grown without adhesion, the growth is timed by the contacts' critical step, not by the
 * shorter one of the van der Waals tail that is not acting: timed by the tail (D = 6.5 nm) the
 * growth ran so fast that two disks overlapped 5 % and the run stopped as a blow-up (measured
 * with the code before, at these 400 disks and at 6000). */
static void growth_without_adhesion_keeps_its_time(void **state) {
    (void)state;
    bx_config c = sticky_sample();
    c.env.micro_separation = 6.5e-9;
    c.prepare_vdw = 0;
    prepares_to_e0(&c);
}

/* A time step above the critical estimate is refused unless asked for. */
static void unsafe_time_step_refused(void **state) {
    (void)state;
    bx_config c = small();
    c.dt_safety = 1.5;
    bx_result r;
    assert_int_equal(bx_run(&c, &r, NULL, NULL, 0), -1);
    assert_non_null(strstr(r.err, "dt_safety = 1.5 is above 1"));
    assert_non_null(strstr(r.err, "--unsafe"));
    bx_result_free(&r);
}

static int done(void **state) {
    (void)state;
    bx_result_free(&first);
    return 0;
}

int main(void) {
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(shape_of_a_small_test),
        cmocka_unit_test(same_run_same_bytes),
        cmocka_unit_test(mohr_coulomb_fit),
        cmocka_unit_test(frictionless_rest_within_tolerance),
        cmocka_unit_test(compaction_waits_while_creeping),
        cmocka_unit_test(growth_without_adhesion_keeps_its_time),
        cmocka_unit_test(unsafe_time_step_refused),
    };
    return cmocka_run_group_tests_name("biaxial test", tests, NULL, done);
}
