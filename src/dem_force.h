/* dem_force.h - contact forces of one step (see dem_force.c). */
#ifndef DEM_FORCE_H
#define DEM_FORCE_H

#include "dem_world.h"

/* Pair forces of rows [i0, i1). store = 0: added to w->f directly (single thread only);
 * store = 1: kept per entry for dem_force_gather. Returns the largest overlap excess
 * un - limit * min(ri, rj) seen (> 0 means a blow-up). */
double dem_force_pairs(dem_world *w, int i0, int i1, int store);

/* After dem_force_pairs(..., store = 1) over all rows: w->f for slots [k0, k1). */
void dem_force_gather(dem_world *w, int k0, int k1);

/* Disk-wall forces, added to w->f; fills each wall's fx, fy, kn_sum, n_contacts.
 * Returns the largest overlap excess, as above. */
double dem_force_walls(dem_world *w);

#endif
