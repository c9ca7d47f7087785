/* chart_axis.h - ranges, ticks and tick labels (internal to the chart module). */
#ifndef CHART_AXIS_H
#define CHART_AXIS_H

#include "chart.h"

/* The axis range to show for data in [dmin, dmax] (dmax < dmin: no data): a's fixed range,
 * or the data padded and rounded out to nice ticks (decades on a log axis). A from-zero axis
 * ignores a side of zero under 1 % of the other (a residue, not data). */
void chart_axis_fit(const chart_axis *a, double dmin, double dmax, int target, double *lo,
                    double *hi);
/* Tick label text (UTF-8 with ^{} markup). log: 0 linear, 1 log as plain numbers where
 * they are short, 2 log always as powers of ten. */
void chart_tick_label(double v, int log, double step, char *buf, size_t n);

#endif
