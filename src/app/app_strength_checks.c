/* app_strength_checks.c - the shear box card's checks.json: what the law says of the envelopes
 * tau = c + sigma_n tan(phi) that `regolith strength` fitted, in the format of a run's checks
 * (name, env, value, expect, tolerance, unit, formula, pass) that the gallery page shows.
 *
 * - Earth: no adhesion, so no cohesion: c = 0 within two standard errors of the fit.
 * - The Moon: van der Waals adhesion gives the grains a cohesion: c above zero by more than
 *   two standard errors.
 * - The Moon's friction angle on the box's horizontal plane against the biaxial test of the
 *   same material at the same void ratio (docs/strength.md, "Against the biaxial test": e0 =
 *   0.325, D = 1e-8 m, phi = 56.5 deg): plane-strain plasticity (Davis 1968) puts the box's
 *   angle between atan(sin phi) (constant volume) and phi (dilation angle = phi); the band is
 *   widened by two standard errors of the box's own fit.
 * - The Earth's friction angle likewise, against the biaxial test of the same grains without
 *   adhesion at the void ratio the Earth's box consolidates to (e0 = 0.30: the Earth's lid
 *   compacts the loose block from the bed's 0.34, docs/strength.md; phi = 35.8 deg). */
#include <cJSON.h>
#include <math.h>
#include <stdio.h>
#include <string.h>

#include "app_strength.h"
#include "io_atomic.h"

#define PI 3.14159265358979323846
/* The biaxial envelopes at the boxes' void ratios (docs/strength.md, "The biaxial
 * cross-check"): the Moon's at e0 = 0.325, the Earth's at e0 = 0.30. */
#define BIAXIAL_PHI_DEG       56.5
#define BIAXIAL_PHI_EARTH_DEG 35.8

static void add(cJSON *arr, const char *name, const char *env, double value, double expect,
                double tol, const char *unit, const char *formula, int pass) {
    cJSON *c = cJSON_CreateObject();
    cJSON_AddStringToObject(c, "name", name);
    cJSON_AddStringToObject(c, "env", env);
    cJSON_AddNumberToObject(c, "value", value);
    cJSON_AddNumberToObject(c, "expect", expect);
    cJSON_AddNumberToObject(c, "tolerance", tol);
    cJSON_AddStringToObject(c, "unit", unit);
    cJSON_AddStringToObject(c, "formula", formula);
    cJSON_AddBoolToObject(c, "pass", pass);
    cJSON_AddItemToArray(arr, c);
}

/* Davis (1968): the box's plane mobilises tan(phi_ds) between sin(phi) and tan(phi) of the
 * biaxial phi; the band's middle and half-width widened by two of the fit's standard errors. */
static void davis_check(cJSON *arr, const char *name, const strength_result *e, double phi,
                        double e0) {
    char f[320];
    const double lo = atan(sin(phi * PI / 180)) * 180 / PI, hi = phi,
                 tol = 0.5 * (hi - lo) + 2 * e->friction_angle_se;
    snprintf(f, sizeof f,
             "Davis 1968: tan phi_box between sin phi and tan phi of the biaxial test at the "
             "box's void ratio (phi = %.1f deg, e0 = %.3g): %.1f to %.1f deg, with 2 standard "
             "errors",
             hi, e0, lo, hi);
    add(arr, name, e->env, e->friction_angle, 0.5 * (lo + hi), tol, "deg", f,
        fabs(e->friction_angle - 0.5 * (lo + hi)) <= tol);
}

int app_strength_checks(const strength_result *r, int n, const char *dir, char *err,
                        size_t errlen) {
    cJSON *root = cJSON_CreateObject(), *arr = cJSON_AddArrayToObject(root, "checks");
    char f[320];
    for (int k = 0; k < n; k++) {
        const strength_result *e = &r[k];
        const double c2 = 2 * e->cohesion_se;
        if (!strcmp(e->env, "earth")) {
            snprintf(f, sizeof f,
                     "tau = c + sigma tan phi fitted at %d normal stresses: no adhesion on Earth, "
                     "c = 0 within 2 standard errors",
                     e->n);
            add(arr, "Earth: no cohesion", e->env, e->cohesion, 0, c2, "Pa", f,
                fabs(e->cohesion) <= c2);
            davis_check(arr, "Earth: friction angle on the box's plane", e,
                        BIAXIAL_PHI_EARTH_DEG, 0.30);
        } else if (!strcmp(e->env, "moon")) {
            snprintf(f, sizeof f,
                     "tau = c + sigma tan phi fitted at %d normal stresses: van der Waals "
                     "adhesion, c above 0 by more than 2 standard errors (%.3g Pa)",
                     e->n, c2);
            add(arr, "Moon: a cohesion (beyond 2 standard errors of 0)", e->env, e->cohesion, 0,
                c2, "Pa", f, e->cohesion > c2);
            davis_check(arr, "Moon: friction angle on the box's plane", e, BIAXIAL_PHI_DEG,
                        0.325);
        }
    }
    char path[1100];
    snprintf(path, sizeof path, "%s/checks.json", dir);
    return io_write_json(path, root, err, errlen);
}
