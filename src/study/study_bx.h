/* study_bx.h - biaxial tests as the speed-accuracy study runs them: many independent tests,
 * two at a time (one world per thread), each with its cost and its curve kept for comparison.
 *
 * Same sample, different shearing. A sample's preparation (grow, compact, consolidate:
 * bx_test.c) depends on the time step, so two tests at different steps would differ by the
 * packing as well as by the step, and that difference (the seed scatter) would hide the
 * step's own error. A job can therefore prepare at cfg.dt_safety and shear at another step,
 * or with a dashpot switched on for the shear only: at the first shearing row (before the
 * first shearing step) the observer changes the world's dt, and zeta_n, through the world's
 * API (bx_state's world may be changed between steps). The preparation does
 * not depend on the strain rate or on the local damping of the shear at all (bx_test.c uses
 * its own damping there), so rate and damping sweeps share one sample without this. */
#ifndef STUDY_BX_H
#define STUDY_BX_H

#include <signal.h>

#include "bx_strength.h"
#include "bx_test.h"

typedef struct {
    bx_config cfg;              /* the test (cfg.dt_safety: the preparation's step) */
    double shear_dt_safety;     /* > 0: shear at this fraction of dt_crit */
    double shear_zeta_n;        /* >= 0: normal dashpot ratio during the shear; < 0: as cfg */
    int rows;                   /* history rows wanted over the shear (sets output_every) */
    double cost;                /* estimated particle-steps (filled by study_bx_prepare) */
} study_job;

typedef struct {
    int ok;                     /* the test ran to its end */
    char err[400];              /* else: why (a blow-up names the step and the particle) */
    bx_summary sum;             /* peaks (bx_summarize) */
    double dt_crit, dt_prep, dt_shear;
    double inertial_number;
    long steps, shear_steps;
    double wall_seconds, shear_seconds;
    double particle_steps, shear_particle_steps;
    double void_ratio_initial;
    int n;                      /* shear rows */
    double *eps, *q;            /* axial strain and deviator of each row */
} study_result;

/* Defaults for a job from a test configuration. */
void study_job_init(study_job *j, const bx_config *c);
/* Estimate the job's cost and set cfg.output_every from `rows`. Returns 0 or -1 (err). */
int study_bx_prepare(study_job *j, char *err, size_t errlen);

/* Called after each job (from the thread that ran it, under a lock): k its index. */
typedef void (*study_done_fn)(void *user, int k, const study_job *j, const study_result *r);

/* Run n jobs, `threads` at a time, longest first. stop: a flag that, once set, makes
 * running tests end ("interrupted") and the rest not start (may be NULL). Results are
 * filled for every job (ok = 0 for those that failed or did not run). */
void study_bx_run(study_job *jobs, study_result *res, int n, int threads,
                  volatile sig_atomic_t *stop, study_done_fn done, void *user);

void study_result_free(study_result *r);

/* Root mean square of q - q_ref over the axial strain range both curves cover (linear
 * interpolation on 200 points), divided by q_scale. NAN if they do not overlap. */
double study_curve_error(const double *eps, const double *q, int n, const double *eps_ref,
                         const double *q_ref, int n_ref, double q_scale);

#endif
