/* fuzz_scene.c - libFuzzer harness: any bytes as a scene file (scene_load: the line reader,
 * inih, every key's parser, the cross-key validation). */
#include "fuzz_util.h"

#include <string.h>

#include "scene.h"

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size) {
    static scene s; /* large */
    char path[64], err[4096];
    int fd = fuzz_file(data, size, path, sizeof path);
    if (fd < 0) return 0;
    if (scene_load(path, NULL, 0, &s, err, sizeof err) != 0) {
        if (!err[0]) __builtin_trap(); /* an error names itself */
    } else if (s.n_walls < 0 || s.n_walls > SCENE_MAX_WALLS || s.output_every < 1 ||
               s.output_every > 2147483647L || s.particles < 4 || s.n_render > SCENE_MAX_RENDER ||
               s.n_sweep > SCENE_MAX_SWEEP) {
        __builtin_trap(); /* a loaded scene keeps every range the key table promises */
    }
    close(fd);
    return 0;
}
