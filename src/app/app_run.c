/* app_run.c - `regolith run`: biaxial scenes (every confining stress, one test per core)
 * and free scenes, their outputs, progress and frames. */
#include <errno.h>
#include <math.h>
#include <omp.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "app.h"
#include "app_frames.h"
#include "app_progress.h"
#include "bx_strength.h"
#include "bx_test.h"
#include "dem_timestep.h"
#include "dem_watch.h"
#include "io_atomic.h"
#include "io_results.h"
#include "scene_build.h"
#include "snap.h"

volatile sig_atomic_t app_interrupted = 0;

void app_out_dir(const app_options *o, const scene *s, char *buf, size_t n) {
    if (o->out_dir)
        snprintf(buf, n, "%s", o->out_dir);
    else
        snprintf(buf, n, "frames/%s", s->name);
}

/* --- biaxial ---------------------------------------------------------------------------- */

typedef struct {
    app_progress *prog;
    int k;
    double expected_shear;   /* steps */
    app_frames *frames;      /* NULL: no frames */
    const scene *env;        /* the test's environment */
} bx_watch;

static int bx_watch_fn(void *user, const bx_state *st) {
    bx_watch *wt = user;
    if (app_interrupted) return 1;
    const double prep_guess = 130000.0;
    double frac;
    long steps = dem_world_steps(st->world);
    if (st->phase == BX_SHEAR) {
        double done_prep = (double)(steps - 0) - st->axial_strain / st->cfg->max_axial_strain * wt->expected_shear;
        if (done_prep < 0) done_prep = 0;
        frac = (done_prep + st->axial_strain / st->cfg->max_axial_strain * wt->expected_shear) /
               (done_prep + wt->expected_shear);
    } else {
        frac = fmin(0.3, steps / (prep_guess + wt->expected_shear));
    }
    app_progress_update(wt->prog, wt->k, bx_phase_name(st->phase), frac, st->axial_strain, steps);
    if (wt->frames && wt->k < SNAP_MAX_PANELS && app_frames_biaxial(wt->frames, wt->k, wt->env, st)) return 1;
    return 0;
}

/* The tests of a biaxial scene: every confining stress, in every environment of
 * [scene] compare (or the scene's own). Test k = environment (k / n_confining), confining
 * stress (k % n_confining). */
typedef struct {
    int n_env, n_conf, n;
    scene env[4];
} bx_plan;

static void plan_tests(const scene *s, bx_plan *p) {
    p->n_conf = s->n_confining;
    p->n_env = s->n_compare > 0 ? s->n_compare : 1;
    for (int e = 0; e < p->n_env; e++) {
        if (s->n_compare > 0)
            scene_with_preset(s, s->compare[e], &p->env[e]);
        else
            p->env[e] = *s;
    }
    p->n = p->n_env * p->n_conf;
}

static int run_biaxial(const app_options *o, const scene *s, const char *dir) {
    static bx_plan plan;
    plan_tests(s, &plan);
    const int nt = plan.n;
    bx_config *cfg = calloc((size_t)nt, sizeof *cfg);
    bx_result *res = calloc((size_t)nt, sizeof *res);
    bx_watch *watch = calloc((size_t)nt, sizeof *watch);
    bx_summary *sum = calloc((size_t)nt, sizeof *sum);
    const char **env_name = calloc((size_t)nt, sizeof *env_name);
    int *rc = calloc((size_t)nt, sizeof *rc);
    int status = 1;
    app_frames *frames = NULL;
    if (!cfg || !res || !watch || !sum || !rc || !env_name) {
        fprintf(stderr, "regolith: out of memory\n");
        goto done;
    }
    for (int t = 0; t < nt; t++) {
        const scene *se = &plan.env[t / plan.n_conf];
        scene_bx_config(se, t % plan.n_conf, o->unsafe, &cfg[t]);
        env_name[t] = se->preset;
        if (o->threads > 0) cfg[t].threads = o->threads;
    }
    {
        char err[1024];
        if (io_mkdirs(dir, err, sizeof err)) { /* before any work, not after it */
            fprintf(stderr, "regolith: %s\n", err);
            goto done;
        }
    }
    /* Refuse a bad time step before any work, with the scene named. */
    for (int t = 0; t < nt; t++) {
        double dtc, dt, fv0, kv;
        const char *bind;
        char err[512];
        if (bx_estimate(&cfg[t], &dtc, &dt, &fv0, &kv, &bind, err, sizeof err)) {
            fprintf(stderr, "regolith: %s: %s\n", s->path, err);
            goto done;
        }
        double I = cfg[t].strain_rate * (s->radius_min + s->radius_max) * sqrt(s->density / cfg[t].sigma3);
        if (I > 1e-2)
            fprintf(stderr, "regolith: warning: test %d (sigma3 = %g Pa): inertial number %.3g is above "
                    "1e-2: the loading is far too fast to be quasi-static; the summary marks it so\n",
                    t, cfg[t].sigma3, I);
        else if (I > 1e-3)
            fprintf(stderr, "regolith: warning: test %d (sigma3 = %g Pa): inertial number %.3g is above "
                    "1e-3, the quasi-static bound (docs/model.md); the summary marks it so\n",
                    t, cfg[t].sigma3, I);
        watch[t].expected_shear = cfg[t].max_axial_strain / (cfg[t].strain_rate * dt);
    }
    if (!o->no_render && app_frames_wanted(s)) {
        char err[1024];
        frames = app_frames_create(o, s, dir, nt < SNAP_MAX_PANELS ? nt : SNAP_MAX_PANELS, err, sizeof err);
        if (!frames) {
            fprintf(stderr, "regolith: %s\n", err);
            goto done;
        }
    }
    app_progress prog;
    app_progress_init(&prog, s->name, nt, s->particles, o->quiet);
    const double t0 = app_now();
    int procs = omp_get_num_procs();
    int par = nt < procs ? nt : procs;
    if (par < 1) par = 1;
    for (int t = 0; t < nt; t++) {
        watch[t].prog = &prog;
        watch[t].k = t;
        watch[t].frames = frames;
        watch[t].env = &plan.env[t / plan.n_conf];
    }
#pragma omp parallel for schedule(dynamic, 1) num_threads(par)
    for (int t = 0; t < nt; t++) {
        rc[t] = bx_run(&cfg[t], &res[t], bx_watch_fn, &watch[t], 2000);
        if (rc[t] == 0) app_progress_update(&prog, t, "done", 1.0, cfg[t].max_axial_strain, res[t].steps);
        else if (frames) app_frames_panel_failed(frames, t);
    }
    const double wall = app_now() - t0;
    app_progress_finish(&prog);
    char ferr[1024] = "";
    int frames_failed = 0;
    if (frames) {
        int ok = 1;
        for (int t = 0; t < nt; t++) ok &= rc[t] == 0;
        frames_failed = app_frames_finish(frames, ok && !app_interrupted, o->quiet, ferr, sizeof ferr);
        frames = NULL;
    }
    for (int t = 0; t < nt; t++) {
        if (rc[t]) {
            if (app_interrupted)
                fprintf(stderr, "regolith: interrupted; earlier results in %s are left as they were\n", dir);
            else
                fprintf(stderr, "regolith: %s: test %d (%s, sigma3 = %g Pa): %s\n", s->path, t, env_name[t],
                        cfg[t].sigma3, res[t].err);
            goto done;
        }
    }
    if (frames_failed) {
        fprintf(stderr, "regolith: frames: %s\n", ferr);
        goto done;
    }

    bx_envelope env[4], env_ols[4];
    int have_env[4] = {0, 0, 0, 0};
    for (int t = 0; t < nt; t++)
        bx_summarize(res[t].rows, res[t].n_rows, cfg[t].sigma3, res[t].void_ratio_initial, &sum[t]);
    for (int e = 0; e < plan.n_env; e++) {
        double ss[SCENE_MAX_CONFINING], tt[SCENE_MAX_CONFINING];
        for (int k = 0; k < plan.n_conf; k++) {
            ss[k] = sum[e * plan.n_conf + k].peak_s;
            tt[k] = sum[e * plan.n_conf + k].peak_t;
        }
        have_env[e] = plan.n_conf >= 3 && bx_mohr_coulomb(ss, tt, plan.n_conf, &env[e]) == 0 &&
                      bx_mohr_coulomb_unweighted(ss, tt, plan.n_conf, &env_ols[e]) == 0;
    }
    char err[1024], path[1200];
    snprintf(path, sizeof path, "%s/history.csv", dir);
    if (io_write_history(path, res, nt, err, sizeof err)) {
        fprintf(stderr, "regolith: %s\n", err);
        goto done;
    }
    snprintf(path, sizeof path, "%s/summary.json", dir);
    if (io_write_summary_biaxial(path, s, res, sum, env_name, nt, plan.n_env, env, env_ols, have_env, wall,
                                 err, sizeof err)) {
        fprintf(stderr, "regolith: %s\n", err);
        goto done;
    }
    if (!o->quiet) {
        printf("%s: %d biaxial test%s, %d disks, dt = %.3g s (%.2f x critical %.3g s)\n", s->name, nt,
               nt > 1 ? "s" : "", s->particles, res[0].dt, s->dt_safety, res[0].dt_crit);
        printf("  environment  sigma3(kPa)  e0      peak q(kPa)  peak phi  at strain  residual phi  max psi  steps     time\n");
        for (int t = 0; t < nt; t++)
            printf("  %-11s  %10.2f  %.4f  %11.3f  %7.2f   %8.4f   %11.2f  %7.2f  %8ld  %6.1fs\n", env_name[t],
                   sum[t].sigma3 / 1e3, sum[t].void_ratio_initial, sum[t].peak_q / 1e3, sum[t].peak_phi_deg,
                   sum[t].peak_axial_strain, sum[t].residual_phi_deg, sum[t].max_dilatancy_deg, res[t].steps,
                   res[t].wall_seconds);
        for (int e = 0; e < plan.n_env; e++)
            if (have_env[e])
                printf("  %s: Mohr-Coulomb envelope: friction angle %.2f deg, cohesion %.3f kPa (r^2 = %.4f; "
                       "unweighted: %.2f deg, %.3f kPa)\n", plan.env[e].preset, env[e].friction_angle_deg,
                       env[e].cohesion / 1e3, env[e].fit_r2, env_ols[e].friction_angle_deg, env_ols[e].cohesion / 1e3);
        printf("  wrote %s/history.csv and %s/summary.json (%.1f s)\n", dir, dir, wall);
    }
    status = 0;
done:
    if (frames) {
        char e2[256];
        app_frames_finish(frames, 0, 1, e2, sizeof e2);
    }
    if (res)
        for (int t = 0; t < nt; t++) bx_result_free(&res[t]);
    free(cfg);
    free(res);
    free(watch);
    free(sum);
    free(rc);
    free(env_name);
    return status;
}

/* --- free scenes ------------------------------------------------------------------------ */

static int run_free(const app_options *o, const scene *s, const char *dir) {
    char err[1024], path[1200];
    dem_timestep_info ti;
    dem_world *w = scene_free_world_load(s, o->unsafe, &ti, err, sizeof err);
    if (!w) {
        fprintf(stderr, "regolith: %s\n", err);
        return 1;
    }
    if (o->threads > 0) w->threads = o->threads;
    if (w->dt > ti.dt_crit) {
        /* --unsafe (or a fixed [run] dt) above the estimate: say which modes the step cannot
         * resolve before the first step (dem_watch_modes), so a blow-up or chatter that
         * follows has a named cause */
        int wall_rolling = 0;
        for (int k = 0; k < s->n_walls; k++) wall_rolling |= s->walls[k].rolling;
        dem_watch_modes_t m;
        dem_watch_modes(w, s->coordination, 0.0, wall_rolling, &m);
        char msg[1024];
        if (dem_watch_modes_message(&m, w->dt, msg, sizeof msg))
            fprintf(stderr, "regolith: warning: %s: the step is %.3g x the critical estimate; %s\n", s->path,
                    w->dt / ti.dt_crit, msg);
    }
    int status = 1;
    io_file traj = {0};
    app_frames *frames = NULL;
    if (io_mkdirs(dir, err, sizeof err)) {
        fprintf(stderr, "regolith: %s\n", err);
        goto done;
    }
    snprintf(path, sizeof path, "%s/trajectory.csv", dir);
    if (s->trajectory && io_open(&traj, path, err, sizeof err)) {
        fprintf(stderr, "regolith: %s\n", err);
        goto done;
    }
    if (!o->no_render && app_frames_wanted(s)) {
        frames = app_frames_create(o, s, dir, 1, err, sizeof err);
        if (!frames) {
            fprintf(stderr, "regolith: %s\n", err);
            goto done;
        }
    }
    if (traj.fp) fputs(io_particle_header, traj.fp);
    const long nsteps = (long)ceil(s->duration / w->dt - 1e-9);
    app_progress prog;
    app_progress_init(&prog, s->name, 1, w->n, o->quiet);
    const double t0 = app_now();
    /* The neighbour list, plan and threads before the step clock starts (LAMMPS's "Loop
     * time" leaves its set-up out the same way); the results are the same bits. */
    if (dem_world_setup(w) != DEM_OK) {
        app_progress_finish(&prog);
        fprintf(stderr, "regolith: %s: %s\n", s->path, w->err);
        goto done;
    }
    const double t_loop = app_now();
    for (long k = 0;; k++) {
        if (traj.fp && (k % s->output_every == 0 || k == nsteps)) {
            dem_world_index_ids(w);
            io_write_particles(traj.fp, w);
        }
        if (frames && app_frames_free(frames, w, nsteps)) goto done;
        if (k == nsteps) break;
        if (app_interrupted) {
            fprintf(stderr, "\nregolith: interrupted; earlier results in %s are left as they were\n", dir);
            goto done;
        }
        if (dem_world_step(w) != DEM_OK) {
            app_progress_finish(&prog);
            fprintf(stderr, "regolith: %s: %s\n", s->path, w->err);
            goto done;
        }
        if (k % 1000 == 0) app_progress_update(&prog, 0, "run", (double)k / nsteps, (double)k / nsteps, w->step);
    }
    app_progress_finish(&prog);
    const double wall = app_now() - t0;
    const double loop = app_now() - t_loop; /* the step loop, outputs included, set-up not */
    if (frames) {
        int bad = app_frames_finish(frames, 1, o->quiet, err, sizeof err);
        frames = NULL;
        if (bad) {
            fprintf(stderr, "regolith: frames: %s\n", err);
            goto done;
        }
    }
    if (traj.fp && io_commit(&traj, err, sizeof err)) {
        fprintf(stderr, "regolith: %s\n", err);
        goto done;
    }
    {
        io_file fin;
        snprintf(path, sizeof path, "%s/final_particles.csv", dir);
        if (io_open(&fin, path, err, sizeof err)) {
            fprintf(stderr, "regolith: %s\n", err);
            goto done;
        }
        fputs(io_particle_header, fin.fp);
        dem_world_index_ids(w);
        io_write_particles(fin.fp, w);
        if (io_commit(&fin, err, sizeof err)) {
            fprintf(stderr, "regolith: %s\n", err);
            goto done;
        }
    }
    snprintf(path, sizeof path, "%s/summary.json", dir);
    if (io_write_summary_free(path, s, w->n, w->dt, ti.dt_crit, w->step, wall, loop, err, sizeof err)) {
        fprintf(stderr, "regolith: %s\n", err);
        goto done;
    }
    if (!o->quiet)
        printf("%s: %d particles, %ld steps of %.3g s (critical %.3g s, %s binds), %.2f s, %.3g particle-steps/s; "
               "wrote %s/\n", s->name, w->n, w->step, w->dt, ti.dt_crit, ti.binding, wall,
               wall > 0 ? w->step * (double)w->n / wall : 0.0, dir);
    status = 0;
done:
    if (frames) {
        char e2[256];
        app_frames_finish(frames, 0, 1, e2, sizeof e2);
    }
    io_abort(&traj);
    dem_world_destroy(w);
    return status;
}

int app_run(const app_options *o, const scene *s) {
    char dir[1024];
    app_out_dir(o, s, dir, sizeof dir);
    return s->type == SCENE_BIAXIAL ? run_biaxial(o, s, dir) : run_free(o, s, dir);
}
