/* dem_pair.h - a pair's constants (contact width, dashpot coefficients) as the pair loops and
 * the plan form them: from the two bodies, or read from the plan's per-entry arrays
 * (dem_force.c). One definition for both, so formed and stored give the same bits. */
#ifndef DEM_PAIR_H
#define DEM_PAIR_H

#include "dem_contact.h"
#include "dem_world_impl.h"

/* A pair's constants from the two bodies' radii, inverse masses and inverse moments of
 * inertia: rc = 2 ri rj / (ri + rj), m* = 1 / (1/mi + 1/mj), I* = 1 / (1/Ii + 1/Ij). */
DEM_INLINE dem_contact_pair dem_pair_of_bodies(const dem_contact_params *pp, double ri, double rj,
                                               double imi, double imj, double iii, double iij) {
    return dem_contact_pair_of(pp, law_common_radius(ri, rj), 1.0 / (imi + imj), 1.0 / (iii + iij));
}

/* Entry p's constants as dem_contact_pair_of gives them (the loop's reference form). */
DEM_INLINE dem_contact_pair dem_pair_stored(const dem_world *w, const dem_contact_params *pp,
                                            int p) {
    return dem_contact_pair_from(pp, w->pk_B ? w->pk_B[p] : 0.0, w->pk_cn ? w->pk_cn[p] : 0.0,
                                 w->pk_ct ? w->pk_ct[p] : 0.0, w->pk_cr ? w->pk_cr[p] : 0.0);
}

#endif
