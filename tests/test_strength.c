/* test_strength.c - the shear box and regolith strength (src/core/strength.h, shear_box.h):
 * the fit's standard errors against a known line; a measurement of a small Earth bed that
 * matches the bed's void ratio and whose envelope lies where plane-strain plasticity puts a
 * direct shear envelope against the biaxial one of a sample at the same void ratio; the cache
 * (a second call reads it, a changed material misses it); a compacted bed's sample brought to
 * the bed's void ratio in the box; bad input refused with exit 2. */
#include "test_util.h"

#include <time.h>

#include "bx_strength.h"
#include "bx_test.h"
#include "scene.h"
#include "scene_build.h"
#include "strength.h"

static char tmp[256], cache[400], scene_path[400];
static char out[65536];
#define run(...)          test_run(out, sizeof out, __VA_ARGS__)
#define expect_in(needle) test_expect_in(out, needle)

/* A small Earth bed of the lunar grains, soft (kn 3e6, as scenes/gallery/_blocks.scene: at
 * 2.4 kPa the overlaps stay below 0.2 % of a radius) so the step is long: 500 grains, 47 mm
 * deep, 98 mm wide, wide enough for the quick box (48 mm) to be cut from its middle. */
static const char bed_scene[] = "[scene]\nname = strength_test\ntype = free\nseed = 3\n"
                                "[environment]\npreset = earth\n"
                                "[material]\ndensity = 3100\nkn = 3e6\nmu = 0.5\nbeta = 2\n"
                                "zeta_n = 0.3\nlocal_damping = 0\n"
                                "[bed]\nregion = 0.001 0.001 0.099 0.12\nradius_min = 1.0e-3\n"
                                "radius_max = 2.0e-3\ncount = 500\nsettle_time = 0.6\n"
                                "[wall]\npoints = 0 0.13  0 0  0.1 0  0.1 0.13\nmu = 0.5\n"
                                "[run]\nduration = 0.1\n";

/* The normal stresses: above the upper half's weight (12 mm of bed, about 280 Pa on Earth). */
static const double sigma[3] = {600, 1200, 2400};

static int setup(void **state) {
    (void)state;
    if (test_dir_make(tmp, sizeof tmp, "test_strength")) return -1;
    snprintf(cache, sizeof cache, "%s/cache", tmp);
    snprintf(scene_path, sizeof scene_path, "%s", test_dir_file(tmp, "bed.scene", bed_scene));
    return 0;
}

static int teardown(void **state) {
    (void)state;
    return test_dir_remove(tmp);
}

static void load(scene *s, const char *set) {
    char err[1024];
    const char *sets[1] = {set};
    if (scene_load(scene_path, sets, set ? 1 : 0, s, err, sizeof err)) fail_msg("%s", err);
}

/* Least squares through points on a line gives the line and zero errors; a point moved by d
 * gives the textbook standard errors (computed here by hand for 4 points). */
static void fit_known_line(void **st) {
    (void)st;
    const double s[4] = {100, 200, 300, 400}, t[4] = {150, 250, 350, 450};
    double c, cse, phi, phise;
    assert_int_equal(strength_fit(s, t, 4, &c, &cse, &phi, &phise), 0);
    assert_close(c, 50, 1e-9);
    assert_close(phi, 45, 1e-9);
    assert_close(cse, 0, 1e-9);
    /* by hand: Sxx = 50000, Sxy = 49500, b = 0.99, a = 302.5 - 0.99 x 250 = 55; residuals
     * -4, 7, -2, -1, s^2 = 70 / 2; se(a) = sqrt(35 (1/4 + 250^2 / 50000)) = sqrt(52.5),
     * se(b) = sqrt(35 / 50000) */
    const double t2[4] = {150, 260, 350, 450};
    assert_int_equal(strength_fit(s, t2, 4, &c, &cse, &phi, &phise), 0);
    assert_close(tan(phi * M_PI / 180), 0.99, 1e-12);
    assert_close(c, 55.0, 1e-9);
    assert_close(cse, sqrt(52.5), 1e-9);
    assert_close(phise, sqrt(35.0 / 50000.0) / (1 + 0.99 * 0.99) * 180 / M_PI, 1e-12);
    assert_int_equal(strength_fit(s, t, 1, &c, &cse, &phi, &phise), -1);
    /* Rankine: (4 c / gamma) tan(45 + phi / 2); phi = 0: 4 c / gamma */
    assert_close(strength_critical_height(1000, 0, 4000), 1.0, 1e-12);
}

static strength_result first; /* the measurement the cache and envelope tests share */

static void measure_then_cache(void **st) {
    (void)st;
    static scene s;
    load(&s, NULL);
    strength_options o;
    strength_options_default(&o);
    o.cache_dir = cache;
    o.quick = 1;
    o.quiet = 1;
    char err[1024];
    if (strength_measure_opt(&s, "earth", sigma, 3, &o, &first, err, sizeof err))
        fail_msg("%s", err);
    assert_int_equal(first.from_cache, 0);
    assert_int_equal(first.n, 3);
    assert_string_equal(first.sample, "cut from the bed");
    /* the sample is the bed's own packing: each test's interior within 0.01 of the bed's */
    for (int i = 0; i < 3; i++) assert_close(first.p[i].void_ratio, first.bed_void_ratio, 0.01);
    /* the second call reads the cache: the same numbers, nothing run, well under a second */
    strength_result again;
    struct timespec a, b;
    clock_gettime(CLOCK_MONOTONIC, &a);
    assert_int_equal(strength_measure_opt(&s, "earth", sigma, 3, &o, &again, err, sizeof err), 0);
    clock_gettime(CLOCK_MONOTONIC, &b);
    assert_int_equal(again.from_cache, 1);
    assert_lt((b.tv_sec - a.tv_sec) + 1e-9 * (b.tv_nsec - a.tv_nsec), 1.0);
    assert_string_equal(again.key, first.key);
    assert_close(again.cohesion, first.cohesion, 1e-9 * fabs(first.cohesion) + 1e-9);
    assert_close(again.friction_angle, first.friction_angle, 1e-9);
    for (int i = 0; i < 3; i++) assert_close(again.p[i].tau_peak, first.p[i].tau_peak, 1e-6);
}

/* A changed material is another key: measured, not read. */
static void changed_material_misses(void **st) {
    (void)st;
    static scene s;
    load(&s, "material.mu=0.6");
    strength_options o;
    strength_options_default(&o);
    o.cache_dir = cache;
    o.quick = 1;
    o.quiet = 1;
    strength_result r;
    char err[1024];
    if (strength_measure_opt(&s, "earth", sigma, 3, &o, &r, err, sizeof err)) fail_msg("%s", err);
    assert_int_equal(r.from_cache, 0);
    assert_string_not_equal(r.key, first.key);
}

/* The envelope against a biaxial test of the same grains at the same void ratio.
 *
 * The law (Davis 1968; Rowe 1969; Potts, Dounias & Vaughan 1987): in plane strain, a direct
 * shear box's horizontal plane is not the Mohr-Coulomb failure plane. A soil with friction
 * angle phi and dilation angle psi mobilises on it tan(phi_ds) = sin(phi) cos(psi) / (1 -
 * sin(phi) sin(psi)): between sin(phi) (psi = 0, shearing at constant volume) and tan(phi)
 * (psi = phi). The shear box's envelope must lie inside those bounds drawn from the biaxial
 * one. The tolerance: two standard errors of each fit (their residual scatter over three
 * stresses), combined. Earth's cohesion is zero within two of its own standard errors (no
 * adhesion: what cohesion a fit finds is the scatter's). */
static void envelope_against_biaxial(void **st) {
    (void)st;
    static scene s;
    load(&s, NULL);
    double bs[3], bt[3];
    for (int i = 0; i < 3; i++) {
        bx_config c;
        bx_config_defaults(&c);
        c.particles = 300;
        c.radius_min = s.bed.radius_min;
        c.radius_max = s.bed.radius_max;
        c.void_ratio = first.void_ratio;
        c.void_ratio_tolerance = 0.005;
        c.aspect = 1.5;
        c.seed = 5;
        c.sigma3 = sigma[i];
        /* I = rate d sqrt(rho / sigma3) = 0.15 x 3e-3 x 2.3 = 1e-3 at 600 Pa, as quasi-static
         * as the shear box's */
        c.strain_rate = 0.15;
        c.max_axial_strain = 0.06;
        scene_material(&s, &c.mat);
        c.mat.local_damping = 0.1;
        scene_env(&s, &c.env);
        /* without gravity: at 600 Pa a 300-grain sample of 3 mm grains would weigh more than
         * its confinement (2400 kg/m^3 x 9.81 x 75 mm = 1.8 kPa) and settle instead of being
         * confined; the envelope at these stresses does not need the weight */
        c.env.gx = c.env.gy = 0.0;
        c.threads = 1;
        bx_result r;
        memset(&r, 0, sizeof r);
        if (bx_run(&c, &r, NULL, NULL, 0)) fail_msg("biaxial at %g Pa: %s", sigma[i], r.err);
        bx_summary sum;
        bx_summarize(r.rows, r.n_rows, sigma[i], r.void_ratio_initial, &sum);
        bs[i] = sum.peak_s;
        bt[i] = sum.peak_t;
        bx_result_free(&r);
    }
    /* t = s sin(phi) + c cos(phi): the same least squares, slope sin(phi) */
    double a, ase, ang, angse;
    assert_int_equal(strength_fit(bs, bt, 3, &a, &ase, &ang, &angse), 0);
    const double sb = tan(ang * M_PI / 180), sb_se = angse * M_PI / 180 * (1 + sb * sb);
    const double phi_bx = asin(sb);
    const double tds = tan(first.friction_angle * M_PI / 180);
    const double tds_se = first.friction_angle_se * M_PI / 180 * (1 + tds * tds);
    /* d tan(phi) / d sin(phi) = 1 / cos^3(phi) */
    const double tol_lo = 2 * hypot(tds_se, sb_se),
                 tol_hi = 2 * hypot(tds_se, sb_se / pow(cos(phi_bx), 3));
    print_message("biaxial phi %.1f deg (sin %.3f +- %.3f), shear box phi_ds %.1f +- %.1f deg "
                  "(tan %.3f), c_ds %.0f +- %.0f Pa\n",
                  phi_bx * 180 / M_PI, sb, sb_se, first.friction_angle, first.friction_angle_se,
                  tds, first.cohesion, first.cohesion_se);
    assert_true(tds >= sb - tol_lo);
    assert_true(tds <= tan(phi_bx) + tol_hi);
    assert_true(fabs(first.cohesion) <= 2 * first.cohesion_se + 1e-9);
}

/* Bad input: a clear message and exit 2, nothing run. */
/* A compacted bed's sample is compacted again in the box to the bed's target void ratio
 * (shear_box.c, compact_in_box: friction lowered by stages under the lid). A sample deposited
 * in the box as the loose bed is (e about 0.29 consolidated) is given a target 0.04 denser:
 * the consolidated interior must reach it within 0.01 (the tolerance the bed's compaction and
 * the strength are held to), having started looser, with the friction lowered to get there
 * and restored after (the sample is then sheared with the material's own). */
static void box_compacts_to_target(void **st) {
    (void)st;
    static scene s;
    load(&s, NULL);
    shear_box_config c;
    shear_box_config_default(&s, &c);
    c.width *= 0.6;
    c.height = 0.5 * c.width;
    c.max_displacement = 0.02; /* the compaction is the point, not the shear */
    shear_box_sample smp;
    shear_box_result loose, dense;
    char err[1024];
    if (shear_box_deposit(&s, &c, &smp, err, sizeof err)) fail_msg("%s", err);
    if (shear_box_run(&s, &c, &smp, sigma[1], &loose, NULL, NULL, err, sizeof err))
        fail_msg("%s", err);
    assert_true(isnan(loose.compacted_from)); /* no target: tested as placed */
    c.target_void_ratio = loose.void_ratio - 0.04;
    if (shear_box_run(&s, &c, &smp, sigma[1], &dense, NULL, NULL, err, sizeof err))
        fail_msg("%s", err);
    assert_true(dense.compacted_from > c.target_void_ratio + 0.02);
    assert_true(dense.mu_final < 1.0);
    assert_close(dense.void_ratio, c.target_void_ratio, 0.01);
    assert_true(dense.n_rows > 10); /* and it was sheared after */
    shear_box_result_free(&loose);
    shear_box_result_free(&dense);
    shear_box_sample_free(&smp);
}

static void bad_input(void **st) {
    (void)st;
    assert_int_equal(run("./regolith strength %s --stress \"-5 100 200\" --cache ''", scene_path),
                     2);
    expect_in("not above 0");
    assert_int_equal(run("./regolith strength %s --stress \"100 200\" --cache ''", scene_path), 2);
    expect_in("at least 3");
    assert_int_equal(run("./regolith strength %s --stress \"100 abc 300\"", scene_path), 2);
    expect_in("not a number");
    assert_int_equal(run("./regolith strength scenes/moon.scene"), 2);
    expect_in("has no [bed]");
    assert_int_equal(run("./regolith strength %s --env mars --cache ''", scene_path), 2);
    expect_in("environment 'mars'");
    assert_int_equal(run("./regolith strength %s --set material.mu=-1", scene_path), 2);
    expect_in("material.mu");
    /* a stress below the weight of the box's upper half cannot be tested, and says so */
    assert_int_equal(
        run("./regolith strength %s --quick --stress \"50 1000 2000\" --cache '' -o %s/o",
            scene_path, tmp),
        2);
    expect_in("weighs");
    /* a block past those the bed holds along its floor is bad input, and says how many */
    assert_int_equal(run("./regolith strength %s --quick --block 99 --stress \"600 1200 2400\" "
                         "--cache '' -o %s/o",
                         scene_path, tmp),
                     2);
    expect_in("blocks of the box's sample");
    /* blocks are cut only beside a cut that reaches down into them: a trench leaving 48 mm of
     * the 98 mm bed standing holds no quick block (48 mm plus two largest grains a side) */
    assert_int_equal(run("./regolith strength %s --quick --block 1 --stress \"600 1200 2400\" "
                         "--set 'bed.remove=0.049 -0.01 0.2 0.2' --cache '' -o %s/o",
                         scene_path, tmp),
                     2);
    expect_in("standing part");
    expect_in("holds 0 blocks");
    assert_int_equal(run("./regolith strength %s --block 0", scene_path), 2);
    expect_in("--block");
    assert_int_equal(run("./regolith strength %s --inertial 2", scene_path), 2);
    expect_in("--inertial");
    assert_int_equal(run("./regolith strength %s --jobs x", scene_path), 2);
    expect_in("--jobs");
    assert_int_equal(run("./regolith strength"), 2);
    assert_int_equal(run("./regolith strength --help"), 0);
    expect_in("--stress");
    /* the API says the same */
    static scene s;
    load(&s, NULL);
    strength_result r;
    char err[1024];
    const double two[2] = {100, 200};
    assert_int_equal(strength_measure(&s, "earth", two, 2, NULL, &r, err, sizeof err), -1);
    test_expect_in(err, "at least 3");
}

int main(void) {
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(fit_known_line),           cmocka_unit_test(bad_input),
        cmocka_unit_test(measure_then_cache),       cmocka_unit_test(changed_material_misses),
        cmocka_unit_test(envelope_against_biaxial),
        cmocka_unit_test(box_compacts_to_target),
    };
    return cmocka_run_group_tests(tests, setup, teardown);
}
