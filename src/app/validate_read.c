/* validate_read.c - what a run of `regolith validate` left, read back for its study's law:
 * checks.json and summary.json (cJSON), and probes.csv (time, environment, then one column
 * per probe; docs/outputs.md) on first use. */
#include <cJSON.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "validate_internal.h"

#define MAX_COLS 64
#define MAX_ENVS 8

struct val_probes {
    int n_cols;                 /* probe columns (after time and environment) */
    char names[MAX_COLS][64];
    char envs[MAX_ENVS][32];
    int n_envs;
    int n_rows, cap;
    int *env;                   /* per row */
    double *time, *val;         /* per row; val is n_rows x n_cols */
    double **got;               /* arrays handed out by val_run_probe */
    int n_got;
};

static char *slurp(const char *path) {
    FILE *f = fopen(path, "rb");
    if (!f) return NULL;
    val_buf b = {0};
    char chunk[65536];
    size_t k;
    while ((k = fread(chunk, 1, sizeof chunk, f)) > 0)
        if (val_buf_printf(&b, "%.*s", (int)k, chunk)) {
            free(b.s);
            fclose(f);
            return NULL;
        }
    fclose(f);
    return b.s ? b.s : calloc(1, 1);
}

void val_result_read(val_result *res) {
    char p[1300];
    snprintf(p, sizeof p, "%s/checks.json", res->dir);
    char *s = slurp(p);
    cJSON *c = s ? cJSON_Parse(s) : NULL;
    free(s);
    if (c) {
        res->checks = cJSON_DetachItemFromObject(c, "checks");
        cJSON_Delete(c);
    }
    snprintf(p, sizeof p, "%s/summary.json", res->dir);
    s = slurp(p);
    res->summary = s ? cJSON_Parse(s) : NULL;
    free(s);
    res->ok = res->status == 0 && res->checks != NULL;
}

cJSON *val_run_json(const val_result *r, const char *name) {
    char p[1300];
    snprintf(p, sizeof p, "%s/%s", r->dir, name);
    char *s = slurp(p);
    cJSON *j = s ? cJSON_Parse(s) : NULL;
    free(s);
    return j;
}

static void probes_free(val_probes *pr) {
    if (!pr) return;
    for (int i = 0; i < pr->n_got; i++) free(pr->got[i]);
    free(pr->got);
    free(pr->env);
    free(pr->time);
    free(pr->val);
    free(pr);
}

void val_result_free(val_result *res) {
    cJSON_Delete(res->checks);
    cJSON_Delete(res->summary);
    probes_free(res->probes);
    res->checks = res->summary = NULL;
    res->probes = NULL;
}

double val_run_check(const val_result *r, const char *name, int *pass) {
    if (pass) *pass = 0;
    const cJSON *c;
    cJSON_ArrayForEach(c, r->checks) {
        const cJSON *n = cJSON_GetObjectItem(c, "name"), *v = cJSON_GetObjectItem(c, "value");
        if (!cJSON_IsString(n) || strcmp(n->valuestring, name)) continue;
        if (pass) *pass = cJSON_IsTrue(cJSON_GetObjectItem(c, "pass"));
        return cJSON_IsNumber(v) ? v->valuedouble : NAN;
    }
    return NAN;
}

/* The header's probe columns; -1 when it is not "time,environment,...". */
static int parse_header(val_probes *pr, char *line) {
    char *save = NULL;
    int k = 0;
    for (char *t = strtok_r(line, ",", &save); t; t = strtok_r(NULL, ",", &save), k++) {
        if (k == 0 && strcmp(t, "time")) return -1;
        if (k == 1 && strcmp(t, "environment")) return -1;
        if (k >= 2) {
            if (pr->n_cols >= MAX_COLS) return -1;
            snprintf(pr->names[pr->n_cols++], sizeof pr->names[0], "%s", t);
        }
    }
    return k >= 2 ? 0 : -1;
}

static int env_index(val_probes *pr, const char *e) {
    for (int i = 0; i < pr->n_envs; i++)
        if (!strcmp(pr->envs[i], e)) return i;
    if (pr->n_envs == MAX_ENVS) return -1;
    snprintf(pr->envs[pr->n_envs], sizeof pr->envs[0], "%s", e);
    return pr->n_envs++;
}

static int add_row(val_probes *pr, char *line) {
    if (pr->n_rows == pr->cap) {
        const int cap = pr->cap ? 2 * pr->cap : 1024;
        int *e = realloc(pr->env, (size_t)cap * sizeof *e);
        if (e) pr->env = e;
        double *t = realloc(pr->time, (size_t)cap * sizeof *t);
        if (t) pr->time = t;
        double *v = realloc(pr->val, (size_t)cap * (size_t)pr->n_cols * sizeof *v);
        if (v) pr->val = v;
        if (!e || !t || !v) return -1;
        pr->cap = cap;
    }
    char *save = NULL;
    const int row = pr->n_rows;
    int k = 0;
    for (char *t = strtok_r(line, ",", &save); t; t = strtok_r(NULL, ",", &save), k++) {
        if (k == 0) pr->time[row] = strtod(t, NULL);
        else if (k == 1) {
            if ((pr->env[row] = env_index(pr, t)) < 0) return -1;
        } else if (k - 2 < pr->n_cols) {
            char *end;
            const double v = strtod(t, &end);
            pr->val[(size_t)row * pr->n_cols + (k - 2)] = end == t ? NAN : v;
        }
    }
    for (; k - 2 < pr->n_cols; k++)
        if (k >= 2) pr->val[(size_t)row * pr->n_cols + (k - 2)] = NAN;
    if (k < 2) return 0; /* an empty line */
    pr->n_rows++;
    return 0;
}

static val_probes *probes_read(const char *dir) {
    char p[1300];
    snprintf(p, sizeof p, "%s/probes.csv", dir);
    char *s = slurp(p);
    if (!s) return NULL;
    val_probes *pr = calloc(1, sizeof *pr);
    int ok = pr != NULL;
    char *save = NULL;
    int first = 1;
    for (char *line = strtok_r(s, "\r\n", &save); ok && line; line = strtok_r(NULL, "\r\n", &save)) {
        if (first) ok = parse_header(pr, line) == 0;
        else ok = add_row(pr, line) == 0;
        first = 0;
    }
    free(s);
    if (!ok || first) {
        probes_free(pr);
        return NULL;
    }
    return pr;
}

int val_run_probe(val_result *r, const char *env, const char *column, const double **t,
                  const double **v) {
    if (!r->probes) r->probes = probes_read(r->dir);
    val_probes *pr = r->probes;
    if (!pr) return -1;
    int col = -1, e = -1;
    for (int i = 0; i < pr->n_cols; i++)
        if (!strcmp(pr->names[i], column)) col = i;
    for (int i = 0; i < pr->n_envs; i++)
        if (!strcmp(pr->envs[i], env)) e = i;
    if (col < 0 || e < 0) return -1;
    int n = 0;
    for (int i = 0; i < pr->n_rows; i++) n += pr->env[i] == e;
    double **g = realloc(pr->got, (size_t)(pr->n_got + 1) * sizeof *g);
    if (!g) return -1;
    pr->got = g;
    double *a = malloc((size_t)(2 * n + 1) * sizeof *a);
    if (!a) return -1;
    pr->got[pr->n_got++] = a;
    int k = 0;
    for (int i = 0; i < pr->n_rows; i++)
        if (pr->env[i] == e) {
            a[k] = pr->time[i];
            a[n + k] = pr->val[(size_t)i * pr->n_cols + col];
            k++;
        }
    *t = a;
    *v = a + n;
    return n;
}

double val_run_probe_last(val_result *r, const char *env, const char *column) {
    const double *t, *v;
    const int n = val_run_probe(r, env, column, &t, &v);
    return n > 0 ? v[n - 1] : NAN;
}
