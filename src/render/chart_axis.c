/* chart_axis.c - axis ranges, nice ticks and tick labels for charts.
 * Linear ticks step by 1, 2 or 5 times a power of ten (Heckbert, "Nice numbers for graph
 * labels", Graphics Gems, 1990); log axes tick at decades. */
#include "chart_axis.h"

#include <math.h>
#include <stdio.h>
#include <string.h>

void chart_desc_init(chart_desc *d) {
    memset(d, 0, sizeof *d);
    d->legend = CHART_LEGEND_AUTO;
    d->grid = 1;
    for (int i = 0; i < CHART_MAX_SERIES; i++) chart_series_init(&d->series[i]);
}

void chart_series_init(chart_series *s) {
    memset(s, 0, sizeof *s);
    s->colour = CHART_AUTO_COLOUR;
    s->line = 1;
}

static double nice_step(double span, int target) {
    if (target < 1) target = 1;
    double raw = span / target;
    double p = pow(10.0, floor(log10(raw)));
    double f = raw / p;
    double m = f < 1.5 ? 1 : f < 3 ? 2 : f < 7 ? 5 : 10;
    return m * p;
}

int chart_nice_ticks(double lo, double hi, int log, int target, double *ticks, int max,
                     double *step) {
    int n = 0;
    if (step) *step = 0;
    if (!(hi > lo) || max <= 0) return 0;
    if (log) {
        if (lo <= 0) return 0;
        int k0 = (int)ceil(log10(lo) - 1e-9), k1 = (int)floor(log10(hi) + 1e-9);
        int dec = k1 - k0 + 1;
        int every = 1;
        while (dec / every > (target > 1 ? target + 2 : 3)) every++;
        for (int k = k0; k <= k1 && n < max; k++)
            if ((k - k0) % every == 0) ticks[n++] = pow(10.0, k);
        if (n < 2) {
            /* Less than a decade in view: 1-2-5 ticks inside it. */
            n = 0;
            for (int k = k0 - 1; k <= k1 && n < max; k++)
                for (int m = 1; m <= 5 && n < max; m = m == 1 ? 2 : m + 3) {
                    double v = m * pow(10.0, k);
                    if (v >= lo * (1 - 1e-9) && v <= hi * (1 + 1e-9)) ticks[n++] = v;
                }
        }
        return n;
    }
    double st = nice_step(hi - lo, target);
    if (step) *step = st;
    double first = ceil(lo / st - 1e-9) * st;
    for (double v = first; v <= hi + st * 1e-9 && n < max; v += st) {
        double t = fabs(v) < st * 1e-9 ? 0.0 : v;
        ticks[n++] = t;
    }
    return n;
}

void chart_axis_fit(const chart_axis *a, double dmin, double dmax, int target, double *lo,
                    double *hi) {
    if (a->fixed && a->max > a->min && (!a->log || a->min > 0)) {
        *lo = a->min;
        *hi = a->max;
        return;
    }
    if (!(dmax >= dmin)) { /* no data */
        dmin = a->log ? 1 : 0;
        dmax = a->log ? 10 : 1;
    }
    if (a->log) {
        if (dmin <= 0) dmin = dmax > 0 ? dmax * 1e-3 : 1;
        if (dmax <= dmin) dmax = dmin * 10;
        *lo = pow(10.0, floor(log10(dmin) + 1e-9));
        *hi = pow(10.0, ceil(log10(dmax) - 1e-9));
        if (*hi <= *lo) *hi = *lo * 10;
        return;
    }
    int nonneg = dmin >= 0, nonpos = dmax <= 0;
    if (a->from_zero) {
        if (dmin > 0) dmin = 0;
        if (dmax < 0) dmax = 0;
        /* A side of zero under 1 % of the other is a residue, not data to open the axis for
         * (a biaxial test's q starts a few pascals below zero from the servo: it opened a
         * -10 kPa band under a 40 kPa curve); the plot is clipped, so nothing shows there. */
        if (dmin < 0 && -dmin < 0.01 * dmax) dmin = 0;
        if (dmax > 0 && dmax < 0.01 * -dmin) dmax = 0;
    }
    if (dmax - dmin < 1e-12 * (fabs(dmax) + fabs(dmin)) || dmax == dmin) {
        double m = fabs(dmax) > 0 ? 0.1 * fabs(dmax) : 1;
        /* All data at one value: from zero, open the range away from zero only. */
        if (!(a->from_zero && nonneg)) dmin -= m;
        if (!(a->from_zero && nonpos && !nonneg)) dmax += m;
    }
    double pad = 0.04 * (dmax - dmin);
    double l = dmin - ((a->from_zero && dmin == 0) ? 0 : pad);
    double h = dmax + ((a->from_zero && dmax == 0) ? 0 : pad);
    double st = nice_step(h - l, target);
    *lo = floor(l / st + 1e-9) * st;
    *hi = ceil(h / st - 1e-9) * st;
}

void chart_tick_label(double v, int log, double step, char *buf, size_t n) {
    char tmp[64];
    if (log) {
        int k = (int)lround(log10(v));
        double back = pow(10.0, k);
        if (fabs(v - back) > 1e-6 * back) { /* a 2 or 5 between decades */
            snprintf(tmp, sizeof tmp, "%g", v);
        } else if (log == 1 && k >= -3 && k <= 4) {
            snprintf(tmp, sizeof tmp, "%.*f", k < 0 ? -k : 0, v);
        } else {
            snprintf(buf, n, k < 0 ? "10^{\xe2\x88\x92%d}" : "10^{%d}", k < 0 ? -k : k);
            return;
        }
    } else {
        /* As many decimals as the step needs (0.25 -> 2), the same for every tick. */
        int dec = 0;
        if (step > 0)
            while (dec < 6) {
                double sc = step * pow(10.0, dec);
                if (fabs(sc - round(sc)) <= 1e-6 * sc) break;
                dec++;
            }
        if (fabs(v) >= 1e6 || (step > 0 && step < 1e-6))
            snprintf(tmp, sizeof tmp, "%g", v);
        else
            snprintf(tmp, sizeof tmp, "%.*f", dec, v);
    }
    /* A typographic minus (U+2212) reads better than a hyphen. */
    if (tmp[0] == '-') {
        snprintf(buf, n, "\xe2\x88\x92%s", tmp + 1);
    } else {
        snprintf(buf, n, "%s", tmp);
    }
}
