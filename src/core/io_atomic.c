/* io_atomic.c - see io_atomic.h. */
#include "io_atomic.h"

#include <cJSON.h>
#include <dirent.h>
#include <errno.h>
#include <signal.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <unistd.h>

int io_open(io_file *f, const char *path, char *err, size_t errlen) {
    memset(f, 0, sizeof *f);
    snprintf(f->path, sizeof f->path, "%s", path);
    /* Unique among every machine and process that may write into a shared folder at once (a
     * sweep's shards on many machines): the host's name and the process id. */
    char host[64] = "";
    if (gethostname(host, sizeof host - 1) != 0) host[0] = 0;
    host[sizeof host - 1] = 0;
    for (char *c = host; *c; c++)
        if (*c == '/') *c = '_';
    snprintf(f->tmp, sizeof f->tmp, "%s.tmp.%s.%ld", path, host, (long)getpid());
    f->fp = fopen(f->tmp, "w");
    if (!f->fp) {
        snprintf(err, errlen, "cannot write %s: %s", path, strerror(errno));
        f->tmp[0] = 0;
        return -1;
    }
    return 0;
}

int io_commit(io_file *f, char *err, size_t errlen) {
    if (!f->fp) return snprintf(err, errlen, "%s: not open", f->path), -1;
    int bad = ferror(f->fp);
    if (fflush(f->fp) != 0) bad = 1;
    if (fclose(f->fp) != 0) bad = 1;
    f->fp = NULL;
    if (bad) {
        snprintf(err, errlen, "cannot write %s: %s", f->path, strerror(errno));
        unlink(f->tmp);
        f->tmp[0] = 0;
        return -1;
    }
    if (rename(f->tmp, f->path) != 0) {
        snprintf(err, errlen, "cannot move %s into place: %s", f->path, strerror(errno));
        unlink(f->tmp);
        f->tmp[0] = 0;
        return -1;
    }
    f->tmp[0] = 0;
    return 0;
}

void io_abort(io_file *f) {
    if (f->fp) {
        fclose(f->fp);
        f->fp = NULL;
    }
    if (f->tmp[0]) unlink(f->tmp);
    f->tmp[0] = 0;
}

int io_mkdirs(const char *dir, char *err, size_t errlen) {
    char buf[1024];
    snprintf(buf, sizeof buf, "%s", dir);
    size_t n = strlen(buf);
    if (n == 0) return 0;
    for (size_t i = 1; i <= n; i++) {
        if (buf[i] != '/' && buf[i] != 0) continue;
        char c = buf[i];
        buf[i] = 0;
        if (mkdir(buf, 0777) != 0 && errno != EEXIST) {
            snprintf(err, errlen, "cannot create the output folder %s: %s", buf, strerror(errno));
            return -1;
        }
        struct stat st;
        if (stat(buf, &st) != 0 || !S_ISDIR(st.st_mode)) {
            snprintf(err, errlen,
                     "cannot create the output folder %s: a file of that name is in the way", buf);
            return -1;
        }
        buf[i] = c;
    }
    return 0;
}

int io_remove_flat_dir(const char *dir) {
    DIR *d = opendir(dir);
    if (!d) return errno == ENOENT ? 0 : -1;
    struct dirent *e;
    char path[2048];
    while ((e = readdir(d))) {
        if (!strcmp(e->d_name, ".") || !strcmp(e->d_name, "..")) continue;
        snprintf(path, sizeof path, "%s/%s", dir, e->d_name);
        unlink(path);
    }
    closedir(d);
    return rmdir(dir);
}

/* The PID after prefix at the end of name ("history.csv.tmp.123" after ".tmp."), or 0. */
static long pid_after(const char *name, const char *tag) {
    const char *t = strstr(name, tag);
    if (!t) return 0;
    t += strlen(tag);
    char *end;
    long pid = strtol(t, &end, 10);
    return end != t && *end == 0 && pid > 0 ? pid : 0;
}

/* A process with this PID exists (EPERM: it does, another user's). */
static int alive(long pid) {
    return pid == (long)getpid() || kill((pid_t)pid, 0) == 0 || errno == EPERM;
}

int io_clean_stale(const char *dir) {
    DIR *d = opendir(dir);
    if (!d) return 0;
    int killed_commit = 0;
    struct dirent *e;
    char path[2048];
    while ((e = readdir(d))) {
        long tmp = pid_after(e->d_name, ".tmp."), stage = 0, commit = 0;
        if (!strncmp(e->d_name, ".frames.new.", 12)) stage = pid_after(e->d_name, ".frames.new.");
        if (!strncmp(e->d_name, ".commit.", 8)) commit = pid_after(e->d_name, ".commit.");
        long pid = tmp ? tmp : stage ? stage : commit;
        if (!pid || alive(pid)) continue;
        snprintf(path, sizeof path, "%s/%s", dir, e->d_name);
        if (stage) io_remove_flat_dir(path);
        else unlink(path);
        killed_commit |= commit != 0;
    }
    closedir(d);
    return killed_commit;
}

int io_write_json(const char *path, struct cJSON *root, char *err, size_t errlen) {
    char *text = cJSON_Print(root);
    cJSON_Delete(root);
    if (!text) return snprintf(err, errlen, "%s: out of memory", path), -1;
    io_file f;
    if (io_open(&f, path, err, errlen)) {
        cJSON_free(text);
        return -1;
    }
    fputs(text, f.fp);
    fputc('\n', f.fp);
    cJSON_free(text);
    return io_commit(&f, err, errlen);
}
