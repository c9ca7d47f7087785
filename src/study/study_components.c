/* study_components.c - see study_components.h. */
#include "study_components.h"

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>

#include "dem_world.h"
#include "scene.h"
#include "scene_build.h"

static const char *keys[STUDY_N_COMP] = {
    "base", "rolling", "vdw", "gravity", "dashpot", "local_damping", "rotation_tracking", "all"};
static const char *names[STUDY_N_COMP] = {
    "all off", "rolling resistance", "van der Waals",     "gravity",
    "dashpot", "local damping",      "rotation tracking", "all on"};

const char *study_component_key(int c) { return c >= 0 && c < STUDY_N_COMP ? keys[c] : "?"; }
const char *study_component_name(int c) { return c >= 0 && c < STUDY_N_COMP ? names[c] : "?"; }

static double now_s(void) {
    struct timespec t;
    clock_gettime(CLOCK_MONOTONIC, &t);
    return t.tv_sec + 1e-9 * t.tv_nsec;
}

/* The scene's world with component c switched on (all others as the scene has them: off). */
static dem_world *variant_world(const scene *s, const scene_particles *p, int c, char *err,
                                size_t errlen) {
    dem_timestep_info ti;
    dem_world *w = scene_free_world(s, p, 0, &ti, err, errlen);
    if (!w) return NULL;
    dem_world_set_threads(w, 1);
    dem_material *mat = dem_world_edit_material(w);
    dem_env *env = dem_world_edit_env(w);
    dem_bookkeeping *keep = dem_world_edit_keep(w);
    keep->track_rotation = 0;
    mat->rolling = 0;
    env->vdw = 0;
    env->gx = env->gy = 0.0;
    mat->zeta_n = mat->zeta_t = mat->zeta_roll = 0.0;
    mat->dashpot = DEM_DASHPOT_RATIO; /* the component measured is the ratio dashpot */
    mat->eta_n = mat->xt = mat->gamma_roll = 0.0;
    mat->local_damping = 0.0;
    const int all = c == STUDY_COMP_ALL;
    if (c == STUDY_COMP_ROLLING || all) {
        mat->rolling = 1;
        if (!(mat->beta > 0.0)) mat->beta = 1.5;
    }
    if (c == STUDY_COMP_VDW || all) {
        env->vdw = 1;
        if (!(env->hamaker > 0.0)) env->hamaker = 4.3e-20;
        if (!(env->micro_separation > 0.0)) env->micro_separation = scene_moon_micro_separation;
        if (!(mat->beta > 0.0)) mat->beta = 1.5;
    }
    if (c == STUDY_COMP_GRAVITY || all) env->gy = -9.81;
    if (c == STUDY_COMP_DASHPOT || all) mat->zeta_n = 0.2;
    if (c == STUDY_COMP_LOCAL_DAMPING || all) mat->local_damping = 0.1;
    if (c == STUDY_COMP_ROTATION || all) keep->track_rotation = 1;
    dem_world_prepare(w);
    return w;
}

static int cmp_d(const void *a, const void *b) {
    const double x = *(const double *)a, y = *(const double *)b;
    return (x > y) - (x < y);
}

int study_component_costs(const char *scene_path, long steps, int repeats, study_cost *out,
                          char *err, size_t errlen) {
    static _Thread_local scene s; /* large: not on the stack */
    if (scene_load(scene_path, NULL, 0, &s, err, errlen)) return -1;
    if (s.type != SCENE_FREE) {
        snprintf(err, errlen, "%s: the component benchmark needs a free scene (a packing)",
                 scene_path);
        return -1;
    }
    scene_particles p;
    if (scene_particles_for(&s, &p, err, errlen)) return -1;
    if (repeats < 1) repeats = 1;
    if (steps < 1) steps = 1;
    double *sec = calloc((size_t)STUDY_N_COMP * repeats, sizeof *sec);
    if (!sec) {
        scene_particles_free(&p);
        snprintf(err, errlen, "out of memory");
        return -1;
    }
    int disks = p.n, rc = 0;
    /* a first run outside the timing: page faults, caches, the clock's frequency settle */
    for (int r = -1; r < repeats && !rc; r++)
        for (int q = 0; q < STUDY_N_COMP; q++) {
            /* each repeat starts at another variant: none is always first or last */
            const int c = r < 0 ? STUDY_COMP_BASE : (q + r) % STUDY_N_COMP;
            dem_world *w = variant_world(&s, &p, c, err, errlen);
            if (!w) {
                rc = -1;
                break;
            }
            /* the first neighbour list outside the timing, as in a long run */
            if (dem_world_step(w) != DEM_OK) {
                snprintf(err, errlen, "%s (%s): %s", scene_path, keys[c], dem_world_error(w));
                dem_world_destroy(w);
                rc = -1;
                break;
            }
            const double t0 = now_s();
            for (long k = 0; k < steps; k++)
                if (dem_world_step(w) != DEM_OK) {
                    snprintf(err, errlen, "%s (%s): %s", scene_path, keys[c], dem_world_error(w));
                    rc = -1;
                    break;
                }
            if (r >= 0) sec[c * repeats + r] = now_s() - t0;
            dem_world_destroy(w);
            if (rc || r < 0) break;
        }
    scene_particles_free(&p);
    if (rc) {
        free(sec);
        return -1;
    }
    for (int c = 0; c < STUDY_N_COMP; c++) {
        qsort(sec + c * repeats, (size_t)repeats, sizeof *sec, cmp_d);
        const double med =
            repeats % 2
                ? sec[c * repeats + repeats / 2]
                : 0.5 * (sec[c * repeats + repeats / 2 - 1] + sec[c * repeats + repeats / 2]);
        out[c].component = c;
        out[c].disks = disks;
        out[c].steps = steps;
        out[c].repeats = repeats;
        out[c].seconds_median = med;
        out[c].seconds_min = sec[c * repeats];
        out[c].particle_steps_per_s = med > 0 ? (double)steps * disks / med : 0.0;
    }
    for (int c = 0; c < STUDY_N_COMP; c++)
        out[c].cost_pct = 100.0 * (out[c].seconds_min / out[STUDY_COMP_BASE].seconds_min - 1.0);
    free(sec);
    return 0;
}
