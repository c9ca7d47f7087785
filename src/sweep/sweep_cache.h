/* sweep_cache.h - one biaxial test's result, kept on disk so that a sweep that was
 * interrupted (or run again) reads back what it already computed instead of recomputing it.
 *
 * Key: the text of every input that affects the result, one `name value` line per field of
 * the test's bx_config (material, environment, sample, loading, time step, output interval),
 * plus the sizes of those structs, under a first line `code SWEEP_CODE_ID`: a hash of the
 * sources that run a test (bx_test.*, dem_*, law_*) that paper.mk computes at build time. A
 * change of that code is a change of the test, so by default a result of other code is not
 * used (the test is run again and its file replaced); with any_code it is used (a sweep
 * redrawn after an edit of the physics that changes nothing, e.g. a faster force loop, and
 * the caller says how many such results it used). The summary is always recomputed from the
 * stored rows, so bx_strength.c (peaks, envelope) is not part of the key.
 * The file name is the 64-bit FNV-1a hash of the key without its code line; the file repeats
 * the whole key and is used only when it matches (so a hash collision cannot return the
 * wrong test).
 *
 * File: DIR/<16 hex digits>.txt, written atomically (io_atomic.h): the key lines, the status
 * ("ok" or the error of a test that failed for a reason of its own, e.g. a void ratio that
 * cannot be reached; an interruption is never stored), the run's numbers and every history
 * row at 17 significant digits, so the summary recomputed from it is bit for bit the same as
 * the one of the run.
 */
#ifndef SWEEP_CACHE_H
#define SWEEP_CACHE_H

#include <stddef.h>

#include "bx_strength.h"
#include "bx_test.h"

#define SWEEP_KEY_MAX 4096

/* The result of one test, from a run or from the cache. */
typedef struct {
    int ok;                     /* 1: ran to its end; 0: failed (err) or not run */
    int cached;                 /* read from the cache */
    int interrupted;
    int other_code;             /* read back, computed by another version of the code */
    char err[400];
    bx_row *rows;
    int n_rows;
    double void_ratio_initial, dt, dt_crit, wall_seconds, max_servo_error, inertial_number;
    long steps, shear_steps;
    bx_summary sum;             /* bx_summarize of the rows (ok only) */
} sweep_test_result;

void sweep_test_result_free(sweep_test_result *r);
/* Fill r from a finished bx_run (takes the rows; res keeps none). */
void sweep_test_result_take(sweep_test_result *r, const bx_config *c, int rc, bx_result *res);

/* The key text of a test. Returns its length. */
size_t sweep_cache_key(const bx_config *c, char *text, size_t n);
unsigned long long sweep_hash(const char *text);
/* DIR/<hash of the key without its code line>.txt */
void sweep_cache_path(const char *dir, const char *key, char *path, size_t n);

/* 1: found (r filled, r->cached = 1, r->other_code when its code line differs, which only
 * any_code accepts), 0: no valid entry for this key. */
int sweep_cache_read(const char *path, const char *key, const bx_config *c, int any_code,
                     sweep_test_result *r);
/* Returns 0 or -1 with err. */
int sweep_cache_write(const char *path, const char *key, const sweep_test_result *r, char *err,
                      size_t errlen);

#endif
