/* dem_mem.c - memory hints (dem_mem.h). */
#include "dem_mem.h"

#include <stdint.h>
#include <stdlib.h>
#include <string.h>
#include <sys/mman.h>

void *dem_mem_calloc_lines(size_t count, size_t size) {
    enum { LINE = 64 };
    if (size && count > (SIZE_MAX - LINE) / size) return NULL;
    const size_t bytes = (count * size + LINE - 1) / LINE * LINE; /* aligned_alloc: a multiple */
    void *p = aligned_alloc(LINE, bytes ? bytes : LINE);
    if (p) memset(p, 0, bytes);
    return p;
}

void dem_mem_hint_huge(void *p, size_t bytes) {
#ifdef MADV_HUGEPAGE
    const uintptr_t huge = (uintptr_t)2 << 20;
    if (!p || bytes < 2 * huge) return;
    const uintptr_t lo = ((uintptr_t)p + huge - 1) & ~(huge - 1);
    const uintptr_t hi = ((uintptr_t)p + bytes) & ~(huge - 1);
    if (hi > lo) (void)madvise((void *)lo, hi - lo, MADV_HUGEPAGE);
#else
    (void)p;
    (void)bytes;
#endif
}
