/* dem_integrators.c - see dem_integrators.h: the core's force stage, then an integration loop
 * chosen by the caller. */
#include "dem_integrators.h"

#include <math.h>
#include <stdio.h>
#include <string.h>

#include "dem_force.h"
#include "dem_neighbor.h"
#include "dem_world_impl.h"

static double sgn(double v) { return (double)((v > 0.0) - (v < 0.0)); }

/* The integration of one particle: the same expressions, in the same order, as the core's
 * (dem_integrate.h), so the leapfrog reproduces dem_world_step to the bit. Explicit Euler
 * moves the position with the velocity it had before the kick. */
static void integrate(dem_world *w, int i, int euler, double sx, double sy, int per,
                      double *maxd2) {
    dem_body *p = &w->b[i];
    const double dt = w->dt;
    double ax = w->f[i].fx * p->inv_m + w->env.gx;
    double ay = w->f[i].fy * p->inv_m + w->env.gy;
    double aw = w->f[i].t * p->inv_i;
    const double alpha = w->mat.local_damping;
    if (alpha > 0.0) {
        double ux = p->vx, uy = p->vy;
        if (w->damp_frame.on) {
            ux -= w->damp_frame.rate_x * (p->x - w->damp_frame.cx);
            uy -= w->damp_frame.rate_y * (p->y - w->damp_frame.cy);
        }
        ax -= alpha * fabs(ax) * sgn(ux);
        ay -= alpha * fabs(ay) * sgn(uy);
        aw -= alpha * fabs(aw) * sgn(p->w);
    }
    if (euler) {
        p->x += p->vx * dt;
        p->y += p->vy * dt;
        if (w->keep.track_rotation) w->theta[i] += p->w * dt;
        p->vx += ax * dt;
        p->vy += ay * dt;
        p->w += aw * dt;
    } else {
        p->vx += ax * dt;
        p->vy += ay * dt;
        p->w += aw * dt;
        p->x += p->vx * dt;
        p->y += p->vy * dt;
        if (w->keep.track_rotation) w->theta[i] += p->w * dt;
    }
    double x0 = w->x0[i], y0 = w->y0[i];
    if (per) {
        p->x *= sx;
        p->y *= sy;
        x0 *= sx;
        y0 *= sy;
        w->x0[i] = x0;
        w->y0[i] = y0;
    }
    const double ddx = p->x - x0, ddy = p->y - y0;
    const double d2 = ddx * ddx + ddy * ddy;
    if (d2 > *maxd2) *maxd2 = d2;
}

int dem_world_step_with(dem_world *w, dem_integrator m) {
    if (w->force_rebuild) {
        if (dem_neighbor_rebuild(w)) {
            snprintf(w->err, sizeof w->err, "could not build the neighbour list");
            return -1;
        }
        w->cell_shrink = 1.0;
    }
    const int n = w->n;
    memset(w->f, 0, (size_t)n * sizeof *w->f);
    dem_force_pairs(w, 0, n, 0);
    if (w->n_walls > 0) dem_force_walls(w);
    const int per = w->cell.on && (w->cell.rate_x != 0.0 || w->cell.rate_y != 0.0);
    const double sx = per ? exp(w->cell.rate_x * w->dt) : 1.0;
    const double sy = per ? exp(w->cell.rate_y * w->dt) : 1.0;
    const int euler = m == DEM_INTEG_EULER;
    double maxd2 = 0.0;
    for (int i = 0; i < n; i++) integrate(w, i, euler, sx, sy, per, &maxd2);
    dem_world_move_boundaries(w);
    w->step++;
    w->time += w->dt;
    /* The core's rebuild criterion (dem_step.c): some particle moved half the skin, a wall
     * moved into the skin, or the cell shrank into it. */
    double dmax = sqrt(maxd2), wmax = 0.0;
    for (int k = 0; k < w->n_walls; k++) wmax = fmax(wmax, w->walls[k].moved);
    double shrink =
        w->cell.on ? (1.0 - w->cell_shrink) * (2.0 * w->r_max + w->reach + w->skin) : 0.0;
    if (2.0 * dmax + shrink >= w->skin || dmax + wmax >= w->skin) w->force_rebuild = 1;
    return 0;
}
