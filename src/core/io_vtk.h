/* io_vtk.h - ParaView time series of a world: VTK XML PolyData (.vtp) files gathered by a
 * .pvd collection, the format ParaView, VisIt and VTK's Python readers open directly.
 *
 * A series named NAME in folder DIR is
 *     DIR/NAME.pvd                         the collection: one entry per part and step
 *     DIR/NAME/particles_<step>.vtp        disks as vertices with point data
 *     DIR/NAME/contacts_<step>.vtp         pairs within contact range as lines with cell data
 *     DIR/NAME/walls_<step>.vtp            wall segments as lines with cell data
 * Each .vtp holds its arrays raw in one appended block (header_type UInt64, the machine's
 * byte order, named in the file), so 40,000 disks take bytes, not text. Every file, and the
 * collection after each step, is written atomically (io_atomic.h): a reader or an interrupted
 * run never sees half a file, and the collection names only steps whose files are complete.
 * docs/interop.md lists every array with its unit. */
#ifndef IO_VTK_H
#define IO_VTK_H

#include <stddef.h>

#include "dem_world.h"

typedef struct io_vtk io_vtk;

/* Start a series NAME in DIR (made if missing); env_id and env_name label its particles
 * (point data "environment" and the collection's comment). Returns NULL with err. */
io_vtk *io_vtk_open(const char *dir, const char *name, int env_id, const char *env_name, char *err,
                    size_t errlen);

/* Write the world's current state as the series' next step and rewrite the collection.
 * Returns 0, or -1 with err naming the file (the collection keeps its earlier steps). */
int io_vtk_write(io_vtk *v, const dem_world *w, char *err, size_t errlen);

/* Steps written so far. */
int io_vtk_steps(const io_vtk *v);

/* The series' own state (the steps written and their times, the rotations the next increment
 * is measured from), for a state file (io_state.h): io_vtk_state_size bytes, written by
 * io_vtk_state_get, read back by io_vtk_state_set (0, or -1 when len does not fit). A series
 * resumed this way rewrites its collection with the earlier steps at its next step. */
size_t io_vtk_state_size(const io_vtk *v);
void io_vtk_state_get(const io_vtk *v, void *out);
int io_vtk_state_set(io_vtk *v, const void *in, size_t len);

void io_vtk_close(io_vtk *v);

#endif
