/* test_gallery.c - a free scene's probes, checks, poster and movie, and a biaxial scene's
 * checks, as a user runs them (./regolith from the top folder), and the gallery page built
 * from them. */
#include "test_util.h"

#include <stdarg.h>
#include <stdlib.h>
#include <string.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cJSON.h>

static char tmp[256];
static char out[65536];

#define run(...) test_run(out, sizeof out, __VA_ARGS__)

static void expect_in(const char *hay, const char *needle) {
    if (!hay || !strstr(hay, needle)) {
        print_error("'%s' not found in:\n%s\n", needle, hay ? hay : "(no file)");
        fail();
    }
}

/* The slope grain (scenes/free/slope) with probes: it rolls down and along the flat, so its
 * front moves to +x and its height falls; two checks: the highest top is the start, y + r = 29.4656 + 3 mm, and one that cannot hold. */
static const char scene_text[] =
    "# A grain rolls down a slope and along the flat.\n"
    "# (the gallery page's caption is this first paragraph)\n"
    "#\n"
    "# Not part of the caption.\n"
    "[scene]\nname = probed\ntype = free\n"
    "[environment]\npreset = custom\ngravity = 0 -1.62\nvdw = off\n"
    "[material]\ndensity = 3100\nkn = 1e6\nmu = 0.6\nbeta = 0.6\nzeta_n = 0.3\nlocal_damping = 0\n"
    "[particles]\nfile = %s/scenes/free/slope.csv\n"
    "[wall]\nfrom = 0 0.02886751\nto = 0.05 0\nmu = 0.6\n"
    "[wall]\nfrom = 0.05 0\nto = 0.12 0\nmu = 0.6\n"
    "[probe]\nname = front\ntype = front\naxis = x\n"
    "[probe]\nname = top\ntype = height\nrange = -1 1\n"
    "[check]\nname = it starts highest\nprobe = top\nstat = max\nexpect = 0.0324656\ntolerance = "
    "1e-6\n"
    "[check]\nname = impossible\nprobe = front\nexpect = 10\ntolerance = 0.001\nformula = 5 + 5\n"
    "[run]\nduration = 0.1\noutput_every = 2000\n"
    "[render]\nwidth = 320\nheight = 180\ntime_interval = 0.01\n";

static void write_scene(const char *path) {
    char cwd[1024];
    assert_non_null(getcwd(cwd, sizeof cwd));
    FILE *f = fopen(path, "w");
    assert_non_null(f);
    fprintf(f, scene_text, cwd);
    fclose(f);
}

static int setup(void **state) {
    (void)state;
    snprintf(tmp, sizeof tmp, "/tmp/regolith_gallery_XXXXXX");
    return mkdtemp(tmp) ? 0 : -1;
}

static int teardown(void **state) {
    (void)state;
    char cmd[400];
    snprintf(cmd, sizeof cmd, "rm -rf '%s'", tmp);
    return system(cmd) == 0 ? 0 : -1;
}

/* probes.csv, checks.json and the poster; --movie without ffmpeg is skipped with a message
 * and the run still succeeds. */
static void probes_checks_poster_no_ffmpeg(void **st) {
    (void)st;
    char scn[400], p[600];
    snprintf(scn, sizeof scn, "%s/probed.scene", tmp);
    write_scene(scn);
    assert_int_equal(
        run("REGOLITH_FFMPEG=/nonexistent/ffmpeg ./regolith run %s -o %s/probed --movie", scn, tmp),
        0);
    expect_in(out, "movie: skipped: no ffmpeg");
    expect_in(out, "checks: 1 of 2 pass");
    snprintf(p, sizeof p, "%s/probed/probes.csv", tmp);
    char *csv = test_read_file(p, NULL);
    expect_in(csv, "time,environment,front,top\n0,custom,");
    /* one row per frame interval: 0, 0.01, ..., 0.1 */
    int rows = 0;
    for (char *c = csv; c && *c; c++) rows += *c == '\n';
    assert_int_equal(rows, 1 + 11);
    free(csv);
    snprintf(p, sizeof p, "%s/probed/checks.json", tmp);
    char *js = test_read_file(p, NULL);
    expect_in(js, "\"name\":\t\"it starts highest\"");
    expect_in(js, "\"failed\":\t1");
    free(js);
    snprintf(p, sizeof p, "%s/probed/poster.png", tmp);
    assert_int_equal(access(p, R_OK), 0);
    snprintf(p, sizeof p, "%s/probed/movie.mp4", tmp);
    assert_int_equal(access(p, F_OK), -1);
}

/* The same scene twice: byte-identical probes.csv and checks.json (the project's rule for CSVs). */
static void probes_deterministic(void **st) {
    (void)st;
    char scn[400];
    snprintf(scn, sizeof scn, "%s/probed.scene", tmp);
    assert_int_equal(run("./regolith run %s -o %s/again --quiet", scn, tmp), 0);
    assert_int_equal(run("cmp %s/probed/probes.csv %s/again/probes.csv && cmp "
                         "%s/probed/checks.json %s/again/checks.json",
                         tmp, tmp, tmp, tmp),
                     0);
}

/* With ffmpeg on the machine the same run writes movie.mp4 (skipped where there is none). */
static void movie_with_ffmpeg(void **st) {
    (void)st;
    if (run("command -v ffmpeg") != 0) {
        fprintf(stderr, "(no ffmpeg on this machine: the movie is not tested here)\n");
        skip();
    }
    char scn[400], p[600];
    snprintf(scn, sizeof scn, "%s/probed.scene", tmp);
    assert_int_equal(run("./regolith run %s -o %s/probed --movie --quiet", scn, tmp), 0);
    snprintf(p, sizeof p, "%s/probed/movie.mp4", tmp);
    size_t n = 0;
    char *mp4 = test_read_file(p, &n);
    assert_non_null(mp4);
    assert_true(n > 1000);
    assert_memory_equal(mp4 + 4, "ftyp", 4); /* an MP4 starts with its ftyp box */
    free(mp4);
}

/* The page: the poster (or clip), the caption from the scene's opening comment, each check's
 * value against its expectation, and the verdicts. */
static void gallery_index(void **st) {
    (void)st;
    char scn[400], p[600];
    snprintf(scn, sizeof scn, "%s/probed.scene", tmp);
    assert_int_equal(run("./regolith gallery -o %s %s", tmp, scn), 0);
    expect_in(out, "gallery: wrote");
    snprintf(p, sizeof p, "%s/index.html", tmp);
    char *h = test_read_file(p, NULL);
    expect_in(h, "<h2>probed</h2>");
    expect_in(h, "probed/poster.png");
    expect_in(h, "A grain rolls down a slope and along the flat. (the gallery page&#39;s caption");
    expect_in(h, "it starts highest");
    expect_in(h, "&#10003; pass");
    expect_in(h, "&#10007; fail");
    expect_in(h, "<td class=\"formula\">5 + 5</td>");
    expect_in(h, "Checks against the physics: 1 of 2 pass");
    expect_in(
        h, "it starts highest<br><span class=\"stat\">highest</span>"); /* stat = max, in words */
    assert_null(strstr(h, "Not part of the caption"));
    free(h);
    /* a scene that has not run is named */
    char scn2[400];
    snprintf(scn2, sizeof scn2, "%s/notrun.scene", tmp);
    write_scene(scn2);
    assert_int_equal(run("./regolith gallery -o %s %s %s", tmp, scn, scn2), 1);
    expect_in(out, "notrun/poster.png is missing");
}

/* A biaxial scene's card: the measured strength from summary.json, and with checks.json (a
 * biaxial [check], bx_check.h) the verdicts counted and each check's value against the value
 * expected, in kPa, with the law it comes from. Without checks.json the strength alone. */
static void gallery_biaxial_card(void **st) {
    (void)st;
    assert_int_equal(
        run("mkdir -p %s/bx && printf x > %s/bx/poster.png && printf '%%s' '{\"tests\": "
            "[{\"environment\": \"moon\", \"sigma3\": 5000, \"peak_q\": 31270, "
            "\"peak_phi_deg\": 49.2, \"residual_phi_deg\": 37.21}]}' > %s/bx/summary.json && "
            "printf '[scene]\\nname = bx\\n' > %s/bx.scene",
            tmp, tmp, tmp, tmp),
        0);
    assert_int_equal(run("./regolith gallery -o %s %s/bx.scene", tmp, tmp), 0);
    char p[600];
    snprintf(p, sizeof p, "%s/index.html", tmp);
    char *h = test_read_file(p, NULL);
    expect_in(
        h, "<td>biaxial test</td><td><span class=\"moon\">Moon</span></td><td>5</td><td>31.3</td>"
           "<td>49.2</td><td>37.2</td>");
    assert_null(strstr(h, "Checks against the physics"));
    free(h);
    assert_int_equal(
        run("printf '%%s' '{\"checks\": [{\"name\": \"Moon peak\", \"quantity\": \"peak_q\", "
            "\"env\": \"moon\", \"sigma3\": 5000, \"value\": 31270, \"expect\": 30412.6, "
            "\"tolerance\": 1920.1, \"formula\": \"q = 2 (c cos phi + s3 sin phi) / (1 - sin "
            "phi)\", "
            "\"unit\": \"Pa\", \"pass\": true}, {\"name\": \"Moon less Earth\", \"env\": "
            "\"difference\", \"sigma3\": 5000, \"value\": 9000, \"expect\": 5042, \"tolerance\": "
            "994, \"formula\": \"\", \"unit\": \"Pa\", \"pass\": false}]}' > %s/bx/checks.json",
            tmp),
        0);
    assert_int_equal(run("./regolith gallery -o %s %s/bx.scene", tmp, tmp), 0);
    h = test_read_file(p, NULL);
    expect_in(h, "<td>31.3</td>"); /* the strength table stays */
    expect_in(h, "Checks against the physics: 1 of 2 pass");
    expect_in(h, "<tr class=\"pass\"><td>Moon peak</td><td><span class=\"moon\">Moon</span>, "
                 "&sigma;<sub>3</sub> = "
                 "5 kPa</td><td>31.3&nbsp;kPa</td><td>30.4&nbsp;kPa &plusmn; 1.92&nbsp;kPa</td>"
                 "<td class=\"formula\">q = 2 (c cos phi + s3 sin phi) / (1 - sin "
                 "phi)</td><td>&#10003; pass</td></tr>");
    expect_in(h, "<tr class=\"fail\"><td>Moon less Earth</td><td>Moon &minus; Earth, "
                 "&sigma;<sub>3</sub> = 5 kPa</td>"
                 "<td>9.00&nbsp;kPa</td><td>5.04&nbsp;kPa &plusmn; 0.994&nbsp;kPa</td>");
    free(h);
}

/* A biaxial scene's checks as a user runs them: the demo at 200 disks to 0.2 % strain, with one
 * more check given as an envelope, writes checks.json with one entry per check (a single
 * sigma3): the demo's three as its scene gives them (Earth, Moon, their difference), and the
 * envelope's expected peak the Mohr-Coulomb circle q = 2 (c cos phi + sigma3 sin phi) /
 * (1 - sin phi) at phi = 45.83 deg, c = 1023 Pa, sigma3 = 5 kPa; each measured value the one
 * summary.json reports; the run says how many pass, twice the same bits. */
static void biaxial_checks_run(void **st) {
    (void)st;
    const char *args =
        "--quiet --no-render --set sample.particles=200 --set sample.void_ratio=0.26 "
        "--set biaxial.max_axial_strain=0.002 --set biaxial.strain_rate=3";
    assert_int_equal(run("cp scenes/earth_vs_moon.scene %s/bx4.scene && printf '[check]\\nname = "
                         "envelope\\nquantity = peak_q\\nenv = moon\\nfriction_angle = 45.83 1.0\\n"
                         "cohesion = 1023 200\\n' >> %s/bx4.scene",
                         tmp, tmp),
                     0);
    assert_int_equal(run("./regolith run %s/bx4.scene -o %s/bxrun %s", tmp, tmp, args), 0);
    char p[600];
    snprintf(p, sizeof p, "%s/bxrun/checks.json", tmp);
    char *js = test_read_file(p, NULL);
    snprintf(p, sizeof p, "%s/bxrun/summary.json", tmp);
    char *sj = test_read_file(p, NULL);
    assert_non_null(js);
    assert_non_null(sj);
    cJSON *c = cJSON_Parse(js), *s = cJSON_Parse(sj);
    free(js);
    free(sj);
    const cJSON *arr = cJSON_GetObjectItemCaseSensitive(c, "checks"),
                *tests = cJSON_GetObjectItemCaseSensitive(s, "tests");
    assert_int_equal(cJSON_GetArraySize(arr), 4);
    const double phi = 45.83 * M_PI / 180.0, coh = 1023, s3 = 5000;
    const double q_mc = 2 * (coh * cos(phi) + s3 * sin(phi)) / (1 - sin(phi));
    const cJSON *env = cJSON_GetArrayItem(arr, 3), *moon = cJSON_GetArrayItem(arr, 1);
    assert_string_equal(cJSON_GetObjectItemCaseSensitive(env, "env")->valuestring, "moon");
    assert_close(cJSON_GetObjectItemCaseSensitive(env, "expect")->valuedouble, q_mc, 1e-6 * q_mc);
    assert_close(cJSON_GetObjectItemCaseSensitive(env, "sigma3")->valuedouble, s3, 0);
    assert_string_equal(cJSON_GetObjectItemCaseSensitive(moon, "env")->valuestring, "moon");
    assert_string_equal(cJSON_GetObjectItemCaseSensitive(cJSON_GetArrayItem(arr, 0), "env")->valuestring,
                        "earth");
    /* the values are summary.json's peaks: Moon, Earth, and their difference */
    double peak[2] = {0, 0}; /* earth, moon */
    const cJSON *t;
    cJSON_ArrayForEach(t, tests) {
        const int m =
            !strcmp(cJSON_GetObjectItemCaseSensitive(t, "environment")->valuestring, "moon");
        peak[m] = cJSON_GetObjectItemCaseSensitive(t, "peak_q")->valuedouble;
    }
    assert_close(cJSON_GetObjectItemCaseSensitive(moon, "value")->valuedouble, peak[1],
                 1e-9 * peak[1]);
    assert_close(cJSON_GetObjectItemCaseSensitive(cJSON_GetArrayItem(arr, 0), "value")->valuedouble,
                 peak[0], 1e-9 * peak[0]);
    assert_close(cJSON_GetObjectItemCaseSensitive(env, "value")->valuedouble, peak[1],
                 1e-9 * peak[1]);
    assert_close(cJSON_GetObjectItemCaseSensitive(cJSON_GetArrayItem(arr, 2), "value")->valuedouble,
                 peak[1] - peak[0], 1e-9 * peak[1]);
    cJSON_Delete(c);
    cJSON_Delete(s);
    assert_int_equal(
        run("./regolith run %s/bx4.scene -o %s/bxrun2 %s && cmp %s/bxrun/checks.json "
            "%s/bxrun2/checks.json",
            tmp, tmp, args, tmp, tmp),
        0);
    assert_int_equal(run("./regolith run scenes/earth_vs_moon.scene -o %s/bxrun3 --no-render --set "
                         "sample.particles=200 --set sample.void_ratio=0.26 --set "
                         "biaxial.max_axial_strain=0.002 "
                         "--set biaxial.strain_rate=3",
                         tmp),
                     0);
    expect_in(out, "checks: ");
    expect_in(out, " of 3 pass"); /* the demo's own three */
    /* a scene without checks run into the same folder leaves no earlier verdicts behind */
    assert_int_equal(
        run("./regolith run scenes/moon.scene -o %s/bxrun2 %s --set biaxial.confining=5000", tmp,
            args),
        0);
    snprintf(p, sizeof p, "%s/bxrun2/checks.json", tmp);
    assert_int_equal(access(p, F_OK), -1);
    /* regolith check says what each check expects before the run: the same circle */
    assert_int_equal(run("./regolith check %s/bx4.scene", tmp), 0);
    char line[200];
    snprintf(line, sizeof line, "check 4         moon, peak q at sigma3 = 5000 Pa: expect %.4g +- ",
             q_mc / 1e3);
    expect_in(out, line);
}

int main(void) {
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(probes_checks_poster_no_ffmpeg),
        cmocka_unit_test(probes_deterministic),
        cmocka_unit_test(movie_with_ffmpeg),
        cmocka_unit_test(gallery_index),
        cmocka_unit_test(gallery_biaxial_card),
        cmocka_unit_test(biaxial_checks_run),
    };
    return cmocka_run_group_tests(tests, setup, teardown);
}
