/* bench_core.c - the simulation core alone on a scene: particle-steps per second, neighbour
 * list statistics and a hash of the final state. It links the core library only (no OSMesa,
 * whose LLVM dominates a profile's start-up and the process's memory), so it is the program
 * to run under `perf record` or `valgrind --tool=callgrind` when tuning the step, and the
 * hash tells whether a change kept the results to the bit.
 *
 *   make build/bench/bench_core
 *   build/bench/bench_core SCENE [steps] [threads] [--set section.key=value ...]
 *
 * Not part of `make test` (no timing assertion anywhere in the suite). */
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>

#include "dem_timestep.h"
#include "dem_world.h"
#include "scene.h"
#include "scene_build.h"

static double now(void) {
    struct timespec t;
    clock_gettime(CLOCK_MONOTONIC, &t);
    return t.tv_sec + 1e-9 * t.tv_nsec;
}

static uint64_t fnv(uint64_t h, const void *p, size_t n) {
    const unsigned char *c = p;
    for (size_t k = 0; k < n; k++) h = (h ^ c[k]) * 1099511628211ull;
    return h;
}

int main(int argc, char **argv) {
    if (argc < 2) {
        fprintf(stderr,
                "usage: bench_core SCENE [steps] [threads] [--set section.key=value ...]\n");
        return 2;
    }
    const char *sets[64];
    int n_sets = 0, pos = 0;
    long steps = -1;
    int threads = 0;
    for (int i = 2; i < argc; i++) {
        if (!strcmp(argv[i], "--set") && i + 1 < argc && n_sets < 64)
            sets[n_sets++] = argv[++i];
        else if (pos == 0 && ++pos)
            steps = atol(argv[i]);
        else if (pos == 1 && ++pos)
            threads = atoi(argv[i]);
    }
    static scene s;
    char err[1024];
    if (scene_load(argv[1], sets, n_sets, &s, err, sizeof err)) {
        fprintf(stderr, "bench_core: %s\n", err);
        return 1;
    }
    scene_particles p;
    if (scene_particles_for(&s, &p, err, sizeof err)) {
        fprintf(stderr, "bench_core: %s\n", err);
        return 1;
    }
    dem_timestep_info ti;
    dem_world *w = scene_free_world(&s, &p, 0, &ti, err, sizeof err);
    scene_particles_free(&p);
    if (!w) {
        fprintf(stderr, "bench_core: %s\n", err);
        return 1;
    }
    if (threads > 0) dem_world_set_threads(w, threads);
    if (steps < 0) steps = (long)(s.duration / dem_world_dt(w) + 0.5);
    /* The set-up (neighbour list, plan, threads) outside the clock, as LAMMPS's "Loop time". */
    if (dem_world_setup(w) != DEM_OK) {
        fprintf(stderr, "bench_core: %s\n", dem_world_error(w));
        return 1;
    }
    const double t0 = now();
    for (long k = 0; k < steps; k++)
        if (dem_world_step(w) != DEM_OK) {
            fprintf(stderr, "bench_core: %s\n", dem_world_error(w));
            return 1;
        }
    const double sec = now() - t0;
    dem_world_index_ids(w);
    uint64_t h = 1469598103934665603ull;
    const dem_body *b = dem_world_bodies(w);
    const double *theta = dem_world_rotations(w);
    const int n = dem_world_count(w);
    for (int id = 0; id < n; id++) {
        const int i = dem_world_slots(w)[id];
        h = fnv(h, &b[i], sizeof b[i]);
        h = fnv(h, &theta[i], sizeof theta[i]);
    }
    printf("%s: %d disks, %ld steps, threads %d, pair loops %s: %.3f s, %.4g particle-steps/s, %ld "
           "rebuilds, "
           "%.3f entries per disk, state hash %016llx\n",
           s.name, n, steps, dem_world_threads(w), dem_world_pair_loops(w), sec,
           sec > 0 ? steps * (double)n / sec : 0.0, dem_world_rebuilds(w),
           (double)dem_world_entry_count(w) / n, (unsigned long long)h);
    dem_world_destroy(w);
    return 0;
}
