/* bx_strength.h - what a biaxial test's curves say: the peak, the residual state, the
 * dilatancy, and the Mohr-Coulomb envelope over several confining stresses
 * (MODEL.md "The biaxial test", step 5). */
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

/* Least-squares fit of t = s sin(phi) + c cos(phi) through (s_k, t_k). Returns 0, or -1
 * when fewer than two points or the slope is not below 1. */
int bx_mohr_coulomb(const double *s, const double *t, int n, bx_envelope *out);

#endif
