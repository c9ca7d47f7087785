/* dem_diag.h - measurements of a world's state between steps: contact statistics, the
 * Love-Weber stress, force chains, and locating the particle behind a blow-up. None of this
 * runs inside the step's hot loops; callers use it at output steps. */
#ifndef DEM_DIAG_H
#define DEM_DIAG_H

#include "dem_world.h"

typedef struct {
    int contacts;       /* particle-particle pairs in contact (un > 0) */
    int sliding;        /* of which at the Coulomb cap */
    int tension;        /* of which (or in the van der Waals gap) with net attraction */
    int wall_contacts;
    double coordination;/* 2 contacts / particles */
    double sliding_fraction;
    double mean_fn;     /* mean compressive normal force over contacts (N/m) */
} dem_contact_stats;

void dem_diag_contacts(const dem_world *w, dem_contact_stats *s);

/* Net normal force (spring minus van der Waals, no dashpot) of the pair entry p of row i at
 * the current positions, and the branch vector from i to j's image. Returns 1 if the pair is
 * within contact range (touching or in the van der Waals gap), 0 otherwise. */
int dem_diag_pair(const dem_world *w, int i, int p, double *fn, double *bx, double *by);

/* Love-Weber average stress over area A (compression positive):
 *   sigma_ab = (1/A) sum_c f_a l_b  over particle-particle contacts (f on j, l from i to j)
 *              and wall contacts (l from the centre to the contact point). */
void dem_diag_stress(const dem_world *w, double area, double *sxx, double *syy, double *sxy);

int dem_diag_find_nonfinite(const dem_world *w);
/* Largest overlap as a fraction of the smaller radius; *a, *c the slots (c = -(wall + 1)
 * for a wall contact). */
double dem_diag_worst_overlap(const dem_world *w, int *a, int *c);
/* The worst overlap's pair (a, c as dem_diag_worst_overlap gives them, c >= 0 a particle,
 * c < 0 the wall -(c + 1)), read as a linear spring Fn = kn un (law_normal.h) between the
 * reduced mass m* = 1 / (1/mi + 1/mj) (the particle's mass against a wall): *omega_dt =
 * sqrt(kn / m*) dt, its frequency times the step (velocity Verlet resolves the spring while
 * omega dt < 2; the estimate keeps it well below 1), and *kn_needed, the kn that would hold
 * the pair's normal energy E = kn un^2 / 2 + m* vn^2 / 2 (vn its normal relative speed at the
 * positions' time)
 * within the limit lim: kn' = 2 E / (lim r_min)^2. Returns 0, or -1 when a < 0. */
int dem_diag_overlap_energy(const dem_world *w, int a, int c, double lim, double *omega_dt,
                            double *kn_needed);
/* A particle whose state overflows the kinetic energy (a position, velocity or spin that is
 * not finite, or whose square is not): never -1 when n > 0. */
int dem_diag_find_runaway(const dem_world *w);
int dem_diag_fastest(const dem_world *w);
int dem_diag_most_energetic(const dem_world *w);

#endif
