/* dem_diag.c - see dem_diag.h. */
#include "dem_diag.h"
#include "dem_world_impl.h"

#include <math.h>

/* From the centre (px, py) to the closest point of wall wl. */
static void to_wall(const dem_wall *wl, double px, double py, double *dx, double *dy) {
    const double ex = wl->x2 - wl->x1, ey = wl->y2 - wl->y1, l2 = ex * ex + ey * ey;
    double s = l2 > 0 ? ((px - wl->x1) * ex + (py - wl->y1) * ey) / l2 : 0.0;
    s = s < 0 ? 0 : (s > 1 ? 1 : s);
    *dx = wl->x1 + s * ex - px;
    *dy = wl->y1 + s * ey - py;
}

static void branch(const dem_world *w, int i, const dem_nb *e, double *dx, double *dy) {
    const dem_body *bi = &w->b[i], *bj = &w->b[e->j];
    *dx = bj->x - bi->x;
    *dy = bj->y - bi->y;
    if (w->cell.on) {
        *dx += (double)(e->img % 3 - 1) * w->cell.lx;
        *dy += (double)(e->img / 3 - 1) * w->cell.ly;
    }
}

int dem_diag_pair(const dem_world *w, int i, int p, double *fn, double *bx, double *by) {
    const dem_nb *e = &w->nb[p];
    branch(w, i, e, bx, by);
    const double d = sqrt(*bx * *bx + *by * *by);
    const double rs = w->b[i].r + w->b[e->j].r;
    const double un = rs - d;
    if (d >= rs + w->reach) return 0;
    double f = law_normal_spring(w->pp.kn, un);
    if (w->pp.vdw) {
        double B = law_contact_width(w->pp.beta, law_common_radius(w->b[i].r, w->b[e->j].r));
        f -= law_vdw_force(un, w->pp.vdw_a_6pi_d3 * B, w->pp.vdw_D, w->pp.vdw_gcut, w->pp.vdw_f);
    }
    *fn = f;
    return 1;
}

void dem_diag_contacts(const dem_world *w, dem_contact_stats *s) {
    int c = 0, sl = 0, ten = 0, wc = 0;
    double sum_fn = 0.0;
    for (int i = 0; i < w->n; i++) {
        for (int p = w->nb_start[i]; p < w->nb_start[i + 1]; p++) {
            double fn, bx, by;
            if (!dem_diag_pair(w, i, p, &fn, &bx, &by)) continue;
            double d = sqrt(bx * bx + by * by);
            int touch = d < w->b[i].r + w->b[w->nb[p].j].r;
            if (fn < 0.0) ten++;
            if (!touch) continue;
            c++;
            if (w->nb[p].flags & DEM_NB_SLIDING) sl++;
            if (fn > 0.0) sum_fn += fn;
        }
    }
    for (int k = 0; k < w->n_walls; k++) wc += w->walls[k].n_contacts;
    s->contacts = c;
    s->sliding = sl;
    s->tension = ten;
    s->wall_contacts = wc;
    s->coordination = w->n ? 2.0 * c / w->n : 0.0;
    s->sliding_fraction = c ? (double)sl / c : 0.0;
    s->mean_fn = c ? sum_fn / c : 0.0;
}

void dem_diag_stress(const dem_world *w, double area, double *sxx, double *syy, double *sxy) {
    double xx = 0.0, yy = 0.0, xy = 0.0, yx = 0.0;
    for (int i = 0; i < w->n; i++) {
        for (int p = w->nb_start[i]; p < w->nb_start[i + 1]; p++) {
            double fn, bx, by;
            if (!dem_diag_pair(w, i, p, &fn, &bx, &by)) continue;
            double d = sqrt(bx * bx + by * by);
            double nx = bx / d, ny = by / d, ft = w->nb[p].ft;
            /* force on j: fn n + ft t */
            double fx = fn * nx - ft * ny, fy = fn * ny + ft * nx;
            xx += fx * bx;
            yy += fy * by;
            xy += fx * by;
            yx += fy * bx;
        }
    }
    for (int k = 0; k < w->n_walls; k++) {
        const dem_wall *wl = &w->walls[k];
        for (int e = 0; e < wl->n_nb; e++) {
            const dem_body *b = &w->b[wl->nb[e].i];
            double dx, dy;
            to_wall(wl, b->x, b->y, &dx, &dy);
            double d = sqrt(dx * dx + dy * dy);
            if (d >= b->r || d == 0.0) continue;
            double nx = dx / d, ny = dy / d, un = b->r - d;
            double fn = law_normal_spring(wl->kn, un), ft = wl->nb[e].ft;
            double fx = fn * nx - ft * ny, fy = fn * ny + ft * nx; /* on the wall */
            xx += fx * dx;
            yy += fy * dy;
            xy += fx * dy;
            yx += fy * dx;
        }
    }
    /* A repulsive contact pushes j along +l (and the wall along +l), so f . l > 0 in
     * compression: the sum is already compression-positive. */
    *sxx = xx / area;
    *syy = yy / area;
    *sxy = 0.5 * (xy + yx) / area;
}

int dem_diag_find_nonfinite(const dem_world *w) {
    for (int i = 0; i < w->n; i++) {
        const dem_body *b = &w->b[i];
        if (!isfinite(b->x) || !isfinite(b->y) || !isfinite(b->vx) || !isfinite(b->vy) ||
            !isfinite(b->w))
            return i;
    }
    return -1;
}

double dem_diag_worst_overlap(const dem_world *w, int *a, int *c) {
    double worst = -INFINITY;
    *a = -1;
    *c = -1;
    for (int i = 0; i < w->n; i++) {
        for (int p = w->nb_start[i]; p < w->nb_start[i + 1]; p++) {
            double bx, by;
            branch(w, i, &w->nb[p], &bx, &by);
            int j = w->nb[p].j;
            double un = w->b[i].r + w->b[j].r - sqrt(bx * bx + by * by);
            double frac = un / fmin(w->b[i].r, w->b[j].r);
            if (frac > worst) {
                worst = frac;
                *a = i;
                *c = j;
            }
        }
    }
    for (int k = 0; k < w->n_walls; k++) {
        const dem_wall *wl = &w->walls[k];
        for (int e = 0; e < wl->n_nb; e++) {
            const dem_body *b = &w->b[wl->nb[e].i];
            double dx, dy;
            to_wall(wl, b->x, b->y, &dx, &dy);
            double frac = (b->r - sqrt(dx * dx + dy * dy)) / b->r;
            if (frac > worst) {
                worst = frac;
                *a = wl->nb[e].i;
                *c = -(k + 1);
            }
        }
    }
    return worst;
}

int dem_diag_overlap_energy(const dem_world *w, int a, int c, double lim, double *omega_dt,
                            double *kn_needed) {
    if (a < 0) return -1;
    const dem_body *bi = &w->b[a];
    double dx, dy, dvx, dvy, minv, kn, rmin;
    if (c >= 0) {
        const dem_body *bj = &w->b[c];
        dx = bj->x - bi->x;
        dy = bj->y - bi->y;
        if (w->cell.on) { /* the nearest image, as the neighbour list takes it */
            dx -= w->cell.lx * nearbyint(dx / w->cell.lx);
            dy -= w->cell.ly * nearbyint(dy / w->cell.ly);
        }
        dvx = bj->vx - bi->vx;
        dvy = bj->vy - bi->vy;
        minv = bi->inv_m + bj->inv_m;
        kn = w->pp.kn;
        rmin = fmin(bi->r, bj->r);
    } else {
        const dem_wall *wl = &w->walls[-c - 1];
        to_wall(wl, bi->x, bi->y, &dx, &dy);
        dvx = wl->vx - bi->vx;
        dvy = wl->vy - bi->vy;
        minv = bi->inv_m;
        kn = wl->kn;
        rmin = bi->r;
    }
    const double d = sqrt(dx * dx + dy * dy);
    const double un = (c >= 0 ? bi->r + w->b[c].r : bi->r) - d;
    const double m = 1.0 / minv;
    /* The step's velocities are v(t - dt/2) against positions at t (central difference,
     * dem_integrate.h): the separation rate at t is vn(t - dt/2) + an dt / 2, the spring's
     * acceleration an = kn un / m* pushing the pair apart. */
    const double vn =
        (d > 0 ? (dvx * dx + dvy * dy) / d : 0.0) + 0.5 * w->dt * kn * fmax(un, 0.0) / m;
    *omega_dt = sqrt(kn / m) * w->dt;
    const double e = 0.5 * kn * un * un + 0.5 * m * vn * vn;
    *kn_needed = 2.0 * e / ((lim * rmin) * (lim * rmin));
    return 0;
}

int dem_diag_find_runaway(const dem_world *w) {
    int i = dem_diag_find_nonfinite(w);
    if (i >= 0 || w->n == 0) return i;
    /* every value finite, so a square overflowed: the largest |value| by body */
    int best = 0;
    double vmax = -1.0;
    for (int k = 0; k < w->n; k++) {
        const dem_body *b = &w->b[k];
        double v = fmax(fmax(fabs(b->vx), fabs(b->vy)),
                        fmax(fabs(b->w) * b->r, fmax(fabs(b->x), fabs(b->y))));
        if (v > vmax) {
            vmax = v;
            best = k;
        }
    }
    return best;
}

int dem_diag_fastest(const dem_world *w) {
    int best = 0;
    double v2max = -1.0;
    for (int i = 0; i < w->n; i++) {
        double v2 = w->b[i].vx * w->b[i].vx + w->b[i].vy * w->b[i].vy;
        if (v2 > v2max) {
            v2max = v2;
            best = i;
        }
    }
    return best;
}

int dem_diag_most_energetic(const dem_world *w) {
    int best = 0;
    double emax = -1.0;
    for (int i = 0; i < w->n; i++) {
        const dem_body *b = &w->b[i];
        double e = (b->vx * b->vx + b->vy * b->vy) / b->inv_m + b->w * b->w / b->inv_i;
        if (e > emax) {
            emax = e;
            best = i;
        }
    }
    return best;
}
