/* probe_ejecta.c - the ballistic flights of ejected grains (see probe_ejecta.h). */
#include "probe_ejecta.h"

#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "scene.h"

#define VX(v, i) ((v)->x[(size_t)(i) * (v)->stride])
#define VY(v, i) ((v)->y[(size_t)(i) * (v)->stride])
#define VR(v, i) ((v)->r[(size_t)(i) * (v)->stride])
#define VVX(v, i) ((v)->vx[(size_t)(i) * (v)->stride])
#define VVY(v, i) ((v)->vy[(size_t)(i) * (v)->stride])

/* A change of vx larger than this fraction of the launch's (or of 1 mm/s, for a grain launched
 * straight up) is a contact: in the air vx does not change at all. */
#define STRUCK_REL 1e-6
#define STRUCK_ABS 1e-3

double probe_surface_at(const double *top0, int nb, double x0, double x1, double x) {
    const double kd = floor((x - x0) / ((x1 - x0) / nb));
    const int k = !(kd >= 0) ? 0
                  : kd >= nb ? nb - 1
                             : (int)kd; /* clamped before the cast; NAN: 0 */
    for (int d = 0; d < nb; d++) {
        if (k - d >= 0 && !isnan(top0[k - d])) return top0[k - d];
        if (k + d < nb && !isnan(top0[k + d])) return top0[k + d];
    }
    return NAN;
}

double probe_flight_g(const probe_flight *f) {
    const double dx = f->x1 - f->x0;
    if (f->vx0 == 0 || dx == 0) return NAN;
    const double t = dx / f->vx0; /* the time of flight the range gives */
    if (!(t > 0)) return NAN;     /* moved against vx0: not one free flight */
    return 2 * (f->vy0 * t - (f->y1 - f->y0)) / (t * t);
}

/* --- the tracker ------------------------------------------------------------------------ */

struct probe_flights {
    int n, cap;                  /* grains tracked (by identity) */
    unsigned char *flying;       /* by identity */
    probe_flight *cur;           /* by identity: the flight in progress */
    int n_done, cap_done;
    probe_flight *done;          /* the landed flights, in landing order */
    double *scratch;             /* cap_done: the values a measure sorts */
};

probe_flights *probe_flights_create(void) { return calloc(1, sizeof(probe_flights)); }

void probe_flights_destroy(probe_flights *pf) {
    if (!pf) return;
    free(pf->flying);
    free(pf->cur);
    free(pf->done);
    free(pf->scratch);
    free(pf);
}

static int grow_grains(probe_flights *pf, int n) {
    if (n <= pf->cap) return 0;
    unsigned char *fl = realloc(pf->flying, (size_t)n);
    if (!fl) return -1;
    pf->flying = fl;
    probe_flight *c = realloc(pf->cur, (size_t)n * sizeof *c);
    if (!c) return -1;
    pf->cur = c;
    memset(pf->flying + pf->cap, 0, (size_t)(n - pf->cap));
    pf->cap = n;
    return 0;
}

static int land(probe_flights *pf, const probe_flight *f) {
    if (pf->n_done == pf->cap_done) {
        const int cap = pf->cap_done ? 2 * pf->cap_done : 256;
        probe_flight *d = realloc(pf->done, (size_t)cap * sizeof *d);
        if (!d) return -1;
        pf->done = d;
        double *s = realloc(pf->scratch, (size_t)cap * sizeof *s);
        if (!s) return -1;
        pf->scratch = s;
        pf->cap_done = cap;
    }
    pf->done[pf->n_done++] = *f;
    return 0;
}

int probe_flights_sample(probe_flights *pf, const probe_view *v, const int *ids, const double *top0,
                         int nb, double x0, double x1, double above, double time) {
    if (!v->vx || !v->vy || grow_grains(pf, v->n)) return -1;
    for (int i = 0; i < v->n; i++)
        if (ids[i] < 0 || ids[i] >= v->n) return -1; /* identities are 0..n-1 */
    for (int i = 0; i < v->n; i++) {
        const int id = ids[i];
        const double x = VX(v, i), y = VY(v, i), vx = VVX(v, i), vy = VVY(v, i);
        const double level = probe_surface_at(top0, nb, x0, x1, x) + above;
        const int up = y - VR(v, i) > level;
        probe_flight *f = &pf->cur[id];
        if (pf->flying[id]) {
            if (up) {
                /* the first contact ends the free part; the flight goes on to the landing */
                if (!f->struck && fabs(vx - f->vx0) > STRUCK_REL * fmax(fabs(f->vx0), STRUCK_ABS))
                    f->struck = 1;
                if (!f->struck) f->x1 = x, f->y1 = y, f->t1 = time;
                f->xe = x, f->ye = y;
                continue;
            }
            pf->flying[id] = 0; /* back down through the level: it came down where last seen */
            if (land(pf, f)) return -1;
        } else if (up && vy > 0) {
            *f = (probe_flight){x, y, vx, vy, time, x, y, time, x, y, 0};
            pf->flying[id] = 1;
        }
    }
    if (v->n > pf->n) pf->n = v->n;
    return 0;
}

int probe_flights_count(const probe_flights *pf) { return pf->n_done; }
const probe_flight *probe_flights_get(const probe_flights *pf, int k) { return &pf->done[k]; }

static int cmp_double(const void *a, const void *b) {
    const double x = *(const double *)a, y = *(const double *)b;
    return (x > y) - (x < y);
}

/* The q-quantile of a[0..m-1] (sorted here) by the nearest rank, ceil(q m); the median is the
 * mean of the two middle values for an even m. NAN for m = 0. */
static double quantile(double *a, int m, double q) {
    if (m == 0) return NAN;
    qsort(a, (size_t)m, sizeof *a, cmp_double);
    if (q == 0.5) return m % 2 ? a[m / 2] : 0.5 * (a[m / 2 - 1] + a[m / 2]);
    int k = (int)ceil(q * m) - 1;
    if (k < 0) k = 0;
    return a[k];
}

double probe_flights_measure(probe_flights *pf, int measure, double origin) {
    if (measure == PROBE_M_FLIGHTS) return pf->n_done;
    if (measure == PROBE_M_STRUCK) {
        int n = 0;
        for (int k = 0; k < pf->n_done; k++) n += pf->done[k].struck;
        return n;
    }
    double *scratch = pf->scratch;
    int m = 0;
    for (int k = 0; k < pf->n_done; k++) {
        const probe_flight *f = &pf->done[k];
        if (measure == PROBE_M_REACH) scratch[m++] = fabs(f->xe - origin);
        else if (measure == PROBE_M_SPEED) scratch[m++] = hypot(f->vx0, f->vy0);
        else if (f->t1 > f->t0) { /* a free part of two samples at least */
            const double g = probe_flight_g(f);
            if (isnan(g)) continue; /* not a flight the law can be solved for */
            scratch[m++] = measure == PROBE_M_G_EFF ? g : 1 / g;
        }
    }
    return quantile(scratch, m, measure == PROBE_M_REACH ? 0.9 : 0.5);
}

const char *probe_flights_unit(int measure) {
    switch (measure) {
    case PROBE_M_G_EFF: return "m/s2";
    case PROBE_M_RANGE_V2: return "s2/m";
    case PROBE_M_SPEED: return "m/s";
    case PROBE_M_FLIGHTS:
    case PROBE_M_STRUCK: return "";
    default: return "m";
    }
}
