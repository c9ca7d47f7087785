/* law_tangential.h - incremental tangential spring with a Coulomb cap.
 *
 * Source: docs/model.md "Tangential component" [reconstructed]:
 *
 *     vt = (vj - vi) . t - (wi ri + wj rj)        slip velocity of j's contact point on i's
 *     Ft <- Ft - ks vt dt                         force on j along t (-Ft on i)
 *     |Ft| <= mu Fs_n                             Coulomb cap on the SPRING force Fs_n = kn un
 *
 * The cap uses Fs_n, not the net force, so van der Waals attraction (which compresses the
 * spring by Fv0 / kn at equilibrium) raises the friction limit, as in Thornton-style adhesive
 * contacts (with the dashpot off, Fs_n = Fn + Fv). Default ks = kn / 2.
 * An optional viscous term -ct vt (benchmark law only; 0 in the Jiang model) is added to
 * the spring force while the contact sticks and is not stored in the history.
 * Units: N/m; ks in N/m per m; vt in m/s.
 */
#ifndef LAW_TANGENTIAL_H
#define LAW_TANGENTIAL_H

#include "dem_inline.h"

#include <math.h>

/* Slip velocity: vt = (vj - vi) . t - (wi ri + wj rj), with t = (-ny, nx). */
DEM_INLINE double law_tangential_slip(double dvx, double dvy, double nx, double ny,
                                         double wi, double ri, double wj, double rj) {
    return -dvx * ny + dvy * nx - (wi * ri + wj * rj);
}

/* One increment of the spring, capped: returns the new Ft; *sliding = 1 if the cap acted.
 * cap = mu * Fs_n >= 0. */
DEM_INLINE double law_tangential_spring(double ft_old, double ks, double vt, double dt,
                                           double cap, int *sliding) {
    double ft = ft_old - ks * vt * dt;
    *sliding = fabs(ft) > cap;
    return dem_clamp(ft, -cap, cap);
}

#endif
