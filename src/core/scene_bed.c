/* scene_bed.c - generated beds (see scene_bed.h).
 *
 * Placement: a hexagonal lattice of pitch a = 2 r_max (1 + gap) covers the region; each site
 * that holds a disk of radius a / 2 inside the region takes one grain, bottom row first, its
 * centre jittered at random within a / 2 - r of the site. Two grains then never overlap (each
 * stays within a / 2 of its site, and sites are a apart), whatever the radii, and the bed is
 * filled from the floor up, so `count` grains make the lowest rows. The loose lattice holds an
 * area fraction of about pi <r>^2 / (a^2 sqrt(3) / 2), 0.4 to 0.5 for the usual radii; the
 * deposition then compacts it to a random packing under gravity.
 */
#include "scene_bed.h"

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>

#include "dem_rng.h"
#include "dem_world_impl.h"
#include "scene_build.h"

/* Room between neighbouring grains on the lattice, a fraction of the largest diameter. */
static const double LATTICE_GAP = 0.03;

/* --- the region ------------------------------------------------------------------------- */

static int in_polygon(const scene_points *pg, double x, double y) {
    int in = 0;
    for (int i = 0, j = pg->n - 1; i < pg->n; j = i++) {
        double xi = pg->xy[2 * i], yi = pg->xy[2 * i + 1], xj = pg->xy[2 * j],
               yj = pg->xy[2 * j + 1];
        if ((yi > y) != (yj > y) && x < (xj - xi) * (y - yi) / (yj - yi) + xi) in = !in;
    }
    return in;
}

static double seg_distance(double px, double py, double ax, double ay, double bx, double by) {
    double dx = bx - ax, dy = by - ay;
    double l2 = dx * dx + dy * dy;
    double t = l2 > 0 ? ((px - ax) * dx + (py - ay) * dy) / l2 : 0.0;
    t = t < 0 ? 0 : (t > 1 ? 1 : t);
    return hypot(px - (ax + t * dx), py - (ay + t * dy));
}

/* Does a disk of radius h at (x, y) lie inside the bed's region? */
static int site_fits(const scene_bed *b, double x, double y, double h) {
    if (b->polygon.n == 0)
        return x - h >= b->region[0] && x + h <= b->region[2] && y - h >= b->region[1] &&
               y + h <= b->region[3];
    if (!in_polygon(&b->polygon, x, y)) return 0;
    for (int i = 0, j = b->polygon.n - 1; i < b->polygon.n; j = i++)
        if (seg_distance(x, y, b->polygon.xy[2 * i], b->polygon.xy[2 * i + 1], b->polygon.xy[2 * j],
                         b->polygon.xy[2 * j + 1]) < h)
            return 0;
    return 1;
}

/* Bounding box and area (shoelace formula) of the region. */
static void region_box(const scene_bed *b, double box[4], double *area) {
    if (b->polygon.n == 0) {
        memcpy(box, b->region, 4 * sizeof box[0]);
        *area = (box[2] - box[0]) * (box[3] - box[1]);
        return;
    }
    box[0] = box[1] = INFINITY;
    box[2] = box[3] = -INFINITY;
    double a2 = 0;
    for (int i = 0, j = b->polygon.n - 1; i < b->polygon.n; j = i++) {
        double xi = b->polygon.xy[2 * i], yi = b->polygon.xy[2 * i + 1];
        box[0] = fmin(box[0], xi);
        box[1] = fmin(box[1], yi);
        box[2] = fmax(box[2], xi);
        box[3] = fmax(box[3], yi);
        a2 += b->polygon.xy[2 * j] * yi - xi * b->polygon.xy[2 * j + 1];
    }
    *area = 0.5 * fabs(a2);
}

/* --- the radii -------------------------------------------------------------------------- */

/* Uniform in [r_min, r_max] (the biaxial sample's law), or lognormal: ln r normal with mean
 * ln(median) and deviation sigma, truncated to [r_min, r_max] by drawing again (clamping
 * would heap grains on the bounds). The normal deviate is Box-Muller's. */
static double draw_radius(const scene_bed *b, dem_rng *rng) {
    if (b->distribution == SCENE_BED_UNIFORM)
        return b->radius_min + (b->radius_max - b->radius_min) * dem_rng_uniform(rng);
    for (int k = 0; k < 1000; k++) {
        double u1 = dem_rng_uniform(rng), u2 = dem_rng_uniform(rng);
        double z = sqrt(-2.0 * log(1.0 - u1)) * cos(2.0 * M_PI * u2);
        double r = b->radius_median * exp(b->radius_sigma * z);
        if (r >= b->radius_min && r <= b->radius_max) return r;
    }
    return b->radius_median; /* [min, max] holds almost none of the law: validate allows it */
}

static int reserve(scene_particles *p, int cap) {
    double **arr[6] = {&p->x, &p->y, &p->r, &p->vx, &p->vy, &p->omega};
    for (int a = 0; a < 6; a++) {
        double *nb = realloc(*arr[a], (size_t)cap * sizeof(double));
        if (!nb) return -1;
        *arr[a] = nb;
    }
    return 0;
}

int scene_bed_generate(const scene *s, scene_particles *p, char *err, size_t errlen) {
    const scene_bed *b = &s->bed;
    memset(p, 0, sizeof *p);
    double box[4], area;
    region_box(b, box, &area);
    const double a = 2.0 * b->radius_max * (1.0 + LATTICE_GAP), h = 0.5 * a,
                 dy = a * sqrt(3.0) / 2.0;
    const double rows_d = floor((box[3] - box[1] - a) / dy) + 1,
                 cols_d = floor((box[2] - box[0]) / a) + 1;
    if (!(rows_d >= 1 && cols_d >= 1) || rows_d * cols_d > 5e7)
        return snprintf(err, errlen,
                        "%s: [bed] the region holds no grain of radius_max = %g m (or is "
                        "too large for it)",
                        s->path, b->radius_max),
               -1;
    const long rows = (long)rows_d, cols = (long)cols_d;
    const double target = b->fill > 0 ? b->fill * area : 0.0;
    dem_rng rng;
    dem_rng_seed(&rng, (uint64_t)s->seed * 0x9e3779b97f4a7c15ULL + 0x62656421ULL);
    int cap = 0;
    double covered = 0.0;
    int done = 0;
    for (long r = 0; r < rows && !done; r++) {
        const double y = box[1] + h + r * dy, x0 = box[0] + h + (r % 2 ? h : 0.0);
        for (long c = 0; c < cols && !done; c++) {
            const double x = x0 + c * a;
            if (!site_fits(b, x, y, h)) continue;
            if (p->n == cap) {
                cap = cap ? 2 * cap : 256;
                if (reserve(p, cap)) {
                    scene_particles_free(p);
                    return snprintf(err, errlen, "out of memory for the bed's grains"), -1;
                }
            }
            const double rad = draw_radius(b, &rng);
            const double jr = (h - rad) * sqrt(dem_rng_uniform(&rng)),
                         ja = 2.0 * M_PI * dem_rng_uniform(&rng);
            p->x[p->n] = x + jr * cos(ja);
            p->y[p->n] = y + jr * sin(ja);
            p->r[p->n] = rad;
            p->vx[p->n] = p->vy[p->n] = p->omega[p->n] = 0.0;
            p->n++;
            covered += M_PI * rad * rad;
            done = b->count > 0 ? p->n >= b->count : covered >= target;
        }
    }
    if (!done) {
        int n = p->n;
        scene_particles_free(p);
        return snprintf(err, errlen,
                        "%s: [bed] the region holds %d grains on the loose lattice (area fraction "
                        "%.2f), fewer than %s asks for: make the region taller (the deposition "
                        "compacts it)",
                        s->path, n, covered / area, b->count > 0 ? "count" : "fill"),
               -1;
    }
    return 0;
}

/* --- deposition ------------------------------------------------------------------------- */

static double now_s(void) {
    struct timespec t;
    clock_gettime(CLOCK_MONOTONIC, &t);
    return t.tv_sec + 1e-9 * t.tv_nsec;
}

int scene_bed_settle(const scene *s, int unsafe, scene_particles *p, scene_bed_info *info,
                     char *err, size_t errlen) {
    const double t0 = now_s();
    const double g = hypot(s->gravity[0], s->gravity[1]);
    if (!(g > 0))
        return snprintf(err, errlen,
                        "%s: [bed] is deposited under gravity, but [environment] gravity is 0 0",
                        s->path),
               -1;
    /* The settling world: the scene's material and environment, its walls and bodies standing
     * still (a body is an obstacle until the scene starts: a footing would otherwise press, a
     * projectile strike, the bed while it forms), the walls closed, and Cundall's local
     * damping raised to settle_damping. Local damping
     * scales down the accelerations that work on a grain, never a resting force, so the
     * packing it comes to rest in is a static equilibrium of the same contact laws; it only
     * spends the energy of the fall sooner. */
    scene *ss = malloc(sizeof *ss);
    if (!ss) return snprintf(err, errlen, "out of memory"), -1;
    *ss = *s;
    ss->local_damping = s->bed.settle_damping;
    for (int k = 0; k < ss->n_walls; k++) ss->walls[k].velocity[0] = ss->walls[k].velocity[1] = 0.0;
    for (int k = 0; k < ss->n_bodies; k++) ss->bodies[k].start = INFINITY;
    dem_timestep_info ti;
    dem_world *w = scene_free_world(ss, p, unsafe, &ti, err, errlen);
    free(ss);
    if (!w) return -1;
    double rm = 0;
    for (int i = 0; i < p->n; i++) rm += p->r[i];
    rm /= p->n;
    const double m_mean = s->density * M_PI * rm * rm;
    const double thr = s->bed.rest * m_mean * g * rm;
    /* Every grain starts at rest, so the test waits until a grain could have fallen through
     * one lattice gap: sqrt(2 a / g) with a = 2 r_max. */
    const double t_start = sqrt(2.0 * 2.0 * s->bed.radius_max / g);
    int rc = 0, rest = 0;
    double ke = 0;
    while (w->time < s->bed.settle_time) {
        if (s->stop && *s->stop) {
            snprintf(err, errlen, "%s: [bed] settling stopped by a signal", s->path);
            rc = -1;
            break;
        }
        if (dem_world_step(w) != DEM_OK) {
            snprintf(err, errlen, "%s: [bed] while settling: %s", s->path, w->err);
            rc = -1;
            break;
        }
        if (w->step % 50 == 0 && w->time >= t_start) {
            ke = dem_world_kinetic_energy(w) / w->n;
            if (ke < thr) {
                rest = 1;
                break;
            }
        }
    }
    if (rc == 0 && s->bed.void_ratio > 0) {
        scene_bed_compaction *cp = info ? &info->compaction : &(scene_bed_compaction){0};
        rc = scene_bed_compact(s, w, thr, 10.0 * t_start, cp, err, errlen);
        if (info) info->has_void = 1;
        rest = 1;
    } else if (rc == 0 && info && scene_bed_interior(s, w, info->compaction.window) == 0) {
        info->has_void = 1;
        info->compaction.e_deposit = info->compaction.e_final =
            scene_bed_void_ratio(w, info->compaction.window);
        info->compaction.mu_final = s->mu;
    }
    if (rc == 0) {
        dem_world_index_ids(w);
        for (int id = 0; id < p->n; id++) {
            const dem_body *bd = &w->b[w->slot_of_id[id]];
            p->x[id] = bd->x;
            p->y[id] = bd->y;
            p->vx[id] = p->vy[id] = p->omega[id] = 0.0;
        }
        if (!rest) ke = dem_world_kinetic_energy(w) / w->n;
    }
    if (info) {
        info->steps = w->step;
        info->sim_time = w->time;
        info->ke_per_grain = ke;
        info->ke_threshold = thr;
        info->at_rest = rest;
        info->wall_seconds = now_s() - t0;
    }
    dem_world_destroy(w);
    return rc;
}

int scene_bed_cut(const scene *s, scene_particles *p) {
    const double *c = s->bed.remove;
    if (isnan(c[0])) return 0;
    int k = 0;
    for (int i = 0; i < p->n; i++) {
        if (p->x[i] >= c[0] && p->x[i] <= c[2] && p->y[i] >= c[1] && p->y[i] <= c[3]) continue;
        p->x[k] = p->x[i];
        p->y[k] = p->y[i];
        p->r[k] = p->r[i];
        p->vx[k] = p->vx[i];
        p->vy[k] = p->vy[i];
        p->omega[k] = p->omega[i];
        k++;
    }
    int removed = p->n - k;
    p->n = k;
    return removed;
}

int scene_bed_particles(const scene *s, int unsafe, scene_particles *p, scene_bed_info *info,
                        char *err, size_t errlen) {
    scene_bed_info local;
    if (!info) info = &local;
    memset(info, 0, sizeof *info);
    if (scene_bed_generate(s, p, err, errlen)) return -1;
    info->n_generated = p->n;
    if (scene_bed_settle(s, unsafe, p, info, err, errlen)) {
        scene_particles_free(p);
        return -1;
    }
    info->n_removed = scene_bed_cut(s, p);
    if (p->n == 0) {
        scene_particles_free(p);
        return snprintf(err, errlen, "%s: [bed] remove takes every grain of the bed", s->path), -1;
    }
    return 0;
}

double scene_bed_area_fraction(const scene_particles *p, const double win[4], int nx, int ny) {
    /* grid points inside any disk, over all grid points; a point grid is exact to O(1 / n) */
    long in = 0;
    const double hx = (win[2] - win[0]) / nx, hy = (win[3] - win[1]) / ny;
    for (int iy = 0; iy < ny; iy++)
        for (int ix = 0; ix < nx; ix++) {
            const double x = win[0] + (ix + 0.5) * hx, y = win[1] + (iy + 0.5) * hy;
            for (int i = 0; i < p->n; i++) {
                const double dx = x - p->x[i], dy = y - p->y[i];
                if (dx * dx + dy * dy <= p->r[i] * p->r[i]) {
                    in++;
                    break;
                }
            }
        }
    return (double)in / ((double)nx * ny);
}
