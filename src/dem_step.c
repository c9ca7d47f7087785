/* dem_step.c - one time step, as a list of named stages:
 *
 *   1. neighbours   rebuild the list when some particle has moved half the skin
 *   2. pair forces  dem_force_pairs (and dem_force_gather with several threads)
 *   3. wall forces  dem_force_walls
 *   4. integrate    local damping, leapfrog velocity and position update, rotation
 *   5. boundaries   move the walls, deform the periodic cell (affine remap)
 *   6. checks       NaN, overlap above the limit, a particle outrunning the skin,
 *                   kinetic energy growing geometrically: stop and say where
 *
 * Integration (MODEL.md "Time integration"): central difference,
 *     a = F / m + g,   a <- a - alpha |a| sign(v)      (Cundall's local damping, alpha)
 *     v(t + dt/2) = v(t - dt/2) + a dt,   x(t + dt) = x(t) + v(t + dt/2) dt,
 * and likewise for the spin with the torque and I. In a deforming periodic cell v is the
 * velocity relative to the affine flow and positions are remapped, x <- x exp(rate dt).
 */
#include <math.h>
#include <omp.h>
#include <stdio.h>
#include <string.h>

#include "dem_diag.h"
#include "dem_force.h"
#include "dem_neighbor.h"
#include "dem_world.h"

typedef struct {
    double maxd2;   /* largest squared displacement since the last rebuild */
    double maxv2;   /* largest squared speed */
    int bad;        /* a non-finite position or velocity */
} integ_result;

static inline double sgn(double v) { return (double)((v > 0.0) - (v < 0.0)); }

static void integrate(dem_world *restrict w, int i0, int i1, integ_result *res) {
    dem_body *restrict b = w->b;
    const dem_force *restrict f = w->f;
    double *restrict x0 = w->x0, *restrict y0 = w->y0;
    double *restrict th = w->theta;
    const double dt = w->dt, gx = w->env.gx, gy = w->env.gy;
    const double alpha = w->mat.local_damping;
    const int per = w->cell.on && (w->cell.rate_x != 0.0 || w->cell.rate_y != 0.0);
    const double sx = per ? exp(w->cell.rate_x * dt) : 1.0;
    const double sy = per ? exp(w->cell.rate_y * dt) : 1.0;
    const int track = w->keep.track_rotation;
    const dem_damp_frame df = w->damp_frame;
    double maxd2 = 0.0, maxv2 = 0.0, check = 0.0;
    for (int i = i0; i < i1; i++) {
        dem_body *p = &b[i];
        double ax = f[i].fx * p->inv_m + gx;
        double ay = f[i].fy * p->inv_m + gy;
        double aw = f[i].t * p->inv_i;
        if (alpha > 0.0) {
            double ux = p->vx, uy = p->vy;
            if (df.on) {
                ux -= df.rate_x * (p->x - df.cx);
                uy -= df.rate_y * (p->y - df.cy);
            }
            ax -= alpha * fabs(ax) * sgn(ux);
            ay -= alpha * fabs(ay) * sgn(uy);
            aw -= alpha * fabs(aw) * sgn(p->w);
        }
        p->vx += ax * dt;
        p->vy += ay * dt;
        p->w += aw * dt;
        p->x += p->vx * dt;
        p->y += p->vy * dt;
        if (per) {
            p->x *= sx;
            p->y *= sy;
            x0[i] *= sx;
            y0[i] *= sy;
        }
        if (track) th[i] += p->w * dt;
        const double ddx = p->x - x0[i], ddy = p->y - y0[i];
        const double d2 = ddx * ddx + ddy * ddy;
        const double v2 = p->vx * p->vx + p->vy * p->vy;
        maxd2 = d2 > maxd2 ? d2 : maxd2;
        maxv2 = v2 > maxv2 ? v2 : maxv2;
        check += d2 + v2 + p->w * p->w; /* NaN or inf anywhere makes this non-finite */
    }
    res->maxd2 = maxd2;
    res->maxv2 = maxv2;
    res->bad = !isfinite(check);
}

static void move_boundaries(dem_world *w) {
    const double dt = w->dt;
    for (int k = 0; k < w->n_walls; k++) {
        dem_wall *wl = &w->walls[k];
        wl->x1 += wl->vx * dt;
        wl->x2 += wl->vx * dt;
        wl->y1 += wl->vy * dt;
        wl->y2 += wl->vy * dt;
        wl->moved += sqrt(wl->vx * wl->vx + wl->vy * wl->vy) * dt;
    }
    if (w->cell.on) {
        const double sx = exp(w->cell.rate_x * dt), sy = exp(w->cell.rate_y * dt);
        w->cell.lx *= sx;
        w->cell.ly *= sy;
        const double s = sx < sy ? sx : sy;
        if (s < 1.0) w->cell_shrink *= s;
    }
}

static dem_status fail(dem_world *w, dem_status s) {
    w->status = s;
    return s;
}

dem_status dem_world_step(dem_world *w) {
    if (w->status != DEM_OK) return w->status;
    const int n = w->n;
    if (w->force_rebuild) {
        if (dem_neighbor_rebuild(w)) {
            if (w->status == DEM_ERR_CELL) {
                snprintf(w->err, sizeof w->err,
                         "the periodic cell (%.6g x %.6g m) is narrower than three contact "
                         "ranges (3 x %.6g m): use a larger cell or fewer, smaller grains",
                         w->cell.lx, w->cell.ly, 2.0 * w->r_max + w->reach + w->skin);
                return DEM_ERR_CELL;
            }
            snprintf(w->err, sizeof w->err, "out of memory building the neighbour list");
            return fail(w, DEM_ERR_MEMORY);
        }
        w->cell_shrink = 1.0;
    }

    double worst;
    integ_result res = {0.0, 0.0, 0};
    int T = w->threads < 64 ? w->threads : 64;
    while (T > 1 && n < T * w->min_per_thread) T--;
    if (T == 1) {
        memset(w->f, 0, (size_t)n * sizeof *w->f);
        worst = dem_force_pairs(w, 0, n, 0);
        worst = fmax(worst, dem_force_walls(w));
        integrate(w, 0, n, &res);
    } else {
        double worst_t[64];
        integ_result res_t[64];
        double worst_wall = -INFINITY;
#pragma omp parallel num_threads(T)
        {
            const int t = omp_get_thread_num(), nt = omp_get_num_threads();
            const int a = (int)((long)n * t / nt), z = (int)((long)n * (t + 1) / nt);
            worst_t[t] = dem_force_pairs(w, a, z, 1);
#pragma omp barrier
            dem_force_gather(w, a, z);
#pragma omp barrier
#pragma omp single
            worst_wall = dem_force_walls(w);
            integrate(w, a, z, &res_t[t]);
        }
        worst = worst_wall;
        for (int t = 0; t < T; t++) {
            worst = fmax(worst, worst_t[t]);
            res.maxd2 = fmax(res.maxd2, res_t[t].maxd2);
            res.maxv2 = fmax(res.maxv2, res_t[t].maxv2);
            res.bad |= res_t[t].bad;
        }
    }
    move_boundaries(w);
    w->step++;
    w->time += w->dt;

    /* Checks (stage 6). */
    if (res.bad) {
        int i = dem_diag_find_nonfinite(w);
        snprintf(w->err, sizeof w->err,
                 "numerical blow-up at step %ld: particle %d has a non-finite position or "
                 "velocity (is the time step too large? dt = %.3g s)",
                 w->step, i >= 0 ? w->id[i] : -1, w->dt);
        return fail(w, DEM_ERR_NAN);
    }
    if (worst > 0.0) {
        int a, c;
        double frac = dem_diag_worst_overlap(w, &a, &c);
        if (c >= 0)
            snprintf(w->err, sizeof w->err,
                     "numerical blow-up at step %ld: particles %d and %d overlap by %.1f %% of "
                     "the smaller radius (limit %.0f %%); the time step (dt = %.3g s) is too "
                     "large or the loading too fast",
                     w->step, w->id[a], w->id[c], 100.0 * frac, 100.0 * w->overlap_limit, w->dt);
        else
            snprintf(w->err, sizeof w->err,
                     "numerical blow-up at step %ld: particle %d overlaps wall %d by %.1f %% of "
                     "its radius (limit %.0f %%); the time step (dt = %.3g s) is too large or "
                     "the wall too fast",
                     w->step, a >= 0 ? w->id[a] : -1, -c - 1, 100.0 * frac,
                     100.0 * w->overlap_limit, w->dt);
        return fail(w, DEM_ERR_OVERLAP);
    }
    if (sqrt(res.maxv2) * w->dt > 0.5 * w->skin) {
        int i = dem_diag_fastest(w);
        snprintf(w->err, sizeof w->err,
                 "numerical blow-up at step %ld: particle %d moves %.3g m in one step, more than "
                 "half the neighbour skin (%.3g m)",
                 w->step, w->id[i], sqrt(res.maxv2) * w->dt, w->skin);
        return fail(w, DEM_ERR_SPEED);
    }
    if (w->ke_check_every > 0 && w->step % w->ke_check_every == 0) {
        double ke = dem_world_kinetic_energy(w);
        double floor = n * w->mat.kn * (1e-6 * w->r_min) * (1e-6 * w->r_min);
        if (ke > 2.0 * w->ke_last && ke > floor)
            w->ke_growth_checks++;
        else
            w->ke_growth_checks = 0;
        w->ke_last = ke;
        if (w->ke_growth_checks >= 8) {
            int i = dem_diag_most_energetic(w);
            snprintf(w->err, sizeof w->err,
                     "numerical blow-up at step %ld: kinetic energy doubled at each of the last "
                     "8 checks (x256 in %ld steps, now %.3g J/m); particle %d has the most; "
                     "the time step (dt = %.3g s) is too large",
                     w->step, 8 * w->ke_check_every, ke, w->id[i], w->dt);
            return fail(w, DEM_ERR_ENERGY);
        }
    }

    /* Next step's list still valid? A pair outside the list was farther apart than its
     * range + skin; two particles closing the skin, or a particle and a wall, or the cell
     * shrinking the gap, would break that. */
    double dmax = sqrt(res.maxd2), wmax = 0.0;
    for (int k = 0; k < w->n_walls; k++) wmax = fmax(wmax, w->walls[k].moved);
    double shrink = w->cell.on ? (1.0 - w->cell_shrink) * (2.0 * w->r_max + w->reach + w->skin) : 0.0;
    if (2.0 * dmax + shrink >= w->skin || dmax + wmax >= w->skin) w->force_rebuild = 1;
    return DEM_OK;
}
