/* dem_world.h - the DEM world: particles (disks), walls, an optional periodic cell, the
 * neighbour list with per-contact history, and the step.
 *
 * Everything hangs off a dem_world; there are no globals, so two worlds (Earth and Moon)
 * run side by side in one process. Outside the core a world is used through the functions
 * below (count, bodies, walls, parameters, step, contacts); its state is the core's own
 * (dem_world_impl.h: arrays per particle slot, the neighbour list with the contact history,
 * the force loop's plan). Particle slots are reordered along the cell grid at neighbour
 * rebuilds; dem_world_ids gives each slot's stable id.
 *
 * Time integration is the central-difference (leapfrog) form of velocity Verlet used by DEM
 * codes: forces at time t from positions at t and velocities at t - dt/2, then
 *     v(t + dt/2) = v(t - dt/2) + a(t) dt,   x(t + dt) = x(t) + v(t + dt/2) dt.
 * Velocities stored in dem_body are therefore half-step velocities.
 */
#ifndef DEM_WORLD_H
#define DEM_WORLD_H

#include <stddef.h>

#include "dem_contact.h"

/* Hot per-particle state: one cache line (64 bytes; dem_world_create aligns the array). */
typedef struct {
    double x, y;        /* position (m) */
    double vx, vy;      /* velocity at the half step (m/s); peculiar velocity in a deforming cell */
    double w;           /* spin (rad/s), counter-clockwise positive */
    double r;           /* radius (m) */
    double inv_m;       /* 1 / mass, mass = rho pi r^2 per metre of thickness (kg/m) */
    double inv_i;       /* 1 / moment of inertia, I = m r^2 / 2 */
} dem_body;

typedef struct {
    double fx, fy, t;   /* contact force (N/m) and torque (N m / m) of the current step */
} dem_force;

enum {
    DEM_NB_TOUCH = 1,   /* un > 0 */
    DEM_NB_SLIDING = 2, /* Coulomb cap active */
    DEM_NB_ROLLCAP = 4  /* rolling cap active */
};

/* A particle near a wall, with its contact history. */
typedef struct {
    int i;
    double ft, mr;
} dem_wnb;

/* A rigid wall segment. Walls move with a set velocity (servo or constant). */
typedef struct {
    double x1, y1, x2, y2;  /* current end points (m) */
    double vx, vy;          /* velocity (m/s) */
    double kn, ks, mu;      /* contact stiffnesses and friction against this wall */
    int rolling;            /* rolling resistance against this wall */
    /* Results of the last force evaluation: */
    double fx, fy;          /* total force exerted BY the particles ON the wall (N/m) */
    double kn_sum;          /* summed normal stiffness of its active contacts, with the
                             * dashpots' c / dt (servo) */
    int n_contacts;
    /* Neighbour list of particles within reach. */
    int n_nb, cap_nb;
    dem_wnb *nb;
    double moved;           /* distance moved since the last rebuild (m) */
} dem_wall;

/* Material of the grains (docs/model.md). */
typedef struct {
    double density;         /* kg/m^3 */
    double kn;              /* N/m per m */
    double ks;              /* N/m per m (ks_over_kn * kn) */
    double mu;              /* interparticle friction */
    double beta;            /* shape parameter, B = beta r */
    double zeta_r;          /* rolling cap factor */
    double zeta_n;          /* normal dashpot damping ratio */
    double zeta_t;          /* tangential dashpot damping ratio */
    double zeta_roll;       /* rolling dashpot damping ratio */
    /* dashpot = mass (DEM_DASHPOT_MASS): coefficients proportional to the pair's mass, LAMMPS's
     * "damping mass_velocity" with its tangential xt and rolling "sds" damping (the common
     * benchmark's law): cn = eta_n m*, ct = xt cn, cr = gamma_roll R*^2. The zeta_* ratios are
     * then 0. */
    int dashpot;            /* DEM_DASHPOT_RATIO (0, the default) or DEM_DASHPOT_MASS */
    double eta_n;           /* 1/s */
    double xt;              /* ct / cn */
    double gamma_roll;      /* N s/m per m: rolling moment gamma_roll R*^2 (wj - wi) */
    double local_damping;   /* Cundall's non-viscous damping alpha */
    int rolling;            /* rolling resistance on (off: no moment at all) */
} dem_material;

/* Environment: gravity and van der Waals attraction. */
typedef struct {
    double gx, gy;          /* m/s^2 */
    int vdw;                /* attraction on */
    double hamaker;         /* A (J) */
    double micro_separation;/* D (m) */
    double cut_fraction;    /* f: the tail is cut where the plate law reaches f Fv0 */
} dem_env;

/* Periodic, affinely deforming rectangular cell [0, lx) x [0, ly). */
typedef struct {
    int on;
    double lx, ly;
    double rate_x, rate_y; /* true strain rates d ln(l)/dt (1/s): pure shear has rate_x = -rate_y */
} dem_cell;

/* What the step keeps track of beyond the physics (switched per scene). */
typedef struct {
    int track_rotation;     /* theta (accumulated rotation) per particle */
    int forces;             /* 1 (default): the world keeps each particle's total force after
                             * the step (the biaxial test's unbalanced force reads it); 0: the
                             * forces may be left zero instead. Large worlds (the row-sum loops)
                             * then consume each force as they integrate it, so the next step
                             * need not clear them (24 bytes per particle, from memory at that
                             * size: docs/performance.md) */
} dem_bookkeeping;

typedef enum {
    DEM_OK = 0,
    DEM_ERR_NAN,            /* a position or velocity became NaN or infinite */
    DEM_ERR_OVERLAP,        /* an overlap above the limit (5 % of the smaller radius) */
    DEM_ERR_ENERGY,         /* kinetic energy growing geometrically */
    DEM_ERR_SPEED,          /* a particle crossing more than the skin in one step */
    DEM_ERR_MEMORY,
    DEM_ERR_CELL,           /* periodic cell too small for the contact range */
    DEM_ERR_ROLLING         /* rolling moments flipping cap to cap: the step is too long */
} dem_status;

/* The world itself is opaque outside the core (its state: dem_world_impl.h). */
typedef struct dem_world dem_world;

/* Create an empty world with room for cap particles. Returns NULL when out of memory. */
dem_world *dem_world_create(int cap);
void dem_world_destroy(dem_world *w);

/* Add a disk; returns its slot or -1 (out of room). Mass from the material density:
 * m = rho pi r^2 (per metre of thickness), I = m r^2 / 2. Call dem_world_prepare after
 * changing material or adding particles. */
int dem_world_add(dem_world *w, double x, double y, double r, double vx, double vy, double wz);
/* Add a wall segment; returns its index or -1 (out of memory). */
int dem_world_add_wall(dem_world *w, double x1, double y1, double x2, double y2);

/* Recompute masses and derived contact parameters from the material and the environment.
 * Must be called before the first step and after changing them (e.g. the friction during
 * sample preparation). Returns 0 or -1 (out of memory; message in dem_world_error). */
int dem_world_prepare(dem_world *w);

/* What the first step would otherwise do before its forces: build the neighbour list, plan
 * the force loop and start the threads. Optional (a step does it when due); a benchmark calls
 * it before starting the clock, as LAMMPS's "Loop time" leaves its set-up out. The results are
 * the same bits either way. Returns DEM_OK or the failure (dem_world_error). */
dem_status dem_world_setup(dem_world *w);

/* Advance one step. Returns DEM_OK, or the blow-up or failure found (dem_world_error says
 * what, at which step and which particle). */
dem_status dem_world_step(dem_world *w);

/* Radii (and with them masses) were changed in place between steps without
 * dem_world_prepare: the per-contact constants are recomputed before the next step. */
void dem_world_radii_changed(dem_world *w);

/* Fill slot_of_id[] (ids are 0..n-1). */
void dem_world_index_ids(dem_world *w);

/* Total kinetic energy (J per metre), translation + rotation, from half-step velocities;
 * summed in a fixed order whatever the thread count. */
double dem_world_kinetic_energy(const dem_world *w);

/* --- reading and changing a world from outside the core ---------------------------------
 * Particles are in slots 0..n-1, reordered at neighbour rebuilds; dem_world_ids gives each
 * slot's stable id. Pointers returned stay valid until the next step. The edit functions are
 * for use between steps; after editing the material or the environment, call
 * dem_world_prepare. */
int dem_world_count(const dem_world *w);
const dem_body *dem_world_bodies(const dem_world *w);
dem_body *dem_world_edit_bodies(dem_world *w);
const int *dem_world_ids(const dem_world *w);
const double *dem_world_rotations(const dem_world *w);   /* accumulated theta per slot */
int dem_world_wall_count(const dem_world *w);
const dem_wall *dem_world_walls(const dem_world *w);
dem_wall *dem_world_edit_wall(dem_world *w, int k);
const dem_material *dem_world_material(const dem_world *w);
dem_material *dem_world_edit_material(dem_world *w);
const dem_env *dem_world_env(const dem_world *w);
dem_env *dem_world_edit_env(dem_world *w);
dem_bookkeeping *dem_world_edit_keep(dem_world *w);
const dem_cell *dem_world_cell(const dem_world *w);
void dem_world_set_cell_rate(dem_world *w, double rate_x, double rate_y);
void dem_world_set_threads(dem_world *w, int threads);  /* threads per step, 1..64 */
double dem_world_dt(const dem_world *w);
void dem_world_set_dt(dem_world *w, double dt);
long dem_world_steps(const dem_world *w);                 /* steps taken */
double dem_world_time(const dem_world *w);                /* simulated time (s) */
const char *dem_world_error(const dem_world *w);          /* what the last failure was */
/* The rigid bodies (dem_body.h), dem_world_body_count of them. */
const struct dem_body_rigid *dem_world_rigid_bodies(const dem_world *w);
int dem_world_threads(const dem_world *w);                /* threads per step requested */
const int *dem_world_slots(const dem_world *w);           /* slot of each id: dem_world_index_ids */
double dem_world_radius_min(const dem_world *w);          /* smallest radius at dem_world_prepare */
long dem_world_rebuilds(const dem_world *w);              /* neighbour-list rebuilds so far */
int dem_world_entry_count(const dem_world *w);            /* entries of the neighbour list */
const char *dem_world_pair_loops(const dem_world *w); /* the pair loops' build: "avx512", "base" */
/* The set-up knobs, for use before the first step (the scene sets them from its keys): */
double dem_world_skin(const dem_world *w);                /* neighbour skin (m) */
void dem_world_set_skin(dem_world *w, double skin);       /* 0: 0.3 r_min at dem_world_prepare */
void dem_world_set_cell(dem_world *w, const dem_cell *c); /* the periodic cell */
/* The blow-up checks: an overlap above this fraction of the smaller radius fails the step
 * (default 0.05); the kinetic energy's growth is checked every `every` steps (0: never). */
void dem_world_set_overlap_limit(dem_world *w, double fraction);
void dem_world_set_energy_checks(dem_world *w, long every);
void dem_world_set_watch_rolling(dem_world *w, int on);   /* rolling chatter (dem_watch.h) */
/* Below min_per_thread particles per thread a step uses one thread; adapt = 1 (default):
 * one thread while it is measured faster, 0: always the threads asked for. */
void dem_world_set_thread_policy(dem_world *w, int min_per_thread, int adapt);
/* Local damping measures velocities against the mean flow v_ref = (rate_x (x - cx),
 * rate_y (y - cy)) of a sample deformed by its boundaries (docs/model.md), not against rest. */
void dem_world_set_damp_frame(dem_world *w, double cx, double cy, double rate_x, double rate_y);

/* A deep copy of a world's particles (ids, rotations), walls, cell, parameters and time step,
 * not its neighbour list or contact history (the copy rebuilds on its first step) nor its
 * rigid bodies. NULL when out of memory. */
dem_world *dem_world_clone(const dem_world *w);

/* Kinetic energy plus the elastic energy stored in the particle pairs' springs (normal
 * kn un^2 / 2, tangential Ft^2 / (2 ks), rolling Mr^2 / (2 kr)), J per metre: what a stable,
 * undamped integrator keeps. No walls, no van der Waals well. Needs the neighbour list (after
 * a step); before it, the kinetic energy alone. */
double dem_world_energy(const dem_world *w);

/* Stage 5 of a step: walls move by their velocity times dt, a periodic cell deforms at its
 * strain rates, l <- l exp(rate dt). */
void dem_world_move_boundaries(dem_world *w);

/* One entry of the neighbour list (a pair within contact range + skin, i < j by slot): j's
 * slot, the separation xj - xi including j's periodic image, and the contact's history. */
typedef struct {
    int j;
    double dx, dy;
    double ft, mr;
    int flags;              /* at the last force evaluation: DEM_NB_TOUCH, _SLIDING, _ROLLCAP */
} dem_entry;

/* The entries of slot i's row are [*first, *end) (empty before the first list is built). */
void dem_world_row(const dem_world *w, int i, int *first, int *end);
/* Entry q of slot i's row. */
void dem_world_entry(const dem_world *w, int i, int q, dem_entry *e);

#endif
