/* strength.h - the strength of a scene's own bed material at its own stresses: direct shear
 * (shear box) tests of a sample made as the scene makes its [bed] (the same grains, the same
 * deposition and settle procedure, compared void ratio), a Mohr-Coulomb fit with standard
 * errors, and a cache so that scenes, checks and tools reuse a measurement without running it
 * again (docs/strength.md).
 *
 * Stresses are the 2D code's: force per metre of depth over a length (Pa).
 */
#ifndef STRENGTH_H
#define STRENGTH_H

#include <stddef.h>

#include "scene.h"
#include "shear_box.h"

#define STRENGTH_MAX_POINTS 16
/* The format of a cache entry; a change of the protocol or of what is stored bumps it, so
 * that older entries miss instead of being read as new ones. */
#define STRENGTH_FORMAT 12

typedef struct {
    double sigma_n;           /* normal stress across the middle of the shear plane, measured from
                             * its contacts, mean over the shear (Pa) */
    double tau_peak;          /* peak shear stress across it (Pa; shear_box.c says how) */
    double tau_residual;      /* its mean over the last 30 % of the displacement (Pa) */
    double void_ratio;        /* of the box's interior after consolidation, before shearing */
    double compacted_from;    /* a compacted bed's sample: its e under the lid before it was
                               * compacted to the bed's (NAN: not compacted) */
    double peak_displacement; /* m */
    double sigma_lid;         /* what the lid's servo held (Pa) */
    double inertial_number;   /* of the shear band at the test's speed */
    double sigma_target;      /* what was asked: lid + the upper half's weight over L (Pa) */
    double tau_frame_peak; /* the peak of the frame's force over L, F_x / L (Pa), ends included */
} strength_point;

typedef struct {
    char env[16], method[16]; /* "earth"/"moon"/"moon_no_vdw"; "shear_box" */
    int n;
    strength_point p[STRENGTH_MAX_POINTS];
    double cohesion, cohesion_se;             /* Pa: tau = c + sigma_n tan(phi), least squares */
    double friction_angle, friction_angle_se; /* deg */
    double void_ratio, bulk_density,
        gamma; /* mean e; rho_bulk = rho_s (1 - n) kg/m^3; rho_bulk g */
    /* Beyond the fields above: */
    double bed_void_ratio;        /* the scene's own bed, measured in its interior */
    double placed_void_ratio;     /* the sample's as cut (or deposited), before the lid */
    double box_width, box_height; /* L and the sample's height (m) */
    double weight_stress;         /* upper half's grains' weight / L (Pa), mean */
    double critical_height;       /* Rankine (4c/gamma) tan(45 + phi/2) (m): an indication */
    int grains;                   /* in the box */
    int from_cache;               /* 1: read from the cache, nothing run */
    int quick;                    /* measured with the quick protocol */
    double wall_seconds;          /* of the measurement (0 from the cache) */
    char key[24];                 /* the cache key (hex) */
    char warning[256];            /* "" or why the result needs care (void ratios) */
    int input_error;              /* a failure's cause is the input (bad stress, no bed) */
    char sample[32];              /* "cut from the bed" or "deposited in the box" */
    int block;                    /* the options' block (0: the middle, floor up) */
    double block_x, block_y;      /* where the block was cut: its lower left corner in the bed,
                                   * from the bed's left side and floor (m) */
    int blocks;                   /* how many blocks the bed's tiling holds */
} strength_result;

/* How to measure (strength_measure_opt); strength_options_default fills the defaults. */
typedef struct {
    const char *cache_dir;  /* NULL or "": no cache */
    int quick;              /* a smaller box and a faster shear (tests, previews): its own key */
    double height;          /* H for the default stresses (m); 0: the scene bed's own height */
    int threads;            /* per world; 0: the scene's */
    int jobs;               /* tests at once; 0: one per core (a validate run: 1) */
    /* 0: the sample is cut from the middle of the bed's width, from its floor up; k >= 1: the
     * k-th of the blocks side by side along the bed's floor (strength_result's blocks says how
     * many fit), so that replicates cut from different places can be pooled */
    int block;
    /* the shear band's inertial number the speed is set by; 0: the protocol's (2.5e-4, quick
     * 5e-4) */
    double inertial;
    int unsafe;             /* as --unsafe */
    int quiet;              /* no progress lines on stderr */
    const char *curves_csv; /* NULL, or where to write tau against displacement of every test */
    double void_tolerance;  /* |e_box - e_bed| above it: a warning (0.01) */
    int strict;             /* 1: refuse (return -1) instead of warning */
    /* NULL, or called on every row of the test at sigma_n[observe_point] (the frames of a
     * gallery card: the test is drawn as it shears); its user pointer is observe_user */
    shear_box_observer observe;
    void *observe_user;
    int observe_point;
} strength_options;

void strength_options_default(strength_options *o);

/* Measure (or read from cache_dir) the strength of scene s's bed material in environment env
 * (a [scene] compare preset: "earth", "moon", "moon_no_vdw"; NULL or "": the scene's own) at
 * normal stresses sigma_n[0..n-1] on the shear plane (Pa: the lid's plus the upper half's
 * weight over L, each point's sigma_target; its sigma_n is what the plane then carried; n = 0:
 * three from gamma H / 10 to gamma H, H the bed's height). Returns 0, or -1 with err naming the cause (no [bed], a stress
 * below the weight of the box's upper half, fewer than 3 stresses, a blow-up). */
int strength_measure(const scene *s, const char *env, const double *sigma_n, int n,
                     const char *cache_dir, strength_result *out, char *err, size_t errlen);
int strength_measure_opt(const scene *s, const char *env, const double *sigma_n, int n,
                         const strength_options *o, strength_result *out, char *err, size_t errlen);

/* Least squares tau = c + sigma tan(phi) over n >= 2 points, with standard errors of c and
 * phi (deg) from the residuals (n > 2; 0 for n = 2). 0, or -1 (n < 2, all sigma equal). */
int strength_fit(const double *sigma, const double *tau, int n, double *c, double *c_se,
                 double *phi_deg, double *phi_se_deg);

/* Rankine's critical height of a vertical cut, (4 c / gamma) tan(45 deg + phi / 2) (m). */
double strength_critical_height(double c, double phi_deg, double gamma);

#endif
