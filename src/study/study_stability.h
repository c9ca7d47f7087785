/* study_stability.h - where the time integrators fail: explicit Euler, semi-implicit
 * (symplectic) Euler and velocity Verlet (the core's leapfrog), with and without a dashpot,
 * against omega dt ("Stability where the methods fail").
 *
 * ---- The single spring x'' = -omega^2 x - 2 zeta omega x' (h = omega dt) ------------------
 * One step of each method is a linear map (x, v) -> M (x, v); the method is stable while the
 * spectral radius rho(M) <= 1.
 *   explicit Euler       x' = x + h v,            v' = v + h a(x, v)
 *                        M = [[1, h], [-h, 1 - 2 zeta h]]: undamped rho = sqrt(1 + h^2) > 1
 *                        for every h (never stable); with a dashpot stable for h < 2 zeta.
 *   semi-implicit Euler  v' = v + h a(x, v),      x' = x + h v'
 *                        M = [[1 - h^2, h (1 - 2 zeta h)], [-h, 1 - 2 zeta h]]:
 *                        stable for h < 2 (sqrt(1 + zeta^2) - zeta).
 *   velocity Verlet      the core's central difference (leapfrog): forces from x(t) and the
 *   (leapfrog)           half-step velocity v(t - dt/2), v(t + dt/2) = v(t - dt/2) + a dt,
 *                        x(t + dt) = x(t) + v(t + dt/2) dt. Read with v = v(t - dt/2) this IS
 *                        semi-implicit Euler: the same matrix, the same limit,
 *                        2 (sqrt(1 + zeta^2) - zeta) (docs/model.md), 2 undamped. The two differ
 *                        only in which velocity they report.
 *   Verlet, implicit     velocity Verlet whose second half-kick uses the dashpot at the new
 *   dashpot              full-step velocity, solved exactly (it is linear):
 *                        v(t+dt) = (v(t+dt/2) - h/2 x(t+dt)) / (1 + zeta h); stable for h < 2
 *                        whatever zeta. Not in the core: it shows what the half-step dashpot
 *                        costs (a factor sqrt(1 + zeta^2) - zeta on the step).
 *
 * ---- Worlds: the core's force stage with other integrators --------------------------------
 * study_world_step advances a dem_world one step with the world's own force stage and the
 * integration loop it names, through the core's dem_world_step_with (dem_integrators.h).
 * STUDY_LEAPFROG reproduces dem_world_step bit for bit (same operations in the same
 * order; tests/test_study.c checks it); STUDY_SEMI_IMPLICIT is the same loop (the same map,
 * see above); STUDY_EULER moves positions with the old velocity before the kick. Note what
 * that means in a packing: the tangential and rolling springs are incremental, the force
 * stage adds ks vt dt (kr dw dt) with the velocity it is handed, so their displacement is
 * integrated with v(t) at the force evaluation, before the kick: semi-implicitly. Only the
 * normal spring, a total-form function of the positions, is explicit there; the packing's
 * explicit Euler with a normal dashpot is therefore stable far beyond 2 zeta.
 * None of the core's blow-up checks run here: the caller measures what grows.
 */
#ifndef STUDY_STABILITY_H
#define STUDY_STABILITY_H

#include "dem_world.h"

typedef enum {
    STUDY_EULER = 0,        /* explicit Euler */
    STUDY_SEMI_IMPLICIT,    /* semi-implicit (symplectic) Euler */
    STUDY_LEAPFROG,         /* velocity Verlet as the core runs it (half-step dashpot) */
    STUDY_VERLET_IMPLICIT,  /* velocity Verlet with the dashpot implicit at the full step */
    STUDY_N_METHODS
} study_method;

/* Short names for CSV and legends: "explicit Euler", "semi-implicit Euler", ... */
const char *study_method_name(study_method m);
const char *study_method_key(study_method m);   /* "euler", "semi_implicit", "leapfrog", ... */

/* One step's amplification matrix for h = omega dt, damping ratio zeta. */
void study_spring_matrix(study_method m, double h, double zeta, double M[2][2]);
/* Spectral radius of that matrix. */
double study_spring_radius(study_method m, double h, double zeta);
/* Closed-form stability limit h_max (0: never stable, as undamped explicit Euler). */
double study_spring_limit_theory(study_method m, double zeta);
/* The limit found from the matrix (bisection on rho = 1 + 1e-12 over h in (0, 8]). */
double study_spring_limit_matrix(study_method m, double zeta);
/* The recurrence itself (not the matrix) for `steps` steps from x = 1, v = 0, renormalised
 * every step: the mean growth per step over the second half (a power-iteration estimate of
 * rho). */
double study_spring_run(study_method m, double h, double zeta, int steps);

/* One step of w with method m (STUDY_EULER, STUDY_SEMI_IMPLICIT or STUDY_LEAPFROG).
 * Returns 0, or -1 when the neighbour list cannot be built (dem_world_error says why). */
int study_world_step(dem_world *w, study_method m);

/* A disk of radius r resting on a wall under gravity g, its contact a linear spring
 * kn (zeta_n its dashpot), no friction, no rolling: a single spring of
 * omega = sqrt(kn / m) about the equilibrium overlap m g / kn. The disk starts displaced by
 * a fraction `kick` of that overlap. Returns NULL when out of memory. */
dem_world *study_spring_world(double kn, double zeta_n, double kick);
/* Growth of the disk's amplitude about equilibrium per step over `steps` steps of method m
 * at h = omega dt (dem_world_step for STUDY_LEAPFROG when core = 1): a least-squares slope
 * of log(amplitude), as a factor per step; stops early when the contact would open. */
double study_spring_world_growth(study_method m, double h, double zeta_n, int steps, int core);

/* Kinetic energy plus the elastic energy stored in the contacts' springs (normal
 * kn un^2 / 2, tangential Ft^2 / (2 ks), rolling Mr^2 / (2 kr)), J per metre: what a stable,
 * undamped integrator keeps (friction and dashpots only lower it). Particle pairs only (no
 * walls, no van der Waals well). Needs the neighbour list (after a step). */
double study_world_energy(const dem_world *w);

/* Bring a packing to rest: `steps` steps of the core with local damping 0.7 at 0.2 dt_crit
 * and the cell held still, then every velocity zeroed; the parameters are restored. Returns
 * 0 or -1 (a step failed: dem_world_error). */
int study_pack_relax(dem_world *w, long steps);

typedef struct {
    double dt_over_crit;    /* the step as a fraction of dt_crit of dem_timestep_estimate */
    double ke_ratio;        /* total energy (study_world_energy) after the run / after the
                             * first step (inf: blew up) */
    double growth;          /* per-step amplitude factor over the run: ke_ratio^(1/(2 steps)) */
    long steps_run;
    int unstable;           /* the energy grew by more than 10 %, or became non-finite */
} study_pack_point;

/* A dense packing (a periodic world the caller built, at rest or not): copy it, kick every
 * velocity (seeded, 1e-4 of r_min per dt_crit: every mode excited), then run `steps` steps
 * of method m at dt = dt_over_crit * dt_crit with the dashpot zeta_n, and report the growth
 * of the total energy. The original is not changed. Returns 0 or -1 (out of memory). */
int study_pack_stability(const dem_world *proto, study_method m, double zeta_n,
                         double dt_over_crit, int steps, study_pack_point *out);

/* A deep copy of a world's particles, walls, cell, parameters and step (not its neighbour
 * list or contact history: the copy rebuilds on its first step). NULL when out of memory. */
dem_world *study_world_clone(const dem_world *w);

#endif
