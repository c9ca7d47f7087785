/* test_sweep.c - `regolith sweep`: the [sweep] section's errors, the grid it
 * expands to, the cache that makes a sweep resumable, and the trends the paper reports,
 * asserted on measured runs of a reduced grid:
 *
 *   strength rises with mu and with beta; the Moon is stronger than the Earth at every
 *   confining stress; dense is stronger than loose; the cohesion is near zero without van
 *   der Waals; the lunar sample dilates more.
 *
 * The reduced grid: 1000 disks, e0 = 0.24, 4 % axial strain, confining 1.5, 3 and 6 kPa at
 * one inertial number; the Earth and Moon envelopes (three tests each) and three single Earth
 * tests at 3 kPa (mu 0.1, beta 0, e0 0.28) against the Earth centre (the calibrated mu and
 * beta), and the lunar-gravity envelope without van der Waals. Twelve tests, about 130 s of
 * CPU, two at a time through sweep_run_tests; then the same tests again, read back from the
 * cache. The margins (below) come from seeds 1 to 3 of this
 * very grid: each is at most half the smallest difference measured, and each assertion fails
 * if the trend is absent or reversed. */
#include "test_util.h"

#include <stdlib.h>
#include <string.h>
#include <unistd.h>

#include "scene.h"
#include "sweep_cache.h"
#include "sweep_grid.h"
#include "sweep_run.h"

/* Margins of the trend assertions. Measured over seeds 1, 2, 3 (REGOLITH_SWEEP_TEST_SEED):
 *   peak phi at 3 kPa, centre (mu 0.8, beta 2, e0 0.24): 45.82 44.89 42.92 deg
 *     mu 0.1: 15.73 14.64 17.12 (smallest gap 25.8 deg); beta 0: 22.17 23.68 22.78 (20.1);
 *     e0 0.28: 39.06 39.54 36.92 (5.4)
 *   peak q Moon / Earth at 1.5, 3, 6 kPa: 1.96 1.32 1.08 | 1.70 1.49 1.05 | 2.31 1.64 1.37
 *   envelope cohesion, Moon: 0.883 1.434 1.392 kPa; lunar gravity without van der Waals:
 *     -0.297 0.038 -0.173 kPa; Earth: -0.531 0.020 -0.140 kPa
 *   mean max dilatancy, Moon - Earth: 6.7 4.1 10.4 deg
 * Each margin is half (or less) of the smallest difference measured; "near zero" is below
 * half the smallest lunar cohesion. The cohesion without van der Waals is asserted at lunar
 * gravity: the Earth's own envelope at these low stresses is pulled below zero by the
 * sample's weight (rho g H / sigma3 = 0.4 at 1.5 kPa: its lowest peak is depressed), which
 * is a real effect of the Earth test, not adhesion. */
#define TREND_MU_MARGIN 10.0        /* deg */
#define TREND_BETA_MARGIN 10.0      /* deg */
#define TREND_VOID_MARGIN 2.0       /* deg */
#define TREND_MOON_Q_MARGIN 0.025   /* Moon's peak q at least 2.5 % above the Earth's */
#define TREND_NO_VDW_C_MAX 400.0    /* Pa: |c| without van der Waals (lunar gravity) */
#define TREND_MOON_C_MARGIN 500.0   /* Pa: the Moon's c above the Earth's and above no-vdW's */
#define TREND_DILATANCY_MARGIN 1.5  /* deg */

static char tmpdir[256];

static const char *write_scene(const char *name, const char *text) {
    static char path[512];
    snprintf(path, sizeof path, "%s/%s", tmpdir, name);
    FILE *f = fopen(path, "w");
    assert_non_null(f);
    fputs(text, f);
    fclose(f);
    return path;
}

static const char base_text[] =
    "[scene]\nname = t\nseed = 1\n"
    "[environment]\npreset = moon\n"
    "[sample]\nparticles = 400\nvoid_ratio = 0.24\n"
    "[biaxial]\nconfining = 1500 3000 6000\nmax_axial_strain = 0.06\n";

/* Load base_text + extra; returns 0 or -1 with err. */
static int load(const char *extra, const char *const *sets, int n_sets, int quick, sweep_spec *sp,
                char *err, size_t n) {
    static char text[4096];
    snprintf(text, sizeof text, "%s%s", base_text, extra);
    const char *path = write_scene("s.scene", text);
    static scene s;
    if (scene_load(path, sets, n_sets, &s, err, n)) return -1;
    return sweep_spec_read(&s, quick, sp, err, n);
}

static void expect_error(const char *extra, const char *const *sets, int n_sets, const char *where,
                         const char *what) {
    static sweep_spec sp;
    char err[2048] = "";
    int rc = load(extra, sets, n_sets, 0, &sp, err, sizeof err);
    if (rc == 0 || !strstr(err, where) || !strstr(err, what))
        print_error("extra = '%s'\n  got rc %d, err '%s'\n  wanted '%s' and '%s'\n", extra, rc, err,
                    where, what);
    assert_int_equal(rc, -1);
    assert_non_null(strstr(err, where));
    assert_non_null(strstr(err, what));
}

/* Each error names the file and line of the bad key (the base text has 11 lines). */
static void errors_name_file_and_line(void **state) {
    (void)state;
    char where[600];
    snprintf(where, sizeof where, "%s/s.scene:14", tmpdir);
    expect_error("[sweep]\nmode = one_at_a_time\nmu = 0.1 abc\n", NULL, 0, where,
                 "'abc' is not a number");
    expect_error("[sweep]\nmode = one_at_a_time\nmu = 0.1 -0.2\n", NULL, 0, where, "out of range");
    expect_error("[sweep]\nmode = one_at_a_time\nmus = 0.1\n", NULL, 0, where, "did you mean 'mu'");
    expect_error("[sweep]\nmode = one_at_a_time\nenvironments = earth mars\n", NULL, 0, where,
                 "'mars' is not an environment");
    expect_error("[sweep]\nmode = one_at_a_time\nbeta = 0 0\n", NULL, 0, where, "lists 0 twice");
    expect_error("[sweep]\nmode = one_at_a_time\nmode = full\n", NULL, 0, where,
                 "given twice (first at");
    expect_error("[sweep]\nmode = none\nmu = 0.1\n", NULL, 0, ":13",
                 "expected one_at_a_time, full or points");
    expect_error("[sweep]\nmode = points\npoint = mu=0.5 colour=red\n", NULL, 0, where,
                 "unknown field 'colour'");
    expect_error("[sweep]\nmode = points\npoint = mu=0.5 void_ratio=0.05\n", NULL, 0, where,
                 "out of range");
    expect_error("[sweep]\nmode = points\npoint = mu=0.5 prepare_vdw=no\n", NULL, 0, where,
                 "prepare_vdw = 'no' should be on or off");
    expect_error("[sweep]\nmode = one_at_a_time\nvoid_ratio = 0.23 0.25 1.5\n", NULL, 0, where,
                 "out of range");
    expect_error("[sweep]\nmode = one_at_a_time\nquick_confining = 1000 2000\n", NULL, 0, where,
                 "three or more confining stresses");
    expect_error("[sweep]\nmode = one_at_a_time\ncompare_confining = 7000\n", NULL, 0, where,
                 "not one of [biaxial] confining");
    expect_error("[sweep]\nmode = points\n", NULL, 0, "s.scene",
                 "needs one or more 'point = ...' lines");
    /* fewer than three confining stresses */
    const char *one[] = {"biaxial.confining=1000 2000"};
    expect_error("[sweep]\nmode = one_at_a_time\n", one, 1, "s.scene", "needs three or more");
    /* an override names itself */
    const char *bad[] = {"sweep.beta=0 x"};
    expect_error("[sweep]\nmode = one_at_a_time\n", bad, 1, "--set sweep.beta=0 x",
                 "'x' is not a number");
    /* no [sweep] section at all */
    expect_error("", NULL, 0, "s.scene", "no [sweep] section");
}

static void an_override_replaces_the_file_value(void **state) {
    (void)state;
    static sweep_spec sp;
    char err[2048];
    const char *sets[] = {"sweep.mu=0.2 0.4 0.6"};
    assert_int_equal(load("[sweep]\nmu = 0.1\n", sets, 1, 0, &sp, err, sizeof err), 0);
    assert_int_equal(sp.mu.n, 3);
    assert_close(sp.mu.v[2], 0.6, 0);
}

/* One factor at a time: the centre once per environment, then each factor's other values;
 * full: the product. Points with the same parameters share their tests. */
static void the_grid(void **state) {
    (void)state;
    static sweep_spec sp;
    char err[2048];
    assert_int_equal(
        load("[sweep]\nenvironments = earth moon moon_no_vdw earth_vdw\nmu = 0.1 0.3 0.5 0.7\n"
             "beta = 0 0.25 0.5 1.0 1.5\nvoid_ratio = 0.24 0.26 0.28\n",
             NULL, 0, 0, &sp, err, sizeof err),
        0);
    sweep_plan pl;
    assert_int_equal(sweep_plan_make(&sp, &pl, err, sizeof err), 0);
    /* per environment: centre + 4 mu + 5 beta + 2 void ratios = 12 */
    assert_int_equal(pl.n_points, 48);
    assert_int_equal(pl.n_tests, 48 * 3);
    /* the centre: the scene's material (here regolith's defaults, the calibrated one) */
    assert_close(pl.mu0, sp.base.mu, 0);
    assert_close(pl.beta0, sp.base.beta, 0);
    int centres = 0;
    for (int i = 0; i < pl.n_points; i++) {
        const sweep_point *p = &pl.points[i];
        centres += p->factor == SWEEP_F_CENTRE;
        const bx_config *c = &pl.tests[p->test[0]].cfg;
        assert_int_equal(c->env.vdw, sweep_env_vdw(p->env));
        assert_close(-c->env.gy, sweep_env_gravity(p->env), 0);
        assert_close(c->mat.mu, p->mu, 0);
        assert_close(c->mat.beta, p->beta, 0);
        assert_close(c->void_ratio, p->void_ratio, 0);
        assert_int_equal(c->threads, 1);
        assert_true(c->output_every >= 1);
    }
    assert_int_equal(centres, 4);
    sweep_plan_free(&pl);

    assert_int_equal(load("[sweep]\nmode = full\nenvironments = earth moon\nmu = 0.3\nbeta = 0.5\n"
                          "void_ratio = 0.24 0.28\n"
                          "point = label=again environment=moon mu=0.3\n",
                          NULL, 0, 0, &sp, err, sizeof err), 0);
    assert_int_equal(sweep_plan_make(&sp, &pl, err, sizeof err), 0);
    /* 2 environments x (0.3, centre) x (0.5, centre) x (0.24, 0.28) + the labelled point */
    assert_int_equal(pl.n_points, 17);
    /* the labelled point repeats a full-grid point: it shares its tests */
    assert_int_equal(pl.n_tests, 16 * 3);
    sweep_plan_free(&pl);

    /* a point's prepare_vdw reaches its tests (the scene's value elsewhere), and the same
     * parameters packed otherwise are other tests */
    assert_int_equal(load("[sweep]\nmode = points\nenvironments = moon\n"
                          "point = label=a mu=0.9\npoint = label=b mu=0.9 prepare_vdw=off\n",
                          NULL, 0, 0, &sp, err, sizeof err), 0);
    assert_int_equal(sweep_plan_make(&sp, &pl, err, sizeof err), 0);
    assert_int_equal(pl.n_points, 2);
    assert_int_equal(pl.n_tests, 2 * 3);
    assert_int_equal(pl.tests[pl.points[0].test[0]].cfg.prepare_vdw, 1);
    assert_int_equal(pl.tests[pl.points[1].test[0]].cfg.prepare_vdw, 0);
    sweep_plan_free(&pl);

    /* --quick: the quick_ keys replace the sample, the stresses and the lists */
    assert_int_equal(load("[sweep]\nenvironments = earth moon moon_no_vdw\nmu = 0.1 0.3\n"
                          "quick_particles = 100\nquick_environments = moon\nquick_mu = 0.5\n"
                          "quick_confining = 1000 2000 4000 8000\nquick_void_ratio = 0.25 0.3\n",
                          NULL, 0, 1, &sp, err, sizeof err), 0);
    assert_int_equal(sp.base.particles, 100);
    assert_int_equal(sp.base.n_confining, 4);
    assert_close(sp.base.void_ratio, 0.25, 0);
    assert_int_equal(sweep_plan_make(&sp, &pl, err, sizeof err), 0);
    /* moon: centre + mu 0.5 + e0 0.3 */
    assert_int_equal(pl.n_points, 3);
    assert_int_equal(pl.n_tests, 12);
    sweep_plan_free(&pl);
}

/* The cache: a different parameter is a different key; a result reads back exactly; a file
 * whose key text differs (a collision, or an edited file) is not used. */
static void the_cache(void **state) {
    (void)state;
    bx_config c;
    bx_config_defaults(&c);
    static char k1[SWEEP_KEY_MAX], k2[SWEEP_KEY_MAX];
    sweep_cache_key(&c, k1, sizeof k1);
    bx_config d = c;
    d.mat.mu = 0.9000000001;
    sweep_cache_key(&d, k2, sizeof k2);
    assert_string_not_equal(k1, k2);
    assert_true(sweep_hash(k1) != sweep_hash(k2));
    d = c;
    d.threads = 2; /* does not change the result: the same key */
    sweep_cache_key(&d, k2, sizeof k2);
    assert_string_equal(k1, k2);
    d = c;
    d.env.micro_separation = 3e-9; /* no van der Waals: D does not matter */
    sweep_cache_key(&d, k2, sizeof k2);
    assert_string_equal(k1, k2);
    d.env.vdw = 1;
    sweep_cache_key(&d, k2, sizeof k2);
    assert_string_not_equal(k1, k2);

    sweep_test_result r;
    memset(&r, 0, sizeof r);
    r.ok = 1;
    r.n_rows = 50;
    r.rows = calloc(50, sizeof *r.rows);
    for (int i = 0; i < 50; i++) {
        bx_row *w = &r.rows[i];
        w->step = 100 * i;
        w->axial_strain = 0.001 * i + 1e-17;
        w->sigma3 = 10e3 * (1 + 1e-3 * sin(i));
        w->q = 20e3 * sin(0.1 * i) + 1.0 / 3.0;
        w->sigma1 = w->sigma3 + w->q;
        w->p = 0.5 * (w->sigma1 + w->sigma3);
        w->volumetric_strain = -0.3 * w->axial_strain + 1e-4 / 7;
        w->phi_mobilized_deg = asin(w->q / (2 * w->p)) * 180 / M_PI;
    }
    r.void_ratio_initial = 0.2315;
    r.dt = 1.0 / 3e7;
    r.steps = 123456;
    bx_summarize(r.rows, r.n_rows, c.sigma3, r.void_ratio_initial, &r.sum);
    char path[600], err[512];
    sweep_cache_path(tmpdir, k1, path, sizeof path);
    assert_int_equal(sweep_cache_write(path, k1, &r, err, sizeof err), 0);
    sweep_test_result back;
    assert_int_equal(sweep_cache_read(path, k1, &c, 0, &back), 1);
    assert_true(back.cached && back.ok && !back.other_code);
    assert_int_equal(back.n_rows, 50);
    assert_memory_equal(back.rows, r.rows, 50 * sizeof *r.rows);
    assert_memory_equal(&back.sum, &r.sum, sizeof r.sum);
    assert_true(back.dt == r.dt && back.steps == r.steps &&
                back.void_ratio_initial == r.void_ratio_initial);
    sweep_test_result_free(&back);
    /* read with another key: not used */
    assert_int_equal(sweep_cache_read(path, k2, &c, 0, &back), 0);
    /* a failed test is stored with its reason */
    r.ok = 0;
    snprintf(r.err, sizeof r.err, "void_ratio = 0.2 is denser than these disks pack");
    assert_int_equal(sweep_cache_write(path, k1, &r, err, sizeof err), 0);
    assert_int_equal(sweep_cache_read(path, k1, &c, 0, &back), 1);
    assert_false(back.ok);
    assert_string_equal(back.err, r.err);
    sweep_test_result_free(&back);
    /* results of another version of the physics code: found under the same name, used only
     * with any_code */
    {
        static char k3[SWEEP_KEY_MAX];
        snprintf(k3, sizeof k3, "code another-version\n%s", strchr(k1, '\n') + 1);
        char p3[600];
        sweep_cache_path(tmpdir, k3, p3, sizeof p3);
        assert_string_equal(p3, path);
        assert_int_equal(sweep_cache_read(path, k3, &c, 0, &back), 0);
        assert_int_equal(sweep_cache_read(path, k3, &c, 1, &back), 1);
        assert_true(back.other_code);
        sweep_test_result_free(&back);
    }
    /* a truncated file is not used */
    FILE *f = fopen(path, "r+");
    assert_non_null(f);
    assert_int_equal(ftruncate(fileno(f), 400), 0);
    fclose(f);
    assert_int_equal(sweep_cache_read(path, k1, &c, 1, &back), 0);
    unlink(path);
    sweep_test_result_free(&r);
}

/* --- the trends, measured ------------------------------------------------------------- */

enum {
    MOON0,
    MOON1,
    MOON2,
    EARTH0,
    EARTH1,
    EARTH2,
    MU01,
    BETA0,
    LOOSE,
    NOVDW0,
    NOVDW1,
    NOVDW2,
    N_TREND
};

/* 1000 disks (smaller Earth samples now and then jam in a column for a moment, doubling q:
 * measured at 400 disks, seed 3, 3 kPa), 4 % axial strain (the dense peaks come by 2 %), the
 * same inertial number at each stress. The Earth and Moon envelopes, and three Earth
 * variations at 3 kPa against the Earth centre (EARTH1). */
static const char trend_grid[] =
    "[sweep]\nmode = points\ninertial_number = 8.6e-4\n"
    "point = label=moon environment=moon\n"
    "point = label=earth environment=earth\n"
    "point = label=mu environment=earth mu=0.1\n"
    "point = label=beta environment=earth beta=0\n"
    "point = label=loose environment=earth void_ratio=0.28\n"
    "point = label=novdw environment=moon_no_vdw\n";

/* Under AddressSanitizer (make asan: -O1, instrumented, ten times slower) the nine tests would
 * take a quarter of an hour: there, two tiny tests go through the same path (the runner, the
 * cache written and read back) and the trends are left to the optimised build. */
#if defined(__SANITIZE_ADDRESS__)
static void the_runner_under_a_sanitizer(void) {
    static sweep_spec sp;
    char err[2048];
    const char *sets[] = {"sample.particles=200", "sample.void_ratio=0.27",
                          "biaxial.max_axial_strain=0.004"};
    assert_int_equal(load("[sweep]\nmode = points\npoint = label=a environment=moon\n", sets, 3, 0,
                          &sp, err, sizeof err),
                     0);
    sweep_plan pl;
    assert_int_equal(sweep_plan_make(&sp, &pl, err, sizeof err), 0);
    sweep_plan q = pl;
    q.n_tests = 2;
    q.n_points = 0;
    static sweep_test_result res[2], again[2];
    sweep_run_options o;
    memset(&o, 0, sizeof o);
    char cache[600];
    snprintf(cache, sizeof cache, "%s/cache_asan", tmpdir);
    o.cache_dir = cache;
    o.threads = 2;
    assert_int_equal(sweep_run_tests(&q, &o, res, err, sizeof err), 0);
    assert_int_equal(sweep_run_tests(&q, &o, again, err, sizeof err), 0);
    for (int k = 0; k < 2; k++) {
        if (!res[k].ok) print_error("test %d: %s\n", k, res[k].err);
        assert_true(res[k].ok && again[k].cached);
        assert_memory_equal(&again[k].sum, &res[k].sum, sizeof res[k].sum);
        sweep_test_result_free(&res[k]);
        sweep_test_result_free(&again[k]);
    }
    sweep_plan_free(&pl);
}
#endif

static void the_trends_of_the_paper(void **state) {
    (void)state;
    if (getenv("REGOLITH_SWEEP_NO_RUNS")) skip(); /* while working on the parser */
#if defined(__SANITIZE_ADDRESS__)
    the_runner_under_a_sanitizer();
    return;
#endif
    /* REGOLITH_SWEEP_TEST_SEED=n runs the same grid on other samples (the margins were set
     * over seeds 1 to 3) */
    char seed[64];
    const char *sv = getenv("REGOLITH_SWEEP_TEST_SEED");
    snprintf(seed, sizeof seed, "scene.seed=%s", sv && *sv ? sv : "1");
    static sweep_spec sp;
    char err[2048];
    const char *sets[] = {seed, "sample.particles=1000", "biaxial.max_axial_strain=0.04"};
    assert_int_equal(load(trend_grid, sets, 3, 0, &sp, err, sizeof err), 0);
    sweep_plan pl;
    assert_int_equal(sweep_plan_make(&sp, &pl, err, sizeof err), 0);
    assert_int_equal(pl.n_points, 6);
    /* one plan with the tests the assertions need: both envelopes, the variations at 3 kPa */
    sweep_test tests[N_TREND];
    for (int k = 0; k < 3; k++) {
        tests[MOON0 + k] = pl.tests[pl.points[0].test[k]];
        tests[EARTH0 + k] = pl.tests[pl.points[1].test[k]];
        tests[NOVDW0 + k] = pl.tests[pl.points[5].test[k]];
    }
    for (int k = 0; k < 3; k++) tests[MU01 + k] = pl.tests[pl.points[2 + k].test[1]];
    assert_close(tests[MU01].cfg.sigma3, 3000, 0);
    assert_close(tests[EARTH1].cfg.sigma3, 3000, 0);
    assert_int_equal(tests[MOON0].cfg.particles, 1000);
    sweep_point pts[3] = {pl.points[0], pl.points[1], pl.points[5]};
    for (int k = 0; k < 3; k++) {
        pts[0].test[k] = MOON0 + k;
        pts[1].test[k] = EARTH0 + k;
        pts[2].test[k] = NOVDW0 + k;
    }
    sweep_plan q = pl;
    q.tests = tests;
    q.n_tests = N_TREND;
    q.points = pts;
    q.n_points = 3;
    static sweep_test_result res[N_TREND];
    sweep_run_options o;
    memset(&o, 0, sizeof o);
    char cache[600];
    snprintf(cache, sizeof cache, "%s/cache", tmpdir);
    o.cache_dir = cache;
    o.threads = 2;
    assert_int_equal(sweep_run_tests(&q, &o, res, err, sizeof err), 0);
    for (int k = 0; k < N_TREND; k++) {
        if (!res[k].ok) print_error("test %d: %s\n", k, res[k].err);
        assert_true(res[k].ok);
        assert_false(res[k].cached);
    }
    sweep_point_result moon, earth, novdw;
    sweep_point_evaluate(&q, 0, res, &moon);
    sweep_point_evaluate(&q, 1, res, &earth);
    sweep_point_evaluate(&q, 2, res, &novdw);
    assert_true(moon.ok && earth.ok && novdw.ok);
    const double phi_c = res[EARTH1].sum.peak_phi_deg;
    printf("  %s; earth, 3 kPa: peak phi %.2f (mu %g, beta %g, e0 %g); mu 0.1: %.2f; beta 0: %.2f; "
           "e0 0.28: %.2f\n",
           seed, phi_c, pl.mu0, pl.beta0, pl.e0, res[MU01].sum.peak_phi_deg,
           res[BETA0].sum.peak_phi_deg, res[LOOSE].sum.peak_phi_deg);
    for (int k = 0; k < 3; k++)
        printf("  sigma3 %.1f kPa: peak q moon %.2f kPa, earth %.2f kPa (ratio %.3f); max "
               "dilatancy moon %.1f, "
               "earth %.1f deg\n",
               res[MOON0 + k].sum.sigma3 / 1e3, res[MOON0 + k].sum.peak_q / 1e3,
               res[EARTH0 + k].sum.peak_q / 1e3,
               res[MOON0 + k].sum.peak_q / res[EARTH0 + k].sum.peak_q,
               res[MOON0 + k].sum.max_dilatancy_deg, res[EARTH0 + k].sum.max_dilatancy_deg);
    printf("  envelopes: moon phi %.2f c %.3f kPa; earth phi %.2f c %.3f kPa; mean max dilatancy "
           "moon %.2f, earth "
           "%.2f deg\n",
           moon.env.friction_angle_deg, moon.env.cohesion / 1e3, earth.env.friction_angle_deg,
           earth.env.cohesion / 1e3, moon.max_dilatancy_deg, earth.max_dilatancy_deg);
    printf("  lunar gravity without van der Waals: phi %.2f c %.3f kPa\n",
           novdw.env.friction_angle_deg, novdw.env.cohesion / 1e3);
    /* strength rises with mu and with beta */
    assert_lt(res[MU01].sum.peak_phi_deg + TREND_MU_MARGIN, phi_c);
    assert_lt(res[BETA0].sum.peak_phi_deg + TREND_BETA_MARGIN, phi_c);
    /* dense is stronger than loose */
    assert_lt(res[LOOSE].sum.peak_phi_deg + TREND_VOID_MARGIN, phi_c);
    /* the Moon is stronger than the Earth at every confining stress */
    for (int k = 0; k < 3; k++)
        assert_lt(res[EARTH0 + k].sum.peak_q * (1.0 + TREND_MOON_Q_MARGIN),
                  res[MOON0 + k].sum.peak_q);
    /* cohesion near zero without van der Waals, and well above it with */
    assert_lt(fabs(novdw.env.cohesion), TREND_NO_VDW_C_MAX);
    assert_lt(novdw.env.cohesion + TREND_MOON_C_MARGIN, moon.env.cohesion);
    assert_lt(earth.env.cohesion + TREND_MOON_C_MARGIN, moon.env.cohesion);
    /* the lunar sample dilates more */
    assert_lt(earth.max_dilatancy_deg + TREND_DILATANCY_MARGIN, moon.max_dilatancy_deg);

    /* Resumable: the same tests again are read back from the cache, bit for bit. */
    static sweep_test_result again[N_TREND];
    assert_int_equal(sweep_run_tests(&q, &o, again, err, sizeof err), 0);
    for (int k = 0; k < N_TREND; k++) {
        assert_true(again[k].cached);
        assert_memory_equal(&again[k].sum, &res[k].sum, sizeof res[k].sum);
        sweep_test_result_free(&again[k]);
        sweep_test_result_free(&res[k]);
    }
    sweep_plan_free(&pl);
}

static int setup(void **state) {
    (void)state;
    snprintf(tmpdir, sizeof tmpdir, "/tmp/regolith_sweep_XXXXXX");
    return mkdtemp(tmpdir) ? 0 : -1;
}

static int teardown(void **state) {
    (void)state;
    char cmd[400];
    snprintf(cmd, sizeof cmd, "rm -rf '%s'", tmpdir);
    return system(cmd) == 0 ? 0 : -1;
}

int main(void) {
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(errors_name_file_and_line),
        cmocka_unit_test(an_override_replaces_the_file_value),
        cmocka_unit_test(the_grid),
        cmocka_unit_test(the_cache),
        cmocka_unit_test(the_trends_of_the_paper),
    };
    return cmocka_run_group_tests(tests, setup, teardown);
}
