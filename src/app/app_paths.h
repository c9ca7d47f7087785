/* app_paths.h - where the program's own files are, from where the program is.
 *
 * The program knows its location from /proc/self/exe. Run from the build tree
 * (DIR/regolith) its files are DIR/shaders and DIR/<build folder>/regolith_render.so; installed
 * (PREFIX/bin/regolith) they are PREFIX/share/regolith/shaders and
 * PREFIX/lib/regolith/regolith_render.so. Environment variables override both:
 * REGOLITH_PLUGIN (or REGOLITH_RENDER_SO) for the plugin, REGOLITH_SHADERS for the shaders.
 * Nothing depends on the working directory. */
#ifndef APP_PATHS_H
#define APP_PATHS_H

#include <stddef.h>

/* The renderer plugin's path into buf. Returns 0, or -1 with the places looked in as the
 * message (err). */
int app_path_plugin(char *buf, size_t n, char *err, size_t errlen);

/* The shader folder into buf. Returns 0, or -1 if neither the environment nor a folder beside
 * the program names one (the renderer then keeps its own default). */
int app_path_shaders(char *buf, size_t n);

#endif
