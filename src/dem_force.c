/* dem_force.c - the pair force loop, specialised per set of physics components, and the plan
 * it follows.
 *
 * One generic loop body (rows_blocked: the contact law as a vector loop over blocks of entries;
 * rows_generic is the same loop written plainly, kept as the reference: build with
 * -DROWS_BODY=rows_generic and tests/bench_core's state hash must not change) is instantiated
 * for every combination of rolling resistance, van der Waals, dashpots and periodic images (a
 * component that is off is compiled out of its variants: it costs nothing), and for three
 * modes:
 *   - FORCES: forces only, added to w->f (dem_force_pairs: the tests' entry point);
 *   - FUSED:  one thread; the force on j is added to f[j] at once, the row's sum to f[i]; and
 *             since every pair of the half list has j > i, the force on i is complete when its
 *             own row is done and no later row reads it, so i is integrated right there
 *             (dem_integrate.h) while its state is in cache: the step makes one pass over the
 *             particles, not two;
 *   - SPLIT:  several threads, each its own range of rows (slots are in cell-grid order, so a
 *             range is a band of the domain). A pair whose j lies in a later thread's range
 *             (a "band" particle: just across the boundary, or across the periodic seam) cannot
 *             be added to f[j] by this thread; it is stored, and so is every other contribution
 *             to that band particle, at positions laid out at the plan in the particle's order.
 *             After a barrier each thread sums its band particles' stored contributions in row
 *             order, then their own row: exactly the sequence of additions the one-thread loop
 *             performs on that particle, so one and several threads give the same bits
 *             (tests/test_determinism.c). Everything else is added and integrated at once, as in
 *             FUSED. Only the band (a few per cent of the particles) goes through memory twice.
 * Particles within reach of a wall wait until the wall forces are added (dem_step.c), so the
 * order of additions is pairs, then walls, whatever the thread count.
 *
 * The plan (dem_force_plan, after each rebuild or a change of thread count) also computes each
 * entry's constants (dem_contact_pair: contact width, dashpot coefficients) from the two radii
 * and masses: the same expressions the law evaluates, once per rebuild instead of once per
 * step, which removes four square roots and five divisions from each contact. They are kept
 * one array per quantity, and only those the parameters make non-zero (the calibrated lunar
 * material, without dashpots, keeps 8 bytes per entry, the benchmark's law 32); the rolling
 * stiffness kn B^2 / 12 and Fv0 = A B / (6 pi D^3) are formed from B in the loop by the same
 * expressions. At 400,000 disks the step streams its arrays from memory, so bytes per entry
 * are time (docs/performance.md). Radii changed between rebuilds (a biaxial sample grows its
 * grains) are announced with dem_world_radii_changed, and the next step recomputes them all.
 */
#include "dem_force.h"

#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "dem_integrate.h"
#include "dem_mem.h"

static int grow(void *pp, int *cap, int n, size_t size) {
    void **a = pp;
    if (n <= *cap && *a) return 0;
    int c = *cap > 0 ? *cap : 256;
    while (c < n) c *= 2;
    void *na = realloc(*a, (size_t)c * size);
    if (!na) return -1;
    *a = na;
    *cap = c;
    return 0;
}

/* Which per-entry constants the parameters make non-zero (dem_contact_pair_of): B for rolling
 * resistance or van der Waals, each dashpot coefficient when its damping ratio is set. */
static void pair_needs(const dem_contact_params *p, int *nB, int *ncn, int *nct, int *ncr) {
    *nB = p->rolling || p->vdw;
    *ncn = p->damping && p->zeta_n > 0.0;
    *nct = p->damping && p->zeta_t > 0.0;
    *ncr = p->rolling && p->damping && p->zeta_roll > 0.0;
}

/* One constants array, cap entries long when needed, freed when not. */
static int pk_array(double **a, int need, int cap) {
    if (!need) {
        free(*a);
        *a = NULL;
        return 0;
    }
    double *na = realloc(*a, (size_t)cap * sizeof *na);
    if (!na) return -1;
    dem_mem_hint_huge(na, (size_t)cap * sizeof *na);
    *a = na;
    return 0;
}

/* A pair's constants from the two bodies' radii, inverse masses and inverse moments of
 * inertia: rc = 2 ri rj / (ri + rj), m* = 1 / (1/mi + 1/mj), I* = 1 / (1/Ii + 1/Ij). */
DEM_INLINE dem_contact_pair pair_of_bodies(const dem_contact_params *pp, double ri, double rj, double imi,
                                           double imj, double iii, double iij) {
    return dem_contact_pair_of(pp, law_common_radius(ri, rj), 1.0 / (imi + imj), 1.0 / (iii + iij));
}

/* When the loop forms the constants instead of reading them (DEM_PK_AUTO): three or more of
 * them per entry (the three dashpots: 3 square roots and 3 divisions per entry formed) and
 * arrays that would not stay in the cache. Measured here (docs/performance.md "Formed or
 * stored"): the benchmark law's 32 bytes per entry at 400,000 disks (30 MB), formed, 10 %
 * faster; at 40,000 (3 MB) and 4,000, stored, 7 % faster; the Jiang bench's 16 bytes, stored,
 * faster at every size. */
enum { PK_FORM_ENTRY_BYTES = 24 };
#define PK_FORM_TOTAL_BYTES (16.0 * 1024 * 1024)

/* Every entry's constants from the current radii and masses: dem_contact_pair_of, the laws'
 * own expressions (the rolling stiffness and Fv0 are formed from B in the loop, by the same
 * expressions), stored for the quantities that are not zero. */
static int pair_consts_all(dem_world *w) {
    const int n = w->n, ne = w->nb_n;
    int nB, ncn, nct, ncr;
    pair_needs(&w->pp, &nB, &ncn, &nct, &ncr);
    const int per_entry = (int)sizeof(double) * (nB + ncn + nct + ncr);
    w->pk_formed = per_entry > 0 && (w->pk_policy == DEM_PK_FORMED ||
                                     (w->pk_policy == DEM_PK_AUTO && per_entry >= PK_FORM_ENTRY_BYTES &&
                                      (double)ne * per_entry > PK_FORM_TOTAL_BYTES));
    if (w->pk_formed) nB = ncn = nct = ncr = 0;
    int cap = w->pk_cap > 0 ? w->pk_cap : 256;
    while (cap < ne + 1) cap *= 2;
    if (pk_array(&w->pk_B, nB, cap) || pk_array(&w->pk_cn, ncn, cap) || pk_array(&w->pk_ct, nct, cap) ||
        pk_array(&w->pk_cr, ncr, cap))
        return -1;
    w->pk_cap = cap;
    w->pk_stale = 0;
    if (!(nB || ncn || nct || ncr)) return 0; /* nothing stored: the loop forms them, or none */
    for (int i = 0; i < n; i++) {
        const dem_body *bi = &w->b[i];
        for (int p = w->nb_start[i]; p < w->nb_start[i + 1]; p++) {
            const dem_body *bj = &w->b[w->nb[p].j];
            const dem_contact_pair k = pair_of_bodies(&w->pp, bi->r, bj->r, bi->inv_m, bj->inv_m, bi->inv_i, bj->inv_i);
            if (nB) w->pk_B[p] = k.B;
            if (ncn) w->pk_cn[p] = k.cn;
            if (nct) w->pk_ct[p] = k.ct;
            if (ncr) w->pk_cr[p] = k.cr;
        }
    }
    return 0;
}

/* Entry p's constants as dem_contact_pair_of gives them (the loop's reference form). */
static inline __attribute__((always_inline)) dem_contact_pair pair_k(const dem_world *w, const dem_contact_params *pp,
                                                                     int p) {
    return dem_contact_pair_from(pp, w->pk_B ? w->pk_B[p] : 0.0, w->pk_cn ? w->pk_cn[p] : 0.0,
                                 w->pk_ct ? w->pk_ct[p] : 0.0, w->pk_cr ? w->pk_cr[p] : 0.0);
}

int dem_force_plan(dem_world *w, int T) {
    const int n = w->n, ne = w->nb_n;
    if (T < 1) T = 1;
    if (T > 64) T = 64;
    if (pair_consts_all(w)) return -1;

    /* Walls: their particles are integrated after the wall forces. */
    unsigned char *fl = w->pflag;
    if (n > 0) memset(fl, 0, (size_t)n);
    for (int k = 0; k < w->n_walls; k++)
        for (int e = 0; e < w->walls[k].n_nb; e++) fl[w->walls[k].nb[e].i] |= DEM_P_WALL;
    int nw = 0;
    for (int i = 0; i < n; i++) nw += (fl[i] & DEM_P_WALL) != 0;
    if (grow(&w->wdef, &w->wdef_cap, nw + 1, sizeof *w->wdef)) return -1;
    w->n_wdef = 0;
    for (int i = 0; i < n; i++)
        if (fl[i] & DEM_P_WALL) w->wdef[w->n_wdef++] = i;

    /* Rows per thread, balanced by entries (the pair loop's work) with one entry's worth
     * per particle for the integration. */
    w->chunk[0] = 0;
    {
        const double total = (double)ne + n;
        int t = 1;
        for (int i = 0; i < n && t < T; i++) {
            while (t < T && (double)(w->nb_start[i] + i) >= total * t / T) w->chunk[t++] = i;
        }
        while (t < T) w->chunk[t++] = n;
        w->chunk[T] = n;
    }

    /* Band particles: j of an entry whose row belongs to an earlier thread. */
    w->n_band = 0;
    if (T > 1) {
        for (int t = 0; t < T; t++)
            for (int i = w->chunk[t]; i < w->chunk[t + 1]; i++)
                for (int p = w->nb_start[i]; p < w->nb_start[i + 1]; p++)
                    if (w->nb[p].j >= w->chunk[t + 1]) fl[w->nb[p].j] |= DEM_P_BAND;
        int nbnd = 0;
        for (int i = 0; i < n; i++) nbnd += (fl[i] & DEM_P_BAND) != 0;
        if (grow(&w->band, &w->band_cap, nbnd + 1, sizeof *w->band)) return -1;
        int cap_bt = 0, cap_own = 0;
        free(w->bt_start);
        free(w->own);
        w->bt_start = NULL;
        w->own = NULL;
        if (grow(&w->bt_start, &cap_bt, nbnd + 1, sizeof *w->bt_start) ||
            grow(&w->own, &cap_own, nbnd + 1, sizeof *w->own))
            return -1;
        int *bidx = malloc((size_t)(n ? n : 1) * sizeof *bidx);
        if (!bidx) return -1;
        for (int t = 0, i = 0; i < n; i++) {
            while (t < T && i >= w->chunk[t]) w->band_first[t++] = w->n_band;
            bidx[i] = -1;
            if (fl[i] & DEM_P_BAND) {
                bidx[i] = w->n_band;
                w->band[w->n_band++] = i;
            }
        }
        for (int t = 0; t <= T; t++)
            if (w->chunk[t] >= n) w->band_first[t] = w->n_band;
        /* Stored positions: per band particle, its contributions in row order. */
        int *bt = w->bt_start;
        memset(bt, 0, (size_t)(w->n_band + 1) * sizeof *bt);
        for (int p = 0; p < ne; p++)
            if (bidx[w->nb[p].j] >= 0) bt[bidx[w->nb[p].j] + 1]++;
        for (int b = 0; b < w->n_band; b++) bt[b + 1] += bt[b];
        const int stored = bt[w->n_band];
        if (grow(&w->dst, &w->dst_cap, ne + 1, sizeof *w->dst) ||
            grow(&w->pair_f, &w->pair_f_cap, 3 * stored + 3, sizeof *w->pair_f)) {
            free(bidx);
            return -1;
        }
        int *fill = malloc((size_t)(w->n_band + 1) * sizeof *fill);
        if (!fill) {
            free(bidx);
            return -1;
        }
        memcpy(fill, bt, (size_t)(w->n_band + 1) * sizeof *fill);
        for (int p = 0; p < ne; p++) {
            const int b = bidx[w->nb[p].j];
            w->dst[p] = b >= 0 ? fill[b]++ : -1;
        }
        free(fill);
        free(bidx);
    }
    /* Row starts per entry, for the block loop's gather (rows_blocked). */
    if (grow(&w->row_mk, &w->row_mk_cap, ne + 1, 1)) return -1;
    memset(w->row_mk, 0, (size_t)ne + 1);
    for (int i = 1; i < n; i++) {
        unsigned char *m = &w->row_mk[w->nb_start[i]];
        if (*m < 255) (*m)++;
    }
    w->plan_threads = T;
    return 0;
}

int dem_force_refresh(dem_world *w) { return w->pk_stale ? pair_consts_all(w) : 0; }

enum { MODE_FORCES, MODE_FUSED, MODE_SPLIT };

static inline __attribute__((always_inline)) void
rows_generic(dem_world *restrict w, int t, int i0, int i1, const dem_integ *q, dem_integ_acc *acc,
             double *worst_out, const int roll, const int vdw, const int damp, const int per, const int mode,
             const int kin) {
    dem_body *restrict b = w->b;
    dem_force *restrict f = w->f;
    dem_nb *restrict nb = w->nb;
    const int *restrict start = w->nb_start;
    const int *restrict dst = w->dst;
    const unsigned char *restrict fl = w->pflag;
    double *restrict pf = w->pair_f;
    dem_force *restrict own = w->own;
    dem_contact_params pp = w->pp;
    pp.rolling = roll;
    pp.vdw = vdw;
    pp.damping = damp;
    const double reach = w->reach;
    const double dt = w->dt;
    const double lim = w->overlap_limit;
    const double erx = w->cell.rate_x, ery = w->cell.rate_y;
    double shx[9], shy[9]; /* periodic image m of j: shift (m % 3 - 1) lx, (m / 3 - 1) ly */
    for (int m = 0; m < 9; m++) {
        shx[m] = (double)(m % 3 - 1) * w->cell.lx;
        shy[m] = (double)(m / 3 - 1) * w->cell.ly;
    }
    int band_next = mode == MODE_SPLIT ? w->band_first[t] : 0;
    double *restrict x0 = w->x0, *restrict y0 = w->y0, *restrict th = w->theta;
    dem_integ qq;
    memset(&qq, 0, sizeof qq);
    if (mode != MODE_FORCES) qq = *q;
    double worst = -INFINITY;
    dem_integ_acc a = {0.0, 0.0, 0.0};
    if (mode != MODE_FORCES) a = *acc;

    for (int i = i0; i < i1; i++) {
        const dem_body bi = b[i];
        double afx = 0.0, afy = 0.0, at = 0.0;
        for (int p = start[i]; p < start[i + 1]; p++) {
            const int j = nb[p].j;
            const dem_body *bj = &b[j];
            double dx = bj->x - bi.x, dy = bj->y - bi.y;
            if (per) {
                const int img = nb[p].img;
                dx += shx[img];
                dy += shy[img];
            }
            const double d2 = dx * dx + dy * dy;
            const double rs = bi.r + bj->r;
            const double rr = rs + reach;
            if (d2 >= rr * rr) {
                nb[p].ft = 0.0;
                nb[p].mr = 0.0;
                nb[p].flags = 0;
                if (mode == MODE_SPLIT && dst[p] >= 0) {
                    pf[3 * dst[p]] = 0.0;
                    pf[3 * dst[p] + 1] = 0.0;
                    pf[3 * dst[p] + 2] = 0.0;
                }
                continue;
            }
            const dem_contact_pair k =
                kin ? pair_of_bodies(&pp, bi.r, bj->r, bi.inv_m, bj->inv_m, bi.inv_i, bj->inv_i) : pair_k(w, &pp, p);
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
            c.dt = dt;
            dem_contact_hist h = {nb[p].ft, nb[p].mr};
            const dem_contact_out o = dem_contact_eval_pair(&pp, &k, &c, &h);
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
            if (mode == MODE_SPLIT && dst[p] >= 0) {
                pf[3 * dst[p]] = fx;
                pf[3 * dst[p] + 1] = fy;
                pf[3 * dst[p] + 2] = tj;
            } else {
                f[j].fx += fx;
                f[j].fy += fy;
                f[j].t += tj;
            }
        }
        if (mode == MODE_SPLIT && (fl[i] & DEM_P_BAND)) {
            own[band_next].fx = afx;
            own[band_next].fy = afy;
            own[band_next].t = at;
            band_next++;
            continue;
        }
        const double fx = f[i].fx + afx, fy = f[i].fy + afy, tq = f[i].t + at;
        f[i].fx = fx;
        f[i].fy = fy;
        f[i].t = tq;
        if (mode != MODE_FORCES && !(fl[i] & DEM_P_WALL))
            dem_integrate_body(&b[i], &x0[i], &y0[i], &th[i], &qq, fx, fy, tq, &a);
    }
    *worst_out = worst;
    if (mode != MODE_FORCES) *acc = a;
}

/* The same loop in blocks of BLK entries, in three phases, so that the contact law runs as a
 * vector loop: (1) gather: each entry's geometry, relative motion, pair constants and history
 * into arrays, one per quantity; (2) compute: the contact law for every entry of the block, in
 * range or not (out of range the results are discarded), a loop without branches that the
 * compiler vectorises (#pragma omp simd); (3) scatter: in entry order, the forces added and the
 * rows finished exactly as rows_generic does. Vector lanes compute the same IEEE operations
 * as scalar code (no FMA: -ffp-contract=off), and every sum and maximum is taken in phase 3 in
 * the original order, so the results are the same bits as rows_generic's. */
enum { BLK = 64 };

typedef struct {
    double dx[BLK], dy[BLK], rs[BLK], dvx[BLK], dvy[BLK], wi[BLK], wj[BLK], ri[BLK], rj[BLK];
    double B[BLK], cn[BLK], ct[BLK], cr[BLK];
    double imi[BLK], imj[BLK], iii[BLK], iij[BLK];
    double ft[BLK], mr[BLK];
    double fx[BLK], fy[BLK], ti[BLK], tj[BLK], wv[BLK];
    int flags[BLK], inr[BLK], ie[BLK];
} blk_t;

static inline __attribute__((always_inline)) void
blk_compute(blk_t *restrict s, int cnt, const dem_contact_params *restrict ppp, double reach, double dt,
            double lim, double erx, double ery, const int per, const int kin) {
    const dem_contact_params pp = *ppp;
#pragma omp simd
    for (int e = 0; e < cnt; e++) {
        const double dx = s->dx[e], dy = s->dy[e];
        const double d2 = dx * dx + dy * dy;
        const double rs = s->rs[e];
        const double rr = rs + reach;
        const int in = !(d2 >= rr * rr);
        const double d = sqrt(d2);
        const double inv_d = 1.0 / d;
        dem_contact_in c;
        c.nx = dx * inv_d;
        c.ny = dy * inv_d;
        c.un = rs - d;
        s->wv[e] = c.un - lim * dem_min(s->ri[e], s->rj[e]);
        c.dvx = s->dvx[e];
        c.dvy = s->dvy[e];
        if (per) {
            c.dvx += erx * dx;
            c.dvy += ery * dy;
        }
        c.wi = s->wi[e];
        c.wj = s->wj[e];
        c.ri = s->ri[e];
        c.rj = s->rj[e];
        c.dt = dt;
        c.rc = c.m_eff = c.i_eff = 0.0; /* not read: the pair constants carry them */
        const dem_contact_pair k = kin ? pair_of_bodies(&pp, c.ri, c.rj, s->imi[e], s->imj[e], s->iii[e], s->iij[e])
                                       : dem_contact_pair_from(&pp, s->B[e], s->cn[e], s->ct[e], s->cr[e]);
        dem_contact_hist h = {s->ft[e], s->mr[e]};
        const dem_contact_out o = dem_contact_eval_pair(&pp, &k, &c, &h);
        s->fx[e] = o.fn * c.nx - o.ft * c.ny;
        s->fy[e] = o.fn * c.ny + o.ft * c.nx;
        s->ti[e] = -c.ri * o.ft - o.mr;
        s->tj[e] = -c.rj * o.ft + o.mr;
        s->ft[e] = h.ft;
        s->mr[e] = h.mr;
        s->flags[e] = (c.un > 0.0) | (o.sliding << 1) | (o.rolling_cap << 2);
        s->inr[e] = in;
    }
}

static inline __attribute__((always_inline)) void
rows_blocked(dem_world *restrict w, int t, int i0, int i1, const dem_integ *q, dem_integ_acc *acc,
             double *worst_out, const int roll, const int vdw, const int damp, const int per, const int mode,
             const int kin) {
    dem_body *restrict b = w->b;
    dem_force *restrict f = w->f;
    dem_nb *restrict nb = w->nb;
    const double *restrict pkB = w->pk_B, *restrict pkcn = w->pk_cn, *restrict pkct = w->pk_ct,
                           *restrict pkcr = w->pk_cr;
    const int *restrict start = w->nb_start;
    const unsigned char *restrict mk = w->row_mk;
    const int *restrict dst = w->dst;
    const unsigned char *restrict fl = w->pflag;
    double *restrict pf = w->pair_f;
    dem_force *restrict own = w->own;
    dem_contact_params pp = w->pp;
    pp.rolling = roll;
    pp.vdw = vdw;
    pp.damping = damp;
    const double reach = w->reach;
    const double dt = w->dt;
    const double lim = w->overlap_limit;
    const double erx = w->cell.rate_x, ery = w->cell.rate_y;
    double shx[9], shy[9]; /* periodic image m of j: shift (m % 3 - 1) lx, (m / 3 - 1) ly */
    for (int m = 0; m < 9; m++) {
        shx[m] = (double)(m % 3 - 1) * w->cell.lx;
        shy[m] = (double)(m / 3 - 1) * w->cell.ly;
    }
    int band_next = mode == MODE_SPLIT ? w->band_first[t] : 0;
    double *restrict x0 = w->x0, *restrict y0 = w->y0, *restrict th = w->theta;
    dem_integ qq;
    memset(&qq, 0, sizeof qq);
    if (mode != MODE_FORCES) qq = *q;
    double worst = -INFINITY;
    dem_integ_acc a = {0.0, 0.0, 0.0};
    if (mode != MODE_FORCES) a = *acc;
    blk_t s;

    /* Phase 3's row: the next row to finish and its sums so far. */
    int row = i0;
    double afx = 0.0, afy = 0.0, at = 0.0;
#define FINISH_ROW()                                                                            \
    do {                                                                                        \
        if (mode == MODE_SPLIT && (fl[row] & DEM_P_BAND)) {                                     \
            own[band_next].fx = afx;                                                            \
            own[band_next].fy = afy;                                                            \
            own[band_next].t = at;                                                              \
            band_next++;                                                                        \
        } else {                                                                                \
            const double fx_ = f[row].fx + afx, fy_ = f[row].fy + afy, tq_ = f[row].t + at;      \
            f[row].fx = fx_;                                                                    \
            f[row].fy = fy_;                                                                    \
            f[row].t = tq_;                                                                     \
            if (mode != MODE_FORCES && !(fl[row] & DEM_P_WALL))                                 \
                dem_integrate_body(&b[row], &x0[row], &y0[row], &th[row], &qq, fx_, fy_, tq_, &a); \
        }                                                                                       \
        afx = afy = at = 0.0;                                                                   \
        row++;                                                                                  \
    } while (0)

    const int p_end = start[i1];
    /* Phase 1's row. Entry p's row is the previous entry's plus the rows that start at p,
     * mk[p]: no branch that depends on the data. Walking instead (while p >= start[gi + 1])
     * mispredicted at row ends once the step's branch pattern outgrew the predictor: from
     * 16,000 disks up it cost 5 to 13 % of the step (docs/performance.md "Cost against
     * size"). The walk stays as the check, never taken unless mk[p] was capped. */
    int gi = i0;
    if (start[i0] < p_end) {
        while (start[i0] >= start[gi + 1]) gi++;
        gi -= mk[start[i0]]; /* the first entry adds it back */
    }
    for (int pa = start[i0]; pa < p_end; pa += BLK) {
        const int cnt = p_end - pa < BLK ? p_end - pa : BLK;
        /* 1. gather */
        for (int e = 0; e < cnt; e++) {
            const int p = pa + e;
            gi += mk[p];
            while (p >= start[gi + 1]) gi++;
            const dem_body *bi = &b[gi];
            const int j = nb[p].j;
            const dem_body *bj = &b[j];
            double dx = bj->x - bi->x, dy = bj->y - bi->y;
            if (per) {
                const int img = nb[p].img;
                dx += shx[img];
                dy += shy[img];
            }
            const double rs = bi->r + bj->r;
            s.ie[e] = gi;
            s.dx[e] = dx;
            s.dy[e] = dy;
            s.rs[e] = rs;
            s.dvx[e] = bj->vx - bi->vx;
            s.dvy[e] = bj->vy - bi->vy;
            s.wi[e] = bi->w;
            s.wj[e] = bj->w;
            s.ri[e] = bi->r;
            s.rj[e] = bj->r;
            if (kin) {
                s.imi[e] = bi->inv_m;
                s.imj[e] = bj->inv_m;
                s.iii[e] = bi->inv_i;
                s.iij[e] = bj->inv_i;
            } else {
                s.B[e] = pkB ? pkB[p] : 0.0;
                s.cn[e] = pkcn ? pkcn[p] : 0.0;
                s.ct[e] = pkct ? pkct[p] : 0.0;
                s.cr[e] = pkcr ? pkcr[p] : 0.0;
            }
            s.ft[e] = nb[p].ft;
            s.mr[e] = nb[p].mr;
        }
        /* 2. compute */
        blk_compute(&s, cnt, &pp, reach, dt, lim, erx, ery, per, kin);
        /* 3. scatter, in entry order */
        for (int e = 0; e < cnt; e++) {
            const int p = pa + e;
            while (row < s.ie[e]) FINISH_ROW();
            if (!s.inr[e]) {
                nb[p].ft = 0.0;
                nb[p].mr = 0.0;
                nb[p].flags = 0;
                if (mode == MODE_SPLIT && dst[p] >= 0) {
                    pf[3 * dst[p]] = 0.0;
                    pf[3 * dst[p] + 1] = 0.0;
                    pf[3 * dst[p] + 2] = 0.0;
                }
                continue;
            }
            worst = dem_max(worst, s.wv[e]);
            nb[p].ft = s.ft[e];
            nb[p].mr = s.mr[e];
            nb[p].flags = (short)s.flags[e];
            const double fx = s.fx[e], fy = s.fy[e], tj = s.tj[e];
            afx -= fx;
            afy -= fy;
            at += s.ti[e];
            if (mode == MODE_SPLIT && dst[p] >= 0) {
                pf[3 * dst[p]] = fx;
                pf[3 * dst[p] + 1] = fy;
                pf[3 * dst[p] + 2] = tj;
            } else {
                const int j = nb[p].j;
                f[j].fx += fx;
                f[j].fy += fy;
                f[j].t += tj;
            }
        }
    }
    while (row < i1) FINISH_ROW();
#undef FINISH_ROW
    *worst_out = worst;
    if (mode != MODE_FORCES) *acc = a;
}

typedef void (*rows_fn)(dem_world *, int, int, int, const dem_integ *, dem_integ_acc *, double *);

#ifndef ROWS_BODY
#define ROWS_BODY rows_blocked
#endif
#define ROWS(R, V, D, P, M)                                                                    \
    static void rows_##R##V##D##P##M(dem_world *w, int t, int i0, int i1, const dem_integ *q,  \
                                     dem_integ_acc *acc, double *worst) {                      \
        if (w->pk_formed)                                                                      \
            ROWS_BODY(w, t, i0, i1, q, acc, worst, R, V, D, P, M, 1);                          \
        else                                                                                   \
            ROWS_BODY(w, t, i0, i1, q, acc, worst, R, V, D, P, M, 0);                          \
    }
#define ROWS_M(R, V, D, P) ROWS(R, V, D, P, 0) ROWS(R, V, D, P, 1) ROWS(R, V, D, P, 2)
#define ROWS_P(R, V, D) ROWS_M(R, V, D, 0) ROWS_M(R, V, D, 1)
#define ROWS_D(R, V) ROWS_P(R, V, 0) ROWS_P(R, V, 1)
#define ROWS_V(R) ROWS_D(R, 0) ROWS_D(R, 1)
ROWS_V(0)
ROWS_V(1)

#define E(R, V, D, P) {rows_##R##V##D##P##0, rows_##R##V##D##P##1, rows_##R##V##D##P##2}
static const rows_fn table[16][3] = {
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
    (void)store;
    double worst = -INFINITY;
    if ((w->plan_threads == 0 && dem_force_plan(w, 1)) || dem_force_refresh(w)) return worst;
    table[variant(w)][MODE_FORCES](w, 0, i0, i1, NULL, NULL, &worst);
    return worst;
}

double dem_force_step_rows(dem_world *w, int t, const dem_integ *q, dem_integ_acc *acc) {
    double worst;
    if (t < 0) { /* all rows on this thread, whatever the plan */
        if (w->n > 0) memset(w->f, 0, (size_t)w->n * sizeof *w->f);
        table[variant(w)][MODE_FUSED](w, 0, 0, w->n, q, acc, &worst);
        return worst;
    }
    memset(w->f + w->chunk[t], 0, (size_t)(w->chunk[t + 1] - w->chunk[t]) * sizeof *w->f);
    table[variant(w)][w->plan_threads > 1 ? MODE_SPLIT : MODE_FUSED](w, t, w->chunk[t], w->chunk[t + 1], q, acc,
                                                                     &worst);
    return worst;
}

void dem_force_gather_band(dem_world *w, int t, const dem_integ *q, dem_integ_acc *acc) {
    const double *pf = w->pair_f;
    const int *bt = w->bt_start;
    dem_integ_acc a = *acc;
    for (int k = w->band_first[t]; k < w->band_first[t + 1]; k++) {
        double sx = 0.0, sy = 0.0, st = 0.0;
        for (int s = bt[k]; s < bt[k + 1]; s++) {
            sx += pf[3 * s];
            sy += pf[3 * s + 1];
            st += pf[3 * s + 2];
        }
        const int i = w->band[k];
        const double fx = sx + w->own[k].fx, fy = sy + w->own[k].fy, tq = st + w->own[k].t;
        w->f[i].fx = fx;
        w->f[i].fy = fy;
        w->f[i].t = tq;
        if (!(w->pflag[i] & DEM_P_WALL)) dem_integrate_one(w, q, i, fx, fy, tq, &a);
    }
    *acc = a;
}

void dem_force_integrate_walls(dem_world *w, int t, const dem_integ *q, dem_integ_acc *acc) {
    dem_integ_acc a = *acc;
    const int lo = w->chunk[t], hi = w->chunk[t + 1];
    for (int e = 0; e < w->n_wdef; e++) {
        const int i = w->wdef[e];
        if (i < lo || i >= hi) continue;
        dem_integrate_one(w, q, i, w->f[i].fx, w->f[i].fy, w->f[i].t, &a);
    }
    *acc = a;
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
