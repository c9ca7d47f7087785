/* law_normal.h - the normal component of the contact: linear spring and clipped dashpot.
 *
 * Source: docs/model.md "Normal component" (the linear, total-form spring is
 * [reconstructed]; the paper states only that a normal component exists).
 * Units: forces per metre of disk thickness (N/m); kn in N/m per m of overlap (Pa).
 * Sign: positive force pushes the pair apart. un = ri + rj - d is the overlap (> 0 in
 * contact), vn = (vj - vi) . n the normal relative velocity (> 0 separating).
 *
 * These are pure functions: inputs by value, result returned, no state. dem_contact.h
 * composes them; tests/test_laws.c calls each one directly.
 */
#ifndef LAW_NORMAL_H
#define LAW_NORMAL_H

#include "dem_inline.h"

#include <math.h>

/* Spring: Fs_n = kn * un for un > 0, else 0 (repulsive only, not incremental). */
DEM_INLINE double law_normal_spring(double kn, double un) {
    return un > 0.0 ? kn * un : 0.0;
}

/* Dashpot coefficient from a damping ratio: c = 2 zeta sqrt(m* kn), m* = mi mj / (mi + mj)
 * (m* = mi against a wall). This is the critical-damping scaling; the restitution it gives
 * is NOT exp(-pi zeta / sqrt(1 - zeta^2)) because the force is clipped (see below). */
DEM_INLINE double law_normal_dashpot_coef(double zeta, double m_eff, double kn) {
    return 2.0 * zeta * sqrt(m_eff * kn);
}

/* Dashpot coefficient proportional to the pair's mass: c = eta m* (eta in 1/s), LAMMPS's
 * "damping mass_velocity" and LIGGGHTS's hooke gamman (F = eta m* vn), the common
 * benchmark's normal damping. Its damping ratio eta sqrt(m* / kn) / 2 grows with the mass. */
DEM_INLINE double law_normal_dashpot_mass(double eta, double m_eff) {
    return eta * m_eff;
}

/* Repulsive normal force with the dashpot: F = Fs_n - c * vn while un > 0, clipped at zero
 * so the dashpot never pulls the pair together (docs/model.md: "the total repulsive force is
 * clipped at zero (no viscous pull)"). With c = 0 this is the spring alone. */
DEM_INLINE double law_normal_repulsion(double fs, double c, double vn, double un) {
    if (!(un > 0.0)) return 0.0;
    double f = fs - c * vn;
    return f > 0.0 ? f : 0.0;
}

#endif
