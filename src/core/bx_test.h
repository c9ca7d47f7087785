/* bx_test.h - one biaxial compression test: sample generation at a target void ratio,
 * servo-controlled isotropic consolidation, strain-controlled shearing (docs/model.md).
 *
 * Procedure (bx_test.c has the details and the reasons):
 *   1. grow:        disks placed at random (no overlap) in a box at a very loose state, then
 *                   grown in place to a loose, still unjammed state (homogeneous; no gravity)
 *   2. compact:     all four walls servo-controlled to sigma3; the friction used for
 *                   preparation is lowered step by step from the material's value until the
 *                   void ratio reaches the target (the denser the target, the lower it goes)
 *   3. consolidate: material friction restored, gravity on, servo until static at sigma3
 *   4. shear:       platens move at a constant axial strain rate (engineering, from the
 *                   consolidated height H0), lateral walls keep sigma3 by servo, rows recorded
 *                   every output_every steps until max_axial_strain.
 * Servo (docs/model.md): wall velocity v = G (F_measured - F_target), G = a / (K dt), K the summed
 * normal stiffness of the wall's contacts, a the gain (default 0.5). Opposite walls move as a
 * pair, symmetrically, on their mean force, so sigma3 is exactly what is controlled.
 */
#ifndef BX_TEST_H
#define BX_TEST_H

#include "dem_world.h"

typedef struct {
    /* Sample. */
    int particles;
    int prepare_vdw;                /* 1: van der Waals acts while the sample is grown and
                                     * compacted (default); 0: it is packed without adhesion
                                     * and adhesion switched on for the consolidation, as a
                                     * layer densified by something other than its own weight.
                                     * (Here, in the padding before a double, it leaves
                                     * sizeof(bx_config) and so the sweep cache keys as they
                                     * were.) */
    double radius_min, radius_max;  /* uniform distribution of radii */
    double void_ratio;              /* target e0 after consolidation */
    double void_ratio_tolerance;    /* required |e - e0| (0.005) */
    double aspect;                  /* height / width */
    unsigned long seed;
    /* Loading. */
    double sigma3;                  /* Pa */
    double strain_rate;             /* 1/s */
    double max_axial_strain;
    double servo_gain;              /* a in G = a / (K dt) */
    double static_tolerance;        /* unbalanced force / (sigma3 d_mean) for "static" */
    /* Walls. */
    double wall_kn, wall_mu;
    /* Physics. */
    dem_material mat;
    dem_env env;
    double dt_safety;
    double coordination;            /* Z in the time step estimate */
    int unsafe;                     /* allow dt_safety > 1 */
    double overlap_limit;           /* blow-up: overlap above this fraction of a radius */
    /* Output. */
    int output_every;               /* steps between rows while shearing */
    int threads;
    int track_rotation;
    int prep_only;                  /* stop after consolidation (tests, check) */
} bx_config;

void bx_config_defaults(bx_config *c);

typedef struct {
    long step;
    double time;
    double axial_strain, volumetric_strain;
    double sigma1, sigma3, q, p, phi_mobilized_deg;
    double void_ratio, coordination, sliding_fraction, kinetic_energy;
} bx_row;

typedef enum { BX_GROW, BX_COMPACT, BX_CONSOLIDATE, BX_SHEAR, BX_DONE } bx_phase;

const char *bx_phase_name(bx_phase p);

typedef struct {
    bx_row *rows;
    int n_rows, cap_rows;
    double dt, dt_crit;
    long steps;                     /* all phases */
    long shear_steps;
    double void_ratio_initial;      /* after consolidation, before shearing */
    double grown_void_ratio;        /* the void ratio the disks were grown to without friction */
    double width0, height0;         /* consolidated sample */
    double max_servo_error;         /* max |sigma3 - target| / target over shearing rows */
    double solid_area;
    double wall_seconds;
    double inertial_number;         /* rate d_mean sqrt(rho / sigma3) */
    double love_weber_sigma1, love_weber_sigma3; /* at the end of consolidation */
    char err[400];
} bx_result;

void bx_result_free(bx_result *r);

/* The state an observer sees (progress lines, frames). An observer may change the world's time
 * step and material between steps (dem_world_set_dt, dem_world_edit_material and then
 * dem_world_prepare): a study shears at another step than it prepared at. */
typedef struct {
    dem_world *world;
    bx_phase phase;
    const bx_config *cfg;
    const bx_result *res;
    double axial_strain;
    double width, height;           /* current sample */
    double sigma1, sigma3;          /* current wall stresses */
    int walls[4];                   /* indices: bottom, top, left, right */
    int new_row;                    /* a row was just recorded */
} bx_state;

/* Return non-zero to stop the test (e.g. Ctrl-C); the run then fails with "interrupted". */
typedef int (*bx_observer)(void *user, const bx_state *s);

/* Run one test. observe may be NULL; it is called at every recorded row and every
 * observe_every steps otherwise. Returns 0, or -1 with res->err set (bad input, a blow-up
 * naming step and particle, an unreachable void ratio, or an interruption). */
int bx_run(const bx_config *cfg, bx_result *res, bx_observer observe, void *user,
           long observe_every);

/* The files a test reads and writes beside its results (all may be NULL / 0). */
typedef struct {
    const char *save_sample;    /* the consolidated sample is written here before shearing */
    const char *from_sample;    /* this sample is sheared in place of a preparation (bx_sample.h:
                                 * the same loading shears to the same bits as the test that
                                 * saved it; another environment or confining stress
                                 * consolidates it again first) */
    const char *checkpoint;     /* while shearing, the test's state is written here every
                                 * checkpoint_steps steps or checkpoint_seconds of simulated
                                 * time, and when the observer stops the test; removed when the
                                 * test ends */
    long checkpoint_steps;
    double checkpoint_seconds;
    const char *resume;         /* go on from this checkpoint (the same configuration only) to
                                 * the same bits as the test never stopped */
    /* The caller's own state kept with each checkpoint and given back on resume (an output
     * series the observer writes); extra_size NULL: none. */
    void *extra;
    size_t (*extra_size)(const void *extra);
    void (*extra_get)(const void *extra, void *out);
    int (*extra_set)(void *extra, const void *in, size_t len);
} bx_files;

/* bx_run with samples and checkpoints. */
int bx_run_files(const bx_config *cfg, bx_result *res, bx_observer observe, void *user,
                 long observe_every, const bx_files *files);

/* The time step this configuration will use (dt_crit and the chosen dt), without running.
 * Builds the grains to know r_min and masses. Returns 0 or -1 with err. */
int bx_estimate(const bx_config *cfg, double *dt_crit, double *dt, double *fv0_typical,
                double *k_vdw, const char **binding, char *err, size_t errlen);

#endif
