/* app_render_check.c - see app_render_check.h. */
#include "app_render_check.h"

#include <stdio.h>

#include "app_frames.h"
#include "app_plugin.h"
#include "render.h"

int app_render_check(const scene *s, char *err, size_t errlen) {
    if (!app_frames_wanted(s)) return 0;
    if (!app_plugin_get(err, errlen)) return -1;
    render_config cfg;
    render_config_defaults(&cfg);
    for (int i = 0; i < s->n_render; i++) {
        char e[512];
        if (render_config_set(&cfg, s->render[i].key, s->render[i].value, e, sizeof e)) {
            snprintf(err, errlen, "%s: [render] %s", s->render[i].where, e);
            return 1;
        }
    }
    return 0;
}
