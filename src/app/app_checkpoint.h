/* app_checkpoint.h - checkpoints of a free scene's run and going on from one (--resume).
 *
 * A checkpoint is DIR/checkpoint.state (io_state.h: the world, the run's loop counter, the
 * ParaView series' bookkeeping) and, with a trajectory, DIR/checkpoint.trajectory (the rows
 * written so far; the state records how many bytes of it belong to it). Both are written
 * atomically, the trajectory first, so a crash between the two leaves a state whose prefix is
 * still in the trajectory file. `regolith run SCENE --resume DIR` rebuilds the world from the
 * scene, refuses a state of another scene or code (naming the difference), restores it and
 * goes on: trajectory.csv, final_particles.csv and the ParaView series come out byte-identical
 * to the run that was not interrupted. */
#ifndef APP_CHECKPOINT_H
#define APP_CHECKPOINT_H

#include "app.h"
#include "bx_test.h"
#include "dem_world.h"
#include "io_atomic.h"
#include "io_vtk.h"

/* A checkpoint is due after the step that brought w to its current step: every
 * checkpoint_steps steps, or when the simulated time passed a multiple of checkpoint_seconds. */
int app_ckpt_due(const scene *s, const dem_world *w);

/* Write the checkpoint of a free run at loop counter k (the outputs of k not yet written).
 * traj: the open trajectory (NULL or not open: none); vtk may be NULL. Returns 0, or -1 after
 * printing the error. */
int app_ckpt_save_free(const scene *s, const char *dir, const dem_world *w, long k, io_file *traj,
                       const io_vtk *vtk);

/* Go on from DIR/checkpoint.state: restore w (built from the scene, not yet stepped), write the
 * saved trajectory rows into traj (open, holding at most its header), restore vtk, and set *k
 * to the loop counter to go on from. Returns 0, or -1 after printing why not. */
int app_ckpt_resume_free(const scene *s, const char *dir, dem_world *w, long nsteps, io_file *traj,
                         io_vtk *vtk, long *k);

/* The files of one biaxial test (bx_files): its sample saved at sample, [sample] from, its
 * shear checkpoints at ckpt with the scene's cadence; with --resume, the checkpoint when there
 * is one, else the test's own sample when there is one (either goes on to the same bits). */
void app_ckpt_biaxial_files(const app_options *o, const scene *s, const char *sample,
                            const char *ckpt, bx_files *f);

#endif
