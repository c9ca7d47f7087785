/* app_run.c - `regolith run`: biaxial scenes (every confining stress, one test per core)
 * and free scenes, their outputs, progress and frames. */
#include <errno.h>
#include <math.h>
#include <omp.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "app.h"
#include "app_checkpoint.h"
#include "app_estimate.h"
#include "app_frames.h"
#include "app_movie.h"
#include "app_progress.h"
#include "app_ramp.h"
#include "app_vtk.h"
#include "bx_check.h"
#include "bx_strength.h"
#include "bx_test.h"
#include "dem_timestep.h"
#include "dem_watch.h"
#include "io_atomic.h"
#include "io_results.h"
#include "probe.h"
#include "probe_out.h"
#include "scene_bed.h"
#include "io_vtk.h"
#include "scene_build.h"
#include "snap.h"

volatile sig_atomic_t app_interrupted = 0;

void app_out_dir(const app_options *o, const scene *s, char *buf, size_t n) {
    if (o->out_dir)
        snprintf(buf, n, "%s", o->out_dir);
    else
        snprintf(buf, n, "frames/%s", s->name);
}

/* After the frames: poster.png always, movie.mp4 when asked (--movie or [render] movie = mp4).
 * A movie that cannot be made for want of ffmpeg is skipped with a message; the run still
 * succeeds. 0 or -1 (an error already printed). */
static int movie_and_poster(const app_options *o, const app_frames_info *fi, const probe_set *ps,
                            const char *dir) {
    char err[1400];
    if (fi->frames <= 0) return 0;
    char stage[1100]; /* the frames are still staged: they move into dir last (app_frames_commit) */
    app_frames_stage_dir(dir, stage, sizeof stage);
    const long k = app_poster_frame(ps, fi->poster, fi->interval, fi->frames);
    if (app_poster_write(stage, dir, k, err, sizeof err)) {
        fprintf(stderr, "regolith: %s\n", err);
        return -1;
    }
    if (!o->quiet) printf("  poster: %s/poster.png (frame %ld)\n", dir, k);
    if (!o->movie && !fi->movie) return 0;
    const int rc = app_movie_write(stage, dir, fi->fps, err, sizeof err);
    if (rc < 0) {
        fprintf(stderr, "regolith: %s\n", err);
        return -1;
    }
    if (rc > 0) fprintf(stderr, "regolith: %s\n", err);
    else if (!o->quiet)
        printf("  movie: %s/movie.mp4 (%ld frames at %d fps)\n", dir, fi->frames, fi->fps);
    return 0;
}

/* probes.csv and checks.json of a free scene's probes (one set per environment), and each
 * check's verdict. 0 or -1 (printed). */
static int write_probes(const app_options *o, const scene *s, const probe_set *const *sets,
                        const char *const *env, int n_env, const char *dir) {
    char err[1400], path[1200];
    snprintf(path, sizeof path, "%s/probes.csv", dir);
    if (probe_out_csv(path, sets, env, n_env, err, sizeof err)) {
        fprintf(stderr, "regolith: %s\n", err);
        return -1;
    }
    if (s->n_checks == 0) return 0;
    int failed = 0;
    snprintf(path, sizeof path, "%s/checks.json", dir);
    if (probe_out_checks(path, s, sets, env, n_env, &failed, err, sizeof err)) {
        fprintf(stderr, "regolith: %s\n", err);
        return -1;
    }
    if (!o->quiet)
        printf("  checks: %d of %d pass (%s)\n",
               s->n_checks - failed < 0 ? 0 : s->n_checks - failed, s->n_checks, path);
    return 0;
}

/* --- biaxial ---------------------------------------------------------------------------- */

typedef struct {
    app_progress *prog;
    int k;
    double expected_shear;   /* steps */
    app_frames *frames;      /* NULL: no frames */
    const scene *env;        /* the test's environment */
    io_vtk *vtk;             /* [output] vtk = on: the test's ParaView series */
    long vtk_every;
    char sample[1200];       /* where its consolidated sample is saved (bx_sample.h) */
    char ckpt[1200];         /* its checkpoint while shearing */
    bx_files files;
} bx_watch;

static int bx_watch_fn(void *user, const bx_state *st) {
    bx_watch *wt = user;
    const double prep_guess = 130000.0;
    double frac;
    long steps = dem_world_steps(st->world);
    if (st->phase == BX_SHEAR) {
        double done_prep =
            (double)(steps - 0) - st->axial_strain / st->cfg->max_axial_strain * wt->expected_shear;
        if (done_prep < 0) done_prep = 0;
        frac = (done_prep + st->axial_strain / st->cfg->max_axial_strain * wt->expected_shear) /
               (done_prep + wt->expected_shear);
    } else {
        frac = fmin(0.3, steps / (prep_guess + wt->expected_shear));
    }
    app_progress_update(wt->prog, wt->k, bx_phase_name(st->phase), frac, st->axial_strain, steps);
    if (wt->frames && wt->k < SNAP_MAX_PANELS && app_frames_biaxial(wt->frames, wt->k, wt->env, st))
        return 1;
    if (wt->vtk && (st->new_row ? st->axial_strain >= st->cfg->max_axial_strain
                                : steps % wt->vtk_every == 0)) {
        char err[1024];
        if (io_vtk_write(wt->vtk, st->world, err, sizeof err))
            return fprintf(stderr, "regolith: %s\n", err), 1;
    }
    /* Last: a checkpoint taken on this stop then holds this step's outputs. */
    return app_interrupted ? 1 : 0;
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

/* A biaxial scene's run: its plan and, per test, the configuration, result, watcher, summary
 * and status (heap arrays of plan.n). */
typedef struct {
    bx_plan plan;
    bx_config *cfg;
    bx_result *res;
    bx_watch *watch;
    bx_summary *sum;
    const char **env_name;
    int *rc;
    app_frames *frames;
} biaxial_run;

static void biaxial_run_free(biaxial_run *r) {
    if (r->frames) {
        char e2[256];
        app_frames_finish(r->frames, 0, 1, e2, sizeof e2);
    }
    if (r->res)
        for (int t = 0; t < r->plan.n; t++) bx_result_free(&r->res[t]);
    if (r->watch)
        for (int t = 0; t < r->plan.n; t++) io_vtk_close(r->watch[t].vtk);
    free(r->cfg);
    free(r->res);
    free(r->watch);
    free(r->sum);
    free(r->rc);
    free(r->env_name);
    free(r);
}

/* The plan and every test's configuration; NULL when out of memory. */
static biaxial_run *biaxial_run_create(const app_options *o, const scene *s) {
    biaxial_run *r = calloc(1, sizeof *r);
    if (!r) return NULL;
    plan_tests(s, &r->plan);
    const size_t nt = (size_t)r->plan.n;
    r->cfg = calloc(nt, sizeof *r->cfg);
    r->res = calloc(nt, sizeof *r->res);
    r->watch = calloc(nt, sizeof *r->watch);
    r->sum = calloc(nt, sizeof *r->sum);
    r->env_name = calloc(nt, sizeof *r->env_name);
    r->rc = calloc(nt, sizeof *r->rc);
    if (!r->cfg || !r->res || !r->watch || !r->sum || !r->rc || !r->env_name) {
        biaxial_run_free(r);
        return NULL;
    }
    for (int t = 0; t < r->plan.n; t++) {
        const scene *se = &r->plan.env[t / r->plan.n_conf];
        scene_bx_config(se, t % r->plan.n_conf, o->unsafe, &r->cfg[t]);
        r->env_name[t] = se->preset;
        if (o->threads > 0) r->cfg[t].threads = o->threads;
    }
    return r;
}

/* Refuse a bad time step before any work, with the scene named; warn of a loading too fast to
 * be quasi-static (inertial number I = rate d sqrt(rho / sigma3), docs/model.md). */
static int check_steps(const scene *s, biaxial_run *r) {
    for (int t = 0; t < r->plan.n; t++) {
        const bx_config *c = &r->cfg[t];
        double dtc, dt, fv0, kv;
        const char *bind;
        char err[512];
        if (bx_estimate(c, &dtc, &dt, &fv0, &kv, &bind, err, sizeof err)) {
            fprintf(stderr, "regolith: %s: %s\n", s->path, err);
            return APP_EXIT_USAGE; /* a setting refused before any work */
        }
        double I = c->strain_rate * (s->radius_min + s->radius_max) * sqrt(s->density / c->sigma3);
        if (I > 1e-2)
            fprintf(
                stderr,
                "regolith: warning: test %d (sigma3 = %g Pa): inertial number %.3g is above "
                "1e-2: the loading is far too fast to be quasi-static; the summary marks it so\n",
                t, c->sigma3, I);
        else if (I > 1e-3)
            fprintf(stderr,
                    "regolith: warning: test %d (sigma3 = %g Pa): inertial number %.3g is above "
                    "1e-3, the quasi-static bound (docs/model.md); the summary marks it so\n",
                    t, c->sigma3, I);
        r->watch[t].expected_shear = c->max_axial_strain / (c->strain_rate * dt);
    }
    return 0;
}

/* Each test's watcher: progress, frames, its VTK series, its sample and checkpoint files. */
static int prepare_watches(const app_options *o, const scene *s, const char *dir, biaxial_run *r,
                           app_progress *prog) {
    for (int t = 0; t < r->plan.n; t++) {
        bx_watch *w = &r->watch[t];
        w->prog = prog;
        w->k = t;
        w->frames = r->frames;
        w->env = &r->plan.env[t / r->plan.n_conf];
        if (app_vtk_open(s, dir, w->env->preset, t / r->plan.n_conf, r->cfg[t].sigma3, &w->vtk,
                         &w->vtk_every))
            return -1;
        snprintf(w->sample, sizeof w->sample, "%s/sample_%s_%gkPa.state", dir, w->env->preset,
                 r->cfg[t].sigma3 / 1e3);
        snprintf(w->ckpt, sizeof w->ckpt, "%s/checkpoint_%s_%gkPa.state", dir, w->env->preset,
                 r->cfg[t].sigma3 / 1e3);
        app_ckpt_biaxial_files(o, s, w->sample, w->ckpt, &w->files);
        if (w->vtk) { /* the series goes on with a resumed test */
            w->files.extra = w->vtk;
            w->files.extra_size = app_vtk_extra_size;
            w->files.extra_get = app_vtk_extra_get;
            w->files.extra_set = app_vtk_extra_set;
        }
    }
    return 0;
}

/* The first failed test, named (or how to go on after an interruption); 0 when none failed. */
static int report_failure(const scene *s, const char *dir, const biaxial_run *r) {
    for (int t = 0; t < r->plan.n; t++) {
        if (!r->rc[t]) continue;
        if (app_interrupted)
            fprintf(stderr,
                    "regolith: interrupted; earlier results in %s are left as they were; the tests "
                    "go on from their checkpoints and samples there: regolith run %s --resume %s\n",
                    dir, s->path, dir);
        else
            fprintf(stderr, "regolith: %s: test %d (%s, sigma3 = %g Pa): %s\n", s->path, t,
                    r->env_name[t], r->cfg[t].sigma3, r->res[t].err);
        return -1;
    }
    return 0;
}

/* The table of the tests and each environment's envelope, on stdout. */
static void print_results(const scene *s, const char *dir, const biaxial_run *r,
                          const bx_envelope *env, const bx_envelope *env_ols, const int *have_env,
                          double wall) {
    const int nt = r->plan.n;
    const bx_summary *sum = r->sum;
    printf("%s: %d biaxial test%s, %d disks, dt = %.3g s (%.2f x critical %.3g s)\n", s->name, nt,
           nt > 1 ? "s" : "", s->particles, r->res[0].dt, s->dt_safety, r->res[0].dt_crit);
    printf("  environment  sigma3(kPa)  e0      peak q(kPa)  peak phi  at strain  residual phi "
           " max psi  steps     time\n");
    for (int t = 0; t < nt; t++)
        printf("  %-11s  %10.2f  %.4f  %11.3f  %7.2f   %8.4f   %11.2f  %7.2f  %8ld  %6.1fs\n",
               r->env_name[t], sum[t].sigma3 / 1e3, sum[t].void_ratio_initial, sum[t].peak_q / 1e3,
               sum[t].peak_phi_deg, sum[t].peak_axial_strain, sum[t].residual_phi_deg,
               sum[t].max_dilatancy_deg, r->res[t].steps, r->res[t].wall_seconds);
    for (int e = 0; e < r->plan.n_env; e++)
        if (have_env[e])
            printf("  %s: Mohr-Coulomb envelope: friction angle %.2f deg, cohesion %.3f kPa "
                   "(r^2 = %.4f; unweighted: %.2f deg, %.3f kPa)\n",
                   r->plan.env[e].preset, env[e].friction_angle_deg, env[e].cohesion / 1e3,
                   env[e].fit_r2, env_ols[e].friction_angle_deg, env_ols[e].cohesion / 1e3);
    printf("  wrote %s/history.csv and %s/summary.json (%.1f s)\n", dir, dir, wall);
}

/* Summaries, envelopes (three or more confining stresses), history.csv, summary.json, the
 * table and the checks. */
static int write_results(const app_options *o, const scene *s, const char *dir, biaxial_run *r,
                         double wall) {
    const int nt = r->plan.n, n_conf = r->plan.n_conf;
    bx_envelope env[4], env_ols[4];
    int have_env[4] = {0, 0, 0, 0};
    for (int t = 0; t < nt; t++)
        bx_summarize(r->res[t].rows, r->res[t].n_rows, r->cfg[t].sigma3,
                     r->res[t].void_ratio_initial, &r->sum[t]);
    for (int e = 0; e < r->plan.n_env; e++) {
        double ss[SCENE_MAX_CONFINING], tt[SCENE_MAX_CONFINING];
        for (int k = 0; k < n_conf; k++) {
            ss[k] = r->sum[e * n_conf + k].peak_s;
            tt[k] = r->sum[e * n_conf + k].peak_t;
        }
        have_env[e] = n_conf >= 3 && bx_mohr_coulomb(ss, tt, n_conf, &env[e]) == 0 &&
                      bx_mohr_coulomb_unweighted(ss, tt, n_conf, &env_ols[e]) == 0;
    }
    char err[1024], path[1200];
    snprintf(path, sizeof path, "%s/history.csv", dir);
    if (io_write_history(path, r->res, r->cfg, r->env_name, nt, err, sizeof err))
        return fprintf(stderr, "regolith: %s\n", err), -1;
    snprintf(path, sizeof path, "%s/summary.json", dir);
    const io_provenance prov = {app_version(), o->command_line};
    if (io_write_summary_biaxial(path, s, r->res, r->sum, r->env_name, nt, r->plan.n_env, env,
                                 env_ols, have_env, wall, &prov, err, sizeof err))
        return fprintf(stderr, "regolith: %s\n", err), -1;
    if (!o->quiet) print_results(s, dir, r, env, env_ols, have_env, wall);
    snprintf(path, sizeof path, "%s/checks.json", dir);
    if (s->n_checks == 0) remove(path); /* an earlier run's verdicts would stand for this one's */
    if (s->n_checks > 0) { /* [check]: each test against its law (bx_check.h) */
        int n_entries, failed;
        if (bx_check_write(path, s, r->sum, r->env_name, nt, &n_entries, &failed, err, sizeof err))
            return fprintf(stderr, "regolith: %s\n", err), -1;
        if (!o->quiet)
            printf("  checks: %d of %d pass (%s)\n", n_entries - failed, n_entries, path);
    }
    return 0;
}

/* The tests side by side, one per core: prepare (or read) each sample, shear it, then the
 * results, the frames' movie and poster. */
static int run_biaxial(const app_options *o, const scene *s, const char *dir) {
    biaxial_run *r = biaxial_run_create(o, s);
    if (!r) return fprintf(stderr, "regolith: out of memory\n"), 1;
    const int nt = r->plan.n;
    int status = 1;
    {
        char err[1024];
        if (io_mkdirs(dir, err, sizeof err)) { /* before any work, not after it */
            fprintf(stderr, "regolith: %s\n", err);
            goto done;
        }
    }
    if ((status = check_steps(s, r)) != 0) goto done;
    status = 1;
    if (!o->no_render && app_frames_wanted(s)) {
        char err[1024];
        r->frames = app_frames_create(o, s, dir, nt < SNAP_MAX_PANELS ? nt : SNAP_MAX_PANELS, err,
                                      sizeof err);
        if (!r->frames) {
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
    if (prepare_watches(o, s, dir, r, &prog)) goto done;
#pragma omp parallel for schedule(dynamic, 1) num_threads(par)
    for (int t = 0; t < nt; t++) {
        r->rc[t] = bx_run_files(&r->cfg[t], &r->res[t], bx_watch_fn, &r->watch[t],
                                app_vtk_observe_every(r->watch[t].vtk_every, 2000),
                                &r->watch[t].files);
        if (r->rc[t] == 0)
            app_progress_update(&prog, t, "done", 1.0, r->cfg[t].max_axial_strain,
                                r->res[t].steps);
        else if (r->frames) app_frames_panel_failed(r->frames, t);
    }
    const double wall = app_now() - t0;
    app_progress_finish(&prog);
    char ferr[1024] = "";
    int frames_failed = 0;
    app_frames_info finfo = {0};
    if (r->frames) {
        int ok = 1;
        for (int t = 0; t < nt; t++) ok &= r->rc[t] == 0;
        app_frames_get_info(r->frames, &finfo);
        frames_failed =
            app_frames_finish(r->frames, ok && !app_interrupted, o->quiet, ferr, sizeof ferr);
        r->frames = NULL;
    }
    if (frames_failed) { /* first: a frame error stops the tests, whose message would hide it */
        fprintf(stderr, "regolith: frames: %s\n", ferr);
        goto done;
    }
    if (report_failure(s, dir, r) || write_results(o, s, dir, r, wall)) goto done;
    if (movie_and_poster(o, &finfo, NULL, dir)) goto done;
    status = 0;
done:
    biaxial_run_free(r);
    return status;
}

/* --- free scenes ------------------------------------------------------------------------ */

/* One world of a free scene: the scene itself, or one environment of [scene] compare. */
typedef struct {
    scene env;              /* the scene with its environment applied */
    char suffix[24];        /* "" or "_earth": the output files' names */
    dem_world *w;
    dem_timestep_info ti;
    scene_gates gates;
    scene_bed_info bed;
    int has_bed;
    io_file traj;
    probe_set *probes;      /* NULL: the scene has no [probe] */
    scene_ramp_state ramp;  /* [run] gravity_ramp: the failure seen so far */
    io_vtk *vtk;            /* NULL: no ParaView series */
    long vtk_every;
    int ckpt;               /* checkpoints written (free_ckpt_supported) */
    long k0;                /* the loop counter to start from (--resume) */
    long nsteps;
    double wall, loop;
    int rc;
    const char *dir;        /* the run's folder (checkpoints) */
    char err[1024];
} free_env;

typedef struct {
    int n;
    free_env *e;            /* n of them */
    scene_particles shared; /* [bed] settle = shared: the bed every environment starts from */
} free_plan;

/* The worlds: one per environment, each bed settled under its own environment (or once,
 * settle = shared), the environments in parallel. 0 or -1 (message printed). */
static int free_build(const app_options *o, const scene *s, free_plan *pl) {
    const int multi = s->n_compare > 1;
    pl->n = s->n_compare > 0 ? s->n_compare : 1;
    pl->e = calloc((size_t)pl->n, sizeof *pl->e);
    if (!pl->e) return fprintf(stderr, "regolith: out of memory\n"), -1;
    for (int k = 0; k < pl->n; k++) {
        free_env *fe = &pl->e[k];
        if (s->n_compare > 0) scene_with_preset(s, s->compare[k], &fe->env);
        else fe->env = *s;
        if (multi) snprintf(fe->suffix, sizeof fe->suffix, "_%s", s->compare[k]);
        fe->has_bed = s->bed.on;
        fe->env.stop = &app_interrupted; /* Ctrl-C while the bed settles stops it (130) */
    }
    const int shared = s->bed.on && multi && s->bed.settle == SCENE_SETTLE_SHARED;
    if (shared && scene_bed_particles(&pl->e[0].env, o->unsafe, &pl->shared, &pl->e[0].bed,
                                      pl->e[0].err, sizeof pl->e[0].err)) {
        fprintf(stderr, "regolith: %s\n", pl->e[0].err);
        return -1;
    }
    int procs = omp_get_num_procs(), par = pl->n < procs ? pl->n : procs;
#pragma omp parallel for schedule(dynamic, 1) num_threads(par < 1 ? 1 : par)
    for (int k = 0; k < pl->n; k++) {
        free_env *fe = &pl->e[k];
        if (shared) {
            if (k > 0) fe->bed = pl->e[0].bed;
            fe->w = app_free_world_from(o, &fe->env, &pl->shared, &fe->ti, fe->err, sizeof fe->err);
        } else if (s->bed.on) {
            scene_particles p;
            fe->w = NULL;
            if (scene_bed_particles(&fe->env, o->unsafe, &p, &fe->bed, fe->err, sizeof fe->err) ==
                0) {
                fe->w = app_free_world_from(o, &fe->env, &p, &fe->ti, fe->err, sizeof fe->err);
                scene_particles_free(&p);
            }
        } else {
            fe->w = app_free_world(o, &fe->env, &fe->ti, fe->err,
                                   sizeof fe->err); /* its cost checked */
        }
    }
    for (int k = 0; k < pl->n; k++) {
        free_env *fe = &pl->e[k];
        if (!fe->w) return fprintf(stderr, "regolith: %s\n", fe->err), -1;
        if (o->threads > 0) dem_world_set_threads(fe->w, o->threads);
        scene_gates_init(&fe->env, &fe->gates);
        fe->nsteps = (long)ceil(s->duration / dem_world_dt(fe->w) - 1e-9);
        if (fe->has_bed && !o->quiet)
            printf("%s%s: bed of %d grains (%d cut) settled in %.3g s simulated, %ld steps, %.2f "
                   "s%s\n",
                   s->name, fe->suffix, fe->bed.n_generated, fe->bed.n_removed, fe->bed.sim_time,
                   fe->bed.steps, fe->bed.wall_seconds,
                   fe->bed.at_rest ? "" : " (settle_time reached before rest)");
        if (fe->has_bed && !o->quiet && fe->bed.has_void && (k == 0 || !shared))
            printf("%s%s: bed interior (x %.3f-%.3f m, y %.3f-%.3f m): void ratio %.3f as "
                   "deposited%s%.3f\n",
                   s->name, fe->suffix, fe->bed.compaction.window[0], fe->bed.compaction.window[2],
                   fe->bed.compaction.window[1], fe->bed.compaction.window[3],
                   fe->bed.compaction.e_deposit,
                   s->bed.void_ratio > 0 ? ", compacted to " : ", ",
                   fe->bed.compaction.e_final);
    }
    return 0;
}

static void free_plan_free(free_plan *pl) {
    for (int k = 0; k < pl->n && pl->e; k++) {
        io_abort(&pl->e[k].traj);
        probe_set_destroy(pl->e[k].probes);
        io_vtk_close(pl->e[k].vtk);
        dem_world_destroy(pl->e[k].w);
    }
    free(pl->e);
    scene_particles_free(&pl->shared);
}

/* Before the first step: a step above the estimate (--unsafe or a fixed [run] dt) names the
 * modes it cannot resolve (dem_watch_modes), so a blow-up or chatter that follows has a cause. */
static void free_warn_step(const scene *s, const free_env *fe) {
    if (dem_world_dt(fe->w) <= fe->ti.dt_crit) return;
    int wall_rolling = 0;
    for (int k = 0; k < s->n_walls; k++) wall_rolling |= s->walls[k].rolling;
    for (int k = 0; k < s->n_bodies; k++) wall_rolling |= s->bodies[k].rolling;
    dem_watch_modes_t m;
    dem_watch_modes(fe->w, s->coordination, 0.0, wall_rolling, &m);
    char msg[1024];
    if (dem_watch_modes_message(&m, dem_world_dt(fe->w), msg, sizeof msg))
        fprintf(stderr, "regolith: warning: %s: the step is %.3g x the critical estimate; %s\n",
                s->path, dem_world_dt(fe->w) / fe->ti.dt_crit, msg);
}

/* The window every panel shows (app_frames_view_of). */
static void free_view(const free_plan *pl, double v[4]) {
    const dem_world *w[SNAP_MAX_PANELS + 2];
    int n = 0;
    for (int k = 0; k < pl->n && n < SNAP_MAX_PANELS + 2; k++) w[n++] = pl->e[k].w;
    app_frames_view_of(w, n, v);
}

/* One world's run: gates, steps, trajectory, frames (panel k of several, or the only one).
 * Runs on its own thread with [scene] compare. */
static void free_loop(const app_options *o, const scene *s, free_env *fe, int k, int multi,
                      app_frames *frames, app_progress *prog) {
    dem_world *w = fe->w;
    const double t0 = app_now();
    fe->rc = -1;
    /* The neighbour list, plan and threads before the step clock starts (LAMMPS's "Loop
     * time" leaves its set-up out the same way); the results are the same bits. */
    if (dem_world_setup(w) != DEM_OK) {
        snprintf(fe->err, sizeof fe->err, "%s: %s", s->path, dem_world_error(w));
        return;
    }
    const double t_loop = app_now();
    char err[1024];
    for (long st = fe->k0;; st++) {
        if (fe->ckpt && st > fe->k0 && (app_interrupted || app_ckpt_due(&fe->env, w)) &&
            app_ckpt_save_free(&fe->env, fe->dir, w, st, &fe->traj, fe->vtk)) {
            snprintf(fe->err, sizeof fe->err, "%s: the checkpoint could not be written", s->path);
            return;
        }
        if (st > fe->k0 && app_interrupted) {
            if (fe->ckpt)
                snprintf(fe->err, sizeof fe->err,
                         "interrupted at step %ld; %s/checkpoint.state goes on from here: "
                         "regolith run %s --resume %s",
                         dem_world_steps(w), fe->dir, s->path, fe->dir);
            else
                snprintf(fe->err, sizeof fe->err, "interrupted");
            return;
        }
        if (fe->traj.fp && (st % s->output_every == 0 || st == fe->nsteps)) {
            dem_world_index_ids(w);
            io_write_particles(fe->traj.fp, w);
        }
        if (fe->probes && probe_set_due(fe->probes, dem_world_steps(w), dem_world_time(w))) {
            dem_body_state bs[SCENE_MAX_BODIES];
            const probe_view pv = app_frames_probe_view(w, bs);
            if (frames && multi
                    ? app_frames_sample_probes(frames, fe->probes, &pv, dem_world_ids(w),
                                               dem_world_time(w))
                    : probe_set_sample(fe->probes, &pv, dem_world_ids(w), dem_world_time(w))) {
                snprintf(fe->err, sizeof fe->err, "%s: out of memory for the probes", s->path);
                return;
            }
            char label[96];
            snprintf(label, sizeof label, "%s%s", s->name, fe->suffix);
            app_ramp_sample(&fe->env, fe->probes, w, &fe->ramp, label, o->quiet);
        }
        if (frames && (multi ? app_frames_free_panel(frames, k, &fe->env, w)
                             : app_frames_free(frames, w, fe->nsteps))) {
            snprintf(fe->err, sizeof fe->err, "frames stopped");
            return;
        }
        if (fe->vtk && (st % fe->vtk_every == 0 || st == fe->nsteps) &&
            io_vtk_write(fe->vtk, w, err, sizeof err)) {
            snprintf(fe->err, sizeof fe->err, "%s", err);
            return;
        }
        if (st == fe->nsteps) break;
        if (scene_ramp_done(&fe->env.ramp, &fe->ramp, dem_world_time(w))) {
            /* the wall has failed: the rest of the ramp says nothing more (a panel of several
             * is then drawn as it stands) */
            if (frames && multi) app_frames_panel_failed(frames, k);
            break;
        }
        scene_gates_apply(&fe->env, &fe->gates, w);
        app_ramp_apply(&fe->env, w);
        if (dem_world_step(w) != DEM_OK) {
            snprintf(fe->err, sizeof fe->err, "%s%s: %s", s->path, fe->suffix, dem_world_error(w));
            return;
        }
        if (st % 1000 == 0)
            app_progress_update(prog, k, "run", (double)st / fe->nsteps, (double)st / fe->nsteps,
                                dem_world_steps(w));
    }
    app_progress_update(prog, k, "done", 1.0, 1.0, dem_world_steps(w));
    fe->wall = app_now() - t0;
    fe->loop = app_now() - t_loop; /* the step loop, outputs included, set-up not */
    fe->rc = 0;
}

static int free_write(const app_options *o, const scene *s, const char *dir, free_plan *pl,
                      double wall) {
    char err[1024], path[1200];
    const io_provenance prov = {app_version(), o->command_line};
    for (int k = 0; k < pl->n; k++) {
        free_env *fe = &pl->e[k];
        if (fe->traj.fp && io_commit(&fe->traj, err, sizeof err))
            return fprintf(stderr, "regolith: %s\n", err), -1;
        io_file fin;
        snprintf(path, sizeof path, "%s/final_particles%s.csv", dir, fe->suffix);
        if (io_open(&fin, path, err, sizeof err)) return fprintf(stderr, "regolith: %s\n", err), -1;
        fputs(io_particle_header, fin.fp);
        dem_world_index_ids(fe->w);
        io_write_particles(fin.fp, fe->w);
        if (io_commit(&fin, err, sizeof err)) return fprintf(stderr, "regolith: %s\n", err), -1;
    }
    snprintf(path, sizeof path, "%s/summary.json", dir);
    if (pl->n == 1) {
        const free_env *fe = &pl->e[0];
        if (io_write_summary_free(path, s, dem_world_count(fe->w), dem_world_dt(fe->w),
                                  fe->ti.dt_crit, dem_world_steps(fe->w), fe->wall, fe->loop, &prov,
                                  err, sizeof err))
            return fprintf(stderr, "regolith: %s\n", err), -1;
        return 0;
    }
    io_free_env ie[4];
    for (int k = 0; k < pl->n && k < 4; k++) {
        const free_env *fe = &pl->e[k];
        ie[k] = (io_free_env){&fe->env,
                              fe->suffix,
                              dem_world_count(fe->w),
                              dem_world_dt(fe->w),
                              fe->ti.dt_crit,
                              dem_world_steps(fe->w),
                              fe->wall,
                              fe->loop,
                              fe->has_bed,
                              fe->bed.n_generated,
                              fe->bed.n_removed,
                              fe->bed.steps,
                              fe->bed.sim_time,
                              fe->bed.wall_seconds,
                              fe->bed.at_rest};
    }
    if (io_write_summary_free_compare(path, s, ie, pl->n, wall, &prov, err, sizeof err))
        return fprintf(stderr, "regolith: %s\n", err), -1;
    return 0;
}

/* Whether a checkpoint of this free scene holds all of its state: io_state keeps one world's
 * particles, contacts and walls, not a second environment's world, bodies, probe series or
 * the gates' schedule. 1, or 0 with the reason in why. */
static int free_ckpt_supported(const scene *s, char *why, size_t n) {
    const char *no =
        s->n_compare > 1  ? "not with [scene] compare (a checkpoint holds one world)"
        : s->n_bodies > 0 ? "not with [body] sections (a checkpoint holds no rigid body)"
        : s->n_probes > 0 ? "not with [probe] sections (a checkpoint holds no probe series)"
                          : NULL;
    for (int i = 0; !no && i < s->n_walls; i++)
        if (s->walls[i].remove_at >= 0 || s->walls[i].lift_at >= 0)
            no = "not with a gate ([wall] remove_at or lift_at: a checkpoint holds no gate "
                 "schedule)";
    if (no) snprintf(why, n, "%s", no);
    return no == NULL;
}

static int run_free(const app_options *o, const scene *s, const char *dir) {
    char err[1024], path[1200];
    static free_plan pl; /* one run per process; static keeps the scene copies off the stack */
    memset(&pl, 0, sizeof pl);
    int status = 1;
    app_frames *frames = NULL;
    app_frames_info finfo = {0};
    if (free_build(o, s, &pl)) {
        /* the particle file, the bed or a setting refused before any work; or a signal while
         * the bed settled */
        status = app_interrupted ? APP_EXIT_SIGNAL + app_interrupted : APP_EXIT_USAGE;
        goto done;
    }
    const int multi = pl.n > 1;
    for (int k = 0; k < pl.n; k++) free_warn_step(s, &pl.e[k]);
    /* A checkpoint holds one world's particles, contacts and walls: a run with several worlds,
     * bodies, probes or gates would resume without part of its state, so none is written. */
    const int ckpt_ok = free_ckpt_supported(s, err, sizeof err);
    if (o->resume && !ckpt_ok) {
        fprintf(stderr, "regolith: %s: --resume: %s\n", s->path, err);
        status = APP_EXIT_USAGE;
        goto done;
    }
    if (!ckpt_ok && (s->checkpoint_steps > 0 || s->checkpoint_seconds > 0)) {
        fprintf(stderr, "regolith: %s: [run] checkpoint_every: %s\n", s->path, err);
        status = APP_EXIT_USAGE;
        goto done;
    }
    if (io_mkdirs(dir, err, sizeof err)) {
        fprintf(stderr, "regolith: %s\n", err);
        goto done;
    }
    for (int k = 0; k < pl.n && s->trajectory; k++) {
        snprintf(path, sizeof path, "%s/trajectory%s.csv", dir, pl.e[k].suffix);
        if (io_open(&pl.e[k].traj, path, err, sizeof err)) {
            fprintf(stderr, "regolith: %s\n", err);
            goto done;
        }
        fputs(io_particle_header, pl.e[k].traj.fp);
    }
    if (!o->no_render && app_frames_wanted(s)) {
        if (pl.n > SNAP_MAX_PANELS) {
            fprintf(
                stderr,
                "regolith: %s: frames show at most %d environments side by side; [scene] compare "
                "lists %d\n",
                s->path, SNAP_MAX_PANELS, pl.n);
            goto done;
        }
        frames = app_frames_create(o, s, dir, pl.n, err, sizeof err);
        if (!frames) {
            fprintf(stderr, "regolith: %s\n", err);
            goto done;
        }
        if (multi) {
            double v[4];
            free_view(&pl, v);
            app_frames_set_view(frames, v);
        }
        app_frames_get_info(frames, &finfo);
    }
    const probe_set *sets[SNAP_MAX_PANELS + 2];
    const char *env_names[SNAP_MAX_PANELS + 2];
    for (int k = 0; k < pl.n && s->n_probes > 0; k++) {
        /* sampled at the frame cadence unless a [probe] every says otherwise */
        pl.e[k].probes = probe_set_create(
            &pl.e[k].env, frames ? finfo.interval : s->duration / 200.0, err, sizeof err);
        if (!pl.e[k].probes) {
            fprintf(stderr, "regolith: %s\n", err);
            goto done;
        }
        sets[k] = pl.e[k].probes;
        env_names[k] = pl.e[k].env.preset;
    }
    if (frames && s->n_probes > 0) app_frames_set_probes(frames, sets, pl.n);
    for (int k = 0; k < pl.n; k++) {
        free_env *fe = &pl.e[k];
        if (app_vtk_open(&fe->env, dir, fe->env.preset, k, 0.0, &fe->vtk, &fe->vtk_every))
            goto done;
        fe->ckpt = ckpt_ok;
        fe->dir = dir;
        if (o->resume &&
            app_ckpt_resume_free(&fe->env, dir, fe->w, fe->nsteps, &fe->traj, fe->vtk, &fe->k0))
            goto done;
    }
    app_progress prog;
    app_progress_init(&prog, s->name, pl.n, dem_world_count(pl.e[0].w), o->quiet);
    const double t0 = app_now();
#pragma omp parallel for schedule(dynamic, 1) num_threads(pl.n)
    for (int k = 0; k < pl.n; k++) {
        free_loop(o, s, &pl.e[k], k, multi, frames, &prog);
        if (pl.e[k].rc && frames && multi) app_frames_panel_failed(frames, k);
    }
    app_progress_finish(&prog);
    const double wall = app_now() - t0;
    for (int k = 0; k < pl.n; k++)
        if (pl.e[k].rc) {
            if (app_interrupted && pl.e[k].ckpt)
                fprintf(stderr, "\nregolith: %s; earlier results in %s are left as they were\n",
                        pl.e[k].err, dir);
            else if (app_interrupted)
                fprintf(stderr,
                        "\nregolith: interrupted; earlier results in %s are left as they were\n",
                        dir);
            else
                fprintf(stderr, "regolith: %s\n", pl.e[k].err);
            goto done;
        }
    if (frames) {
        app_frames_get_info(frames, &finfo);
        int bad = app_frames_finish(frames, 1, o->quiet, err, sizeof err);
        frames = NULL;
        if (bad) {
            fprintf(stderr, "regolith: frames: %s\n", err);
            goto done;
        }
    }
    if (s->n_probes > 0 && write_probes(o, s, sets, env_names, pl.n, dir)) goto done;
    if (movie_and_poster(o, &finfo, s->n_probes > 0 ? sets[0] : NULL, dir)) goto done;
    if (free_write(o, s, dir, &pl, wall)) goto done;
    if (s->ramp.rate > 0) {
        const scene *envs[SNAP_MAX_PANELS + 2];
        const scene_ramp_state *rs[SNAP_MAX_PANELS + 2];
        for (int k = 0; k < pl.n; k++) envs[k] = &pl.e[k].env, rs[k] = &pl.e[k].ramp;
        if (app_ramp_write(dir, envs, rs, pl.n, err, sizeof err)) {
            fprintf(stderr, "regolith: %s\n", err);
            goto done;
        }
    }
    for (int k = 0; k < pl.n && !o->quiet; k++) {
        const free_env *fe = &pl.e[k];
        const dem_world *w = fe->w;
        printf("%s%s: %d particles, %ld steps of %.3g s (critical %.3g s, %s binds), %.2f s, %.3g "
               "particle-steps/s; "
               "wrote %s/\n",
               s->name, fe->suffix, dem_world_count(w), dem_world_steps(w), dem_world_dt(w),
               fe->ti.dt_crit, fe->ti.binding, fe->wall,
               fe->wall > 0 ? dem_world_steps(w) * (double)dem_world_count(w) / fe->wall : 0.0,
               dir);
    }
    status = 0;
done:
    if (frames) {
        char e2[512];
        if (app_frames_finish(frames, 0, 1, e2, sizeof e2))
            fprintf(stderr, "regolith: frames: %s\n", e2);
    }
    free_plan_free(&pl);
    return status;
}

int app_run(const app_options *o, const scene *s) {
    char dir[1024], err[1024];
    app_out_dir(o, s, dir, sizeof dir);
    /* what killed runs left: their temporaries and staged frames */
    if (io_clean_stale(dir))
        fprintf(stderr,
                "regolith: warning: an earlier run was killed while moving its frames into %s; "
                "its frames may be mixed with an older run's until this run replaces them\n",
                dir);
    if (s->type == SCENE_BIAXIAL) { /* the cost before anything is allocated */
        app_cost c;
        double dtc, dt;
        if (app_cost_biaxial(o, s, 0, &c, &dtc, &dt, err, sizeof err) ||
            app_cost_refuse(o, &c, s->path, err, sizeof err)) {
            fprintf(stderr, "regolith: %s\n", err);
            return APP_EXIT_USAGE; /* refused before any work */
        }
    }
    int rc = s->type == SCENE_BIAXIAL ? run_biaxial(o, s, dir) : run_free(o, s, dir);
    /* The frames go into place last, after every other output: a run that failed or was
     * interrupted leaves the earlier frames beside the earlier history and summary. */
    if (app_frames_commit(dir, rc == 0, err, sizeof err)) {
        fprintf(stderr, "regolith: frames: %s\n", err);
        rc = 1;
    }
    return rc;
}
