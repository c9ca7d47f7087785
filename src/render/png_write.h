/* png_write.h - atomic RGB PNG files.
 *
 * png_write_rgb_atomic writes w x h RGB pixels (top-down rows, stride bytes apart) as an
 * 8-bit RGB PNG with no row filter and the given zlib level (level 1-3 with filter
 * none is both smaller and faster than libpng's defaults for these images). It writes a
 * temporary file in the same folder (".NAME.XXXXXX.tmp") and renames it over path, so path
 * is either the complete new image or untouched: on any failure the temporary file is
 * removed and an earlier file at path is left as it was. Returns 0, or -1 with a message in
 * err naming the folder or file. Thread-safe (no shared state).
 */
#ifndef PNG_WRITE_H
#define PNG_WRITE_H

#include <stddef.h>

int png_write_rgb_atomic(const char *path, const unsigned char *pixels, int w, int h, int stride,
                         int level, char *err, size_t errlen);

#endif
