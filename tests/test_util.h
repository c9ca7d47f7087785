/* test_util.h - what every cmocka test program includes. cmocka needs these system headers
 * before its own; the helpers below print the compared values when an assertion fails. */
#ifndef TEST_UTIL_H
#define TEST_UTIL_H
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>
#include <cmocka.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>
#include <sys/wait.h>

#include "dem_rng.h"
#include "dem_world.h"

/* The whole file at path, NUL-terminated (its length in *len when len is not NULL), or NULL
 * when it cannot be opened. The caller frees it. */
static inline char *test_read_file(const char *path, size_t *len) {
    FILE *f = fopen(path, "rb");
    if (!f) return NULL;
    fseek(f, 0, SEEK_END);
    long n = ftell(f);
    fseek(f, 0, SEEK_SET);
    char *b = malloc((size_t)n + 1);
    if (!b) {
        fclose(f);
        return NULL;
    }
    size_t got = fread(b, 1, (size_t)n, f);
    b[got] = 0;
    fclose(f);
    if (len) *len = got;
    return b;
}

/* A test's scratch folder: DIR = /tmp/regolith_<name>_<pid>, made (test_dir_make) and removed
 * with what it holds (test_dir_remove); test_dir_file writes text into DIR/file and returns
 * its path (a static buffer: the next call overwrites it). 0 or the shell's status. */
static inline int test_dir_make(char *dir, size_t n, const char *name) {
    snprintf(dir, n, "/tmp/regolith_%s_%ld", name, (long)getpid());
    char cmd[600];
    snprintf(cmd, sizeof cmd, "rm -rf %s && mkdir -p %s", dir, dir); /* empty: a reused pid's leftovers go */
    return system(cmd);
}

static inline int test_dir_remove(const char *dir) {
    char cmd[600];
    snprintf(cmd, sizeof cmd, "rm -rf %s", dir);
    return system(cmd);
}

static inline const char *test_dir_file(const char *dir, const char *file, const char *text) {
    static char path[768];
    snprintf(path, sizeof path, "%s/%s", dir, file);
    FILE *f = fopen(path, "w");
    assert_non_null(f);
    fputs(text, f);
    fclose(f);
    return path;
}

/* Run a shell command (printf-style), its stdout and stderr captured in out (n bytes, cut
 * there), and return its exit status (-1 when it could not run or did not exit). The tests
 * that run the program as a user does wrap it as run(...) over their own buffer. */
static inline int test_run(char *out, size_t n, const char *fmt, ...)
    __attribute__((format(printf, 3, 4)));
static inline int test_run(char *out, size_t n, const char *fmt, ...) {
    char cmd[16384], full[16500]; /* room for 257 --set overrides (tests/test_cli.c) */
    va_list ap;
    va_start(ap, fmt);
    vsnprintf(cmd, sizeof cmd, fmt, ap);
    va_end(ap);
    snprintf(full, sizeof full, "{ %s; } 2>&1", cmd);
    out[0] = 0;
    FILE *p = popen(full, "r");
    if (!p) return -1;
    size_t got = fread(out, 1, n - 1, p);
    out[got] = 0;
    int st = pclose(p);
    return WIFEXITED(st) ? WEXITSTATUS(st) : -1;
}

/* Fails the test, printing both, unless text contains needle (a command's output). The tests
 * that wrap test_run as run(...) wrap this as expect_in(needle) over the same buffer. */
static inline void test_expect_in(const char *text, const char *needle) {
    if (!strstr(text, needle)) {
        print_error("output lacks '%s':\n%s\n", needle, text);
        fail();
    }
}

/* dir/probes.csv opened, its header line read and checked against header (a run's probe
 * columns, "time,environment,...\n"); the rows follow. */
static inline FILE *test_open_probes(const char *dir, const char *header) {
    char path[512], line[512];
    snprintf(path, sizeof path, "%s/probes.csv", dir);
    FILE *f = fopen(path, "r");
    assert_non_null(f);
    assert_non_null(fgets(line, sizeof line, f));
    assert_string_equal(line, header);
    return f;
}

/* |actual - expected| <= tol, printing all three when it fails. */
#define assert_close(actual, expected, tol)                                                   \
    do {                                                                                      \
        double a_ = (actual), e_ = (expected), t_ = (tol);                                    \
        if (!(fabs(a_ - e_) <= t_)) {                                                         \
            print_error("%s = %.17g, expected %s = %.17g within %.3g (off by %.3g)\n",        \
                        #actual, a_, #expected, e_, t_, fabs(a_ - e_));                      \
            fail();                                                                           \
        }                                                                                     \
    } while (0)

/* Relative: |actual - expected| <= rel * |expected|. */
#define assert_rel(actual, expected, rel)                                                     \
    do {                                                                                      \
        double a_ = (actual), e_ = (expected), r_ = (rel);                                    \
        if (!(fabs(a_ - e_) <= r_ * fabs(e_))) {                                              \
            print_error("%s = %.17g, expected %s = %.17g within %.3g relative (off by %.3g)\n", \
                        #actual, a_, #expected, e_, r_, fabs(a_ - e_) / fabs(e_));           \
            fail();                                                                           \
        }                                                                                     \
    } while (0)

/* a < b (or <=) with values printed. */
#define assert_lt(a, b)                                                                       \
    do {                                                                                      \
        double a_ = (a), b_ = (b);                                                            \
        if (!(a_ < b_)) {                                                                     \
            print_error("expected %s < %s, got %.17g >= %.17g\n", #a, #b, a_, b_);            \
            fail();                                                                           \
        }                                                                                     \
    } while (0)
#define assert_le(a, b)                                                                       \
    do {                                                                                      \
        double a_ = (a), b_ = (b);                                                            \
        if (!(a_ <= b_)) {                                                                    \
            print_error("expected %s <= %s, got %.17g > %.17g\n", #a, #b, a_, b_);            \
            fail();                                                                           \
        }                                                                                     \
    } while (0)

/* The grains of the tests that compare two runs bit for bit (test_state, test_determinism):
 * a dense triangular packing of nx x ny disks of r = 2e-4 m (radii spread 0.4 %, seeded),
 * every disk touching its six neighbours with overlaps under 1 %, stirred with random
 * velocities and spins, so each disk has several partners above and below it in slot order
 * and the order of additions matters. Van der Waals as the lunar scenes have it (A = 4.3e-20 J,
 * D = 5 nm) when vdw is set. periodic: a cell in pure shear (rates -50 and 50 1/s, 2 % over
 * 2000 steps) without gravity; otherwise gravity and four walls just touching the outer disks,
 * the side ones squeezing at 0.02 m/s, mu 0.3 against them. A thin skin (0.02 r): many
 * rebuilds and slot reorderings in a short run. w was made with room for nx ny disks and its
 * material set (the masses follow the density); it is left prepared, at dt = 2e-7 s. */
static inline void test_packing_fill(dem_world *w, int nx, int ny, int periodic, int vdw,
                                     uint64_t seed) {
    const int n = nx * ny;
    const double r = 2e-4, h = (periodic ? 2.01 : 1.995) * r, hy = h * 0.8660254037844386;
    const double Lx = nx * h, Ly = ny * hy;
    dem_env *env = dem_world_edit_env(w);
    env->vdw = vdw;
    env->hamaker = 4.3e-20;
    env->micro_separation = 5e-9;
    env->cut_fraction = 0.01;
    env->gy = periodic ? 0.0 : -9.81;
    dem_rng g;
    dem_rng_seed(&g, seed);
    for (int i = 0; i < n; i++) {
        int ix = i % nx, iy = i / nx;
        double rr = r * (1.0 + 0.004 * (dem_rng_uniform(&g) - 0.5));
        double x = (ix + 0.5 + 0.5 * (iy % 2)) * h, y = (iy + 0.5) * hy;
        dem_world_add(w, x, y, rr, 0.4 * (dem_rng_uniform(&g) - 0.5),
                      0.4 * (dem_rng_uniform(&g) - 0.5), 100 * (dem_rng_uniform(&g) - 0.5));
    }
    if (periodic) {
        const dem_cell cell = {.on = 1, .lx = Lx, .ly = Ly, .rate_x = -50.0, .rate_y = 50.0};
        dem_world_set_cell(w, &cell);
    } else {
        const double x0 = 0.5 * h - r, x1 = nx * h + r, y0 = 0.5 * hy - r, y1 = (ny - 0.5) * hy + r;
        dem_world_add_wall(w, -Lx, y0, 2 * Lx, y0);
        dem_world_add_wall(w, 2 * Lx, y1, -Lx, y1);
        dem_world_add_wall(w, x0, 2 * Ly, x0, -Ly);
        dem_world_add_wall(w, x1, -Ly, x1, 2 * Ly);
        dem_world_edit_wall(w, 2)->vx = 0.02;
        dem_world_edit_wall(w, 3)->vx = -0.02;
        for (int k = 0; k < 4; k++) dem_world_edit_wall(w, k)->mu = 0.3;
    }
    dem_world_set_skin(w, 0.02 * r);
    dem_world_prepare(w);
    dem_world_set_dt(w, 2e-7);
}

#endif
