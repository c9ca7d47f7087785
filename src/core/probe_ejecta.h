/* probe_ejecta.h - the ballistic flights of ejected grains: each grain followed from its launch
 * to its landing, and the statistics of the flights that the crater scene measures.
 *
 * A flight starts at the first sample at which a grain's bottom is more than `above` over the
 * initial surface at its x (the nearest bin of the first sample's top profile) while it moves
 * up (vy > 0); it ends at the first sample at which the bottom is back at or below that level.
 * Its launch is the first sample above the level (x0, y0, vx0, vy0, t0), its landing the last
 * one (x1, y1, t1): both are states of the grain in the air, so the pair obeys the drag-free
 * ballistic law whatever happened below the level
 *
 *     y1 - y0 = vy0 t - g t^2 / 2,   t = (x1 - x0) / vx0,
 *
 * which for y1 = y0 is the range x1 - x0 = 2 vx0 vy0 / g = v^2 sin(2 theta) / g. Solved for g,
 * each flight gives an effective gravity
 *
 *     g_eff = 2 (vy0 t - (y1 - y0)) / t^2,
 *
 * equal to the world's g for a grain in free flight. A flight in which the grain touched
 * another grain (or a wall) in the air is marked struck: a contact changes vx, which nothing
 * else in the air does (gravity is vertical, so the integrator adds f_x / m dt = 0 exactly;
 * dem_integrate.h). Its g_eff is not the law's, so the ballistic statistics take the unstruck
 * flights; the curtain's reach takes every flight. Cundall's local damping also acts on a
 * falling grain (on a = g): a scene that measures ballistics runs without it.
 *
 * Measures (scene_probe.measure of an ejecta probe):
 *   g_eff         median g_eff of the unstruck flights landed so far (m/s^2)
 *   range_per_v2  median of 1 / g_eff over the same flights: the range per v^2 sin 2 theta
 *                 (s^2/m), 1 / g; the Moon's over the Earth's is 9.81 / 1.62
 *   reach         the 90th percentile of the landing distance |x1 - origin| over every flight
 *                 landed so far (m): the curtain's edge, robust to the one farthest grain
 *   speed         median launch speed |v0| of the flights landed so far (m/s)
 *   flights       the number of flights landed so far (struck ones included)
 * Each is NAN while no flight it takes has landed (flights: 0).
 */
#ifndef PROBE_EJECTA_H
#define PROBE_EJECTA_H

#include "probe.h"

/* The initial surface at x: top0 of the nearest bin that had grains (nb bins over [x0, x1),
 * x outside the range clamped to the end bins); NAN when no bin had grains. */
double probe_surface_at(const double *top0, int nb, double x0, double x1, double x);

typedef struct {
    double x0, y0, vx0, vy0, t0; /* launch: the first sample above the level */
    double x1, y1, t1;           /* landing: the last sample above the level */
    int struck;                  /* vx changed in the air: a contact */
} probe_flight;

/* The flight's effective gravity (the equation above); NAN when it cannot be taken: vx0 = 0,
 * or launch and landing at the same x (one sample in the air). */
double probe_flight_g(const probe_flight *f);

typedef struct probe_flights probe_flights;

/* A tracker for grains with identities 0..n-1 (n may grow at a later sample). NULL: no memory. */
probe_flights *probe_flights_create(void);
void probe_flights_destroy(probe_flights *pf);
/* One sample: each grain's state (v must carry vx, vy) against the surface top0 (nb bins over
 * [x0, x1)) raised by above. ids[i] is grain i's identity, 0..v->n-1. 0, or -1 (no memory, an
 * identity out of range, or a view without velocities). */
int probe_flights_sample(probe_flights *pf, const probe_view *v, const int *ids, const double *top0, int nb,
                         double x0, double x1, double above, double time);
int probe_flights_count(const probe_flights *pf);
const probe_flight *probe_flights_get(const probe_flights *pf, int k);
/* The measure (PROBE_M_G_EFF ... PROBE_M_FLIGHTS) over the flights landed so far, distances
 * from origin (it sorts in the tracker's own scratch). */
double probe_flights_measure(probe_flights *pf, int measure, double origin);
/* The unit of a measure ("m/s2", "s2/m", "m", "m/s", ""). */
const char *probe_flights_unit(int measure);

#endif
