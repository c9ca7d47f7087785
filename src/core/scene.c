/* scene.c - reading and validating scene files (see scene.h).
 *
 * inih does the INI syntax. Two things it cannot do as Debian builds it are done in the
 * line reader we hand it: counting lines (so a bad key or value is reported with its line)
 * and noticing each "[wall]" header (so repeated sections are told apart). The reader also
 * strips "#" comments, which this build of inih only recognises at the start of a line.
 */
#include "scene.h"
#include "scene_suggest.h"

#include <ctype.h>
#include <errno.h>
#include <ini.h>
#include <math.h>
#include <stdarg.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

/* The moon preset's micro-separation D, calibrated so that the default lunar material's
 * Mohr-Coulomb envelope falls in Table 1's 0-30 cm row (docs/model.md, "Calibration"). */
const double scene_moon_micro_separation = 10e-9;

enum { S_SCENE, S_ENV, S_MATERIAL, S_WALLS, S_SAMPLE, S_BIAXIAL, S_RUN, S_PARTICLES, S_WALL,
       S_RENDER, S_CELL, S_SWEEP, S_COUNT };
static const char *const section_names[S_COUNT] = {
    "scene", "environment", "material", "walls", "sample", "biaxial", "run", "particles", "wall",
    "render", "cell", "sweep"};

typedef enum { K_DOUBLE, K_INT, K_LONG, K_ULONG, K_ONOFF, K_NAME, K_TYPE, K_PRESET, K_VEC2,
               K_LIST, K_PATH, K_FORMAT, K_IVEC2, K_COMPARE, K_DASHPOT } ktype;

/* Range flags: the value must be > lo (GT) or >= lo (GE), and <= hi. */
enum { GE = 0, GT = 1 };

typedef struct {
    int sec;
    const char *key;
    ktype type;
    size_t off;
    int lo_kind;
    double lo, hi;
    const char *unit;
} keydef;

#define SO(f) offsetof(scene, f)
#define WO(f) offsetof(scene_wall, f)
static const keydef keys[] = {
    {S_SCENE, "name", K_NAME, SO(name), GE, 0, 0, ""},
    {S_SCENE, "type", K_TYPE, SO(type), GE, 0, 0, ""},
    {S_SCENE, "seed", K_ULONG, SO(seed), GE, 0, 0, ""},
    {S_SCENE, "compare", K_COMPARE, SO(compare), GE, 0, 0, ""},
    {S_ENV, "preset", K_PRESET, SO(preset), GE, 0, 0, ""},
    {S_ENV, "gravity", K_VEC2, SO(gravity), GE, -1e4, 1e4, "m/s^2"},
    {S_ENV, "vdw", K_ONOFF, SO(vdw), GE, 0, 0, ""},
    {S_ENV, "hamaker", K_DOUBLE, SO(hamaker), GE, 0, 1e-15, "J"},
    {S_ENV, "micro_separation", K_DOUBLE, SO(micro_separation), GT, 0, 1e-3, "m"},
    {S_ENV, "vdw_cut_fraction", K_DOUBLE, SO(vdw_cut_fraction), GT, 0, 0.5, ""},
    {S_MATERIAL, "density", K_DOUBLE, SO(density), GT, 0, 1e6, "kg/m^3"},
    {S_MATERIAL, "kn", K_DOUBLE, SO(kn), GT, 0, 1e15, "N/m per m"},
    {S_MATERIAL, "ks_over_kn", K_DOUBLE, SO(ks_over_kn), GE, 0, 10, ""},
    {S_MATERIAL, "mu", K_DOUBLE, SO(mu), GE, 0, 10, ""},
    {S_MATERIAL, "beta", K_DOUBLE, SO(beta), GE, 0, 10, ""},
    {S_MATERIAL, "zeta_r", K_DOUBLE, SO(zeta_r), GE, 0, 100, ""},
    {S_MATERIAL, "zeta_n", K_DOUBLE, SO(zeta_n), GE, 0, 10, ""},
    {S_MATERIAL, "zeta_t", K_DOUBLE, SO(zeta_t), GE, 0, 10, ""},
    {S_MATERIAL, "rolling_damping", K_DOUBLE, SO(rolling_damping), GE, 0, 10, ""},
    {S_MATERIAL, "dashpot", K_DASHPOT, SO(dashpot), GE, 0, 0, ""},
    {S_MATERIAL, "eta_n", K_DOUBLE, SO(eta_n), GE, 0, 1e9, "1/s"},
    {S_MATERIAL, "eta_t_over_n", K_DOUBLE, SO(eta_t_over_n), GE, 0, 10, ""},
    {S_MATERIAL, "gamma_roll", K_DOUBLE, SO(gamma_roll), GE, 0, 1e9, "N s/m per m"},
    {S_MATERIAL, "local_damping", K_DOUBLE, SO(local_damping), GE, 0, 0.99, ""},
    {S_MATERIAL, "rolling", K_ONOFF, SO(rolling), GE, 0, 0, ""},
    {S_WALLS, "kn", K_DOUBLE, SO(walls_kn), GT, 0, 1e15, "N/m per m"},
    {S_WALLS, "mu", K_DOUBLE, SO(walls_mu), GE, 0, 10, ""},
    {S_SAMPLE, "particles", K_INT, SO(particles), GE, 4, 5e7, ""},
    {S_SAMPLE, "radius_min", K_DOUBLE, SO(radius_min), GT, 0, 10, "m"},
    {S_SAMPLE, "radius_max", K_DOUBLE, SO(radius_max), GT, 0, 10, "m"},
    {S_SAMPLE, "void_ratio", K_DOUBLE, SO(void_ratio), GT, 0, 5, ""},
    {S_SAMPLE, "aspect", K_DOUBLE, SO(aspect), GT, 0.1, 10, ""},
    {S_SAMPLE, "prepare_vdw", K_ONOFF, SO(prepare_vdw), GE, 0, 0, ""},
    {S_BIAXIAL, "confining", K_LIST, SO(confining), GT, 0, 1e9, "Pa"},
    {S_BIAXIAL, "strain_rate", K_DOUBLE, SO(strain_rate), GT, 0, 1e6, "1/s"},
    {S_BIAXIAL, "max_axial_strain", K_DOUBLE, SO(max_axial_strain), GT, 0, 0.6, ""},
    {S_BIAXIAL, "servo_gain", K_DOUBLE, SO(servo_gain), GT, 0, 2, ""},
    {S_RUN, "dt_safety", K_DOUBLE, SO(dt_safety), GT, 0, 100, ""},
    {S_RUN, "duration", K_DOUBLE, SO(duration), GT, 0, 1e6, "s"},
    {S_RUN, "output_every", K_LONG, SO(output_every), GE, 1, 1e12, "steps"},
    {S_RUN, "threads", K_INT, SO(threads), GE, 1, 64, ""},
    {S_RUN, "coordination", K_DOUBLE, SO(coordination), GE, 1, 12, ""},
    {S_PARTICLES, "file", K_PATH, SO(particles_file), GE, 0, 0, ""},
    {S_PARTICLES, "format", K_FORMAT, SO(particles_format), GE, 0, 0, ""},
    {S_PARTICLES, "replicate", K_IVEC2, SO(replicate), GE, 1, 1000, ""},
    {S_CELL, "periodic", K_ONOFF, SO(periodic), GE, 0, 0, ""},
    {S_CELL, "size", K_VEC2, SO(cell_size), GE, 0, 1e6, "m"},
    {S_CELL, "strain_rate", K_VEC2, SO(cell_rate), GE, -1e6, 1e6, "1/s"},
    {S_RUN, "dt", K_DOUBLE, SO(dt_fixed), GT, 0, 1, "s"},
    {S_RUN, "trajectory", K_ONOFF, SO(trajectory), GE, 0, 0, ""},
    {S_RUN, "overlap_limit", K_DOUBLE, SO(overlap_limit), GT, 0, 1, ""},
    {S_WALL, "from", K_VEC2, WO(from), GE, -1e9, 1e9, "m"},
    {S_WALL, "to", K_VEC2, WO(to), GE, -1e9, 1e9, "m"},
    {S_WALL, "velocity", K_VEC2, WO(velocity), GE, -1e6, 1e6, "m/s"},
    {S_WALL, "mu", K_DOUBLE, WO(mu), GE, 0, 10, ""},
    {S_WALL, "rolling", K_ONOFF, WO(rolling), GE, 0, 0, ""},
};
#define N_KEYS (sizeof keys / sizeof keys[0])

void scene_defaults(scene *s) {
    memset(s, 0, sizeof *s);
    snprintf(s->name, sizeof s->name, "scene");
    s->type = SCENE_BIAXIAL;
    s->seed = 1;
    snprintf(s->preset, sizeof s->preset, "earth");
    s->gravity[1] = -9.81;
    s->vdw = 0;
    s->hamaker = 4.3e-20;
    s->micro_separation = scene_moon_micro_separation;
    s->vdw_cut_fraction = 0.01;
    s->density = 3100.0;
    s->kn = 1e8;
    s->ks_over_kn = 0.5;
    s->mu = 0.8;               /* the calibrated lunar material (docs/model.md, "Calibration") */
    s->beta = 2.0;
    s->zeta_r = 1.0;
    s->zeta_n = 0.0;
    s->zeta_t = 0.0;
    s->rolling_damping = 0.0;
    s->dashpot = SCENE_DASHPOT_RATIO;
    s->eta_n = s->eta_t_over_n = s->gamma_roll = 0.0;
    s->local_damping = 0.1;
    s->rolling = 1;
    s->walls_kn = 1e8;
    s->walls_mu = 0.0;
    s->particles = 2000;
    s->radius_min = 0.2e-3;
    s->radius_max = 0.4e-3;
    s->void_ratio = 0.23;
    s->aspect = 2.0;
    s->prepare_vdw = 1;
    s->confining[0] = 10e3;
    s->n_confining = 1;
    s->strain_rate = 1.0;
    s->max_axial_strain = 0.15;
    s->servo_gain = 0.8;
    s->dt_safety = 0.2;
    s->duration = 0.01;
    s->coordination = 4.0;
    s->output_every = 1000;
    s->threads = 1;
    s->replicate[0] = s->replicate[1] = 1;
    s->trajectory = 1;
    s->overlap_limit = 0.05;
}

/* Environment presets (docs/model.md). Keys given after a preset override it. */
static int apply_preset(scene *s, const char *v) {
    if (!strcmp(v, "earth")) {
        s->gravity[0] = 0.0;
        s->gravity[1] = -9.81;
        s->vdw = 0;
    } else if (!strcmp(v, "moon")) {
        s->gravity[0] = 0.0;
        s->gravity[1] = -1.62;
        s->vdw = 1;
        s->hamaker = 4.3e-20;
        s->micro_separation = scene_moon_micro_separation;
    } else if (strcmp(v, "custom")) {
        return -1;
    }
    snprintf(s->preset, sizeof s->preset, "%s", v);
    return 0;
}

void scene_with_preset(const scene *s, const char *p, scene *out) {
    *out = *s;
    apply_preset(out, p);
}

/* --- the parse state ------------------------------------------------------------------ */

typedef struct {
    scene *s;
    const char *file;       /* for messages */
    FILE *fp;
    int line;               /* line the reader last returned */
    int wall_index;         /* index of the current [wall] section, -1 before any */
    char where[SCENE_PATH + 64];
    char err[1024];
    int failed;
} parse_ctx;

static void fail_at(parse_ctx *p, const char *fmt, ...) __attribute__((format(printf, 2, 3)));
static void fail_at(parse_ctx *p, const char *fmt, ...) {
    if (p->failed) return;
    p->failed = 1;
    char msg[800];
    va_list ap;
    va_start(ap, fmt);
    vsnprintf(msg, sizeof msg, fmt, ap);
    va_end(ap);
    snprintf(p->err, sizeof p->err, "%s: %s", p->where, msg);
}

static int find_section(const char *name) {
    for (int i = 0; i < S_COUNT; i++)
        if (!strcmp(section_names[i], name)) return i;
    return -1;
}

static void list_keys(int sec, char *buf, size_t n) {
    buf[0] = 0;
    size_t used = 0;
    for (size_t k = 0; k < N_KEYS; k++) {
        if (keys[k].sec != sec) continue;
        used += (size_t)snprintf(buf + used, used < n ? n - used : 0, "%s%s", used ? ", " : "", keys[k].key);
        if (used >= n) break;
    }
}

static void suggest(const char *word, const char *const *cands, int nc, char *buf, size_t n) {
    int best = 3;
    buf[0] = 0;
    for (int i = 0; i < nc; i++) {
        int d = scene_edit_distance(word, cands[i]);
        if (d < best) {
            best = d;
            snprintf(buf, n, " (did you mean '%s'?)", cands[i]);
        }
    }
}

static int parse_double(const char *v, double *out) {
    char *end;
    errno = 0;
    double d = strtod(v, &end);
    while (isspace((unsigned char)*end)) end++;
    if (end == v || *end || errno == ERANGE || !isfinite(d)) return -1;
    *out = d;
    return 0;
}

static const char *range_text(const keydef *k, char *buf, size_t n) {
    if (k->lo_kind == GT)
        snprintf(buf, n, "must be > %g and <= %g%s%s", k->lo, k->hi, *k->unit ? " " : "", k->unit);
    else
        snprintf(buf, n, "must be between %g and %g%s%s", k->lo, k->hi, *k->unit ? " " : "", k->unit);
    return buf;
}

static int in_range(const keydef *k, double d) {
    if (k->lo_kind == GT ? !(d > k->lo) : !(d >= k->lo)) return 0;
    return d <= k->hi;
}

static void set_value(parse_ctx *p, int sec, const char *name, const char *value) {
    scene *s = p->s;
    if (sec == S_SWEEP) {
        /* Raw, every line in order (a key may repeat): `regolith sweep` validates them
         * (src/sweep/sweep_grid.c); other commands ignore the section. */
        if (s->n_sweep >= SCENE_MAX_SWEEP) {
            fail_at(p, "too many lines in [sweep] (at most %d)", SCENE_MAX_SWEEP);
            return;
        }
        scene_kv *kv = &s->sweep[s->n_sweep++];
        snprintf(kv->key, sizeof kv->key, "%s", name);
        snprintf(kv->value, sizeof kv->value, "%s", value);
        snprintf(kv->where, sizeof kv->where, "%s", p->where);
        return;
    }
    if (sec == S_RENDER) {
        /* Raw: the renderer validates. A repeated key replaces the earlier value. */
        int i;
        for (i = 0; i < s->n_render; i++)
            if (!strcmp(s->render[i].key, name)) break;
        if (i == s->n_render) {
            if (s->n_render >= SCENE_MAX_RENDER) {
                fail_at(p, "too many keys in [render] (at most %d)", SCENE_MAX_RENDER);
                return;
            }
            s->n_render++;
        }
        snprintf(s->render[i].key, sizeof s->render[i].key, "%s", name);
        snprintf(s->render[i].value, sizeof s->render[i].value, "%s", value);
        snprintf(s->render[i].where, sizeof s->render[i].where, "%s", p->where);
        return;
    }
    const keydef *k = NULL;
    const char *cands[64];
    int nc = 0;
    for (size_t i = 0; i < N_KEYS; i++) {
        if (keys[i].sec != sec) continue;
        if (nc < 64) cands[nc++] = keys[i].key;
        if (!strcmp(keys[i].key, name)) k = &keys[i];
    }
    if (!k) {
        char sug[96], all[600];
        suggest(name, cands, nc, sug, sizeof sug);
        list_keys(sec, all, sizeof all);
        fail_at(p, "unknown key '%s' in [%s]%s; the keys of [%s] are: %s", name, section_names[sec],
                sug, section_names[sec], all);
        return;
    }
    char *base = sec == S_WALL ? (char *)&s->walls[p->wall_index] : (char *)s;
    void *dst = base + k->off;
    char rt[160];
    double d;
    switch (k->type) {
    case K_DOUBLE:
        if (parse_double(value, &d)) {
            fail_at(p, "[%s] %s = '%s' is not a number", section_names[sec], name, value);
            return;
        }
        if (!in_range(k, d)) {
            fail_at(p, "[%s] %s = %g is out of range: %s", section_names[sec], name, d, range_text(k, rt, sizeof rt));
            return;
        }
        *(double *)dst = d;
        break;
    case K_INT:
    case K_LONG:
    case K_ULONG: {
        char *end;
        errno = 0;
        long long v = strtoll(value, &end, 10);
        while (isspace((unsigned char)*end)) end++;
        if (end == value || *end || errno == ERANGE) {
            fail_at(p, "[%s] %s = '%s' is not a whole number", section_names[sec], name, value);
            return;
        }
        if (k->type != K_ULONG && !in_range(k, (double)v)) {
            fail_at(p, "[%s] %s = %lld is out of range: %s", section_names[sec], name, v, range_text(k, rt, sizeof rt));
            return;
        }
        if (k->type == K_ULONG && v < 0) {
            fail_at(p, "[%s] %s = %lld must not be negative", section_names[sec], name, v);
            return;
        }
        if (k->type == K_INT) *(int *)dst = (int)v;
        else if (k->type == K_LONG) *(long *)dst = (long)v;
        else *(unsigned long *)dst = (unsigned long)v;
        break;
    }
    case K_ONOFF:
        if (!strcmp(value, "on") || !strcmp(value, "yes") || !strcmp(value, "true") || !strcmp(value, "1"))
            *(int *)dst = 1;
        else if (!strcmp(value, "off") || !strcmp(value, "no") || !strcmp(value, "false") || !strcmp(value, "0"))
            *(int *)dst = 0;
        else
            fail_at(p, "[%s] %s = '%s': expected on or off", section_names[sec], name, value);
        break;
    case K_NAME: {
        size_t len = strlen(value);
        if (len == 0 || len >= sizeof s->name) {
            fail_at(p, "[%s] %s must be 1 to %zu characters", section_names[sec], name, sizeof s->name - 1);
            return;
        }
        for (const char *c = value; *c; c++)
            if (!isalnum((unsigned char)*c) && *c != '_' && *c != '-' && *c != '.') {
                fail_at(p, "[%s] %s = '%s': use letters, digits, '_', '-' and '.' only (it names the output folder)",
                        section_names[sec], name, value);
                return;
            }
        snprintf(s->name, sizeof s->name, "%s", value);
        break;
    }
    case K_TYPE:
        if (!strcmp(value, "biaxial")) s->type = SCENE_BIAXIAL;
        else if (!strcmp(value, "free")) s->type = SCENE_FREE;
        else fail_at(p, "[scene] type = '%s': expected biaxial or free", value);
        break;
    case K_PRESET:
        if (apply_preset(s, value)) fail_at(p, "[environment] preset = '%s': expected earth, moon or custom", value);
        break;
    case K_VEC2: {
        double a, b;
        char extra;
        char tmp[256];
        snprintf(tmp, sizeof tmp, "%s", value);
        char *sp = tmp;
        char *t1 = strtok(sp, " \t"), *t2 = strtok(NULL, " \t"), *t3 = strtok(NULL, " \t");
        (void)extra;
        if (!t1 || !t2 || t3 || parse_double(t1, &a) || parse_double(t2, &b)) {
            fail_at(p, "[%s] %s = '%s': expected two numbers (x y)", section_names[sec], name, value);
            return;
        }
        if (!in_range(k, a) || !in_range(k, b)) {
            fail_at(p, "[%s] %s = '%s' is out of range: %s", section_names[sec], name, value, range_text(k, rt, sizeof rt));
            return;
        }
        ((double *)dst)[0] = a;
        ((double *)dst)[1] = b;
        break;
    }
    case K_LIST: {
        char tmp[256];
        snprintf(tmp, sizeof tmp, "%s", value);
        int n = 0;
        for (char *t = strtok(tmp, " \t,"); t; t = strtok(NULL, " \t,")) {
            if (n >= SCENE_MAX_CONFINING) {
                fail_at(p, "[%s] %s: at most %d values", section_names[sec], name, SCENE_MAX_CONFINING);
                return;
            }
            if (parse_double(t, &d)) {
                fail_at(p, "[%s] %s: '%s' is not a number", section_names[sec], name, t);
                return;
            }
            if (!in_range(k, d)) {
                fail_at(p, "[%s] %s: %g is out of range: %s", section_names[sec], name, d, range_text(k, rt, sizeof rt));
                return;
            }
            s->confining[n++] = d;
        }
        if (n == 0) {
            fail_at(p, "[%s] %s: give one or more stresses in Pa", section_names[sec], name);
            return;
        }
        s->n_confining = n;
        break;
    }
    case K_COMPARE: {
        char tmp[256];
        snprintf(tmp, sizeof tmp, "%s", value);
        int n = 0;
        for (char *t = strtok(tmp, " \t,"); t; t = strtok(NULL, " \t,")) {
            if (strcmp(t, "earth") && strcmp(t, "moon")) {
                fail_at(p, "[scene] compare: '%s' is not an environment preset (earth or moon)", t);
                return;
            }
            if (n >= 4) {
                fail_at(p, "[scene] compare: at most 4 environments");
                return;
            }
            snprintf(s->compare[n++], sizeof s->compare[0], "%s", t);
        }
        s->n_compare = n;
        break;
    }
    case K_DASHPOT:
        if (!strcmp(value, "ratio")) s->dashpot = SCENE_DASHPOT_RATIO;
        else if (!strcmp(value, "mass")) s->dashpot = SCENE_DASHPOT_MASS;
        else fail_at(p, "[%s] %s = '%s': expected ratio (c = 2 zeta sqrt(m* k)) or mass (c = eta m*)",
                     section_names[sec], name, value);
        break;
    case K_FORMAT:
        if (!strcmp(value, "csv")) s->particles_format = SCENE_CSV;
        else if (!strcmp(value, "lammps")) s->particles_format = SCENE_LAMMPS;
        else fail_at(p, "[%s] %s = '%s': expected csv or lammps", section_names[sec], name, value);
        break;
    case K_IVEC2: {
        long a, b;
        char extra[2];
        if (sscanf(value, "%ld %ld %1s", &a, &b, extra) != 2 || !in_range(k, (double)a) || !in_range(k, (double)b)) {
            fail_at(p, "[%s] %s = '%s': expected two whole numbers from %g to %g", section_names[sec], name,
                    value, k->lo, k->hi);
            return;
        }
        ((int *)dst)[0] = (int)a;
        ((int *)dst)[1] = (int)b;
        break;
    }
    case K_PATH:
        if (!*value) {
            fail_at(p, "[%s] %s is empty", section_names[sec], name);
            return;
        }
        if (value[0] == '/')
            snprintf(s->particles_file, sizeof s->particles_file, "%s", value);
        else
            snprintf(s->particles_file, sizeof s->particles_file, "%s/%s", s->dir, value);
        {
            size_t l = strlen(value);
            if (l > 5 && !strcmp(value + l - 5, ".data")) s->particles_format = SCENE_LAMMPS;
        }
        break;
    }
}

/* inih calls this for every key = value. */
static int on_key(void *user, const char *section, const char *name, const char *value) {
    parse_ctx *p = user;
    if (p->failed) return 1;
    snprintf(p->where, sizeof p->where, "%s:%d", p->file, p->line);
    if (!*section) {
        fail_at(p, "'%s' comes before any [section]", name);
        return 1;
    }
    int sec = find_section(section); /* known: the reader checked every header */
    if (sec < 0) return 1;
    set_value(p, sec, name, value);
    return 1;
}

/* The line reader: counts lines, strips '#' comments and leading blanks, and checks each
 * section header (so an unknown or empty section is reported, and [wall] sections count). */
static char *reader(char *str, int num, void *stream) {
    parse_ctx *p = stream;
    if (!fgets(str, num, p->fp)) return NULL;
    p->line++;
    size_t len = strlen(str);
    if (len == (size_t)num - 1 && str[len - 1] != '\n' && !p->failed) {
        snprintf(p->where, sizeof p->where, "%s:%d", p->file, p->line);
        fail_at(p, "line too long (at most %d characters)", num - 2);
    }
    char *hash = strchr(str, '#');
    if (hash) {
        hash[0] = '\n';
        hash[1] = 0;
    }
    char *q = str;
    while (*q == ' ' || *q == '\t') q++;
    if (q != str) memmove(str, q, strlen(q) + 1);
    if (str[0] == '[' && !p->failed) {
        char name[64];
        const char *close = strchr(str, ']');
        size_t n = close ? (size_t)(close - str - 1) : 0;
        snprintf(p->where, sizeof p->where, "%s:%d", p->file, p->line);
        if (!close || n == 0 || n >= sizeof name) {
            fail_at(p, "a section header looks like [name]");
            return str;
        }
        memcpy(name, str + 1, n);
        name[n] = 0;
        int sec = find_section(name);
        if (sec < 0) {
            char sug[96];
            suggest(name, section_names, S_COUNT, sug, sizeof sug);
            fail_at(p, "unknown section [%s]%s", name, sug);
            return str;
        }
        p->s->sections_seen |= 1u << sec;
        if (sec == S_WALL) {
            if (p->s->n_walls >= SCENE_MAX_WALLS) {
                fail_at(p, "too many [wall] sections (at most %d)", SCENE_MAX_WALLS);
                return str;
            }
            p->wall_index = p->s->n_walls++;
            scene_wall *w = &p->s->walls[p->wall_index];
            memset(w, 0, sizeof *w);
            w->mu = 0.5;
            w->rolling = 1;
            w->from[0] = NAN;
            w->to[0] = NAN;
            w->line = p->line;
        }
    }
    return str;
}

/* One override "section.key=value" or "wall.N.key=value". */
static void apply_set(parse_ctx *p, const char *set) {
    snprintf(p->where, sizeof p->where, "--set %s", set);
    const char *eq = strchr(set, '=');
    const char *dot = strchr(set, '.');
    if (!eq || !dot || dot > eq) {
        fail_at(p, "expected section.key=value");
        return;
    }
    char sec_name[64], key[64], value[256];
    size_t ls = (size_t)(dot - set);
    if (ls >= sizeof sec_name) ls = sizeof sec_name - 1;
    memcpy(sec_name, set, ls);
    sec_name[ls] = 0;
    const char *k0 = dot + 1;
    int sec = find_section(sec_name);
    if (sec < 0) {
        char sug[96];
        suggest(sec_name, section_names, S_COUNT, sug, sizeof sug);
        fail_at(p, "unknown section '%s'%s", sec_name, sug);
        return;
    }
    if (sec == S_WALL) {
        char *end;
        long idx = strtol(k0, &end, 10);
        if (end == k0 || *end != '.') {
            fail_at(p, "a wall override names the wall: wall.N.key=value (N from 1)");
            return;
        }
        if (idx < 1 || idx > p->s->n_walls) {
            fail_at(p, "there is no wall %ld (the scene has %d [wall] sections)", idx, p->s->n_walls);
            return;
        }
        p->wall_index = (int)idx - 1;
        k0 = end + 1;
    }
    size_t lk = (size_t)(eq - k0);
    if (lk == 0 || lk >= sizeof key) {
        fail_at(p, "expected section.key=value");
        return;
    }
    memcpy(key, k0, lk);
    key[lk] = 0;
    snprintf(value, sizeof value, "%s", eq + 1);
    p->s->sections_seen |= 1u << sec;
    set_value(p, sec, key, value);
}

/* Checks that involve several keys, or the scene type. */
static int validate(const scene *s, const char *file, char *err, size_t n) {
    const unsigned biax = (1u << S_WALLS) | (1u << S_SAMPLE) | (1u << S_BIAXIAL);
    const unsigned fre = (1u << S_PARTICLES) | (1u << S_WALL) | (1u << S_CELL);
    for (int sec = 0; sec < S_COUNT; sec++) {
        unsigned bit = 1u << sec;
        if (!(s->sections_seen & bit)) continue;
        if (s->type == SCENE_FREE && (biax & bit))
            return snprintf(err, n, "%s: [%s] is for biaxial scenes, but [scene] type = free", file, section_names[sec]), -1;
        if (s->type == SCENE_BIAXIAL && (fre & bit))
            return snprintf(err, n, "%s: [%s] is for free scenes, but [scene] type = biaxial", file, section_names[sec]), -1;
    }
    if (s->dashpot == SCENE_DASHPOT_MASS && (s->zeta_n > 0 || s->zeta_t > 0 || s->rolling_damping > 0))
        return snprintf(err, n, "%s: [material] zeta_n, zeta_t and rolling_damping are damping ratios, for "
                        "dashpot = ratio; dashpot = mass takes eta_n, eta_t_over_n and gamma_roll", file), -1;
    if (s->dashpot == SCENE_DASHPOT_RATIO && (s->eta_n > 0 || s->eta_t_over_n > 0 || s->gamma_roll > 0))
        return snprintf(err, n, "%s: [material] eta_n, eta_t_over_n and gamma_roll need dashpot = mass "
                        "(the default, dashpot = ratio, takes zeta_n, zeta_t and rolling_damping)", file), -1;
    if (s->vdw && !(s->hamaker > 0))
        return snprintf(err, n, "%s: [environment] vdw = on needs hamaker > 0", file), -1;
    if (s->type == SCENE_BIAXIAL) {
        if (s->radius_min > s->radius_max)
            return snprintf(err, n, "%s: [sample] radius_min = %g is larger than radius_max = %g", file,
                            s->radius_min, s->radius_max), -1;
        /* No disk packing is denser than the hexagonal one, area fraction pi / sqrt(12):
         * e = (1 - 0.9069) / 0.9069 = 0.1027. Random packings stay well above it. */
        const double e_hex = (1.0 - M_PI / sqrt(12.0)) / (M_PI / sqrt(12.0));
        if (s->void_ratio <= e_hex)
            return snprintf(err, n, "%s: [sample] void_ratio = %g is impossible: no packing of disks has a "
                            "void ratio below %.4f (the hexagonal packing)", file, s->void_ratio, e_hex), -1;
        if (s->void_ratio > 1.0)
            return snprintf(err, n, "%s: [sample] void_ratio = %g is impossible: disks cannot stand in a "
                            "packing that loose (2D random packings lie between about 0.19 and 0.4)", file,
                            s->void_ratio), -1;
        for (int i = 0; i < s->n_confining; i++)
            for (int j = 0; j < i; j++)
                if (s->confining[i] == s->confining[j])
                    return snprintf(err, n, "%s: [biaxial] confining lists %g Pa twice", file, s->confining[i]), -1;
    } else {
        if (!*s->particles_file)
            return snprintf(err, n, "%s: a free scene needs [particles] file = a CSV of x,y,r,vx,vy,omega", file), -1;
        if ((s->replicate[0] > 1 || s->replicate[1] > 1) && !s->periodic)
            return snprintf(err, n, "%s: [particles] replicate needs a periodic cell ([cell] periodic = on)", file), -1;
        if (s->periodic && s->particles_format != SCENE_LAMMPS && !(s->cell_size[0] > 0 && s->cell_size[1] > 0))
            return snprintf(err, n, "%s: [cell] periodic = on needs size = lx ly (or a LAMMPS data file's box)", file), -1;
        if (!s->periodic && (s->cell_rate[0] != 0 || s->cell_rate[1] != 0))
            return snprintf(err, n, "%s: [cell] strain_rate needs periodic = on", file), -1;
        for (int i = 0; i < s->n_walls; i++) {
            const scene_wall *w = &s->walls[i];
            if (isnan(w->from[0]) || isnan(w->to[0]))
                return snprintf(err, n, "%s:%d: [wall] needs both from = x y and to = x y", file, w->line), -1;
            if (w->from[0] == w->to[0] && w->from[1] == w->to[1])
                return snprintf(err, n, "%s:%d: [wall] from and to are the same point", file, w->line), -1;
        }
    }
    return 0;
}

int scene_load(const char *path, const char *const *sets, int n_sets, scene *s, char *err,
               size_t errlen) {
    scene_defaults(s);
    snprintf(s->path, sizeof s->path, "%s", path);
    const char *slash = strrchr(path, '/');
    if (slash)
        snprintf(s->dir, sizeof s->dir, "%.*s", (int)(slash - path), path);
    else
        snprintf(s->dir, sizeof s->dir, ".");
    parse_ctx p;
    memset(&p, 0, sizeof p);
    p.s = s;
    p.file = path;
    p.wall_index = -1;
    p.fp = fopen(path, "r");
    if (!p.fp) {
        snprintf(err, errlen, "%s: cannot open the scene file: %s", path, strerror(errno));
        return -1;
    }
    int rc = ini_parse_stream(reader, &p, on_key, &p);
    fclose(p.fp);
    if (p.failed) {
        snprintf(err, errlen, "%s", p.err);
        return -1;
    }
    if (rc > 0) {
        snprintf(err, errlen, "%s:%d: syntax error: expected 'key = value', '[section]' or a # comment", path, rc);
        return -1;
    }
    if (rc < 0) {
        snprintf(err, errlen, "%s: could not read the scene file", path);
        return -1;
    }
    for (int i = 0; i < n_sets; i++) {
        apply_set(&p, sets[i]);
        if (p.failed) {
            snprintf(err, errlen, "%s", p.err);
            return -1;
        }
    }
    return validate(s, path, err, errlen);
}

/* --- particles CSV ----------------------------------------------------------------------- */

void scene_particles_free(scene_particles *p) {
    free(p->x);
    free(p->y);
    free(p->r);
    free(p->vx);
    free(p->vy);
    free(p->omega);
    memset(p, 0, sizeof *p);
}

int scene_particles_load(const char *path, scene_particles *p, char *err, size_t errlen) {
    memset(p, 0, sizeof *p);
    FILE *f = fopen(path, "r");
    if (!f) return snprintf(err, errlen, "%s: cannot open the particles file: %s", path, strerror(errno)), -1;
    char line[1024];
    int ln = 0, cap = 0, rc = -1;
    if (!fgets(line, sizeof line, f)) {
        snprintf(err, errlen, "%s: empty file; expected the header x,y,r,vx,vy,omega", path);
        goto done;
    }
    ln = 1;
    {
        char *q = line;
        while (*q == ' ') q++;
        size_t l = strlen(q);
        while (l && (q[l - 1] == '\n' || q[l - 1] == '\r' || q[l - 1] == ' ')) q[--l] = 0;
        if (strcmp(q, "x,y,r,vx,vy,omega")) {
            snprintf(err, errlen, "%s:1: the header must be x,y,r,vx,vy,omega (got '%s')", path, q);
            goto done;
        }
    }
    while (fgets(line, sizeof line, f)) {
        ln++;
        char *q = line;
        while (*q == ' ' || *q == '\t') q++;
        if (*q == '\n' || *q == '\r' || *q == 0 || *q == '#') continue;
        double v[6];
        int k = 0;
        char *save = NULL;
        for (char *t = strtok_r(q, ",\r\n", &save); t; t = strtok_r(NULL, ",\r\n", &save)) {
            if (k >= 6) break;
            while (*t == ' ') t++;
            if (parse_double(t, &v[k])) {
                snprintf(err, errlen, "%s:%d: column %d: '%s' is not a number", path, ln, k + 1, t);
                goto done;
            }
            k++;
        }
        if (k != 6) {
            snprintf(err, errlen, "%s:%d: expected 6 numbers (x,y,r,vx,vy,omega), found %d", path, ln, k);
            goto done;
        }
        if (!(v[2] > 0)) {
            snprintf(err, errlen, "%s:%d: radius r = %g must be positive", path, ln, v[2]);
            goto done;
        }
        if (p->n >= cap) {
            cap = cap ? 2 * cap : 64;
            double **arr[6] = {&p->x, &p->y, &p->r, &p->vx, &p->vy, &p->omega};
            for (int a = 0; a < 6; a++) {
                double *nb = realloc(*arr[a], (size_t)cap * sizeof(double));
                if (!nb) {
                    snprintf(err, errlen, "%s: out of memory", path);
                    goto done;
                }
                *arr[a] = nb;
            }
        }
        p->x[p->n] = v[0];
        p->y[p->n] = v[1];
        p->r[p->n] = v[2];
        p->vx[p->n] = v[3];
        p->vy[p->n] = v[4];
        p->omega[p->n] = v[5];
        p->n++;
    }
    if (p->n == 0) {
        snprintf(err, errlen, "%s: no particles (only the header)", path);
        goto done;
    }
    rc = 0;
done:
    fclose(f);
    if (rc) scene_particles_free(p);
    return rc;
}

/* --- LAMMPS data files ----------------------------------------------------------------- */

int scene_particles_load_lammps(const char *path, scene_particles *p, char *err, size_t errlen) {
    memset(p, 0, sizeof *p);
    FILE *f = fopen(path, "r");
    if (!f) return snprintf(err, errlen, "%s: cannot open the LAMMPS data file: %s", path, strerror(errno)), -1;
    char line[1024];
    int ln = 0, rc = -1;
    long natoms = -1;
    double xlo = NAN, xhi = NAN, ylo = NAN, yhi = NAN;
    int in_atoms = 0, got = 0;
    while (fgets(line, sizeof line, f)) {
        ln++;
        char *q = line;
        while (*q == ' ' || *q == '\t') q++;
        if (!in_atoms) {
            double a, b;
            long na;
            if (strstr(q, " atoms") && sscanf(q, "%ld", &na) == 1 && !strstr(q, "types")) natoms = na;
            else if (strstr(q, "xlo xhi") && sscanf(q, "%lf %lf", &a, &b) == 2) { xlo = a; xhi = b; }
            else if (strstr(q, "ylo yhi") && sscanf(q, "%lf %lf", &a, &b) == 2) { ylo = a; yhi = b; }
            else if (!strncmp(q, "Atoms", 5)) {
                if (natoms <= 0) {
                    snprintf(err, errlen, "%s:%d: Atoms section before the atom count", path, ln);
                    goto done;
                }
                if (!strstr(q, "sphere") && strstr(q, "#")) {
                    snprintf(err, errlen, "%s:%d: expected 'Atoms # sphere' (id type diameter density x y z)", path, ln);
                    goto done;
                }
                p->x = malloc((size_t)natoms * sizeof(double));
                p->y = malloc((size_t)natoms * sizeof(double));
                p->r = malloc((size_t)natoms * sizeof(double));
                p->vx = calloc((size_t)natoms, sizeof(double));
                p->vy = calloc((size_t)natoms, sizeof(double));
                p->omega = calloc((size_t)natoms, sizeof(double));
                if (!p->x || !p->y || !p->r || !p->vx || !p->vy || !p->omega) {
                    snprintf(err, errlen, "%s: out of memory for %ld atoms", path, natoms);
                    goto done;
                }
                for (long i = 0; i < natoms; i++) p->r[i] = -1;
                in_atoms = 1;
            }
            continue;
        }
        if (*q == '\n' || *q == 0) {
            if (got) break; /* the blank line after the atoms */
            continue;
        }
        long id;
        int type;
        double dia, dens, x, y, z;
        if (sscanf(q, "%ld %d %lf %lf %lf %lf %lf", &id, &type, &dia, &dens, &x, &y, &z) != 7) {
            snprintf(err, errlen, "%s:%d: expected 'id type diameter density x y z ...'", path, ln);
            goto done;
        }
        if (id < 1 || id > natoms || p->r[id - 1] >= 0 || !(dia > 0)) {
            snprintf(err, errlen, "%s:%d: atom id %ld is out of range, repeated, or has no diameter", path, ln, id);
            goto done;
        }
        p->x[id - 1] = x;
        p->y[id - 1] = y;
        p->r[id - 1] = 0.5 * dia;
        got++;
        if (got == natoms) break;
    }
    if (!in_atoms || got != natoms) {
        snprintf(err, errlen, "%s: expected %ld atoms in an 'Atoms # sphere' section, found %d", path, natoms, got);
        goto done;
    }
    if (!isfinite(xlo) || !isfinite(xhi) || !isfinite(ylo) || !isfinite(yhi) || !(xhi > xlo) || !(yhi > ylo)) {
        snprintf(err, errlen, "%s: no valid 'xlo xhi' and 'ylo yhi' box lines", path);
        goto done;
    }
    p->n = (int)natoms;
    p->has_box = 1;
    p->box[0] = xlo;
    p->box[1] = xhi;
    p->box[2] = ylo;
    p->box[3] = yhi;
    rc = 0;
done:
    fclose(f);
    if (rc) scene_particles_free(p);
    return rc;
}

int scene_particles_for(const scene *s, scene_particles *p, char *err, size_t errlen) {
    int rc = s->particles_format == SCENE_LAMMPS ? scene_particles_load_lammps(s->particles_file, p, err, errlen)
                                                 : scene_particles_load(s->particles_file, p, err, errlen);
    if (rc) return rc;
    double lx = s->cell_size[0], ly = s->cell_size[1], x0 = 0, y0 = 0;
    if (p->has_box) {
        x0 = p->box[0];
        y0 = p->box[2];
        if (!(lx > 0)) lx = p->box[1] - p->box[0];
        if (!(ly > 0)) ly = p->box[3] - p->box[2];
    }
    for (int i = 0; i < p->n; i++) {
        p->x[i] -= x0;
        p->y[i] -= y0;
    }
    const int rx = s->replicate[0], ry = s->replicate[1];
    if (rx * ry > 1) {
        long n2 = (long)p->n * rx * ry;
        scene_particles q;
        memset(&q, 0, sizeof q);
        double **dst[6] = {&q.x, &q.y, &q.r, &q.vx, &q.vy, &q.omega};
        for (int a = 0; a < 6; a++) {
            *dst[a] = malloc((size_t)n2 * sizeof(double));
            if (!*dst[a]) {
                scene_particles_free(&q);
                scene_particles_free(p);
                return snprintf(err, errlen, "out of memory replicating %ld particles", n2), -1;
            }
        }
        long k = 0;
        for (int iy = 0; iy < ry; iy++)
            for (int ix = 0; ix < rx; ix++)
                for (int i = 0; i < p->n; i++, k++) {
                    q.x[k] = p->x[i] + ix * lx;
                    q.y[k] = p->y[i] + iy * ly;
                    q.r[k] = p->r[i];
                    q.vx[k] = p->vx[i];
                    q.vy[k] = p->vy[i];
                    q.omega[k] = p->omega[i];
                }
        q.n = (int)n2;
        q.has_box = 1;
        q.box[0] = 0;
        q.box[1] = lx * rx;
        q.box[2] = 0;
        q.box[3] = ly * ry;
        scene_particles_free(p);
        *p = q;
    } else if (p->has_box) {
        p->box[0] = 0;
        p->box[1] = lx;
        p->box[2] = 0;
        p->box[3] = ly;
    } else if (lx > 0) {
        p->has_box = 1;
        p->box[0] = 0;
        p->box[1] = lx;
        p->box[2] = 0;
        p->box[3] = ly;
    }
    return 0;
}

/* --- the scene reference (docs/scenes.md) ---------------------------------------------- */

/* What each key means, for the reference. The key table above is what the parser checks; this
 * is the prose beside it. A key without a line here is printed without one, and
 * tests/test_scene.c fails when docs/scenes.md differs from what this prints. */
typedef struct {
    int sec;
    const char *key;
    const char *text;
} keydoc;

static const keydoc key_docs[] = {
    {S_SCENE, "name", "output folder name (`frames/<name>/`)"},
    {S_SCENE, "type", "`biaxial` (a sample made and sheared) or `free` (particles from a file)"},
    {S_SCENE, "seed", "random seed of the sample"},
    {S_SCENE, "compare", "run once per environment preset listed, e.g. `earth moon`: side by side"
                         " in the frames"},
    {S_ENV, "preset", "`earth` (g 9.81 m/s^2, no van der Waals), `moon` (g 1.62 m/s^2, van der "
                      "Waals with D = 10 nm) or `custom`; keys after it override it"},
    {S_ENV, "gravity", "gx gy"},
    {S_ENV, "vdw", "van der Waals attraction between grains"},
    {S_ENV, "hamaker", "Hamaker constant A"},
    {S_ENV, "micro_separation", "D: Fv0 = A B / (6 pi D^3)"},
    {S_ENV, "vdw_cut_fraction", "f: the tail ends where the plate law is f Fv0"},
    {S_MATERIAL, "density", "grain density"},
    {S_MATERIAL, "kn", "normal stiffness"},
    {S_MATERIAL, "ks_over_kn", "tangential stiffness over kn"},
    {S_MATERIAL, "mu", "interparticle friction"},
    {S_MATERIAL, "beta", "shape parameter: contact width B = beta r"},
    {S_MATERIAL, "zeta_r", "rolling cap factor: Mr <= zeta_r kn un B / 6"},
    {S_MATERIAL, "zeta_n", "normal dashpot damping ratio (`dashpot = ratio`)"},
    {S_MATERIAL, "zeta_t", "tangential dashpot damping ratio (`dashpot = ratio`)"},
    {S_MATERIAL, "rolling_damping", "rolling dashpot damping ratio (`dashpot = ratio`)"},
    {S_MATERIAL, "dashpot", "`ratio`: c = 2 zeta sqrt(m* k), the three ratios above; `mass`: c "
                            "proportional to the pair's mass (LAMMPS's `damping mass_velocity`"
                            " and `rolling sds`), the three keys below"},
    {S_MATERIAL, "eta_n", "`dashpot = mass`: normal dashpot cn = eta_n m*"},
    {S_MATERIAL, "eta_t_over_n", "`dashpot = mass`: tangential dashpot ct = eta_t_over_n cn"},
    {S_MATERIAL, "gamma_roll", "`dashpot = mass`: rolling moment gamma_roll R*^2 (wj - wi), "
                               "R* = ri rj / (ri + rj)"},
    {S_MATERIAL, "local_damping", "Cundall's non-viscous damping alpha, against the mean flow"},
    {S_MATERIAL, "rolling", "rolling resistance at all"},
    {S_WALLS, "kn", "stiffness of the platens and lateral walls"},
    {S_WALLS, "mu", "friction of the platens and lateral walls"},
    {S_SAMPLE, "particles", "number of disks"},
    {S_SAMPLE, "radius_min", "smallest radius (uniform distribution)"},
    {S_SAMPLE, "radius_max", "largest radius"},
    {S_SAMPLE, "void_ratio", "target e0 after consolidation, within 0.005; e = (A_box - A_solid) "
                             "/ A_solid"},
    {S_SAMPLE, "aspect", "height / width"},
    {S_SAMPLE, "prepare_vdw", "van der Waals while the sample is grown and compacted; `off` packs "
                              "it without adhesion, then consolidates and shears with it"},
    {S_BIAXIAL, "confining", "sigma3, one or more: one test each, one per core"},
    {S_BIAXIAL, "strain_rate", "axial strain rate (engineering)"},
    {S_BIAXIAL, "max_axial_strain", "end of the test"},
    {S_BIAXIAL, "servo_gain", "a in the servo gain G = a / (K dt)"},
    {S_RUN, "dt_safety", "fraction of the critical time step; above 1 needs `--unsafe`"},
    {S_RUN, "duration", "simulated time of a free scene"},
    {S_RUN, "output_every", "steps between history rows or trajectory frames"},
    {S_RUN, "threads", "threads per simulated world"},
    {S_RUN, "coordination", "Z in the time step estimate"},
    {S_RUN, "dt", "a fixed time step instead of dt_safety x the estimate (0: none)"},
    {S_RUN, "trajectory", "write trajectory.csv (free scenes)"},
    {S_RUN, "overlap_limit", "overlap counted as a blow-up, fraction of the smaller radius"},
    {S_PARTICLES, "file", "CSV `x,y,r,vx,vy,omega` or a LAMMPS data file (`Atoms # sphere`), "
                          "relative to the scene file"},
    {S_PARTICLES, "format", "`csv` or `lammps` (default from the extension: `.data` is LAMMPS)"},
    {S_PARTICLES, "replicate", "nx ny copies of the set (periodic cells)"},
    {S_CELL, "periodic", "a periodic rectangular cell"},
    {S_CELL, "size", "lx ly (0 0: from the LAMMPS file's box)"},
    {S_CELL, "strain_rate", "true strain rates of the cell, e.g. `-5 5` for pure shear"},
    {S_WALL, "from", "one end point (required)"},
    {S_WALL, "to", "the other end point (required)"},
    {S_WALL, "velocity", "vx vy"},
    {S_WALL, "mu", "friction against the wall"},
    {S_WALL, "rolling", "rolling resistance against the wall"},
};

static const char *key_doc(int sec, const char *key) {
    for (size_t i = 0; i < sizeof key_docs / sizeof key_docs[0]; i++)
        if (key_docs[i].sec == sec && !strcmp(key_docs[i].key, key)) return key_docs[i].text;
    return "";
}

/* A key's default as a scene file would write it; base is the defaults (a scene or a wall). */
static void default_text(const keydef *k, const scene *s, const char *base, char *buf, size_t n) {
    const void *v = base + k->off;
    const double *d = v;
    const int *iv = v;
    switch (k->type) {
    case K_DOUBLE: snprintf(buf, n, "%g", *d); break;
    case K_INT: snprintf(buf, n, "%d", *iv); break;
    case K_LONG: snprintf(buf, n, "%ld", *(const long *)v); break;
    case K_ULONG: snprintf(buf, n, "%lu", *(const unsigned long *)v); break;
    case K_ONOFF: snprintf(buf, n, "%s", *iv ? "on" : "off"); break;
    case K_NAME:
    case K_PRESET:
    case K_PATH: snprintf(buf, n, "%s", *(const char *)v ? (const char *)v : "(none)"); break;
    case K_TYPE: snprintf(buf, n, "%s", *iv == SCENE_FREE ? "free" : "biaxial"); break;
    case K_FORMAT: snprintf(buf, n, "(from the extension)"); break;
    case K_DASHPOT: snprintf(buf, n, "%s", *iv == SCENE_DASHPOT_MASS ? "mass" : "ratio"); break;
    case K_VEC2:
        if (isnan(d[0])) snprintf(buf, n, "(required)");
        else snprintf(buf, n, "%g %g", d[0], d[1]);
        break;
    case K_IVEC2: snprintf(buf, n, "%d %d", iv[0], iv[1]); break;
    case K_COMPARE: snprintf(buf, n, "(none)"); break;
    case K_LIST: {
        size_t used = 0;
        buf[0] = 0;
        for (int i = 0; i < s->n_confining && used < n; i++)
            used += (size_t)snprintf(buf + used, n - used, "%s%g", i ? " " : "", s->confining[i]);
        break;
    }
    }
}

static const char *type_text(const keydef *k) {
    switch (k->type) {
    case K_DOUBLE: return "number";
    case K_INT:
    case K_LONG:
    case K_ULONG: return "integer";
    case K_ONOFF: return "`on` / `off`";
    case K_VEC2: return "two numbers";
    case K_IVEC2: return "two integers";
    case K_LIST: return "numbers";
    case K_PATH: return "path";
    default: return "word";
    }
}

static void print_section(FILE *out, int sec, const scene *s, const scene_wall *wall) {
    const char *base = sec == S_WALL ? (const char *)wall : (const char *)s;
    fprintf(out, "| key | value | default | range | meaning |\n|---|---|---|---|---|\n");
    for (size_t k = 0; k < N_KEYS; k++) {
        if (keys[k].sec != sec) continue;
        char def[256], range[128] = "";
        default_text(&keys[k], s, base, def, sizeof def);
        if (keys[k].lo < keys[k].hi)
            snprintf(range, sizeof range, "%s %g to %g%s%s", keys[k].lo_kind == GT ? ">" : ">=",
                     keys[k].lo, keys[k].hi, *keys[k].unit ? " " : "", keys[k].unit);
        fprintf(out, "| `%s` | %s | %s | %s | %s |\n", keys[k].key, type_text(&keys[k]), def,
                range, key_doc(sec, keys[k].key));
    }
}

void scene_print_reference(FILE *out) {
    static const char *const intro[S_COUNT] = {
        [S_SCENE] = "What the scene is.",
        [S_ENV] = "Gravity and van der Waals attraction (docs/model.md, \"Environments\").",
        [S_MATERIAL] = "The grains and their contacts (docs/model.md).",
        [S_WALLS] = "Biaxial scenes: the platens and lateral walls.",
        [S_SAMPLE] = "Biaxial scenes: the sample that is made before the test.",
        [S_BIAXIAL] = "Biaxial scenes: the test.",
        [S_RUN] = "The time step, output and threads.",
        [S_PARTICLES] = "Free scenes: where the particles come from.",
        [S_WALL] = "Free scenes, repeatable: one wall segment each; `--set wall.N.key=value` "
                   "sets the N-th (from 1).",
        [S_RENDER] = "Frames: any scene with this section renders (`--no-render` skips them). "
                     "Its keys are validated by the renderer: docs/frames.md.",
        [S_CELL] = "Free scenes: a periodic, affinely deforming cell.",
        [S_SWEEP] = "A parameter study for `regolith sweep`; its keys are validated by the sweep: "
                    "docs/paper_study.md, \"Scene keys: [sweep]\".",
    };
    scene s;
    scene_defaults(&s);
    scene_wall wall;
    memset(&wall, 0, sizeof wall);
    wall.mu = 0.5; /* the defaults the line reader gives a new [wall] section */
    wall.rolling = 1;
    wall.from[0] = wall.to[0] = NAN;
    fprintf(out,
            "# Scene reference\n\n"
            "<!-- Generated by `make docs` from the key table in src/core/scene.c; do not edit.\n"
            "     tests/test_scene.c fails when this file and the table disagree. -->\n\n"
            "A scene file is INI-style text: `[section]`, `key = value`, `#` comments anywhere, "
            "lists\nseparated by spaces. `--set section.key=value` overrides any key (after the "
            "file, in order).\nUnknown sections and keys are errors, with a \"did you mean\" when "
            "one is close; a value\noutside its range is an error that names the file and line. "
            "Units are SI.\n");
    for (int sec = 0; sec < S_COUNT; sec++) {
        fprintf(out, "\n## [%s]\n\n%s\n", section_names[sec], intro[sec]);
        int any = 0;
        for (size_t k = 0; k < N_KEYS; k++) any |= keys[k].sec == sec;
        if (!any) continue;
        fprintf(out, "\n");
        print_section(out, sec, &s, &wall);
    }
}
