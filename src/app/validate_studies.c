/* validate_studies.c - the table of `regolith validate`'s studies (validate.h): one
 * declaration and one table line per study, in the order they run and are reported (the
 * lines of one card together). */
#include <stddef.h>

#include "validate.h"

extern const val_study val_study_hopper;
extern const val_study val_study_hopper_clog;
extern const val_study val_study_column;
extern const val_study val_study_footing;
extern const val_study val_study_trench_threshold;
extern const val_study val_study_crater;
extern const val_study val_study_bootprint;
extern const val_study val_study_trench;
extern const val_study val_study_shear;
extern const val_study val_study_biaxial;
extern const val_study val_study_footing_seeds;

const val_study *const val_studies[] = {
    &val_study_hopper,
    &val_study_hopper_clog,
    &val_study_column,
    &val_study_crater,
    &val_study_bootprint,
    &val_study_footing,
    &val_study_footing_seeds,
    &val_study_trench_threshold,
    &val_study_trench,
    &val_study_shear,
    &val_study_biaxial,
    NULL,
};
