/* validate_plan.c - a study's list of runs (validate.h: val_add, val_set) and the command line
 * each run is (validate_internal.h). */
#include <stdarg.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "validate_internal.h"

static int label_ok(const char *s) {
    if (!*s || strlen(s) >= sizeof ((val_run *)0)->label || !strcmp(s, ".") || !strcmp(s, ".."))
        return 0;
    for (; *s; s++)
        if (!((*s >= 'a' && *s <= 'z') || (*s >= 'A' && *s <= 'Z') || (*s >= '0' && *s <= '9') ||
              *s == '.' || *s == '_' || *s == '-'))
            return 0;
    return 1;
}

val_run *val_add(val_plan *p, const char *scene, const char *label, unsigned seed,
                 const char *var, double value) {
    if (!label_ok(label)) {
        snprintf(p->err, sizeof p->err, "run label '%s': use 1-63 of A-Z a-z 0-9 . _ -", label);
        return NULL;
    }
    for (int i = 0; i < p->n; i++)
        if (!strcmp(p->runs[i].label, label)) {
            snprintf(p->err, sizeof p->err, "run label '%s' used twice", label);
            return NULL;
        }
    if (strlen(scene) >= sizeof p->runs[0].scene || strlen(var ? var : "") >= sizeof p->runs[0].var) {
        snprintf(p->err, sizeof p->err, "run '%s': scene path or variable name too long", label);
        return NULL;
    }
    if (p->n == p->cap) {
        const int cap = p->cap ? 2 * p->cap : 16;
        val_run *r = realloc(p->runs, (size_t)cap * sizeof *r);
        if (!r) {
            snprintf(p->err, sizeof p->err, "out of memory");
            return NULL;
        }
        p->runs = r;
        p->cap = cap;
    }
    val_run *r = &p->runs[p->n++];
    memset(r, 0, sizeof *r);
    snprintf(r->scene, sizeof r->scene, "%s", scene);
    snprintf(r->label, sizeof r->label, "%s", label);
    snprintf(r->var, sizeof r->var, "%s", var ? var : "");
    r->seed = seed;
    r->value = value;
    snprintf(r->command, sizeof r->command, "run");
    return r;
}

val_run *val_add_strength(val_plan *p, const char *scene, const char *label, unsigned seed,
                          const char *var, double value) {
    val_run *r = val_add(p, scene, label, seed, var, value);
    if (r) snprintf(r->command, sizeof r->command, "strength");
    return r;
}

int val_arg(val_run *r, const char *fmt, ...) {
    if (r->n_args >= VAL_MAX_ARGS) return r->bad = 1, -1;
    va_list ap;
    va_start(ap, fmt);
    const int w = vsnprintf(r->args[r->n_args], sizeof r->args[0], fmt, ap);
    va_end(ap);
    if (w <= 0 || (size_t)w >= sizeof r->args[0]) return r->bad = 1, -1;
    r->n_args++;
    return 0;
}

int val_set(val_run *r, const char *fmt, ...) {
    if (r->n_sets >= VAL_MAX_SETS) return r->bad = 1, -1;
    va_list ap;
    va_start(ap, fmt);
    const int w = vsnprintf(r->sets[r->n_sets], sizeof r->sets[0], fmt, ap);
    va_end(ap);
    if (w < 0 || (size_t)w >= sizeof r->sets[0] || !strchr(r->sets[r->n_sets], '='))
        return r->bad = 1, -1;
    r->n_sets++;
    return 0;
}

const char *val_plan_error(const val_plan *p) { return p->err; }

void val_plan_free(val_plan *p) {
    free(p->runs);
    memset(p, 0, sizeof *p);
}

void val_run_dir(const char *dir, const val_run *r, char *buf, size_t n) {
    snprintf(buf, n, "%s/runs/%s/%s", dir, r->study, r->label);
}

void val_argv_free(char **argv) {
    if (!argv) return;
    for (char **a = argv; *a; a++) free(*a);
    free(argv);
}

/* Appends s to line, quoted for a POSIX shell when it holds anything but safe characters. */
static void put_word(char *line, size_t n, const char *s) {
    size_t l = strlen(line);
    int plain = *s != 0;
    for (const char *c = s; *c; c++)
        if (!strchr("abcdefghijklmnopqrstuvwxyzABCDEFGHIJKLMNOPQRSTUVWXYZ0123456789._-/=+,:", *c))
            plain = 0;
    if (l && l + 1 < n) line[l++] = ' ';
    if (plain) {
        snprintf(line + l, n - l, "%s", s);
        return;
    }
    if (l + 1 < n) line[l++] = '\'';
    for (; *s && l + 5 < n; s++) {
        if (*s == '\'') {
            memcpy(line + l, "'\\''", 4);
            l += 4;
        } else line[l++] = *s;
    }
    if (l + 1 < n) line[l++] = '\'';
    line[l < n ? l : n - 1] = 0;
}

char **val_run_argv(const char *exe, const char *dir, const val_run *r, char *line, size_t n) {
    char out[1200], seed[48];
    val_run_dir(dir, r, out, sizeof out);
    snprintf(seed, sizeof seed, "scene.seed=%u", r->seed);
    /* one thread per world: the runs go several at once, and a compare scene's two worlds
     * already run side by side; a strength run's tests one after another (--jobs 1), each on
     * one thread, so that a run is one core's work whatever its kind */
    const char *sim[] = {"run", r->scene, "--no-render", "--quiet", "--threads", "1",
                         "-o", out, "--set", seed};
    const char *box[] = {"strength", r->scene, "--quiet", "--threads", "1", "--jobs", "1",
                         "--no-chart", "-o", out, "--set", seed};
    const int strength = !strcmp(r->command, "strength");
    const char **fixed = strength ? box : sim;
    const int nf = strength ? (int)(sizeof box / sizeof box[0]) : (int)(sizeof sim / sizeof sim[0]);
    char **argv = calloc((size_t)(1 + nf + 2 * r->n_sets + r->n_args + 1), sizeof *argv);
    if (!argv) return NULL;
    int k = 0;
    argv[k++] = strdup(exe);
    for (int i = 0; i < nf; i++) argv[k++] = strdup(fixed[i]);
    for (int i = 0; i < r->n_sets; i++) {
        argv[k++] = strdup("--set");
        argv[k++] = strdup(r->sets[i]);
    }
    for (int i = 0; i < r->n_args; i++) argv[k++] = strdup(r->args[i]);
    line[0] = 0;
    for (int i = 0; i < k; i++) {
        if (!argv[i]) return val_argv_free(argv), NULL;
        if (i) put_word(line, n, argv[i]);
    }
    return argv;
}
