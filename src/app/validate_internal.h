/* validate_internal.h - the framework's own parts of `regolith validate`, shared by its files
 * (validate_main.c, validate_exec.c, validate_read.c, validate_out.c); studies use validate.h
 * only. */
#ifndef VALIDATE_INTERNAL_H
#define VALIDATE_INTERNAL_H

#include <stdio.h>

#include "validate.h"

/* One check as checks.csv holds it. */
typedef struct {
    char where[160], name[160], formula[240], var[32];
    unsigned seed;
    int has_seed;
    double x, measured, expected, tolerance, lo, hi;
    int ranged; /* 1: [lo, hi]; 0: expected +- tolerance */
    int pass;
} val_check_row;

/* A growing text buffer. */
typedef struct {
    char *s;
    size_t len, cap;
} val_buf;

struct val_out {
    val_buf csv;
    val_check_row *checks;
    int n_checks, cap_checks;
    char robust[400];
    char fig_title[200];
    chart_desc charts[VAL_MAX_CHARTS];
    int n_charts;
    void **keep; /* val_array and val_text allocations */
    int n_keep, cap_keep;
    int oom;
};

void val_out_free(val_out *o);
int val_buf_printf(val_buf *b, const char *fmt, ...) __attribute__((format(printf, 2, 3)));

/* The plan's error (val_add's reasons). */
const char *val_plan_error(const val_plan *p);
void val_plan_free(val_plan *p);

/* The run's folder, DIR/runs/STUDY/LABEL. */
void val_run_dir(const char *dir, const val_run *r, char *buf, size_t n);
/* The argument vector of the run's `regolith run` (argv[0] = exe), NULL-terminated, in
 * storage of its own (free with val_argv_free); its text form (without the program) in line. */
char **val_run_argv(const char *exe, const char *dir, const val_run *r, char *line, size_t n);
void val_argv_free(char **argv);

/* Read a run's outputs into res (ok, checks, summary; probes on demand); frees with
 * val_result_free. */
void val_result_read(val_result *res);
void val_result_free(val_result *res);

/* Run the runs idx[0..n) that their stamps do not show as done, `jobs` at a time; fills
 * res[idx[k]].status/seconds and cached[idx[k]]. Returns 0, or 130/143 when interrupted
 * (the children are stopped), or -1 with a message. */
int val_exec(const char *exe, const char *dir, const val_plan *all, const int *idx, int n,
             int jobs, int fresh, int quiet, val_result *res, int *cached, char *err,
             size_t errlen);

/* Write DIR/STUDY.csv and the chart, append the checks to checks (CSV text). */
int val_out_write(const char *dir, const val_study *st, val_out *o, int charts, char *err,
                  size_t n);
/* The checks.csv line(s) of a study's checks. */
void val_out_checks_csv(val_buf *b, const val_study *st, const val_out *o);

/* The cost (validate_cost.c): the CPU-seconds of the runs and of each study's law. */
typedef struct {
    val_buf csv;        /* cost.csv's study lines */
    double runs, law;   /* totals */
} val_cost;
/* This process's user + system CPU time so far (all its threads). */
double val_cpu_self(void);
/* Add a study: its runs' CPU-seconds (res[0..p->n)) and its law's. */
void val_cost_study(val_cost *c, const val_study *st, const val_plan *p, const val_result *res,
                    double law_cpu);
/* Write DIR/cost.csv and print the total and the minutes on `cores` free cores; frees c. */
int val_cost_write(const char *dir, val_cost *c, int cores, int quiet, char *err, size_t n);

#endif
