/* test_render_errors.c - every error a user can cause in the renderer gives a clear message
 * and an error return, and leaves no half-written output: a shader that fails to compile
 * (file name and info log), a missing shader file, a missing font, no GL context, an
 * unwritable output folder, and a PNG write that fails after its temporary file exists
 * (the earlier file at that path is kept, the temporary file is gone). */
#include "test_render_util.h"

#include <sys/wait.h>

#include "png_write.h"
#include "render_demo.h"

#define assert_contains(hay, needle)                                                       \
    do {                                                                                   \
        if (!strstr((hay), (needle))) {                                                    \
            print_error("message \"%s\" does not contain \"%s\"\n", (hay), (needle));      \
            fail();                                                                        \
        }                                                                                  \
    } while (0)

static void copy_file(const char *from, const char *to) {
    FILE *a = fopen(from, "rb"), *b = fopen(to, "wb");
    assert_non_null(a);
    assert_non_null(b);
    char buf[4096];
    size_t n;
    while ((n = fread(buf, 1, sizeof buf, a)) > 0) assert_int_equal(fwrite(buf, 1, n, b), n);
    fclose(a);
    fclose(b);
}

static void write_text(const char *path, const char *text) {
    FILE *fp = fopen(path, "wb");
    assert_non_null(fp);
    fputs(text, fp);
    fclose(fp);
}

/* A shader folder with the real shaders, one of them replaced by broken GLSL. */
static void test_shader_compile_error(void **state) {
    (void)state;
    char dir[256], src[1100], dst[1100], err[1024] = "";
    render_config cfg;
    trt_config(&cfg, 64, 64);
    trt_tmpdir(dir, sizeof dir);
    const char *names[] = {"seg.vert", "seg.frag", "disk.vert", "disk.frag", "text.vert",
                           "text.frag"};
    for (int i = 0; i < 6; i++) {
        snprintf(src, sizeof src, "%s/%s", cfg.shader_dir, names[i]);
        snprintf(dst, sizeof dst, "%s/%s", dir, names[i]);
        copy_file(src, dst);
    }
    snprintf(dst, sizeof dst, "%s/disk.frag", dir);
    write_text(dst,
               "#version 450 core\nout vec4 frag;\nvoid main() { frag = undeclared_thing; }\n");
    snprintf(cfg.shader_dir, sizeof cfg.shader_dir, "%s", dir);
    render_ctx *ctx = render_create(&cfg, err, sizeof err);
    assert_null(ctx);
    assert_contains(err, dst);               /* the file */
    assert_contains(err, "failed to compile");
    assert_contains(err, "undeclared_thing"); /* GL's info log */
    trt_rmtree(dir);
}

static void test_missing_shader(void **state) {
    (void)state;
    char err[1024] = "";
    render_config cfg;
    trt_config(&cfg, 64, 64);
    snprintf(cfg.shader_dir, sizeof cfg.shader_dir, "/nonexistent/regolith/shaders");
    assert_null(render_create(&cfg, err, sizeof err));
    assert_contains(err, "/nonexistent/regolith/shaders/seg.vert");
    assert_contains(err, "No such file");
}

static void test_missing_font(void **state) {
    (void)state;
    char err[1024] = "";
    render_config cfg;
    trt_config(&cfg, 64, 64);
    assert_int_equal(
        render_config_set(&cfg, "font", "/nonexistent/DejaVuSans.ttf", err, sizeof err), 0);
    assert_null(render_create(&cfg, err, sizeof err));
    assert_contains(err, "/nonexistent/DejaVuSans.ttf");
    assert_contains(err, "font");
}

static void test_not_a_font(void **state) {
    (void)state;
    char dir[256], path[300], err[1024] = "";
    trt_tmpdir(dir, sizeof dir);
    snprintf(path, sizeof path, "%s/font.ttf", dir);
    write_text(path, "this is not a font");
    render_config cfg;
    trt_config(&cfg, 64, 64);
    snprintf(cfg.font_path, sizeof cfg.font_path, "%s", path);
    assert_null(render_create(&cfg, err, sizeof err));
    assert_contains(err, path);
    trt_rmtree(dir);
}

/* argv[0], to run this program again as test_no_gl_context's child. */
static const char *self_path = "build/tests/test_render_errors";

/* The child's half of test_no_gl_context: a fresh process (Mesa reads its overrides once). */
static int no_gl_child(int fd) {
    char err[512] = "";
    render_config cfg;
    trt_config(&cfg, 64, 64);
    render_ctx *ctx = render_create(&cfg, err, sizeof err);
    if (write(fd, err, strlen(err) + 1) < 0) return 3;
    render_destroy(ctx);
    return ctx ? 2 : 0;
}

/* No GL context: Mesa refuses a 4.5 core context when its version is overridden down. Done
 * in a freshly executed child, because Mesa reads the override once per process. */
static void test_no_gl_context(void **state) {
    (void)state;
    int fds[2];
    assert_int_equal(pipe(fds), 0);
    pid_t pid = fork();
    assert_true(pid >= 0);
    if (pid == 0) {
        close(fds[0]);
        setenv("MESA_GL_VERSION_OVERRIDE", "3.0", 1);
        char fd[16];
        snprintf(fd, sizeof fd, "%d", fds[1]);
        execl(self_path, self_path, "--no-gl-child", fd, (char *)NULL);
        _exit(4);
    }
    close(fds[1]);
    char msg[512] = "";
    ssize_t got = read(fds[0], msg, sizeof msg - 1);
    close(fds[0]);
    int status = 0;
    waitpid(pid, &status, 0);
    assert_true(got > 0);
    assert_true(WIFEXITED(status));
    assert_int_equal(WEXITSTATUS(status), 0);
    assert_contains(msg, "no GL context");
}

static void test_absurd_size(void **state) {
    (void)state;
    char err[512] = "";
    render_config cfg;
    trt_config(&cfg, 64, 64);
    cfg.width = 100000;
    assert_null(render_create(&cfg, err, sizeof err));
    assert_contains(err, "100000x64");
    assert_int_not_equal(render_config_set(&cfg, "width", "100000", err, sizeof err), 0);
    assert_contains(err, "width");
    assert_contains(err, "100000");
}

/* The output folder's parent is a regular file (as root, permissions would not stop us). */
static void test_unwritable_folder(void **state) {
    (void)state;
    char dir[256], file[300], path[400], err[1024] = "";
    trt_tmpdir(dir, sizeof dir);
    snprintf(file, sizeof file, "%s/plain_file", dir);
    write_text(file, "x");
    snprintf(path, sizeof path, "%s/frames/frame_00000.png", file);
    unsigned char px[16 * 16 * 3] = {0};
    assert_int_equal(png_write_rgb_atomic(path, px, 16, 16, 48, 2, err, sizeof err), -1);
    assert_contains(err, "cannot write in folder");
    assert_contains(err, "plain_file/frames");
    snprintf(path, sizeof path, "%s/no_such_folder/frame_00000.png", dir);
    assert_int_equal(png_write_rgb_atomic(path, px, 16, 16, 48, 2, err, sizeof err), -1);
    assert_contains(err, "no_such_folder");
    assert_int_equal(trt_count_suffix(dir, ".tmp"), 0);

    /* Through a render context too. */
    render_config cfg;
    trt_config(&cfg, 160, 100);
    render_ctx *ctx = render_create(&cfg, err, sizeof err);
    assert_non_null(ctx);
    snap_frame *f = snap_frame_create();
    assert_int_equal(render_demo_frame(f, RENDER_DEMO_FREE, 0, 0.5), 0);
    assert_int_equal(render_frame(ctx, f, err, sizeof err), 0);
    snprintf(path, sizeof path, "%s/x/frame.png", file);
    assert_int_equal(render_write_png(ctx, path, err, sizeof err), -1);
    assert_contains(err, "plain_file/x");
    snap_frame_destroy(f);
    render_destroy(ctx);
    trt_rmtree(dir);
}

/* A failure after the temporary file exists: libpng refuses a width above its limit of a
 * million pixels. The earlier image must survive and no temporary file may remain. */
static void test_png_failure_keeps_earlier_file(void **state) {
    (void)state;
    char dir[256], path[300], err[1024] = "";
    trt_tmpdir(dir, sizeof dir);
    snprintf(path, sizeof path, "%s/frame_00001.png", dir);
    unsigned char small[8 * 4 * 3];
    for (size_t i = 0; i < sizeof small; i++) small[i] = (unsigned char)(i * 7);
    assert_int_equal(png_write_rgb_atomic(path, small, 8, 4, 24, 2, err, sizeof err), 0);
    long before = trt_file_size(path);
    assert_true(before > 0);

    int w = 1100000;
    unsigned char *wide = calloc((size_t)w * 3, 1);
    assert_non_null(wide);
    assert_int_equal(png_write_rgb_atomic(path, wide, w, 1, w * 3, 2, err, sizeof err), -1);
    free(wide);
    assert_contains(err, path);
    assert_int_equal(trt_file_size(path), before);
    int rw, rh;
    unsigned char *back = trt_read_png(path, &rw, &rh);
    assert_non_null(back);
    assert_int_equal(rw, 8);
    assert_int_equal(rh, 4);
    assert_memory_equal(back, small, sizeof small);
    free(back);
    assert_int_equal(trt_count_suffix(dir, ".tmp"), 0);
    trt_rmtree(dir);
}

/* The writer's output reads back exactly, with no temporary file left. */
static void test_png_roundtrip(void **state) {
    (void)state;
    char dir[256], path[300], err[512];
    trt_tmpdir(dir, sizeof dir);
    snprintf(path, sizeof path, "%s/img.png", dir);
    int w = 37, h = 11, stride = w * 3 + 5; /* a padded stride */
    unsigned char *px = calloc((size_t)stride * h, 1);
    assert_non_null(px);
    for (int y = 0; y < h; y++)
        for (int x = 0; x < w * 3; x++) px[y * stride + x] = (unsigned char)(x * 3 + y * 17);
    for (int level = 0; level <= 9; level += 3) {
        assert_int_equal(png_write_rgb_atomic(path, px, w, h, stride, level, err, sizeof err), 0);
        int rw, rh;
        unsigned char *back = trt_read_png(path, &rw, &rh);
        assert_non_null(back);
        assert_int_equal(rw, w);
        assert_int_equal(rh, h);
        for (int y = 0; y < h; y++)
            assert_memory_equal(back + y * w * 3, px + y * stride, (size_t)w * 3);
        free(back);
    }
    assert_int_equal(trt_count_suffix(dir, ".tmp"), 0);
    free(px);
    trt_rmtree(dir);
}

int main(int argc, char **argv) {
    if (argc == 3 && !strcmp(argv[1], "--no-gl-child")) return no_gl_child(atoi(argv[2]));
    if (argc > 0 && strchr(argv[0], '/')) self_path = argv[0];
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_shader_compile_error),
        cmocka_unit_test(test_missing_shader),
        cmocka_unit_test(test_missing_font),
        cmocka_unit_test(test_not_a_font),
        cmocka_unit_test(test_no_gl_context),
        cmocka_unit_test(test_absurd_size),
        cmocka_unit_test(test_unwritable_folder),
        cmocka_unit_test(test_png_failure_keeps_earlier_file),
        cmocka_unit_test(test_png_roundtrip),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
