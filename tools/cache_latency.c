/* cache_latency.c - the latency of a dependent load at working sets from 256 KB to 256 MB: a
 * random cyclic chain through one pointer per 64-byte line, so each load waits for the one
 * before and no prefetcher can guess the next. Where the time per load steps up is where a
 * cache level ends (docs/performance.md "Cost against size").
 *
 *   cc -O2 -o build/cache_latency tools/cache_latency.c && build/cache_latency
 */
#include <stdio.h>
#include <stdlib.h>
#include <time.h>

static double now(void) {
    struct timespec t;
    clock_gettime(CLOCK_MONOTONIC, &t);
    return t.tv_sec + 1e-9 * t.tv_nsec;
}

int main(void) {
    unsigned long long seed = 1;
    for (size_t kb = 256; kb <= 262144; kb *= 2) {
        const size_t n = kb * 1024 / 64; /* lines */
        size_t *next = malloc(n * 64), *perm = malloc(n * sizeof *perm);
        if (!next || !perm) {
            fprintf(stderr, "cache_latency: out of memory at %zu KB\n", kb);
            return 1;
        }
        for (size_t i = 0; i < n; i++) perm[i] = i;
        for (size_t i = n - 1; i > 0; i--) { /* Fisher-Yates with a 64-bit LCG */
            seed = seed * 6364136223846793005ull + 1442695040888963407ull;
            const size_t j = (size_t)(seed >> 33) % (i + 1), t = perm[i];
            perm[i] = perm[j];
            perm[j] = t;
        }
        for (size_t i = 0; i < n; i++) next[perm[i] * 8] = perm[(i + 1) % n] * 8;
        const size_t loads = 20000000;
        size_t p = 0;
        const double t0 = now();
        for (size_t k = 0; k < loads; k++) p = next[p];
        const double t = now() - t0;
        printf("%7zu KB: %6.1f ns per dependent load%s\n", kb, 1e9 * t / loads,
               p == (size_t)-1 ? " " : "");
        free(next);
        free(perm);
    }
    return 0;
}
