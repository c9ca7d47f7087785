/* app_vtk.c - see app_vtk.h. */
#include "app_vtk.h"

#include <stdio.h>

int app_vtk_open(const scene *s, const char *dir, const char *env, int env_id, double sigma3,
                 io_vtk **v, long *every) {
    *v = NULL;
    *every = 0;
    if (!s->vtk) return 0;
    char sub[1200], name[96], err[1400];
    snprintf(sub, sizeof sub, "%s/vtk", dir);
    if (sigma3 > 0)
        snprintf(name, sizeof name, "%s_%gkPa", env, sigma3 / 1e3);
    else
        snprintf(name, sizeof name, "%s", env);
    *v = io_vtk_open(sub, name, env_id, env, err, sizeof err);
    if (!*v) {
        fprintf(stderr, "regolith: %s\n", err);
        return -1;
    }
    *every = s->vtk_every > 0 ? s->vtk_every : s->output_every;
    return 0;
}

long app_vtk_observe_every(long vtk_every, long fallback) {
    if (vtk_every <= 0) return fallback;
    long d = vtk_every < fallback ? vtk_every : fallback;
    while (vtk_every % d) d--;
    return d;
}

size_t app_vtk_extra_size(const void *vtk) { return io_vtk_state_size(vtk); }
void app_vtk_extra_get(const void *vtk, void *out) { io_vtk_state_get(vtk, out); }
int app_vtk_extra_set(void *vtk, const void *in, size_t len) {
    return io_vtk_state_set(vtk, in, len);
}
