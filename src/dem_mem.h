/* dem_mem.h - memory hints for the step's large arrays. */
#ifndef DEM_MEM_H
#define DEM_MEM_H

#include <stddef.h>

/* Ask for transparent huge pages (2 MB) over the part of [p, p + bytes) they can cover, for
 * arrays of 4 MB or more that the step streams through every step: at 400,000 disks the step
 * touches about 130 MB per step, and with 4 kB pages every few cache lines of a stream start a
 * page-table walk. A hint only (madvise MADV_HUGEPAGE): the values are untouched, and where the
 * system does not offer huge pages nothing changes. */
void dem_mem_hint_huge(void *p, size_t bytes);

#endif
