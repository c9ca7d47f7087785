/* scene_bed_compact.c - see scene_bed_compact.h. */
#include "scene_bed_compact.h"

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "dem_world_impl.h"

/* The tolerance on the target void ratio: a bed's interior of a few hundred grains scatters by
 * about that much from seed to seed, and the biaxial calibration's samples are matched to it. */
static const double VOID_TOLERANCE = 0.01;
/* Friction is restored this far above the target: the packing creeps a little denser while
 * the restored friction takes hold (the biaxial protocol's 0.3 of its tolerance). */
static const double VOID_LEAD = 0.003;
/* Each stage lowers friction by this factor; below MU_FLOOR of the material's it goes to 0. */
static const double MU_STEP = 0.6, MU_FLOOR = 0.002;
/* Area of the disk (x, y, r) inside the box: the exact full disk when it lies inside, else the
 * chord lengths clipped to the box integrated over x (64 midpoints: 1e-3 of a disk's area). */
static double disk_in_box(double x, double y, double r, const double *bx) {
    if (x - r >= bx[0] && x + r <= bx[2] && y - r >= bx[1] && y + r <= bx[3]) return M_PI * r * r;
    const double a = fmax(x - r, bx[0]), b = fmin(x + r, bx[2]);
    if (!(b > a) || y + r <= bx[1] || y - r >= bx[3]) return 0.0;
    const int nq = 64;
    const double h = (b - a) / nq;
    double s = 0;
    for (int k = 0; k < nq; k++) {
        const double u = a + (k + 0.5) * h - x, c = sqrt(fmax(r * r - u * u, 0.0));
        const double lo = fmax(y - c, bx[1]), hi = fmin(y + c, bx[3]);
        if (hi > lo) s += hi - lo;
    }
    return s * h;
}

double scene_bed_void_ratio(const dem_world *w, const double win[4]) {
    double solid = 0;
    for (int i = 0; i < w->n; i++) solid += disk_in_box(w->b[i].x, w->b[i].y, w->b[i].r, win);
    const double area = (win[2] - win[0]) * (win[3] - win[1]);
    return solid > 0 ? (area - solid) / solid : INFINITY;
}

/* The void ratio of the block that stands behind the cut (the grains left of [bed] remove's
 * x, or all), inside two largest diameters from its side, floor and top (the crest level y),
 * and of the wedge, the ramp probe's x range at the same depths (scene_bed_compact.h). */
void scene_bed_cut_void_ratio(const scene *env, const dem_world *w, double top, double *e_block,
                              double *e_wedge, double *e_back) {
    *e_block = *e_wedge = *e_back = NAN;
    const double d = 2.0 * env->bed.radius_max;
    const double face = isfinite(env->bed.remove[0]) ? env->bed.remove[0] : INFINITY;
    double x0 = INFINITY, floor_y = INFINITY;
    for (int i = 0; i < w->n; i++)
        if (w->b[i].x < face) {
            x0 = fmin(x0, w->b[i].x - w->b[i].r);
            floor_y = fmin(floor_y, w->b[i].y - w->b[i].r);
        }
    if (!isfinite(face) || !isfinite(x0) || !isfinite(top)) return;
    const double win[4] = {x0 + 2 * d, floor_y + 2 * d, face - 2 * d, top - 2 * d};
    if (win[2] > win[0] && win[3] > win[1]) *e_block = scene_bed_void_ratio(w, win);
    int k = -1;
    for (int j = 0; j < env->n_probes; j++)
        if (!strcmp(env->probes[j].name, env->ramp.probe)) k = j;
    if (k < 0) return;
    const double ww[4] = {env->probes[k].range[0], win[1], fmin(env->probes[k].range[1], face - d),
                          win[3]};
    if (ww[2] > ww[0] && ww[3] > ww[1]) *e_wedge = scene_bed_void_ratio(w, ww);
    const double wb[4] = {win[0], win[1], fmin(env->probes[k].range[0], win[2]), win[3]};
    if (wb[2] > wb[0] && wb[3] > wb[1]) *e_back = scene_bed_void_ratio(w, wb);
}

int scene_bed_interior(const scene *s, const dem_world *w, double win[4]) {
    const scene_bed *b = &s->bed;
    if (!isnan(b->void_window[0])) {
        memcpy(win, b->void_window, 4 * sizeof win[0]);
        return 0;
    }
    const double d = 2.0 * b->radius_max;
    double x0 = INFINITY, x1 = -INFINITY, floor_y = INFINITY;
    for (int i = 0; i < w->n; i++) {
        x0 = fmin(x0, w->b[i].x - w->b[i].r);
        x1 = fmax(x1, w->b[i].x + w->b[i].r);
        floor_y = fmin(floor_y, w->b[i].y - w->b[i].r);
    }
    /* the surface: the mean of the highest grain top in bins of width 2 d */
    const int nb = (int)fmin(4096, fmax(1, floor((x1 - x0) / (2 * d))));
    double *top = malloc((size_t)nb * sizeof *top);
    if (!top) return -1;
    for (int k = 0; k < nb; k++) top[k] = -INFINITY;
    for (int i = 0; i < w->n; i++) {
        int k = (int)((w->b[i].x - x0) / (x1 - x0) * nb);
        k = k < 0 ? 0 : (k >= nb ? nb - 1 : k);
        top[k] = fmax(top[k], w->b[i].y + w->b[i].r);
    }
    double sum = 0;
    int m = 0;
    for (int k = 0; k < nb; k++)
        if (isfinite(top[k])) sum += top[k], m++;
    free(top);
    const double ext[2] = {x1 - x0, sum / m - floor_y};
    /* three diameters from each side, less in a small box (a shear box's sample is five
     * diameters tall), down to one, leaving an interior at least one diameter across */
    double mg[2];
    for (int a = 0; a < 2; a++) {
        mg[a] = fmin(3 * d, 0.5 * (ext[a] - 2 * d));
        if (mg[a] < d) return -1;
    }
    win[0] = x0 + mg[0];
    win[2] = x1 - mg[0];
    win[1] = floor_y + mg[1];
    win[3] = sum / m - mg[1];
    return 0;
}

/* Friction (grains, walls, rolling cap) at f times the material's. */
static void set_friction(dem_world *w, const dem_material *m0, const double *wall_mu, double f) {
    w->mat.mu = m0->mu * f;
    w->mat.zeta_r = m0->zeta_r * f;
    for (int k = 0; k < w->n_walls; k++) w->walls[k].mu = wall_mu[k] * f;
    dem_world_prepare(w);
}

/* The window to read the void ratio in: fixed, or read again from the world (a lid). */
typedef struct {
    double *win;
    scene_window_fn fn;
    void *user;
} window;

static double read_void_ratio(const dem_world *w, const window *v) {
    if (v->fn) v->fn(w, v->user, v->win);
    return scene_bed_void_ratio(w, v->win);
}

/* Step until at rest (mean kinetic energy per grain below rest_ke, after t_min) or until the
 * window's void ratio reaches e_stop (then 1), or t_cap. *e: the last void ratio read. */
static int run_stage(const scene *s, dem_world *w, const window *v, double rest_ke, double t_min,
                     double t_cap, double e_stop, double *e, char *err, size_t errlen) {
    const double t0 = w->time;
    while (w->time - t0 < t_cap) {
        if (s->stop && *s->stop) return snprintf(err, errlen, "compacting stopped by a signal"), -1;
        if (dem_world_step(w) != DEM_OK)
            return snprintf(err, errlen, "while compacting: %s", w->err), -1;
        if (w->step % 100) continue;
        *e = read_void_ratio(w, v);
        if (*e <= e_stop) return 1;
        if (w->time - t0 >= t_min && dem_world_kinetic_energy(w) / w->n < rest_ke) return 0;
    }
    return 0;
}

int scene_friction_decay(const scene *s, dem_world *w, double win[4], scene_window_fn fn,
                         void *user, double e_stop, double rest_ke, double t_min, double t_cap,
                         double *e, double *f, int *stages, char *err, size_t errlen) {
    const window v = {win, fn, user};
    const dem_material m0 = w->mat;
    double *wall_mu = malloc((size_t)(w->n_walls + 1) * sizeof *wall_mu);
    if (!wall_mu) return snprintf(err, errlen, "out of memory"), -1;
    for (int k = 0; k < w->n_walls; k++) wall_mu[k] = w->walls[k].mu;
    *f = 1.0;
    *stages = 0;
    *e = read_void_ratio(w, &v);
    int r = *e <= e_stop;
    while (!r) {
        *f = *f * MU_STEP < MU_FLOOR ? 0.0 : *f * MU_STEP;
        set_friction(w, &m0, wall_mu, *f);
        ++*stages;
        r = run_stage(s, w, &v, rest_ke, t_min, t_cap, e_stop, e, err, errlen);
        if (r < 0 || *f == 0.0) break; /* a blow-up or a stop; or no friction left to lower */
    }
    set_friction(w, &m0, wall_mu, 1.0); /* restored: the packing freezes */
    free(wall_mu);
    return r;
}

int scene_bed_compact(const scene *s, dem_world *w, double rest_ke, double t_min,
                      scene_bed_compaction *out, char *err, size_t errlen) {
    const double e0 = s->bed.void_ratio, t_cap = s->bed.settle_time;
    memset(out, 0, sizeof *out);
    const long step0 = w->step;
    if (scene_bed_interior(s, w, out->window))
        return snprintf(err, errlen,
                        "%s: [bed] void_ratio: the settled bed is too thin for an interior "
                        "(three grain diameters from its walls, floor and surface); give [bed] "
                        "void_window",
                        s->path),
               -1;
    const double mu0 = w->mat.mu;
    double e = scene_bed_void_ratio(w, out->window), f = 1.0;
    out->e_deposit = e;
    out->mu_final = mu0;
    int rc = 0;
    if (e < e0 - VOID_TOLERANCE) {
        snprintf(err, errlen,
                 "%s: [bed] void_ratio = %.3f is looser than this bed deposits: with the "
                 "material's friction (mu = %.3g) its interior comes to rest at e = %.3f",
                 s->path, e0, mu0, e);
        rc = -1;
    }
    if (rc == 0 && scene_friction_decay(s, w, out->window, NULL, NULL, e0 + VOID_LEAD, rest_ke,
                                        t_min, t_cap, &e, &f, &out->stages, err, errlen) < 0)
        rc = -1;
    if (rc == 0) {
        out->mu_final = mu0 * f;
        const window v = {out->window, NULL, NULL};
        if (run_stage(s, w, &v, rest_ke, t_min, t_cap, -INFINITY, &e, err, errlen) < 0) rc = -1;
        e = scene_bed_void_ratio(w, out->window);
        out->e_final = e;
    }
    out->steps = w->step - step0;
    if (rc) return -1;
    if (fabs(e - e0) > VOID_TOLERANCE)
        return snprintf(err, errlen,
                        "%s: [bed] void_ratio = %.3f was not reached: %s the bed's interior "
                        "came to rest at e = %.3f (tolerance %.2f; deposited at %.3f)",
                        s->path, e0,
                        f == 0.0 ? "denser than these disks pack under gravity: even without "
                                   "friction"
                                 : "after restoring the friction",
                        e, VOID_TOLERANCE, out->e_deposit),
               -1;
    return 0;
}
