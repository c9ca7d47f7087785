/* app_frames.h - frames while a scene runs: the bridge from the simulation to the renderer's
 * pipeline (render.h). Biaxial scenes render one frame per fixed increment of axial strain,
 * all tests of the scene side by side (at most two); free scenes one per time interval. */
#ifndef APP_FRAMES_H
#define APP_FRAMES_H

#include "app.h"
#include "bx_test.h"
#include "dem_world.h"
#include "probe.h"
#include "render.h"

typedef struct app_frames app_frames;

/* Does this scene ask for frames (a [render] section)? */
int app_frames_wanted(const scene *s);
/* Create the pipeline for n_panels simulated worlds. NULL with err on failure (bad [render]
 * keys named by file and line, no GL context, missing shader or font, unwritable folder). */
app_frames *app_frames_create(const app_options *o, const scene *s, const char *dir, int n_panels,
                              char *err, size_t errlen);
/* Called by each biaxial test's observer (panel = test index, env = its environment);
 * renders when every panel has passed the next strain mark. Returns non-zero on a rendering
 * error (the run then stops). Thread-safe: each panel's test runs on its own thread. */
int app_frames_biaxial(app_frames *f, int panel, const scene *env, const bx_state *st);
/* A panel's test failed: stop waiting for it (frames in flight are still written). */
void app_frames_panel_failed(app_frames *f, int panel);
/* Called every step of a free scene; renders at each time interval. */
int app_frames_free(app_frames *f, const dem_world *w, long total_steps);
/* The probes to draw in the plot panel of free scenes' frames, one set per panel (kept, not
 * copied: they must live until app_frames_finish). */
void app_frames_set_probes(app_frames *f, const probe_set *const *sets, int n_sets);
/* The probe the plot panel's x axis shows (as [render] plot_x does; the sets must have it) and
 * where that axis ends, in the probe's unit (0: fitted to the data as it grows). */
void app_frames_set_plot_x(app_frames *f, const char *probe, double x_max);
/* Keep a copy of each frame as it is submitted (before the first), so that the run can close
 * with it (app_frames_close_with_envelope). 0 or -1 (out of memory). */
int app_frames_keep_last(app_frames *f);
/* A preset's name as the frames write it ("moon_no_vdw": "Moon (no cohesion)"; "Custom" for
 * one they do not know). */
const char *app_frames_env_name(const char *preset);
/* count more frames, each the last one again with the envelopes' chart in its plot panel
 * (env[k] for panel k, n_env of them: what is measured only once every test has run) and
 * caption (NULL or "": the scene's) under the title, before app_frames_finish: the movie holds
 * the result and the poster shows it. 0 or -1 with the frames' error (as app_frames_finish
 * reports it). */
int app_frames_close_with_envelope(app_frames *f, const snap_envelope *env, int n_env,
                                   const char *caption, int count);
/* What the run asked of its frames ([render] movie, fps, poster, the frame interval) and how
 * many were submitted; call before app_frames_finish. */
typedef struct {
    int movie, fps;
    double poster;          /* -1: auto */
    double interval;        /* s (free) or axial strain (biaxial) between frames */
    long frames;
} app_frames_info;
void app_frames_get_info(const app_frames *f, app_frames_info *out);
/* Free scenes with [scene] compare: one panel per environment, each world on its own thread.
 * set_view fixes the window (xmin ymin xmax ymax, m) that every panel shows, before the first
 * frame; free_panel is called every step of panel's world and queues a capture at each time
 * interval; a frame is drawn when every panel has passed the mark. */
void app_frames_set_view(app_frames *f, const double view[4]);
/* That window for n worlds: every grain, wall and body of each now, with a 4 % margin. */
void app_frames_view_of(const dem_world *const *worlds, int n, double v[4]);
int app_frames_free_panel(app_frames *f, int panel, const scene *env, const dem_world *w);
/* As app_frames_free_panel, with frames at each mark of the panel's own clock instead of
 * simulated time: now and interval on that clock (a shear box: the upper half's displacement,
 * so that both environments' frames show the same displacement however fast each is sheared).
 * The probes' times are then read on that clock: each panel's curves end at its capture. */
int app_frames_progress_panel(app_frames *f, int panel, const scene *env, const dem_world *w,
                              double now, double interval);
/* The probes' view of world w in place (its grains' arrays, velocities and spins), its rigid
 * bodies' states copied into bs (room for SCENE_MAX_BODIES). */
probe_view app_frames_probe_view(dem_world *w, dem_body_state *bs);
/* probe_set_sample under the frames' lock: a compare run's frames chart every world's probes
 * while the other worlds run on. */
int app_frames_sample_probes(app_frames *f, probe_set *ps, const probe_view *v, const int *ids,
                             double time);
/* probe_set_record under the frames' lock: a test's own readings into a set of given probes. */
int app_frames_record_probes(app_frames *f, probe_set *ps, double time, const double *values);
/* Wait for the frames in flight (complete = 1: the run finished, its frames stay staged for
 * app_frames_commit; 0: abort the queue and discard them), print the per-frame cost unless
 * quiet, free everything. Returns 0 or -1 with err (the cause: ENOSPC, EROFS ... named).
 *
 * Frames are written into DIR/.frames.new.PID, not DIR: an interrupted or failed run leaves
 * the earlier run's frames, history and summary together as they were. */
int app_frames_finish(app_frames *f, int complete, int quiet, char *err, size_t errlen);
/* After the run (ok = 1: every other output is in place): move the staged frames into dir,
 * remove the earlier run's frames beyond the last new one, remove the staging folder (ok = 0:
 * the run did not complete: its frames, if any, replace DIR/incomplete/). While the frames move, DIR/.commit.PID marks the folder (io_clean_stale).
 * Returns 0 or -1 with err. */
int app_frames_commit(const char *dir, int ok, char *err, size_t errlen);
/* regolith live (app_frames_create with dir NULL: no files): each frame's pixels go to fn with
 * the frame's simulated time as its tag ("%.6f"); the layers and colouring of the frames drawn
 * from now on (RENDER_LAYER_*, render_colouring; app_frames_layers: the scene's); a new time
 * between frames from simulated time now on. */
void app_frames_set_sink(app_frames *f, render_sink fn, void *user);
void app_frames_layers(const app_frames *f, unsigned *layers, int *colouring);
void app_frames_set_layers(app_frames *f, unsigned layers, int colouring);
void app_frames_set_interval(app_frames *f, double interval, double now);
/* Where this process stages the frames of a run into dir, until app_frames_commit. */
void app_frames_stage_dir(const char *dir, char *buf, size_t n);

#endif
