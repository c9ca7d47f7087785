/* app_vtk.h - the ParaView series of a run ([output] vtk = on): where they go, their names,
 * their cadence (io_vtk.h writes them). */
#ifndef APP_VTK_H
#define APP_VTK_H

#include "io_vtk.h"
#include "scene.h"

/* Open the series of one test (biaxial: sigma3 > 0, named ENV_<sigma3 in kPa>kPa) or of a free
 * scene's world (sigma3 = 0, named ENV) in DIR/vtk, when the scene asks for one; *every gets
 * the cadence in steps ([output] vtk_every, else [run] output_every). *v stays NULL when the
 * scene has vtk = off. Returns 0, or -1 after printing the error. */
int app_vtk_open(const scene *s, const char *dir, const char *env, int env_id, double sigma3,
                 io_vtk **v, long *every);

/* The biaxial observer's cadence: the largest divisor of vtk_every not above fallback (so every
 * multiple of vtk_every is observed), or fallback when there is no series (vtk_every = 0). */
long app_vtk_observe_every(long vtk_every, long fallback);

/* io_vtk's state functions in the form bx_files.extra_* takes (extra: an io_vtk). */
size_t app_vtk_extra_size(const void *vtk);
void app_vtk_extra_get(const void *vtk, void *out);
int app_vtk_extra_set(void *vtk, const void *in, size_t len);

#endif
