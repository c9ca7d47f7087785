/* probe_out.h - what a run's probes leave beside its frames: probes.csv (every sample of
 * every environment) and checks.json (each [check] evaluated against the series).
 *
 * probes.csv: time,environment,<one column per probe in scene order>; the rows of the first
 * environment, then those of the next (a table a spreadsheet sorts or filters by environment,
 * and each environment's curve reads top to bottom). Values are SI (probe.h); an empty field
 * is a sample with nothing to measure (no grain in the band, say).
 *
 * checks.json: {"scene", "checks": [{"name", "probe", "stat", "env", "from", "to", "value",
 * "expect", "tolerance", "formula", "unit", "pass"}], "passed", "failed"}; a tdecay check
 * also has its "fraction". A check without env
 * is evaluated once per environment; env = ratio is the Moon's statistic over the Earth's (the
 * first environment whose name starts with moon over the first that starts with earth, so
 * moon_no_vdw counts as a Moon). */
#ifndef PROBE_OUT_H
#define PROBE_OUT_H

#include <stddef.h>

#include "probe.h"
#include "scene.h"

/* The statistic of a check over the samples with t_from <= t <= t_to (NAN values skipped).
 * change is the last value less the first, t95 the time after which the series stays within
 * 5 % of its whole change of the last value, t50 the first time it has made half its whole
 * change, tdecay the first time after its peak it is below fraction (default 0.02) of the
 * peak (each needs two samples; tdecay fails when the series never falls that far).
 * 0, or -1 when no sample is in the window. */
int probe_check_stat(const scene_check *c, const double *t, const double *v, int n, double *out);

/* sets[e] sampled in the environment env[e] ("earth", "moon", ...). 0 or -1 with err. */
int probe_out_csv(const char *path, const probe_set *const *sets, const char *const *env, int n_env,
                  char *err, size_t errlen);
/* Evaluate s's checks and write them; *n_failed counts the checks that failed or could not be
 * evaluated. 0 or -1 with err (the file could not be written). */
int probe_out_checks(const char *path, const scene *s, const probe_set *const *sets,
                     const char *const *env, int n_env, int *n_failed, char *err, size_t errlen);

#endif
