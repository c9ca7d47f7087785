/* dem_watch.c - see dem_watch.h. */
#include "dem_watch.h"

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "dem_timestep.h"
#include "dem_world_impl.h"
#include "law_geometry.h"
#include "law_rolling.h"
#include "law_vdw.h"

void dem_watch_modes(const dem_world *w, double coordination, double kn_walls_max, int wall_rolling,
                     dem_watch_modes_t *out) {
    memset(out, 0, sizeof *out);
    const dem_material *m = &w->mat;
    const double r = w->r_min, rmax = w->r_max;
    const double mass = m->density * M_PI * r * r, inertia = 0.5 * mass * r * r;
    const double Z = coordination > 0 ? coordination : 4.0;
    const double kn = fmax(m->kn, kn_walls_max);
    const double ks =
        fmax(m->ks, kn_walls_max > 0 && m->kn > 0 ? m->ks / m->kn * kn_walls_max : 0.0);
    double rc = law_common_radius(r, rmax);
    if (wall_rolling) rc = law_common_radius_wall(r);
    const int rolling = m->rolling && m->beta > 0.0;
    const double kr = rolling ? law_rolling_stiffness(kn, law_contact_width(m->beta, rc)) : 0.0;
    double kvdw = 0.0;
    if (w->pp.vdw) {
        const double B = law_contact_width(m->beta, law_common_radius(r, rmax));
        kvdw = law_vdw_stiffness(law_vdw_fv0(w->env.hamaker, B, w->env.micro_separation),
                                 w->env.micro_separation, w->env.cut_fraction);
    }
    const double dt = w->dt;
    const double zeta = dem_timestep_zeta(m, mass);
    out->limit = zeta > 0.0 ? 2.0 * (sqrt(1.0 + zeta * zeta) - zeta) : 2.0;
    const double wn = sqrt(Z * kn / mass), wv = sqrt(Z * (kn + kvdw) / mass);
    const double wr = sqrt(Z * (ks * r * r + kr) / inertia), wroll = sqrt(Z * kr / inertia);
    out->h_normal = wn * dt;
    out->h_vdw = kvdw > 0 ? wv * dt : 0.0;
    out->h_rotation = wr * dt;
    out->h_rolling = kr > 0 ? wroll * dt : 0.0;
    out->dt_normal = out->limit / wn;
    out->dt_vdw = kvdw > 0 ? out->limit / wv : 0.0;
    out->dt_rotation = out->limit / wr;
    if (out->h_normal > out->limit) out->exceeded |= DEM_MODE_NORMAL;
    if (kvdw > 0 && out->h_vdw > out->limit) out->exceeded |= DEM_MODE_VDW;
    if (out->h_rotation > out->limit) out->exceeded |= DEM_MODE_ROTATION;
    if (kr > 0 && out->h_rolling > out->limit) out->exceeded |= DEM_MODE_ROLLING;
}

int dem_watch_modes_message(const dem_watch_modes_t *m, double dt, char *buf, size_t n) {
    buf[0] = 0;
    if (!m->exceeded) return 0;
    size_t len = 0;
    len += (size_t)snprintf(buf + len, n - len, "dt = %.3g s leaves unresolved:", dt);
    if ((m->exceeded & DEM_MODE_NORMAL) && len < n)
        len += (size_t)snprintf(buf + len, n - len,
                                " the normal springs (omega dt = %.2f > %.2f: they blow up; "
                                "dt must be below %.3g s)",
                                m->h_normal, m->limit, m->dt_normal);
    if ((m->exceeded & DEM_MODE_VDW) && !(m->exceeded & DEM_MODE_NORMAL) && len < n)
        len += (size_t)snprintf(
            buf + len, n - len,
            " the van der Waals tail (omega dt = %.2f > %.2f: adhesive "
            "contacts gain or lose energy without any blow-up; dt must be below %.3g s)",
            m->h_vdw, m->limit, m->dt_vdw);
    if ((m->exceeded & DEM_MODE_ROTATION) && len < n)
        len += (size_t)snprintf(
            buf + len, n - len,
            "%s the rotations (omega dt = %.2f > %.2f%s: the moments chatter "
            "at their caps without any blow-up; dt must be below %.3g s)",
            (m->exceeded & (DEM_MODE_NORMAL | DEM_MODE_VDW)) ? ";" : "", m->h_rotation, m->limit,
            (m->exceeded & DEM_MODE_ROLLING) ? ", the rolling springs alone too" : "",
            m->dt_rotation);
    return 1;
}

void dem_watch_roll_init(dem_watch_roll *r) {
    memset(r, 0, sizeof *r);
    r->step = -1;
    r->i = r->j = -1;
}

void dem_watch_roll_free(dem_watch_roll *r) {
    free(r->sign);
    dem_watch_roll_init(r);
}

/* +1 / -1: the moment is at its cap (a pair: the flag of the last force evaluation; a wall
 * contact: |Mr| at its cap zeta_r kn_wall un B / 6 within rounding), 0 otherwise. */
static signed char pair_sign(const dem_nb *e) {
    if (!(e->flags & DEM_NB_ROLLCAP)) return 0;
    return e->mr > 0 ? 1 : (e->mr < 0 ? -1 : 0);
}

static signed char wall_sign(const dem_world *w, const dem_wall *wl, const dem_wnb *e) {
    if (!wl->rolling || !w->pp.rolling || e->mr == 0.0) return 0;
    const dem_body *b = &w->b[e->i];
    const double ex = wl->x2 - wl->x1, ey = wl->y2 - wl->y1, l2 = ex * ex + ey * ey;
    double s = l2 > 0.0 ? ((b->x - wl->x1) * ex + (b->y - wl->y1) * ey) / l2 : 0.0;
    s = s < 0.0 ? 0.0 : (s > 1.0 ? 1.0 : s);
    const double dx = wl->x1 + s * ex - b->x, dy = wl->y1 + s * ey - b->y;
    const double un = b->r - sqrt(dx * dx + dy * dy);
    if (!(un > 0.0)) return 0;
    const double B = law_contact_width(w->mat.beta, law_common_radius_wall(b->r));
    const double cap = law_rolling_cap(w->mat.zeta_r, wl->kn * un, B);
    if (fabs(e->mr) < cap * (1.0 - 1e-6)) return 0;
    return e->mr > 0 ? 1 : -1;
}

int dem_watch_rolling(dem_watch_roll *r, const dem_world *w) {
    int total = w->nb_n;
    for (int k = 0; k < w->n_walls; k++) total += w->walls[k].n_nb;
    if (total + 1 > r->cap) {
        signed char *ns = realloc(r->sign, (size_t)(total + 1));
        if (!ns) return -1;
        r->sign = ns;
        r->cap = total + 1;
        r->step = -1; /* the old record is gone */
    }
    const int compare = r->step >= 0 && w->step == r->step + 1 && w->rebuilds == r->rebuilds;
    int flips = 0, pos = 0;
    for (int i = 0; i < w->n; i++)
        for (int p = w->nb_start[i]; p < w->nb_start[i + 1]; p++, pos++) {
            const signed char s = pair_sign(&w->nb[p]);
            if (compare && s * r->sign[pos] < 0) {
                if (flips == 0) {
                    r->i = w->id[i];
                    r->j = w->id[w->nb[p].j];
                }
                flips++;
            }
            r->sign[pos] = s;
        }
    for (int k = 0; k < w->n_walls; k++)
        for (int e = 0; e < w->walls[k].n_nb; e++, pos++) {
            const signed char s = wall_sign(w, &w->walls[k], &w->walls[k].nb[e]);
            if (compare && s * r->sign[pos] < 0) {
                if (flips == 0) {
                    r->i = w->id[w->walls[k].nb[e].i];
                    r->j = -(k + 1);
                }
                flips++;
            }
            r->sign[pos] = s;
        }
    r->step = w->step;
    r->rebuilds = w->rebuilds;
    r->flips = compare ? flips : 0;
    if (compare) {
        r->history = (r->history << 1) | (flips > 0);
        r->comparisons++;
    }
    return r->flips;
}

int dem_watch_rolling_chatter(const dem_watch_roll *r) {
    if (r->comparisons < 64) return 0;
    return __builtin_popcountll(r->history) >= 48;
}

double dem_watch_vdw_crossing(const dem_world *w, int *pi, int *pj) {
    if (pi) *pi = -1;
    if (pj) *pj = -1;
    if (!w->pp.vdw || !(w->reach > 0.0)) return 0.0;
    const double gcut = w->reach, dt = w->dt;
    double worst = 0.0;
    for (int i = 0; i < w->n; i++) {
        const dem_body *bi = &w->b[i];
        int first, end;
        dem_world_row(w, i, &first, &end);
        for (int p = first; p < end; p++) {
            dem_entry q;
            dem_world_entry(w, i, p, &q);
            const dem_body *bj = &w->b[q.j];
            const double dx = q.dx, dy = q.dy;
            const double d = sqrt(dx * dx + dy * dy);
            const double g = d - bi->r - bj->r;
            if (!(g > 0.0 && g < gcut) || !(d > 0.0)) continue;
            const double vn = ((bj->vx - bi->vx) * dx + (bj->vy - bi->vy) * dy) / d;
            const double c = fabs(vn) * dt / gcut;
            if (c > worst) {
                worst = c;
                if (pi) *pi = w->id[i];
                if (pj) *pj = w->id[q.j];
            }
        }
    }
    return worst;
}
