/* test_failures.c - each way the methods fail, provoked, and what regolith says:
 * a time step above the critical one (refused; with --unsafe the blow-up is caught, the run
 * stops naming step and particle, and no frame after it is written), a rolling spring too
 * stiff for the step, the van der Waals tail unresolved by the step, a servo gain above 1,
 * loading so fast the inertial number exceeds 1e-2. The last three do not blow up: they give
 * bounded garbage, which the step's checks (dem_step.c) do not see; dem_watch.h and
 * bx_servo_watch.h hold the detectors, tested here on the provoked failures (and silent on
 * the same scenes run properly). Run from the top folder, after make. */
#include "test_util.h"

#include <cJSON.h>
#include <stdarg.h>
#include <stdlib.h>
#include <string.h>
#include <sys/wait.h>
#include <unistd.h>

#include "bx_servo_watch.h"
#include "bx_test.h"
#include "dem_timestep.h"
#include "dem_watch.h"
#include "dem_world.h"
#include "scene.h"
#include "scene_build.h"

static char tmp[256];
static char out[65536];

#define run(...) test_run(out, sizeof out, __VA_ARGS__)

#define expect_in(needle) test_expect_in(out, needle)

static void write_file(const char *path, const char *text) {
    FILE *f = fopen(path, "w");
    assert_non_null(f);
    fputs(text, f);
    fclose(f);
}

static int setup(void **state) {
    (void)state;
    if (test_dir_make(tmp, sizeof tmp, "test_failures")) return -1;
    return access("./regolith", X_OK);
}

static int teardown(void **state) {
    (void)state;
    return test_dir_remove(tmp);
}

/* A complete PNG: the signature and, at the end, the IEND chunk. */
static int complete_png(const char *path) {
    size_t n;
    char *b = test_read_file(path, &n);
    if (!b) return 0;
    int ok = n > 20 && !memcmp(b, "\x89PNG\r\n\x1a\n", 8) && !memcmp(b + n - 8, "IEND", 4);
    free(b);
    return ok;
}

/* 1. A time step above the critical one. scenes/study/drop.scene: a block of grains falls
 * onto a floor; nothing touches before the impact, so every step integrates the fall and
 * frames are drawn. At dt_safety = 3 the run is refused without --unsafe (and nothing is
 * written); with it the impact blows up, the run stops with the step and the particles, and
 * no frame is written for a time after the blow-up (the frames before are complete). */
static void time_step_above_critical(void **st) {
    (void)st;
    char dir[400], p[600];
    snprintf(dir, sizeof dir, "%s/drop", tmp);
    assert_int_equal(
        run("./regolith run scenes/study/drop.scene -o %s --quiet --set run.dt_safety=3", dir),
        2); /* refused before any work: bad input */
    expect_in("dt_safety = 3 is above 1");
    expect_in("--unsafe");
    snprintf(p, sizeof p, "%s/frame_00000.png", dir);
    assert_int_equal(access(p, F_OK), -1);

    /* the step it will take: dt from check */
    assert_int_equal(run("./regolith check scenes/study/drop.scene --unsafe --set run.dt_safety=3"),
                     0);
    const char *c = strstr(out, "chosen ");
    assert_non_null(c);
    const double dt = strtod(c + 7, NULL);
    assert_true(dt > 0);

    assert_int_equal(
        run("./regolith run scenes/study/drop.scene -o %s --quiet --unsafe --set run.dt_safety=3",
            dir),
        1);
    expect_in("numerical blow-up at step ");
    expect_in("particle");
    /* and before the first step, a warning that names the mode the step cannot resolve */
    expect_in("warning: ");
    expect_in("3 x the critical estimate");
    expect_in("the normal springs (omega dt = ");
    const long step = atol(strstr(out, "at step ") + 8);
    assert_true(step > 0);
    const double t_blow = step * dt, interval = 0.002; /* the scene's render.time_interval */
    /* the fall takes sqrt(2 h / g) = 32 ms before the impact: the blow-up is there */
    assert_true(t_blow > 0.025 && t_blow < 0.045);
    int frames = 0, last = -1;
    for (int k = 0; k < 40; k++) {
        /* a run that did not complete keeps its frames apart from the folder's results */
        snprintf(p, sizeof p, "%s/incomplete/frame_%05d.png", dir, k);
        if (access(p, F_OK)) continue;
        frames++;
        last = k;
        assert_true(complete_png(p));
    }
    assert_true(frames >= 5);            /* the fall was drawn */
    assert_int_equal(frames, last + 1);  /* no gap */
    if (!(last * interval <= t_blow)) {
        print_error("frame %d (t = %g s) written after the blow-up at t = %g s\n", last,
                    last * interval, t_blow);
        fail();
    }
    run("ls -a %s | grep -c '\\.tmp' || true", dir);
    assert_int_equal(atoi(out), 0);
}

/* A disk resting on a floor with rolling resistance (beta = 1.5) at a step whose translation
 * is stable (omega_n dt = h_n) but whose rotation is not. */
static dem_world *rolling_disk(double h_n, double *omega_n) {
    const double R = 1e-3, RHO = 2650, KN = 1e7;
    dem_world *w = dem_world_create(1);
    dem_world_edit_material(w)->density = RHO;
    dem_world_edit_material(w)->kn = KN;
    dem_world_edit_material(w)->ks = 0.5 * KN;
    dem_world_edit_material(w)->mu = 0.5;
    dem_world_edit_material(w)->beta = 1.5;
    dem_world_edit_material(w)->zeta_r = 1.0;
    dem_world_edit_material(w)->rolling = 1;
    dem_world_edit_env(w)->gy = -9.81;
    const double m = RHO * M_PI * R * R, d0 = m * 9.81 / KN;
    dem_world_add(w, 0, R - d0, R, 0, 0, 1e-3);
    int k = dem_world_add_wall(w, -1, 0, 1, 0);
    dem_world_edit_wall(w, k)->mu = 0.5;
    dem_world_edit_wall(w, k)->rolling = 1;
    dem_world_prepare(w);
    *omega_n = sqrt(KN / m);
    dem_world_set_dt(w, h_n / *omega_n);
    return w;
}

/* 2. A rolling spring too stiff for the step. The estimate binds on the rotation, so a step
 * above it is refused (a free scene's fixed [run] dt too, and check names the mode). Forced
 * with --unsafe semantics (the world API), the disk's rotation goes unstable but its rolling
 * moment is capped: it chatters from cap to cap, spinning up from 1e-3 to about 0.4 rad/s, and
 * does not blow up. dem_watch_modes names the mode before the first step; dem_watch_rolling
 * catches the chatter while running; both stay silent at a proper step. */
static void rolling_spring_too_stiff(void **st) {
    (void)st;
    double wn;
    dem_world *w = rolling_disk(1.5, &wn);
    dem_timestep_info ti;
    dem_timestep_estimate(w, 4.0, dem_world_material(w)->kn, 1, &ti);
    assert_string_equal(ti.binding, "rotation");
    assert_true(dem_world_dt(w) > ti.dt_crit); /* refused without --unsafe */
    dem_watch_modes_t md;
    char msg[600];
    dem_watch_modes(w, 1.0, dem_world_material(w)->kn, 1, &md);
    assert_true(md.exceeded & DEM_MODE_ROTATION);
    assert_false(md.exceeded & DEM_MODE_NORMAL);
    assert_int_equal(dem_watch_modes_message(&md, dem_world_dt(w), msg, sizeof msg), 1);
    assert_non_null(strstr(msg, "rotations"));
    assert_non_null(strstr(msg, "chatter"));
    dem_watch_roll r;
    dem_watch_roll_init(&r);
    long caught = -1;
    for (long s = 1; s <= 20000; s++) {
        assert_int_equal(dem_world_step(w), DEM_OK); /* nothing blows up */
        if (s % 16 == 0 || s % 16 == 1) {
            assert_true(dem_watch_rolling(&r, w) >= 0);
            if (caught < 0 && dem_watch_rolling_chatter(&r)) caught = s;
        }
    }
    assert_true(caught > 0 && caught < 2000);  /* within 64 checks of it starting */
    assert_int_equal(r.i, 0);                  /* the disk ... */
    assert_int_equal(r.j, -1);                 /* ... against wall 0 */
    assert_true(fabs(dem_world_bodies(w)[0].w) > 0.1); /* the garbage it would have produced */
    dem_watch_roll_free(&r);
    dem_world_destroy(w);

    /* the step itself watches when the step is above its estimate (--unsafe, a fixed dt):
     * it stops, naming the chatter, the contact and the remedy */
    w = rolling_disk(1.5, &wn);
    dem_world_set_watch_rolling(w, 1);
    dem_status stt = DEM_OK;
    long at = -1;
    for (long s = 1; s <= 20000 && stt == DEM_OK; s++) {
        stt = dem_world_step(w);
        at = s;
    }
    assert_int_equal(stt, DEM_ERR_ROLLING);
    assert_true(at < 2000);
    assert_non_null(strstr(dem_world_error(w), "rolling chatter at step"));
    assert_non_null(strstr(dem_world_error(w), "particle 0 and wall 0"));
    assert_non_null(strstr(dem_world_error(w), "dt_safety"));
    dem_world_destroy(w);

    /* at a proper step: no chatter, the spin stays where it was */
    w = rolling_disk(0.5, &wn);
    dem_watch_modes(w, 1.0, dem_world_material(w)->kn, 1, &md);
    assert_int_equal(md.exceeded, 0);
    assert_int_equal(dem_watch_modes_message(&md, dem_world_dt(w), msg, sizeof msg), 0);
    dem_watch_roll_init(&r);
    for (long s = 1; s <= 20000; s++) {
        assert_int_equal(dem_world_step(w), DEM_OK);
        if (s % 16 == 0 || s % 16 == 1) dem_watch_rolling(&r, w);
    }
    assert_false(dem_watch_rolling_chatter(&r));
    assert_true(fabs(dem_world_bodies(w)[0].w) < 1e-2);
    dem_watch_roll_free(&r);
    dem_world_destroy(w);

    /* the program: a fixed step above the rotational estimate is refused, check names it */
    char csv[400], scn[400];
    snprintf(csv, sizeof csv, "%s/one.csv", tmp);
    write_file(csv, "x,y,r,vx,vy,omega\n0,0.00099999,0.001,0,0,0.001\n");
    snprintf(scn, sizeof scn, "%s/roll.scene", tmp);
    write_file(
        scn,
        "[scene]\nname = roll\ntype = free\n[environment]\npreset = custom\ngravity = 0 -9.81\n"
        "[material]\ndensity = 2650\nkn = 1e7\nmu = 0.5\nbeta = 1.5\nlocal_damping = 0\n"
        "[particles]\nfile = one.csv\n[wall]\nfrom = -1 0\nto = 1 0\nmu = 0.5\nrolling = on\n"
        "[run]\ndt = 4e-5\nduration = 0.01\ntrajectory = off\n");
    assert_int_equal(run("./regolith run %s -o %s/roll --quiet", scn, tmp),
                     2); /* refused before any work */
    expect_in("[run] dt = 4e-05 s is above the critical time step estimate");
    expect_in("--unsafe");
    assert_int_equal(run("./regolith check %s --unsafe", scn), 0);
    expect_in("rotation binds");
}

/* Two lunar grains approach head on at v each; returns the restitution (undamped: 1). */
static double adhesive_impact(double v, double dt_over_crit, dem_watch_modes_t *md,
                              double *crossing) {
    const double R = 0.3e-3, KN = 1e8;
    dem_world *w = dem_world_create(2);
    dem_world_edit_material(w)->density = 3100;
    dem_world_edit_material(w)->kn = KN;
    dem_world_edit_material(w)->ks = 0.5 * KN;
    dem_world_edit_material(w)->mu = 0.5;
    dem_world_edit_material(w)->beta = 1.5;
    dem_world_edit_material(w)->zeta_r = 1.0;
    dem_world_edit_material(w)->rolling = 1;
    dem_world_edit_env(w)->vdw = 1;
    dem_world_edit_env(w)->hamaker = 4.3e-20;
    dem_world_edit_env(w)->micro_separation = 10e-9;
    dem_world_edit_env(w)->cut_fraction = 0.01;
    const double gap0 = 200e-9;
    dem_world_add(w, 0, 0, R, v, 0, 0);
    dem_world_add(w, 2 * R + gap0, 0, R, -v, 0, 0);
    dem_world_prepare(w);
    dem_timestep_info ti;
    dem_timestep_estimate(w, 1.0, 0.0, 0, &ti);
    dem_world_set_dt(w, dt_over_crit * ti.dt_crit);
    dem_watch_modes(w, 1.0, 0.0, 0, md);
    *crossing = 0.0;
    const long n = (long)(4 * gap0 / (2 * v) / dem_world_dt(w)) + 20000;
    for (long s = 0; s < n; s++) {
        assert_int_equal(dem_world_step(w), DEM_OK); /* never a blow-up */
        *crossing = fmax(*crossing, dem_watch_vdw_crossing(w, NULL, NULL));
    }
    const double e = (dem_world_bodies(w)[1].vx - dem_world_bodies(w)[0].vx) / (2 * v);
    dem_world_destroy(w);
    return e;
}

/* 3. The van der Waals tail unresolved by the step. Its gradient, 3 Fv0 / (D (1 - f)) = 3.1
 * kn here, is in the estimate (the translation binds on it), so dt_safety <= 1 resolves it.
 * Past it (--unsafe) the tail is a negative stiffness: nothing oscillates, nothing blows up,
 * but an adhesive impact at 1 cm/s comes back 6 % slower than it went in (undamped: it
 * should be elastic). dem_watch_modes names the tail before the first step. */
static void vdw_tail_unresolved(void **st) {
    (void)st;
    dem_watch_modes_t md;
    double cross;
    char msg[600];
    const double e_ok = adhesive_impact(0.01, 0.2, &md, &cross);
    assert_close(e_ok, 1.0, 0.01);
    assert_int_equal(md.exceeded, 0);
    assert_true(cross < 0.5); /* the tail is crossed in several steps */
    const double e_bad = adhesive_impact(0.01, 2.13, &md, &cross);
    assert_true(fabs(e_bad - 1.0) > 0.03); /* garbage, silently */
    assert_true(md.exceeded & DEM_MODE_VDW);
    assert_false(md.exceeded & DEM_MODE_NORMAL); /* the springs alone would be stable */
    assert_int_equal(dem_watch_modes_message(&md, 1e-6, msg, sizeof msg), 1);
    assert_non_null(strstr(msg, "van der Waals tail"));
    assert_true(cross > 1.0); /* the tail's 36 nm crossed in one step */
}



/* 4. A servo gain above 1: the lateral servo chatters (period 6 steps, tens of per cent of
 * sigma3), and the preparation would fail later with a misleading message, or worse go on.
 * bx_run watches every servo step (bx_servo_watch) and stops within a few hundred steps,
 * naming the chatter and the gain; at the default gain it stays silent through a whole test. */
static void servo_gain_above_one(void **st) {
    (void)st;
    static scene s;
    char err[1024];
    assert_int_equal(scene_load("scenes/study/base.scene", NULL, 0, &s, err, sizeof err), 0);
    bx_config c;
    scene_bx_config(&s, 0, 0, &c);
    c.particles = 250;
    c.max_axial_strain = 0.01;
    c.track_rotation = 0;
    c.servo_gain = 1.5;
    bx_result r;
    assert_int_equal(bx_run(&c, &r, NULL, NULL, 0), -1);
    assert_non_null(strstr(r.err, "servo chatter"));
    assert_non_null(strstr(r.err, "servo gain 1.5"));
    bx_result_free(&r);
    bx_config_defaults(&c);
    scene_bx_config(&s, 0, 0, &c);
    c.particles = 250;
    c.max_axial_strain = 0.01;
    c.track_rotation = 0;
    assert_int_equal(bx_run(&c, &r, NULL, NULL, 0), 0);
    assert_true(r.n_rows > 5);
    bx_result_free(&r);
}

/* 5. Loading so fast that the inertial number exceeds 1e-2: a warning before the run, and the
 * summary says the test was not quasi-static (and says it was at a slow rate). */
static void inertial_number_above_1e_2(void **st) {
    (void)st;
    char dir[400], p[500];
    snprintf(dir, sizeof dir, "%s/fast", tmp);
    const char *small = "--set sample.particles=200 --set sample.void_ratio=0.26 --set "
                        "biaxial.max_axial_strain=0.01 "
                        "--set run.output_every=200";
    for (int fast = 1; fast >= 0; fast--) {
        /* I = rate d_mean sqrt(rho / sigma3) = rate x 6e-4 x 0.557: 40 /s gives 0.0134 */
        assert_int_equal(
            run("./regolith run scenes/small.scene -o %s %s --set biaxial.strain_rate=%s --quiet",
                dir, small, fast ? "40" : "1"),
            0);
        if (fast) {
            expect_in("warning");
            expect_in("inertial number");
            expect_in("above 1e-2");
        } else {
            assert_null(strstr(out, "warning"));
        }
        snprintf(p, sizeof p, "%s/summary.json", dir);
        char *js = test_read_file(p, NULL);
        assert_non_null(js);
        cJSON *j = cJSON_Parse(js);
        free(js);
        assert_non_null(j);
        cJSON *t0 = cJSON_GetArrayItem(cJSON_GetObjectItem(j, "tests"), 0);
        assert_non_null(t0);
        cJSON *qs = cJSON_GetObjectItem(t0, "quasi_static");
        assert_non_null(qs);
        assert_true(fast ? cJSON_IsFalse(qs) : cJSON_IsTrue(qs));
        const double I = cJSON_GetObjectItem(t0, "inertial_number")->valuedouble;
        if (fast) assert_true(I > 1e-2);
        else assert_true(I < 1e-3);
        cJSON_Delete(j);
    }
}

int main(void) {
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(time_step_above_critical),
        cmocka_unit_test(rolling_spring_too_stiff),
        cmocka_unit_test(vdw_tail_unresolved),
        cmocka_unit_test(servo_gain_above_one),
        cmocka_unit_test(inertial_number_above_1e_2),
    };
    return cmocka_run_group_tests_name("failures reported, not garbage", tests, setup, teardown);
}
