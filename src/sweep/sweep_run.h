/* sweep_run.h - running a sweep's tests (one per core, cached) and what each point's tests
 * say: the Mohr-Coulomb envelope, strain softening and dilatancy; strength.csv and tests.csv.
 *
 * Each test's result is written to the cache (sweep_cache.h) as soon as it finishes, so an
 * interrupted sweep loses only the tests that were running, and the next run reads the
 * others back. */
#ifndef SWEEP_RUN_H
#define SWEEP_RUN_H

#include <signal.h>
#include <stddef.h>

#include "bx_strength.h"
#include "sweep_cache.h"
#include "sweep_grid.h"

#define SWEEP_MAX_RUNNING 8

typedef struct {
    int n_tests, n_cached;      /* in the plan; read back from the cache */
    int n_other_code;           /* of those, computed by another version of the code */
    int n_todo, n_done, n_failed; /* to compute; computed so far (failed included) */
    double work_todo, work_done; /* estimated particle-steps: all to compute; done so far
                                  * (running tests counted by their fraction) */
    double elapsed;             /* s since the computing started */
    int n_running;
    int running[SWEEP_MAX_RUNNING];      /* test index */
    double running_fraction[SWEEP_MAX_RUNNING];
    const char *running_phase[SWEEP_MAX_RUNNING];
} sweep_progress;

typedef struct {
    const char *cache_dir;      /* NULL: no cache */
    int threads;                /* tests at once; 0: one per core */
    int fresh;                  /* recompute every test (and overwrite the cache) */
    int any_code;               /* use results of another version of the physics code */
    int shard, n_shards;        /* n_shards > 0: run only the tests t with t % n_shards == shard
                                 * (the others are left not run: ok = 0, err "another shard") */
    volatile sig_atomic_t *stop;/* set: running tests stop, no new ones start (may be NULL) */
    /* Called under a lock from the threads that run tests, at most every `every` seconds
     * and when a test ends (may be NULL). */
    void (*progress)(void *user, const sweep_progress *p);
    void *user;
} sweep_run_options;

/* Run (or read back) every test of the plan. res: n_tests results. Returns 0 when every test
 * has a result (some may have failed: res[k].ok = 0 with err), -1 when interrupted (err). */
int sweep_run_tests(const sweep_plan *pl, const sweep_run_options *o, sweep_test_result *res,
                    char *err, size_t errlen);

typedef struct {
    int ok;                     /* every test ran and the envelope was fitted */
    char status[440];           /* "ok" or what went wrong */
    bx_envelope env;            /* friction_angle_deg, cohesion (Pa), fit_r2 */
    double softening;           /* mean over the stresses of peak q / residual q */
    double max_dilatancy_deg;   /* mean over the stresses of each test's maximum */
    double void_ratio_reached;  /* mean e0 after consolidation */
    double wall_seconds;        /* of its tests' runs (cached ones: when they ran) */
    int n_cached;
} sweep_point_result;

void sweep_point_evaluate(const sweep_plan *pl, int point, const sweep_test_result *res,
                          sweep_point_result *out);

/* dir/strength.csv (one row per point) and dir/tests.csv (one per point and stress). */
int sweep_write_csv(const char *dir, const sweep_plan *pl, const sweep_test_result *res,
                    const sweep_point_result *pr, char *err, size_t errlen);

/* Estimated cost of a test (particle-steps): preparation plus shearing. */
double sweep_test_cost(const bx_config *c);

#endif
