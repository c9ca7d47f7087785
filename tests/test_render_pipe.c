/* test_render_pipe.c - the render pipeline beside the simulation: every submitted frame is
 * written, complete and in order; an abort leaves only complete PNGs and no temporary files;
 * a failing write is reported by finish (first error, naming the folder) and stops the pipe;
 * timings are collected; a bad config fails at create with the message. */
#include "test_render_util.h"

#include "render_demo.h"

#define assert_contains(hay, needle)                                                       \
    do {                                                                                   \
        if (!strstr((hay), (needle))) {                                                    \
            print_error("message \"%s\" does not contain \"%s\"\n", (hay), (needle));      \
            fail();                                                                        \
        }                                                                                  \
    } while (0)

static render_pipe *make_pipe(int w, int h) {
    render_config cfg;
    char err[512];
    trt_config(&cfg, w, h);
    render_pipe *rp = render_pipe_create(&cfg, err, sizeof err);
    if (!rp) print_error("render_pipe_create: %s\n", err);
    assert_non_null(rp);
    return rp;
}

static void test_frames_written(void **state) {
    (void)state;
    char dir[256], path[400], err[512];
    trt_tmpdir(dir, sizeof dir);
    render_pipe *rp = make_pipe(320, 180);
    const int n = 6;
    for (int k = 0; k < n; k++) {
        snap_frame *f = render_pipe_acquire(rp);
        assert_non_null(f);
        assert_int_equal(render_demo_frame(f, RENDER_DEMO_SIDE_BY_SIDE, 300, k / (double)n), 0);
        snprintf(path, sizeof path, "%s/frame_%05d.png", dir, k);
        assert_int_equal(render_pipe_submit(rp, f, path), 0);
    }
    render_stats st;
    int rc = render_pipe_finish(rp, &st, err, sizeof err);
    if (rc) print_error("finish: %s\n", err);
    assert_int_equal(rc, 0);
    assert_int_equal(st.frames, n);
    assert_true(st.draw_median_ms > 0);
    assert_true(st.encode_median_ms > 0);
    assert_true(st.readback_mean_ms >= 0);
    for (int k = 0; k < n; k++) {
        snprintf(path, sizeof path, "%s/frame_%05d.png", dir, k);
        int w, h;
        unsigned char *px = trt_read_png(path, &w, &h);
        assert_non_null(px);
        assert_int_equal(w, 320);
        assert_int_equal(h, 180);
        free(px);
    }
    assert_int_equal(trt_count_suffix(dir, ".tmp"), 0);
    trt_rmtree(dir);
}

/* Abort with frames queued (what a Ctrl-C handler's main loop does): finish returns, every
 * file that exists is a complete PNG, no temporary file remains. */
static void test_abort(void **state) {
    (void)state;
    char dir[256], path[400], err[512];
    trt_tmpdir(dir, sizeof dir);
    render_pipe *rp = make_pipe(640, 360);
    int submitted = 0;
    for (int k = 0; k < 5; k++) {
        snap_frame *f = render_pipe_acquire(rp);
        assert_non_null(f);
        assert_int_equal(render_demo_frame(f, RENDER_DEMO_SIDE_BY_SIDE, 2000, 0.5), 0);
        snprintf(path, sizeof path, "%s/frame_%05d.png", dir, k);
        assert_int_equal(render_pipe_submit(rp, f, path), 0);
        submitted++;
    }
    render_pipe_abort(rp);
    assert_null(render_pipe_acquire(rp)); /* nothing more after an abort */
    int rc = render_pipe_finish(rp, NULL, err, sizeof err);
    assert_int_equal(rc, 0); /* an abort is not an error */
    int complete = 0;
    for (int k = 0; k < submitted; k++) {
        snprintf(path, sizeof path, "%s/frame_%05d.png", dir, k);
        if (trt_file_size(path) < 0) continue;
        int w, h;
        unsigned char *px = trt_read_png(path, &w, &h);
        assert_non_null(px); /* never half-written */
        free(px);
        complete++;
    }
    assert_true(complete < submitted);
    assert_int_equal(trt_count_suffix(dir, ".tmp"), 0);
    trt_rmtree(dir);
}

static void test_write_error_stops_pipe(void **state) {
    (void)state;
    char dir[256], file[300], path[400], err[512] = "";
    trt_tmpdir(dir, sizeof dir);
    snprintf(file, sizeof file, "%s/not_a_folder", dir);
    FILE *fp = fopen(file, "w");
    assert_non_null(fp);
    fclose(fp);
    render_pipe *rp = make_pipe(160, 100);
    snap_frame *f = render_pipe_acquire(rp);
    assert_non_null(f);
    assert_int_equal(render_demo_frame(f, RENDER_DEMO_FREE, 0, 0.5), 0);
    snprintf(path, sizeof path, "%s/frame_00000.png", file);
    assert_int_equal(render_pipe_submit(rp, f, path), 0);
    /* The failure reaches the caller: acquire returns NULL (or a later submit fails). */
    int stopped = 0;
    for (int k = 0; k < 50 && !stopped; k++) {
        f = render_pipe_acquire(rp);
        if (!f) {
            stopped = 1;
            break;
        }
        assert_int_equal(render_demo_frame(f, RENDER_DEMO_FREE, 0, 0.5), 0);
        snprintf(path, sizeof path, "%s/ok_%05d.png", dir, k);
        if (render_pipe_submit(rp, f, path)) stopped = 1;
        usleep(20000);
    }
    assert_true(stopped);
    assert_int_equal(render_pipe_finish(rp, NULL, err, sizeof err), -1);
    assert_contains(err, "not_a_folder");
    trt_rmtree(dir);
}

static void test_create_error(void **state) {
    (void)state;
    render_config cfg;
    char err[512] = "";
    trt_config(&cfg, 160, 100);
    snprintf(cfg.font_path, sizeof cfg.font_path, "/nonexistent/font.ttf");
    assert_null(render_pipe_create(&cfg, err, sizeof err));
    assert_contains(err, "/nonexistent/font.ttf");
}

int main(void) {
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_frames_written),
        cmocka_unit_test(test_abort),
        cmocka_unit_test(test_write_error_stops_pipe),
        cmocka_unit_test(test_create_error),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
