/* validate_main.c - `regolith validate [--quick] [--only STUDY,...] [-o DIR] [--list]
 * [--shard I/N]`: every study of validate_studies.c planned, its runs run (or read back from
 * their stamps), its law fitted, and the outputs and the summary written (validate.h,
 * docs/validate.md). */
#include <cJSON.h>
#include <getopt.h>
#include <limits.h>
#include <omp.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>

#include "app.h"
#include "app_sweep_shard.h"
#include "io_atomic.h"
#include "validate_internal.h"

static const char usage[] =
    "Usage: regolith validate [OPTION]...\n"
    "  Each gallery law over its range at several seeds (docs/validate.md): every study's runs\n"
    "  (ordinary `regolith run SCENE --no-render`, several at once), then each study's law fitted\n"
    "  over them. Writes into the output folder STUDY.csv and STUDY.png per study, checks.csv\n"
    "  (every check at every seed and geometry), summary.json (passed / run per study and per\n"
    "  card) and runs.csv (every run's command and time). A run whose stamp shows it done with\n"
    "  the same command, scene file and code is not run again: an interrupted validate goes on\n"
    "  where it stopped.\n"
    "options:\n"
    "  --quick              one seed, two points per sweep, small beds (default folder\n"
    "                       frames/validate_quick; make test runs it)\n"
    "  --only STUDY[,...]   these studies only (--list-studies names them)\n"
    "  -o DIR               output folder (default frames/validate)\n"
    "  -j, --jobs N         runs at once (default: one per core)\n"
    "  --fresh              run every run again (the stamps are ignored)\n"
    "  --no-charts          no PNG charts\n"
    "  --list               print one self-contained command per run (for GNU parallel, a Slurm\n"
    "                       job array: docs/validate.md), run nothing\n"
    "  --shard I/N          run only the I-th of N shares of the runs (no laws, no outputs); a\n"
    "                       final call without --shard gathers them\n"
    "  --list-studies       the studies, their cards and their run counts\n"
    "  -q, --quiet          no progress lines\n"
    "  -h, --help           this text\n"
    "Exit status: 0 done (checks may fail: they are reported, in checks.csv and summary.json),\n"
    "1 a run, a law or an output failed, 2 bad usage, 130 interrupted (143 SIGTERM).\n";

typedef struct {
    const char *dir, *only;
    int quick, list, list_studies, fresh, charts, quiet, jobs, shard, n_shards;
} args;

static int parse(int argc, char **argv, args *a) {
    memset(a, 0, sizeof *a);
    a->charts = 1;
    static const struct option longs[] = {
        {"output", required_argument, NULL, 'o'}, {"quick", no_argument, NULL, 'Q'},
        {"only", required_argument, NULL, 'O'},   {"jobs", required_argument, NULL, 'j'},
        {"fresh", no_argument, NULL, 'F'},        {"no-charts", no_argument, NULL, 'N'},
        {"list", no_argument, NULL, 'L'},         {"shard", required_argument, NULL, 'S'},
        {"list-studies", no_argument, NULL, 'T'}, {"quiet", no_argument, NULL, 'q'},
        {"help", no_argument, NULL, 'h'},         {NULL, 0, NULL, 0},
    };
    opterr = 0;
    optind = 1;
    int c;
    char *end;
    while ((c = getopt_long(argc, argv, ":o:j:qh", longs, NULL)) != -1) {
        switch (c) {
        case 'h': fputs(usage, stdout); return APP_EXIT_OK;
        case 'o':
            if (!*optarg || strlen(optarg) > 900)
                return fprintf(stderr, "regolith: validate: -o needs a folder name of 1 to 900 "
                                       "characters\n"),
                       APP_EXIT_USAGE;
            a->dir = optarg;
            break;
        case 'Q': a->quick = 1; break;
        case 'O': a->only = optarg; break;
        case 'F': a->fresh = 1; break;
        case 'N': a->charts = 0; break;
        case 'L': a->list = 1; break;
        case 'T': a->list_studies = 1; break;
        case 'q': a->quiet = 1; break;
        case 'S':
            if (app_sweep_shard_parse(optarg, &a->shard, &a->n_shards)) return APP_EXIT_USAGE;
            break;
        case 'j':
            a->jobs = (int)strtol(optarg, &end, 10);
            if (a->jobs < 1 || a->jobs > 256 || *end)
                return fprintf(stderr, "regolith: validate: --jobs needs a number from 1 to 256\n"),
                       APP_EXIT_USAGE;
            break;
        case ':':
            return fprintf(stderr, "regolith: validate: option '%s' needs a value\n",
                           argv[optind - 1]),
                   APP_EXIT_USAGE;
        default:
            return fprintf(stderr,
                           "regolith: validate: unknown option '%s' (try: regolith validate "
                           "--help)\n",
                           argv[optind - 1]),
                   APP_EXIT_USAGE;
        }
    }
    if (optind < argc)
        return fprintf(stderr, "regolith: validate takes no scene ('%s'): its studies name their "
                               "own\n",
                       argv[optind]),
               APP_EXIT_USAGE;
    if (!a->dir) a->dir = a->quick ? "frames/validate_quick" : "frames/validate";
    return -1;
}

/* 1 when the study is selected by --only (a comma-separated list). */
static int selected(const char *only, const char *name) {
    if (!only) return 1;
    const size_t l = strlen(name);
    for (const char *p = only; *p;) {
        const char *e = strchr(p, ',');
        const size_t k = e ? (size_t)(e - p) : strlen(p);
        if (k == l && !strncmp(p, name, l)) return 1;
        p += k + (e ? 1 : 0);
    }
    return 0;
}

/* Every --only name must be a study. */
static int check_only(const char *only) {
    if (!only) return 0;
    for (const char *p = only; *p;) {
        const char *e = strchr(p, ',');
        const size_t k = e ? (size_t)(e - p) : strlen(p);
        int found = 0;
        for (int i = 0; val_studies[i]; i++)
            if (strlen(val_studies[i]->name) == k && !strncmp(p, val_studies[i]->name, k))
                found = 1;
        if (!found) {
            fprintf(stderr, "regolith: validate: --only: no study '%.*s' (the studies:", (int)k, p);
            for (int i = 0; val_studies[i]; i++) fprintf(stderr, " %s", val_studies[i]->name);
            fprintf(stderr, ")\n");
            return -1;
        }
        p += k + (e ? 1 : 0);
    }
    return 0;
}

/* r appended to p (labels are unique per study, not across studies). */
static int append(val_plan *p, const val_run *r) {
    if (p->n == p->cap) {
        const int cap = p->cap ? 2 * p->cap : 64;
        val_run *v = realloc(p->runs, (size_t)cap * sizeof *v);
        if (!v) return -1;
        p->runs = v;
        p->cap = cap;
    }
    p->runs[p->n++] = *r;
    return 0;
}

/* The selected studies' plans, each in plans[s] (n_runs 0 for a study not selected), and all
 * their runs in *all, in study order. */
static int plan_all(const args *a, val_plan *plans, int n_st, val_plan *all) {
    memset(all, 0, sizeof *all);
    for (int s = 0; s < n_st; s++) {
        const val_study *st = val_studies[s];
        memset(&plans[s], 0, sizeof plans[s]);
        plans[s].quick = a->quick;
        if (!selected(a->only, st->name)) continue;
        char err[400] = "";
        if (st->plan(&plans[s], a->quick, err, sizeof err)) {
            fprintf(stderr, "regolith: validate: study %s: %s\n", st->name,
                    *err ? err : val_plan_error(&plans[s]));
            return -1;
        }
        for (int i = 0; i < plans[s].n; i++) {
            val_run *r = &plans[s].runs[i];
            r->study = st->name;
            if (r->bad) {
                fprintf(stderr, "regolith: validate: study %s, run %s: a --set or an argument is "
                                "too long, or there are more than %d (--set) or %d (arguments)\n",
                        st->name, r->label, VAL_MAX_SETS, VAL_MAX_ARGS);
                return -1;
            }
            if (append(all, r)) return fprintf(stderr, "regolith: validate: out of memory\n"), -1;
        }
    }
    return 0;
}

/* path made absolute against the working folder. */
static void absolute(const char *path, char *out, size_t n) {
    char cwd[PATH_MAX];
    if (path[0] == '/' || !getcwd(cwd, sizeof cwd)) snprintf(out, n, "%s", path);
    else snprintf(out, n, "%s/%s", cwd, path);
}

static void put_quoted(FILE *fp, const char *s) {
    fputc('\'', fp);
    for (; *s; s++) {
        if (*s == '\'') fputs("'\\''", fp);
        else fputc(*s, fp);
    }
    fputc('\'', fp);
}

/* One command per run: the runs' scene paths are relative to the top folder, so each goes
 * there first. */
static int list(const args *a, const char *exe, int n_runs) {
    char cwd[PATH_MAX], dir[PATH_MAX + 8];
    if (!getcwd(cwd, sizeof cwd)) return fprintf(stderr, "regolith: validate: getcwd\n"), 1;
    absolute(a->dir, dir, sizeof dir);
    for (int t = 0; t < n_runs; t++) {
        fputs("cd ", stdout);
        put_quoted(stdout, cwd);
        fputs(" && ", stdout);
        put_quoted(stdout, exe);
        fputs(" validate -o ", stdout);
        put_quoted(stdout, dir);
        if (a->quick) fputs(" --quick", stdout);
        if (a->only) {
            fputs(" --only ", stdout);
            put_quoted(stdout, a->only);
        }
        printf(" --shard %d/%d --quiet\n", t + 1, n_runs);
    }
    return ferror(stdout) ? APP_EXIT_FAILED : APP_EXIT_OK;
}

static void list_studies(const val_plan *plans) {
    printf("%-20s %-12s %5s  %s\n", "study", "card", "runs", "what");
    for (int s = 0; val_studies[s]; s++)
        printf("%-20s %-12s %5d  %s\n", val_studies[s]->name,
               *val_studies[s]->card ? val_studies[s]->card : "-", plans[s].n,
               val_studies[s]->title);
}

/* Passed and run, per study. */
typedef struct {
    int passed, run;
} tally;

static cJSON *study_json(const val_study *st, const val_out *o, const tally *t, int charts) {
    cJSON *j = cJSON_CreateObject();
    cJSON_AddStringToObject(j, "name", st->name);
    cJSON_AddStringToObject(j, "card", st->card);
    cJSON_AddStringToObject(j, "title", st->title);
    cJSON_AddNumberToObject(j, "passed", t->passed);
    cJSON_AddNumberToObject(j, "run", t->run);
    cJSON_AddStringToObject(j, "robustness", o->robust);
    char f[200];
    snprintf(f, sizeof f, "%s.csv", st->name);
    if (o->csv.len) cJSON_AddStringToObject(j, "csv", f);
    else cJSON_AddNullToObject(j, "csv");
    snprintf(f, sizeof f, "%s.png", st->name);
    if (charts && o->n_charts) cJSON_AddStringToObject(j, "chart", f);
    else cJSON_AddNullToObject(j, "chart");
    return j;
}

/* The summary: per study, then per card (the studies of a card added up). */
static int write_summary(const char *dir, int quick, int quiet, cJSON *studies, char *err,
                         size_t n) {
    cJSON *root = cJSON_CreateObject();
    cJSON_AddBoolToObject(root, "quick", quick);
    cJSON *cards = cJSON_CreateArray();
    int passed = 0, run = 0;
    const cJSON *s;
    cJSON_ArrayForEach(s, studies) {
        const char *card = cJSON_GetObjectItem(s, "card")->valuestring;
        const int p = cJSON_GetObjectItem(s, "passed")->valueint,
                  r = cJSON_GetObjectItem(s, "run")->valueint;
        passed += p;
        run += r;
        cJSON *c = NULL, *it;
        cJSON_ArrayForEach(it, cards) if (!strcmp(cJSON_GetObjectItem(it, "card")->valuestring, card)) c = it;
        if (!c) {
            c = cJSON_CreateObject();
            cJSON_AddStringToObject(c, "card", card);
            cJSON_AddNumberToObject(c, "passed", 0);
            cJSON_AddNumberToObject(c, "run", 0);
            cJSON_AddItemToObject(c, "studies", cJSON_CreateArray());
            cJSON_AddItemToArray(cards, c);
        }
        cJSON *cp = cJSON_GetObjectItem(c, "passed"), *cr = cJSON_GetObjectItem(c, "run");
        cJSON_SetNumberValue(cp, cp->valueint + p);
        cJSON_SetNumberValue(cr, cr->valueint + r);
        cJSON_AddItemToArray(cJSON_GetObjectItem(c, "studies"),
                             cJSON_CreateString(cJSON_GetObjectItem(s, "name")->valuestring));
    }
    cJSON_AddNumberToObject(root, "passed", passed);
    cJSON_AddNumberToObject(root, "run", run);
    if (!quiet) {
        const cJSON *c;
        printf("per card:");
        cJSON_ArrayForEach(c, cards) {
            const char *name = cJSON_GetObjectItem(c, "card")->valuestring;
            printf(" %s %d/%d", *name ? name : "(none)", cJSON_GetObjectItem(c, "passed")->valueint,
                   cJSON_GetObjectItem(c, "run")->valueint);
        }
        printf("; all %d/%d checks pass\n", passed, run);
    }
    cJSON_AddItemToObject(root, "cards", cards);
    cJSON_AddItemToObject(root, "studies", studies);
    char p[1200];
    snprintf(p, sizeof p, "%s/summary.json", dir);
    return io_write_json(p, root, err, n);
}

static int write_text(const char *dir, const char *name, const val_buf *b, char *err, size_t n) {
    char p[1200];
    snprintf(p, sizeof p, "%s/%s", dir, name);
    io_file f;
    if (io_open(&f, p, err, n)) return -1;
    if (b->len) fwrite(b->s, 1, b->len, f.fp);
    return io_commit(&f, err, n);
}

/* runs.csv: every run's command, status, time and whether it was read back. */
static void runs_csv(val_buf *b, const char *exe, const char *dir, const val_plan *all,
                     const val_result *res, const int *cached) {
    val_buf_printf(b, "study,run,seed,variable,value,status,seconds,cpu_seconds,cached,command\n");
    for (int i = 0; i < all->n; i++) {
        const val_run *r = &all->runs[i];
        char line[4096];
        val_argv_free(val_run_argv(exe, dir, r, line, sizeof line));
        val_buf_printf(b, "%s,%s,%u,%s,%.6g,%d,%.1f,%.1f,%d,\"", r->study, r->label, r->seed,
                       r->var, r->value, res[i].status, res[i].seconds, res[i].cpu_seconds,
                       cached[i]);
        for (const char *c = line; *c; c++) val_buf_printf(b, *c == '"' ? "\"\"" : "%c", *c);
        val_buf_printf(b, "\"\n");
    }
}

/* Each selected study's law over its runs, its outputs, and the summary. */
static int gather(const args *a, const char *exe, const val_plan *plans, const val_plan *all,
                  val_result *res, const int *cached, int cores) {
    char err[1200];
    int rc = APP_EXIT_OK, off = 0;
    val_buf checks = {0}, runs = {0};
    val_cost cost = {0};
    val_buf_printf(&checks, "card,study,check,where,seed,variable,value,measured,expected,"
                            "tolerance,low,high,result,formula\n");
    if (io_mkdirs(a->dir, err, sizeof err)) {
        fprintf(stderr, "regolith: validate: %s\n", err);
        return APP_EXIT_FAILED;
    }
    cJSON *studies = cJSON_CreateArray();
    if (!a->quiet) printf("%-20s %-10s %9s  %s\n", "study", "card", "passed", "robustness");
    for (int s = 0; val_studies[s]; s++) {
        const val_study *st = val_studies[s];
        if (!selected(a->only, st->name)) continue;
        val_out o;
        memset(&o, 0, sizeof o);
        err[0] = 0;
        tally t = {0, 0};
        const double cpu0 = val_cpu_self();
        if (st->law(&plans[s], res + off, &o, err, sizeof err) ||
            val_out_write(a->dir, st, &o, a->charts, err, sizeof err)) {
            fprintf(stderr, "regolith: validate: study %s: %s\n", st->name, err);
            rc = APP_EXIT_FAILED;
        }
        val_cost_study(&cost, st, &plans[s], res + off, val_cpu_self() - cpu0);
        for (int k = 0; k < o.n_checks; k++) {
            t.run++;
            t.passed += o.checks[k].pass;
        }
        for (int i = 0; i < plans[s].n; i++)
            if (res[off + i].status) {
                fprintf(stderr, "regolith: validate: run %s/%s exited %d (its log: %s/log.txt)\n",
                        st->name, plans[s].runs[i].label, res[off + i].status, res[off + i].dir);
                rc = APP_EXIT_FAILED;
            }
        val_out_checks_csv(&checks, st, &o);
        cJSON_AddItemToArray(studies, study_json(st, &o, &t, a->charts));
        if (!a->quiet)
            printf("%-20s %-10s %4d/%-4d  %s\n", st->name, *st->card ? st->card : "-", t.passed,
                   t.run, o.robust);
        val_out_free(&o);
        off += plans[s].n;
    }
    runs_csv(&runs, exe, a->dir, all, res, cached);
    if (write_text(a->dir, "checks.csv", &checks, err, sizeof err) ||
        write_text(a->dir, "runs.csv", &runs, err, sizeof err) ||
        write_summary(a->dir, a->quick, a->quiet, studies, err, sizeof err)) {
        fprintf(stderr, "regolith: validate: %s\n", err);
        rc = APP_EXIT_FAILED;
    }
    if (val_cost_write(a->dir, &cost, cores, a->quiet, err, sizeof err)) {
        fprintf(stderr, "regolith: validate: %s\n", err);
        rc = APP_EXIT_FAILED;
    }
    free(checks.s);
    free(runs.s);
    if (!a->quiet) printf("outputs in %s (checks.csv, summary.json, runs.csv, cost.csv)\n", a->dir);
    return rc;
}

int val_main(int argc, char **argv) {
    args a;
    const int p = parse(argc, argv, &a);
    if (p >= 0) return p;
    if (check_only(a.only)) return APP_EXIT_USAGE;
    char exe[PATH_MAX];
    const ssize_t len = readlink("/proc/self/exe", exe, sizeof exe - 1);
    if (len <= 0) return fprintf(stderr, "regolith: validate: cannot find the program\n"), 1;
    exe[len] = 0;
    int n_st = 0;
    while (val_studies[n_st]) n_st++;
    val_plan *plans = calloc((size_t)n_st + 1, sizeof *plans), all;
    if (!plans) return APP_EXIT_FAILED;
    int rc = APP_EXIT_OK;
    if (plan_all(&a, plans, n_st, &all)) rc = APP_EXIT_USAGE;
    else if (a.list_studies) list_studies(plans);
    else if (a.list) rc = list(&a, exe, all.n);
    else {
        val_result *res = calloc((size_t)all.n + 1, sizeof *res);
        int *cached = calloc((size_t)all.n + 1, sizeof *cached), *idx = calloc((size_t)all.n + 1, sizeof *idx);
        char err[1200];
        int n_idx = 0;
        for (int i = 0; res && i < all.n; i++) {
            res[i].run = &all.runs[i];
            res[i].status = -1;
            val_run_dir(a.dir, &all.runs[i], res[i].dir, sizeof res[i].dir);
            if (!a.n_shards || i % a.n_shards == a.shard) idx[n_idx++] = i;
        }
        app_catch_signals();
        const int jobs = a.jobs ? a.jobs : omp_get_num_procs();
        int e = !res || !cached || !idx ? -1
                                        : val_exec(exe, a.dir, &all, idx, n_idx, jobs, a.fresh,
                                                   a.quiet, res, cached, err, sizeof err);
        if (e < 0) {
            fprintf(stderr, "regolith: validate: %s\n", res && cached && idx ? err : "out of memory");
            rc = APP_EXIT_FAILED;
        } else if (e > 0) rc = e;
        else if (!a.n_shards) {
            for (int i = 0; i < all.n; i++) val_result_read(&res[i]);
            rc = gather(&a, exe, plans, &all, res, cached, jobs);
        } else {
            for (int k = 0; k < n_idx; k++)
                if (res[idx[k]].status) rc = APP_EXIT_FAILED;
        }
        for (int i = 0; res && i < all.n; i++) val_result_free(&res[i]);
        free(res);
        free(cached);
        free(idx);
    }
    for (int s = 0; s < n_st; s++) val_plan_free(&plans[s]);
    free(plans);
    free(all.runs);
    return rc;
}
