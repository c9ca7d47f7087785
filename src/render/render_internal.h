/* render_internal.h - what the renderer's own files share: the context struct and the 2D
 * canvas (batched, anti-aliased primitives in pixel coordinates, origin top-left, y down).
 * Not for the core or the app: they use render.h and chart.h.
 *
 * Drawing model: between render_begin() and render_end() every primitive is appended to one
 * of three instance arrays (segments/shapes, disks, glyphs); a command list remembers the
 * paint order and the clip rectangle. render_end() uploads each array once and replays the
 * commands, so a frame is a handful of instanced draws whatever its content.
 */
#ifndef RENDER_INTERNAL_H
#define RENDER_INTERNAL_H

#include <GL/osmesa.h>
#include <GL/glcorearb.h>

#include "render.h"
#include "text_font.h"

typedef struct {
    float r, g, b, a;
} render_rgba;

/* Shapes for render_marker / the segment shader's "cap" parameter. */
enum {
    RENDER_CAP_BUTT = 0, /* rectangle */
    RENDER_CAP_ROUND = 1,
    RENDER_CAP_DIAMOND = 2,
    RENDER_CAP_TRIANGLE = 3
};

enum { RENDER_KIND_SEG = 0, RENDER_KIND_DISK, RENDER_KIND_TEXT, RENDER_KIND_N };

typedef struct {
    int kind;
    int first, count; /* instances */
    int clip;         /* scissor on? */
    int cx, cy, cw, ch;
} render_cmd;

typedef struct {
    float *data;
    int n, cap; /* instances */
    int floats; /* floats per instance */
} render_array;

typedef struct {
    GLuint prog, vao, vbo;
    GLint u_viewport;
    size_t vbo_bytes;
} render_prog;

struct render_ctx {
    render_config cfg;
    OSMesaContext osm;
    unsigned char *buf; /* RGBA, w x h, row 0 = top of the image (see render_begin) */
    int buf_w, buf_h, buf_cap_px;
    int w, h;           /* current target size */
    unsigned char *rgb; /* packed top-down RGB for render_pixels */
    int rgb_valid;
    size_t rgb_cap;
    render_prog prog[RENDER_KIND_N];
    GLuint atlas_tex;
    text_font *font;
    render_array arr[RENDER_KIND_N];
    render_cmd *cmds, *tcmds; /* shapes, then text (always on top) */
    int n_cmds, cap_cmds, n_tcmds, cap_tcmds;
    int clip, cx, cy, cw, ch;
    int oom;
    /* scratch for the frame's plot and stats */
    double *scratch;
    size_t scratch_cap;
    double last_draw_ms, last_readback_ms;
    /* live plot ranges seen so far in this run (render_frame.c) */
    int plot_valid;
    long plot_last_index;
    double q_lo, q_hi, ev_lo, ev_hi;
    double s_lo[SNAP_MAX_SERIES], s_hi[SNAP_MAX_SERIES]; /* a free scene's probe charts */
};

/* Target size w x h (<= 8192), cleared to bg. 0 or -1 (err: out of memory, GL refused). */
int render_begin(render_ctx *ctx, int w, int h, render_rgba bg, char *err, size_t errlen);
/* Draws everything queued and waits for GL. */
int render_end(render_ctx *ctx, char *err, size_t errlen);
/* Read back into ctx->rgb (top-down RGB); render_pixels calls it. */
void render_readback(render_ctx *ctx);
/* Packs the current picture as top-down RGB into dst (w * h * 3 bytes). */
void render_pack_rgb(const render_ctx *ctx, unsigned char *dst);

render_rgba render_hex(unsigned rgb, float a);
render_rgba render_mix(render_rgba a, render_rgba b, float t);

/* Segment from (x1,y1) to (x2,y2), half-width hw; cap = RENDER_CAP_*; ring > 0 draws only an
 * outline ring that thick; dash > 0 draws dashes of that period (pixels). */
void render_seg(render_ctx *ctx, float x1, float y1, float x2, float y2, float hw, render_rgba c,
                int cap, float ring, float dash);
void render_line(render_ctx *ctx, float x1, float y1, float x2, float y2, float width,
                 render_rgba c);
void render_rect_fill(render_ctx *ctx, float x0, float y0, float x1, float y1, render_rgba c);
void render_rect_stroke(render_ctx *ctx, float x0, float y0, float x1, float y1, float width,
                        render_rgba c);
/* A marker of radius size at (x, y); shape = RENDER_CAP_* (BUTT = square); ring > 0: open. */
void render_marker(render_ctx *ctx, float x, float y, float size, int shape, render_rgba c,
                   float ring);
/* A disk of radius r pixels; theta = orientation (rad, counter-clockwise on screen);
 * mark != 0 draws the orientation mark. */
void render_disk(render_ctx *ctx, float x, float y, float r, float theta, render_rgba c, int mark);

/* Text. The string may hold _{sub} and ^{sup}. align: 0 left, 1 centre, 2 right of x;
 * valign: 0 baseline at y, 1 top at y, 2 middle at y, 3 bottom at y; rotate != 0 turns it
 * 90 degrees counter-clockwise (reading bottom to top, for y-axis labels) about (x, y).
 * Returns the width in pixels. */
float render_text(render_ctx *ctx, float x, float y, float px, int align, int valign, int rotate,
                  render_rgba c, const char *s);
float render_text_width(render_ctx *ctx, float px, const char *s);
void render_text_metrics(render_ctx *ctx, float px, float *ascent, float *descent);

/* Checkpoint of the queued primitives: draw to measure, then roll back. */
typedef struct {
    int n[RENDER_KIND_N];
    int n_cmds, n_tcmds;
    int cmd_count, tcmd_count; /* instance counts of the last commands */
} render_mark_t;
void render_mark(const render_ctx *ctx, render_mark_t *m);
void render_rollback(render_ctx *ctx, const render_mark_t *m);

void render_clip(render_ctx *ctx, float x0, float y0, float x1, float y1);
void render_noclip(render_ctx *ctx);

/* Colour maps and palettes. */
render_rgba render_diverging(double t); /* t in [-1, 1]: blue (-) .. white .. red (+) */
render_rgba render_palette(int i);      /* Okabe-Ito order, colour-blind friendly */

double render_now_ms(void);

#endif
