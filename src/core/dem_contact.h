/* dem_contact.h - one contact, composed from the laws: normal spring and dashpot, van der
 * Waals attraction, tangential spring with Coulomb cap, rolling spring with cap.
 *
 * The same function serves particle-particle and particle-wall contacts (for a wall the
 * caller passes the common radius 2 ri, rj = 0 in the slip velocity since a wall does not
 * spin, and m_eff = mi). It is a pure function of its inputs and the contact's history; the
 * flags in dem_contact_params are compile-time constants in each specialised force loop
 * (dem_rows.c), so a component that is off costs nothing.
 *
 * Conventions (docs/model.md): n points from i to j, t = (-ny, nx); the
 * results are the force and moment ON j (i receives the opposite force); torques follow from
 *     torque on i = -ri Ft - Mr,   torque on j = -rj Ft + Mr   (n x t = +1).
 */
#ifndef DEM_CONTACT_H
#define DEM_CONTACT_H

#include "dem_inline.h"

#include "law_geometry.h"
#include "law_normal.h"
#include "law_rolling.h"
#include "law_tangential.h"
#include "law_vdw.h"

/* The material's dashpot form (dem_material.dashpot). */
enum { DEM_DASHPOT_RATIO = 0, DEM_DASHPOT_MASS = 1 };

/* dem_contact_params.damping: which dashpots the loops evaluate (a compile-time constant in
 * each specialised loop, dem_rows.c). */
enum { DEM_DAMP_OFF = 0, DEM_DAMP_RATIO = 1, DEM_DAMP_MASS = 2 };

/* Parameters of a contact type (immutable during a step). */
typedef struct {
    double kn;          /* normal stiffness, N/m per m */
    double ks;          /* tangential stiffness */
    double mu;          /* Coulomb friction */
    double beta;        /* shape parameter: B = beta r */
    double zeta_r;      /* rolling cap factor: |Mr| <= zeta_r Fs_n B / 6 */
    double zeta_n;      /* normal dashpot damping ratio */
    double zeta_t;      /* tangential dashpot damping ratio (benchmark law; 0 in Jiang's) */
    double zeta_roll;   /* rolling dashpot damping ratio (0 by default) */
    double eta_n;       /* DEM_DAMP_MASS: cn = eta_n m* (1/s) */
    double xt;          /* DEM_DAMP_MASS: ct = xt cn */
    double cr_b2;       /* DEM_DAMP_MASS: cr = cr_b2 B^2 (law_rolling_dashpot_prefactor) */
    int damp_n;         /* the normal dashpot is on */
    int damp_t;         /* the tangential dashpot is on */
    int damp_r;         /* the rolling dashpot is on (rolling resistance on) */
    double vdw_a_6pi_d3;/* A / (6 pi D^3): Fv0 = this * B */
    double vdw_D;       /* micro-separation D */
    double vdw_gcut;    /* cut-off gap */
    double vdw_f;       /* cut fraction f */
    int rolling;        /* rolling resistance on */
    int vdw;            /* van der Waals on */
    int damping;        /* DEM_DAMP_*: off, or the form of the dashpots that are on */
} dem_contact_params;

/* Geometry and relative motion of one contact. */
typedef struct {
    double un;          /* overlap ri + rj - d (m); negative: a gap */
    double nx, ny;      /* unit normal from i to j */
    double dvx, dvy;    /* vj - vi (m/s), including any affine (cell) flow */
    double wi, wj;      /* spins (rad/s); wj = 0 for a wall */
    double ri, rj;      /* radii entering the slip velocity; rj = 0 for a wall */
    double rc;          /* common radius 2 ri rj / (ri + rj), or 2 ri against a wall */
    double m_eff;       /* mi mj / (mi + mj), or mi against a wall (dashpots only) */
    double i_eff;       /* Ii Ij / (Ii + Ij), or Ii (rolling dashpot only) */
    double dt;
} dem_contact_in;

/* Per-contact history, carried while the pair stays within contact range. */
typedef struct {
    double ft;          /* tangential spring force on j along t */
    double mr;          /* rolling moment on j */
} dem_contact_hist;

typedef struct {
    double fn;          /* net normal force on j along n: repulsion - Fv (> 0 pushes apart) */
    double ft;          /* total tangential force on j along t (spring + dashpot) */
    double mr;          /* total rolling moment on j */
    double fs;          /* spring force Fs_n = kn un (>= 0) */
    int sliding;        /* Coulomb cap active */
    int rolling_cap;    /* rolling cap active */
} dem_contact_out;

/* What a contact's law needs that depends only on the two particles' radii and masses and the
 * parameters, not on the motion: computed once per pair and neighbour-list rebuild by the
 * force loop (dem_force.c), per call by dem_contact_eval. The values are the laws' own
 * expressions, so a precomputed contact and a recomputed one give the same bits. */
typedef struct {
    double B;           /* contact width beta r (law_geometry.h) */
    double cn;          /* normal dashpot coefficient, 0 when off */
    double ct;          /* tangential dashpot coefficient, 0 when off */
    double kr;          /* rolling stiffness kn B^2 / 12 (rolling on) */
    double cr;          /* rolling dashpot coefficient, 0 when off */
    double fv0;         /* van der Waals Fv0 = A B / (6 pi D^3) (vdW on) */
} dem_contact_pair;

/* The pair constants given B and the dashpot coefficients: the rolling stiffness kn B^2 / 12
 * and Fv0 = A B / (6 pi D^3) follow from B alone (the force loop stores B, cn, ct, cr and
 * forms the other two here, with the same expressions and so the same bits). */
DEM_INLINE dem_contact_pair dem_contact_pair_from(const dem_contact_params *p, double B, double cn,
                                                  double ct, double cr) {
    dem_contact_pair k;
    k.B = B;
    k.cn = cn;
    k.ct = ct;
    k.kr = p->rolling ? law_rolling_stiffness(p->kn, B) : 0.0;
    k.cr = cr;
    if (p->damping == DEM_DAMP_MASS) { /* formed from cn and B: ct and cr are not stored */
        k.ct = p->damp_t ? p->xt * cn : 0.0;
        k.cr = p->rolling && p->damp_r ? law_rolling_dashpot_of_width(p->cr_b2, B) : 0.0;
    }
    k.fv0 = p->vdw ? p->vdw_a_6pi_d3 * B : 0.0;
    return k;
}

/* The normal dashpot coefficient of a pair of effective mass m_eff with the parameters' form
 * (ratio: 2 zeta_n sqrt(m* kn); mass: eta_n m*), 0 when off. */
DEM_INLINE double dem_contact_cn(const dem_contact_params *p, double m_eff) {
    if (!p->damping || !p->damp_n) return 0.0;
    return p->damping == DEM_DAMP_MASS ? law_normal_dashpot_mass(p->eta_n, m_eff)
                                       : law_normal_dashpot_coef(p->zeta_n, m_eff, p->kn);
}

DEM_INLINE dem_contact_pair dem_contact_pair_of(const dem_contact_params *p, double rc,
                                                double m_eff, double i_eff) {
    const double B = law_contact_width(p->beta, rc);
    const double cn = dem_contact_cn(p, m_eff);
    if (p->damping == DEM_DAMP_MASS) return dem_contact_pair_from(p, B, cn, 0.0, 0.0);
    const double ct =
        p->damping && p->damp_t ? law_normal_dashpot_coef(p->zeta_t, m_eff, p->ks) : 0.0;
    dem_contact_pair k = dem_contact_pair_from(p, B, cn, ct, 0.0);
    if (p->rolling && p->damping && p->damp_r)
        k.cr = law_normal_dashpot_coef(p->zeta_roll, i_eff, k.kr);
    return k;
}

/* Evaluate one contact within range with its pair constants k and update its history (*h).
 * c->rc, c->m_eff and c->i_eff are not read (k carries what follows from them). */
DEM_INLINE dem_contact_out dem_contact_eval_pair(const dem_contact_params *p,
                                                 const dem_contact_pair *k, const dem_contact_in *c,
                                                 dem_contact_hist *h) {
    dem_contact_out o;
    const double B = k->B;
    const double fs = law_normal_spring(p->kn, c->un);
    const double vn = c->dvx * c->nx + c->dvy * c->ny;
    double fn = law_normal_repulsion(fs, k->cn, vn, c->un);
    if (p->vdw) fn -= law_vdw_force(c->un, k->fv0, p->vdw_D, p->vdw_gcut, p->vdw_f);

    /* Tangential: incremental spring, Coulomb cap on the spring force alone. */
    const double vt = law_tangential_slip(c->dvx, c->dvy, c->nx, c->ny, c->wi, c->ri, c->wj, c->rj);
    int sliding;
    const double cap_t = p->mu * fs;
    h->ft = law_tangential_spring(h->ft, p->ks, vt, c->dt, cap_t, &sliding);
    double ft = h->ft;
    if (p->damping && p->damp_t && !sliding) {
        ft -= k->ct * vt;
        ft = dem_clamp(ft, -cap_t, cap_t);
    }

    double mr = 0.0;
    int at_cap = 0;
    if (p->rolling) {
        const double dw = c->wj - c->wi;
        h->mr =
            law_rolling_spring(h->mr, k->kr, dw, c->dt, law_rolling_cap(p->zeta_r, fs, B), &at_cap);
        mr = h->mr;
        if (p->damping && p->damp_r && !at_cap) mr -= k->cr * dw;
    }
    o.fn = fn;
    o.ft = ft;
    o.mr = mr;
    o.fs = fs;
    o.sliding = sliding;
    o.rolling_cap = at_cap;
    return o;
}

/* Evaluate one contact within range and update its history (*h). */
DEM_INLINE dem_contact_out dem_contact_eval(const dem_contact_params *p,
                                               const dem_contact_in *c,
                                               dem_contact_hist *h) {
    const dem_contact_pair k = dem_contact_pair_of(p, c->rc, c->m_eff, c->i_eff);
    return dem_contact_eval_pair(p, &k, c, h);
}

#endif
