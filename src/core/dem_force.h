/* dem_force.h - contact forces of one step (see dem_force.c). */
#ifndef DEM_FORCE_H
#define DEM_FORCE_H

#include "dem_integrate.h"
#include "dem_world.h"

/* The force loop's plan for T threads after a neighbour rebuild: per-entry constants, rows
 * per thread, band particles and where their contributions are stored, the particles that
 * wait for the wall forces. Returns 0 or -1 (out of memory). */
int dem_force_plan(dem_world *w, int T);

/* After dem_world_radii_changed: every entry's constants again from the current radii and
 * masses (the step calls it). Returns 0 or -1 (out of memory). */
int dem_force_refresh(dem_world *w);

/* Pair forces of rows [i0, i1), added to w->f (forces only, one thread; the tests' entry
 * point; store is ignored). Makes a one-thread plan if there is none. Returns the largest
 * overlap excess un - limit * min(ri, rj) seen (> 0 means a blow-up). */
double dem_force_pairs(dem_world *w, int i0, int i1, int store);

/* A step's pair forces for the rows of thread t of the plan, integrating every particle whose
 * force is then complete (not band, not near a wall); zeroes f of those rows first. Returns the
 * largest overlap excess. t = -1: every row on the calling thread (one-thread step with any
 * plan). With several threads, all threads must have finished this before
 * any calls dem_force_gather_band. */
double dem_force_step_rows(dem_world *w, int t, const dem_integ *q, dem_integ_acc *acc);

/* Complete and integrate thread t's band particles (those not near a wall). */
void dem_force_gather_band(dem_world *w, int t, const dem_integ *q, dem_integ_acc *acc);

/* After dem_force_walls: integrate thread t's particles near a wall. */
void dem_force_integrate_walls(dem_world *w, int t, const dem_integ *q, dem_integ_acc *acc);

/* Disk-wall forces, added to w->f; fills each wall's fx, fy, kn_sum, n_contacts.
 * Returns the largest overlap excess, as above. */
double dem_force_walls(dem_world *w);

#endif
