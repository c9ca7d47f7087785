/* validate_exec.c - the runs of `regolith validate` as child processes, several at once, each
 * stamped when it ends (DIR/runs/STUDY/LABEL/validate_run.json: its command, the hash of its
 * scene file, the physics code's identity, its exit status, wall time and CPU time), so that running
 * validate again skips every run whose stamp still matches: the resumability of make paper.
 * A run's stdout and stderr go to log.txt beside its outputs. */
#include <cJSON.h>
#include <errno.h>
#include <fcntl.h>
#include <signal.h>
#include <spawn.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/resource.h>
#include <sys/wait.h>
#include <unistd.h>

#include "app.h"
#include "app_progress.h"
#include "io_atomic.h"
#include "io_hash.h"
#include "validate_internal.h"

extern char **environ;

#ifndef VALIDATE_CODE_ID
#define VALIDATE_CODE_ID "unknown"
#endif

/* FNV-1a over the scene file's bytes: a changed scene runs again. "" when unreadable (the run
 * then says why). */
static void scene_hash(const char *path, char *buf, size_t n) {
    FILE *f = fopen(path, "rb");
    buf[0] = 0;
    if (!f) return;
    uint64_t h = IO_HASH_BASIS;
    unsigned char b[4096];
    size_t k;
    while ((k = fread(b, 1, sizeof b, f)) > 0) h = io_hash_bytes(h, b, k);
    fclose(f);
    snprintf(buf, n, "%016llx", (unsigned long long)h);
}

static cJSON *read_json(const char *path) {
    FILE *f = fopen(path, "rb");
    if (!f) return NULL;
    val_buf b = {0};
    char chunk[4096];
    size_t k;
    while ((k = fread(chunk, 1, sizeof chunk, f)) > 0)
        if (val_buf_printf(&b, "%.*s", (int)k, chunk)) break;
    fclose(f);
    cJSON *j = b.s ? cJSON_Parse(b.s) : NULL;
    free(b.s);
    return j;
}

/* 1 when the stamp in rdir matches the command and the scene: the run is done (its status and
 * time into *status, *seconds). */
static int stamp_matches(const char *rdir, const char *line, const char *hash, int *status,
                         double *seconds, double *cpu) {
    char p[1300];
    snprintf(p, sizeof p, "%s/validate_run.json", rdir);
    cJSON *j = read_json(p);
    if (!j) return 0;
    const cJSON *c = cJSON_GetObjectItem(j, "command"), *h = cJSON_GetObjectItem(j, "scene_hash"),
                *code = cJSON_GetObjectItem(j, "code"), *st = cJSON_GetObjectItem(j, "status"),
                *s = cJSON_GetObjectItem(j, "seconds"), *u = cJSON_GetObjectItem(j, "cpu_seconds");
    int ok = cJSON_IsString(c) && !strcmp(c->valuestring, line) && cJSON_IsString(h) &&
             !strcmp(h->valuestring, hash) && cJSON_IsString(code) &&
             !strcmp(code->valuestring, VALIDATE_CODE_ID) && cJSON_IsNumber(st) &&
             st->valueint >= 0 && st->valueint < APP_EXIT_SIGNAL;
    if (ok) {
        *status = st->valueint;
        *seconds = cJSON_IsNumber(s) ? s->valuedouble : 0.0;
        *cpu = cJSON_IsNumber(u) ? u->valuedouble : 0.0;
        /* a run that passed must still have its results */
        snprintf(p, sizeof p, "%s/checks.json", rdir);
        if (*status == 0 && access(p, R_OK)) ok = 0;
    }
    cJSON_Delete(j);
    return ok;
}

static int stamp_write(const char *rdir, const char *line, const char *hash, int status,
                       double seconds, double cpu, char *err, size_t n) {
    cJSON *j = cJSON_CreateObject();
    if (!j) return snprintf(err, n, "out of memory"), -1;
    cJSON_AddStringToObject(j, "command", line);
    cJSON_AddStringToObject(j, "scene_hash", hash);
    cJSON_AddStringToObject(j, "code", VALIDATE_CODE_ID);
    cJSON_AddNumberToObject(j, "status", status);
    cJSON_AddNumberToObject(j, "seconds", seconds);
    cJSON_AddNumberToObject(j, "cpu_seconds", cpu);
    char p[1300];
    snprintf(p, sizeof p, "%s/validate_run.json", rdir);
    return io_write_json(p, j, err, n);
}

typedef struct {
    pid_t pid;
    int run;
    double t0;
    char line[4096], hash[32], dir[1100];
} child;

static int start(const char *exe, const char *dir, const val_run *r, child *c, char *err,
                 size_t n) {
    val_run_dir(dir, r, c->dir, sizeof c->dir);
    if (io_mkdirs(c->dir, err, n)) return -1;
    char **argv = val_run_argv(exe, dir, r, c->line, sizeof c->line);
    if (!argv) return snprintf(err, n, "out of memory"), -1;
    char log[1300];
    snprintf(log, sizeof log, "%s/log.txt", c->dir);
    posix_spawn_file_actions_t fa;
    posix_spawn_file_actions_init(&fa);
    posix_spawn_file_actions_addopen(&fa, STDOUT_FILENO, log, O_WRONLY | O_CREAT | O_TRUNC, 0644);
    posix_spawn_file_actions_adddup2(&fa, STDOUT_FILENO, STDERR_FILENO);
    posix_spawn_file_actions_addclose(&fa, STDIN_FILENO);
    c->t0 = app_now();
    /* the program being rebuilt while validate runs is replaced for a moment (not executable,
     * or busy): wait and try again for a few seconds rather than lose the runs in flight */
    int e = 0;
    for (int tries = 0; tries < 10; tries++) {
        e = posix_spawn(&c->pid, exe, &fa, NULL, argv, environ);
        if (e != EACCES && e != ETXTBSY && e != ENOENT) break;
        sleep(1);
    }
    posix_spawn_file_actions_destroy(&fa);
    val_argv_free(argv);
    if (e) return snprintf(err, n, "cannot start %s: %s", exe, strerror(e)), -1;
    return 0;
}

/* Stop the children still running (SIGTERM; they keep their earlier results) and reap them. */
static void stop_all(child *c, int n_c) {
    for (int k = 0; k < n_c; k++)
        if (c[k].pid > 0) kill(c[k].pid, SIGTERM);
    for (int k = 0; k < n_c; k++)
        if (c[k].pid > 0) {
            while (waitpid(c[k].pid, NULL, 0) < 0 && errno == EINTR) {}
            c[k].pid = 0;
        }
}

static void progress(int quiet, int done, int todo, int cached, const char *what) {
    if (quiet) return;
    fprintf(stderr, "[validate] %d/%d runs done (%d cached)%s%s\n", done, todo, cached,
            what ? ": " : "", what ? what : "");
}

int val_exec(const char *exe, const char *dir, const val_plan *all, const int *idx, int n,
             int jobs, int fresh, int quiet, val_result *res, int *cached, char *err,
             size_t errlen) {
    child *c = calloc((size_t)(jobs > 0 ? jobs : 1), sizeof *c);
    if (!c) return snprintf(err, errlen, "out of memory"), -1;
    int next = 0, running = 0, done = 0, n_cached = 0, rc = 0;
    for (;;) {
        while (running < jobs && next < n && !app_interrupted) {
            const int i = idx[next++];
            const val_run *r = &all->runs[i];
            child tmp;
            val_run_dir(dir, r, tmp.dir, sizeof tmp.dir);
            char **argv = val_run_argv(exe, dir, r, tmp.line, sizeof tmp.line);
            val_argv_free(argv);
            scene_hash(r->scene, tmp.hash, sizeof tmp.hash);
            if (!fresh && stamp_matches(tmp.dir, tmp.line, tmp.hash, &res[i].status,
                                        &res[i].seconds, &res[i].cpu_seconds)) {
                cached[i] = 1;
                n_cached++;
                done++;
                continue;
            }
            int k = 0;
            while (c[k].pid > 0) k++;
            if (start(exe, dir, r, &c[k], err, errlen)) {
                rc = -1;
                break;
            }
            snprintf(c[k].hash, sizeof c[k].hash, "%s", tmp.hash);
            c[k].run = i;
            running++;
        }
        /* a signal that came between the poll above and the wait below must not wait for the
         * runs in flight to finish (minutes): stop them now */
        if (rc || running == 0 || app_interrupted) break;
        /* wait4, not waitpid: the child's user + system time is the run's cost whatever else
         * shares the machine, where its wall time is not (docs/validate.md, "Cost") */
        int st;
        struct rusage ru;
        const pid_t p = wait4(-1, &st, 0, &ru);
        if (p < 0) {
            if (errno == EINTR && app_interrupted) break;
            if (errno == EINTR) continue;
            snprintf(err, errlen, "waiting for a run: %s", strerror(errno));
            rc = -1;
            break;
        }
        int k;
        for (k = 0; k < jobs && c[k].pid != p; k++) {}
        if (k == jobs) continue; /* not one of ours */
        c[k].pid = 0;
        running--;
        const int status = WIFEXITED(st) ? WEXITSTATUS(st)
                                         : APP_EXIT_SIGNAL + (WIFSIGNALED(st) ? WTERMSIG(st) : 0);
        const val_run *r = &all->runs[c[k].run];
        res[c[k].run].status = status;
        res[c[k].run].seconds = app_now() - c[k].t0;
        res[c[k].run].cpu_seconds = (double)ru.ru_utime.tv_sec + 1e-6 * (double)ru.ru_utime.tv_usec +
                                    (double)ru.ru_stime.tv_sec + 1e-6 * (double)ru.ru_stime.tv_usec;
        done++;
        char what[200];
        snprintf(what, sizeof what, "%s/%s %.1f s (%.1f CPU-s)%s", r->study, r->label,
                 res[c[k].run].seconds, res[c[k].run].cpu_seconds, status ? (status >= APP_EXIT_SIGNAL ? " (stopped)" : " (FAILED)") : "");
        progress(quiet, done, n, n_cached, what);
        /* an interrupted run is not stamped: it runs again next time */
        if (status < APP_EXIT_SIGNAL &&
            stamp_write(c[k].dir, c[k].line, c[k].hash, status, res[c[k].run].seconds,
                        res[c[k].run].cpu_seconds, err, errlen)) {
            rc = -1;
            break;
        }
    }
    if (app_interrupted || rc) stop_all(c, jobs);
    free(c);
    if (app_interrupted) return APP_EXIT_SIGNAL + app_interrupted;
    return rc;
}
