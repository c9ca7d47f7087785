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

#define expect_in(needle) test_expect_in(out, needle)

/* No temporary files left in a folder. */
static void no_temporaries(const char *dir) {
    run("ls -a %s | grep -c '\\.tmp\\.' || true", dir);
    assert_int_equal(atoi(out), 0);
}

static const char quick[] =
    "--set sample.particles=200 --set sample.void_ratio=0.26 --set biaxial.max_axial_strain=0.01 "
    "--set biaxial.strain_rate=3 --set run.output_every=500";

static int setup(void **state) {
    (void)state;
    if (test_dir_make(tmp, sizeof tmp, "test_cli")) return -1;
    return access("./regolith", X_OK); /* run from the top folder, after make */
}

static int teardown(void **state) {
    (void)state;
    return test_dir_remove(tmp);
}

static void help_and_usage_errors(void **st) {
    (void)st;
    assert_int_equal(run("./regolith --help"), 0);
    expect_in("regolith COMMAND");
    expect_in("Exit status:");
    expect_in("130");
    assert_int_equal(run("./regolith run --help"), 0);
    expect_in("--set=SECTION.KEY=VALUE");
    assert_int_equal(run("./regolith run"), 2);
    expect_in("needs a scene file");
    assert_int_equal(run("./regolith frobnicate x"), 2);
    expect_in("unknown command 'frobnicate'");
    assert_int_equal(run("./regolith run scenes/small.scene --bogus"), 2);
    expect_in("unknown option '--bogus'");
    assert_int_equal(run("./regolith run scenes/small.scene --threads"), 2);
    expect_in("'--threads' needs a value");
    assert_int_equal(run("./regolith run scenes/small.scene --threads=0"), 2);
    expect_in("--threads needs a whole number from 1 to 64");
}

/* --version: the VERSION file's number and the git revision, baked in at build time. */
static void version(void **st) {
    (void)st;
    assert_int_equal(run("./regolith --version"), 0);
    char *v = test_read_file("VERSION", NULL);
    assert_non_null(v);
    v[strcspn(v, "\n")] = 0;
    char want[128];
    snprintf(want, sizeof want, "regolith %s (git ", v);
    free(v);
    assert_int_equal(strncmp(out, want, strlen(want)), 0);
    assert_int_equal(run("./regolith -V"), 0);
    assert_int_equal(strncmp(out, want, strlen(want)), 0);
}

/* Every command answers `regolith help COMMAND` and `regolith COMMAND --help` with the same
 * text, its usage line first, and exit 0. */
static void help_for_every_command(void **st) {
    (void)st;
    const char *cmds[] = {"run", "check", "chart", "sweep", "help"};
    for (size_t k = 0; k < sizeof cmds / sizeof cmds[0]; k++) {
        assert_int_equal(run("./regolith help %s", cmds[k]), 0);
        char a[8192];
        snprintf(a, sizeof a, "%s", out);
        char want[64];
        snprintf(want, sizeof want, "Usage: regolith %s", cmds[k]);
        if (strncmp(a, want, strlen(want))) {
            print_error("regolith help %s does not start with '%s':\n%s\n", cmds[k], want, a);
            fail();
        }
        assert_int_equal(run("./regolith %s --help", cmds[k]), 0);
        assert_string_equal(out, a);
        assert_int_equal(run("./regolith %s -h", cmds[k]), 0);
        assert_string_equal(out, a);
    }
    assert_int_equal(run("./regolith help frobnicate"), 2);
    expect_in("unknown command 'frobnicate'");
}

/* --opt=value and --opt value are the same: the same scene with either spelling gives the
 * same history, byte for byte. */
static void option_spellings(void **st) {
    (void)st;
    char a[400], b[400], p[500];
    snprintf(a, sizeof a, "%s/eq", tmp);
    snprintf(b, sizeof b, "%s/sp", tmp);
    const char small[] =
        "sample.particles=100 --set sample.void_ratio=0.26 --set biaxial.max_axial_strain=0.002 "
        "--set biaxial.strain_rate=3";
    assert_int_equal(
        run("./regolith run scenes/small.scene --output=%s --quiet --threads=1 --set=%s", a, small),
        0);
    assert_int_equal(
        run("./regolith run scenes/small.scene -o %s -q --threads 1 --set %s", b, small), 0);
    size_t la, lb;
    snprintf(p, sizeof p, "%s/history.csv", a);
    char *ha = test_read_file(p, &la);
    snprintf(p, sizeof p, "%s/history.csv", b);
    char *hb = test_read_file(p, &lb);
    assert_non_null(ha);
    assert_non_null(hb);
    assert_int_equal(la, lb);
    assert_memory_equal(ha, hb, la);
    free(ha);
    free(hb);
}

/* The output folder and the overrides are checked before any work: an empty -o, a name
 * longer than the program's buffers, and a 257th --set are refused with exit 2 and a message
 * that names the limit, never silently cut or dropped. */
static void refused_before_the_run(void **st) {
    (void)st;
    assert_int_equal(run("./regolith run scenes/small.scene -o ''"), 2);
    expect_in("needs a folder name, not an empty one");
    assert_int_equal(run("./regolith run scenes/small.scene --output="), 2);
    expect_in("needs a folder name, not an empty one");
    char longdir[1100];
    memset(longdir, 'd', 1001);
    longdir[1001] = 0;
    assert_int_equal(run("./regolith run scenes/small.scene -o %s/%s", tmp, longdir), 2);
    expect_in("at most 1000");
    char cmd[8192] = "./regolith check scenes/small.scene";
    size_t u = strlen(cmd);
    for (int k = 0; k < 256 && u < sizeof cmd - 64; k++)
        u += (size_t)snprintf(cmd + u, sizeof cmd - u, " -s run.threads=1");
    assert_true(u < sizeof cmd - 64);
    assert_int_equal(run("%s", cmd), 0); /* 256 overrides: taken */
    snprintf(cmd + u, sizeof cmd - u, " --set run.threads=2");
    assert_int_equal(run("%s", cmd), 2);
    expect_in("at most 256 --set overrides; 'run.threads=2' is one too many");
    assert_int_equal(run("./regolith sweep scenes/paper_study.scene -o ''"), 2);
    assert_int_equal(run("./regolith chart --output="), 2);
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
    assert_int_equal(run("./regolith run %s -o %s", scn, dir), 2); /* bad input */
    expect_in("bad.scene:4:");
    expect_in("kn = 'abc' is not a number");
    char *kept = test_read_file(path, NULL);
    assert_string_equal(kept, "earlier results\n");
    free(kept);
    no_temporaries(dir);
    assert_int_equal(run("./regolith run %s/missing.scene", tmp), 2);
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
    /* today's columns, in order, then the test's environment and target confining stress */
    const char header[] =
        "test,step,time,axial_strain,volumetric_strain,sigma1,sigma3,q,p,phi_mobilized_deg,"
        "void_ratio,coordination,sliding_fraction,kinetic_energy,environment,sigma3_target\n";
    assert_int_equal(strncmp(ha, header, strlen(header)), 0);
    {
        const char *end_row = strchr(strchr(ha, '\n') + 1, '\n');
        assert_non_null(end_row);
        const char tail[] = ",earth,10000";  /* small.scene: earth, confining = 10e3 Pa */
        assert_memory_equal(end_row - strlen(tail), tail, strlen(tail));
    }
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
    const char *keys[] = {
        "scene",       "type",         "environment",   "particles", "dt",
        "dt_critical", "steps",        "wall_seconds",  "tests",     "regolith_version",
        "seed",        "command_line", "scene_resolved"};
    for (size_t k = 0; k < sizeof keys / sizeof keys[0]; k++)
        assert_non_null(cJSON_GetObjectItem(j, keys[k]));
    /* where it came from: the version --version prints, the seed, the command line as typed */
    run("./regolith --version");
    out[strcspn(out, "\n")] = 0;
    assert_string_equal(out + strlen("regolith "),
                        cJSON_GetStringValue(cJSON_GetObjectItem(j, "regolith_version")));
    assert_true(cJSON_GetNumberValue(cJSON_GetObjectItem(j, "seed")) ==
                3.0); /* small.scene: seed = 3 */
    const char *cl = cJSON_GetStringValue(cJSON_GetObjectItem(j, "command_line"));
    assert_non_null(cl);
    assert_non_null(strstr(cl, "./regolith run scenes/small.scene -o "));
    assert_non_null(strstr(cl, "--set sample.particles=200"));
    /* the scene as resolved: a key set on the command line, and one left at its default */
    cJSON *sr = cJSON_GetObjectItem(j, "scene_resolved");
    assert_string_equal(
        cJSON_GetStringValue(cJSON_GetObjectItem(cJSON_GetObjectItem(sr, "sample"), "particles")),
        "200");
    assert_string_equal(
        cJSON_GetStringValue(cJSON_GetObjectItem(cJSON_GetObjectItem(sr, "run"), "dt_safety")),
        "0.20000000000000001");
    assert_string_equal(cJSON_GetStringValue(
                            cJSON_GetObjectItem(cJSON_GetObjectItem(sr, "environment"), "gravity")),
                        "0 -9.8100000000000005");
    cJSON *t0 = cJSON_GetArrayItem(cJSON_GetObjectItem(j, "tests"), 0);
    const char *tk[] = {
        "sigma3",       "void_ratio_initial", "peak_q",           "peak_axial_strain",
        "peak_phi_deg", "residual_phi_deg",   "max_dilatancy_deg"};
    for (size_t k = 0; k < sizeof tk / sizeof tk[0]; k++)
        assert_non_null(cJSON_GetObjectItem(t0, tk[k]));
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
    assert_int_equal(
        run("./regolith run scenes/small.scene -o %s %s --set run.dt_safety=1.5", dir, quick), 2);
    expect_in("dt_safety = 1.5 is above 1");
    expect_in("--unsafe");
    assert_int_equal(
        run("./regolith run scenes/small.scene -o %s %s --set run.dt_safety=3 --unsafe --quiet",
            dir, quick),
        1);
    expect_in("numerical blow-up at step ");
    expect_in("particle");
    char *kept = test_read_file(path, NULL);
    assert_string_equal(kept, "earlier\n");
    free(kept);
    no_temporaries(dir);
}

/* Ctrl-C: the run stops, says so, exits 130 (128 + SIGINT; SIGTERM: 143), and leaves earlier
 * results in place. */
static void interrupted_run(void **st) {
    (void)st;
    char dir[400], path[500];
    snprintf(dir, sizeof dir, "%s/intr", tmp);
    run("mkdir -p %s", dir);
    snprintf(path, sizeof path, "%s/history.csv", dir);
    write_file(path, "earlier\n");
    int rc = run("./regolith run scenes/small.scene -o %s --quiet & pid=$!; sleep 1; kill -INT "
                 "$pid; wait $pid",
                 dir);
    assert_int_equal(rc, 130);
    expect_in("interrupted");
    rc = run("./regolith run scenes/small.scene -o %s --quiet & pid=$!; sleep 1; kill -TERM $pid; "
             "wait $pid",
             dir);
    assert_int_equal(rc, 143);
    expect_in("interrupted");
    char *kept = test_read_file(path, NULL);
    assert_string_equal(kept, "earlier\n");
    free(kept);
    no_temporaries(dir);
}

/* A signal while a bed settles (seconds to a minute before the run's first step) stops it at
 * once with 143, not when the bed has come to rest: the settling loop polls the flag too. A
 * run still going 10 s after the signal is killed and fails the test (exit 99). */
static void interrupted_while_settling(void **st) {
    (void)st;
    int rc = run("./regolith run scenes/gallery/footing.scene --no-render --quiet -o %s/settle "
                 "--set bed.settle_time=30 & pid=$!; sleep 1; kill -TERM $pid; "
                 "for i in $(seq 100); do kill -0 $pid 2>/dev/null || break; sleep 0.1; done; "
                 "if kill -0 $pid 2>/dev/null; then kill -KILL $pid; exit 99; fi; wait $pid",
                 tmp);
    assert_int_equal(rc, 143);
    expect_in("settling stopped by a signal");
}

/* A free scene: two disks collide head on; trajectory and final state are written. */
static void free_scene_outputs(void **st) {
    (void)st;
    char csv[400], scn[400], dir[400], p[500];
    snprintf(csv, sizeof csv, "%s/two.csv", tmp);
    write_file(csv, "x,y,r,vx,vy,omega\n0,0,1e-3,0.1,0,0\n0.0025,0,1e-3,-0.1,0,0\n");
    snprintf(scn, sizeof scn, "%s/two.scene", tmp);
    write_file(scn,
               "[scene]\nname = two\ntype = free\n[environment]\npreset = custom\ngravity = 0 0\n"
               "[material]\nlocal_damping = 0\nkn = 1e7\n[particles]\nfile = two.csv\n"
               "[run]\nduration = 0.02\noutput_every = 500\n");
    snprintf(dir, sizeof dir, "%s/two", tmp);
    assert_int_equal(run("./regolith run %s -o %s --quiet", scn, dir), 0);
    snprintf(p, sizeof p, "%s/trajectory.csv", dir);
    char *t = test_read_file(p, NULL);
    assert_non_null(t);
    assert_int_equal(strncmp(t, "step,time,id,x,y,vx,vy,omega,theta,r\n", 37), 0);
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
    snprintf(p, sizeof p, "%s/summary.json", dir);
    assert_int_equal(access(p, R_OK), 0);

    /* the final state fed back as a [particles] file: the next run starts from exactly those
     * positions, radii, velocities and spins (trajectory.csv's step-0 rows) */
    snprintf(scn, sizeof scn, "%s/again.scene", tmp);
    char text[1200];
    snprintf(text, sizeof text,
             "[scene]\nname = again\ntype = free\n[environment]\npreset = custom\ngravity = 0 0\n"
             "[material]\nlocal_damping = 0\nkn = 1e7\n[particles]\nfile = %s/final_particles.csv\n"
             "[run]\nduration = 1e-5\noutput_every = 1000000\n",
             dir);
    write_file(scn, text);
    assert_int_equal(run("./regolith run %s -o %s/again --quiet", scn, tmp), 0);
    snprintf(p, sizeof p, "%s/again/trajectory.csv", tmp);
    char *t2 = test_read_file(p, NULL);
    assert_non_null(t2);
    const char *a = strchr(f, '\n') + 1, *b = strchr(t2, '\n') + 1;
    for (int row = 0; row < 2; row++) {
        double va[10], vb[10];
        for (int c = 0; c < 10; c++) {
            va[c] = strtod(a, (char **)&a);
            vb[c] = strtod(b, (char **)&b);
            a += *a == ',' || *a == '\n';
            b += *b == ',' || *b == '\n';
        }
        const int same[] = {2, 3, 4, 5, 6, 7, 9}; /* id, x, y, vx, vy, omega, r: bit for bit */
        for (size_t c = 0; c < sizeof same / sizeof same[0]; c++)
            assert_true(va[same[c]] == vb[same[c]]);
        assert_true(vb[0] == 0 && vb[8] == 0); /* a new run: step 0, no rotation yet */
    }
    free(t2);
    free(f);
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
    assert_int_equal(
        run("./regolith run scenes/earth_vs_moon.scene -o %s --quiet --set sample.particles=200 "
            "--set sample.void_ratio=0.26 --set biaxial.max_axial_strain=0.004 "
            "--set biaxial.strain_rate=3 --set render.strain_interval=0.001 "
            "--set render.width=320 --set render.height=180",
            dir),
        0);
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
    assert_int_equal(run("./regolith run scenes/earth_vs_moon.scene -o %s --quiet --no-render "
                         "--set sample.particles=200 "
                         "--set sample.void_ratio=0.26 --set biaxial.max_axial_strain=0.002 --set "
                         "biaxial.strain_rate=3",
                         dir2),
                     0);
    snprintf(p, sizeof p, "%s/frame_00000.png", dir2);
    assert_int_equal(access(p, F_OK), -1);
    /* a bad [render] key is named with its file and line */
    char scn[400];
    snprintf(scn, sizeof scn, "%s/badrender.scene", tmp);
    write_file(scn, "[scene]\nname = br\n[render]\nwidth = 640\ncolouring = sepia\n");
    assert_int_equal(run("./regolith run %s -o %s/br", scn, tmp),
                     2); /* bad input, before any work */
    expect_in("badrender.scene:5: [render]");
    expect_in("sepia");
}

int main(void) {
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(help_and_usage_errors),
        cmocka_unit_test(version),
        cmocka_unit_test(help_for_every_command),
        cmocka_unit_test(option_spellings),
        cmocka_unit_test(refused_before_the_run),
        cmocka_unit_test(bad_scene_keeps_earlier_output),
        cmocka_unit_test(check_prints_what_it_derives),
        cmocka_unit_test(outputs_and_determinism),
        cmocka_unit_test(unsafe_time_step),
        cmocka_unit_test(interrupted_run),
        cmocka_unit_test(interrupted_while_settling),
        cmocka_unit_test(free_scene_outputs),
        cmocka_unit_test(unwritable_output_folder),
        cmocka_unit_test(frames_written),
    };
    return cmocka_run_group_tests_name("command line", tests, setup, teardown);
}
