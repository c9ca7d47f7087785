/* test_gallery_bootprint.c - scenes/gallery/bootprint.scene as a user runs it (./regolith from
 * the top folder, no frames), stopped just after the lift (0.34 s: the footing is out at
 * 0.334 s and the Earth's walls have slumped): the footing followed its schedule in both
 * worlds, and the print it left stands on the Moon and slumps on Earth.
 *
 * The physics (the scene's comment): a cohesive-frictional soil stands in a vertical cut up to
 * H_c = (4 c / gamma) tan(45 deg + phi / 2) (Rankine; Terzaghi 1943). With the calibrated
 * lunar envelope (c = 1.03 kPa, phi = 45.8 deg) H_c = 2.7 m on the Moon, so the print's 20 mm
 * walls stand steeper than phi; on Earth c = 0 and H_c = 0, so no wall stands steeper than phi.
 * The grains are the scene's own (1-2 mm): the Earth's slump needs walls many grains tall (with
 * 2-3 mm grains, 4 grains tall, they interlocked and stood at 81 deg). */
#include "test_util.h"

#include <stdio.h>
#include <stdlib.h>
#include <string.h>

static const double PHI = 45.8; /* deg: the calibrated envelope's friction angle */

/* One environment's series in probes.csv: the deepest sinkage and the last row. */
typedef struct {
    double deepest, sinkage, wall, print_depth;
    int rows;
} series;

static void read_probes(const char *dir, series *earth, series *moon) {
    char line[512];
    FILE *f = test_open_probes(dir, "time,environment,sinkage,pressure,wall,print_depth\n");
    memset(earth, 0, sizeof *earth);
    memset(moon, 0, sizeof *moon);
    while (fgets(line, sizeof line, f)) {
        double t, d, p, w, pd;
        char env[16];
        /* the wall is empty (NAN) until a wall 8 mm tall exists */
        if (sscanf(line, "%lf,%15[a-z],%lf,%lf,%lf,%lf", &t, env, &d, &p, &w, &pd) != 6) {
            if (sscanf(line, "%lf,%15[a-z],%lf,%lf,,%lf", &t, env, &d, &p, &pd) != 5) continue;
            w = NAN;
        }
        series *s = !strcmp(env, "earth") ? earth : moon;
        s->deepest = s->rows ? fmax(s->deepest, d) : d;
        s->sinkage = d;
        s->wall = w;
        s->print_depth = pd;
        s->rows++;
    }
    fclose(f);
}

static void print_stands_on_the_moon_and_slumps_on_earth(void **st) {
    (void)st;
    const char *dir = "build/tests/gallery_bootprint";
    char cmd[1024];
    snprintf(cmd, sizeof cmd,
             "./regolith run scenes/gallery/bootprint.scene --no-render -q -o %s --set "
             "run.duration=0.34",
             dir);
    assert_int_equal(system(cmd), 0);
    series e, m;
    read_probes(dir, &e, &m);
    assert_true(e.rows > 100 && m.rows > 100);
    /* the schedule: pressed 20 mm below the first contact (the probe counts from the initial
     * surface, 1 mm under the footing's start, and a grain above it makes the first contact
     * up to a grain radius earlier), then lifted back to its start, 1 mm above the surface */
    assert_close(e.deepest, 0.020, 0.002);
    assert_close(m.deepest, 0.020, 0.002);
    assert_close(e.sinkage, -0.001, 1e-9);
    assert_close(m.sinkage, -0.001, 1e-9);
    print_message(
        "walls: Earth %.1f deg, Moon %.1f deg; print depth: Earth %.1f mm, Moon %.1f mm\n", e.wall,
        m.wall, 1e3 * e.print_depth, 1e3 * m.print_depth);
    /* Moon: h = 20 mm < H_c = 2.7 m, the walls stand steeper than phi, and the print keeps
     * its depth (the floor where the footing left it, within a grain diameter) */
    assert_true(m.wall > PHI);
    assert_close(m.print_depth, 0.020, 0.004);
    /* Earth: H_c = 0, the walls slump below phi */
    assert_true(e.wall < PHI);
}

int main(void) {
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(print_stands_on_the_moon_and_slumps_on_earth)};
    return cmocka_run_group_tests(tests, NULL, NULL);
}
