/* dem_force.c - the plan the pair force loop follows, the loop chosen for a world, and the
 * wall forces.
 *
 * The loops themselves, and the modes they run in (forces only, one thread fused with the
 * integration, several threads with the band stored), are in dem_rows.c; this file makes their
 * plan, picks the variant for the world's physics and instruction set, and adds the walls.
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

#include "dem_body.h"
#include "dem_integrate.h"
#include "dem_mem.h"
#include "dem_pair.h"
#include "dem_rows.h"
#include "dem_world_impl.h"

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
 * resistance or van der Waals, each dashpot coefficient when its dashpot is on. The
 * mass-proportional dashpots keep cn alone: ct = xt cn and cr = cr_b2 B^2 are formed from it
 * and B (dem_contact_pair_from). */
static void pair_needs(const dem_contact_params *p, int *nB, int *ncn, int *nct, int *ncr) {
    const int ratio = p->damping == DEM_DAMP_RATIO;
    *nB = p->rolling || p->vdw;
    *ncn = p->damping && p->damp_n;
    *nct = ratio && p->damp_t;
    *ncr = ratio && p->damp_r;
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

/* When the loop forms the constants instead of reading them (DEM_PK_AUTO): three or more of
 * them per entry (the three ratio dashpots: 3 square roots and 3 divisions per entry formed)
 * and a step whose data (particles, list and constants) would not stay in the cache, so that
 * reading the arrays from memory costs more than forming them. Fewer constants per entry are
 * cheaper to read than to form at any size. The thresholds are measured (docs/performance.md). */
enum { PK_FORM_ENTRY_BYTES = 24 };
#define PK_FORM_TOTAL_BYTES (16.0 * 1024 * 1024)
/* The mass-proportional dashpots' constants form with two divisions and no square root (rc and
 * m*), so they are formed as soon as the step's data outgrows a typical 1-2 MB L2 cache. */
#define PK_FORM_CHEAP_BYTES (2.0 * 1024 * 1024)

/* Every entry's constants from the current radii and masses: dem_contact_pair_of, the laws'
 * own expressions (the rolling stiffness and Fv0 are formed from B in the loop, by the same
 * expressions), stored for the quantities that are not zero. */
static int pair_consts_all(dem_world *w) {
    const int n = w->n, ne = w->nb_n;
    int nB, ncn, nct, ncr;
    pair_needs(&w->pp, &nB, &ncn, &nct, &ncr);
    const int per_entry = (int)sizeof(double) * (nB + ncn + nct + ncr);
    /* What one step streams through: the particles' arrays, the list, the constants. */
    const double step_bytes =
        (double)n * (sizeof(dem_body) + sizeof(dem_force) + 3 * sizeof(double)) +
        (double)ne * (sizeof(dem_nb) + per_entry);
    const int cheap = w->pp.damping == DEM_DAMP_MASS;
    w->pk_formed =
        per_entry > 0 &&
        (w->pk_policy == DEM_PK_FORMED ||
         (w->pk_policy == DEM_PK_AUTO &&
          (cheap ? step_bytes > PK_FORM_CHEAP_BYTES
                 : per_entry >= PK_FORM_ENTRY_BYTES && step_bytes > PK_FORM_TOTAL_BYTES)));
    if (w->pk_formed) nB = ncn = nct = ncr = 0;
    int cap = w->pk_cap > 0 ? w->pk_cap : 256;
    while (cap < ne + 1) cap *= 2;
    if (pk_array(&w->pk_B, nB, cap) || pk_array(&w->pk_cn, ncn, cap) ||
        pk_array(&w->pk_ct, nct, cap) || pk_array(&w->pk_cr, ncr, cap))
        return -1;
    w->pk_cap = cap;
    w->pk_stale = 0;
    if (!(nB || ncn || nct || ncr)) return 0; /* nothing stored: the loop forms them, or none */
    for (int i = 0; i < n; i++) {
        const dem_body *bi = &w->b[i];
        for (int p = w->nb_start[i]; p < w->nb_start[i + 1]; p++) {
            const dem_body *bj = &w->b[w->nb[p].j];
            const dem_contact_pair k = dem_pair_of_bodies(&w->pp, bi->r, bj->r, bi->inv_m,
                                                          bj->inv_m, bi->inv_i, bj->inv_i);
            if (nB) w->pk_B[p] = k.B;
            if (ncn) w->pk_cn[p] = k.cn;
            if (nct) w->pk_ct[p] = k.ct;
            if (ncr) w->pk_cr[p] = k.cr;
        }
    }
    return 0;
}

/* From how many rows per thread the scatter finishes rows from per-block sums (dem_rows.c,
 * DEM_RS_AUTO): below, the per-row branch is one the predictor learns for the whole step. */
enum { ROW_SUMS_MIN_ROWS = 12000 };

int dem_force_plan(dem_world *w, int T) {
    const int n = w->n, ne = w->nb_n;
    if (T < 1) T = 1;
    if (T > 64) T = 64;
    if (pair_consts_all(w)) return -1;
    w->row_sums =
        w->rs_policy == DEM_RS_ON || (w->rs_policy == DEM_RS_AUTO && n / T >= ROW_SUMS_MIN_ROWS);

    /* Walls: their particles are integrated after the wall forces. */
    unsigned char *fl = w->pflag;
    if (n > 0) memset(fl, 0, (size_t)n);
    for (int k = 0; k < w->n_walls; k++)
        for (int e = 0; e < w->walls[k].n_nb; e++) fl[w->walls[k].nb[e].i] |= DEM_P_WALL;
    dem_body_flag(w, fl); /* and the bodies' */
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

static int variant(const dem_world *w) {
    return dem_rows_variant(w->pp.rolling, w->pp.vdw, w->pp.damping, w->cell.on);
}

/* The loop for the world's physics and instruction set (w->simd, dem_world.c). */
static dem_rows_fn rows_for(const dem_world *w, int mode) {
    return w->simd == DEM_SIMD_AVX512 ? dem_rows_get_avx512(variant(w), mode)
                                      : dem_rows_get(variant(w), mode);
}

double dem_force_pairs(dem_world *w, int i0, int i1, int store) {
    (void)store;
    double worst = -INFINITY;
    if ((w->plan_threads == 0 && dem_force_plan(w, 1)) || dem_force_refresh(w)) return worst;
    w->f_zero = 0;
    rows_for(w, DEM_MODE_FORCES)(w, 0, i0, i1, NULL, NULL, &worst);
    return worst;
}

/* The clear the pair loop's sums start from, unless the last step left w->f zero itself
 * (w->f_consume: the integration consumed each force). */
static int forces_need_clear(const dem_world *w) { return !w->f_zero; }

double dem_force_step_rows(dem_world *w, int t, const dem_integ *q, dem_integ_acc *acc) {
    double worst;
    const int clear = forces_need_clear(w);
    if (t < 0) { /* all rows on this thread, whatever the plan */
        if (w->n > 0 && clear) memset(w->f, 0, (size_t)w->n * sizeof *w->f);
        rows_for(w, DEM_MODE_FUSED)(w, 0, 0, w->n, q, acc, &worst);
        return worst;
    }
    if (clear)
        memset(w->f + w->chunk[t], 0, (size_t)(w->chunk[t + 1] - w->chunk[t]) * sizeof *w->f);
    rows_for(w, w->plan_threads > 1 ? DEM_MODE_SPLIT : DEM_MODE_FUSED)(
        w, t, w->chunk[t], w->chunk[t + 1], q, acc, &worst);
    return worst;
}

void dem_force_gather_band(dem_world *w, int t, const dem_integ *q, dem_integ_acc *acc) {
    const double *pf = w->pair_f;
    const int *bt = w->bt_start;
    const int consume = w->f_consume;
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
        const int now = !(w->pflag[i] & DEM_P_WALL); /* else after the wall forces */
        w->f[i].fx = consume && now ? 0.0 : fx;
        w->f[i].fy = consume && now ? 0.0 : fy;
        w->f[i].t = consume && now ? 0.0 : tq;
        if (now) dem_integrate_one(w, q, i, fx, fy, tq, &a);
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
        if (w->f_consume) w->f[i] = (dem_force){0.0, 0.0, 0.0};
    }
    *acc = a;
}

/* Disk-wall contacts: the same composed law with rj -> infinity (r = 2 ri), the wall's own
 * kn, ks and mu, rolling only if the wall has it, never van der Waals (docs/model.md).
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
            ksum += dem_contact_cn(&pp, c.m_eff) / w->dt;
            nc++;
        }
        wl->fx = wfx;
        wl->fy = wfy;
        wl->kn_sum = ksum;
        wl->n_contacts = nc;
    }
    return worst;
}
