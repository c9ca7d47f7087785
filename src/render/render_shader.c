/* render_shader.c - GLSL programs loaded from files at run time (shader_dir/NAME.vert and
 * NAME.frag). A missing file and a compile or link failure are user errors: the message
 * names the file and carries GL's info log. */
#include "render_shader.h"

#include <errno.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

static char *read_file(const char *path, char *err, size_t errlen) {
    FILE *fp = fopen(path, "rb");
    if (!fp) {
        if (err && errlen)
            snprintf(err, errlen,
                     "shader: cannot open '%s': %s (run from the source tree, or set "
                     "REGOLITH_SHADERS or [render] shaders = DIR)",
                     path, strerror(errno));
        return NULL;
    }
    char *buf = NULL;
    size_t n = 0, cap = 0;
    for (;;) {
        if (n + 4096 + 1 > cap) {
            cap = cap ? 2 * cap : 8192;
            char *nb = realloc(buf, cap);
            if (!nb) {
                free(buf);
                fclose(fp);
                if (err && errlen)
                    snprintf(err, errlen, "shader: out of memory reading '%s'", path);
                return NULL;
            }
            buf = nb;
        }
        size_t got = fread(buf + n, 1, 4096, fp);
        n += got;
        if (got < 4096) break;
    }
    int bad = ferror(fp);
    fclose(fp);
    if (bad) {
        free(buf);
        if (err && errlen) snprintf(err, errlen, "shader: read error on '%s'", path);
        return NULL;
    }
    buf[n] = 0;
    return buf;
}

/* Compiles one stage; 0 on failure (err names the file, then GL's log, newlines flattened). */
static GLuint compile(GLenum type, const char *path, char *err, size_t errlen) {
    char *src = read_file(path, err, errlen);
    if (!src) return 0;
    GLuint sh = glCreateShader(type);
    const char *s = src;
    glShaderSource(sh, 1, &s, NULL);
    glCompileShader(sh);
    free(src);
    GLint ok = 0;
    glGetShaderiv(sh, GL_COMPILE_STATUS, &ok);
    if (!ok) {
        char log[1024] = {0};
        glGetShaderInfoLog(sh, sizeof log, NULL, log);
        for (char *p = log; *p; p++)
            if (*p == '\n' && p[1]) *p = ' ';
        size_t L = strlen(log);
        while (L && (log[L - 1] == '\n' || log[L - 1] == ' ')) log[--L] = 0;
        if (err && errlen) snprintf(err, errlen, "shader: '%s' failed to compile: %s", path, log);
        glDeleteShader(sh);
        return 0;
    }
    return sh;
}

GLuint render_shader_load(const char *dir, const char *name, char *err, size_t errlen) {
    char vpath[1200], fpath[1200];
    snprintf(vpath, sizeof vpath, "%s/%s.vert", dir, name);
    snprintf(fpath, sizeof fpath, "%s/%s.frag", dir, name);
    GLuint vs = compile(GL_VERTEX_SHADER, vpath, err, errlen);
    if (!vs) return 0;
    GLuint fs = compile(GL_FRAGMENT_SHADER, fpath, err, errlen);
    if (!fs) {
        glDeleteShader(vs);
        return 0;
    }
    GLuint prog = glCreateProgram();
    glAttachShader(prog, vs);
    glAttachShader(prog, fs);
    glLinkProgram(prog);
    glDeleteShader(vs);
    glDeleteShader(fs);
    GLint ok = 0;
    glGetProgramiv(prog, GL_LINK_STATUS, &ok);
    if (!ok) {
        char log[1024] = {0};
        glGetProgramInfoLog(prog, sizeof log, NULL, log);
        for (char *p = log; *p; p++)
            if (*p == '\n' && p[1]) *p = ' ';
        if (err && errlen)
            snprintf(err, errlen, "shader: linking '%s' and '%s' failed: %s", vpath, fpath, log);
        glDeleteProgram(prog);
        return 0;
    }
    return prog;
}
