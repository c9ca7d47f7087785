/* dem_integrators.h - one step of a world with another time integrator than the core's, for
 * the study of where integrators fail (src/study/study_stability.h draws the map).
 *
 * dem_world_step_with runs the world's own force stage (neighbour rebuild when due, pair
 * forces, wall forces) and then one of these integration loops over the particles:
 *   DEM_INTEG_LEAPFROG  the core's central difference (dem_integrate.h): the same expressions
 *                       in the same order, so it reproduces dem_world_step to the bit
 *                       (tests/test_study.c checks it),
 *                           v(t + dt/2) = v(t - dt/2) + a dt,   x(t + dt) = x(t) + v(t + dt/2) dt;
 *                       read with v = v(t - dt/2) it is semi-implicit (symplectic) Euler;
 *   DEM_INTEG_EULER     explicit Euler: the position moves with the velocity it had before the
 *                       kick, x(t + dt) = x(t) + v(t) dt,  v(t + dt) = v(t) + a dt.
 * Cundall's local damping and the periodic cell's affine remap are applied as the core does.
 * None of the core's blow-up checks run (the study measures what grows itself); the
 * neighbour list is rebuilt by the core's criterion (half the skin moved). No rigid bodies:
 * a world with some is stepped without their forces. */
#ifndef DEM_INTEGRATORS_H
#define DEM_INTEGRATORS_H

#include "dem_world.h"

typedef enum { DEM_INTEG_LEAPFROG, DEM_INTEG_EULER } dem_integrator;

/* One step of w with integrator m. Returns 0, or -1 when the neighbour list cannot be built
 * (dem_world_error says why). */
int dem_world_step_with(dem_world *w, dem_integrator m);

#endif
