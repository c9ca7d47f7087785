/* test_outputs.c - what a run leaves in its output folder when it is stopped, fails or runs
 * out of room (docs/robustness.md): an earlier complete run's history, summary and frames stay
 * together, untouched, through SIGINT, SIGTERM and SIGKILL; what a killed run leaves is
 * removed by the next; a full or read-only disk is named as the cause. */
#include "test_util.h"

#include <dirent.h>
#include <signal.h>
#include <stdarg.h>
#include <string.h>
#include <sys/stat.h>
#include <sys/wait.h>
#include <time.h>
#include <unistd.h>

static char tmp[256];
static char out[65536];

#define run(...) test_run(out, sizeof out, __VA_ARGS__)

#define expect_in(needle) test_expect_in(out, needle)

static int setup(void **state) {
    (void)state;
    if (test_dir_make(tmp, sizeof tmp, "test_outputs")) return -1;
    return access("./regolith", X_OK);
}

static int teardown(void **state) {
    (void)state;
    return test_dir_remove(tmp);
}

/* A small side-by-side biaxial run with frames; longer with more strain. */
static const char scene_args[] =
    "scenes/earth_vs_moon.scene --quiet --set sample.particles=200 "
    "--set sample.void_ratio=0.26 --set biaxial.strain_rate=3 "
    "--set render.strain_interval=0.001 --set render.width=320 --set render.height=180";

/* md5 of every file in dir (names and bytes, hidden ones too): the folder's state. */
/* Every file's checksum but the state files (*.state): a stopped run writes its samples and
 * checkpoints on purpose, for --resume (docs/interop.md); every other output must be kept. */
static void folder_state(const char *dir, char *buf, size_t n) {
    run("cd %s && ls -A | sort | grep -v '\\.state$' | while read f; do [ -f \"$f\" ] && md5sum "
        "\"$f\"; "
        "[ -d \"$f\" ] && echo \"dir $f\"; done",
        dir);
    snprintf(buf, n, "%s", out);
}

/* Start a run in the background; its pid. */
static pid_t start(const char *dir, const char *extra) {
    pid_t pid = fork();
    assert_true(pid >= 0);
    if (pid == 0) {
        char cmd[2048];
        snprintf(cmd, sizeof cmd, "exec ./regolith run %s -o %s %s > /dev/null 2>&1", scene_args,
                 dir, extra);
        execl("/bin/sh", "sh", "-c", cmd, (char *)NULL);
        _exit(127);
    }
    return pid;
}

/* Wait until the run has staged at least k frames (or 60 s). */
static int staged_frames(const char *dir, pid_t pid) {
    char stage[512];
    snprintf(stage, sizeof stage, "%s/.frames.new.%ld", dir, (long)pid);
    DIR *d = opendir(stage);
    if (!d) return 0;
    int k = 0;
    struct dirent *e;
    while ((e = readdir(d)))
        if (!strncmp(e->d_name, "frame_", 6)) k++;
    closedir(d);
    return k;
}

static void wait_frames(const char *dir, pid_t pid, int k) {
    for (int t = 0; t < 6000 && staged_frames(dir, pid) < k; t++) {
        struct timespec ts = {0, 10000000};
        nanosleep(&ts, NULL);
    }
    assert_true(staged_frames(dir, pid) >= k);
}

/* A complete earlier run, then a longer one into the same folder stopped by each signal:
 * the folder is byte for byte as the complete run left it (SIGINT, SIGTERM); after SIGKILL
 * only the killed run's staging folder is added, and the next run removes it. */
static void signals_keep_earlier_results(void **st) {
    (void)st;
    char dir[400], before[16384], after[16384];
    snprintf(dir, sizeof dir, "%s/kept", tmp);
    assert_int_equal(
        run("./regolith run %s -o %s --set biaxial.max_axial_strain=0.003", scene_args, dir), 0);
    folder_state(dir, before, sizeof before);
    assert_non_null(strstr(before, "history.csv"));
    assert_non_null(strstr(before, "frame_00002.png"));
    const int sigs[] = {SIGINT, SIGTERM, SIGKILL};
    for (int i = 0; i < 3; i++) {
        pid_t pid = start(dir, "--set biaxial.max_axial_strain=0.05 --set scene.seed=7");
        wait_frames(dir, pid, 3);
        kill(pid, sigs[i]);
        int status;
        waitpid(pid, &status, 0);
        if (sigs[i] != SIGKILL) /* 128 + the signal's number */
            assert_true(WIFEXITED(status) && WEXITSTATUS(status) == 128 + sigs[i]);
        /* a run that did not complete keeps its frames apart, in incomplete/ */
        run("rm -rf %s/incomplete", dir);
        folder_state(dir, after, sizeof after);
        if (sigs[i] == SIGKILL) {
            char stage[64];
            snprintf(stage, sizeof stage, "dir .frames.new.%ld", (long)pid);
            assert_non_null(strstr(after, stage)); /* what SIGKILL leaves: the staging folder */
            run("rm -rf %s/.frames.new.%ld", dir, (long)pid);
            folder_state(dir, after, sizeof after);
        }
        if (strcmp(before, after)) {
            print_error("signal %d changed the folder:\nbefore\n%s\nafter\n%s\n", sigs[i], before,
                        after);
            fail();
        }
    }
    /* what a killed run leaves (a staging folder, a temporary) is removed by the next run */
    pid_t pid = start(dir, "--set biaxial.max_axial_strain=0.05");
    wait_frames(dir, pid, 2);
    kill(pid, SIGKILL);
    waitpid(pid, NULL, 0);
    run("touch %s/history.csv.tmp.%ld", dir, (long)pid);
    assert_int_equal(
        run("./regolith run %s -o %s --set biaxial.max_axial_strain=0.002", scene_args, dir), 0);
    run("ls -A %s | grep -c -e '\\.tmp\\.' -e '^\\.frames\\.new\\.' -e '^\\.commit\\.' || true",
        dir);
    assert_int_equal(atoi(out), 0);
    /* and that run replaced every frame: none of the earlier, longer run's is left */
    char p[500];
    snprintf(p, sizeof p, "%s/frame_00002.png", dir);
    assert_int_equal(access(p, F_OK), 0);
    snprintf(p, sizeof p, "%s/frame_00003.png", dir);
    assert_int_equal(access(p, F_OK), -1);
}

/* A full disk and a read-only folder are named as the cause (ENOSPC, EROFS), with exit 1 and
 * the earlier results in place. Needs root to mount a tmpfs; skipped otherwise. */
static void full_and_read_only_disks(void **st) {
    (void)st;
    char mnt[400];
    snprintf(mnt, sizeof mnt, "%s/small", tmp);
    run("mkdir -p %s", mnt);
    if (run("mount -t tmpfs -o size=1m tmpfs %s", mnt) != 0) {
        print_message("skipped: cannot mount a tmpfs here (%s)\n", out);
        skip();
    }
    int rc =
        run("./regolith run %s -o %s --set biaxial.max_axial_strain=0.05 --set render.width=1280 "
            "--set render.height=720",
            scene_args, mnt);
    char copy[sizeof out];
    memcpy(copy, out, sizeof out);
    run("ls -A %s", mnt);
    char listing[4096];
    snprintf(listing, sizeof listing, "%s", out);
    run("umount %s", mnt);
    memcpy(out, copy, sizeof out);
    assert_int_equal(rc, 1);
    expect_in("No space left on device");
    assert_null(strstr(listing, "history.csv"));
    /* read-only: the folder exists, nothing can be created in it */
    assert_int_equal(run("mount -t tmpfs -o size=1m,ro tmpfs %s", mnt), 0);
    rc = run("./regolith run %s -o %s --set biaxial.max_axial_strain=0.002", scene_args, mnt);
    memcpy(copy, out, sizeof out);
    run("umount %s", mnt);
    memcpy(out, copy, sizeof out);
    assert_int_equal(rc, 1);
    expect_in("Read-only file system");
}

/* render.width/height below what every layout needs are refused before any work, by file
 * and line; the smallest accepted size draws. */
static void small_frames_refused_or_drawn(void **st) {
    (void)st;
    assert_int_equal(
        run("./regolith run %s -o %s/w --set biaxial.max_axial_strain=0.002 --set render.width=40",
            scene_args, tmp),
        2); /* bad input: nothing was run */
    expect_in("width: '40' is not a whole number of pixels in 64..8192");
    assert_int_equal(
        run("./regolith run %s -o %s/w --set biaxial.max_axial_strain=0.002 --set render.width=64 "
            "--set render.height=64",
            scene_args, tmp),
        0);
    char p[500];
    snprintf(p, sizeof p, "%s/w/frame_00000.png", tmp);
    assert_int_equal(access(p, F_OK), 0);
    /* an over-long REGOLITH_SHADERS is refused, not silently replaced by the default */
    assert_int_equal(
        run("REGOLITH_SHADERS=$(head -c 5000 /dev/zero | tr '\\0' a) ./regolith run %s -o %s/w "
            "--set biaxial.max_axial_strain=0.002",
            scene_args, tmp),
        1);
    expect_in("REGOLITH_SHADERS is 5000 characters long");
}

/* A run this machine cannot do is refused before it allocates, naming both estimates and the
 * limit; check estimates without allocating the run (it used to take 4.5 GB and 108 s here). */
static void estimates_refuse(void **st) {
    (void)st;
    assert_int_equal(run("/usr/bin/time -f 'rss %%M kB' ./regolith check scenes/earth.scene --set "
                         "sample.particles=50000000"),
                     1);
    expect_in("GB of memory");
    expect_in("days");
    expect_in("available");
    expect_in("refused unless --force");
    const char *rss = strstr(out, "rss ");
    assert_non_null(rss);
    assert_true(atol(rss + 4) < 500000); /* kB: a 200,000-disk draw at most, not 50 million */
    assert_int_equal(
        run("./regolith run scenes/earth.scene --set sample.particles=50000000 -o %s/big", tmp), 2);
    expect_in("GB of memory");
    char p[500];
    snprintf(p, sizeof p, "%s/big", tmp);
    assert_int_equal(access(p, F_OK), -1); /* nothing made */
    /* --force: check reports and lets it pass */
    assert_int_equal(
        run("./regolith check scenes/earth.scene --force --set sample.particles=50000000"), 0);
    expect_in("resources       about 4e+04 MB");
}

int main(void) {
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(signals_keep_earlier_results),
        cmocka_unit_test(full_and_read_only_disks),
        cmocka_unit_test(small_frames_refused_or_drawn),
        cmocka_unit_test(estimates_refuse),
    };
    return cmocka_run_group_tests_name("outputs kept", tests, setup, teardown);
}
