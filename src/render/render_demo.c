/* render_demo.c - synthetic frames for the renderer's tests and benchmark (no simulation):
 * a jittered hexagonal packing in a box with platens and lateral walls, force chains along
 * lattice neighbours (stronger along the loading axis, one contact in tension where van der
 * Waals is on), a rotation field concentrated in a diagonal band, and q / volumetric-strain
 * curves shaped like a dense sample's. Deterministic: a fixed-seed LCG, no libc rand. */
#include "render_demo.h"

#include <math.h>
#include <stdio.h>
#include <string.h>

typedef struct {
    unsigned long long s;
} lcg;

static double urand(lcg *g) {
    g->s = g->s * 6364136223846793005ULL + 1442695040888963407ULL;
    return (double)(g->s >> 11) * (1.0 / 9007199254740992.0);
}

static int fill_biaxial(snap_panel *p, int n_disks, int moon, double progress, lcg *g) {
    /* Lattice: nx columns, ny rows, sample about half as wide as tall. */
    int nx = (int)ceil(sqrt(n_disks / 2.3)), ny = (n_disks + nx - 1) / nx;
    if (nx < 2) nx = 2;
    if (ny < 2) ny = 2;
    double r0 = 0.5e-3; /* 1 mm grains */
    double dx = 2.0 * r0, dy = sqrt(3.0) * r0;
    double w = nx * dx + r0, h = ny * dy + r0;
    double ea = 0.1 * progress;
    double hh = h * (1 - 0.5 * ea); /* shortened by the loading, widened a little */
    int n = 0, nc = 0;
    if (snap_panel_reserve(p, nx * ny, 3 * nx * ny, 4)) return -1;
    for (int j = 0; j < ny; j++)
        for (int i = 0; i < nx && n < n_disks; i++) {
            snap_disk *d = &p->disks[n++];
            double x = r0 + i * dx + (j & 1 ? r0 : 0) + (urand(g) - 0.5) * 0.1 * r0;
            double y = r0 + j * dy * (hh / h) + (urand(g) - 0.5) * 0.1 * r0;
            d->x = (float)x;
            d->y = (float)y;
            d->r = (float)(r0 * (0.82 + 0.16 * urand(g)));
            /* A shear band along the diagonal from bottom left to top right. */
            double u = (x / w - y / hh) * 2.5;
            double band = exp(-u * u * 8.0);
            d->theta = (float)((moon ? 0.75 : 0.55) * progress * (band * 1.1 - 0.15) +
                               0.05 * (urand(g) - 0.5));
            if ((i + j) % 3 == 0) d->theta = -d->theta;
            d->dtheta = (float)(0.03 * band * (progress > 0 ? 1 : 0) * (0.6 + 0.4 * urand(g)));
        }
    p->n_disks = n;
    for (int k = 0; k < n; k++) {
        int i = k % nx, j = k / nx;
        int nb[2] = {i + 1 < nx ? k + 1 : -1, -1};
        int ui = (j & 1) ? i + 1 : i - 1; /* the other upper neighbour lies left or right */
        if (j + 1 < ny) nb[1] = k + nx;
        if (urand(g) < 0.35 && j + 1 < ny && ui >= 0 && ui < nx) nb[1] = (j + 1) * nx + ui;
        for (int q = 0; q < 2; q++) {
            int o = nb[q];
            if (o < 0 || o >= n) continue;
            snap_chain *c = &p->chains[nc++];
            const snap_disk *a = &p->disks[k], *b = &p->disks[o];
            c->x1 = a->x, c->y1 = a->y, c->x2 = b->x, c->y2 = b->y;
            double vert = fabs(b->y - a->y) / (sqrt((b->x - a->x) * (b->x - a->x) +
                                                    (b->y - a->y) * (b->y - a->y)) + 1e-12);
            double e = -log(1.0 - 0.999 * urand(g)); /* exponential tail of contact forces */
            c->fn = (float)(e * (0.4 + 1.6 * vert) * 10.0);
        }
    }
    if (moon && nc > 4) {
        p->chains[nc / 2].fn = -4.0f; /* held in tension by van der Waals */
        p->chains[nc / 3].fn = -2.5f;
    }
    p->n_chains = nc;
    double sum = 0;
    int npos = 0;
    for (int k = 0; k < nc; k++)
        if (p->chains[k].fn > 0) sum += p->chains[k].fn, npos++;
    p->mean_fn = npos ? sum / npos : 1;
    double top = hh + r0 * 0.2, right = w + r0 * 0.2;
    snap_wall walls[4] = {{0, 0, (float)right, 0},
                          {0, (float)top, (float)right, (float)top},
                          {0, 0, 0, (float)top},
                          {(float)right, 0, (float)right, (float)top}};
    memcpy(p->walls, walls, sizeof walls);
    p->n_walls = 4;
    double mgn = 0.04 * h;
    p->view_xmin = -mgn, p->view_ymin = -mgn, p->view_xmax = w + mgn, p->view_ymax = h + mgn;
    snprintf(p->env_name, sizeof p->env_name, "%s", moon ? "Moon" : "Earth");
    p->gravity = moon ? 1.62 : 9.81;
    p->vdw_on = moon;
    p->sigma3 = 100e3;
    p->axial_strain = ea;
    p->phi_mobilized_deg = (moon ? 41.0 : 33.0) * (1 - exp(-ea / 0.012));
    p->time = 0.8 * progress;
    p->step = (long)(progress * 400000);
    return 0;
}

static int fill_curve(snap_curve *c, int moon, double progress, const char *label) {
    int n = (int)(120 * progress) + 1;
    if (snap_curve_reserve(c, n)) return -1;
    for (int k = 0; k < n; k++) {
        double ea = 0.1 * progress * k / (n > 1 ? n - 1 : 1);
        double peak = moon ? 320e3 : 190e3, res = moon ? 210e3 : 150e3;
        double rise = 1 - exp(-ea / 0.008);
        double soft = exp(-ea / 0.03);
        c->axial_strain[k] = (float)ea;
        c->q[k] = (float)(rise * (res + (peak - res) * soft * (1 - exp(-ea / 0.004))));
        double dil = moon ? 0.55 : 0.35; /* dilatancy: volumetric strain turns negative */
        c->volumetric_strain[k] = (float)(0.25 * ea - dil * (ea - 0.004 * (1 - exp(-ea / 0.004))));
    }
    c->n = n;
    snprintf(c->label, sizeof c->label, "%s", label);
    return 0;
}

static int fill_free(snap_panel *p) {
    /* A disk rolling down a 20-degree slope and two grains about to collide. */
    if (snap_panel_reserve(p, 8, 4, 3)) return -1;
    double a = 20.0 * M_PI / 180.0;
    snap_wall slope = {0, (float)(0.35 * tan(a)), 0.35f, 0};
    p->walls[0] = slope;
    p->walls[1] = (snap_wall){0.35f, 0, 0.6f, 0};
    p->n_walls = 2;
    double r = 0.02, s = 0.12;
    /* On the slope: s metres down from its top, lifted by r along the slope's normal. */
    double top_y = 0.35 * tan(a);
    double cx = s * cos(a) + r * sin(a), cy = top_y - s * sin(a) + r * cos(a);
    p->disks[0] = (snap_disk){(float)cx, (float)cy, (float)r, -2.1f, -0.2f};
    p->disks[1] = (snap_disk){0.44f, 0.05f, 0.025f, 0.3f, 0.05f};
    p->disks[2] = (snap_disk){0.4885f, 0.058f, 0.025f, -0.4f, -0.05f};
    p->n_disks = 3;
    p->chains[0] = (snap_chain){p->disks[0].x, p->disks[0].y, p->disks[0].x - (float)(r * sin(a)),
                                p->disks[0].y - (float)(r * cos(a)), 2.0f};
    p->chains[1] = (snap_chain){0.44f, 0.05f, 0.4885f, 0.058f, -0.5f};
    p->n_chains = 2;
    p->mean_fn = 2.0;
    p->view_xmin = p->view_xmax = 0; /* let the renderer fit the extent */
    p->periodic = 0;
    p->sigma3 = 0;
    p->axial_strain = 0;
    p->phi_mobilized_deg = 0;
    snprintf(p->env_name, sizeof p->env_name, "Moon");
    p->gravity = 1.62;
    p->vdw_on = 1;
    p->time = 0.4125;
    p->step = 82500;
    return 0;
}

int render_demo_frame(snap_frame *f, render_demo_kind kind, int n_disks, double progress) {
    lcg g = {12345};
    f->frame_index = (long)(progress * 300);
    f->has_plot = 0;
    f->plot_strain_max = 0.1;
    for (int i = 0; i < SNAP_MAX_PANELS; i++) {
        f->panel[i].n_disks = f->panel[i].n_chains = f->panel[i].n_walls = 0;
        f->curve[i].n = 0;
        f->panel[i].periodic = 0;
    }
    if (kind == RENDER_DEMO_FREE) {
        snprintf(f->title, sizeof f->title, "A disk on a slope and two grains colliding");
        f->n_panels = 1;
        return fill_free(&f->panel[0]);
    }
    int two = kind == RENDER_DEMO_SIDE_BY_SIDE;
    f->n_panels = two ? 2 : 1;
    f->has_plot = 1;
    snprintf(f->title, sizeof f->title, "%s",
             two ? "Biaxial test: Earth and Moon side by side, \xcf\x83_{3} = 100 kPa"
                 : "Biaxial test, \xcf\x83_{3} = 100 kPa");
    int per = two ? n_disks / 2 : n_disks;
    for (int i = 0; i < f->n_panels; i++) {
        int moon = two ? i == 1 : 0;
        if (fill_biaxial(&f->panel[i], per, moon, progress, &g)) return -1;
        if (fill_curve(&f->curve[i], moon, progress, moon ? "Moon" : "Earth")) return -1;
    }
    return 0;
}
