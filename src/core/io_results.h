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

/* Where a result came from, for summary.json: the program's version and the command line
 * that ran it (either may be NULL: written as null). */
typedef struct {
    const char *version;
    const char *command_line;
} io_provenance;

/* history.csv of a biaxial scene: every test's rows, tests in order. Each row ends with the
 * test's environment (env_name[t]) and its target confining stress (cfg[t].sigma3), so the
 * file can be read alone; the columns before them are those of older versions, in order. */
int io_write_history(const char *path, const bx_result *res, const bx_config *cfg,
                     const char *const *env_name, int n_tests, char *err, size_t errlen);

/* summary.json of a biaxial scene: n_tests tests (env_name[t] each) in n_env environments;
 * env[e] (weighted fit) and env_ols[e] (unweighted, as "strength_unweighted") are used where
 * have_env[e] (three or more confining stresses). One environment: "strength"; several
 * ([scene] compare): "strength_by_environment". */
int io_write_summary_biaxial(const char *path, const scene *s, const bx_result *res,
                             const bx_summary *sum, const char *const *env_name, int n_tests,
                             int n_env, const bx_envelope *env, const bx_envelope *env_ols,
                             const int *have_env, double wall_seconds, const io_provenance *prov,
                             char *err, size_t errlen);

/* summary.json of a free scene. Both summaries also hold regolith_version, seed,
 * command_line and scene_resolved (every key of every section with the value used, defaults
 * included, as strings a scene file or --set takes back). */
/* One environment of a free scene run with [scene] compare. */
typedef struct {
    const scene *env;
    const char *suffix;     /* of its files: final_particles<suffix>.csv, trajectory<suffix>.csv */
    int particles;
    double dt, dt_crit;
    long steps;
    double wall_seconds, loop_seconds;
    int has_bed, bed_generated, bed_removed;
    long bed_steps;
    double bed_sim_time, bed_seconds;
    int bed_at_rest;
} io_free_env;

/* summary.json of a free scene with [scene] compare: one entry per environment. */
int io_write_summary_free_compare(const char *path, const scene *s, const io_free_env *e, int n,
                                  double wall_seconds, const io_provenance *prov, char *err,
                                  size_t errlen);

/* summary.json of a free scene. */
int io_write_summary_free(const char *path, const scene *s, int particles, double dt,
                          double dt_crit, long steps, double wall_seconds, double loop_seconds,
                          const io_provenance *prov, char *err, size_t errlen);

/* Peak resident memory of this process so far (MB). */
double io_peak_rss_mb(void);

/* Particle rows step,time,id,x,y,vx,vy,omega,theta,r in id order (trajectory.csv rows and
 * final_particles.csv). The header is io_particle_header; a [particles] file takes such a
 * file back as it is (its x,y,r,vx,vy,omega columns). */
extern const char io_particle_header[];
void io_write_particles(FILE *fp, const dem_world *w);

#endif
