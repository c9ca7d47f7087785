/* snap.c - memory for frame snapshots (see snap.h). No graphics here: the core uses it. */
#include "snap.h"

#include <stdlib.h>
#include <string.h>

snap_frame *snap_frame_create(void) { return calloc(1, sizeof(snap_frame)); }

static void panel_free(snap_panel *p) {
    free(p->disks);
    free(p->chains);
    free(p->walls);
}

static void curve_free(snap_curve *c) {
    free(c->axial_strain);
    free(c->q);
    free(c->volumetric_strain);
}

void snap_frame_destroy(snap_frame *f) {
    if (!f) return;
    for (int i = 0; i < SNAP_MAX_PANELS; i++) {
        panel_free(&f->panel[i]);
        curve_free(&f->curve[i]);
        for (int k = 0; k < SNAP_MAX_SERIES; k++) {
            free(f->series[k][i].t);
            free(f->series[k][i].v);
        }
    }
    free(f);
}

/* Grow *buf to hold n elements of size sz; *cap is updated. */
static int grow(void **buf, int *cap, int n, size_t sz) {
    if (n <= *cap) return 0;
    int c = *cap > 0 ? *cap : 64;
    while (c < n) c *= 2;
    void *nb = realloc(*buf, (size_t)c * sz);
    if (!nb) return -1;
    *buf = nb;
    *cap = c;
    return 0;
}

int snap_panel_reserve(snap_panel *p, int n_disks, int n_chains, int n_walls) {
    if (grow((void **)&p->disks, &p->cap_disks, n_disks, sizeof(snap_disk))) return -1;
    if (grow((void **)&p->chains, &p->cap_chains, n_chains, sizeof(snap_chain))) return -1;
    if (grow((void **)&p->walls, &p->cap_walls, n_walls, sizeof(snap_wall))) return -1;
    return 0;
}

int snap_curve_reserve(snap_curve *c, int n) {
    if (n <= c->cap) return 0;
    int cap = c->cap;
    int cap2 = cap;
    if (grow((void **)&c->axial_strain, &cap, n, sizeof(float))) return -1;
    cap = cap2;
    if (grow((void **)&c->q, &cap, n, sizeof(float))) return -1;
    cap = cap2;
    if (grow((void **)&c->volumetric_strain, &cap, n, sizeof(float))) return -1;
    c->cap = cap;
    return 0;
}

int snap_series_reserve(snap_series *s, int n) {
    if (n <= s->cap) return 0;
    int cap = s->cap;
    if (grow((void **)&s->t, &cap, n, sizeof(float))) return -1;
    cap = s->cap;
    if (grow((void **)&s->v, &cap, n, sizeof(float))) return -1;
    s->cap = cap;
    return 0;
}

int snap_series_copy(snap_series *d, const snap_series *s) {
    if (snap_series_reserve(d, s->n)) return -1;
    d->n = s->n;
    if (s->n) {
        memcpy(d->t, s->t, (size_t)s->n * sizeof(float));
        memcpy(d->v, s->v, (size_t)s->n * sizeof(float));
    }
    return 0;
}

int snap_panel_copy(snap_panel *d, const snap_panel *s) {
    if (snap_panel_reserve(d, s->n_disks, s->n_chains, s->n_walls)) return -1;
    snap_disk *dd = d->disks;
    snap_chain *dc = d->chains;
    snap_wall *dw = d->walls;
    int cd = d->cap_disks, cc = d->cap_chains, cw = d->cap_walls;
    *d = *s;
    d->disks = dd;
    d->chains = dc;
    d->walls = dw;
    d->cap_disks = cd;
    d->cap_chains = cc;
    d->cap_walls = cw;
    if (s->n_disks) memcpy(d->disks, s->disks, (size_t)s->n_disks * sizeof(snap_disk));
    if (s->n_chains) memcpy(d->chains, s->chains, (size_t)s->n_chains * sizeof(snap_chain));
    if (s->n_walls) memcpy(d->walls, s->walls, (size_t)s->n_walls * sizeof(snap_wall));
    return 0;
}

int snap_curve_copy(snap_curve *d, const snap_curve *s) {
    if (snap_curve_reserve(d, s->n)) return -1;
    d->n = s->n;
    memcpy(d->label, s->label, sizeof d->label);
    if (s->n) {
        memcpy(d->axial_strain, s->axial_strain, (size_t)s->n * sizeof(float));
        memcpy(d->q, s->q, (size_t)s->n * sizeof(float));
        memcpy(d->volumetric_strain, s->volumetric_strain, (size_t)s->n * sizeof(float));
    }
    return 0;
}

int snap_frame_copy(snap_frame *dst, const snap_frame *src) {
    dst->frame_index = src->frame_index;
    memcpy(dst->title, src->title, sizeof dst->title);
    memcpy(dst->caption, src->caption, sizeof dst->caption);
    dst->n_panels = src->n_panels;
    dst->has_plot = src->has_plot;
    dst->plot_strain_max = src->plot_strain_max;
    dst->n_series = src->n_series;
    dst->plot_time_max = src->plot_time_max;
    memcpy(dst->plot_x_label, src->plot_x_label, sizeof dst->plot_x_label);
    memcpy(dst->series_label, src->series_label, sizeof dst->series_label);
    dst->has_envelope = src->has_envelope;
    memcpy(dst->envelope, src->envelope, sizeof dst->envelope);
    for (int i = 0; i < SNAP_MAX_PANELS; i++) {
        if (snap_panel_copy(&dst->panel[i], &src->panel[i])) return -1;
        if (snap_curve_copy(&dst->curve[i], &src->curve[i])) return -1;
        for (int k = 0; k < SNAP_MAX_SERIES; k++)
            if (snap_series_copy(&dst->series[k][i], &src->series[k][i])) return -1;
    }
    return 0;
}
