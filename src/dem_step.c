/* dem_step.c - one time step, as a list of named stages:
 *
 *   1. neighbours   rebuild the list when some particle has moved half the skin
 *   2. pair forces  dem_force_step_rows (and dem_force_gather_band with several threads)
 *   3. wall forces  dem_force_walls
 *   4. integrate    local damping, leapfrog velocity and position update, rotation
 *                   (dem_integrate.h), done for each particle as soon as its force is
 *                   complete: inside stage 2 for all but the few that wait for stage 3 or
 *                   for another thread's rows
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

    /* Stages 2-4: pair forces, wall forces, integration. Each particle is integrated as soon
     * as its force is complete (dem_force.c): in the pair loop itself for most, after the
     * threads' barrier for the band between two threads' rows, after the wall forces for the
     * particles near a wall. */
    int T = w->threads < 64 ? w->threads : 64;
    while (T > 1 && n < T * w->min_per_thread) T--;
    /* Already inside a parallel region (a biaxial scene runs one test per core) with no room
     * for another level: the inner team would have one thread, so plan for one. */
    if (T > 1 && omp_get_active_level() >= omp_get_max_active_levels()) T = 1;
    if (w->plan_threads != T && dem_force_plan(w, T)) {
        snprintf(w->err, sizeof w->err, "out of memory planning the force loop");
        return fail(w, DEM_ERR_MEMORY);
    }
    const dem_integ q = dem_integ_of(w);
    double worst;
    dem_integ_acc res = {0.0, 0.0, 0.0};
    if (T == 1) {
        worst = dem_force_step_rows(w, 0, &q, &res);
        if (w->n_walls > 0) {
            worst = fmax(worst, dem_force_walls(w));
            dem_force_integrate_walls(w, 0, &q, &res);
        }
    } else {
        double worst_t[64];
        dem_integ_acc acc_t[64];
        double worst_wall = -INFINITY;
        for (int c = 0; c < T; c++) acc_t[c] = res;
#pragma omp parallel num_threads(T)
        {
            /* A team smaller than T (a thread limit) takes several chunks per thread. */
            const int t = omp_get_thread_num(), nt = omp_get_num_threads();
            for (int c = t; c < T; c += nt) worst_t[c] = dem_force_step_rows(w, c, &q, &acc_t[c]);
#pragma omp barrier
            for (int c = t; c < T; c += nt) dem_force_gather_band(w, c, &q, &acc_t[c]);
            if (w->n_walls > 0) {
#pragma omp barrier
#pragma omp single
                worst_wall = dem_force_walls(w);
                for (int c = t; c < T; c += nt) dem_force_integrate_walls(w, c, &q, &acc_t[c]);
            }
        }
        worst = worst_wall;
        for (int c = 0; c < T; c++) {
            worst = fmax(worst, worst_t[c]);
            res.maxd2 = fmax(res.maxd2, acc_t[c].maxd2);
            res.maxv2 = fmax(res.maxv2, acc_t[c].maxv2);
            res.check += acc_t[c].check;
        }
    }
    move_boundaries(w);
    w->step++;
    w->time += w->dt;

    /* Checks (stage 6). */
    if (!isfinite(res.check)) {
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
