/* scene.h - scene files: INI-style text that a user, a test and a benchmark all share.
 *
 *   [section]            key = value     # comment          lists separated by spaces
 *
 * The INI syntax is read by inih (Debian libinih, which reports the line of a syntax
 * error); every section, key and value is validated here, and every error names the file and
 * line (or the --set override) and what is wrong. scene.c holds the table of keys with their
 * ranges; scene_print_reference prints it with the defaults as docs/scenes.md (make docs).
 */
#ifndef SCENE_H
#define SCENE_H

#include <limits.h>
#include <stddef.h>
#include <stdio.h>

#define SCENE_MAX_CONFINING 32
#define SCENE_MAX_WALLS 64
#define SCENE_MAX_RENDER 48
#define SCENE_MAX_SWEEP 64
#define SCENE_PATH 1024

typedef enum { SCENE_BIAXIAL = 0, SCENE_FREE = 1 } scene_type;
enum { SCENE_CSV = 0, SCENE_LAMMPS = 1 };
enum { SCENE_DASHPOT_RATIO = 0, SCENE_DASHPOT_MASS = 1 };

/* One [wall] section of a free scene. */
typedef struct {
    double from[2], to[2];
    double velocity[2];
    double mu;
    int rolling;
    int line;               /* where it was declared */
} scene_wall;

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
    double hamaker;         /* J */
    double micro_separation;/* m */
    double vdw_cut_fraction;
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
    /* [render] */
    scene_kv render[SCENE_MAX_RENDER];
    int n_render;
    /* [sweep] (regolith sweep): every line, raw and in order, validated by sweep_grid.c */
    scene_kv sweep[SCENE_MAX_SWEEP];
    int n_sweep;
    /* Which sections appeared (bit per section id), for type checks. */
    unsigned sections_seen;
} scene;

/* Load a scene file and apply the overrides (each "section.key=value", the n-th repeated
 * section as "wall.2.mu=0.3"), then validate. Returns 0, or -1 with a message in err that
 * names the file and line or the override. */
int scene_load(const char *path, const char *const *sets, int n_sets, scene *out, char *err,
               size_t errlen);

/* Defaults (what a missing key means); scene_load starts from these. */
void scene_defaults(scene *s);

/* A copy of s with the environment preset p applied (for [scene] compare). */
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
