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

/* count zeroed elements of size bytes starting on a 64-byte cache line (free with free()), or
 * NULL when out of memory. calloc returns blocks 16 bytes past a line (glibc, any size), so a
 * 64-byte dem_body read from it spans two lines; from here it is one. */
void *dem_mem_calloc_lines(size_t count, size_t size);

#endif
