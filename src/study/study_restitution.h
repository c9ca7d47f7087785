/* study_restitution.h - the analytic end of the speed-accuracy chart: the restitution of a
 * head-on impact of two equal disks against the number of steps per contact, and the order
 * of convergence measured from it.
 *
 * Exact values: with no dashpot the impact is elastic, e = 1. With the clipped dashpot
 * F = max(0, kn d + c d'), c = 2 zeta sqrt(m* kn), the overlap follows the damped oscillator
 * until the force reaches zero and the pair separates freely from that instant t_s, so
 * e = -d'(t_s) / v0 (not the textbook exp(-pi zeta / sqrt(1 - zeta^2)): tests/test_analytic.c).
 * Expected orders: 2 elastic (inside the contact the leapfrog conserves its discrete invariant
 * v^2 + omega^2 x_n x_(n+1) exactly; e^2 = (1 - h^2 s(1 - s)) / (1 - h^2 s'(1 - s')), h =
 * omega dt, s and s' the fractions of a step at which the contact begins and ends, so
 * e - 1 = O(h^2)); 1 with the dashpot (it sees the half-step velocity, a lag of dt / 2).
 * The error depends on where in a step the contact begins (s) and on the fractional part of
 * the contact's length in steps (when that is a whole number, s' = 1 - s and the h^2 terms
 * cancel: the error then falls like h^3, a coincidence of the chosen step). Each point is the
 * root mean square over 4 lengths N, N + 1/4, N + 1/2, N + 3/4 and `offsets` starting gaps
 * spread over one step, so the curve shows the method's order, not lucky cancellations.
 */
#ifndef STUDY_RESTITUTION_H
#define STUDY_RESTITUTION_H

/* e of the clipped dashpot (1 for zeta = 0). */
double study_restitution_exact(double zeta);

typedef struct {
    double steps_per_contact;  /* t_c / dt, t_c = pi sqrt(m* / kn) (undamped contact time) */
    double omega_dt;           /* pi / steps_per_contact */
    double e_mean;             /* mean restitution over the offsets */
    double error_rms;          /* rms |e - e_exact| over the offsets */
    double wall_seconds;
    double particle_steps;
} study_restitution_point;

/* Run the impact at `steps_per_contact` for `offsets` starting gaps (core: dem_world_step).
 * Returns 0, or -1 if a step failed. */
int study_restitution_run(double zeta, double steps_per_contact, int offsets,
                          study_restitution_point *out);

/* Least-squares slope of log(err) against log(n) over k points (points with err <= 0 are
 * skipped); the order of convergence is minus this. NAN with fewer than two points. */
double study_log_slope(const double *n, const double *err, int k);

#endif
