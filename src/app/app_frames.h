/* app_frames.h - frames while a scene runs: the bridge from the simulation to the renderer's
 * pipeline (render.h). Biaxial scenes render one frame per fixed increment of axial strain,
 * all tests of the scene side by side (at most two); free scenes one per time interval. */
#ifndef APP_FRAMES_H
#define APP_FRAMES_H

#include "app.h"
#include "bx_test.h"
#include "dem_world.h"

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

#endif
