/* dem_timestep.h - the critical time step estimate (docs/model.md).
 *
 * dt_crit is the smallest of, over the smallest grain (which has the least mass and inertia
 * for the stiffest contacts):
 *   translation  sqrt(m / K),      K     = Z (kn_max + k_vdw)
 *   rotation     sqrt(I / K_rot),  K_rot = Z (ks r^2 + kr)
 * with Z the typical coordination (parameter, default 4), kn_max the largest normal stiffness
 * of any contact (grains or walls), k_vdw = 3 Fv0 / (D (1 - f)) the steepest gradient of the
 * van der Waals tail, and kr = kn B^2 / 12 at the largest contact width this grain can have
 * (B = beta r_c with r_c = 2 r r_max / (r + r_max), or 2 r against a rolling wall).
 * With a dashpot of damping ratio zeta the estimate is multiplied by sqrt(1 + zeta^2) - zeta,
 * the reduction of velocity Verlet's stability limit (2/omega)(sqrt(1 + zeta^2) - zeta) when
 * the dashpot uses the half-step velocity. Mass-proportional dashpots (dashpot = mass,
 * c = eta m*) have the ratio zeta = (eta / 2) sqrt(m / k) for a grain of mass m on one contact
 * of stiffness k: zeta omega = eta / 2 is the same for every grain, so the condition
 * (omega dt)^2 / 4 + eta dt / 2 <= 1 binds at the lightest grain, the one the estimate takes.
 * dt = dt_safety x dt_crit; since dt_crit is 1/omega of the binding mode, the method's own
 * limit omega dt < 2 lies near dt_safety = 2 for an isolated contact, and lower in a packing
 * whose stiffest mode exceeds the estimate.
 */
#ifndef DEM_TIMESTEP_H
#define DEM_TIMESTEP_H

#include "dem_world.h"

typedef struct {
    double dt_crit;         /* the estimate (s) */
    double dt_translation;  /* its translational part */
    double dt_rotation;     /* its rotational part */
    double k_vdw;           /* the van der Waals tail stiffness used (N/m per m), 0 if off */
    double fv0_typical;     /* Fv0 of a contact between two mean-size grains (N/m), 0 if off */
    const char *binding;    /* "translation" or "rotation" */
} dem_timestep_info;

/* The damping ratio the estimate applies for a grain of mass `mass`: the larger of the normal
 * and tangential dashpots' (0 without dashpots), either form. */
double dem_timestep_zeta(const dem_material *m, double mass);

/* coordination: Z; kn_walls_max: the stiffest wall (0 if none); wall_rolling: any wall with
 * rolling resistance. Requires dem_world_prepare. */
void dem_timestep_estimate(const dem_world *w, double coordination, double kn_walls_max,
                           int wall_rolling, dem_timestep_info *out);

#endif
