/* dem_world.h - the DEM world: particles (disks), walls, an optional periodic cell, the
 * neighbour list with per-contact history, and the step.
 *
 * Everything hangs off a dem_world; there are no globals, so two worlds (Earth and Moon)
 * run side by side in one process. State is kept in three kinds:
 *   - parameters (dem_material, dem_env, dt): set up front, changed only between steps;
 *   - per-particle state in contiguous arrays indexed by particle slot: hot state (the 64-byte
 *     dem_body read by the force loop and the integrator), forces, and cold bookkeeping
 *     (id, theta, reference positions). Slots are reordered along the cell grid at neighbour
 *     rebuilds for memory locality; id[] keeps each particle's stable identity;
 *   - per-contact history (tangential force, rolling moment) stored beside the neighbour
 *     list entry of the ordered pair (i < j by slot) and carried across rebuilds.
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

/* A neighbour-list entry: the pair (i, j > i), its periodic image and its history. */
typedef struct {
    int j;
    short img;          /* periodic image of j: (sx + 1) + 3 (sy + 1); 4 = no shift */
    short flags;        /* state at the last force evaluation: DEM_NB_* */
    double ft, mr;      /* history (dem_contact_hist) */
} dem_nb;

/* Which build of the pair loops a world runs (dem_rows.h): the same bits either way. */
enum { DEM_SIMD_BASE, DEM_SIMD_AVX512 };

/* pflag bits: how the force loop treats a particle (dem_force.c). */
enum {
    DEM_P_BAND = 1,         /* receives forces from another thread's rows: gathered */
    DEM_P_WALL = 2          /* within reach of a wall: integrated after the wall forces */
};

/* Where the pair loop takes the per-entry constants from (dem_force.c): the arrays, or formed
 * in the loop from the two bodies by the same expressions (the same bits either way). */
enum { DEM_PK_AUTO, DEM_PK_STORED, DEM_PK_FORMED };

/* How the pair loop's scatter finishes rows (dem_rows.c): a branch per row, which a small
 * world's predictor learns, or per-block row sums, which large worlds need (the same bits). */
enum { DEM_RS_AUTO, DEM_RS_ON, DEM_RS_OFF };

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
    double rate_x, rate_y;  /* true strain rates d ln(l)/dt (1/s): pure shear has rate_x = -rate_y */
} dem_cell;

/* The mean flow that local damping measures velocities against: v_ref = (rate_x (x - cx),
 * rate_y (y - cy)). A sample deformed by moving walls flows with its boundaries; damping the
 * absolute velocity would brake that flow itself, a drag that grows with the loading rate and
 * reads as false strength (docs/model.md). Damping v - v_ref removes only the grains' own
 * fluctuations. */
typedef struct {
    int on;
    double cx, cy, rate_x, rate_y;
} dem_damp_frame;

/* What the step keeps track of beyond the physics (switched per scene). */
typedef struct {
    int track_rotation;     /* theta (accumulated rotation) per particle */
    int forces;             /* 1 (default): w->f holds each particle's total force after the
                             * step (the biaxial test's unbalanced force reads it); 0: w->f may
                             * be left zero instead. Large worlds (the row-sum loops) then
                             * consume each force as they integrate it, so the next step need
                             * not clear w->f (24 bytes per particle, from memory at that size:
                             * docs/performance.md) */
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

typedef struct dem_world {
    /* Particles. */
    int n, cap;
    dem_body *b;
    dem_force *f;
    int f_zero;             /* every w->f is zero: the last step left it so (f_consume);
                             * anything else that writes w->f clears this flag */
    int f_consume;          /* this step: forces consumed where integrated, w->f left zero
                             * (keep.forces = 0 and the row-sum loops: dem_step.c) */
    int *id;                /* stable id of the particle in each slot */
    double *theta;          /* accumulated rotation (rad) */
    double *theta_ref;      /* theta at the last frame (rotation increments) */
    double *x0, *y0;        /* positions at the last neighbour rebuild */
    int *slot_of_id;        /* inverse of id[], valid after dem_world_index_ids */

    /* Neighbour list (half list, slot order), CSR layout. */
    int *nb_start;          /* n + 1 */
    dem_nb *nb;
    int nb_n, nb_cap;
    dem_nb *nb_old;         /* previous list, for carrying history */
    int *nb_old_start;
    int nb_old_cap;
    int *perm;              /* scratch: new slot -> old slot at a rebuild */
    /* The reordering's targets, swapped with b, id, theta and theta_ref (dem_neighbor.c):
     * made at the first reordering and kept, so a rebuild neither allocates nor copies back. */
    dem_body *b_spare;
    int *id_spare;
    double *d_spare;
    int *inv_perm;          /* old slot -> new slot */
    int *cell_of, *cell_start, *cell_count;
    int n_cells_cap;
    double skin;            /* neighbour skin (m) */
    long rebuilds;
    double cell_shrink;     /* product of the cell's shrink factors since the rebuild */
    int force_rebuild;
    int reorder;            /* reorder slots along the grid at each rebuild */

    /* The force loop's plan (dem_force_plan, after each rebuild; dem_force.c explains it). */
    /* Per-entry constants (dem_contact_pair), one array per quantity, parallel to nb[]. Only
     * the ones the parameters make non-zero are kept (NULL otherwise); the rolling stiffness
     * and Fv0 follow from B in the loop. Radii changed between rebuilds (a sample growing)
     * must be announced with dem_world_radii_changed: the next step recomputes them. */
    double *pk_B, *pk_cn, *pk_ct, *pk_cr;
    int pk_cap;
    int pk_stale;
    int pk_policy;          /* DEM_PK_AUTO (default), _STORED or _FORMED: REGOLITH_PAIR_CONSTANTS */
    int pk_formed;          /* this list: no arrays, the loop forms the constants from the bodies */
    int simd;               /* DEM_SIMD_AVX512 when the CPU has it (default), or REGOLITH_SIMD=base */
    int rs_policy;          /* DEM_RS_AUTO (default), _ON or _OFF: REGOLITH_ROW_SUMS */
    int row_sums;           /* this plan: the scatter finishes rows from per-block sums (dem_rows.c) */
    unsigned char *pflag;   /* per slot: DEM_P_BAND, DEM_P_WALL */
    unsigned char *row_mk;  /* per entry p: how many rows start at p (capped at 255; more
                             * than one when rows are empty), the pair loop's way to each
                             * entry's row without a data-dependent branch (dem_rows.c) */
    int row_mk_cap;
    int threads;            /* requested threads */
    int min_per_thread;     /* below this many particles per thread, use one (default 1000):
                             * a step of a small world is shorter than the threads' handshakes */
    int plan_threads;       /* the thread count the plan below was made for (0: none) */
    int chunk[65];          /* rows [chunk[t], chunk[t + 1]) belong to thread t */
    int band_first[65];     /* band particles of thread t: band indices [band_first[t], ..[t + 1]) */
    int n_band, band_cap;
    int *band;              /* band index -> slot (slot order) */
    int *bt_start;          /* band index -> first stored position of its contributions */
    dem_force *own;         /* band index -> sum over its own row */
    int *dst;               /* per entry: stored position (contribution to a band particle) or -1 */
    int dst_cap;
    double *pair_f;         /* 3 per stored position: fx, fy, torque on the band particle */
    int pair_f_cap;
    int n_wdef, wdef_cap;
    int *wdef;              /* slots within reach of a wall (integrated after the wall forces) */
    struct dem_pool *pool;  /* persistent threads (dem_pool.h), made at the first threaded step */
    int adapt_threads;      /* 1 (default): use one thread while it is measured faster than
                             * threads (dem_step.c); 0: always threads */
    int ad_team, ad_count, ad_probing, ad_before;
    long ad_next, ad_period;
    double ad_sum, ad_mean[2];

    /* Walls. */
    int n_walls;
    dem_wall *walls;
    /* Rigid bodies (dem_body.h); none: the step is the same as without them, to the bit. */
    int n_bodies;
    struct dem_body_rigid *bodies;

    dem_cell cell;
    dem_material mat;
    dem_env env;
    dem_bookkeeping keep;
    dem_damp_frame damp_frame;
    double dt;
    long step;
    double time;

    /* Derived contact parameters (dem_world_prepare). */
    dem_contact_params pp;  /* particle-particle */
    double reach;           /* contact range beyond touching: g_cut with vdW, else 0 */
    double r_max, r_min;

    /* Blow-up detection. */
    double overlap_limit;   /* fraction of the smaller radius (0.05) */
    double ke_last;
    int ke_growth_checks;
    long ke_check_every;
    /* Rolling chatter (dem_watch.h): watched when the step is above its estimate (--unsafe or
     * a fixed [run] dt), the only way it can happen; otherwise it costs nothing. */
    int watch_rolling;
    struct dem_watch_roll *roll_watch;
    dem_status status;
    char err[320];
} dem_world;

/* Create an empty world with room for cap particles. Returns NULL when out of memory. */
dem_world *dem_world_create(int cap);
void dem_world_destroy(dem_world *w);

/* Add a disk; returns its slot or -1 (out of room). Mass from the material density:
 * m = rho pi r^2 (per metre of thickness), I = m r^2 / 2. Call dem_world_prepare after
 * changing material or adding particles. */
int dem_world_add(dem_world *w, double x, double y, double r, double vx, double vy, double wz);
/* Add a wall segment; returns its index or -1 (out of memory). */
int dem_world_add_wall(dem_world *w, double x1, double y1, double x2, double y2);

/* Recompute masses and derived contact parameters from w->mat and w->env. Must be called
 * before the first step and after changing them (e.g. the friction during sample
 * preparation). Returns 0 or -1 (out of memory; message in w->err). */
int dem_world_prepare(dem_world *w);

/* What the first step would otherwise do before its forces: build the neighbour list, plan
 * the force loop and start the threads. Optional (a step does it when due); a benchmark calls
 * it before starting the clock, as LAMMPS's "Loop time" leaves its set-up out. The results are
 * the same bits either way. Returns DEM_OK or the failure (w->err). */
dem_status dem_world_setup(dem_world *w);

/* Advance one step. Returns DEM_OK, or the blow-up or failure found (w->err says what,
 * at which step and which particle). */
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
