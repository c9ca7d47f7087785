/* test_gallery_bootprint.c - scenes/gallery/bootprint.scene as a user runs it (./regolith from
 * the top folder, no frames): the footing's depth grows with its pressure, and at the same
 * pressure the Moon's cohesive bed (van der Waals on) lets it sink less and keeps the surface
 * beside it, where the Earth's cohesionless grains slide into the print. */
#include "test_util.h"

#include <stdio.h>
#include <stdlib.h>
#include <string.h>

static char tmp[256];

/* The last row of each environment in probes.csv: depth (m), pressure (Pa), edge drop (m). */
typedef struct {
    double depth, pressure, drop;
} final_row;

static void run_at(double pressure, final_row *earth, final_row *moon) {
    char cmd[1024], path[512], line[512];
    snprintf(cmd, sizeof cmd,
             "./regolith run scenes/gallery/bootprint.scene --no-render -q -o %s --set body.1.pressure=%g", tmp,
             pressure);
    assert_int_equal(system(cmd), 0);
    snprintf(path, sizeof path, "%s/probes.csv", tmp);
    FILE *f = fopen(path, "r");
    assert_non_null(f);
    assert_non_null(fgets(line, sizeof line, f));
    assert_string_equal(line, "time,environment,sinkage,pressure,edge_drop\n");
    while (fgets(line, sizeof line, f)) {
        double t, d, p, e;
        char env[16];
        if (sscanf(line, "%lf,%15[a-z],%lf,%lf,%lf", &t, env, &d, &p, &e) != 5) continue;
        final_row *r = !strcmp(env, "earth") ? earth : moon;
        *r = (final_row){d, p, e};
    }
    fclose(f);
}

static void sinkage_grows_with_pressure_and_cohesion_holds(void **st) {
    (void)st;
    final_row e10, m10, e40, m40;
    run_at(10e3, &e10, &m10);
    run_at(40e3, &e40, &m40);
    /* the servo holds the load: the pressure probe reads it (the drive's own target) */
    assert_close(e40.pressure, 40e3, 400);
    assert_close(m40.pressure, 40e3, 400);
    /* Earth: more load, deeper (a bearing-capacity failure of a cohesionless bed) */
    assert_true(e40.depth > e10.depth + 1e-3);
    /* the same load on the Moon: less sinkage, and the surface beside it stays (one grain
     * radius, 2 mm), where the Earth's drops by more than that */
    assert_true(m40.depth < e40.depth - 1e-3);
    assert_true(m40.drop < 2e-3);
    assert_true(e40.drop > 2e-3);
}

int main(void) {
    snprintf(tmp, sizeof tmp, "build/tests/gallery_bootprint");
    const struct CMUnitTest tests[] = {cmocka_unit_test(sinkage_grows_with_pressure_and_cohesion_holds)};
    return cmocka_run_group_tests(tests, NULL, NULL);
}
