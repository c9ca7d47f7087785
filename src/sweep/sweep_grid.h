/* sweep_grid.h - the grid of `regolith sweep`: which materials and environments a
 * parameter study runs, read from a scene's [sweep] section, and the biaxial tests that make
 * up each point.
 *
 * A point is one material in one environment: (environment, mu, beta, micro-separation D,
 * void ratio) on top of the scene's base material; its strength is the Mohr-Coulomb envelope
 * of one biaxial test per confining stress of [biaxial] confining (three or more).
 *
 * [sweep] keys (every error names the file and line, or the --set override):
 *   mode = one_at_a_time | full | points
 *          one_at_a_time (default): in each environment, the centre (the scene's own mu,
 *          beta, D and void ratio) and one line per factor, each factor varied alone;
 *          full: every combination; points: only the `point` lines.
 *   environments = earth moon moon_no_vdw earth_vdw
 *          earth: g 9.81, no van der Waals; moon: g 1.62, van der Waals (A and D of the
 *          scene); moon_no_vdw: lunar gravity alone; earth_vdw: van der Waals alone, at Earth
 *          gravity. Default: the scene's own environment (named moon or earth by its preset).
 *   mu = ..., beta = ..., void_ratio = ..., micro_separation = ...
 *          the values of each factor; the centre's value is added when missing. A factor
 *          not given stays at the centre. micro_separation is only varied where van der
 *          Waals is on.
 *   point = [label=NAME] [environment=E] [mu=X] [beta=X] [micro_separation=X] [void_ratio=X]
 *          an extra point (repeatable); what it does not name is the centre's.
 *   compare_confining = 5000
 *          the confining stress (Pa, one of [biaxial] confining) of the Earth-against-Moon
 *          curves; default the lowest.
 *   inertial_number = 6.7e-4
 *          each test's axial strain rate is set so that its inertial number I = rate d_mean
 *          sqrt(rho / sigma3) has this value ([biaxial] strain_rate is then not used): the
 *          higher stresses shear faster and stay as quasi-static as the lowest (measured: the
 *          peak moves by 0.1 deg when the rate is doubled, docs/paper_study.md).
 *   quick_particles, quick_confining, quick_max_axial_strain, quick_environments, quick_mu,
 *   quick_beta, quick_void_ratio, quick_micro_separation
 *          what --quick uses instead of [sample] particles, [biaxial] confining and
 *          max_axial_strain, and the factor lists; quick_void_ratio's first value is the
 *          quick centre's void ratio (a small sample does not pack as densely as a large one).
 * A key given twice in the file is an error; --set sweep.key=value replaces the file's value.
 */
#ifndef SWEEP_GRID_H
#define SWEEP_GRID_H

#include <stddef.h>

#include "bx_test.h"
#include "scene.h"

#define SWEEP_MAX_VALUES 16
#define SWEEP_MAX_ENVS 4
#define SWEEP_MAX_POINTS 512
#define SWEEP_MAX_TESTS 4096
#define SWEEP_ENV_NAME 16
/* History rows over each test's shear (sets bx_config output_every). */
#define SWEEP_ROWS 300

typedef enum { SWEEP_ONE_AT_A_TIME = 0, SWEEP_FULL, SWEEP_POINTS } sweep_mode;

/* The four environments of the paper's study. */
typedef enum {
    SWEEP_EARTH = 0,
    SWEEP_MOON,
    SWEEP_MOON_NO_VDW,
    SWEEP_EARTH_VDW,
    SWEEP_N_ENV
} sweep_env;

const char *sweep_env_name(sweep_env e);
/* What the CSV and the charts call it, e.g. "lunar gravity, no vdW". */
const char *sweep_env_title(sweep_env e);
/* -1 if unknown. */
int sweep_env_parse(const char *name);
double sweep_env_gravity(sweep_env e);
int sweep_env_vdw(sweep_env e);

typedef struct {
    int n;
    double v[SWEEP_MAX_VALUES];
} sweep_list;

typedef struct {
    char label[48];
    int env;                    /* sweep_env, or -1: the first environment */
    double mu, beta, micro_separation, void_ratio; /* NAN: the centre's */
    int prepare_vdw;            /* [sample] prepare_vdw for this point; -1: the scene's */
    char where[SCENE_PATH + 32];
} sweep_point_spec;

typedef struct {
    sweep_mode mode;
    int n_env;
    sweep_env env[SWEEP_MAX_ENVS];
    sweep_list mu, beta, void_ratio, micro_separation;
    int n_points;
    sweep_point_spec points[64];
    double compare_confining;   /* Pa; 0: the lowest */
    double inertial_number;     /* > 0: each test's strain rate from it */
    int quick;
    /* The base of every point: the scene, with --quick's sample size, stresses and strain
     * applied. */
    scene base;
} sweep_spec;

/* Read s's [sweep] section (quick: apply the quick_ keys). Returns 0, or -1 with err naming
 * the file and line. */
int sweep_spec_read(const scene *s, int quick, sweep_spec *sp, char *err, size_t errlen);

/* Which line of the study a point lies on (for the charts). */
typedef enum { SWEEP_F_CENTRE = 0, SWEEP_F_MU, SWEEP_F_BETA, SWEEP_F_VOID, SWEEP_F_D, SWEEP_F_FULL,
               SWEEP_F_POINT } sweep_factor;
const char *sweep_factor_name(sweep_factor f);

typedef struct {
    sweep_env env;
    double mu, beta, micro_separation, void_ratio;
    int prepare_vdw;            /* van der Waals while the sample is packed (bx_config) */
    sweep_factor factor;
    char label[48];
    int n_tests;                /* one per confining stress */
    int test[SCENE_MAX_CONFINING]; /* indices into the plan's tests */
} sweep_point;

typedef struct {
    bx_config cfg;
    int env;                    /* sweep_env */
} sweep_test;

typedef struct {
    int n_points, n_tests;
    sweep_point *points;
    sweep_test *tests;          /* unique: points with the same parameters share tests */
    double mu0, beta0, d0, e0;  /* the centre */
} sweep_plan;

/* Expand the spec into points and tests. Returns 0 or -1 (too many points, out of memory). */
int sweep_plan_make(const sweep_spec *sp, sweep_plan *pl, char *err, size_t errlen);
void sweep_plan_free(sweep_plan *pl);

/* The scene of one point: the base with the point's environment and factors. */
void sweep_point_scene(const sweep_spec *sp, const sweep_point *p, scene *out);

#endif
