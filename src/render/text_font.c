/* text_font.c - FreeType glyph atlas (see text_font.h). Shelf packing: glyphs fill rows of
 * the atlas left to right; a row is as tall as its tallest glyph. Lookup is an open-addressed
 * hash on (pixel size, code point). */
#include "text_font.h"

#include <ft2build.h>
#include FT_FREETYPE_H

#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#define ATLAS 1024
#define HCAP 4096 /* hash slots (power of two), at most half used */
#define PAD 1

typedef struct {
    unsigned key; /* (px << 21) | codepoint; 0 = empty */
    text_glyph g;
} slot;

struct text_font {
    FT_Library lib;
    FT_Face face;
    int cur_px;
    unsigned char *atlas;
    int shelf_x, shelf_y, shelf_h;
    int dirty_y0, dirty_y1;
    int used;
    slot *slots;
};

text_font *text_font_open(const char *path, char *err, size_t errlen) {
    text_font *f = calloc(1, sizeof *f);
    if (!f) goto oom;
    f->atlas = calloc(ATLAS * ATLAS, 1);
    f->slots = calloc(HCAP, sizeof(slot));
    if (!f->atlas || !f->slots) goto oom;
    if (FT_Init_FreeType(&f->lib)) {
        if (err && errlen) snprintf(err, errlen, "font: FreeType failed to initialise");
        text_font_close(f);
        return NULL;
    }
    FILE *probe = fopen(path, "rb");
    if (!probe) {
        if (err && errlen)
            snprintf(err, errlen,
                     "font: cannot open '%s' (install fonts-dejavu-core, or set [render] "
                     "font = PATH)",
                     path);
        text_font_close(f);
        return NULL;
    }
    fclose(probe);
    if (FT_New_Face(f->lib, path, 0, &f->face)) {
        if (err && errlen)
            snprintf(err, errlen, "font: '%s' is not a font FreeType can read", path);
        text_font_close(f);
        return NULL;
    }
    f->dirty_y0 = f->dirty_y1 = 0;
    return f;
oom:
    if (err && errlen) snprintf(err, errlen, "font: out of memory");
    text_font_close(f);
    return NULL;
}

void text_font_close(text_font *f) {
    if (!f) return;
    if (f->face) FT_Done_Face(f->face);
    if (f->lib) FT_Done_FreeType(f->lib);
    free(f->atlas);
    free(f->slots);
    free(f);
}

static void set_px(text_font *f, int px) {
    if (f->cur_px != px) {
        FT_Set_Pixel_Sizes(f->face, 0, (FT_UInt)px);
        f->cur_px = px;
    }
}

void text_font_metrics(text_font *f, int px, float *ascent, float *descent) {
    set_px(f, px);
    *ascent = (float)f->face->size->metrics.ascender / 64.0f;
    *descent = (float)-f->face->size->metrics.descender / 64.0f;
}

static int rasterise(text_font *f, unsigned cp, int px, text_glyph *g) {
    set_px(f, px);
    FT_UInt gi = FT_Get_Char_Index(f->face, cp);
    if (gi == 0) gi = FT_Get_Char_Index(f->face, '?');
    if (FT_Load_Glyph(f->face, gi, FT_LOAD_RENDER | FT_LOAD_TARGET_LIGHT)) return -1;
    FT_GlyphSlot s = f->face->glyph;
    FT_Bitmap *bm = &s->bitmap;
    int w = (int)bm->width, h = (int)bm->rows;
    memset(g, 0, sizeof *g);
    g->advance = (float)s->advance.x / 64.0f;
    if (w == 0 || h == 0) return 0; /* a space */
    if (f->shelf_x + w + PAD > ATLAS) {
        f->shelf_y += f->shelf_h + PAD;
        f->shelf_x = 0;
        f->shelf_h = 0;
    }
    if (f->shelf_y + h + PAD > ATLAS || w + PAD > ATLAS) return -1;
    int ax = f->shelf_x + PAD, ay = f->shelf_y + PAD;
    for (int r = 0; r < h; r++) {
        const unsigned char *src = bm->buffer + (ptrdiff_t)r * bm->pitch;
        memcpy(f->atlas + (size_t)(ay + r) * ATLAS + ax, src, (size_t)w);
    }
    f->shelf_x += w + PAD;
    if (h > f->shelf_h) f->shelf_h = h;
    if (f->dirty_y0 == f->dirty_y1) {
        f->dirty_y0 = ay;
        f->dirty_y1 = ay + h;
    } else {
        if (ay < f->dirty_y0) f->dirty_y0 = ay;
        if (ay + h > f->dirty_y1) f->dirty_y1 = ay + h;
    }
    g->x0 = (float)s->bitmap_left;
    g->y0 = (float)-s->bitmap_top;
    g->w = (float)w;
    g->h = (float)h;
    g->u0 = (float)ax / ATLAS;
    g->v0 = (float)ay / ATLAS;
    g->u1 = (float)(ax + w) / ATLAS;
    g->v1 = (float)(ay + h) / ATLAS;
    return 0;
}

const text_glyph *text_font_glyph(text_font *f, unsigned cp, int px) {
    if (px < 1) px = 1;
    if (px > 511) px = 511;
    if (cp == 0 || cp > 0x1FFFFF) cp = 0xFFFD;
    unsigned key = ((unsigned)px << 21) | cp;
    unsigned h = (key * 2654435761u) & (HCAP - 1);
    while (f->slots[h].key) {
        if (f->slots[h].key == key) return &f->slots[h].g;
        h = (h + 1) & (HCAP - 1);
    }
    if (f->used >= HCAP / 2) return NULL;
    if (rasterise(f, cp, px, &f->slots[h].g)) return NULL;
    f->slots[h].key = key;
    f->used++;
    return &f->slots[h].g;
}

int text_font_trim(text_font *f) {
    /* Full when the shelves reach 3/4 of the atlas or the hash is 3/4 of its limit. */
    if (f->shelf_y + f->shelf_h < ATLAS * 3 / 4 && f->used < HCAP * 3 / 8) return 0;
    memset(f->atlas, 0, (size_t)ATLAS * ATLAS);
    memset(f->slots, 0, HCAP * sizeof(slot));
    f->used = 0;
    f->shelf_x = f->shelf_y = f->shelf_h = 0;
    f->dirty_y0 = 0;
    f->dirty_y1 = ATLAS;
    return 1;
}

float text_font_width(text_font *f, int px, const char *s) {
    float w = 0;
    while (*s) {
        const text_glyph *g = text_font_glyph(f, text_utf8_next(&s), px);
        if (g) w += g->advance;
    }
    return w;
}

const unsigned char *text_font_atlas(text_font *f, int *size, int *dirty_y0, int *dirty_y1) {
    *size = ATLAS;
    *dirty_y0 = f->dirty_y0;
    *dirty_y1 = f->dirty_y1;
    f->dirty_y0 = f->dirty_y1 = 0;
    return f->atlas;
}

unsigned text_utf8_next(const char **sp) {
    const unsigned char *s = (const unsigned char *)*sp;
    unsigned c = s[0];
    int n;
    if (c < 0x80) {
        *sp += 1;
        return c;
    } else if ((c & 0xE0) == 0xC0) {
        n = 1;
        c &= 0x1F;
    } else if ((c & 0xF0) == 0xE0) {
        n = 2;
        c &= 0x0F;
    } else if ((c & 0xF8) == 0xF0) {
        n = 3;
        c &= 0x07;
    } else {
        *sp += 1;
        return 0xFFFD;
    }
    for (int i = 1; i <= n; i++) {
        if ((s[i] & 0xC0) != 0x80) {
            *sp += i;
            return 0xFFFD;
        }
        c = (c << 6) | (s[i] & 0x3F);
    }
    *sp += n + 1;
    return c;
}
