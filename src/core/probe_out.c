/* probe_out.c - probes.csv and checks.json (see probe_out.h). */
#include "probe_out.h"

#include <cJSON.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "io_atomic.h"

/* t95: the first sample time after which every later sample in the window stays within 5 % of
 * the series' whole change (|v - v_last| <= 0.05 |v_last - v_first|): the time a front takes
 * to reach 95 % of its runout, a settlement to settle. */
static double time_to_95(const double *t, const double *v, const int *idx, int m) {
    const double span = fabs(v[idx[m - 1]] - v[idx[0]]), band = 0.05 * span;
    int k = m - 1;
    while (k > 0 && fabs(v[idx[k - 1]] - v[idx[m - 1]]) <= band) k--;
    return t[idx[k]];
}

/* t50: the first sample time at which the series has made half its whole change
 * (|v - v_first| >= 0.5 |v_last - v_first|): a half-time, set by the bulk of the motion
 * rather than by its last, chaotic creep. */
static double time_to_50(const double *t, const double *v, const int *idx, int m) {
    const double half = 0.5 * fabs(v[idx[m - 1]] - v[idx[0]]);
    int k = 0;
    while (k < m - 1 && fabs(v[idx[k]] - v[idx[0]]) < half) k++;
    return t[idx[k]];
}

/* tdecay: the first sample time after the series' peak at which it is below fraction of that
 * peak. On the kinetic energy it is the time a collapse comes to rest, set by the whole flow
 * stopping, where t95 of a front waits for its last grain. -1 when it never falls that far. */
static int time_to_decay(const double *t, const double *v, const int *idx, int m, double fraction,
                         double *out) {
    int top = 0;
    for (int k = 1; k < m; k++)
        if (v[idx[k]] > v[idx[top]]) top = k;
    const double below = fraction * v[idx[top]];
    for (int k = top + 1; k < m; k++)
        if (v[idx[k]] < below) return *out = t[idx[k]], 0;
    return -1;
}

int probe_check_stat(const scene_check *c, const double *t, const double *v, int n, double *out) {
    if (c->stat == CHECK_TDECAY) {
        int *idx = malloc((size_t)(n > 0 ? n : 1) * sizeof *idx), m = 0;
        if (!idx) return -1;
        for (int i = 0; i < n; i++)
            if (t[i] >= c->t_from && t[i] <= c->t_to && !isnan(v[i])) idx[m++] = i;
        const int rc =
            m >= 2 ? time_to_decay(t, v, idx, m, isnan(c->fraction) ? 0.02 : c->fraction, out) : -1;
        free(idx);
        return rc;
    }
    if (c->stat == CHECK_CHANGE || c->stat == CHECK_T95 || c->stat == CHECK_T50) {
        int *idx = malloc((size_t)(n > 0 ? n : 1) * sizeof *idx), m = 0;
        if (!idx) return -1;
        for (int i = 0; i < n; i++)
            if (t[i] >= c->t_from && t[i] <= c->t_to && !isnan(v[i])) idx[m++] = i;
        const int ok = m >= 2;
        if (ok)
            *out = c->stat == CHECK_CHANGE ? v[idx[m - 1]] - v[idx[0]]
                   : c->stat == CHECK_T95  ? time_to_95(t, v, idx, m)
                                           : time_to_50(t, v, idx, m);
        free(idx);
        return ok ? 0 : -1;
    }
    double acc = c->stat == CHECK_MAX ? -INFINITY : c->stat == CHECK_MIN ? INFINITY : 0.0;
    int m = 0;
    for (int i = 0; i < n; i++) {
        if (t[i] < c->t_from || t[i] > c->t_to || isnan(v[i])) continue;
        if (c->stat == CHECK_MAX) acc = fmax(acc, v[i]);
        else if (c->stat == CHECK_MIN) acc = fmin(acc, v[i]);
        else if (c->stat == CHECK_MEAN) acc += v[i];
        else acc = v[i]; /* final: the last in the window */
        m++;
    }
    if (m == 0) return -1;
    *out = c->stat == CHECK_MEAN ? acc / m : acc;
    return 0;
}

int probe_out_csv(const char *path, const probe_set *const *sets, const char *const *env, int n_env,
                  char *err, size_t errlen) {
    io_file f;
    if (io_open(&f, path, err, errlen)) return -1;
    const int np = probe_set_count(sets[0]);
    fputs("time,environment", f.fp);
    for (int k = 0; k < np; k++) fprintf(f.fp, ",%s", probe_set_name(sets[0], k));
    fputc('\n', f.fp);
    for (int e = 0; e < n_env; e++) {
        const probe_set *ps = sets[e];
        const double *t = probe_set_times(ps);
        for (int i = 0; i < probe_set_rows(ps); i++) {
            fprintf(f.fp, "%.17g,%s", t[i], env[e]);
            for (int k = 0; k < np; k++) {
                const double v = probe_set_values(ps, k)[i];
                if (isfinite(v)) fprintf(f.fp, ",%.17g", v);
                else fputc(',', f.fp);
            }
            fputc('\n', f.fp);
        }
    }
    return io_commit(&f, err, errlen);
}

/* The first environment whose name starts with prefix ("moon" finds moon and moon_no_vdw). */
static int env_index(const char *const *env, int n_env, const char *prefix) {
    for (int e = 0; e < n_env; e++)
        if (!strncmp(env[e], prefix, strlen(prefix))) return e;
    return -1;
}

/* The check's statistic in environment e; NAN when it cannot be taken. */
static double stat_in(const scene_check *c, const probe_set *ps, int e) {
    (void)e;
    const int k = probe_set_find(ps, c->probe);
    double v;
    if (k < 0 ||
        probe_check_stat(c, probe_set_times(ps), probe_set_values(ps, k), probe_set_rows(ps), &v))
        return NAN;
    return v;
}

static cJSON *num(double v) { return isfinite(v) ? cJSON_CreateNumber(v) : cJSON_CreateNull(); }

static void add_result(cJSON *arr, const scene_check *c, const char *env, double value,
                       const char *unit, int *n_failed) {
    static const char *const stat[] = {"final",  "max", "min", "mean",
                                       "change", "t95", "t50", "tdecay"};
    const int pass = isfinite(value) && fabs(value - c->expect) <= c->tolerance;
    if (!pass) (*n_failed)++;
    cJSON *o = cJSON_CreateObject();
    cJSON_AddStringToObject(o, "name", c->name[0] ? c->name : c->probe);
    cJSON_AddStringToObject(o, "probe", c->probe);
    cJSON_AddStringToObject(o, "stat", stat[c->stat]);
    if (c->stat == CHECK_TDECAY)
        cJSON_AddNumberToObject(o, "fraction", isnan(c->fraction) ? 0.02 : c->fraction);
    cJSON_AddStringToObject(o, "env", env);
    cJSON_AddItemToObject(o, "from", num(c->t_from));
    cJSON_AddItemToObject(o, "to", num(c->t_to));
    cJSON_AddItemToObject(o, "value", num(value));
    cJSON_AddItemToObject(o, "expect", num(c->expect));
    cJSON_AddItemToObject(o, "tolerance", num(c->tolerance));
    cJSON_AddStringToObject(o, "formula", c->formula);
    cJSON_AddStringToObject(o, "unit", unit);
    cJSON_AddBoolToObject(o, "pass", pass);
    cJSON_AddItemToArray(arr, o);
}

int probe_out_checks(const char *path, const scene *s, const probe_set *const *sets,
                     const char *const *env, int n_env, int *n_failed, char *err, size_t errlen) {
    *n_failed = 0;
    cJSON *root = cJSON_CreateObject();
    cJSON_AddStringToObject(root, "scene", s->name);
    cJSON *arr = cJSON_AddArrayToObject(root, "checks");
    int total = 0;
    for (int i = 0; i < s->n_checks; i++) {
        const scene_check *c = &s->checks[i];
        const int k = probe_set_find(sets[0], c->probe);
        const int timed = c->stat == CHECK_T95 || c->stat == CHECK_T50 || c->stat == CHECK_TDECAY;
        const char *unit = timed ? "s" : k >= 0 ? probe_set_unit(sets[0], k) : "";
        if (!strcmp(c->env, "ratio")) {
            const int ie = env_index(env, n_env, "earth"), im = env_index(env, n_env, "moon");
            const double v =
                ie < 0 || im < 0 ? NAN : stat_in(c, sets[im], im) / stat_in(c, sets[ie], ie);
            add_result(arr, c, "ratio", v, "", n_failed);
            total++;
        } else if (c->env[0]) {
            int e = -1;
            for (int j = 0; j < n_env; j++)
                if (!strcmp(env[j], c->env)) e = j;
            add_result(arr, c, c->env, e < 0 ? NAN : stat_in(c, sets[e], e), unit, n_failed);
            total++;
        } else {
            for (int e = 0; e < n_env; e++, total++)
                add_result(arr, c, env[e], stat_in(c, sets[e], e), unit, n_failed);
        }
    }
    cJSON_AddNumberToObject(root, "passed", total - *n_failed);
    cJSON_AddNumberToObject(root, "failed", *n_failed);
    return io_write_json(path, root, err, errlen);
}
