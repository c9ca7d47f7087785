/* test_cli.c - regolith as a user runs it (from the top folder of the project): help, bad
 * input named by file and line with a non-zero exit and nothing lost, check, the outputs'
 * form, byte-identical histories from the same scene, refused and detected blow-ups, an
 * interrupted run, a free scene, an unwritable output folder. */
#include "test_util.h"

#include <cJSON.h>
#include <signal.h>
#include <stdarg.h>
#include <stdlib.h>
#include <string.h>
#include <sys/wait.h>
#include <unistd.h>

static char tmp[256];
static char out[65536];

/* Run a shell command, capture stdout+stderr in out, return the exit status. */
#define run(...) test_run(out, sizeof out, __VA_ARGS__)

static void write_file(const char *path, const char *text) {
    FILE *f = fopen(path, "w");
    assert_non_null(f);
    fputs(text, f);
    fclose(f);
}

static void expect_in(const char *needle) {
    if (!strstr(out, needle)) {
        print_error("output lacks '%s':\n%s\n", needle, out);
        fail();
    }
}

/* No temporary files left in a folder. */
static void no_temporaries(const char *dir) {
    run("ls -a %s | grep -c '\\.tmp\\.' || true", dir);
    assert_int_equal(atoi(out), 0);
}

static const char quick[] = "--set sample.particles=200 --set sample.void_ratio=0.26 --set biaxial.max_axial_strain=0.01 "
                            "--set biaxial.strain_rate=3 --set run.output_every=500";

static int setup(void **state) {
    (void)state;
    snprintf(tmp, sizeof tmp, "/tmp/regolith_test_cli_%ld", (long)getpid());
    char cmd[300];
    snprintf(cmd, sizeof cmd, "rm -rf %s && mkdir -p %s", tmp, tmp);
    if (system(cmd)) return -1;
    return access("./regolith", X_OK); /* run from the top folder, after make */
}

static int teardown(void **state) {
    (void)state;
    char cmd[300];
    snprintf(cmd, sizeof cmd, "rm -rf %s", tmp);
    return system(cmd);
}

static void help_and_usage_errors(void **st) {
    (void)st;
    assert_int_equal(run("./regolith --help"), 0);
    expect_in("regolith run SCENE");
    expect_in("--set SECTION.KEY=VAL");
    assert_int_equal(run("./regolith run"), 2);
    expect_in("needs a scene file");
    assert_int_equal(run("./regolith frobnicate x"), 2);
    expect_in("unknown command 'frobnicate'");
    assert_int_equal(run("./regolith run scenes/small.scene --bogus"), 2);
    expect_in("unknown option '--bogus'");
}

/* A bad scene: the message names file and line, the exit is non-zero, and what the output
 * folder held before is untouched. */
static void bad_scene_keeps_earlier_output(void **st) {
    (void)st;
    char dir[400], path[500], scn[400];
    snprintf(dir, sizeof dir, "%s/keep", tmp);
    run("mkdir -p %s", dir);
    snprintf(path, sizeof path, "%s/history.csv", dir);
    write_file(path, "earlier results\n");
    snprintf(scn, sizeof scn, "%s/bad.scene", tmp);
    write_file(scn, "[scene]\nname = x\n[material]\nkn = abc\n");
    assert_int_equal(run("./regolith run %s -o %s", scn, dir), 1);
    expect_in("bad.scene:4:");
    expect_in("kn = 'abc' is not a number");
    char *kept = test_read_file(path, NULL);
    assert_string_equal(kept, "earlier results\n");
    free(kept);
    no_temporaries(dir);
    assert_int_equal(run("./regolith run %s/missing.scene", tmp), 1);
    expect_in("missing.scene: cannot open the scene file");
}

static void check_prints_what_it_derives(void **st) {
    (void)st;
    assert_int_equal(run("./regolith check scenes/small.scene"), 0);
    expect_in("particles");
    expect_in("masses");
    expect_in("critical");
    expect_in("chosen");
    expect_in("inertial number");
    expect_in("shear steps");
    expect_in("estimate");
    assert_int_equal(run("./regolith check scenes/small.scene --set environment.preset=moon"), 0);
    expect_in("Fv0 = A B / (6 pi D^3) =");
}

/* The outputs' form, and the same scene twice gives byte-identical history.csv. */
static void outputs_and_determinism(void **st) {
    (void)st;
    char a[400], b[400], p[500];
    snprintf(a, sizeof a, "%s/a", tmp);
    snprintf(b, sizeof b, "%s/b", tmp);
    assert_int_equal(run("./regolith run scenes/small.scene -o %s --quiet %s", a, quick), 0);
    assert_int_equal(run("./regolith run scenes/small.scene -o %s --quiet %s", b, quick), 0);
    size_t la, lb;
    snprintf(p, sizeof p, "%s/history.csv", a);
    char *ha = test_read_file(p, &la);
    snprintf(p, sizeof p, "%s/history.csv", b);
    char *hb = test_read_file(p, &lb);
    assert_non_null(ha);
    assert_non_null(hb);
    assert_int_equal(la, lb);
    assert_memory_equal(ha, hb, la);
    const char header[] = "test,step,time,axial_strain,volumetric_strain,sigma1,sigma3,q,p,phi_mobilized_deg,"
                          "void_ratio,coordination,sliding_fraction,kinetic_energy\n";
    assert_int_equal(strncmp(ha, header, strlen(header)), 0);
    /* numbers round-trip: printed with 17 significant digits, each reads back exactly */
    const char *row = strchr(ha, '\n') + 1;
    for (const char *c = row; *c && *c != '\n';) {
        char *end;
        double v = strtod(c, &end);
        char again[64];
        snprintf(again, sizeof again, "%.17g", v);
        assert_true(strtod(again, NULL) == v);
        c = *end == ',' ? end + 1 : end;
        if (*end != ',') break;
    }
    free(ha);
    free(hb);
    snprintf(p, sizeof p, "%s/summary.json", a);
    char *js = test_read_file(p, NULL);
    cJSON *j = cJSON_Parse(js);
    free(js);
    assert_non_null(j);
    const char *keys[] = {"scene", "type", "environment", "particles", "dt", "dt_critical", "steps", "wall_seconds", "tests"};
    for (size_t k = 0; k < sizeof keys / sizeof keys[0]; k++) assert_non_null(cJSON_GetObjectItem(j, keys[k]));
    cJSON *t0 = cJSON_GetArrayItem(cJSON_GetObjectItem(j, "tests"), 0);
    const char *tk[] = {"sigma3", "void_ratio_initial", "peak_q", "peak_axial_strain", "peak_phi_deg", "residual_phi_deg", "max_dilatancy_deg"};
    for (size_t k = 0; k < sizeof tk / sizeof tk[0]; k++) assert_non_null(cJSON_GetObjectItem(t0, tk[k]));
    assert_null(cJSON_GetObjectItem(j, "strength")); /* one test: no envelope */
    cJSON_Delete(j);
    no_temporaries(a);
}

/* dt_safety above 1 is refused; with --unsafe the blow-up is caught and reported with the
 * step and a particle, the exit is non-zero, and no output replaces the earlier one. */
static void unsafe_time_step(void **st) {
    (void)st;
    char dir[400], path[500];
    snprintf(dir, sizeof dir, "%s/unsafe", tmp);
    run("mkdir -p %s", dir);
    snprintf(path, sizeof path, "%s/history.csv", dir);
    write_file(path, "earlier\n");
    assert_int_equal(run("./regolith run scenes/small.scene -o %s %s --set run.dt_safety=1.5", dir, quick), 1);
    expect_in("dt_safety = 1.5 is above 1");
    expect_in("--unsafe");
    assert_int_equal(run("./regolith run scenes/small.scene -o %s %s --set run.dt_safety=3 --unsafe --quiet", dir, quick), 1);
    expect_in("numerical blow-up at step ");
    expect_in("particle");
    char *kept = test_read_file(path, NULL);
    assert_string_equal(kept, "earlier\n");
    free(kept);
    no_temporaries(dir);
}

/* Ctrl-C: the run stops, says so, exits non-zero, and leaves earlier results in place. */
static void interrupted_run(void **st) {
    (void)st;
    char dir[400], path[500];
    snprintf(dir, sizeof dir, "%s/intr", tmp);
    run("mkdir -p %s", dir);
    snprintf(path, sizeof path, "%s/history.csv", dir);
    write_file(path, "earlier\n");
    int rc = run("./regolith run scenes/small.scene -o %s --quiet & pid=$!; sleep 1; kill -INT $pid; wait $pid", dir);
    assert_true(rc != 0);
    expect_in("interrupted");
    char *kept = test_read_file(path, NULL);
    assert_string_equal(kept, "earlier\n");
    free(kept);
    no_temporaries(dir);
}

/* A free scene: two disks collide head on; trajectory and final state are written. */
static void free_scene_outputs(void **st) {
    (void)st;
    char csv[400], scn[400], dir[400], p[500];
    snprintf(csv, sizeof csv, "%s/two.csv", tmp);
    write_file(csv, "x,y,r,vx,vy,omega\n0,0,1e-3,0.1,0,0\n0.0025,0,1e-3,-0.1,0,0\n");
    snprintf(scn, sizeof scn, "%s/two.scene", tmp);
    write_file(scn, "[scene]\nname = two\ntype = free\n[environment]\npreset = custom\ngravity = 0 0\n"
                    "[material]\nlocal_damping = 0\nkn = 1e7\n[particles]\nfile = two.csv\n"
                    "[run]\nduration = 0.02\noutput_every = 500\n");
    snprintf(dir, sizeof dir, "%s/two", tmp);
    assert_int_equal(run("./regolith run %s -o %s --quiet", scn, dir), 0);
    snprintf(p, sizeof p, "%s/trajectory.csv", dir);
    char *t = test_read_file(p, NULL);
    assert_non_null(t);
    assert_int_equal(strncmp(t, "step,time,id,x,y,vx,vy,omega,theta\n", 35), 0);
    free(t);
    snprintf(p, sizeof p, "%s/final_particles.csv", dir);
    char *f = test_read_file(p, NULL);
    assert_non_null(f);
    /* after the elastic collision the disks have swapped velocities: id 0 moves at -0.1 */
    char *line = strchr(f, '\n') + 1;
    long step;
    double time, x, y, vx;
    int id;
    assert_int_equal(sscanf(line, "%ld,%lf,%d,%lf,%lf,%lf", &step, &time, &id, &x, &y, &vx), 6);
    assert_int_equal(id, 0);
    assert_close(vx, -0.1, 1e-3);
    free(f);
    snprintf(p, sizeof p, "%s/summary.json", dir);
    assert_int_equal(access(p, R_OK), 0);
}

/* An output folder that cannot be made: a clear error naming it, non-zero exit. */
static void unwritable_output_folder(void **st) {
    (void)st;
    char file[400];
    snprintf(file, sizeof file, "%s/plainfile", tmp);
    write_file(file, "x");
    assert_int_equal(run("./regolith run scenes/small.scene -o %s/sub --quiet %s", file, quick), 1);
    expect_in("cannot create the output folder");
    expect_in("plainfile");
}

/* Frames: a side-by-side scene writes complete PNGs frame_00000.png ... and, when the run
 * completes, removes frames of an earlier, longer run beyond its last one (a movie made from
 * the folder must not mix two runs). */
static void frames_written(void **st) {
    (void)st;
    char dir[400], stale[500], p[500];
    snprintf(dir, sizeof dir, "%s/frames", tmp);
    run("mkdir -p %s", dir);
    snprintf(stale, sizeof stale, "%s/frame_00099.png", dir);
    write_file(stale, "old");
    assert_int_equal(run("./regolith run scenes/earth_vs_moon.scene -o %s --quiet --set sample.particles=200 "
                         "--set sample.void_ratio=0.26 --set biaxial.max_axial_strain=0.004 "
                         "--set biaxial.strain_rate=3 --set render.strain_interval=0.001 "
                         "--set render.width=320 --set render.height=180", dir), 0);
    for (int k = 0; k < 5; k++) {
        snprintf(p, sizeof p, "%s/frame_%05d.png", dir, k);
        size_t n;
        char *png = test_read_file(p, &n);
        if (!png) print_error("missing %s\n", p);
        assert_non_null(png);
        assert_true(n > 100);
        assert_memory_equal(png, "\x89PNG\r\n\x1a\n", 8);
        free(png);
    }
    assert_int_equal(access(stale, F_OK), -1);
    no_temporaries(dir);
    /* --no-render: no frames at all */
    char dir2[400];
    snprintf(dir2, sizeof dir2, "%s/noframes", tmp);
    assert_int_equal(run("./regolith run scenes/earth_vs_moon.scene -o %s --quiet --no-render --set sample.particles=200 "
                         "--set sample.void_ratio=0.26 --set biaxial.max_axial_strain=0.002 --set biaxial.strain_rate=3", dir2), 0);
    snprintf(p, sizeof p, "%s/frame_00000.png", dir2);
    assert_int_equal(access(p, F_OK), -1);
    /* a bad [render] key is named with its file and line */
    char scn[400];
    snprintf(scn, sizeof scn, "%s/badrender.scene", tmp);
    write_file(scn, "[scene]\nname = br\n[render]\nwidth = 640\ncolouring = sepia\n");
    assert_int_equal(run("./regolith run %s -o %s/br", scn, tmp), 1);
    expect_in("badrender.scene:5: [render]");
    expect_in("sepia");
}

int main(void) {
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(help_and_usage_errors),
        cmocka_unit_test(bad_scene_keeps_earlier_output),
        cmocka_unit_test(check_prints_what_it_derives),
        cmocka_unit_test(outputs_and_determinism),
        cmocka_unit_test(unsafe_time_step),
        cmocka_unit_test(interrupted_run),
        cmocka_unit_test(free_scene_outputs),
        cmocka_unit_test(unwritable_output_folder),
        cmocka_unit_test(frames_written),
    };
    return cmocka_run_group_tests_name("command line", tests, setup, teardown);
}
