/* test_analytic.c - small scenes whose answers are known in closed form. Each test says
 * which formula it checks, and why its tolerance is what it is. */
#include "test_util.h"

#include <stdlib.h>
#include <string.h>

#include "dem_rng.h"
#include "dem_world.h"

static const double RHO = 2650.0, KN = 1e7, R = 1e-3;

static dem_world *world(int cap) {
    dem_world *w = dem_world_create(cap);
    dem_world_edit_material(w)->density = RHO;
    dem_world_edit_material(w)->kn = KN;
    dem_world_edit_material(w)->ks = 0.5 * KN;
    dem_world_edit_material(w)->mu = 0.0;
    dem_world_edit_material(w)->beta = 0.0;
    dem_world_edit_material(w)->zeta_r = 1.0;
    dem_world_edit_material(w)->rolling = 0;
    return w;
}

static double mass(double r) { return RHO * M_PI * r * r; }

/* Head-on elastic impact of two equal disks: restitution 1 and contact time
 * t_c = pi sqrt(m* / kn), m* = m / 2. The contact time is counted in whole steps, so it is
 * compared within 2 dt; the leapfrog conserves a shadow energy exactly for a linear spring,
 * so the rebound speed matches within the error of the contact's first and last steps,
 * O((omega dt)^2) = 1e-4 here. */
static void head_on_elastic_impact(void **state) {
    (void)state;
    dem_world *w = world(2);
    const double v = 0.1;
    dem_world_add(w, 0, 0, R, v, 0, 0);
    dem_world_add(w, 2 * R + 1e-5, 0, R, -v, 0, 0);
    dem_world_prepare(w);
    const double meff = 0.5 * mass(R), tc = M_PI * sqrt(meff / KN);
    dem_world_set_dt(w, tc / 300);
    long in_contact = 0;
    for (int k = 0; k < 4000; k++) {
        assert_int_equal(dem_world_step(w), DEM_OK);
        double d = dem_world_bodies(w)[1].x - dem_world_bodies(w)[0].x;
        if (d < 2 * R) in_contact++;
    }
    assert_close(dem_world_bodies(w)[1].vx - dem_world_bodies(w)[0].vx, 2 * v, 2e-4 * 2 * v);
    assert_close(in_contact * dem_world_dt(w), tc, 2 * dem_world_dt(w));
    dem_world_destroy(w);
}

/* The clipped dashpot: F = max(0, kn d + c d'), c = 2 zeta sqrt(m* kn). Until the force
 * reaches zero the overlap follows the damped oscillator
 *   d(t) = (v0 / wd) e^(-zeta w t) sin(wd t),  w = sqrt(kn / m*), wd = w sqrt(1 - zeta^2);
 * the pair separates freely from the instant t_s where w^2 d + 2 zeta w d' = 0, so the
 * restitution is e = -d'(t_s) / v0, not the textbook exp(-pi zeta / sqrt(1 - zeta^2)) of an
 * oscillator allowed to pull. The dashpot sees the half-step velocity: a first-order lag
 * of dt / 2, so e is compared within omega dt (= 0.002). */
static double clipped_restitution(double zeta) {
    const double wn = 1.0, wd = sqrt(1 - zeta * zeta);
#define DD(t) (exp(-zeta * wn * (t)) * sin(wd * (t)) / wd)
#define DV(t) (exp(-zeta * wn * (t)) * (cos(wd * (t)) - zeta * wn / wd * sin(wd * (t))))
    double lo = 0.5 * M_PI / wd * 0.5, hi = M_PI / wd; /* the force changes sign in here */
    for (int i = 0; i < 200; i++) {
        double mid = 0.5 * (lo + hi);
        double g = wn * wn * DD(mid) + 2 * zeta * wn * DV(mid);
        if (g > 0) lo = mid; else hi = mid;
    }
    return -DV(0.5 * (lo + hi));
#undef DD
#undef DV
}

static void damped_impact_clipped_dashpot(void **state) {
    (void)state;
    const double zetas[] = {0.1, 0.3, 0.6};
    for (int z = 0; z < 3; z++) {
        const double zeta = zetas[z];
        dem_world *w = world(2);
        dem_world_edit_material(w)->zeta_n = zeta;
        const double v = 0.1;
        dem_world_add(w, 0, 0, R, v, 0, 0);
        dem_world_add(w, 2 * R + 1e-6, 0, R, -v, 0, 0);
        dem_world_prepare(w);
        const double meff = 0.5 * mass(R), omega = sqrt(KN / meff);
        dem_world_set_dt(w, 0.002 / omega);
        for (int k = 0; k < 5000; k++) assert_int_equal(dem_world_step(w), DEM_OK);
        double e = (dem_world_bodies(w)[1].vx - dem_world_bodies(w)[0].vx) / (2 * v);
        double e_clip = clipped_restitution(zeta);
        double e_text = exp(-M_PI * zeta / sqrt(1 - zeta * zeta));
        assert_close(e, e_clip, omega * dem_world_dt(w));
        /* the clipping matters: the textbook value is off by many times the tolerance */
        assert_true(fabs(e_clip - e_text) > 5 * omega * dem_world_dt(w));
        dem_world_destroy(w);
    }
}

/* The mass-proportional dashpot (dashpot = mass, c = eta_n m*): a pair's damping ratio is
 * zeta = c / (2 sqrt(m* kn)) = (eta_n / 2) sqrt(m* / kn), so one eta_n damps heavier pairs
 * more. Three head-on impacts with the same eta_n (radii R-R, R-2R, 2R-2R: m* = m/2, 0.8 m,
 * 2 m with m = mass(R)) must each give the clipped restitution of their own zeta (0.2, 0.253,
 * 0.4), within omega dt as above; the three differ from each other by many times that. */
static void damped_impact_mass_dashpot(void **state) {
    (void)state;
    const double scale[3][2] = {{1, 1}, {1, 2}, {2, 2}};
    const double m_rr = 0.5 * mass(R), eta = 2 * 0.2 * sqrt(KN / m_rr); /* zeta 0.2 for R-R */
    double e_prev = 2.0;
    for (int k = 0; k < 3; k++) {
        const double ri = scale[k][0] * R, rj = scale[k][1] * R;
        dem_world *w = world(2);
        dem_world_edit_material(w)->dashpot = DEM_DASHPOT_MASS;
        dem_world_edit_material(w)->eta_n = eta;
        const double v = 0.1;
        dem_world_add(w, 0, 0, ri, v, 0, 0);
        dem_world_add(w, ri + rj + 1e-6, 0, rj, -v, 0, 0);
        dem_world_prepare(w);
        const double meff = mass(ri) * mass(rj) / (mass(ri) + mass(rj)), omega = sqrt(KN / meff);
        const double zeta = 0.5 * eta * sqrt(meff / KN);
        dem_world_set_dt(w, 0.002 / omega);
        for (int s = 0; s < 5000; s++) assert_int_equal(dem_world_step(w), DEM_OK);
        const double e = (dem_world_bodies(w)[1].vx - dem_world_bodies(w)[0].vx) / (2 * v);
        assert_close(e, clipped_restitution(zeta), omega * dem_world_dt(w));
        assert_true(e < e_prev - 10 * omega * dem_world_dt(w));
        e_prev = e;
        dem_world_destroy(w);
    }
}

/* Oblique impact of a disk on a wall, sliding throughout (2D, I = m R^2 / 2):
 *   Vt' = Vt - mu (1 + e) Vn,   w' R = -2 mu (1 + e) Vn   (e = 1 here).
 * Sliding throughout needs Vt > 3 mu (1 + e) Vn; the spring reaches the cap in the first
 * step when ks Vt > mu kn Vn, which holds, so the only error is the integration's,
 * O(omega dt). */
static void oblique_impact_sliding(void **state) {
    (void)state;
    dem_world *w = world(1);
    const double mu = 0.3, vn = 0.05, vt = 10 * mu * 2 * vn;
    dem_world_edit_material(w)->mu = mu;
    dem_world_add(w, 0, R + 1e-6, R, vt, -vn, 0);
    int k = dem_world_add_wall(w, -1, 0, 1, 0);
    dem_world_edit_wall(w, k)->mu = mu;
    dem_world_prepare(w);
    const double omega = sqrt(KN / mass(R));
    dem_world_set_dt(w, 0.002 / omega);
    for (int s = 0; s < 5000; s++) assert_int_equal(dem_world_step(w), DEM_OK);
    assert_close(dem_world_bodies(w)[0].vy, vn, 1e-3 * vn);
    assert_close(dem_world_bodies(w)[0].vx, vt - mu * 2 * vn, 2e-3 * mu * 2 * vn);
    /* the friction force on the disk points -x at its bottom: a clockwise (negative) spin */
    assert_close(dem_world_bodies(w)[0].w * R, -2 * mu * 2 * vn, 2e-3 * 2 * mu * 2 * vn);
    dem_world_destroy(w);
}

/* A disk sliding on a floor with friction ends rolling at v = v0 / (1 + I / (m R^2)) =
 * 2 v0 / 3 (impulse and angular momentum about the contact point). It starts at its
 * equilibrium overlap m g / kn so that it does not bounce. After rolling sets in the
 * tangential spring rings slightly; the speed is averaged over the last 2000 steps and
 * compared within 0.2 %. */
static void slide_then_roll(void **state) {
    (void)state;
    dem_world *w = world(1);
    const double g = 9.81, v0 = 0.2;
    dem_world_edit_material(w)->mu = 0.4;
    dem_world_edit_env(w)->gy = -g;
    const double m = mass(R), d0 = m * g / KN;
    dem_world_add(w, 0, R - d0, R, v0, 0, 0);
    int k = dem_world_add_wall(w, -10, 0, 10, 0);
    dem_world_edit_wall(w, k)->mu = 0.4;
    dem_world_prepare(w);
    const double omega = sqrt(KN / m);
    dem_world_set_dt(w, 0.05 / omega);
    /* sliding lasts v0 / (3 mu g) = 17 ms */
    const long n = (long)(0.05 / dem_world_dt(w));
    double sum = 0;
    for (long s = 0; s < n; s++) {
        assert_int_equal(dem_world_step(w), DEM_OK);
        if (s >= n - 2000) sum += dem_world_bodies(w)[0].vx;
    }
    double v = sum / 2000;
    assert_close(v, 2.0 * v0 / 3.0, 2e-3 * v0);
    assert_close(dem_world_bodies(w)[0].w * R, -v, 5e-3 * v0);
    dem_world_destroy(w);
}

/* A disk on an incline with rolling resistance (floor with gravity tilted by theta). At
 * rest, the friction F = m g sin(theta) must be balanced by the rolling moment F R, which the
 * cap allows up to zeta_r Fs B / 6 with B = beta 2R against a wall: static iff
 *   tan(theta) <= zeta_r beta / 3.
 * Above it the disk rolls with a = g (sin(theta) - cos(theta) zeta_r beta / 3) / 1.5. */
static double incline(double theta, double beta, double *accel, double *elastic) {
    dem_world *w = world(1);
    const double g = 9.81;
    dem_world_edit_material(w)->mu = 0.8;
    dem_world_edit_material(w)->beta = beta;
    dem_world_edit_material(w)->rolling = 1;
    dem_world_edit_material(w)->local_damping = 0.0;
    dem_world_edit_env(w)->gx = g * sin(theta);
    dem_world_edit_env(w)->gy = -g * cos(theta);
    const double m = mass(R), d0 = m * g * cos(theta) / KN;
    dem_world_add(w, 0, R - d0, R, 0, 0, 0);
    int k = dem_world_add_wall(w, -10, 0, 10, 0);
    dem_world_edit_wall(w, k)->mu = 0.8;
    dem_world_edit_wall(w, k)->rolling = 1;
    /* the springs' own give: the rolling spring turns by M / kr = m g sin(theta) R / kr */
    const double B = beta * 2 * R, kr = KN * B * B / 12;
    *elastic = m * g * sin(theta) * R / kr * R;
    dem_world_prepare(w);
    const double omega = sqrt(KN / m);
    dem_world_set_dt(w, 0.05 / omega);
    const long n = (long)(0.04 / dem_world_dt(w));
    double x1 = 0, t1 = 0, v1 = 0;
    for (long s = 0; s < n; s++) {
        dem_world_step(w);
        if (s == n / 2) {
            x1 = dem_world_bodies(w)[0].x;
            t1 = dem_world_time(w);
            v1 = dem_world_bodies(w)[0].vx;
        }
    }
    double T = dem_world_time(w) - t1;
    *accel = (dem_world_bodies(w)[0].vx - v1) / T;
    double moved = dem_world_bodies(w)[0].x - x1;
    dem_world_destroy(w);
    return moved;
}

static void incline_rolling_resistance(void **state) {
    (void)state;
    const double beta = 0.6, th_c = atan(beta / 3.0), g = 9.81;
    double a, el;
    /* below: the disk stays; it moves no more than its springs can give (the undamped rolling
     * spring rings, so a displacement up to twice the static deflection) */
    double moved = incline(0.8 * th_c, beta, &a, &el);
    assert_close(moved, 0.0, 2 * el);
    /* above: rolls, with the acceleration the cap implies */
    double th = 1.3 * th_c;
    moved = incline(th, beta, &a, &el);
    assert_true(moved > 1000 * el);
    double a_th = g * (sin(th) - cos(th) * beta / 3.0) / 1.5;
    assert_close(a, a_th, 0.01 * a_th);
}

/* van der Waals pull-in: two disks a few nanometres apart attract, touch and settle (with a
 * dashpot) where the spring balances the constant in-contact attraction: un = Fv0 / kn. */
static void vdw_pull_in(void **state) {
    (void)state;
    dem_world *w = world(2);
    const double A = 4.3e-20, D = 10e-9, beta = 1.0;
    dem_world_edit_material(w)->beta = beta;
    dem_world_edit_material(w)->zeta_n = 0.7;
    dem_world_edit_env(w)->vdw = 1;
    dem_world_edit_env(w)->hamaker = A;
    dem_world_edit_env(w)->micro_separation = D;
    dem_world_edit_env(w)->cut_fraction = 0.01;
    const double r = 2.5e-4;
    dem_world_add(w, 0, 0, r, 0, 0, 0);
    dem_world_add(w, 2 * r + 15e-9, 0, r, 0, 0, 0);
    dem_world_prepare(w);
    const double fv0 = A * beta * r / (6 * M_PI * D * D * D); /* common radius r */
    const double meff = 0.5 * mass(r);
    const double k = KN + 3 * fv0 / (D * 0.99);
    dem_world_set_dt(w, 0.05 * sqrt(meff / k));
    for (int s = 0; s < 200000; s++) assert_int_equal(dem_world_step(w), DEM_OK);
    double un = 2 * r - (dem_world_bodies(w)[1].x - dem_world_bodies(w)[0].x);
    assert_rel(un, fv0 / KN, 1e-6);
    dem_world_destroy(w);
}

/* Energy never increases in an undamped closed system: disks with friction and rolling
 * resistance bouncing in a box of walls, no gravity, no dashpot, no local damping. Energy =
 * kinetic (with the leapfrog's shadow form m v(t - dt/2) . v(t + dt/2) / 2, conserved exactly
 * by a linear spring) + normal, tangential and rolling springs. Friction and the caps only
 * remove energy. What a time-stepper may add is the error of the step in which a contact
 * starts or ends between two samples: at most the spring energy kn un^2 / 2 of the first (or
 * last) sampled overlap. The test adds that up over every onset and release it sees (from the
 * positions, independently of the code's lists) and asserts E(t) <= E(0) + that budget. */
/* The normal springs' energy at the current positions x_n. */
static double normal_energy(const dem_world *w) {
    double e = 0;
    for (int i = 0; i < dem_world_count(w); i++) {
        int first, end;
        dem_world_row(w, i, &first, &end);
        for (int p = first; p < end; p++) {
            dem_entry q;
            dem_world_entry(w, i, p, &q);
            const dem_body *a = &dem_world_bodies(w)[i], *b = &dem_world_bodies(w)[q.j];
            double un = a->r + b->r - hypot(b->x - a->x, b->y - a->y);
            if (un > 0) e += 0.5 * dem_world_material(w)->kn * un * un;
        }
    }
    for (int k = 0; k < dem_world_wall_count(w); k++) {
        const dem_wall *wl = &dem_world_walls(w)[k];
        for (int q = 0; q < wl->n_nb; q++) {
            const dem_body *a = &dem_world_bodies(w)[wl->nb[q].i];
            double dist = wl->x1 == wl->x2 ? fabs(a->x - wl->x1) : fabs(a->y - wl->y1);
            double un = a->r - dist;
            if (un > 0) e += 0.5 * wl->kn * un * un;
        }
    }
    return e;
}

/* The tangential and rolling springs' energy as the last force evaluation left them: that
 * evaluation advanced them to the same instant x_n (the increments use v(t - dt/2), just
 * as the positions do), so this is read after the step that evaluated at x_n. */
static double history_energy(const dem_world *w) {
    double e = 0;
    for (int i = 0; i < dem_world_count(w); i++) {
        int first, end;
        dem_world_row(w, i, &first, &end);
        for (int p = first; p < end; p++) {
            dem_entry entry;
            dem_world_entry(w, i, p, &entry);
            const dem_entry *nb = &entry;
            const dem_body *a = &dem_world_bodies(w)[i], *b = &dem_world_bodies(w)[nb->j];
            double rc = 2 * a->r * b->r / (a->r + b->r), B = dem_world_material(w)->beta * rc;
            double kr = dem_world_material(w)->kn * B * B / 12;
            e += 0.5 * nb->ft * nb->ft / dem_world_material(w)->ks;
            if (kr > 0) e += 0.5 * nb->mr * nb->mr / kr;
        }
    }
    for (int k = 0; k < dem_world_wall_count(w); k++) {
        const dem_wall *wl = &dem_world_walls(w)[k];
        for (int q = 0; q < wl->n_nb; q++) e += 0.5 * wl->nb[q].ft * wl->nb[q].ft / wl->ks;
    }
    return e;
}

static void energy_never_increases(void **state) {
    (void)state;
    dem_world *w = world(64);
    dem_world_edit_material(w)->mu = 0.5;
    dem_world_edit_material(w)->beta = 0.5;
    dem_world_edit_material(w)->rolling = 1;
    dem_rng g;
    dem_rng_seed(&g, 11);
    const double L = 0.03;
    for (int i = 0; i < 8; i++)
        for (int j = 0; j < 8; j++)
            dem_world_add(w, (i + 0.5) * L / 8, (j + 0.5) * L / 8,
                          R * (0.8 + 0.4 * dem_rng_uniform(&g)), 0.5 * (dem_rng_uniform(&g) - 0.5),
                          0.5 * (dem_rng_uniform(&g) - 0.5), 100 * (dem_rng_uniform(&g) - 0.5));
    dem_world_add_wall(w, 0, 0, L, 0);
    dem_world_add_wall(w, L, L, 0, L);
    dem_world_add_wall(w, 0, L, 0, 0);
    dem_world_add_wall(w, L, 0, L, L);
    for (int k = 0; k < 4; k++) dem_world_edit_wall(w, k)->mu = 0.5;
    dem_world_prepare(w);
    dem_world_set_dt(w, 0.02 * sqrt(mass(0.8 * R) / KN));
    double *vx0 = malloc(64 * sizeof *vx0), *vy0 = malloc(64 * sizeof *vy0),
           *w0 = malloc(64 * sizeof *w0);
    double e0 = -1, e_end = 0, budget = 0, worst = -INFINITY;
    static double prev_un[64][68]; /* overlaps last step: pairs, then the 4 walls */
    memset(prev_un, 0, sizeof prev_un);
    for (int s = 0; s < 60000; s++) {
        for (int i = 0; i < dem_world_count(w); i++) {
            vx0[i] = dem_world_bodies(w)[i].vx;
            vy0[i] = dem_world_bodies(w)[i].vy;
            w0[i] = dem_world_bodies(w)[i].w;
        }
        double pot = s > 0 ? normal_energy(w) : 0;
        assert_int_equal(dem_world_step(w), DEM_OK);
        if (s == 0) continue;
        pot += history_energy(w);
        double ke = 0;
        for (int i = 0; i < dem_world_count(w); i++) {
            const dem_body *b = &dem_world_bodies(w)[i];
            ke +=
                0.5 * (vx0[i] * b->vx + vy0[i] * b->vy) / b->inv_m + 0.5 * w0[i] * b->w / b->inv_i;
        }
        double e = ke + pot;
        /* onsets and releases, by id, from the positions before this step's update */
        for (int i = 0; i < dem_world_count(w); i++) {
            const dem_body *a = &dem_world_bodies(w)[i];
            int ia = dem_world_ids(w)[i];
            for (int j = 0; j < dem_world_count(w); j++) {
                if (j == i) continue;
                const dem_body *b = &dem_world_bodies(w)[j];
                int jb = dem_world_ids(w)[j];
                if (jb <= ia) continue;
                double un = a->r + b->r - hypot(b->x - a->x, b->y - a->y);
                un = un > 0 ? un : 0;
                if ((un > 0) != (prev_un[ia][jb] > 0))
                    budget += 0.5 * KN * fmax(un, prev_un[ia][jb]) * fmax(un, prev_un[ia][jb]);
                prev_un[ia][jb] = un;
            }
            double wun[4] = {a->r - a->y, a->r - (L - a->y), a->r - a->x, a->r - (L - a->x)};
            for (int k = 0; k < 4; k++) {
                double un = wun[k] > 0 ? wun[k] : 0;
                if ((un > 0) != (prev_un[ia][64 + k] > 0))
                    budget +=
                        0.5 * KN * fmax(un, prev_un[ia][64 + k]) * fmax(un, prev_un[ia][64 + k]);
                prev_un[ia][64 + k] = un;
            }
        }
        if (e0 < 0) e0 = e;
        worst = fmax(worst, e - (e0 + budget));
        e_end = e;
    }
    assert_le(worst, 0.0);
    assert_lt(budget, 1e-3 * e0); /* the budget is small: the test has teeth */
    assert_lt(e_end, 0.9 * e0); /* and friction did dissipate */
    free(vx0);
    free(vy0);
    free(w0);
    dem_world_destroy(w);
}

int main(void) {
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(head_on_elastic_impact),
        cmocka_unit_test(damped_impact_clipped_dashpot),
        cmocka_unit_test(damped_impact_mass_dashpot),
        cmocka_unit_test(oblique_impact_sliding),
        cmocka_unit_test(slide_then_roll),
        cmocka_unit_test(incline_rolling_resistance),
        cmocka_unit_test(vdw_pull_in),
        cmocka_unit_test(energy_never_increases),
    };
    return cmocka_run_group_tests_name("analytic scenes", tests, NULL, NULL);
}
