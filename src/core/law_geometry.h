/* law_geometry.h - the contact's geometry [paper, Eq. (1)].
 *
 *     r = 2 ri rj / (ri + rj)      common radius (r = 2 ri against a wall, rj -> infinity)
 *     B = beta r                   contact width; beta is the shape parameter (angular
 *                                  grains: larger beta)
 */
#ifndef LAW_GEOMETRY_H
#define LAW_GEOMETRY_H

#include "dem_inline.h"

DEM_INLINE double law_common_radius(double ri, double rj) {
    return 2.0 * ri * rj / (ri + rj);
}

/* Against a wall the limit rj -> infinity of the expression above. */
DEM_INLINE double law_common_radius_wall(double ri) { return 2.0 * ri; }

DEM_INLINE double law_contact_width(double beta, double r) { return beta * r; }

#endif
