/* render_shader.h - load a GLSL program from DIR/NAME.vert + DIR/NAME.frag. */
#ifndef RENDER_SHADER_H
#define RENDER_SHADER_H

#include <stddef.h>

#include <GL/glcorearb.h>

/* The linked program, or 0 with a message naming the file (and GL's info log). Needs a
 * current GL context. */
GLuint render_shader_load(const char *dir, const char *name, char *err, size_t errlen);

#endif
