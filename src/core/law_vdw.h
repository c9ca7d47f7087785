/* law_vdw.h - van der Waals attraction between two flat faces of width B.
 *
 * Source: docs/model.md "van der Waals attraction" [reconstructed; the paper states the
 * micro-separation D and the name]: Hamaker's law for two plates of width B (unit length out
 * of plane) at spacing D + g attract, per metre of thickness, with
 *
 *     Fv(g) = A B / (6 pi (D + g)^3)                                   (plate law)
 *     Fv0   = Fv(0) = A B / (6 pi D^3)    held constant while in contact (un >= 0).
 *
 * The cut-off. docs/model.md sets g_cut = D (100^(1/3) - 1), where the plate law has fallen to
 * 1 % of Fv0, and asks that the force not jump by more than that 1 % there. We remove the
 * jump altogether with a shifted and rescaled tail (parameter vdw_cut_fraction f, default
 * 0.01):
 *
 *     s = D / (D + g),   Fv(g) = Fv0 (s^3 - f) / (1 - f)   for 0 < g < g_cut,
 *     g_cut = D (f^(-1/3) - 1),                            Fv = 0 beyond.
 *
 * so Fv is continuous at contact (= Fv0) and at the cut (= 0), and it differs from the plate
 * law by at most f / (1 - f) Fv0 (1.01 % of Fv0) anywhere. The gradient just outside contact,
 * dFv/dg = -3 Fv0 / (D (1 - f)), acts as a negative stiffness over a few nanometres and
 * enters the time-step estimate (dem_timestep.c).
 *
 * Units: A in J, B, D, g in m, forces in N/m. Attraction is returned as a positive number;
 * the net normal force is Fn = repulsion - Fv.
 */
#ifndef LAW_VDW_H
#define LAW_VDW_H

#include "dem_inline.h"

#include <math.h>

/* Fv0 = A B / (6 pi D^3). */
DEM_INLINE double law_vdw_fv0(double hamaker, double B, double D) {
    return hamaker * B / (6.0 * M_PI * D * D * D);
}

/* g_cut = D (f^(-1/3) - 1): the gap at which the plate law falls to f Fv0. */
DEM_INLINE double law_vdw_gcut(double D, double f) {
    return D * (cbrt(1.0 / f) - 1.0);
}

/* Attraction at overlap un (un >= 0 in contact, gap g = -un otherwise).
 * fv0: Fv0 of this contact; D micro-separation; gcut from law_vdw_gcut; f the cut fraction. */
DEM_INLINE double law_vdw_force(double un, double fv0, double D, double gcut, double f) {
    if (un >= 0.0) return fv0;
    double g = -un;
    if (g >= gcut) return 0.0;
    double s = D / (D + g);
    return fv0 * (s * s * s - f) / (1.0 - f);
}

/* The unshifted plate law A B / (6 pi (D + g)^3), for tests and documentation. */
DEM_INLINE double law_vdw_plate(double hamaker, double B, double D, double g) {
    double h = D + g;
    return hamaker * B / (6.0 * M_PI * h * h * h);
}

/* Steepest gradient of the tail (at g -> 0+), as a stiffness in N/m per m: 3 Fv0 / (D (1-f)). */
DEM_INLINE double law_vdw_stiffness(double fv0, double D, double f) {
    return 3.0 * fv0 / (D * (1.0 - f));
}

#endif
