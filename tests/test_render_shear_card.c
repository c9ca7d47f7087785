/* test_render_shear_card.c - the shear box's gallery card as tools/gallery.sh makes it
 * (./regolith strength SCENE --frames from the top folder), at a tiny size: the frames of
 * both worlds' boxes as they shear, their plot panel (each world's curves of shear stress and
 * the lid's rise against the displacement, in the world's colour, growing with the frames), the
 * closing frames that add the fitted envelopes (tests/test_render_probes.c checks that chart's
 * drawing) and the poster that shows them, and the checks of the envelopes in the format the
 * gallery page reads; a scene without [render] refused with exit 2.
 *
 * The tiny variant (the scene's [snapshot] overrides, the quick box, a softer material and
 * stresses of 1-4 kPa, so that the step is longer and the box shears faster: some 20 s of
 * CPU; softer still, kn = 3e6, blew up against the box at these stresses) tests the card's making, not the numbers: a box of some fifty
 * grains cannot tell the Moon's cohesion from its scatter, so the verdicts are read, not
 * asserted. docs/gallery.md ("Shear box") gives the full card's numbers. */
#include "test_render_util.h"

#include <cJSON.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

static char out[65536];
#define run(...) test_run(out, sizeof out, __VA_ARGS__)

#define TINY                                                                                   \
    "--quick --no-chart -q --set bed.count=400 --set bed.settle_time=0.3 --set "               \
    "render.width=320 --set render.height=180 --set material.kn=1e7 --stress '1000 2000 4000'"

/* A PNG's width and height from its IHDR chunk (bytes 16-23, big-endian); 0 when unreadable. */
static int png_size(const char *path, int *w, int *h) {
    unsigned char b[24];
    FILE *f = fopen(path, "rb");
    if (!f) return 0;
    const size_t got = fread(b, 1, sizeof b, f);
    fclose(f);
    if (got != sizeof b || memcmp(b + 1, "PNG", 3)) return 0;
    *w = b[16] << 24 | b[17] << 16 | b[18] << 8 | b[19];
    *h = b[20] << 24 | b[21] << 16 | b[22] << 8 | b[23];
    return 1;
}

/* The pixels of a PNG within 40 levels of colour rgb (as tests/test_render_probes.c counts a
 * curve's); -1 when unreadable. */
static long count_colour(const char *path, unsigned rgb) {
    int w, h;
    unsigned char *px = trt_read_png(path, &w, &h);
    if (!px) return -1;
    const int r = (rgb >> 16) & 255, g = (rgb >> 8) & 255, b = rgb & 255;
    long n = 0;
    for (long i = 0; i < (long)w * h; i++) {
        const unsigned char *p = px + 3 * i;
        if (abs(p[0] - r) < 40 && abs(p[1] - g) < 40 && abs(p[2] - b) < 40) n++;
    }
    free(px);
    return n;
}

/* The plot panel: the panels' outlines and names are drawn in the worlds' colours (Earth blue,
 * Moon vermillion) in every frame, the same in each, so what a colour gains from the first frame
 * to a later one is its curves. At the end each world's two curves (shear stress, the lid's
 * rise) span their charts' x axis, the whole displacement; each chart's plotting area is about
 * a quarter of the frame wide (side by side under the panels, or stacked in a column beside
 * them), and a line across it colours at least a pixel per column: W/2 pixels for the two, of
 * which the test asks 0.3 W (where the two worlds' curves cross, the later covers the earlier).
 * Half way through the curves span half the axis: a gain of 0.1 W over the first frame and
 * again to the last (W/4 each without crossings), so the curves grow with the frames rather
 * than appear whole. At 320 pixels: 168 and 199 gained over the shear, 124 and 131 in its
 * first half, 44 and 68 in its second (Earth, Moon). */
static void plot_panel_drawn(const char *dir, int n_frames, int width) {
    static const unsigned colour[2] = {0x0072B2, 0xD55E00};
    static const char *const world[2] = {"Earth", "Moon"};
    char first[512], mid[512], last[512];
    snprintf(first, sizeof first, "%s/frame_00000.png", dir);
    snprintf(mid, sizeof mid, "%s/frame_%05d.png", dir, n_frames / 2);
    snprintf(last, sizeof last, "%s/frame_%05d.png", dir, n_frames - 1);
    for (int k = 0; k < 2; k++) {
        const long a = count_colour(first, colour[k]), b = count_colour(mid, colour[k]),
                   c = count_colour(last, colour[k]);
        print_message("%s's colour: %ld pixels in the first frame, %ld half way, %ld in the "
                      "last\n",
                      world[k], a, b, c);
        assert_true(a >= 0 && b >= 0 && c >= 0);
        assert_true(c - a >= 0.3 * width);
        assert_true(b - a >= 0.1 * width);
        assert_true(c - b >= 0.1 * width);
    }
}

/* Do two PNGs hold the same pixels? -1 when one is unreadable. */
static int same_pixels(const char *a, const char *b) {
    int wa, ha, wb, hb;
    unsigned char *pa = trt_read_png(a, &wa, &ha), *pb = trt_read_png(b, &wb, &hb);
    const int same = pa && pb ? wa == wb && ha == hb && !memcmp(pa, pb, (size_t)wa * ha * 3) : -1;
    free(pa);
    free(pb);
    return same;
}

/* The closing frames: two seconds at the scene's 30 fps of the last shearing frame with the
 * envelopes added (app_strength_frames.c), all the same picture, which the poster is; the
 * last shearing frame is not. */
#define CLOSING 60
static void closing_frames(const char *dir, int n) {
    char last_shear[512], path[512], poster[512];
    snprintf(last_shear, sizeof last_shear, "%s/frame_%05d.png", dir, n - CLOSING - 1);
    snprintf(poster, sizeof poster, "%s/poster.png", dir);
    assert_int_equal(same_pixels(last_shear, poster), 0);
    for (int k = n - CLOSING; k < n; k += 10) {
        snprintf(path, sizeof path, "%s/frame_%05d.png", dir, k);
        assert_int_equal(same_pixels(path, poster), 1);
    }
}

static cJSON *read_json(const char *path) {
    FILE *f = fopen(path, "rb");
    assert_non_null(f);
    static char buf[1 << 16];
    const size_t n = fread(buf, 1, sizeof buf - 1, f);
    fclose(f);
    buf[n] = 0;
    cJSON *j = cJSON_Parse(buf);
    assert_non_null(j);
    return j;
}

static void card_frames_and_checks(void **st) {
    (void)st;
    char dir[256], path[512];
    assert_int_equal(test_dir_make(dir, sizeof dir, "shear_card"), 0);
    const int rc = run("./regolith strength scenes/gallery/shear.scene --frames -o %s " TINY, dir);
    if (rc) print_message("%s\n", out);
    assert_int_equal(rc, 0);
    /* the frames: about 150 of the shear (two rows of the test's 300 per frame), both worlds in
     * each, and the closing ones */
    int w = 0, h = 0, n = 0;
    for (;; n++) {
        snprintf(path, sizeof path, "%s/frame_%05d.png", dir, n);
        if (!png_size(path, &w, &h)) break;
        assert_int_equal(w, 320);
        assert_int_equal(h, 180);
    }
    print_message("%d frames\n", n);
    assert_true(n - CLOSING >= 100 && n - CLOSING <= 200);
    plot_panel_drawn(dir, n - CLOSING, 320);
    closing_frames(dir, n);
    snprintf(path, sizeof path, "%s/poster.png", dir);
    assert_true(png_size(path, &w, &h));
    /* the checks: Earth's cohesion and friction angle, the Moon's cohesion and friction angle,
     * each a verdict on a measured value with the law's expectation and tolerance */
    snprintf(path, sizeof path, "%s/checks.json", dir);
    cJSON *j = read_json(path);
    const cJSON *arr = cJSON_GetObjectItemCaseSensitive(j, "checks"), *c;
    assert_int_equal(cJSON_GetArraySize(arr), 4);
    const char *envs[4] = {"earth", "earth", "moon", "moon"};
    int i = 0;
    cJSON_ArrayForEach(c, arr) {
        assert_string_equal(cJSON_GetObjectItemCaseSensitive(c, "env")->valuestring, envs[i]);
        assert_true(cJSON_IsNumber(cJSON_GetObjectItemCaseSensitive(c, "value")));
        assert_true(cJSON_GetObjectItemCaseSensitive(c, "tolerance")->valuedouble > 0);
        assert_true(cJSON_IsBool(cJSON_GetObjectItemCaseSensitive(c, "pass")));
        print_message("%s: %g (%s)\n", cJSON_GetObjectItemCaseSensitive(c, "name")->valuestring,
                      cJSON_GetObjectItemCaseSensitive(c, "value")->valuedouble,
                      cJSON_IsTrue(cJSON_GetObjectItemCaseSensitive(c, "pass")) ? "pass" : "fail");
        i++;
    }
    cJSON_Delete(j);
    test_dir_remove(dir);
}

/* --frames draws what [render] asks for: a scene without one is refused before any work. */
static void frames_need_render(void **st) {
    (void)st;
    char dir[256];
    assert_int_equal(test_dir_make(dir, sizeof dir, "shear_card_norender"), 0);
    const char *scene = test_dir_file(dir, "bed.scene",
                                      "[scene]\nname = b\ntype = free\n[bed]\nregion = 0 0 0.1 "
                                      "0.1\nradius_min = 1e-3\nradius_max = 2e-3\ncount = 50\n"
                                      "[run]\nduration = 0.1\n");
    assert_int_equal(run("./regolith strength %s --frames -o %s/out", scene, dir), 2);
    assert_non_null(strstr(out, "[render]"));
    test_dir_remove(dir);
}

int main(void) {
    const struct CMUnitTest tests[] = {cmocka_unit_test(frames_need_render),
                                       cmocka_unit_test(card_frames_and_checks)};
    return cmocka_run_group_tests(tests, NULL, NULL);
}
