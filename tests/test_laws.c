/* test_laws.c - each contact law called directly, against the equation it implements
 * (docs/model.md; the equations are quoted in src/core/law_*.h). */
#include "test_util.h"

#include <string.h>

#include "dem_contact.h"
#include "dem_force.h"
#include "dem_neighbor.h"
#include "dem_world.h"

static const double A = 4.3e-20, D = 10e-9;

/* Fs_n = kn un for un > 0, else 0. */
static void normal_spring_at_known_overlap(void **state) {
    (void)state;
    assert_close(law_normal_spring(1e8, 2e-7), 1e8 * 2e-7, 1e-12);
    assert_close(law_normal_spring(3.5e7, 1e-6), 35.0, 1e-12);
    assert_true(law_normal_spring(1e8, -1e-9) == 0.0);
    assert_true(law_normal_spring(1e8, 0.0) == 0.0);
}

/* The dashpot adds -c vn while overlapping, and the total never pulls (clipped at 0). */
static void dashpot_is_clipped(void **state) {
    (void)state;
    const double kn = 1e8, m = 1e-3, zeta = 0.3;
    const double c = law_normal_dashpot_coef(zeta, m, kn);
    assert_close(c, 2 * zeta * sqrt(m * kn), 1e-9);
    const double fs = kn * 1e-7;
    /* approaching (vn < 0): more repulsion */
    assert_close(law_normal_repulsion(fs, c, -0.01, 1e-7), fs + c * 0.01, 1e-9);
    /* separating fast: the dashpot would pull; clipped to zero */
    assert_true(law_normal_repulsion(fs, c, +1.0, 1e-7) == 0.0);
    /* out of contact: nothing, whatever the velocity */
    assert_true(law_normal_repulsion(0.0, c, -1.0, -1e-9) == 0.0);
}

/* The mass-proportional dashpots (dashpot = mass: LAMMPS's damping mass_velocity, its
 * tangential xt and its rolling sds damping):
 *   cn = eta_n m*,  m* = mi mj / (mi + mj);   ct = xt cn;   cr = gamma R*^2,  R* = ri rj / (ri + rj)
 * formed from the bodies (dem_contact_pair_of) and from the stored B and cn alone
 * (dem_contact_pair_from, what the loop reads), the same bits either way. Compared with the
 * formulas written out independently, within a few ulp (the loop forms R*^2 as B^2 / (4 beta^2)). */
static void mass_dashpots_follow_the_pair(void **state) {
    (void)state;
    dem_contact_params p;
    memset(&p, 0, sizeof p);
    p.kn = 1e6;
    p.ks = 5e5;
    p.beta = 1.2247;
    p.rolling = 1;
    p.damping = DEM_DAMP_MASS;
    p.eta_n = 7906.0;
    p.xt = 0.5;
    p.damp_n = p.damp_t = p.damp_r = 1;
    const double gamma = 10.6;
    p.cr_b2 = law_rolling_dashpot_prefactor(gamma, p.beta);
    const double rho = 2500.0, radii[3][2] = {{5e-4, 5e-4}, {5e-4, 1e-3}, {1e-3, 1e-3}};
    double cn_prev = 0.0;
    for (int k = 0; k < 3; k++) {
        const double ri = radii[k][0], rj = radii[k][1];
        const double mi = rho * M_PI * ri * ri, mj = rho * M_PI * rj * rj;
        const double Ii = 0.5 * mi * ri * ri, Ij = 0.5 * mj * rj * rj;
        const double m_star = mi * mj / (mi + mj), r_star = ri * rj / (ri + rj);
        const dem_contact_pair k1 =
            dem_contact_pair_of(&p, law_common_radius(ri, rj), 1.0 / (1.0 / mi + 1.0 / mj),
                                1.0 / (1.0 / Ii + 1.0 / Ij));
        assert_close(k1.cn, 7906.0 * m_star, 1e-14 * k1.cn);
        assert_true(k1.ct == 0.5 * k1.cn);
        assert_close(k1.cr, gamma * r_star * r_star, 1e-14 * k1.cr);
        assert_true(k1.kr == law_rolling_stiffness(p.kn, k1.B));
        /* what the loop rebuilds from the stored B and cn: the same bits */
        const dem_contact_pair k2 = dem_contact_pair_from(&p, k1.B, k1.cn, 0.0, 0.0);
        assert_memory_equal(&k1, &k2, sizeof k1);
        /* the damping ratio grows with the pair's mass, unlike dashpot = ratio's */
        assert_true(k1.cn > cn_prev);
        cn_prev = k1.cn;
        /* the tangential and rolling dashpots follow their switches */
        dem_contact_params q = p;
        q.damp_t = q.damp_r = 0;
        const dem_contact_pair k3 = dem_contact_pair_from(&q, k1.B, k1.cn, 0.0, 0.0);
        assert_true(k3.ct == 0.0 && k3.cr == 0.0 && k3.cn == k1.cn);
    }
    assert_close(law_normal_dashpot_mass(2.0, 3e-3), 6e-3, 1e-18);
}

/* Fv0 = A B / (6 pi D^3); in contact the attraction is constant = Fv0. */
static void vdw_plate_law_in_contact(void **state) {
    (void)state;
    const double B = 0.5 * 3e-4;
    const double fv0 = law_vdw_fv0(A, B, D);
    assert_rel(fv0, A * B / (6 * M_PI * D * D * D), 1e-14);
    const double gcut = law_vdw_gcut(D, 0.01);
    assert_true(law_vdw_force(0.0, fv0, D, gcut, 0.01) == fv0);
    assert_true(law_vdw_force(1e-6, fv0, D, gcut, 0.01) == fv0);
}

/* g_cut = D (100^(1/3) - 1): the plate law has fallen to 1 % of Fv0 there. The tail is
 * Fv0 (s^3 - f) / (1 - f), s = D / (D + g): continuous at contact (-> Fv0) and at the cut
 * (-> 0), within f / (1 - f) Fv0 of the plate law everywhere, and decreasing. */
static void vdw_tail_continuity_and_cut(void **state) {
    (void)state;
    const double f = 0.01, B = 1.5e-4;
    const double fv0 = law_vdw_fv0(A, B, D);
    const double gcut = law_vdw_gcut(D, f);
    assert_rel(gcut, D * (cbrt(100.0) - 1.0), 1e-14);
    assert_rel(law_vdw_plate(A, B, D, gcut), 0.01 * fv0, 1e-12);
    /* continuity at contact: a gap of 1e-6 D changes the force by about 3e-6 Fv0 */
    assert_close(law_vdw_force(-1e-6 * D, fv0, D, gcut, f), fv0, 4e-6 * fv0);
    /* continuity at the cut: just inside, nearly zero; at and beyond, exactly zero */
    assert_close(law_vdw_force(-(gcut * (1 - 1e-9)), fv0, D, gcut, f), 0.0, 1e-8 * fv0);
    assert_true(law_vdw_force(-gcut, fv0, D, gcut, f) == 0.0);
    assert_true(law_vdw_force(-2 * gcut, fv0, D, gcut, f) == 0.0);
    double prev = fv0;
    for (int k = 1; k < 1000; k++) {
        double g = gcut * k / 1000.0;
        double fv = law_vdw_force(-g, fv0, D, gcut, f);
        double s = D / (D + g);
        assert_rel(fv, fv0 * (s * s * s - f) / (1 - f), 1e-12);
        assert_close(fv, law_vdw_plate(A, B, D, g), f / (1 - f) * fv0 * (1 + 1e-9));
        assert_true(fv < prev);
        prev = fv;
    }
    /* the steepest gradient, just outside contact: 3 Fv0 / (D (1 - f)) */
    double h = 1e-6 * D;
    double slope = (fv0 - law_vdw_force(-h, fv0, D, gcut, f)) / h;
    assert_rel(slope, law_vdw_stiffness(fv0, D, f), 1e-5);
}

static dem_contact_params jiang(double kn, double mu, double beta, int vdw) {
    dem_contact_params p;
    memset(&p, 0, sizeof p);
    p.kn = kn;
    p.ks = 0.5 * kn;
    p.mu = mu;
    p.beta = beta;
    p.zeta_r = 1.0;
    p.rolling = beta > 0;
    p.vdw = vdw;
    if (vdw) {
        p.vdw_D = D;
        p.vdw_f = 0.01;
        p.vdw_gcut = law_vdw_gcut(D, 0.01);
        p.vdw_a_6pi_d3 = A / (6 * M_PI * D * D * D);
    }
    return p;
}

static dem_contact_in pair_in(double r, double un) {
    dem_contact_in c;
    memset(&c, 0, sizeof c);
    c.un = un;
    c.nx = 1;
    c.ny = 0;
    c.ri = c.rj = r;
    c.rc = law_common_radius(r, r);
    c.m_eff = 1e-3;
    c.i_eff = 1e-11;
    c.dt = 1e-7;
    return c;
}

/* The Coulomb cap is mu Fs_n = mu (Fn + Fv) (dashpot off): attraction raises it. */
static void coulomb_cap_uses_fn_plus_fv(void **state) {
    (void)state;
    const double kn = 1e8, mu = 0.4, r = 3e-4, un = 2e-8;
    dem_contact_params p = jiang(kn, mu, 1.0, 1);
    dem_contact_in c = pair_in(r, un);
    c.dvy = 5.0; /* a large slip along t = (0, 1) */
    dem_contact_hist h = {0, 0};
    dem_contact_out o = dem_contact_eval(&p, &c, &h);
    const double fv0 = A * (1.0 * c.rc) / (6 * M_PI * D * D * D);
    assert_close(o.fn, kn * un - fv0, 1e-9 * fv0);
    assert_true(o.sliding);
    assert_close(fabs(o.ft), mu * (o.fn + fv0), 1e-12 * fv0);
    assert_close(fabs(o.ft), mu * kn * un, 1e-12 * fv0);
    assert_true(o.ft < 0); /* opposes the slip */
    /* without van der Waals the same overlap gives the same cap: it is the spring force */
    dem_contact_params q = jiang(kn, mu, 1.0, 0);
    dem_contact_hist h2 = {0, 0};
    dem_contact_out o2 = dem_contact_eval(&q, &c, &h2);
    assert_close(o2.fn, kn * un, 1e-12);
    assert_close(fabs(o2.ft), mu * o2.fn, 1e-12);
}

/* Below the cap the tangential spring is incremental: Ft = -ks vt dt per step. */
static void tangential_spring_increment(void **state) {
    (void)state;
    dem_contact_params p = jiang(1e8, 0.5, 0.0, 0);
    dem_contact_in c = pair_in(3e-4, 1e-6);
    c.dvy = 1e-3;
    dem_contact_hist h = {0, 0};
    dem_contact_out o = dem_contact_eval(&p, &c, &h);
    assert_false(o.sliding);
    assert_close(o.ft, -p.ks * 1e-3 * c.dt, 1e-15);
    o = dem_contact_eval(&p, &c, &h);
    assert_close(o.ft, -2 * p.ks * 1e-3 * c.dt, 1e-15);
    /* spin enters the slip: vt = (vj - vi).t - (wi ri + wj rj) */
    assert_close(law_tangential_slip(0, 0, 1, 0, 2.0, 1e-3, 3.0, 2e-3), -(2.0e-3 + 6.0e-3), 1e-15);
}

/* kr = kn B^2 / 12 and |Mr| <= zeta_r Fs_n B / 6. */
static void rolling_stiffness_and_cap(void **state) {
    (void)state;
    const double kn = 1e8, beta = 0.8, r = 3e-4, un = 1e-7;
    dem_contact_params p = jiang(kn, 0.5, beta, 0);
    dem_contact_in c = pair_in(r, un);
    const double B = beta * c.rc;
    assert_rel(law_rolling_stiffness(kn, B), kn * B * B / 12, 1e-14);
    assert_rel(law_rolling_cap(1.0, kn * un, B), kn * un * B / 6, 1e-14);
    /* a small relative rotation: elastic, Mr = -kr (wj - wi) dt */
    c.wj = 1e-3;
    dem_contact_hist h = {0, 0};
    dem_contact_out o = dem_contact_eval(&p, &c, &h);
    assert_false(o.rolling_cap);
    assert_rel(o.mr, -kn * B * B / 12 * 1e-3 * c.dt, 1e-12);
    /* a large one: the cap */
    c.wj = 1e4;
    h.mr = 0;
    o = dem_contact_eval(&p, &c, &h);
    assert_true(o.rolling_cap);
    assert_rel(fabs(o.mr), kn * un * B / 6, 1e-12);
    /* a rigid rotation of the pair (wi = wj) stores nothing */
    c.wi = c.wj = 7.0;
    h.mr = 0;
    o = dem_contact_eval(&p, &c, &h);
    assert_true(o.mr == 0.0);
}

static dem_world *two_disks(double gap_or_overlap, int vdw) {
    dem_world *w = dem_world_create(2);
    w->mat.density = 3100;
    w->mat.kn = 1e8;
    w->mat.ks = 5e7;
    w->mat.mu = 0.5;
    w->mat.beta = 1.0;
    w->mat.zeta_r = 1.0;
    w->mat.rolling = 1;
    w->env.vdw = vdw;
    w->env.hamaker = A;
    w->env.micro_separation = D;
    const double r = 3e-4;
    dem_world_add(w, 0, 0, r, 0, 0, 0);
    dem_world_add(w, 2 * r - gap_or_overlap, 1e-5, r, 0, 0, 0);
    dem_world_prepare(w);
    w->dt = 1e-8;
    return w;
}

/* The force on i is exactly minus the force on j; the torques follow -ri Ft - Mr and
 * -rj Ft + Mr. */
static void newtons_third_law(void **state) {
    (void)state;
    dem_world *w = two_disks(1.1e-6, 1);
    w->b[1].vy = 0.01;
    w->b[0].w = 3.0;
    w->b[1].w = -2.0;
    dem_neighbor_rebuild(w);
    for (int k = 0; k < 5; k++) {
        memset(w->f, 0, 2 * sizeof *w->f);
        dem_force_pairs(w, 0, 2, 0);
        assert_true(w->f[0].fx == -w->f[1].fx);
        assert_true(w->f[0].fy == -w->f[1].fy);
        /* torques: t_i + t_j = -(ri + rj) Ft exactly (the moments cancel) */
        const dem_nb *e = &w->nb[0];
        assert_close(w->f[0].t + w->f[1].t, -(w->b[0].r + w->b[1].r) * e->ft, 1e-15);
        assert_true(e->ft != 0.0 && e->mr != 0.0);
        w->b[1].y += 1e-9;
    }
    dem_world_destroy(w);
}

/* History is zeroed when a pair leaves contact range and starts from zero when it returns. */
static void history_reset_on_separation(void **state) {
    (void)state;
    dem_world *w = two_disks(1.1e-6, 0);
    w->b[1].vy = 0.05;
    w->b[1].w = 10.0;
    dem_world_step(w);
    dem_world_step(w);
    assert_int_equal(w->nb_n, 1);
    assert_true(w->nb[0].ft != 0.0);
    assert_true(w->nb[0].mr != 0.0);
    /* pull the pair apart, inside the list's skin but out of contact */
    w->b[1].x += 2e-6;
    w->b[1].vx = w->b[1].vy = w->b[1].w = 0.0;
    w->b[0].vx = w->b[0].vy = w->b[0].w = 0.0;
    memset(w->f, 0, 2 * sizeof *w->f);
    dem_force_pairs(w, 0, 2, 0);
    assert_int_equal(w->nb_n, 1);
    assert_true(w->nb[0].ft == 0.0);
    assert_true(w->nb[0].mr == 0.0);
    /* back into contact with no relative motion: no tangential force builds */
    w->b[1].x -= 2e-6;
    memset(w->f, 0, 2 * sizeof *w->f);
    dem_force_pairs(w, 0, 2, 0);
    assert_true(w->nb[0].ft == 0.0);
    dem_world_destroy(w);
}

/* The force loop keeps each pair's constants (contact width, dashpot coefficients) from the
 * last rebuild. Radii grown in place and announced with dem_world_radii_changed give the same
 * forces, to the bit, as a world built with the new radii; unannounced, the stale constants
 * give other forces (which is what this test would catch). */
static void pair_constants_follow_radii(void **state) {
    (void)state;
    const double r1 = 3.3e-4; /* disk 1 grown from 3e-4 */
    dem_world *w = two_disks(1.1e-6, 1);
    dem_world *fresh = two_disks(1.1e-6, 1);
    dem_world *all[2] = {w, fresh};
    for (int k = 0; k < 2; k++) {
        dem_world *v = all[k];
        v->mat.zeta_n = 0.2;
        v->mat.zeta_t = 0.1;
        v->mat.zeta_roll = 0.1;
        v->b[1].vy = 0.01;
        v->b[0].w = 3.0;
        v->b[1].w = -2.0;
        v->b[1].x += r1 - 3e-4; /* the same overlap with the larger disk */
    }
    fresh->b[1].r = r1;
    dem_world_prepare(w);
    dem_world_prepare(fresh);
    dem_neighbor_rebuild(w);
    dem_neighbor_rebuild(fresh);
    memset(w->f, 0, 2 * sizeof *w->f);
    dem_force_pairs(w, 0, 2, 0); /* plans the constants for r = 3e-4 */
    /* grow disk 1 in place, masses with it (as the biaxial sample's growth does) */
    w->b[1].r = r1;
    w->b[1].inv_m = fresh->b[1].inv_m;
    w->b[1].inv_i = fresh->b[1].inv_i;
    dem_force f[3][2];
    for (int k = 0; k < 3; k++) {
        dem_world *v = k == 2 ? fresh : w;
        if (k == 1) dem_world_radii_changed(w);
        v->nb[0].ft = v->nb[0].mr = 0.0;
        memset(v->f, 0, 2 * sizeof *v->f);
        dem_force_pairs(v, 0, 2, 0);
        memcpy(f[k], v->f, sizeof f[k]);
    }
    assert_true(f[0][1].t != f[2][1].t); /* stale */
    assert_memory_equal(f[1], f[2], sizeof f[1]);
    dem_world_destroy(w);
    dem_world_destroy(fresh);
}

/* The pair loop finds each entry's row from the count of rows starting there (capped at 255,
 * dem_rows.c): pairs after lone1 and after lone2 disks with no partner (empty rows) get their
 * forces on the right disks, F = kn un along the line of centres, and the lone disks none;
 * with the scatter's per-row branch (rs = DEM_RS_OFF) and with per-block row sums (ON: rows
 * spanning fewer than a block's 64 take the sums, more the branch). */
static void rows_after_empty_rows(int lone1, int lone2, int rs) {
    const int n = 2 + lone1 + 2 + lone2 + 2;
    const double r = 3e-4, un = 1e-6, kn = 1e8;
    dem_world *w = dem_world_create(n);
    w->rs_policy = rs;
    w->mat.density = 3100;
    w->mat.kn = kn;
    w->mat.ks = 5e7;
    w->mat.mu = 0.5;
    double x = 0.0;
    int pair_first[3], np = 0;
    for (int k = 0; k < n; k++) {
        const int first = k == 0 || k == 2 + lone1 || k == 4 + lone1 + lone2;
        if (first) pair_first[np++] = k;
        dem_world_add(w, x, 0.0, r, 0, 0, 0);
        x += first ? 2 * r - un : 10 * r;
    }
    dem_world_prepare(w);
    w->dt = 1e-8;
    assert_int_equal(dem_neighbor_rebuild(w), 0);
    assert_int_equal(w->nb_n, 3);
    memset(w->f, 0, (size_t)n * sizeof *w->f);
    dem_force_pairs(w, 0, n, 0);
    dem_world_index_ids(w);
    for (int id = 0; id < n; id++) {
        const dem_force *f = &w->f[w->slot_of_id[id]];
        double expect = 0.0;
        for (int q = 0; q < 3; q++) {
            if (id == pair_first[q]) expect = -kn * un; /* pushed to -x */
            if (id == pair_first[q] + 1) expect = kn * un;
        }
        assert_close(f->fx, expect, 1e-9 * kn * un);
        assert_true(f->fy == 0.0);
    }
    assert_int_equal(w->row_sums, rs == DEM_RS_ON);
    dem_world_destroy(w);
}
static void rows_after_many_empty_rows(void **state) {
    (void)state;
    rows_after_empty_rows(300, 30, DEM_RS_OFF);
}
static void rows_after_many_empty_rows_sums(void **state) {
    (void)state;
    rows_after_empty_rows(300, 30, DEM_RS_ON);
}
static void row_sums_across_empty_rows(void **state) {
    (void)state;
    rows_after_empty_rows(20, 30, DEM_RS_ON);
}

/* Common radius r = 2 ri rj / (ri + rj), 2 ri against a wall; B = beta r. */
static void contact_geometry(void **state) {
    (void)state;
    assert_close(law_common_radius(1.0, 3.0), 1.5, 1e-15);
    assert_close(law_common_radius(2.0, 2.0), 2.0, 1e-15);
    assert_close(law_common_radius_wall(2.0), 4.0, 1e-15);
    assert_close(law_contact_width(0.5, 4.0), 2.0, 1e-15);
}

int main(void) {
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(normal_spring_at_known_overlap),
        cmocka_unit_test(dashpot_is_clipped),
        cmocka_unit_test(mass_dashpots_follow_the_pair),
        cmocka_unit_test(vdw_plate_law_in_contact),
        cmocka_unit_test(vdw_tail_continuity_and_cut),
        cmocka_unit_test(coulomb_cap_uses_fn_plus_fv),
        cmocka_unit_test(tangential_spring_increment),
        cmocka_unit_test(rolling_stiffness_and_cap),
        cmocka_unit_test(newtons_third_law),
        cmocka_unit_test(history_reset_on_separation),
        cmocka_unit_test(pair_constants_follow_radii),
        cmocka_unit_test(rows_after_many_empty_rows),
        cmocka_unit_test(rows_after_many_empty_rows_sums),
        cmocka_unit_test(row_sums_across_empty_rows),
        cmocka_unit_test(contact_geometry),
    };
    return cmocka_run_group_tests_name("contact laws", tests, NULL, NULL);
}
