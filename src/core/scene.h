/* scene.h - scene files: INI-style text that a user, a test and a benchmark all share.
 *
 *   [section]            key = value     # comment          lists separated by spaces
 *
 * The INI syntax is read by inih (Debian libinih, which reports the line of a syntax
 * error); every section, key and value is validated here, and every error names the file and
 * line (or the --set override) and what is wrong. scene_keys.c holds the table of keys with their
 * ranges; scene_print_reference prints it with the defaults as docs/scenes.md (make docs).
 */
#ifndef SCENE_H
#define SCENE_H

#include <limits.h>
#include <signal.h>
#include <stddef.h>
#include <stdio.h>

#define SCENE_MAX_CONFINING 32
#define SCENE_MAX_WALLS 64
#define SCENE_MAX_RENDER 48
#define SCENE_MAX_SWEEP 64
#define SCENE_MAX_SNAPSHOT 32
#define SCENE_PATH 1024
#define SCENE_MAX_PROBES 8
#define SCENE_MAX_CHECKS 16
#define SCENE_MAX_LIVE 12       /* knobs of a [live] section */
#define SCENE_MAX_POINTS 32     /* vertices of a [wall] points polyline or a [bed] polygon */
/* Input limits: a scene file is a page of text; a particles file holds at most
 * SCENE_MAX_PARTICLES disks (the [sample] particles maximum), each line at most 1023 bytes. */
#define SCENE_MAX_FILE_BYTES (1LL << 20)
#define SCENE_MAX_PARTICLES 50000000
#define SCENE_MAX_PARTICLES_FILE_BYTES (64LL << 30)

typedef enum { SCENE_BIAXIAL = 0, SCENE_FREE = 1 } scene_type;
enum { SCENE_CSV = 0, SCENE_LAMMPS = 1 };
enum { SCENE_DASHPOT_RATIO = 0, SCENE_DASHPOT_MASS = 1 };

/* A list of points x1 y1 x2 y2 ... ([wall] points, [bed] polygon). */
typedef struct {
    int n;                  /* points (pairs) */
    double xy[2 * SCENE_MAX_POINTS];
} scene_points;

/* One [wall] section of a free scene: a segment (from, to) or a polyline (points), expanded
 * into segments that share its mu and rolling, its velocity and its gates. */
typedef struct {
    double from[2], to[2];
    scene_points points;
    double velocity[2];
    double mu;
    int rolling;
    double remove_at;       /* s of simulated time at which the wall vanishes (-1: never) */
    double lift_at;         /* s at which the wall starts moving at lift_velocity (-1: never) */
    double lift_velocity[2];
    int line;               /* where it was declared */
} scene_wall;

/* One [probe] section (probe.h says what each type measures). */
enum {
    PROBE_FLOW,
    PROBE_FRONT,
    PROBE_HEIGHT,
    PROBE_ANGLE,
    PROBE_CRATER,
    PROBE_EJECTA,
    PROBE_BODY,
    PROBE_KINETIC
};
/* measure: crater depth, width, wall; body depth, sinkage, force, pressure, x, y, target,
 * bearing; ejecta farthest
 * and the flights' g_eff, range_per_v2, reach, speed, flights, struck (probe_ejecta.h) */
enum {
    PROBE_M_DEPTH,
    PROBE_M_WIDTH,
    PROBE_M_SINKAGE,
    PROBE_M_FORCE,
    PROBE_M_PRESSURE,
    PROBE_M_X,
    PROBE_M_Y,
    PROBE_M_WALL,
    PROBE_M_FARTHEST,
    PROBE_M_G_EFF,
    PROBE_M_RANGE_V2,
    PROBE_M_REACH,
    PROBE_M_SPEED,
    PROBE_M_FLIGHTS,
    PROBE_M_STRUCK,
    PROBE_M_FACE,           /* angle: the face between 20 % and 80 % of its height */
    PROBE_M_TARGET,         /* body: the force servo's target over its width (Pa) */
    PROBE_M_BEARING         /* body: the bearing capacity so far (probe.h) */
};
typedef struct {
    char name[32];
    int type;               /* PROBE_* */
    double from[2], to[2];  /* flow: the segment */
    int axis;               /* front: 0 +x, 1 -x, 2 +y, 3 -y */
    double above;           /* front: centres above this y; crater, ejecta: drop or rise (m) */
    double gap;             /* front: the widest empty gap inside the deposit (m; NAN: none) */
    double at;              /* height: x of the vertical (NAN: use range) */
    double range[2];        /* height band, angle, crater, ejecta: x0 x1 */
    int bins;
    double window;          /* flow: smoothing window (s) */
    double origin;          /* front, ejecta: measured from */
    long every;             /* steps between samples (0: the frame cadence) */
    int measure;            /* PROBE_M_*: crater depth or width; body any but width */
    int body;               /* body: the [body] it reads, 1-based (0: not given) */
    double settlement;      /* body, measure = bearing: the settlement criterion (m; NAN: none) */
    int line;
} scene_probe;

/* One [check]: a statistic of a probe's series (free scenes) or a quantity of each biaxial test
 * (biaxial scenes, bx_check.h) compared with an expected value after the run. */
enum {
    CHECK_FINAL,
    CHECK_MAX,
    CHECK_MIN,
    CHECK_MEAN,
    CHECK_CHANGE,
    CHECK_T95,
    CHECK_T50,
    CHECK_TDECAY
};
enum { CHECK_Q_PEAK_Q, CHECK_Q_PEAK_PHI, CHECK_Q_RESIDUAL_PHI, CHECK_Q_MAX_DILATANCY };
typedef struct {
    char name[64];
    char probe[32];
    int stat;               /* CHECK_* over [t_from, t_to] */
    double fraction;        /* tdecay: of the peak (NAN: not given, 0.02) */
    double t_from, t_to;
    int quantity;           /* biaxial: CHECK_Q_*; -1 not given */
    double
        friction_angle[2]; /* biaxial: the envelope's angle and its scatter (deg); NAN: not given */
    double cohesion[2];     /* biaxial: the envelope's cohesion and its scatter (Pa) */
    char env[16];           /* the environment: earth, moon, or "ratio" (moon over earth) */
    double expect, tolerance;   /* pass when |value - expect| <= tolerance */
    char formula[128];      /* where expect comes from, shown beside it */
    int line;
} scene_check;
enum { SCENE_BED_UNIFORM = 0, SCENE_BED_LOGNORMAL = 1 };
enum { SCENE_SETTLE_EACH = 0, SCENE_SETTLE_SHARED = 1 };

/* [bed] (free scenes): grains generated in a region and deposited under gravity until at rest
 * (scene_bed.h). */
typedef struct {
    int on;                 /* a [bed] section was given */
    double region[4];       /* xmin ymin xmax ymax (NAN: not given) */
    scene_points polygon;   /* or a polygon (n = 0: not given) */
    int distribution;       /* SCENE_BED_UNIFORM or _LOGNORMAL */
    double radius_min, radius_max;      /* m */
    double radius_median, radius_sigma; /* lognormal: median (m) and sigma of ln r */
    int count;              /* grains (0: from fill) */
    double fill;            /* or the grains' area over the region's (0: from count) */
    double settle_time;     /* s: cap on the deposition */
    double rest;            /* at rest when the mean kinetic energy per grain is below
                             * rest x m g r of the mean grain */
    double settle_damping;  /* local (Cundall) damping during the deposition only */
    double remove[4];       /* grains with centres in xmin ymin xmax ymax are removed after
                             * settling (NAN: none) */
    int settle;             /* SCENE_SETTLE_EACH or _SHARED (with [scene] compare) */
    double void_ratio;      /* the void ratio the deposit is compacted to (0: as deposited;
                             * scene_bed_compact.h) */
    double void_window[4];  /* where it is measured, xmin ymin xmax ymax (NAN: the interior) */
} scene_bed;
/* [run] gravity_ramp (free scenes): gravity rises slowly until a height probe drops, as in a
 * geotechnical centrifuge (scene_ramp.h). rate = 0: no ramp. */
typedef struct {
    double rate;            /* the gravity factor's relative rise d ln n / dt (1/s) */
    double start;           /* the factor at t = 0 (of the environment's g) */
    double hold;            /* s at the start factor before it rises */
    char probe[32];         /* the height probe whose drop is the failure */
    double drop;            /* m: the drop that counts as failure */
    double floor;           /* m: the level the wall stands on (H = the probe's first value
                             * less floor) */
    double after;           /* s the run goes on after the failure (then it ends) */
} scene_ramp;
/* One [body] section of a free scene: a rigid body acting on the grains (dem_body.h,
 * docs/building_blocks.md "Bodies"). NAN / 0 / -1 mark what was not given. */
#define SCENE_MAX_BODIES 16
#define SCENE_MAX_BODY_POINTS 64
enum { SCENE_BODY_DISK = 0, SCENE_BODY_POLYLINE = 1 };
enum { SCENE_DRIVE_VELOCITY = 0, SCENE_DRIVE_FORCE = 1, SCENE_DRIVE_FREE = 2 };
typedef struct {
    int shape;              /* -1 until given */
    double center[2], radius;
    double points[2 * SCENE_MAX_BODY_POINTS];
    int n_points;           /* vertices; repeated points lines append */
    double density, mass;   /* 0: not given (density then the grains') */
    int rotation;           /* -1: the shape's default (disk on, polyline off) */
    int drive;
    double velocity[2], spin, start;
    double load, pressure, gain, max_speed;
    double load_rate, pressure_rate; /* force: the target's ramp (N/m/s, Pa/s); 0: constant */
    double press_depth, hold, lift_speed; /* the schedule (dem_body.h); 0: not given */
    double above_bed;       /* set this far above the bed under it (m); NAN: where given */
    double mu;
    int rolling, vdw;
    int line;
} scene_body;

/* A raw key of the [render] section, validated by the renderer (which the core does not
 * link). where: "file:line" or "--set render.key". */
typedef struct {
    char key[64];
    char value[256];
    char where[SCENE_PATH + 32];
} scene_kv;

typedef struct {
    char path[SCENE_PATH];  /* as given */
    char dir[SCENE_PATH];   /* its folder, for relative paths */
    /* [scene] */
    char name[64];
    scene_type type;
    unsigned long seed;
    char compare[4][16];    /* [scene] compare = earth moon: run once per environment preset */
    int n_compare;
    /* [environment] */
    char preset[16];        /* earth, moon, custom */
    double gravity[2];
    int vdw;
    int vdw_given;          /* [environment] vdw was set: every environment of compare keeps it */
    double hamaker;         /* J */
    double micro_separation;/* m */
    double vdw_cut_fraction;
    unsigned env_given;     /* SCENE_ENV_* bits: the adhesion keys the file or --set gave; with
                             * compare they hold in every environment, over its preset */
    /* [material] */
    double density, kn, ks_over_kn, mu, beta, zeta_r, zeta_n, zeta_t, rolling_damping;
    int dashpot;            /* SCENE_DASHPOT_RATIO (zeta_n, zeta_t, rolling_damping) or _MASS */
    double eta_n, eta_t_over_n, gamma_roll; /* dashpot = mass: cn = eta_n m*, ct = eta_t_over_n cn,
                                             * cr = gamma_roll R*^2 */
    double local_damping;
    int rolling;
    /* [walls] (biaxial) */
    double walls_kn, walls_mu;
    /* [sample] (biaxial) */
    int particles;
    double radius_min, radius_max, void_ratio, aspect;
    int prepare_vdw;          /* van der Waals during growth and compaction (on) */
    char sample_from[SCENE_PATH]; /* [sample] from: a saved sample (bx_sample.h) in place of a
                                   * preparation, resolved against dir ("": prepare) */
    /* [biaxial] */
    double confining[SCENE_MAX_CONFINING];
    int n_confining;
    double strain_rate, max_axial_strain, servo_gain;
    /* [run] */
    double dt_safety, duration, coordination;
    long output_every;
    int threads;
    /* [particles] (free) */
    char particles_file[SCENE_PATH]; /* resolved against dir */
    int particles_format;   /* SCENE_CSV or SCENE_LAMMPS */
    int replicate[2];       /* copies of the set along x and y (periodic cells) */
    /* [cell] (free): a periodic, affinely deforming rectangular cell */
    int periodic;
    double cell_size[2];    /* 0 0: from the LAMMPS data file's box */
    double cell_rate[2];    /* true strain rates d ln L / dt (1/s); pure shear: -r r */
    /* [run] dt: a fixed time step (0: dt_safety x the critical estimate) */
    double dt_fixed;
    int trajectory;         /* [run] trajectory = on | off (free scenes) */
    double overlap_limit;   /* [run] overlap that counts as a blow-up, fraction of a radius */
    /* [wall] (free, repeatable) */
    scene_wall walls[SCENE_MAX_WALLS];
    int n_walls;
    /* [probe], [check] (free, repeatable) */
    scene_probe probes[SCENE_MAX_PROBES];
    int n_probes;
    scene_check checks[SCENE_MAX_CHECKS];
    int n_checks;
    /* [bed] (free) */
    scene_bed bed;
    /* [run] gravity_ramp (free) */
    scene_ramp ramp;
    /* [body] (free, repeatable) */
    scene_body bodies[SCENE_MAX_BODIES];
    int n_bodies;
    /* [render] */
    scene_kv render[SCENE_MAX_RENDER];
    int n_render;
    /* [sweep] (regolith sweep): every line, raw and in order, validated by sweep_grid.c */
    scene_kv sweep[SCENE_MAX_SWEEP];
    int n_sweep;
    /* [run] checkpoint_every: a state file (io_state.h) every checkpoint_steps steps, or every
     * checkpoint_seconds of simulated time ("T s"); 0: only on Ctrl-C */
    long checkpoint_steps;
    double checkpoint_seconds;
    /* [output] (any scene): the ParaView series (io_vtk.h) every vtk_every steps
     * (0: output_every) */
    int vtk;
    long vtk_every;
    /* [snapshot]: the overrides of the scene's tiny variant (render snapshots in make test), raw
     * "section.key" = value, in order */
    scene_kv snapshot[SCENE_MAX_SNAPSHOT];
    int n_snapshot;
    /* [live]: the knobs `regolith live` offers a class, raw "section.key" = "range | label",
     * in order (scene_live.h) */
    scene_kv live[SCENE_MAX_LIVE];
    int n_live;
    /* Which sections appeared (bit per section id), for type checks. */
    unsigned sections_seen;
    /* Not a key: set by the program. When non-NULL and *stop is non-zero, the long loops the
     * core runs for a scene before any result exists (a bed's settling and compaction) stop
     * with an error saying so, as a signal handler's flag asks (app_signal.c). */
    const volatile sig_atomic_t *stop;
} scene;

/* Load a scene file and apply the overrides (each "section.key=value", the n-th repeated
 * section as "wall.2.mu=0.3"), then validate. Returns 0, or -1 with a message in err that
 * names the file and line or the override. */
int scene_load(const char *path, const char *const *sets, int n_sets, scene *out, char *err,
               size_t errlen);

/* Defaults (what a missing key means); scene_load starts from these. */
void scene_defaults(scene *s);

/* The scene as resolved, key by key (summary.json "scene_resolved"): key k of the key table
 * (k < scene_key_count()) into section, key and buf (n bytes), its value in s as a scene file
 * would give it, the default where the file said nothing. Keys of a repeated section ([wall],
 * [probe], [check]: scene_key_repeated) are read from its instance `index`
 * (0 .. scene_key_instances - 1); -1 for a k or index out of range. */
size_t scene_key_count(void);
int scene_key_repeated(size_t k);
int scene_key_instances(const scene *s, size_t k);
int scene_key_resolved(const scene *s, size_t k, int index, const char **section, const char **key,
                       char *buf, size_t n);

enum {
    SCENE_ENV_VDW = 1,
    SCENE_ENV_HAMAKER = 2,
    SCENE_ENV_MICRO_SEPARATION = 4,
    SCENE_ENV_CUT_FRACTION = 8
};

/* A copy of s with the environment preset p applied (for [scene] compare), then the adhesion
 * keys s was given (env_given): `compare = earth moon` with `vdw = off` is both gravities
 * without adhesion. */
void scene_with_preset(const scene *s, const char *p, scene *out);

/* Particles of a free scene: CSV with header x,y,r,vx,vy,omega, or the atoms of a LAMMPS
 * data file (atom_style sphere: id type diameter density x y z ...; ordered by id, with the
 * file's box). */
typedef struct {
    int n;
    double *x, *y, *r, *vx, *vy, *omega;
    int has_box;
    double box[4];          /* xlo xhi ylo yhi of a LAMMPS file */
} scene_particles;

int scene_particles_load(const char *path, scene_particles *p, char *err, size_t errlen);
int scene_particles_load_lammps(const char *path, scene_particles *p, char *err, size_t errlen);
/* Load what s names (format and replication applied; LAMMPS positions shifted so the box
 * starts at 0 0). */
int scene_particles_for(const scene *s, scene_particles *p, char *err, size_t errlen);
void scene_particles_free(scene_particles *p);

/* The calibrated micro-separation of the moon preset (m). */
extern const double scene_moon_micro_separation;

/* The scene reference in Markdown (docs/scenes.md): every section and key of the table the
 * parser validates against, with its type, default, range and meaning. */
void scene_print_reference(FILE *out);

#endif
