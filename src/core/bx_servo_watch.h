/* bx_servo_watch.h - servo chatter: the failure a gain above 1 causes (docs/model.md:
 * G = a / (K dt), a <= 0.8, a = 1 chatters).
 *
 * What chatter looks like (measured, scenes/study/base.scene, 250 disks): with a = 0.5 or 0.9
 * the lateral stress error e = (sigma3 - target) / target is smooth, changes sign at under
 * 4 % of steps and stays near 1 %; from a = 1.2 it locks into an oscillation of period six
 * steps (a sign change every third step) with an amplitude of 30 to 70 % of the target, and
 * the sample's preparation then fails with a misleading message ("denser than these disks
 * pack", "did not come to rest") or the test runs on with a stress that is not sigma3.
 *
 * The test: over a window of BX_SERVO_WINDOW steps, chatter is a fast oscillation (sign
 * changes at 15 % of steps or more: a period under 13 steps) that is also large (rms error
 * 2 % or more: twice what the servo must hold). Three such windows in a row are reported.
 * A smooth error, however large (walls closing in on a loose sample), is not chatter; nor is
 * a small fast jitter.
 *
 * Use (one watch per servo-controlled wall pair):
 *   bx_servo_watch sw;
 *   bx_servo_watch_init(&sw);
 *   every step:  if (bx_servo_watch_push(&sw, (F - F_target) / F_target)) {
 *                    bx_servo_watch_message(&sw, gain, dt / dt_crit, msg, sizeof msg);   // and stop
 *                }
 */
#ifndef BX_SERVO_WATCH_H
#define BX_SERVO_WATCH_H

#include <stddef.h>

#define BX_SERVO_WINDOW 64
#define BX_SERVO_WINDOWS 3              /* consecutive chattering windows to report */
#define BX_SERVO_CROSSING_RATE 0.15     /* sign changes per step */
#define BX_SERVO_RMS 0.02               /* relative force error */

/* The pure test on n errors (relative to the target): 1 if they chatter. rms and rate (the
 * sign changes per step) are returned when not NULL. */
int bx_servo_chatter(const double *e, int n, double *rms, double *rate);

typedef struct {
    double e[BX_SERVO_WINDOW];
    int fill;           /* errors in the current window */
    int windows;        /* consecutive chattering windows so far */
    long steps;         /* errors pushed */
    int chatter;        /* detected (stays set) */
    long detected_at;   /* the push at which it was */
    double rms, rate;   /* of the last window */
} bx_servo_watch;

void bx_servo_watch_init(bx_servo_watch *w);
/* Push one step's relative error; returns 1 once chatter has been detected (and from then on). */
int bx_servo_watch_push(bx_servo_watch *w, double rel_err);
/* "servo chatter: the wall force oscillates ..." naming the gain, the amplitude and the period. */
/* dt_ratio: the step over its critical estimate; above 1 the step, not the gain, is named. */
void bx_servo_watch_message(const bx_servo_watch *w, double gain, double dt_ratio, char *buf,
                            size_t n);

#endif
