/* dem_step.c - one time step, as a list of named stages:
 *
 *   1. neighbours   rebuild the list when some particle has moved half the skin
 *   2. pair forces  dem_force_step_rows (and dem_force_gather_band with several threads)
 *   3. wall forces  dem_force_walls, then the rigid bodies' (dem_body_forces)
 *   4. integrate    local damping, leapfrog velocity and position update, rotation
 *                   (dem_integrate.h), done for each particle as soon as its force is
 *                   complete: inside stage 2 for all but the few that wait for stage 3 or
 *                   for another thread's rows
 *   5. boundaries   move the walls and the bodies, deform the periodic cell (affine remap)
 *   6. checks       NaN, overlap above the limit, a particle outrunning the skin,
 *                   kinetic energy growing geometrically: stop and say where
 *
 * Integration (docs/model.md): central difference,
 *     a = F / m + g,   a <- a - alpha |a| sign(v)      (Cundall's local damping, alpha)
 *     v(t + dt/2) = v(t - dt/2) + a dt,   x(t + dt) = x(t) + v(t + dt/2) dt,
 * and likewise for the spin with the torque and I. In a deforming periodic cell v is the
 * velocity relative to the affine flow and positions are remapped, x <- x exp(rate dt).
 */
#include <math.h>
#include <omp.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>

#include "dem_body.h"
#include "dem_diag.h"
#include "dem_force.h"
#include "dem_neighbor.h"
#include "dem_pool.h"
#include "dem_watch.h"
#include "dem_world.h"
#include "dem_world_impl.h"

/* Wall forces, then the bodies' (in this order: both add to the grains' w->f). */
static double boundary_forces(dem_world *w) {
    const double worst = dem_force_walls(w);
    return w->n_bodies > 0 ? fmax(worst, dem_body_forces(w)) : worst;
}

static double now_s(void) {
    struct timespec t;
    clock_gettime(CLOCK_MONOTONIC, &t);
    return t.tv_sec + 1e-9 * t.tv_nsec;
}

/* The threaded stages 2-4 (dem_pool.h): each thread its rows, a barrier, its band; with walls
 * a second barrier, thread 0 the walls (serially, in wall order), a third, then each thread
 * its particles near a wall. */
typedef struct {
    dem_world *w;
    dem_integ q;
    double worst_t[64];
    dem_integ_acc acc_t[64];
    double worst_wall;
} step_ctx;

static void step_threads(void *ctx, int t, int nt) {
    step_ctx *sc = ctx;
    dem_world *w = sc->w;
    const int T = w->plan_threads;
    for (int c = t; c < T; c += nt)
        sc->worst_t[c] = dem_force_step_rows(w, c, &sc->q, &sc->acc_t[c]);
    dem_pool_barrier(w->pool);
    for (int c = t; c < T; c += nt) dem_force_gather_band(w, c, &sc->q, &sc->acc_t[c]);
    if (w->n_walls > 0 || w->n_bodies > 0) {
        dem_pool_barrier(w->pool);
        if (t == 0) sc->worst_wall = boundary_forces(w);
        dem_pool_barrier(w->pool);
        for (int c = t; c < T; c += nt) dem_force_integrate_walls(w, c, &sc->q, &sc->acc_t[c]);
    }
}

/* Adaptive team size. One and T threads give the same bits, so the step may use whichever is
 * faster right now: on a shared machine another process often holds a core, and then two
 * threads that must meet twice per step run slower than one. Stages 2-4 are timed over
 * windows of ADAPT_WINDOW steps. A run starts with T threads (dem_world.c: what an idle
 * machine wants); after its first window one thread is tried for a window, the faster is
 * kept, and the other is tried again every ad_period steps (doubling, up to
 * ADAPT_PERIOD_MAX, while the choice stands). A trial stops early as the loser once it has
 * spent 1.5 windows' worth of the current choice's time, or after ADAPT_EARLY steps at
 * more than 1.25 times its mean, so a trial that was never going to win costs a few steps.
 * w->adapt_threads = 0 (or REGOLITH_FIXED_THREADS=1 in the environment) always uses T. */
enum { ADAPT_WINDOW = 32, ADAPT_EARLY = 4, ADAPT_PERIOD_MIN = 1024, ADAPT_PERIOD_MAX = 16384 };

static int choose_team(const dem_world *w, int T) {
    if (!w->adapt_threads) return T;
    return w->ad_team > 1 ? T : 1;
}

static void team_measured(dem_world *w, int T, int team, double seconds) {
    w->ad_sum += seconds;
    w->ad_count++;
    const int k = team == 1 ? 0 : 1;
    if (w->ad_probing) {
        const double best = w->ad_mean[w->ad_before == 1 ? 0 : 1];
        const int losing = w->ad_sum > 1.5 * ADAPT_WINDOW * best ||
                           (w->ad_count >= ADAPT_EARLY && w->ad_sum > 1.25 * w->ad_count * best);
        if (w->ad_count < ADAPT_WINDOW && !losing) return;
        w->ad_mean[k] = w->ad_sum / w->ad_count;
        int pick = w->ad_before;
        if (!losing) pick = w->ad_mean[0] < 0.97 * w->ad_mean[1] ? 1 : T;
        w->ad_period = pick == w->ad_before ? 2 * w->ad_period : ADAPT_PERIOD_MIN;
        if (w->ad_period > ADAPT_PERIOD_MAX) w->ad_period = ADAPT_PERIOD_MAX;
        w->ad_team = pick;
        w->ad_probing = 0;
        w->ad_next = w->step + w->ad_period;
    } else {
        if (w->ad_count < ADAPT_WINDOW) return;
        w->ad_mean[k] = w->ad_sum / w->ad_count;
        if (w->step >= w->ad_next) {
            w->ad_before = team;
            w->ad_team = team == 1 ? T : 1;
            w->ad_probing = 1;
        }
    }
    w->ad_sum = 0.0;
    w->ad_count = 0;
}

static dem_status fail(dem_world *w, dem_status s) {
    w->status = s;
    return s;
}

/* Stage 1 and the force loop's plan: the neighbour list rebuilt if due, planned for the step's
 * thread count (*T_out), and the thread pool for it. Returns DEM_OK or the failure, with
 * w->err set. */
static dem_status step_lists(dem_world *w, int *T_out) {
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

    int T = w->threads < 64 ? w->threads : 64;
    while (T > 1 && n < T * w->min_per_thread) T--;
    /* Inside an OpenMP team already (a biaxial scene runs one test per core): more threads
     * would only oversubscribe the cores. */
    if (T > 1 && omp_in_parallel()) T = 1;
    if ((w->plan_threads != T && dem_force_plan(w, T)) || dem_force_refresh(w)) {
        snprintf(w->err, sizeof w->err, "out of memory planning the force loop");
        return fail(w, DEM_ERR_MEMORY);
    }
    if (T > 1 && (!w->pool || dem_pool_size(w->pool) != T)) {
        dem_pool_destroy(w->pool);
        w->pool = dem_pool_create(T);
    }
    *T_out = T;
    return DEM_OK;
}

dem_status dem_world_setup(dem_world *w) {
    if (w->status != DEM_OK) return w->status;
    int T;
    return step_lists(w, &T);
}

/* Stages 2-4: pair forces, wall forces, integration, on the step's T threads. Returns the
 * force loop's worst overlap beyond the limit (> 0: a blow-up) and the integration's
 * maxima in *acc. */
static double step_forces(dem_world *w, int T, dem_integ_acc *acc) {
    /* Each particle is integrated as soon as its force is complete (dem_rows.c): in the pair
     * loop itself for most, after the threads' barrier for the band between two threads' rows,
     * after the wall forces for the particles near a wall. */
    /* Forces consumed as they are integrated (w->f left zero: the next step skips its clear)
     * where nothing reads them after the step and the clear would cost: large worlds, which
     * run the row-sum loops (docs/performance.md). */
    w->f_consume = !w->keep.forces && w->row_sums;
    const int team = T > 1 && w->pool ? choose_team(w, T) : 1;
    const double t_start = T > 1 && w->adapt_threads ? now_s() : 0.0;
    step_ctx sc;
    sc.w = w;
    sc.q = dem_integ_of(w);
    sc.worst_wall = -INFINITY;
    double worst;
    *acc = (dem_integ_acc){0.0, 0.0, 0.0};
    dem_integ_acc res = *acc;
    if (team == 1) {
        /* One thread: FUSED for any plan (its bands are simply not needed). */
        worst = dem_force_step_rows(w, -1, &sc.q, &res);
        if (w->n_walls > 0 || w->n_bodies > 0) {
            worst = fmax(worst, boundary_forces(w));
            for (int c = 0; c < w->plan_threads; c++) dem_force_integrate_walls(w, c, &sc.q, &res);
        }
    } else {
        for (int c = 0; c < T; c++) {
            sc.acc_t[c] = res;
            sc.worst_t[c] = -INFINITY;
        }
        dem_pool_run(w->pool, step_threads, &sc);
        worst = sc.worst_wall;
        for (int c = 0; c < T; c++) {
            worst = fmax(worst, sc.worst_t[c]);
            res.maxd2 = fmax(res.maxd2, sc.acc_t[c].maxd2);
            res.maxv2 = fmax(res.maxv2, sc.acc_t[c].maxv2);
            res.check += sc.acc_t[c].check;
        }
    }
    if (T > 1 && w->pool && w->adapt_threads) team_measured(w, T, team, now_s() - t_start);
    *acc = res;
    return worst;
}

/* Stage 6, blow-ups: a non-finite state, an overlap above the limit, a particle outrunning
 * the skin, kinetic energy growing geometrically. */
static dem_status step_check_blowup(dem_world *w, double worst, double v_body,
                                    const dem_integ_acc *acc) {
    const dem_integ_acc res = *acc;
    if (!isfinite(res.check)) {
        int i = dem_diag_find_runaway(w);
        snprintf(w->err, sizeof w->err,
                 "numerical blow-up at step %ld: particle %d has a non-finite position or "
                 "velocity (is the time step too large? dt = %.3g s)",
                 w->step, i >= 0 ? w->id[i] : 0, w->dt);
        return fail(w, DEM_ERR_NAN);
    }
    if (worst > 0.0) {
        /* The force loop saw an overlap above the limit; the positions have moved on by a
         * step since, so the pair named is the one overlapping most now. */
        int a, c, bk, bs;
        double frac = dem_diag_worst_overlap(w, &a, &c);
        double wdt, kn_need;
        const double bfrac = w->n_bodies > 0 ? dem_body_worst_overlap(w, &bk, &bs) : -INFINITY;
        if (bfrac > frac || (a < 0 && bk >= 0))
            snprintf(w->err, sizeof w->err,
                     "numerical blow-up at step %ld: an overlap went above %.0f %% of a radius "
                     "(particle %d and body %d overlap most now: %.1f %%); the time step "
                     "(dt = %.3g s) is too large or the body too fast",
                     w->step, 100.0 * w->overlap_limit, w->id[bs], bk + 1, 100.0 * bfrac, w->dt);
        else if (dem_diag_overlap_energy(w, a, c, w->overlap_limit, &wdt, &kn_need) == 0 &&
                 wdt < 1.0) {
            /* The step resolves the spring (omega dt < 1, stable below 2): nothing diverges;
             * the contact is simply softer than the impact needs. */
            snprintf(w->err, sizeof w->err,
                     "overlap beyond the linear model's range at step %ld: %s %d and %s %d overlap "
                     "by %.1f %% "
                     "of the smaller radius (limit %.0f %%); nothing diverges (omega dt = %.2f): "
                     "kn >= %.3g "
                     "(now %.3g) would keep this contact's energy under the limit",
                     w->step, "particle", w->id[a], c >= 0 ? "particle" : "wall",
                     c >= 0 ? w->id[c] : -c - 1, 100.0 * frac, 100.0 * w->overlap_limit, wdt,
                     kn_need, c >= 0 ? w->pp.kn : w->walls[-c - 1].kn);
        } else if (a < 0)
            snprintf(
                w->err, sizeof w->err,
                "numerical blow-up at step %ld: an overlap went above %.0f %% of a radius; the "
                "time step (dt = %.3g s) is too large or the loading too fast",
                w->step, 100.0 * w->overlap_limit, w->dt);
        else if (c >= 0)
            snprintf(w->err, sizeof w->err,
                     "numerical blow-up at step %ld: an overlap went above %.0f %% of the smaller "
                     "radius (particles %d and %d overlap most now: %.1f %%); the time step "
                     "(dt = %.3g s) is too large or the loading too fast",
                     w->step, 100.0 * w->overlap_limit, w->id[a], w->id[c], 100.0 * frac, w->dt);
        else
            snprintf(w->err, sizeof w->err,
                     "numerical blow-up at step %ld: an overlap went above %.0f %% of a radius "
                     "(particle %d and wall %d overlap most now: %.1f %%); the time step "
                     "(dt = %.3g s) is too large or the wall too fast",
                     w->step, 100.0 * w->overlap_limit, w->id[a], -c - 1, 100.0 * frac, w->dt);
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
    if (w->n > 0 && v_body * w->dt > 0.5 * w->skin) {
        snprintf(w->err, sizeof w->err,
                 "numerical blow-up at step %ld: a rigid body moves %.3g m in one step, more than "
                 "half the neighbour skin (%.3g m): lower its speed or the time step",
                 w->step, v_body * w->dt, w->skin);
        return fail(w, DEM_ERR_SPEED);
    }
    if (w->ke_check_every > 0 && w->step % w->ke_check_every == 0) {
        double ke = dem_world_kinetic_energy(w);
        /* A projectile hands its energy to grains at rest: counted with the bodies', the
         * transfer is no growth. */
        if (w->n_bodies > 0) ke += dem_body_kinetic_energy(w);
        double floor = w->n * w->mat.kn * (1e-6 * w->r_min) * (1e-6 * w->r_min);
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

    return DEM_OK;
}

/* Stage 6, rolling chatter: compared every 16 steps over two consecutive steps. */
static dem_status step_check_rolling(dem_world *w) {
    if (w->watch_rolling && w->pp.rolling && w->step % 16 <= 1) {
        if (!w->roll_watch) {
            w->roll_watch = malloc(sizeof *w->roll_watch);
            if (!w->roll_watch) {
                snprintf(w->err, sizeof w->err, "out of memory watching the rolling springs");
                return fail(w, DEM_ERR_MEMORY);
            }
            dem_watch_roll_init(w->roll_watch);
        }
        if (dem_watch_rolling(w->roll_watch, w) < 0) {
            snprintf(w->err, sizeof w->err, "out of memory watching the rolling springs");
            return fail(w, DEM_ERR_MEMORY);
        }
        if (dem_watch_rolling_chatter(w->roll_watch)) {
            const dem_watch_roll *r = w->roll_watch;
            if (r->j >= 0)
                snprintf(
                    w->err, sizeof w->err,
                    "rolling chatter at step %ld: rolling moments flip from one cap to the other "
                    "every step (last seen between particles %d and %d); the rolling spring "
                    "kr = kn B^2 / 12 is too stiff for dt = %.3g s: lower run.dt_safety (or beta)",
                    w->step, r->i, r->j, w->dt);
            else
                snprintf(
                    w->err, sizeof w->err,
                    "rolling chatter at step %ld: rolling moments flip from one cap to the other "
                    "every step (last seen between particle %d and wall %d); the rolling spring "
                    "kr = kn B^2 / 12 is too stiff for dt = %.3g s: lower run.dt_safety (or beta)",
                    w->step, r->i, -r->j - 1, w->dt);
            return fail(w, DEM_ERR_ROLLING);
        }
    }
    return DEM_OK;
}

/* Stage 1 of the next step, decided now: is the list still valid? */
static void step_check_list(dem_world *w, const dem_integ_acc *acc) {
    const dem_integ_acc res = *acc;
    /* Next step's list still valid? A pair outside the list was farther apart than its
     * range + skin; two particles closing the skin, or a particle and a wall, or the cell
     * shrinking the gap, would break that. */
    double dmax = sqrt(res.maxd2), wmax = 0.0;
    for (int k = 0; k < w->n_walls; k++) wmax = fmax(wmax, w->walls[k].moved);
    if (w->n_bodies > 0) wmax = fmax(wmax, dem_body_moved(w));
    const double range = 2.0 * w->r_max + w->reach + w->skin;
    const double shrink = w->cell.on ? (1.0 - w->cell_shrink) * range : 0.0;
    if (2.0 * dmax + shrink >= w->skin || dmax + wmax >= w->skin) w->force_rebuild = 1;
}

dem_status dem_world_step(dem_world *w) {
    if (w->status != DEM_OK) return w->status;
    int T;
    const dem_status ls = step_lists(w, &T);               /* 1. neighbours */
    if (ls != DEM_OK) return ls;
    dem_integ_acc res;
    const double worst = step_forces(w, T, &res);          /* 2-4. forces, integration */
    w->f_zero = w->f_consume; /* then every force was consumed where it was integrated */
    dem_world_move_boundaries(w);                          /* 5. boundaries */
    const double v_body = w->n_bodies > 0 ? dem_body_advance(w) : 0.0;
    w->step++;
    w->time += w->dt;

    dem_status st = step_check_blowup(w, worst, v_body, &res); /* 6. checks */
    if (st == DEM_OK) st = step_check_rolling(w);
    if (st != DEM_OK) return st;
    step_check_list(w, &res);
    return DEM_OK;
}
