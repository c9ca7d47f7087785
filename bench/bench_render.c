/* bench_render.c - milliseconds per frame for the renderer's three stages at 1280x720:
 * draw (building the instance arrays + GL + glFinish), read-back (RGBA -> top-down RGB) and
 * PNG encode (zlib level from the config, filter none), medians over several frames after a
 * warm-up frame (the first frame compiles llvmpipe's shader variants).
 * Synthetic Earth + Moon side-by-side frames (render_demo.h), about two chains per disk.
 *
 * Usage: bench_render [N ...]   (default 4000 40000); FRAMES=k sets frames per size.
 * Prints one line per N:
 *   bench code=regolith-render disks=N width=1280 height=720 draw_ms=... readback_ms=...
 *         encode_ms=... chains=... png_kib=...
 */
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>
#include <unistd.h>

#include "png_write.h"
#include "render.h"
#include "render_demo.h"

static double now_ms(void) {
    struct timespec ts;
    clock_gettime(CLOCK_MONOTONIC, &ts);
    return (double)ts.tv_sec * 1e3 + (double)ts.tv_nsec * 1e-6;
}

static int cmp(const void *a, const void *b) {
    double x = *(const double *)a, y = *(const double *)b;
    return x < y ? -1 : x > y;
}

static double median(double *v, int n) {
    qsort(v, (size_t)n, sizeof *v, cmp);
    return n % 2 ? v[n / 2] : 0.5 * (v[n / 2 - 1] + v[n / 2]);
}

int main(int argc, char **argv) {
    char err[512];
    render_config cfg;
    render_config_defaults(&cfg);
    render_config_set(&cfg, "colouring", "rotation", err, sizeof err);
    int frames = getenv("FRAMES") ? atoi(getenv("FRAMES")) : 7;
    if (frames < 1) frames = 1;
    if (frames > 64) frames = 64;
    render_ctx *ctx = render_create(&cfg, err, sizeof err);
    if (!ctx) {
        fprintf(stderr, "bench_render: %s\n", err);
        return 1;
    }
    int ns_default[2] = {4000, 40000};
    int nn = argc > 1 ? argc - 1 : 2;
    char tmpl[] = "/tmp/regolith_bench_XXXXXX";
    const char *dir = mkdtemp(tmpl);
    if (!dir) {
        perror("mkdtemp");
        return 1;
    }
    char path[256];
    snprintf(path, sizeof path, "%s/frame.png", dir);
    snap_frame *f = snap_frame_create();
    int rc = 0;
    for (int a = 0; a < nn; a++) {
        int n = argc > 1 ? atoi(argv[a + 1]) : ns_default[a];
        double dr[64], rb[64], en[64];
        long kib = 0;
        int chains = 0;
        for (int k = -1; k < frames; k++) {
            if (render_demo_frame(f, RENDER_DEMO_SIDE_BY_SIDE, n, 0.3 + 0.05 * (k + 1))) {
                fprintf(stderr, "bench_render: out of memory\n");
                return 1;
            }
            chains = f->panel[0].n_chains + f->panel[1].n_chains;
            double t0 = now_ms();
            if (render_frame(ctx, f, err, sizeof err)) {
                fprintf(stderr, "bench_render: %s\n", err);
                rc = 1;
                break;
            }
            double t1 = now_ms();
            int stride;
            const unsigned char *px = render_pixels(ctx, &stride);
            double t2 = now_ms();
            if (png_write_rgb_atomic(path, px, cfg.width, cfg.height, stride, cfg.png_level, err,
                                     sizeof err)) {
                fprintf(stderr, "bench_render: %s\n", err);
                rc = 1;
                break;
            }
            double t3 = now_ms();
            if (k >= 0) dr[k] = t1 - t0, rb[k] = t2 - t1, en[k] = t3 - t2;
            FILE *fp = fopen(path, "rb");
            if (fp) {
                fseek(fp, 0, SEEK_END);
                kib = ftell(fp) / 1024;
                fclose(fp);
            }
        }
        if (rc) break;
        printf("bench code=regolith-render disks=%d width=%d height=%d draw_ms=%.1f "
               "readback_ms=%.1f encode_ms=%.1f chains=%d png_kib=%ld frames=%d\n",
               n, cfg.width, cfg.height, median(dr, frames), median(rb, frames),
               median(en, frames), chains, kib, frames);
        fflush(stdout);
    }
    unlink(path);
    rmdir(dir);
    snap_frame_destroy(f);
    render_destroy(ctx);
    return rc;
}
