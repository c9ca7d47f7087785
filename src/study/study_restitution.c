/* study_restitution.c - see study_restitution.h. */
#include "study_restitution.h"

#include <math.h>
#include <time.h>

#include "dem_world.h"

double study_restitution_exact(double zeta) {
    if (!(zeta > 0.0)) return 1.0;
    /* omega = 1: d(t) = e^(-zeta t) sin(wd t) / wd, the force w^2 d + 2 zeta w d' changes
     * sign between a quarter and a half period; bisect for it. */
    const double wd = sqrt(1.0 - zeta * zeta);
    double lo = 0.25 * M_PI / wd, hi = M_PI / wd;
    for (int i = 0; i < 200; i++) {
        const double t = 0.5 * (lo + hi);
        const double d = exp(-zeta * t) * sin(wd * t) / wd;
        const double dv = exp(-zeta * t) * (cos(wd * t) - zeta / wd * sin(wd * t));
        if (d + 2.0 * zeta * dv > 0.0) lo = t; else hi = t;
    }
    const double t = 0.5 * (lo + hi);
    return -exp(-zeta * t) * (cos(wd * t) - zeta / wd * sin(wd * t));
}

static double now_s(void) {
    struct timespec t;
    clock_gettime(CLOCK_MONOTONIC, &t);
    return t.tv_sec + 1e-9 * t.tv_nsec;
}

int study_restitution_run(double zeta, double steps_per_contact, int offsets,
                          study_restitution_point *out) {
    const double rho = 2650.0, kn = 1e7, r = 1e-3, v = 0.1;
    const double m = rho * M_PI * r * r, meff = 0.5 * m;
    const double omega = sqrt(kn / meff), tc = M_PI / omega;
    const double e_exact = study_restitution_exact(zeta);
    const double t0 = now_s();
    double sum = 0.0, sum2 = 0.0, psteps = 0.0;
    out->steps_per_contact = steps_per_contact;
    out->omega_dt = omega * tc / steps_per_contact;
    if (offsets < 1) offsets = 1;
    const int runs = 4 * offsets;
    for (int q = 0; q < runs; q++) {
        /* Four steps per contact N, N + 1/4, N + 1/2, N + 3/4, and for each `offsets`
         * starting points within a step. The fractional part of the contact's length in steps
         * matters: at a whole number of steps the leapfrog's entry and exit errors, each
         * O((omega dt)^2), cancel by its time symmetry and the error falls like
         * (omega dt)^3, a coincidence of the chosen step. */
        const double nsteps = steps_per_contact + 0.25 * (q / offsets);
        const int o = q % offsets;
        const double dt = tc / nsteps;
        dem_world *w = dem_world_create(2);
        if (!w) return -1;
        dem_material *mat = dem_world_edit_material(w);
        mat->density = rho;
        mat->kn = kn;
        mat->ks = 0.5 * kn;
        mat->mu = 0.0;
        mat->beta = 0.0;
        mat->rolling = 0;
        mat->zeta_n = zeta;
        mat->local_damping = 0.0;
        /* the gap closes at 2 v: contact begins (o + 0.5) / offsets into the 4th step */
        const double gap = 2.0 * v * dt * (3.0 + (o + 0.5) / offsets);
        dem_world_add(w, 0.0, 0.0, r, v, 0.0, 0.0);
        dem_world_add(w, 2.0 * r + gap, 0.0, r, -v, 0.0, 0.0);
        dem_world_prepare(w);
        dem_world_set_dt(w, dt);
        /* until well after separation: 4 steps to touch, the contact (at most tc), margin */
        const long n = (long)ceil(nsteps) + 12;
        for (long k = 0; k < n; k++)
            if (dem_world_step(w) != DEM_OK) {
                dem_world_destroy(w);
                return -1;
            }
        const dem_body *b = dem_world_bodies(w);
        const double e = (b[1].vx - b[0].vx) / (2.0 * v);
        sum += e;
        sum2 += (e - e_exact) * (e - e_exact);
        psteps += 2.0 * n;
        dem_world_destroy(w);
    }
    out->e_mean = sum / runs;
    out->error_rms = sqrt(sum2 / runs);
    out->wall_seconds = now_s() - t0;
    out->particle_steps = psteps;
    return 0;
}

double study_log_slope(const double *n, const double *err, int k) {
    double sx = 0, sy = 0, sxx = 0, sxy = 0;
    int c = 0;
    for (int i = 0; i < k; i++) {
        if (!(err[i] > 0.0) || !(n[i] > 0.0) || !isfinite(err[i])) continue;
        const double x = log(n[i]), y = log(err[i]);
        sx += x;
        sy += y;
        sxx += x * x;
        sxy += x * y;
        c++;
    }
    if (c < 2) return NAN;
    return (c * sxy - sx * sy) / (c * sxx - sx * sx);
}
