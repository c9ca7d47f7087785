/* test_render_probes.c - the plot panel of a free scene: its probes over time, one chart per
 * probe, one curve per environment in the environment's colour (Earth blue, Moon vermillion,
 * as the biaxial panel draws them). */
#include "render_demo.h"
#include "test_render_util.h"

#define W 640
#define H 360

typedef struct {
    render_ctx *ctx;
    snap_frame *f;
} fixture;

static int setup(void **state) {
    static fixture fx;
    render_config cfg;
    char err[512];
    trt_config(&cfg, W, H);
    fx.ctx = render_create(&cfg, err, sizeof err);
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

/* Pixels within 40 levels of colour rgb in the rectangle [x0, x1) x [y0, y1). */
static long count_in(render_ctx *ctx, int x0, int y0, int x1, int y1, unsigned rgb) {
    int stride;
    const unsigned char *px = render_pixels(ctx, &stride);
    const int r = (rgb >> 16) & 255, g = (rgb >> 8) & 255, b = rgb & 255;
    long n = 0;
    for (int y = y0; y < y1; y++)
        for (int x = x0; x < x1; x++) {
            const unsigned char *p = px + (size_t)y * stride + 3 * (size_t)x;
            if (abs(p[0] - r) < 40 && abs(p[1] - g) < 40 && abs(p[2] - b) < 40) n++;
        }
    return n;
}

static long count_colour(render_ctx *ctx, unsigned rgb) { return count_in(ctx, 0, 0, W, H, rgb); }

/* A rising curve per panel and probe: v = (k + 1) (panel + 1) t. */
static void fill(snap_frame *f, int n_series) {
    f->n_series = n_series;
    f->plot_time_max = 1.0;
    for (int k = 0; k < n_series; k++) {
        snprintf(f->series_label[k], sizeof f->series_label[k], "probe %d (mm)", k);
        for (int i = 0; i < f->n_panels; i++) {
            snap_series *s = &f->series[k][i];
            assert_int_equal(snap_series_reserve(s, 50), 0);
            for (int j = 0; j < 50; j++) {
                s->t[j] = (float)(j / 49.0);
                s->v[j] = (float)((k + 1) * (i + 1) * s->t[j]);
            }
            s->n = 50;
        }
    }
}

/* The same charts without their curves: the layout stays, the curves' pixels go. */
static void empty(snap_frame *f) {
    for (int k = 0; k < f->n_series; k++)
        for (int i = 0; i < f->n_panels; i++) f->series[k][i].n = 0;
}

static void draw(fixture *fx) {
    char err[512];
    if (render_frame(fx->ctx, fx->f, err, sizeof err)) {
        print_error("render_frame: %s\n", err);
        fail();
    }
}

/* A free frame without probes has no plot; with them the frame holds the Earth's curves in
 * its blue (wherever the layout puts them: the side column or the band under the panels). */
static void probes_make_a_plot(void **state) {
    fixture *fx = *state;
    assert_int_equal(render_demo_frame(fx->f, RENDER_DEMO_FREE, 0, 0.6), 0);
    snprintf(fx->f->panel[0].env_name, sizeof fx->f->panel[0].env_name, "Earth");
    fx->f->n_series = 0;
    draw(fx);
    const long none = count_colour(fx->ctx, 0x0072B2);
    fill(fx->f, 2);
    draw(fx);
    const long with = count_colour(fx->ctx, 0x0072B2);
    /* REGOLITH_KEEP_PROBE_FRAME=path.png keeps the frame to look at */
    const char *keep = getenv("REGOLITH_KEEP_PROBE_FRAME");
    if (keep && *keep) {
        char err[256];
        render_write_png(fx->ctx, keep, err, sizeof err);
    }
    if (!(with > none + 150)) {
        print_error("Earth-blue pixels in the plot column: %ld without probes, %ld with\n", none,
                    with);
        fail();
    }
}

/* Two environments: both colours in the plot column, one curve each per chart. */
static void both_environments_drawn(void **state) {
    fixture *fx = *state;
    assert_int_equal(render_demo_frame(fx->f, RENDER_DEMO_SIDE_BY_SIDE, 120, 0.6), 0);
    fx->f->has_plot = 0; /* a free scene's frame: the probes, not the biaxial curves */
    for (int i = 0; i < fx->f->n_panels; i++) fx->f->panel[i].sigma3 = 0;
    fill(fx->f, 3);
    empty(fx->f);
    draw(fx);
    const long earth0 = count_colour(fx->ctx, 0x0072B2), moon0 = count_colour(fx->ctx, 0xD55E00);
    fill(fx->f, 3);
    draw(fx);
    const long earth = count_colour(fx->ctx, 0x0072B2) - earth0;
    const long moon = count_colour(fx->ctx, 0xD55E00) - moon0;
    if (!(earth > 300 && moon > 300)) {
        print_error("plots: %ld Earth-blue and %ld Moon-vermillion pixels\n", earth, moon);
        fail();
    }
    /* the same frame again draws the same pixels (the axes are kept per run, not per call) */
    int stride;
    const unsigned char *p = render_pixels(fx->ctx, &stride);
    unsigned char *first = malloc((size_t)stride * H);
    assert_non_null(first);
    memcpy(first, p, (size_t)stride * H);
    draw(fx);
    p = render_pixels(fx->ctx, &stride);
    assert_int_equal(memcmp(first, p, (size_t)stride * H), 0);
    free(first);
}

/* Where the charts go: a wide world (the slope, three times as wide as tall) draws them in a
 * band under the panels, leaving the side column's place to the panels; a tall world (the
 * biaxial sample) keeps them in the side column, beside the panels. Counted as the Earth-blue
 * pixels the curves add to the upper right (the side column's top) and the lower half. */
static void charts_under_wide_worlds(void **state) {
    fixture *fx = *state;
    const unsigned blue = 0x0072B2;
    for (int wide = 1; wide >= 0; wide--) {
        if (wide) {
            assert_int_equal(render_demo_frame(fx->f, RENDER_DEMO_FREE, 0, 0.6), 0);
        } else {
            assert_int_equal(render_demo_frame(fx->f, RENDER_DEMO_SIDE_BY_SIDE, 120, 0.6), 0);
            fx->f->has_plot = 0;
            for (int i = 0; i < fx->f->n_panels; i++) fx->f->panel[i].sigma3 = 0;
        }
        snprintf(fx->f->panel[0].env_name, sizeof fx->f->panel[0].env_name, "Earth");
        fill(fx->f, 2);
        empty(fx->f);
        draw(fx);
        const long side0 = count_in(fx->ctx, W * 2 / 3, 0, W, H / 2, blue);
        const long low0 = count_in(fx->ctx, 0, H / 2, W * 2 / 3, H, blue);
        fill(fx->f, 2);
        draw(fx);
        const long side = count_in(fx->ctx, W * 2 / 3, 0, W, H / 2, blue) - side0;
        const long low = count_in(fx->ctx, 0, H / 2, W * 2 / 3, H, blue) - low0;
        if (wide ? !(low > 50 && side < 10) : !(side > 50 && low < 10)) {
            print_error("%s world: %ld blue pixels added in the side column's top, %ld under the "
                        "panels' left two thirds\n", wide ? "wide" : "tall", side, low);
            fail();
        }
    }
}

/* A shear box card's closing frames: with has_envelope the plot panel adds a chart of each
 * world's envelope, its peak points and its fitted line tau = c + sigma tan phi, in the world's
 * colour. Drawn once with the chart empty (no points: the layout stays) and once with three
 * points per world; the difference is the envelopes: a dashed line across the chart's plotting
 * width (at 640 pixels some 150, dashed: half of them coloured) and three markers each, so at
 * least 60 pixels of each colour. */
static void envelope_chart_drawn(void **state) {
    fixture *fx = *state;
    assert_int_equal(render_demo_frame(fx->f, RENDER_DEMO_SIDE_BY_SIDE, 120, 0.6), 0);
    fx->f->has_plot = 0;
    for (int i = 0; i < fx->f->n_panels; i++) fx->f->panel[i].sigma3 = 0;
    fill(fx->f, 2);
    fx->f->has_envelope = 1;
    memset(fx->f->envelope, 0, sizeof fx->f->envelope);
    draw(fx);
    const long earth0 = count_colour(fx->ctx, 0x0072B2), moon0 = count_colour(fx->ctx, 0xD55E00);
    for (int i = 0; i < 2; i++) {
        snap_envelope *e = &fx->f->envelope[i];
        e->n = 3;
        e->c = i == 0 ? 0.0f : 0.2f;
        e->phi_deg = i == 0 ? 44.0f : 54.0f;
        for (int k = 0; k < 3; k++) {
            e->sigma[k] = 0.5f + (float)k;
            e->tau[k] = e->c + e->sigma[k] * tanf(e->phi_deg * (float)M_PI / 180.0f);
        }
        snprintf(e->label, sizeof e->label, "%s: c = %.2f kPa", i ? "Moon" : "Earth", e->c);
    }
    draw(fx);
    const char *keep = getenv("REGOLITH_KEEP_ENVELOPE_FRAME");
    if (keep && *keep) {
        char err[256];
        render_write_png(fx->ctx, keep, err, sizeof err);
    }
    const long earth = count_colour(fx->ctx, 0x0072B2) - earth0;
    const long moon = count_colour(fx->ctx, 0xD55E00) - moon0;
    if (!(earth > 60 && moon > 60)) {
        print_error("envelopes: %ld Earth-blue and %ld Moon-vermillion pixels\n", earth, moon);
        fail();
    }
    fx->f->has_envelope = 0;
}

/* A frame that copies another carries its series (snap_frame_copy). */
static void series_copied(void **state) {
    fixture *fx = *state;
    snap_frame *c = snap_frame_create();
    assert_non_null(c);
    assert_int_equal(snap_frame_copy(c, fx->f), 0);
    assert_int_equal(c->n_series, fx->f->n_series);
    assert_string_equal(c->series_label[2], "probe 2 (mm)");
    assert_int_equal(c->series[2][1].n, 50);
    assert_true(c->series[2][1].v != fx->f->series[2][1].v);
    assert_true(c->series[2][1].v[49] == fx->f->series[2][1].v[49]);
    /* and the envelopes and the caption of a closing frame */
    fx->f->has_envelope = 1;
    fx->f->envelope[1].n = 2;
    fx->f->envelope[1].tau[1] = 1.5f;
    snprintf(fx->f->caption, sizeof fx->f->caption, "measured");
    assert_int_equal(snap_frame_copy(c, fx->f), 0);
    assert_int_equal(c->has_envelope, 1);
    assert_int_equal(c->envelope[1].n, 2);
    assert_true(c->envelope[1].tau[1] == 1.5f);
    assert_string_equal(c->caption, "measured");
    fx->f->has_envelope = 0;
    fx->f->caption[0] = 0;
    snap_frame_destroy(c);
}

int main(void) {
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(probes_make_a_plot),
        cmocka_unit_test(both_environments_drawn),
        cmocka_unit_test(charts_under_wide_worlds),
        cmocka_unit_test(envelope_chart_drawn),
        cmocka_unit_test(series_copied),
    };
    return cmocka_run_group_tests(tests, setup, teardown);
}
