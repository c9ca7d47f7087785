/* chart_axis.h - ranges, ticks and tick labels (internal to the chart module). */
#ifndef CHART_AXIS_H
#define CHART_AXIS_H

#include "chart.h"

/* The axis range to show for data in [dmin, dmax] (dmax < dmin: no data): a's fixed range,
 * or the data padded and rounded out to nice ticks (decades on a log axis). */
void chart_axis_fit(const chart_axis *a, double dmin, double dmax, int target, double *lo,
                    double *hi);
/* The data range [*lo, *hi] a from-zero axis should make room for, given data in
 * [dmin, dmax]: a dip below zero smaller than frac of the top is a residue (a servo's few
 * pascals either side of zero at the start of a test), not data, so the range starts at zero;
 * and the top is at least min_span, so a curve that has not risen yet gets a readable axis. */
void chart_axis_residue_range(double dmin, double dmax, double min_span, double frac, double *lo, double *hi);
/* Tick label text (UTF-8 with ^{} markup). log: 0 linear, 1 log as plain numbers where
 * they are short, 2 log always as powers of ten. */
void chart_tick_label(double v, int log, double step, char *buf, size_t n);

#endif
