/* fuzz_set.c - libFuzzer harness: --set overrides. The input, split at newlines, is up to 16
 * overrides applied to a small free scene with two walls (so wall.N.key is reachable). */
#include "fuzz_util.h"

#include <stdlib.h>
#include <string.h>

#include "scene.h"

static const char base[] =
    "[scene]\ntype = free\n[particles]\nfile = p.csv\n[wall]\nfrom = 0 0\nto = 1 0\n"
    "[wall]\nfrom = 0 1\nto = 1 1\n[render]\nwidth = 200\n";

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size) {
    static scene s;
    char path[64], err[4096];
    char *buf = malloc(size + 1);
    if (!buf) return 0;
    memcpy(buf, data, size);
    buf[size] = 0;
    const char *sets[16];
    int n = 0;
    for (char *p = buf, *nl; p && n < 16; p = nl ? nl + 1 : NULL) {
        nl = strchr(p, '\n');
        if (nl) *nl = 0;
        sets[n++] = p;
    }
    int fd = fuzz_file((const uint8_t *)base, sizeof base - 1, path, sizeof path);
    if (fd >= 0) {
        if (scene_load(path, sets, n, &s, err, sizeof err) != 0 && !err[0]) __builtin_trap();
        close(fd);
    }
    free(buf);
    return 0;
}
