/* app_strength_frames.c - the gallery card of `regolith strength --frames`: one shear test per
 * environment (the one at the highest normal stress) drawn side by side as it shears, by the
 * same frame pipeline as regolith run (app_frames.h), then its poster and movie (app_movie.h).
 *
 * The environments' tests run one after the other, each observed by the shear box; a frame is
 * drawn once every panel has reached its mark (the first panel's captures wait in the queue).
 * The marks are the upper half's displacement, not time: the two environments shear at
 * different speeds (the speed follows from the inertial number at their stresses), so a mark
 * in displacement shows both boxes at the same stage.
 *
 * The plot panel is the frames' probe plot (app_frames_set_probes): each panel's test records
 * its rows into a set of given probes (probe.h), the displacement of the upper half as the x
 * axis, the shear stress across the plane and the lid's rise against it, so each curve grows
 * with its box and ends where the box is drawn. */
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "app_frames.h"
#include "app_movie.h"
#include "app_strength.h"

/* Rows of the test per frame: the box records about 300 rows over its shear, so some 150
 * frames, five seconds of movie at 30 fps. */
#define ROWS_PER_FRAME 2
/* Then the envelopes, known once every test has run, held on the last frame this long (s):
 * time to read c and phi. */
#define CLOSING_SECONDS 2

/* The plot's probes, in order: the x axis first (probe.h names are at most 31 bytes). */
enum { P_DISPLACEMENT, P_TAU, P_RISE, N_PROBES };
static const char *const probe_names[N_PROBES] = {"displacement of the upper half",
                                                  "shear stress \u03c4",
                                                  "rise of the lid"};
static const char *const probe_units[N_PROBES] = {"m", "Pa", "m"};

struct app_strength_card {
    app_frames *f;
    scene *envs; /* each panel's environment, for its label */
    probe_set *probes[SNAP_MAX_PANELS]; /* each panel's test's rows, for the plot */
    double lid0[SNAP_MAX_PANELS];       /* the lid's height at the test's first row */
    int n, panel;
    double interval; /* displacement between frames (m), from the first test's first row */
    int view_set;
    char dir[1024];
};

app_strength_card *app_strength_card_create(const scene *s, const char *const *envs, int n,
                                            const char *dir, char *err, size_t errlen) {
    if (!app_frames_wanted(s)) {
        snprintf(err, errlen, "%s has no [render] section: --frames draws what it asks for",
                 s->path);
        return NULL;
    }
    app_strength_card *c = calloc(1, sizeof *c);
    if (c) c->envs = calloc((size_t)n, sizeof *c->envs);
    if (!c || !c->envs) {
        if (c) free(c);
        snprintf(err, errlen, "out of memory");
        return NULL;
    }
    for (int k = 0; k < n; k++) {
        if (envs[k] && *envs[k])
            scene_with_preset(s, envs[k], &c->envs[k]);
        else
            c->envs[k] = *s;
    }
    c->n = n;
    snprintf(c->dir, sizeof c->dir, "%s", dir);
    c->f = app_frames_create(NULL, s, dir, n, err, errlen);
    for (int k = 0; c->f && k < n && k < SNAP_MAX_PANELS; k++)
        if (!(c->probes[k] =
                  probe_set_create_given(N_PROBES, probe_names, probe_units, err, errlen))) {
            app_frames_finish(c->f, 0, 1, err + strlen(err), errlen - strlen(err));
            c->f = NULL;
        }
    if (!c->f) {
        for (int k = 0; k < SNAP_MAX_PANELS; k++) probe_set_destroy(c->probes[k]);
        free(c->envs);
        free(c);
        return NULL;
    }
    app_frames_set_probes(c->f, (const probe_set *const *)c->probes,
                          n < SNAP_MAX_PANELS ? n : SNAP_MAX_PANELS);
    if (app_frames_keep_last(c->f)) {
        snprintf(err, errlen, "out of memory");
        app_strength_card_finish(c, NULL, 0, 0, 0, 1, err + strlen(err), 0);
        return NULL;
    }
    return c;
}

static int observe(void *user, const dem_world *w, const shear_box_row *row) {
    app_strength_card *c = user;
    if (c->panel >= SNAP_MAX_PANELS) return 0;
    if (probe_set_rows(c->probes[c->panel]) == 0) c->lid0[c->panel] = row->lid_y;
    /* recorded on the panel's clock, the displacement, before the capture: the frame drawn at
     * this row has its curves up to this row */
    const double rec[N_PROBES] = {row->displacement, row->tau, row->lid_y - c->lid0[c->panel]};
    if (app_frames_record_probes(c->f, c->probes[c->panel], row->displacement, rec)) return -1;
    if (!c->view_set) {
        /* the box now, with room for the upper half's travel (10 % of L) to the right */
        const dem_world *ws[1] = {w};
        double v[4];
        app_frames_view_of(ws, 1, v);
        v[2] += 0.15 * (v[2] - v[0]);
        app_frames_set_view(c->f, v);
        c->interval = ROWS_PER_FRAME * row->displacement;
        /* the x axis over the whole shear from the first frame, so it does not move */
        app_frames_set_plot_x(c->f, probe_names[P_DISPLACEMENT], row->travel);
        c->view_set = 1;
    }
    return app_frames_progress_panel(c->f, c->panel, &c->envs[c->panel], w, row->displacement,
                                     c->interval);
}

void app_strength_card_watch(app_strength_card *c, int panel, strength_options *so) {
    c->panel = panel;
    so->observe = observe;
    so->observe_user = c;
}

/* A standard error as the caption prints it: whole units from 1 up, else one significant digit
 * (three points leave one degree of freedom, and an error of 0.04 deg is not 0). */
static void fmt_se(char *buf, size_t n, double se) {
    snprintf(buf, n, se >= 1 ? "%.0f" : "%.1g", se);
}

/* Each environment's envelope for the closing frames: its points (sigma_n, peak tau) and its
 * fit, in kPa, c and phi in the legend (short: it sits inside the chart), and with their
 * standard errors in the caption (c in Pa there: the Moon's error is a pascal or less). */
static int envelopes(const strength_result *r, int n, snap_envelope *env, char *caption,
                     size_t len) {
    const int m = n < SNAP_MAX_PANELS ? n : SNAP_MAX_PANELS;
    size_t at = (size_t)snprintf(caption, len, "measured, \u03c4 = c + \u03c3 tan \u03c6:");
    for (int k = 0; k < m; k++) {
        snap_envelope *e = &env[k];
        memset(e, 0, sizeof *e);
        e->n = r[k].n < SNAP_MAX_POINTS ? r[k].n : SNAP_MAX_POINTS;
        for (int i = 0; i < e->n; i++) {
            e->sigma[i] = (float)(r[k].p[i].sigma_n / 1e3);
            e->tau[i] = (float)(r[k].p[i].tau_peak / 1e3);
        }
        e->c = (float)(r[k].cohesion / 1e3);
        e->phi_deg = (float)r[k].friction_angle;
        const char *name = app_frames_env_name(r[k].env);
        snprintf(e->label, sizeof e->label, "%s: c = %.2f kPa, \u03c6 = %.0f\u00b0", name,
                 r[k].cohesion / 1e3, r[k].friction_angle);
        char cse[16], pse[16];
        fmt_se(cse, sizeof cse, r[k].cohesion_se);
        fmt_se(pse, sizeof pse, r[k].friction_angle_se);
        if (at < len)
            at += (size_t)snprintf(caption + at, len - at,
                                   "%s %s c = %.0f \u00b1 %s Pa, \u03c6 = %.1f \u00b1 %s\u00b0",
                                   k ? ";" : "", name, r[k].cohesion, cse, r[k].friction_angle,
                                   pse);
    }
    return m;
}

int app_strength_card_finish(app_strength_card *c, const strength_result *r, int n, int ok,
                             int movie, int quiet, char *err, size_t errlen) {
    app_frames_info fi;
    app_frames_get_info(c->f, &fi);
    if (ok && r && n > 0) {
        snap_envelope env[SNAP_MAX_PANELS];
        char caption[192];
        const int m = envelopes(r, n, env, caption, sizeof caption);
        if (app_frames_close_with_envelope(c->f, env, m, caption, CLOSING_SECONDS * fi.fps))
            ok = 0;
        app_frames_get_info(c->f, &fi);
    }
    int rc = app_frames_finish(c->f, ok, quiet, err, errlen);
    char stage[1100];
    app_frames_stage_dir(c->dir, stage, sizeof stage);
    if (ok && rc == 0 && fi.frames > 0) {
        rc = app_poster_write(stage, c->dir, fi.frames - 1, err, errlen);
        if (rc == 0 && (movie || fi.movie)) {
            const int m = app_movie_write(stage, c->dir, fi.fps, err, errlen);
            if (m > 0) fprintf(stderr, "regolith: %s\n", err); /* no ffmpeg: no clip */
            rc = m < 0 ? -1 : 0;
        }
    }
    if (rc == 0) rc = app_frames_commit(c->dir, ok, err, errlen);
    else {
        char e2[512];
        app_frames_commit(c->dir, 0, e2, sizeof e2);
    }
    if (rc == 0 && ok && !quiet)
        printf("  frames: %s/frame_*.png (%ld), poster.png%s\n", c->dir, fi.frames,
               movie || fi.movie ? ", movie.mp4" : "");
    for (int k = 0; k < SNAP_MAX_PANELS; k++) probe_set_destroy(c->probes[k]);
    free(c->envs);
    free(c);
    return rc;
}
