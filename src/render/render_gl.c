/* render_gl.c - the render context: an OSMesa GL 4.5 core context drawing into our own RGBA
 * buffer, the three instanced programs (segments, disks, glyphs), the glyph atlas texture,
 * and the begin/end of a picture.
 *
 * Orientation: OSMesa's colour buffer is bottom-up: GL window row 0 is the first
 * row in memory. The vertex shaders map pixel row y = 0 (the top of the picture) to NDC -1,
 * i.e. to window row 0, so memory ends up top-down with no flip and no glReadPixels: after
 * glFinish the buffer holds the frame; read-back is only the RGBA -> RGB packing PNG needs.
 */
#include "render_internal.h"

#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>

#include "png_write.h"
#include "render_shader.h"

static const char *prog_names[RENDER_KIND_N] = {"seg", "disk", "text"};
static const int prog_floats[RENDER_KIND_N] = {12, 8, 16};

double render_now_ms(void) {
    struct timespec ts;
    clock_gettime(CLOCK_MONOTONIC, &ts);
    return (double)ts.tv_sec * 1e3 + (double)ts.tv_nsec * 1e-6;
}

static int make_current(render_ctx *ctx, int w, int h, char *err, size_t errlen) {
    if (w == ctx->buf_w && h == ctx->buf_h) return 0;
    size_t need = (size_t)w * (size_t)h;
    if (need > (size_t)ctx->buf_cap_px) {
        unsigned char *nb = malloc(need * 4);
        if (!nb) {
            if (err && errlen)
                snprintf(err, errlen, "render: out of memory for a %dx%d image", w, h);
            return -1;
        }
        free(ctx->buf);
        ctx->buf = nb;
        ctx->buf_cap_px = (int)need;
    }
    if (!OSMesaMakeCurrent(ctx->osm, ctx->buf, GL_UNSIGNED_BYTE, w, h)) {
        if (err && errlen)
            snprintf(err, errlen, "render: OSMesaMakeCurrent refused a %dx%d buffer", w, h);
        ctx->buf_w = ctx->buf_h = 0;
        return -1;
    }
    ctx->buf_w = w;
    ctx->buf_h = h;
    return 0;
}

/* Instance data goes to a storage buffer the vertex shader reads by gl_VertexID / 6 (see
 * shaders/seg.vert); a core profile still needs a vertex array object bound to draw. */
static void setup_vao(render_prog *p) {
    glGenVertexArrays(1, &p->vao);
    glGenBuffers(1, &p->vbo);
}

render_ctx *render_create(const render_config *cfg, char *err, size_t errlen) {
    if (cfg->width < 16 || cfg->height < 16 || cfg->width > 8192 || cfg->height > 8192) {
        if (err && errlen)
            snprintf(err, errlen, "render: image size %dx%d outside 16..8192 pixels", cfg->width,
                     cfg->height);
        return NULL;
    }
    render_ctx *ctx = calloc(1, sizeof *ctx);
    if (!ctx) {
        if (err && errlen) snprintf(err, errlen, "render: out of memory");
        return NULL;
    }
    ctx->cfg = *cfg;
    for (int k = 0; k < RENDER_KIND_N; k++) ctx->arr[k].floats = prog_floats[k];

    /* The font first: it is the likeliest user error and needs no GL. */
    ctx->font = text_font_open(cfg->font_path, err, errlen);
    if (!ctx->font) goto fail;

    if (cfg->gl_threads > 0) {
        char n[16];
        snprintf(n, sizeof n, "%d", cfg->gl_threads);
        setenv("LP_NUM_THREADS", n, 0); /* only if the user has not set it */
    }
    const int attribs[] = {OSMESA_FORMAT,
                           OSMESA_RGBA,
                           OSMESA_DEPTH_BITS,
                           0,
                           OSMESA_PROFILE,
                           OSMESA_CORE_PROFILE,
                           OSMESA_CONTEXT_MAJOR_VERSION,
                           4,
                           OSMESA_CONTEXT_MINOR_VERSION,
                           5,
                           0};
    ctx->osm = OSMesaCreateContextAttribs(attribs, NULL);
    if (!ctx->osm) {
        if (err && errlen)
            snprintf(err, errlen,
                     "render: no GL context: OSMesaCreateContextAttribs(GL 4.5 core) failed "
                     "(is libosmesa6 installed, and GALLIUM_DRIVER unset or llvmpipe?)");
        goto fail;
    }
    if (make_current(ctx, cfg->width, cfg->height, err, errlen)) goto fail;
    const char *ver = (const char *)glGetString(GL_VERSION);
    if (!ver) {
        if (err && errlen)
            snprintf(err, errlen, "render: no GL context: glGetString(GL_VERSION) is NULL "
                                  "(link -lOSMesa alone, never with -lGL)");
        goto fail;
    }
    for (int k = 0; k < RENDER_KIND_N; k++) {
        render_prog *p = &ctx->prog[k];
        p->prog = render_shader_load(cfg->shader_dir, prog_names[k], err, errlen);
        if (!p->prog) goto fail;
        p->u_viewport = glGetUniformLocation(p->prog, "u_viewport");
        setup_vao(p);
    }
    int asz, y0, y1;
    const unsigned char *atlas = text_font_atlas(ctx->font, &asz, &y0, &y1);
    glGenTextures(1, &ctx->atlas_tex);
    glBindTexture(GL_TEXTURE_2D, ctx->atlas_tex);
    glPixelStorei(GL_UNPACK_ALIGNMENT, 1);
    glTexImage2D(GL_TEXTURE_2D, 0, GL_R8, asz, asz, 0, GL_RED, GL_UNSIGNED_BYTE, atlas);
    glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_MIN_FILTER, GL_LINEAR);
    glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_MAG_FILTER, GL_LINEAR);
    glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_WRAP_S, GL_CLAMP_TO_EDGE);
    glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_WRAP_T, GL_CLAMP_TO_EDGE);
    glUseProgram(ctx->prog[RENDER_KIND_TEXT].prog);
    glUniform1i(glGetUniformLocation(ctx->prog[RENDER_KIND_TEXT].prog, "u_atlas"), 0);
    GLenum e = glGetError();
    if (e != GL_NO_ERROR) {
        if (err && errlen) snprintf(err, errlen, "render: GL error 0x%x during setup", e);
        goto fail;
    }
    return ctx;
fail:
    render_destroy(ctx);
    return NULL;
}

void render_destroy(render_ctx *ctx) {
    if (!ctx) return;
    if (ctx->osm) {
        if (ctx->buf_w) {
            for (int k = 0; k < RENDER_KIND_N; k++) {
                render_prog *p = &ctx->prog[k];
                if (p->vbo) glDeleteBuffers(1, &p->vbo);
                if (p->vao) glDeleteVertexArrays(1, &p->vao);
                if (p->prog) glDeleteProgram(p->prog);
            }
            if (ctx->atlas_tex) glDeleteTextures(1, &ctx->atlas_tex);
        }
        OSMesaMakeCurrent(NULL, NULL, GL_UNSIGNED_BYTE, 0, 0);
        OSMesaDestroyContext(ctx->osm);
    }
    text_font_close(ctx->font);
    for (int k = 0; k < RENDER_KIND_N; k++) free(ctx->arr[k].data);
    free(ctx->cmds);
    free(ctx->tcmds);
    free(ctx->buf);
    free(ctx->rgb);
    free(ctx->scratch);
    free(ctx);
}

int render_begin(render_ctx *ctx, int w, int h, render_rgba bg, char *err, size_t errlen) {
    if (w < 1 || h < 1 || w > 8192 || h > 8192) {
        if (err && errlen) snprintf(err, errlen, "render: image size %dx%d outside 1..8192", w, h);
        return -1;
    }
    if (make_current(ctx, w, h, err, errlen)) return -1;
    ctx->w = w;
    ctx->h = h;
    ctx->rgb_valid = 0;
    text_font_trim(ctx->font);
    for (int k = 0; k < RENDER_KIND_N; k++) ctx->arr[k].n = 0;
    ctx->n_cmds = ctx->n_tcmds = 0;
    ctx->clip = 0;
    ctx->oom = 0;
    glViewport(0, 0, w, h);
    glDisable(GL_SCISSOR_TEST);
    glClearColor(bg.r, bg.g, bg.b, 1.0f);
    glClear(GL_COLOR_BUFFER_BIT);
    return 0;
}

static void upload_atlas(render_ctx *ctx) {
    int asz, y0, y1;
    const unsigned char *atlas = text_font_atlas(ctx->font, &asz, &y0, &y1);
    if (y1 <= y0) return;
    glBindTexture(GL_TEXTURE_2D, ctx->atlas_tex);
    glPixelStorei(GL_UNPACK_ALIGNMENT, 1);
    glTexSubImage2D(GL_TEXTURE_2D, 0, 0, y0, asz, y1 - y0, GL_RED, GL_UNSIGNED_BYTE,
                    atlas + (size_t)y0 * (size_t)asz);
}

int render_end(render_ctx *ctx, char *err, size_t errlen) {
    if (ctx->oom) {
        if (err && errlen) snprintf(err, errlen, "render: out of memory while drawing");
        return -1;
    }
    upload_atlas(ctx);
    glEnable(GL_BLEND);
    glBlendFuncSeparate(GL_SRC_ALPHA, GL_ONE_MINUS_SRC_ALPHA, GL_ONE, GL_ONE_MINUS_SRC_ALPHA);
    glDisable(GL_DEPTH_TEST);
    glDisable(GL_CULL_FACE);
    for (int k = 0; k < RENDER_KIND_N; k++) {
        render_prog *p = &ctx->prog[k];
        render_array *a = &ctx->arr[k];
        glUseProgram(p->prog);
        glUniform2f(p->u_viewport, (float)ctx->w, (float)ctx->h);
        if (!a->n) continue;
        size_t bytes = (size_t)a->n * (size_t)a->floats * sizeof(float);
        glBindBuffer(GL_SHADER_STORAGE_BUFFER, p->vbo);
        if (bytes > p->vbo_bytes) {
            glBufferData(GL_SHADER_STORAGE_BUFFER, (GLsizeiptr)bytes, a->data, GL_STREAM_DRAW);
            p->vbo_bytes = bytes;
        } else {
            glBufferSubData(GL_SHADER_STORAGE_BUFFER, 0, (GLsizeiptr)bytes, a->data);
        }
    }
    glActiveTexture(GL_TEXTURE0);
    glBindTexture(GL_TEXTURE_2D, ctx->atlas_tex);
    int cur = -1;
    for (int i = 0; i < ctx->n_cmds + ctx->n_tcmds; i++) {
        const render_cmd *c = i < ctx->n_cmds ? &ctx->cmds[i] : &ctx->tcmds[i - ctx->n_cmds];
        if (c->kind != cur) {
            glUseProgram(ctx->prog[c->kind].prog);
            glBindVertexArray(ctx->prog[c->kind].vao);
            glBindBufferBase(GL_SHADER_STORAGE_BUFFER, 0, ctx->prog[c->kind].vbo);
            cur = c->kind;
        }
        if (c->clip) {
            glEnable(GL_SCISSOR_TEST);
            glScissor(c->cx, c->cy, c->cw, c->ch);
        } else {
            glDisable(GL_SCISSOR_TEST);
        }
        glDrawArrays(GL_TRIANGLES, 6 * c->first, 6 * c->count);
    }
    glBindVertexArray(0);
    glDisable(GL_SCISSOR_TEST);
    glFinish();
    GLenum e = glGetError();
    if (e != GL_NO_ERROR) {
        if (err && errlen) snprintf(err, errlen, "render: GL error 0x%x while drawing", e);
        return -1;
    }
    return 0;
}

void render_pack_rgb(const render_ctx *ctx, unsigned char *dst) {
    const unsigned char *s = ctx->buf;
    size_t n = (size_t)ctx->w * (size_t)ctx->h;
    for (size_t i = 0; i < n; i++) {
        dst[0] = s[0];
        dst[1] = s[1];
        dst[2] = s[2];
        dst += 3;
        s += 4;
    }
}

void render_readback(render_ctx *ctx) {
    if (ctx->rgb_valid) return;
    size_t need = (size_t)ctx->w * (size_t)ctx->h * 3;
    if (need > ctx->rgb_cap) {
        unsigned char *nb = realloc(ctx->rgb, need);
        if (!nb) return;
        ctx->rgb = nb;
        ctx->rgb_cap = need;
    }
    render_pack_rgb(ctx, ctx->rgb);
    ctx->rgb_valid = 1;
}

const unsigned char *render_pixels(render_ctx *ctx, int *stride) {
    render_readback(ctx);
    if (stride) *stride = ctx->w * 3;
    return ctx->rgb_valid ? ctx->rgb : NULL;
}

int render_reconfigure(render_ctx *ctx, const render_config *cfg, char *err, size_t errlen) {
    if (strcmp(cfg->font_path, ctx->cfg.font_path) ||
        strcmp(cfg->shader_dir, ctx->cfg.shader_dir)) {
        if (err && errlen)
            snprintf(err, errlen, "render: font and shader folder need a new context "
                                  "(render_destroy + render_create)");
        return -1;
    }
    if (cfg->width < 16 || cfg->height < 16 || cfg->width > 8192 || cfg->height > 8192) {
        if (err && errlen)
            snprintf(err, errlen, "render: image size %dx%d outside 16..8192 pixels", cfg->width,
                     cfg->height);
        return -1;
    }
    ctx->cfg = *cfg;
    return 0;
}

void render_size(const render_ctx *ctx, int *width, int *height) {
    if (width) *width = ctx->w;
    if (height) *height = ctx->h;
}

int render_write_png(render_ctx *ctx, const char *path, char *err, size_t errlen) {
    int stride;
    const unsigned char *px = render_pixels(ctx, &stride);
    if (!px) {
        if (err && errlen) snprintf(err, errlen, "render: nothing drawn (or out of memory)");
        return -1;
    }
    return png_write_rgb_atomic(path, px, ctx->w, ctx->h, stride, ctx->cfg.png_level, err, errlen);
}
