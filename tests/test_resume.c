/* test_resume.c - `regolith run SCENE --resume DIR` as a user runs it (from the top folder): a
 * free scene's run stopped early (a shorter duration: its last checkpoint is halfway), or by
 * Ctrl-C (SIGINT) at whatever step, goes on from DIR/checkpoint.state to trajectory.csv,
 * final_particles.csv and a ParaView series byte-identical to the run that was never stopped;
 * so does a biaxial test stopped while shearing (its history.csv and series); a state of another
 * scene (friction), other outputs (output_every), a corrupted state, or no state at all are
 * refused with the difference named and a non-zero exit. */
#include "test_util.h"

#include <stdarg.h>
#include <string.h>
#include <sys/wait.h>
#include <unistd.h>

static char tmp[256];
static char out[65536];

#define run(...) test_run(out, sizeof out, __VA_ARGS__)

#define expect_in(needle) test_expect_in(out, needle)

/* 96 disks pressed together between a floor and two walls under lunar gravity with van der
 * Waals (tests/test_vtk.c's pile), 15,790 steps, a checkpoint every 5000. */
static int setup(void **state) {
    (void)state;
    if (test_dir_make(tmp, sizeof tmp, "test_resume")) return -1;
    char cmd[600];
    char path[400];
    snprintf(path, sizeof path, "%s/pile.csv", tmp);
    FILE *f = fopen(path, "w");
    if (!f) return -1;
    fputs("x,y,r,vx,vy,omega\n", f);
    for (int k = 0; k < 96; k++)
        fprintf(f, "%.17g,%.17g,%.17g,0,0,0\n", 0.5e-3 + 1.0e-3 * (k % 12),
                0.5e-3 + 1.0e-3 * (k / 12), 0.500e-3 + 0.001e-3 * ((k * 37) % 10));
    fclose(f);
    snprintf(path, sizeof path, "%s/pile.scene", tmp);
    f = fopen(path, "w");
    if (!f) return -1;
    fputs(
        "[scene]\nname = pile\ntype = free\n[environment]\npreset = moon\nmicro_separation = 4e-9\n"
        "[material]\nkn = 1e7\nbeta = 2\nzeta_n = 0.3\n[particles]\nfile = pile.csv\n"
        "[wall]\nfrom = -0.0001 0\nto = 0.0121 0\n[wall]\nfrom = 0 0\nto = 0 0.01\n"
        "[wall]\nfrom = 0.012 0\nto = 0.012 0.01\n"
        "[run]\nduration = 3e-4\noutput_every = 1000\ncheckpoint_every = 5000\n[output]\nvtk = on\n"
        "vtk_every = 3000\n",
        f);
    fclose(f);
    if (access("./regolith", X_OK)) return -1;
    /* the run never stopped */
    snprintf(cmd, sizeof cmd,
             "./regolith run %s/pile.scene -o %s/straight --quiet --no-render >/dev/null 2>&1", tmp,
             tmp);
    return system(cmd);
}

static int teardown(void **state) {
    (void)state;
    return test_dir_remove(tmp);
}

/* The outputs of run a and run b are the same bytes: trajectory, final particles, the ParaView
 * collection and every file it names (b may hold more: the last step of its own stopped run). */
static void same_outputs(const char *a, const char *b) {
    int rc = run("cd %s && cmp %s/trajectory.csv %s/trajectory.csv && cmp %s/final_particles.csv "
                 "%s/final_particles.csv "
                 "&& cmp %s/vtk/moon.pvd %s/vtk/moon.pvd && for f in %s/vtk/moon/*; do cmp $f "
                 "%s/vtk/moon/${f##*/} || "
                 "exit 1; done",
                 tmp, a, b, a, b, a, b, a, b);
    if (rc) print_error("%s\n", out);
    assert_int_equal(rc, 0);
}

static void resumed_from_halfway(void **st) {
    (void)st;
    /* stopped at 1.5e-4 s (7,895 steps): the last checkpoint is the one at step 5000 */
    assert_int_equal(
        run("./regolith run %s/pile.scene -o %s/half --quiet --no-render --set run.duration=1.5e-4",
            tmp, tmp),
        0);
    assert_int_equal(run("rm %s/half/trajectory.csv %s/half/final_particles.csv", tmp, tmp), 0);
    int rc = run("./regolith run %s/pile.scene --resume %s/half --quiet --no-render", tmp, tmp);
    if (rc) print_error("%s\n", out);
    assert_int_equal(rc, 0);
    same_outputs("straight", "half");
}

static void resumed_after_ctrl_c(void **st) {
    (void)st;
    /* a longer run, interrupted once its first checkpoint is there */
    const char *longer = "--set run.duration=2e-3";
    int rc =
        run("./regolith run %s/pile.scene -o %s/long --quiet --no-render %s", tmp, tmp, longer);
    assert_int_equal(rc, 0);
    rc = run(
        "./regolith run %s/pile.scene -o %s/int --quiet --no-render %s & p=$!; "
        "while [ ! -e %s/int/checkpoint.state ] && kill -0 $p 2>/dev/null; do sleep 0.05; done; "
        "kill -INT $p; wait $p",
        tmp, tmp, longer, tmp);
    if (rc == 0) {
        printf("test_resume: the run finished before SIGINT reached it; resuming from its last "
               "checkpoint\n");
    } else {
        assert_int_equal(rc, 130); /* 128 + SIGINT */
        expect_in("interrupted at step");
        expect_in("--resume");
    }
    rc = run("./regolith run %s/pile.scene --resume %s/int --quiet --no-render %s", tmp, tmp,
             longer);
    if (rc) print_error("%s\n", out);
    assert_int_equal(rc, 0);
    same_outputs("long", "int");
}

/* A biaxial test sheared from a sample, stopped by SIGINT once it has written a checkpoint, goes
 * on to the history.csv and ParaView series of the same test never stopped. */
static void biaxial_resumed_after_ctrl_c(void **st) {
    (void)st;
    const char *q = "--quiet --no-render --set sample.particles=200 --set sample.void_ratio=0.26 "
                    "--set biaxial.max_axial_strain=0.03 --set biaxial.strain_rate=3 --set "
                    "run.output_every=500 "
                    "--set biaxial.confining=5e3 --set output.vtk=on --set output.vtk_every=1000";
    assert_int_equal(
        run("./regolith run scenes/small.scene -o %s/prep %s --set biaxial.max_axial_strain=0.001",
            tmp, q),
        0);
    char from[600];
    snprintf(from, sizeof from, "--set sample.from=%s/prep/sample_earth_5kPa.state", tmp);
    assert_int_equal(run("./regolith run scenes/small.scene -o %s/bx_straight %s %s", tmp, q, from),
                     0);
    int rc = run("./regolith run scenes/small.scene -o %s/bx_int %s %s --set "
                 "run.checkpoint_every=2000 & p=$!; "
                 "while [ ! -e %s/bx_int/checkpoint_earth_5kPa.state ] && kill -0 $p 2>/dev/null; "
                 "do sleep 0.05; "
                 "done; kill -INT $p; wait $p",
                 tmp, q, from, tmp);
    if (rc == 0) {
        printf("test_resume: the biaxial test finished before SIGINT reached it; resuming all the "
               "same\n");
    } else {
        assert_int_equal(rc, 130); /* 128 + SIGINT */
        expect_in("--resume");
    }
    rc = run("./regolith run scenes/small.scene --resume %s/bx_int %s %s --set "
             "run.checkpoint_every=2000",
             tmp, q, from);
    if (rc) print_error("%s\n", out);
    assert_int_equal(rc, 0);
    rc = run("cd %s && cmp bx_straight/history.csv bx_int/history.csv && diff -r bx_straight/vtk "
             "bx_int/vtk",
             tmp);
    if (rc) print_error("%s\n", out);
    assert_int_equal(rc, 0);
    assert_int_equal(run("ls %s/bx_int | grep -c checkpoint || true", tmp), 0);
    assert_int_equal(atoi(out), 0); /* removed once the test ended */
}

static void refused_states(void **st) {
    (void)st;
    assert_int_equal(
        run("./regolith run %s/pile.scene -o %s/ref --quiet --no-render --set run.duration=1.5e-4",
            tmp, tmp),
        0);
    assert_int_equal(run("./regolith run %s/pile.scene --resume %s/ref --quiet --no-render --set "
                         "material.mu=0.6",
                         tmp, tmp),
                     1);
    expect_in("material.mu = 0.80000000000000004, this scene has 0.59999999999999998");
    assert_int_equal(run("./regolith run %s/pile.scene --resume %s/ref --quiet --no-render --set "
                         "run.output_every=500",
                         tmp, tmp),
                     1);
    expect_in("run.output_every = 1000, this scene has 500");
    assert_int_equal(
        run("./regolith run %s/pile.scene --resume %s/nothing --quiet --no-render", tmp, tmp), 1);
    expect_in("nothing/checkpoint.state");
    assert_int_equal(
        run("printf X | dd of=%s/ref/checkpoint.state bs=1 seek=3000 conv=notrunc 2>/dev/null && "
            "./regolith run %s/pile.scene --resume %s/ref --quiet --no-render",
            tmp, tmp, tmp),
        1);
    expect_in("checksum");
}

int main(void) {
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(resumed_from_halfway),
        cmocka_unit_test(resumed_after_ctrl_c),
        cmocka_unit_test(biaxial_resumed_after_ctrl_c),
        cmocka_unit_test(refused_states),
    };
    return cmocka_run_group_tests(tests, setup, teardown);
}
