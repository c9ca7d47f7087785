/* study_bx.c - see study_bx.h. */
#include "study_bx.h"

#include <math.h>
#include <omp.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>

#include "dem_timestep.h"

static double now_s(void) {
    struct timespec t;
    clock_gettime(CLOCK_MONOTONIC, &t);
    return t.tv_sec + 1e-9 * t.tv_nsec;
}

void study_job_init(study_job *j, const bx_config *c) {
    memset(j, 0, sizeof *j);
    j->cfg = *c;
    j->cfg.threads = 1;          /* one world per thread: the study runs tests side by side */
    j->cfg.track_rotation = 0;   /* nothing here draws rotations */
    j->shear_dt_safety = 0.0;
    j->shear_zeta_n = -1.0;
    j->rows = 400;
}

int study_bx_prepare(study_job *j, char *err, size_t errlen) {
    double dtc, dt, fv0, kv;
    const char *bind;
    if (bx_estimate(&j->cfg, &dtc, &dt, &fv0, &kv, &bind, err, errlen)) return -1;
    double dts = j->shear_dt_safety > 0 ? j->shear_dt_safety * dtc : dt;
    if (j->shear_zeta_n > 0) dts *= sqrt(1.0 + j->shear_zeta_n * j->shear_zeta_n) - j->shear_zeta_n;
    const double shear = j->cfg.max_axial_strain / (j->cfg.strain_rate * dts);
    /* preparation: about 1e5 steps whatever the sample (measured: 75,000 at 250 disks,
     * 88,000 at 4,000) */
    j->cost = (double)j->cfg.particles * (shear + 1e5);
    long every = (long)(shear / (j->rows > 0 ? j->rows : 400));
    if (every < 1) every = 1;
    if (every > 1000000) every = 1000000;
    j->cfg.output_every = (int)every;
    return 0;
}

typedef struct {
    const study_job *job;
    study_result *res;
    volatile sig_atomic_t *stop;
    int applied;
    double t_shear;
    long step_shear;
} watch;

/* The observer: switches the shear's step (and dashpot) at the first shearing row. */
static int observe(void *user, const bx_state *s) {
    watch *x = user;
    if (x->stop && *x->stop) return 1;
    if (s->phase == BX_SHEAR && !x->applied) {
        x->applied = 1;
        x->t_shear = now_s();
        dem_world *w = s->world;
        x->step_shear = dem_world_steps(w);
        dem_material *mat = dem_world_edit_material(w);
        const study_job *j = x->job;
        int change = 0;
        if (j->shear_zeta_n >= 0.0 && j->shear_zeta_n != mat->zeta_n) {
            mat->zeta_n = j->shear_zeta_n;
            dem_world_prepare(w);
            change = 1;
        }
        if (j->shear_dt_safety > 0.0 || change) {
            dem_timestep_info ti;
            const double zeta = mat->zeta_n;
            mat->zeta_n = 0.0; /* the undamped estimate, times the dashpot factor below */
            dem_timestep_estimate(w, j->cfg.coordination, j->cfg.wall_kn, 0, &ti);
            mat->zeta_n = zeta;
            const double safety = j->shear_dt_safety > 0.0 ? j->shear_dt_safety : j->cfg.dt_safety;
            double dt = safety * ti.dt_crit;
            if (zeta > 0.0) dt *= sqrt(1.0 + zeta * zeta) - zeta;
            dem_world_set_dt(w, dt);
        }
        x->res->dt_shear = dem_world_dt(w);
    }
    return 0;
}

static void run_one(const study_job *j, study_result *r, volatile sig_atomic_t *stop) {
    memset(r, 0, sizeof *r);
    bx_result br;
    watch x = {j, r, stop, 0, 0.0, 0};
    const double t0 = now_s();
    /* observe_every far beyond any run: the observer is called at the rows only */
    const int rc = bx_run(&j->cfg, &br, observe, &x, 1L << 60);
    const double t1 = now_s();
    r->wall_seconds = t1 - t0;
    r->shear_seconds = x.applied ? t1 - x.t_shear : 0.0;
    r->dt_crit = br.dt_crit;
    r->dt_prep = br.dt;
    if (!x.applied) r->dt_shear = br.dt;
    r->inertial_number = br.inertial_number;
    r->steps = br.steps;
    r->shear_steps = br.shear_steps;
    r->void_ratio_initial = br.void_ratio_initial;
    r->particle_steps = (double)br.steps * j->cfg.particles;
    r->shear_particle_steps = (double)br.shear_steps * j->cfg.particles;
    if (rc) {
        snprintf(r->err, sizeof r->err, "%s", br.err);
        /* the steps a failed shear ran until it stopped */
        if (x.applied) {
            r->shear_steps = br.steps - x.step_shear;
            r->shear_particle_steps = (double)r->shear_steps * j->cfg.particles;
        }
        bx_result_free(&br);
        return;
    }
    r->ok = 1;
    bx_summarize(br.rows, br.n_rows, j->cfg.sigma3, br.void_ratio_initial, &r->sum);
    r->n = br.n_rows;
    r->eps = malloc((size_t)(r->n > 0 ? r->n : 1) * sizeof *r->eps);
    r->q = malloc((size_t)(r->n > 0 ? r->n : 1) * sizeof *r->q);
    if (!r->eps || !r->q) {
        r->ok = 0;
        r->n = 0;
        snprintf(r->err, sizeof r->err, "out of memory for the curve");
    } else {
        for (int i = 0; i < r->n; i++) {
            r->eps[i] = br.rows[i].axial_strain;
            r->q[i] = br.rows[i].q;
        }
    }
    bx_result_free(&br);
}

typedef struct {
    double cost;
    int k;
} order_key;

static int by_cost_desc(const void *a, const void *b) {
    const order_key *p = a, *q = b;
    if (p->cost != q->cost) return p->cost < q->cost ? 1 : -1;
    return p->k - q->k;
}

void study_bx_run(study_job *jobs, study_result *res, int n, int threads,
                  volatile sig_atomic_t *stop, study_done_fn done, void *user) {
    order_key *ord = malloc((size_t)(n > 0 ? n : 1) * sizeof *ord);
    for (int k = 0; k < n; k++) {
        memset(&res[k], 0, sizeof res[k]);
        if (ord) ord[k] = (order_key){jobs[k].cost, k};
    }
    if (ord) qsort(ord, (size_t)n, sizeof *ord, by_cost_desc);
    if (threads < 1) threads = 1;
#pragma omp parallel for schedule(dynamic, 1) num_threads(threads)
    for (int q = 0; q < n; q++) {
        const int k = ord ? ord[q].k : q;
        if (stop && *stop) {
            snprintf(res[k].err, sizeof res[k].err, "interrupted");
            continue;
        }
        run_one(&jobs[k], &res[k], stop);
        if (done) {
#pragma omp critical(study_done)
            done(user, k, &jobs[k], &res[k]);
        }
    }
    free(ord);
}

void study_result_free(study_result *r) {
    free(r->eps);
    free(r->q);
    r->eps = r->q = NULL;
    r->n = 0;
}

/* q at strain e on a curve whose strains increase (linear interpolation). */
static double interp(const double *x, const double *y, int n, double e) {
    if (n <= 0) return NAN;
    if (e <= x[0]) return y[0];
    int lo = 0, hi = n - 1;
    if (e >= x[hi]) return y[hi];
    while (hi - lo > 1) {
        const int mid = (lo + hi) / 2;
        if (x[mid] <= e) lo = mid; else hi = mid;
    }
    const double dx = x[hi] - x[lo];
    return dx > 0 ? y[lo] + (y[hi] - y[lo]) * (e - x[lo]) / dx : y[lo];
}

double study_curve_error(const double *eps, const double *q, int n, const double *eps_ref,
                         const double *q_ref, int n_ref, double q_scale) {
    if (n < 2 || n_ref < 2 || !(q_scale > 0)) return NAN;
    const double lo = fmax(eps[0], eps_ref[0]), hi = fmin(eps[n - 1], eps_ref[n_ref - 1]);
    if (!(hi > lo)) return NAN;
    const int K = 200;
    double s = 0.0;
    for (int k = 0; k < K; k++) {
        const double e = lo + (hi - lo) * (k + 0.5) / K;
        const double d = interp(eps, q, n, e) - interp(eps_ref, q_ref, n_ref, e);
        s += d * d;
    }
    return sqrt(s / K) / q_scale;
}
