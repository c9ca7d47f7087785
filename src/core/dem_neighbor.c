/* dem_neighbor.c - the broad phase: a cell grid, a Verlet neighbour list with a skin, and
 * the carrying of contact history from one list to the next.
 *
 * Cost O(N) per rebuild: particles are binned into square cells at least as wide as the
 * longest pair range (2 r_max + van der Waals reach + skin), counting-sorted by cell, and
 * (w->reorder) moved into that order so that neighbours sit close in memory. Each particle
 * then lists the particles j > i (by slot) in its own and the 8 surrounding cells that lie
 * within ri + rj + reach + skin. The list stays valid until some particle has moved half
 * the skin (dem_step.c decides), so it is rebuilt only every few dozen steps.
 *
 * Periodic cells: positions are wrapped into [0, lx) x [0, ly) at each rebuild, and each
 * entry records the image of j nearest to i; this needs at least 3 cells per direction
 * (otherwise a pair could be found twice), which is checked.
 *
 * History: an entry's (ft, mr) are looked up in the previous list under the old slots. If the
 * pair's order flips (old slot of i > old slot of j) the normal and tangent flip with it:
 * Ft keeps its value (force on j along t equals force on i along -t... of the swapped pair)
 * and Mr changes sign (the moment on j becomes the moment on i).
 */
#include "dem_neighbor.h"

#include "dem_body.h"
#include "dem_mem.h"
#include "dem_world_impl.h"

#include <math.h>
#include <stdlib.h>
#include <string.h>

static int push_nb(dem_world *w, dem_nb e) {
    if (w->nb_n >= w->nb_cap) {
        int c = w->nb_cap ? 2 * w->nb_cap : 1024;
        /* A fresh block, hinted before the copy touches it (dem_mem.h); realloc would move
         * the old pages as they are. */
        dem_nb *nn = malloc((size_t)c * sizeof *nn);
        if (!nn) return -1;
        dem_mem_hint_huge(nn, (size_t)c * sizeof *nn);
        if (w->nb_n > 0) memcpy(nn, w->nb, (size_t)w->nb_n * sizeof *nn);
        free(w->nb);
        w->nb = nn;
        w->nb_cap = c;
    }
    w->nb[w->nb_n++] = e;
    return 0;
}

/* Apply the permutation perm (new slot -> old slot) to every per-particle array: each is
 * gathered into its spare (dem_world.h), which then takes its place. The spares are made at
 * the first reordering with the arrays' own capacity, alignment and page hint: a fresh block
 * per rebuild and a copy back would fault every page in again and copy every array twice.
 * Returns -1 when a spare cannot be made. */
static int permute_particles(dem_world *w) {
    const int n = w->n;
    const int *perm = w->perm;
    if (!w->b_spare) {
        w->b_spare = dem_mem_calloc_lines((size_t)w->cap, sizeof *w->b_spare);
        w->id_spare = calloc((size_t)w->cap, sizeof *w->id_spare);
        w->d_spare = calloc((size_t)w->cap, sizeof *w->d_spare);
        if (!w->b_spare || !w->id_spare || !w->d_spare) return -1;
        dem_mem_hint_huge(w->b_spare, (size_t)w->cap * sizeof *w->b_spare);
    }
    dem_body *tb = w->b_spare;
    for (int i = 0; i < n; i++) tb[i] = w->b[perm[i]];
    w->b_spare = w->b;
    w->b = tb;
    int *ti = w->id_spare;
    for (int i = 0; i < n; i++) ti[i] = w->id[perm[i]];
    w->id_spare = w->id;
    w->id = ti;
    double *td = w->d_spare;
    for (int i = 0; i < n; i++) td[i] = w->theta[perm[i]];
    w->d_spare = w->theta;
    w->theta = td;
    td = w->d_spare;
    for (int i = 0; i < n; i++) td[i] = w->theta_ref[perm[i]];
    w->d_spare = w->theta_ref;
    w->theta_ref = td;
    return 0;
}

/* Squared distance from (px, py) to the segment of wall wl. */
static double seg_dist2(const dem_wall *wl, double px, double py) {
    double ex = wl->x2 - wl->x1, ey = wl->y2 - wl->y1;
    double l2 = ex * ex + ey * ey;
    double s = l2 > 0.0 ? ((px - wl->x1) * ex + (py - wl->y1) * ey) / l2 : 0.0;
    s = s < 0.0 ? 0.0 : (s > 1.0 ? 1.0 : s);
    double qx = wl->x1 + s * ex - px, qy = wl->y1 + s * ey - py;
    return qx * qx + qy * qy;
}

static int rebuild_walls(dem_world *w) {
    const int n = w->n;
    /* inv_perm maps old slot -> new slot; old entries are re-keyed, then matched. */
    for (int k = 0; k < w->n_walls; k++) {
        dem_wall *wl = &w->walls[k];
        /* Keep the old entries' history in a slot-indexed scratch (perm is free to reuse
         * only after this loop, so use cell_of as scratch: it is rebuilt next time). */
        int *hist_at = w->cell_of; /* new slot -> old entry index, or -1 */
        for (int i = 0; i < n; i++) hist_at[i] = -1;
        for (int e = 0; e < wl->n_nb; e++) hist_at[w->inv_perm[wl->nb[e].i]] = e;
        dem_wnb *old = wl->nb;
        int n_old = wl->n_nb;
        dem_wnb *fresh = malloc((size_t)(n_old + 16) * sizeof *fresh);
        int cap = n_old + 16, cnt = 0;
        if (!fresh) return -1;
        for (int i = 0; i < n; i++) {
            double lim = w->b[i].r + w->skin;
            if (seg_dist2(wl, w->b[i].x, w->b[i].y) >= lim * lim) continue;
            if (cnt >= cap) {
                cap *= 2;
                dem_wnb *nf = realloc(fresh, (size_t)cap * sizeof *nf);
                if (!nf) {
                    free(fresh);
                    return -1;
                }
                fresh = nf;
            }
            dem_wnb e = {i, 0.0, 0.0};
            int oe = hist_at[i];
            if (oe >= 0) {
                e.ft = old[oe].ft;
                e.mr = old[oe].mr;
            }
            fresh[cnt++] = e;
        }
        (void)n_old;
        free(old);
        wl->nb = fresh;
        wl->n_nb = cnt;
        wl->cap_nb = cap;
        wl->moved = 0.0;
    }
    return 0;
}

/* The cell of offset d along an axis of n cells of width h, clamped to [0, n) before the
 * conversion (a double beyond int's range converts to an undefined value). */
static int cell_index(double d, double h, int n) {
    const double c = floor(d / h);
    return c >= 0 ? (c < n ? (int)c : n - 1) : 0;
}

/* The grid of one rebuild: origin, cell size and count. */
typedef struct {
    double x0, y0, hx, hy;
    int nx, ny;
} nb_grid;

/* Periodic cells: every particle back into [0, lx) x [0, ly). */
static void wrap_into_cell(dem_world *w) {
    const int n = w->n;
    const double lx = w->cell.lx, ly = w->cell.ly;
    for (int i = 0; i < n; i++) {
        dem_body *b = &w->b[i];
        b->x -= lx * floor(b->x / lx);
        b->y -= ly * floor(b->y / ly);
        if (b->x >= lx) b->x -= lx; /* rounding at the upper edge */
        if (b->y >= ly) b->y -= ly;
    }
}

/* The grid's cells are at least the contact range wide, so a pair in contact is in the same
 * or a neighbouring cell. Returns -1 (status DEM_ERR_CELL) when a periodic cell is too small
 * for three cells a side. */
static int grid_size(dem_world *w, double range_max, nb_grid *gr) {
    const int n = w->n;
    const int periodic = w->cell.on;
    double lx = w->cell.lx, ly = w->cell.ly;
    double x0, y0, hx, hy;
    int nx, ny;
    /* The size is worked out in doubles and capped before any conversion to int: a particle
     * far away (x = 5e6 m with millimetre grains) or a long periodic cell would otherwise
     * overflow nx * ny. */
    const double cap = 4.0 * n + 64.0;
    if (periodic) {
        const double fx = floor(lx / range_max), fy = floor(ly / range_max);
        if (!(fx >= 3 && fy >= 3)) {
            w->status = DEM_ERR_CELL;
            return -1;
        }
        nx = (int)fmin(fx, 4.0 * n + 16);
        ny = (int)fmin(fy, 4.0 * n + 16);
        while ((double)nx * ny > 1e8) { /* ncell + 1 must fit an int, and its arrays memory */
            nx = nx / 2 < 3 ? 3 : nx / 2;
            ny = ny / 2 < 3 ? 3 : ny / 2;
        }
        x0 = 0.0;
        y0 = 0.0;
        hx = lx / nx;
        hy = ly / ny;
    } else {
        double xmin = INFINITY, xmax = -INFINITY, ymin = INFINITY, ymax = -INFINITY;
        for (int i = 0; i < n; i++) {
            const dem_body *b = &w->b[i];
            xmin = fmin(xmin, b->x);
            xmax = fmax(xmax, b->x);
            ymin = fmin(ymin, b->y);
            ymax = fmax(ymax, b->y);
        }
        if (n == 0) xmin = xmax = ymin = ymax = 0.0;
        if (!isfinite(xmax - xmin) || !isfinite(ymax - ymin)) {
            w->status = DEM_ERR_NAN; /* no grid spans an infinite extent */
            return -1;
        }
        hx = hy = range_max;
        double fx = floor((xmax - xmin) / hx) + 1, fy = floor((ymax - ymin) / hy) + 1;
        /* A particle far away must not make the grid huge: widen the cells instead. */
        while (fx * fy > cap) {
            hx *= 2.0;
            hy *= 2.0;
            fx = floor((xmax - xmin) / hx) + 1;
            fy = floor((ymax - ymin) / hy) + 1;
        }
        nx = (int)fx;
        ny = (int)fy;
        x0 = xmin;
        y0 = ymin;
    }
    gr->x0 = x0;
    gr->y0 = y0;
    gr->hx = hx;
    gr->hy = hy;
    gr->nx = nx;
    gr->ny = ny;
    return 0;
}

/* Room for the grid's cell starts and counts. */
static int grid_reserve(dem_world *w, int ncell) {
    if (ncell + 1 > w->n_cells_cap) {
        int c = ncell + 1;
        int *cs = realloc(w->cell_start, (size_t)c * sizeof *cs);
        if (!cs) return -1;
        w->cell_start = cs;
        int *cc = realloc(w->cell_count, (size_t)c * sizeof *cc);
        if (!cc) return -1;
        w->cell_count = cc;
        w->n_cells_cap = c;
    }
    return 0;
}

/* Bin into cells and counting-sort; reorder the slots along the grid (or, without
 * reordering, list the particles by cell in *cell_list_out). */
static int bin_and_sort(dem_world *w, const nb_grid *gr, int **cell_list_out) {
    const int n = w->n, ncell = gr->nx * gr->ny, nx = gr->nx, ny = gr->ny;
    const double x0 = gr->x0, y0 = gr->y0, hx = gr->hx, hy = gr->hy;
    /* Bin and counting-sort (stable: ties keep slot order, so the result is deterministic). */
    int *count = w->cell_count;
    memset(count, 0, (size_t)(ncell + 1) * sizeof *count);
    for (int i = 0; i < n; i++) {
        const int cx = cell_index(w->b[i].x - x0, hx, nx), cy = cell_index(w->b[i].y - y0, hy, ny);
        w->cell_of[i] = cx + nx * cy;
        count[w->cell_of[i] + 1]++;
    }
    for (int c = 0; c < ncell; c++) count[c + 1] += count[c];
    memcpy(w->cell_start, count, (size_t)(ncell + 1) * sizeof *count);
    if (w->reorder) {
        /* count[c] is now the next free position of cell c. */
        for (int i = 0; i < n; i++) w->perm[count[w->cell_of[i]]++] = i;
    } else {
        for (int i = 0; i < n; i++) w->perm[i] = i;
    }
    for (int i = 0; i < n; i++) w->inv_perm[w->perm[i]] = i;

    int *cell_list = NULL; /* without reordering: particles listed by cell */
    if (w->reorder) {
        int identity = 1;
        for (int i = 0; i < n && identity; i++) identity = w->perm[i] == i;
        if (!identity && permute_particles(w)) return -1;
        for (int i = 0; i < n; i++) w->cell_of[i] = -1; /* recomputed below */
    } else {
        cell_list = malloc((size_t)(n ? n : 1) * sizeof *cell_list);
        if (!cell_list) return -1;
        memcpy(count, w->cell_start, (size_t)(ncell + 1) * sizeof *count);
        for (int i = 0; i < n; i++) cell_list[count[w->cell_of[i]]++] = i;
    }
    *cell_list_out = cell_list;
    return 0;
}

/* The old list keeps its (old-slot) history for lookup by the new one. */
static void swap_lists(dem_world *w) {
    dem_nb *t = w->nb_old;
    w->nb_old = w->nb;
    w->nb = t;
    int tc = w->nb_old_cap;
    w->nb_old_cap = w->nb_cap;
    w->nb_cap = tc;
    int *ts = w->nb_old_start;
    w->nb_old_start = w->nb_start;
    w->nb_start = ts;
}

/* The half list: every pair j > i within range + skin, its history carried over from the old
 * list by the old slots. The loop over the 3 x 3 cells stays whole: it is the rebuild. */
static int build_pairs(dem_world *w, const nb_grid *gr, const int *cell_list) {
    const int n = w->n, nx = gr->nx, ny = gr->ny, periodic = w->cell.on;
    const double x0 = gr->x0, y0 = gr->y0, hx = gr->hx, hy = gr->hy;
    const double lx = w->cell.lx, ly = w->cell.ly;
    const int old_had_list = w->rebuilds > 0;
    w->nb_n = 0;
    for (int i = 0; i < n; i++) {
        const dem_body bi = w->b[i];
        const int cx = cell_index(bi.x - x0, hx, nx), cy = cell_index(bi.y - y0, hy, ny);
        w->nb_start[i] = w->nb_n;
        const int oi = w->perm[i];
        for (int dy = -1; dy <= 1; dy++) {
            int ccy = cy + dy, sy = 0;
            if (periodic) {
                if (ccy < 0) { ccy += ny; sy = -1; }
                else if (ccy >= ny) { ccy -= ny; sy = 1; }
            } else if (ccy < 0 || ccy >= ny) continue;
            for (int dx = -1; dx <= 1; dx++) {
                int ccx = cx + dx, sx = 0;
                if (periodic) {
                    if (ccx < 0) { ccx += nx; sx = -1; }
                    else if (ccx >= nx) { ccx -= nx; sx = 1; }
                } else if (ccx < 0 || ccx >= nx) continue;
                int c = ccx + nx * ccy;
                for (int q = w->cell_start[c]; q < w->cell_start[c + 1]; q++) {
                    int j = cell_list ? cell_list[q] : q;
                    if (j <= i) continue;
                    const dem_body *bj = &w->b[j];
                    double ddx = bj->x + sx * lx - bi.x, ddy = bj->y + sy * ly - bi.y;
                    double lim = bi.r + bj->r + w->reach + w->skin;
                    if (ddx * ddx + ddy * ddy >= lim * lim) continue;
                    dem_nb e = {j, (short)((sx + 1) + 3 * (sy + 1)), 0, 0.0, 0.0};
                    if (old_had_list) {
                        int oj = w->perm[j];
                        int lo = oi < oj ? oi : oj, hi = oi < oj ? oj : oi;
                        for (int p = w->nb_old_start[lo]; p < w->nb_old_start[lo + 1]; p++) {
                            if (w->nb_old[p].j == hi) {
                                e.ft = w->nb_old[p].ft;
                                e.flags = w->nb_old[p].flags;
                                e.mr = oi < oj ? w->nb_old[p].mr : -w->nb_old[p].mr;
                                break;
                            }
                        }
                    }
                    if (push_nb(w, e)) return -1;
                }
            }
        }
    }
    w->nb_start[n] = w->nb_n;
    return 0;

}

/* The stages of a rebuild: wrap, grid, bin and reorder, swap the lists, pairs with their
 * history, reference positions and the walls' lists. */
int dem_neighbor_rebuild(dem_world *w) {
    const int n = w->n;
    const double range_max = 2.0 * w->r_max + w->reach + w->skin;
    if (w->cell.on) wrap_into_cell(w);
    nb_grid gr;
    if (grid_size(w, range_max, &gr) || grid_reserve(w, gr.nx * gr.ny)) return -1;
    int *cell_list = NULL; /* without reordering: particles listed by cell */
    if (bin_and_sort(w, &gr, &cell_list)) return -1;
    swap_lists(w);
    const int rc = build_pairs(w, &gr, cell_list);
    free(cell_list);
    if (rc) return -1;

    /* Reference positions for the skin criterion. */
    for (int i = 0; i < n; i++) {
        w->x0[i] = w->b[i].x;
        w->y0[i] = w->b[i].y;
    }
    if (rebuild_walls(w) || dem_body_rebuild(w)) return -1;

    w->plan_threads = 0; /* the force loop's plan follows the list (dem_force_plan) */
    w->rebuilds++;
    w->force_rebuild = 0;
    return 0;
}
