/* test_probe.c - the probes' measurements on grains placed by hand, the sampled set, the
 * [probe] and [check] keys, and the checks' evaluation. */
#include "test_util.h"

#include <string.h>
#include <unistd.h>

#include "dem_world.h"
#include "probe.h"
#include "probe_ejecta.h"
#include "probe_out.h"
#include "scene.h"

static scene S;

#define NMAX 400
typedef struct {
    double x[NMAX], y[NMAX], r[NMAX];
    int n;
} grains;

static probe_view view_of(const grains *g, double density) {
    return (probe_view){g->n, 1, g->x, g->y, g->r, density, 0, NULL, NULL, NULL, NULL};
}

static void add(grains *g, double x, double y, double r) {
    g->x[g->n] = x;
    g->y[g->n] = y;
    g->r[g->n] = r;
    g->n++;
}

/* Grains crossing a segment: the signed mass is the sum of rho pi r^2 of those whose path
 * cuts the segment, positive towards the left-hand normal of from -> to. */
static void flow_counts_mass_crossing(void **st) {
    (void)st;
    static grains a, b;
    a.n = b.n = 0;
    /* the segment (0,0) -> (1,0): left-hand normal is +y */
    add(&a, 0.5, -0.1, 0.01), add(&b, 0.5, 0.1, 0.01);   /* up through it: + */
    add(&a, 0.2, 0.1, 0.02), add(&b, 0.2, -0.1, 0.02);   /* down through it: - */
    add(&a, 1.5, -0.1, 0.03), add(&b, 1.5, 0.1, 0.03);   /* crosses the line beyond b: 0 */
    add(&a, 0.7, 0.2, 0.04), add(&b, 0.7, 0.3, 0.04);    /* stays above: 0 */
    add(&a, 0.9, -0.2, 0.05), add(&b, 0.95, 0.05, 0.05); /* up through it: + */
    probe_view pa = view_of(&a, 2000), pb = view_of(&b, 2000);
    const double m = 2000 * M_PI * (0.01 * 0.01 - 0.02 * 0.02 + 0.05 * 0.05);
    assert_close(probe_flow_crossed(&pa, &pb, 0, 0, 1, 0), m, 1e-12);
    /* the segment reversed: the same mass, the other sign */
    assert_close(probe_flow_crossed(&pa, &pb, 1, 0, 0, 0), -m, 1e-12);
}

/* The front: the farthest grain edge along the axis, of the grains above a height. */
static void front_is_the_farthest_edge(void **st) {
    (void)st;
    static grains g;
    g.n = 0;
    add(&g, 0.10, 0.01, 0.01);
    add(&g, 0.35, 0.005, 0.005); /* the farthest in x, but low */
    add(&g, 0.30, 0.05, 0.01);
    add(&g, -0.2, 0.02, 0.01);
    probe_view v = view_of(&g, 1000);
    assert_close(probe_front(&v, 0, NAN), 0.355, 1e-15);
    assert_close(probe_front(&v, 0, 0.008), 0.31, 1e-15); /* only centres above 8 mm */
    assert_close(probe_front(&v, 1, NAN), -0.21, 1e-15);
    assert_close(probe_front(&v, 2, NAN), 0.06, 1e-15);
    assert_true(isnan(probe_front(&v, 0, 1.0)));
}

/* The front with a gap: the grains' extents along the axis joined from origin across empty
 * gaps of at most `gap`; the first wider gap ends the deposit, whatever lies beyond it. Sizes
 * are multiples of 1/64 m so the sums are exact. */
static void front_with_gap_ends_at_the_first_wide_gap(void **st) {
    (void)st;
    static grains g;
    double scratch[2 * NMAX];
    const double u = 1.0 / 64;
    g.n = 0;
    add(&g, 30 * u, 0.01, 2 * u);  /* beyond a gap of 9 u after the deposit: [28, 32] u */
    add(&g, 5 * u, 0.01, 2 * u);   /* the deposit from origin 4 u: [3, 7] u */
    add(&g, 17 * u, 0.01, 2 * u);  /* [15, 19] u, after a gap of 2 u */
    add(&g, 9 * u, 0.01, 2 * u);   /* [7, 11] u, touching */
    add(&g, 12 * u, 0.5, 1 * u);   /* [11, 13] u, high in the air above the deposit's end */
    add(&g, -20 * u, 0.01, 2 * u); /* behind origin: cannot end the deposit */
    probe_view v = view_of(&g, 1000);
    /* gaps of 2 u (13 -> 15) join, 9 u (19 -> 28) do not */
    assert_close(probe_front_gap(&v, 0, NAN, 4 * u, 2 * u, scratch), 19 * u, 0);
    assert_close(probe_front_gap(&v, 0, NAN, 4 * u, 8 * u, scratch), 19 * u, 0);
    assert_close(probe_front_gap(&v, 0, NAN, 4 * u, 9 * u, scratch), 32 * u, 0);
    /* a gap of 1 u: the deposit ends at 13 u (the airborne grain's extent closes 11 -> 13;
     * without it, above = 0.1 leaves only the high grain, which does not reach origin) */
    assert_close(probe_front_gap(&v, 0, NAN, 4 * u, 1 * u, scratch), 13 * u, 0);
    assert_close(probe_front_gap(&v, 0, 0.1, 4 * u, 1 * u, scratch), 4 * u, 0);
    /* a wide gap: the farthest edge, as probe_front gives */
    assert_close(probe_front_gap(&v, 0, NAN, 4 * u, 1.0, scratch), probe_front(&v, 0, NAN), 0);
    /* backwards (-x) from origin 4 u: [3, 7] u covers it, back to 3 u; the grain behind at
     * [-22, -18] u is 21 u away */
    assert_close(probe_front_gap(&v, 1, NAN, 4 * u, 2 * u, scratch), 3 * u, 0);
    assert_close(probe_front_gap(&v, 1, NAN, 4 * u, 21 * u, scratch), -22 * u, 0);
    /* no grain above: nothing to measure */
    assert_true(isnan(probe_front_gap(&v, 0, 1.0, 4 * u, 2 * u, scratch)));
}

/* The kinetic energy: sum of m v^2 / 2 + I w^2 / 2, m = rho pi r^2, I = m r^2 / 2. */
static void kinetic_energy_of_translation_and_spin(void **st) {
    (void)st;
    static grains g;
    g.n = 0;
    add(&g, 0, 0, 0.01);
    add(&g, 1, 0, 0.02);
    const double vx[2] = {3, 0}, vy[2] = {4, -1}, w[2] = {0, 50};
    probe_view v = view_of(&g, 2000);
    assert_true(isnan(probe_kinetic(&v))); /* no velocities: nothing to sum */
    v.vx = vx, v.vy = vy, v.w = w;
    const double m0 = 2000 * M_PI * 1e-4, m1 = 2000 * M_PI * 4e-4;
    const double e = 0.5 * m0 * 25 + 0.5 * m1 * 1 + 0.5 * (0.5 * m1 * 4e-4) * 2500;
    assert_close(probe_kinetic(&v), e, 1e-12 * e);
}

/* The height over a vertical: y + sqrt(r^2 - dx^2) of the highest circle over it. */
static void height_at_and_in_a_band(void **st) {
    (void)st;
    static grains g;
    g.n = 0;
    add(&g, 0.0, 1.0, 0.5);
    add(&g, 0.6, 1.2, 0.5);
    probe_view v = view_of(&g, 1000);
    /* at x = 0.3 both circles reach: 1 + sqrt(0.25 - 0.09) = 1.4, 1.2 + 0.4 = 1.6 */
    assert_close(probe_height_at(&v, 0.3), 1.6, 1e-12);
    assert_close(probe_height_at(&v, -0.3), 1.4, 1e-12);
    assert_true(isnan(probe_height_at(&v, 2.0)));
    assert_close(probe_height_band(&v, -1, 0.5), 1.5, 1e-15);
    assert_close(probe_height_band(&v, -1, 1), 1.7, 1e-15);
}

/* Grains laid along a surface of known slope give that angle (tan 30 deg = 0.577). */
static void angle_of_a_laid_slope(void **st) {
    (void)st;
    static grains g;
    g.n = 0;
    const double slope = tan(30.0 * M_PI / 180.0), r = 0.5e-3;
    for (int i = 0; i < 100; i++) {
        const double x = 1e-3 * i;
        add(&g, x, slope * x - r, r);            /* the surface grains: tops on the line */
        add(&g, x + 0.5e-3, slope * x - 5e-3, r); /* buried grains below them */
    }
    probe_view v = view_of(&g, 1000);
    double scratch[40];
    assert_close(probe_angle(&v, 0.0, 0.1, 20, scratch), 30.0, 0.5);
    /* mirrored (a pile's other flank): the same angle */
    for (int i = 0; i < g.n; i++) g.x[i] = -g.x[i];
    assert_close(probe_angle(&v, -0.1, 0.0, 20, scratch), 30.0, 0.5);
    /* a level bed */
    for (int i = 0; i < g.n; i++) g.y[i] = i % 2 ? 0.0 : 1e-3;
    assert_close(probe_angle(&v, -0.1, 0.0, 20, scratch), 0.0, 0.5);
    /* one bin with grains is no line */
    g.n = 1;
    v = view_of(&g, 1000);
    assert_true(isnan(probe_angle(&v, -0.1, 0.0, 20, scratch)));
}

/* A level bed with a V-shaped notch: its depth and width against the initial profile. */
static void crater_depth_and_width(void **st) {
    (void)st;
    enum { NB = 10 };
    double top0[NB], top[NB];
    for (int k = 0; k < NB; k++) top0[k] = top[k] = 1.0;
    top[4] = 0.7, top[5] = 0.6, top[6] = 0.95; /* bin 6's drop is below the threshold */
    top[3] = NAN;                             /* emptied: in the width, not the depth */
    double depth, width;
    probe_crater(top0, top, NB, 0.0, 2.0, 0.1, &depth, &width);
    assert_close(depth, 0.4, 1e-12);
    assert_close(width, 3 * 0.2, 1e-12); /* bins 3 to 5 */
    /* a bin far out that lost a grain is not the crater: the span stops at bin 6 */
    top[8] = 0.8;
    probe_crater(top0, top, NB, 0.0, 2.0, 0.1, &depth, &width);
    assert_close(width, 3 * 0.2, 1e-12);
    probe_crater(top0, top0, NB, 0.0, 2.0, 0.1, &depth, &width);
    assert_close(depth, 0.0, 0);
    assert_close(width, 0.0, 0);
}

/* Ejecta: the farthest |x - origin| of a grain whose bottom is above the initial surface plus
 * the height; grains on or in the bed do not count. */
static void ejecta_counts_only_airborne_grains(void **st) {
    (void)st;
    enum { NB = 4 };
    double top0[NB] = {1.0, 1.0, NAN, 1.0}; /* bins of 1 m over [0, 4) */
    static grains g;
    g.n = 0;
    add(&g, 3.5, 1.0, 0.1);  /* in the surface: no */
    add(&g, 0.5, 1.5, 0.1);  /* 0.4 above: yes, 1.5 from the origin */
    add(&g, 2.5, 1.25, 0.1); /* 0.15 above, over the empty bin (nearest: bin 1 or 3): no */
    add(&g, 9.0, 2.0, 0.1);  /* beyond the range (nearest bin 3): yes, 7 */
    probe_view v = view_of(&g, 1000);
    assert_close(probe_ejecta(&v, top0, NB, 0, 4, 2.0, 0.2), 7.0, 1e-15);
    g.n = 3;
    v = view_of(&g, 1000);
    assert_close(probe_ejecta(&v, top0, NB, 0, 4, 2.0, 0.2), 1.5, 1e-15);
    g.n = 1;
    v = view_of(&g, 1000);
    assert_close(probe_ejecta(&v, top0, NB, 0, 4, 2.0, 0.2), -1.0, 0);
}

/* One flight's effective gravity is the drag-free ballistic law solved for g: a grain leaving
 * at v = 1 m/s, theta = 50 deg and back at its height at the range v^2 sin(2 theta) / g gives
 * g; at any other point of the parabola y = y0 + vy t - g t^2 / 2 (x = x0 + vx t) too. */
static void flight_g_is_the_ballistic_law(void **st) {
    (void)st;
    const double v = 1.0, th = 50.0 * M_PI / 180.0, vx = v * cos(th), vy = v * sin(th);
    for (int k = 0; k < 2; k++) {
        const double g = k ? 1.62 : 9.81, range = v * v * sin(2 * th) / g;
        probe_flight f = {0.1, 0.05, vx, vy, 0, 0.1 + range, 0.05, 0, 0, 0, 0};
        assert_rel(probe_flight_g(&f), g, 1e-12);
        const double t = 0.7 * 2 * vy / g; /* on the way down, below the apex */
        f.x1 = 0.1 + vx * t, f.y1 = 0.05 + vy * t - 0.5 * g * t * t;
        assert_rel(probe_flight_g(&f), g, 1e-12);
    }
    probe_flight up = {0,    0, 0, 1, 0, 0,
                       0.03, 0, 0, 0, 0}; /* straight up: no range to solve with */
    assert_true(isnan(probe_flight_g(&up)));
}

/* The surface a flight is measured against: the nearest bin that had grains, clamped ends. */
static void surface_is_the_nearest_filled_bin(void **st) {
    (void)st;
    const double top0[4] = {NAN, 1.0, NAN, 3.0}; /* bins of 1 m over [0, 4) */
    assert_close(probe_surface_at(top0, 4, 0, 4, 0.5), 1.0, 0);
    assert_close(probe_surface_at(top0, 4, 0, 4, 1.5), 1.0, 0);
    assert_close(probe_surface_at(top0, 4, 0, 4, 2.5), 1.0,
                 0); /* bin 1 and 3 equally near: the lower */
    assert_close(probe_surface_at(top0, 4, 0, 4, 9.0), 3.0, 0);
    assert_close(probe_surface_at(top0, 4, 0, 4, -1e300), 1.0, 0);
    assert_close(probe_surface_at(top0, 4, 0, 4, NAN), 1.0, 0);
    const double none[2] = {NAN, NAN};
    assert_true(isnan(probe_surface_at(none, 2, 0, 1, 0.5)));
}

/* Three grains sampled by hand over a flat surface at y = 0 (above = 0.01): grain 0 flies a
 * parabola from x = 0 and lands; grain 1 flies the same parabola from x = 1 but is knocked in
 * the air at t = 0.05 (its vx drops to 0.3 of itself) and lands later; grain 2 lies on the
 * surface. Two flights: grain 1's is struck, its free part ending at the last sample before
 * the knock. Both free parts give g_eff = g; reach is the farther of the two landings. */
static void flights_followed_from_launch_to_landing(void **st) {
    (void)st;
    const double g = 9.81, r = 0.002, vx = 0.4, vy = 0.6, dt = 0.005;
    double x[3], y[3], r3[3] = {r, r, r}, u[3], w[3];
    const int ids[3] = {2, 0, 1}; /* slots hold identities in another order */
    const double top0[10] = {0, 0, 0, 0, 0, 0, 0, 0, 0, 0};
    probe_flights *pf = probe_flights_create();
    assert_non_null(pf);
    for (int k = 0; k <= 30; k++) {
        const double t = k * dt;
        /* slot 1: identity 0, the clean flight; slot 2: identity 1, knocked at t = 0.05 */
        x[1] = vx * t, y[1] = r + vy * t - 0.5 * g * t * t, u[1] = vx, w[1] = vy - g * t;
        const double vx1 = t < 0.05 - 1e-12 ? vx : 0.3 * vx;
        x[2] = 1 + (t < 0.05 ? vx * t : vx * 0.05 + vx1 * (t - 0.05)), y[2] = y[1], u[2] = vx1,
        w[2] = w[1];
        x[0] = 2, y[0] = r, u[0] = 0, w[0] = 0;
        if (y[1] < r) y[1] = y[2] = r, w[1] = w[2] = 0; /* landed */
        const probe_view v = {3, 1, x, y, r3, 3000, 0, NULL, u, w, NULL};
        assert_int_equal(probe_flights_sample(pf, &v, ids, top0, 10, 0, 3, 0.01, t), 0);
    }
    assert_int_equal(probe_flights_count(pf), 2); /* both land at t = 0.105, in slot order */
    const probe_flight *f0 = probe_flights_get(pf, 0), *f1 = probe_flights_get(pf, 1);
    assert_false(f0->struck);
    assert_true(f1->struck);
    assert_close(f0->t0, 0.02, 1e-15); /* the first sample with the bottom above 0.01 */
    assert_close(f0->t1, 0.1, 1e-15);  /* the last one */
    assert_close(f0->xe, vx * 0.1, 1e-15);
    assert_close(f1->t0, 0.02, 1e-15);
    assert_close(f1->t1, 0.045, 1e-15); /* the last sample before the knock */
    assert_close(f1->xe, 1 + vx * 0.05 + 0.3 * vx * 0.05, 1e-12);
    for (int k = 0; k < 2; k++) assert_rel(probe_flight_g(probe_flights_get(pf, k)), g, 1e-9);
    assert_rel(probe_flights_measure(pf, PROBE_M_G_EFF, 0), g, 1e-9);
    assert_rel(probe_flights_measure(pf, PROBE_M_RANGE_V2, 0), 1 / g, 1e-9);
    assert_close(probe_flights_measure(pf, PROBE_M_FLIGHTS, 0), 2, 0);
    assert_close(probe_flights_measure(pf, PROBE_M_STRUCK, 0), 1, 0);
    /* reach: the 90th percentile (nearest rank: the larger of two) of |xe - 0.5| */
    assert_close(probe_flights_measure(pf, PROBE_M_REACH, 0.5),
                 fmax(fabs(f0->xe - 0.5), fabs(f1->xe - 0.5)), 1e-15);
    /* speed: the median of the two launch speeds, the same launch */
    assert_rel(probe_flights_measure(pf, PROBE_M_SPEED, 0), hypot(f0->vx0, f0->vy0), 1e-15);
    /* a view without velocities, or an identity out of range, is refused */
    const probe_view nov = {3, 1, x, y, r3, 3000, 0, NULL, NULL, NULL, NULL};
    assert_int_equal(probe_flights_sample(pf, &nov, ids, top0, 10, 0, 3, 0.01, 1), -1);
    const int bad[3] = {0, 1, 3};
    const probe_view v = {3, 1, x, y, r3, 3000, 0, NULL, u, w, NULL};
    assert_int_equal(probe_flights_sample(pf, &v, bad, top0, 10, 0, 3, 0.01, 1), -1);
    probe_flights_destroy(pf);
}

/* The ballistic range from the world itself: one grain launched from a floor wall at
 * v = 0.6 m/s, theta = 55 deg, sampled every 200 steps (as the scene's probe samples at its
 * frames) until it has landed (its bottom back within a radius of the floor). The flight's g_eff is the world's g within 1 % (the velocity
 * kept is the half step's, g dt / 2 off, 1e-5 of vy), and the range per v^2 sin 2 theta on the
 * Moon over the Earth's is 9.81 / 1.62 within 1 %. */
static double launched_range_per_v2(double g) {
    const double R = 0.002, KN = 1e7, v = 0.6, th = 55.0 * M_PI / 180.0;
    dem_world *w = dem_world_create(1);
    dem_world_edit_material(w)->density = 3100;
    dem_world_edit_material(w)->kn = KN;
    dem_world_edit_material(w)->ks = 0.5 * KN;
    dem_world_edit_material(w)->mu = 0.5;
    dem_world_edit_material(w)->zeta_r = 1.0;
    dem_world_edit_env(w)->gy = -g;
    dem_world_add(w, 0, R, R, v * cos(th), v * sin(th), 0);
    const int fl = dem_world_add_wall(w, -1.0, 0.0, 10.0, 0.0);
    dem_world_edit_wall(w, fl)->kn = KN;
    dem_world_edit_wall(w, fl)->ks = 0.5 * KN;
    dem_world_prepare(w);
    dem_world_set_dt(w, 1e-5);
    const double top0[2] = {0, 0}; /* the floor is the initial surface */
    const int id = 0;
    probe_flights *pf = probe_flights_create();
    assert_non_null(pf);
    for (long k = 0; k < 200000 && probe_flights_count(pf) == 0; k++) {
        if (k % 200 == 0) {
            const dem_body *b = dem_world_bodies(w);
            const probe_view pv = {1,        sizeof(dem_body) / sizeof(double),
                                   &b[0].x,  &b[0].y,
                                   &b[0].r,  3100,
                                   0,        NULL,
                                   &b[0].vx, &b[0].vy,
                                   &b[0].w};
            assert_int_equal(
                probe_flights_sample(pf, &pv, &id, top0, 2, -1, 1, R, dem_world_time(w)), 0);
        }
        assert_int_equal(dem_world_step(w), DEM_OK);
    }
    assert_int_equal(probe_flights_count(pf), 1);
    assert_false(probe_flights_get(pf, 0)->struck);
    assert_rel(probe_flights_measure(pf, PROBE_M_G_EFF, 0), g, 0.01);
    const double rv2 = probe_flights_measure(pf, PROBE_M_RANGE_V2, 0);
    probe_flights_destroy(pf);
    dem_world_destroy(w);
    return rv2;
}

static void flights_measure_the_worlds_gravity(void **st) {
    (void)st;
    const double e = launched_range_per_v2(9.81), m = launched_range_per_v2(1.62);
    assert_rel(m / e, 9.81 / 1.62, 0.01);
}

static void write_file(const char *path, const char *text) {
    FILE *f = fopen(path, "w");
    assert_non_null(f);
    fputs(text, f);
    fclose(f);
}

static int load_text(const char *text, char *err, size_t n) {
    const char *path = "build/tests/probe_test.scene"; /* the tests run from the top folder */
    assert_int_equal(system("mkdir -p build/tests"), 0);
    write_file(path, text);
    return scene_load(path, NULL, 0, &S, err, n);
}

#define FREE_HEAD "[scene]\ntype = free\n[particles]\nfile = ../../scenes/free/slope.csv\n"

/* The keys parse into scene_probe and scene_check; wrong ones are named with their line. */
static void probe_and_check_keys(void **st) {
    (void)st;
    char err[2048];
    assert_int_equal(
        load_text(FREE_HEAD
                  "[probe]\nname = out\ntype = flow\nfrom = 0 0\nto = 1 0\nwindow = 0.1\n"
                  "[probe]\nname = runout\ntype = front\naxis = -x\nabove = 0.002\nevery = 50\n"
                  "[check]\nprobe = runout\nstat = max\nexpect = 1.5\ntolerance = 0.1\n"
                  "env = ratio\nformula = sqrt(9.81 / 1.62)\n",
                  err, sizeof err),
        0);
    assert_int_equal(S.n_probes, 2);
    assert_int_equal(S.probes[0].type, PROBE_FLOW);
    assert_close(S.probes[0].to[0], 1.0, 0);
    assert_int_equal(S.probes[1].axis, 1);
    assert_int_equal(S.probes[1].every, 50);
    assert_int_equal(S.n_checks, 1);
    assert_int_equal(S.checks[0].stat, CHECK_MAX);
    assert_string_equal(S.checks[0].env, "ratio");
    assert_string_equal(S.checks[0].formula, "sqrt(9.81 / 1.62)");
    /* an override of the second probe */
    const char *sets[] = {"probe.2.above=0.004"};
    assert_int_equal(scene_load("build/tests/probe_test.scene", sets, 1, &S, err, sizeof err), 0);
    assert_close(S.probes[1].above, 0.004, 0);
    /* errors */
    assert_int_equal(load_text(FREE_HEAD "[probe]\nname = a\ntype = slope\n", err, sizeof err), -1);
    assert_non_null(strstr(err, "probe_test.scene:7"));
    assert_non_null(strstr(err, "flow front height angle crater ejecta"));
    assert_int_equal(
        load_text(FREE_HEAD "[probe]\nname = a\ntype = flow\nfrom = 0 0\n", err, sizeof err), -1);
    assert_non_null(strstr(err, "needs from"));
    assert_int_equal(load_text(FREE_HEAD
                               "[probe]\nname = a\ntype = angle\nrange = 0 1\nwindow = 2\n",
                               err, sizeof err),
                     -1);
    assert_non_null(strstr(err, "for type = flow"));
    assert_int_equal(load_text(FREE_HEAD "[probe]\nname = a\ntype = height\n", err, sizeof err),
                     -1);
    assert_non_null(strstr(err, "at = x or range"));
    assert_int_equal(load_text(FREE_HEAD "[probe]\nname = a b\ntype = height\n", err, sizeof err),
                     -1);
    assert_non_null(strstr(err, "CSV column"));
    assert_int_equal(load_text(FREE_HEAD
                               "[probe]\nname = a\ntype = front\n[probe]\nname = a\ntype = front\n",
                               err, sizeof err),
                     -1);
    assert_non_null(strstr(err, "used twice"));
    assert_int_equal(load_text(FREE_HEAD
                               "[probe]\nname = a\ntype = front\n[check]\nprobe = b\nexpect = 1\n"
                               "tolerance = 1\n",
                               err, sizeof err),
                     -1);
    assert_non_null(strstr(err, "not a [probe]"));
    assert_int_equal(load_text(FREE_HEAD
                               "[probe]\nname = a\ntype = front\n[check]\nprobe = a\nexpect = 1\n",
                               err, sizeof err),
                     -1);
    assert_non_null(strstr(err, "tolerance"));
    /* a key the type does not use is refused, not ignored */
    assert_int_equal(load_text(FREE_HEAD "[probe]\nname = a\ntype = height\nat = 0\naxis = y\n",
                               err, sizeof err),
                     -1);
    assert_non_null(strstr(err, "axis is for type = front"));
    assert_int_equal(
        load_text(FREE_HEAD "[probe]\nname = a\ntype = front\nbins = 5\n", err, sizeof err), -1);
    assert_non_null(strstr(err, "bins is for"));
    assert_int_equal(load_text(FREE_HEAD
                               "[probe]\nname = a\ntype = angle\nrange = 0 1\nmeasure = width\n",
                               err, sizeof err),
                     -1);
    assert_non_null(strstr(err, "measure is for type = crater"));
    /* gap (front only), kinetic (no band), fraction (tdecay only) */
    assert_int_equal(
        load_text(FREE_HEAD
                  "[probe]\nname = a\ntype = front\ngap = 0.004\n[probe]\nname = k\n"
                  "type = kinetic\n[check]\nprobe = k\nstat = tdecay\nfraction = 0.05\nexpect = 1\n"
                  "tolerance = 1\n",
                  err, sizeof err),
        0);
    assert_close(S.probes[0].gap, 0.004, 0);
    assert_int_equal(S.probes[1].type, PROBE_KINETIC);
    assert_int_equal(S.checks[0].stat, CHECK_TDECAY);
    assert_close(S.checks[0].fraction, 0.05, 0);
    assert_int_equal(load_text(FREE_HEAD "[probe]\nname = a\ntype = height\nat = 0\ngap = 0.004\n",
                               err, sizeof err),
                     -1);
    assert_non_null(strstr(err, "gap is for type = front"));
    assert_int_equal(
        load_text(FREE_HEAD "[probe]\nname = a\ntype = front\ngap = -1\n", err, sizeof err), -1);
    assert_non_null(strstr(err, "gap"));
    assert_int_equal(
        load_text(FREE_HEAD "[probe]\nname = k\ntype = kinetic\nrange = 0 1\n", err, sizeof err),
        -1);
    assert_non_null(strstr(err, "not for type = kinetic"));
    assert_int_equal(
        load_text(FREE_HEAD
                  "[probe]\nname = k\ntype = kinetic\n[check]\nprobe = k\nfraction = 0.1\n"
                  "expect = 1\ntolerance = 1\n",
                  err, sizeof err),
        -1);
    assert_non_null(strstr(err, "fraction is for stat = tdecay"));
    assert_int_equal(
        load_text(FREE_HEAD "[probe]\nname = k\ntype = kinetic\n[check]\nprobe = k\nstat = tdecay\n"
                            "fraction = 1.5\nexpect = 1\ntolerance = 1\n",
                  err, sizeof err),
        -1);
    assert_non_null(strstr(err, "fraction"));
    /* ejecta: farthest (the default) or a flight statistic; the others' measures are refused */
#define EJ FREE_HEAD "[probe]\nname = a\ntype = ejecta\nrange = 0 1\nabove = 0.005\n"
    assert_int_equal(load_text(EJ, err, sizeof err), 0);
    assert_int_equal(S.probes[0].measure, -1); /* the set takes farthest */
    assert_int_equal(load_text(EJ "measure = g_eff\n", err, sizeof err), 0);
    assert_int_equal(S.probes[0].measure, PROBE_M_G_EFF);
    assert_int_equal(load_text(EJ "measure = flights\n", err, sizeof err), 0);
    assert_int_equal(S.probes[0].measure, PROBE_M_FLIGHTS);
    assert_int_equal(load_text(EJ "measure = depth\n", err, sizeof err), -1);
    assert_non_null(strstr(err, "type = ejecta measures farthest, g_eff"));
#undef EJ
    assert_int_equal(load_text(FREE_HEAD
                               "[probe]\nname = a\ntype = crater\nrange = 0 1\nmeasure = reach\n",
                               err, sizeof err),
                     -1);
    assert_non_null(strstr(err, "crater measures depth, width or wall"));
    /* a biaxial scene has no probes */
    assert_int_equal(
        load_text("[scene]\ntype = biaxial\n[probe]\nname = a\ntype = front\n", err, sizeof err),
        -1);
    assert_non_null(strstr(err, "for free scenes"));
}

/* A body's readings, by hand: a footing 20 mm wide whose lowest point is at 4 mm, 3 mm below
 * the surface at 7 mm, carrying fy = 30 N/m: depth 3 mm, pressure 30 / 0.02 = 1500 Pa. */
static void body_readings(void **st) {
    (void)st;
    const dem_body_state b = {.x = 0.05, .y = 0.006, .fy = 30.0, .lowest = 0.004, .sinkage = 0.0025,
                              .width = 0.02, .contacts = 4};
    assert_close(probe_body(&b, PROBE_M_DEPTH, 0.007), 0.003, 1e-15);
    assert_close(probe_body(&b, PROBE_M_SINKAGE, 0.007), 0.0025, 0);
    assert_close(probe_body(&b, PROBE_M_FORCE, 0.007), 30.0, 0);
    assert_close(probe_body(&b, PROBE_M_PRESSURE, 0.007), 1500.0, 1e-9);
    assert_close(probe_body(&b, PROBE_M_X, 0.007), 0.05, 0);
    assert_close(probe_body(&b, PROBE_M_Y, 0.007), 0.006, 0);
    assert_true(isnan(probe_body(&b, PROBE_M_DEPTH, NAN))); /* no grains under it */
    const dem_body_state thin = {.fy = 1.0, .width = 0.0};
    assert_true(isnan(probe_body(&thin, PROBE_M_PRESSURE, 0)));
}

#define BODY_HEAD FREE_HEAD "[body]\nshape = disk\ncenter = 0.5 0.2\nradius = 0.01\n"

/* The set reads body N of the view: depth against the surface under the body at the first
 * sample (the highest grain top within its width), which later samples keep; pressure as the
 * mean force since the last sample (the change of the body's impulse over the time between)
 * over the width. */
static void body_probe_sampled(void **st) {
    (void)st;
    char err[2048];
    assert_int_equal(load_text(BODY_HEAD
                               "[probe]\nname = d\ntype = body\nbody = 1\nmeasure = depth\n"
                               "[probe]\nname = p\ntype = body\nbody = 1\nmeasure = pressure\n"
                               "[probe]\nname = s\ntype = body\nbody = 1\n",
                               err, sizeof err),
                     0);
    assert_int_equal(S.probes[0].body, 1);
    probe_set *ps = probe_set_create(&S, 0.1, err, sizeof err);
    assert_non_null(ps);
    assert_string_equal(probe_set_unit(ps, 0), "m");
    assert_string_equal(probe_set_unit(ps, 1), "Pa");
    static grains g;
    g.n = 0;
    add(&g, 0.50, 0.010, 0.002);  /* under the body: top 12 mm */
    add(&g, 0.508, 0.008, 0.002); /* under it, lower: top 10 mm */
    add(&g, 0.53, 0.050, 0.002);  /* beside it (outside 0.49..0.51): not the surface */
    dem_body_state b = {.x = 0.5, .y = 0.2, .lowest = 0.19, .width = 0.02, .fy = 0.0};
    probe_view v = view_of(&g, 1000);
    v.n_bodies = 1;
    v.bodies = &b;
    assert_int_equal(probe_set_sample(ps, &v, (int[]){0, 1, 2}, 0.0), 0);
    /* the force now 9 N/m, its mean since the first sample 4 N/m: the pressure is the mean */
    b.lowest = 0.009, b.fy = 9.0, b.impulse_y = 4.0 * 0.1, b.sinkage = 0.001;
    g.y[0] = 0.0; /* the grain under it pushed down: the surface of the first sample stays */
    assert_int_equal(probe_set_sample(ps, &v, (int[]){0, 1, 2}, 0.1), 0);
    assert_close(probe_set_values(ps, 0)[0], 0.012 - 0.19, 1e-15);
    assert_close(probe_set_values(ps, 0)[1], 0.012 - 0.009, 1e-15);
    assert_close(probe_set_values(ps, 1)[1], 4.0 / 0.02, 1e-12);
    assert_close(probe_set_values(ps, 2)[1], 0.001, 0); /* measure defaults to sinkage */
    probe_set_destroy(ps);
}

/* A set of given probes (a shear box's readings): the rows the caller records come back as
 * recorded, past the first growth of the series (256 rows), with the names, units and times
 * given; it is never due for a sample and refuses one, as a measured set refuses a record;
 * more probes than a set holds is an error. */
static void given_probes_recorded(void **st) {
    (void)st;
    char err[256];
    const char *names[2] = {"displacement", "shear stress"}, *units[2] = {"m", "Pa"};
    probe_set *ps = probe_set_create_given(2, names, units, err, sizeof err);
    assert_non_null(ps);
    assert_int_equal(probe_set_count(ps), 2);
    assert_string_equal(probe_set_name(ps, 1), "shear stress");
    assert_string_equal(probe_set_unit(ps, 0), "m");
    assert_string_equal(probe_set_unit(ps, 1), "Pa");
    assert_int_equal(probe_set_find(ps, "displacement"), 0);
    for (int i = 0; i < 300; i++)
        assert_int_equal(probe_set_record(ps, 1e-5 * i, (double[]){1e-5 * i, 100.0 + i}), 0);
    assert_int_equal(probe_set_rows(ps), 300);
    assert_true(probe_set_times(ps)[299] == 1e-5 * 299);
    assert_true(probe_set_values(ps, 0)[299] == 1e-5 * 299);
    assert_true(probe_set_values(ps, 1)[0] == 100.0 && probe_set_values(ps, 1)[299] == 399.0);
    assert_int_equal(probe_set_due(ps, 0, 0.0), 0);
    probe_view v = {0};
    assert_int_equal(probe_set_sample(ps, &v, NULL, 0.0), -1);
    assert_int_equal(probe_set_rows(ps), 300);
    probe_set_destroy(ps);
    static scene none;
    probe_set *measured = probe_set_create(&none, 0.1, err, sizeof err);
    assert_non_null(measured);
    assert_int_equal(probe_set_record(measured, 0.0, (double[]){1.0}), -1);
    probe_set_destroy(measured);
    assert_null(probe_set_create_given(SCENE_MAX_PROBES + 1, names, units, err, sizeof err));
    assert_non_null(strstr(err, "given probes"));
}

/* The bearing capacity by the settlement criterion (probe.h), by hand: a footing 20 mm wide
 * read at settlement s = 2 mm. The pressures of the samples (the mean since the previous one)
 * rise to a peak of 6 kPa at 1 mm and fall to 5 kPa at 2 mm: the capacity is the peak, empty
 * (NAN) until the settlement reaches 2 mm, then held whatever follows. A curve still rising
 * at s (a loose bed) gives its pressure there. The target reads the servo's target over the
 * width. */
static void body_bearing_by_settlement(void **st) {
    (void)st;
    char err[2048];
    static const double fy_peak[5] = {0, 80, 120, 100, 200}, sink[5] = {0, 5e-4, 1e-3, 2e-3, 3e-3};
    static const double fy_rise[5] = {0, 40, 80, 100, 200};
    for (int c = 0; c < 2; c++) {
        assert_int_equal(load_text(BODY_HEAD "[probe]\nname = q\ntype = body\nbody = 1\n"
                                             "measure = bearing\nsettlement = 0.002\n"
                                             "[probe]\nname = t\ntype = body\nbody = 1\n"
                                             "measure = target\n",
                                   err, sizeof err),
                         0);
        probe_set *ps = probe_set_create(&S, 0.1, err, sizeof err);
        assert_non_null(ps);
        assert_string_equal(probe_set_unit(ps, 0), "Pa");
        assert_string_equal(probe_set_unit(ps, 1), "Pa");
        static grains g;
        g.n = 0;
        add(&g, 0.50, 0.010, 0.002);
        dem_body_state b = {.x = 0.5, .y = 0.2, .lowest = 0.19, .width = 0.02, .target = 50.0};
        probe_view v = view_of(&g, 1000);
        v.n_bodies = 1;
        v.bodies = &b;
        for (int k = 0; k < 5; k++) {
            const double fy = c == 0 ? fy_peak[k] : fy_rise[k];
            b.impulse_y += fy * 0.1; /* the mean force over the interval is fy */
            b.sinkage = sink[k];
            assert_int_equal(probe_set_sample(ps, &v, (int[]){0}, 0.1 * k), 0);
        }
        const double *q = probe_set_values(ps, 0);
        for (int k = 0; k < 3; k++) assert_true(isnan(q[k]));
        assert_close(q[3], c == 0 ? 120 / 0.02 : 100 / 0.02, 1e-9);
        assert_close(q[4], q[3], 0); /* held after the criterion */
        assert_close(probe_set_values(ps, 1)[4], 50.0 / 0.02, 1e-12);
        probe_set_destroy(ps);
    }
    /* settlement belongs to measure = bearing, which needs it */
    assert_int_equal(load_text(BODY_HEAD "[probe]\nname = q\ntype = body\nbody = 1\n"
                                         "measure = bearing\n",
                               err, sizeof err),
                     -1);
    assert_non_null(strstr(err, "measure = bearing needs settlement"));
    assert_int_equal(load_text(BODY_HEAD "[probe]\nname = q\ntype = body\nbody = 1\n"
                                         "measure = force\nsettlement = 0.002\n",
                               err, sizeof err),
                     -1);
    assert_non_null(strstr(err, "settlement is for type = body, measure = bearing"));
    assert_int_equal(load_text(BODY_HEAD "[probe]\nname = q\ntype = ejecta\nrange = 0 1\n"
                                         "above = 0.01\nmeasure = bearing\n",
                               err, sizeof err),
                     -1);
    assert_non_null(strstr(err, "type = ejecta measures"));
    /* [render] plot_x names a probe */
    assert_int_equal(load_text(BODY_HEAD "[probe]\nname = q\ntype = body\nbody = 1\n"
                                         "[render]\nplot_x = depth\n",
                               err, sizeof err),
                     -1);
    assert_non_null(strstr(err, "plot_x = depth: no [probe] of that name"));
    assert_int_equal(load_text(BODY_HEAD "[probe]\nname = q\ntype = body\nbody = 1\n"
                                         "[render]\nplot_x = q\n",
                               err, sizeof err),
                     0);
}

/* type = body needs body = N of the scene's [body]s; its keys are refused elsewhere. */
static void body_probe_keys(void **st) {
    (void)st;
    char err[2048];
    assert_int_equal(load_text(BODY_HEAD "[probe]\nname = a\ntype = body\n", err, sizeof err), -1);
    assert_non_null(strstr(err, "needs body = N"));
    assert_int_equal(
        load_text(BODY_HEAD "[probe]\nname = a\ntype = body\nbody = 2\n", err, sizeof err), -1);
    assert_non_null(strstr(err, "probe_test.scene:9"));
    assert_non_null(strstr(err, "scene's 1 [body]"));
    assert_int_equal(load_text(BODY_HEAD
                               "[probe]\nname = a\ntype = body\nbody = 1\nmeasure = width\n",
                               err, sizeof err),
                     -1);
    assert_non_null(strstr(err, "type = body measures"));
    assert_int_equal(load_text(BODY_HEAD
                               "[probe]\nname = a\ntype = body\nbody = 1\nmeasure = g_eff\n",
                               err, sizeof err),
                     -1);
    assert_non_null(strstr(err, "type = body measures"));
    assert_int_equal(load_text(BODY_HEAD
                               "[probe]\nname = a\ntype = crater\nrange = 0 1\nmeasure = force\n",
                               err, sizeof err),
                     -1);
    assert_non_null(strstr(err, "crater measures depth, width or wall"));
    assert_int_equal(
        load_text(BODY_HEAD "[probe]\nname = a\ntype = front\nbody = 1\n", err, sizeof err), -1);
    assert_non_null(strstr(err, "body is for type = body"));
    assert_int_equal(load_text(BODY_HEAD "[probe]\nname = a\ntype = body\nbody = 1\nrange = 0 1\n",
                               err, sizeof err),
                     -1);
    assert_int_equal(load_text(BODY_HEAD "[probe]\nname = a\ntype = body\nbody = 1\nbins = 4\n",
                               err, sizeof err),
                     -1);
    assert_non_null(strstr(err, "bins is for"));
}

/* [environment] vdw given in a compare scene holds in every preset (the moon preset turns
 * adhesion on otherwise). */
static void compare_keeps_a_given_vdw(void **st) {
    (void)st;
    char err[2048];
    scene m;
    assert_int_equal(
        load_text("[scene]\ntype = free\ncompare = earth moon\n[environment]\nvdw = off\n"
                  "[particles]\nfile = ../../scenes/free/slope.csv\n",
                  err, sizeof err),
        0);
    scene_with_preset(&S, "moon", &m);
    assert_int_equal(m.vdw, 0);
    assert_close(m.gravity[1], -1.62, 0);
    assert_int_equal(load_text("[scene]\ntype = free\ncompare = earth moon\n"
                               "[particles]\nfile = ../../scenes/free/slope.csv\n",
                               err, sizeof err),
                     0);
    scene_with_preset(&S, "moon", &m);
    assert_int_equal(m.vdw, 1);
}

/* The set: samples at its cadence; flow follows grains by id across a reordering; the
 * window averages the crossings of its last seconds. */
static void set_samples_flow_by_id(void **st) {
    (void)st;
    char err[2048];
    assert_int_equal(
        load_text(FREE_HEAD "[probe]\nname = q\ntype = flow\nfrom = 0 0\nto = 1 0\nwindow = 0.2\n"
                            "[probe]\nname = top\ntype = height\nrange = -5 5\n",
                  err, sizeof err),
        0);
    probe_set *ps = probe_set_create(&S, 0.1, err, sizeof err);
    assert_non_null(ps);
    assert_int_equal(probe_set_count(ps), 2);
    assert_true(probe_set_due(ps, 0, 0.0));
    /* two grains of mass rho pi r^2 = 1 (r = 1 / sqrt(pi), rho = 1); grain 0 falls through the
     * segment between the samples at 0.2 and 0.3, grain 1 between 0.3 and 0.4 */
    const double r = 1.0 / sqrt(M_PI);
    static grains g;
    g.n = 2;
    int ids[2] = {0, 1};
    const double y0[4] = {1, 1, -1, -1}, y1[4] = {2, 2, 2, -1};
    for (int s = 0; s < 4; s++) {
        /* from the third sample on the slots are swapped: ids say who is who */
        const int swap = s >= 2;
        g.x[swap] = 0.5, g.y[swap] = y0[s], g.r[swap] = r, ids[swap] = 0;
        g.x[!swap] = 0.3, g.y[!swap] = y1[s], g.r[!swap] = r, ids[!swap] = 1;
        probe_view v = view_of(&g, 1.0);
        assert_int_equal(probe_set_sample(ps, &v, ids, 0.1 * (s + 1)), 0);
    }
    assert_int_equal(probe_set_rows(ps), 4);
    const double *q = probe_set_values(ps, probe_set_find(ps, "q"));
    /* downwards through (0,0)->(1,0) is negative; the window is 0.2 s */
    assert_close(q[0], 0.0, 0);
    assert_close(q[1], 0.0, 0);
    assert_close(q[2], -1.0 / 0.2, 1e-12);
    assert_close(q[3], -2.0 / 0.2, 1e-12); /* both crossings within the last 0.2 s */
    const double *top = probe_set_values(ps, 1);
    assert_close(top[0], 2.0 + r, 1e-15);
    assert_close(top[3], -1.0 + r, 1e-15);
    assert_string_equal(probe_set_unit(ps, 0), "kg/s/m");
    assert_string_equal(probe_set_unit(ps, 1), "m");
    assert_int_equal(probe_set_find(ps, "nope"), -1);
    /* the time cadence: not due again before 0.1 s after the last sample */
    assert_false(probe_set_due(ps, 5, 0.45));
    assert_true(probe_set_due(ps, 6, 0.5));
    /* a bad identity is refused, not followed out of bounds */
    ids[0] = 7;
    probe_view v = view_of(&g, 1.0);
    assert_int_equal(probe_set_sample(ps, &v, ids, 0.5), -1);
    probe_set_destroy(ps);
}

/* Checks: the statistic over the window, per environment or as the ratio moon / earth, and
 * the pass mark |value - expect| <= tolerance. */
static void checks_evaluate(void **st) {
    (void)st;
    const double t[5] = {0, 1, 2, 3, 4};
    const double e[5] = {0, 2, 4, 4, 4}, m[5] = {0, 1, 1, 1.5, 1.7};
    scene_check c;
    memset(&c, 0, sizeof c);
    c.stat = CHECK_MEAN;
    c.t_from = 2;
    c.t_to = 4;
    double v;
    assert_int_equal(probe_check_stat(&c, t, e, 5, &v), 0);
    assert_close(v, 4.0, 1e-15);
    c.stat = CHECK_MAX;
    c.t_from = 0;
    assert_int_equal(probe_check_stat(&c, t, m, 5, &v), 0);
    assert_close(v, 1.7, 0);
    c.stat = CHECK_MIN;
    c.t_from = 1;
    assert_int_equal(probe_check_stat(&c, t, m, 5, &v), 0);
    assert_close(v, 1.0, 0);
    c.stat = CHECK_FINAL;
    c.t_to = 3;
    assert_int_equal(probe_check_stat(&c, t, m, 5, &v), 0);
    assert_close(v, 1.5, 0);
    c.t_from = 10, c.t_to = 20; /* no sample in the window */
    assert_int_equal(probe_check_stat(&c, t, m, 5, &v), -1);
}

/* change: the last value less the first in the window; t50: the first time half the change
 * is made; t95: the first time after which the
 * series stays within 5 % of its whole change of the last value (a front reaching 95 % of its
 * runout), even when it passed through that band earlier and left it again. */
static void change_and_t95(void **st) {
    (void)st;
    const double t[7] = {0, 1, 2, 3, 4, 5, 6};
    const double front[7] = {0, 40, 80, 94, 99, 100, 100}; /* 95 % (within 5) from t = 4 */
    const double back[7] = {0, 50, 97, 80, 90, 96, 100};   /* inside the band at 2, out at 3 */
    scene_check c;
    memset(&c, 0, sizeof c);
    c.stat = CHECK_CHANGE;
    c.t_to = 10;
    double v;
    assert_int_equal(probe_check_stat(&c, t, front, 7, &v), 0);
    assert_close(v, 100.0, 0);
    c.t_from = 3;
    assert_int_equal(probe_check_stat(&c, t, front, 7, &v), 0);
    assert_close(v, 6.0, 0);
    c.t_from = 0;
    c.stat = CHECK_T95;
    assert_int_equal(probe_check_stat(&c, t, front, 7, &v), 0);
    assert_close(v, 4.0, 0);
    assert_int_equal(probe_check_stat(&c, t, back, 7, &v), 0);
    assert_close(v, 5.0, 0);
    c.stat = CHECK_T50; /* half of 100 first reached at t = 2 (80); back: at 1 (50) */
    assert_int_equal(probe_check_stat(&c, t, front, 7, &v), 0);
    assert_close(v, 2.0, 0);
    assert_int_equal(probe_check_stat(&c, t, back, 7, &v), 0);
    assert_close(v, 1.0, 0);
    c.t_from = 5.5; /* one sample: none can be taken */
    assert_int_equal(probe_check_stat(&c, t, front, 7, &v), -1);
    c.stat = CHECK_CHANGE;
    assert_int_equal(probe_check_stat(&c, t, front, 7, &v), -1);
}

/* tdecay: the first time after the series' peak at which it is below fraction of the peak
 * (the kinetic energy of a collapse: the time it comes to rest); a dip before the peak does
 * not count, and a series that never falls that far gives none. */
static void tdecay_after_the_peak(void **st) {
    (void)st;
    const double t[8] = {0, 1, 2, 3, 4, 5, 6, 7};
    const double e[8] = {0.5, 0.01, 10, 6, 1, 0.5, 0.1, 0.3};
    const double still[4] = {1, 5, 4, 3};
    scene_check c;
    memset(&c, 0, sizeof c);
    c.stat = CHECK_TDECAY;
    c.t_to = 10;
    c.fraction = NAN; /* the default, 2 %: below 0.2 first at t = 6 */
    double v;
    assert_int_equal(probe_check_stat(&c, t, e, 8, &v), 0);
    assert_close(v, 6.0, 0);
    c.fraction = 0.1; /* below 1 (strictly): 0.5 at t = 5 */
    assert_int_equal(probe_check_stat(&c, t, e, 8, &v), 0);
    assert_close(v, 5.0, 0);
    c.fraction = 0.02;
    assert_int_equal(probe_check_stat(&c, t, still, 4, &v), -1); /* never below 0.1 */
    c.t_from = 3; /* the window's own peak, 6 at t = 3: below 0.12 at t = 6 */
    assert_int_equal(probe_check_stat(&c, t, e, 8, &v), 0);
    assert_close(v, 6.0, 0);
}

/* A front probe with gap through the sampled set: its sort space grows with the grains. */
static void front_gap_sampled(void **st) {
    (void)st;
    char err[2048];
    assert_int_equal(load_text(FREE_HEAD
                               "[probe]\nname = runout\ntype = front\norigin = 0.25\ngap = 0.125\n"
                               "[probe]\nname = e\ntype = kinetic\n",
                               err, sizeof err),
                     0);
    probe_set *ps = probe_set_create(&S, 0.1, err, sizeof err);
    assert_non_null(ps);
    static grains g;
    g.n = 0;
    add(&g, 0.25, 0, 0.25); /* [0, 0.5] */
    probe_view v = view_of(&g, 1000);
    assert_int_equal(probe_set_sample(ps, &v, (int[]){0}, 0.0), 0);
    add(&g, 0.75, 0, 0.125); /* [0.625, 0.875]: joins across 0.125 */
    add(&g, 2.0, 0, 0.25);   /* far ahead: does not */
    v = view_of(&g, 1000);
    assert_int_equal(probe_set_sample(ps, &v, (int[]){0, 1, 2}, 0.1), 0);
    assert_close(probe_set_values(ps, 0)[0], 0.5 - 0.25, 0);
    assert_close(probe_set_values(ps, 0)[1], 0.875 - 0.25, 0);
    assert_true(isnan(probe_set_values(ps, 1)[1])); /* a view without velocities */
    assert_string_equal(probe_set_unit(ps, 1), "J/m");
    probe_set_destroy(ps);
}

/* probes.csv and checks.json from two sets (Earth and Moon), read back. */
static void outputs_written(void **st) {
    (void)st;
    char err[2048];
    assert_int_equal(
        load_text(FREE_HEAD
                  "[probe]\nname = top\ntype = height\nrange = -5 5\n"
                  "[check]\nname = ratio of tops\nprobe = top\nenv = ratio\nexpect = 0.5\n"
                  "tolerance = 0.01\nformula = 1 / 2\n"
                  "[check]\nprobe = top\nenv = earth\nexpect = 3\ntolerance = 0.1\n"
                  "[check]\nprobe = top\nenv = moon\nstat = tdecay\nfraction = 0.25\nexpect = 0\n"
                  "tolerance = 1\n",
                  err, sizeof err),
        0);
    probe_set *ps[2] = {probe_set_create(&S, 0, err, sizeof err),
                        probe_set_create(&S, 0, err, sizeof err)};
    assert_non_null(ps[0]);
    assert_non_null(ps[1]);
    static grains g;
    g.n = 1;
    int id = 0;
    for (int s = 0; s < 3; s++) {
        g.x[0] = 0, g.r[0] = 0.5;
        g.y[0] = 1.5 + s; /* tops 2, 3, 4 (Earth) and 1, 1.5, 2 (Moon) */
        probe_view v = view_of(&g, 1.0);
        assert_int_equal(probe_set_sample(ps[0], &v, &id, s), 0);
        g.y[0] = 0.5 + 0.5 * s;
        assert_int_equal(probe_set_sample(ps[1], &v, &id, s), 0);
    }
    const char *envs[2] = {"earth", "moon"};
    const char *dir = "build/tests/probe_out";
    assert_int_equal(system("mkdir -p build/tests/probe_out"), 0);
    assert_int_equal(probe_out_csv("build/tests/probe_out/probes.csv", (const probe_set *const *)ps,
                                   envs, 2, err, sizeof err),
                     0);
    char *csv = test_read_file("build/tests/probe_out/probes.csv", NULL);
    assert_non_null(csv);
    assert_string_equal(csv, "time,environment,top\n0,earth,2\n1,earth,3\n2,earth,4\n"
                             "0,moon,1\n1,moon,1.5\n2,moon,2\n");
    free(csv);
    int n_fail = -1;
    assert_int_equal(probe_out_checks("build/tests/probe_out/checks.json", &S,
                                      (const probe_set *const *)ps, envs, 2, &n_fail, err,
                                      sizeof err),
                     0);
    (void)dir;
    /* final Earth top 4, expected 3 +- 0.1; the Moon's tops rise to their peak at the end, so
     * they never fall below a quarter of it: no tdecay, a failed check with no value */
    assert_int_equal(n_fail, 2);
    char *js = test_read_file("build/tests/probe_out/checks.json", NULL);
    assert_non_null(js);
    assert_non_null(strstr(js, "\"name\":\t\"ratio of tops\""));
    assert_non_null(strstr(js, "\"value\":\t0.5"));
    assert_non_null(strstr(js, "\"pass\":\ttrue"));
    assert_non_null(strstr(js, "\"pass\":\tfalse"));
    assert_non_null(strstr(js, "\"formula\":\t\"1 / 2\""));
    assert_non_null(strstr(js, "\"stat\":\t\"tdecay\",\n\t\t\t\"fraction\":\t0.25"));
    assert_non_null(strstr(js, "\"value\":\tnull"));
    free(js);
    probe_set_destroy(ps[0]);
    probe_set_destroy(ps[1]);
}

int main(void) {
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(flow_counts_mass_crossing),
        cmocka_unit_test(front_is_the_farthest_edge),
        cmocka_unit_test(height_at_and_in_a_band),
        cmocka_unit_test(angle_of_a_laid_slope),
        cmocka_unit_test(crater_depth_and_width),
        cmocka_unit_test(ejecta_counts_only_airborne_grains),
        cmocka_unit_test(probe_and_check_keys),
        cmocka_unit_test(set_samples_flow_by_id),
        cmocka_unit_test(checks_evaluate),
        cmocka_unit_test(outputs_written),
        cmocka_unit_test(body_readings),
        cmocka_unit_test(body_probe_sampled),
        cmocka_unit_test(body_bearing_by_settlement),
        cmocka_unit_test(given_probes_recorded),
        cmocka_unit_test(body_probe_keys),
        cmocka_unit_test(compare_keeps_a_given_vdw),
        cmocka_unit_test(change_and_t95),
        cmocka_unit_test(front_with_gap_ends_at_the_first_wide_gap),
        cmocka_unit_test(kinetic_energy_of_translation_and_spin),
        cmocka_unit_test(tdecay_after_the_peak),
        cmocka_unit_test(front_gap_sampled),
        cmocka_unit_test(change_and_t95),
        cmocka_unit_test(flight_g_is_the_ballistic_law),
        cmocka_unit_test(surface_is_the_nearest_filled_bin),
        cmocka_unit_test(flights_followed_from_launch_to_landing),
        cmocka_unit_test(flights_measure_the_worlds_gravity),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
