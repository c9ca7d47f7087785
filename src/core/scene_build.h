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

/* Load a free scene's particles (scene_particles_for) and build its world; NULL with err. */
dem_world *scene_free_world_load(const scene *s, int unsafe, dem_timestep_info *ti, char *err,
                                 size_t errlen);

#endif
