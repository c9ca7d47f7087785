/* bx_strength.c - see bx_strength.h. */
#include "bx_strength.h"

#include <math.h>

void bx_summarize(const bx_row *rows, int n, double sigma3, double e_init, bx_summary *o) {
    o->sigma3 = sigma3;
    o->void_ratio_initial = e_init;
    o->peak_q = -INFINITY;
    o->peak_axial_strain = o->peak_phi_deg = o->peak_s = o->peak_t = 0.0;
    o->residual_phi_deg = o->residual_q = o->max_dilatancy_deg = 0.0;
    if (n <= 0) return;
    /* The peak of the curve averaged over a centred window of BX_PEAK_WINDOW axial strain:
     * the raw q carries the small drops and recoveries of individual rearrangements, and the
     * largest raw value overstates the peak by picking the luckiest of them. */
    int lo = 0, hi = 0;
    double sq = 0.0, s1 = 0.0, s3 = 0.0;
    for (int i = 0; i < n; i++) {
        const double e = rows[i].axial_strain;
        while (hi < n && rows[hi].axial_strain <= e + 0.5 * BX_PEAK_WINDOW) {
            sq += rows[hi].q;
            s1 += rows[hi].sigma1;
            s3 += rows[hi].sigma3;
            hi++;
        }
        while (rows[lo].axial_strain < e - 0.5 * BX_PEAK_WINDOW) {
            sq -= rows[lo].q;
            s1 -= rows[lo].sigma1;
            s3 -= rows[lo].sigma3;
            lo++;
        }
        const int k = hi - lo;
        const double q = sq / k;
        if (q > o->peak_q) {
            const double m1 = s1 / k, m3 = s3 / k;
            o->peak_q = q;
            o->peak_axial_strain = e;
            o->peak_phi_deg = asin((m1 - m3) / (m1 + m3)) * 180.0 / M_PI;
            o->peak_s = 0.5 * (m1 + m3);
            o->peak_t = 0.5 * (m1 - m3);
        }
    }
    const double eps_end = rows[n - 1].axial_strain;
    double sphi = 0.0, sqr = 0.0;
    int k = 0;
    for (int i = 0; i < n; i++) {
        if (rows[i].axial_strain >= 0.9 * eps_end) {
            sphi += rows[i].phi_mobilized_deg;
            sqr += rows[i].q;
            k++;
        }
    }
    o->residual_phi_deg = k ? sphi / k : rows[n - 1].phi_mobilized_deg;
    o->residual_q = k ? sqr / k : rows[n - 1].q;
    /* Dilatancy from the slope of eps_v against eps_a over a 1 % strain window. */
    double best = -INFINITY;
    int j = 0;
    for (int i = 0; i < n; i++) {
        while (j < n && rows[j].axial_strain - rows[i].axial_strain < 0.01) j++;
        if (j >= n) break;
        double de = rows[j].axial_strain - rows[i].axial_strain;
        double r = (rows[j].volumetric_strain - rows[i].volumetric_strain) / de;
        double sp = -r / (2.0 - r);
        if (sp > 1.0) sp = 1.0;
        if (sp < -1.0) sp = -1.0;
        double psi = asin(sp) * 180.0 / M_PI;
        if (psi > best) best = psi;
    }
    o->max_dilatancy_deg = isfinite(best) ? best : 0.0;
}

static int fit(const double *s, const double *t, int n, int weighted, bx_envelope *out) {
    out->n = n;
    out->friction_angle_deg = out->cohesion = out->fit_r2 = NAN;
    if (n < 2) return -1;
    double W = 0, ms = 0, mt = 0;
    for (int i = 0; i < n; i++) {
        if (!(s[i] > 0)) return -1;
        const double wi = weighted ? 1.0 / (s[i] * s[i]) : 1.0;
        W += wi;
        ms += wi * s[i];
        mt += wi * t[i];
    }
    ms /= W;
    mt /= W;
    double sxx = 0, sxy = 0, syy = 0;
    for (int i = 0; i < n; i++) {
        const double wi = weighted ? 1.0 / (s[i] * s[i]) : 1.0;
        sxx += wi * (s[i] - ms) * (s[i] - ms);
        sxy += wi * (s[i] - ms) * (t[i] - mt);
        syy += wi * (t[i] - mt) * (t[i] - mt);
    }
    if (!(sxx > 0)) return -1;
    double a = sxy / sxx, b = mt - a * ms;
    if (!(a < 1.0) || !(a > -1.0)) return -1;
    double phi = asin(a);
    out->friction_angle_deg = phi * 180.0 / M_PI;
    out->cohesion = b / cos(phi);
    double ssr = 0;
    for (int i = 0; i < n; i++) {
        const double wi = weighted ? 1.0 / (s[i] * s[i]) : 1.0;
        double d = t[i] - (a * s[i] + b);
        ssr += wi * d * d;
    }
    out->fit_r2 = syy > 0 ? 1.0 - ssr / syy : 1.0;
    return 0;
}

int bx_mohr_coulomb(const double *s, const double *t, int n, bx_envelope *out) {
    return fit(s, t, n, 1, out);
}

int bx_mohr_coulomb_unweighted(const double *s, const double *t, int n, bx_envelope *out) {
    return fit(s, t, n, 0, out);
}
