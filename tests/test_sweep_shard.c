/* test_sweep_shard.c - a sweep spread over processes or machines (src/app/app_sweep_shard.c):
 * `regolith sweep SCENE --list` prints one self-contained command per test, --shard K/N each;
 * the commands run under GNU parallel (two at a time, installed here when missing; that part is
 * skipped with a message where it cannot be) fill the sweep's cache; the final sweep computes
 * nothing and writes the strength.csv of a sweep run in one piece, byte for byte; the Slurm
 * job-array script (tools/slurm_sweep.sh) runs exactly the --list commands; bad shards are
 * refused; temporaries are named by host and process. Run from the top folder. */
#include "test_util.h"

#include <stdarg.h>
#include <string.h>
#include <sys/wait.h>
#include <unistd.h>

#include "io_atomic.h"

static char tmp[256];
static char out[65536];

#define run(...) test_run(out, sizeof out, __VA_ARGS__)

#define expect_in(needle) test_expect_in(out, needle)

/* One point, three confining stresses, 100 disks to 0.4 % strain: three tests of a second or two. */
static int setup(void **state) {
    (void)state;
    if (test_dir_make(tmp, sizeof tmp, "test_shard")) return -1;
    char cmd[600];
    snprintf(cmd, sizeof cmd, "%s/tiny.scene", tmp);
    FILE *f = fopen(cmd, "w");
    if (!f) return -1;
    fputs("[scene]\nname = tiny\nseed = 2\n[sample]\nparticles = 100\nvoid_ratio = 0.26\n"
          "[biaxial]\nconfining = 5e3 10e3 20e3\nstrain_rate = 3\nmax_axial_strain = 0.004\n"
          "[run]\noutput_every = 500\n[sweep]\nmode = points\npoint = mu=0.8\n", f);
    fclose(f);
    return access("./regolith", X_OK);
}

static int teardown(void **state) {
    (void)state;
    return test_dir_remove(tmp);
}

static char list[8192];

static void list_and_slurm(void **st) {
    (void)st;
    assert_int_equal(
        run("./regolith sweep %s/tiny.scene -o %s/sh --set 'material.beta=2' --list", tmp, tmp), 0);
    snprintf(list, sizeof list, "%s", out);
    int lines = 0;
    for (const char *q = list; (q = strchr(q, '\n')); q++) lines++;
    assert_int_equal(lines, 3);
    assert_non_null(strstr(list, "--shard 1/3 --quiet\n"));
    assert_non_null(strstr(list, "--shard 3/3 --quiet\n"));
    assert_non_null(strstr(list, " --set 'material.beta=2'"));
    char want[600];
    snprintf(want, sizeof want, " -o '%s/sh'", tmp);
    assert_non_null(strstr(list, want)); /* absolute: runs from any folder */
    /* task k of the job array runs line k */
    const char *line = list;
    for (int k = 1; k <= 3; k++) {
        const char *nl = strchr(line, '\n');
        assert_int_equal(
            run("SLURM_ARRAY_TASK_ID=%d SLURM_SWEEP_DRY=1 REGOLITH=./regolith tools/slurm_sweep.sh "
                "%s/tiny.scene -o %s/sh --set 'material.beta=2'",
                k, tmp, tmp),
            0);
        assert_int_equal(strlen(out), (size_t)(nl - line + 1));
        assert_memory_equal(out, line, (size_t)(nl - line + 1));
        line = nl + 1;
    }
    assert_int_equal(
        run("SLURM_ARRAY_TASK_ID=4 SLURM_SWEEP_DRY=1 REGOLITH=./regolith tools/slurm_sweep.sh "
            "%s/tiny.scene -o %s/sh --set 'material.beta=2'",
            tmp, tmp),
        1);
    expect_in("has no test 4");
    assert_int_equal(run("./regolith sweep %s/tiny.scene --shard 0/3", tmp), 2);
    expect_in("1 <= I <= N");
    assert_int_equal(run("./regolith sweep %s/tiny.scene --shard 4/3", tmp), 2);
}

static void shards_under_parallel_then_gather(void **st) {
    (void)st;
    if (run("command -v parallel") != 0)
        run("(apt-get install -y -qq parallel || (apt-get update -qq && apt-get install -y -qq "
            "parallel)) "
            ">/dev/null 2>&1");
    if (run("command -v parallel") != 0) {
        printf("test_sweep_shard: SKIPPED running the shards with GNU parallel: it is not "
               "installed and could not be "
               "(apt-get install parallel)\n");
        skip();
    }
    int rc =
        run("./regolith sweep %s/tiny.scene -o %s/sh --set 'material.beta=2' --list | parallel -j2",
            tmp, tmp);
    if (rc) print_error("%s\n", out);
    assert_int_equal(rc, 0);
    assert_int_equal(run("ls %s/sh/cache | grep -c '\\.txt$'", tmp), 0);
    assert_int_equal(atoi(out), 3);
    assert_int_equal(run("ls -a %s/sh/cache | grep -c '\\.tmp\\.' || true", tmp), 0);
    assert_int_equal(atoi(out), 0);
    /* gather: nothing computed, the same strength as one sweep in one piece */
    rc = run("./regolith sweep %s/tiny.scene -o %s/sh --set 'material.beta=2' --no-charts", tmp,
             tmp);
    if (rc) print_error("%s\n", out);
    assert_int_equal(rc, 0);
    expect_in("0 tests computed");
    expect_in("3 read from");
    assert_int_equal(
        run("./regolith sweep %s/tiny.scene -o %s/one --set 'material.beta=2' --no-charts --quiet",
            tmp, tmp),
        0);
    assert_int_equal(run("cmp %s/sh/strength.csv %s/one/strength.csv", tmp, tmp), 0);
}

static void temporaries_named_by_host_and_process(void **st) {
    (void)st;
    char path[400], err[600], host[64] = "", want[200];
    snprintf(path, sizeof path, "%s/f.txt", tmp);
    gethostname(host, sizeof host - 1);
    io_file f;
    assert_int_equal(io_open(&f, path, err, sizeof err), 0);
    snprintf(want, sizeof want, ".tmp.%s.%ld", host, (long)getpid());
    assert_non_null(strstr(f.tmp, want));
    fputs("x\n", f.fp);
    assert_int_equal(io_commit(&f, err, sizeof err), 0);
    assert_int_equal(access(path, R_OK), 0);
}

int main(void) {
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(list_and_slurm),
        cmocka_unit_test(shards_under_parallel_then_gather),
        cmocka_unit_test(temporaries_named_by_host_and_process),
    };
    return cmocka_run_group_tests(tests, setup, teardown);
}
