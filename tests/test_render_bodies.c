/* test_render_bodies.c - rigid bodies in frames (src/render/render_frame.c, draw_bodies):
 * a disk body filled, a closed outline filled, an open polyline stroked, in the bodies'
 * colour; nothing of them in a frame without bodies. Pixels of the body colour are counted
 * (interiors are flat: within 3 levels), and the counts compared with the shapes' areas at
 * the frame's own scale, measured from the disk. */
#include "test_render_util.h"

#include <math.h>

static const unsigned char BODY_RGB[3] = {0x56, 0x60, 0x6B};

static long body_pixels(render_ctx *ctx, int w, int h) {
    int stride;
    const unsigned char *px = render_pixels(ctx, &stride);
    long n = 0;
    for (int y = 0; y < h; y++)
        for (int x = 0; x < w; x++) {
            const unsigned char *p = px + (size_t)y * stride + 3 * x;
            if (abs(p[0] - BODY_RGB[0]) <= 3 && abs(p[1] - BODY_RGB[1]) <= 3 &&
                abs(p[2] - BODY_RGB[2]) <= 3)
                n++;
        }
    return n;
}

/* One panel, view [0, 1] x [0, 1], a few grains, and the bodies selected by mask: 1 a disk
 * of radius 0.1, 2 a closed square of side 0.2, 4 an open polyline 0.6 long. */
static void fill(snap_frame *f, int mask) {
    f->n_panels = 1;
    f->has_plot = 0;
    snap_panel *p = &f->panel[0];
    assert_int_equal(snap_panel_reserve(p, 4, 0, 1), 0);
    p->n_disks = 4;
    for (int i = 0; i < 4; i++) p->disks[i] = (snap_disk){0.2f + 0.2f * i, 0.9f, 0.02f, 0, 0};
    p->n_chains = 0;
    p->n_walls = 0;
    p->view_xmin = 0, p->view_ymin = 0, p->view_xmax = 1, p->view_ymax = 1;
    p->n_bodies = 0;
    if (mask & 1)
        p->bodies[p->n_bodies++] = (snap_rbody){.shape = 0, .x = 0.3f, .y = 0.5f, .r = 0.1f};
    if (mask & 2) {
        snap_rbody b = {.shape = 1, .n_pts = 4, .closed = 1};
        const float xs[4] = {0.6f, 0.8f, 0.8f, 0.6f}, ys[4] = {0.4f, 0.4f, 0.6f, 0.6f};
        memcpy(b.px, xs, sizeof xs);
        memcpy(b.py, ys, sizeof ys);
        p->bodies[p->n_bodies++] = b;
    }
    if (mask & 4) {
        snap_rbody b = {.shape = 1, .n_pts = 3, .closed = 0};
        const float xs[3] = {0.2f, 0.5f, 0.8f}, ys[3] = {0.15f, 0.15f, 0.15f};
        memcpy(b.px, xs, sizeof xs);
        memcpy(b.py, ys, sizeof ys);
        p->bodies[p->n_bodies++] = b;
    }
}

static long draw(render_ctx *ctx, snap_frame *f, int mask, int w, int h) {
    char err[512];
    fill(f, mask);
    if (render_frame(ctx, f, err, sizeof err)) {
        print_error("render_frame: %s\n", err);
        fail();
    }
    return body_pixels(ctx, w, h);
}

static void bodies_drawn(void **state) {
    (void)state;
    const int W = 480, H = 360;
    render_config cfg;
    char err[512];
    trt_config(&cfg, W, H);
    assert_int_equal(render_config_set(&cfg, "layers", "disks walls", err, sizeof err), 0);
    render_ctx *ctx = render_create(&cfg, err, sizeof err);
    assert_non_null(ctx);
    snap_frame *f = snap_frame_create();
    assert_non_null(f);
    const long none = draw(ctx, f, 0, W, H), disk = draw(ctx, f, 1, W, H),
               square = draw(ctx, f, 2, W, H), line = draw(ctx, f, 4, W, H),
               all = draw(ctx, f, 7, W, H);
    assert_int_equal(none, 0);
    assert_true(disk > 100);
    /* the disk's interior is pi (0.1 s)^2 pixels (less its rim): the square's (0.2 s)^2 is
     * 4 / pi of it, filled, within 15 % (the rims and the edges' antialiasing) */
    assert_rel((double)square / disk, 4.0 / M_PI, 0.15);
    /* an open polyline is a stroke: some pixels, far fewer than the filled square */
    assert_true(line > 0);
    assert_lt(line, 0.5 * square);
    /* drawn together they do not overlap: the sum within the edges' antialiasing */
    assert_rel((double)all, (double)(disk + square + line), 0.02);
    snap_frame_destroy(f);
    render_destroy(ctx);
}

int main(void) {
    const struct CMUnitTest tests[] = {cmocka_unit_test(bodies_drawn)};
    return cmocka_run_group_tests(tests, NULL, NULL);
}
