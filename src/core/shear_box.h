/* shear_box.h - the direct shear (shear box) test of a scene's bed material (docs/strength.md).
 *
 * The box: width L, a fixed lower half (floor, two sides, and a flange on the right at the
 * shear plane), an upper half of two sides that move together at a constant slow speed (the
 * left side with a flange on its left at the shear plane), and a lid on a force servo that holds
 * the normal stress sigma_lid = F_lid / L while moving with the upper half. The flanges cover
 * the strips the halves uncover as they part, so no grain leaves the box (ASTM D3080's box is a
 * closed frame; a 2D box open at the plane would spill). Side walls and flanges are frictionless
 * so they carry no vertical load: the normal stress on the shear plane is then the lid's plus
 * the weight of the upper half's grains over L, which at a few hundred pascals is comparable
 * to the lid's and is reported with it. The stresses read are those across the shear plane
 * itself, from the contacts that cross it, over the length the halves still share.
 *
 * The sample is made as the scene makes its bed: cut out of the scene's own settled bed
 * (shear_box_carve), or scene_bed_particles of a copy of the scene whose [bed] region is the
 * box (shear_box_deposit: the same radius distribution, seed, settle procedure and whatever
 * else [bed] does to a bed), deposited under the environment the scene deposits in.
 */
#ifndef SHEAR_BOX_H
#define SHEAR_BOX_H

#include <stddef.h>

#include "dem_world.h"
#include "scene.h"
#include "scene_bed.h"

typedef struct {
    double width;            /* L (m) */
    double height;           /* the sample's target height (m); the shear plane at half the
                              * settled height */
    double inertial;         /* the shear band's inertial number the speed is chosen for */
    double max_displacement; /* of the upper half, a fraction of L */
    double local_damping;    /* Cundall's, while consolidating and shearing */
    int threads, unsafe;
    int rows; /* rows recorded over the shear (about) */
    /* > 0: before consolidating, the sample is compacted in the box, under the lid, to this
     * interior void ratio (the bed's own compaction, friction lowered by stages), as a
     * compacted bed's sample is (shear_box.c says why); 0: the sample as placed */
    double target_void_ratio;
} shear_box_config;

/* L = 20 largest grain diameters (ASTM D3080: at least 10; 2D samples need more grains across a
 * plane for a smooth curve), height L / 2 (ASTM: at least 6 diameters), I = 2.5e-4, a
 * displacement of 10 % of L (the peak comes within a few per cent). */
void shear_box_config_default(const scene *s, shear_box_config *c);

typedef struct {
    scene_particles p; /* the settled sample (positions, radii) */
    double width;      /* the box's width L (m): the config's, or the cut block's own */
    double top;        /* mean height of its top surface (m) */
    double void_ratio; /* in the interior: 2 largest diameters from every boundary */
    scene_bed_info info;
} shear_box_sample;

/* Deposit the sample in the box as scene sd deposits its bed (sd: the scene with the
 * environment its bed settles in). 0, or -1 with err. */
int shear_box_deposit(const scene *sd, const shear_box_config *c, shear_box_sample *out, char *err,
                      size_t errlen);
void shear_box_sample_free(shear_box_sample *smp);

/* Or cut the sample out of the scene's own settled bed, as a geotechnical engineer takes an
 * undisturbed sample: the grains lying wholly inside x0 <= x <= x0 + L, y0 <= y <= y0 +
 * height, moved into the box with its outermost grains on the box's sides and floor. The packing inside is the
 * bed's own, whatever made it; the cut sides leave gaps of up to a grain at the box's walls,
 * which the interior's void ratio does not see. 0, or -1 with err (too few grains). */
int shear_box_carve(const scene_particles *bed, double x0, double y0, const shear_box_config *c,
                    double dmax, shear_box_sample *out, char *err, size_t errlen);

/* The void ratio of particles p inside x0 <= x <= x1, y0 <= y <= y1 (a point grid of r_min / 4
 * pitch), and the mean top surface of p over x0..x1 (bins of one largest diameter). */
double shear_box_void_ratio(const scene_particles *p, double x0, double x1, double y0, double y1);
double shear_box_top(const scene_particles *p, double x0, double x1);

/* The weight of the grains above the shear plane over L (Pa) in scene se's gravity. */
double shear_box_weight_stress(const scene *se, const shear_box_config *c,
                               const shear_box_sample *smp);

typedef struct {
    double displacement; /* of the upper half (m) */
    double tau;          /* shear stress across the middle of the shear plane (Pa) */
    double sigma_plane;  /* normal stress across it (Pa) */
    double tau_frame;    /* the upper frame's force over L, F_x / L (Pa), ends included */
    double sigma_lid;    /* the lid's measured stress (Pa) */
    double lid_y;        /* the lid's height (m): dilation */
    double travel;       /* the displacement the shear ends at (m): a live plot's axis */
} shear_box_row;

typedef struct {
    shear_box_row *rows;
    int n_rows, cap_rows;
    double sigma_n, sigma_lid, weight_stress;         /* Pa */
    double tau_peak, tau_residual, peak_displacement; /* of tau across the plane's middle */
    double sigma_plane;     /* the normal stress across it, mean over the shear (Pa) */
    double tau_frame_peak;  /* the peak of the frame's F_x / L (Pa), for comparison */
    double void_ratio;      /* interior, after consolidation */
    double compacted_from;  /* with target_void_ratio: the interior's e under the lid before
                             * the compaction (NAN: none run) */
    double mu_final;        /* the friction the compaction reached it at (1: none needed) */
    double speed, inertial; /* m/s; I of the band */
    long steps;
    double wall_seconds;
    int grains;
} shear_box_result;

/* Called every row; a non-zero return stops the test (it then fails with "interrupted"). */
typedef int (*shear_box_observer)(void *user, const dem_world *w, const shear_box_row *row);

/* Consolidate the sample under the lid and shear it, in scene se's environment and material,
 * at normal stress sigma_n on the shear plane (lid + weight). 0, or -1 with err (sigma_n not
 * above the weight of the upper half, a blow-up, interrupted). */
int shear_box_run(const scene *se, const shear_box_config *c, const shear_box_sample *smp,
                  double sigma_n, shear_box_result *r, shear_box_observer obs, void *user,
                  char *err, size_t errlen);
void shear_box_result_free(shear_box_result *r);

#endif
