/* app_sweep_shard.h - a sweep spread over many processes or machines (docs/interop.md
 * "Sweeps on many machines"): `regolith sweep SCENE --list` prints one self-contained command
 * per test, each `... --shard K/N` with N the number of tests; `--shard I/N` runs the tests t
 * with t % N == I - 1 and writes their results into the sweep's cache (atomically, with
 * temporaries named by host and process, so machines sharing the folder never collide); a
 * final `regolith sweep SCENE` reads them all back and draws. */
#ifndef APP_SWEEP_SHARD_H
#define APP_SWEEP_SHARD_H

#include <stdio.h>

/* "I/N" with 1 <= I <= N: *shard = I - 1, *n = N. Returns 0, or -1 (after a message). */
int app_sweep_shard_parse(const char *arg, int *shard, int *n);

/* One command per test on fp: the program (its absolute path), the scene and the output folder
 * made absolute, the options that change what is computed (--quick, --any-code, every --set,
 * quoted for a POSIX shell), --shard (t + 1)/n_tests and --quiet. Returns 0 or -1. */
int app_sweep_list(FILE *fp, const char *scene_path, const char *dir, int quick, int any_code,
                   const char *const *sets, int n_sets, int n_tests);

#endif
