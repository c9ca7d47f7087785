/* test_bed.c - the gallery's building blocks: generated beds (determinism, no overlap, inside
 * the region, at rest and packed like a random packing after deposition), polyline walls,
 * gates (a grain on a removed gate falls freely), and compare in a free scene. */
#include "test_util.h"

#include <string.h>
#include <unistd.h>

#include "scene.h"
#include "scene_bed.h"
#include "scene_build.h"

static char dir[256];

static int setup(void **state) {
    (void)state;
    return test_dir_make(dir, sizeof dir, "test_bed");
}

static int teardown(void **state) {
    (void)state;
    return test_dir_remove(dir);
}

static const char *write_file(const char *name, const char *text) {
    return test_dir_file(dir, name, text);
}

static scene S;

static void load(const char *text, const char *const *sets, int n_sets) {
    const char *path = write_file("t.scene", text);
    char err[2048] = "";
    if (scene_load(path, sets, n_sets, &S, err, sizeof err)) {
        print_error("unexpected error: %s\n", err);
        fail();
    }
}

/* A small, soft bed that settles in a fraction of a second of computing: 300 grains of
 * 1 to 2 mm in a box 6 cm wide. */
static const char *small_bed =
    "[scene]\ntype = free\nseed = 5\n"
    "[material]\nkn = 1e6\nmu = 0.8\nbeta = 2\nzeta_n = 0.3\nlocal_damping = 0\n"
    "[bed]\nregion = 0.001 0.001 0.059 0.1\nradius_min = 1e-3\nradius_max = 2e-3\ncount = 300\n"
    "[wall]\npoints = 0 0.12  0 0  0.06 0  0.06 0.12\n"
    "[run]\nduration = 0.01\ndt_safety = 0.5\n";

static void generation_is_deterministic_inside_and_without_overlap(void **st) {
    (void)st;
    load(small_bed, NULL, 0);
    scene_particles a, b;
    char err[1024];
    assert_int_equal(scene_bed_generate(&S, &a, err, sizeof err), 0);
    assert_int_equal(scene_bed_generate(&S, &b, err, sizeof err), 0);
    assert_int_equal(a.n, 300);
    assert_int_equal(b.n, 300);
    assert_memory_equal(a.x, b.x, (size_t)a.n * sizeof(double));
    assert_memory_equal(a.y, b.y, (size_t)a.n * sizeof(double));
    assert_memory_equal(a.r, b.r, (size_t)a.n * sizeof(double));
    for (int i = 0; i < a.n; i++) {
        assert_true(a.r[i] >= 1e-3 && a.r[i] <= 2e-3);
        assert_true(a.x[i] - a.r[i] >= 0.001 && a.x[i] + a.r[i] <= 0.059);
        assert_true(a.y[i] - a.r[i] >= 0.001 && a.y[i] + a.r[i] <= 0.1);
        for (int j = 0; j < i; j++)
            assert_lt(a.r[i] + a.r[j], hypot(a.x[i] - a.x[j], a.y[i] - a.y[j]));
    }
    /* another seed, another bed */
    const char *sets[] = {"scene.seed=6"};
    load(small_bed, sets, 1);
    scene_particles c;
    assert_int_equal(scene_bed_generate(&S, &c, err, sizeof err), 0);
    assert_true(memcmp(a.r, c.r, (size_t)a.n * sizeof(double)) != 0);
    scene_particles_free(&a);
    scene_particles_free(&b);
    scene_particles_free(&c);
}

static void lognormal_radii_follow_the_median(void **st) {
    (void)st;
    const char *sets[] = {"bed.distribution=lognormal", "bed.radius_median=1.4e-3",
                          "bed.radius_sigma=0.2", "bed.region=0.001 0.001 0.059 0.3"};
    load(small_bed, sets, 4);
    scene_particles a;
    char err[1024];
    assert_int_equal(scene_bed_generate(&S, &a, err, sizeof err), 0);
    /* the truncation to [1, 2] mm is nearly symmetric in ln r about ln 1.4 mm (-0.34, +0.36),
     * so half the grains lie below the median, within the binomial spread 3 sqrt(n) / 2 */
    int below = 0;
    for (int i = 0; i < a.n; i++) below += a.r[i] < 1.4e-3;
    assert_lt(fabs(below - 0.5 * a.n), 1.5 * sqrt((double)a.n));
    scene_particles_free(&a);
}

static void region_too_small_is_an_error(void **st) {
    (void)st;
    const char *sets[] = {"bed.count=5000"};
    load(small_bed, sets, 1);
    scene_particles a;
    char err[1024] = "";
    assert_int_equal(scene_bed_generate(&S, &a, err, sizeof err), -1);
    assert_non_null(strstr(err, "make the region taller"));
}

/* Settle, and measure the packing in the bulk, away from the walls (three diameters) and the
 * surface. */
static double settle_and_pack(const char *const *sets, int n_sets, scene_bed_info *info,
                              scene_particles *p) {
    load(small_bed, sets, n_sets);
    char err[1024];
    if (scene_bed_particles(&S, 0, p, info, err, sizeof err)) {
        print_error("%s\n", err);
        fail();
    }
    double top = 0;
    for (int i = 0; i < p->n; i++) top = fmax(top, p->y[i]);
    const double win[4] = {0.012, 0.012, 0.048, top - 0.012};
    return scene_bed_area_fraction(p, win, 240, 240);
}

static void deposited_bed_is_at_rest_and_randomly_packed(void **st) {
    (void)st;
    scene_bed_info info;
    scene_particles p;
    /* Frictionless disks come to rest near random close packing: area fraction 0.84 for
     * polydisperse disks (O'Hern et al. 2003, phi_RCP = 0.84 in 2D), a little below it in a
     * bed poured under gravity. */
    const char *frictionless[] = {"material.mu=0", "material.rolling=off", "wall.1.mu=0"};
    double phi0 = settle_and_pack(frictionless, 3, &info, &p);
    assert_true(info.at_rest);
    assert_lt(info.ke_per_grain, info.ke_threshold);
    print_message("frictionless: %d grains at rest after %.3f s (%ld steps), area fraction %.3f\n",
                  p.n, info.sim_time, info.steps, phi0);
    assert_true(phi0 > 0.80 && phi0 < 0.86);
    scene_particles_free(&p);
    /* Friction and rolling resistance hold grains where they first touch: a looser random
     * packing, between random loose packing (about 0.77 for frictional disks) and RCP. */
    double phi = settle_and_pack(NULL, 0, &info, &p);
    print_message("mu = 0.8, beta = 2: at rest %d after %.3f s, area fraction %.3f\n", info.at_rest,
                  info.sim_time, phi);
    assert_true(info.at_rest);
    assert_true(phi > 0.74 && phi < phi0);
    /* the same scene and seed settle to the same bits */
    scene_particles q;
    scene_bed_info info2;
    settle_and_pack(NULL, 0, &info2, &q);
    assert_int_equal(p.n, q.n);
    assert_memory_equal(p.x, q.x, (size_t)p.n * sizeof(double));
    assert_memory_equal(p.y, q.y, (size_t)p.n * sizeof(double));
    scene_particles_free(&p);
    scene_particles_free(&q);
}

static void cut_removes_the_grains_inside(void **st) {
    (void)st;
    const char *sets[] = {"bed.remove=0.03 0 0.06 1"};
    load(small_bed, sets, 1);
    scene_particles p;
    char err[1024];
    assert_int_equal(scene_bed_generate(&S, &p, err, sizeof err), 0);
    int n0 = p.n, inside = 0;
    for (int i = 0; i < p.n; i++) inside += p.x[i] >= 0.03;
    assert_int_equal(scene_bed_cut(&S, &p), inside);
    assert_int_equal(p.n, n0 - inside);
    for (int i = 0; i < p.n; i++) assert_lt(p.x[i], 0.03);
    scene_particles_free(&p);
}

static void polyline_becomes_segments(void **st) {
    (void)st;
    write_file("p.csv", "x,y,r,vx,vy,omega\n0.03,0.01,1e-3,0,0,0\n");
    load(
        "[scene]\ntype = free\n[particles]\nfile = p.csv\n"
        "[wall]\npoints = 0 0.1  0 0  0.06 0  0.06 0.1\nmu = 0.3\nrolling = off\nvelocity = 0.1 0\n"
        "[wall]\nfrom = 0 0.05\nto = 0.06 0.05\n",
        NULL, 0);
    dem_timestep_info ti;
    char err[1024];
    dem_world *w = scene_free_world_load(&S, 0, &ti, err, sizeof err);
    assert_non_null(w);
    assert_int_equal(dem_world_wall_count(w), 4);
    const double ends[4][4] = {
        {0, 0.1, 0, 0}, {0, 0, 0.06, 0}, {0.06, 0, 0.06, 0.1}, {0, 0.05, 0.06, 0.05}};
    for (int k = 0; k < 4; k++) {
        assert_true(dem_world_walls(w)[k].x1 == ends[k][0] &&
                    dem_world_walls(w)[k].y1 == ends[k][1]);
        assert_true(dem_world_walls(w)[k].x2 == ends[k][2] &&
                    dem_world_walls(w)[k].y2 == ends[k][3]);
        assert_true(dem_world_walls(w)[k].mu == (k < 3 ? 0.3 : 0.5));
        assert_int_equal(dem_world_walls(w)[k].rolling, k < 3 ? 0 : 1);
        assert_true(dem_world_walls(w)[k].vx == (k < 3 ? 0.1 : 0.0));
    }
    dem_world_destroy(w);
}

/* A grain resting on a gate falls freely once the gate is removed at t0:
 * y(t) = y0 - g (t - t0)^2 / 2 (no damping, nothing else touching it). */
static void grain_falls_when_the_gate_is_removed(void **st) {
    (void)st;
    write_file("g.csv", "x,y,r,vx,vy,omega\n0.01,0.001,1e-3,0,0,0\n");
    load("[scene]\ntype = free\n[environment]\npreset = moon\nvdw = off\n"
         "[material]\nkn = 1e6\nzeta_n = 0.5\nlocal_damping = 0\n[particles]\nfile = g.csv\n"
         "[wall]\nfrom = 0 0\nto = 0.02 0\nremove_at = 0.05\n"
         "[wall]\nfrom = 0 -0.5\nto = 0.02 -0.5\nlift_at = 0.02\nlift_velocity = 0 -1\n",
         NULL, 0);
    dem_timestep_info ti;
    char err[1024];
    dem_world *w = scene_free_world_load(&S, 0, &ti, err, sizeof err);
    assert_non_null(w);
    scene_gates g;
    scene_gates_init(&S, &g);
    double y0 = 0;
    while (dem_world_time(w) < 0.1) {
        scene_gates_apply(&S, &g, w);
        if (dem_world_time(w) < 0.05)
            y0 = dem_world_bodies(w)[0].y; /* at rest on the gate, settled under its weight */
        assert_int_equal(dem_world_step(w), DEM_OK);
        if (dem_world_time(w) < 0.02 - 1e-9) assert_true(dem_world_walls(w)[1].vy == 0.0);
    }
    assert_int_equal(dem_world_wall_count(w),
                     1); /* the gate is gone, the other wall has moved down */
    assert_close(dem_world_walls(w)[0].y1, -0.5 - (dem_world_time(w) - 0.02), 2 * dem_world_dt(w));
    const double t = dem_world_time(w) - 0.05, g_moon = 1.62;
    const double expect = y0 - 0.5 * g_moon * t * t;
    /* leapfrog: the drop is exact to O(dt) of the time the gate opens */
    assert_close(dem_world_bodies(w)[0].y, expect,
                 1e-3 * (y0 - expect) + g_moon * t * 2 * dem_world_dt(w));
    dem_world_destroy(w);
}

static void unused_and_conflicting_keys(void **st) {
    (void)st;
    char err[2048] = "";
    write_file("p.csv", "x,y,r,vx,vy,omega\n0,0,1e-3,0,0,0\n");
    const char *path =
        write_file("u.scene", "[scene]\ntype = free\n[particles]\nfile = p.csv\n[biaxial]\n"
                              "strain_rate = 2\n");
    assert_int_equal(scene_load(path, NULL, 0, &S, err, sizeof err), -1);
    assert_non_null(strstr(err, "u.scene:6: [biaxial] strain_rate"));
    path =
        write_file("u.scene", "[scene]\ntype = biaxial\n[run]\nduration = 1\ntrajectory = off\n");
    assert_int_equal(scene_load(path, NULL, 0, &S, err, sizeof err), -1);
    assert_non_null(strstr(err, "u.scene:5: [run] trajectory is for free scenes"));
    path = write_file("u.scene", "[scene]\ntype = biaxial\n\n[particles]\nfile = p.csv\n");
    assert_int_equal(scene_load(path, NULL, 0, &S, err, sizeof err), -1);
    assert_non_null(strstr(err, "u.scene:5: [particles] file"));
    path = write_file(
        "u.scene",
        "[scene]\ntype = free\n[particles]\nfile = p.csv\n[bed]\nregion = 0 0 1 1\ncount = 3\n");
    assert_int_equal(scene_load(path, NULL, 0, &S, err, sizeof err), -1);
    assert_non_null(strstr(err, "two sources of grains"));
    path = write_file(
        "u.scene",
        "[scene]\ntype = free\n[bed]\nregion = 0 0 1 1\ncount = 3\nradius_sigma = 0.3\n");
    assert_int_equal(scene_load(path, NULL, 0, &S, err, sizeof err), -1);
    assert_non_null(strstr(
        err, "u.scene:6: [bed] radius_median and radius_sigma are for distribution = lognormal"));
    path = write_file("u.scene",
                      "[scene]\ntype = free\n[bed]\nregion = 0 0 1 1\ncount = 3\nfill = 0.5\n");
    assert_int_equal(scene_load(path, NULL, 0, &S, err, sizeof err), -1);
    assert_non_null(strstr(err, "one of count = N or fill"));
    path = write_file(
        "u.scene", "[scene]\ntype = free\n[bed]\nregion = 0 0 1 1\ncount = 3\nsettle = shared\n");
    assert_int_equal(scene_load(path, NULL, 0, &S, err, sizeof err), -1);
    assert_non_null(strstr(err, "u.scene:6: [bed] settle"));
    path = write_file("u.scene",
                      "[scene]\ntype = free\n[bed]\nregion = 0 0 1 1\ncount = 3\nmethod = grow\n");
    assert_int_equal(scene_load(path, NULL, 0, &S, err, sizeof err), -1);
    assert_non_null(strstr(err, "u.scene:6: [bed] method = 'grow'"));
    path = write_file("u.scene",
                      "[scene]\ntype = free\n[particles]\nfile = p.csv\n[wall]\npoints = 0 0 1\n");
    assert_int_equal(scene_load(path, NULL, 0, &S, err, sizeof err), -1);
    assert_non_null(strstr(err, "u.scene:6: [wall] points"));
    path = write_file("u.scene",
                      "[scene]\ntype = free\n[particles]\nfile = p.csv\n[wall]\npoints = 0 0 1 0\n"
                      "from = 0 0\nto = 1 1\n");
    assert_int_equal(scene_load(path, NULL, 0, &S, err, sizeof err), -1);
    assert_non_null(strstr(err, "u.scene:5: [wall] takes from/to"));
    path = write_file(
        "u.scene", "[scene]\ntype = free\n[particles]\nfile = p.csv\n[wall]\nfrom = 0 0\nto = 1 0\n"
                   "lift_velocity = 0 1\n");
    assert_int_equal(scene_load(path, NULL, 0, &S, err, sizeof err), -1);
    assert_non_null(strstr(err, "lift_velocity needs lift_at"));
}

/* [scene] compare in a free scene, run as a user runs it: two worlds that differ only by
 * their environment, from the same settled bed (settle = shared). */
static void compare_runs_two_worlds(void **st) {
    (void)st;
    char path[600], cmd[1400];
    snprintf(path, sizeof path, "%s/c.scene", dir);
    FILE *f = fopen(path, "w");
    assert_non_null(f);
    fprintf(f, "%s[scene]\ncompare = earth moon\n[bed]\nsettle = shared\ncount = 120\n", small_bed);
    fclose(f);
    snprintf(cmd, sizeof cmd, "./regolith run %s -o %s/out -q --no-render", path, dir);
    assert_int_equal(system(cmd), 0);
    const char *names[] = {"final_particles_earth.csv", "final_particles_moon.csv",
                           "trajectory_earth.csv", "trajectory_moon.csv", "summary.json"};
    char *text[5];
    for (int k = 0; k < 5; k++) {
        snprintf(path, sizeof path, "%s/out/%s", dir, names[k]);
        text[k] = test_read_file(path, NULL);
        assert_non_null(text[k]);
    }
    /* the first block of each trajectory (step 0) is the same bed, byte for byte */
    const char *e = text[2], *m = text[3];
    size_t n = 0;
    for (int lines = 0; e[n] && lines < 121; n++) lines += e[n] == '\n';
    assert_memory_equal(e, m, n);
    /* and the two runs end apart: the Moon's grains fell with 1.62 m/s^2, not 9.81 */
    assert_true(strcmp(text[0], text[1]) != 0);
    assert_non_null(strstr(text[4], "\"environments\""));
    assert_non_null(strstr(text[4], "\"moon\""));
    assert_non_null(strstr(text[4], "\"bed_settle\":\t\"shared\""));
    /* run again: the same bytes (seeded bed, deterministic deposition and run) */
    snprintf(cmd, sizeof cmd, "./regolith run %s/c.scene -o %s/again -q --no-render", dir, dir);
    assert_int_equal(system(cmd), 0);
    for (int k = 0; k < 2; k++) {
        snprintf(path, sizeof path, "%s/again/%s", dir, names[k]);
        char *t2 = test_read_file(path, NULL);
        assert_non_null(t2);
        assert_string_equal(t2, text[k]);
        free(t2);
    }
    for (int k = 0; k < 5; k++) free(text[k]);
}

int main(void) {
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(generation_is_deterministic_inside_and_without_overlap),
        cmocka_unit_test(lognormal_radii_follow_the_median),
        cmocka_unit_test(region_too_small_is_an_error),
        cmocka_unit_test(cut_removes_the_grains_inside),
        cmocka_unit_test(polyline_becomes_segments),
        cmocka_unit_test(grain_falls_when_the_gate_is_removed),
        cmocka_unit_test(unused_and_conflicting_keys),
        cmocka_unit_test(deposited_bed_is_at_rest_and_randomly_packed),
        cmocka_unit_test(compare_runs_two_worlds),
    };
    return cmocka_run_group_tests_name("beds, walls, gates, compare", tests, setup, teardown);
}
