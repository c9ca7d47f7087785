/* test_study.c - the speed-accuracy study's own machinery: the integrators'
 * amplification matrices against their closed-form limits, the same integrators run on a
 * world (the core's step included) going unstable where theory says, the study's leapfrog
 * reproducing dem_world_step bit for bit, the restitution's order of convergence, the servo
 * chatter detector on synthetic signals, and the curve error. */
#include "test_util.h"

#include <stdlib.h>
#include <string.h>

#include "bx_servo_watch.h"
#include "dem_rng.h"
#include "dem_world.h"
#include "scene.h"
#include "scene_build.h"
#include "study_bx.h"
#include "study_restitution.h"
#include "study_stability.h"

/* Each method's matrix goes unstable at its closed-form limit: 2 (sqrt(1 + zeta^2) - zeta)
 * for semi-implicit Euler and the leapfrog, 2 zeta for explicit Euler, 2 for the implicit
 * dashpot. The bisection on rho = 1 + 1e-12 finds the limit to about 1e-6 (rho grows like
 * the square root of the distance past a double eigenvalue at -1). */
static void matrix_limits_match_theory(void **state) {
    (void)state;
    const double zetas[] = {0.0, 0.1, 0.3, 0.5, 0.9};
    for (int m = 0; m < STUDY_N_METHODS; m++)
        for (int z = 0; z < 5; z++) {
            const double th = study_spring_limit_theory(m, zetas[z]),
                         mx = study_spring_limit_matrix(m, zetas[z]);
            assert_close(mx, th, 1e-5);
        }
    /* the two named in the issue */
    assert_close(study_spring_limit_theory(STUDY_LEAPFROG, 0.0), 2.0, 0);
    assert_close(study_spring_limit_theory(STUDY_LEAPFROG, 0.5), 2.0 * (sqrt(1.25) - 0.5), 1e-15);
    /* undamped explicit Euler grows by sqrt(1 + h^2) at every h */
    assert_close(study_spring_radius(STUDY_EULER, 0.3, 0.0), sqrt(1.09), 1e-12);
    /* semi-implicit Euler and the leapfrog are one map */
    for (double h = 0.1; h < 3; h += 0.1)
        assert_close(study_spring_radius(STUDY_SEMI_IMPLICIT, h, 0.4),
                     study_spring_radius(STUDY_LEAPFROG, h, 0.4), 0);
}

/* The recurrences measured by power iteration agree with the matrices. */
static void recurrence_matches_matrix(void **state) {
    (void)state;
    for (int m = 0; m < STUDY_N_METHODS; m++)
        for (double h = 0.25; h < 3.0; h += 0.5) {
            const double a = study_spring_run(m, h, 0.3, 4000), b = study_spring_radius(m, h, 0.3);
            assert_rel(a, b, 5e-4);
        }
}

/* The core's own step (dem_world_step) on a disk resting on a wall, a linear spring of
 * omega = sqrt(kn / m): stable just below omega dt = 2 and growing just above, and with a
 * dashpot zeta_n = 0.5 on either side of 2 (sqrt(1.25) - 0.5) = 1.236. Explicit Euler through
 * the same force stage grows by sqrt(1 + h^2). */
static void core_step_goes_unstable_where_theory_says(void **state) {
    (void)state;
    assert_le(study_spring_world_growth(STUDY_LEAPFROG, 1.98, 0.0, 4000, 1), 1.0 + 1e-4);
    assert_true(study_spring_world_growth(STUDY_LEAPFROG, 2.02, 0.0, 4000, 1) > 1.2);
    const double lim = 2.0 * (sqrt(1.25) - 0.5);
    assert_lt(study_spring_world_growth(STUDY_LEAPFROG, lim - 0.02, 0.5, 4000, 1), 1.0);
    assert_true(study_spring_world_growth(STUDY_LEAPFROG, lim + 0.02, 0.5, 4000, 1) > 1.02);
    assert_rel(study_spring_world_growth(STUDY_EULER, 0.5, 0.0, 4000, 0), sqrt(1.25), 1e-3);
    /* the study's loop gives the core's numbers */
    assert_close(study_spring_world_growth(STUDY_LEAPFROG, 2.05, 0.0, 4000, 0),
                 study_spring_world_growth(STUDY_LEAPFROG, 2.05, 0.0, 4000, 1), 0);
}

/* A box of disks with walls, gravity, rolling resistance, local damping measured against a
 * mean flow (moving walls): everything dem_world_step does. */
static dem_world *box_world(void) {
    const int n = 150;
    dem_world *w = dem_world_create(n);
    dem_world_edit_material(w)->density = 2650;
    dem_world_edit_material(w)->kn = 1e7;
    dem_world_edit_material(w)->ks = 0.5e7;
    dem_world_edit_material(w)->mu = 0.5;
    dem_world_edit_material(w)->beta = 1.5;
    dem_world_edit_material(w)->zeta_r = 1.0;
    dem_world_edit_material(w)->rolling = 1;
    dem_world_edit_material(w)->local_damping = 0.1;
    dem_world_edit_env(w)->gy = -9.81;
    dem_rng g;
    dem_rng_seed(&g, 42);
    for (int i = 0; i < n; i++) {
        const int ix = i % 10, iy = i / 10;
        const double r = 1e-3 * (0.8 + 0.2 * dem_rng_uniform(&g));
        dem_world_add(w, 2.2e-3 * ix + 1.2e-3, 2.2e-3 * iy + 1.2e-3, r,
                      0.2 * (dem_rng_uniform(&g) - 0.5), 0.2 * (dem_rng_uniform(&g) - 0.5),
                      10 * (dem_rng_uniform(&g) - 0.5));
    }
    const double W = 22.4e-3;
    dem_world_add_wall(w, 0, 0, W, 0);
    dem_world_add_wall(w, W, 0, W, 0.05);
    dem_world_add_wall(w, 0, 0.05, 0, 0);
    dem_world_edit_wall(w, 1)->vx = -0.01; /* a wall pushing in */
    for (int k = 0; k < 3; k++) {
        dem_world_edit_wall(w, k)->kn = 1e7;
        dem_world_edit_wall(w, k)->ks = 0.5e7;
        dem_world_edit_wall(w, k)->mu = 0.3;
        dem_world_edit_wall(w, k)->rolling = 1;
    }
    dem_world_set_damp_frame(w, 0.5 * W, 0.0, -0.01 / W, 0.0);
    dem_world_prepare(w);
    dem_world_set_dt(w, 2e-6);
    return w;
}

static void assert_same_state(dem_world *a, dem_world *b) {
    assert_int_equal(dem_world_count(a), dem_world_count(b));
    dem_world_index_ids(a);
    dem_world_index_ids(b);
    for (int id = 0; id < dem_world_count(a); id++) {
        const int ia = dem_world_slots(a)[id], ib = dem_world_slots(b)[id];
        assert_memory_equal(&dem_world_bodies(a)[ia], &dem_world_bodies(b)[ib], sizeof(dem_body));
        assert_true(dem_world_rotations(a)[ia] == dem_world_rotations(b)[ib]);
    }
}

/* The study's leapfrog loop is the core's step, bit for bit (it reproduces the same operations
 * in the same order, on the same force stage); semi-implicit Euler is the same loop. Checked
 * in a walled box and in the deforming periodic cell of the benchmark packing. */
static void leapfrog_matches_core_bit_for_bit(void **state) {
    (void)state;
    dem_world *a = box_world(), *b = box_world(), *c = box_world();
    for (int k = 0; k < 3000; k++) {
        assert_int_equal(dem_world_step(a), DEM_OK);
        assert_int_equal(study_world_step(b, STUDY_LEAPFROG), 0);
        assert_int_equal(study_world_step(c, STUDY_SEMI_IMPLICIT), 0);
    }
    assert_true(dem_world_rebuilds(a) >
                2); /* the lists were rebuilt, slots reordered, along the way */
    assert_same_state(a, b);
    assert_same_state(a, c);
    for (int k = 0; k < dem_world_wall_count(a); k++)
        assert_true(dem_world_walls(a)[k].x1 == dem_world_walls(b)[k].x1);
    dem_world_destroy(a);
    dem_world_destroy(b);
    dem_world_destroy(c);

    static scene s;
    char err[1024];
    assert_int_equal(scene_load("scenes/study/components_4000.scene", NULL, 0, &s, err, sizeof err),
                     0);
    scene_particles p;
    assert_int_equal(scene_particles_for(&s, &p, err, sizeof err), 0);
    dem_timestep_info ti;
    a = scene_free_world(&s, &p, 0, &ti, err, sizeof err);
    b = scene_free_world(&s, &p, 0, &ti, err, sizeof err);
    scene_particles_free(&p);
    assert_non_null(a);
    assert_non_null(b);
    dem_world_edit_material(a)->rolling = dem_world_edit_material(b)->rolling = 1;
    dem_world_prepare(a);
    dem_world_prepare(b);
    for (int k = 0; k < 200; k++) {
        assert_int_equal(dem_world_step(a), DEM_OK);
        assert_int_equal(study_world_step(b, STUDY_LEAPFROG), 0);
    }
    assert_same_state(a, b);
    assert_true(dem_world_cell(a)->lx == dem_world_cell(b)->lx);
    dem_world_destroy(a);
    dem_world_destroy(b);
}

/* Restitution of a head-on impact: the error falls like (omega dt)^2 without a dashpot and
 * like omega dt with one (study_restitution.h says why); the measured orders within 0.1. */
static void restitution_order_of_convergence(void **state) {
    (void)state;
    const double N[] = {10, 20, 40, 80, 160};
    for (int z = 0; z < 2; z++) {
        double err[5];
        for (int k = 0; k < 5; k++) {
            study_restitution_point pt;
            assert_int_equal(study_restitution_run(z ? 0.3 : 0.0, N[k], 8, &pt), 0);
            err[k] = pt.error_rms;
            if (k > 0) assert_lt(err[k], err[k - 1]);
        }
        assert_close(-study_log_slope(N, err, 5), z ? 1.0 : 2.0, 0.1);
    }
    assert_close(study_restitution_exact(0.0), 1.0, 0);
    /* the clipped dashpot is not the textbook exp(-pi zeta / sqrt(1 - zeta^2)) = 0.3723 */
    assert_close(study_restitution_exact(0.3), 0.451, 1e-3);
}

/* The chatter detector on signals of known shape. */
static void servo_chatter_detector(void **state) {
    (void)state;
    bx_servo_watch w;
    char msg[400];
    /* what a = 1.5 does (measured): period 6 steps, 30 % of the target */
    bx_servo_watch_init(&w);
    int k, hit = 0;
    for (k = 0; k < 1000 && !hit; k++) hit = bx_servo_watch_push(&w, 0.3 * sin(2 * M_PI * k / 6.0));
    assert_true(hit);
    assert_int_equal(k, BX_SERVO_WINDOW * BX_SERVO_WINDOWS); /* as soon as three windows are full */
    bx_servo_watch_message(&w, 1.5, 0.2, msg, sizeof msg);
    assert_non_null(strstr(msg, "servo chatter"));
    assert_non_null(strstr(msg, "1.5"));
    assert_non_null(strstr(msg, "period of about 6 steps"));
    /* a large smooth error (walls closing in on a loose sample): not chatter */
    bx_servo_watch_init(&w);
    for (k = 0; k < 5000; k++) assert_false(bx_servo_watch_push(&w, -0.8 * exp(-k / 2000.0)));
    /* a small fast jitter (0.5 %): not chatter */
    bx_servo_watch_init(&w);
    for (k = 0; k < 5000; k++) assert_false(bx_servo_watch_push(&w, 0.005 * ((k & 1) ? 1 : -1)));
    /* a slow oscillation (period 100 steps), large: not chatter */
    bx_servo_watch_init(&w);
    for (k = 0; k < 5000; k++)
        assert_false(bx_servo_watch_push(&w, 0.2 * sin(2 * M_PI * k / 100.0)));
    /* a burst that dies out within two windows is not reported */
    bx_servo_watch_init(&w);
    for (k = 0; k < 5000; k++) {
        const double burst = k >= 640 && k < 640 + 100 ? 0.3 * sin(2 * M_PI * k / 6.0) : 0.001;
        assert_false(bx_servo_watch_push(&w, burst));
    }
    /* non-finite errors never count as chatter */
    double e[8] = {NAN, NAN, NAN, NAN, NAN, NAN, NAN, NAN};
    assert_false(bx_servo_chatter(e, 8, NULL, NULL));
}

/* The curve error: zero for a curve against itself, the offset for a shifted one. */
static void curve_error(void **state) {
    (void)state;
    double x[50], y[50], y2[50];
    for (int i = 0; i < 50; i++) {
        x[i] = 0.001 * i;
        y[i] = 1e4 * sin(30 * x[i]);
        y2[i] = y[i] + 1e3;
    }
    assert_close(study_curve_error(x, y, 50, x, y, 50, 1e4), 0.0, 0);
    assert_close(study_curve_error(x, y2, 50, x, y, 50, 1e4), 0.1, 1e-12);
    assert_true(isnan(study_curve_error(x, y, 1, x, y, 50, 1e4)));
}

int main(void) {
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(matrix_limits_match_theory),
        cmocka_unit_test(recurrence_matches_matrix),
        cmocka_unit_test(core_step_goes_unstable_where_theory_says),
        cmocka_unit_test(leapfrog_matches_core_bit_for_bit),
        cmocka_unit_test(restitution_order_of_convergence),
        cmocka_unit_test(servo_chatter_detector),
        cmocka_unit_test(curve_error),
    };
    return cmocka_run_group_tests_name("speed-accuracy study", tests, NULL, NULL);
}
