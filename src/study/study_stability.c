/* study_stability.c - see study_stability.h: amplification matrices of the integrators on a
 * single spring, the same integrators run on a dem_world with the core's force stage, and
 * the growth of a dense packing's kinetic energy against omega dt. */
#include "study_stability.h"

#include <complex.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "dem_integrators.h"
#include "dem_rng.h"
#include "dem_timestep.h"

const char *study_method_name(study_method m) {
    switch (m) {
    case STUDY_EULER: return "explicit Euler";
    case STUDY_SEMI_IMPLICIT: return "semi-implicit Euler";
    case STUDY_LEAPFROG: return "velocity Verlet (leapfrog, core)";
    case STUDY_VERLET_IMPLICIT: return "Verlet, implicit dashpot";
    default: return "?";
    }
}

const char *study_method_key(study_method m) {
    switch (m) {
    case STUDY_EULER: return "euler";
    case STUDY_SEMI_IMPLICIT: return "semi_implicit";
    case STUDY_LEAPFROG: return "leapfrog";
    case STUDY_VERLET_IMPLICIT: return "verlet_implicit_dashpot";
    default: return "?";
    }
}

/* One step of the recurrence of method m on x'' = -x - 2 zeta x' (omega = 1). For the
 * leapfrog, v is the stored half-step velocity. */
static void spring_step(study_method m, double h, double zeta, double *x, double *v) {
    const double x0 = *x, v0 = *v;
    switch (m) {
    case STUDY_EULER:
        *x = x0 + h * v0;
        *v = v0 + h * (-x0 - 2.0 * zeta * v0);
        break;
    case STUDY_SEMI_IMPLICIT:
    case STUDY_LEAPFROG: {
        const double v1 = v0 + h * (-x0 - 2.0 * zeta * v0);
        *v = v1;
        *x = x0 + h * v1;
        break;
    }
    case STUDY_VERLET_IMPLICIT: {
        /* a(t) uses v(t): the state carries the full-step velocity */
        const double vh = v0 + 0.5 * h * (-x0 - 2.0 * zeta * v0);
        const double x1 = x0 + h * vh;
        *x = x1;
        *v = (vh - 0.5 * h * x1) / (1.0 + zeta * h);
        break;
    }
    default: break;
    }
}

void study_spring_matrix(study_method m, double h, double zeta, double M[2][2]) {
    /* Columns are the images of (1, 0) and (0, 1): the recurrence is linear. */
    for (int c = 0; c < 2; c++) {
        double x = c == 0, v = c == 1;
        spring_step(m, h, zeta, &x, &v);
        M[0][c] = x;
        M[1][c] = v;
    }
}

double study_spring_radius(study_method m, double h, double zeta) {
    double M[2][2];
    study_spring_matrix(m, h, zeta, M);
    const double tr = M[0][0] + M[1][1], det = M[0][0] * M[1][1] - M[0][1] * M[1][0];
    const double complex disc = csqrt(0.25 * tr * tr - det + 0.0 * I);
    const double a = cabs(0.5 * tr + disc), b = cabs(0.5 * tr - disc);
    return a > b ? a : b;
}

double study_spring_limit_theory(study_method m, double zeta) {
    switch (m) {
    case STUDY_EULER: return 2.0 * zeta;
    case STUDY_SEMI_IMPLICIT:
    case STUDY_LEAPFROG: return 2.0 * (sqrt(1.0 + zeta * zeta) - zeta);
    case STUDY_VERLET_IMPLICIT: return 2.0;
    default: return 0.0;
    }
}

double study_spring_limit_matrix(study_method m, double zeta) {
    const double tol = 1e-12;
    /* Scan up from small h for the first unstable step, then bisect. */
    double lo = 0.0, hi = -1.0;
    for (double h = 1e-3; h <= 8.0; h += 1e-3) {
        if (study_spring_radius(m, h, zeta) > 1.0 + tol) {
            hi = h;
            break;
        }
        lo = h;
    }
    if (hi < 0) return 8.0;
    if (lo == 0.0) return 0.0;
    for (int k = 0; k < 60; k++) {
        const double mid = 0.5 * (lo + hi);
        if (study_spring_radius(m, mid, zeta) > 1.0 + tol) hi = mid; else lo = mid;
    }
    return 0.5 * (lo + hi);
}

double study_spring_run(study_method m, double h, double zeta, int steps) {
    double x = 1.0, v = 0.0, logsum = 0.0;
    int counted = 0;
    for (int k = 0; k < steps; k++) {
        const double n0 = sqrt(x * x + v * v);
        spring_step(m, h, zeta, &x, &v);
        const double n1 = sqrt(x * x + v * v);
        if (!(n1 > 0.0) || !isfinite(n1)) return n1 > 0.0 ? INFINITY : 0.0;
        if (k >= steps / 2) {
            logsum += log(n1 / n0);
            counted++;
        }
        x /= n1;
        v /= n1;
    }
    return counted ? exp(logsum / counted) : 1.0;
}

/* --- the world: force stage of the core, another integrator (dem_integrators.h) ------- */

int study_world_step(dem_world *w, study_method m) {
    return dem_world_step_with(w, m == STUDY_EULER ? DEM_INTEG_EULER : DEM_INTEG_LEAPFROG);
}

/* --- a single spring in the world ------------------------------------------------------ */

dem_world *study_spring_world(double kn, double zeta_n, double kick) {
    dem_world *w = dem_world_create(1);
    if (!w) return NULL;
    const double r = 1e-3, rho = 2650.0, g = 9.81;
    dem_material *mat = dem_world_edit_material(w);
    mat->density = rho;
    mat->kn = kn;
    mat->ks = 0.5 * kn;
    mat->mu = 0.0;
    mat->beta = 0.0;
    mat->zeta_r = 1.0;
    mat->rolling = 0;
    mat->zeta_n = zeta_n;
    dem_world_edit_env(w)->gy = -g;
    const double m = rho * M_PI * r * r, d0 = m * g / kn;
    /* The wall at y = -r puts the disk's centre near 0: its position then carries the small
     * displacement to the last bit of the overlap the contact law computes. */
    if (dem_world_add(w, 0.0, -d0 * (1.0 + kick), r, 0.0, 0.0, 0.0) < 0 ||
        dem_world_add_wall(w, -1.0, -r, 1.0, -r) < 0) {
        dem_world_destroy(w);
        return NULL;
    }
    dem_wall *floor = dem_world_edit_wall(w, 0);
    floor->kn = kn;
    floor->ks = 0.5 * kn;
    floor->mu = 0.0;
    floor->rolling = 0;
    dem_world_set_overlap_limit(w, 0.9); /* the study watches the growth itself */
    dem_world_set_energy_checks(w, 0);
    dem_world_prepare(w);
    return w;
}

double study_spring_world_growth(study_method m, double h, double zeta_n, int steps, int core) {
    const double kn = 1e7, kick = 1e-5;
    dem_world *w = study_spring_world(kn, zeta_n, kick);
    if (!w) return NAN;
    const dem_body *disk = dem_world_bodies(w);
    const double mass = 1.0 / disk->inv_m;
    const double omega = sqrt(kn / mass), d0 = mass * 9.81 / kn;
    dem_world_set_dt(w, h / omega);
    /* The amplitude A = sqrt(delta^2 + (v / omega)^2) of the displacement from equilibrium
     * and the stored velocity; the growth per step is exp of the least-squares slope of log A
     * over the steps after the first four (the kick sorts itself into the eigenmodes there).
     * For explicit Euler A grows by exactly rho each step; for a stable leapfrog it only
     * oscillates (the stored velocity is the half step's), and the slope over many steps
     * vanishes. The run stops when A reaches 1 % of the equilibrium overlap (beyond, the
     * clipped dashpot turns an unstable growth into a bounded limit cycle: no longer the
     * linear spring) or has decayed by 1e4: it starts at 2.6e-13 m, and the overlap r - d the
     * contact law sees is known to the last bit of r, 2e-19 m. */
    double sx = 0, sy = 0, sxx = 0, sxy = 0, first = 0.0, last = 0.0;
    int c = 0;
    long k_last = 0;
    for (long k = 1; k <= steps; k++) {
        if (core && m == STUDY_LEAPFROG) {
            if (dem_world_step(w) != DEM_OK) break;
        } else if (study_world_step(w, m)) {
            break;
        }
        disk = dem_world_bodies(w); /* valid until the next step */
        const double delta = -disk->y - d0, u = disk->vy / omega;
        const double A = sqrt(delta * delta + u * u);
        if (!isfinite(A) || !(A > 0.0)) break;
        if (k == 1) first = A;
        last = A;
        k_last = k;
        if (k > 4) {
            const double y = log(A);
            sx += (double)k;
            sy += y;
            sxx += (double)k * k;
            sxy += k * y;
            c++;
        }
        if (A > 0.01 * d0 || A < 1e-4 * first) break;
    }
    dem_world_destroy(w);
    if (c < 2) /* grew or decayed past the bounds within a few steps: from the two ends */
        return k_last > 1 ? pow(last / first, 1.0 / (double)(k_last - 1)) : NAN;
    return exp((c * sxy - sx * sy) / (c * sxx - sx * sx));
}

/* --- dense packings -------------------------------------------------------------------- */

dem_world *study_world_clone(const dem_world *w) { return dem_world_clone(w); }

double study_world_energy(const dem_world *w) { return dem_world_energy(w); }

int study_pack_relax(dem_world *w, long steps) {
    dem_material *mat = dem_world_edit_material(w);
    const double alpha = mat->local_damping, zeta = mat->zeta_n;
    const double rx = dem_world_cell(w)->rate_x, ry = dem_world_cell(w)->rate_y,
                 dt = dem_world_dt(w);
    mat->local_damping = 0.7;
    mat->zeta_n = 0.0;
    dem_world_set_cell_rate(w, 0.0, 0.0);
    dem_world_prepare(w);
    dem_timestep_info ti;
    dem_timestep_estimate(w, 4.0, 0.0, 0, &ti);
    dem_world_set_dt(w, 0.2 * ti.dt_crit);
    int rc = 0;
    for (long k = 0; k < steps && !rc; k++) rc = dem_world_step(w) != DEM_OK;
    dem_body *b = dem_world_edit_bodies(w);
    for (int i = 0; i < dem_world_count(w); i++) b[i].vx = b[i].vy = b[i].w = 0.0;
    mat->local_damping = alpha;
    mat->zeta_n = zeta;
    dem_world_set_cell_rate(w, rx, ry);
    dem_world_set_dt(w, dt);
    dem_world_prepare(w);
    return rc ? -1 : 0;
}

int study_pack_stability(const dem_world *proto, study_method m, double zeta_n, double dt_over_crit,
                         int steps, study_pack_point *out) {
    memset(out, 0, sizeof *out);
    out->dt_over_crit = dt_over_crit;
    dem_world *w = study_world_clone(proto);
    if (!w) return -1;
    dem_world_edit_material(w)->zeta_n = 0.0;
    dem_world_prepare(w);
    dem_timestep_info ti;
    dem_timestep_estimate(w, 4.0, 0.0, 0, &ti); /* omega = 1 / dt_crit, undamped */
    dem_world_edit_material(w)->zeta_n = zeta_n;
    dem_world_prepare(w);
    dem_world_set_dt(w, dt_over_crit * ti.dt_crit);
    /* A small random kick that excites every mode, the same for every method and step. */
    dem_rng g;
    dem_rng_seed(&g, 12345);
    const double vk = 1e-4 * dem_world_radius_min(w) / ti.dt_crit;
    dem_body *b = dem_world_edit_bodies(w);
    for (int i = 0; i < dem_world_count(w); i++) {
        b[i].vx += vk * (dem_rng_uniform(&g) - 0.5);
        b[i].vy += vk * (dem_rng_uniform(&g) - 0.5);
        b[i].w += vk / b[i].r * (dem_rng_uniform(&g) - 0.5);
    }
    /* The total energy, kinetic and elastic, after the first step (once the neighbour list
     * exists: the packing need not be at rest, its stored energy counts). A stable undamped
     * integrator keeps it (a linear network: the leapfrog conserves a shadow of it), a dashpot
     * lowers it; an unstable mode makes it grow until contacts open. */
    if (study_world_step(w, m)) {
        dem_world_destroy(w);
        return -1;
    }
    const double e0 = study_world_energy(w);
    double e = e0;
    long k;
    for (k = 1; k < steps; k++) {
        if (study_world_step(w, m)) break;
        if ((k & 15) == 15) {
            e = dem_world_kinetic_energy(w);
            if (!isfinite(e) || e > 1e12 * e0) break;
        }
    }
    e = study_world_energy(w);
    out->steps_run = k < steps ? k + 1 : steps;
    out->ke_ratio = isfinite(e) ? e / e0 : INFINITY;
    if (out->ke_ratio > 1e12) out->ke_ratio = INFINITY;
    out->growth =
        isfinite(out->ke_ratio) ? pow(out->ke_ratio, 0.5 / (double)out->steps_run) : INFINITY;
    out->unstable = !(out->ke_ratio <= 1.1);
    dem_world_destroy(w);
    return 0;
}
