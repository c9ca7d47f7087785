/* dem_world.c - creating a world, adding disks and walls, deriving contact parameters. */
#include "dem_world_impl.h"

#include "dem_body.h"
#include "dem_watch.h"

#include "dem_mem.h"
#include "dem_pool.h"
#include "dem_rows.h"

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

/* A setting read from the environment: the index of its value among names[0..2] (names[0] the
 * default, "auto"), 0 when unset, and 0 with a message naming the variable when the value is
 * none of them. The enums it fills number their values in that order. */
static int env_choice(const char *var, const char *const names[3]) {
    const char *e = getenv(var);
    if (!e || !*e) return 0;
    for (int k = 0; k < 3; k++)
        if (!strcmp(e, names[k])) return k;
    fprintf(stderr, "regolith: %s=%s is not %s, %s or %s: using %s\n", var, e, names[1], names[2],
            names[0], names[0]);
    return 0;
}

dem_world *dem_world_create(int cap) {
    dem_world *w = calloc(1, sizeof *w);
    if (!w) return NULL;
    if (cap < 1) cap = 1;
    w->cap = cap;
    w->b = dem_mem_calloc_lines((size_t)cap, sizeof *w->b); /* a body per cache line */
    w->f = calloc((size_t)cap, sizeof *w->f);
    w->id = calloc((size_t)cap, sizeof *w->id);
    w->theta = calloc((size_t)cap, sizeof *w->theta);
    w->theta_ref = calloc((size_t)cap, sizeof *w->theta_ref);
    w->x0 = calloc((size_t)cap, sizeof *w->x0);
    w->y0 = calloc((size_t)cap, sizeof *w->y0);
    w->slot_of_id = calloc((size_t)cap, sizeof *w->slot_of_id);
    w->nb_start = calloc((size_t)cap + 1, sizeof *w->nb_start);
    w->nb_old_start = calloc((size_t)cap + 1, sizeof *w->nb_old_start);
    w->perm = calloc((size_t)cap, sizeof *w->perm);
    w->inv_perm = calloc((size_t)cap, sizeof *w->inv_perm);
    w->cell_of = calloc((size_t)cap, sizeof *w->cell_of);
    w->pflag = calloc((size_t)cap, sizeof *w->pflag);
    if (!w->b || !w->f || !w->id || !w->theta || !w->theta_ref || !w->x0 || !w->y0 ||
        !w->slot_of_id || !w->nb_start || !w->nb_old_start || !w->perm || !w->inv_perm ||
        !w->cell_of || !w->pflag) {
        dem_world_destroy(w);
        return NULL;
    }
    dem_mem_hint_huge(w->b, (size_t)cap * sizeof *w->b);
    dem_mem_hint_huge(w->f, (size_t)cap * sizeof *w->f);
    dem_mem_hint_huge(w->x0, (size_t)cap * sizeof *w->x0);
    dem_mem_hint_huge(w->y0, (size_t)cap * sizeof *w->y0);
    w->threads = 1;
    w->min_per_thread = 1000;
    {
        const char *fixed = getenv("REGOLITH_FIXED_THREADS");
        w->adapt_threads = !(fixed && *fixed && strcmp(fixed, "0"));
    }
    w->pk_policy =
        env_choice("REGOLITH_PAIR_CONSTANTS", (const char *const[]){"auto", "stored", "formed"});
    w->rs_policy = env_choice("REGOLITH_ROW_SUMS", (const char *const[]){"auto", "on", "off"});
    {
        /* The pair loops' AVX-512 build where the CPU runs it: wider vectors for the contact law,
         * the same bits (no FMA in either build). REGOLITH_SIMD=base keeps the ARCH build. */
        const int pick =
            env_choice("REGOLITH_SIMD", (const char *const[]){"auto", "base", "avx512"});
        const int can = dem_rows_avx512_available();
        if (pick == 2 && !can)
            fprintf(stderr, "regolith: REGOLITH_SIMD=avx512, but this build or CPU has no AVX-512: "
                            "using base\n");
        w->simd = can && pick != 1 ? DEM_SIMD_AVX512 : DEM_SIMD_BASE;
    }
    w->ad_team = 2; /* start with the requested threads (dem_step.c, adaptive team) */
    w->ad_period = 1024;
    w->reorder = 1;
    w->force_rebuild = 1;
    w->overlap_limit = 0.05;
    w->ke_check_every = 16;
    w->env.cut_fraction = 0.01;
    w->keep.track_rotation = 1;
    w->keep.forces = 1;
    w->f_zero = 1; /* calloc */
    return w;
}

void dem_world_destroy(dem_world *w) {
    if (!w) return;
    if (w->roll_watch) {
        dem_watch_roll_free(w->roll_watch);
        free(w->roll_watch);
    }
    free(w->b);
    free(w->f);
    free(w->id);
    free(w->theta);
    free(w->theta_ref);
    free(w->x0);
    free(w->y0);
    free(w->slot_of_id);
    free(w->nb_start);
    free(w->nb);
    free(w->nb_old);
    free(w->nb_old_start);
    free(w->perm);
    free(w->inv_perm);
    free(w->b_spare);
    free(w->id_spare);
    free(w->d_spare);
    free(w->cell_of);
    free(w->cell_start);
    free(w->cell_count);
    free(w->pk_B);
    free(w->pk_cn);
    free(w->pk_ct);
    free(w->pk_cr);
    free(w->pflag);
    free(w->row_mk);
    free(w->band);
    free(w->bt_start);
    free(w->own);
    free(w->dst);
    free(w->pair_f);
    free(w->wdef);
    dem_pool_destroy(w->pool);
    for (int k = 0; k < w->n_walls; k++) free(w->walls[k].nb);
    free(w->walls);
    dem_body_free_all(w);
    free(w);
}

int dem_world_add(dem_world *w, double x, double y, double r, double vx, double vy, double wz) {
    if (w->n >= w->cap) return -1;
    int i = w->n++;
    dem_body *b = &w->b[i];
    b->x = x;
    b->y = y;
    b->vx = vx;
    b->vy = vy;
    b->w = wz;
    b->r = r;
    w->id[i] = i;
    w->theta[i] = 0.0;
    w->theta_ref[i] = 0.0;
    w->force_rebuild = 1;
    return i;
}

int dem_world_add_wall(dem_world *w, double x1, double y1, double x2, double y2) {
    dem_wall *nw = realloc(w->walls, (size_t)(w->n_walls + 1) * sizeof *nw);
    if (!nw) return -1;
    w->walls = nw;
    dem_wall *wl = &w->walls[w->n_walls];
    memset(wl, 0, sizeof *wl);
    wl->x1 = x1;
    wl->y1 = y1;
    wl->x2 = x2;
    wl->y2 = y2;
    wl->kn = w->mat.kn;
    wl->ks = w->mat.ks;
    w->force_rebuild = 1;
    return w->n_walls++;
}

void dem_world_index_ids(dem_world *w) {
    for (int i = 0; i < w->n; i++) w->slot_of_id[w->id[i]] = i;
}

void dem_world_radii_changed(dem_world *w) { w->pk_stale = 1; }

int dem_world_prepare(dem_world *w) {
    const dem_material *m = &w->mat;
    double rmin = INFINITY, rmax = 0.0;
    for (int i = 0; i < w->n; i++) {
        dem_body *b = &w->b[i];
        double mass = m->density * M_PI * b->r * b->r;
        b->inv_m = 1.0 / mass;
        b->inv_i = 1.0 / (0.5 * mass * b->r * b->r);
        if (b->r < rmin) rmin = b->r;
        if (b->r > rmax) rmax = b->r;
    }
    w->r_min = w->n ? rmin : 0.0;
    w->r_max = rmax;

    dem_contact_params *p = &w->pp;
    memset(p, 0, sizeof *p);
    p->kn = m->kn;
    p->ks = m->ks;
    p->mu = m->mu;
    p->beta = m->beta;
    p->zeta_r = m->zeta_r;
    p->zeta_n = m->zeta_n;
    p->zeta_t = m->zeta_t;
    p->zeta_roll = m->zeta_roll;
    p->rolling = m->rolling && m->beta > 0.0;
    if (m->dashpot == DEM_DASHPOT_MASS) {
        p->eta_n = m->eta_n;
        p->xt = m->xt;
        p->cr_b2 = p->rolling ? law_rolling_dashpot_prefactor(m->gamma_roll, m->beta) : 0.0;
        p->damp_n = m->eta_n > 0.0;
        p->damp_t = m->eta_n > 0.0 && m->xt > 0.0;
        p->damp_r = p->rolling && m->gamma_roll > 0.0;
    } else {
        p->damp_n = m->zeta_n > 0.0;
        p->damp_t = m->zeta_t > 0.0;
        p->damp_r = p->rolling && m->zeta_roll > 0.0;
    }
    /* The one place that decides which dashpots are on: the constants (dem_force.c) and the
     * laws (dem_contact.h) read these flags. */
    if (p->damp_n || p->damp_t || p->damp_r)
        p->damping = m->dashpot == DEM_DASHPOT_MASS ? DEM_DAMP_MASS : DEM_DAMP_RATIO;
    p->vdw = w->env.vdw && w->env.hamaker > 0.0 && m->beta > 0.0;
    w->reach = 0.0;
    if (p->vdw) {
        double D = w->env.micro_separation;
        p->vdw_D = D;
        p->vdw_f = w->env.cut_fraction;
        p->vdw_gcut = law_vdw_gcut(D, p->vdw_f);
        p->vdw_a_6pi_d3 = w->env.hamaker / (6.0 * M_PI * D * D * D);
        w->reach = p->vdw_gcut;
    }
    if (w->skin <= 0.0) w->skin = 0.3 * (w->r_min > 0 ? w->r_min : 1e-3);
    w->force_rebuild = 1;
    return 0;
}

double dem_world_kinetic_energy(const dem_world *w) {
    /* Fixed blocks summed in order: the same value for any thread count. */
    enum { BLOCK = 4096 };
    double total = 0.0;
    for (int s = 0; s < w->n; s += BLOCK) {
        int e = s + BLOCK < w->n ? s + BLOCK : w->n;
        double part = 0.0;
        for (int i = s; i < e; i++) {
            const dem_body *b = &w->b[i];
            part += 0.5 * (b->vx * b->vx + b->vy * b->vy) / b->inv_m + 0.5 * b->w * b->w / b->inv_i;
        }
        total += part;
    }
    return total;
}

/* --- the accessors (dem_world.h) ------------------------------------------------------- */

int dem_world_count(const dem_world *w) { return w->n; }
const dem_body *dem_world_bodies(const dem_world *w) { return w->b; }
dem_body *dem_world_edit_bodies(dem_world *w) { return w->b; }
const int *dem_world_ids(const dem_world *w) { return w->id; }
const double *dem_world_rotations(const dem_world *w) { return w->theta; }
int dem_world_wall_count(const dem_world *w) { return w->n_walls; }
const dem_wall *dem_world_walls(const dem_world *w) { return w->walls; }
dem_wall *dem_world_edit_wall(dem_world *w, int k) { return &w->walls[k]; }
const dem_material *dem_world_material(const dem_world *w) { return &w->mat; }
dem_material *dem_world_edit_material(dem_world *w) { return &w->mat; }
const dem_env *dem_world_env(const dem_world *w) { return &w->env; }
dem_env *dem_world_edit_env(dem_world *w) { return &w->env; }
dem_bookkeeping *dem_world_edit_keep(dem_world *w) { return &w->keep; }
const dem_cell *dem_world_cell(const dem_world *w) { return &w->cell; }
void dem_world_set_cell_rate(dem_world *w, double rate_x, double rate_y) {
    w->cell.rate_x = rate_x;
    w->cell.rate_y = rate_y;
}
void dem_world_set_threads(dem_world *w, int threads) { w->threads = threads; }
double dem_world_dt(const dem_world *w) { return w->dt; }
void dem_world_set_dt(dem_world *w, double dt) { w->dt = dt; }
long dem_world_steps(const dem_world *w) { return w->step; }
double dem_world_time(const dem_world *w) { return w->time; }
const char *dem_world_error(const dem_world *w) { return w->err; }
const struct dem_body_rigid *dem_world_rigid_bodies(const dem_world *w) { return w->bodies; }
int dem_world_threads(const dem_world *w) { return w->threads; }
const int *dem_world_slots(const dem_world *w) { return w->slot_of_id; }
double dem_world_radius_min(const dem_world *w) { return w->r_min; }
long dem_world_rebuilds(const dem_world *w) { return w->rebuilds; }
int dem_world_entry_count(const dem_world *w) { return w->nb_n; }
const char *dem_world_pair_loops(const dem_world *w) {
    return w->simd == DEM_SIMD_AVX512 ? "avx512" : "base";
}
double dem_world_skin(const dem_world *w) { return w->skin; }
void dem_world_set_skin(dem_world *w, double skin) { w->skin = skin; }
void dem_world_set_cell(dem_world *w, const dem_cell *c) { w->cell = *c; }
void dem_world_set_overlap_limit(dem_world *w, double fraction) { w->overlap_limit = fraction; }
void dem_world_set_energy_checks(dem_world *w, long every) { w->ke_check_every = every; }
void dem_world_set_watch_rolling(dem_world *w, int on) { w->watch_rolling = on; }
void dem_world_set_thread_policy(dem_world *w, int min_per_thread, int adapt) {
    w->min_per_thread = min_per_thread;
    w->adapt_threads = adapt;
}
void dem_world_set_damp_frame(dem_world *w, double cx, double cy, double rate_x, double rate_y) {
    w->damp_frame.on = 1;
    w->damp_frame.cx = cx;
    w->damp_frame.cy = cy;
    w->damp_frame.rate_x = rate_x;
    w->damp_frame.rate_y = rate_y;
}

void dem_world_move_boundaries(dem_world *w) {
    const double dt = w->dt;
    for (int k = 0; k < w->n_walls; k++) {
        dem_wall *wl = &w->walls[k];
        wl->x1 += wl->vx * dt;
        wl->x2 += wl->vx * dt;
        wl->y1 += wl->vy * dt;
        wl->y2 += wl->vy * dt;
        wl->moved += sqrt(wl->vx * wl->vx + wl->vy * wl->vy) * dt;
    }
    if (w->cell.on) {
        const double sx = exp(w->cell.rate_x * dt), sy = exp(w->cell.rate_y * dt);
        w->cell.lx *= sx;
        w->cell.ly *= sy;
        const double s = sx < sy ? sx : sy;
        if (s < 1.0) w->cell_shrink *= s;
    }
}

void dem_world_row(const dem_world *w, int i, int *first, int *end) {
    if (!w->nb_start || !w->nb) {
        *first = *end = 0;
        return;
    }
    *first = w->nb_start[i];
    *end = w->nb_start[i + 1];
}

void dem_world_entry(const dem_world *w, int i, int q, dem_entry *e) {
    const dem_nb *nb = &w->nb[q];
    const dem_body *bi = &w->b[i], *bj = &w->b[nb->j];
    double dx = bj->x - bi->x, dy = bj->y - bi->y;
    if (w->cell.on) { /* img = (sx + 1) + 3 (sy + 1) */
        dx += (double)(nb->img % 3 - 1) * w->cell.lx;
        dy += (double)(nb->img / 3 - 1) * w->cell.ly;
    }
    e->j = nb->j;
    e->dx = dx;
    e->dy = dy;
    e->ft = nb->ft;
    e->mr = nb->mr;
    e->flags = nb->flags;
}

dem_world *dem_world_clone(const dem_world *w) {
    dem_world *c = dem_world_create(w->n > 0 ? w->n : 1);
    if (!c) return NULL;
    c->mat = w->mat;
    c->env = w->env;
    c->keep = w->keep;
    c->cell = w->cell;
    c->damp_frame = w->damp_frame;
    c->dt = w->dt;
    c->threads = w->threads;
    c->overlap_limit = w->overlap_limit;
    c->ke_check_every = w->ke_check_every;
    c->skin = w->skin;
    for (int i = 0; i < w->n; i++) {
        const dem_body *b = &w->b[i];
        dem_world_add(c, b->x, b->y, b->r, b->vx, b->vy, b->w);
        c->id[i] = w->id[i];
        c->theta[i] = w->theta[i];
    }
    for (int k = 0; k < w->n_walls; k++) {
        const dem_wall *s = &w->walls[k];
        int j = dem_world_add_wall(c, s->x1, s->y1, s->x2, s->y2);
        if (j < 0) {
            dem_world_destroy(c);
            return NULL;
        }
        dem_wall *d = &c->walls[j];
        d->vx = s->vx;
        d->vy = s->vy;
        d->kn = s->kn;
        d->ks = s->ks;
        d->mu = s->mu;
        d->rolling = s->rolling;
    }
    dem_world_prepare(c);
    return c;
}

double dem_world_energy(const dem_world *w) {
    double e = dem_world_kinetic_energy(w);
    if (w->nb_start == NULL || w->nb == NULL) return e;
    const double kn = w->mat.kn, ks = w->mat.ks;
    for (int i = 0; i < w->n; i++) {
        const dem_body *bi = &w->b[i];
        for (int p = w->nb_start[i]; p < w->nb_start[i + 1]; p++) {
            dem_entry q;
            dem_world_entry(w, i, p, &q);
            const dem_body *bj = &w->b[q.j];
            const double un = bi->r + bj->r - sqrt(q.dx * q.dx + q.dy * q.dy);
            if (!(un > 0.0)) continue;
            e += 0.5 * kn * un * un;             /* normal spring, Fn = kn un */
            if (ks > 0.0) e += 0.5 * q.ft * q.ft / ks;
            if (w->pp.rolling) {
                const double B = law_contact_width(w->mat.beta, law_common_radius(bi->r, bj->r));
                const double kr = law_rolling_stiffness(kn, B);
                if (kr > 0.0) e += 0.5 * q.mr * q.mr / kr;
            }
        }
    }
    return e;
}
