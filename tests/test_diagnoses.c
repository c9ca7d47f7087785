/* test_diagnoses.c - a failure is named for what it is: an overlap the linear spring cannot
 * hold in a stable run is not a "numerical blow-up", and the kn it names keeps the contact's
 * energy under the limit (E = m* vn^2 / 2 = kn' (lim r)^2 / 2); a step above its estimate is
 * named before the servo. */
#include "test_util.h"

#include <string.h>
#include <unistd.h>

#include "bx_servo_watch.h"
#include "dem_world.h"
#include "scene.h"
#include "scene_build.h"

/* Two disks (r = 1 mm, density 2650) meet head on at 0.2 m/s each, no damping, no gravity:
 * with kn = 1e5 the linear spring's largest overlap is v sqrt(m* / kn) = 8.2 % of r, above
 * the 5 % limit, while the step (0.2 x critical) resolves the spring. */
static void soft_impact_is_not_a_blow_up(void **st) {
    (void)st;
    char dir[128], path[256], err[1024];
    snprintf(dir, sizeof dir, "/tmp/regolith_test_diag_%ld", (long)getpid());
    snprintf(path, sizeof path, "mkdir -p %s", dir);
    assert_int_equal(system(path), 0);
    snprintf(path, sizeof path, "%s/p.csv", dir);
    FILE *f = fopen(path, "w");
    assert_non_null(f);
    fputs("x,y,r,vx,vy,omega\n-0.0011,0,0.001,0.2,0,0\n0.0011,0,0.001,-0.2,0,0\n", f);
    fclose(f);
    snprintf(path, sizeof path, "%s/s.scene", dir);
    f = fopen(path, "w");
    assert_non_null(f);
    fputs("[scene]\ntype = free\n[environment]\npreset = custom\ngravity = 0 0\nvdw = "
          "off\n[material]\n"
          "density = 2650\nkn = 1e5\nmu = 0\nlocal_damping = 0\n[particles]\nfile = "
          "p.csv\n[run]\nduration = 0.01\n",
          f);
    fclose(f);
    scene s;
    assert_int_equal(scene_load(path, NULL, 0, &s, err, sizeof err), 0);
    dem_timestep_info ti;
    dem_world *w = scene_free_world_load(&s, 0, &ti, err, sizeof err);
    assert_non_null(w);
    assert_int_equal(dem_world_setup(w), DEM_OK);
    dem_status rc = DEM_OK;
    for (long k = 0; k < 100000 && rc == DEM_OK; k++) rc = dem_world_step(w);
    assert_int_equal(rc, DEM_ERR_OVERLAP);
    const char *e = dem_world_error(w);
    if (!strstr(e, "overlap beyond the linear model's range") || strstr(e, "blow-up")) {
        print_error("%s\n", dem_world_error(w));
        fail();
    }
    /* the kn named: all the energy is the pair's, E = m* v^2 / 2 with v = 0.4 m/s relative */
    const double m = 2650 * M_PI * 1e-6, mstar = 0.5 * m, v = 0.4, lim = 0.05 * 1e-3;
    const double kn_expected = mstar * v * v / (lim * lim);
    const char *k = strstr(dem_world_error(w), "kn >= ");
    assert_non_null(k);
    /* the message's three digits, and central difference's energy error O((omega dt)^2) at
     * omega dt = 0.11 */
    assert_rel(strtod(k + 6, NULL), kn_expected, 0.01);
    dem_world_destroy(w);
    snprintf(path, sizeof path, "rm -rf %s", dir);
    assert_int_equal(system(path), 0);
}

/* Chatter with the step above its estimate names the step; with a gain within the bound it
 * does not blame the gain. */
static void chatter_names_its_cause(void **st) {
    (void)st;
    bx_servo_watch w;
    char msg[400];
    bx_servo_watch_init(&w);
    for (int k = 0; k < 1000 && !bx_servo_watch_push(&w, 0.3 * sin(2 * M_PI * k / 6.0)); k++)
        continue;
    bx_servo_watch_message(&w, 0.8, 3.0, msg, sizeof msg);
    assert_non_null(strstr(msg, "the time step is 3.00 x the critical estimate"));
    assert_non_null(strstr(msg, "not the cause"));
    assert_null(strstr(msg, "too high"));
    bx_servo_watch_message(&w, 0.8, 0.2, msg, sizeof msg);
    assert_null(strstr(msg, "too high"));
    assert_non_null(strstr(msg, "within a <= 0.8"));
    bx_servo_watch_message(&w, 1.5, 0.2, msg, sizeof msg);
    assert_non_null(strstr(msg, "the servo gain 1.5 is too high"));
}

int main(void) {
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(soft_impact_is_not_a_blow_up),
        cmocka_unit_test(chatter_names_its_cause),
    };
    return cmocka_run_group_tests_name("diagnoses", tests, NULL, NULL);
}
