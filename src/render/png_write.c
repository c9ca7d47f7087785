/* png_write.c - atomic RGB PNG writer (see png_write.h). libpng reports errors by longjmp;
 * everything that must be cleaned up afterwards lives in a struct outside the setjmp frame. */
#include "png_write.h"

#include <errno.h>
#include <png.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <unistd.h>

typedef struct {
    char msg[256];
} png_errbuf;

static void on_png_error(png_structp png, png_const_charp text) {
    png_errbuf *eb = png_get_error_ptr(png);
    if (eb) snprintf(eb->msg, sizeof eb->msg, "%s", text);
    png_longjmp(png, 1);
}

static void on_png_warning(png_structp png, png_const_charp text) { (void)png, (void)text; }

/* Split path into its folder ("." if none) and base name. */
static void split_path(const char *path, char *dir, size_t dirlen, const char **base) {
    const char *slash = strrchr(path, '/');
    if (!slash) {
        snprintf(dir, dirlen, ".");
        *base = path;
    } else if (slash == path) {
        snprintf(dir, dirlen, "/");
        *base = slash + 1;
    } else {
        snprintf(dir, dirlen, "%.*s", (int)(slash - path), path);
        *base = slash + 1;
    }
}

/* The encoding proper; returns 0 or -1 with eb->msg set. Kept apart so that setjmp's frame
 * holds no variables that change after it. */
static int encode(FILE *fp, const unsigned char *pixels, int w, int h, int stride, int level,
                  png_errbuf *eb) {
    png_structp png = png_create_write_struct(PNG_LIBPNG_VER_STRING, eb, on_png_error,
                                              on_png_warning);
    if (!png) {
        snprintf(eb->msg, sizeof eb->msg, "out of memory (png_create_write_struct)");
        return -1;
    }
    png_infop info = png_create_info_struct(png);
    if (!info) {
        png_destroy_write_struct(&png, NULL);
        snprintf(eb->msg, sizeof eb->msg, "out of memory (png_create_info_struct)");
        return -1;
    }
    if (setjmp(png_jmpbuf(png))) {
        png_destroy_write_struct(&png, &info);
        return -1;
    }
    png_init_io(png, fp);
    png_set_filter(png, PNG_FILTER_TYPE_BASE, PNG_FILTER_NONE);
    png_set_compression_level(png, level);
    png_set_IHDR(png, info, (png_uint_32)w, (png_uint_32)h, 8, PNG_COLOR_TYPE_RGB,
                 PNG_INTERLACE_NONE, PNG_COMPRESSION_TYPE_BASE, PNG_FILTER_TYPE_BASE);
    png_write_info(png, info);
    for (int y = 0; y < h; y++) png_write_row(png, pixels + (size_t)y * (size_t)stride);
    png_write_end(png, NULL);
    png_destroy_write_struct(&png, &info);
    return 0;
}

int png_write_rgb_atomic(const char *path, const unsigned char *pixels, int w, int h, int stride,
                         int level, char *err, size_t errlen) {
    char dir[1024];
    const char *base;
    if (!path || !*path || w <= 0 || h <= 0 || stride < 3 * w || !pixels) {
        if (err && errlen) snprintf(err, errlen, "png: bad arguments for '%s'", path ? path : "");
        return -1;
    }
    if (level < 0 || level > 9) level = 2;
    split_path(path, dir, sizeof dir, &base);
    if (!*base) {
        if (err && errlen) snprintf(err, errlen, "png: '%s' names a folder, not a file", path);
        return -1;
    }
    char tmp[1200];
    int n = snprintf(tmp, sizeof tmp, "%s/.%s.XXXXXX.tmp", dir, base);
    if (n < 0 || (size_t)n >= sizeof tmp) {
        if (err && errlen) snprintf(err, errlen, "png: path too long: '%s'", path);
        return -1;
    }
    int fd = mkstemps(tmp, 4);
    if (fd < 0) {
        int e = errno;
        if (err && errlen)
            snprintf(err, errlen, "png: cannot write in folder '%s' (for '%s'): %s", dir, path,
                     strerror(e));
        return -1;
    }
    /* mkstemp makes the file 0600; frames are for sharing. */
    (void)fchmod(fd, 0644);
    FILE *fp = fdopen(fd, "wb");
    if (!fp) {
        int e = errno;
        close(fd);
        unlink(tmp);
        if (err && errlen) snprintf(err, errlen, "png: cannot open '%s': %s", tmp, strerror(e));
        return -1;
    }
    png_errbuf eb = {{0}};
    errno = 0;
    int rc = encode(fp, pixels, w, h, stride, level, &eb);
    if (rc != 0 && errno != 0) {
        /* libpng says only "Write Error"; the failed write's errno says why (ENOSPC, EROFS, EIO) */
        const size_t l = strlen(eb.msg);
        snprintf(eb.msg + l, sizeof eb.msg - l, " (%s)", strerror(errno));
    }
    if (rc == 0 && fflush(fp) != 0) {
        snprintf(eb.msg, sizeof eb.msg, "%s", strerror(errno));
        rc = -1;
    }
    if (rc == 0 && ferror(fp)) {
        snprintf(eb.msg, sizeof eb.msg, "write error");
        rc = -1;
    }
    if (fclose(fp) != 0 && rc == 0) {
        snprintf(eb.msg, sizeof eb.msg, "%s", strerror(errno));
        rc = -1;
    }
    if (rc == 0 && rename(tmp, path) != 0) {
        snprintf(eb.msg, sizeof eb.msg, "rename to final name failed: %s", strerror(errno));
        rc = -1;
    }
    if (rc != 0) {
        unlink(tmp);
        if (err && errlen) snprintf(err, errlen, "png: writing '%s' failed: %s", path, eb.msg);
        return -1;
    }
    return 0;
}
