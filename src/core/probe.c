/* probe.c - the measurements of probe.h and the sampled set. */
#include "probe.h"
#include "probe_ejecta.h"
#include "probe_wall.h"

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#define VX(v, i) ((v)->x[(size_t)(i) * (v)->stride])
#define VY(v, i) ((v)->y[(size_t)(i) * (v)->stride])
#define VR(v, i) ((v)->r[(size_t)(i) * (v)->stride])

/* --- pure measurements ---------------------------------------------------------------- */

/* Which side of the line through a -> b the point p lies on: the z of (b - a) x (p - a). */
static double side(double ax, double ay, double bx, double by, double px, double py) {
    return (bx - ax) * (py - ay) - (by - ay) * (px - ax);
}

double probe_flow_crossed(const probe_view *prev, const probe_view *cur, double ax, double ay,
                          double bx, double by) {
    double m = 0.0;
    const int n = prev->n < cur->n ? prev->n : cur->n;
    for (int i = 0; i < n; i++) {
        const double px = VX(prev, i), py = VY(prev, i), qx = VX(cur, i), qy = VY(cur, i);
        const double s0 = side(ax, ay, bx, by, px, py), s1 = side(ax, ay, bx, by, qx, qy);
        if ((s0 > 0) == (s1 > 0)) continue; /* same side of the line (s = 0 counts as right) */
        /* the path p -> q crosses the line; it crosses the segment if a and b lie on
         * opposite sides of the path (or one is on it) */
        const double t0 = side(px, py, qx, qy, ax, ay), t1 = side(px, py, qx, qy, bx, by);
        if ((t0 > 0 && t1 > 0) || (t0 < 0 && t1 < 0)) continue;
        const double r = VR(cur, i), mass = cur->density * M_PI * r * r;
        m += s1 > 0 ? mass : -mass; /* towards the left-hand normal is positive */
    }
    return m;
}

double probe_front(const probe_view *v, int axis, double above) {
    double best = -INFINITY;
    for (int i = 0; i < v->n; i++) {
        if (!isnan(above) && !(VY(v, i) > above)) continue;
        const double c = axis < 2 ? VX(v, i) : VY(v, i);
        const double e = (axis % 2 == 0 ? c : -c) + VR(v, i);
        if (e > best) best = e;
    }
    if (best == -INFINITY) return NAN;
    return axis % 2 == 0 ? best : -best;
}

/* Ascending by the lower end of an extent (pairs lo, hi). */
static int by_low_end(const void *a, const void *b) {
    const double x = *(const double *)a, y = *(const double *)b;
    return (x > y) - (x < y);
}

double probe_front_gap(const probe_view *v, int axis, double above, double origin, double gap,
                       double *scratch) {
    /* u: the coordinate along the axis, increasing forwards; each grain covers [u - r, u + r] */
    const double sgn = axis % 2 == 0 ? 1.0 : -1.0;
    int m = 0;
    for (int i = 0; i < v->n; i++) {
        if (!isnan(above) && !(VY(v, i) > above)) continue;
        const double u = sgn * (axis < 2 ? VX(v, i) : VY(v, i)), r = VR(v, i);
        scratch[2 * m] = u - r;
        scratch[2 * m + 1] = u + r;
        m++;
    }
    if (m == 0) return NAN;
    qsort(scratch, (size_t)m, 2 * sizeof(double), by_low_end);
    /* sweep forwards from origin: an extent that begins within gap of the front so far joins
     * the deposit and may carry the front on; the first that begins beyond ends it (every
     * later one begins later still). The union's end does not depend on the order of ties. */
    double front = sgn * origin;
    for (int k = 0; k < m && scratch[2 * k] <= front + gap; k++)
        if (scratch[2 * k + 1] > front) front = scratch[2 * k + 1];
    return sgn * front;
}

double probe_kinetic(const probe_view *v) {
    if (!v->vx || !v->vy || !v->w) return NAN;
    double e = 0.0;
    for (int i = 0; i < v->n; i++) {
        const size_t j = (size_t)i * v->stride;
        const double r = VR(v, i), m = v->density * M_PI * r * r;
        /* m v^2 / 2 + I w^2 / 2, I = m r^2 / 2 for a disk */
        e += 0.5 * m * (v->vx[j] * v->vx[j] + v->vy[j] * v->vy[j]) +
             0.25 * m * r * r * v->w[j] * v->w[j];
    }
    return e;
}

double probe_height_at(const probe_view *v, double at) {
    double best = -INFINITY;
    for (int i = 0; i < v->n; i++) {
        const double dx = VX(v, i) - at, r = VR(v, i);
        if (fabs(dx) > r) continue;
        const double top = VY(v, i) + sqrt(r * r - dx * dx); /* the circle over the vertical */
        if (top > best) best = top;
    }
    return best == -INFINITY ? NAN : best;
}

double probe_height_band(const probe_view *v, double x0, double x1) {
    double best = -INFINITY;
    for (int i = 0; i < v->n; i++) {
        const double x = VX(v, i);
        if (x < x0 || x >= x1) continue;
        const double top = VY(v, i) + VR(v, i);
        if (top > best) best = top;
    }
    return best == -INFINITY ? NAN : best;
}

void probe_profile(const probe_view *v, double x0, double x1, int nb, double *top, double *xs) {
    for (int k = 0; k < nb; k++) {
        top[k] = NAN;
        if (xs) xs[k] = NAN;
    }
    const double w = (x1 - x0) / nb;
    for (int i = 0; i < v->n; i++) {
        const double x = VX(v, i);
        if (x < x0 || x >= x1) continue;
        int k = (int)((x - x0) / w);
        if (k >= nb) k = nb - 1;
        const double t = VY(v, i) + VR(v, i);
        if (isnan(top[k]) || t > top[k]) {
            top[k] = t;
            if (xs) xs[k] = x;
        }
    }
}

double probe_height_mean(const probe_view *v, double x0, double x1, int nb, double *scratch) {
    probe_profile(v, x0, x1, nb, scratch, NULL);
    double sum = 0;
    int m = 0;
    for (int k = 0; k < nb; k++)
        if (!isnan(scratch[k])) sum += scratch[k], m++;
    return m > 0 ? sum / m : NAN;
}

/* Where, walking from bin a towards bin b (step +-1), the profile h first falls to level L:
 * linearly between the bin centres xc(k) = x0 + (k + 1/2) w; NAN when it never does. */
static double crossing(const double *h, int a, int b, double L, double x0, double w) {
    const int s = b > a ? 1 : -1;
    for (int k = a; k != b; k += s)
        if (h[k + s] <= L && h[k] > L) {
            const double f = (h[k] - L) / (h[k] - h[k + s]);
            return x0 + (k + 0.5 + s * f) * w;
        }
    return NAN;
}

double probe_face_angle(const probe_view *v, double x0, double x1, int nb, double *scratch) {
    double *h = scratch;
    probe_profile(v, x0, x1, nb, h, NULL);
    double floor_y = INFINITY;
    for (int i = 0; i < v->n; i++) floor_y = fmin(floor_y, VY(v, i) - VR(v, i));
    if (!isfinite(floor_y)) return NAN;
    double hi = -INFINITY, lo = INFINITY;
    int khi = 0;
    for (int k = 0; k < nb; k++) {
        if (isnan(h[k])) h[k] = floor_y; /* an empty bin: the surface is the floor */
        if (h[k] > hi) hi = h[k], khi = k;
        lo = fmin(lo, h[k]);
    }
    const double H = hi - lo, w = (x1 - x0) / nb;
    if (!(H > 0)) return NAN;
    /* the face descends from the highest bin towards the lower end of the range */
    const double mean_l = h[0] + h[1], mean_r = h[nb - 2] + h[nb - 1];
    const int end = mean_r < mean_l ? nb - 1 : 0;
    const double a = crossing(h, khi, end, lo + 0.8 * H, x0, w),
                 b = crossing(h, khi, end, lo + 0.2 * H, x0, w);
    if (isnan(a) || isnan(b)) return NAN;
    return atan2(0.6 * H, fabs(b - a)) * 180.0 / M_PI;
}

double probe_angle(const probe_view *v, double x0, double x1, int nb, double *scratch) {
    double *top = scratch, *xs = scratch + nb;
    probe_profile(v, x0, x1, nb, top, xs);
    /* least squares y = a + b x: b = sum (x - xm)(y - ym) / sum (x - xm)^2 */
    double sx = 0, sy = 0;
    int m = 0;
    for (int k = 0; k < nb; k++)
        if (!isnan(top[k])) sx += xs[k], sy += top[k], m++;
    if (m < 2) return NAN;
    const double xm = sx / m, ym = sy / m;
    double sxy = 0, sxx = 0;
    for (int k = 0; k < nb; k++)
        if (!isnan(top[k])) {
            sxy += (xs[k] - xm) * (top[k] - ym);
            sxx += (xs[k] - xm) * (xs[k] - xm);
        }
    if (!(sxx > 0)) return NAN;
    return atan(fabs(sxy / sxx)) * 180.0 / M_PI;
}

void probe_crater(const double *top0, const double *top, int nb, double x0, double x1,
                  double min_drop, double *depth, double *width) {
    /* a bin emptied of grains has dropped by an unknown amount: it counts in the width, not
     * in the depth */
    double d = 0.0;
    int deepest = -1;
    for (int k = 0; k < nb; k++) {
        if (isnan(top0[k])) continue;
        const double drop = isnan(top[k]) ? INFINITY : top0[k] - top[k];
        if (isfinite(drop) && drop > d) d = drop, deepest = k;
    }
    *depth = d;
    *width = 0.0;
    if (deepest < 0 || !(d > min_drop)) return;
    /* the crater is the depression around its deepest bin: the run of bins on either side
     * that dropped by more than min_drop; a bin further out that a grain was knocked off is
     * not the crater */
    int first = deepest, last = deepest;
    while (first > 0 && !isnan(top0[first - 1]) &&
           (isnan(top[first - 1]) || top0[first - 1] - top[first - 1] > min_drop))
        first--;
    while (last < nb - 1 && !isnan(top0[last + 1]) &&
           (isnan(top[last + 1]) || top0[last + 1] - top[last + 1] > min_drop))
        last++;
    *width = (last - first + 1) * (x1 - x0) / nb;
}

double probe_ejecta(const probe_view *v, const double *top0, int nb, double x0, double x1,
                    double origin, double above) {
    double best = -1.0;
    for (int i = 0; i < v->n; i++) {
        const double x = VX(v, i), surface = probe_surface_at(top0, nb, x0, x1, x);
        if (isnan(surface)) return -1.0; /* no bin had grains */
        if (!(VY(v, i) - VR(v, i) > surface + above)) continue;
        const double dist = fabs(x - origin);
        if (dist > best) best = dist;
    }
    return best;
}

double probe_body(const dem_body_state *b, int measure, double surface0) {
    switch (measure) {
    case PROBE_M_DEPTH: return surface0 - b->lowest; /* NAN propagates: no grains under it */
    case PROBE_M_SINKAGE: return b->sinkage;
    case PROBE_M_FORCE: return b->fy;
    case PROBE_M_PRESSURE: return b->width > 0 ? b->fy / b->width : NAN;
    case PROBE_M_TARGET: return b->width > 0 ? b->target / b->width : NAN;
    case PROBE_M_X: return b->x;
    case PROBE_M_Y: return b->y;
    default: return NAN;
    }
}

/* --- the sampled set ------------------------------------------------------------------- */

typedef struct {
    scene_probe cfg;
    double *values;          /* one per row */
    double *top0;            /* crater, ejecta: the initial profile (bins) */
    double *scratch;         /* angle, crater: 2 x bins; front with gap: 2 x grains */
    int cap_scratch;         /* front with gap: grains scratch holds */
    int height_bins;         /* height with range and bins: the mean of the bins' tops */
    double reach;            /* ejecta: the farthest so far */
    probe_flights *flights;  /* ejecta measures other than farthest */
    double surface0;         /* body: the initial surface under it (NAN: none) */
    double impulse0, time0;  /* body: its impulse and the time at the last sample */
    double bearing;          /* body, bearing: the largest pressure up to the settlement */
    int bearing_reached;     /* body, bearing: the settlement has been reached */
    /* flow: the last positions by grain id, and the crossings of the recent samples */
    double *px, *py, *pr;
    int n_prev;
    double *cross_t, *cross_m;
    int n_cross, cap_cross, head_cross;
    char unit[16];           /* a given probe's unit ("": a measured one) */
} probe;

struct probe_set {
    int n;
    int given;               /* 1: the values are recorded by the caller (probe_set_record) */
    probe p[SCENE_MAX_PROBES];
    long every;              /* steps; 0: interval */
    double interval, next_time;
    int rows, cap;
    double *times;
};

probe_set *probe_set_create(const scene *s, double interval, char *err, size_t errlen) {
    probe_set *ps = calloc(1, sizeof *ps);
    if (!ps) return snprintf(err, errlen, "out of memory for the probes"), NULL;
    ps->n = s->n_probes;
    ps->interval = interval;
    for (int k = 0; k < ps->n; k++) {
        probe *p = &ps->p[k];
        p->cfg = s->probes[k];
        /* the defaults of the keys not given (scene_defaults.c leaves them -1, 0 or NAN) */
        if (p->cfg.axis < 0) p->cfg.axis = 0;
        if (p->cfg.measure < 0)
            p->cfg.measure = p->cfg.type == PROBE_BODY ? PROBE_M_SINKAGE
                             : p->cfg.type == PROBE_EJECTA ? PROBE_M_FARTHEST : PROBE_M_DEPTH;
        if (isnan(p->cfg.origin)) p->cfg.origin = 0;
        p->height_bins = p->cfg.type == PROBE_HEIGHT && p->cfg.bins > 0 ? p->cfg.bins : 0;
        if (p->cfg.bins <= 0) p->cfg.bins = 20;
        if (p->cfg.every > 0 && (ps->every == 0 || p->cfg.every < ps->every))
            ps->every = p->cfg.every;
        p->reach = -1.0;
        p->bearing = -INFINITY;
        const int nb = p->cfg.bins;
        if (p->cfg.type == PROBE_ANGLE || p->cfg.type == PROBE_CRATER ||
            p->cfg.type == PROBE_EJECTA || p->height_bins) {
            p->scratch = malloc(2 * (size_t)nb * sizeof(double));
            p->top0 = malloc((size_t)nb * sizeof(double));
            if (p->cfg.type == PROBE_EJECTA && p->cfg.measure != PROBE_M_FARTHEST)
                p->flights = probe_flights_create();
            if (!p->scratch || !p->top0 ||
                (p->cfg.type == PROBE_EJECTA && p->cfg.measure > PROBE_M_FARTHEST && !p->flights)) {
                probe_set_destroy(ps);
                return snprintf(err, errlen, "out of memory for the probes"), NULL;
            }
        }
    }
    return ps;
}

void probe_set_destroy(probe_set *ps) {
    if (!ps) return;
    for (int k = 0; k < ps->n; k++) {
        probe *p = &ps->p[k];
        free(p->values);
        free(p->top0);
        free(p->scratch);
        free(p->px);
        free(p->py);
        free(p->pr);
        free(p->cross_t);
        free(p->cross_m);
        probe_flights_destroy(p->flights);
    }
    free(ps->times);
    free(ps);
}

int probe_set_count(const probe_set *ps) { return ps->n; }

int probe_set_due(const probe_set *ps, long step, double time) {
    if (ps->n == 0 || ps->given) return 0; /* a given set is recorded, never sampled */
    if (ps->every > 0) return step % ps->every == 0;
    return time + 1e-15 >= ps->next_time;
}

/* The mean mean-grain diameter: crater's default drop threshold. */
static double mean_diameter(const probe_view *v) {
    double s = 0;
    for (int i = 0; i < v->n; i++) s += 2 * VR(v, i);
    return v->n ? s / v->n : 0.0;
}

/* The flow probe: crossings since the last sample (grains followed by id), then the mass of
 * the crossings within the window over the window. */
static int sample_flow(probe *p, const probe_view *v, const int *ids, double time, double *out) {
    const scene_probe *c = &p->cfg;
    double crossed = 0.0;
    for (int i = 0; i < v->n; i++)
        if (ids[i] < 0 || ids[i] >= v->n) return -1; /* identities are 0..n-1 */
    if (p->n_prev == v->n) {
        /* this sample's positions in id order, beside the last ones */
        double *cx = malloc((size_t)v->n * 3 * sizeof(double));
        if (!cx) return -1;
        for (int i = 0; i < v->n; i++) {
            const int id = ids[i];
            cx[3 * (size_t)id] = VX(v, i);
            cx[3 * (size_t)id + 1] = VY(v, i);
            cx[3 * (size_t)id + 2] = VR(v, i);
        }
        probe_view prev = {v->n, 1, p->px, p->py, p->pr, v->density, 0, NULL, NULL, NULL, NULL};
        probe_view cur = {v->n, 3, cx, cx + 1, cx + 2, v->density, 0, NULL, NULL, NULL, NULL};
        crossed = probe_flow_crossed(&prev, &cur, c->from[0], c->from[1], c->to[0], c->to[1]);
        for (int i = 0; i < v->n; i++) {
            p->px[i] = cx[3 * (size_t)i];
            p->py[i] = cx[3 * (size_t)i + 1];
            p->pr[i] = cx[3 * (size_t)i + 2];
        }
        free(cx);
    } else {
        free(p->px);
        free(p->py);
        free(p->pr);
        p->px = malloc((size_t)v->n * sizeof(double));
        p->py = malloc((size_t)v->n * sizeof(double));
        p->pr = malloc((size_t)v->n * sizeof(double));
        if (!p->px || !p->py || !p->pr) return -1;
        for (int i = 0; i < v->n; i++) {
            p->px[ids[i]] = VX(v, i);
            p->py[ids[i]] = VY(v, i);
            p->pr[ids[i]] = VR(v, i);
        }
        p->n_prev = v->n;
    }
    /* the window: drop crossings older than time - window, keep this one */
    while (p->n_cross > 0 && p->cross_t[p->head_cross] <= time - c->window) {
        p->head_cross++;
        p->n_cross--;
    }
    if (p->head_cross > 0 && p->head_cross + p->n_cross == p->cap_cross) {
        memmove(p->cross_t, p->cross_t + p->head_cross, (size_t)p->n_cross * sizeof(double));
        memmove(p->cross_m, p->cross_m + p->head_cross, (size_t)p->n_cross * sizeof(double));
        p->head_cross = 0;
    }
    if (p->head_cross + p->n_cross == p->cap_cross) {
        int cap = p->cap_cross ? 2 * p->cap_cross : 64;
        double *a = realloc(p->cross_t, (size_t)cap * sizeof(double));
        if (!a) return -1;
        p->cross_t = a;
        double *b = realloc(p->cross_m, (size_t)cap * sizeof(double));
        if (!b) return -1;
        p->cross_m = b;
        p->cap_cross = cap;
    }
    p->cross_t[p->head_cross + p->n_cross] = time;
    p->cross_m[p->head_cross + p->n_cross] = crossed;
    p->n_cross++;
    double m = 0.0;
    for (int i = 0; i < p->n_cross; i++) m += p->cross_m[p->head_cross + i];
    /* before a whole window has passed, the mass over the time so far (none at the start) */
    const double span = time < c->window ? time : c->window;
    *out = span > 0 ? m / span : 0.0;
    return 0;
}

/* The bearing capacity (probe.h): the largest mean pressure of the samples up to the one at
 * which the settlement reaches the criterion (B/10 for a footing of width B: the load at that
 * settlement for a curve that keeps rising, the peak when the footing plunged before it),
 * NAN until then: a footing that has not settled that far has not failed by the criterion. */
static double sample_bearing(probe *p, const dem_body_state *b) {
    if (!p->bearing_reached) {
        const double q = b->width > 0 ? b->fy / b->width : NAN;
        if (isfinite(q) && !(q <= p->bearing)) p->bearing = q;
        if (b->sinkage >= p->cfg.settlement) p->bearing_reached = 1;
    }
    return p->bearing_reached ? p->bearing : NAN;
}

/* The body probe: the surface under the body at the first sample, then the reading. A force
 * or pressure is the mean since the last sample, the change of the body's impulse over the
 * time between (the instantaneous force of a granular bed jumps as force chains form and
 * break, and a sample every few thousand steps would alias those jumps); the first sample
 * reads the force of that step. */
static int sample_body(probe *p, const probe_view *v, double time, double *out) {
    const int k = p->cfg.body - 1;
    if (k < 0 || k >= v->n_bodies) { /* the scene validates body = N against its [body]s */
        *out = NAN;
        return 0;
    }
    dem_body_state b = v->bodies[k];
    if (p->n_prev == 0) {
        p->surface0 = probe_height_band(v, b.x - b.width / 2, b.x + b.width / 2);
        p->n_prev = 1;
    } else if (time > p->time0) {
        b.fy = (b.impulse_y - p->impulse0) / (time - p->time0);
    }
    p->impulse0 = b.impulse_y;
    p->time0 = time;
    if (p->cfg.measure == PROBE_M_BEARING) {
        *out = sample_bearing(p, &b);
        return 0;
    }
    *out = probe_body(&b, p->cfg.measure, p->surface0);
    return 0;
}

/* The front probe; with gap, its sort space grows with the grains. */
static int sample_front(probe *p, const probe_view *v, double *out) {
    const scene_probe *c = &p->cfg;
    if (isnan(c->gap)) {
        *out = probe_front(v, c->axis, c->above) - c->origin;
        return 0;
    }
    if (v->n > p->cap_scratch) {
        double *a = realloc(p->scratch, 2 * (size_t)v->n * sizeof(double));
        if (!a) return -1;
        p->scratch = a;
        p->cap_scratch = v->n;
    }
    *out = probe_front_gap(v, c->axis, c->above, c->origin, c->gap, p->scratch) - c->origin;
    return 0;
}

static int sample_one(probe *p, const probe_view *v, const int *ids, double time, double *out) {
    const scene_probe *c = &p->cfg;
    const int nb = c->bins;
    switch (c->type) {
    case PROBE_FLOW:
        return sample_flow(p, v, ids, time, out);
    case PROBE_FRONT:
        return sample_front(p, v, out);
    case PROBE_KINETIC:
        *out = probe_kinetic(v);
        return 0;
    case PROBE_HEIGHT:
        *out = p->height_bins ? probe_height_mean(v, c->range[0], c->range[1], nb, p->scratch)
               : isnan(c->at) ? probe_height_band(v, c->range[0], c->range[1])
                              : probe_height_at(v, c->at);
        return 0;
    case PROBE_ANGLE:
        *out = c->measure == PROBE_M_FACE
                   ? probe_face_angle(v, c->range[0], c->range[1], nb, p->scratch)
                   : probe_angle(v, c->range[0], c->range[1], nb, p->scratch);
        return 0;
    case PROBE_BODY:
        return sample_body(p, v, time, out);
    default:
        break;
    }
    /* crater, ejecta: measured against the profile of the first sample */
    if (p->n_prev == 0) {
        probe_profile(v, c->range[0], c->range[1], nb, p->top0, NULL);
        p->n_prev = 1;
    }
    if (c->type == PROBE_CRATER) {
        double depth, width;
        probe_profile(v, c->range[0], c->range[1], nb, p->scratch, NULL);
        const double drop = isnan(c->above) ? mean_diameter(v) : c->above;
        probe_crater(p->top0, p->scratch, nb, c->range[0], c->range[1], drop, &depth, &width);
        *out = c->measure == PROBE_M_WIDTH ? width
               : c->measure == PROBE_M_WALL
                   ? probe_wall_angle(v, c->range[0], c->range[1], nb, drop, p->scratch)
                   : depth;
        return 0;
    }
    if (p->flights) {
        if (probe_flights_sample(p->flights, v, ids, p->top0, nb, c->range[0], c->range[1],
                                 c->above, time))
            return -1;
        *out = probe_flights_measure(p->flights, c->measure, c->origin);
        return 0;
    }
    const double e = probe_ejecta(v, p->top0, nb, c->range[0], c->range[1], c->origin, c->above);
    if (e > p->reach) p->reach = e;
    *out = p->reach < 0 ? 0.0 : p->reach; /* the range reached so far */
    return 0;
}

/* Room for one more row. 0 or -1 (out of memory). */
static int grow_rows(probe_set *ps) {
    if (ps->rows < ps->cap) return 0;
    int cap = ps->cap ? 2 * ps->cap : 256;
    double *t = realloc(ps->times, (size_t)cap * sizeof(double));
    if (!t) return -1;
    ps->times = t;
    for (int k = 0; k < ps->n; k++) {
        double *a = realloc(ps->p[k].values, (size_t)cap * sizeof(double));
        if (!a) return -1;
        ps->p[k].values = a;
    }
    ps->cap = cap;
    return 0;
}

int probe_set_sample(probe_set *ps, const probe_view *v, const int *ids, double time) {
    if (ps->given || grow_rows(ps)) return -1;
    for (int k = 0; k < ps->n; k++)
        if (sample_one(&ps->p[k], v, ids, time, &ps->p[k].values[ps->rows])) return -1;
    ps->times[ps->rows++] = time;
    if (ps->interval > 0)
        while (ps->next_time <= time + 1e-15) ps->next_time += ps->interval;
    return 0;
}

probe_set *probe_set_create_given(int n, const char *const *names, const char *const *units,
                                  char *err, size_t errlen) {
    if (n < 1 || n > SCENE_MAX_PROBES)
        return snprintf(err, errlen, "%d given probes: 1 to %d can be recorded", n,
                        SCENE_MAX_PROBES),
               NULL;
    probe_set *ps = calloc(1, sizeof *ps);
    if (!ps) return snprintf(err, errlen, "out of memory for the probes"), NULL;
    ps->n = n;
    ps->given = 1;
    for (int k = 0; k < n; k++) {
        snprintf(ps->p[k].cfg.name, sizeof ps->p[k].cfg.name, "%s", names[k]);
        snprintf(ps->p[k].unit, sizeof ps->p[k].unit, "%s", units[k]);
    }
    return ps;
}

int probe_set_record(probe_set *ps, double time, const double *values) {
    if (!ps->given || grow_rows(ps)) return -1;
    for (int k = 0; k < ps->n; k++) ps->p[k].values[ps->rows] = values[k];
    ps->times[ps->rows++] = time;
    return 0;
}

int probe_set_rows(const probe_set *ps) { return ps->rows; }
const double *probe_set_times(const probe_set *ps) { return ps->times; }
const double *probe_set_values(const probe_set *ps, int k) { return ps->p[k].values; }
const char *probe_set_name(const probe_set *ps, int k) { return ps->p[k].cfg.name; }

const char *probe_set_unit(const probe_set *ps, int k) {
    if (ps->given) return ps->p[k].unit;
    switch (ps->p[k].cfg.type) {
    case PROBE_FLOW: return "kg/s/m";
    case PROBE_ANGLE: return "deg";
    case PROBE_CRATER: return ps->p[k].cfg.measure == PROBE_M_WALL ? "deg" : "m";
    case PROBE_KINETIC: return "J/m";
    case PROBE_EJECTA: return probe_flights_unit(ps->p[k].cfg.measure);
    case PROBE_BODY:
    {
        const int m = ps->p[k].cfg.measure;
        return m == PROBE_M_FORCE                                                  ? "N/m"
               : m == PROBE_M_PRESSURE || m == PROBE_M_TARGET || m == PROBE_M_BEARING ? "Pa"
                                                                                      : "m";
    }
    default: return "m";
    }
}

int probe_set_find(const probe_set *ps, const char *name) {
    for (int k = 0; k < ps->n; k++)
        if (!strcmp(ps->p[k].cfg.name, name)) return k;
    return -1;
}
