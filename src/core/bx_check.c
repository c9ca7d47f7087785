/* bx_check.c - a biaxial scene's checks against the Mohr-Coulomb envelope (see bx_check.h). */
#include "bx_check.h"

#include <cJSON.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "io_atomic.h"

#define DEG (M_PI / 180.0)

double bx_check_mc_peak_q(double sigma3, double phi_deg, double c) {
    const double s = sin(phi_deg * DEG), co = cos(phi_deg * DEG);
    return 2.0 * (c * co + sigma3 * s) / (1.0 - s);
}

double bx_check_mc_peak_q_scatter(double sigma3, double phi_deg, double c, double dphi_deg,
                                  double dc) {
    const double s = sin(phi_deg * DEG), co = cos(phi_deg * DEG), m = 1.0 - s;
    const double dq_dc = 2.0 * co / m;
    const double dq_dphi = 2.0 * (sigma3 * co + c * m) / (m * m); /* per radian */
    return hypot(dq_dphi * dphi_deg * DEG, dq_dc * dc);
}

double bx_check_mc_cohesion_share(double phi_deg, double c) {
    return 2.0 * c * cos(phi_deg * DEG) / (1.0 - sin(phi_deg * DEG));
}

double bx_check_mc_cohesion_share_scatter(double phi_deg, double c, double dphi_deg, double dc) {
    const double m = 1.0 - sin(phi_deg * DEG);
    return hypot(2.0 * c / m * dphi_deg * DEG, 2.0 * cos(phi_deg * DEG) / m * dc);
}

double bx_check_phi_mob_deg(double sigma3, double q) { return asin(q / (2.0 * sigma3 + q)) / DEG; }

void bx_check_expect(const scene_check *c, double sigma3, double *expect, double *tolerance) {
    if (isnan(c->friction_angle[0])) {
        *expect = c->expect;
        *tolerance = c->tolerance;
        return;
    }
    const double phi = c->friction_angle[0], coh = c->cohesion[0];
    if (!strcmp(c->env, "difference")) {
        *expect = bx_check_mc_cohesion_share(phi, coh);
        *tolerance =
            bx_check_mc_cohesion_share_scatter(phi, coh, c->friction_angle[1], c->cohesion[1]);
        return;
    }
    const double q = bx_check_mc_peak_q(sigma3, phi, coh);
    const double dq =
        bx_check_mc_peak_q_scatter(sigma3, phi, coh, c->friction_angle[1], c->cohesion[1]);
    if (c->quantity == CHECK_Q_PEAK_Q) {
        *expect = q;
        *tolerance = dq;
        return;
    }
    /* peak_phi: d(phi_mob)/dq from sin phi_mob = q / (2 sigma3 + q) */
    const double phim = bx_check_phi_mob_deg(sigma3, q);
    *expect = phim;
    *tolerance =
        dq * 2.0 * sigma3 / ((2.0 * sigma3 + q) * (2.0 * sigma3 + q) * cos(phim * DEG)) / DEG;
}

double bx_check_value(const scene_check *c, const bx_summary *sum) {
    switch (c->quantity) {
    case CHECK_Q_PEAK_Q: return sum->peak_q;
    case CHECK_Q_PEAK_PHI: return sum->peak_phi_deg;
    case CHECK_Q_RESIDUAL_PHI: return sum->residual_phi_deg;
    case CHECK_Q_MAX_DILATANCY: return sum->max_dilatancy_deg;
    default: return NAN;
    }
}

static const char *const quantity_name[] = {"peak_q", "peak_phi", "residual_phi", "max_dilatancy"};

static cJSON *num(double v) { return isfinite(v) ? cJSON_CreateNumber(v) : cJSON_CreateNull(); }

static void add_entry(cJSON *arr, const scene_check *c, const char *env, double sigma3,
                      double value, double expect, double tol, const char *unit, int *n_failed) {
    const int pass = isfinite(value) && isfinite(expect) && fabs(value - expect) <= tol;
    if (!pass) (*n_failed)++;
    cJSON *o = cJSON_CreateObject();
    const int nq = (int)(sizeof quantity_name / sizeof quantity_name[0]);
    const char *q = c->quantity >= 0 && c->quantity < nq ? quantity_name[c->quantity] : "";
    cJSON_AddStringToObject(o, "name", c->name[0] ? c->name : q);
    cJSON_AddStringToObject(o, "quantity", q);
    cJSON_AddStringToObject(o, "env", env);
    cJSON_AddItemToObject(o, "sigma3", num(sigma3));
    cJSON_AddItemToObject(o, "value", num(value));
    cJSON_AddItemToObject(o, "expect", num(expect));
    cJSON_AddItemToObject(o, "tolerance", num(tol));
    cJSON_AddStringToObject(o, "formula", c->formula);
    cJSON_AddStringToObject(o, "unit", unit);
    cJSON_AddBoolToObject(o, "pass", pass);
    cJSON_AddItemToArray(arr, o);
}

/* The first test at sigma3 in an environment whose name starts with prefix ("moon" finds
 * moon and moon_no_vdw), or -1. */
static int test_of(const bx_summary *sum, const char *const *env, int n, const char *prefix,
                   double sigma3) {
    for (int t = 0; t < n; t++)
        if (!strncmp(env[t], prefix, strlen(prefix)) && sum[t].sigma3 == sigma3) return t;
    return -1;
}

/* One check over the tests: its entries appended to arr. */
static void eval_check(cJSON *arr, const scene_check *c, const bx_summary *sum,
                       const char *const *env, int n, int *n_entries, int *n_failed) {
    const char *unit = c->quantity == CHECK_Q_PEAK_Q ? "Pa" : "deg";
    const int ratio = !strcmp(c->env, "ratio");
    if (ratio || !strcmp(c->env, "difference")) {
        const char *u = ratio ? "" : unit;
        int any = 0;
        for (int t = 0; t < n; t++) { /* each confining stress of the Earth's tests */
            if (strncmp(env[t], "earth", 5) || test_of(sum, env, n, "earth", sum[t].sigma3) != t)
                continue;
            const int m = test_of(sum, env, n, "moon", sum[t].sigma3);
            const double vm = m < 0 ? NAN : bx_check_value(c, &sum[m]),
                         ve = bx_check_value(c, &sum[t]);
            double e, tol;
            bx_check_expect(c, sum[t].sigma3, &e, &tol);
            add_entry(arr, c, c->env, sum[t].sigma3, ratio ? vm / ve : vm - ve, e, tol, u,
                      n_failed);
            (*n_entries)++;
            any = 1;
        }
        if (!any) { /* no Earth test: the comparison cannot be made, and says so */
            add_entry(arr, c, c->env, NAN, NAN, NAN, NAN, u, n_failed);
            (*n_entries)++;
        }
        return;
    }
    int any = 0;
    for (int t = 0; t < n; t++) {
        if (c->env[0] && strcmp(c->env, env[t])) continue;
        double e, tol;
        bx_check_expect(c, sum[t].sigma3, &e, &tol);
        add_entry(arr, c, env[t], sum[t].sigma3, bx_check_value(c, &sum[t]), e, tol, unit,
                  n_failed);
        (*n_entries)++;
        any = 1;
    }
    if (!any) { /* the scene has no test in the check's environment */
        add_entry(arr, c, c->env, NAN, NAN, c->expect, c->tolerance, unit, n_failed);
        (*n_entries)++;
    }
}

int bx_check_write(const char *path, const scene *s, const bx_summary *sum, const char *const *env,
                   int n_tests, int *n_entries, int *n_failed, char *err, size_t errlen) {
    *n_failed = *n_entries = 0;
    cJSON *root = cJSON_CreateObject();
    cJSON_AddStringToObject(root, "scene", s->name);
    cJSON *arr = cJSON_AddArrayToObject(root, "checks");
    for (int i = 0; i < s->n_checks; i++)
        eval_check(arr, &s->checks[i], sum, env, n_tests, n_entries, n_failed);
    cJSON_AddNumberToObject(root, "passed", *n_entries - *n_failed);
    cJSON_AddNumberToObject(root, "failed", *n_failed);
    return io_write_json(path, root, err, errlen);
}
