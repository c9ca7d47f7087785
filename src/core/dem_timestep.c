/* dem_timestep.c - see dem_timestep.h for the estimate and its reasoning. */
#include "dem_timestep.h"
#include "dem_world_impl.h"

#include <math.h>

double dem_timestep_zeta(const dem_material *m, double mass) {
    if (m->dashpot != DEM_DASHPOT_MASS) return fmax(m->zeta_n, m->zeta_t);
    const double zn = m->kn > 0.0 ? 0.5 * m->eta_n * sqrt(mass / m->kn) : 0.0;
    const double zt = m->ks > 0.0 ? 0.5 * m->xt * m->eta_n * sqrt(mass / m->ks) : 0.0;
    return fmax(zn, zt);
}

void dem_timestep_estimate(const dem_world *w, double coordination, double kn_walls_max,
                           int wall_rolling, dem_timestep_info *out) {
    const dem_material *m = &w->mat;
    const double r = w->r_min, rmax = w->r_max;
    const double mass = m->density * M_PI * r * r;
    const double inertia = 0.5 * mass * r * r;
    const double Z = coordination > 0 ? coordination : 4.0;
    const double kn = fmax(m->kn, kn_walls_max);

    double rc = law_common_radius(r, rmax);
    if (wall_rolling) rc = law_common_radius_wall(r);
    const int rolling = m->rolling && m->beta > 0.0;
    const double kr = rolling ? law_rolling_stiffness(kn, law_contact_width(m->beta, rc)) : 0.0;

    double kvdw = 0.0;
    out->fv0_typical = 0.0;
    if (w->pp.vdw) {
        const double D = w->env.micro_separation, f = w->env.cut_fraction;
        double B = law_contact_width(m->beta, law_common_radius(r, rmax));
        kvdw = law_vdw_stiffness(law_vdw_fv0(w->env.hamaker, B, D), D, f);
        double rmean = 0.5 * (r + rmax);
        out->fv0_typical = law_vdw_fv0(w->env.hamaker, law_contact_width(m->beta, rmean), D);
    }
    out->k_vdw = kvdw;
    const double ks = fmax(m->ks, kn_walls_max > 0 ? m->ks / m->kn * kn_walls_max : 0.0);
    out->dt_translation = sqrt(mass / (Z * (kn + kvdw)));
    out->dt_rotation = sqrt(inertia / (Z * (ks * r * r + kr)));
    double dt = fmin(out->dt_translation, out->dt_rotation);
    out->binding = out->dt_rotation < out->dt_translation ? "rotation" : "translation";
    const double zeta = dem_timestep_zeta(m, mass);
    if (zeta > 0.0) dt *= sqrt(1.0 + zeta * zeta) - zeta;
    out->dt_crit = dt;
}
