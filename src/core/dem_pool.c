/* dem_pool.c - persistent threads with spin-then-sleep waiting (dem_pool.h).
 *
 * Two words drive everything: run_gen (a new run was posted) and bar_gen (a barrier
 * opened). A waiter reads the word, spins until it changes or SPIN_NS pass, then sleeps on
 * it with futex(FUTEX_WAIT), which returns at once if the word already changed; the thread
 * that changes a word wakes sleepers only if some are registered (no system call in the
 * common spinning case). Sequentially consistent atomics order "register as sleeper, then
 * re-read the word" against "change the word, then read the sleeper count", so no wake-up
 * is lost. The barrier is the classic counter with a generation: the last to arrive resets
 * the counter and opens the next generation.
 */
#include "dem_pool.h"

#include <limits.h>
#include <linux/futex.h>
#include <pthread.h>
#include <stdatomic.h>
#include <stdlib.h>
#include <sys/syscall.h>
#include <time.h>
#include <unistd.h>

/* How long a waiter spins before it sleeps. A step at 40,000 disks takes about a millisecond;
 * the threads of one step reach a barrier within tens of microseconds of each other. */
enum { SPIN_NS = 50000 };

struct dem_pool {
    int nt;
    pthread_t th[64];
    dem_pool_fn fn;
    void *ctx;
    int stop;
    _Atomic unsigned run_gen;
    _Atomic unsigned bar_gen;
    _Atomic int bar_count;
    _Atomic int sleepers;
};

static long now_ns(void) {
    struct timespec t;
    clock_gettime(CLOCK_MONOTONIC, &t);
    return t.tv_sec * 1000000000L + t.tv_nsec;
}

static inline void cpu_relax(void) {
#if defined(__x86_64__) || defined(__i386__)
    __builtin_ia32_pause();
#endif
}

/* Wait until *word != old. */
static void wait_change(dem_pool *p, _Atomic unsigned *word, unsigned old) {
    long t0 = 0;
    for (unsigned k = 0;; k++) {
        if (atomic_load(word) != old) return;
        cpu_relax();
        if ((k & 63) == 63) {
            long t = now_ns();
            if (!t0)
                t0 = t;
            else if (t - t0 > SPIN_NS)
                break;
        }
    }
    while (atomic_load(word) == old) {
        atomic_fetch_add(&p->sleepers, 1);
        if (atomic_load(word) == old)
            syscall(SYS_futex, (unsigned *)word, FUTEX_WAIT_PRIVATE, old, NULL, NULL, 0);
        atomic_fetch_sub(&p->sleepers, 1);
    }
}

static void wake(dem_pool *p, _Atomic unsigned *word) {
    if (atomic_load(&p->sleepers) > 0)
        syscall(SYS_futex, (unsigned *)word, FUTEX_WAKE_PRIVATE, INT_MAX, NULL, NULL, 0);
}

void dem_pool_barrier(dem_pool *p) {
    const unsigned g = atomic_load(&p->bar_gen);
    if (atomic_fetch_add(&p->bar_count, 1) == p->nt - 1) {
        atomic_store(&p->bar_count, 0);
        atomic_fetch_add(&p->bar_gen, 1);
        wake(p, &p->bar_gen);
    } else {
        wait_change(p, &p->bar_gen, g);
    }
}

static void *worker(void *arg) {
    void **a = arg;
    dem_pool *p = a[0];
    const int t = (int)(long)a[1];
    free(arg);
    unsigned seen = 0;
    for (;;) {
        wait_change(p, &p->run_gen, seen);
        seen = atomic_load(&p->run_gen);
        if (p->stop) return NULL;
        p->fn(p->ctx, t, p->nt);
        dem_pool_barrier(p);
    }
}

dem_pool *dem_pool_create(int nt) {
    if (nt < 2 || nt > 64) return NULL;
    dem_pool *p = calloc(1, sizeof *p);
    if (!p) return NULL;
    p->nt = 1;
    for (int t = 1; t < nt; t++) {
        void **a = malloc(2 * sizeof *a);
        if (!a) break;
        a[0] = p;
        a[1] = (void *)(long)t;
        if (pthread_create(&p->th[t], NULL, worker, a)) {
            free(a);
            break;
        }
        p->nt++;
    }
    if (p->nt != nt) {
        dem_pool_destroy(p);
        return NULL;
    }
    return p;
}

int dem_pool_size(const dem_pool *p) { return p->nt; }

void dem_pool_run(dem_pool *p, dem_pool_fn fn, void *ctx) {
    p->fn = fn;
    p->ctx = ctx;
    atomic_fetch_add(&p->run_gen, 1); /* publishes fn and ctx (sequentially consistent) */
    wake(p, &p->run_gen);
    fn(ctx, 0, p->nt);
    dem_pool_barrier(p);
}

void dem_pool_destroy(dem_pool *p) {
    if (!p) return;
    p->stop = 1;
    atomic_fetch_add(&p->run_gen, 1);
    syscall(SYS_futex, (unsigned *)&p->run_gen, FUTEX_WAKE_PRIVATE, INT_MAX, NULL, NULL, 0);
    for (int t = 1; t < p->nt; t++) pthread_join(p->th[t], NULL);
    free(p);
}
