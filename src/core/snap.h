/* snap.h - a self-contained copy of what one frame shows.
 *
 * The simulation fills a snap_frame (copying out of its own arrays), then hands it to the
 * renderer, which may draw and encode it on another thread while the simulation goes on.
 * Nothing in here points into live simulation state: a snap_frame owns all of its memory.
 * This header is the only thing the renderer and the physics core share, so the core builds
 * and runs without any graphics library.
 *
 * Units are SI (metres, radians, N/m, Pa). Coordinates are the simulation's own (y up).
 */
#ifndef SNAP_H
#define SNAP_H

#include <stddef.h>

/* One disk. theta is the accumulated rotation (rad, counter-clockwise positive) since the
 * start of the run; dtheta the rotation over the last frame interval (for the "increment"
 * colouring, which shows a shear band forming). */
typedef struct {
    float x, y, r, theta, dtheta;
} snap_disk;

/* One contact drawn as a force-chain segment from centre to centre (for periodic cells the
 * far end is the image nearest to the first disk, so the segment may leave the cell).
 * fn is the net normal force in N/m: positive in compression, negative when the contact is
 * held in tension by van der Waals attraction. */
typedef struct {
    float x1, y1, x2, y2, fn;
} snap_chain;

/* A rigid wall segment (biaxial platens and lateral walls, or a free scene's walls). */
typedef struct {
    float x1, y1, x2, y2;
} snap_wall;

/* A rigid body of a free scene ([body]): a disk (shape 0: centre x, y, radius r, rotation
 * theta) or a polyline (shape 1: n_pts vertices, an outline when closed). Fixed-size, so a
 * panel copies its bodies with itself. */
#define SNAP_MAX_BODIES 16
#define SNAP_BODY_MAX_PTS 64
typedef struct {
    int shape;
    float x, y, r, theta;
    int n_pts, closed;
    float px[SNAP_BODY_MAX_PTS], py[SNAP_BODY_MAX_PTS];
} snap_rbody;

/* One simulated world as seen in a frame. */
typedef struct {
    int n_disks, cap_disks;
    snap_disk *disks;
    int n_chains, cap_chains;
    snap_chain *chains;
    int n_walls, cap_walls;
    snap_wall *walls;
    int n_bodies;            /* rigid bodies (0: none, and nothing of them is drawn) */
    snap_rbody bodies[SNAP_MAX_BODIES];
    /* The world window to draw (m). Kept fixed over a run so every frame has the same scale;
     * side-by-side panels use the same window size. */
    double view_xmin, view_ymin, view_xmax, view_ymax;
    /* Periodic cell outline, drawn when periodic != 0. */
    int periodic;
    double cell_xmin, cell_ymin, cell_xmax, cell_ymax;
    /* Labels. env_name: "Earth" / "Moon" / a custom name. */
    char env_name[64];
    double gravity;          /* |g| in m/s^2 */
    int vdw_on;              /* van der Waals attraction on? */
    double sigma3;           /* confining stress, Pa (biaxial; 0 for free scenes) */
    double axial_strain;     /* current axial strain (biaxial) */
    double phi_mobilized_deg;
    double time;             /* simulated time, s */
    long step;
    double mean_fn;          /* mean compressive normal force over contacts (N/m) */
} snap_panel;

/* A curve for the live plot panel: points up to now, one per history row. */
typedef struct {
    int n, cap;
    float *axial_strain;     /* x */
    float *q;                /* deviator stress, Pa */
    float *volumetric_strain;/* compression positive */
    char label[64];          /* legend text, e.g. "Moon" */
} snap_curve;

#define SNAP_MAX_PANELS 2
#define SNAP_MAX_SERIES 3

/* A free scene's measurement over time for the plot panel (a probe, probe.h): one per
 * environment, values already in the unit the label names. */
typedef struct {
    int n, cap;
    float *t;                /* s */
    float *v;
} snap_series;

/* A Mohr-Coulomb envelope for the plot panel (a shear box card's closing frames, once every
 * test is done): one per panel, its tests' peak points and the line fitted to them,
 * tau = c + sigma tan(phi). Stresses in kPa, as the charts show them; fixed-size, so a frame
 * copies it with itself. */
#define SNAP_MAX_POINTS 16
typedef struct {
    int n;                   /* points (0: none for this panel) */
    float sigma[SNAP_MAX_POINTS], tau[SNAP_MAX_POINTS]; /* kPa */
    float c, phi_deg;        /* kPa, deg */
    char label[96];          /* legend, e.g. "Moon: c = 0.22 kPa, phi = 54 deg" */
} snap_envelope;

typedef struct {
    long frame_index;
    char title[160];
    char caption[192];       /* "": the [render] caption; else this frame's own (a result known
                              * only at the end, quoted in the closing frames) */
    int n_panels;
    snap_panel panel[SNAP_MAX_PANELS];
    /* Live plot (biaxial): one curve per panel; has_plot = 0 for free scenes. */
    int has_plot;
    snap_curve curve[SNAP_MAX_PANELS];
    double plot_strain_max;  /* x-axis end: the test's max_axial_strain */
    /* Live plot (free scenes, has_plot = 0): n_series charts stacked, each with one curve per
     * panel (series[s][panel]) against time; 0: no plot. */
    int n_series;
    char series_label[SNAP_MAX_SERIES][96];   /* the y axis: the probe and its unit */
    snap_series series[SNAP_MAX_SERIES][SNAP_MAX_PANELS];
    double plot_time_max;    /* x-axis end (s): the scene's duration; 0 with plot_x */
    char plot_x_label[96];   /* "": the series' t is time; else the x axis's label (plot_x) */
    /* With the series: a chart of the envelopes beside theirs (has_envelope = 1), one per
     * panel in the panel's colour. */
    int has_envelope;
    snap_envelope envelope[SNAP_MAX_PANELS];
} snap_frame;

/* Memory management: capacities grow as needed; a frame is reused from one draw to the next. */
snap_frame *snap_frame_create(void);
void snap_frame_destroy(snap_frame *f);
/* Ensure capacity in panel p (returns 0 on success, -1 if out of memory). */
int snap_panel_reserve(snap_panel *p, int n_disks, int n_chains, int n_walls);
int snap_curve_reserve(snap_curve *c, int n);
int snap_series_reserve(snap_series *s, int n);
/* Deep copies (dst keeps and grows its own buffers). Return 0 or -1 (out of memory). */
int snap_panel_copy(snap_panel *dst, const snap_panel *src);
int snap_curve_copy(snap_curve *dst, const snap_curve *src);
int snap_series_copy(snap_series *dst, const snap_series *src);
int snap_frame_copy(snap_frame *dst, const snap_frame *src);

#endif
