/* app_sweep.h - `regolith sweep`: the paper's parameter study. */
#ifndef APP_SWEEP_H
#define APP_SWEEP_H

#include <stddef.h>

#include "sweep_grid.h"
#include "sweep_run.h"

/* argv[0] is "sweep". Returns the process's exit status. */
int app_sweep_main(int argc, char **argv);

/* The charts of a finished sweep, drawn by regolith's renderer (loaded as a plugin, like
 * app_render_dl.c), into dir: strength_vs_mu.png, strength_vs_beta.png,
 * strength_vs_void_ratio.png, strength_vs_micro_separation.png (each when its line has two or
 * more points), earth_vs_moon_curves.png, envelopes.png and strength_map.png. Writes the names
 * written into `written` (space separated). Returns 0 or -1 with err. */
int app_sweep_charts(const sweep_spec *sp, const sweep_plan *pl, const sweep_test_result *res,
                     const sweep_point_result *pr, const char *dir, char *written, size_t wlen,
                     char *err, size_t errlen);

/* The point of the plan at the centre (mu0, beta0, D0, e0) in environment env, or -1. */
int app_sweep_centre(const sweep_plan *pl, sweep_env env);

#endif
