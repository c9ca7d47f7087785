/* bx_test.c - the biaxial test protocol (see bx_test.h for the procedure).
 *
 * Why this way of reaching the void ratio: the void ratio a granular sample settles at under
 * a given stress is set mainly by the friction active while it is packed (frictionless disks
 * pack densest, e ~ 0.19 for radii spread 2:1; frictional ones jam looser). So the sample is
 * compacted under the servo at sigma3 with a preparation friction that starts at the
 * material's value and is lowered in steps, letting it settle each time, until e reaches the
 * target; then the material friction is restored (raising friction never loosens a static
 * packing). This is the friction-control method of YADE's triaxial compaction; like Jiang's
 * multi-layer under-compaction it avoids density gradients, because the sample is grown and
 * compacted isotropically rather than deposited layer by layer under gravity.
 */
#include "bx_test.h"

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>

#include "bx_sample.h"
#include "bx_servo_watch.h"
#include "dem_diag.h"
#include "dem_rng.h"
#include "dem_timestep.h"
#include "dem_world_impl.h"

enum { WB = 0, WT = 1, WL = 2, WR = 3 };

void bx_config_defaults(bx_config *c) {
    memset(c, 0, sizeof *c);
    c->particles = 2000;
    c->radius_min = 0.2e-3;
    c->radius_max = 0.4e-3;
    c->void_ratio = 0.21;
    c->void_ratio_tolerance = 0.005;
    c->aspect = 2.0;
    c->seed = 1;
    c->sigma3 = 10e3;
    c->strain_rate = 1.0;
    c->max_axial_strain = 0.15;
    c->servo_gain = 0.8;
    c->static_tolerance = 1e-3;
    c->wall_kn = 1e8;
    c->wall_mu = 0.0;
    c->mat.density = 3100.0;
    c->mat.kn = 1e8;
    c->mat.ks = 0.5e8;
    c->mat.mu = 0.8;
    c->mat.beta = 2.0;
    c->mat.zeta_r = 1.0;
    c->mat.local_damping = 0.1;
    c->mat.rolling = 1;
    c->env.gy = -9.81;
    c->env.cut_fraction = 0.01;
    c->dt_safety = 0.2;
    c->coordination = 4.0;
    c->overlap_limit = 0.05;
    c->output_every = 1000;
    c->threads = 1;
    c->track_rotation = 1;
    c->prepare_vdw = 1;
}

const char *bx_phase_name(bx_phase p) {
    switch (p) {
    case BX_GROW: return "grow";
    case BX_COMPACT: return "compact";
    case BX_CONSOLIDATE: return "consolidate";
    case BX_SHEAR: return "shear";
    case BX_DONE: return "done";
    }
    return "?";
}

void bx_result_free(bx_result *r) {
    free(r->rows);
    r->rows = NULL;
    r->n_rows = r->cap_rows = 0;
}

/* Radii uniform in [rmin, rmax], from the seed. */
static void make_radii(const bx_config *c, double *r) {
    dem_rng g;
    dem_rng_seed(&g, (uint64_t)c->seed);
    for (int i = 0; i < c->particles; i++)
        r[i] = c->radius_min + (c->radius_max - c->radius_min) * dem_rng_uniform(&g);
}

typedef struct {
    double r;
    int i;
} radius_key;

static int radius_desc(const void *a, const void *b) {
    const radius_key *p = a, *q = b;
    if (p->r != q->r) return p->r < q->r ? 1 : -1;
    return p->i - q->i;
}

static void sort_by_radius_desc(const double *r, int *order, int n) {
    radius_key *k = malloc((size_t)n * sizeof *k);
    if (!k) {
        for (int i = 0; i < n; i++) order[i] = i;
        return;
    }
    for (int i = 0; i < n; i++) k[i] = (radius_key){r[i], i};
    qsort(k, (size_t)n, sizeof *k, radius_desc);
    for (int i = 0; i < n; i++) order[i] = k[i].i;
    free(k);
}

/* Random sequential addition without overlap into [0, W] x [0, H], larger disks first so
 * the small ones fill the gaps. Uses a grid of cells of the largest diameter. */
static int place_rsa(const bx_config *c, const double *r, double scale, double W, double H,
                     double *x, double *y) {
    const int n = c->particles;
    int *order = malloc((size_t)n * sizeof *order);
    const double h = 2.0 * c->radius_max * scale;
    const int nx = (int)(W / h) + 1, ny = (int)(H / h) + 1;
    int *head = malloc((size_t)nx * ny * sizeof *head), *next = malloc((size_t)n * sizeof *next);
    if (!order || !head || !next) {
        free(order);
        free(head);
        free(next);
        return -1;
    }
    sort_by_radius_desc(r, order, n);
    for (int i = 0; i < nx * ny; i++) head[i] = -1;
    dem_rng g;
    dem_rng_seed(&g, (uint64_t)c->seed ^ 0x5ca1ab1eULL);
    int ok = 0;
    for (int k = 0; k < n; k++) {
        const int i = order[k];
        const double ri = r[i] * scale;
        int placed = 0;
        for (int attempt = 0; attempt < 20000 && !placed; attempt++) {
            double px = ri + (W - 2 * ri) * dem_rng_uniform(&g);
            double py = ri + (H - 2 * ri) * dem_rng_uniform(&g);
            int cx = (int)(px / h), cy = (int)(py / h);
            int clash = 0;
            for (int dy = -1; dy <= 1 && !clash; dy++) {
                int yy = cy + dy;
                if (yy < 0 || yy >= ny) continue;
                for (int dx = -1; dx <= 1 && !clash; dx++) {
                    int xx = cx + dx;
                    if (xx < 0 || xx >= nx) continue;
                    for (int q = head[xx + nx * yy]; q >= 0; q = next[q]) {
                        double ex = x[q] - px, ey = y[q] - py, rr = r[q] * scale + ri;
                        if (ex * ex + ey * ey < rr * rr) {
                            clash = 1;
                            break;
                        }
                    }
                }
            }
            if (!clash) {
                x[i] = px;
                y[i] = py;
                next[i] = head[cx + nx * cy];
                head[cx + nx * cy] = i;
                placed = 1;
            }
        }
        if (!placed) goto done;
    }
    ok = 1;
done:
    free(order);
    free(head);
    free(next);
    return ok ? 0 : -1;
}

/* Outward normal force on each wall of the box (positive: the sample pushes it out). */
static double out_force(const dem_world *w, int k) {
    const dem_wall *wl = &w->walls[k];
    switch (k) {
    case WB: return -wl->fy;
    case WT: return wl->fy;
    case WL: return -wl->fx;
    default: return wl->fx;
    }
}

typedef struct {
    double W, H;            /* current sample width and height (between wall lines) */
    double s1, s3;          /* mean platen and lateral stresses */
} box_state;

static box_state measure(const dem_world *w) {
    box_state b;
    b.W = w->walls[WR].x1 - w->walls[WL].x1;
    b.H = w->walls[WT].y1 - w->walls[WB].y1;
    b.s1 = 0.5 * (out_force(w, WB) + out_force(w, WT)) / b.W;
    b.s3 = 0.5 * (out_force(w, WL) + out_force(w, WR)) / b.H;
    return b;
}

/* Servo one pair of opposite walls (lo, hi) on their mean outward force; axis 0 = x.
 *
 *   v = G (F - F_target) + v_i,   G = a / (K dt),   v_i += (G (F - F_target)) / n_i
 *
 * The first term is docs/model.md's proportional servo. Alone it lags a sample that dilates (or
 * contracts) steadily during shearing: the walls must keep moving, which a proportional law
 * can only do with a standing error, several per cent here. The slow integral term v_i
 * (time constant n_i = 400 steps, far slower than the proportional response) supplies that
 * motion and removes the standing error.
 * k_min: the stiffness assumed when the wall touches few grains. Taking the actual sum alone
 * makes a wall with one or two contacts (or none) rush in and bang against the grains, a
 * limit cycle; k_min = kn_wall x (half the grains along the wall) keeps each step's move
 * near the overlap a grain carries at the target stress. */
typedef struct {
    double v_int;
    bx_servo_watch watch; /* chatter: what a gain above 1 does (bx_servo_watch.h) */
} servo_state;

static void servo_pair(dem_world *w, int lo, int hi, int axis, double target, double gain,
                       double vcap, double k_min, servo_state *st) {
    double f = 0.5 * (out_force(w, lo) + out_force(w, hi));
    if (st && target > 0) bx_servo_watch_push(&st->watch, (f - target) / target);
    double K = 0.5 * (w->walls[lo].kn_sum + w->walls[hi].kn_sum);
    if (K < k_min) K = k_min;
    double vp = gain * (f - target) / (K * w->dt);
    double v = vp;
    if (st) {
        st->v_int += vp / 400.0;
        if (st->v_int > vcap) st->v_int = vcap;
        if (st->v_int < -vcap) st->v_int = -vcap;
        v += st->v_int;
    }
    if (v > vcap) v = vcap;
    if (v < -vcap) v = -vcap;
    if (axis == 0) {
        w->walls[hi].vx = v;
        w->walls[lo].vx = -v;
    } else {
        w->walls[hi].vy = v;
        w->walls[lo].vy = -v;
    }
}

/* Mean unbalanced force (contact + gravity) over the contact force scale sigma3 d_mean. */
static double unbalanced_ratio(const dem_world *w, double sigma3, double d_mean) {
    double s = 0.0;
    for (int i = 0; i < w->n; i++) {
        double m = 1.0 / w->b[i].inv_m;
        double fx = w->f[i].fx + m * w->env.gx, fy = w->f[i].fy + m * w->env.gy;
        s += sqrt(fx * fx + fy * fy);
    }
    return w->n ? s / w->n / (sigma3 * d_mean) : 0.0;
}

static double void_ratio(double W, double H, double solid) { return (W * H - solid) / solid; }

static int push_row(bx_result *r, const bx_row *row) {
    if (r->n_rows >= r->cap_rows) {
        int c = r->cap_rows ? 2 * r->cap_rows : 256;
        bx_row *nr = realloc(r->rows, (size_t)c * sizeof *nr);
        if (!nr) return -1;
        r->rows = nr;
        r->cap_rows = c;
    }
    r->rows[r->n_rows++] = *row;
    return 0;
}

static double now_s(void) {
    struct timespec t;
    clock_gettime(CLOCK_MONOTONIC, &t);
    return t.tv_sec + 1e-9 * t.tv_nsec;
}

static int check_config(const bx_config *c, char *err, size_t n) {
    if (c->particles < 4)
        return snprintf(err, n, "particles = %d: a biaxial sample needs at least 4", c->particles),
               -1;
    if (!(c->radius_min > 0) || !(c->radius_max >= c->radius_min))
        return snprintf(err, n,
                        "radius_min = %g, radius_max = %g: need 0 < radius_min <= radius_max",
                        c->radius_min, c->radius_max),
               -1;
    if (!(c->sigma3 > 0))
        return snprintf(err, n, "confining stress %g Pa: must be positive", c->sigma3), -1;
    if (!(c->dt_safety > 0))
        return snprintf(err, n, "dt_safety = %g: must be positive", c->dt_safety), -1;
    if (c->dt_safety > 1.0 && !c->unsafe)
        return snprintf(err, n,
                        "dt_safety = %g is above 1 (the critical time step estimate); refused "
                        "unless --unsafe is given (for stability studies)",
                        c->dt_safety),
               -1;
    return 0;
}

/* Build a world holding the grains at their final radii (for the estimate and the run). */
static dem_world *make_world(const bx_config *c, const double *r, char *err, size_t n) {
    dem_world *w = dem_world_create(c->particles);
    if (!w) {
        snprintf(err, n, "out of memory for %d particles", c->particles);
        return NULL;
    }
    w->mat = c->mat;
    w->env = c->env;
    w->threads = c->threads;
    w->overlap_limit = c->overlap_limit;
    w->watch_rolling = c->dt_safety > 1.0; /* only a step above the estimate can chatter */
    w->keep.track_rotation = c->track_rotation;
    for (int i = 0; i < c->particles; i++) dem_world_add(w, 0, 0, r[i], 0, 0, 0);
    dem_world_prepare(w);
    return w;
}

int bx_estimate(const bx_config *c, double *dt_crit, double *dt, double *fv0, double *kvdw,
                const char **binding, char *err, size_t errlen) {
    if (check_config(c, err, errlen)) return -1;
    double *r = malloc((size_t)c->particles * sizeof *r);
    if (!r) return snprintf(err, errlen, "out of memory"), -1;
    make_radii(c, r);
    dem_world *w = make_world(c, r, err, errlen);
    free(r);
    if (!w) return -1;
    dem_timestep_info ti;
    dem_timestep_estimate(w, c->coordination, c->wall_kn, 0, &ti);
    *dt_crit = ti.dt_crit;
    *dt = c->dt_safety * ti.dt_crit;
    *fv0 = ti.fv0_typical;
    *kvdw = ti.k_vdw;
    *binding = ti.binding;
    dem_world_destroy(w);
    return 0;
}

static int call_observer(bx_observer obs, void *user, dem_world *w, bx_phase ph,
                         const bx_config *c, const bx_result *res, double eps, int new_row) {
    if (!obs) return 0;
    box_state b = measure(w);
    bx_state s = {w, ph, c, res, eps, b.W, b.H, b.s1, b.s3, {WB, WT, WL, WR}, new_row};
    return obs(user, &s);
}

/* The shear phase's own state (shear): kept here, not in locals, so a checkpoint can hold it. */
typedef struct {
    int on;                 /* the fields below hold */
    long start, ramp;       /* first step; steps of the platens' ramp */
    double vplat, H0, A0;   /* platen speed; consolidated height and area */
    double sum1, sum3;      /* stresses summed since the last row */
    long nsum;
    double max_servo_error;
} shear_state;

/* Everything one test run carries around. */
typedef struct {
    const bx_config *c;
    bx_result *res;
    bx_observer observe;
    void *user;
    long observe_every;
    const double *r;        /* final radii, by particle id */
    double d_mean;
    dem_world *w;
    bx_phase phase;
    double vcap;            /* largest servo wall speed */
    double prep_damping;    /* local damping while compacting */
    servo_state servo_v, servo_h; /* platens, lateral walls */
    const bx_files *files;  /* samples and checkpoints (never NULL inside bx_run_files) */
    long steps_before;      /* steps of earlier preparation attempts */
    int stop_requested;     /* the observer asked to stop at a row: checkpoint after the step */
    shear_state sh;
} run_ctx;

#define KMIN(x, len) ((x)->c->wall_kn * 0.5 * (len) / (x)->d_mean)

/* The sample's mean flow, from its walls' velocities (see dem_damp_frame). */
static void set_damp_frame(dem_world *w) {
    const dem_wall *b = &w->walls[WB], *t = &w->walls[WT], *l = &w->walls[WL], *r = &w->walls[WR];
    const double W = r->x1 - l->x1, H = t->y1 - b->y1;
    w->damp_frame.on = 1;
    w->damp_frame.cx = 0.5 * (l->x1 + r->x1);
    w->damp_frame.cy = 0.5 * (b->y1 + t->y1);
    w->damp_frame.rate_x = W > 0 ? (r->vx - l->vx) / W : 0.0;
    w->damp_frame.rate_y = H > 0 ? (t->vy - b->vy) / H : 0.0;
}

static int save_checkpoint(run_ctx *x);

static int checkpoint_due(const bx_files *f, const dem_world *w) {
    if (f->checkpoint_steps > 0) return w->step % f->checkpoint_steps == 0;
    if (f->checkpoint_seconds > 0)
        return floor(w->time / f->checkpoint_seconds) !=
               floor((w->time - w->dt) / f->checkpoint_seconds);
    return 0;
}

static int step(run_ctx *x) {
    dem_world *w = x->w;
    set_damp_frame(w);
    if (dem_world_step(w) != DEM_OK) {
        snprintf(x->res->err, sizeof x->res->err, "%s (during %s)", w->err,
                 bx_phase_name(x->phase));
        return -1;
    }
    const bx_servo_watch *sw = x->servo_h.watch.chatter ? &x->servo_h.watch
                               : x->servo_v.watch.chatter ? &x->servo_v.watch : NULL;
    if (sw) {
        char msg[400];
        bx_servo_watch_message(sw, x->c->servo_gain, x->res->dt / x->res->dt_crit, msg, sizeof msg);
        snprintf(x->res->err, sizeof x->res->err, "%s, at step %ld (during %s)", msg, w->step,
                 bx_phase_name(x->phase));
        return -1;
    }
    int stop = x->stop_requested;
    if (x->observe && x->observe_every > 0 && w->step % x->observe_every == 0 &&
        call_observer(
            x->observe, x->user, w, x->phase, x->c, x->res,
            x->phase == BX_SHEAR ? (x->res->height0 - measure(w).H) / x->res->height0 : 0.0, 0))
        stop = 1;
    /* After the step the shear loop stands where its next iteration starts: a checkpoint here
     * goes on from there (bx_files). */
    if (x->phase == BX_SHEAR && x->files->checkpoint && (stop || checkpoint_due(x->files, w)) &&
        save_checkpoint(x))
        return -1;
    if (stop) {
        snprintf(x->res->err, sizeof x->res->err, "interrupted during %s%s",
                 bx_phase_name(x->phase),
                 x->phase == BX_SHEAR && x->files->checkpoint ? " (checkpoint written)" : "");
        return -1;
    }
    return 0;
}

/* Walls long enough to close a W0 x H0 box whatever it does: bottom, top, left, right. */
static int add_box(dem_world *w, const bx_config *c, double W0, double H0) {
    const double ext = W0 + H0;
    if (dem_world_add_wall(w, -ext, 0.0, W0 + ext, 0.0) < 0 ||
        dem_world_add_wall(w, W0 + ext, H0, -ext, H0) < 0 ||
        dem_world_add_wall(w, 0.0, H0 + ext, 0.0, -ext) < 0 ||
        dem_world_add_wall(w, W0, -ext, W0, H0 + ext) < 0)
        return -1;
    for (int k = 0; k < 4; k++) {
        w->walls[k].kn = c->wall_kn;
        w->walls[k].ks = c->wall_kn * (c->mat.kn > 0 ? c->mat.ks / c->mat.kn : 0.5);
        w->walls[k].mu = c->wall_mu;
        w->walls[k].rolling = 0;
    }
    return 0;
}

/* A box of area solid (1 + e_g) with the disks placed at random at a fraction of their size. */
static int build_sample(run_ctx *x, double e_g, double *s0_out) {
    const bx_config *c = x->c;
    const int n = c->particles;
    const double solid = x->res->solid_area;
    const double W0 = sqrt(solid * (1.0 + e_g) / c->aspect), H0 = c->aspect * W0;
    const double e_rsa = 1.6;
    const double s0 = sqrt((1.0 + e_g) / (1.0 + e_rsa));
    double *px = malloc((size_t)n * sizeof *px), *py = malloc((size_t)n * sizeof *py);
    if (!px || !py || place_rsa(c, x->r, s0, W0, H0, px, py)) {
        free(px);
        free(py);
        snprintf(x->res->err, sizeof x->res->err,
                 "could not place %d disks at random in the initial box", n);
        return -1;
    }
    dem_world *w = make_world(c, x->r, x->res->err, sizeof x->res->err);
    if (!w) {
        free(px);
        free(py);
        return -1;
    }
    w->dt = x->res->dt;
    for (int i = 0; i < n; i++) {
        w->b[i].x = px[i];
        w->b[i].y = py[i];
        w->b[i].r = x->r[i] * s0;
    }
    free(px);
    free(py);
    if (add_box(w, c, W0, H0)) {
        dem_world_destroy(w);
        snprintf(x->res->err, sizeof x->res->err, "out of memory for the walls");
        return -1;
    }
    x->w = w;
    *s0_out = s0;
    return 0;
}

/* Both pairs of walls to sigma3 (preparation and consolidation). */
static void servo_all(run_ctx *x) {
    const bx_config *c = x->c;
    dem_world *w = x->w;
    box_state b = measure(w);
    servo_pair(w, WB, WT, 1, c->sigma3 * b.W, c->servo_gain, x->vcap, KMIN(x, b.W), &x->servo_v);
    servo_pair(w, WL, WR, 0, c->sigma3 * b.H, c->servo_gain, x->vcap, KMIN(x, b.H), &x->servo_h);
}

/* Grow the disks in place to their final radii without friction, a little every step: with
 * stiff grains a sudden growth would kick touching pairs violently (an overlap's energy
 * kn dr^2 / 2 grows with the square of the increment), and a frictionless loose fluid
 * cannot jam, so the grown arrangement is even. A dashpot removes the energy the growth
 * feeds in (Cundall's local damping cannot slow a grain in free flight). */
static int grow(run_ctx *x, double s0) {
    const bx_config *c = x->c;
    dem_world *w = x->w;
    const int n = w->n;
    w->env.gx = w->env.gy = 0.0;
    if (!c->prepare_vdw) w->env.vdw = 0;
    w->mat.local_damping = fmax(c->mat.local_damping, 0.7);
    w->mat.zeta_n = fmax(c->mat.zeta_n, 0.5);
    if (c->mat.dashpot == DEM_DASHPOT_MASS) { /* grown with the ratio dashpot alone */
        w->mat.dashpot = DEM_DASHPOT_RATIO;
        w->mat.zeta_t = w->mat.zeta_roll = 0.0;
    }
    w->mat.mu = 0.0;
    dem_world_prepare(w);
    /* The growth lasts a fixed time, 3000 undamped critical steps (15000 steps at the default
     * dt_safety): a fixed number of steps would grow faster in time when a dashpot or a
     * smaller dt_safety shortens the step, and jam. */
    const double zeta =
        dem_timestep_zeta(&c->mat, c->mat.density * M_PI * c->radius_min * c->radius_min);
    /* Grown without adhesion, the time is the contacts' own: the van der Waals tail, which
     * can set the critical step (three times shorter at D = 7 nm than at 14 nm), is not
     * acting, and a growth timed by it ran so fast in physical time that at D = 6.5 nm two
     * disks overlapped 5 %. */
    double dt_grow = x->res->dt_crit;
    if (!c->prepare_vdw && c->env.vdw) {
        bx_config q = *c;
        q.env.vdw = 0;
        double dtc_q, dt_q, fv0, kv;
        const char *bind;
        char e[64];
        if (!bx_estimate(&q, &dtc_q, &dt_q, &fv0, &kv, &bind, e, sizeof e) && dtc_q > dt_grow)
            dt_grow = dtc_q;
    }
    const double dt_undamped = dt_grow / (zeta > 0 ? sqrt(1.0 + zeta * zeta) - zeta : 1.0);
    const long steps = (long)ceil(3000.0 * dt_undamped / w->dt);
    double grown = 0.0; /* largest radius growth since the last neighbour rebuild */
    long last_rebuilds = w->rebuilds;
    for (long s = 1; s <= steps; s++) {
        const double scale = s0 + (1.0 - s0) * (double)s / steps;
        for (int i = 0; i < n; i++) {
            dem_body *bi = &w->b[i];
            bi->r = x->r[w->id[i]] * scale; /* slots are reordered: index by id */
            bi->inv_m = 1.0 / (c->mat.density * M_PI * bi->r * bi->r);
            bi->inv_i = 2.0 * bi->inv_m / (bi->r * bi->r);
        }
        dem_world_radii_changed(w);
        w->r_max = c->radius_max; /* cells sized for the final disks */
        if (w->rebuilds != last_rebuilds) {
            grown = 0.0;
            last_rebuilds = w->rebuilds;
        }
        grown += c->radius_max * (1.0 - s0) / steps;
        if (4.0 * grown >= w->skin) w->force_rebuild = 1;
        if (step(x)) return -1;
    }
    return 0;
}

/* Compact under the servo at sigma3 with a preparation friction mu_c that starts at the
 * material's and decays (exp(-steps / tau), with the rolling cap scaled alike: rolling
 * resistance alone would hold a frictionless packing loose), so the packing follows the
 * jamming density of the current friction. When e reaches e0 + delta the material friction
 * is restored, which freezes it (raising friction never loosens a static packing). */
static int compact(run_ctx *x, double tau, double *e_loosest) {
    const bx_config *c = x->c;
    dem_world *w = x->w;
    const double e0 = c->void_ratio, delta = 0.3 * c->void_ratio_tolerance;
    const long check_every = 100;
    w->mat = c->mat;
    w->env.gx = w->env.gy = 0.0;
    if (!c->prepare_vdw) w->env.vdw = 0;
    w->mat.local_damping = x->prep_damping;
    dem_world_prepare(w);
    double mu_c = c->mat.mu;
    int decaying = 0;
    long start = w->step, since = 0;
    double e_prev = INFINITY, e_mark = INFINITY;
    for (;;) {
        servo_all(x);
        if (step(x)) return -1;
        if ((w->step - start) % check_every) continue;
        box_state b = measure(w);
        const double e = void_ratio(b.W, b.H, x->res->solid_area);
        if (!decaying) {
            /* First let the sample come to rest at sigma3 with the material's friction:
             * that is the loosest state this preparation makes. */
            int rest = fabs(b.s1 - c->sigma3) < 0.02 * c->sigma3 &&
                       fabs(b.s3 - c->sigma3) < 0.02 * c->sigma3 && fabs(e - e_prev) < 2e-5;
            e_prev = e;
            if (!rest) {
                if (w->step - start > 400000) {
                    snprintf(x->res->err, sizeof x->res->err,
                             "the sample did not come to rest at sigma3 = %g Pa within 400000 "
                             "steps of compaction (e = %.4f)", c->sigma3, e);
                    return -1;
                }
                continue;
            }
            *e_loosest = e;
            if (e < e0 - c->void_ratio_tolerance) {
                snprintf(x->res->err, sizeof x->res->err,
                         "void_ratio = %.4f is looser than this material stands at sigma3 = %g "
                         "Pa: compacted with its own friction (mu = %.3g) it comes to rest at "
                         "e = %.4f", e0, c->sigma3, c->mat.mu, e);
                return -1;
            }
            if (e <= e0 + delta) break;
            decaying = 1;
            since = 0;
        }
        if (e <= e0 + delta) break;
        since += check_every;
        mu_c = c->mat.mu * exp(-(double)since / tau);
        if (mu_c < 1e-4 * c->mat.mu + 1e-6) {
            if (since > 3 * (long)tau + 20 * (long)tau) {
                /* Frictionless rest is as dense as this preparation goes: accept it when it
                 * is within the tolerance of e0 (the consolidation below then checks the
                 * test's own state against the same tolerance). */
                const double tol = c->void_ratio_tolerance;
                if (e_mark == INFINITY && e <= e0 + tol) break;
                /* A very loose start (rough grains: e = 0.44 at 2.5 kPa with mu 1.05 and
                 * beta 2.6) is still creeping denser at this point, by 0.0025 per 10,000
                 * steps: wait while it falls by more than 1e-4 per 10,000 steps. */
                if (e_mark == INFINITY || since % 10000 == 0) {
                    const int creeping = e_mark - e > 1e-4;
                    e_mark = e;
                    if (!creeping) {
                        if (e <= e0 + tol) break;
                        snprintf(x->res->err, sizeof x->res->err,
                                 "void_ratio = %.4f is denser than these disks pack at sigma3 = %g "
                                 "Pa: even without friction they come to rest at e = %.4f "
                                 "(tolerance %.4f)", e0, c->sigma3, e, tol);
                        return -1;
                    }
                    if (since > 200 * (long)tau) {
                        snprintf(x->res->err, sizeof x->res->err,
                                 "void_ratio = %.4f was not reached at sigma3 = %g Pa: without "
                                 "friction the sample was still compacting after %ld steps "
                                 "(e = %.4f)", e0, c->sigma3, w->step - start, e);
                        return -1;
                    }
                }
            }
            mu_c = 0.0;
        }
        w->mat.mu = mu_c;
        w->mat.zeta_r = c->mat.mu > 0 ? c->mat.zeta_r * mu_c / c->mat.mu : c->mat.zeta_r;
        dem_world_prepare(w);
    }
    x->res->grown_void_ratio = mu_c; /* the friction at which e0 was reached */
    return 0;
}

/* Servo all four walls to sigma3 until the sample is static: both stresses within 1 %, the
 * mean unbalanced force below static_tolerance x sigma3 d_mean, and the void ratio steady. */
static int settle(run_ctx *x, long min_steps, long max_steps) {
    const bx_config *c = x->c;
    dem_world *w = x->w;
    const long start = w->step, check_every = 100;
    double e_prev = INFINITY;
    for (;;) {
        servo_all(x);
        if (step(x)) return -1;
        if ((w->step - start) % check_every) continue;
        box_state b = measure(w);
        double e = void_ratio(b.W, b.H, x->res->solid_area);
        int ok = fabs(b.s1 - c->sigma3) < 0.01 * c->sigma3 &&
                 fabs(b.s3 - c->sigma3) < 0.01 * c->sigma3 &&
                 unbalanced_ratio(w, c->sigma3, x->d_mean) < c->static_tolerance &&
                 fabs(e - e_prev) < 1e-5 && w->step - start >= min_steps;
        e_prev = e;
        if (ok) return 0;
        if (w->step - start > max_steps) {
            snprintf(x->res->err, sizeof x->res->err,
                     "the sample did not settle at sigma3 = %g Pa within %ld steps (%s; "
                     "sigma1 = %.4g Pa, sigma3 = %.4g Pa, e = %.4f)",
                     c->sigma3, max_steps, bx_phase_name(x->phase), b.s1, b.s3, e);
            return -1;
        }
    }
}

static int shear(run_ctx *x) {
    const bx_config *c = x->c;
    bx_result *res = x->res;
    dem_world *w = x->w;
    shear_state *sh = &x->sh;
    if (!sh->on) { /* a fresh start (a checkpoint brings its own) */
        box_state b0 = measure(w);
        sh->on = 1;
        sh->vplat = 0.5 * c->strain_rate * b0.H;
        /* The platens start smoothly, reaching full speed at 0.2 % axial strain: started at full
         * speed they jolt the sample, and the lateral stress overshoots by more than 1 % before
         * the servo's integral term has learnt how fast the walls must give way (measured:
         * 1.6 % at 2.5 kPa on Earth with a 0.05 % ramp). */
        sh->ramp = (long)(0.002 / (c->strain_rate * w->dt)) + 1;
        sh->H0 = b0.H;
        sh->A0 = b0.W * b0.H;
        sh->start = w->step;
        /* Each row's stresses are the mean over the steps since the previous row: the wall
         * forces ring with the elastic waves of every rearrangement, and one step's value says
         * less about the sample's state than their mean over the interval (as LAMMPS's fix
         * ave/time). */
        sh->sum1 = sh->sum3 = 0.0;
        sh->nsum = 0;
    }
    for (;;) {
        const long ks = w->step - sh->start;
        const double v = ks < sh->ramp ? sh->vplat * (double)ks / sh->ramp : sh->vplat;
        w->walls[WB].vy = v;
        w->walls[WT].vy = -v;
        box_state b = measure(w);
        servo_pair(w, WL, WR, 0, c->sigma3 * b.H, c->servo_gain, x->vcap, KMIN(x, b.H),
                   &x->servo_h);
        const double eps = (sh->H0 - b.H) / sh->H0;
        const int last = eps >= c->max_axial_strain;
        const long k = w->step - sh->start;
        sh->sum1 += b.s1;
        sh->sum3 += b.s3;
        sh->nsum++;
        if (k % c->output_every == 0 || last) {
            b.s1 = sh->sum1 / sh->nsum;
            b.s3 = sh->sum3 / sh->nsum;
            sh->sum1 = sh->sum3 = 0.0;
            sh->nsum = 0;
            dem_contact_stats cs;
            dem_diag_contacts(w, &cs);
            bx_row row;
            row.step = k;
            row.time = k * w->dt;
            row.axial_strain = eps;
            row.volumetric_strain = (sh->A0 - b.W * b.H) / sh->A0;
            row.sigma1 = b.s1;
            row.sigma3 = b.s3;
            row.q = b.s1 - b.s3;
            row.p = 0.5 * (b.s1 + b.s3);
            row.phi_mobilized_deg = asin(row.q / (b.s1 + b.s3)) * 180.0 / M_PI;
            row.void_ratio = void_ratio(b.W, b.H, res->solid_area);
            row.coordination = cs.coordination;
            row.sliding_fraction = cs.sliding_fraction;
            row.kinetic_energy = dem_world_kinetic_energy(w);
            if (push_row(res, &row)) {
                snprintf(res->err, sizeof res->err, "out of memory for the history");
                return -1;
            }
            const double se = fabs(b.s3 - c->sigma3) / c->sigma3;
            if (se > sh->max_servo_error) sh->max_servo_error = se;
            res->max_servo_error = sh->max_servo_error;
            if (call_observer(x->observe, x->user, w, x->phase, c, res, eps, 1)) {
                if (!x->files->checkpoint) {
                    snprintf(res->err, sizeof res->err, "interrupted during shear");
                    return -1;
                }
                x->stop_requested =
                    1; /* checkpointed after the step, where the loop stands whole */
            }
        }
        if (last) break;
        if (step(x)) return -1;
    }
    res->shear_steps = w->step - sh->start;
    return 0;
}

/* The consolidated sample's size, void ratio and Love-Weber stress (the test's own state). */
static void record_consolidated(run_ctx *x) {
    bx_result *res = x->res;
    box_state b0 = measure(x->w);
    res->width0 = b0.W;
    res->height0 = b0.H;
    res->void_ratio_initial = void_ratio(b0.W, b0.H, res->solid_area);
    double sxx, syy, sxy;
    dem_diag_stress(x->w, b0.W * b0.H, &sxx, &syy, &sxy);
    res->love_weber_sigma1 = syy;
    res->love_weber_sigma3 = sxx;
}

static int save_sample(run_ctx *x, const char *path, long steps_before) {
    const bx_result *res = x->res;
    bx_sample_info info = {res->dt,
                           res->dt_crit,
                           steps_before + x->w->step,
                           steps_before,
                           res->void_ratio_initial,
                           res->grown_void_ratio,
                           res->width0,
                           res->height0,
                           res->love_weber_sigma1,
                           res->love_weber_sigma3,
                           x->c->sigma3};
    char err[600];
    if (!bx_sample_save(path, x->w, x->c, &info, &x->servo_v, &x->servo_h, sizeof x->servo_v, err,
                        sizeof err))
        return 0;
    snprintf(x->res->err, sizeof x->res->err, "%s", err);
    return -1;
}

/* The sample at path in place of a preparation (bx_sample.h): the same loading goes on to the
 * same bits; another one consolidates it again first. *steps_before: the preparation's steps
 * outside the world's count. */
static int load_sample(run_ctx *x, const char *path, long *steps_before) {
    const bx_config *c = x->c;
    bx_result *res = x->res;
    dem_world *w = make_world(c, x->r, res->err, sizeof res->err);
    if (!w) return -1;
    w->dt = res->dt;
    x->w = w;
    if (add_box(w, c, 1.0, 1.0))
        return snprintf(res->err, sizeof res->err, "out of memory for the walls"), -1;
    w->mat.local_damping = fmax(c->mat.local_damping, 0.7); /* as the consolidation leaves it */
    bx_sample_info info;
    int same = 0;
    if (bx_sample_load(path, w, c, &info, &x->servo_v, &x->servo_h, sizeof x->servo_v, &same,
                       res->err, sizeof res->err))
        return -1;
    *steps_before = info.steps_before;
    res->grown_void_ratio = info.grown_void_ratio;
    x->phase = BX_CONSOLIDATE;
    if (same) {
        res->void_ratio_initial = info.void_ratio_initial;
        res->width0 = info.width0;
        res->height0 = info.height0;
        res->love_weber_sigma1 = info.love_weber_sigma1;
        res->love_weber_sigma3 = info.love_weber_sigma3;
        return 0;
    }
    dem_world_prepare(w); /* the new environment's contact parameters */
    if (settle(x, 2000, 400000)) return -1;
    record_consolidated(x);
    return 0;
}

/* A checkpoint of the shear phase: the sample's contents, the shear loop's state and the rows
 * so far, under kind "biaxial-shear". */
static int save_checkpoint(run_ctx *x) {
    const bx_result *res = x->res;
    bx_sample_info info = {res->dt,
                           res->dt_crit,
                           x->steps_before + x->w->step,
                           x->steps_before,
                           res->void_ratio_initial,
                           res->grown_void_ratio,
                           res->width0,
                           res->height0,
                           res->love_weber_sigma1,
                           res->love_weber_sigma3,
                           x->c->sigma3};
    char err[600];
    const bx_files *f = x->files;
    const size_t nx = f->extra_size ? f->extra_size(f->extra) : 0;
    void *xb = f->extra_size ? malloc(nx + 1) : NULL;
    if (f->extra_size && !xb) return snprintf(x->res->err, sizeof x->res->err, "out of memory"), -1;
    if (xb) f->extra_get(f->extra, xb);
    const int rc =
        bx_sample_save_kind(f->checkpoint, "biaxial-shear", x->w, x->c, &info, &x->servo_v,
                            &x->servo_h, sizeof x->servo_v, &x->sh, sizeof x->sh, res->rows,
                            (size_t)res->n_rows * sizeof *res->rows, xb, nx, err, sizeof err);
    free(xb);
    if (!rc) return 0;
    snprintf(x->res->err, sizeof x->res->err, "%s", err);
    return -1;
}

/* Go on from a checkpoint of the shear phase (the same configuration). */
static int resume_checkpoint(run_ctx *x, const char *path) {
    const bx_config *c = x->c;
    bx_result *res = x->res;
    dem_world *w = make_world(c, x->r, res->err, sizeof res->err);
    if (!w) return -1;
    w->dt = res->dt;
    x->w = w;
    if (add_box(w, c, 1.0, 1.0))
        return snprintf(res->err, sizeof res->err, "out of memory for the walls"), -1;
    w->mat.local_damping = c->mat.local_damping; /* as the shear phase runs */
    bx_sample_info info;
    void *rows = NULL, *extra = NULL;
    size_t rows_len = 0, extra_len = 0;
    if (bx_sample_load_shear(path, w, c, &info, &x->servo_v, &x->servo_h, sizeof x->servo_v, &x->sh,
                             sizeof x->sh, &rows, &rows_len, &extra, &extra_len, res->err,
                             sizeof res->err))
        return -1;
    const bx_files *f = x->files;
    const int bad_extra = f->extra_set && (!extra || f->extra_set(f->extra, extra, extra_len));
    free(extra);
    if (bad_extra) {
        free(rows);
        return snprintf(res->err, sizeof res->err, "%s holds no usable state of this run's outputs",
                        path),
               -1;
    }
    const int n_rows = (int)(rows_len / sizeof *res->rows);
    res->rows = rows;
    res->n_rows = res->cap_rows = n_rows;
    x->steps_before = info.steps_before;
    res->grown_void_ratio = info.grown_void_ratio;
    res->void_ratio_initial = info.void_ratio_initial;
    res->width0 = info.width0;
    res->height0 = info.height0;
    res->love_weber_sigma1 = info.love_weber_sigma1;
    res->love_weber_sigma3 = info.love_weber_sigma3;
    res->max_servo_error = x->sh.max_servo_error;
    return 0;
}

int bx_run(const bx_config *c, bx_result *res, bx_observer observe, void *user,
           long observe_every) {
    const bx_files none = {0};
    return bx_run_files(c, res, observe, user, observe_every, &none);
}

int bx_run_files(const bx_config *c, bx_result *res, bx_observer observe, void *user,
                 long observe_every, const bx_files *files) {
    const char *save = files->save_sample, *from = files->from_sample;
    memset(res, 0, sizeof *res);
    const double t_start = now_s();
    if (check_config(c, res->err, sizeof res->err)) return -1;
    const int n = c->particles;
    double *r = malloc((size_t)n * sizeof *r);
    if (!r) {
        snprintf(res->err, sizeof res->err, "out of memory for %d particles", n);
        return -1;
    }
    make_radii(c, r);
    double solid = 0.0, dsum = 0.0;
    for (int i = 0; i < n; i++) {
        solid += M_PI * r[i] * r[i];
        dsum += 2.0 * r[i];
    }
    run_ctx x;
    memset(&x, 0, sizeof x);
    x.c = c;
    x.res = res;
    x.observe = observe;
    x.user = user;
    x.observe_every = observe_every;
    x.r = r;
    x.d_mean = dsum / n;
    x.phase = BX_GROW;
    x.files = files;
    res->solid_area = solid;
    res->inertial_number = c->strain_rate * x.d_mean * sqrt(c->mat.density / c->sigma3);
    {
        double fv0, kv;
        const char *bind;
        if (bx_estimate(c, &res->dt_crit, &res->dt, &fv0, &kv, &bind, res->err, sizeof res->err)) {
            free(r);
            return -1;
        }
    }
    x.vcap = 0.005 * c->radius_min / res->dt_crit;
    x.prep_damping = 0.1; /* compaction must let grains rearrange: light damping */

    /* Reach e0: grow the disks without friction to a loose fluid, then compact under the
     * servo while lowering the preparation friction until e reaches the target. If the
     * packing overshoots (it went on collapsing after friction was restored), redo the
     * compaction from the same grown fluid with a slower decay. */
    const double e0 = c->void_ratio, tol = c->void_ratio_tolerance;
    const double e_grow = fmax(e0 + 0.15, 0.4);
    long steps_before = 0;
    int rc = -1;
    double tau = 10000.0;
    if (files->resume) {
        if (resume_checkpoint(&x, files->resume)) goto out;
        steps_before = x.steps_before;
        goto shearing;
    }
    if (from) {
        if (load_sample(&x, from, &steps_before)) goto out;
        goto sheared;
    }
    for (int attempt = 0;; attempt++) {
        double s0, e_loose;
        if (x.w) {
            steps_before += x.w->step;
            dem_world_destroy(x.w);
            x.w = NULL;
        }
        if (build_sample(&x, e_grow, &s0)) goto out;
        x.phase = BX_GROW;
        if (grow(&x, s0)) goto out;
        x.phase = BX_COMPACT;
        if (compact(&x, tau, &e_loose)) goto out;
        /* Consolidate under gravity with the material (the test's own state). */
        x.phase = BX_CONSOLIDATE;
        x.w->mat = c->mat;
        x.w->mat.local_damping = fmax(c->mat.local_damping, 0.7); /* only has to come to rest */
        x.w->env = c->env;
        dem_world_prepare(x.w);
        if (settle(&x, 2000, 400000)) goto out;
        box_state b = measure(x.w);
        double e1 = void_ratio(b.W, b.H, solid);
        if (fabs(e1 - e0) <= tol) break;
        if (attempt >= 3) {
            snprintf(res->err, sizeof res->err,
                     "could not prepare the sample at void_ratio = %.4f +- %.4f in 4 attempts "
                     "(last consolidated at e = %.4f)", e0, tol, e1);
            goto out;
        }
        tau *= 2.5;
    }
    record_consolidated(&x);
    if (fabs(res->void_ratio_initial - e0) > tol) {
        snprintf(res->err, sizeof res->err,
                 "the consolidated sample has e = %.4f, outside the target %.4f +- %.4f",
                 res->void_ratio_initial, e0, tol);
        goto out;
    }
sheared:
    if (save && save_sample(&x, save, steps_before)) goto out;
    if (c->prep_only) {
        rc = 0;
        goto out;
    }
    x.phase = BX_SHEAR;
    x.w->mat.local_damping = c->mat.local_damping;
    x.steps_before = steps_before;
shearing:
    x.phase = BX_SHEAR;
    if (shear(&x)) goto out;
    x.phase = BX_DONE;
    if (files->checkpoint) remove(files->checkpoint); /* done: nothing to go on from */
    rc = 0;
out:
    res->steps = steps_before + (x.w ? x.w->step : 0);
    res->wall_seconds = now_s() - t_start;
    dem_world_destroy(x.w);
    free(r);
    return rc;
}
