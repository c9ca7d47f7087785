/* app_ramp.h - a free scene's gravity ramp while its worlds run (scene_ramp.h holds the law and
 * the failure test): gravity set before each step, the crest probe read at each sample, and
 * ramp.csv written at the end. */
#ifndef APP_RAMP_H
#define APP_RAMP_H

#include <stdio.h>

#include "dem_world.h"
#include "probe.h"
#include "scene_ramp.h"

/* Gravity of world w (environment env) at its current time: env's g times the ramp's factor. */
void app_ramp_apply(const scene *env, dem_world *w);

/* After a probe sample: feed the ramp probe's newest value. Prints the failure when it is seen
 * (label: the world's name, e.g. "trench_moon"), unless quiet. At the first sample and at the
 * failure it measures the void ratio of w's standing block and wedge (scene_ramp_state). */
void app_ramp_sample(const scene *env, const probe_set *ps, const dem_world *w,
                     scene_ramp_state *st, const char *label, int quiet);

/* ramp.csv: one row per environment (label, its g, the ramp, H, whether and when it failed,
 * g_fail and H_c at the environment's g). 0 or -1 with err. */
int app_ramp_write(const char *dir, const scene *const *envs, const scene_ramp_state *const *st,
                   int n, char *err, size_t errlen);

#endif
