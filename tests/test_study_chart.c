/* test_study_chart.c - `regolith chart --quick` as a user runs it: it writes the
 * three CSVs and three PNGs, complete, with a row for every run of every sweep; the errors
 * behave (the loading error grows with the inertial number, a step past the limit is never
 * silent: it is caught or its error shows, the restitution converges at its theoretical
 * order); the stability map puts the core's step's limit where theory does. About a minute
 * on two cores. Run from the top folder, after make. */
#include "test_util.h"

#include "io_csv.h"

#include <stdarg.h>
#include <stdlib.h>
#include <string.h>
#include <sys/wait.h>
#include <unistd.h>

static char dir[256];
static char out[1 << 16];

#define run(...) test_run(out, sizeof out, __VA_ARGS__)

/* --- a small CSV reader (quoted cells may hold commas) ------------------------------------ */

#define MAXC 32
#define MAXR 4096
typedef struct {
    char *cell[MAXR][MAXC];
    int ncol[MAXR];
    int n;
    char *head[MAXC];
    int nhead;
    char *buf;
} csv;

static int split(char **p, char **cells) { return io_csv_split(p, cells, MAXC); }

static int csv_load(csv *c, const char *path) {
    memset(c, 0, sizeof *c);
    c->buf = test_read_file(path, NULL);
    if (!c->buf) return -1;
    char *p = c->buf;
    c->nhead = split(&p, c->head);
    while (*p && c->n < MAXR) {
        c->ncol[c->n] = split(&p, c->cell[c->n]);
        c->n++;
    }
    return 0;
}

static int col(const csv *c, const char *name) {
    for (int k = 0; k < c->nhead; k++)
        if (!strcmp(c->head[k], name)) return k;
    print_error("no column %s\n", name);
    fail();
    return -1;
}

static const char *get(const csv *c, int r, const char *name) { return c->cell[r][col(c, name)]; }
static double num(const csv *c, int r, const char *name) {
    const char *s = get(c, r, name);
    return *s ? strtod(s, NULL) : NAN;
}

/* --- PNG size from the IHDR chunk --------------------------------------------------------- */

static int png_size(const char *path, int *w, int *h) {
    size_t n;
    unsigned char *b = (unsigned char *)test_read_file(path, &n);
    if (!b) return -1;
    int ok = n > 33 && !memcmp(b, "\x89PNG\r\n\x1a\n", 8) && !memcmp(b + 12, "IHDR", 4) &&
             !memcmp(b + n - 8, "IEND", 4);
    if (ok) {
        *w = (b[16] << 24) | (b[17] << 16) | (b[18] << 8) | b[19];
        *h = (b[20] << 24) | (b[21] << 16) | (b[22] << 8) | b[23];
    }
    free(b);
    return ok ? 0 : -1;
}

static int setup(void **state) {
    (void)state;
    snprintf(dir, sizeof dir, "/tmp/regolith_test_study_chart_%ld", (long)getpid());
    if (access("./regolith", X_OK)) return -1;
    /* the one run every test below reads */
    int rc = run("rm -rf %s && ./regolith chart --quick -o %s", dir, dir);
    if (rc) fprintf(stderr, "regolith chart --quick failed (%d):\n%s\n", rc, out);
    return rc;
}

static int teardown(void **state) {
    (void)state;
    char cmd[400];
    snprintf(cmd, sizeof cmd, "rm -rf %s", dir);
    return system(cmd);
}

static void pictures_written_whole(void **st) {
    (void)st;
    const char *names[] = {"speed_accuracy.png", "stability_map.png", "components.png"};
    const int W[] = {2100, 2100, 2000}, H[] = {1300, 760, 720};
    for (int k = 0; k < 3; k++) {
        char p[400];
        int w = 0, h = 0;
        snprintf(p, sizeof p, "%s/%s", dir, names[k]);
        assert_int_equal(png_size(p, &w, &h), 0);
        assert_int_equal(w, W[k]);
        assert_int_equal(h, H[k]);
    }
    run("ls -a %s | grep -c '\\.tmp' || true", dir);
    assert_int_equal(atoi(out), 0);
}

static int count(const csv *c, const char *sweep) {
    int n = 0;
    for (int r = 0; r < c->n; r++) n += !strcmp(get(c, r, "sweep"), sweep);
    return n;
}

/* Every run has its row, with its cost and its reference; the quick plan's counts. */
static void speed_accuracy_csv_complete(void **st) {
    (void)st;
    static csv c;
    char p[400];
    snprintf(p, sizeof p, "%s/speed_accuracy.csv", dir);
    assert_int_equal(csv_load(&c, p), 0);
    const char *need[] = {"sweep",           "parameter",      "value",
                          "wall_seconds",    "particle_steps", "error_peak_phi_deg",
                          "error_curve_pct", "reference",      "status"};
    for (size_t k = 0; k < sizeof need / sizeof need[0]; k++) col(&c, need[k]);
    for (int r = 0; r < c.n; r++) assert_int_equal(c.ncol[r], c.nhead);
    /* the quick plan: 6 steps + the chaos floor, 4 rates + the chaos floor, 1 mass scaling,
     * 1 damping, 1 dashpot, 2 + 2 + 1 sizes, 3 envelopes of 3 tests of one seed (+ a row for the
     * seed and one for the component), 2 x 6 impacts + 2 orders */
    assert_int_equal(count(&c, "timestep"), 7);
    assert_int_equal(count(&c, "rate"), 5);
    assert_int_equal(count(&c, "mass_scaling"), 1);
    assert_int_equal(count(&c, "damping"), 1);
    assert_int_equal(count(&c, "dashpot"), 1);
    assert_int_equal(count(&c, "size"), 5);
    assert_int_equal(count(&c, "component"), 15);
    assert_int_equal(count(&c, "restitution"), 14);
    for (int r = 0; r < c.n; r++) {
        assert_true(strlen(get(&c, r, "status")) > 0);
        assert_true(strlen(get(&c, r, "reference")) > 0);
        const char *sw = get(&c, r, "sweep");
        if (strcmp(sw, "restitution") && strcmp(sw, "component")) {
            assert_true(num(&c, r, "wall_seconds") > 0);
            assert_true(num(&c, r, "particle_steps") > 0);
        }
    }
    free(c.buf);
}

/* The time step: every step up to the estimate runs to its end; past the stability limit the
 * run is never silent: it stops with a blow-up naming the step, or its error is larger than
 * at the default step. */
static void step_past_the_limit_is_not_silent(void **st) {
    (void)st;
    static csv c;
    char p[400];
    snprintf(p, sizeof p, "%s/speed_accuracy.csv", dir);
    assert_int_equal(csv_load(&c, p), 0);
    double err_default = NAN, err_big = NAN;
    int big_failed = 0;
    for (int r = 0; r < c.n; r++) {
        if (strcmp(get(&c, r, "sweep"), "timestep") || strstr(get(&c, r, "variant"), "floor"))
            continue;
        const double v = num(&c, r, "value");
        const char *status = get(&c, r, "status");
        if (v <= 1.0) assert_int_equal(strncmp(status, "ok", 2), 0);
        if (v == 0.2) err_default = num(&c, r, "error_curve_pct");
        if (v == 3.0) {
            big_failed = strstr(status, "numerical blow-up at step") != NULL;
            err_big = num(&c, r, "error_curve_pct");
        }
    }
    assert_true(isfinite(err_default));
    assert_true(big_failed || err_big > err_default);
    free(c.buf);
}

/* The loading rate: the error grows with the inertial number (0.1 worst, 1e-3 best). */
static void loading_error_grows_with_inertial_number(void **st) {
    (void)st;
    static csv c;
    char p[400];
    snprintf(p, sizeof p, "%s/speed_accuracy.csv", dir);
    assert_int_equal(csv_load(&c, p), 0);
    double e3 = NAN, e2 = NAN, e1 = NAN;
    for (int r = 0; r < c.n; r++) {
        if (strcmp(get(&c, r, "sweep"), "rate")) continue;
        const double I = num(&c, r, "value"), e = num(&c, r, "error_curve_pct");
        if (I == 1e-3) e3 = e;
        if (I == 1e-2) e2 = e;
        if (I == 1e-1) e1 = e;
    }
    assert_lt(e3, e2);
    assert_lt(e2, e1);
    free(c.buf);
}

/* Restitution: the error falls at every refinement, at order 2 elastic and 1 with the dashpot. */
static void restitution_converges_at_its_order(void **st) {
    (void)st;
    static csv c;
    char p[400];
    snprintf(p, sizeof p, "%s/speed_accuracy.csv", dir);
    assert_int_equal(csv_load(&c, p), 0);
    double prev[2] = {INFINITY, INFINITY};
    int orders = 0;
    for (int r = 0; r < c.n; r++) {
        if (strcmp(get(&c, r, "sweep"), "restitution")) continue;
        const int z = strcmp(get(&c, r, "variant"), "elastic") != 0;
        if (!strcmp(get(&c, r, "parameter"), "order")) {
            assert_close(num(&c, r, "value"), z ? 1.0 : 2.0, 0.1);
            orders++;
            continue;
        }
        const double e = num(&c, r, "error_restitution");
        assert_lt(e, prev[z]);
        prev[z] = e;
    }
    assert_int_equal(orders, 2);
    free(c.buf);
}

/* The stability map: the core's leapfrog on a single spring is stable up to omega dt = 1.9 and
 * unstable from 2.1; with the dashpot zeta_n = 0.5, up to 1.2 and from 1.3 (theory 1.236); in
 * the dense packing it is stable at the default step and beyond the estimate. */
static void stability_limits_where_theory_puts_them(void **st) {
    (void)st;
    static csv c;
    char p[400];
    snprintf(p, sizeof p, "%s/stability_map.csv", dir);
    assert_int_equal(csv_load(&c, p), 0);
    int checked = 0;
    for (int r = 0; r < c.n; r++) {
        const char *sys = get(&c, r, "system"), *m = get(&c, r, "method");
        const double z = num(&c, r, "zeta_n"), h = num(&c, r, "omega_dt");
        const int un = atoi(get(&c, r, "unstable"));
        if (!strcmp(sys, "spring_world") && !strcmp(m, "leapfrog")) {
            const double lim = z > 0 ? 2.0 * (sqrt(1.25) - 0.5) : 2.0;
            if (h < lim - 0.04) assert_int_equal(un, 0);
            if (h > lim + 0.04) assert_int_equal(un, 1);
            checked++;
        }
        if (!strcmp(sys, "packing") && !strcmp(m, "leapfrog") && z == 0 && h <= 1.0) {
            assert_int_equal(un, 0);
            checked++;
        }
        if (!strcmp(sys, "spring_matrix") && !strcmp(m, "euler") && z == 0) assert_int_equal(un, 1);
    }
    assert_true(checked > 20);
    free(c.buf);
    snprintf(p, sizeof p, "%s/components.csv", dir);
    assert_int_equal(csv_load(&c, p), 0);
    assert_int_equal(c.n, 8);
    for (int r = 0; r < c.n; r++) assert_true(num(&c, r, "particle_steps_per_s") > 0);
    free(c.buf);
}

int main(void) {
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(pictures_written_whole),
        cmocka_unit_test(speed_accuracy_csv_complete),
        cmocka_unit_test(step_past_the_limit_is_not_silent),
        cmocka_unit_test(loading_error_grows_with_inertial_number),
        cmocka_unit_test(restitution_converges_at_its_order),
        cmocka_unit_test(stability_limits_where_theory_puts_them),
    };
    return cmocka_run_group_tests_name("regolith chart --quick", tests, setup, teardown);
}
