/* scene_build.h - from a validated scene to the physics: material, environment, the
 * biaxial test configuration of each confining stress, and the world of a free scene. */
#ifndef SCENE_BUILD_H
#define SCENE_BUILD_H

#include "bx_test.h"
#include "dem_timestep.h"
#include "dem_world.h"
#include "scene.h"

void scene_material(const scene *s, dem_material *m);
void scene_env(const scene *s, dem_env *e);
/* The test at confining[test]. */
void scene_bx_config(const scene *s, int test, int unsafe, bx_config *c);

/* Add [body] k of s to w (after its material is set); -1 with err naming the section's
 * line. scene_free_world calls it for every body. */
int scene_add_body(const scene *s, int k, dem_world *w, char *err, size_t errlen);

/* A free scene's world: particles (ids in file order), walls, dt = dt_safety x dt_crit.
 * Returns NULL with err (out of memory, or dt_safety > 1 without unsafe). */
dem_world *scene_free_world(const scene *s, const scene_particles *p, int unsafe,
                            dem_timestep_info *ti, char *err, size_t errlen);

/* A [wall]'s segments: one for from/to, n - 1 for a polyline of n points; segment q from a
 * to b. scene_free_world adds them in wall order. */
int scene_wall_segments(const scene_wall *sw);
void scene_wall_segment(const scene_wall *sw, int q, double a[2], double b[2]);

/* The gates of a free scene's walls ([wall] remove_at, lift_at), applied between steps:
 * where each wall's segments sit in the world's walls, and what has happened to them. */
typedef struct {
    int first[SCENE_MAX_WALLS], count[SCENE_MAX_WALLS];
    unsigned char removed[SCENE_MAX_WALLS], lifted[SCENE_MAX_WALLS];
} scene_gates;

void scene_gates_init(const scene *s, scene_gates *g);
/* Before each step: open the gates due by the time the step starts (a removed wall leaves the
 * world; a lifted one takes lift_velocity). Returns 1 when a wall changed. */
int scene_gates_apply(const scene *s, scene_gates *g, dem_world *w);

/* Load a free scene's particles (a [bed] generated and settled, or the particles file) and build its world; NULL with err. */
dem_world *scene_free_world_load(const scene *s, int unsafe, dem_timestep_info *ti, char *err,
                                 size_t errlen);

#endif
