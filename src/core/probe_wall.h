/* probe_wall.h - the slope of a print's or a crater's walls, from the surface as it is now
 * (probe.h's crater probe, measure = wall), over a range centred on the print that holds its
 * floor in the middle quarter and the undisturbed surface in the outer eighths.
 *
 * The surface is sampled at the centres of nb bins over [x0, x1): its height there, the
 * highest disk surface over that vertical (probe_height_at), so a grain at a wall's top is
 * seen where it is, not at the centre of a bin. Each half of the range holds one wall: its
 * floor level F is the mean height over its inner quarter (the range's middle eighth on that
 * side), its rim level R the mean over its outer quarter, H = R - F. Walking from the floor
 * outwards, the wall's top is where the surface first reaches F + 0.8 H; its foot is where,
 * walking back from there, the surface is last above F + 0.2 H (so a grain lying on the floor
 * further in does not count), both linear between neighbouring samples. The wall's slope is
 * atan(0.6 H / dx), dx the distance between its foot and its top (90 deg when they coincide);
 * the result is the mean over the halves whose wall is at least min_height tall. A vertical
 * step reads below 90 deg by what a grain's rounded top takes: the surface over a grain of
 * radius r at the wall's top falls by 0.6 H within about r.
 */
#ifndef PROBE_WALL_H
#define PROBE_WALL_H

#include "probe.h"

/* The walls' mean slope (deg) over nb >= 8 samples of [x0, x1); scratch holds 2 nb doubles.
 * NAN when neither half holds a wall of min_height or more (no print yet). */
double probe_wall_angle(const probe_view *v, double x0, double x1, int nb, double min_height,
                        double *scratch);

#endif
