/* dem_watch.h - failures the step's blow-up checks (dem_step.c: non-finite state, overlap,
 * a particle outrunning the skin, kinetic energy doubling eight checks in a row) do not see,
 * because they do not blow up: they produce bounded garbage (measured in
 * tests/test_failures.c).
 *
 *  1. A rolling spring too stiff for the step. The rotational mode (ks r^2 + kr against I)
 *     goes unstable, but the rolling moment is capped at zeta_r Fs B / 6: the growth stops at
 *     the cap and the moment flips from one cap to the other every step, a chatter that
 *     neither the energy check (it stops growing) nor the overlap check (rotation does not
 *     overlap) catches. A disk resting on a floor with omega_n dt = 1.25 .. 2 (translation
 *     stable, rotation not) spins up from 1e-3 to 0.4-0.7 rad/s and stays there, silently.
 *     dem_watch_rolling counts the contacts whose moment went from one cap to the opposite
 *     one in a single step: a resolved spring needs several steps to unload and reload.
 *  2. The van der Waals tail unresolved by the step. The tail's gradient 3 Fv0 / (D (1 - f))
 *     is a negative stiffness: past its limit it does not oscillate, so nothing grows; the
 *     attraction's work is sampled too coarsely and adhesive impacts gain or lose energy
 *     (restitution off by 6 to 13 % at 2.1 x the estimate, measured). Both failures are
 *     certain before the first step from dt alone: dem_watch_modes compares the step with
 *     each mode's own limit (omega dt < 2, or 2 (sqrt(1 + zeta^2) - zeta) with a dashpot on
 *     the half-step velocity) and names the modes it exceeds. With dt_safety <= 1 none is
 *     exceeded (the estimate includes them all); with --unsafe, or a fixed [run] dt, they can
 *     be. dem_watch_vdw_crossing measures, while running, how much of the tail's range a
 *     pair inside it crosses in one step.
 * All three are pure reads of the world (dem_watch_rolling keeps one sign per contact).
 *
 * Where the step would call them (dem_step.c, stage 6, beside the kinetic-energy check; a
 * proposal, not done here): with `struct dem_watch_roll *roll_watch` in dem_world,
 *     if (w->pp.rolling && w->ke_check_every > 0 && w->step % w->ke_check_every <= 1) {
 *         (allocate and dem_watch_roll_init w->roll_watch at the first call)
 *         dem_watch_rolling(w->roll_watch, w);
 *         if (dem_watch_rolling_chatter(w->roll_watch)) -> fail, naming w->roll_watch->i
 *     }
 * (two comparisons' worth of list passes every 16 steps: about 1/8 of a pair loop), and
 * dem_watch_modes + dem_watch_modes_message once before a run with --unsafe or a fixed
 * [run] dt, printed as a warning. */
#ifndef DEM_WATCH_H
#define DEM_WATCH_H

#include <stddef.h>

#include "dem_world.h"

enum {
    DEM_MODE_NORMAL = 1,        /* normal springs alone: sqrt(Z kn / m) dt */
    DEM_MODE_VDW = 2,           /* with the van der Waals tail: sqrt(Z (kn + k_vdw) / m) dt */
    DEM_MODE_ROTATION = 4,      /* tangential and rolling springs: sqrt(Z (ks r^2 + kr) / I) dt */
    DEM_MODE_ROLLING = 8        /* rolling springs alone: sqrt(Z kr / I) dt */
};

typedef struct {
    double h_normal, h_vdw, h_rotation, h_rolling;  /* omega dt of each mode (0: absent) */
    double limit;               /* omega dt limit: 2, or 2 (sqrt(1 + zeta^2) - zeta) */
    double dt_normal, dt_vdw, dt_rotation;          /* largest stable dt of each mode */
    unsigned exceeded;          /* DEM_MODE_* over the limit */
} dem_watch_modes_t;

/* The modes of the smallest grain at w->dt, as dem_timestep_estimate counts them (Z the
 * coordination, kn_walls_max the stiffest wall or 0, wall_rolling 1 if a wall has rolling).
 * Requires dem_world_prepare. */
void dem_watch_modes(const dem_world *w, double coordination, double kn_walls_max, int wall_rolling,
                     dem_watch_modes_t *out);
/* A sentence naming each exceeded mode and the step it would need; returns 0 and writes ""
 * when none is exceeded, 1 otherwise. */
int dem_watch_modes_message(const dem_watch_modes_t *m, double dt, char *buf, size_t n);

/* Tagged so that dem_world.h can hold a pointer to one (struct dem_watch_roll *) without
 * including this header. */
typedef struct dem_watch_roll {
    signed char *sign;          /* per neighbour entry, then per wall entry: +1 / -1 at a cap */
    int cap;
    long step;                  /* the step of the last record (-1: none) */
    long rebuilds;              /* the neighbour list it was taken on */
    int flips;                  /* of the last comparison */
    int i, j;                   /* the last flipping contact seen (ids; j = -(wall + 1) for a
                                 * wall; -1 -1 before any) */
    unsigned long long history; /* bit k: flips found k comparisons ago */
    int comparisons;
} dem_watch_roll;

void dem_watch_roll_init(dem_watch_roll *r);
void dem_watch_roll_free(dem_watch_roll *r);
/* Call after two consecutive steps (s and s + 1). The second call returns how many
 * contacts' rolling moments went from one cap to the opposite cap in that step (0 after the
 * first call, or when the neighbour list was rebuilt in between). Returns -1 when out of
 * memory. */
int dem_watch_rolling(dem_watch_roll *r, const dem_world *w);

/* Chatter: flips at 48 or more of the last 64 comparisons. Measured on scenes/study/base.scene
 * (250 disks, comparisons every other step through a whole test): a single flip at 0.01 % of
 * comparisons at dt_safety 0.2 (contacts barely touching, whose cap is near zero), 1.7 % at
 * 1.0, 18 % at 1.6, 94 % at 2.0 (where the preparation then fails: "did not settle"). */
int dem_watch_rolling_chatter(const dem_watch_roll *r);

/* Over pairs in the van der Waals gap (0 < g < g_cut): the largest |v_n| dt / g_cut, the
 * fraction of the tail's range crossed in one step (0 without van der Waals); *i, *j the
 * pair's ids (may be NULL). */
double dem_watch_vdw_crossing(const dem_world *w, int *i, int *j);

#endif
