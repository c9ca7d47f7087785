/* test_render_snapshot.c - image snapshots of the renderer, one per layer, side by side, a
 * free scene, increment colouring, a chart and a grid of charts, compared with
 * tests/golden/NAME.png: every channel within 3 levels and at most 0.5 % of the pixels
 * different at all (llvmpipe is bit-identical on one machine but differs by a level or two
 * between CPUs with other vector units). Also: the same frame drawn twice is byte-identical.
 *
 * REGOLITH_UPDATE_GOLDEN=1 (what `make snapshots` sets) rewrites the goldens that changed
 * and prints what changed instead of failing. REGOLITH_GOLDEN_DIR overrides tests/golden.
 * A failing comparison writes the picture it got to build/tests/NAME.actual.png.
 */
#include "test_render_util.h"

#include "chart.h"
#include "png_write.h"
#include "render_demo.h"

#define SW 400
#define SH 240
#define MAX_DIFF 3
#define MAX_SHARE 0.005

typedef struct {
    render_ctx *ctx;
    render_config cfg;
    snap_frame *f;
} fixture;

static int setup(void **state) {
    static fixture fx;
    char err[512];
    trt_config(&fx.cfg, SW, SH);
    fx.ctx = render_create(&fx.cfg, err, sizeof err);
    if (!fx.ctx) {
        fprintf(stderr, "render_create: %s\n", err);
        return -1;
    }
    fx.f = snap_frame_create();
    *state = &fx;
    return fx.f ? 0 : -1;
}

static int teardown(void **state) {
    fixture *fx = *state;
    snap_frame_destroy(fx->f);
    render_destroy(fx->ctx);
    return 0;
}

static const char *golden_dir(void) {
    const char *d = getenv("REGOLITH_GOLDEN_DIR");
    return d && *d ? d : "tests/golden";
}

static int updating(void) {
    const char *u = getenv("REGOLITH_UPDATE_GOLDEN");
    return u && *u && strcmp(u, "0");
}

/* Compares the context's current picture with golden NAME (or rewrites it when updating). */
static void check_golden(render_ctx *ctx, const char *name) {
    int w, h, stride, gw = 0, gh = 0;
    render_size(ctx, &w, &h);
    const unsigned char *px = render_pixels(ctx, &stride);
    assert_non_null(px);
    char path[512], err[512];
    snprintf(path, sizeof path, "%s/%s.png", golden_dir(), name);
    unsigned char *g = trt_read_png(path, &gw, &gh);
    if (updating()) {
        if (g && gw == w && gh == h) {
            trt_diff d = trt_compare(px, g, w, h, stride);
            if (d.max_diff == 0) {
                printf("snapshot %-22s unchanged\n", name);
            } else {
                printf("snapshot %-22s changed: max channel diff %d, %.3f %% of pixels differ\n",
                       name, d.max_diff, 100.0 * d.share_diff);
                assert_int_equal(png_write_rgb_atomic(path, px, w, h, stride, 9, err, sizeof err),
                                 0);
            }
        } else {
            printf("snapshot %-22s %s (%dx%d)\n", name, g ? "new size" : "new", w, h);
            assert_int_equal(png_write_rgb_atomic(path, px, w, h, stride, 9, err, sizeof err), 0);
        }
        free(g);
        return;
    }
    if (!g) {
        print_error("golden image %s is missing: run `make snapshots` (and review the PNGs)\n",
                    path);
        fail();
    }
    if (gw != w || gh != h) {
        free(g);
        print_error("golden %s is %dx%d, picture is %dx%d: run `make snapshots`\n", path, gw, gh,
                    w, h);
        fail();
    }
    trt_diff d = trt_compare(px, g, w, h, stride);
    free(g);
    if (d.max_diff > MAX_DIFF || d.share_diff > MAX_SHARE) {
        char out[512];
        snprintf(out, sizeof out, "build/tests/%s.actual.png", name);
        png_write_rgb_atomic(out, px, w, h, stride, 2, err, sizeof err);
        print_error("%s: max channel diff %d (allowed %d), %.3f %% of pixels differ (allowed "
                    "%.2f %%); got %s. If the change is intended, run `make snapshots`.\n",
                    name, d.max_diff, MAX_DIFF, 100.0 * d.share_diff, 100.0 * MAX_SHARE, out);
        fail();
    }
}

static void snap_frame_case(fixture *fx, const char *name, render_demo_kind kind, int n,
                            const char *layers, const char *colouring) {
    char err[512];
    render_config cfg = fx->cfg;
    assert_int_equal(render_config_set(&cfg, "layers", layers, err, sizeof err), 0);
    assert_int_equal(render_config_set(&cfg, "colouring", colouring, err, sizeof err), 0);
    assert_int_equal(render_reconfigure(fx->ctx, &cfg, err, sizeof err), 0);
    assert_int_equal(render_demo_frame(fx->f, kind, n, 0.6), 0);
    if (render_frame(fx->ctx, fx->f, err, sizeof err)) {
        print_error("render_frame: %s\n", err);
        fail();
    }
    check_golden(fx->ctx, name);
}

static void test_layer_disks(void **state) {
    snap_frame_case(*state, "layer_disks", RENDER_DEMO_BIAXIAL, 60, "disks", "plain");
}
static void test_layer_chains(void **state) {
    snap_frame_case(*state, "layer_chains", RENDER_DEMO_SIDE_BY_SIDE, 120, "chains", "plain");
}
static void test_layer_rotation(void **state) {
    snap_frame_case(*state, "layer_rotation", RENDER_DEMO_BIAXIAL, 60, "disks rotation colorbar",
                    "rotation");
}
static void test_layer_increment(void **state) {
    snap_frame_case(*state, "layer_increment", RENDER_DEMO_BIAXIAL, 60, "disks colorbar",
                    "rotation_increment");
}
static void test_layer_walls(void **state) {
    snap_frame_case(*state, "layer_walls", RENDER_DEMO_BIAXIAL, 60, "walls", "plain");
}
static void test_layer_labels(void **state) {
    snap_frame_case(*state, "layer_labels", RENDER_DEMO_SIDE_BY_SIDE, 120, "labels", "plain");
}
static void test_layer_plot(void **state) {
    snap_frame_case(*state, "layer_plot", RENDER_DEMO_SIDE_BY_SIDE, 120, "plot", "plain");
}
static void test_side_by_side(void **state) {
    snap_frame_case(*state, "side_by_side", RENDER_DEMO_SIDE_BY_SIDE, 120, "all", "rotation");
}
static void test_free_scene(void **state) {
    snap_frame_case(*state, "free_scene", RENDER_DEMO_FREE, 0, "all", "plain");
}

/* A chart like the speed-accuracy study's: log x, error bars, a labelled reference line, a labelled box. */
static void fill_chart(chart_desc *d, double *x, double *y, double *y2, double *e) {
    for (int i = 0; i < 9; i++) {
        x[i] = pow(10.0, -5 + 0.5 * i);
        y[i] = 0.2 + 3.0 * pow(x[i] / 0.1, 0.5);
        y2[i] = 0.1 + 1.5 * pow(x[i] / 0.1, 0.7);
        e[i] = 0.1 + 0.1 * i;
    }
    chart_desc_init(d);
    d->title = "Peak error against loading rate";
    d->x.label = "inertial number I";
    d->x.log = 1;
    d->y.label = "error in \xcf\x86_{peak} (\xc2\xb0)";
    d->y.from_zero = 1;
    d->series[0].label = "4000 disks";
    d->series[0].x = x, d->series[0].y = y, d->series[0].n = 9, d->series[0].yerr = e;
    d->series[0].marker = CHART_MARKER_CIRCLE;
    d->series[1].label = "1000 disks";
    d->series[1].x = x, d->series[1].y = y2, d->series[1].n = 9, d->series[1].line = 2;
    d->series[1].marker = CHART_MARKER_OPEN_SQUARE;
    d->n_series = 2;
    d->refs[0] = (chart_ref){0, 1.0, "1\xc2\xb0 tolerance", 0, 0};
    d->refs[1] = (chart_ref){1, 1e-3, "I = 10^{\xe2\x88\x92" "3}", 0xD55E00, 0};
    d->n_refs = 2;
    d->boxes[0] = (chart_box){1e-5, 1e-4, 0, 0.8, "quasi-static", 0x009E73};
    d->n_boxes = 1;
}

static void test_chart(void **state) {
    fixture *fx = *state;
    char err[512], dir[256], path[300];
    double x[9], y[9], y2[9], e[9];
    chart_desc d;
    fill_chart(&d, x, y, y2, e);
    trt_tmpdir(dir, sizeof dir);
    snprintf(path, sizeof path, "%s/chart.png", dir);
    if (chart_render_png(fx->ctx, &d, 400, 260, path, err, sizeof err)) {
        print_error("chart_render_png: %s\n", err);
        fail();
    }
    assert_true(trt_file_size(path) > 0);
    check_golden(fx->ctx, "chart");
    trt_rmtree(dir);
}

static void test_chart_figure(void **state) {
    fixture *fx = *state;
    char err[512], dir[256], path[300];
    double x[9], y[9], y2[9], e[9];
    chart_desc g[4];
    fill_chart(&g[0], x, y, y2, e);
    fill_chart(&g[1], x, y, y2, e);
    g[1].title = "log-log";
    g[1].y.log = 1;
    g[1].n_boxes = 0;
    g[1].legend = CHART_LEGEND_LOWER_RIGHT;
    fill_chart(&g[2], x, y, y2, e);
    g[2].title = "Table 1 boxes";
    g[2].x.log = 0;
    g[2].x.label = "friction angle \xcf\x86 (\xc2\xb0)";
    g[2].y.label = "cohesion c (kPa)";
    g[2].n_series = 0;
    g[2].n_refs = 0;
    g[2].boxes[0] = (chart_box){30, 45, 0.2, 1.5, "0-15 cm", 0x0072B2};
    g[2].boxes[1] = (chart_box){38, 50, 0.5, 2.5, "30-60 cm", 0xD55E00};
    g[2].n_boxes = 2;
    chart_desc_init(&g[3]); /* an empty cell */
    chart_figure fig = {"Four charts in one figure", 2, 2, g};
    trt_tmpdir(dir, sizeof dir);
    snprintf(path, sizeof path, "%s/figure.png", dir);
    if (chart_figure_render_png(fx->ctx, &fig, 560, 400, path, err, sizeof err)) {
        print_error("chart_figure_render_png: %s\n", err);
        fail();
    }
    check_golden(fx->ctx, "chart_figure");
    trt_rmtree(dir);
}

/* Same frame twice (with another frame between): identical pixels and identical PNG bytes. */
static void test_deterministic(void **state) {
    fixture *fx = *state;
    char err[512], dir[256], p1[300], p2[300];
    render_config cfg = fx->cfg;
    render_config_set(&cfg, "colouring", "rotation", err, sizeof err);
    assert_int_equal(render_reconfigure(fx->ctx, &cfg, err, sizeof err), 0);
    trt_tmpdir(dir, sizeof dir);
    snprintf(p1, sizeof p1, "%s/a.png", dir);
    snprintf(p2, sizeof p2, "%s/b.png", dir);
    int stride, w, h;
    assert_int_equal(render_demo_frame(fx->f, RENDER_DEMO_SIDE_BY_SIDE, 200, 0.5), 0);
    assert_int_equal(render_frame(fx->ctx, fx->f, err, sizeof err), 0);
    render_size(fx->ctx, &w, &h);
    size_t n = (size_t)w * h * 3;
    unsigned char *first = malloc(n);
    assert_non_null(first);
    memcpy(first, render_pixels(fx->ctx, &stride), n);
    assert_int_equal(render_write_png(fx->ctx, p1, err, sizeof err), 0);
    assert_int_equal(render_demo_frame(fx->f, RENDER_DEMO_FREE, 0, 0.2), 0);
    assert_int_equal(render_frame(fx->ctx, fx->f, err, sizeof err), 0);
    assert_int_equal(render_demo_frame(fx->f, RENDER_DEMO_SIDE_BY_SIDE, 200, 0.5), 0);
    assert_int_equal(render_frame(fx->ctx, fx->f, err, sizeof err), 0);
    assert_memory_equal(first, render_pixels(fx->ctx, &stride), n);
    assert_int_equal(render_write_png(fx->ctx, p2, err, sizeof err), 0);
    long s1 = trt_file_size(p1), s2 = trt_file_size(p2);
    assert_true(s1 > 0);
    assert_int_equal(s1, s2);
    FILE *a = fopen(p1, "rb"), *b = fopen(p2, "rb");
    assert_non_null(a);
    assert_non_null(b);
    unsigned char *ba = malloc((size_t)s1), *bb = malloc((size_t)s1);
    assert_int_equal(fread(ba, 1, (size_t)s1, a), (size_t)s1);
    assert_int_equal(fread(bb, 1, (size_t)s1, b), (size_t)s1);
    assert_memory_equal(ba, bb, (size_t)s1);
    fclose(a);
    fclose(b);
    free(ba);
    free(bb);
    free(first);
    trt_rmtree(dir);
}

int main(void) {
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_layer_disks),    cmocka_unit_test(test_layer_chains),
        cmocka_unit_test(test_layer_rotation), cmocka_unit_test(test_layer_increment),
        cmocka_unit_test(test_layer_walls),    cmocka_unit_test(test_layer_labels),
        cmocka_unit_test(test_layer_plot),     cmocka_unit_test(test_side_by_side),
        cmocka_unit_test(test_free_scene),     cmocka_unit_test(test_chart),
        cmocka_unit_test(test_chart_figure),   cmocka_unit_test(test_deterministic),
    };
    return cmocka_run_group_tests(tests, setup, teardown);
}
