/* dem_inline.h - small helpers for the hot loops.
 *
 * DEM_INLINE forces inlining: the contact laws are pure functions written once and used in
 * every specialised force loop; inlined, the loop's constant flags remove the parts that are
 * off. dem_min / dem_max / dem_clamp are plain comparisons, one instruction each, where
 * fmin / fmax would be library calls (they must honour NaN rules; a NaN here is caught by
 * the step's checks anyway). */
#ifndef DEM_INLINE_H
#define DEM_INLINE_H

#define DEM_INLINE static inline __attribute__((always_inline))

DEM_INLINE double dem_min(double a, double b) { return a < b ? a : b; }
DEM_INLINE double dem_max(double a, double b) { return a > b ? a : b; }
DEM_INLINE double dem_clamp(double x, double lo, double hi) {
    return x < lo ? lo : (x > hi ? hi : x);
}

#endif
