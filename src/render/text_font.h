/* text_font.h - FreeType glyphs packed into one 8-bit coverage atlas (CPU side).
 *
 * The renderer uploads the atlas as a texture and draws one textured quad per glyph. Glyphs
 * are rasterised on first use at the pixel size asked for and stay in the atlas; the atlas
 * reports the rows that changed so the upload can be partial. One text_font per render
 * context (FreeType libraries are not shared between threads).
 */
#ifndef TEXT_FONT_H
#define TEXT_FONT_H

#include <stddef.h>

typedef struct text_font text_font;

typedef struct {
    /* Bitmap box relative to the pen position on the baseline, y down (pixels). */
    float x0, y0, w, h;
    float u0, v0, u1, v1; /* atlas texture coordinates */
    float advance;        /* pen advance (pixels) */
} text_glyph;

/* The font file fontconfig picks for a family name ("DejaVu Sans") into buf (n bytes).
 * Returns 0, or -1 if fontconfig has no match or the path does not fit. */
int text_font_find(const char *family, char *buf, size_t n);

/* Opens the font file; NULL with a message naming the path if it is missing or unreadable. */
text_font *text_font_open(const char *path, char *err, size_t errlen);
void text_font_close(text_font *f);
/* The glyph for a code point at px pixels (a replacement glyph if the font lacks it). NULL
 * only if the atlas is full. */
const text_glyph *text_font_glyph(text_font *f, unsigned codepoint, int px);
/* Line metrics at px pixels: ascent above and descent below the baseline (both positive). */
void text_font_metrics(text_font *f, int px, float *ascent, float *descent);
/* Empties the atlas if it is nearly full (call between pictures, never while glyphs of the
 * current picture are queued); returns 1 if it did. Keeps long runs with many text sizes
 * from ever running out of room. */
int text_font_trim(text_font *f);
/* Advance width of a UTF-8 string at px pixels. */
float text_font_width(text_font *f, int px, const char *utf8);
/* The atlas bitmap (size x size bytes). *dirty_y0..*dirty_y1 (exclusive) are the rows that
 * changed since the last call (y0 == y1: none); the dirty range is then cleared. */
const unsigned char *text_font_atlas(text_font *f, int *size, int *dirty_y0, int *dirty_y1);
/* Decodes one UTF-8 code point and advances *s (invalid bytes decode as U+FFFD). */
unsigned text_utf8_next(const char **s);

#endif
