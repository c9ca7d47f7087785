/* dem_neighbor.h - broad phase: cell grid + Verlet list with skin (see dem_neighbor.c). */
#ifndef DEM_NEIGHBOR_H
#define DEM_NEIGHBOR_H

#include "dem_world.h"

/* Rebuild the neighbour list (and the walls' particle lists), carrying contact history.
 * May reorder particle slots. Returns 0, or -1 (out of memory, or w->status = DEM_ERR_CELL
 * when a periodic cell is narrower than three pair ranges). */
int dem_neighbor_rebuild(dem_world *w);

#endif
