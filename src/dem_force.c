/* dem_force.c - the pair force loop, specialised per set of physics components.
 *
 * One generic loop body (pair_rows_generic) is instantiated for every combination of
 * rolling resistance, van der Waals, dashpots and periodic images, and for two ways of
 * delivering the forces:
 *   - scatter (one thread): the force on j is added to f[j] at once, the row's sum to f[i];
 *   - store (several threads): each entry's force is stored, and dem_force_gather adds, for
 *     each particle, the stored forces of the rows above it in row order, then its own row's
 *     sum. This is exactly the sequence of additions the scatter form performs on that
 *     particle, so one and several threads give the same bits (tests/test_determinism.c).
 * A component that is off is compiled out of its variants: it costs nothing.
 */
#include "dem_force.h"

#include <math.h>
#include <string.h>

static inline __attribute__((always_inline)) void
pair_rows_generic(dem_world *restrict w, int i0, int i1, double *worst_out, const int roll,
                  const int vdw, const int damp, const int per, const int store) {
    dem_body *restrict b = w->b;
    dem_force *restrict f = w->f;
    dem_nb *restrict nb = w->nb;
    const int *restrict start = w->nb_start;
    double *restrict pf = w->pair_f;
    dem_contact_params pp = w->pp;
    pp.rolling = roll;
    pp.vdw = vdw;
    pp.damping = damp;
    const double reach = w->reach;
    const double dt = w->dt;
    const double lim = w->overlap_limit;
    const double lx = w->cell.lx, ly = w->cell.ly;
    const double erx = w->cell.rate_x, ery = w->cell.rate_y;
    double worst = -INFINITY;

    for (int i = i0; i < i1; i++) {
        const dem_body bi = b[i];
        double afx = 0.0, afy = 0.0, at = 0.0;
        for (int p = start[i]; p < start[i + 1]; p++) {
            const int j = nb[p].j;
            const dem_body *bj = &b[j];
            double dx = bj->x - bi.x, dy = bj->y - bi.y;
            if (per) {
                const int img = nb[p].img;
                dx += (double)(img % 3 - 1) * lx;
                dy += (double)(img / 3 - 1) * ly;
            }
            const double d2 = dx * dx + dy * dy;
            const double rs = bi.r + bj->r;
            const double rr = rs + reach;
            if (d2 >= rr * rr) {
                nb[p].ft = 0.0;
                nb[p].mr = 0.0;
                nb[p].flags = 0;
                if (store) {
                    pf[3 * p] = 0.0;
                    pf[3 * p + 1] = 0.0;
                    pf[3 * p + 2] = 0.0;
                }
                continue;
            }
            const double d = sqrt(d2);
            const double inv_d = 1.0 / d;
            dem_contact_in c;
            c.nx = dx * inv_d;
            c.ny = dy * inv_d;
            c.un = rs - d;
            worst = dem_max(worst, c.un - lim * dem_min(bi.r, bj->r));
            c.dvx = bj->vx - bi.vx;
            c.dvy = bj->vy - bi.vy;
            if (per) { /* affine flow of the deforming cell between the two centres */
                c.dvx += erx * dx;
                c.dvy += ery * dy;
            }
            c.wi = bi.w;
            c.wj = bj->w;
            c.ri = bi.r;
            c.rj = bj->r;
            c.rc = law_common_radius(bi.r, bj->r);
            c.m_eff = damp ? 1.0 / (bi.inv_m + bj->inv_m) : 0.0;
            c.i_eff = damp ? 1.0 / (bi.inv_i + bj->inv_i) : 0.0;
            c.dt = dt;
            dem_contact_hist h = {nb[p].ft, nb[p].mr};
            const dem_contact_out o = dem_contact_eval(&pp, &c, &h);
            nb[p].ft = h.ft;
            nb[p].mr = h.mr;
            nb[p].flags = (short)((c.un > 0.0) | (o.sliding << 1) | (o.rolling_cap << 2));
            /* Force on j: fn n + ft t with t = (-ny, nx). */
            const double fx = o.fn * c.nx - o.ft * c.ny;
            const double fy = o.fn * c.ny + o.ft * c.nx;
            const double ti = -bi.r * o.ft - o.mr;
            const double tj = -bj->r * o.ft + o.mr;
            afx -= fx;
            afy -= fy;
            at += ti;
            if (store) {
                pf[3 * p] = fx;
                pf[3 * p + 1] = fy;
                pf[3 * p + 2] = tj;
            } else {
                f[j].fx += fx;
                f[j].fy += fy;
                f[j].t += tj;
            }
        }
        if (store) {
            w->own[i].fx = afx;
            w->own[i].fy = afy;
            w->own[i].t = at;
        } else {
            f[i].fx += afx;
            f[i].fy += afy;
            f[i].t += at;
        }
    }
    *worst_out = worst;
}

typedef void (*rows_fn)(dem_world *, int, int, double *);

#define ROWS(R, V, D, P, S)                                                                   \
    static void rows_##R##V##D##P##S(dem_world *w, int i0, int i1, double *worst) {          \
        pair_rows_generic(w, i0, i1, worst, R, V, D, P, S);                                  \
    }
#define ROWS_S(R, V, D, P) ROWS(R, V, D, P, 0) ROWS(R, V, D, P, 1)
#define ROWS_P(R, V, D) ROWS_S(R, V, D, 0) ROWS_S(R, V, D, 1)
#define ROWS_D(R, V) ROWS_P(R, V, 0) ROWS_P(R, V, 1)
#define ROWS_V(R) ROWS_D(R, 0) ROWS_D(R, 1)
ROWS_V(0)
ROWS_V(1)

#define E(R, V, D, P) {rows_##R##V##D##P##0, rows_##R##V##D##P##1}
static const rows_fn table[16][2] = {
    E(0, 0, 0, 0), E(0, 0, 0, 1), E(0, 0, 1, 0), E(0, 0, 1, 1),
    E(0, 1, 0, 0), E(0, 1, 0, 1), E(0, 1, 1, 0), E(0, 1, 1, 1),
    E(1, 0, 0, 0), E(1, 0, 0, 1), E(1, 0, 1, 0), E(1, 0, 1, 1),
    E(1, 1, 0, 0), E(1, 1, 0, 1), E(1, 1, 1, 0), E(1, 1, 1, 1),
};

static int variant(const dem_world *w) {
    return (w->pp.rolling ? 8 : 0) | (w->pp.vdw ? 4 : 0) | (w->pp.damping ? 2 : 0) |
           (w->cell.on ? 1 : 0);
}

double dem_force_pairs(dem_world *w, int i0, int i1, int store) {
    double worst;
    table[variant(w)][store ? 1 : 0](w, i0, i1, &worst);
    return worst;
}

void dem_force_gather(dem_world *w, int k0, int k1) {
    const double *pf = w->pair_f;
    const int *ts = w->tr_start, *ti = w->tr_idx;
    for (int k = k0; k < k1; k++) {
        double sx = 0.0, sy = 0.0, st = 0.0;
        for (int q = ts[k]; q < ts[k + 1]; q++) {
            const int p = ti[q];
            sx += pf[3 * p];
            sy += pf[3 * p + 1];
            st += pf[3 * p + 2];
        }
        w->f[k].fx = sx + w->own[k].fx;
        w->f[k].fy = sy + w->own[k].fy;
        w->f[k].t = st + w->own[k].t;
    }
}

/* Disk-wall contacts: the same composed law with rj -> infinity (r = 2 ri), the wall's own
 * kn, ks and mu, rolling only if the wall has it, never van der Waals (MODEL.md "Walls").
 * Serial and in wall order, so wall forces (which drive the servo) are deterministic. */
double dem_force_walls(dem_world *w) {
    double worst = -INFINITY;
    const double lim = w->overlap_limit;
    for (int k = 0; k < w->n_walls; k++) {
        dem_wall *wl = &w->walls[k];
        dem_contact_params pp = w->pp;
        pp.kn = wl->kn;
        pp.ks = wl->ks;
        pp.mu = wl->mu;
        pp.vdw = 0;
        pp.rolling = wl->rolling && w->pp.rolling;
        const double ex = wl->x2 - wl->x1, ey = wl->y2 - wl->y1;
        const double l2 = ex * ex + ey * ey;
        double wfx = 0.0, wfy = 0.0, ksum = 0.0;
        int nc = 0;
        for (int e = 0; e < wl->n_nb; e++) {
            dem_wnb *we = &wl->nb[e];
            const int i = we->i;
            const dem_body *bi = &w->b[i];
            double s = l2 > 0.0 ? ((bi->x - wl->x1) * ex + (bi->y - wl->y1) * ey) / l2 : 0.0;
            s = s < 0.0 ? 0.0 : (s > 1.0 ? 1.0 : s);
            const double dx = wl->x1 + s * ex - bi->x, dy = wl->y1 + s * ey - bi->y;
            const double d2 = dx * dx + dy * dy;
            if (d2 >= bi->r * bi->r || d2 == 0.0) {
                we->ft = 0.0;
                we->mr = 0.0;
                continue;
            }
            const double d = sqrt(d2);
            dem_contact_in c;
            c.nx = dx / d;
            c.ny = dy / d;
            c.un = bi->r - d;
            worst = dem_max(worst, c.un - lim * bi->r);
            c.dvx = wl->vx - bi->vx;
            c.dvy = wl->vy - bi->vy;
            c.wi = bi->w;
            c.wj = 0.0;
            c.ri = bi->r;
            c.rj = 0.0;
            c.rc = law_common_radius_wall(bi->r);
            c.m_eff = 1.0 / bi->inv_m;
            c.i_eff = 1.0 / bi->inv_i;
            c.dt = w->dt;
            dem_contact_hist h = {we->ft, we->mr};
            const dem_contact_out o = dem_contact_eval(&pp, &c, &h);
            we->ft = h.ft;
            we->mr = h.mr;
            const double fx = o.fn * c.nx - o.ft * c.ny; /* on the wall */
            const double fy = o.fn * c.ny + o.ft * c.nx;
            w->f[i].fx -= fx;
            w->f[i].fy -= fy;
            w->f[i].t += -bi->r * o.ft - o.mr;
            wfx += fx;
            wfy += fy;
            /* How the force answers a wall move of v dt: kn from the spring, c / dt from the
             * dashpot (c v = c (v dt) / dt). A servo that ignored the second would chatter. */
            ksum += wl->kn;
            if (pp.damping && pp.zeta_n > 0.0)
                ksum += law_normal_dashpot_coef(pp.zeta_n, c.m_eff, wl->kn) / w->dt;
            nc++;
        }
        wl->fx = wfx;
        wl->fy = wfy;
        wl->kn_sum = ksum;
        wl->n_contacts = nc;
    }
    return worst;
}
