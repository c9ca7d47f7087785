/* test_bx_check.c - a biaxial scene's [check]s: the Mohr-Coulomb peak strength and its
 * scatter (bx_check.h) against the circle's geometry and finite differences, checks.json from
 * given test summaries, and the scene keys a biaxial check takes and refuses. */
#include "test_util.h"

#include <string.h>

#include "bx_check.h"
#include "scene.h"

static char dir[256];
static scene S;

static int setup(void **state) {
    (void)state;
    return test_dir_make(dir, sizeof dir, "test_bx_check");
}

static int teardown(void **state) {
    (void)state;
    return test_dir_remove(dir);
}

#define DEG (M_PI / 180.0)

/* The envelope's peak is the Mohr circle through sigma3 and sigma3 + q that touches
 * tau = c + sigma tan(phi): its radius q / 2 equals the distance from its centre
 * s = sigma3 + q / 2 to the line, s sin(phi) + c cos(phi). And the textbook cases: Rankine's
 * sigma1 / sigma3 = (1 + sin phi) / (1 - sin phi) = 3 at phi = 30 deg without cohesion, and
 * Tresca's q = 2 c at phi = 0. */
static void peak_q_is_the_tangent_circle(void **st) {
    (void)st;
    const double cases[][3] = {
        {5000, 45.83, 1023}, {5000, 44.68, -212}, {20000, 30, 0}, {2500, 50, 3000}};
    for (size_t i = 0; i < sizeof cases / sizeof cases[0]; i++) {
        const double s3 = cases[i][0], phi = cases[i][1], c = cases[i][2];
        const double q = bx_check_mc_peak_q(s3, phi, c), s = s3 + 0.5 * q;
        assert_close(0.5 * q, s * sin(phi * DEG) + c * cos(phi * DEG), 1e-9 * q);
    }
    assert_close(bx_check_mc_peak_q(10000, 30, 0), 20000, 1e-8); /* sigma1 = 3 sigma3 */
    assert_close(bx_check_mc_peak_q(10000, 1e-12, 700), 1400, 1e-6); /* q = 2 c */
    /* without cohesion the mobilized angle of the peak is the envelope's at every sigma3 */
    assert_close(bx_check_phi_mob_deg(5000, bx_check_mc_peak_q(5000, 44.68, 0)), 44.68, 1e-9);
    assert_close(bx_check_phi_mob_deg(80000, bx_check_mc_peak_q(80000, 44.68, 0)), 44.68, 1e-9);
    /* the cohesion's share is what the cohesion adds to the same circle */
    assert_close(bx_check_mc_cohesion_share(45.83, 1023),
                 bx_check_mc_peak_q(5000, 45.83, 1023) - bx_check_mc_peak_q(5000, 45.83, 0), 1e-8);
}

/* The first-order scatter: each partial derivative against a central difference, combined as
 * independent errors (sqrt of the sum of squares). */
static void scatter_is_first_order(void **st) {
    (void)st;
    const double s3 = 5000, phi = 45.83, c = 1023, h = 1e-4;
    const double dqdphi =
        (bx_check_mc_peak_q(s3, phi + h, c) - bx_check_mc_peak_q(s3, phi - h, c)) / (2 * h);
    const double dqdc =
        (bx_check_mc_peak_q(s3, phi, c + 1) - bx_check_mc_peak_q(s3, phi, c - 1)) / 2;
    assert_close(bx_check_mc_peak_q_scatter(s3, phi, c, 1.0, 0.0), dqdphi, 1e-6 * dqdphi);
    assert_close(bx_check_mc_peak_q_scatter(s3, phi, c, 0.0, 200), 200 * dqdc, 1e-6 * dqdc);
    assert_close(bx_check_mc_peak_q_scatter(s3, phi, c, 1.0, 200), hypot(dqdphi, 200 * dqdc), 1e-3);
    const double dsdphi =
        (bx_check_mc_cohesion_share(phi + h, c) - bx_check_mc_cohesion_share(phi - h, c)) / (2 * h);
    assert_close(bx_check_mc_cohesion_share_scatter(phi, c, 1.0, 0.0), fabs(dsdphi),
                 1e-6 * fabs(dsdphi));
    /* peak_phi: the q scatter carried through sin phi_mob = q / (2 sigma3 + q) */
    scene_check k = {
        .quantity = CHECK_Q_PEAK_PHI, .friction_angle = {phi, 1.0}, .cohesion = {c, 200}};
    double e, tol;
    bx_check_expect(&k, s3, &e, &tol);
    const double q = bx_check_mc_peak_q(s3, phi, c),
                 dq = bx_check_mc_peak_q_scatter(s3, phi, c, 1.0, 200);
    assert_close(e, bx_check_phi_mob_deg(s3, q), 1e-12);
    const double dphim = (bx_check_phi_mob_deg(s3, q + 1) - bx_check_phi_mob_deg(s3, q - 1)) / 2;
    assert_close(tol, dq * dphim, 1e-6 * tol);
    /* without an envelope the check's own numbers */
    scene_check g = {.quantity = CHECK_Q_RESIDUAL_PHI,
                     .friction_angle = {NAN, NAN},
                     .expect = 35,
                     .tolerance = 2};
    bx_check_expect(&g, s3, &e, &tol);
    assert_true(e == 35 && tol == 2);
}

static bx_summary summ(double s3, double q, double phi) {
    return (bx_summary){.sigma3 = s3, .peak_q = q, .peak_phi_deg = phi, .residual_phi_deg = 35,
                        .max_dilatancy_deg = 25};
}

/* checks.json from four tests (two environments, two confining stresses): one entry per test
 * of the check's environment, per sigma3 for a difference; pass and fail as |value - expect|
 * <= tolerance says; a ratio without a Moon test fails, it is not skipped. */
static void checks_json_from_summaries(void **st) {
    (void)st;
    static scene s;
    memset(&s, 0, sizeof s);
    snprintf(s.name, sizeof s.name, "bx");
    const double q5 = bx_check_mc_peak_q(5000, 45.83, 1023),
                 q10 = bx_check_mc_peak_q(10000, 45.83, 1023);
    const bx_summary sum[4] = {summ(5000, 23000, 44), summ(10000, 45000, 44),
                               summ(5000, q5 + 1000, 49), summ(10000, q10 + 5000, 47)};
    const char *env[4] = {"earth", "earth", "moon", "moon"};
    s.checks[0] = (scene_check){.name = "Moon peak",
                                .quantity = CHECK_Q_PEAK_Q,
                                .env = "moon",
                                .friction_angle = {45.83, 1.0},
                                .cohesion = {1023, 200},
                                .formula = "MC"};
    s.checks[1] = (scene_check){.quantity = CHECK_Q_PEAK_Q,
                                .env = "difference",
                                .friction_angle = {45.83, 1.0},
                                .cohesion = {1023, 200}};
    s.checks[2] = (scene_check){.quantity = CHECK_Q_RESIDUAL_PHI,
                                .env = "earth",
                                .friction_angle = {NAN, NAN},
                                .expect = 34,
                                .tolerance = 0.5};
    s.n_checks = 3;
    char path[400], err[512];
    snprintf(path, sizeof path, "%s/checks.json", dir);
    int n_entries, failed;
    assert_int_equal(bx_check_write(path, &s, sum, env, 4, &n_entries, &failed, err, sizeof err),
                     0);
    /* Moon: 5 kPa within its 1.9 kPa, 10 kPa 5 kPa off; the differences 8.1 and 12.4 kPa
     * against 5.0 +- 1.0; the Earth's residual 35 against 34 +- 0.5: two entries each, one pass */
    assert_int_equal(n_entries, 6);
    assert_int_equal(failed, 5);
    char *j = test_read_file(path, NULL);
    assert_non_null(j);
    assert_non_null(strstr(j, "\"name\":\t\"Moon peak\""));
    assert_non_null(strstr(j, "\"quantity\":\t\"residual_phi\""));
    assert_non_null(strstr(j, "\"env\":\t\"difference\""));
    assert_non_null(strstr(j, "\"sigma3\":\t10000"));
    assert_non_null(strstr(j, "\"unit\":\t\"Pa\""));
    assert_non_null(strstr(j, "\"passed\":\t1"));
    free(j);
    /* a ratio with no Moon test */
    s.checks[0] = (scene_check){.quantity = CHECK_Q_PEAK_Q,
                                .env = "ratio",
                                .friction_angle = {NAN, NAN},
                                .expect = 1.2,
                                .tolerance = 0.1};
    s.n_checks = 1;
    assert_int_equal(bx_check_write(path, &s, sum, env, 2, &n_entries, &failed, err, sizeof err),
                     0);
    assert_int_equal(n_entries, 2);
    assert_int_equal(failed, 2);
    /* the same ratio with both: 49 / 44 at 5 kPa is the peak_phi ratio, within 0.1 of 1.11 */
    s.checks[0].quantity = CHECK_Q_PEAK_PHI;
    s.checks[0].expect = 49.0 / 44.0;
    assert_int_equal(bx_check_write(path, &s, sum, env, 4, &n_entries, &failed, err, sizeof err),
                     0);
    assert_int_equal(n_entries, 2);
    assert_int_equal(failed, 0);
}

#define BX_HEAD                                                                                    \
    "[scene]\nname = b\ntype = biaxial\ncompare = earth moon\n[sample]\nparticles = 200\n"

static int load_text(const char *text, char *err, size_t n) {
    const char *path = test_dir_file(dir, "t.scene", text);
    return scene_load(path, NULL, 0, &S, err, n);
}

static void expect_refused(const char *text, const char *frag) {
    char err[2048] = "";
    if (load_text(text, err, sizeof err) == 0) {
        print_error("expected an error containing '%s', but the scene loaded\n", frag);
        fail();
    }
    if (!strstr(err, frag)) {
        print_error("error '%s' lacks '%s'\n", err, frag);
        fail();
    }
}

/* The keys: a biaxial check loads with a quantity and an envelope or expect + tolerance, and
 * is refused with the probe keys, with both, with an envelope for a quantity it does not give,
 * half an envelope, or in a free scene. */
static void scene_keys(void **st) {
    (void)st;
    char err[2048] = "";
    assert_int_equal(
        load_text(
            BX_HEAD
            "[check]\nname = m\nquantity = peak_q\nenv = moon\nfriction_angle = 45.83 1\n"
            "cohesion = 1023 200\n[check]\nquantity = residual_phi\nexpect = 35\ntolerance = 3\n",
            err, sizeof err),
        0);
    assert_int_equal(S.n_checks, 2);
    assert_int_equal(S.checks[0].quantity, CHECK_Q_PEAK_Q);
    assert_true(S.checks[0].friction_angle[0] == 45.83 && S.checks[0].cohesion[1] == 200);
    assert_int_equal(S.checks[1].quantity, CHECK_Q_RESIDUAL_PHI);
    expect_refused(BX_HEAD "[check]\nquantity = peak_q\nprobe = q\nexpect = 1\ntolerance = 1\n",
                   "t.scene:9: [check] probe is for free scenes' probes");
    expect_refused(BX_HEAD "[check]\nquantity = peak_q\nstat = max\nexpect = 1\ntolerance = 1\n",
                   "[check] stat is for free scenes");
    expect_refused(BX_HEAD "[check]\nexpect = 1\ntolerance = 1\n",
                   "t.scene:7: [check] needs quantity = peak_q");
    expect_refused(
        BX_HEAD
        "[check]\nquantity = peak_q\nfriction_angle = 45 1\ncohesion = 1000 200\nexpect = 3\n",
        "give an envelope (friction_angle, cohesion) or expect and tolerance, not both");
    expect_refused(BX_HEAD "[check]\nquantity = peak_q\nfriction_angle = 45 1\n",
                   "needs both friction_angle");
    expect_refused(BX_HEAD
                   "[check]\nquantity = max_dilatancy\nfriction_angle = 45 1\ncohesion = 0 0\n",
                   "an envelope gives the peak strength: quantity = peak_q or peak_phi");
    expect_refused(BX_HEAD
                   "[check]\nquantity = peak_q\nfriction_angle = 45 1\ncohesion = 1000 -1\n",
                   "the cohesion's scatter at least 0");
    expect_refused(
        BX_HEAD
        "[check]\nquantity = peak_phi\nenv = difference\nfriction_angle = 45 1\ncohesion = 0 0\n",
        "env = difference with an envelope is the cohesion's share of the peak: quantity = peak_q");
    expect_refused(BX_HEAD "[check]\nquantity = peak_q\nenv = mars\nexpect = 1\ntolerance = 1\n",
                   "env = 'mars'");
    expect_refused(BX_HEAD "[check]\nquantity = peak_q\nexpect = 1\n",
                   "needs expect = value and tolerance = value");
    expect_refused(BX_HEAD "[check]\nquantity = peak_x\n",
                   "expected one of: peak_q peak_phi residual_phi");
    expect_refused("[scene]\nname = f\ntype = free\n[particles]\nfile = x.csv\n[probe]\nname = "
                   "a\ntype = front\n"
                   "[check]\nprobe = a\nquantity = peak_q\nexpect = 1\ntolerance = 1\n",
                   "[check] quantity, friction_angle and cohesion are for biaxial scenes");
}

int main(void) {
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(peak_q_is_the_tangent_circle),
        cmocka_unit_test(scatter_is_first_order),
        cmocka_unit_test(checks_json_from_summaries),
        cmocka_unit_test(scene_keys),
    };
    return cmocka_run_group_tests(tests, setup, teardown);
}
