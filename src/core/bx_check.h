/* bx_check.h - a biaxial scene's [check]s: each test's peak deviator stress, peak or residual
 * friction angle or dilatancy against the physics, written to checks.json in the same form as
 * a free scene's (probe_out.h), so the gallery page reads both alike.
 *
 * A check either gives expect and tolerance, or a Mohr-Coulomb envelope (friction_angle = phi
 * dphi, cohesion = c dc): then at each test's confining stress sigma3
 *
 *   peak_q:   q_peak = 2 (c cos phi + sigma3 sin phi) / (1 - sin phi)
 *             (the circle through sigma3 and sigma1 = sigma3 + q touching tau = c + sigma tan phi)
 *   peak_phi: the mobilized angle of that circle, sin phi_mob = q_peak / (2 sigma3 + q_peak)
 *             (the angle bx_summarize reports, (sigma1 - sigma3) / (sigma1 + sigma3))
 *
 *   env = difference, peak_q: the Moon's peak q less the Earth's at the same sigma3, where the
 *             two samples differ only by the adhesion: the envelope's cohesion share of the
 *             circle, dq_c = q_peak(c) - q_peak(0) = 2 c cos phi / (1 - sin phi)
 *
 * and the tolerance is the envelope's own scatter carried to the quantity to first order, the
 * two taken as independent: dq = sqrt((dq/dphi dphi)^2 + (dq/dc dc)^2), with
 *   dq/dc   = 2 cos phi / (1 - sin phi)
 *   dq/dphi = 2 (sigma3 cos phi + c (1 - sin phi)) / (1 - sin phi)^2   (per radian)
 *   dphi_mob = dq * 2 sigma3 / ((2 sigma3 + q)^2 cos phi_mob)
 *   (difference: d(dq_c)/dphi = 2 c / (1 - sin phi), d(dq_c)/dc = 2 cos phi / (1 - sin phi)).
 *
 * checks.json: {"scene", "checks": [{"name", "quantity", "env", "sigma3", "value", "expect",
 * "tolerance", "formula", "unit", "pass"}], "passed", "failed"}: one entry per test of the
 * check's environment (every environment when env is not given), or per confining stress for
 * env = ratio or difference (the first Moon test's quantity over, or less, the first Earth
 * test's at the same sigma3).
 * Values are SI: Pa for peak_q, degrees for the angles. */
#ifndef BX_CHECK_H
#define BX_CHECK_H

#include <stddef.h>

#include "bx_strength.h"
#include "scene.h"

/* q_peak of the envelope (phi in degrees, c and sigma3 in Pa), and its first-order scatter
 * for the envelope's scatters dphi (degrees) and dc (Pa). */
double bx_check_mc_peak_q(double sigma3, double phi_deg, double c);
double bx_check_mc_peak_q_scatter(double sigma3, double phi_deg, double c, double dphi_deg,
                                  double dc);

/* The cohesion's share of q_peak, 2 c cos phi / (1 - sin phi), and its first-order scatter. */
double bx_check_mc_cohesion_share(double phi_deg, double c);
double bx_check_mc_cohesion_share_scatter(double phi_deg, double c, double dphi_deg, double dc);

/* The mobilized friction angle (degrees) of a peak q at sigma3: sin phi = q / (2 sigma3 + q). */
double bx_check_phi_mob_deg(double sigma3, double q);

/* What the check expects of a test at sigma3 and with what tolerance: from its envelope, or
 * its own expect and tolerance. */
void bx_check_expect(const scene_check *c, double sigma3, double *expect, double *tolerance);

/* The check's quantity in a test's summary (SI). */
double bx_check_value(const scene_check *c, const bx_summary *sum);

/* Evaluate s's checks over the tests (sum[t] ran in environment env[t]) and write them to path;
 * *n_failed counts the entries that failed or could not be evaluated (a ratio without both
 * environments). 0 or -1 with err (the file could not be written). */
int bx_check_write(const char *path, const scene *s, const bx_summary *sum, const char *const *env,
                   int n_tests, int *n_entries, int *n_failed, char *err, size_t errlen);

#endif
