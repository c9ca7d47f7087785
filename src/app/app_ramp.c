/* app_ramp.c - see app_ramp.h. */
#include "app_ramp.h"

#include <math.h>
#include <string.h>

#include "io_atomic.h"
#include "scene_bed_compact.h"

void app_ramp_apply(const scene *env, dem_world *w) {
    if (!(env->ramp.rate > 0)) return;
    /* gravity is read by the integrator at every step; nothing else caches it */
    const double n = scene_ramp_factor(&env->ramp, dem_world_time(w));
    dem_env *e = dem_world_edit_env(w);
    e->gx = env->gravity[0] * n;
    e->gy = env->gravity[1] * n;
}

void app_ramp_sample(const scene *env, const probe_set *ps, const dem_world *w,
                     scene_ramp_state *st, const char *label, int quiet) {
    if (!(env->ramp.rate > 0) || !ps) return;
    const int k = probe_set_find(ps, env->ramp.probe), rows = probe_set_rows(ps);
    if (k < 0 || rows < 1) return;
    const double t = probe_set_times(ps)[rows - 1], y = probe_set_values(ps, k)[rows - 1];
    if (st->failed) return;
    /* the state the wall fails in, to set beside the shear box's sample (docs/gallery.md,
     * "The trench at its threshold"): measured at every sample (a sum over the grains, every
     * few thousand steps), kept at the start, the sample before the failure and the failure */
    const double e_prev = st->e_now, ew_prev = st->e_wedge_now, eb_prev = st->e_back_now;
    const int started = st->started;
    const int failed = scene_ramp_observe(&env->ramp, st, t, y);
    if (!st->started) return;
    scene_bed_cut_void_ratio(env, w, started ? st->y0 : y, &st->e_now, &st->e_wedge_now,
                             &st->e_back_now);
    if (!started)
        st->e_start = st->e_now, st->e_wedge_start = st->e_wedge_now,
        st->e_back_start = st->e_back_now;
    if (failed) {
        st->e_fail = st->e_now, st->e_wedge_fail = st->e_wedge_now;
        st->e_before = started ? e_prev : st->e_now;
        st->e_wedge_before = started ? ew_prev : st->e_wedge_now;
        st->e_back_before = started ? eb_prev : st->e_back_now;
    }
    if (failed && !quiet) {
        const double g = hypot(env->gravity[0], env->gravity[1]);
        printf("%s: the wall failed at t = %.3f s (%s dropped %.1f mm) under %.3g g = %.3g "
               "m/s^2: H = %.3f m, H_c = %.3f m at %.3g m/s^2\n",
               label, st->t_fail, env->ramp.probe, 1e3 * st->drop_fail, st->n_fail, st->n_fail * g,
               scene_ramp_height(&env->ramp, st), scene_ramp_critical_height(&env->ramp, st), g);
    }
}

int app_ramp_write(const char *dir, const scene *const *envs, const scene_ramp_state *const *st,
                   int n, char *err, size_t errlen) {
    char path[1200];
    snprintf(path, sizeof path, "%s/ramp.csv", dir);
    io_file f;
    if (io_open(&f, path, err, errlen)) return -1;
    fputs("environment,g,ramp_start,ramp_rate,ramp_hold,drop,H,failed,t_fail,n_fail,g_fail,H_c,"
          "e_start,e_before,e_fail,e_wedge_start,e_wedge_before,e_wedge_fail,e_back_start,"
          "e_back_before\n",
          f.fp);
    for (int k = 0; k < n; k++) {
        const scene *e = envs[k];
        const scene_ramp *r = &e->ramp;
        const double g = hypot(e->gravity[0], e->gravity[1]);
        fprintf(f.fp, "%s,%.6g,%.6g,%.6g,%.6g,%.6g,%.6g,%d,", e->preset, g, r->start, r->rate,
                r->hold, r->drop, scene_ramp_height(r, st[k]), st[k]->failed);
        if (st[k]->failed)
            fprintf(f.fp, "%.6g,%.6g,%.6g,%.6g,", st[k]->t_fail, st[k]->n_fail, st[k]->n_fail * g,
                    scene_ramp_critical_height(r, st[k]));
        else
            fputs(",,,,", f.fp);
        /* the state's fields are measured at the first sample and at the failure only */
        const int a = st[k]->started, b = st[k]->failed;
        const double ev[8] = {a ? st[k]->e_start : NAN,        b ? st[k]->e_before : NAN,
                              b ? st[k]->e_fail : NAN,         a ? st[k]->e_wedge_start : NAN,
                              b ? st[k]->e_wedge_before : NAN, b ? st[k]->e_wedge_fail : NAN,
                              a ? st[k]->e_back_start : NAN,   b ? st[k]->e_back_before : NAN};
        for (int j = 0; j < 8; j++)
            if (isfinite(ev[j]))
                fprintf(f.fp, "%.5f%s", ev[j], j < 7 ? "," : "\n");
            else
                fputs(j < 7 ? "," : "\n", f.fp);
    }
    return io_commit(&f, err, errlen);
}
