/* dem_rng.h - a small seeded random number generator (splitmix64 seeding xoshiro256**),
 * used only in scene setup, so that the same seed gives the same sample on every machine. */
#ifndef DEM_RNG_H
#define DEM_RNG_H

#include <stdint.h>

typedef struct {
    uint64_t s[4];
} dem_rng;

static inline uint64_t dem_rng_splitmix(uint64_t *x) {
    uint64_t z = (*x += 0x9e3779b97f4a7c15ULL);
    z = (z ^ (z >> 30)) * 0xbf58476d1ce4e5b9ULL;
    z = (z ^ (z >> 27)) * 0x94d049bb133111ebULL;
    return z ^ (z >> 31);
}

static inline void dem_rng_seed(dem_rng *r, uint64_t seed) {
    for (int i = 0; i < 4; i++) r->s[i] = dem_rng_splitmix(&seed);
}

static inline uint64_t dem_rng_next(dem_rng *r) {
    uint64_t *s = r->s;
    uint64_t x = s[1] * 5;
    uint64_t res = ((x << 7) | (x >> 57)) * 9;
    uint64_t t = s[1] << 17;
    s[2] ^= s[0];
    s[3] ^= s[1];
    s[1] ^= s[2];
    s[0] ^= s[3];
    s[2] ^= t;
    s[3] = (s[3] << 45) | (s[3] >> 19);
    return res;
}

/* Uniform in [0, 1) with 53 random bits. */
static inline double dem_rng_uniform(dem_rng *r) {
    return (double)(dem_rng_next(r) >> 11) * 0x1.0p-53;
}

#endif
