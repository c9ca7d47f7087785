/* test_render_util.h - helpers shared by the renderer's tests: a config that finds the
 * shaders from the source tree, temporary folders, reading PNGs back, and comparing images
 * within a tolerance (llvmpipe differs by a level or two between CPUs with other vector units). */
#ifndef TEST_RENDER_UTIL_H
#define TEST_RENDER_UTIL_H

#include <dirent.h>
#include <png.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <unistd.h>

#include "render.h"
#include "test_util.h"

/* Defaults, small size; shaders from REGOLITH_SHADERS or ./shaders (tests run from the root). */
static inline void trt_config(render_config *cfg, int w, int h) {
    render_config_defaults(cfg);
    cfg->width = w;
    cfg->height = h;
}

/* A fresh temporary folder (path in buf). */
static inline void trt_tmpdir(char *buf, size_t n) {
    snprintf(buf, n, "/tmp/regolith_test_XXXXXX");
    assert_non_null(mkdtemp(buf));
}

/* Removes a folder made by trt_tmpdir and the files in it (one level of subfolders). */
static inline void trt_rmtree_depth(const char *dir, int depth) {
    DIR *d = opendir(dir);
    if (!d) return;
    struct dirent *e;
    char p[1024];
    size_t ld = strlen(dir);
    while ((e = readdir(d))) {
        if (!strcmp(e->d_name, ".") || !strcmp(e->d_name, "..")) continue;
        size_t ln = strlen(e->d_name);
        if (ld + ln + 2 > sizeof p) continue;
        memcpy(p, dir, ld);
        p[ld] = '/';
        memcpy(p + ld + 1, e->d_name, ln + 1);
        struct stat st;
        if (!lstat(p, &st) && S_ISDIR(st.st_mode)) {
            if (depth > 0) trt_rmtree_depth(p, depth - 1);
        } else {
            unlink(p);
        }
    }
    closedir(d);
    rmdir(dir);
}

static inline void trt_rmtree(const char *dir) { trt_rmtree_depth(dir, 1); }

/* Files in dir whose name ends with suffix. */
static inline int trt_count_suffix(const char *dir, const char *suffix) {
    DIR *d = opendir(dir);
    if (!d) return -1;
    int n = 0;
    size_t ls = strlen(suffix);
    struct dirent *e;
    while ((e = readdir(d))) {
        size_t l = strlen(e->d_name);
        if (l >= ls && !strcmp(e->d_name + l - ls, suffix)) n++;
    }
    closedir(d);
    return n;
}

/* Reads a PNG as RGB (malloc'd, caller frees); NULL if missing or unreadable. */
static inline unsigned char *trt_read_png(const char *path, int *w, int *h) {
    png_image im;
    memset(&im, 0, sizeof im);
    im.version = PNG_IMAGE_VERSION;
    if (!png_image_begin_read_from_file(&im, path)) return NULL;
    im.format = PNG_FORMAT_RGB;
    unsigned char *buf = malloc(PNG_IMAGE_SIZE(im));
    if (!buf || !png_image_finish_read(&im, NULL, buf, 0, NULL)) {
        free(buf);
        png_image_free(&im);
        return NULL;
    }
    *w = (int)im.width;
    *h = (int)im.height;
    return buf;
}

typedef struct {
    int max_diff;      /* largest per-channel difference */
    double share_diff; /* share of pixels with any channel different */
} trt_diff;

static inline trt_diff trt_compare(const unsigned char *a, const unsigned char *b, int w, int h,
                                   int stride_a) {
    trt_diff d = {0, 0};
    long differ = 0;
    for (int y = 0; y < h; y++) {
        const unsigned char *pa = a + (size_t)y * (size_t)stride_a, *pb = b + (size_t)y * w * 3;
        for (int x = 0; x < w; x++) {
            int any = 0;
            for (int c = 0; c < 3; c++) {
                int df = abs((int)pa[3 * x + c] - (int)pb[3 * x + c]);
                if (df > d.max_diff) d.max_diff = df;
                if (df) any = 1;
            }
            differ += any;
        }
    }
    d.share_diff = (double)differ / ((double)w * h);
    return d;
}

static inline long trt_file_size(const char *path) {
    struct stat st;
    return stat(path, &st) ? -1 : (long)st.st_size;
}

#endif
