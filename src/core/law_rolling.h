/* law_rolling.h - rolling resistance over the contact width B = beta r.
 *
 * Source: the paper, Eq. (1): B = beta r with r = 2 ri rj / (ri + rj) [paper]; the moment
 * law is docs/model.md "Rolling component" [reconstructed from the contact-width idea
 * of Jiang, Yu & Harris 2005]:
 *
 *     dtheta_r = (wj - wi) dt                     relative rotation (a rigid rotation of the
 *                                                 pair gives zero)
 *     Mr <- Mr - kr dtheta_r                      moment on j (-Mr on i)
 *     kr = kn B^2 / 12                            normal springs spread uniformly over B
 *     |Mr| <= zeta_r Fs_n B / 6                   one edge of the width starts to lift off
 *                                                 at zeta_r = 1 (2D twin of the 3D R/4)
 *
 * Optional rolling viscous damping -cr (wj - wi) (docs/model.md: "switched off while the moment is
 * at its cap") is added outside the history.
 * Units: moments in N m per m; kr in N m per m per rad.
 */
#ifndef LAW_ROLLING_H
#define LAW_ROLLING_H

#include "dem_inline.h"

#include <math.h>

/* kr = kn B^2 / 12. */
DEM_INLINE double law_rolling_stiffness(double kn, double B) {
    return kn * B * B / 12.0;
}

/* Rolling dashpot of LAMMPS's "rolling sds": a damping force gamma v_roll with the rolling
 * velocity v_roll = R* (wj - wi), R* = ri rj / (ri + rj), acting at the lever R*, so the moment
 * is cr (wj - wi) with cr = gamma R*^2. R* is half the common radius, B / (2 beta), so
 * cr = (gamma / (4 beta^2)) B^2: the prefactor once per world, then one product per pair. */
DEM_INLINE double law_rolling_dashpot_prefactor(double gamma, double beta) {
    return gamma / (4.0 * beta * beta);
}

DEM_INLINE double law_rolling_dashpot_of_width(double prefactor, double B) {
    return prefactor * (B * B);
}

/* Cap on |Mr|: zeta_r Fs_n B / 6. */
DEM_INLINE double law_rolling_cap(double zeta_r, double fs, double B) {
    return zeta_r * fs * B / 6.0;
}

/* One increment of the moment spring, capped: returns the new Mr; *at_cap = 1 if capped. */
DEM_INLINE double law_rolling_spring(double mr_old, double kr, double dw, double dt,
                                        double cap, int *at_cap) {
    double mr = mr_old - kr * dw * dt;
    *at_cap = fabs(mr) > cap;
    return dem_clamp(mr, -cap, cap);
}

#endif
