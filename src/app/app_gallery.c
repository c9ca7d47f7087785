/* app_gallery.c - `regolith gallery [-o DIR] SCENE...`: the static page DIR/index.html of a
 * gallery whose scenes have already run into DIR/<scene name>/ (tools/gallery.sh runs them).
 *
 * Each scene gets a card: its title ([render] title, else its name), its poster (poster.png)
 * linked to its clip (movie.mp4, a <video> when the file is there), its caption ([render]
 * caption) and the table of its checks from checks.json: what was measured, the value, what
 * was expected (the formula it comes from), the tolerance and the verdict. Files are linked
 * relative to DIR, so the folder can be copied or served as it is. */
#include <cJSON.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>

#include "app.h"
#include "io_atomic.h"

static void html(FILE *f, const char *s) {
    for (; *s; s++) {
        if (*s == '<') fputs("&lt;", f);
        else if (*s == '>') fputs("&gt;", f);
        else if (*s == '&') fputs("&amp;", f);
        else if (*s == '"') fputs("&quot;", f);
        else if (*s == '\'') fputs("&#39;", f);
        else fputc(*s, f);
    }
}

static const char *render_key(const scene *s, const char *key) {
    for (int i = 0; i < s->n_render; i++)
        if (!strcmp(s->render[i].key, key)) return s->render[i].value;
    return NULL;
}

/* The scene's folder in the gallery: its file name without .scene (tools/gallery.sh runs
 * scenes/gallery/NAME.scene into DIR/NAME/). */
static void folder_of(const char *path, char *buf, size_t n) {
    const char *b = strrchr(path, '/');
    b = b ? b + 1 : path;
    size_t l = strlen(b);
    if (l > 6 && !strcmp(b + l - 6, ".scene")) l -= 6;
    snprintf(buf, n, "%.*s", (int)l, b);
}

/* Without [render] caption, the first paragraph of the scene file's opening comment (its own
 * description), joined into one line. */
static void comment_caption(const char *path, char *buf, size_t n) {
    buf[0] = 0;
    FILE *in = fopen(path, "r");
    if (!in) return;
    char line[512];
    size_t used = 0;
    while (fgets(line, sizeof line, in) && line[0] == '#') {
        char *t = line + 1;
        while (*t == ' ') t++;
        t[strcspn(t, "\r\n")] = 0;
        if (!*t) break; /* the paragraph ends at an empty comment line */
        int w = snprintf(buf + used, n - used, "%s%s", used ? " " : "", t);
        if (w < 0 || (size_t)w >= n - used) break;
        used += (size_t)w;
    }
    fclose(in);
}

static int exists(const char *dir, const char *name, const char *file) {
    char p[1400];
    snprintf(p, sizeof p, "%s/%s/%s", dir, name, file);
    return access(p, R_OK) == 0;
}

static void num(FILE *f, const cJSON *v) {
    if (cJSON_IsNumber(v)) fprintf(f, "%.4g", v->valuedouble);
    else fputs("&mdash;", f);
}

/* DIR/NAME/FILE parsed as JSON, or NULL (missing or unreadable). */
static cJSON *read_json(const char *dir, const char *name, const char *file) {
    char p[1400];
    snprintf(p, sizeof p, "%s/%s/%s", dir, name, file);
    FILE *in = fopen(p, "rb");
    if (!in) return NULL;
    char *text = NULL;
    size_t n = 0, cap = 0;
    for (;;) {
        if (n + 4096 + 1 > cap) {
            cap = cap ? 2 * cap : 8192;
            char *t = realloc(text, cap);
            if (!t) break;
            text = t;
        }
        size_t got = fread(text + n, 1, 4096, in);
        n += got;
        if (got == 0) break;
    }
    fclose(in);
    cJSON *root = text ? (text[n] = 0, cJSON_Parse(text)) : NULL;
    free(text);
    return root;
}

/* A biaxial scene's measurements from its summary.json: per test, the environment, the
 * peak and residual friction angles and the peak deviator stress. 1 if written. */
static int biaxial_table(FILE *f, const char *dir, const char *name) {
    cJSON *root = read_json(dir, name, "summary.json");
    const cJSON *arr = cJSON_GetObjectItemCaseSensitive(root, "tests");
    if (!cJSON_IsArray(arr)) {
        cJSON_Delete(root);
        return 0;
    }
    fputs("<table><tr><th>measured</th><th>environment</th><th>&sigma;<sub>3</sub> (kPa)</th>"
          "<th>peak q (kPa)</th><th>peak &phi; (&deg;)</th><th>residual &phi; (&deg;)</th></tr>\n", f);
    const cJSON *t;
    cJSON_ArrayForEach(t, arr) {
        const cJSON *env = cJSON_GetObjectItemCaseSensitive(t, "environment");
        const cJSON *s3 = cJSON_GetObjectItemCaseSensitive(t, "sigma3"), *q = cJSON_GetObjectItemCaseSensitive(t, "peak_q");
        fputs("<tr><td>biaxial test</td><td>", f);
        html(f, cJSON_IsString(env) ? env->valuestring : "");
        fputs("</td><td>", f);
        if (cJSON_IsNumber(s3)) fprintf(f, "%.3g", s3->valuedouble / 1e3);
        fputs("</td><td>", f);
        if (cJSON_IsNumber(q)) fprintf(f, "%.3g", q->valuedouble / 1e3);
        fputs("</td><td>", f);
        num(f, cJSON_GetObjectItemCaseSensitive(t, "peak_phi_deg"));
        fputs("</td><td>", f);
        num(f, cJSON_GetObjectItemCaseSensitive(t, "residual_phi_deg"));
        fputs("</td></tr>\n", f);
    }
    fputs("</table>\n", f);
    cJSON_Delete(root);
    return 1;
}

/* The checks table of one scene from its checks.json; a note when there is none. */
static void checks_table(FILE *f, const char *dir, const char *name) {
    cJSON *root = read_json(dir, name, "checks.json");
    if (!root) {
        if (!biaxial_table(f, dir, name)) fputs("<p class=\"none\">No checks were recorded for this scene.</p>\n", f);
        return;
    }
    const cJSON *arr = cJSON_GetObjectItemCaseSensitive(root, "checks");
    if (!cJSON_IsArray(arr)) {
        fputs("<p class=\"none\">checks.json could not be read.</p>\n", f);
        cJSON_Delete(root);
        return;
    }
    fputs("<table><tr><th>check</th><th>environment</th><th>measured</th><th>expected</th><th>tolerance</th>"
          "<th></th></tr>\n", f);
    const cJSON *c;
    cJSON_ArrayForEach(c, arr) {
        const cJSON *nm = cJSON_GetObjectItemCaseSensitive(c, "name"), *env = cJSON_GetObjectItemCaseSensitive(c, "env"),
                    *fo = cJSON_GetObjectItemCaseSensitive(c, "formula"), *un = cJSON_GetObjectItemCaseSensitive(c, "unit"),
                    *st = cJSON_GetObjectItemCaseSensitive(c, "stat");
        const int pass = cJSON_IsTrue(cJSON_GetObjectItemCaseSensitive(c, "pass"));
        const char *unit = cJSON_IsString(un) ? un->valuestring : "";
        fprintf(f, "<tr class=\"%s\"><td>", pass ? "pass" : "fail");
        html(f, cJSON_IsString(nm) ? nm->valuestring : "?");
        if (cJSON_IsString(st)) {
            fputs(" <span class=\"stat\">(", f);
            html(f, st->valuestring);
            fputs(")</span>", f);
        }
        fputs("</td><td>", f);
        html(f, cJSON_IsString(env) ? env->valuestring : "");
        fputs("</td><td>", f);
        num(f, cJSON_GetObjectItemCaseSensitive(c, "value"));
        fprintf(f, " %s</td><td>", unit);
        num(f, cJSON_GetObjectItemCaseSensitive(c, "expect"));
        if (cJSON_IsString(fo) && fo->valuestring[0]) {
            fputs(" <span class=\"formula\">= ", f);
            html(f, fo->valuestring);
            fputs("</span>", f);
        }
        fputs("</td><td>&plusmn; ", f);
        num(f, cJSON_GetObjectItemCaseSensitive(c, "tolerance"));
        fprintf(f, "</td><td>%s</td></tr>\n", pass ? "&#10003; pass" : "&#10007; fail");
    }
    fputs("</table>\n", f);
    cJSON_Delete(root);
}

static const char page_head[] =
    "<!DOCTYPE html>\n<html lang=\"en\">\n<head>\n<meta charset=\"utf-8\">\n"
    "<title>regolith gallery: Earth and Moon side by side</title>\n<style>\n"
    "body{font-family:DejaVu Sans,Helvetica,Arial,sans-serif;margin:2em auto;max-width:1100px;color:#222;"
    "background:#f7f5f0}\n"
    "h1{font-weight:normal}\n.card{background:#fff;border:1px solid #ddd;border-radius:6px;padding:1em 1.4em;"
    "margin:1.5em 0}\n"
    ".card img,.card video{width:100%;height:auto;border:1px solid #ccc}\n.caption{font-size:1.05em;"
    "line-height:1.45}\n"
    "table{border-collapse:collapse;margin-top:.6em;width:100%}\nth,td{text-align:left;padding:.3em .6em;"
    "border-bottom:1px solid #eee}\n"
    "tr.pass td:last-child{color:#0a7a3a;font-weight:bold}\ntr.fail td:last-child{color:#b2182b;"
    "font-weight:bold}\n"
    ".formula,.stat,.none{color:#666}\n.earth{color:#0072B2}\n.moon{color:#D55E00}\n</style>\n</head>\n<body>\n"
    "<h1>regolith gallery: <span class=\"earth\">Earth</span> and <span class=\"moon\">Moon</span> side by "
    "side</h1>\n"
    "<p>Each experiment runs in both environments at once, from the same grains, and measures the quantity it "
    "is about; the table under it compares the measurement with the physics a textbook gives.</p>\n";

static const char usage_gallery[] =
    "Usage: regolith gallery [-o DIR] SCENE...\n"
    "Write DIR/index.html (default frames/gallery): each scene's poster, clip, caption and checks,\n"
    "from the outputs the scenes have already written into DIR/<name>/ (make gallery runs them).\n"
    "\n"
    "  -o, --output=DIR  the gallery folder\n"
    "  -h, --help        this text\n"
    "\n"
    "Exit status: 0 done, 1 an output is missing or could not be written, 2 usage.\n";

int app_gallery_main(int argc, char **argv) {
    const char *dir = "frames/gallery";
    int first = 1;
    if (argc > 1 && (!strcmp(argv[1], "--help") || !strcmp(argv[1], "-h"))) {
        fputs(usage_gallery, stdout);
        return 0;
    }
    if (argc > 2 && !strcmp(argv[1], "-o")) dir = argv[2], first = 3;
    else if (argc > 1 && !strncmp(argv[1], "--output=", 9)) dir = argv[1] + 9, first = 2;
    if (first >= argc) {
        fputs(usage_gallery, stderr);
        return 2;
    }
    char path[1200], err[2048];
    snprintf(path, sizeof path, "%s/index.html", dir);
    io_file f;
    if (io_open(&f, path, err, sizeof err)) {
        fprintf(stderr, "regolith: %s\n", err);
        return 1;
    }
    fputs(page_head, f.fp);
    static scene s;
    int missing = 0;
    for (int i = first; i < argc; i++) {
        if (scene_load(argv[i], NULL, 0, &s, err, sizeof err)) {
            fprintf(stderr, "regolith: %s\n", err);
            io_abort(&f);
            return 1;
        }
        const char *title = render_key(&s, "title"), *caption = render_key(&s, "caption");
        char name[256], own[2048];
        folder_of(argv[i], name, sizeof name);
        if (!caption) {
            comment_caption(argv[i], own, sizeof own);
            if (own[0]) caption = own;
        }
        fputs("<div class=\"card\">\n<h2>", f.fp);
        html(f.fp, title ? title : name);
        fputs("</h2>\n", f.fp);
        if (!exists(dir, name, "poster.png")) {
            fprintf(stderr, "regolith: gallery: %s/%s/poster.png is missing (run the scene first)\n", dir, name);
            missing++;
        }
        if (exists(dir, name, "movie.mp4")) {
            fprintf(f.fp, "<video controls preload=\"none\" poster=\"%s/poster.png\" src=\"%s/movie.mp4\"></video>\n",
                    name, name);
        } else {
            fprintf(f.fp, "<img src=\"%s/poster.png\" alt=\"", name);
            html(f.fp, title ? title : name);
            fputs("\">\n", f.fp);
        }
        if (caption) {
            fputs("<p class=\"caption\">", f.fp);
            html(f.fp, caption);
            fputs("</p>\n", f.fp);
        }
        checks_table(f.fp, dir, name);
        fprintf(f.fp, "<p class=\"none\">Outputs: <a href=\"%s/\">%s/</a> (frames, CSVs, summary.json)</p>\n</div>\n",
                name, name);
    }
    fputs("</body>\n</html>\n", f.fp);
    if (io_commit(&f, err, sizeof err)) {
        fprintf(stderr, "regolith: %s\n", err);
        return 1;
    }
    printf("gallery: wrote %s (%d scene%s)\n", path, argc - first, argc - first == 1 ? "" : "s");
    return missing ? 1 : 0;
}
