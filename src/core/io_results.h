/* io_results.h - the files a run leaves in its output folder (docs/outputs.md), each
 * written atomically, numbers with 17 significant digits so they read back exactly. */
#ifndef IO_RESULTS_H
#define IO_RESULTS_H

#include <stdio.h>

#include "bx_strength.h"
#include "bx_test.h"
#include "dem_world.h"
#include "io_atomic.h"
#include "scene.h"

/* history.csv of a biaxial scene: every test's rows, tests in order. */
int io_write_history(const char *path, const bx_result *res, int n_tests, char *err, size_t errlen);

/* summary.json of a biaxial scene: n_tests tests (env_name[t] each) in n_env environments;
 * env[e] (weighted fit) and env_ols[e] (unweighted, as "strength_unweighted") are used where
 * have_env[e] (three or more confining stresses). One environment: "strength"; several
 * ([scene] compare): "strength_by_environment". */
int io_write_summary_biaxial(const char *path, const scene *s, const bx_result *res,
                             const bx_summary *sum, const char *const *env_name, int n_tests,
                             int n_env, const bx_envelope *env, const bx_envelope *env_ols,
                             const int *have_env, double wall_seconds, char *err, size_t errlen);

/* summary.json of a free scene. */
int io_write_summary_free(const char *path, const scene *s, int particles, double dt,
                          double dt_crit, long steps, double wall_seconds, double loop_seconds,
                          char *err, size_t errlen);

/* Peak resident memory of this process so far (MB). */
double io_peak_rss_mb(void);

/* Particle rows step,time,id,x,y,vx,vy,omega,theta in id order (trajectory.csv rows and
 * final_particles.csv). The header is io_particle_header. */
extern const char io_particle_header[];
void io_write_particles(FILE *fp, const dem_world *w);

#endif
