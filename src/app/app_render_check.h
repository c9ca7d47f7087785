/* app_render_check.h - a scene's [render] keys checked before a run (and by `regolith check`),
 * so a bad one is bad input (exit 2) refused before any work, like every other key. */
#ifndef APP_RENDER_CHECK_H
#define APP_RENDER_CHECK_H

#include <stddef.h>

#include "scene.h"

/* 0 if the scene draws no frames or the renderer takes every [render] key; 1 if a key is
 * refused (err names file, line and key); -1 if the renderer cannot be loaded (err says why). */
int app_render_check(const scene *s, char *err, size_t errlen);

#endif
