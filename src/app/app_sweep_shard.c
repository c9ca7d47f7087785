/* app_sweep_shard.c - see app_sweep_shard.h. */
#include "app_sweep_shard.h"

#include <limits.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>

int app_sweep_shard_parse(const char *arg, int *shard, int *n) {
    char *end;
    const long i = strtol(arg, &end, 10);
    if (end != arg && *end == '/') {
        char *e2;
        const long k = strtol(end + 1, &e2, 10);
        if (e2 != end + 1 && !*e2 && k >= 1 && k <= 1000000 && i >= 1 && i <= k) {
            *shard = (int)i - 1;
            *n = (int)k;
            return 0;
        }
    }
    fprintf(stderr,
            "regolith: sweep: --shard %s: expected I/N with 1 <= I <= N (the I-th of N shares)\n",
            arg);
    return -1;
}

/* s quoted for a POSIX shell: 'it'\''s' */
static void put_quoted(FILE *fp, const char *s) {
    fputc('\'', fp);
    for (; *s; s++) {
        if (*s == '\'') fputs("'\\''", fp);
        else fputc(*s, fp);
    }
    fputc('\'', fp);
}

/* path made absolute against the working folder (it need not exist yet). */
static int absolute(const char *path, char *out, size_t n) {
    if (path[0] == '/') return snprintf(out, n, "%s", path) < (int)n ? 0 : -1;
    char cwd[PATH_MAX];
    if (!getcwd(cwd, sizeof cwd)) return -1;
    while (!strncmp(path, "./", 2)) path += 2;
    return snprintf(out, n, "%s/%s", cwd, path) < (int)n ? 0 : -1;
}

int app_sweep_list(FILE *fp, const char *scene_path, const char *dir, int quick, int any_code,
                   const char *const *sets, int n_sets, int n_tests) {
    char exe[PATH_MAX], scn[PATH_MAX + 8], out[PATH_MAX + 8];
    const ssize_t len = readlink("/proc/self/exe", exe, sizeof exe - 1);
    if (len <= 0 || absolute(scene_path, scn, sizeof scn) || absolute(dir, out, sizeof out)) {
        fprintf(
            stderr,
            "regolith: sweep --list: cannot make the program's, the scene's or the folder's path "
            "absolute\n");
        return -1;
    }
    exe[len] = 0;
    for (int t = 0; t < n_tests; t++) {
        put_quoted(fp, exe);
        fputs(" sweep ", fp);
        put_quoted(fp, scn);
        fputs(" -o ", fp);
        put_quoted(fp, out);
        if (quick) fputs(" --quick", fp);
        if (any_code) fputs(" --any-code", fp);
        for (int k = 0; k < n_sets; k++) {
            fputs(" --set ", fp);
            put_quoted(fp, sets[k]);
        }
        fprintf(fp, " --shard %d/%d --quiet\n", t + 1, n_tests);
    }
    return ferror(fp) ? -1 : 0;
}
