/* dem_integrate.h - the time integration of one particle, written once and used where the
 * step needs it: by the force loop, which integrates a particle as soon as its force is
 * complete (dem_rows.c), and by the step for the particles whose force completes later.
 *
 * Integration (docs/model.md): central difference,
 *     a = F / m + g,   a <- a - alpha |a| sign(v)      (Cundall's local damping, alpha)
 *     v(t + dt/2) = v(t - dt/2) + a dt,   x(t + dt) = x(t) + v(t + dt/2) dt,
 * and likewise for the spin with the torque and I. In a deforming periodic cell v is the
 * velocity relative to the affine flow and positions are remapped, x <- x exp(rate dt); the
 * reference positions of the skin criterion are remapped with them. The local damping
 * measures v against the mean flow of dem_damp_frame (dem_world.h).
 */
#ifndef DEM_INTEGRATE_H
#define DEM_INTEGRATE_H

#include <math.h>

#include "dem_inline.h"
#include "dem_world_impl.h"

/* The step's constants, taken once per step. */
typedef struct {
    double dt, gx, gy, alpha;
    int per;                /* affine remap on */
    double sx, sy;          /* remap factors exp(rate dt) */
    int track;              /* accumulate theta */
    dem_damp_frame df;
} dem_integ;

/* What the step's checks need, accumulated over the particles. */
typedef struct {
    double maxd2;           /* largest squared displacement since the last rebuild */
    double maxv2;           /* largest squared speed */
    double check;           /* sum of squares: non-finite if anything is */
} dem_integ_acc;

static inline dem_integ dem_integ_of(const dem_world *w) {
    dem_integ q;
    q.dt = w->dt;
    q.gx = w->env.gx;
    q.gy = w->env.gy;
    q.alpha = w->mat.local_damping;
    q.per = w->cell.on && (w->cell.rate_x != 0.0 || w->cell.rate_y != 0.0);
    q.sx = q.per ? exp(w->cell.rate_x * q.dt) : 1.0;
    q.sy = q.per ? exp(w->cell.rate_y * q.dt) : 1.0;
    q.track = w->keep.track_rotation;
    q.df = w->damp_frame;
    return q;
}

DEM_INLINE double dem_sgn(double v) { return (double)((v > 0.0) - (v < 0.0)); }

/* Integrate particle p (with its reference position *x0p, *y0p and rotation *thp) under force
 * (fx, fy) and torque t. Callers keep q and acc in locals so that they stay in registers. */
DEM_INLINE void dem_integrate_body(dem_body *restrict p, double *restrict x0p, double *restrict y0p,
                                   double *restrict thp, const dem_integ *q, double fx, double fy,
                                   double t, dem_integ_acc *acc) {
    const double dt = q->dt;
    double ax = fx * p->inv_m + q->gx;
    double ay = fy * p->inv_m + q->gy;
    double aw = t * p->inv_i;
    if (q->alpha > 0.0) {
        double ux = p->vx, uy = p->vy;
        if (q->df.on) {
            ux -= q->df.rate_x * (p->x - q->df.cx);
            uy -= q->df.rate_y * (p->y - q->df.cy);
        }
        ax -= q->alpha * fabs(ax) * dem_sgn(ux);
        ay -= q->alpha * fabs(ay) * dem_sgn(uy);
        aw -= q->alpha * fabs(aw) * dem_sgn(p->w);
    }
    p->vx += ax * dt;
    p->vy += ay * dt;
    p->w += aw * dt;
    p->x += p->vx * dt;
    p->y += p->vy * dt;
    double x0 = *x0p, y0 = *y0p;
    if (q->per) {
        p->x *= q->sx;
        p->y *= q->sy;
        x0 *= q->sx;
        y0 *= q->sy;
        *x0p = x0;
        *y0p = y0;
    }
    if (q->track) *thp += p->w * dt;
    const double ddx = p->x - x0, ddy = p->y - y0;
    const double d2 = ddx * ddx + ddy * ddy;
    const double v2 = p->vx * p->vx + p->vy * p->vy;
    acc->maxd2 = d2 > acc->maxd2 ? d2 : acc->maxd2;
    acc->maxv2 = v2 > acc->maxv2 ? v2 : acc->maxv2;
    acc->check += d2 + v2 + p->w * p->w; /* NaN or inf anywhere makes this non-finite */
}

/* The same for slot i of w. */
DEM_INLINE void dem_integrate_one(dem_world *restrict w, const dem_integ *q, int i, double fx,
                                  double fy, double t, dem_integ_acc *acc) {
    dem_integ_acc a = *acc;
    const dem_integ qq = *q;
    dem_integrate_body(&w->b[i], &w->x0[i], &w->y0[i], &w->theta[i], &qq, fx, fy, t, &a);
    *acc = a;
}

#endif
