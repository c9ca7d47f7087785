/* probe_ejecta.h - the ballistic flights of ejected grains: each grain followed from its launch
 * to its landing, and the statistics of the flights that the crater scene measures.
 *
 * A flight starts at the first sample at which a grain's bottom is more than `above` over the
 * initial surface at its x (the nearest bin of the first sample's top profile) while it moves
 * up (vy > 0), and ends at the first sample at which the bottom is back at or below that level:
 * it came down where it was last seen above it (xe, ye). Its launch is the first sample in the
 * air (x0, y0, vx0, vy0, t0). Its free part runs from the launch to the last sample (x1, y1,
 * t1) before its vx changed: in the air nothing but a contact changes vx (gravity is
 * vertical, so the integrator adds f_x / m dt = 0 exactly; dem_integrate.h), so a flight with
 * a contact in the air (on the raised rim, or with another grain) is marked struck and its
 * free part ends there. The two ends of a free part are states of a grain in free flight,
 * which the drag-free ballistic law ties together,
 *
 *     y1 - y0 = vy0 t - g t^2 / 2,   t = (x1 - x0) / vx0,
 *
 * for y1 = y0 the range x1 - x0 = 2 vx0 vy0 / g = v^2 sin(2 theta) / g. Solved for g, each
 * flight gives an effective gravity
 *
 *     g_eff = 2 (vy0 t - (y1 - y0)) / t^2,
 *
 * the world's g for a grain in free flight (the velocities are the integrator's half-step
 * ones, g dt / 2 off). Cundall's local damping also acts on a falling grain (on a = g): a scene
 * that measures ballistics runs without it. A grain that comes to rest above the level (on
 * the raised rim) has not landed: its flight is not counted.
 *
 * Measures (scene_probe.measure of an ejecta probe), over the flights landed so far:
 *   g_eff         median g_eff of the free parts of two samples or more (m/s^2)
 *   range_per_v2  median of 1 / g_eff over the same: the range per v^2 sin 2 theta (s^2/m),
 *                 1 / g; the Moon's over the Earth's is 9.81 / 1.62
 *   reach         the 90th percentile of the landing distance |xe - origin| (m): the
 *                 curtain's edge, robust to the one farthest grain
 *   speed         median launch speed |v0| (m/s)
 *   flights       how many
 *   struck        how many of them touched something in the air
 * Each is NAN while no flight it takes has landed (flights, struck: 0).
 */
#ifndef PROBE_EJECTA_H
#define PROBE_EJECTA_H

#include "probe.h"

/* The initial surface at x: top0 of the nearest bin that had grains (nb bins over [x0, x1),
 * x outside the range clamped to the end bins); NAN when no bin had grains. */
double probe_surface_at(const double *top0, int nb, double x0, double x1, double x);

typedef struct {
    double x0, y0, vx0, vy0, t0; /* launch: the first sample above the level */
    double x1, y1, t1;           /* the last sample of its free part (vx as at the launch) */
    double xe, ye;               /* the last sample above the level: where it came down */
    int struck;                  /* vx changed in the air: a contact */
} probe_flight;

/* The effective gravity of the flight's free part (the equation above); NAN when it cannot be
 * taken: vx0 = 0, or launch and last free sample at the same x. */
double probe_flight_g(const probe_flight *f);

typedef struct probe_flights probe_flights;

/* A tracker for grains with identities 0..n-1 (n may grow at a later sample). NULL: no memory. */
probe_flights *probe_flights_create(void);
void probe_flights_destroy(probe_flights *pf);
/* One sample: each grain's state (v must carry vx, vy) against the surface top0 (nb bins over
 * [x0, x1)) raised by above. ids[i] is grain i's identity, 0..v->n-1. 0, or -1 (no memory, an
 * identity out of range, or a view without velocities). */
int probe_flights_sample(probe_flights *pf, const probe_view *v, const int *ids, const double *top0,
                         int nb, double x0, double x1, double above, double time);
int probe_flights_count(const probe_flights *pf);
const probe_flight *probe_flights_get(const probe_flights *pf, int k);
/* The measure (PROBE_M_G_EFF ... PROBE_M_STRUCK) over the flights landed so far, distances
 * from origin (it sorts in the tracker's own scratch). */
double probe_flights_measure(probe_flights *pf, int measure, double origin);
/* The unit of a measure ("m/s2", "s2/m", "m", "m/s", ""). */
const char *probe_flights_unit(int measure);

#endif
