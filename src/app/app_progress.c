/* app_progress.c - see app_progress.h. */
#include "app_progress.h"

#include <stdio.h>
#include <string.h>
#include <time.h>
#include <unistd.h>

double app_now(void) {
    struct timespec t;
    clock_gettime(CLOCK_MONOTONIC, &t);
    return t.tv_sec + 1e-9 * t.tv_nsec;
}

void app_progress_init(app_progress *p, const char *label, int n, int particles, int quiet) {
    memset(p, 0, sizeof *p);
    snprintf(p->label, sizeof p->label, "%s", label);
    p->n = n < APP_PROGRESS_MAX ? n : APP_PROGRESS_MAX;
    p->particles = particles;
    p->quiet = quiet;
    p->tty = isatty(2);
    p->start = p->last_print = app_now();
    for (int k = 0; k < p->n; k++) p->task[k].phase = "waiting";
}

static void fmt_time(double s, char *buf, size_t n) {
    if (s < 0 || s > 1e7) snprintf(buf, n, "?");
    else if (s < 60) snprintf(buf, n, "%.0fs", s);
    else if (s < 3600) snprintf(buf, n, "%dm%02ds", (int)(s / 60), (int)s % 60);
    else snprintf(buf, n, "%dh%02dm", (int)(s / 3600), ((int)s % 3600) / 60);
}

void app_progress_update(app_progress *p, int k, const char *phase, double fraction,
                         double strain, long steps) {
    if (k < 0 || k >= p->n) return;
#pragma omp critical(app_progress)
    {
        app_task_progress *t = &p->task[k];
        t->phase = phase;
        t->fraction = fraction;
        t->strain = strain;
        t->steps = steps;
        double now = app_now();
        /* On a terminal the line is redrawn twice a second; into a file or a pipe, a line
         * every 10 s (a log, not thousands of carriage returns). */
        if (!p->quiet && now - p->last_print >= (p->tty ? 0.5 : 10.0)) {
            p->last_print = now;
            double el = now - p->start, frac = 0;
            long total = 0;
            for (int i = 0; i < p->n; i++) {
                frac += p->task[i].fraction;
                total += p->task[i].steps;
            }
            frac /= p->n;
            char left[32], line[512];
            fmt_time(frac > 0.01 ? el * (1 - frac) / frac : -1, left, sizeof left);
            int used = snprintf(line, sizeof line, "[%s]", p->label);
            for (int i = 0; i < p->n && used < (int)sizeof line - 40; i++) {
                const app_task_progress *q = &p->task[i];
                if (!strcmp(q->phase, "shear"))
                    used += snprintf(line + used, sizeof line - used, " %d:shear %.1f%%", i + 1,
                                     100 * q->strain);
                else
                    used += snprintf(line + used, sizeof line - used, " %d:%s", i + 1, q->phase);
            }
            snprintf(line + used, sizeof line - used,
                     " | %.1f M particle-steps/s | %.0f%% | %s left",
                     el > 0 ? total * (double)p->particles / el / 1e6 : 0.0, 100 * frac, left);
            if (p->tty)
                fprintf(stderr, "\r%-150.150s", line);
            else
                fprintf(stderr, "%s\n", line);
            fflush(stderr);
            p->printed = 1;
        }
    }
}

void app_progress_finish(app_progress *p) {
    if (p->printed && !p->quiet && p->tty) fprintf(stderr, "\r%150s\r", "");
}
