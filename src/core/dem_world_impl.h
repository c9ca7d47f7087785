/* dem_world_impl.h - the world's private state: the struct behind the opaque dem_world of
 * dem_world.h, the neighbour-list entry and the force loop's plan. Included only by the
 * core (src/core); every other module uses the world through dem_world.h's functions, so the
 * layout below can change (a field reordered for the cache, a plan array added) without any
 * of them noticing. tools/check_private.sh, run by `make test`, fails when a file outside
 * src/core includes this header or a core header that includes it.
 *
 * State is kept in three kinds:
 *   - parameters (dem_material, dem_env, dt): set up front, changed only between steps;
 *   - per-particle state in contiguous arrays indexed by particle slot: hot state (the 64-byte
 *     dem_body read by the force loop and the integrator), forces, and cold bookkeeping
 *     (id, theta, reference positions). Slots are reordered along the cell grid at neighbour
 *     rebuilds for memory locality; id[] keeps each particle's stable identity;
 *   - per-contact history (tangential force, rolling moment) stored beside the neighbour
 *     list entry of the ordered pair (i < j by slot) and carried across rebuilds.
 */
#ifndef DEM_WORLD_IMPL_H
#define DEM_WORLD_IMPL_H

#include "dem_world.h"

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

/* The mean flow that local damping measures velocities against: v_ref = (rate_x (x - cx),
 * rate_y (y - cy)). A sample deformed by moving walls flows with its boundaries; damping the
 * absolute velocity would brake that flow itself, a drag that grows with the loading rate and
 * reads as false strength (docs/model.md). Damping v - v_ref removes only the grains' own
 * fluctuations. */
typedef struct {
    int on;
    double cx, cy, rate_x, rate_y;
} dem_damp_frame;

struct dem_world {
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
    int simd; /* DEM_SIMD_AVX512 when the CPU has it (default), or REGOLITH_SIMD=base */
    int rs_policy;          /* DEM_RS_AUTO (default), _ON or _OFF: REGOLITH_ROW_SUMS */
    int row_sums; /* this plan: the scatter finishes rows from per-block sums (dem_rows.c) */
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
    int band_first[65]; /* band particles of thread t: band indices [band_first[t], ..[t + 1]) */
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
};

#endif
