/* test_validate.c - `regolith validate` (src/app/validate_*.c) as a user runs it, from the top
 * folder: every study's --quick plan runs and writes its CSV, its chart, checks.csv, runs.csv
 * and summary.json (per card, passed <= run); run again, every run is read back from its stamp
 * and the outputs are byte-identical; a changed stamp runs its run again; --list prints one
 * --shard command per run, and shards then a gather give the same outputs; bad usage exits 2. */
#include "test_util.h"

#include <cJSON.h>

static char tmp[256];
static char out[65536];

#define run(...) test_run(out, sizeof out, __VA_ARGS__)
#define expect_in(needle) test_expect_in(out, needle)

static int setup(void **state) {
    (void)state;
    if (test_dir_make(tmp, sizeof tmp, "test_validate")) return -1;
    return access("./regolith", X_OK);
}

static int teardown(void **state) {
    (void)state;
    return test_dir_remove(tmp);
}

static char *file(const char *dir, const char *name) {
    char p[600];
    snprintf(p, sizeof p, "%s/%s", dir, name);
    return test_read_file(p, NULL);
}

/* Lines of text that contain needle. */
static int count_lines(const char *text, const char *needle) {
    int n = 0;
    for (const char *l = text; l && *l;) {
        const char *e = strchr(l, '\n');
        const size_t k = e ? (size_t)(e - l) : strlen(l);
        for (size_t i = 0; i + strlen(needle) <= k; i++)
            if (!strncmp(l + i, needle, strlen(needle))) {
                n++;
                break;
            }
        l = e ? e + 1 : NULL;
    }
    return n;
}

/* The whole quick plan, then again from the stamps. */
static void quick_and_resume(void **st) {
    (void)st;
    char dir[400];
    snprintf(dir, sizeof dir, "%s/all", tmp);
    assert_int_equal(run("./regolith validate --quick -q -o %s", dir), 0);
    char *summary = file(dir, "summary.json"), *checks = file(dir, "checks.csv"),
         *runs = file(dir, "runs.csv");
    assert_non_null(summary);
    assert_non_null(checks);
    assert_non_null(runs);
    cJSON *j = cJSON_Parse(summary);
    assert_non_null(j);
    const cJSON *studies = cJSON_GetObjectItem(j, "studies"), *s;
    assert_true(cJSON_GetArraySize(studies) >= 2);
    cJSON_ArrayForEach(s, studies) {
        const char *name = cJSON_GetObjectItem(s, "name")->valuestring;
        const int passed = cJSON_GetObjectItem(s, "passed")->valueint,
                  n = cJSON_GetObjectItem(s, "run")->valueint;
        assert_true(n > 0);          /* every study checks something */
        assert_true(passed <= n);
        /* its CSV and its chart are there */
        char f[200];
        snprintf(f, sizeof f, "%s.csv", name);
        char *csv = file(dir, f);
        assert_non_null(csv);
        free(csv);
        snprintf(f, sizeof f, "%s.png", name);
        char *png = file(dir, f);
        assert_non_null(png);
        assert_memory_equal(png + 1, "PNG", 3);
        free(png);
        /* as many lines in checks.csv as the summary counts */
        char tag[200];
        snprintf(tag, sizeof tag, ",%s,", name);
        assert_int_equal(count_lines(checks, tag), n);
    }
    assert_true(cJSON_GetArraySize(cJSON_GetObjectItem(j, "cards")) >= 1);
    cJSON_Delete(j);
    /* the quick clogging run, a 24 d outlet: the Moon's adhesion holds an arch there (Bo = 186)
     * while both adhesion-free worlds flow (their clogging width is 8-16 d) */
    char *clog = file(dir, "hopper_clog.csv");
    assert_non_null(clog);
    assert_int_equal(count_lines(clog, ",moon,"), 1);
    const char *mo = strstr(clog, ",moon,"), *me = mo ? strchr(mo, '\n') : NULL;
    assert_non_null(me);
    assert_true(!strncmp(me - 2, ",1", 2)); /* clogged */
    const char *eo = strstr(clog, ",earth,"), *ee = eo ? strchr(eo, '\n') : NULL;
    assert_non_null(ee);
    assert_true(!strncmp(ee - 2, ",0", 2)); /* flows */
    free(clog);
    assert_true(count_lines(runs, ",0,") >= 2); /* runs that ran, exit 0 */
    /* the cost: a line per study and the total, the runs' CPU-seconds above zero */
    char *cost = file(dir, "cost.csv");
    assert_non_null(cost);
    const char *total = strstr(cost, "\ntotal,,");
    assert_non_null(total);
    assert_true(atof(total + strlen("\ntotal,,")) > 0);
    free(cost);
    /* again: nothing runs, the same bytes */
    assert_int_equal(run("./regolith validate --quick -q -o %s", dir), 0);
    char *runs2 = file(dir, "runs.csv"), *checks2 = file(dir, "checks.csv"),
         *summary2 = file(dir, "summary.json");
    assert_string_equal(checks, checks2);
    assert_string_equal(summary, summary2);
    const int n_runs = count_lines(runs2, "run scenes/");
    assert_int_equal(count_lines(runs2, ",1,\"run "), n_runs); /* cached, every one */
    /* a shear box (the shear study's) is a run too: stamped and read back like the others */
    const int n_boxes = count_lines(runs2, "strength scenes/");
    assert_true(n_boxes >= 1);
    assert_int_equal(count_lines(runs2, ",1,\"strength "), n_boxes);
    /* a stamp whose command differs: that run alone runs again */
    assert_int_equal(run("f=$(ls -d %s/runs/column/*/ | head -1)validate_run.json && "
                         "sed -i 's/\"command\":[[:space:]]*\"run /\"command\": \"old /' $f && "
                         "grep -c '\"old ' $f",
                         dir),
                     0);
    assert_int_equal(run("./regolith validate --quick -q -o %s --only column", dir), 0);
    char *runs3 = file(dir, "runs.csv");
    assert_int_equal(count_lines(runs3, ",0,\"run "), 1);
    free(summary), free(checks), free(runs), free(runs2), free(checks2), free(summary2),
        free(runs3);
}

/* --list and --shard: the commands, one per run, and a gather that runs nothing. */
static void list_and_shards(void **st) {
    (void)st;
    char dir[400];
    snprintf(dir, sizeof dir, "%s/shards", tmp);
    assert_int_equal(run("./regolith validate --quick --only column --list -o %s", dir), 0);
    const int n = count_lines(out, " validate -o ");
    assert_true(n >= 2);
    char want[64];
    snprintf(want, sizeof want, "--shard 1/%d --quiet", n);
    expect_in(want);
    expect_in("--quick");
    expect_in("--only 'column'");
    /* run the listed commands one after the other, then gather */
    assert_int_equal(run("./regolith validate --quick --only column --list -o %s | sh", dir), 0);
    assert_int_equal(run("./regolith validate --quick --only column -q -o %s", dir), 0);
    char *runs = file(dir, "runs.csv");
    assert_non_null(runs);
    assert_int_equal(count_lines(runs, ",1,\"run "), n); /* all read back */
    free(runs);
}

/* make validate-laws and validate-field together name every study, so the two halves are
 * the whole (a new study left out of both would be run by neither). */
static void halves_cover_every_study(void **st) {
    (void)st;
    assert_int_equal(run("for s in $(./regolith validate --list-studies | tail -n +2 | "
                         "awk '{print $1}'); do grep -Eq \"^VALIDATE_(LAWS|FIELD) +:= +(.*,)?$s(,|$)\" "
                         "validate.mk || { echo \"study $s is in neither half\"; exit 1; }; done"),
                     0);
}

static void bad_usage(void **st) {
    (void)st;
    assert_int_equal(run("./regolith validate --only nosuch -o %s/x", tmp), 2);
    expect_in("no study 'nosuch'");
    assert_int_equal(run("./regolith validate --shard 3/2 -o %s/x", tmp), 2);
    expect_in("--shard");
    assert_int_equal(run("./regolith validate scene.scene"), 2);
    assert_int_equal(run("./regolith validate --jobs 0"), 2);
    assert_int_equal(run("./regolith validate --list-studies"), 0);
    expect_in("column");
    expect_in("hopper");
    assert_int_equal(run("./regolith validate --help"), 0);
    expect_in("--shard");
}

int main(void) {
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(halves_cover_every_study),
        cmocka_unit_test(bad_usage),
        cmocka_unit_test(quick_and_resume),
        cmocka_unit_test(list_and_shards),
    };
    return cmocka_run_group_tests(tests, setup, teardown);
}
