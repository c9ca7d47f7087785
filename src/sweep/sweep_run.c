/* sweep_run.c - see sweep_run.h. */
#include "sweep_run.h"

#include <math.h>
#include <omp.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>

#include "io_atomic.h"

static double now_s(void) {
    struct timespec t;
    clock_gettime(CLOCK_MONOTONIC, &t);
    return t.tv_sec + 1e-9 * t.tv_nsec;
}

/* Preparation (grow, compact, consolidate) takes about 1.3e5 steps whatever the sample
 * (app_run.c's estimate; measured 0.9e5 to 1.5e5). */
#define PREP_STEPS 1.3e5

double sweep_test_cost(const bx_config *c) {
    double dtc, dt, fv0, kv;
    const char *bind;
    char err[256];
    if (bx_estimate(c, &dtc, &dt, &fv0, &kv, &bind, err, sizeof err) || !(dt > 0)) dt = 1e-7;
    return c->particles * (PREP_STEPS + c->max_axial_strain / (c->strain_rate * dt));
}

typedef struct {
    const sweep_plan *pl;
    const sweep_run_options *o;
    sweep_progress prog;
    double *cost;
    double t0, last;
} run_state;

typedef struct {
    run_state *rs;
    int slot;
    double cost;
    double prep_steps, shear_steps;
} watch;

static void report(run_state *rs, int force) {
    if (!rs->o->progress) return;
    const double t = now_s();
    if (!force && t - rs->last < 0.5) return;
    rs->last = t;
    rs->prog.elapsed = t - rs->t0;
    double w = 0.0;
    for (int s = 0; s < rs->prog.n_running; s++)
        if (rs->prog.running[s] >= 0)
            w += rs->prog.running_fraction[s] * rs->cost[rs->prog.running[s]];
    sweep_progress p = rs->prog;
    p.work_done += w;
    rs->o->progress(rs->o->user, &p);
}

static int observe(void *user, const bx_state *st) {
    watch *wt = user;
    run_state *rs = wt->rs;
    const volatile sig_atomic_t *stop = rs->o->stop;
    double frac;
    const double all = wt->prep_steps + wt->shear_steps;
    if (st->phase == BX_SHEAR)
        frac =
            (wt->prep_steps + st->axial_strain / st->cfg->max_axial_strain * wt->shear_steps) / all;
    else
        frac = fmin((double)dem_world_steps(st->world), wt->prep_steps) / all;
    if (frac > 1.0) frac = 1.0;
#pragma omp critical(sweep_progress)
    {
        rs->prog.running_fraction[wt->slot] = frac;
        rs->prog.running_phase[wt->slot] = bx_phase_name(st->phase);
        report(rs, 0);
    }
    return stop && *stop;
}

int sweep_run_tests(const sweep_plan *pl, const sweep_run_options *o, sweep_test_result *res,
                    char *err, size_t n) {
    const int nt = pl->n_tests;
    memset(res, 0, (size_t)nt * sizeof *res);
    if (o->cache_dir && io_mkdirs(o->cache_dir, err, n)) return -1;
    run_state rs;
    memset(&rs, 0, sizeof rs);
    rs.pl = pl;
    rs.o = o;
    rs.prog.n_tests = nt;
    rs.cost = calloc((size_t)nt, sizeof *rs.cost);
    int *todo = calloc((size_t)nt, sizeof *todo);
    char (*keys)[SWEEP_KEY_MAX] = calloc((size_t)nt, sizeof *keys);
    if (!rs.cost || !todo || !keys) {
        free(rs.cost);
        free(todo);
        free(keys);
        return snprintf(err, n, "out of memory"), -1;
    }
    int ntodo = 0;
    for (int t = 0; t < nt; t++) {
        if (o->n_shards > 0 && t % o->n_shards != o->shard) {
            snprintf(res[t].err, sizeof res[t].err, "another shard");
            continue;
        }
        sweep_cache_key(&pl->tests[t].cfg, keys[t], sizeof keys[t]);
        if (o->cache_dir && !o->fresh) {
            char path[1200];
            sweep_cache_path(o->cache_dir, keys[t], path, sizeof path);
            if (sweep_cache_read(path, keys[t], &pl->tests[t].cfg, o->any_code, &res[t])) {
                rs.prog.n_cached++;
                rs.prog.n_other_code += res[t].other_code;
                continue;
            }
        }
        rs.cost[t] = sweep_test_cost(&pl->tests[t].cfg);
        rs.prog.work_todo += rs.cost[t];
        todo[ntodo++] = t;
    }
    /* Longest first: the two cores finish together. Insertion sort (a few hundred tests). */
    for (int i = 1; i < ntodo; i++) {
        int v = todo[i], j = i - 1;
        while (j >= 0 && rs.cost[todo[j]] < rs.cost[v]) {
            todo[j + 1] = todo[j];
            j--;
        }
        todo[j + 1] = v;
    }
    rs.prog.n_todo = ntodo;
    int par = o->threads > 0 ? o->threads : omp_get_num_procs();
    if (par > ntodo) par = ntodo;
    if (par > SWEEP_MAX_RUNNING) par = SWEEP_MAX_RUNNING;
    if (par < 1) par = 1;
    rs.prog.n_running = par;
    for (int s = 0; s < SWEEP_MAX_RUNNING; s++) rs.prog.running[s] = -1;
    rs.t0 = rs.last = now_s();
    report(&rs, 1);
    char werr[512] = "";
    int write_failed = 0;
#pragma omp parallel for schedule(dynamic, 1) num_threads(par)
    for (int i = 0; i < ntodo; i++) {
        const int t = todo[i];
        const int slot = omp_get_thread_num();
        if (o->stop && *o->stop) continue;
        const bx_config *c = &pl->tests[t].cfg;
        watch wt = {&rs, slot, rs.cost[t], PREP_STEPS, rs.cost[t] / c->particles - PREP_STEPS};
#pragma omp critical(sweep_progress)
        {
            rs.prog.running[slot] = t;
            rs.prog.running_fraction[slot] = 0.0;
            rs.prog.running_phase[slot] = "grow";
        }
        bx_result br;
        memset(&br, 0, sizeof br);
        const int rc = bx_run(c, &br, observe, &wt, 2000);
        sweep_test_result_take(&res[t], c, rc, &br);
        bx_result_free(&br);
        if (!res[t].interrupted && o->cache_dir) {
            char path[1200], e2[512];
            sweep_cache_path(o->cache_dir, keys[t], path, sizeof path);
            if (sweep_cache_write(path, keys[t], &res[t], e2, sizeof e2)) {
#pragma omp critical(sweep_progress)
                {
                    if (!write_failed) snprintf(werr, sizeof werr, "%s", e2);
                    write_failed = 1;
                }
            }
        }
#pragma omp critical(sweep_progress)
        {
            rs.prog.running[slot] = -1;
            if (!res[t].interrupted) {
                rs.prog.n_done++;
                rs.prog.n_failed += !res[t].ok;
                rs.prog.work_done += rs.cost[t];
            }
            report(&rs, 1);
        }
    }
    int rc = 0;
    if (o->stop && *o->stop) {
        snprintf(
            err, n,
            "interrupted: %d of %d tests computed this time are in the cache; run the same command "
            "again to continue",
            rs.prog.n_done, ntodo);
        rc = -1;
    } else if (write_failed) {
        snprintf(err, n, "the cache: %s", werr);
        rc = -1;
    }
    free(rs.cost);
    free(todo);
    free(keys);
    return rc;
}

/* --- points ------------------------------------------------------------------------------- */

void sweep_point_evaluate(const sweep_plan *pl, int point, const sweep_test_result *res,
                          sweep_point_result *o) {
    memset(o, 0, sizeof *o);
    const sweep_point *p = &pl->points[point];
    o->env.friction_angle_deg = o->env.cohesion = o->env.fit_r2 = NAN;
    o->softening = o->max_dilatancy_deg = o->void_ratio_reached = NAN;
    double s[SCENE_MAX_CONFINING], t[SCENE_MAX_CONFINING];
    double soft = 0.0, dil = 0.0, e = 0.0;
    for (int k = 0; k < p->n_tests; k++) {
        const sweep_test_result *r = &res[p->test[k]];
        const bx_config *c = &pl->tests[p->test[k]].cfg;
        o->wall_seconds += r->wall_seconds;
        o->n_cached += r->cached;
        if (!r->ok) {
            snprintf(o->status, sizeof o->status, "sigma3 = %g Pa: %s", c->sigma3,
                     *r->err ? r->err : "not run");
            return;
        }
        s[k] = r->sum.peak_s;
        t[k] = r->sum.peak_t;
        soft += r->sum.peak_q / r->sum.residual_q;
        dil += r->sum.max_dilatancy_deg;
        e += r->void_ratio_initial;
    }
    o->softening = soft / p->n_tests;
    o->max_dilatancy_deg = dil / p->n_tests;
    o->void_ratio_reached = e / p->n_tests;
    if (bx_mohr_coulomb(s, t, p->n_tests, &o->env)) {
        snprintf(o->status, sizeof o->status, "no Mohr-Coulomb envelope through the peaks");
        return;
    }
    o->ok = 1;
    snprintf(o->status, sizeof o->status, "ok");
}

static void csv_text(FILE *f, const char *s) {
    /* a cell: quoted when it holds a comma or a quote */
    if (!strpbrk(s, ",\"\n")) {
        fputs(s, f);
        return;
    }
    fputc('"', f);
    for (; *s; s++) {
        if (*s == '"') fputc('"', f);
        fputc(*s == '\n' ? ' ' : *s, f);
    }
    fputc('"', f);
}

static void num(FILE *f, double v) {
    if (isfinite(v)) fprintf(f, ",%.17g", v);
    else fputc(',', f);
}

int sweep_write_csv(const char *dir, const sweep_plan *pl, const sweep_test_result *res,
                    const sweep_point_result *pr, char *err, size_t n) {
    char path[1200];
    io_file f;
    snprintf(path, sizeof path, "%s/strength.csv", dir);
    if (io_open(&f, path, err, n)) return -1;
    fputs(
        "mu,beta,environment,void_ratio,friction_angle_deg,cohesion,fit_r2,softening,max_dilatancy_"
        "deg,"
        "micro_separation,gravity,vdw,factor,label,particles,confining,void_ratio_reached,status\n",
        f.fp);
    for (int i = 0; i < pl->n_points; i++) {
        const sweep_point *p = &pl->points[i];
        const sweep_point_result *r = &pr[i];
        const bx_config *c0 = &pl->tests[p->test[0]].cfg;
        /* inputs as given (15 digits: 0.8, not 0.80000000000000004); results at 17 */
        fprintf(f.fp, "%.15g,%.15g,%s,%.15g", p->mu, p->beta, sweep_env_name(p->env),
                p->void_ratio);
        num(f.fp, r->env.friction_angle_deg);
        num(f.fp, r->env.cohesion);
        num(f.fp, r->env.fit_r2);
        num(f.fp, r->softening);
        num(f.fp, r->max_dilatancy_deg);
        fprintf(f.fp, ",%.15g,%.15g,%s,%s,", p->micro_separation, sweep_env_gravity(p->env),
                sweep_env_vdw(p->env) ? "on" : "off", sweep_factor_name(p->factor));
        csv_text(f.fp, p->label);
        fprintf(f.fp, ",%d,", c0->particles);
        for (int k = 0; k < p->n_tests; k++)
            fprintf(f.fp, "%s%.15g", k ? " " : "", pl->tests[p->test[k]].cfg.sigma3);
        num(f.fp, r->void_ratio_reached);
        fputc(',', f.fp);
        csv_text(f.fp, r->status);
        fputc('\n', f.fp);
    }
    if (io_commit(&f, err, n)) return -1;
    snprintf(path, sizeof path, "%s/tests.csv", dir);
    if (io_open(&f, path, err, n)) return -1;
    fputs("point,mu,beta,environment,void_ratio,micro_separation,sigma3,peak_q,peak_axial_strain,"
          "peak_phi_deg,"
          "peak_s,peak_t,residual_q,residual_phi_deg,softening,max_dilatancy_deg,void_ratio_"
          "initial,max_servo_error,"
          "inertial_number,steps,wall_seconds,cached,status\n",
          f.fp);
    for (int i = 0; i < pl->n_points; i++) {
        const sweep_point *p = &pl->points[i];
        for (int k = 0; k < p->n_tests; k++) {
            const sweep_test_result *r = &res[p->test[k]];
            const bx_summary *s = &r->sum;
            fprintf(f.fp, "%d,%.15g,%.15g,%s,%.15g,%.15g,%.15g", i, p->mu, p->beta,
                    sweep_env_name(p->env), p->void_ratio, p->micro_separation,
                    pl->tests[p->test[k]].cfg.sigma3);
            if (r->ok) {
                fprintf(f.fp, ",%.17g,%.17g,%.17g,%.17g,%.17g,%.17g,%.17g,%.17g,%.17g", s->peak_q,
                        s->peak_axial_strain, s->peak_phi_deg, s->peak_s, s->peak_t, s->residual_q,
                        s->residual_phi_deg, s->peak_q / s->residual_q, s->max_dilatancy_deg);
            } else {
                fputs(",,,,,,,,,", f.fp);
            }
            fprintf(f.fp, ",%.17g,%.17g,%.17g,%ld,%.17g,%d,", r->void_ratio_initial,
                    r->max_servo_error, r->inertial_number, r->steps, r->wall_seconds, r->cached);
            csv_text(f.fp, r->ok ? "ok" : *r->err ? r->err : "not run");
            fputc('\n', f.fp);
        }
    }
    return io_commit(&f, err, n);
}
