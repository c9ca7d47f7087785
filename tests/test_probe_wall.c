/* test_probe_wall.c - the slope of a print's walls (src/core/probe_wall.c) on surfaces built
 * by hand from one row of grains: a vertical step reads near 90 deg, a 30 deg slope 30 deg, a
 * flat or shallow surface no wall at all. */
#include "test_util.h"

#include "probe_wall.h"

#define NMAX 200
#define NB 80
typedef struct {
    double x[NMAX], y[NMAX], r[NMAX];
    int n;
} grains;

static const double R = 1e-3;

/* One row of touching grains of radius R along x in [0, 0.08), each with its top on the
 * surface y = f(x) at its centre. */
static void surface(grains *g, double (*f)(double)) {
    g->n = 0;
    for (double x = R; x < 0.08; x += 2 * R) {
        g->x[g->n] = x;
        g->y[g->n] = f(x) - R;
        g->r[g->n] = R;
        g->n++;
    }
}

static double angle_of(const grains *g, double min_height) {
    const probe_view v = {g->n, 1, g->x, g->y, g->r, 1000, 0, NULL, NULL, NULL, NULL};
    double scratch[2 * NB];
    return probe_wall_angle(&v, 0, 0.08, NB, min_height, scratch);
}

/* A box-shaped print 10 mm deep from x = 0.02 to 0.06: its walls are vertical steps. */
static double box(double x) { return x > 0.02 && x < 0.06 ? 0.04 : 0.05; }
/* A print whose walls slope at 30 deg from the rims at 0.01 and 0.07 down to a floor 10 mm
 * lower. */
static double v30(double x) {
    const double t = tan(30 * M_PI / 180), d = fmin(fabs(x - 0.01), fabs(x - 0.07));
    const double inside = x > 0.01 && x < 0.07;
    return inside ? fmax(0.04, 0.05 - t * d) : 0.05;
}
/* A print only 3 mm deep. */
static double shallow(double x) { return x > 0.02 && x < 0.06 ? 0.047 : 0.05; }
static double flat(double x) { (void)x; return 0.05; }

/* The step drops 10 mm between two grains 2R apart; the samples are 1 mm apart, so the
 * 20 % and 80 % levels are crossed between the same two samples: dx = 0.6 x 1 mm and the
 * slope atan(0.6 H / dx) = atan(10) = 84.3 deg (probe_wall.h: the bins limit a step). */
static void vertical_step_reads_steep(void **st) {
    (void)st;
    static grains g;
    surface(&g, box);
    const double a = angle_of(&g, 0.005);
    print_message("box-shaped print: %.2f deg\n", a);
    assert_close(a, atan(10.0) * 180 / M_PI, 1.0);
}

/* A 30 deg slope of grains 2R apart: the surface over the grains is a row of bumps R high
 * (the caps), which moves each crossing by up to R / tan 30 along x out of a run of
 * 0.6 H / tan 30 = 10 mm: within 3 deg. */
static void sloped_wall_reads_its_slope(void **st) {
    (void)st;
    static grains g;
    surface(&g, v30);
    const double a = angle_of(&g, 0.005);
    print_message("30 deg print: %.2f deg\n", a);
    assert_close(a, 30.0, 3.0);
}

/* No wall to read: a flat bed, and a print lower than min_height, give NAN. */
static void no_print_no_wall(void **st) {
    (void)st;
    static grains g;
    surface(&g, flat);
    assert_true(isnan(angle_of(&g, 0.002)));
    surface(&g, shallow);
    assert_true(isnan(angle_of(&g, 0.005)));
    assert_false(isnan(angle_of(&g, 0.002))); /* 3 mm is a wall of 2 mm or more */
}

int main(void) {
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(vertical_step_reads_steep),
        cmocka_unit_test(sloped_wall_reads_its_slope),
        cmocka_unit_test(no_print_no_wall),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
