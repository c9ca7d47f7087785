/* bx_servo_watch.c - see bx_servo_watch.h. */
#include "bx_servo_watch.h"

#include <math.h>
#include <stdio.h>
#include <string.h>

int bx_servo_chatter(const double *e, int n, double *rms, double *rate) {
    double s2 = 0.0;
    int crossings = 0;
    for (int i = 0; i < n; i++) {
        s2 += e[i] * e[i];
        if (i > 0 && ((e[i] > 0.0 && e[i - 1] < 0.0) || (e[i] < 0.0 && e[i - 1] > 0.0)))
            crossings++;
    }
    const double r = n > 0 ? sqrt(s2 / n) : 0.0;
    const double c = n > 1 ? (double)crossings / (n - 1) : 0.0;
    if (rms) *rms = r;
    if (rate) *rate = c;
    return n > 1 && isfinite(r) && r >= BX_SERVO_RMS && c >= BX_SERVO_CROSSING_RATE;
}

void bx_servo_watch_init(bx_servo_watch *w) { memset(w, 0, sizeof *w); }

int bx_servo_watch_push(bx_servo_watch *w, double rel_err) {
    w->steps++;
    if (w->chatter) return 1;
    w->e[w->fill++] = rel_err;
    if (w->fill < BX_SERVO_WINDOW) return 0;
    w->fill = 0;
    if (bx_servo_chatter(w->e, BX_SERVO_WINDOW, &w->rms, &w->rate))
        w->windows++;
    else
        w->windows = 0;
    if (w->windows >= BX_SERVO_WINDOWS) {
        w->chatter = 1;
        w->detected_at = w->steps;
    }
    return w->chatter;
}

void bx_servo_watch_message(const bx_servo_watch *w, double gain, double dt_ratio, char *buf,
                            size_t n) {
    const double period = w->rate > 0 ? 2.0 / w->rate : 0.0;
    char head[160];
    snprintf(head, sizeof head,
             "the wall force oscillates by %.0f %% of its target with a period of about %.0f "
             "steps (%d steps in a row)",
             100.0 * w->rms * sqrt(2.0), period, BX_SERVO_WINDOW * BX_SERVO_WINDOWS);
    if (dt_ratio > 1.0)
        /* Above the estimate the contacts themselves are unresolved: the walls chatter
         * whatever the gain, so the step is the cause to name. */
        snprintf(
            buf, n,
            "the time step is %.2f x the critical estimate: the contacts are not resolved and %s; "
            "keep [run] dt_safety at or below 1 (the servo gain %g is not the cause)",
            dt_ratio, head, gain);
    else if (gain > 0.8)
        snprintf(buf, n,
                 "servo chatter: %s; the servo gain %g is too high (G = a / (K dt) needs a <= 0.8; "
                 "biaxial.servo_gain)",
                 head, gain);
    else
        snprintf(buf, n,
                 "servo chatter: %s, with the servo gain %g within a <= 0.8 (G = a / (K dt)) and "
                 "the step "
                 "within its estimate: the loading is too fast for the walls (biaxial.strain_rate) "
                 "or the walls "
                 "too stiff (walls.kn)",
                 head, gain);
}
