/* app_frames.c - placeholder until the renderer lands: scenes with a [render] section are
 * refused with a clear message rather than silently producing no frames. */
#include "app_frames.h"

#include <stdio.h>

struct app_frames {
    int unused;
};

int app_frames_wanted(const scene *s) { return s->n_render > 0; }

app_frames *app_frames_create(const app_options *o, const scene *s, const char *dir, int n_panels,
                              char *err, size_t errlen) {
    (void)o;
    (void)dir;
    (void)n_panels;
    snprintf(err, errlen, "%s: this build of regolith cannot render frames yet; run with --no-render", s->path);
    return NULL;
}

int app_frames_biaxial(app_frames *f, int panel, const bx_state *st) { return 0; }
int app_frames_free(app_frames *f, const dem_world *w, long total_steps) { return 0; }
int app_frames_finish(app_frames *f, char *err, size_t errlen) { return 0; }
