/* app_paths.c - see app_paths.h. */
#include "app_paths.h"

#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>

/* The plugin in the build tree, relative to the program's folder (or absolute): the
 * Makefile passes its build folder. */
#ifndef REGOLITH_BUILD_PLUGIN
#define REGOLITH_BUILD_PLUGIN "build/regolith_render.so"
#endif

/* The folder the running program is in, without a trailing '/'. */
static int exe_dir(char *buf, size_t n) {
    char tmp[4096];
    ssize_t len = readlink("/proc/self/exe", tmp, sizeof tmp - 1);
    if (len <= 0) return -1;
    tmp[len] = 0;
    char *slash = strrchr(tmp, '/');
    if (!slash) return -1;
    *slash = 0;
    if ((size_t)snprintf(buf, n, "%s", tmp) >= n) return -1;
    return 0;
}

/* DIR/rel (or rel itself if it is absolute) into buf, if it exists. */
static int found(char *buf, size_t n, const char *dir, const char *rel, int mode) {
    int w = rel[0] == '/' ? snprintf(buf, n, "%s", rel) : snprintf(buf, n, "%s/%s", dir, rel);
    return w > 0 && (size_t)w < n && access(buf, mode) == 0;
}

static const char *env(const char *name) {
    const char *v = getenv(name);
    return v && *v ? v : NULL;
}

int app_path_plugin(char *buf, size_t n, char *err, size_t errlen) {
    const char *e = env("REGOLITH_PLUGIN");
    if (!e) e = env("REGOLITH_RENDER_SO");
    if (e) {
        if ((size_t)snprintf(buf, n, "%s", e) >= n)
            return snprintf(err, errlen, "REGOLITH_PLUGIN is longer than %zu characters", n - 1),
                   -1;
        return 0;
    }
    char dir[4096];
    if (exe_dir(dir, sizeof dir))
        return snprintf(err, errlen,
                        "cannot tell where the program is (/proc/self/exe); set REGOLITH_PLUGIN"),
               -1;
    if (found(buf, n, dir, REGOLITH_BUILD_PLUGIN, R_OK)) return 0;
    if (found(buf, n, dir, "../lib/regolith/regolith_render.so", R_OK)) return 0;
    snprintf(err, errlen,
             "cannot find the renderer plugin: looked for %s%s%s and "
             "%s/../lib/regolith/regolith_render.so "
             "(make builds it, make install installs it; REGOLITH_PLUGIN names it)",
             REGOLITH_BUILD_PLUGIN[0] == '/' ? "" : dir, REGOLITH_BUILD_PLUGIN[0] == '/' ? "" : "/",
             REGOLITH_BUILD_PLUGIN, dir);
    return -1;
}

int app_path_shaders(char *buf, size_t n) {
    const char *e = env("REGOLITH_SHADERS");
    if (e) return (size_t)snprintf(buf, n, "%s", e) < n ? 0 : -1;
    char dir[4096];
    if (exe_dir(dir, sizeof dir)) return -1;
    if (found(buf, n, dir, "shaders/seg.vert", R_OK)) return snprintf(buf, n, "%s/shaders", dir), 0;
    if (found(buf, n, dir, "../share/regolith/shaders/seg.vert", R_OK))
        return snprintf(buf, n, "%s/../share/regolith/shaders", dir), 0;
    return -1;
}
