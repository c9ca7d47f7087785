/* validate.h - `regolith validate`: each gallery law over its range, at several seeds
 * (docs/validate.md). This header is the contract a study is written against.
 *
 * A study is one file, src/app/validate_NAME.c, defining
 *     const val_study val_study_NAME = {"NAME", "CARD", "title", plan, law};
 * and one line in the table of validate_studies.c. CARD is the gallery scene the study belongs
 * to (scenes/gallery/CARD.scene; "" for none): the summary counts checks per card.
 *
 *   plan(p, quick, err, n)   lists the study's runs with val_add (and val_set for each --set
 *                            override). quick: one seed, two points per sweep, small beds, a
 *                            few seconds a run (make test runs every study's quick plan).
 *   law(p, res, out, err, n) res[i] is what run p->runs[i] wrote (val_result: its checks.json,
 *                            probes.csv, summary.json read back); fits the law over the runs and
 *                            fills out: CSV rows (val_csv), checks (val_check_*), the
 *                            robustness line (val_robust) and the chart (val_chart).
 * Both return 0, or -1 with a message in err (a failed run is not an error of the law: its
 * res[i].ok is 0, and the law reports the checks it cannot make as failing, val_check_missing).
 *
 * Every run is an ordinary
 *     regolith run SCENE --no-render --quiet --threads 1 -o DIR/runs/STUDY/LABEL
 *                  --set scene.seed=SEED --set KEY=VALUE ...
 * (or, for a run added by val_add_strength, `regolith strength SCENE ...` with the same
 * folder, seed and overrides) run as a child process, several at once. A run whose DIR/runs/STUDY/LABEL/validate_run.json
 * records the same command, the same scene file (its hash) and the same physics code is not
 * run again (resumable, like make paper); --fresh runs everything again.
 *
 * Outputs (DIR = frames/validate, frames/validate_quick with --quick):
 *   DIR/STUDY.csv       the law's rows (val_csv), deterministic
 *   DIR/STUDY.png       the study's chart (val_chart), when it made one
 *   DIR/checks.csv      every check of every study: card, study, check, where, seed, the
 *                       swept variable and its value, measured, expected, tolerance, pass,
 *                       formula
 *   DIR/summary.json    passed / run per study and per card, each study's robustness line,
 *                       chart and CSV (for the gallery page)
 *   DIR/runs.csv        every run: its command, exit status, wall seconds, cached or run (the
 *                       one output that is not deterministic: it holds times)
 */
#ifndef VALIDATE_H
#define VALIDATE_H

#include <stddef.h>

#include "chart.h"

#define VAL_MAX_SETS 16   /* --set overrides per run, besides the seed */
#define VAL_MAX_PARAM 8   /* numbers a plan keeps with a run for its law */
#define VAL_MAX_CHARTS 4  /* charts in a study's figure */
#define VAL_MAX_ARGS 8    /* further command-line arguments per run (val_arg) */

/* One run of a study. */
typedef struct {
    char scene[256];                  /* the scene file, relative to the top folder */
    char label[64];                   /* unique in the study: [A-Za-z0-9._-], the run's folder */
    unsigned seed;                    /* --set scene.seed=SEED */
    char var[32];                     /* the swept variable's name ("D/d", "a"), "" for none */
    double value;                     /* its value in this run */
    char sets[VAL_MAX_SETS][200];     /* "section.key=value" */
    int n_sets;
    double param[VAL_MAX_PARAM];      /* the plan's own numbers (a geometry, a world), for law */
    const char *study;                /* set by the framework */
    int bad;                          /* a val_set was refused (the framework says so) */
    int over_seeds;                   /* 1: a check over seeds (val_over_seeds), no seed */
    char command[16];                 /* the regolith command: "run" (val_add) or "strength"
                                       * (val_add_strength) */
    char args[VAL_MAX_ARGS][200];     /* further arguments, one word each (val_arg) */
    int n_args;
} val_run;

typedef struct {
    val_run *runs;
    int n, cap;
    int quick;
    char err[200];  /* why val_add or val_set refused */
} val_plan;

/* A new run appended to p (its sets empty, params 0), or NULL when out of memory or the
 * label is not a valid folder name or is taken (a message in p's error, see val_plan_error). */
val_run *val_add(val_plan *p, const char *scene, const char *label, unsigned seed,
                 const char *var, double value);
/* A run that is a shear box measurement of the scene's bed (docs/strength.md) rather than a
 * simulation of the scene: `regolith strength SCENE --quiet --threads 1 --jobs 1 --no-chart
 * -o DIR --set scene.seed=SEED --set ... ARGS` (val_arg gives --env, --stress, --quick ...),
 * stamped, resumed and sharded like every run. Its outputs are strength.json, strength.csv,
 * curves_ENV.csv and checks.json in the run's folder (val_run_json reads strength.json). */
val_run *val_add_strength(val_plan *p, const char *scene, const char *label, unsigned seed,
                          const char *var, double value);
/* One further argument (a single word, printf-style: val_arg(r, "--stress=%g %g %g", ...)),
 * after the --set overrides. 0 or -1 (more than VAL_MAX_ARGS, or too long). */
int val_arg(val_run *r, const char *fmt, ...) __attribute__((format(printf, 2, 3)));

/* One --set override, printf-style: val_set(r, "bed.count=%d", 300). Returns 0 or -1 (more
 * than VAL_MAX_SETS, or too long). A plan may return -1 when val_add gives NULL or val_set
 * -1: the framework names the reason. */
int val_set(val_run *r, const char *fmt, ...) __attribute__((format(printf, 2, 3)));

/* What one run left, read back. */
typedef struct val_probes val_probes;  /* probes.csv, read on first use */
typedef struct {
    const val_run *run;
    int ok;              /* the run exited 0 and its checks.json was read */
    int status;          /* its exit status (-1: not run, e.g. another shard's) */
    double seconds;      /* its wall time when it ran (also when read back from the stamp) */
    double cpu_seconds;  /* its user + system CPU time when it ran (0 in a stamp that predates it) */
    char dir[1100];      /* DIR/runs/STUDY/LABEL */
    struct cJSON *checks;   /* checks.json's "checks" array (NULL when absent) */
    struct cJSON *summary;  /* summary.json (NULL when absent) */
    val_probes *probes;
} val_result;

/* The value of the check named `name` in checks.json (its "value"); NaN when absent. *pass
 * (may be NULL) gets its verdict (0 when absent). */
double val_run_check(const val_result *r, const char *name, int *pass);
/* The rows of probes.csv for one environment ("earth", "moon", "moon_no_vdw") and one probe
 * column: *t and *v point into the result's storage (valid until the framework frees it), n
 * rows. Returns n, or -1 when the file, the column or the environment is absent. */
int val_run_probe(val_result *r, const char *env, const char *column, const double **t,
                  const double **v);
/* The last value of a probe column for an environment; NaN when absent. */
double val_run_probe_last(val_result *r, const char *env, const char *column);
/* A JSON file of the run's folder (e.g. "strength.json"), parsed; the caller frees it with
 * cJSON_Delete. NULL when absent or unreadable. */
struct cJSON *val_run_json(const val_result *r, const char *name);

/* One of a card's own checks as the run wrote it (checks.json: name, value, expect,
 * tolerance, formula, pass), for a study that runs a card at several seeds. */
typedef struct {
    double value, expect, tolerance;
    const char *formula; /* points into the result (valid until the framework frees it) */
    int pass;
} val_card;
/* The check named `name` of run r; 0, or -1 when absent (out's numbers NaN, pass 0). */
int val_card_check(const val_result *r, const char *name, val_card *out);

/* What a law writes. The framework owns it; the law only calls the functions below. */
typedef struct val_out val_out;

/* One line of the study's CSV, printf-style without the newline: the first call is the
 * header. Numbers with %.6g keep the file byte-identical between machines. */
void val_csv(val_out *o, const char *fmt, ...) __attribute__((format(printf, 2, 3)));
/* A check: pass when |measured - expected| <= tolerance (NaN fails). where: what sets this
 * check apart ("D = 20 d, seed 3"); seed and x (the swept variable's value; NaN if none) go
 * into their own columns of checks.csv. formula: the law and the tolerance's reason.
 * Returns the verdict (1 pass). */
int val_check_tol(val_out *o, const val_run *r, const char *where, const char *name,
                   double measured, double expected, double tolerance, const char *formula);
/* The run to pass to a check made over several seeds at one point of the sweep (a mean, a fit):
 * checks.csv gets the variable and its value, and no seed. var "" for none. */
val_run val_over_seeds(const char *var, double value);
/* A check that passes when lo <= measured <= hi. */
int val_check_range(val_out *o, const val_run *r, const char *where, const char *name,
                     double measured, double lo, double hi, const char *formula);
/* A check of a run that failed or left no value: counted, and failing. */
void val_check_missing(val_out *o, const val_run *r, const char *where, const char *name,
                       const char *why);
/* The card's robustness line, printf-style: "5 of 5 seeds pass; passes for a from 1 to 3". */
void val_robust(val_out *o, const char *fmt, ...) __attribute__((format(printf, 2, 3)));

/* A chart of the study's figure (up to VAL_MAX_CHARTS, laid out in a row; NULL past that),
 * initialised as chart_desc_init does. Its series' arrays and texts must live until the law
 * returns and the framework draws: take them from val_array and val_text. */
chart_desc *val_chart(val_out *o);
/* The figure's overall title (optional). */
void val_chart_title(val_out *o, const char *title);
/* n doubles (zeroed), kept until the chart is drawn; NULL when out of memory. */
double *val_array(val_out *o, int n);
/* A formatted text kept until the chart is drawn. */
const char *val_text(val_out *o, const char *fmt, ...) __attribute__((format(printf, 2, 3)));

/* A study. */
typedef struct {
    const char *name;   /* [a-z0-9_]: its CSV, its chart, its folder under runs/ */
    const char *card;   /* the gallery scene it belongs to, "" for none */
    const char *title;  /* one line, for the summary */
    int (*plan)(val_plan *p, int quick, char *err, size_t n);
    int (*law)(const val_plan *p, val_result *res, val_out *out, char *err, size_t n);
} val_study;

/* The table of studies (validate_studies.c), NULL-terminated. */
extern const val_study *const val_studies[];

/* --- small helpers a law may use (validate_fit.c) ---------------------------------------- */

/* Least squares y = a + b x over n points (NaN points skipped); returns the points used.
 * *r2 (may be NULL) the coefficient of determination. */
int val_fit_line(const double *x, const double *y, int n, double *a, double *b, double *r2);
/* Mean and sample standard deviation of the finite values; returns how many. */
int val_mean_sd(const double *v, int n, double *mean, double *sd);

/* regolith validate (validate_main.c). */
int val_main(int argc, char **argv);

#endif
