/* validate_cost.c - what `regolith validate` costs, in CPU-seconds: each run's user + system
 * time (from wait4, kept in its stamp, so a resumed validate still counts the runs it reads
 * back) and each study's law (the in-process part: fits, charts, and the shear boxes a law
 * measures itself). On a shared machine the wall clock says little; CPU-seconds over the cores
 * is the time the same work takes on that many free cores. DIR/cost.csv, and a line per study
 * on stdout. */
#include <stdio.h>
#include <stdlib.h>
#include <sys/resource.h>

#include "io_atomic.h"
#include "validate_internal.h"

double val_cpu_self(void) {
    struct rusage ru;
    if (getrusage(RUSAGE_SELF, &ru)) return 0.0;
    return (double)ru.ru_utime.tv_sec + 1e-6 * (double)ru.ru_utime.tv_usec +
           (double)ru.ru_stime.tv_sec + 1e-6 * (double)ru.ru_stime.tv_usec;
}

void val_cost_study(val_cost *c, const val_study *st, const val_plan *p, const val_result *res,
                    double law_cpu) {
    double runs = 0.0, wall = 0.0;
    for (int i = 0; i < p->n; i++) runs += res[i].cpu_seconds, wall += res[i].seconds;
    val_buf_printf(&c->csv, "%s,%d,%.1f,%.1f,%.1f\n", st->name, p->n, runs, law_cpu, wall);
    c->runs += runs;
    c->law += law_cpu;
}

int val_cost_write(const char *dir, val_cost *c, int cores, int quiet, char *err, size_t n) {
    val_buf b = {0};
    val_buf_printf(&b, "study,runs,runs_cpu_seconds,law_cpu_seconds,runs_wall_seconds\n");
    if (c->csv.len) val_buf_printf(&b, "%s", c->csv.s);
    const double total = c->runs + c->law;
    /* the runs go `cores` at a time; a law runs alone in the validate process */
    const double minutes = (c->runs / (cores > 0 ? cores : 1) + c->law) / 60.0;
    val_buf_printf(&b, "total,,%.1f,%.1f,\n", c->runs, c->law);
    char p[1200];
    snprintf(p, sizeof p, "%s/cost.csv", dir);
    io_file f;
    int rc = io_open(&f, p, err, n);
    if (!rc) {
        if (b.len) fwrite(b.s, 1, b.len, f.fp);
        rc = io_commit(&f, err, n);
    }
    if (!quiet)
        printf("cost: %.0f CPU-seconds (runs %.0f, laws %.0f): about %.1f minutes on %d free "
               "cores (cost.csv)\n",
               total, c->runs, c->law, minutes, cores);
    free(b.s);
    free(c->csv.s);
    c->csv = (val_buf){0};
    return rc;
}
