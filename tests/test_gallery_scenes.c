/* test_gallery_scenes.c - the physics the gallery's trench and column scenes show, on small
 * variants of the scenes themselves (./regolith run with --set, no frames), each a law:
 *
 * - Trench (scenes/gallery/trench.scene): a vertical cut stands when it is below the critical
 *   height H_c = (4 c / gamma) tan(45 deg + phi / 2) (Rankine; c = 1.03 kPa and phi = 45.8 deg
 *   on the Moon give H_c = 2.7 m, far above the 5 cm cut here) and slumps when c = 0 (Earth,
 *   and the Moon without van der Waals: H_c = 0).
 * - Column (scenes/gallery/column.scene): without adhesion the collapse of a granular column
 *   has one force scale (the weight) and one time scale sqrt(H / g) (Lube et al. 2005;
 *   Lajeunesse et al. 2005), so the deposit does not depend on g and the collapse time scales
 *   as 1 / sqrt(g): the Moon's over the Earth's is sqrt(9.81 / 1.62) = 2.46, for the half-time
 *   of the front and for the end of the motion (the grains' kinetic energy below 2 % of its
 *   peak). With the lunar adhesion the column stands (its height is far below H_c), so its
 *   runout is far shorter.
 */
#include "test_util.h"

#include <cJSON.h>
#include <math.h>
#include <stdarg.h>
#include <stdlib.h>
#include <string.h>
#include <sys/wait.h>
#include <unistd.h>

static char tmp[256];
static char out[65536];

#define run(...) test_run(out, sizeof out, __VA_ARGS__)

static int setup(void **state) {
    (void)state;
    snprintf(tmp, sizeof tmp, "/tmp/regolith_gallery_scenes_XXXXXX");
    return mkdtemp(tmp) ? 0 : -1;
}

static int teardown(void **state) {
    (void)state;
    char cmd[400];
    snprintf(cmd, sizeof cmd, "rm -rf '%s'", tmp);
    return system(cmd) == 0 ? 0 : -1;
}

/* The value of the check named `name` in environment env of dir/checks.json. */
static double check_value(const char *dir, const char *name, const char *env) {
    char path[512];
    snprintf(path, sizeof path, "%s/checks.json", dir);
    FILE *f = fopen(path, "r");
    assert_non_null(f);
    static char text[1 << 16];
    size_t n = fread(text, 1, sizeof text - 1, f);
    fclose(f);
    text[n] = 0;
    cJSON *root = cJSON_Parse(text);
    assert_non_null(root);
    double v = NAN;
    const cJSON *c;
    cJSON_ArrayForEach(c, cJSON_GetObjectItem(root, "checks")) {
        const cJSON *nm = cJSON_GetObjectItem(c, "name"), *e = cJSON_GetObjectItem(c, "env");
        const cJSON *val = cJSON_GetObjectItem(c, "value");
        if (cJSON_IsString(nm) && cJSON_IsString(e) && !strcmp(nm->valuestring, name) &&
            !strcmp(e->valuestring, env) && cJSON_IsNumber(val))
            v = val->valuedouble;
    }
    cJSON_Delete(root);
    if (isnan(v)) {
        print_error("check '%s' (%s) has no value in %s\n", name, env, path);
        fail();
    }
    return v;
}

/* The trench at half size: a 0.18 m box, the cut at x = 0.09 m, a 5 cm bed; 0.3 s. */
#define TRENCH_SMALL                                                                                          \
    "--set 'bed.region=0.001 0.001 0.179 0.14' --set bed.count=400 --set 'bed.remove=0.09 -0.01 0.4 0.4' "     \
    "--set 'wall.1.points=0 0.13 0 0 0.18 0' --set 'wall.2.from=0.18 0' --set 'wall.2.to=0.18 0.13' "          \
    "--set 'probe.1.range=0.075 0.09' --set 'probe.2.range=0.05 0.14' --set probe.3.origin=0.09 "              \
    "--set run.duration=0.3"

/* H < H_c: the Moon's cut (van der Waals on, the moon preset) stands, its crest settles by less
 * than 3 mm (two thirds of a mean grain diameter), while the Earth's (c = 0) drops by more than
 * a grain diameter (4.5 mm). */
static void trench_stands_on_the_moon(void **st) {
    (void)st;
    char dir[400];
    snprintf(dir, sizeof dir, "%s/trench", tmp);
    assert_int_equal(run("./regolith run scenes/gallery/trench.scene -q --no-render -o %s " TRENCH_SMALL, dir), 0);
    const double moon = check_value(dir, "Moon: crest settlement", "moon");
    const double earth = check_value(dir, "Earth: crest settlement", "earth");
    if (!(fabs(moon) < 0.003 && earth < -0.0045)) {
        print_error("crest settlement: Moon %g m (|.| < 0.003 expected), Earth %g m (< -0.0045 expected)\n", moon,
                    earth);
        fail();
    }
}

/* c = 0 (vdw off on the Moon too, the moon_no_vdw preset): H_c = 0 and both cuts slump, the
 * crest dropping by more than a grain diameter in both worlds. */
static void trench_slumps_without_cohesion(void **st) {
    (void)st;
    char dir[400];
    snprintf(dir, sizeof dir, "%s/trench_novdw", tmp);
    assert_int_equal(run("./regolith run scenes/gallery/trench.scene -q --no-render -o %s " TRENCH_SMALL
                         " --set 'scene.compare=earth moon_no_vdw' --set check.2.env=moon_no_vdw",
                         dir),
                     0);
    const double moon = check_value(dir, "Moon: crest settlement", "moon_no_vdw");
    const double earth = check_value(dir, "Earth: crest settlement", "earth");
    if (!(moon < -0.0045 && earth < -0.0045)) {
        print_error("crest settlement without cohesion: Moon %g m, Earth %g m (both < -0.0045 expected)\n", moon,
                    earth);
        fail();
    }
}

/* The column as the scene runs it (600 grains, 35 tall): at a third of the size (200 grains, 8
 * across) the deposit is a handful of grain-scale events and the scaling does not show. */
#define COLUMN_SCENE "scenes/gallery/column.scene -q --no-render"

/* Dimensional analysis without adhesion (earth against moon_no_vdw): the runout ratio is 1
 * within a few grain diameters (three, 13.5 mm, over the runout), and both collapse times, the
 * front's half-time t50 and the end of the motion (tdecay of the kinetic energy), have the
 * ratio sqrt(9.81 / 1.62) = 2.46 within 10 %. */
static void column_scales_with_sqrt_h_over_g(void **st) {
    (void)st;
    char dir[400];
    snprintf(dir, sizeof dir, "%s/column", tmp);
    assert_int_equal(run("./regolith run " COLUMN_SCENE " -o %s", dir), 0);
    const double runout = check_value(dir, "Earth: runout (Lube 2005)", "earth");
    const double ratio = check_value(dir, "runout, Moon over Earth", "ratio");
    const double t_ratio = check_value(dir, "collapse half-time t50, Moon over Earth", "ratio");
    const double end_ratio = check_value(dir, "collapse time (energy < 2 % of peak), Moon over Earth", "ratio");
    const double expect_t = sqrt(9.81 / 1.62);
    if (!(fabs(ratio - 1.0) * runout <= 3 * 4.5e-3 && fabs(t_ratio - expect_t) <= 0.1 * expect_t &&
          fabs(end_ratio - expect_t) <= 0.1 * expect_t)) {
        print_error("runout %g m, Moon/Earth %g (1 within 3 d); t50 Moon/Earth %g, end of motion Moon/Earth %g (%g "
                    "within 10 %%)\n", runout, ratio, t_ratio, end_ratio, expect_t);
        fail();
    }
}

/* With the lunar adhesion (compare = earth moon) the column is far below H_c: it stands, and
 * its runout at 0.3 s (the Earth's front has run most of its way) is less than half the
 * Earth's. */
static void column_with_adhesion_runs_out_shorter(void **st) {
    (void)st;
    char dir[400];
    snprintf(dir, sizeof dir, "%s/column_vdw", tmp);
    assert_int_equal(run("./regolith run " COLUMN_SCENE " -o %s --set 'scene.compare=earth moon' --set run.duration=0.3",
                         dir),
                     0);
    const double ratio = check_value(dir, "runout, Moon over Earth", "ratio");
    if (!(ratio < 0.5)) {
        print_error("runout with adhesion, Moon over Earth: %g (< 0.5 expected)\n", ratio);
        fail();
    }
}

int main(void) {
    if (access("./regolith", X_OK)) {
        fprintf(stderr, "test_gallery_scenes: run from the top folder after make regolith\n");
        return 1;
    }
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(trench_stands_on_the_moon),
        cmocka_unit_test(trench_slumps_without_cohesion),
        cmocka_unit_test(column_scales_with_sqrt_h_over_g),
        cmocka_unit_test(column_with_adhesion_runs_out_shorter),
    };
    return cmocka_run_group_tests(tests, setup, teardown);
}
