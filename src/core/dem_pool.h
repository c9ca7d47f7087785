/* dem_pool.h - a small persistent team of threads for the step (see dem_pool.c).
 *
 * The caller is thread 0; nt - 1 workers wait between runs. dem_pool_run(p, fn, ctx) runs
 * fn(ctx, t, nt) on every thread and returns when all have finished; inside fn,
 * dem_pool_barrier(p) waits for all. Waiting spins for a short while (a step's stages are
 * tens of microseconds to milliseconds apart) and then sleeps in the kernel, so a thread
 * whose partner was descheduled by another process does not burn the core that partner
 * needs (OpenMP's default spin of ~ 0.3 M iterations made two threads five times slower than
 * one on this shared machine). */
#ifndef DEM_POOL_H
#define DEM_POOL_H

typedef struct dem_pool dem_pool;
typedef void (*dem_pool_fn)(void *ctx, int t, int nt);

/* nt threads in all (2..64), counting the caller. NULL if the threads cannot be started. */
dem_pool *dem_pool_create(int nt);
int dem_pool_size(const dem_pool *p);
void dem_pool_run(dem_pool *p, dem_pool_fn fn, void *ctx);
void dem_pool_barrier(dem_pool *p);
void dem_pool_destroy(dem_pool *p);

#endif
