/* test_field.c - the field-scale blocks of the trench's threshold: a bed compacted to a target
 * void ratio ([bed] void_ratio: friction decay under gravity, measured in the interior), and
 * the gravity ramp ([run] gravity_ramp) finding a cohesive wall's failure, set beside the same
 * wall cut at a fixed g below and above it. Reduced sizes: a few hundred grains. */
#include "test_util.h"

#include <math.h>
#include <string.h>
#include <unistd.h>

#include "scene.h"
#include "probe.h"
#include "scene_bed.h"

static char dir[256];

static int setup(void **state) {
    (void)state;
    return test_dir_make(dir, sizeof dir, "test_field");
}

static int teardown(void **state) {
    (void)state;
    return test_dir_remove(dir);
}

static scene S;

static int load(const char *text, const char *const *sets, int n_sets, char *err, size_t n) {
    const char *path = test_dir_file(dir, "t.scene", text);
    return scene_load(path, sets, n_sets, &S, err, n);
}

/* 400 grains of 1 to 2 mm in a box 8 cm wide, the lunar material's friction and rolling
 * resistance, soft (kn 1e6: the bed's own weight is what compacts it). */
static const char *small_bed =
    "[scene]\ntype = free\nseed = 5\n"
    "[material]\nkn = 1e6\nmu = 0.8\nbeta = 2\nzeta_n = 0.3\nlocal_damping = 0\n"
    "[bed]\nregion = 0.001 0.001 0.079 0.1\nradius_min = 1e-3\nradius_max = 2e-3\ncount = 400\n"
    "[wall]\npoints = 0 0.12  0 0  0.08 0  0.08 0.12\n"
    "[run]\nduration = 0.01\ndt_safety = 0.5\n";

/* The void ratio of the returned grains in the window, measured again independently (a point
 * grid, scene_bed_area_fraction): e = 1 / phi - 1. */
static double grid_void_ratio(const scene_particles *p, const double *win) {
    const double phi = scene_bed_area_fraction(p, win, 300, 300);
    return 1.0 / phi - 1.0;
}

static void compaction_reaches_its_target(void **st) {
    (void)st;
    char err[2048] = "";
    const char *sets[] = {"bed.void_ratio=0.24"};
    assert_int_equal(load(small_bed, sets, 1, err, sizeof err), 0);
    scene_particles p;
    scene_bed_info info;
    if (scene_bed_particles(&S, 0, &p, &info, err, sizeof err)) {
        print_error("%s\n", err);
        fail();
    }
    assert_true(info.has_void);
    /* the deposit with the material's friction is looser than the target (else nothing was
     * tested): frictional disks jam near e = 0.3 */
    assert_true(info.compaction.e_deposit > 0.24 + 0.02);
    assert_true(info.compaction.stages >= 1);
    assert_close(info.compaction.e_final, 0.24, 0.01);
    /* the same grains measured on a grid: the clipped-disk measure agrees to the grid's
     * resolution (a point of 1/300 of the window) */
    assert_close(grid_void_ratio(&p, info.compaction.window), info.compaction.e_final, 0.005);
    /* the friction was restored: the compacted bed stands at rest with the material's own */
    assert_true(info.compaction.mu_final < 0.8);
    scene_particles_free(&p);
}

static void unreachable_targets_are_refused(void **st) {
    (void)st;
    char err[2048] = "";
    scene_particles p;
    /* denser than disks pack: even frictionless they rest near e = 0.19 */
    const char *dense[] = {"bed.void_ratio=0.13"};
    assert_int_equal(load(small_bed, dense, 1, err, sizeof err), 0);
    assert_int_equal(scene_bed_particles(&S, 0, &p, NULL, err, sizeof err), -1);
    test_expect_in(err, "void_ratio = 0.130 was not reached");
    test_expect_in(err, "even without friction");
    /* looser than the deposit: compaction cannot loosen */
    const char *loose[] = {"bed.void_ratio=0.5"};
    assert_int_equal(load(small_bed, loose, 1, err, sizeof err), 0);
    assert_int_equal(scene_bed_particles(&S, 0, &p, NULL, err, sizeof err), -1);
    test_expect_in(err, "looser than this bed deposits");
    /* outside any packing of disks: refused when the scene is read, with its line */
    const char *absurd[] = {"bed.void_ratio=0.05"};
    assert_int_equal(load(small_bed, absurd, 1, err, sizeof err), -1);
    test_expect_in(err, "void_ratio = 0.05 is impossible");
    const char *window[] = {"bed.void_window=0 0 0.05 0.05"};
    assert_int_equal(load(small_bed, window, 1, err, sizeof err), -1);
    test_expect_in(err, "give [bed] void_ratio too");
}

static void ramp_keys_are_checked(void **st) {
    (void)st;
    char err[2048] = "";
    const char *no_rate[] = {"run.ramp_probe=crest"};
    assert_int_equal(load(small_bed, no_rate, 1, err, sizeof err), -1);
    test_expect_in(err, "give [run] gravity_ramp");
    const char *no_probe[] = {"run.gravity_ramp=1", "run.ramp_drop=0.004"};
    assert_int_equal(load(small_bed, no_probe, 2, err, sizeof err), -1);
    test_expect_in(err, "needs ramp_probe");
    const char *bad_probe[] = {"run.gravity_ramp=1", "run.ramp_drop=0.004", "run.ramp_probe=crest"};
    assert_int_equal(load(small_bed, bad_probe, 3, err, sizeof err), -1);
    test_expect_in(err, "ramp_probe = 'crest' is not a [probe] of this scene");
}

/* A wall 4 cm tall of 1.5-3 mm grains with a weak adhesion (D = 3e-8 m: Fv0 1/27 of the
 * shipped Moon's), cut in a bed deposited once under Earth gravity; both worlds, Earth's ends
 * at its first failure. */
static const char *wall_scene =
    "[scene]\nname = wall\ntype = free\nseed = 3\ncompare = earth moon\n"
    "[environment]\nmicro_separation = 3e-8\n"
    "[material]\ndensity = 3100\nkn = 3e7\nmu = 0.8\nbeta = 2\nzeta_n = 0.3\n"
    "local_damping = 0\n"
    "[bed]\nregion = 0.001 0.001 0.119 0.12\nradius_min = 1.5e-3\nradius_max = 3e-3\n"
    "count = 260\nsettle = shared\nsettle_time = 0.6\nremove = 0.06 -0.01 0.2 0.2\n"
    "[wall]\npoints = 0 0.06  0 0  0.12 0\nmu = 0.5\n"
    "[wall]\nfrom = 0.12 0\nto = 0.12 0.06\nmu = 0.5\n"
    "[probe]\nname = crest\ntype = height\nrange = 0.04 0.06\nbins = 4\nevery = 1000\n"
    "[run]\nduration = 4\ntrajectory = off\ndt_safety = 1.0\nramp_probe = crest\n"
    "ramp_drop = 0.0045\n";

/* Runs the wall with the given [run] ramp overrides; returns the Moon's row of ramp.csv:
 * failed (0/1), n_fail, H, and its void ratios e[0..7] (e_start ... e_back_before). */
static double wall_e[8];
static void run_wall(const char *ramp, int *failed, double *n_fail, double *H) {
    const char *path = test_dir_file(dir, "wall.scene", wall_scene);
    static char out[65536];
    int rc = test_run(out, sizeof out, "./regolith run %s --no-render --quiet -o %s/w %s", path,
                      dir, ramp);
    if (rc) {
        print_error("regolith exited %d:\n%s\n", rc, out);
        fail();
    }
    char csv[512];
    snprintf(csv, sizeof csv, "%s/w/ramp.csv", dir);
    size_t len;
    char *text = test_read_file(csv, &len);
    assert_non_null(text);
    const char *m = strstr(text, "\nmoon,");
    assert_non_null(m);
    double v[19] = {0};
    int k = 0;
    for (const char *q = m + 5; q && k < 19; q = strchr(q + 1, ','))
        v[k++] = q[1] == ',' || q[1] == '\n' || q[1] == '\r' ? NAN : strtod(q + 1, NULL);
    assert_true(k >= 7);
    *H = v[5];
    *failed = v[6] == 1.0;
    *n_fail = k >= 11 ? v[8] : NAN;
    for (int j = 0; j < 8; j++) wall_e[j] = k == 19 ? v[11 + j] : NAN;
    free(text);
}

static void ramp_finds_the_walls_failure(void **st) {
    (void)st;
    int failed;
    double n_ramp, H;
    /* the ramp: from a quarter of the Moon's g, rising e-fold per second */
    run_wall("--set run.gravity_ramp=1 --set run.ramp_start=0.25 --set run.ramp_hold=0.2", &failed,
             &n_ramp, &H);
    assert_true(failed);
    assert_true(n_ramp > 0.25 && H > 0.035 && H < 0.06);
    /* the standing block's void ratio, at the start and before the failure: a packing of disks
     * (above the densest, e = 2 sqrt(3) / pi - 1 = 0.1027, and below 1) */
    for (int j = 0; j < 8; j++)
        if (!(wall_e[j] > 0.1027 && wall_e[j] < 1.0)) {
            print_error("ramp.csv void ratio %d: %g\n", j, wall_e[j]);
            fail();
        }
    /* the same wall cut at a fixed g (a ramp too slow to move: 1e-6 per second, for 0.6 s,
     * some six of the wall's own times sqrt(H / g)): it stands at 0.4 of the ramp's g_fail and
     * fails at 1.5 times it (the instant cut loads it dynamically, so well below and above) */
    char set[256];
    int f_lo, f_hi;
    double n_lo, n_hi, H2;
    snprintf(set, sizeof set,
             "--set run.gravity_ramp=1e-6 --set run.ramp_start=%.6g --set run.duration=0.6",
             0.4 * n_ramp);
    run_wall(set, &f_lo, &n_lo, &H2);
    assert_close(H2, H, 1e-12); /* the same bed and cut */
    if (f_lo) {
        print_error("the wall failed at a fixed 0.4 g_fail (the ramp's n_fail %.3g)\n", n_ramp);
        fail();
    }
    snprintf(set, sizeof set,
             "--set run.gravity_ramp=1e-6 --set run.ramp_start=%.6g --set run.duration=0.6",
             1.5 * n_ramp);
    run_wall(set, &f_hi, &n_hi, &H2);
    if (!f_hi) {
        print_error("the wall stood at a fixed 1.5 g_fail (the ramp's n_fail %.3g)\n", n_ramp);
        fail();
    }
}

/* Grains placed by hand on a square lattice of spacing 2 r (r = 1 mm) under a profile
 * y_top(x): a vertical step and a 35-degree slope; the face probe against the geometry. */
static double face_of(double (*top)(double), double x0, double x1, int nb) {
    static double x[20000], y[20000], r[20000], scratch[256];
    int n = 0;
    const double rad = 1e-3;
    for (double cx = rad; cx < 0.2; cx += 2 * rad)
        for (double cy = rad; cy + rad <= top(cx) && n < 20000; cy += 2 * rad, n++)
            x[n] = cx, y[n] = cy, r[n] = rad;
    const probe_view v = {n, 1, x, y, r, 3100, 0, NULL, NULL, NULL, NULL};
    return probe_face_angle(&v, x0, x1, nb, scratch);
}
static double step_top(double x) { return x < 0.1 ? 0.08 : 0.002; }
static double slope_top(double x) {
    const double y = 0.08 - (x - 0.06) * tan(35.0 * M_PI / 180.0);
    return x < 0.06 ? 0.08 : (y < 0.002 ? 0.002 : y);
}

static void face_probe_reads_a_wall_and_a_slope(void **st) {
    (void)st;
    /* a vertical step 8 cm tall over 1 cm bins: atan(H / w) within a grain's discreteness */
    const double step = face_of(step_top, 0.04, 0.19, 15);
    assert_true(step > 80.0 && step <= 90.0);
    /* a 35 degree slope, the lattice's steps of one diameter: within 2 degrees */
    assert_close(face_of(slope_top, 0.04, 0.19, 15), 35.0, 2.0);
}

int main(void) {
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(compaction_reaches_its_target),
        cmocka_unit_test(unreachable_targets_are_refused),
        cmocka_unit_test(ramp_keys_are_checked),
        cmocka_unit_test(face_probe_reads_a_wall_and_a_slope),
        cmocka_unit_test(ramp_finds_the_walls_failure),
    };
    return cmocka_run_group_tests(tests, setup, teardown);
}
