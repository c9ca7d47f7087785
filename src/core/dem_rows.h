/* dem_rows.h - the pair force loops (dem_rows.c), one per set of physics components and mode,
 * in two builds: the build's ARCH and AVX-512. dem_force.c picks one for a world. */
#ifndef DEM_ROWS_H
#define DEM_ROWS_H

#include "dem_integrate.h"
#include "dem_world.h"

enum {
    DEM_MODE_FORCES, /* forces only, added to w->f */
    DEM_MODE_FUSED,  /* one thread: forces, and each particle integrated once complete */
    DEM_MODE_SPLIT   /* thread t's rows of the plan, the band's contributions stored */
};

/* Rows [i0, i1) of thread t: forces (and in FUSED and SPLIT the integration with q, its sums
 * in *acc); *worst: the largest overlap excess seen. */
typedef void (*dem_rows_fn)(dem_world *w, int t, int i0, int i1, const dem_integ *q,
                            dem_integ_acc *acc, double *worst);

/* The loop index of a set of components: damping is DEM_DAMP_* (off, ratio or mass). */
DEM_INLINE int dem_rows_variant(int rolling, int vdw, int damping, int periodic) {
    return ((((rolling ? 1 : 0) * 2 + (vdw ? 1 : 0)) * 3 + damping) * 2) + (periodic ? 1 : 0);
}
enum { DEM_ROWS_VARIANTS = 24 };

dem_rows_fn dem_rows_get(int variant, int mode);
dem_rows_fn dem_rows_get_avx512(int variant, int mode);

/* 1 if dem_rows_get_avx512's loops were compiled for AVX-512 and this CPU (and its OS) runs
 * them; 0 otherwise (then they are the same code as dem_rows_get's). Valgrind hides AVX-512
 * from the program, so under it this is 0. */
int dem_rows_avx512_available(void);

#endif
