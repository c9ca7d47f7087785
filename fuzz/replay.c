/* replay.c - run a harness over saved inputs without libFuzzer (make test): each argument is
 * a file or a folder of files, fed to LLVMFuzzerTestOneInput one by one. A crash or sanitizer
 * report fails the run; the input's name is printed first, so the failing one is known. */
#include "fuzz_util.h"

#include <dirent.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>

static int replay_file(const char *path) {
    FILE *f = fopen(path, "rb");
    if (!f) {
        fprintf(stderr, "replay: cannot open %s\n", path);
        return -1;
    }
    size_t cap = 1 << 16, n = 0;
    unsigned char *buf = malloc(cap);
    for (size_t got; buf && (got = fread(buf + n, 1, cap - n, f)) > 0;) {
        n += got;
        if (n == cap) {
            unsigned char *nb = realloc(buf, cap *= 2);
            if (!nb) free(buf);
            buf = nb;
        }
    }
    fclose(f);
    if (!buf) return -1;
    fprintf(stderr, "replay: %s (%zu bytes)\n", path, n);
    LLVMFuzzerTestOneInput(buf, n);
    free(buf);
    return 0;
}

#ifndef REPLAY_DEFAULT
#define REPLAY_DEFAULT "."
#endif

int main(int argc, char **argv) {
    int count = 0, bad = 0;
    char *dflt[] = {argv[0], (char *)REPLAY_DEFAULT};
    if (argc < 2) {
        argc = 2;
        argv = dflt;
    }
    for (int a = 1; a < argc; a++) {
        struct stat st;
        if (stat(argv[a], &st) != 0) {
            fprintf(stderr, "replay: no such input %s\n", argv[a]);
            return 1;
        }
        if (!S_ISDIR(st.st_mode)) {
            bad |= replay_file(argv[a]);
            count++;
            continue;
        }
        struct dirent **names;
        int k = scandir(argv[a], &names, NULL, alphasort);
        for (int i = 0; i < k; i++) {
            if (names[i]->d_name[0] != '.') {
                char path[4096];
                snprintf(path, sizeof path, "%s/%s", argv[a], names[i]->d_name);
                bad |= replay_file(path);
                count++;
            }
            free(names[i]);
        }
        if (k >= 0) free(names);
    }
    printf("replay: %d inputs, no crash\n", count);
    return bad ? 1 : 0;
}
