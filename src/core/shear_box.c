/* shear_box.c - the direct shear test (see shear_box.h and docs/strength.md). */
#include "shear_box.h"

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>

#include "dem_body.h"
#include "dem_diag.h"
#include "dem_world_impl.h"
#include "scene_bed_compact.h"
#include "scene_build.h"

/* The shear band of a 2D direct shear test is about ten grain diameters thick (the zone where
 * the grains' rotations concentrate; e.g. Wang, Dove & Gutierrez 2007, Cui & O'Sullivan 2006),
 * so a displacement rate v shears it at gamma_dot = v / (10 d). */
static const double BAND_DIAMETERS = 10.0;

static double now_s(void) {
    struct timespec t;
    clock_gettime(CLOCK_MONOTONIC, &t);
    return t.tv_sec + 1e-9 * t.tv_nsec;
}

void shear_box_config_default(const scene *s, shear_box_config *c) {
    memset(c, 0, sizeof *c);
    c->width = 20.0 * 2.0 * s->bed.radius_max;
    c->height = 0.5 * c->width;
    c->inertial = 2.5e-4;
    c->max_displacement = 0.10;
    c->local_damping = 0.1;
    c->rows = 300;
}

/* --- the sample ------------------------------------------------------------------------- */

double shear_box_void_ratio(const scene_particles *p, double x0, double x1, double y0, double y1) {
    double rmin = INFINITY;
    for (int i = 0; i < p->n; i++) rmin = fmin(rmin, p->r[i]);
    if (!(x1 > x0 && y1 > y0) || p->n == 0) return NAN;
    const double pitch = 0.25 * rmin;
    const int nx = (int)ceil((x1 - x0) / pitch), ny = (int)ceil((y1 - y0) / pitch);
    const double win[4] = {x0, y0, x1, y1};
    const double phi = scene_bed_area_fraction(p, win, nx, ny);
    return phi > 0 ? 1.0 / phi - 1.0 : NAN;
}

double shear_box_top(const scene_particles *p, double x0, double x1) {
    double rmax = 0;
    for (int i = 0; i < p->n; i++) rmax = fmax(rmax, p->r[i]);
    const int nb = (int)fmax(1.0, floor((x1 - x0) / (2.0 * rmax)));
    double *top = malloc((size_t)nb * sizeof *top);
    if (!top) return NAN;
    for (int k = 0; k < nb; k++) top[k] = -INFINITY;
    for (int i = 0; i < p->n; i++) {
        const int k = (int)floor((p->x[i] - x0) / (x1 - x0) * nb);
        if (k >= 0 && k < nb) top[k] = fmax(top[k], p->y[i] + p->r[i]);
    }
    double sum = 0;
    int m = 0;
    for (int k = 0; k < nb; k++)
        if (isfinite(top[k])) sum += top[k], m++;
    free(top);
    return m ? sum / m : NAN;
}

/* A wall of the derived scenes: a polyline of n points, frictionless, fixed. */
static void set_wall(scene_wall *w, const double *xy, int n) {
    memset(w, 0, sizeof *w);
    w->points.n = n;
    memcpy(w->points.xy, xy, 2 * (size_t)n * sizeof xy[0]);
    w->mu = 0.0;
    w->remove_at = -1;
    w->lift_at = -1;
}

int shear_box_deposit(const scene *sd, const shear_box_config *c, shear_box_sample *out, char *err,
                      size_t errlen) {
    memset(out, 0, sizeof *out);
    if (!sd->bed.on)
        return snprintf(err, errlen,
                        "%s: the scene has no [bed]: the shear box makes its sample "
                        "as the scene makes its bed",
                        sd->path),
               -1;
    scene *b = malloc(sizeof *b);
    if (!b) return snprintf(err, errlen, "out of memory"), -1;
    *b = *sd;
    /* The bed's grains rain into the box from a loose lattice (scene_bed.c) about twice as
     * tall as the deposit: the lattice holds 0.4 to 0.5 of its area, a deposit about 0.8. */
    const double L = c->width, g = 0.05 * sd->bed.radius_min;
    const double reg_h = 2.5 * c->height, wall_h = reg_h + 4.0 * sd->bed.radius_max;
    const double box[8] = {0, wall_h, 0, 0, L, 0, L, wall_h};
    set_wall(&b->walls[0], box, 4);
    b->n_walls = 1;
    b->n_bodies = 0;
    b->n_probes = 0;
    b->n_checks = 0;
    b->bed.polygon.n = 0;
    b->bed.region[0] = g;
    b->bed.region[1] = g;
    b->bed.region[2] = L - g;
    b->bed.region[3] = reg_h;
    b->bed.count = 0;
    b->bed.fill = 0.80 * c->height / (reg_h - g);
    for (int k = 0; k < 4; k++) b->bed.remove[k] = NAN;
    int rc = scene_bed_particles(b, c->unsafe, &out->p, &out->info, err, errlen);
    free(b);
    if (rc) return -1;
    const double dmax = 2.0 * sd->bed.radius_max;
    out->width = L;
    out->top = shear_box_top(&out->p, 0.0, L);
    out->void_ratio =
        shear_box_void_ratio(&out->p, 2 * dmax, L - 2 * dmax, 2 * dmax, out->top - 2 * dmax);
    if (!(out->top > 4 * dmax))
        return shear_box_sample_free(out),
               snprintf(err, errlen, "the shear box's sample is too thin (top %.3g m)", out->top),
               -1;
    return 0;
}

int shear_box_carve(const scene_particles *bed, double x0, double y0, const shear_box_config *c,
                    double dmax, shear_box_sample *out, char *err, size_t errlen) {
    memset(out, 0, sizeof *out);
    scene_particles *p = &out->p;
    double **arr[6] = {&p->x, &p->y, &p->r, &p->vx, &p->vy, &p->omega};
    for (int a = 0; a < 6; a++) {
        *arr[a] = calloc((size_t)bed->n + 1, sizeof(double));
        if (!*arr[a]) return scene_particles_free(p), snprintf(err, errlen, "out of memory"), -1;
    }
    for (int i = 0; i < bed->n; i++) {
        const double x = bed->x[i] - x0, y = bed->y[i] - y0, r = bed->r[i];
        if (x - r < 0 || x + r > c->width || y - r < 0 || y + r > c->height) continue;
        p->x[p->n] = x;
        p->y[p->n] = y;
        p->r[p->n] = r;
        p->n++;
    }
    /* The box closes on the block: its sides where the outermost grains reach, so that the
     * upper half's side bears on grains from the first step (a nominal L would leave up to a
     * grain of slack, a stretch of displacement with no shear). */
    double xmin = INFINITY, xmax = -INFINITY, ymin = INFINITY;
    for (int i = 0; i < p->n; i++) {
        xmin = fmin(xmin, p->x[i] - p->r[i]);
        xmax = fmax(xmax, p->x[i] + p->r[i]);
        ymin = fmin(ymin, p->y[i] - p->r[i]);
    }
    /* and the block is set down on the floor (a block cut above the bed's floor has a cut
     * underside too: the lid's load closes what the floor's grains leave) */
    for (int i = 0; i < p->n; i++) p->x[i] -= xmin, p->y[i] -= ymin;
    out->width = xmax - xmin;
    out->top = shear_box_top(p, 0.0, out->width);
    out->void_ratio =
        shear_box_void_ratio(p, 2 * dmax, out->width - 2 * dmax, 2 * dmax, out->top - 2 * dmax);
    if (p->n < 20 || !(out->top > 4 * dmax))
        return shear_box_sample_free(out),
               snprintf(err, errlen,
                        "the block cut from the bed for the shear box holds too few "
                        "grains"),
               -1;
    return 0;
}

void shear_box_sample_free(shear_box_sample *smp) {
    scene_particles_free(&smp->p);
    memset(smp, 0, sizeof *smp);
}

double shear_box_weight_stress(const scene *se, const shear_box_config *c,
                               const shear_box_sample *smp) {
    const double ys = 0.5 * smp->top, g = hypot(se->gravity[0], se->gravity[1]);
    double m = 0;
    for (int i = 0; i < smp->p.n; i++)
        if (smp->p.y[i] > ys) m += se->density * M_PI * smp->p.r[i] * smp->p.r[i];
    return m * g / smp->width;
}

/* --- the test --------------------------------------------------------------------------- */

enum { B_LEFT = 0, B_RIGHT = 1, B_LID = 2 };

/* The lower half as the world's fixed wall, the upper half's sides and the lid as bodies. */
static dem_world *box_world(const scene *se, const shear_box_config *c, const shear_box_sample *smp,
                            double sigma_lid, char *err, size_t errlen) {
    const double L = smp->width, ys = 0.5 * smp->top, F = 1.5 * c->max_displacement * L;
    const double yw = smp->top + 0.6 * c->height;
    scene *b = malloc(sizeof *b);
    if (!b) return snprintf(err, errlen, "out of memory"), NULL;
    *b = *se;
    const double lower[10] = {0, ys, 0, 0, L, 0, L, ys, L + F, ys};
    set_wall(&b->walls[0], lower, 5);
    b->n_walls = 1;
    b->n_bodies = 0;
    b->local_damping = c->local_damping;
    dem_timestep_info ti;
    dem_world *w = scene_free_world(b, &smp->p, c->unsafe, &ti, err, errlen);
    free(b);
    if (!w) return NULL;
    if (c->threads > 0) dem_world_set_threads(w, c->threads);
    double top = -INFINITY, rmin = INFINITY;
    for (int i = 0; i < smp->p.n; i++) {
        top = fmax(top, smp->p.y[i] + smp->p.r[i]);
        rmin = fmin(rmin, smp->p.r[i]);
    }
    /* The lid spans the box less a gap of a quarter of the smallest radius at each end: no
     * grain passes it, and it never touches the sides it moves with. */
    const double gap = 0.25 * rmin;
    const double left[6] = {-F, ys, 0, ys, 0, yw}, right[4] = {L, ys, L, yw},
                 lid[4] = {gap, top + gap, L - gap, top + gap};
    const double *pts[3] = {left, right, lid};
    const int npts[3] = {3, 2, 2};
    for (int k = 0; k < 3; k++) {
        dem_body_spec sp;
        memset(&sp, 0, sizeof sp);
        sp.shape = DEM_BODY_POLYLINE;
        sp.n_points = npts[k];
        sp.points = pts[k];
        sp.mass = 1.0;
        sp.drive = k == B_LID ? DEM_DRIVE_FORCE : DEM_DRIVE_VELOCITY;
        sp.load = k == B_LID ? sigma_lid * L : 0.0;
        sp.gain = 0.3;
        sp.vmax = 0.02;
        /* the lid is rough (a grooved platen), so the upper half's grains move with it; the
         * sides are smooth, so they carry no vertical load */
        sp.mu = k == B_LID ? se->mu : 0.0;
        if (dem_body_add(w, &sp) < 0) {
            snprintf(err, errlen, "shear box: %s", w->err);
            dem_world_destroy(w);
            return NULL;
        }
    }
    return w;
}

/* The stress across the shear plane y = ys itself, from the contacts that cross it: the force
 * of each contact on its upper grain, summed over the plane and divided by the length the two
 * halves still share, L - d after a displacement d (the "corrected area" of a shear box). The
 * frame's force over L (tau = F_x / L) also carries what its ends do to the grains outside the
 * plane: the upper side's bottom corner ploughs the lower grains that reach above the plane,
 * and that force goes into the lower half's walls without crossing it. The whole plane, not a
 * window of its middle: with adhesion a block of grains holds stresses locked in by its
 * deposition (the bed settles under Earth's gravity, then holds together on the Moon) that
 * balance over the plane but not over a part of it. */
static void plane_stress(const dem_world *w, double ys, double length, double *tau, double *sigma) {
    double fx = 0, fy = 0;
    for (int i = 0; i < w->n; i++) {
        const double yi = w->b[i].y;
        for (int p = w->nb_start[i]; p < w->nb_start[i + 1]; p++) {
            const int j = w->nb[p].j;
            const double yj = w->b[j].y;
            if ((yi > ys) == (yj > ys)) continue;
            double fn, bx, by;
            if (!dem_diag_pair(w, i, p, &fn, &bx, &by)) continue;
            const double d = sqrt(bx * bx + by * by), nx = bx / d, ny = by / d, ft = w->nb[p].ft;
            /* on j (dem_diag_stress's convention): fn n - ft t; on i the opposite */
            const double sx = fn * nx - ft * ny, sy = fn * ny + ft * nx, sg = yj > ys ? 1.0 : -1.0;
            fx += sg * sx;
            fy += sg * sy;
        }
    }
    /* the lower half holds the upper one back (-x) and up (+y) */
    *tau = -fx / length;
    *sigma = fy / length;
}

static int push_row(shear_box_result *r, const shear_box_row *row) {
    if (r->n_rows == r->cap_rows) {
        int cap = r->cap_rows ? 2 * r->cap_rows : 256;
        shear_box_row *nr = realloc(r->rows, (size_t)cap * sizeof *nr);
        if (!nr) return -1;
        r->rows = nr;
        r->cap_rows = cap;
    }
    r->rows[r->n_rows++] = *row;
    return 0;
}

static int step_or_fail(dem_world *w, const char *phase, char *err, size_t errlen) {
    if (dem_world_step(w) == DEM_OK) return 0;
    snprintf(err, errlen, "shear box, %s: %s", phase, w->err);
    return -1;
}

/* The [bed] rest criterion's default: a mean kinetic energy per grain of 1e-4 m g r of the
 * mean grain. */
static double rest_energy(const dem_world *w, const scene *se) {
    const double g = hypot(se->gravity[0], se->gravity[1]), rm = 0.5 * (w->r_min + w->r_max);
    return 1e-4 * se->density * M_PI * rm * rm * g * rm;
}

/* Consolidation: the lid comes down onto the sample and its servo holds sigma_lid; static when
 * the lid's force is within 2 % of its target and the grains' mean kinetic energy is below
 * 1e-4 m g r of the mean grain (the [bed] rest criterion's default), for 0.02 s together. */
static int consolidate(dem_world *w, const scene *se, double smp_width, double sigma_lid, char *err,
                       size_t errlen) {
    const double L = smp_width, thr = rest_energy(w, se);
    const double t_hold = 0.02, t_max = 2.0, t0 = w->time;
    double since = -1;
    while (w->time - t0 < t_max) {
        if (step_or_fail(w, "consolidating", err, errlen)) return -1;
        if (w->step % 20) continue;
        dem_body_state lid;
        dem_world_body_state(w, B_LID, &lid);
        const int ok = fabs(lid.fy - sigma_lid * L) < 0.02 * sigma_lid * L &&
                       dem_world_kinetic_energy(w) / w->n < thr;
        if (!ok)
            since = -1;
        else if (since < 0)
            since = w->time;
        else if (w->time - since >= t_hold)
            return 0;
    }
    return snprintf(err, errlen,
                    "shear box: the sample did not come to rest under the lid (%.3g Pa) in %.3g s",
                    sigma_lid, t_max),
           -1;
}

/* The interior the void ratio is read in: two largest diameters from the box's sides and floor
 * and from the lid's lowest point (user: the box's width L). A scene_window_fn. */
static void box_interior(const dem_world *w, void *user, double win[4]) {
    dem_body_state lid;
    dem_world_body_state(w, B_LID, &lid);
    const double d = 2.0 * w->r_max, L = *(const double *)user;
    win[0] = 2 * d, win[1] = 2 * d, win[2] = L - 2 * d, win[3] = lid.lowest - 2 * d;
}

/* A compacted bed's sample is compacted again in the box, to the bed's target void ratio, under
 * the lid at the test's stress. A block cut from a dense bed and set in the box has gaps of up
 * to a grain along its cut sides; under the lid it spreads into them and, being dense, dilates
 * as it shears (measured on the trench ramp's dense bed, D = 20 nm, the quick box: blocks cut
 * at e = 0.240, 0.263 and 0.240 read 0.237-0.253, 0.273 and 0.249-0.255 under the lid, the
 * more the higher the stress, against the bed's 0.233), and a block of a hundred grains reads
 * the bed's e only to +-0.015 as cut. The bed's own protocol (scene_friction_decay) brings it
 * back, stopping at the target + 0.003 (the lead the bed's compaction restores friction at),
 * each stage at most T_CAP long, while the lid keeps its stress. A sample already at or below
 * the target is left as it is. */
static int compact_in_box(dem_world *w, const scene *se, double L, double e_target,
                          shear_box_result *r, char *err, size_t errlen) {
    static const double LEAD = 0.003, T_MIN = 0.05, T_CAP = 1.0;
    double win[4], e;
    int stages;
    box_interior(w, &L, win);
    r->compacted_from = scene_bed_void_ratio(w, win);
    const int rc = scene_friction_decay(se, w, win, box_interior, &L, e_target + LEAD,
                                        rest_energy(w, se), T_MIN, T_CAP, &e, &r->mu_final,
                                        &stages, err, errlen);
    if (rc < 0) return -1;
    if (rc == 0)
        return snprintf(err, errlen,
                        "shear box: the sample did not compact to the bed's void ratio %.3f "
                        "under the lid (it came to rest at %.3f even without friction)",
                        e_target, e),
               -1;
    return 0;
}

static void set_speed(dem_world *w, double v) {
    for (int k = 0; k < 3; k++) w->bodies[k].v_set[0] = v;
}

/* A 2D box of a few hundred grains gives a jagged curve: each rearrangement of a force chain
 * drops and rebuilds the load within about a grain's displacement. The peak is therefore taken
 * on a centred moving average over one largest grain diameter of displacement (a single
 * chain's event is not the strength; a peak spanning several diameters survives it), the
 * residual as the mean over the last 30 % of the displacement. */
static void summarize(shear_box_result *r, double window) {
    const int n = r->n_rows;
    r->tau_peak = -INFINITY;
    const double dd = n > 1 ? r->rows[n - 1].displacement / (n - 1) : 1.0;
    int h = (int)fmax(1.0, 0.5 * window / fmax(dd, 1e-30));
    if (2 * h + 1 > n) h = (n - 1) / 2; /* a window no longer than the curve */
    for (int i = h; i < n - h; i++) {
        double s = 0;
        for (int j = i - h; j <= i + h; j++) s += r->rows[j].tau;
        if (s / (2 * h + 1) > r->tau_peak) {
            r->tau_peak = s / (2 * h + 1);
            r->peak_displacement = r->rows[i].displacement;
        }
    }
    double sp = 0, tf = -INFINITY;
    for (int i = 0; i < n; i++) sp += r->rows[i].sigma_plane / n;
    for (int i = h; i < n - h; i++) {
        double s = 0;
        for (int j = i - h; j <= i + h; j++) s += r->rows[j].tau_frame;
        tf = fmax(tf, s / (2 * h + 1));
    }
    r->sigma_plane = sp;
    r->tau_frame_peak = tf;
    double s = 0;
    int m = 0;
    for (int i = n - (3 * n) / 10; i < n; i++)
        if (i >= 0) s += r->rows[i].tau, m++;
    r->tau_residual = m ? s / m : NAN;
}

int shear_box_run(const scene *se, const shear_box_config *c, const shear_box_sample *smp,
                  double sigma_n, shear_box_result *r, shear_box_observer obs, void *user,
                  char *err, size_t errlen) {
    const double t0 = now_s();
    memset(r, 0, sizeof *r);
    const double L = smp->width, ys = 0.5 * smp->top;
    r->weight_stress = shear_box_weight_stress(se, c, smp);
    r->sigma_n = sigma_n;
    r->sigma_lid = sigma_n - r->weight_stress;
    if (!(r->sigma_lid >= 0.1 * r->weight_stress))
        return snprintf(err, errlen,
                        "normal stress %.4g Pa: the box's upper half weighs %.4g Pa on the shear "
                        "plane, so the lowest it can test is %.4g Pa (1.1 x that weight)",
                        sigma_n, r->weight_stress, 1.1 * r->weight_stress),
               -1;
    dem_world *w = box_world(se, c, smp, r->sigma_lid, err, errlen);
    if (!w) return -1;
    r->grains = w->n;
    int rc = consolidate(w, se, L, r->sigma_lid, err, errlen);
    r->compacted_from = NAN;
    r->mu_final = 1.0;
    if (rc == 0 && c->target_void_ratio > 0)
        rc = compact_in_box(w, se, L, c->target_void_ratio, r, err, errlen) ||
             consolidate(w, se, L, r->sigma_lid, err, errlen);
    if (rc == 0) {
        dem_world_index_ids(w);
        scene_particles now = smp->p;
        double *x = malloc((size_t)w->n * sizeof *x), *y = malloc((size_t)w->n * sizeof *y);
        if (!x || !y) rc = -1, snprintf(err, errlen, "out of memory");
        for (int id = 0; rc == 0 && id < w->n; id++) {
            x[id] = w->b[w->slot_of_id[id]].x;
            y[id] = w->b[w->slot_of_id[id]].y;
        }
        now.x = x;
        now.y = y;
        const double dmax = 2.0 * w->r_max;
        dem_body_state lid;
        dem_world_body_state(w, B_LID, &lid);
        if (rc == 0)
            r->void_ratio =
                shear_box_void_ratio(&now, 2 * dmax, L - 2 * dmax, 2 * dmax, lid.lowest - 2 * dmax);
        free(x);
        free(y);
    }
    /* Quasi-static: the band's inertial number I = gamma_dot d sqrt(rho / sigma_n), with
     * gamma_dot = v / (10 d), is I = (v / 10) sqrt(rho / sigma_n) whatever the grain size;
     * GDR MiDi (2004) finds the quasi-static regime below I ~ 1e-3, and c->inertial (2e-4)
     * stays well below it. */
    r->speed = BAND_DIAMETERS * c->inertial * sqrt(sigma_n / se->density);
    r->inertial = r->speed / BAND_DIAMETERS * sqrt(se->density / sigma_n);
    const double dmax = c->max_displacement * L;
    const long nsteps = (long)ceil(dmax / (r->speed * w->dt));
    const long every = nsteps / (c->rows > 0 ? c->rows : 300) + 1;
    set_speed(w, r->speed);
    const long s0 = w->step;
    for (long k = 1; rc == 0 && k <= nsteps; k++) {
        if (step_or_fail(w, "shearing", err, errlen)) rc = -1;
        if (rc || (k % every && k != nsteps)) continue;
        shear_box_row row;
        dem_body_state bl, br, bt;
        dem_world_body_state(w, B_LEFT, &bl);
        dem_world_body_state(w, B_RIGHT, &br);
        dem_world_body_state(w, B_LID, &bt);
        row.displacement = r->speed * (w->step - s0) * w->dt;
        /* the frame pushes the upper half's grains along +x; the grains push back */
        row.tau_frame = -(bl.fx + br.fx + bt.fx) / L;
        plane_stress(w, ys, L - row.displacement, &row.tau, &row.sigma_plane);
        row.sigma_lid = bt.fy / L;
        row.lid_y = bt.lowest;
        row.travel = r->speed * nsteps * w->dt;
        if (push_row(r, &row))
            rc = -1, snprintf(err, errlen, "out of memory");
        else if (obs && obs(user, w, &row))
            rc = -1, snprintf(err, errlen, "shear box: interrupted");
    }
    r->steps = w->step;
    const double w_rmax = w->r_max;
    dem_world_destroy(w);
    if (rc == 0) summarize(r, 2.0 * w_rmax);
    r->wall_seconds = now_s() - t0;
    return rc;
}

void shear_box_result_free(shear_box_result *r) {
    free(r->rows);
    memset(r, 0, sizeof *r);
}
