/* app_frames.c - frames while a scene runs (see app_frames.h).
 *
 * Biaxial scenes: each test (one panel, at most two side by side) runs on its own thread.
 * When a test passes the next axial-strain mark it copies what the frame shows of it (disks,
 * force chains, walls, its curve so far, its labels) into its own queue; when every panel has
 * passed a mark, the frame is assembled from the queues and handed to the renderer's pipeline,
 * which draws and encodes it on its own threads while the simulations go on. A faster test
 * therefore never waits for a slower one; it only queues its snapshots.
 * Free scenes: one panel, a frame every time_interval of simulated time.
 * The view of each panel is fixed at its first frame (the consolidated sample with room for
 * it to bulge) and the same size in both panels, so every frame has the same scale.
 */
#include "app_frames.h"

#include <dirent.h>
#include <errno.h>
#include <math.h>
#include <pthread.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <unistd.h>

#include "dem_body.h"
#include "dem_diag.h"
#include "io_atomic.h"
#include "render.h"

typedef struct {
    snap_panel p;           /* own memory */
    snap_curve c;
    long mark;
    double clock;           /* the panel's clock at the capture (clock_panel) */
} queued;

typedef struct {
    queued *q;
    int n, cap, head;       /* FIFO of captured marks */
    long next_mark;         /* next mark this panel will capture */
    int failed;
    double *theta_ref;      /* by particle id: theta at the last captured frame */
    int n_ref;
    double view_w, view_h;  /* the panel's own extent at its first frame */
} panel_state;

struct app_frames {
    render_pipe *pipe;
    render_config cfg;
    char dir[1100];         /* where frames are written: final_dir/.frames.new.PID */
    char final_dir[1024];
    char title[160];
    int n_panels;
    int biaxial;
    double strain_interval, time_interval, strain_max;
    long next_frame;        /* index of the next frame to submit */
    double next_time;       /* free scenes */
    panel_state ps[SNAP_MAX_PANELS];
    double view[4]; /* free scenes with several panels: xmin ymin xmax ymax of every panel */
    scene env;              /* free scenes: the environment for the labels */
    const probe_set *probes[SNAP_MAX_PANELS]; /* free scenes: drawn in the plot panel */
    int n_probe_sets;
    double plot_x_max;      /* the x axis's end with plot_x, in the probe's unit (0: fitted) */
    int own_clock;          /* panels on their own clocks (progress): each panel's probes end
                             * at its capture's clock */
    snap_frame *last;       /* app_frames_keep_last: a copy of the last frame submitted */
    pthread_mutex_t lock;
    int error;
    char err[512];
};

int app_frames_wanted(const scene *s) { return s->n_render > 0; }

/* [render] view, when given, is the window instead of the scene's extent. */
static int view_given(const app_frames *f) { return f->cfg.view[2] > f->cfg.view[0]; }

app_frames *app_frames_create(const app_options *o, const scene *s, const char *dir, int n_panels,
                              char *err, size_t errlen) {
    (void)o;
    const char *sd =
        getenv("REGOLITH_SHADERS"); /* render_config_defaults would fall back silently */
    if (sd && strlen(sd) >= RENDER_PATH_MAX) {
        snprintf(
            err, errlen,
            "REGOLITH_SHADERS is %zu characters long, more than a shader folder's path may be (%d)",
            strlen(sd), RENDER_PATH_MAX - 1);
        return NULL;
    }
    app_frames *f = calloc(1, sizeof *f);
    if (!f) return snprintf(err, errlen, "out of memory"), NULL;
    render_config_defaults(&f->cfg);
    for (int i = 0; i < s->n_render; i++) {
        char e[512];
        if (render_config_set(&f->cfg, s->render[i].key, s->render[i].value, e, sizeof e)) {
            snprintf(err, errlen, "%s: [render] %s", s->render[i].where, e);
            free(f);
            return NULL;
        }
    }
    /* dir NULL: no files (regolith live sets a sink, app_frames_set_sink) */
    snprintf(f->final_dir, sizeof f->final_dir, "%s", dir ? dir : "");
    if (dir) snprintf(f->dir, sizeof f->dir, "%s/.frames.new.%ld", dir, (long)getpid());
    if (dir && mkdir(f->dir, 0777) != 0 && errno != EEXIST) {
        snprintf(err, errlen, "cannot create %s for the frames: %s", f->dir, strerror(errno));
        free(f);
        return NULL;
    }
    f->n_panels = n_panels < 1 ? 1 : (n_panels > SNAP_MAX_PANELS ? SNAP_MAX_PANELS : n_panels);
    f->biaxial = s->type == SCENE_BIAXIAL;
    f->strain_max = s->max_axial_strain;
    f->strain_interval =
        f->cfg.strain_interval > 0 ? f->cfg.strain_interval : s->max_axial_strain / 300.0;
    f->time_interval = f->cfg.time_interval > 0 ? f->cfg.time_interval : s->duration / 200.0;
    if (f->biaxial) {
        if (s->n_compare > 1 && s->n_confining == 1)
            snprintf(f->title, sizeof f->title,
                     "Biaxial compression of lunar regolith: Earth and Moon, "
                     "confining stress %.3g kPa",
                     s->confining[0] / 1e3);
        else
            snprintf(f->title, sizeof f->title, "Biaxial compression: %s", s->name);
    } else {
        snprintf(f->title, sizeof f->title, "%s", s->name);
    }
    if (f->cfg.title[0]) snprintf(f->title, sizeof f->title, "%s", f->cfg.title);
    f->env = *s;
    pthread_mutex_init(&f->lock, NULL);
    f->pipe = render_pipe_create(&f->cfg, err, errlen);
    if (!f->pipe) {
        if (dir) io_remove_flat_dir(f->dir);
        pthread_mutex_destroy(&f->lock);
        free(f);
        return NULL;
    }
    return f;
}

/* The panel's name, also its curves' legend: the preset in words (the CSVs keep the preset's
 * own name, moon_no_vdw, as the environment column), "Custom" for gravity set by hand. */
const char *app_frames_env_name(const char *n) {
    return !strcmp(n, "earth")         ? "Earth"
           : !strcmp(n, "moon")        ? "Moon"
           : !strcmp(n, "moon_no_vdw") ? "Moon (no cohesion)"
           : !strcmp(n, "earth_vdw")   ? "Earth (with cohesion)"
                                       : "Custom";
}

static void env_label(const scene *env, snap_panel *p) {
    snprintf(p->env_name, sizeof p->env_name, "%s", app_frames_env_name(env->preset));
    p->gravity = hypot(env->gravity[0], env->gravity[1]);
    p->vdw_on = env->vdw;
}

/* The world's rigid bodies as the frame draws them (at most SNAP_MAX_BODIES, each with at most
 * SNAP_BODY_MAX_PTS vertices: the scene's own limits are the same). */
static void capture_bodies(const dem_world *w, snap_panel *p) {
    p->n_bodies =
        dem_world_body_count(w) < SNAP_MAX_BODIES ? dem_world_body_count(w) : SNAP_MAX_BODIES;
    for (int k = 0; k < p->n_bodies; k++) {
        const dem_body_rigid *b = &dem_world_rigid_bodies(w)[k];
        snap_rbody *o = &p->bodies[k];
        o->shape = b->shape == DEM_BODY_DISK ? 0 : 1;
        o->x = (float)b->x, o->y = (float)b->y, o->r = (float)b->radius, o->theta = (float)b->theta;
        o->n_pts = b->n_pts < SNAP_BODY_MAX_PTS ? b->n_pts : SNAP_BODY_MAX_PTS;
        o->closed = b->n_edges == b->n_pts;
        for (int i = 0; i < o->n_pts; i++) o->px[i] = (float)b->wx[i], o->py[i] = (float)b->wy[i];
    }
}

/* Copy what a frame shows of a world into p (own memory). theta_ref (by id) gives the
 * rotation increments and is updated. */
static int capture_world(const dem_world *w, snap_panel *p, double *theta_ref) {
    const int n = dem_world_count(w), n_walls = dem_world_wall_count(w);
    const dem_body *bodies = dem_world_bodies(w);
    const int *ids = dem_world_ids(w);
    const double *theta = dem_world_rotations(w);
    int nc = 0, first, end;
    for (int i = 0; i < n; i++) {
        dem_world_row(w, i, &first, &end);
        nc += end - first;
    }
    if (snap_panel_reserve(p, n, nc, n_walls + 4)) return -1;
    for (int i = 0; i < n; i++) {
        const dem_body *b = &bodies[i];
        const int id = ids[i];
        p->disks[i] = (snap_disk){(float)b->x, (float)b->y, (float)b->r, (float)theta[i],
                                  (float)(theta[i] - theta_ref[id])};
        theta_ref[id] = theta[i];
    }
    p->n_disks = n;
    int k = 0;
    double sum = 0;
    int npos = 0;
    for (int i = 0; i < n; i++) {
        dem_world_row(w, i, &first, &end);
        for (int q = first; q < end; q++) {
            double fn, bx, by;
            if (!dem_diag_pair(w, i, q, &fn, &bx, &by) || fn == 0.0) continue;
            const dem_body *b = &bodies[i];
            p->chains[k++] = (snap_chain){(float)b->x, (float)b->y, (float)(b->x + bx),
                                          (float)(b->y + by), (float)fn};
            if (fn > 0) {
                sum += fn;
                npos++;
            }
        }
    }
    p->n_chains = k;
    p->mean_fn = npos ? sum / npos : 0.0;
    for (int j = 0; j < n_walls; j++) {
        const dem_wall *wl = &dem_world_walls(w)[j];
        p->walls[j] = (snap_wall){(float)wl->x1, (float)wl->y1, (float)wl->x2, (float)wl->y2};
    }
    p->n_walls = n_walls;
    capture_bodies(w, p);
    p->periodic = dem_world_cell(w)->on;
    p->cell_xmin = 0;
    p->cell_ymin = 0;
    p->cell_xmax = dem_world_cell(w)->lx;
    p->cell_ymax = dem_world_cell(w)->ly;
    p->time = dem_world_time(w);
    p->step = dem_world_steps(w);
    return 0;
}

/* Room for every id's reference rotation. An id seen for the first time starts from its
 * rotation now, so the first frame shows no increment: there is no interval before it (the
 * rotation a grain gathered while the sample was prepared is not the test's). */
static int ensure_ref(panel_state *ps, const dem_world *w) {
    const int n = dem_world_count(w);
    const int *ids = dem_world_ids(w);
    const double *theta = dem_world_rotations(w);
    if (ps->n_ref >= n) return 0;
    double *r = realloc(ps->theta_ref, (size_t)n * sizeof *r);
    if (!r) return -1;
    for (int i = 0; i < n; i++)
        if (ids[i] >= ps->n_ref && ids[i] < n) r[ids[i]] = theta[i];
    ps->theta_ref = r;
    ps->n_ref = n;
    return 0;
}

/* Where frame k is written, or without a folder the sink's tag: the frame's simulated time. */
static void frame_path(const app_frames *f, const snap_frame *fr, char *path, size_t n) {
    if (f->dir[0]) snprintf(path, n, "%s/frame_%05ld.png", f->dir, f->next_frame);
    else snprintf(path, n, "%.6f", fr->panel[0].time);
}

static void fail_frames(app_frames *f, const char *msg) {
    if (!f->error) {
        f->error = 1;
        snprintf(f->err, sizeof f->err, "%s", msg);
    }
}

static int fill_series(const app_frames *f, snap_frame *fr, double duration, const double *t_max);

/* A biaxial frame's panels at one size, the largest of the panels' own (each captured in its
 * own, about its centre and with its bottom platen's starting height in place): known only
 * once every panel has been captured, so the picture does not depend on which thread ran
 * ahead. */
static void common_view(const app_frames *f, snap_frame *fr) {
    double vw = 0, vh = 0;
    for (int k = 0; k < f->n_panels; k++)
        if (fr->panel[k].n_disks > 0)
            vw = fmax(vw, f->ps[k].view_w), vh = fmax(vh, f->ps[k].view_h);
    for (int k = 0; k < f->n_panels; k++) {
        snap_panel *p = &fr->panel[k];
        if (p->n_disks == 0) continue;
        const double cx = 0.5 * (p->view_xmin + p->view_xmax);
        const double y0 = p->view_ymin + 0.03 * f->ps[k].view_h;
        p->view_xmin = cx - 0.5 * vw;
        p->view_xmax = cx + 0.5 * vw;
        p->view_ymin = y0 - 0.03 * vh;
        p->view_ymax = p->view_ymin + vh;
    }
}

/* The time a compare frame's probes end at: its mark; without a folder (regolith live, where
 * the interval can change during a run) the earliest time the panels were captured at. */
static double series_end(const app_frames *f) {
    if (f->dir[0]) return (double)f->next_frame * f->time_interval;
    double t = INFINITY;
    for (int k = 0; k < f->n_panels; k++)
        if (!f->ps[k].failed && f->ps[k].n > 0) t = fmin(t, f->ps[k].q[f->ps[k].head].p.time);
    return t;
}

/* Submit every frame for which all live panels have a queued capture. Lock held. */
static int flush_ready(app_frames *f) {
    for (;;) {
        int ready = 1, any = 0;
        for (int k = 0; k < f->n_panels; k++) {
            panel_state *ps = &f->ps[k];
            if (ps->failed) continue;
            any = 1;
            if (ps->n == 0) ready = 0;
        }
        if (!ready || !any) return 0;
        snap_frame *fr = render_pipe_acquire(f->pipe);
        if (!fr) {
            fail_frames(f, "the renderer stopped (see the message above)");
            return -1;
        }
        fr->frame_index = f->next_frame;
        snprintf(fr->title, sizeof fr->title, "%s", f->title);
        fr->n_panels = f->n_panels;
        fr->has_plot = f->biaxial;
        fr->has_envelope = 0;
        fr->caption[0] = 0;
        fr->plot_strain_max = f->strain_max;
        /* a free scene's probes up to this frame's time: the faster world's later samples
         * are left out, so the frame has the same bits however the threads ran; panels on
         * their own clocks (a shear box's displacement) up to their own capture, so that
         * each curve ends where its picture is */
        double t_end[SNAP_MAX_PANELS];
        for (int k = 0; k < SNAP_MAX_PANELS; k++)
            t_end[k] = f->own_clock && k < f->n_panels && f->ps[k].n > 0
                           ? f->ps[k].q[f->ps[k].head].clock
                           : series_end(f);
        if (!f->biaxial && fill_series(f, fr, f->env.duration, t_end)) {
            fail_frames(f, "out of memory for a frame");
            return -1;
        }
        for (int k = 0; k < f->n_panels; k++) {
            panel_state *ps = &f->ps[k];
            if (ps->failed || ps->n == 0) {
                fr->panel[k].n_disks = fr->panel[k].n_chains = fr->panel[k].n_walls =
                    fr->panel[k].n_bodies = 0;
                fr->curve[k].n = 0;
                continue;
            }
            queued *qd = &ps->q[ps->head];
            if (snap_panel_copy(&fr->panel[k], &qd->p) || snap_curve_copy(&fr->curve[k], &qd->c)) {
                fail_frames(f, "out of memory for a frame");
                return -1;
            }
            ps->head++;
            ps->n--; /* head stays: a reserved entry may sit at head + n */
        }
        if (f->biaxial) common_view(f, fr);
        if (f->last && snap_frame_copy(f->last, fr)) {
            fail_frames(f, "out of memory for a frame");
            return -1;
        }
        char path[1200];
        frame_path(f, fr, path, sizeof path);
        if (render_pipe_submit(f->pipe, fr, path)) {
            fail_frames(f, "the renderer stopped (see the message above)");
            return -1;
        }
        f->next_frame++;
    }
}

/* The next free entry of the panel's queue, not yet counted: the panel's own thread captures
 * into it outside the lock and counts it (commit_queue) when it is whole, so another thread's
 * flush_ready never copies an entry that is still being written. Only the panel's own thread
 * moves or grows its queue. */
static queued *reserve_queue(panel_state *ps) {
    if (ps->head > 0 && ps->head + ps->n == ps->cap) {
        /* slide the live entries to the front, keeping their buffers */
        for (int i = 0; i < ps->n; i++) {
            queued t = ps->q[i];
            ps->q[i] = ps->q[ps->head + i];
            ps->q[ps->head + i] = t;
        }
        ps->head = 0;
    }
    if (ps->head + ps->n == ps->cap) {
        int c = ps->cap ? 2 * ps->cap : 8;
        queued *nq = realloc(ps->q, (size_t)c * sizeof *nq);
        if (!nq) return NULL;
        memset(nq + ps->cap, 0, (size_t)(c - ps->cap) * sizeof *nq);
        ps->q = nq;
        ps->cap = c;
    }
    return &ps->q[ps->head + ps->n];
}

static void commit_queue(panel_state *ps) { ps->n++; }

int app_frames_biaxial(app_frames *f, int panel, const scene *env, const bx_state *st) {
    if (st->phase != BX_SHEAR || panel >= f->n_panels) return 0;
    panel_state *ps = &f->ps[panel];
    /* The simulation thread owns its world: capture here, outside the lock. */
    if (st->axial_strain + 1e-12 < ps->next_mark * f->strain_interval &&
        !(st->new_row && st->axial_strain >= f->strain_max))
        return 0;
    pthread_mutex_lock(&f->lock);
    int bad = f->error;
    queued *qd = bad ? NULL : reserve_queue(ps);
    pthread_mutex_unlock(&f->lock);
    if (bad) return -1;
    if (!qd || ensure_ref(ps, st->world) || capture_world(st->world, &qd->p, ps->theta_ref)) {
        pthread_mutex_lock(&f->lock);
        fail_frames(f, "out of memory for a frame");
        pthread_mutex_unlock(&f->lock);
        return -1;
    }
    const dem_world *w = st->world;
    snap_panel *p = &qd->p;
    env_label(env, p);
    p->sigma3 = st->cfg->sigma3;
    p->axial_strain = st->axial_strain;
    p->phi_mobilized_deg =
        st->sigma1 + st->sigma3 > 0
            ? asin((st->sigma1 - st->sigma3) / (st->sigma1 + st->sigma3)) * 180.0 / M_PI
            : 0.0;
    /* The view: the consolidated sample with room to bulge sideways, in the panel's own size
     * here; flush_ready gives every panel of a frame the largest (common_view), when all of
     * them are known whatever the threads' pace. */
    const dem_wall *walls = dem_world_walls(w);
    const double xl = walls[st->walls[2]].x1, xr = walls[st->walls[3]].x1;
    const double yb = walls[st->walls[0]].y1, yt = walls[st->walls[1]].y1;
    if (ps->view_w == 0) {
        ps->view_w = 1.25 * st->res->width0;
        ps->view_h = 1.06 * st->res->height0;
    }
    const double vw = ps->view_w, vh = ps->view_h;
    const double cx = 0.5 * (xl + xr);
    p->view_xmin = cx - 0.5 * vw;
    p->view_xmax = cx + 0.5 * vw;
    /* keep the bottom platen's starting height fixed in the picture */
    const double y0 = 0.5 * (yb + yt) - 0.5 * st->res->height0 * (1.0 - st->axial_strain);
    p->view_ymin = y0 - 0.03 * vh;
    p->view_ymax = p->view_ymin + vh;
    /* the curve so far */
    const bx_result *res = st->res;
    if (snap_curve_reserve(&qd->c, res->n_rows + 1)) {
        pthread_mutex_lock(&f->lock);
        fail_frames(f, "out of memory for a frame");
        pthread_mutex_unlock(&f->lock);
        return -1;
    }
    for (int i = 0; i < res->n_rows; i++) {
        qd->c.axial_strain[i] = (float)res->rows[i].axial_strain;
        qd->c.q[i] = (float)res->rows[i].q;
        qd->c.volumetric_strain[i] = (float)res->rows[i].volumetric_strain;
    }
    qd->c.n = res->n_rows;
    snprintf(qd->c.label, sizeof qd->c.label, "%s", p->env_name);
    qd->mark = ps->next_mark;
    /* every mark passed since the last capture is this one (a long output interval) */
    while (ps->next_mark * f->strain_interval <= st->axial_strain + 1e-12) ps->next_mark++;
    pthread_mutex_lock(&f->lock);
    commit_queue(ps);
    int rc = flush_ready(f);
    pthread_mutex_unlock(&f->lock);
    return rc;
}

void app_frames_panel_failed(app_frames *f, int panel) {
    if (panel >= f->n_panels) return;
    pthread_mutex_lock(&f->lock);
    f->ps[panel].failed = 1;
    if (!f->error) flush_ready(f);
    pthread_mutex_unlock(&f->lock);
}

void app_frames_set_probes(app_frames *f, const probe_set *const *sets, int n_sets) {
    f->n_probe_sets = n_sets < SNAP_MAX_PANELS ? n_sets : SNAP_MAX_PANELS;
    for (int i = 0; i < f->n_probe_sets; i++) f->probes[i] = sets[i];
}

int app_frames_keep_last(app_frames *f) {
    if (!f->last) f->last = snap_frame_create();
    return f->last ? 0 : -1;
}

int app_frames_close_with_envelope(app_frames *f, const snap_envelope *env, int n_env,
                                   const char *caption, int count) {
    pthread_mutex_lock(&f->lock);
    int rc = f->error ? -1 : 0;
    /* nothing drawn, nothing to hold: the closing frames repeat the last one */
    for (int k = 0; rc == 0 && f->last && f->next_frame > 0 && k < count; k++) {
        snap_frame *fr = render_pipe_acquire(f->pipe);
        if (!fr || snap_frame_copy(fr, f->last)) {
            fail_frames(f, fr ? "out of memory for a frame"
                              : "the renderer stopped (see the message above)");
            rc = -1;
            break;
        }
        fr->frame_index = f->next_frame;
        fr->has_envelope = 1;
        snprintf(fr->caption, sizeof fr->caption, "%s", caption ? caption : "");
        for (int i = 0; i < SNAP_MAX_PANELS; i++)
            fr->envelope[i] = i < n_env ? env[i] : (snap_envelope){0};
        char path[1200];
        frame_path(f, fr, path, sizeof path);
        if (render_pipe_submit(f->pipe, fr, path)) {
            fail_frames(f, "the renderer stopped (see the message above)");
            rc = -1;
            break;
        }
        f->next_frame++;
    }
    pthread_mutex_unlock(&f->lock);
    return rc;
}

void app_frames_set_plot_x(app_frames *f, const char *probe, double x_max) {
    snprintf(f->cfg.plot_x, sizeof f->cfg.plot_x, "%s", probe);
    f->plot_x_max = x_max;
}

void app_frames_get_info(const app_frames *f, app_frames_info *out) {
    out->movie = f->cfg.movie;
    out->fps = f->cfg.fps;
    out->poster = f->cfg.poster;
    out->interval = f->biaxial ? f->strain_interval : f->time_interval;
    out->frames = f->next_frame;
}

/* The probes so far into the frame's plot panel: lengths in mm (the grains are millimetres),
 * flows in kg/s per metre (as probes.csv has them: tens on Earth for a hopper), angles in
 * degrees, forces in N/m, pressures in kPa, energies in J/m, the rest (an acceleration, a
 * speed, a count) in the probe's own unit. */
/* A probe's unit as the charts show it: the factor from SI and the label's unit. */
static double chart_unit(const char *u, const char **shown) {
    const int deg = !strcmp(u, "deg"), force = !strcmp(u, "N/m"), pa = !strcmp(u, "Pa"),
              len = !strcmp(u, "m");
    *shown = deg ? "\u00b0" : force ? "N/m" : pa ? "kPa" : len ? "mm"
             : !strcmp(u, "kg/s/m") ? "kg/s per m" : !strcmp(u, "m/s2") ? "m/s\u00b2"
             : !strcmp(u, "s2/m") ? "s\u00b2/m" : u;
    return len ? 1e3 : pa ? 1e-3 : 1.0;
}

static void chart_label(char *dst, size_t n, const char *name, const char *shown) {
    snprintf(dst, n, "%s%s%s%s", name, shown[0] ? " (" : "", shown, shown[0] ? ")" : "");
}

/* The charts' x axis: time, or with [render] plot_x a probe (the scene validated its name):
 * its index, its scale and its label; -1 for time. */
static int plot_x_probe(const app_frames *f, const probe_set *p0, double *scale, char *label,
                        size_t n) {
    const int kx = f->cfg.plot_x[0] ? probe_set_find(p0, f->cfg.plot_x) : -1;
    if (kx < 0) return -1;
    const char *shown;
    *scale = chart_unit(probe_set_unit(p0, kx), &shown);
    chart_label(label, n, probe_set_name(p0, kx), shown);
    return kx;
}

static int fill_series(const app_frames *f, snap_frame *fr, double duration,
                       const double *t_max) {
    fr->n_series = 0;
    fr->plot_x_label[0] = 0;
    if (f->n_probe_sets == 0) return 0;
    const probe_set *p0 = f->probes[0];
    double xscale = 1.0;
    const int kx = plot_x_probe(f, p0, &xscale, fr->plot_x_label, sizeof fr->plot_x_label);
    int ns = 0;
    /* the first three probes, as against time, less the x axis itself */
    for (int k = 0; k < probe_set_count(p0) && k < SNAP_MAX_SERIES; k++) {
        if (k == kx) continue;
        const char *shown;
        const double scale = chart_unit(probe_set_unit(p0, k), &shown);
        chart_label(fr->series_label[ns], sizeof fr->series_label[ns], probe_set_name(p0, k),
                    shown);
        for (int i = 0; i < fr->n_panels && i < f->n_probe_sets; i++) {
            const probe_set *ps = f->probes[i];
            const int n = probe_set_rows(ps);
            snap_series *se = &fr->series[ns][i];
            if (snap_series_reserve(se, n)) return -1;
            const double *t = probe_set_times(ps), *v = probe_set_values(ps, k);
            const double *xv = kx >= 0 ? probe_set_values(ps, kx) : NULL;
            int m = 0;
            for (int j = 0; j < n && t[j] <= t_max[i] + 1e-12; j++, m++) {
                se->t[j] = (float)(xv ? xv[j] * xscale : t[j]);
                se->v[j] = (float)(v[j] * scale);
            }
            se->n = m;
        }
        ns++;
    }
    fr->n_series = ns;
    /* against a probe the x axis fits the data, as the y axes do, or ends where the caller
     * said the probe will (app_frames_set_plot_x) */
    fr->plot_time_max = kx >= 0 ? f->plot_x_max * xscale : duration;
    return 0;
}

int app_frames_free(app_frames *f, const dem_world *w, long total_steps) {
    (void)total_steps;
    if (dem_world_time(w) + 1e-15 < f->next_time) return 0;
    panel_state *ps = &f->ps[0];
    snap_frame *fr = render_pipe_acquire(f->pipe);
    if (!fr || ensure_ref(ps, w)) {
        fail_frames(f, fr ? "out of memory for a frame"
                          : "the renderer stopped (see the message above)");
        return -1;
    }
    if (capture_world(w, &fr->panel[0], ps->theta_ref)) {
        fail_frames(f, "out of memory for a frame");
        return -1;
    }
    snap_panel *p = &fr->panel[0];
    env_label(&f->env, p);
    p->view_xmin = p->view_xmax = 0; /* fitted to the scene's extent, or [render] view */
    p->view_ymin = p->view_ymax = 0;
    if (view_given(f)) {
        p->view_xmin = f->cfg.view[0], p->view_ymin = f->cfg.view[1];
        p->view_xmax = f->cfg.view[2], p->view_ymax = f->cfg.view[3];
    }
    p->sigma3 = 0;
    p->axial_strain = 0;
    p->phi_mobilized_deg = 0;
    fr->frame_index = f->next_frame;
    fr->n_panels = 1;
    fr->has_plot = 0;
    fr->has_envelope = 0;
    fr->caption[0] = 0;
    const double t_all[SNAP_MAX_PANELS] = {INFINITY, INFINITY};
    if (fill_series(f, fr, f->env.duration, t_all)) {
        fail_frames(f, "out of memory for a frame");
        return -1;
    }
    snprintf(fr->title, sizeof fr->title, "%s", f->title);
    char path[1200];
    frame_path(f, fr, path, sizeof path);
    if (render_pipe_submit(f->pipe, fr, path)) {
        fail_frames(f, "the renderer stopped (see the message above)");
        return -1;
    }
    f->next_frame++;
    while (f->next_time <= dem_world_time(w) + 1e-15) f->next_time += f->time_interval;
    return 0;
}

void app_frames_set_sink(app_frames *f, render_sink fn, void *user) {
    render_pipe_set_sink(f->pipe, fn, user);
}

void app_frames_layers(const app_frames *f, unsigned *layers, int *colouring) {
    *layers = f->cfg.layers;
    *colouring = (int)f->cfg.colouring;
}

void app_frames_set_layers(app_frames *f, unsigned layers, int colouring) {
    render_pipe_set_layers(f->pipe, layers, (render_colouring)colouring);
}

void app_frames_set_interval(app_frames *f, double interval, double now) {
    pthread_mutex_lock(&f->lock);
    f->time_interval = interval;
    /* the marks count in the new interval from now on */
    for (int k = 0; k < f->n_panels; k++) f->ps[k].next_mark = (long)ceil(now / interval - 1e-9);
    f->next_time = now;
    pthread_mutex_unlock(&f->lock);
}

void app_frames_set_view(app_frames *f, const double view[4]) {
    memcpy(f->view, view_given(f) ? f->cfg.view : view, sizeof f->view);
}

probe_view app_frames_probe_view(dem_world *w, dem_body_state *bs) {
    const int nb =
        dem_world_body_count(w) < SCENE_MAX_BODIES ? dem_world_body_count(w) : SCENE_MAX_BODIES;
    for (int j = 0; j < nb; j++) dem_world_body_state(w, j, &bs[j]);
    const dem_body *bd = dem_world_bodies(w);
    const probe_view pv = {dem_world_count(w),
                           sizeof(dem_body) / sizeof(double),
                           &bd[0].x,
                           &bd[0].y,
                           &bd[0].r,
                           dem_world_material(w)->density,
                           nb,
                           bs,
                           &bd[0].vx,
                           &bd[0].vy,
                           &bd[0].w};
    return pv;
}

int app_frames_sample_probes(app_frames *f, probe_set *ps, const probe_view *v, const int *ids,
                             double time) {
    pthread_mutex_lock(&f->lock);
    const int rc = probe_set_sample(ps, v, ids, time);
    pthread_mutex_unlock(&f->lock);
    return rc;
}

int app_frames_record_probes(app_frames *f, probe_set *ps, double time, const double *values) {
    pthread_mutex_lock(&f->lock);
    const int rc = probe_set_record(ps, time, values);
    pthread_mutex_unlock(&f->lock);
    return rc;
}

/* A panel's capture at each mark of its clock (simulated time, or a test's progress: own): now
 * on that clock, interval between marks. */
static int clock_panel(app_frames *f, int panel, const scene *env, const dem_world *w, double now,
                       double interval, int own) {
    if (panel >= f->n_panels) return 0;
    panel_state *ps = &f->ps[panel];
    if (now + 1e-15 < ps->next_mark * interval) return 0;
    /* The simulation thread owns its world: capture here, outside the lock, into an entry
     * that counts once it is whole. */
    pthread_mutex_lock(&f->lock);
    int bad = f->error;
    queued *qd = bad ? NULL : reserve_queue(ps);
    if (own) f->own_clock = 1;
    pthread_mutex_unlock(&f->lock);
    if (bad) return -1;
    if (!qd || ensure_ref(ps, w) || capture_world(w, &qd->p, ps->theta_ref)) {
        pthread_mutex_lock(&f->lock);
        fail_frames(f, "out of memory for a frame");
        pthread_mutex_unlock(&f->lock);
        return -1;
    }
    snap_panel *p = &qd->p;
    env_label(env, p);
    /* the same window in every panel: one scale for both worlds */
    p->view_xmin = f->view[0];
    p->view_ymin = f->view[1];
    p->view_xmax = f->view[2];
    p->view_ymax = f->view[3];
    p->sigma3 = 0;
    p->axial_strain = 0;
    p->phi_mobilized_deg = 0;
    qd->c.n = 0;
    qd->mark = ps->next_mark;
    qd->clock = now;
    while (ps->next_mark * interval <= now + 1e-15) ps->next_mark++;
    pthread_mutex_lock(&f->lock);
    commit_queue(ps);
    int rc = flush_ready(f);
    pthread_mutex_unlock(&f->lock);
    return rc;
}

int app_frames_free_panel(app_frames *f, int panel, const scene *env, const dem_world *w) {
    return clock_panel(f, panel, env, w, dem_world_time(w), f->time_interval, 0);
}

int app_frames_progress_panel(app_frames *f, int panel, const scene *env, const dem_world *w,
                              double now, double interval) {
    return clock_panel(f, panel, env, w, now, interval, 1);
}

/* The index of a frame file name ("frame_00042.png"), or -1. */
static long frame_index(const char *name) {
    long k;
    char tail[8];
    return sscanf(name, "frame_%ld.%4s", &k, tail) == 2 && !strcmp(tail, "png") && k >= 0 ? k : -1;
}

/* Frames of an earlier, longer run beyond the last one written now would mix into a movie. */
static void remove_stale(const char *dir, long next_frame) {
    DIR *d = opendir(dir);
    if (!d) return;
    struct dirent *e;
    while ((e = readdir(d))) {
        if (frame_index(e->d_name) >= next_frame) {
            char path[1400];
            snprintf(path, sizeof path, "%s/%s", dir, e->d_name);
            unlink(path);
        }
    }
    closedir(d);
}

/* Move every staged frame into dir; *next gets one past the highest index moved. */
static int move_frames(const char *stage, const char *dir, long *next, char *err, size_t errlen) {
    DIR *d = opendir(stage);
    if (!d) return snprintf(err, errlen, "cannot read %s: %s", stage, strerror(errno)), -1;
    struct dirent *e;
    int rc = 0;
    *next = 0;
    while ((e = readdir(d))) {
        long k = frame_index(e->d_name);
        if (k < 0) continue;
        char from[2400], to[1400];
        snprintf(from, sizeof from, "%s/%s", stage, e->d_name);
        snprintf(to, sizeof to, "%s/%s", dir, e->d_name);
        if (rename(from, to) != 0) {
            snprintf(err, errlen, "cannot move %s into %s: %s", e->d_name, dir, strerror(errno));
            rc = -1;
            break;
        }
        if (k + 1 > *next) *next = k + 1;
    }
    closedir(d);
    return rc;
}

void app_frames_stage_dir(const char *dir, char *buf, size_t n) {
    snprintf(buf, n, "%s/.frames.new.%ld", dir, (long)getpid());
}

int app_frames_commit(const char *dir, int ok, char *err, size_t errlen) {
    char stage[1100], mark[1100];
    app_frames_stage_dir(dir, stage, sizeof stage);
    struct stat st;
    if (stat(stage, &st) != 0) return 0; /* no frames this run */
    if (!ok) {
        /* A run that did not complete: its frames (those before a blow-up show it) go to
         * DIR/incomplete/, in place of an earlier incomplete run's, never among the complete
         * run's in DIR. */
        char inc[1100];
        snprintf(inc, sizeof inc, "%s/incomplete", dir);
        long next = 0;
        DIR *d = opendir(stage);
        struct dirent *e;
        while (d && (e = readdir(d)))
            if (frame_index(e->d_name) >= 0) next = 1;
        if (d) closedir(d);
        if (!next) return io_remove_flat_dir(stage), 0;
        io_remove_flat_dir(inc);
        if (rename(stage, inc) != 0) {
            snprintf(err, errlen, "cannot keep the frames in %s: %s", inc, strerror(errno));
            io_remove_flat_dir(stage);
            return -1;
        }
        fprintf(stderr, "regolith: the frames drawn before the run stopped are in %s/\n", inc);
        return 0;
    }
    snprintf(mark, sizeof mark, "%s/.commit.%ld", dir, (long)getpid());
    FILE *m = fopen(mark, "w");
    if (m) fclose(m);
    long next = 0;
    int rc = move_frames(stage, dir, &next, err, errlen);
    if (rc == 0) remove_stale(dir, next);
    io_remove_flat_dir(stage);
    if (rc == 0) unlink(mark); /* a failed move keeps the marker: the folder mixes two runs */
    return rc;
}

int app_frames_finish(app_frames *f, int complete, int quiet, char *err, size_t errlen) {
    if (!f) return 0;
    if (!complete || f->error) render_pipe_abort(f->pipe);
    render_stats st;
    char perr[512] = "";
    int rc = render_pipe_finish(f->pipe, &st, perr, sizeof perr);
    int failed = f->error || rc;
    if (failed) snprintf(err, errlen, "%s", rc ? perr : f->err);
    if (!failed && !quiet && st.frames > 0)
        printf("  frames: %ld in %s/ (%dx%d); per frame (median): draw %.1f ms, read-back %.1f ms, "
               "encode %.1f ms\n",
               st.frames, f->final_dir, f->cfg.width, f->cfg.height, st.draw_median_ms,
               st.readback_median_ms, st.encode_median_ms);
    for (int k = 0; k < SNAP_MAX_PANELS; k++) {
        panel_state *ps = &f->ps[k];
        for (int i = 0; i < ps->cap; i++) {
            free(ps->q[i].p.disks);
            free(ps->q[i].p.chains);
            free(ps->q[i].p.walls);
            free(ps->q[i].c.axial_strain);
            free(ps->q[i].c.q);
            free(ps->q[i].c.volumetric_strain);
        }
        free(ps->q);
        free(ps->theta_ref);
    }
    snap_frame_destroy(f->last);
    pthread_mutex_destroy(&f->lock);
    free(f);
    return failed ? -1 : 0;
}
/* The window every panel shows when several worlds are drawn: all grains, walls and bodies of
 * every world at the start, with a margin, so the panels share one scale. */
void app_frames_view_of(const dem_world *const *worlds, int n, double v[4]) {
    v[0] = v[1] = INFINITY;
    v[2] = v[3] = -INFINITY;
    for (int k = 0; k < n; k++) {
        const dem_world *w = worlds[k];
        const dem_body *bd = dem_world_bodies(w);
        for (int i = 0; i < dem_world_count(w); i++) {
            v[0] = fmin(v[0], bd[i].x - bd[i].r);
            v[1] = fmin(v[1], bd[i].y - bd[i].r);
            v[2] = fmax(v[2], bd[i].x + bd[i].r);
            v[3] = fmax(v[3], bd[i].y + bd[i].r);
        }
        for (int j = 0; j < dem_world_wall_count(w); j++) {
            const dem_wall *wl = &dem_world_walls(w)[j];
            v[0] = fmin(v[0], fmin(wl->x1, wl->x2));
            v[1] = fmin(v[1], fmin(wl->y1, wl->y2));
            v[2] = fmax(v[2], fmax(wl->x1, wl->x2));
            v[3] = fmax(v[3], fmax(wl->y1, wl->y2));
        }
        for (int j = 0; j < dem_world_body_count(w);
             j++) { /* a body's box: its centre +- its bound */
            dem_body_state b;
            dem_world_body_state(w, j, &b);
            const dem_body_rigid *rb = &dem_world_rigid_bodies(w)[j];
            const double e = rb->shape == DEM_BODY_DISK ? rb->radius : rb->bound;
            v[0] = fmin(v[0], b.x - e);
            v[1] = fmin(v[1], b.y - e);
            v[2] = fmax(v[2], b.x + e);
            v[3] = fmax(v[3], b.y + e);
        }
    }
    const double mx = 0.04 * (v[2] - v[0]), my = 0.04 * (v[3] - v[1]);
    v[0] -= mx;
    v[2] += mx;
    v[1] -= my;
    v[3] += my;
}

