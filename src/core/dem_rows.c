/* dem_rows.c - the pair force loop, specialised per set of physics components.
 *
 * One generic loop body (rows_blocked: the contact law as a vector loop over blocks of entries;
 * rows_generic is the same loop written plainly, kept as the reference: build with
 * -DROWS_BODY=rows_generic and bench/bench_core's state hash must not change) is instantiated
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
 * This file is compiled twice (Makefile): for the build's ARCH, giving dem_rows_get, and for
 * x86-64-v4 (AVX-512), giving dem_rows_get_avx512, which the step uses when the CPU has
 * AVX-512 (dem_world.c, w->simd). Without FMA (-ffp-contract=off) and with the same
 * operations in the same order, both give the same bits (tests/test_determinism.c).
 */
#include "dem_rows.h"

#include <math.h>
#include <string.h>

#include "dem_integrate.h"
#include "dem_pair.h"
#include "dem_world_impl.h"

#ifndef DEM_ROWS_GET
#define DEM_ROWS_GET dem_rows_get
#endif

/* What both loop bodies set up once per call: the contact parameters with the variant's
 * components (compile-time constants there), the periodic images' shifts, and the integrator's
 * state and running sums (zero in FORCES mode, which integrates nothing). */
DEM_INLINE dem_contact_params rows_params(const dem_world *w, int roll, int vdw, int damp) {
    dem_contact_params pp = w->pp;
    pp.rolling = roll;
    pp.vdw = vdw;
    pp.damping = damp;
    return pp;
}

/* Periodic image m of j: shift (m % 3 - 1) lx, (m / 3 - 1) ly. */
DEM_INLINE void rows_image_shifts(const dem_world *w, double shx[9], double shy[9]) {
    for (int m = 0; m < 9; m++) {
        shx[m] = (double)(m % 3 - 1) * w->cell.lx;
        shy[m] = (double)(m / 3 - 1) * w->cell.ly;
    }
}

DEM_INLINE dem_integ rows_integ(const dem_integ *q, int mode) {
    dem_integ qq;
    memset(&qq, 0, sizeof qq);
    if (mode != DEM_MODE_FORCES) qq = *q;
    return qq;
}

DEM_INLINE dem_integ_acc rows_acc(const dem_integ_acc *acc, int mode) {
    dem_integ_acc a = {0.0, 0.0, 0.0};
    if (mode != DEM_MODE_FORCES) a = *acc;
    return a;
}

/* The reference pair loop, one function on purpose: it is rows_blocked written plainly, phase
 * for phase, so that the two can be compared line by line (and bit for bit, ROWS_BODY above). */
static inline __attribute__((always_inline)) void
rows_generic(dem_world *restrict w, int t, int i0, int i1, const dem_integ *q, dem_integ_acc *acc,
             double *worst_out, const int roll, const int vdw, const int damp, const int per,
             const int mode, const int kin, const int sums) {
    dem_body *restrict b = w->b;
    dem_force *restrict f = w->f;
    dem_nb *restrict nb = w->nb;
    const int *restrict start = w->nb_start;
    const int *restrict dst = w->dst;
    const unsigned char *restrict fl = w->pflag;
    double *restrict pf = w->pair_f;
    dem_force *restrict own = w->own;
    const dem_contact_params pp = rows_params(w, roll, vdw, damp);
    const double reach = w->reach;
    const double dt = w->dt;
    const double lim = w->overlap_limit;
    const double erx = w->cell.rate_x, ery = w->cell.rate_y;
    double shx[9], shy[9];
    rows_image_shifts(w, shx, shy);
    int band_next = mode == DEM_MODE_SPLIT ? w->band_first[t] : 0;
    double *restrict x0 = w->x0, *restrict y0 = w->y0, *restrict th = w->theta;
    const dem_integ qq = rows_integ(q, mode);
    dem_integ_acc a = rows_acc(acc, mode);
    const int consume = sums && mode != DEM_MODE_FORCES && w->f_consume; /* as rows_blocked's */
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
                if (mode == DEM_MODE_SPLIT && dst[p] >= 0) {
                    pf[3 * dst[p]] = 0.0;
                    pf[3 * dst[p] + 1] = 0.0;
                    pf[3 * dst[p] + 2] = 0.0;
                }
                continue;
            }
            const dem_contact_pair k =
                kin ? dem_pair_of_bodies(&pp, bi.r, bj->r, bi.inv_m, bj->inv_m, bi.inv_i, bj->inv_i)
                    : dem_pair_stored(w, &pp, p);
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
            if (mode == DEM_MODE_SPLIT && dst[p] >= 0) {
                pf[3 * dst[p]] = fx;
                pf[3 * dst[p] + 1] = fy;
                pf[3 * dst[p] + 2] = tj;
            } else {
                f[j].fx += fx;
                f[j].fy += fy;
                f[j].t += tj;
            }
        }
        if (mode == DEM_MODE_SPLIT && (fl[i] & DEM_P_BAND)) {
            own[band_next].fx = afx;
            own[band_next].fy = afy;
            own[band_next].t = at;
            band_next++;
            continue;
        }
        const double fx = f[i].fx + afx, fy = f[i].fy + afy, tq = f[i].t + at;
        const int now = mode != DEM_MODE_FORCES && !(fl[i] & DEM_P_WALL);
        f[i].fx = consume && now ? 0.0 : fx;
        f[i].fy = consume && now ? 0.0 : fy;
        f[i].t = consume && now ? 0.0 : tq;
        if (now) dem_integrate_body(&b[i], &x0[i], &y0[i], &th[i], &qq, fx, fy, tq, &a);
    }
    *worst_out = worst;
    if (mode != DEM_MODE_FORCES) *acc = a;
}

/* The same loop in blocks of BLK entries, in three phases, so that the contact law runs as a
 * vector loop: (1) gather: each entry's geometry, relative motion, pair constants and history
 * into arrays, one per quantity; (2) compute: the contact law for every entry of the block, in
 * range or not (out of range the results are discarded), a loop without branches that the
 * compiler vectorises (#pragma omp simd); (3) scatter: in entry order, the forces added and the
 * rows finished exactly as rows_generic does. Vector lanes compute the same IEEE operations
 * as scalar code (no FMA: -ffp-contract=off), and every sum and maximum is taken in phase 3 in
 * the original order, so the results are the same bits as rows_generic's.
 *
 * How many entries a block takes depends on the path (the same bits either way): 64 where a
 * world finishes rows with a branch per row (small worlds, the step in the L2), 32 where it
 * finishes them from per-block sums (large worlds, the step streaming from memory). A large
 * world's gather waits for the partners' lines; in shorter blocks the out-of-order core
 * overlaps one block's waits with the previous block's arithmetic; a small world, whose data
 * is in the cache, has no waits to overlap and gains from the longer vector loop. */
enum { BLK = 64, BLK_SUMS = 32 };

typedef struct {
    double dx[BLK], dy[BLK], rs[BLK], dvx[BLK], dvy[BLK], wi[BLK], wj[BLK], ri[BLK], rj[BLK];
    double B[BLK], cn[BLK], ct[BLK], cr[BLK];
    double imi[BLK], imj[BLK], iii[BLK], iij[BLK];
    double ft[BLK], mr[BLK];
    double fx[BLK], fy[BLK], ti[BLK], tj[BLK], wv[BLK];
    int flags[BLK], inr[BLK], ie[BLK];
} blk_t;

/* Four doubles in one vector register (GCC vector extensions: AVX on this build), and the
 * same width of 64-bit integers for masks. */
typedef double rows_v4 __attribute__((vector_size(32)));
typedef long long rows_v4i __attribute__((vector_size(32)));

/* Phase 1 for a stored pair constant: entries [pa, pa + cnt) of its array, or zeros when the
 * law does not need it (no array). */
DEM_INLINE void blk_slice(double *restrict dst, const double *restrict src, int pa, int cnt) {
    if (src)
        memcpy(dst, src + pa, (size_t)cnt * sizeof *dst);
    else
        memset(dst, 0, (size_t)cnt * sizeof *dst);
}

/* Phase 3 for in-range entry e of the block (entry p of the list): its history back to the
 * list, its force on j added to f[j], or stored for the band when j is another thread's. */
DEM_INLINE void scatter_entry(dem_nb *restrict nb, dem_force *restrict f, double *restrict pf,
                              const int *restrict dst, const blk_t *restrict s, int p, int e,
                              const int split) {
    nb[p].ft = s->ft[e];
    nb[p].mr = s->mr[e];
    nb[p].flags = (short)s->flags[e];
    const double fx = s->fx[e], fy = s->fy[e], tj = s->tj[e];
    if (split && dst[p] >= 0) {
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

static inline __attribute__((always_inline)) void
blk_compute(blk_t *restrict s, int cnt, const dem_contact_params *restrict ppp, double reach,
            double dt, double lim, double erx, double ery, const int per, const int kin,
            const int sums) {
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
        const int ine = pp.damping != DEM_DAMP_MASS; /* the gather left iii, iij unset otherwise */
        const dem_contact_pair k =
            kin ? dem_pair_of_bodies(&pp, c.ri, c.rj, s->imi[e], s->imj[e], ine ? s->iii[e] : 1.0,
                                     ine ? s->iij[e] : 1.0)
                : dem_contact_pair_from(&pp, s->B[e], s->cn[e], s->ct[e], s->cr[e]);
        dem_contact_hist h = {s->ft[e], s->mr[e]};
        const dem_contact_out o = dem_contact_eval_pair(&pp, &k, &c, &h);
        const double fx = o.fn * c.nx - o.ft * c.ny;
        const double fy = o.fn * c.ny + o.ft * c.nx;
        const double ti = -c.ri * o.ft - o.mr;
        const double tj = -c.rj * o.ft + o.mr;
        const int flags = (c.un > 0.0) | (o.sliding << 1) | (o.rolling_cap << 2);
        if (sums) {
            /* Out of range: the history cleared, the forces -0.0 (x + -0.0 = x for every x,
             * and the row sums, never -0.0, lose nothing to x - -0.0) and the overlap -inf,
             * so the scatter can add every entry without a branch and get the same bits. */
            s->wv[e] = in ? s->wv[e] : -INFINITY;
            s->fx[e] = in ? fx : -0.0;
            s->fy[e] = in ? fy : -0.0;
            s->ti[e] = in ? ti : -0.0;
            s->tj[e] = in ? tj : -0.0;
            s->ft[e] = in ? h.ft : 0.0;
            s->mr[e] = in ? h.mr : 0.0;
            s->flags[e] = in ? flags : 0;
        } else {
            s->fx[e] = fx;
            s->fy[e] = fy;
            s->ti[e] = ti;
            s->tj[e] = tj;
            s->ft[e] = h.ft;
            s->mr[e] = h.mr;
            s->flags[e] = flags;
        }
        s->inr[e] = in;
    }
}

/* The pair loop, one function on purpose: its three phases share the block's arrays and the
 * row state in registers, and a call between them would spill both in the hottest loop. */
static inline __attribute__((always_inline)) void
rows_blocked(dem_world *restrict w, int t, int i0, int i1, const dem_integ *q, dem_integ_acc *acc,
             double *worst_out, const int roll, const int vdw, const int damp, const int per,
             const int mode, const int kin, const int sums) {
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
    const dem_contact_params pp = rows_params(w, roll, vdw, damp);
    const double reach = w->reach;
    const double dt = w->dt;
    const double lim = w->overlap_limit;
    const double erx = w->cell.rate_x, ery = w->cell.rate_y;
    double shx[9], shy[9];
    rows_image_shifts(w, shx, shy);
    int band_next = mode == DEM_MODE_SPLIT ? w->band_first[t] : 0;
    double *restrict x0 = w->x0, *restrict y0 = w->y0, *restrict th = w->theta;
    const dem_integ qq = rows_integ(q, mode);
    dem_integ_acc a = rows_acc(acc, mode);
    /* w->f_consume (large worlds with keep.forces = 0): each force is consumed where it is
     * integrated, and w->f left zero for the next step's sums, so dem_force.c skips the clear.
     * Only the row-sum variants test it (sums is a compile-time constant): the per-row ones run
     * small worlds, whose clear costs nothing, and the test there would cost more than it saves. */
    const int consume = sums && mode != DEM_MODE_FORCES && w->f_consume;
    double worst = -INFINITY;
    blk_t s;

    /* Phase 3's row: the next row to finish and its sums so far. */
    int row = i0;
    double afx = 0.0, afy = 0.0, at = 0.0;
#define FINISH_ROW()                                                                               \
    do {                                                                                           \
        if (mode == DEM_MODE_SPLIT && (fl[row] & DEM_P_BAND)) {                                    \
            own[band_next].fx = afx;                                                               \
            own[band_next].fy = afy;                                                               \
            own[band_next].t = at;                                                                 \
            band_next++;                                                                           \
        } else {                                                                                   \
            const double fx_ = f[row].fx + afx, fy_ = f[row].fy + afy, tq_ = f[row].t + at;        \
            const int now_ = mode != DEM_MODE_FORCES && !(fl[row] & DEM_P_WALL);                   \
            f[row].fx = consume && now_ ? 0.0 : fx_;                                               \
            f[row].fy = consume && now_ ? 0.0 : fy_;                                               \
            f[row].t = consume && now_ ? 0.0 : tq_;                                                \
            if (now_)                                                                              \
                dem_integrate_body(&b[row], &x0[row], &y0[row], &th[row], &qq, fx_, fy_, tq_, &a); \
        }                                                                                          \
        afx = afy = at = 0.0;                                                                      \
        row++;                                                                                     \
    } while (0)

    const int p_end = start[i1];
    /* Phase 1's row. Entry p's row is the previous entry's plus the rows that start at p,
     * mk[p]: no branch that depends on the data. Walking instead (while p >= start[gi + 1])
     * mispredicted at row ends once the step's branch pattern outgrew the predictor (large
     * worlds). The walk stays as the check, never taken unless mk[p] was capped. */
    int gi = i0;
    if (start[i0] < p_end) {
        while (start[i0] >= start[gi + 1]) gi++;
        gi -= mk[start[i0]]; /* the first entry adds it back */
    }
    const int blk = sums ? BLK_SUMS : BLK; /* a compile-time constant in each variant */
    for (int pa = start[i0]; pa < p_end; pa += blk) {
        const int cnt = p_end - pa < blk ? p_end - pa : blk;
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
                if (damp != DEM_DAMP_MASS) { /* the mass law's constants need no inertia */
                    s.iii[e] = bi->inv_i;
                    s.iij[e] = bj->inv_i;
                }
            }
            s.ft[e] = nb[p].ft;
            s.mr[e] = nb[p].mr;
        }
        if (!kin) { /* stored constants: the block's slice of each array, a plain copy */
            blk_slice(s.B, pkB, pa, cnt);
            blk_slice(s.cn, pkcn, pa, cnt);
            blk_slice(s.ct, pkct, pa, cnt);
            blk_slice(s.cr, pkcr, pa, cnt);
        }
        /* 2. compute */
        blk_compute(&s, cnt, &pp, reach, dt, lim, erx, ery, per, kin, sums);
        /* 3. scatter, in entry order */
        if (sums && s.ie[cnt - 1] - row < BLK) {
            /* Without a branch per entry: each entry's forces go to its row's sum (k: the row
             * counted from the block's first), in entry order, so each sum is the same sequence
             * of additions as afx's; the rows the block completes are finished after it, in
             * order, and the last one stays open for the next block. Only one data-dependent
             * branch per block (how many rows it completes), where the loop below has one per
             * row, which a predictor cannot learn for a large world (docs/performance.md). */
            const int r0 = row, nr = s.ie[cnt - 1] - r0 + 1;
            rows_v4 rs[BLK];
            for (int k = 0; k < nr; k++) rs[k] = (rows_v4){0.0, 0.0, 0.0, 0.0};
            rs[0] = (rows_v4){afx, afy, at, 0.0};
            /* The running sums (x, y, torque) stay in one vector register: an entry that
             * starts a row clears it (a mask, not a branch), each entry subtracts (fx, fy, -ti)
             * (x - -y is x + y, bit for bit) and stores its row's sums so far, so a row's last
             * store is its total. Accumulating in rx[k] itself put a store-to-load forwarding
             * delay on every entry of a row. */
            rows_v4 run = {afx, afy, at, 0.0};
            int open = r0;
            for (int e = 0; e < cnt; e++) {
                const int p = pa + e, k = s.ie[e] - r0;
                const long long keep = -(long long)(s.ie[e] == open);
                open = s.ie[e];
                worst = dem_max(worst, s.wv[e]);
                run = (rows_v4)((rows_v4i)run & (rows_v4i){keep, keep, keep, keep});
                run -= (rows_v4){s.fx[e], s.fy[e], -s.ti[e], 0.0};
                rs[k] = run;
                scatter_entry(nb, f, pf, dst, &s, p, e, mode == DEM_MODE_SPLIT);
            }
            for (int k = 0; k < nr - 1; k++) {
                afx = rs[k][0];
                afy = rs[k][1];
                at = rs[k][2];
                FINISH_ROW();
            }
            afx = rs[nr - 1][0];
            afy = rs[nr - 1][1];
            at = rs[nr - 1][2];
            continue;
        }
        for (int e = 0; e < cnt; e++) {
            const int p = pa + e;
            while (row < s.ie[e]) FINISH_ROW();
            if (!s.inr[e]) {
                nb[p].ft = 0.0;
                nb[p].mr = 0.0;
                nb[p].flags = 0;
                if (mode == DEM_MODE_SPLIT && dst[p] >= 0) {
                    pf[3 * dst[p]] = 0.0;
                    pf[3 * dst[p] + 1] = 0.0;
                    pf[3 * dst[p] + 2] = 0.0;
                }
                continue;
            }
            worst = dem_max(worst, s.wv[e]);
            afx -= s.fx[e];
            afy -= s.fy[e];
            at += s.ti[e];
            scatter_entry(nb, f, pf, dst, &s, p, e, mode == DEM_MODE_SPLIT);
        }
    }
    while (row < i1) FINISH_ROW();
#undef FINISH_ROW
    *worst_out = worst;
    if (mode != DEM_MODE_FORCES) *acc = a;
}

#ifndef ROWS_BODY
#define ROWS_BODY rows_blocked
#endif
#define ROWS(R, V, D, P, M)                                                                    \
    static void rows_##R##V##D##P##M(dem_world *w, int t, int i0, int i1, const dem_integ *q,  \
                                     dem_integ_acc *acc, double *worst) {                      \
        if (w->pk_formed && w->row_sums)                                                       \
            ROWS_BODY(w, t, i0, i1, q, acc, worst, R, V, D, P, M, 1, 1);                       \
        else if (w->pk_formed)                                                                 \
            ROWS_BODY(w, t, i0, i1, q, acc, worst, R, V, D, P, M, 1, 0);                       \
        else if (w->row_sums)                                                                  \
            ROWS_BODY(w, t, i0, i1, q, acc, worst, R, V, D, P, M, 0, 1);                       \
        else                                                                                   \
            ROWS_BODY(w, t, i0, i1, q, acc, worst, R, V, D, P, M, 0, 0);                       \
    }
#define ROWS_M(R, V, D, P) ROWS(R, V, D, P, 0) ROWS(R, V, D, P, 1) ROWS(R, V, D, P, 2)
#define ROWS_P(R, V, D) ROWS_M(R, V, D, 0) ROWS_M(R, V, D, 1)
#define ROWS_D(R, V) ROWS_P(R, V, 0) ROWS_P(R, V, 1) ROWS_P(R, V, 2)
#define ROWS_V(R) ROWS_D(R, 0) ROWS_D(R, 1)
ROWS_V(0)
ROWS_V(1)

#define E(R, V, D, P) {rows_##R##V##D##P##0, rows_##R##V##D##P##1, rows_##R##V##D##P##2}
/* In dem_rows_variant's order: rolling, vdw, damping (off, ratio, mass), periodic. */
#define E_D(R, V)                                                                                  \
    E(R, V, 0, 0), E(R, V, 0, 1), E(R, V, 1, 0), E(R, V, 1, 1), E(R, V, 2, 0), E(R, V, 2, 1)
static const dem_rows_fn table[DEM_ROWS_VARIANTS][3] = {E_D(0, 0), E_D(0, 1), E_D(1, 0), E_D(1, 1)};

dem_rows_fn DEM_ROWS_GET(int variant, int mode) { return table[variant][mode]; }

#ifdef DEM_ROWS_AVX512
int dem_rows_avx512_available(void) {
#if defined(__AVX512F__) && defined(__AVX512DQ__) && defined(__AVX512BW__) &&                      \
    defined(__AVX512VL__) && defined(__x86_64__)
    return __builtin_cpu_supports("avx512f") && __builtin_cpu_supports("avx512dq") &&
           __builtin_cpu_supports("avx512bw") && __builtin_cpu_supports("avx512vl") &&
           __builtin_cpu_supports("avx512cd");
#else
    return 0;
#endif
}
#endif
