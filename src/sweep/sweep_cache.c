/* sweep_cache.c - see sweep_cache.h. */
#include "sweep_cache.h"

#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "io_atomic.h"

#ifndef SWEEP_CODE_ID
#define SWEEP_CODE_ID "unknown" /* built without paper.mk: only the parameters key the cache */
#endif

#define CACHE_MAGIC "# regolith sweep cache 1"

void sweep_test_result_free(sweep_test_result *r) {
    free(r->rows);
    r->rows = NULL;
    r->n_rows = 0;
}

void sweep_test_result_take(sweep_test_result *r, const bx_config *c, int rc, bx_result *res) {
    memset(r, 0, sizeof *r);
    r->ok = rc == 0;
    snprintf(r->err, sizeof r->err, "%s", rc == 0 ? "" : res->err);
    r->interrupted = rc != 0 && strstr(res->err, "interrupted") != NULL;
    r->rows = res->rows;
    r->n_rows = res->n_rows;
    res->rows = NULL;
    res->n_rows = res->cap_rows = 0;
    r->void_ratio_initial = res->void_ratio_initial;
    r->dt = res->dt;
    r->dt_crit = res->dt_crit;
    r->wall_seconds = res->wall_seconds;
    r->max_servo_error = res->max_servo_error;
    r->inertial_number = res->inertial_number;
    r->steps = res->steps;
    r->shear_steps = res->shear_steps;
    if (r->ok) bx_summarize(r->rows, r->n_rows, c->sigma3, r->void_ratio_initial, &r->sum);
}

/* --- the key ------------------------------------------------------------------------------ */

typedef struct {
    char *b;
    size_t n, len;
} sbuf;

static void put(sbuf *s, const char *name, double v) {
    int k = snprintf(s->b + (s->len < s->n ? s->len : s->n), s->len < s->n ? s->n - s->len : 0,
                     "%s %.17g\n", name, v);
    if (k > 0) s->len += (size_t)k;
}

size_t sweep_cache_key(const bx_config *c, char *text, size_t n) {
    sbuf s = {text, n, 0};
    if (n) text[0] = 0;
    int k = snprintf(text, n, "code %s\nsizes %zu %zu %zu %zu\n", SWEEP_CODE_ID, sizeof(bx_config),
                     sizeof(dem_material), sizeof(dem_env), sizeof(bx_row));
    if (k > 0) s.len = (size_t)k;
    put(&s, "particles", c->particles);
    put(&s, "radius_min", c->radius_min);
    put(&s, "radius_max", c->radius_max);
    put(&s, "void_ratio", c->void_ratio);
    put(&s, "void_ratio_tolerance", c->void_ratio_tolerance);
    put(&s, "aspect", c->aspect);
    if (!c->prepare_vdw) put(&s, "prepare_vdw", 0); /* written only when off */
    put(&s, "seed", (double)c->seed);
    put(&s, "sigma3", c->sigma3);
    put(&s, "strain_rate", c->strain_rate);
    put(&s, "max_axial_strain", c->max_axial_strain);
    put(&s, "servo_gain", c->servo_gain);
    put(&s, "static_tolerance", c->static_tolerance);
    put(&s, "wall_kn", c->wall_kn);
    put(&s, "wall_mu", c->wall_mu);
    put(&s, "density", c->mat.density);
    put(&s, "kn", c->mat.kn);
    put(&s, "ks", c->mat.ks);
    put(&s, "mu", c->mat.mu);
    put(&s, "beta", c->mat.beta);
    put(&s, "zeta_r", c->mat.zeta_r);
    put(&s, "zeta_n", c->mat.zeta_n);
    put(&s, "zeta_t", c->mat.zeta_t);
    put(&s, "zeta_roll", c->mat.zeta_roll);
    put(&s, "local_damping", c->mat.local_damping);
    put(&s, "rolling", c->mat.rolling);
    put(&s, "gx", c->env.gx);
    put(&s, "gy", c->env.gy);
    put(&s, "vdw", c->env.vdw);
    /* A and D act only with van der Waals on: without it they do not change the result. */
    put(&s, "hamaker", c->env.vdw ? c->env.hamaker : 0.0);
    put(&s, "micro_separation", c->env.vdw ? c->env.micro_separation : 0.0);
    put(&s, "cut_fraction", c->env.vdw ? c->env.cut_fraction : 0.0);
    put(&s, "dt_safety", c->dt_safety);
    put(&s, "coordination", c->coordination);
    put(&s, "unsafe", c->unsafe);
    put(&s, "overlap_limit", c->overlap_limit);
    put(&s, "output_every", c->output_every);
    put(&s, "prep_only", c->prep_only);
    /* threads and track_rotation do not change the result (tests/test_determinism.c) */
    return s.len;
}

unsigned long long sweep_hash(const char *text) {
    unsigned long long h = 1469598103934665603ULL;
    for (const unsigned char *p = (const unsigned char *)text; *p; p++) {
        h ^= *p;
        h *= 1099511628211ULL;
    }
    return h;
}

/* The key after its first line (the code line). */
static const char *params_of(const char *key) {
    const char *nl = strchr(key, '\n');
    return nl ? nl + 1 : key;
}

void sweep_cache_path(const char *dir, const char *key, char *path, size_t n) {
    snprintf(path, n, "%s/%016llx.txt", dir, sweep_hash(params_of(key)));
}

/* --- the file ----------------------------------------------------------------------------- */

int sweep_cache_write(const char *path, const char *key, const sweep_test_result *r, char *err,
                      size_t n) {
    io_file f;
    if (io_open(&f, path, err, n)) return -1;
    FILE *fp = f.fp;
    fprintf(fp, "%s\n%s", CACHE_MAGIC, key);
    fprintf(fp, "end key\n");
    if (r->ok) {
        fprintf(fp, "status ok\n");
    } else {
        char e[sizeof r->err];
        snprintf(e, sizeof e, "%s", r->err);
        for (char *c = e; *c; c++)
            if (*c == '\n') *c = ' ';
        fprintf(fp, "status failed %s\n", e);
    }
    fprintf(fp,
            "void_ratio_initial %.17g\ndt %.17g\ndt_crit %.17g\nwall_seconds "
            "%.17g\nmax_servo_error %.17g\n"
            "inertial_number %.17g\nsteps %ld\nshear_steps %ld\nrows %d\n",
            r->void_ratio_initial, r->dt, r->dt_crit, r->wall_seconds, r->max_servo_error,
            r->inertial_number, r->steps, r->shear_steps, r->n_rows);
    for (int i = 0; i < r->n_rows; i++) {
        const bx_row *w = &r->rows[i];
        fprintf(fp, "%ld %.17g %.17g %.17g %.17g %.17g %.17g %.17g %.17g %.17g %.17g %.17g %.17g\n",
                w->step, w->time, w->axial_strain, w->volumetric_strain, w->sigma1, w->sigma3, w->q,
                w->p, w->phi_mobilized_deg, w->void_ratio, w->coordination, w->sliding_fraction,
                w->kinetic_energy);
    }
    fprintf(fp, "end\n");
    return io_commit(&f, err, n);
}

int sweep_cache_read(const char *path, const char *key, const bx_config *c, int any_code,
                     sweep_test_result *r) {
    memset(r, 0, sizeof *r);
    FILE *fp = fopen(path, "r");
    if (!fp) return 0;
    int hit = 0;
    size_t klen = strlen(key);
    char *buf = malloc(klen + 64);
    char line[1024];
    if (!buf) goto done;
    if (!fgets(line, sizeof line, fp) || strncmp(line, CACHE_MAGIC, strlen(CACHE_MAGIC))) goto done;
    /* the key: its code line, then the parameters byte for byte */
    if (!fgets(line, sizeof line, fp) || strncmp(line, "code ", 5)) goto done;
    const size_t lc = (size_t)(params_of(key) - key);
    const int same_code = strlen(line) == lc && !memcmp(line, key, lc);
    if (!same_code && !any_code) goto done;
    const size_t lp = klen - lc;
    if (fread(buf, 1, lp, fp) != lp || memcmp(buf, key + lc, lp)) goto done;
    if (!fgets(line, sizeof line, fp) || strcmp(line, "end key\n")) goto done;
    r->other_code = !same_code;
    if (!fgets(line, sizeof line, fp)) goto done;
    if (!strcmp(line, "status ok\n")) {
        r->ok = 1;
    } else if (!strncmp(line, "status failed ", 14)) {
        r->ok = 0;
        snprintf(r->err, sizeof r->err, "%s", line + 14);
        size_t l = strlen(r->err);
        if (l && r->err[l - 1] == '\n') r->err[l - 1] = 0;
    } else {
        goto done;
    }
    if (fscanf(fp,
               " void_ratio_initial %lf dt %lf dt_crit %lf wall_seconds %lf max_servo_error %lf "
               "inertial_number %lf steps %ld shear_steps %ld rows %d",
               &r->void_ratio_initial, &r->dt, &r->dt_crit, &r->wall_seconds, &r->max_servo_error,
               &r->inertial_number, &r->steps, &r->shear_steps, &r->n_rows) != 9 ||
        r->n_rows < 0 || r->n_rows > 100000000)
        goto done;
    if (r->n_rows) {
        r->rows = calloc((size_t)r->n_rows, sizeof *r->rows);
        if (!r->rows) goto done;
    }
    for (int i = 0; i < r->n_rows; i++) {
        bx_row *w = &r->rows[i];
        if (fscanf(fp, "%ld %lf %lf %lf %lf %lf %lf %lf %lf %lf %lf %lf %lf", &w->step, &w->time,
                   &w->axial_strain, &w->volumetric_strain, &w->sigma1, &w->sigma3, &w->q, &w->p,
                   &w->phi_mobilized_deg, &w->void_ratio, &w->coordination, &w->sliding_fraction,
                   &w->kinetic_energy) != 13)
            goto done;
    }
    if (fscanf(fp, " %1023s", line) != 1 || strcmp(line, "end")) goto done; /* written whole */
    if (r->ok) bx_summarize(r->rows, r->n_rows, c->sigma3, r->void_ratio_initial, &r->sum);
    r->cached = 1;
    hit = 1;
done:
    free(buf);
    fclose(fp);
    if (!hit) sweep_test_result_free(r);
    return hit;
}
