/* render_config.c - the renderer's settings: defaults and the keys of a scene's [render]
 * section. Values are validated here, at parse time, so drawing never sees a bad one. */
#include "render.h"

#include <errno.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <strings.h>

#include "text_font.h"

/* Where Debian's fonts-dejavu-core puts the face, if fontconfig cannot say. */
#define DEFAULT_FONT "/usr/share/fonts/truetype/dejavu/DejaVuSans.ttf"

static void set_err(char *err, size_t errlen, const char *fmt, const char *a, const char *b) {
    if (err && errlen) snprintf(err, errlen, fmt, a, b);
}

static int copy_path(char *dst, const char *src) {
    size_t n = strlen(src);
    if (n == 0 || n >= RENDER_PATH_MAX) return -1;
    memcpy(dst, src, n + 1);
    return 0;
}

void render_config_defaults(render_config *cfg) {
    memset(cfg, 0, sizeof *cfg);
    cfg->width = 1280;
    cfg->height = 720;
    cfg->layers = RENDER_LAYER_ALL;
    cfg->colouring = RENDER_COLOUR_PLAIN;
    cfg->rotation_range = 0.5;
    cfg->increment_range = 0.02;
    cfg->png_level = 2;
    cfg->chain_scale = 1.0;
    cfg->gl_threads = 0;
    cfg->nice = 0; /* measured: at 10 the render threads starve on a busy machine and the
                     * simulation waits for them (56 ms a frame against 1.5 ms at 0) */
    cfg->fps = 30;
    cfg->poster = -1;
    if (text_font_find("DejaVu Sans", cfg->font_path, sizeof cfg->font_path)) copy_path(cfg->font_path, DEFAULT_FONT);
    const char *sd = getenv("REGOLITH_SHADERS");
    if (!sd || !*sd || copy_path(cfg->shader_dir, sd)) copy_path(cfg->shader_dir, "shaders");
}

static const struct {
    const char *name;
    unsigned bit;
} layer_names[] = {
    {"disks", RENDER_LAYER_DISKS},       {"chains", RENDER_LAYER_CHAINS},
    {"rotation", RENDER_LAYER_ROTATION}, {"walls", RENDER_LAYER_WALLS},
    {"labels", RENDER_LAYER_LABELS},     {"plot", RENDER_LAYER_PLOT},
    {"colorbar", RENDER_LAYER_COLORBAR}, {"colourbar", RENDER_LAYER_COLORBAR},
    {"legend", RENDER_LAYER_LEGEND},     {"all", RENDER_LAYER_ALL},
    {"none", 0},
};

int render_layers_parse(const char *text, unsigned *mask, char *err, size_t errlen) {
    unsigned m = 0;
    const char *p = text;
    int any = 0;
    while (*p) {
        while (*p == ' ' || *p == '\t' || *p == ',') p++;
        if (!*p) break;
        const char *s = p;
        while (*p && *p != ' ' && *p != '\t' && *p != ',') p++;
        size_t n = (size_t)(p - s);
        int found = 0;
        for (size_t i = 0; i < sizeof layer_names / sizeof layer_names[0]; i++) {
            if (strlen(layer_names[i].name) == n && strncasecmp(s, layer_names[i].name, n) == 0) {
                m |= layer_names[i].bit;
                found = 1;
                break;
            }
        }
        if (!found) {
            char word[64];
            snprintf(word, sizeof word, "%.*s", (int)(n < 60 ? n : 60), s);
            set_err(err, errlen,
                    "layers: unknown layer '%s' in '%s' (known: disks chains rotation walls "
                    "labels plot colorbar legend all none)",
                    word, text);
            return -1;
        }
        any = 1;
    }
    if (!any) {
        set_err(err, errlen, "layers: empty list '%s'%s (use 'none' for no layers)", text, "");
        return -1;
    }
    *mask = m;
    return 0;
}

static int parse_int(const char *v, long lo, long hi, long *out) {
    char *end;
    errno = 0;
    long x = strtol(v, &end, 10);
    while (*end == ' ' || *end == '\t') end++;
    if (errno || end == v || *end || x < lo || x > hi) return -1;
    *out = x;
    return 0;
}

static int parse_double(const char *v, double lo, double hi, double *out) {
    char *end;
    errno = 0;
    double x = strtod(v, &end);
    while (*end == ' ' || *end == '\t') end++;
    if (errno || end == v || *end || !isfinite(x) || x < lo || x > hi) return -1;
    *out = x;
    return 0;
}

int render_config_set(render_config *cfg, const char *key, const char *value, char *err,
                      size_t errlen) {
    long i;
    double d;
    if (!strcmp(key, "width") || !strcmp(key, "height")) {
        /* 64, not the 16 the GL context accepts: below 64 pixels a frame's labels and panels
         * do not fit in every layout, and a run would stop at its first frame. */
        if (parse_int(value, 64, 8192, &i)) {
            set_err(err, errlen, "%s: '%s' is not a whole number of pixels in 64..8192", key,
                    value);
            return -1;
        }
        if (key[0] == 'w') cfg->width = (int)i;
        else cfg->height = (int)i;
        return 0;
    }
    if (!strcmp(key, "layers")) return render_layers_parse(value, &cfg->layers, err, errlen);
    if (!strcmp(key, "colouring") || !strcmp(key, "coloring") || !strcmp(key, "colour") ||
        !strcmp(key, "color")) {
        if (!strcasecmp(value, "plain") || !strcasecmp(value, "none"))
            cfg->colouring = RENDER_COLOUR_PLAIN;
        else if (!strcasecmp(value, "rotation"))
            cfg->colouring = RENDER_COLOUR_ROTATION;
        else if (!strcasecmp(value, "rotation_increment") || !strcasecmp(value, "increment"))
            cfg->colouring = RENDER_COLOUR_ROTATION_INCREMENT;
        else {
            set_err(err, errlen,
                    "%s: unknown colouring '%s' (known: plain, rotation, rotation_increment)",
                    key, value);
            return -1;
        }
        return 0;
    }
    if (!strcmp(key, "rotation_range") || !strcmp(key, "increment_range")) {
        if (parse_double(value, 1e-9, 1e3, &d)) {
            set_err(err, errlen, "%s: '%s' is not a positive angle in radians", key, value);
            return -1;
        }
        if (key[0] == 'r') cfg->rotation_range = d;
        else cfg->increment_range = d;
        return 0;
    }
    if (!strcmp(key, "png_level")) {
        if (parse_int(value, 0, 9, &i)) {
            set_err(err, errlen, "%s: '%s' is not a zlib level 0..9 (2 is fast and small)", key,
                    value);
            return -1;
        }
        cfg->png_level = (int)i;
        return 0;
    }
    if (!strcmp(key, "font") || !strcmp(key, "font_path")) {
        if (copy_path(cfg->font_path, value)) {
            set_err(err, errlen, "%s: path '%s' is empty or too long", key, value);
            return -1;
        }
        return 0;
    }
    if (!strcmp(key, "shaders") || !strcmp(key, "shader_dir")) {
        if (copy_path(cfg->shader_dir, value)) {
            set_err(err, errlen, "%s: path '%s' is empty or too long", key, value);
            return -1;
        }
        return 0;
    }
    if (!strcmp(key, "gl_threads")) {
        if (parse_int(value, 0, 64, &i)) {
            set_err(err, errlen, "%s: '%s' is not a thread count 0..64 (0 = llvmpipe default)",
                    key, value);
            return -1;
        }
        cfg->gl_threads = (int)i;
        return 0;
    }
    if (!strcmp(key, "nice")) {
        if (parse_int(value, 0, 19, &i)) {
            set_err(err, errlen, "%s: '%s' is not a nice value 0..19", key, value);
            return -1;
        }
        cfg->nice = (int)i;
        return 0;
    }
    if (!strcmp(key, "chain_scale")) {
        if (parse_double(value, 0.01, 100, &d)) {
            set_err(err, errlen, "%s: '%s' is not a width factor in 0.01..100", key, value);
            return -1;
        }
        cfg->chain_scale = d;
        return 0;
    }
    if (!strcmp(key, "strain_interval") || !strcmp(key, "time_interval")) {
        if (parse_double(value, 1e-12, 1e12, &d)) {
            set_err(err, errlen, "%s: '%s' is not a positive number", key, value);
            return -1;
        }
        if (key[0] == 's') cfg->strain_interval = d;
        else cfg->time_interval = d;
        return 0;
    }
    if (!strcmp(key, "movie")) {
        if (strcmp(value, "mp4") && strcmp(value, "none")) {
            set_err(err, errlen, "%s: '%s': expected mp4 or none", key, value);
            return -1;
        }
        cfg->movie = value[0] == 'm';
        return 0;
    }
    if (!strcmp(key, "fps")) {
        long v;
        if (parse_int(value, 1, 120, &v)) {
            set_err(err, errlen, "%s: '%s' is not a frame rate in 1..120", key, value);
            return -1;
        }
        cfg->fps = (int)v;
        return 0;
    }
    if (!strcmp(key, "poster")) {
        if (parse_double(value, 0, 1e12, &d)) {
            set_err(err, errlen, "%s: '%s' is not a time (s) or axial strain >= 0", key, value);
            return -1;
        }
        cfg->poster = d;
        return 0;
    }
    if (!strcmp(key, "title") || !strcmp(key, "caption")) {
        char *dst = key[0] == 't' ? cfg->title : cfg->caption;
        size_t cap = key[0] == 't' ? sizeof cfg->title : sizeof cfg->caption;
        size_t n = strlen(value);
        if (n == 0 || n >= cap) {
            char lim[32];
            snprintf(lim, sizeof lim, "1 to %zu", cap - 1);
            set_err(err, errlen, "%s: give %s characters of text", key, lim);
            return -1;
        }
        memcpy(dst, value, n + 1);
        return 0;
    }
    set_err(err, errlen,
            "unknown [render] key '%s' (value '%s'; known: width height layers colouring "
            "rotation_range increment_range png_level font shaders gl_threads chain_scale "
            "nice strain_interval time_interval movie fps poster title caption)",
            key, value);
    return -1;
}
