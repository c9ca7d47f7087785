/* app_sweep.c - `regolith sweep SCENE [--quick] [-o DIR]`: the paper's parameter study
 * (docs/paper_study.md). Reads the grid from the scene's [sweep] section (sweep_grid.h), runs every test
 * one per core with a progress line over the whole grid, reads back what the cache already
 * holds (sweep_cache.h: an interrupted sweep continues where it stopped), and writes
 * strength.csv, tests.csv and the charts. */
#include <getopt.h>
#include <math.h>
#include <omp.h>
#include <signal.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>
#include <unistd.h>

#include "app.h"
#include "app_progress.h"
#include "app_sweep.h"
#include "app_sweep_shard.h"
#include "io_atomic.h"

static const char usage[] =
    "Usage: regolith sweep SCENE [OPTION]...\n"
    "  Runs the parameter study of the scene's [sweep] section: one Mohr-Coulomb envelope per "
    "point\n"
    "  (one biaxial test per confining stress), tests one per core. Writes strength.csv, tests.csv "
    "and\n"
    "  the charts into the output folder; every test's result is kept in DIR/cache, so an "
    "interrupted\n"
    "  sweep continues where it stopped when run again.\n"
    "options:\n"
    "  --quick                the small grid of the quick_ keys (default folder "
    "frames/<name>_quick)\n"
    "  -o DIR                 output folder (default frames/<scene name>)\n"
    "  --set SECTION.KEY=VAL  override a key of the scene (sweep.mu=\"0.2 0.4\" too)\n"
    "  --fresh                recompute every test (the cache is overwritten)\n"
    "  --any-code             also read back tests computed by another version of the physics "
    "code\n"
    "                         (src/bx_test.*, dem_*, law_*); by default they are run again\n"
    "  --jobs N               tests at once (default: one per core)\n"
    "  --no-charts            CSV files only\n"
    "  --dry-run              print the grid and the estimated time, run nothing\n"
    "  --quiet                no progress line and no table\n"
    "  --list                 print one self-contained command per test (for GNU parallel, a Slurm "
    "job\n"
    "                         array or any scheduler: docs/interop.md), run nothing\n"
    "  --shard=I/N            run only the I-th of N shares of the tests into the cache (no CSV, "
    "no\n"
    "                         charts); a final run without --shard gathers them and draws\n"
    "  -h, --help             this text\n"
    "  Options take --opt=value or --opt value; -o is --output, -s --set, -j --jobs, -q --quiet.\n"
    "Exit status: 0 done, 1 a test or a chart failed, 2 bad input or usage, 130 interrupted\n"
    "(143 SIGTERM; run it again to continue from the cache).\n";

static void fmt_time(double s, char *buf, size_t n) {
    if (!(s >= 0) || s > 1e7) snprintf(buf, n, "?");
    else if (s < 60) snprintf(buf, n, "%.0fs", s);
    else if (s < 3600) snprintf(buf, n, "%dm%02ds", (int)(s / 60), (int)s % 60);
    else snprintf(buf, n, "%dh%02dm", (int)(s / 3600), ((int)s % 3600) / 60);
}

typedef struct {
    const sweep_plan *pl;
    const int *test_point;      /* a point each test belongs to */
    int tty, quiet, printed;
    double last;
    char name[64];
} progress_ctx;

/* "moon mu=0.5 5kPa": what sets a test apart. */
static void describe(const progress_ctx *pc, int t, char *buf, size_t n) {
    const sweep_point *p = &pc->pl->points[pc->test_point[t]];
    const double s3 = pc->pl->tests[t].cfg.sigma3;
    char what[64];
    switch (p->factor) {
    case SWEEP_F_MU: snprintf(what, sizeof what, " mu=%g", p->mu); break;
    case SWEEP_F_BETA: snprintf(what, sizeof what, " beta=%g", p->beta); break;
    case SWEEP_F_VOID: snprintf(what, sizeof what, " e=%g", p->void_ratio); break;
    case SWEEP_F_D: snprintf(what, sizeof what, " D=%gnm", p->micro_separation * 1e9); break;
    case SWEEP_F_POINT: snprintf(what, sizeof what, " %s", *p->label ? p->label : "point"); break;
    case SWEEP_F_FULL:
        snprintf(what, sizeof what, " mu=%g b=%g e=%g", p->mu, p->beta, p->void_ratio);
        break;
    default: snprintf(what, sizeof what, " centre"); break;
    }
    snprintf(buf, n, "%s%s %gkPa", sweep_env_name(p->env), what, s3 / 1e3);
}

static void on_progress(void *user, const sweep_progress *p) {
    progress_ctx *pc = user;
    if (pc->quiet) return;
    const double t = app_now();
    /* a terminal: redrawn twice a second; a file or pipe: a line every 30 s and at each test's end */
    const int ended = p->n_done != pc->printed;
    if (!pc->tty && !ended && t - pc->last < 30.0) return;
    pc->last = t;
    pc->printed = p->n_done;
    char line[600], left[32], el[32];
    const double f = p->work_todo > 0 ? p->work_done / p->work_todo : 1.0;
    fmt_time(f > 0.005 ? p->elapsed * (1.0 - f) / f : -1, left, sizeof left);
    fmt_time(p->elapsed, el, sizeof el);
    int u = snprintf(line, sizeof line, "[%s] %d/%d tests", pc->name, p->n_cached + p->n_done,
                     p->n_tests);
    if (p->n_cached) u += snprintf(line + u, sizeof line - u, " (%d cached)", p->n_cached);
    if (p->n_failed) u += snprintf(line + u, sizeof line - u, " %d failed", p->n_failed);
    for (int s = 0; s < p->n_running && u < (int)sizeof line - 80; s++) {
        if (p->running[s] < 0) continue;
        char d[96];
        describe(pc, p->running[s], d, sizeof d);
        u += snprintf(line + u, sizeof line - u, " | %s %s %.0f%%", d,
                      p->running_phase[s] ? p->running_phase[s] : "",
                      100.0 * p->running_fraction[s]);
    }
    snprintf(line + u, sizeof line - u, " | %.0f%% %s, %s left", 100.0 * f, el, left);
    if (pc->tty) fprintf(stderr, "\r%-160.160s", line);
    else fprintf(stderr, "%s\n", line);
    fflush(stderr);
}

/* What the command line asks for. */
typedef struct {
    app_options o;
    int quick, fresh, jobs, charts, dry, any_code, list, shard, n_shards;
} sweep_args;

/* The options and the scene path into *a. Returns -1 to go on, or the exit status (help, bad
 * usage). */
static int parse_args(int argc, char **argv, sweep_args *a) {
    memset(a, 0, sizeof *a);
    a->charts = 1;
    app_options *o = &a->o;
    static const struct option longs[] = {
        {"output", required_argument, NULL, 'o'}, {"set", required_argument, NULL, 's'},
        {"quick", no_argument, NULL, 'Q'},         {"fresh", no_argument, NULL, 'F'},
        {"any-code", no_argument, NULL, 'A'},      {"no-charts", no_argument, NULL, 'N'},
        {"dry-run", no_argument, NULL, 'D'},       {"quiet", no_argument, NULL, 'q'},
        {"jobs", required_argument, NULL, 'j'},    {"help", no_argument, NULL, 'h'},
        {"list", no_argument, NULL, 'L'},          {"shard", required_argument, NULL, 'S'},
        {NULL, 0, NULL, 0},
    };
    opterr = 0;
    optind = 1;
    int c;
    char *end;
    while ((c = getopt_long(argc, argv, ":o:s:qj:h", longs, NULL)) != -1) {
        switch (c) {
        case 'h': fputs(usage, stdout); return APP_EXIT_OK;
        case 'o':
            if (!*optarg || strlen(optarg) > APP_OUT_DIR_MAX)
                return fprintf(stderr,
                               "regolith: sweep: -o/--output needs a folder name of 1 to %d "
                               "characters\n",
                               APP_OUT_DIR_MAX),
                       APP_EXIT_USAGE;
            o->out_dir = optarg;
            break;
        case 's':
            if (o->n_sets >= APP_MAX_SETS)
                return fprintf(
                           stderr,
                           "regolith: sweep: at most %d --set overrides; '%s' is one too many\n",
                           APP_MAX_SETS, optarg),
                       APP_EXIT_USAGE;
            o->sets[o->n_sets++] = optarg;
            break;
        case 'Q': a->quick = 1; break;
        case 'F': a->fresh = 1; break;
        case 'A': a->any_code = 1; break;
        case 'N': a->charts = 0; break;
        case 'D': a->dry = 1; break;
        case 'L': a->list = 1; break;
        case 'S':
            if (app_sweep_shard_parse(optarg, &a->shard, &a->n_shards)) return APP_EXIT_USAGE;
            break;
        case 'q': o->quiet = 1; break;
        case 'j':
            if ((a->jobs = (int)strtol(optarg, &end, 10)) < 1 || *end ||
                a->jobs > SWEEP_MAX_RUNNING)
                return fprintf(stderr, "regolith: sweep: --jobs needs a number from 1 to %d\n",
                               SWEEP_MAX_RUNNING),
                       APP_EXIT_USAGE;
            break;
        case ':':
            return fprintf(
                       stderr,
                       "regolith: sweep: option '%s' needs a value (try: regolith sweep --help)\n",
                       argv[optind - 1]),
                   APP_EXIT_USAGE;
        default:
            return fprintf(stderr,
                           "regolith: sweep: unknown option '%s' (try: regolith sweep --help)\n",
                           argv[optind - 1]),
                   APP_EXIT_USAGE;
        }
    }
    for (int i = optind; i < argc; i++) {
        if (o->scene_path)
            return fprintf(stderr, "regolith: one scene at a time ('%s' and '%s')\n", o->scene_path,
                           argv[i]),
                   APP_EXIT_USAGE;
        o->scene_path = argv[i];
    }
    if (!o->scene_path)
        return fprintf(stderr, "regolith: sweep needs a scene file (try: regolith sweep --help)\n"),
               2;
    return -1;
}

/* The plan's size and cost, and with --dry-run its points. */
static void print_plan(const sweep_args *a, const scene *s, const sweep_spec *sp,
                       const sweep_plan *pl, int cores) {
    if (!a->o.quiet || a->dry) {
        double cost = 0.0;
        for (int t = 0; t < pl->n_tests; t++) cost += sweep_test_cost(&pl->tests[t].cfg);
        printf("%s: %d points x %d confining stresses = %d biaxial tests of %d disks (%s%s), %d at "
               "a time;\n"
               "  %.3g particle-steps in all if none is cached: about %.0f min at 1.6e7 per second "
               "per core\n",
               s->name, pl->n_points, sp->base.n_confining, pl->n_tests, sp->base.particles,
               sp->mode == SWEEP_FULL     ? "full grid"
               : sp->mode == SWEEP_POINTS ? "listed points"
                                          : "one factor at a time",
               a->quick ? ", quick" : "", cores, cost, cost / 1.6e7 / cores / 60.0);
        fflush(stdout);
    }
    if (a->dry)
        for (int i = 0; i < pl->n_points; i++) {
            const sweep_point *p = &pl->points[i];
            printf("  %3d  %-12s %-8s mu %-5g beta %-5g D %-6g nm e0 %-5g %s%s\n", i,
                   sweep_env_name(p->env), sweep_factor_name(p->factor), p->mu, p->beta,
                   p->micro_separation * 1e9, p->void_ratio, p->label,
                   p->prepare_vdw ? "" : " (packed without vdW)");
        }
}

/* Every test of the plan (or of this shard), read from the cache or run, with the progress
 * line. Returns 0, or -1 with err set. */
static int run_tests(const sweep_args *a, const scene *s, const sweep_plan *pl,
                     const int *test_point, const char *cache, int cores, sweep_test_result *res,
                     double *wall, char *err, size_t errlen) {
    app_catch_signals();
    progress_ctx pc;
    memset(&pc, 0, sizeof pc);
    pc.pl = pl;
    pc.test_point = test_point;
    pc.tty = isatty(2);
    pc.quiet = a->o.quiet;
    pc.printed = -1;
    snprintf(pc.name, sizeof pc.name, "%s", s->name);
    sweep_run_options ro;
    memset(&ro, 0, sizeof ro);
    ro.cache_dir = cache;
    ro.threads = cores;
    ro.fresh = a->fresh;
    ro.any_code = a->any_code;
    ro.shard = a->shard;
    ro.n_shards = a->n_shards;
    ro.stop = &app_interrupted;
    ro.progress = on_progress;
    ro.user = &pc;
    const double t0 = app_now();
    const int rrc = sweep_run_tests(pl, &ro, res, err, errlen);
    *wall = app_now() - t0;
    if (pc.tty && !a->o.quiet) fprintf(stderr, "\r%160s\r", "");
    return rrc ? -1 : 0;
}

/* A shard's tests are in the cache (the final run without --shard gathers them): what it
 * did. Returns the exit status. */
static int shard_report(const sweep_args *a, const sweep_plan *pl, const sweep_test_result *res,
                        const char *cache) {
    int mine = 0, bad = 0, ran = 0;
    for (int t = a->shard; t < pl->n_tests; t += a->n_shards) {
        mine++;
        bad += !res[t].ok;
        ran += !res[t].cached;
    }
    if (!a->o.quiet)
        printf("  shard %d/%d: %d test%s (%d computed, %d failed) in %s\n", a->shard + 1,
               a->n_shards, mine, mine == 1 ? "" : "s", ran, bad, cache);
    return bad ? 1 : 0;
}

/* The table of the points' envelopes, and the Earth-to-Moon difference at the centre. */
static void print_table(const sweep_plan *pl, const sweep_point_result *pr) {
    printf("  environment   factor      mu     beta   D(nm)  e0     e0 reached  phi(deg)  c(kPa)  "
           "r^2     "
           "softening  psi_max(deg)\n");
    for (int i = 0; i < pl->n_points; i++) {
        const sweep_point *p = &pl->points[i];
        const sweep_point_result *r = &pr[i];
        printf("  %-12s  %-10s  %-5g  %-5g  %-5.3g  %-5g  %-10.4f  %8.2f  %6.3f  %.4f  %9.3f  "
               "%12.2f%s%s%s\n",
               sweep_env_name(p->env), *p->label ? p->label : sweep_factor_name(p->factor), p->mu,
               p->beta, p->micro_separation * 1e9, p->void_ratio, r->void_ratio_reached,
               r->env.friction_angle_deg, r->env.cohesion / 1e3, r->env.fit_r2, r->softening,
               r->max_dilatancy_deg, r->ok ? "" : "  (", r->ok ? "" : r->status, r->ok ? "" : ")");
    }
    const int pe = app_sweep_centre(pl, SWEEP_EARTH), pm = app_sweep_centre(pl, SWEEP_MOON);
    if (pe >= 0 && pm >= 0 && pr[pe].ok && pr[pm].ok)
        printf("  Earth to Moon (centre material): friction angle %+.1f deg, cohesion %+.2f kPa "
               "(simulants in "
               "vacuum: +13 deg, +1.1 kPa)\n",
               pr[pm].env.friction_angle_deg - pr[pe].env.friction_angle_deg,
               (pr[pm].env.cohesion - pr[pe].env.cohesion) / 1e3);
}

/* The points evaluated from their tests, strength.csv and tests.csv, the table and the
 * charts. Returns the exit status. */
static int report(const sweep_args *a, const sweep_spec *sp, const sweep_plan *pl,
                  const sweep_test_result *res, sweep_point_result *pr, const char *dir,
                  const char *cache, double wall) {
    char err[2048];
    int computed = 0, failed = 0, other = 0;
    for (int t = 0; t < pl->n_tests; t++) {
        computed += !res[t].cached;
        failed += !res[t].ok;
        other += res[t].other_code;
    }
    if (other)
        fprintf(stderr,
                "regolith: warning: %d of the %d tests were read back from results of another "
                "version of the "
                "physics code (--any-code); without it they are run again\n",
                other, pl->n_tests);
    for (int i = 0; i < pl->n_points; i++) sweep_point_evaluate(pl, i, res, &pr[i]);
    if (sweep_write_csv(dir, pl, res, pr, err, sizeof err)) {
        fprintf(stderr, "regolith: %s\n", err);
        return 1;
    }
    if (!a->o.quiet) print_table(pl, pr);
    char written[1024] = "";
    if (a->charts &&
        app_sweep_charts(sp, pl, res, pr, dir, written, sizeof written, err, sizeof err)) {
        fprintf(stderr, "regolith: charts: %s\n", err);
        return 1;
    }
    if (!a->o.quiet) {
        char w[32];
        fmt_time(wall, w, sizeof w);
        printf("  %d tests computed in %s, %d read from %s; wrote %s/strength.csv, tests.csv%s%s\n",
               computed, w, pl->n_tests - computed, cache, dir, *written ? ", " : "", written);
        if (failed)
            printf("  %d test%s failed: see the status column of %s/tests.csv\n", failed,
                   failed > 1 ? "s" : "", dir);
    }
    return failed ? 1 : 0;
}

int app_sweep_main(int argc, char **argv) {
    sweep_args a;
    const int prc = parse_args(argc, argv, &a);
    if (prc >= 0) return prc;
    static scene s;
    static sweep_spec sp;
    char err[2048];
    if (scene_load(a.o.scene_path, a.o.sets, a.o.n_sets, &s, err, sizeof err) ||
        sweep_spec_read(&s, a.quick, &sp, err, sizeof err)) {
        fprintf(stderr, "regolith: %s\n", err);
        return APP_EXIT_USAGE;
    }
    sweep_plan pl;
    if (sweep_plan_make(&sp, &pl, err, sizeof err)) {
        fprintf(stderr, "regolith: %s: %s\n", a.o.scene_path, err);
        return APP_EXIT_USAGE;
    }
    char dir[1024], cache[1100];
    if (a.o.out_dir) snprintf(dir, sizeof dir, "%s", a.o.out_dir);
    else snprintf(dir, sizeof dir, "frames/%s%s", s.name, a.quick ? "_quick" : "");
    snprintf(cache, sizeof cache, "%s/cache", dir);
    if (a.list) {
        const int lrc = app_sweep_list(stdout, a.o.scene_path, dir, a.quick, a.any_code, a.o.sets,
                                       a.o.n_sets, pl.n_tests);
        sweep_plan_free(&pl);
        return lrc ? 1 : 0;
    }
    int status = 1;
    sweep_test_result *res = calloc((size_t)pl.n_tests, sizeof *res);
    sweep_point_result *pr = calloc((size_t)pl.n_points, sizeof *pr);
    int *test_point = calloc((size_t)pl.n_tests, sizeof *test_point);
    if (!res || !pr || !test_point) {
        fprintf(stderr, "regolith: out of memory\n");
        goto done;
    }
    for (int i = pl.n_points - 1; i >= 0; i--)
        for (int k = 0; k < pl.points[i].n_tests; k++) test_point[pl.points[i].test[k]] = i;
    const int cores = a.jobs > 0 ? a.jobs : omp_get_num_procs();
    print_plan(&a, &s, &sp, &pl, cores);
    if (a.dry) {
        status = 0;
        goto done;
    }
    if (io_mkdirs(dir, err, sizeof err)) {
        fprintf(stderr, "regolith: %s\n", err);
        goto done;
    }
    double wall = 0.0;
    if (run_tests(&a, &s, &pl, test_point, cache, cores, res, &wall, err, sizeof err)) {
        fprintf(stderr, "regolith: %s\n", err);
        goto done;
    }
    status = a.n_shards > 0 ? shard_report(&a, &pl, res, cache)
                            : report(&a, &sp, &pl, res, pr, dir, cache, wall);
done:
    if (res)
        for (int t = 0; t < pl.n_tests; t++) sweep_test_result_free(&res[t]);
    free(res);
    free(pr);
    free(test_point);
    sweep_plan_free(&pl);
    return status;
}
