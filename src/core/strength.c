/* strength.c - a scene's bed material measured in the shear box, fitted, cached (strength.h). */
#include "strength.h"

#include <cJSON.h>
#include <errno.h>
#include <math.h>
#include <omp.h>
#include <stdarg.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>

#include "io_atomic.h"
#include "io_hash.h"
#include "shear_box.h"

void strength_options_default(strength_options *o) {
    memset(o, 0, sizeof *o);
    o->void_tolerance = 0.01;
}

/* Ordinary least squares of tau on sigma (equal weights: a shear box's peaks at a few hundred
 * pascals scatter by a similar stress at each sigma_n, unlike the biaxial envelope's, whose
 * angle scatters). Standard errors from the residual variance s^2 = sum r^2 / (n - 2):
 * se(b) = s / sqrt(Sxx), se(a) = s sqrt(1/n + xbar^2 / Sxx); phi = atan b, se(phi) =
 * se(b) / (1 + b^2). */
int strength_fit(const double *sigma, const double *tau, int n, double *c, double *c_se,
                 double *phi_deg, double *phi_se_deg) {
    if (n < 2) return -1;
    double xm = 0, ym = 0;
    for (int i = 0; i < n; i++) xm += sigma[i], ym += tau[i];
    xm /= n;
    ym /= n;
    double sxx = 0, sxy = 0;
    for (int i = 0; i < n; i++) {
        sxx += (sigma[i] - xm) * (sigma[i] - xm);
        sxy += (sigma[i] - xm) * (tau[i] - ym);
    }
    if (!(sxx > 0)) return -1;
    const double b = sxy / sxx, a = ym - b * xm;
    double ss = 0;
    for (int i = 0; i < n; i++) ss += pow(tau[i] - a - b * sigma[i], 2);
    const double s2 = n > 2 ? ss / (n - 2) : 0.0;
    *c = a;
    *phi_deg = atan(b) * 180.0 / M_PI;
    *c_se = sqrt(s2 * (1.0 / n + xm * xm / sxx));
    *phi_se_deg = sqrt(s2 / sxx) / (1.0 + b * b) * 180.0 / M_PI;
    return 0;
}

double strength_critical_height(double c, double phi_deg, double gamma) {
    return 4.0 * c / gamma * tan((45.0 + 0.5 * phi_deg) * M_PI / 180.0);
}

/* --- the cache key ---------------------------------------------------------------------- */

typedef struct {
    uint64_t h;
} fnv;

/* s, then a 0xff byte that no text holds: "ab" + "c" and "a" + "bc" hash apart. */
static void fnv_add(fnv *f, const char *s) {
    static const unsigned char end = 0xff;
    f->h = io_hash_bytes(f->h, s, strlen(s));
    f->h = io_hash_bytes(f->h, &end, 1);
}

/* What a scene's strength depends on, as text: the resolved [environment], [material] and [bed]
 * keys (all but the cut, which the bed's measurement comes before), the seed, the step's
 * safety factor, and of the deposition's environment too. */
static void hash_scene(fnv *f, const scene *s) {
    char buf[1024];
    for (size_t k = 0; k < scene_key_count(); k++) {
        const char *sec, *key;
        if (scene_key_repeated(k) || scene_key_resolved(s, k, 0, &sec, &key, buf, sizeof buf))
            continue;
        const int want = !strcmp(sec, "environment") || !strcmp(sec, "material") ||
                         (!strcmp(sec, "bed") && strcmp(key, "remove")) ||
                         (!strcmp(sec, "scene") && !strcmp(key, "seed")) ||
                         (!strcmp(sec, "run") && !strcmp(key, "dt_safety"));
        if (!want) continue;
        fnv_add(f, sec);
        fnv_add(f, key);
        fnv_add(f, buf);
    }
}

/* --- the measurement -------------------------------------------------------------------- */

typedef struct {
    scene se, sd; /* the environment's scene; the scene its bed deposits in */
    shear_box_config cfg;
    double sigma[STRENGTH_MAX_POINTS];
    int n;
} plan;

static int valid_env(const char *e) {
    return !strcmp(e, "earth") || !strcmp(e, "moon") || !strcmp(e, "moon_no_vdw") ||
           !strcmp(e, "earth_vdw");
}

static int make_plan(const scene *s, const char *env, const double *sigma_n, int n,
                     const strength_options *o, plan *pl, char *err, size_t errlen) {
    if (!s->bed.on)
        return snprintf(err, errlen,
                        "%s: the scene has no [bed]: strength measures the material of a scene's "
                        "bed, made as the scene makes it",
                        s->path),
               -1;
    if (n != 0 && n < 3)
        return snprintf(err, errlen,
                        "%d normal stresses: a fit with a standard error needs at least 3", n),
               -1;
    if (n > STRENGTH_MAX_POINTS)
        return snprintf(err, errlen, "%d normal stresses: at most %d", n, STRENGTH_MAX_POINTS), -1;
    for (int i = 0; i < n; i++)
        if (!(sigma_n[i] > 0) || !isfinite(sigma_n[i]))
            return snprintf(err, errlen, "normal stress %g Pa: expected a stress above 0",
                            sigma_n[i]),
                   -1;
    if (env && *env && !valid_env(env))
        return snprintf(err, errlen,
                        "environment '%s': expected earth, moon, moon_no_vdw or earth_vdw", env),
               -1;
    if (env && *env)
        scene_with_preset(s, env, &pl->se);
    else
        pl->se = *s;
    const int shared = s->n_compare > 1 && s->bed.settle == SCENE_SETTLE_SHARED;
    if (shared)
        scene_with_preset(s, s->compare[0], &pl->sd);
    else
        pl->sd = pl->se;
    shear_box_config_default(s, &pl->cfg);
    if (o->quick) {
        /* near ASTM D3080's least box, 12 by 6 largest grains (it asks for at least 10 and 6),
         * and a shear 2.5 times faster (I = 5e-4, still below the quasi-static 1e-3) */
        pl->cfg.width = 0.6 * pl->cfg.width;
        pl->cfg.height = 0.5 * pl->cfg.width;
        pl->cfg.inertial = 5e-4;
        pl->cfg.max_displacement = 0.15;
    }
    if (o->inertial > 0) pl->cfg.inertial = o->inertial;
    pl->cfg.threads = o->threads;
    pl->cfg.unsafe = o->unsafe;
    pl->n = n;
    for (int i = 0; i < n; i++) pl->sigma[i] = sigma_n[i];
    return 0;
}

static void make_key(const scene *s, const plan *pl, const strength_options *o, char key[24]) {
    fnv f = {IO_HASH_BASIS};
    char buf[128];
    snprintf(buf, sizeof buf, "format %d shear_box quick %d H %.17g", STRENGTH_FORMAT, o->quick,
             o->height);
    fnv_add(&f, buf);
    /* block 0 and the protocol's rate keep the keys they had before either could be chosen */
    if (o->block > 0) {
        snprintf(buf, sizeof buf, "block %d", o->block);
        fnv_add(&f, buf);
    }
    if (o->inertial > 0) {
        snprintf(buf, sizeof buf, "inertial %.17g", o->inertial);
        fnv_add(&f, buf);
    }
    hash_scene(&f, &pl->se);
    hash_scene(&f, &pl->sd);
    fnv_add(&f, s->n_compare > 1 && s->bed.settle == SCENE_SETTLE_SHARED ? "shared" : "each");
    for (int i = 0; i < pl->n; i++) {
        snprintf(buf, sizeof buf, "%.17g", pl->sigma[i]);
        fnv_add(&f, buf);
    }
    snprintf(key, 24, "%016llx", (unsigned long long)f.h);
}

/* The scene's own bed, deposited as the scene does it, uncut. */
typedef struct {
    scene_particles p;
    double x0, x1, floor, top; /* its extent: sides, the lowest grain's bottom, the mean top */
    double void_ratio;         /* inside two largest diameters from sides, floor and top */
} bed_state;

static int bed_measure(const plan *pl, const strength_options *o, bed_state *bs, char *err,
                       size_t errlen) {
    scene *b = malloc(sizeof *b);
    if (!b) return snprintf(err, errlen, "out of memory"), -1;
    *b = pl->sd;
    for (int k = 0; k < 4; k++) b->bed.remove[k] = NAN;
    scene_particles *p = &bs->p;
    int rc = scene_bed_particles(b, o->unsafe, p, NULL, err, errlen);
    if (rc == 0) {
        bs->x0 = bs->floor = INFINITY;
        bs->x1 = -INFINITY;
        for (int i = 0; i < p->n; i++) {
            bs->x0 = fmin(bs->x0, p->x[i] - p->r[i]);
            bs->x1 = fmax(bs->x1, p->x[i] + p->r[i]);
            bs->floor = fmin(bs->floor, p->y[i] - p->r[i]);
        }
        const double dmax = 2.0 * b->bed.radius_max;
        bs->top = shear_box_top(p, bs->x0, bs->x1);
        bs->void_ratio = shear_box_void_ratio(p, bs->x0 + 2 * dmax, bs->x1 - 2 * dmax,
                                              bs->floor + 2 * dmax, bs->top - 2 * dmax);
    }
    free(b);
    return rc;
}

/* The part of the bed a block may be cut from: the whole width, or, when [bed] remove cuts
 * the bed down into the blocks' height (a trench), the wider of the parts beside the cut that
 * stand, since the field's wall is of that part (the trench ramp's loose bed read e = 0.42-0.47
 * in a block cut where the trench goes, beside the bed's far wall, and 0.32-0.35 in the two
 * beside it). */
static void block_span(const scene *s, const bed_state *bs, double h, double *xa, double *xb) {
    *xa = bs->x0, *xb = bs->x1;
    const double *rm = s->bed.remove;
    if (!isfinite(rm[0]) || !(rm[1] < bs->floor + h) || !(rm[3] > bs->floor)) return;
    const double left = fmin(rm[0], bs->x1) - bs->x0, right = bs->x1 - fmax(rm[2], bs->x0);
    if (left >= right && left > 0)
        *xb = bs->x0 + left;
    else if (right > 0)
        *xa = bs->x1 - right;
}

/* The blocks of the bed the box's sample may be cut from (L by h): nx along the bed's floor
 * between xa and xb, across it less two largest diameters a side, as many as fit when they may
 * overlap by up to half a block (rounded), spread evenly; block k (1-based) the k-th from the
 * left. All stand on the bed's floor: a block cut higher up has a cut underside, ragged by up
 * to a grain, which a cohesive block bridges on a few grains when set on the box's floor, so
 * that the lid cannot close it (measured on the trench's loose bed at D = 20 nm: a block cut
 * 31 mm up read e = 0.47 as cut and 0.61-0.73 under the lid, the block on the floor beside it
 * 0.33). 0 with *x0, *y0 (lower left), or -1 when k is past them (*count says how many). */
static int block_origin(const bed_state *bs, double xa, double xb, double L, double h,
                        double dmax, int k, double *x0, double *y0, int *count) {
    const double w = xb - xa - 4 * dmax - L, v = bs->top - bs->floor - 2 * dmax - h;
    const int nx = w >= 0 && v >= 0 ? 1 + (int)floor(w / L + 0.5) : 0;
    *count = nx;
    if (k < 1 || k > *count) return -1;
    *x0 = xa + 2 * dmax + (nx > 1 ? w * (k - 1) / (nx - 1) : 0.5 * w);
    *y0 = bs->floor;
    return 0;
}

/* The box's sample: cut from the middle of the bed's width, from its floor up (the box's floor
 * is then the bed's own, not a cut), when the bed is wider than the box by two largest
 * diameters a side and deeper by two; else deposited in the box the way the bed is. With
 * o->block the k-th block of the bed's tiling (block_origin). A bed rained from a lattice is
 * layered: its void ratio varies by +-0.04 from one centimetre of depth to the next (the
 * trench's bed: 0.305 to 0.393), so one block and the whole bed differ by about 0.01 or more
 * even when cut well (measured and reported): replicates from several places average it. */
static int box_sample(const plan *pl, const strength_options *o, const bed_state *bs,
                      shear_box_sample *smp, int *carved, strength_result *r, char *err,
                      size_t errlen) {
    const double dmax = 2.0 * pl->sd.bed.radius_max, L = pl->cfg.width, h = pl->cfg.height;
    double x0 = 0.5 * (bs->x0 + bs->x1 - L), y0 = bs->floor, xa, xb;
    block_span(&pl->se, bs, h, &xa, &xb);
    const int fits = block_origin(bs, xa, xb, L, h, dmax, o->block > 0 ? o->block : 1, &x0, &y0,
                                  &r->blocks) == 0;
    if (o->block > 0 && !fits)
        return r->input_error = 1,
               snprintf(err, errlen,
                        "block %d: the bed's standing part (%.3g m wide, %.3g m deep) holds %d "
                        "blocks of the box's sample (%.3g by %.3g m)",
                        o->block, xb - xa, bs->top - bs->floor, r->blocks, L, h),
               -1;
    if (o->block <= 0) x0 = 0.5 * (bs->x0 + bs->x1 - L), y0 = bs->floor;
    *carved = bs->x1 - bs->x0 >= L + 4 * dmax && bs->top - bs->floor >= h + 2 * dmax;
    r->block = o->block;
    r->block_x = *carved ? x0 - bs->x0 : NAN;
    r->block_y = *carved ? y0 - bs->floor : NAN;
    if (*carved) return shear_box_carve(&bs->p, x0, y0, &pl->cfg, dmax, smp, err, errlen);
    return shear_box_deposit(&pl->sd, &pl->cfg, smp, err, errlen);
}

/* --- the cache file --------------------------------------------------------------------- */

static cJSON *result_json(const strength_result *r, const shear_box_result *t) {
    cJSON *j = cJSON_CreateObject();
    cJSON_AddNumberToObject(j, "format", STRENGTH_FORMAT);
    cJSON_AddStringToObject(j, "key", r->key);
    cJSON_AddStringToObject(j, "env", r->env);
    cJSON_AddStringToObject(j, "method", r->method);
    cJSON_AddNumberToObject(j, "quick", r->quick);
    const struct {
        const char *k;
        double v;
    } f[] = {{"cohesion", r->cohesion},
             {"cohesion_se", r->cohesion_se},
             {"friction_angle", r->friction_angle},
             {"friction_angle_se", r->friction_angle_se},
             {"void_ratio", r->void_ratio},
             {"bulk_density", r->bulk_density},
             {"gamma", r->gamma},
             {"bed_void_ratio", r->bed_void_ratio},
             {"placed_void_ratio", r->placed_void_ratio},
             {"box_width", r->box_width},
             {"box_height", r->box_height},
             {"weight_stress", r->weight_stress},
             {"critical_height", r->critical_height},
             {"grains", r->grains},
             {"wall_seconds", r->wall_seconds},
             {"block", r->block},
             {"block_x", r->block_x},
             {"block_y", r->block_y},
             {"blocks", r->blocks}};
    for (size_t k = 0; k < sizeof f / sizeof f[0]; k++) cJSON_AddNumberToObject(j, f[k].k, f[k].v);
    cJSON_AddStringToObject(j, "warning", r->warning);
    cJSON_AddStringToObject(j, "sample", r->sample);
    cJSON *pts = cJSON_AddArrayToObject(j, "points");
    for (int i = 0; i < r->n; i++) {
        const strength_point *p = &r->p[i];
        cJSON *o = cJSON_CreateObject();
        cJSON_AddNumberToObject(o, "sigma_n", p->sigma_n);
        cJSON_AddNumberToObject(o, "tau_peak", p->tau_peak);
        cJSON_AddNumberToObject(o, "tau_residual", p->tau_residual);
        cJSON_AddNumberToObject(o, "void_ratio", p->void_ratio);
        cJSON_AddNumberToObject(o, "compacted_from", p->compacted_from);
        cJSON_AddNumberToObject(o, "peak_displacement", p->peak_displacement);
        cJSON_AddNumberToObject(o, "sigma_lid", p->sigma_lid);
        cJSON_AddNumberToObject(o, "inertial_number", p->inertial_number);
        cJSON_AddNumberToObject(o, "sigma_target", p->sigma_target);
        cJSON_AddNumberToObject(o, "tau_frame_peak", p->tau_frame_peak);
        if (t) {
            cJSON *c = cJSON_AddArrayToObject(o, "curve");
            for (int k = 0; k < t[i].n_rows; k++) {
                const shear_box_row *w = &t[i].rows[k];
                const double row[5] = {w->displacement, w->tau, w->sigma_plane, w->tau_frame,
                                       w->lid_y};
                cJSON_AddItemToArray(c, cJSON_CreateDoubleArray(row, 5));
            }
        }
        cJSON_AddItemToArray(pts, o);
    }
    return j;
}

static double num(const cJSON *j, const char *k) {
    const cJSON *v = cJSON_GetObjectItemCaseSensitive(j, k);
    return cJSON_IsNumber(v) ? v->valuedouble : NAN;
}

static char *slurp(const char *path) {
    FILE *fp = fopen(path, "rb");
    if (!fp) return NULL;
    fseek(fp, 0, SEEK_END);
    long n = ftell(fp);
    fseek(fp, 0, SEEK_SET);
    char *b = n >= 0 && n < (64L << 20) ? malloc((size_t)n + 1) : NULL;
    if (b && fread(b, 1, (size_t)n, fp) != (size_t)n) free(b), b = NULL;
    if (b) b[n] = 0;
    fclose(fp);
    return b;
}

/* The curves of a result (from the run or the cache entry) as CSV. */
static int write_curves(const char *path, const cJSON *j, char *err, size_t errlen) {
    io_file f;
    if (io_open(&f, path, err, errlen)) return -1;
    fprintf(f.fp, "env,sigma_target,displacement,tau,sigma_plane,tau_frame,lid_y\n");
    const char *env = cJSON_GetStringValue(cJSON_GetObjectItemCaseSensitive(j, "env"));
    const cJSON *p;
    cJSON_ArrayForEach(p, cJSON_GetObjectItemCaseSensitive(j, "points")) {
        const cJSON *row;
        cJSON_ArrayForEach(row, cJSON_GetObjectItemCaseSensitive(p, "curve")) {
            if (cJSON_GetArraySize(row) != 5) continue;
            fprintf(f.fp, "%s,%.9g", env ? env : "", num(p, "sigma_target"));
            for (int k = 0; k < 5; k++)
                fprintf(f.fp, ",%.9g", cJSON_GetArrayItem(row, k)->valuedouble);
            fputc('\n', f.fp);
        }
    }
    return io_commit(&f, err, errlen);
}

static int cache_read(const char *path, strength_result *r, const strength_options *o, char *err,
                      size_t errlen) {
    char *text = slurp(path);
    if (!text) return 1;
    cJSON *j = cJSON_Parse(text);
    free(text);
    const cJSON *pts = j ? cJSON_GetObjectItemCaseSensitive(j, "points") : NULL;
    if (!j || num(j, "format") != STRENGTH_FORMAT || !cJSON_IsArray(pts) ||
        cJSON_GetArraySize(pts) > STRENGTH_MAX_POINTS) {
        cJSON_Delete(j);
        return 1; /* unreadable or another format: measured again and rewritten */
    }
    snprintf(r->env, sizeof r->env, "%s",
             cJSON_GetStringValue(cJSON_GetObjectItemCaseSensitive(j, "env")));
    snprintf(r->method, sizeof r->method, "shear_box");
    r->cohesion = num(j, "cohesion");
    r->cohesion_se = num(j, "cohesion_se");
    r->friction_angle = num(j, "friction_angle");
    r->friction_angle_se = num(j, "friction_angle_se");
    r->void_ratio = num(j, "void_ratio");
    r->bulk_density = num(j, "bulk_density");
    r->gamma = num(j, "gamma");
    r->bed_void_ratio = num(j, "bed_void_ratio");
    r->placed_void_ratio = num(j, "placed_void_ratio");
    r->box_width = num(j, "box_width");
    r->box_height = num(j, "box_height");
    r->weight_stress = num(j, "weight_stress");
    r->critical_height = num(j, "critical_height");
    r->grains = (int)num(j, "grains");
    r->quick = (int)num(j, "quick");
    r->block = isnan(num(j, "block")) ? 0 : (int)num(j, "block");
    r->block_x = num(j, "block_x");
    r->block_y = num(j, "block_y");
    r->blocks = isnan(num(j, "blocks")) ? 0 : (int)num(j, "blocks");
    const char *wn = cJSON_GetStringValue(cJSON_GetObjectItemCaseSensitive(j, "warning"));
    snprintf(r->warning, sizeof r->warning, "%s", wn ? wn : "");
    const char *sm = cJSON_GetStringValue(cJSON_GetObjectItemCaseSensitive(j, "sample"));
    snprintf(r->sample, sizeof r->sample, "%s", sm ? sm : "");
    r->n = 0;
    const cJSON *p;
    cJSON_ArrayForEach(p, pts) {
        strength_point *q = &r->p[r->n++];
        q->sigma_n = num(p, "sigma_n");
        q->tau_peak = num(p, "tau_peak");
        q->tau_residual = num(p, "tau_residual");
        q->void_ratio = num(p, "void_ratio");
        q->compacted_from = num(p, "compacted_from");
        q->peak_displacement = num(p, "peak_displacement");
        q->sigma_lid = num(p, "sigma_lid");
        q->inertial_number = num(p, "inertial_number");
        q->sigma_target = num(p, "sigma_target");
        q->tau_frame_peak = num(p, "tau_frame_peak");
    }
    int rc = 0;
    if (o->curves_csv && write_curves(o->curves_csv, j, err, errlen)) rc = -1;
    cJSON_Delete(j);
    r->from_cache = 1;
    return rc;
}

static double now_s(void) {
    struct timespec t;
    clock_gettime(CLOCK_MONOTONIC, &t);
    return t.tv_sec + 1e-9 * t.tv_nsec;
}

static void warn(strength_result *r, const char *w) {
    size_t u = strlen(r->warning);
    snprintf(r->warning + u, sizeof r->warning - u, "%s%s", u ? "; " : "", w);
}

/* The default stresses: gamma H x 0.1, 0.4, 1, the lowest raised to 1.25 x the weight of the
 * box's upper half when that is heavier (it cannot test less). */
static void default_stresses(plan *pl, double gamma_h, double weight, strength_result *r) {
    const double f[3] = {0.1, 0.4, 1.0};
    pl->n = 3;
    for (int i = 0; i < 3; i++) pl->sigma[i] = f[i] * gamma_h;
    if (pl->sigma[0] < 1.25 * weight) {
        char w[256];
        snprintf(w, sizeof w,
                 "the lowest default stress gamma H / 10 = %.3g Pa is below the box's upper half's "
                 "weight on the plane (%.3g Pa): raised to 1.25 x that",
                 pl->sigma[0], weight);
        warn(r, w);
        pl->sigma[0] = 1.25 * weight;
        if (pl->sigma[1] < 1.5 * pl->sigma[0]) pl->sigma[1] = 0.5 * (pl->sigma[0] + pl->sigma[2]);
    }
}

__attribute__((format(printf, 2, 3))) static void progress(const strength_options *o,
                                                           const char *fmt, ...) {
    if (o->quiet) return;
    va_list ap;
    va_start(ap, fmt);
    vfprintf(stderr, fmt, ap);
    va_end(ap);
    fflush(stderr);
}

static int run_tests(const plan *pl, const strength_options *o, const shear_box_sample *smp,
                     shear_box_result *t, char *err, size_t errlen) {
    int rc = 0;
    char errs[STRENGTH_MAX_POINTS][512];
    int rcs[STRENGTH_MAX_POINTS];
    /* the tests are independent: one per core, each world on one thread */
    shear_box_config cfg = pl->cfg;
    if (cfg.threads <= 0) cfg.threads = 1;
    const int jobs = o->jobs > 0 ? o->jobs : omp_get_num_procs();
#pragma omp parallel for schedule(dynamic, 1) num_threads(jobs)
    for (int i = 0; i < pl->n; i++) {
        errs[i][0] = 0;
        const int watched = o->observe && i == o->observe_point;
        rcs[i] = shear_box_run(&pl->se, &cfg, smp, pl->sigma[i], &t[i], watched ? o->observe : NULL,
                               watched ? o->observe_user : NULL, errs[i], sizeof errs[i]);
        if (!rcs[i])
            progress(o,
                     "strength: sigma_n %.4g Pa (%.4g on the plane): tau_peak %.4g Pa (the "
                     "frame's %.4g), %.1f s\n",
                     pl->sigma[i], t[i].sigma_plane, t[i].tau_peak, t[i].tau_frame_peak,
                     t[i].wall_seconds);
    }
    for (int i = 0; i < pl->n && !rc; i++)
        if (rcs[i]) rc = -1, snprintf(err, errlen, "%s", errs[i]);
    return rc;
}

static int measure(plan *pl, const strength_options *o, strength_result *r, shear_box_result *t,
                   char *err, size_t errlen) {
    progress(o, "strength: %s: depositing the scene's bed\n", r->env);
    bed_state bs;
    memset(&bs, 0, sizeof bs);
    if (bed_measure(pl, o, &bs, err, errlen)) return -1;
    shear_box_sample smp;
    int carved = 0;
    const int rs = box_sample(pl, o, &bs, &smp, &carved, r, err, errlen);
    scene_particles_free(&bs.p);
    if (rs) return -1;
    snprintf(r->sample, sizeof r->sample, "%s",
             carved ? "cut from the bed" : "deposited in the box");
    r->bed_void_ratio = bs.void_ratio;
    r->placed_void_ratio = smp.void_ratio;
    /* a compacted bed's sample is compacted in the box to the void ratio the bed was
     * (shear_box.c, compact_in_box): the same protocol to the same target */
    pl->cfg.target_void_ratio = pl->se.bed.void_ratio > 0 ? pl->se.bed.void_ratio : 0.0;
    r->box_width = smp.width;
    r->box_height = smp.top;
    r->grains = smp.p.n;
    r->weight_stress = shear_box_weight_stress(&pl->se, &pl->cfg, &smp);
    const double g = hypot(pl->se.gravity[0], pl->se.gravity[1]);
    r->bulk_density = pl->se.density / (1.0 + bs.void_ratio);
    r->gamma = r->bulk_density * g;
    if (pl->n == 0)
        default_stresses(pl, r->gamma * (o->height > 0 ? o->height : bs.top - bs.floor),
                         r->weight_stress, r);
    for (int i = 0; i < pl->n; i++)
        if (!(pl->sigma[i] >= 1.1 * r->weight_stress)) {
            shear_box_sample_free(&smp);
            r->input_error = 1;
            return snprintf(err, errlen,
                            "normal stress %.4g Pa: the box's upper half weighs %.4g Pa on the "
                            "shear plane, so the lowest it can test is %.4g Pa (1.1 x that weight)",
                            pl->sigma[i], r->weight_stress, 1.1 * r->weight_stress),
                   -1;
        }
    progress(o, "strength: %s: box %.3g m wide, %d grains %s, e = %.3f (bed e = %.3f)\n", r->env,
             smp.width, smp.p.n, r->sample, smp.void_ratio, bs.void_ratio);
    int rc = run_tests(pl, o, &smp, t, err, errlen);
    shear_box_sample_free(&smp);
    if (rc) return -1;
    /* the sample as sheared: each test's interior after the lid has consolidated it */
    double worst = 0;
    for (int i = 0; i < pl->n; i++) worst = fmax(worst, fabs(t[i].void_ratio - bs.void_ratio));
    if (worst > o->void_tolerance) {
        char w[256];
        snprintf(w, sizeof w,
                 "the box's sample differs from the scene's bed (e = %.3f) by up to %.3f in void "
                 "ratio, more than %.3g",
                 bs.void_ratio, worst, o->void_tolerance);
        if (o->strict) {
            r->input_error = 1;
            return snprintf(err, errlen, "refused (--strict): %s", w), -1;
        }
        warn(r, w);
    }
    return 0;
}

static void fill_points(const plan *pl, const shear_box_result *t, strength_result *r) {
    double sg[STRENGTH_MAX_POINTS], tp[STRENGTH_MAX_POINTS], e = 0;
    r->n = pl->n;
    for (int i = 0; i < pl->n; i++) {
        strength_point *p = &r->p[i];
        p->sigma_n = t[i].sigma_plane;
        p->sigma_target = t[i].sigma_n;
        p->tau_frame_peak = t[i].tau_frame_peak;
        p->tau_peak = t[i].tau_peak;
        p->tau_residual = t[i].tau_residual;
        p->void_ratio = t[i].void_ratio;
        p->compacted_from = t[i].compacted_from;
        p->peak_displacement = t[i].peak_displacement;
        p->sigma_lid = t[i].sigma_lid;
        p->inertial_number = t[i].inertial;
        sg[i] = p->sigma_n;
        tp[i] = p->tau_peak;
        e += p->void_ratio / pl->n;
    }
    r->void_ratio = e;
    if (strength_fit(sg, tp, pl->n, &r->cohesion, &r->cohesion_se, &r->friction_angle,
                     &r->friction_angle_se))
        r->cohesion = r->friction_angle = NAN;
    r->critical_height = strength_critical_height(r->cohesion, r->friction_angle, r->gamma);
}

int strength_measure_opt(const scene *s, const char *env, const double *sigma_n, int n,
                         const strength_options *o, strength_result *out, char *err,
                         size_t errlen) {
    memset(out, 0, sizeof *out);
    plan *pl = calloc(1, sizeof *pl);
    if (!pl) return snprintf(err, errlen, "out of memory"), -1;
    if (make_plan(s, env, sigma_n, n, o, pl, err, errlen)) {
        out->input_error = 1;
        return free(pl), -1;
    }
    make_key(s, pl, o, out->key);
    char path[1200] = "";
    const int cached = o->cache_dir && *o->cache_dir;
    if (cached) snprintf(path, sizeof path, "%s/%s.json", o->cache_dir, out->key);
    int rc = cached ? cache_read(path, out, o, err, errlen) : 1;
    if (rc <= 0) return free(pl), rc;
    const double t0 = now_s();
    snprintf(out->env, sizeof out->env, "%s", env && *env ? env : s->preset);
    snprintf(out->method, sizeof out->method, "shear_box");
    out->quick = o->quick;
    shear_box_result t[STRENGTH_MAX_POINTS];
    memset(t, 0, sizeof t);
    rc = measure(pl, o, out, t, err, errlen);
    if (rc == 0) {
        fill_points(pl, t, out);
        out->wall_seconds = now_s() - t0;
        if (cached && io_mkdirs(o->cache_dir, err, errlen)) rc = -1;
        if (rc == 0 && cached && io_write_json(path, result_json(out, t), err, errlen)) rc = -1;
        if (rc == 0 && o->curves_csv) {
            cJSON *j = result_json(out, t);
            rc = write_curves(o->curves_csv, j, err, errlen);
            cJSON_Delete(j);
        }
    }
    for (int i = 0; i < STRENGTH_MAX_POINTS; i++) shear_box_result_free(&t[i]);
    free(pl);
    return rc;
}

int strength_measure(const scene *s, const char *env, const double *sigma_n, int n,
                     const char *cache_dir, strength_result *out, char *err, size_t errlen) {
    strength_options o;
    strength_options_default(&o);
    o.cache_dir = cache_dir;
    o.quiet = 1;
    return strength_measure_opt(s, env, sigma_n, n, &o, out, err, errlen);
}
