/* dem_rows_reduced.c - the pair loops for sanitizer builds (make asan), in place of dem_rows.c.
 *
 * dem_rows.c inlines its loop body into 288 functions (24 sets of components x 3 modes x 4
 * layouts), each with the components as compile-time constants; under -O1
 * -fsanitize=address,undefined that takes about 14 CPU-minutes to compile. Here the same file
 * is compiled with its ROWS_BODY hook pointed at one out-of-line function that takes the
 * components as run-time values: every entry of the table calls it. The body only tests the
 * components in conditions, so it performs the same operations in the same order (and with
 * -ffp-contract=off gives the same bits); what is lost is only the compiler's pruning of the
 * components that are off, which a sanitizer build does not need. */
#include "dem_rows.h"

static void rows_rt(dem_world *w, int t, int i0, int i1, const dem_integ *q, dem_integ_acc *acc,
                    double *worst, int roll, int vdw, int damp, int per, int mode, int kin,
                    int sums);
#define ROWS_BODY rows_rt
#include "../dem_rows.c"

static __attribute__((noinline)) void rows_rt(dem_world *w, int t, int i0, int i1,
                                              const dem_integ *q, dem_integ_acc *acc, double *worst,
                                              int roll, int vdw, int damp, int per, int mode,
                                              int kin, int sums) {
    rows_blocked(w, t, i0, i1, q, acc, worst, roll, vdw, damp, per, mode, kin, sums);
}
