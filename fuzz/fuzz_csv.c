/* fuzz_csv.c - libFuzzer harness: any bytes as a particles CSV (scene_particles_load). */
#include "fuzz_util.h"

#include <math.h>

#include "scene.h"

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size) {
    char path[64], err[4096];
    int fd = fuzz_file(data, size, path, sizeof path);
    if (fd < 0) return 0;
    scene_particles p;
    if (scene_particles_load(path, &p, err, sizeof err) == 0) {
        /* what a load promises: a count within the limit, every disk finite and positive */
        if (p.n < 1 || p.n > SCENE_MAX_PARTICLES) __builtin_trap();
        for (int i = 0; i < p.n; i++)
            if (!(p.r[i] > 0) ||
                !isfinite(p.x[i] + p.y[i] + p.vx[i] + p.vy[i] + p.omega[i] + p.r[i]))
                __builtin_trap();
        scene_particles_free(&p);
    } else if (!err[0]) {
        __builtin_trap();
    }
    close(fd);
    return 0;
}
