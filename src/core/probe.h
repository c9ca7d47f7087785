/* probe.h - named measurements of a free scene, sampled while it runs.
 *
 * A scene declares probes in repeatable [probe] sections (scene_read.c parses them into
 * scene_probe); a probe_set samples each one at its cadence and keeps the series, which the
 * run writes to probes.csv, draws in the frame's plot panel and evaluates [check]s against.
 *
 * The measurements themselves are pure functions of a const view of the grains (positions,
 * radii; masses are rho pi r^2 per metre of thickness, as in the world), so a test places
 * grains by hand and checks the number. probe_set_sample returns -1 for an identity outside
 * 0..n-1 or no memory; the run reports it. Lengths are metres, angles degrees, flows kg/s per
 * metre of thickness (the world is 2D).
 *
 *   flow    mass crossing the segment from -> to per unit time, signed: positive when grains
 *           cross towards the segment's left-hand normal (rotate to - from by +90 deg), the
 *           mass of the last `window` seconds over window
 *   front   the farthest grain edge along axis (x, -x, y or -y), of the grains whose centre
 *           is above `above` (default: all), minus origin. With `gap`, the end of the deposit
 *           that starts at origin: along the axis the grains' extents [c - r, c + r] are
 *           joined from origin on across empty gaps of at most `gap`, and the front is where
 *           the first wider gap begins, so a grain that bounced or rolled ahead of the deposit
 *           over empty floor does not count (the deposit's edge of the granular-collapse
 *           experiments, Lube et al. 2005, rather than the farthest stray grain)
 *   height  the top of the bed: at x = at (the highest disk surface over that vertical), or
 *           the highest disk top in range = x0 x1
 *   angle   the surface slope over range = x0 x1: the top grain of each of `bins` bins, a
 *           least-squares line through their tops, atan |slope| in degrees
 *   crater  depth (measure = depth) or width (measure = width) of a depression below the
 *           initial surface (the first sample's top profile, `bins` bins over range): depth
 *           is the largest drop, width the span of the bins that dropped by more than `above`
 *           (default one mean grain diameter), or the slope of its walls (measure = wall, deg:
 *           the surface now, probe_wall.h; NAN while the walls are lower than `above`)
 *   ejecta  measure = farthest (default): the farthest distance |x - origin| reached so far by
 *           a grain whose bottom is more than `above` above the initial surface at its x
 *           (range and bins as crater); the other measures follow each grain's flight from
 *           launch to landing through that level (probe_ejecta.h: g_eff, range_per_v2, reach,
 *           speed, flights, struck)
 *   body    a rigid body's reading (body = N, 1-based; measure): depth, its lowest point below
 *           the initial surface under it (the first sample's highest grain top within the
 *           body's width about its x); sinkage, the drop of its lowest point since its first
 *           contact (dem_body.h); force, the grains' vertical force on it fy (N/m), the mean
 *           since the previous sample (its impulse over the time between); pressure, that
 *           force over its horizontal width (Pa: a footing's bearing pressure); x, y its centre;
 *           target, a force drive's target load over its width (Pa: the ramp, dem_body.h);
 *           bearing, the bearing capacity q_ult by a settlement criterion (settlement = s, m):
 *           the largest pressure of the samples up to the first at which the sinkage reaches s
 *           (the peak of a curve that peaks before s, else the pressure at s; s = B/10 is the
 *           classical criterion for a footing of width B), NAN until then
 *   kinetic the grains' kinetic energy, translation and spin, sum of m v^2 / 2 + I w^2 / 2 with
 *           I = m r^2 / 2 (J/m): it peaks as a collapse flows and falls to nothing as it comes
 *           to rest, so a [check] stat = tdecay on it is the time the motion ends
 */
#ifndef PROBE_H
#define PROBE_H

#include <stddef.h>

#include "dem_body.h"
#include "scene.h"

/* A const view of the grains: x[i * stride], y[i * stride], r[i * stride] (stride in doubles,
 * so a dem_body array is viewed in place with stride 8 and plain arrays with stride 1). */
typedef struct {
    int n;
    size_t stride;
    const double *x, *y, *r;
    double density;          /* kg/m^3: mass = density pi r^2 per metre */
    int n_bodies;            /* the world's rigid bodies (type = body reads them) */
    const dem_body_state *bodies;
    const double *vx, *vy, *w; /* velocities (m/s) and spins (rad/s), same stride; NULL: not
                                * known (ejecta flights and the kinetic probe need them) */
} probe_view;

/* --- pure measurements ---------------------------------------------------------------- */

/* Mass that crossed the segment (ax, ay) -> (bx, by) between two positions of the same grains
 * (prev and cur in the same order, same n), signed as above. */
double probe_flow_crossed(const probe_view *prev, const probe_view *cur, double ax, double ay,
                          double bx, double by);
/* axis: 0 = +x, 1 = -x, 2 = +y, 3 = -y. Only grains with y > above. NAN if none. */
double probe_front(const probe_view *v, int axis, double above);
/* The end of the deposit from origin along axis (probe.h, front with gap): the grains with
 * y > above (NAN: all) whose extents join origin across empty gaps of at most gap. A position
 * like probe_front's (origin itself when no grain reaches past it); NAN if no grain is above.
 * scratch holds 2 n doubles. */
double probe_front_gap(const probe_view *v, int axis, double above, double origin, double gap,
                       double *scratch);
/* The kinetic energy of the grains, J per metre of thickness; NAN without velocities. */
double probe_kinetic(const probe_view *v);
/* The highest disk surface over the vertical x = at; NAN if none reaches it. */
double probe_height_at(const probe_view *v, double at);
/* The highest disk top (y + r) of the grains with x0 <= x < x1; NAN if none. */
double probe_height_band(const probe_view *v, double x0, double x1);
/* The top (y + r) of the highest grain in each of nb bins over [x0, x1); top[k] = NAN where a
 * bin is empty. xs[k] receives that grain's x (NULL: not wanted). */
void probe_profile(const probe_view *v, double x0, double x1, int nb, double *top, double *xs);
/* The mean over nb bins of [x0, x1) of each bin's highest grain top (empty bins left out; NaN
 * when all are): a surface's level that one grain rolling off does not move, as the highest
 * grain of a band (probe_height_band) does. scratch holds nb doubles. */
double probe_height_mean(const probe_view *v, double x0, double x1, int nb, double *scratch);
/* atan |slope| (deg) of the least-squares line through the profile's points; NAN with fewer
 * than two bins holding grains. */
double probe_angle(const probe_view *v, double x0, double x1, int nb, double *scratch);
/* The angle (deg) of a face: over nb bins of [x0, x1) the profile of highest grain tops (an
 * empty bin at the floor, the lowest grain bottom), its height H from the lowest bin to the
 * highest; walking from the highest bin towards the lower end of the range, where the profile
 * falls through 80 % and 20 % of H (linear between bin centres): atan(0.6 H / dx). A vertical
 * step reads atan(H / w) (84 deg for H = 10 w), a straight slope its own angle. NAN without a
 * fall. scratch holds nb doubles. */
double probe_face_angle(const probe_view *v, double x0, double x1, int nb, double *scratch);
/* Depth and width of the drop of top below top0 (nb bins over [x0, x1)): depth is the largest
 * drop of a bin still holding grains; width spans the bins around that deepest one that
 * dropped by more than min_drop (or were emptied), contiguously (0 when the deepest drop is
 * not above min_drop). */
void probe_crater(const double *top0, const double *top, int nb, double x0, double x1,
                  double min_drop, double *depth, double *width);
/* Farthest |x - origin| of a grain whose bottom is above top0 (nearest bin) + above. -1 if none. */
double probe_ejecta(const probe_view *v, const double *top0, int nb, double x0, double x1,
                    double origin, double above);

/* A body's reading: measure is PROBE_M_DEPTH (surface0 - lowest; NAN without a surface),
 * _SINKAGE, _FORCE (fy), _PRESSURE (fy / width; NAN for a body without width), _TARGET (the
 * force servo's target / width), _X or _Y (_BEARING needs the series: the probe set keeps it). */
double probe_body(const dem_body_state *b, int measure, double surface0);

/* --- the sampled set ------------------------------------------------------------------- */

typedef struct probe_set probe_set;

/* The probes of s; NULL with err (out of memory). A scene without probes gives a set of 0.
 * The set samples every probe at one cadence: every N steps, N the smallest [probe] every
 * given, or (none given) every `interval` seconds of simulated time (the frame interval). */
probe_set *probe_set_create(const scene *s, double interval, char *err, size_t errlen);
void probe_set_destroy(probe_set *p);
int probe_set_count(const probe_set *p);
/* Is a sample due at this step (every = N steps, or every `interval` seconds of time)? */
int probe_set_due(const probe_set *p, long step, double time);
/* Take one sample of every probe. ids[i] is grain i's stable identity (0..n-1): flow follows
 * each grain across samples by it. Returns 0 or -1 (out of memory, or a set of given probes). */
int probe_set_sample(probe_set *p, const probe_view *v, const int *ids, double time);
/* A set of n probes whose values the caller records instead of measuring them from the grains:
 * a test's own readings (a shear box's stress and displacement, shear_box.h), kept, charted
 * and drawn in a frame's plot panel as a scene's probes are. names[k] (at most 31 bytes) and
 * units[k] ("m", "Pa" ..., as probe_set_unit gives them) are copied. NULL with err. */
probe_set *probe_set_create_given(int n, const char *const *names, const char *const *units,
                                  char *err, size_t errlen);
/* One row of a given set: values[0..n-1] at time (or whatever clock the caller keeps). Returns 0
 * or -1 (out of memory, or a set of measured probes: probe_set_sample). */
int probe_set_record(probe_set *ps, double time, const double *values);
/* The series so far. */
int probe_set_rows(const probe_set *p);
const double *probe_set_times(const probe_set *p);
const double *probe_set_values(const probe_set *p, int k);
const char *probe_set_name(const probe_set *p, int k);
/* The unit of the values ("m", "deg", "kg/s/m", "N/m", "Pa", "J/m"). */
const char *probe_set_unit(const probe_set *p, int k);
/* Index of the probe named name, or -1. */
int probe_set_find(const probe_set *p, const char *name);

#endif
