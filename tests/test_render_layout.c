/* test_render_layout.c - [render] view and panels: parsed and refused by the renderer's config,
 * and panels = stacked drawing the second environment under the first instead of beside it. */
#include "render_demo.h"
#include "test_render_util.h"

#define W 640
#define H 360

static void keys_parse_and_refuse(void **st) {
    (void)st;
    render_config c;
    char err[512];
    render_config_defaults(&c);
    assert_int_equal(c.stacked, 0);
    assert_true(!(c.view[2] > c.view[0])); /* not set: the caller fits the scene */
    assert_int_equal(render_config_set(&c, "view", "-0.4 -0.005  0.4 0.255", err, sizeof err), 0);
    assert_close(c.view[0], -0.4, 0);
    assert_close(c.view[1], -0.005, 0);
    assert_close(c.view[2], 0.4, 0);
    assert_close(c.view[3], 0.255, 0);
    assert_int_equal(render_config_set(&c, "panels", "stacked", err, sizeof err), 0);
    assert_int_equal(c.stacked, 1);
    assert_int_equal(render_config_set(&c, "panels", "side", err, sizeof err), 0);
    assert_int_equal(c.stacked, 0);
    const char *bad[][2] = {
        {"view", "0 0 1"},     {"view", "0 0 1 1 2"}, {"view", "1 0 0 1"}, {"view", "0 1 1 1"},
        {"view", "0 0 1 inf"}, {"view", "a b c d"},   {"panels", "rows"},  {"panels", ""},
    };
    for (size_t i = 0; i < sizeof bad / sizeof bad[0]; i++) {
        render_config b;
        render_config_defaults(&b);
        render_config before = b;
        err[0] = 0;
        assert_int_equal(render_config_set(&b, bad[i][0], bad[i][1], err, sizeof err), -1);
        assert_non_null(strstr(err, bad[i][0]));
        assert_memory_equal(&b, &before, sizeof b); /* nothing changed */
    }
}

/* The mean x and y of the pixels within 40 levels of rgb. */
static void centroid(render_ctx *ctx, unsigned rgb, double *mx, double *my) {
    int stride;
    const unsigned char *px = render_pixels(ctx, &stride);
    const int r = (rgb >> 16) & 255, g = (rgb >> 8) & 255, b = rgb & 255;
    double sx = 0, sy = 0;
    long n = 0;
    for (int y = 0; y < H; y++)
        for (int x = 0; x < W; x++) {
            const unsigned char *p = px + (size_t)y * stride + 3 * (size_t)x;
            if (abs(p[0] - r) < 40 && abs(p[1] - g) < 40 && abs(p[2] - b) < 40)
                sx += x, sy += y, n++;
        }
    assert_true(n > 100);
    *mx = sx / n;
    *my = sy / n;
}

/* Earth (blue outline and label) and Moon (vermillion): side by side the Moon's pixels lie to
 * the right of the Earth's at the same height; stacked, below them at the same x. */
static void stacked_puts_the_moon_below(void **st) {
    (void)st;
    char err[512];
    snap_frame *f = snap_frame_create();
    assert_non_null(f);
    assert_int_equal(render_demo_frame(f, RENDER_DEMO_SIDE_BY_SIDE, 120, 0.5), 0);
    f->has_plot = 0;
    for (int i = 0; i < f->n_panels; i++) f->panel[i].sigma3 = 0;
    snprintf(f->panel[0].env_name, sizeof f->panel[0].env_name, "Earth");
    snprintf(f->panel[1].env_name, sizeof f->panel[1].env_name, "Moon");
    double ex[2], ey[2], mx[2], my[2];
    for (int stack = 0; stack < 2; stack++) {
        render_config c;
        trt_config(&c, W, H);
        c.layers = RENDER_LAYER_DISKS | RENDER_LAYER_WALLS | RENDER_LAYER_LABELS;
        assert_int_equal(
            render_config_set(&c, "panels", stack ? "stacked" : "side", err, sizeof err), 0);
        render_ctx *ctx = render_create(&c, err, sizeof err);
        assert_non_null(ctx);
        assert_int_equal(render_frame(ctx, f, err, sizeof err), 0);
        centroid(ctx, 0x0072B2, &ex[stack], &ey[stack]);
        centroid(ctx, 0xD55E00, &mx[stack], &my[stack]);
        render_destroy(ctx);
    }
    assert_true(mx[0] > ex[0] + W / 4.0);
    assert_true(fabs(my[0] - ey[0]) < H / 10.0);
    assert_true(my[1] > ey[1] + H / 5.0);
    assert_true(fabs(mx[1] - ex[1]) < W / 10.0);
    snap_frame_destroy(f);
}

int main(void) {
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(keys_parse_and_refuse),
        cmocka_unit_test(stacked_puts_the_moon_below),
    };
    return cmocka_run_group_tests_name("render view and panels", tests, NULL, NULL);
}
