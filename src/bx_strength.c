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
    for (int i = 0; i < n; i++) {
        if (rows[i].q > o->peak_q) {
            o->peak_q = rows[i].q;
            o->peak_axial_strain = rows[i].axial_strain;
            o->peak_phi_deg = rows[i].phi_mobilized_deg;
            o->peak_s = 0.5 * (rows[i].sigma1 + rows[i].sigma3);
            o->peak_t = 0.5 * (rows[i].sigma1 - rows[i].sigma3);
        }
    }
    const double eps_end = rows[n - 1].axial_strain;
    double sphi = 0.0, sq = 0.0;
    int k = 0;
    for (int i = 0; i < n; i++) {
        if (rows[i].axial_strain >= 0.9 * eps_end) {
            sphi += rows[i].phi_mobilized_deg;
            sq += rows[i].q;
            k++;
        }
    }
    o->residual_phi_deg = k ? sphi / k : rows[n - 1].phi_mobilized_deg;
    o->residual_q = k ? sq / k : rows[n - 1].q;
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

int bx_mohr_coulomb(const double *s, const double *t, int n, bx_envelope *out) {
    out->n = n;
    out->friction_angle_deg = out->cohesion = out->fit_r2 = NAN;
    if (n < 2) return -1;
    double ms = 0, mt = 0;
    for (int i = 0; i < n; i++) {
        ms += s[i];
        mt += t[i];
    }
    ms /= n;
    mt /= n;
    double sxx = 0, sxy = 0, syy = 0;
    for (int i = 0; i < n; i++) {
        sxx += (s[i] - ms) * (s[i] - ms);
        sxy += (s[i] - ms) * (t[i] - mt);
        syy += (t[i] - mt) * (t[i] - mt);
    }
    if (!(sxx > 0)) return -1;
    double a = sxy / sxx, b = mt - a * ms;
    if (!(a < 1.0) || !(a > -1.0)) return -1;
    double phi = asin(a);
    out->friction_angle_deg = phi * 180.0 / M_PI;
    out->cohesion = b / cos(phi);
    double ssr = 0;
    for (int i = 0; i < n; i++) {
        double d = t[i] - (a * s[i] + b);
        ssr += d * d;
    }
    out->fit_r2 = syy > 0 ? 1.0 - ssr / syy : 1.0;
    return 0;
}
