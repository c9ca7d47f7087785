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
#include <unistd.h>
#include <sys/wait.h>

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
    snprintf(cmd, sizeof cmd, "mkdir -p %s", dir);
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

#endif
