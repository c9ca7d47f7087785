/* test_render_gallery.c - render snapshots of the gallery: every scene file in scenes/gallery/ whose
 * name does not start with "_" (nor shear.scene, made by regolith strength and tested by
 * test_render_shear_card.c) runs as its tiny variant (the overrides of its own [snapshot]
 * section: a few hundred grains, a few frames at 320x180) through ./regolith, as a user runs
 * it, and its last frame is compared with tests/golden/gallery_<file name>.png within the
 * tolerance of test_render_snapshot.c: every channel within 3 levels and at most 0.5 % of the
 * pixels different at all (llvmpipe differs by a level or two between CPUs).
 *
 * The comparison covers the whole chain a gallery scene goes through: the scene file, the bed's
 * deposition, walls and gates, both worlds of compare, the probes in the plot panel, the
 * labels and the renderer. A scene without a [snapshot] section, or without its golden image,
 * fails with a message that says how to add one; so does a scene that colours its grains by a
 * quantity (rotation) without the colour bar that is its key.
 *
 * REGOLITH_UPDATE_GOLDEN=1 (what `make snapshots` sets) writes the goldens that are missing or
 * changed and says what changed instead of failing. REGOLITH_GOLDEN_DIR overrides tests/golden;
 * REGOLITH_GALLERY_DIR overrides scenes/gallery. A failing comparison leaves the frame it got in
 * build/tests/gallery_<name>.actual.png.
 */
#include "test_render_util.h"

#include <sys/wait.h>

#include "png_write.h"
#include "scene.h"

#define MAX_DIFF 3
#define MAX_SHARE 0.005
#define MAX_SCENES 32

static const char *golden_dir(void) {
    const char *d = getenv("REGOLITH_GOLDEN_DIR");
    return d && *d ? d : "tests/golden";
}

static const char *gallery_dir(void) {
    const char *d = getenv("REGOLITH_GALLERY_DIR");
    return d && *d ? d : "scenes/gallery";
}

static int updating(void) {
    const char *u = getenv("REGOLITH_UPDATE_GOLDEN");
    return u && *u && strcmp(u, "0");
}

/* The name a scene's golden image takes: its file name without folder and ".scene". */
static void scene_stem(const char *path, char *out, size_t n) {
    const char *b = strrchr(path, '/');
    b = b ? b + 1 : path;
    size_t l = strlen(b);
    if (l > 6 && !strcmp(b + l - 6, ".scene")) l -= 6;
    snprintf(out, n, "%.*s", (int)l, b);
}

/* Runs a shell command, its output into out (n bytes); returns its exit status. */
static int run_cmd(const char *cmd, char *out, size_t n) {
    char full[8400];
    snprintf(full, sizeof full, "{ %s; } 2>&1", cmd);
    FILE *p = popen(full, "r");
    if (!p) return -1;
    size_t got = fread(out, 1, n - 1, p);
    out[got] = 0;
    int st = pclose(p);
    return WIFEXITED(st) ? WEXITSTATUS(st) : -1;
}

/* The command that runs the scene's tiny variant into dir: the movie off first (a snapshot
 * is one frame), then the scene's own [snapshot] overrides, which may say otherwise.
 * Returns -1 when a value cannot be quoted for the shell or the command does not fit. */
static int snapshot_command(const scene *s, const char *path, const char *dir, char *cmd,
                            size_t n) {
    size_t u = (size_t)snprintf(
        cmd, n, "./regolith run '%s' -o '%s' --quiet --set render.movie=none", path, dir);
    for (int i = 0; i < s->n_snapshot && u < n; i++) {
        const scene_kv *kv = &s->snapshot[i];
        if (strchr(kv->key, '\'') || strchr(kv->value, '\'')) return -1;
        u += (size_t)snprintf(cmd + u, n - u, " --set '%s=%s'", kv->key, kv->value);
    }
    return u < n ? 0 : -1;
}

/* The highest-numbered frame_NNNNN.png in dir into out; -1 when there is none. */
static int last_frame(const char *dir, char *out, size_t n) {
    DIR *d = opendir(dir);
    if (!d) return -1;
    long best = -1;
    struct dirent *e;
    while ((e = readdir(d))) {
        long k;
        char tail[8];
        if (sscanf(e->d_name, "frame_%5ld%7s", &k, tail) == 2 && !strcmp(tail, ".png") && k > best)
            best = k;
    }
    closedir(d);
    if (best < 0) return -1;
    snprintf(out, n, "%s/frame_%05ld.png", dir, best);
    return 0;
}

static int copy_file(const char *from, const char *to) {
    size_t len;
    char *b = test_read_file(from, &len);
    if (!b) return -1;
    char tmp[1100];
    snprintf(tmp, sizeof tmp, "%s.tmp", to);
    FILE *f = fopen(tmp, "wb");
    int ok = f && fwrite(b, 1, len, f) == len;
    if (f && fclose(f)) ok = 0;
    free(b);
    if (!ok || rename(tmp, to)) {
        unlink(tmp);
        return -1;
    }
    return 0;
}

static int say_why(char *msg, size_t n, const char *fmt, ...) __attribute__((format(printf, 3, 4)));
static int say_why(char *msg, size_t n, const char *fmt, ...) {
    va_list ap;
    va_start(ap, fmt);
    vsnprintf(msg, n, fmt, ap);
    va_end(ap);
    return -1;
}

/* Compares the frame at got with golden NAME in gdir (say: print what an update did). 0 when it matches (or, updating, when
 * the golden was written); otherwise -1 with the reason in msg, which says what to do. */
static int compare_golden(const char *got, const char *gdir, const char *name, int update, int say,
                          char *msg, size_t n) {
    char path[1024];
    snprintf(path, sizeof path, "%s/gallery_%s.png", gdir, name);
    int w, h, gw = 0, gh = 0;
    unsigned char *a = trt_read_png(got, &w, &h);
    if (!a) return say_why(msg, n, "%s: cannot read the frame the run wrote", got);
    unsigned char *g = trt_read_png(path, &gw, &gh);
    int rc = 0;
    if (update) {
        trt_diff d = {0, 0};
        if (g && gw == w && gh == h) d = trt_compare(a, g, w, h, 3 * w);
        if (!g || gw != w || gh != h || d.max_diff > 0) {
            if (copy_file(got, path))
                rc = say_why(msg, n, "%s: cannot write the golden image", path);
            else if (say && !g)
                printf("snapshot gallery_%-14s new (%dx%d)\n", name, w, h);
            else if (say)
                printf("snapshot gallery_%-14s changed: max channel diff %d, %.3f %% of pixels "
                       "differ\n",
                       name, d.max_diff, 100.0 * d.share_diff);
        } else if (say) {
            printf("snapshot gallery_%-14s unchanged\n", name);
        }
    } else if (!g) {
        rc = say_why(
            msg, n,
            "no golden image %s for this scene: create it with `make snapshots` "
            "(REGOLITH_UPDATE_GOLDEN=1 build/tests/test_render_gallery), look at it, and commit it",
            path);
    } else if (gw != w || gh != h) {
        rc = say_why(
            msg, n,
            "golden %s is %dx%d, the frame is %dx%d: run `make snapshots` if the [snapshot] "
            "size changed on purpose",
            path, gw, gh, w, h);
    } else {
        trt_diff d = trt_compare(a, g, w, h, 3 * w);
        if (d.max_diff > MAX_DIFF || d.share_diff > MAX_SHARE)
            rc = say_why(
                msg, n,
                "max channel diff %d (allowed %d), %.3f %% of pixels differ (allowed %.2f %%)",
                d.max_diff, MAX_DIFF, 100.0 * d.share_diff, 100.0 * MAX_SHARE);
    }
    free(a);
    free(g);
    return rc;
}

/* A card that colours its grains by a quantity (colouring = rotation or rotation_increment)
 * shows the colour bar that reads it: the colourbar layer, with the disks. 0, or -1 with why. */
static int colour_key_shown(const scene *s, char *msg, size_t n) {
    render_config cfg;
    render_config_defaults(&cfg);
    char err[512];
    for (int i = 0; i < s->n_render; i++)
        if (render_config_set(&cfg, s->render[i].key, s->render[i].value, err, sizeof err))
            return say_why(msg, n, "%s", err);
    if (cfg.colouring != RENDER_COLOUR_PLAIN && (cfg.layers & RENDER_LAYER_DISKS) &&
        !(cfg.layers & RENDER_LAYER_COLORBAR))
        return say_why(msg, n,
                       "its grains are coloured by a quantity ([render] colouring) but the "
                       "frame has no key for it: add colourbar to [render] layers");
    return 0;
}

/* One gallery scene: its tiny variant against its golden. */
static void test_scene_snapshot(void **state) {
    const char *path = *state;
    char name[256], err[1024];
    scene_stem(path, name, sizeof name);
    scene *s = malloc(sizeof *s);
    assert_non_null(s);
    if (scene_load(path, NULL, 0, s, err, sizeof err)) {
        free(s);
        print_error("%s\n", err);
        fail();
    }
    if (s->n_snapshot == 0) {
        free(s);
        print_error(
            "%s has no [snapshot] section: give it the overrides of a tiny variant, one a line "
            "(section.key = value: a few hundred grains, a few frames at 320x180), as "
            "scenes/gallery/hopper.scene does\n",
            path);
        fail();
    }
    char dir[256], cmd[8192], out[8192], frame[1100], msg[1200];
    if (colour_key_shown(s, msg, sizeof msg)) {
        free(s);
        print_error("%s: %s\n", path, msg);
        fail();
    }
    trt_tmpdir(dir, sizeof dir);
    int bad = snapshot_command(s, path, dir, cmd, sizeof cmd);
    free(s);
    if (bad) {
        trt_rmtree(dir);
        print_error("%s: a [snapshot] value holds a quote or the command is too long\n", path);
        fail();
    }
    if (run_cmd(cmd, out, sizeof out) != 0) {
        trt_rmtree(dir);
        print_error("%s: the tiny variant failed:\n%s\n%s\n", path, cmd, out);
        fail();
    }
    if (last_frame(dir, frame, sizeof frame)) {
        trt_rmtree(dir);
        print_error("%s: the tiny variant wrote no frame (%s)\n", path, cmd);
        fail();
    }
    bad = compare_golden(frame, golden_dir(), name, updating(), 1, msg, sizeof msg);
    if (bad) {
        char keep[512];
        snprintf(keep, sizeof keep, "build/tests/gallery_%s.actual.png", name);
        copy_file(frame, keep);
        print_error(
            "%s: %s; the frame it got is %s. If the change is intended, run `make snapshots`.\n"
            "  (the run: %s)\n",
            path, msg, keep, cmd);
    }
    trt_rmtree(dir);
    if (bad) fail();
}

/* The mechanism itself: with an empty golden folder a scene's snapshot fails with a message that
 * says how to make the golden, and the update mode writes it, after which it matches. */
static void test_missing_golden_says_how(void **state) {
    (void)state;
    char dir[256], frame[512], msg[1200];
    trt_tmpdir(dir, sizeof dir);
    snprintf(frame, sizeof frame, "%s/frame_00000.png", dir);
    unsigned char px[4 * 3 * 3];
    for (size_t i = 0; i < sizeof px; i++) px[i] = (unsigned char)(17 * i);
    char err[256];
    assert_int_equal(png_write_rgb_atomic(frame, px, 4, 3, 12, 1, err, sizeof err), 0);
    assert_int_equal(compare_golden(frame, dir, "none", 0, 0, msg, sizeof msg), -1);
    if (!strstr(msg, "make snapshots")) {
        print_error("the message does not say how to create the golden: %s\n", msg);
        fail();
    }
    assert_int_equal(compare_golden(frame, dir, "none", 1, 0, msg, sizeof msg), 0);
    assert_int_equal(compare_golden(frame, dir, "none", 0, 0, msg, sizeof msg), 0);
    /* one pixel 10 levels off in a 12-pixel picture: beyond both limits */
    px[0] = (unsigned char)(px[0] + 10);
    assert_int_equal(png_write_rgb_atomic(frame, px, 4, 3, 12, 1, err, sizeof err), 0);
    assert_int_equal(compare_golden(frame, dir, "none", 0, 0, msg, sizeof msg), -1);
    trt_rmtree(dir);
}

/* The gallery's scenes, sorted, names starting with "_" left out (parts and drafts). */
static int gallery_scenes(char paths[][512], int max) {
    DIR *d = opendir(gallery_dir());
    if (!d) return 0;
    int n = 0;
    struct dirent *e;
    while ((e = readdir(d)) && n < max) {
        size_t l = strlen(e->d_name);
        if (e->d_name[0] == '_' || e->d_name[0] == '.' || l < 7 ||
            strcmp(e->d_name + l - 6, ".scene"))
            continue;
        /* the shear box's card is made by regolith strength, not run: test_render_shear_card */
        if (!strcmp(e->d_name, "shear.scene")) continue;
        snprintf(paths[n++], 512, "%s/%s", gallery_dir(), e->d_name);
    }
    closedir(d);
    for (int i = 1; i < n; i++)
        for (int j = i; j > 0 && strcmp(paths[j - 1], paths[j]) > 0; j--) {
            char t[512];
            memcpy(t, paths[j], sizeof t);
            memcpy(paths[j], paths[j - 1], sizeof t);
            memcpy(paths[j - 1], t, sizeof t);
        }
    return n;
}

int main(void) {
    static char paths[MAX_SCENES][512];
    const int n = gallery_scenes(paths, MAX_SCENES);
    if (n == 0) {
        fprintf(stderr, "test_render_gallery: no scenes in %s (run from the top folder)\n",
                gallery_dir());
        return 1;
    }
    struct CMUnitTest tests[MAX_SCENES + 1];
    tests[0] = (struct CMUnitTest)cmocka_unit_test(test_missing_golden_says_how);
    for (int i = 0; i < n; i++)
        tests[i + 1] = (struct CMUnitTest){paths[i], test_scene_snapshot, NULL, NULL, paths[i]};
    return _cmocka_run_group_tests("gallery snapshots", tests, (size_t)n + 1, NULL, NULL);
}
