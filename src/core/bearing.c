/* bearing.c - the bearing capacity equation of a strip footing (bearing.h). */
#include "bearing.h"

#include <math.h>

void bearing_factors_at(double phi_deg, bearing_factors *f) {
    const double phi = phi_deg * M_PI / 180, t = tan(phi), k = tan(M_PI / 4 + phi / 2);
    f->n_q = exp(M_PI * t) * k * k;
    /* N_c = (N_q - 1) / tan(phi) tends to 2 + pi (Prandtl's cohesive solution) as phi -> 0 */
    f->n_c = phi_deg > 1e-6 ? (f->n_q - 1) / t : 2 + M_PI;
    f->n_g_vesic = 2 * (f->n_q + 1) * t;
    f->n_g_meyerhof = (f->n_q - 1) * tan(1.4 * phi);
    f->n_g_hansen = 1.5 * (f->n_q - 1) * t;
}

void bearing_surface(double c, double phi_deg, double gamma, double B, bearing_capacity *q) {
    bearing_factors f, l;
    bearing_factors_at(phi_deg, &f);
    const double g = 0.5 * gamma * B;
    q->vesic = c * f.n_c + g * f.n_g_vesic;
    q->meyerhof = c * f.n_c + g * f.n_g_meyerhof;
    q->hansen = c * f.n_c + g * f.n_g_hansen;
    q->low = fmin(q->vesic, fmin(q->meyerhof, q->hansen));
    q->high = fmax(q->vesic, fmax(q->meyerhof, q->hansen));
    /* Terzaghi's local shear: c* = 2c/3, tan phi* = 2 tan phi / 3 */
    const double phl = atan(2 * tan(phi_deg * M_PI / 180) / 3) * 180 / M_PI;
    bearing_factors_at(phl, &l);
    const double cl = 2 * c / 3;
    q->local = cl * l.n_c + g * l.n_g_vesic;
    q->local_low = cl * l.n_c + g * fmin(l.n_g_vesic, fmin(l.n_g_meyerhof, l.n_g_hansen));
}
