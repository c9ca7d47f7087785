/* test_render_caption.c - [render] title and caption: parsed and refused by the renderer's
 * config, drawn under the title band, and absent from a frame that gives none. */
#include "test_render_util.h"

#include "render_demo.h"

static void keys_parse_and_refuse(void **st) {
    (void)st;
    render_config c;
    render_config_defaults(&c);
    char err[512] = "";
    assert_string_equal(c.title, "");
    assert_string_equal(c.caption, "");
    assert_int_equal(
        render_config_set(&c, "title", "Trench wall: Earth beside Moon", err, sizeof err), 0);
    assert_int_equal(render_config_set(&c, "caption", "the lunar wall stands", err, sizeof err), 0);
    assert_string_equal(c.title, "Trench wall: Earth beside Moon");
    assert_string_equal(c.caption, "the lunar wall stands");
    assert_int_equal(render_config_set(&c, "caption", "", err, sizeof err), -1);
    assert_non_null(strstr(err, "caption: give 1 to 255 characters"));
    char long_title[200];
    memset(long_title, 'x', sizeof long_title - 1);
    long_title[sizeof long_title - 1] = 0;
    assert_int_equal(render_config_set(&c, "title", long_title, err, sizeof err), -1);
    assert_non_null(strstr(err, "title: give 1 to 159 characters"));
    assert_int_equal(render_config_set(&c, "captoin", "x", err, sizeof err), -1);
    assert_non_null(strstr(err, "title caption"));
}

/* Rows of the picture that hold any ink (not white) between y0 and y1. */
static int inked_rows(render_ctx *ctx, int w, int y0, int y1) {
    int stride;
    const unsigned char *px = render_pixels(ctx, &stride);
    int rows = 0;
    for (int y = y0; y < y1; y++) {
        int ink = 0;
        for (int x = 0; x < 3 * w && !ink; x++) ink = px[(size_t)y * stride + x] < 200;
        rows += ink;
    }
    return rows;
}

static void caption_is_drawn_only_when_given(void **st) {
    (void)st;
    const int W = 640, H = 360;
    render_config c;
    trt_config(&c, W, H);
    char err[512];
    snap_frame *f = snap_frame_create();
    assert_non_null(f);
    assert_int_equal(render_demo_frame(f, RENDER_DEMO_BIAXIAL, 200, 0.3), 0);
    render_ctx *plain = render_create(&c, err, sizeof err);
    assert_non_null(plain);
    assert_int_equal(render_frame(plain, f, err, sizeof err), 0);
    int stride;
    const size_t n = (size_t)H * (size_t)(3 * W);
    unsigned char *before = malloc(n);
    assert_non_null(before);
    memcpy(before, render_pixels(plain, &stride), n);
    render_destroy(plain);
    assert_int_equal(
        render_config_set(&c, "caption", "a caption line under the title", err, sizeof err), 0);
    render_ctx *cap = render_create(&c, err, sizeof err);
    assert_non_null(cap);
    assert_int_equal(render_frame(cap, f, err, sizeof err), 0);
    /* the caption adds ink between the title and the panels, and pushes the panels down */
    assert_true(memcmp(before, render_pixels(cap, &stride), n) != 0);
    const int title_band = H / 8;
    assert_true(inked_rows(cap, W, 0, title_band) > 0);
    render_destroy(cap);
    free(before);
    snap_frame_destroy(f);
}

int main(void) {
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(keys_parse_and_refuse),
        cmocka_unit_test(caption_is_drawn_only_when_given),
    };
    return cmocka_run_group_tests_name("render title and caption", tests, NULL, NULL);
}
