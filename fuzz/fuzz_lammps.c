/* fuzz_lammps.c - libFuzzer harness: any bytes as a LAMMPS data file
 * (scene_particles_load_lammps). */
#include "fuzz_util.h"

#include <math.h>

#include "scene.h"

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size) {
    char path[64], err[4096];
    int fd = fuzz_file(data, size, path, sizeof path);
    if (fd < 0) return 0;
    scene_particles p;
    if (scene_particles_load_lammps(path, &p, err, sizeof err) == 0) {
        if (p.n < 1 || p.n > SCENE_MAX_PARTICLES || !p.has_box || !(p.box[1] > p.box[0]))
            __builtin_trap();
        for (int i = 0; i < p.n; i++)
            if (!(p.r[i] > 0) || !isfinite(p.x[i] + p.y[i] + p.r[i])) __builtin_trap();
        scene_particles_free(&p);
    } else if (!err[0]) {
        __builtin_trap();
    }
    close(fd);
    return 0;
}
