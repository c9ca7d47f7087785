/* probe_wall.c - the slope of a print's walls (probe_wall.h). */
#include "probe_wall.h"

#include <math.h>

/* The mean of the samples h[a..b) that hold grains; NAN if none does. */
static double mean_of(const double *h, int a, int b) {
    double s = 0.0;
    int m = 0;
    for (int k = a; k < b; k++)
        if (!isnan(h[k])) s += h[k], m++;
    return m ? s / m : NAN;
}

/* Position of the level between samples a and b (heights ha, hb on either side of it). */
static double between(const double *xs, const double *h, int a, int b, double level) {
    return xs[a] + (xs[b] - xs[a]) * (level - h[a]) / (h[b] - h[a]);
}

/* One wall over the samples from the floor end `from` to the rim end `to` (either order):
 * its slope (deg), or NAN when lower than min_height or not crossed. */
static double wall_slope(const double *xs, const double *h, int from, int to, double min_height) {
    const int dir = to > from ? 1 : -1, n = (to - from) * dir + 1, q = n / 4 > 0 ? n / 4 : 1;
    const double F = dir > 0 ? mean_of(h, from, from + q) : mean_of(h, from - q + 1, from + 1);
    const double R = dir > 0 ? mean_of(h, to - q + 1, to + 1) : mean_of(h, to, to + q);
    const double H = R - F;
    if (!(H >= min_height) || !(H > 0)) return NAN;
    const double top_level = F + 0.8 * H, foot_level = F + 0.2 * H;
    int prev = -1, top = -1;
    for (int k = from; k != to + dir && top < 0; k += dir) {
        if (isnan(h[k])) continue;
        if (h[k] >= top_level && prev >= 0) top = k;
        else prev = k;
    }
    if (top < 0) return NAN;
    const double x_top = between(xs, h, prev, top, top_level);
    /* back from the top towards the floor: the first sample at or below the foot's level */
    int above = top, foot = -1;
    for (int k = top - dir; k != from - dir && foot < 0; k -= dir) {
        if (isnan(h[k])) continue;
        if (h[k] <= foot_level) foot = k;
        else above = k;
    }
    if (foot < 0) return NAN;
    const double x_foot = between(xs, h, foot, above, foot_level);
    return atan2(0.6 * H, fabs(x_top - x_foot)) * 180.0 / M_PI;
}

double probe_wall_angle(const probe_view *v, double x0, double x1, int nb, double min_height,
                        double *scratch) {
    if (nb < 8 || !(x1 > x0)) return NAN;
    const double w = (x1 - x0) / nb;
    double *h = scratch, *xs = scratch + nb;
    for (int k = 0; k < nb; k++) {
        xs[k] = x0 + (k + 0.5) * w;
        h[k] = probe_height_at(v, xs[k]);
    }
    const int mid = nb / 2;
    const double a = wall_slope(xs, h, mid - 1, 0, min_height),
                 b = wall_slope(xs, h, mid, nb - 1, min_height);
    if (isnan(a)) return b;
    return isnan(b) ? a : 0.5 * (a + b);
}
