/* bx_sample.c - see bx_sample.h. */
#include "bx_sample.h"

#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "dem_world_impl.h"
#include "io_state.h"

/* The configuration a sample is made of: the same grains (count, radii from the seed, the void
 * ratio aimed at) in the same box. */
static void sample_params(const bx_config *c, double v[6]) {
    v[0] = c->particles;
    v[1] = (double)c->seed;
    v[2] = c->radius_min;
    v[3] = c->radius_max;
    v[4] = c->void_ratio;
    v[5] = c->aspect;
}
static const char *const sample_names[6] = {"sample.particles",  "sample.seed",
                                            "sample.radius_min", "sample.radius_max",
                                            "sample.void_ratio", "sample.aspect"};

/* The loading a checkpoint of the shear phase must go on with. */
static void loading_params(const bx_config *c, double v[6]) {
    v[0] = c->sigma3;
    v[1] = c->strain_rate;
    v[2] = c->max_axial_strain;
    v[3] = c->servo_gain;
    v[4] = c->output_every;
    v[5] = c->static_tolerance;
}
static const char *const loading_names[6] = {
    "biaxial.sigma3",     "biaxial.strain_rate", "biaxial.max_axial_strain",
    "biaxial.servo_gain", "run.output_every",    "biaxial.static_tolerance"};

int bx_sample_save_kind(const char *path, const char *kind, const dem_world *w, const bx_config *c,
                        const bx_sample_info *info, const void *servo_v, const void *servo_h,
                        size_t servo_len, const void *shear, size_t shear_len, const void *rows,
                        size_t rows_len, const void *extra, size_t extra_len, char *err,
                        size_t errlen) {
    io_state_out *o = io_state_begin(kind);
    double v[6];
    sample_params(c, v);
    for (int k = 0; k < 6; k++) io_state_put_param(o, sample_names[k], v[k]);
    if (shear) {
        loading_params(c, v);
        for (int k = 0; k < 6; k++) io_state_put_param(o, loading_names[k], v[k]);
        io_state_put_blob(o, "BXSS", shear, shear_len);
        io_state_put_blob(o, "BXRW", rows, rows_len);
        if (extra) io_state_put_blob(o, "XTRA", extra, extra_len);
    }
    io_state_put_blob(o, "BXSI", info, sizeof *info);
    io_state_put_blob(o, "BXSV", servo_v, servo_len);
    io_state_put_blob(o, "BXSH", servo_h, servo_len);
    return io_state_commit(o, w, path, err, errlen);
}

int bx_sample_save(const char *path, const dem_world *w, const bx_config *c,
                   const bx_sample_info *info, const void *servo_v, const void *servo_h,
                   size_t servo_len, char *err, size_t errlen) {
    return bx_sample_save_kind(path, "biaxial-sample", w, c, info, servo_v, servo_h, servo_len,
                               NULL, 0, NULL, 0, NULL, 0, err, errlen);
}

int bx_sample_load_shear(const char *path, dem_world *w, const bx_config *c, bx_sample_info *info,
                         void *servo_v, void *servo_h, size_t servo_len, void *shear,
                         size_t shear_len, void **rows, size_t *rows_len, void **extra,
                         size_t *extra_len, char *err, size_t errlen) {
    io_state *s = io_state_read(path, err, errlen);
    if (!s) return -1;
    int rc = -1;
    size_t li = 0, lv = 0, lh = 0, ls = 0, lr = 0;
    const void *bi = io_state_blob(s, "BXSI", &li), *bv = io_state_blob(s, "BXSV", &lv),
               *bh = io_state_blob(s, "BXSH", &lh), *bs = io_state_blob(s, "BXSS", &ls),
               *br = io_state_blob(s, "BXRW", &lr);
    if (strcmp(io_state_kind(s), "biaxial-shear") || !bi || li != sizeof *info || !bv ||
        lv != servo_len || !bh || lh != servo_len || !bs || ls != shear_len || !br ||
        lr % sizeof(bx_row)) {
        snprintf(err, errlen,
                 "%s: not a checkpoint of a biaxial test's shearing (a state of kind '%s')", path,
                 io_state_kind(s));
        goto out;
    }
    double v[6], u[6];
    sample_params(c, v);
    loading_params(c, u);
    for (int k = 0; k < 12; k++) {
        const char *nm = k < 6 ? sample_names[k] : loading_names[k - 6];
        const double want = k < 6 ? v[k] : u[k - 6];
        double had;
        if (io_state_param(s, nm, &had) || had != want) {
            snprintf(err, errlen,
                     "%s: the checkpoint was made with %s = %.17g, this test has %.17g", path, nm,
                     had, want);
            goto out;
        }
    }
    size_t lx = 0;
    const void *bx = io_state_blob(s, "XTRA", &lx);
    void *r = malloc(lr + 1), *xr = bx ? malloc(lx + 1) : NULL;
    if (!r || (bx && !xr)) {
        free(r);
        free(xr);
        snprintf(err, errlen, "out of memory");
        goto out;
    }
    if (io_state_apply(s, w, err, errlen)) {
        free(r);
        free(xr);
        goto out;
    }
    memcpy(r, br, lr);
    if (xr) memcpy(xr, bx, lx);
    *extra = xr;
    *extra_len = lx;
    *rows = r;
    *rows_len = lr;
    memcpy(info, bi, sizeof *info);
    memcpy(servo_v, bv, servo_len);
    memcpy(servo_h, bh, servo_len);
    memcpy(shear, bs, shear_len);
    rc = 0;
out:
    io_state_free(s);
    return rc;
}

int bx_sample_load(const char *path, dem_world *w, const bx_config *c, bx_sample_info *info,
                   void *servo_v, void *servo_h, size_t servo_len, int *same, char *err,
                   size_t errlen) {
    io_state *s = io_state_read(path, err, errlen);
    if (!s) return -1;
    int rc = -1;
    size_t li = 0, lv = 0, lh = 0;
    const void *bi = io_state_blob(s, "BXSI", &li), *bv = io_state_blob(s, "BXSV", &lv),
               *bh = io_state_blob(s, "BXSH", &lh);
    if (strcmp(io_state_kind(s), "biaxial-sample") || !bi || li != sizeof *info || !bv ||
        lv != servo_len || !bh || lh != servo_len) {
        snprintf(err, errlen, "%s: not a biaxial sample (a state of kind '%s')", path,
                 io_state_kind(s));
        goto out;
    }
    double v[6];
    sample_params(c, v);
    for (int k = 0; k < 6; k++) {
        double had;
        if (io_state_param(s, sample_names[k], &had) || had != v[k]) {
            snprintf(err, errlen,
                     "%s: the sample was prepared with %s = %.17g, this test has %.17g", path,
                     sample_names[k], had, v[k]);
            goto out;
        }
    }
    memcpy(info, bi, sizeof *info);
    /* The loading may differ (environment, confining stress, and with them the time step):
     * the grains, material and walls may not. */
    static const char *const loading[] = {"environment.", "run.dt"};
    if (io_state_apply_except(s, w, loading, 2, err, errlen)) goto out;
    double gx, gy, vdw, ham, D, f;
    io_state_param(s, "environment.gx", &gx);
    io_state_param(s, "environment.gy", &gy);
    io_state_param(s, "environment.vdw", &vdw);
    io_state_param(s, "environment.hamaker", &ham);
    io_state_param(s, "environment.micro_separation", &D);
    io_state_param(s, "environment.cut_fraction", &f);
    const dem_env *e = &w->env;
    *same = gx == e->gx && gy == e->gy && vdw == e->vdw && ham == e->hamaker &&
            D == e->micro_separation && f == e->cut_fraction && info->dt == w->dt &&
            info->sigma3 == c->sigma3;
    memcpy(servo_v, bv, servo_len);
    memcpy(servo_h, bh, servo_len);
    rc = 0;
out:
    io_state_free(s);
    return rc;
}
