/* test_render_config.c - the [render] keys (defaults, every key, every bad value names its key
 * and value) and the chart axes' nice ticks and labels. No GL needed. */
#include "test_render_util.h"

#include "chart.h"
#include "chart_axis.h"
#include "text_font.h"

#define assert_contains(hay, needle)                                                       \
    do {                                                                                   \
        if (!strstr((hay), (needle))) {                                                    \
            print_error("message \"%s\" does not contain \"%s\"\n", (hay), (needle));      \
            fail();                                                                        \
        }                                                                                  \
    } while (0)

static void test_defaults(void **state) {
    (void)state;
    render_config c;
    render_config_defaults(&c);
    assert_int_equal(c.width, 1280);
    assert_int_equal(c.height, 720);
    assert_int_equal(c.layers, RENDER_LAYER_ALL);
    assert_int_equal(c.colouring, RENDER_COLOUR_PLAIN);
    assert_close(c.rotation_range, 0.5, 0);
    assert_int_equal(c.png_level, 2);
    assert_string_equal(c.font_path, "/usr/share/fonts/truetype/dejavu/DejaVuSans.ttf");
    assert_close(c.strain_interval, 0, 0);
    assert_close(c.time_interval, 0, 0);
}

static void test_keys(void **state) {
    (void)state;
    render_config c;
    char err[512];
    render_config_defaults(&c);
    assert_int_equal(render_config_set(&c, "width", "640", err, sizeof err), 0);
    assert_int_equal(render_config_set(&c, "height", "360", err, sizeof err), 0);
    assert_int_equal(render_config_set(&c, "layers", "disks chains, walls", err, sizeof err), 0);
    assert_int_equal(render_config_set(&c, "colouring", "rotation_increment", err, sizeof err), 0);
    assert_int_equal(render_config_set(&c, "rotation_range", "0.25", err, sizeof err), 0);
    assert_int_equal(render_config_set(&c, "increment_range", "0.01", err, sizeof err), 0);
    assert_int_equal(render_config_set(&c, "png_level", "1", err, sizeof err), 0);
    assert_int_equal(render_config_set(&c, "strain_interval", "0.0005", err, sizeof err), 0);
    assert_int_equal(render_config_set(&c, "time_interval", "0.01", err, sizeof err), 0);
    assert_int_equal(render_config_set(&c, "shaders", "/opt/regolith/shaders", err, sizeof err), 0);
    assert_int_equal(render_config_set(&c, "gl_threads", "2", err, sizeof err), 0);
    assert_int_equal(render_config_set(&c, "chain_scale", "1.5", err, sizeof err), 0);
    assert_int_equal(render_config_set(&c, "nice", "0", err, sizeof err), 0);
    assert_int_equal(c.nice, 0);
    assert_int_equal(c.width, 640);
    assert_int_equal(c.height, 360);
    assert_int_equal(c.layers, RENDER_LAYER_DISKS | RENDER_LAYER_CHAINS | RENDER_LAYER_WALLS);
    assert_int_equal(c.colouring, RENDER_COLOUR_ROTATION_INCREMENT);
    assert_close(c.rotation_range, 0.25, 0);
    assert_close(c.increment_range, 0.01, 0);
    assert_int_equal(c.png_level, 1);
    assert_close(c.strain_interval, 0.0005, 0);
    assert_close(c.time_interval, 0.01, 0);
    assert_string_equal(c.shader_dir, "/opt/regolith/shaders");
    assert_int_equal(c.gl_threads, 2);
    assert_int_equal(render_config_set(&c, "colouring", "rotation", err, sizeof err), 0);
    assert_int_equal(c.colouring, RENDER_COLOUR_ROTATION);
    assert_int_equal(render_config_set(&c, "layers", "all", err, sizeof err), 0);
    assert_int_equal(c.layers, RENDER_LAYER_ALL);
    assert_int_equal(render_config_set(&c, "layers", "none", err, sizeof err), 0);
    assert_int_equal(c.layers, 0);
}

/* Each bad value: -1, and the message names the key and the value. */
static void test_bad_values(void **state) {
    (void)state;
    const char *bad[][2] = {
        {"width", "wide"},         {"width", "10"},           {"height", "9000"},
        {"layers", "disks sparkles"}, {"colouring", "rainbow"}, {"rotation_range", "-1"},
        {"increment_range", "x"},  {"png_level", "12"},       {"strain_interval", "0"},
        {"time_interval", "-2"},   {"gl_threads", "lots"},    {"chain_scale", "0"},
        {"colour_by", "rotation"}, {"nice", "20"},
    };
    for (size_t i = 0; i < sizeof bad / sizeof bad[0]; i++) {
        render_config c;
        char err[512] = "";
        render_config_defaults(&c);
        render_config before = c;
        assert_int_equal(render_config_set(&c, bad[i][0], bad[i][1], err, sizeof err), -1);
        assert_contains(err, bad[i][0]);
        assert_contains(err, bad[i][1]);
        assert_memory_equal(&c, &before, sizeof c); /* nothing changed */
    }
}

static void test_nice_ticks(void **state) {
    (void)state;
    double t[32], step;
    int n = chart_nice_ticks(0, 1, 0, 5, t, 32, &step);
    assert_int_equal(n, 6);
    assert_close(step, 0.2, 1e-12);
    assert_close(t[0], 0, 0);
    assert_close(t[5], 1, 1e-12);
    n = chart_nice_ticks(-0.3, 2.7, 0, 6, t, 32, &step);
    assert_close(step, 0.5, 1e-12);
    assert_close(t[0], 0, 1e-12); /* -0 is snapped to 0 */
    n = chart_nice_ticks(1e-5, 1e-1, 1, 6, t, 32, &step);
    assert_int_equal(n, 5);
    assert_close(t[0], 1e-5, 1e-20);
    assert_close(t[4], 0.1, 1e-15);
    n = chart_nice_ticks(2, 8, 1, 5, t, 32, &step); /* less than a decade: 2, 5 */
    assert_true(n >= 2);
    assert_close(t[0], 2, 1e-12);
    assert_close(t[1], 5, 1e-12);
    n = chart_nice_ticks(1e-12, 1e12, 1, 6, t, 32, &step); /* many decades: thinned */
    assert_true(n <= 9);
}

static void test_axis_fit_and_labels(void **state) {
    (void)state;
    chart_axis a = {0};
    double lo, hi;
    a.from_zero = 1;
    chart_axis_fit(&a, 12, 187, 5, &lo, &hi);
    assert_close(lo, 0, 0);
    assert_close(hi, 200, 1e-9);
    a.fixed = 1, a.min = 0, a.max = 10;
    chart_axis_fit(&a, 12, 187, 5, &lo, &hi);
    assert_close(hi, 10, 0);
    chart_axis la = {0};
    la.log = 1;
    chart_axis_fit(&la, 3e-5, 0.02, 5, &lo, &hi);
    assert_close(lo, 1e-5, 1e-20);
    assert_close(hi, 0.1, 1e-15);
    /* A from-zero axis ignores a residue: -0.5 Pa under a 35 kPa curve (a biaxial test's q at
     * the start) opened the axis down to -10 kPa; a real dip is kept, and so is a residue's
     * mirror image, a small positive side above a negative curve, dropped likewise. */
    chart_axis q = {0};
    q.from_zero = 1;
    chart_axis_fit(&q, -0.0005, 35, 5, &lo, &hi);
    assert_close(lo, 0, 0);
    assert_close(hi, 40, 1e-9);
    chart_axis_fit(&q, -2, 35, 5, &lo, &hi);
    assert_true(lo <= -2);
    chart_axis_fit(&q, -11.2, 0.05, 5, &lo, &hi);
    assert_close(hi, 0, 0);
    assert_true(lo <= -11.2);
    chart_axis_fit(&q, -11.2, 0.5, 5, &lo, &hi);
    assert_true(hi >= 0.5);
    char b[64];
    chart_tick_label(-0.5, 0, 0.25, b, sizeof b);
    assert_string_equal(b, "\xe2\x88\x92" "0.50");
    chart_tick_label(1e-4, 2, 0, b, sizeof b);
    assert_string_equal(b, "10^{\xe2\x88\x92" "4}");
    chart_tick_label(100, 1, 0, b, sizeof b);
    assert_string_equal(b, "100");
}

/* The glyph atlas: widths add up, UTF-8 decodes, and a full atlas is emptied between
 * pictures instead of dropping text. */
static void test_glyph_atlas(void **state) {
    (void)state;
    char err[512];
    render_config c;
    render_config_defaults(&c);
    text_font *f = text_font_open(c.font_path, err, sizeof err);
    assert_non_null(f);
    const char *s = "\xcf\x83\xe2\x82\x83";
    assert_int_equal(text_utf8_next(&s), 0x3C3);
    assert_int_equal(text_utf8_next(&s), 0x2083);
    float w1 = text_font_width(f, 16, "ab"), wa = text_font_width(f, 16, "a"),
          wb = text_font_width(f, 16, "b");
    assert_close(w1, wa + wb, 1e-6);
    int trimmed = 0;
    for (int px = 8; px < 200 && !trimmed; px += 3) {
        for (unsigned cp = 33; cp < 127; cp++) assert_non_null(text_font_glyph(f, cp, px));
        trimmed = text_font_trim(f);
    }
    assert_true(trimmed);
    assert_non_null(text_font_glyph(f, 'A', 16));
    text_font_close(f);
}

int main(void) {
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_defaults),    cmocka_unit_test(test_keys),
        cmocka_unit_test(test_bad_values),  cmocka_unit_test(test_nice_ticks),
        cmocka_unit_test(test_axis_fit_and_labels), cmocka_unit_test(test_glyph_atlas),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
