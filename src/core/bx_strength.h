/* bx_strength.h - what a biaxial test's curves say: the peak, the residual state, the
 * dilatancy, and the Mohr-Coulomb envelope over several confining stresses
 * (docs/model.md, step 5). */
#ifndef BX_STRENGTH_H
#define BX_STRENGTH_H

#include "bx_test.h"

/* Width of the centred moving average the peak is taken on (axial strain). */
#define BX_PEAK_WINDOW 0.005

typedef struct {
    double sigma3;              /* the test's confining stress (Pa) */
    double void_ratio_initial;
    double peak_q;              /* max deviator stress (Pa), on the curve averaged over
                                 * BX_PEAK_WINDOW of axial strain */
    double peak_axial_strain;
    double peak_phi_deg;        /* mobilised friction angle at the peak */
    double peak_s, peak_t;      /* (sigma1 + sigma3) / 2 and (sigma1 - sigma3) / 2 there */
    double residual_phi_deg;    /* mean over the last tenth of the axial strain range */
    double residual_q;
    double max_dilatancy_deg;   /* max over the curve of psi, sin psi = -r / (2 - r) with
                                 * r = d(eps_v)/d(eps_a) over a window of 1 % axial strain */
} bx_summary;

void bx_summarize(const bx_row *rows, int n, double sigma3, double void_ratio_initial,
                  bx_summary *out);

typedef struct {
    double friction_angle_deg;  /* phi from sin(phi) = slope */
    double cohesion;            /* c = intercept / cos(phi), Pa */
    double fit_r2;
    int n;
} bx_envelope;

/* Least-squares fit of t = s sin(phi) + c cos(phi) through (s_k, t_k), each point weighted
 * by 1 / s_k^2: the envelope regolith reports. Why weighted: a test's peak scatters
 * by about the same angle at every confining stress, so the scatter of t grows in proportion
 * to s; weighting each point by the inverse of its variance is then the best linear
 * estimate, where equal weights let the noise of the highest stress decide the intercept
 * (measured: Earth, 6000 disks, 2.5-20 kPa: c = 0.35 kPa unweighted, 0.06 weighted).
 * Returns 0, or -1 when fewer than two points or the slope is not below 1. */
int bx_mohr_coulomb(const double *s, const double *t, int n, bx_envelope *out);
/* The same with equal weights (ordinary least squares), reported beside it. */
int bx_mohr_coulomb_unweighted(const double *s, const double *t, int n, bx_envelope *out);

#endif
