/* bx_sample.h - the consolidated sample of a biaxial test as a state file (io_state.h), so
 * that a test can shear it again without preparing it ([sample] save and from;
 * docs/interop.md "Prepare once, shear many").
 *
 * The file holds the world at the end of consolidation (grains, contacts with their history,
 * walls and their servo state) and what the preparation measured. A test that starts from it
 * with the same configuration shears to the same bits as the test that prepared it. One with
 * another environment, confining stress or time step first consolidates the sample again under
 * its own (the servo at its sigma3, its gravity and adhesion, until static), then shears; what
 * must be the same is the grains, the material and the walls, which are checked by name. */
#ifndef BX_SAMPLE_H
#define BX_SAMPLE_H

#include <stddef.h>

#include "bx_test.h"
#include "dem_world.h"

/* What the preparation measured, carried into the test that shears the sample. */
typedef struct {
    double dt, dt_crit;
    long steps;                     /* steps of the preparation, every attempt */
    long steps_before;              /* of the attempts before the last (not in world->step) */
    double void_ratio_initial, grown_void_ratio, width0, height0;
    double love_weber_sigma1, love_weber_sigma3;
    double sigma3;                  /* the stress it was consolidated at */
} bx_sample_info;

/* Write the sample (kind "biaxial-sample"): w at the end of consolidation, the config c it was
 * prepared with, the protocol's servo states (servo_len bytes each). Returns 0 or -1 with err. */
int bx_sample_save(const char *path, const dem_world *w, const bx_config *c,
                   const bx_sample_info *info, const void *servo_v, const void *servo_h,
                   size_t servo_len, char *err, size_t errlen);

/* Restore the sample at path into w (made by the protocol for c: its grains and four walls, not
 * stepped). *same: 1 when the sample was prepared with c's environment, time step and
 * confining stress (the test goes on to the same bits), 0 when it must be consolidated again.
 * Refuses, naming it, a sample of other grains, material or walls. */
int bx_sample_load(const char *path, dem_world *w, const bx_config *c, bx_sample_info *info,
                   void *servo_v, void *servo_h, size_t servo_len, int *same, char *err,
                   size_t errlen);

/* The same file with another kind, extra blobs (the shear loop's state, its rows so far) and the
 * loading's parameters, for a checkpoint of the shear phase (bx_files.checkpoint). */
int bx_sample_save_kind(const char *path, const char *kind, const dem_world *w, const bx_config *c,
                        const bx_sample_info *info, const void *servo_v, const void *servo_h,
                        size_t servo_len, const void *shear, size_t shear_len, const void *rows,
                        size_t rows_len, const void *extra, size_t extra_len, char *err,
                        size_t errlen);

/* Restore a checkpoint of the shear phase into w: everything must be the same (grains,
 * material, walls, environment, time step, loading), else refused naming the difference.
 * *rows: the rows so far (malloc'ed, the caller frees; *rows_len bytes); *extra (the same, NULL
 * when the checkpoint has none) the caller's own state. */
int bx_sample_load_shear(const char *path, dem_world *w, const bx_config *c, bx_sample_info *info,
                         void *servo_v, void *servo_h, size_t servo_len, void *shear,
                         size_t shear_len, void **rows, size_t *rows_len, void **extra,
                         size_t *extra_len, char *err, size_t errlen);

#endif
