/* render_demo.h - synthetic snapshot frames (no simulation needed) for the renderer's
 * snapshot tests, its benchmark, and a quick look at the renderer from the app. */
#ifndef RENDER_DEMO_H
#define RENDER_DEMO_H

#include "snap.h"

typedef enum {
    RENDER_DEMO_BIAXIAL = 0,   /* one Earth panel with its live plot */
    RENDER_DEMO_SIDE_BY_SIDE,  /* Earth and Moon, n_disks split between them */
    RENDER_DEMO_FREE           /* a free scene: disk on a slope, two grains (no plot) */
} render_demo_kind;

/* Fills f (capacities grow as needed). progress in [0, 1] sets the axial strain (up to 10 %)
 * and how much of the curves exists. Returns 0, or -1 if out of memory. Deterministic. */
int render_demo_frame(snap_frame *f, render_demo_kind kind, int n_disks, double progress);

#endif
