/* sweep_grid.c - see sweep_grid.h. */
#include "sweep_grid.h"

#include <ctype.h>
#include <errno.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "scene_build.h"
#include "scene_suggest.h"
#include "sweep_cache.h"

static const char *const env_names[SWEEP_N_ENV] = {"earth", "moon", "moon_no_vdw", "earth_vdw"};
static const char *const env_titles[SWEEP_N_ENV] = {"Earth", "Moon", "lunar gravity, no vdW",
                                                    "vdW at Earth gravity"};

const char *sweep_env_name(sweep_env e) { return e >= 0 && e < SWEEP_N_ENV ? env_names[e] : "?"; }
const char *sweep_env_title(sweep_env e) { return e >= 0 && e < SWEEP_N_ENV ? env_titles[e] : "?"; }

int sweep_env_parse(const char *name) {
    for (int i = 0; i < SWEEP_N_ENV; i++)
        if (!strcmp(name, env_names[i])) return i;
    return -1;
}

double sweep_env_gravity(sweep_env e) {
    return e == SWEEP_EARTH || e == SWEEP_EARTH_VDW ? 9.81 : 1.62;
}
int sweep_env_vdw(sweep_env e) { return e == SWEEP_MOON || e == SWEEP_EARTH_VDW; }

const char *sweep_factor_name(sweep_factor f) {
    static const char *const n[] = {"centre",           "mu",   "beta", "void_ratio",
                                    "micro_separation", "full", "point"};
    return f >= 0 && f <= SWEEP_F_POINT ? n[f] : "?";
}

/* --- reading [sweep] ---------------------------------------------------------------------- */

enum {
    K_MODE,
    K_ENVS,
    K_MU,
    K_BETA,
    K_VOID,
    K_D,
    K_POINT,
    K_COMPARE,
    K_INERTIAL,
    K_Q_PARTICLES,
    K_Q_CONFINING,
    K_Q_STRAIN,
    K_Q_ENVS,
    K_Q_MU,
    K_Q_BETA,
    K_Q_VOID,
    K_Q_D,
    K_COUNT
};
static const char *const key_names[K_COUNT] = {"mode",
                                               "environments",
                                               "mu",
                                               "beta",
                                               "void_ratio",
                                               "micro_separation",
                                               "point",
                                               "compare_confining",
                                               "inertial_number",
                                               "quick_particles",
                                               "quick_confining",
                                               "quick_max_axial_strain",
                                               "quick_environments",
                                               "quick_mu",
                                               "quick_beta",
                                               "quick_void_ratio",
                                               "quick_micro_separation"};

static int find_key(const char *k) {
    for (int i = 0; i < K_COUNT; i++)
        if (!strcmp(k, key_names[i])) return i;
    return -1;
}

static int parse_num(const char *t, double *out) {
    char *end;
    errno = 0;
    double d = strtod(t, &end);
    if (end == t || *end || errno == ERANGE || !isfinite(d)) return -1;
    *out = d;
    return 0;
}

typedef struct {
    const char *name;   /* for messages */
    double lo, hi;      /* lo < v <= hi, or lo <= v when lo_inclusive */
    int lo_inclusive;
    const char *unit;
} range;

static const range r_mu = {"mu", 0, 10, 1, ""};
static const range r_beta = {"beta", 0, 10, 1, ""};
static const range r_void = {"void_ratio", 0.1027, 1.0, 0, ""};
static const range r_d = {"micro_separation", 0, 1e-3, 0, "m"};
static const range r_conf = {"confining", 0, 1e9, 0, "Pa"};

static int in_range(const range *r, double v) {
    if (r->lo_inclusive ? !(v >= r->lo) : !(v > r->lo)) return 0;
    return v <= r->hi;
}

static int range_msg(const range *r, double v, const char *where, char *err, size_t n) {
    snprintf(err, n, "%s: [sweep] %s: %g is out of range: must be %s %g and <= %g%s%s", where,
             r->name, v, r->lo_inclusive ? ">=" : ">", r->lo, r->hi, *r->unit ? " " : "", r->unit);
    return -1;
}

static int parse_list(const char *value, const range *r, const char *key, const char *where,
                      sweep_list *out, char *err, size_t n) {
    char tmp[256];
    snprintf(tmp, sizeof tmp, "%s", value);
    out->n = 0;
    for (char *t = strtok(tmp, " \t,"); t; t = strtok(NULL, " \t,")) {
        double d;
        if (parse_num(t, &d))
            return snprintf(err, n, "%s: [sweep] %s: '%s' is not a number", where, key, t), -1;
        if (!in_range(r, d)) return range_msg(r, d, where, err, n);
        for (int i = 0; i < out->n; i++)
            if (out->v[i] == d)
                return snprintf(err, n, "%s: [sweep] %s lists %g twice", where, key, d), -1;
        if (out->n >= SWEEP_MAX_VALUES)
            return snprintf(err, n, "%s: [sweep] %s: at most %d values", where, key,
                            SWEEP_MAX_VALUES),
                   -1;
        out->v[out->n++] = d;
    }
    if (out->n == 0)
        return snprintf(err, n, "%s: [sweep] %s: give one or more values", where, key), -1;
    return 0;
}

static int parse_envs(const char *value, const char *key, const char *where, sweep_env *env,
                      int *n_env, char *err, size_t n) {
    char tmp[256];
    snprintf(tmp, sizeof tmp, "%s", value);
    int k = 0;
    for (char *t = strtok(tmp, " \t,"); t; t = strtok(NULL, " \t,")) {
        int e = sweep_env_parse(t);
        if (e < 0)
            return snprintf(
                       err, n,
                       "%s: [sweep] %s: '%s' is not an environment (earth, moon, moon_no_vdw or "
                       "earth_vdw)",
                       where, key, t),
                   -1;
        for (int i = 0; i < k; i++)
            if ((int)env[i] == e)
                return snprintf(err, n, "%s: [sweep] %s lists %s twice", where, key, t), -1;
        env[k++] = (sweep_env)e; /* at most SWEEP_N_ENV distinct names exist */
    }
    if (k == 0)
        return snprintf(err, n, "%s: [sweep] %s: name one or more environments", where, key), -1;
    *n_env = k;
    return 0;
}

static int parse_point(const char *value, const char *where, sweep_point_spec *p, char *err,
                       size_t n) {
    memset(p, 0, sizeof *p);
    p->env = -1;
    p->mu = p->beta = p->micro_separation = p->void_ratio = NAN;
    p->prepare_vdw = -1;
    snprintf(p->where, sizeof p->where, "%s", where);
    char tmp[256];
    snprintf(tmp, sizeof tmp, "%s", value);
    int any = 0;
    for (char *t = strtok(tmp, " \t"); t; t = strtok(NULL, " \t")) {
        char *eq = strchr(t, '=');
        if (!eq || eq == t)
            return snprintf(err, n,
                            "%s: [sweep] point: '%s' should be name=value (label, environment, mu, "
                            "beta, "
                            "micro_separation, void_ratio or prepare_vdw)",
                            where, t),
                   -1;
        *eq = 0;
        const char *k = t, *v = eq + 1;
        double d;
        if (!strcmp(k, "label")) {
            if (!*v || strlen(v) >= sizeof p->label)
                return snprintf(err, n, "%s: [sweep] point: label must be 1 to %zu characters",
                                where, sizeof p->label - 1),
                       -1;
            for (const char *c = v; *c; c++)
                if (*c == ',' || *c == '"')
                    return snprintf(
                               err, n,
                               "%s: [sweep] point: label '%s': no commas or quotes (it is a CSV "
                               "cell)",
                               where, v),
                           -1;
            snprintf(p->label, sizeof p->label, "%s", v);
            continue;
        }
        if (!strcmp(k, "environment")) {
            p->env = sweep_env_parse(v);
            if (p->env < 0)
                return snprintf(
                           err, n,
                           "%s: [sweep] point: environment '%s' is not earth, moon, moon_no_vdw or "
                           "earth_vdw",
                           where, v),
                       -1;
            any = 1;
            continue;
        }
        if (!strcmp(k, "prepare_vdw")) {
            if (strcmp(v, "on") && strcmp(v, "off"))
                return snprintf(err, n, "%s: [sweep] point: prepare_vdw = '%s' should be on or off",
                                where, v),
                       -1;
            p->prepare_vdw = !strcmp(v, "on");
            any = 1;
            continue;
        }
        const range *r = !strcmp(k, "mu")                 ? &r_mu
                         : !strcmp(k, "beta")             ? &r_beta
                         : !strcmp(k, "void_ratio")       ? &r_void
                         : !strcmp(k, "micro_separation") ? &r_d
                                                          : NULL;
        if (!r)
            return snprintf(err, n,
                            "%s: [sweep] point: unknown field '%s' (label, environment, mu, beta, "
                            "micro_separation, void_ratio, prepare_vdw)",
                            where, k),
                   -1;
        if (parse_num(v, &d))
            return snprintf(err, n, "%s: [sweep] point: %s = '%s' is not a number", where, k, v),
                   -1;
        if (!in_range(r, d)) return range_msg(r, d, where, err, n);
        if (r == &r_mu) p->mu = d;
        else if (r == &r_beta) p->beta = d;
        else if (r == &r_void) p->void_ratio = d;
        else p->micro_separation = d;
        any = 1;
    }
    if (!any && !*p->label)
        return snprintf(err, n,
                        "%s: [sweep] point: give at least one of environment, mu, beta, "
                        "micro_separation, "
                        "void_ratio",
                        where),
               -1;
    return 0;
}

static int is_override(const char *where) { return !strncmp(where, "--set", 5); }

/* A sweep needs a biaxial scene of its own environments and a [sweep] section. */
static int spec_check_scene(const scene *s, char *err, size_t n) {
    if (s->type != SCENE_BIAXIAL)
        return snprintf(err, n, "%s: a sweep needs a biaxial scene ([scene] type = biaxial)",
                        s->path),
               -1;
    if (s->n_compare > 0)
        return snprintf(err, n,
                        "%s: [scene] compare does not apply to a sweep: list the environments in "
                        "[sweep] "
                        "environments",
                        s->path),
               -1;
    if (s->n_sweep == 0)
        return snprintf(err, n,
                        "%s: no [sweep] section: a sweep needs one (see src/sweep/sweep_grid.h or "
                        "docs/paper_study.md)",
                        s->path),
               -1;
    return 0;
}

/* last[k]: the line of key k's last occurrence, -1 if absent (a key twice in the file is an
 * error; --set replaces). */
static int spec_index_keys(const scene *s, int last[K_COUNT], char *err, size_t n) {
    for (int k = 0; k < K_COUNT; k++) last[k] = -1;
    for (int i = 0; i < s->n_sweep; i++) {
        const scene_kv *kv = &s->sweep[i];
        int k = find_key(kv->key);
        if (k < 0) {
            char sug[96] = "";
            int best = 3;
            for (int j = 0; j < K_COUNT; j++) {
                int d = scene_edit_distance(kv->key, key_names[j]);
                if (d < best) {
                    best = d;
                    snprintf(sug, sizeof sug, " (did you mean '%s'?)", key_names[j]);
                }
            }
            return snprintf(err, n,
                            "%s: unknown key '%s' in [sweep]%s; the keys of [sweep] are: mode, "
                            "environments, "
                            "mu, beta, void_ratio, micro_separation, point, compare_confining, "
                            "inertial_number and quick_particles, "
                            "quick_confining, quick_max_axial_strain, quick_environments, "
                            "quick_mu, quick_beta, "
                            "quick_void_ratio, quick_micro_separation",
                            kv->where, kv->key, sug),
                   -1;
        }
        if (k == K_POINT) continue;
        if (last[k] >= 0 && !is_override(kv->where))
            return snprintf(err, n, "%s: [sweep] %s is given twice (first at %s)", kv->where,
                            kv->key, s->sweep[last[k]].where),
                   -1;
        last[k] = i;
    }
    return 0;
}

/* One key's value checked (the quick ones too, whether or not --quick is on). */
static int spec_validate_key(int k, const scene_kv *kv, char *err, size_t n) {
    sweep_list tmp;
    sweep_env etmp[SWEEP_MAX_ENVS];
    int ne;
    switch (k) {
    case K_MODE:
        if (strcmp(kv->value, "one_at_a_time") && strcmp(kv->value, "full") &&
            strcmp(kv->value, "points"))
            return snprintf(err, n,
                            "%s: [sweep] mode = '%s': expected one_at_a_time, full or points",
                            kv->where, kv->value),
                   -1;
        break;
    case K_ENVS: case K_Q_ENVS:
        if (parse_envs(kv->value, kv->key, kv->where, etmp, &ne, err, n)) return -1;
        break;
    case K_MU: case K_Q_MU:
        if (parse_list(kv->value, &r_mu, kv->key, kv->where, &tmp, err, n)) return -1;
        break;
    case K_BETA: case K_Q_BETA:
        if (parse_list(kv->value, &r_beta, kv->key, kv->where, &tmp, err, n)) return -1;
        break;
    case K_VOID: case K_Q_VOID:
        if (parse_list(kv->value, &r_void, kv->key, kv->where, &tmp, err, n)) return -1;
        break;
    case K_D: case K_Q_D:
        if (parse_list(kv->value, &r_d, kv->key, kv->where, &tmp, err, n)) return -1;
        break;
    case K_COMPARE: {
        double d;
        if (parse_num(kv->value, &d))
            return snprintf(err, n, "%s: [sweep] compare_confining = '%s' is not a number",
                            kv->where, kv->value),
                   -1;
        if (!in_range(&r_conf, d)) return range_msg(&r_conf, d, kv->where, err, n);
        break;
    }
    case K_INERTIAL: {
        double d;
        if (parse_num(kv->value, &d) || !(d > 0 && d <= 0.1))
            return snprintf(err, n,
                            "%s: [sweep] inertial_number = '%s': expected a number > 0 and <= 0.1 "
                            "(quasi-static: below 1e-3)",
                            kv->where, kv->value),
                   -1;
        break;
    }
    case K_Q_PARTICLES: {
        char *end;
        errno = 0;
        long v = strtol(kv->value, &end, 10);
        if (end == kv->value || *end || errno || v < 4 || v > 50000000)
            return snprintf(
                       err, n,
                       "%s: [sweep] quick_particles = '%s': expected a whole number from 4 to 5e7",
                       kv->where, kv->value),
                   -1;
        break;
    }
    case K_Q_CONFINING:
        if (parse_list(kv->value, &r_conf, kv->key, kv->where, &tmp, err, n)) return -1;
        if (tmp.n < 3)
            return snprintf(
                       err, n,
                       "%s: [sweep] quick_confining: a Mohr-Coulomb envelope needs three or more "
                       "confining stresses (got %d)",
                       kv->where, tmp.n),
                   -1;
        break;
    case K_Q_STRAIN: {
        double d;
        if (parse_num(kv->value, &d) || !(d > 0 && d <= 0.6))
            return snprintf(err, n,
                            "%s: [sweep] quick_max_axial_strain = '%s': expected a number > 0 and "
                            "<= 0.6",
                            kv->where, kv->value),
                   -1;
        break;
    }
    default:
        break;
    }
    return 0;
}

/* The keys' values applied to the spec (use[k]: the line that applies, with --quick's). */
static int spec_apply(const scene *s, int quick, const int last[K_COUNT], const int use[K_COUNT],
                      sweep_spec *sp, char *err, size_t n) {
    if (use[K_MODE] >= 0) {
        const char *v = s->sweep[use[K_MODE]].value;
        sp->mode = !strcmp(v, "full")     ? SWEEP_FULL
                   : !strcmp(v, "points") ? SWEEP_POINTS
                                          : SWEEP_ONE_AT_A_TIME;
    }
    if (use[K_ENVS] >= 0) {
        const scene_kv *kv = &s->sweep[use[K_ENVS]];
        parse_envs(kv->value, kv->key, kv->where, sp->env, &sp->n_env, err, n);
    } else {
        sp->n_env = 1;
        sp->env[0] = s->vdw ? (fabs(s->gravity[1]) < 5 ? SWEEP_MOON : SWEEP_EARTH_VDW)
                            : (fabs(s->gravity[1]) < 5 ? SWEEP_MOON_NO_VDW : SWEEP_EARTH);
    }
    struct { int key; const range *r; sweep_list *out; } lists[] = {
        {K_MU, &r_mu, &sp->mu}, {K_BETA, &r_beta, &sp->beta}, {K_VOID, &r_void, &sp->void_ratio},
        {K_D, &r_d, &sp->micro_separation}};
    for (size_t i = 0; i < sizeof lists / sizeof lists[0]; i++)
        if (use[lists[i].key] >= 0) {
            const scene_kv *kv = &s->sweep[use[lists[i].key]];
            parse_list(kv->value, lists[i].r, kv->key, kv->where, lists[i].out, err, n);
        }
    if (quick) {
        if (last[K_Q_PARTICLES] >= 0)
            sp->base.particles = (int)strtol(s->sweep[last[K_Q_PARTICLES]].value, NULL, 10);
        if (last[K_Q_CONFINING] >= 0) {
            sweep_list c;
            const scene_kv *kv = &s->sweep[last[K_Q_CONFINING]];
            parse_list(kv->value, &r_conf, kv->key, kv->where, &c, err, n);
            sp->base.n_confining = c.n;
            for (int i = 0; i < c.n; i++) sp->base.confining[i] = c.v[i];
        }
        if (last[K_Q_STRAIN] >= 0)
            sp->base.max_axial_strain = strtod(s->sweep[last[K_Q_STRAIN]].value, NULL);
        /* a small sample does not pack as densely as a large one (the walls): quick_void_ratio's
         * first value is the quick centre */
        if (last[K_Q_VOID] >= 0) sp->base.void_ratio = sp->void_ratio.v[0];
    }
    if (sp->base.n_confining < 3)
        return snprintf(err, n,
                        "%s: [biaxial] confining lists %d stress%s: each point of a sweep is a "
                        "Mohr-Coulomb "
                        "envelope, which needs three or more",
                        s->path, sp->base.n_confining, sp->base.n_confining == 1 ? "" : "es"),
               -1;
    if (use[K_COMPARE] >= 0) {
        const scene_kv *kv = &s->sweep[use[K_COMPARE]];
        sp->compare_confining = strtod(kv->value, NULL);
        int found = 0;
        for (int i = 0; i < sp->base.n_confining; i++)
            found |= sp->base.confining[i] == sp->compare_confining;
        if (!found && !quick)
            return snprintf(
                       err, n,
                       "%s: [sweep] compare_confining = %g Pa is not one of [biaxial] confining",
                       kv->where, sp->compare_confining),
                   -1;
        if (!found) sp->compare_confining = 0; /* quick stresses differ: the lowest */
    }
    if (use[K_INERTIAL] >= 0) sp->inertial_number = strtod(s->sweep[use[K_INERTIAL]].value, NULL);
    return 0;
}

/* The extra points, in order. */
static int spec_read_points(const scene *s, sweep_spec *sp, char *err, size_t n) {
    for (int i = 0; i < s->n_sweep; i++) {
        const scene_kv *kv = &s->sweep[i];
        if (strcmp(kv->key, "point")) continue;
        if (sp->n_points >= (int)(sizeof sp->points / sizeof sp->points[0]))
            return snprintf(err, n, "%s: [sweep] too many points (at most %zu)", kv->where,
                            sizeof sp->points / sizeof sp->points[0]), -1;
        if (parse_point(kv->value, kv->where, &sp->points[sp->n_points], err, n)) return -1;
        sp->n_points++;
    }
    if (sp->mode == SWEEP_POINTS && sp->n_points == 0)
        return snprintf(err, n, "%s: [sweep] mode = points needs one or more 'point = ...' lines",
                        s->path), -1;
    return 0;
}

int sweep_spec_read(const scene *s, int quick, sweep_spec *sp, char *err, size_t n) {
    memset(sp, 0, sizeof *sp);
    sp->base = *s;
    sp->quick = quick;
    sp->mode = SWEEP_ONE_AT_A_TIME;
    int last[K_COUNT];
    if (spec_check_scene(s, err, n) || spec_index_keys(s, last, err, n)) return -1;
    /* The quick keys, applied to the base scene and the lists. */
    const int qmap[][2] = {
        {K_ENVS, K_Q_ENVS}, {K_MU, K_Q_MU}, {K_BETA, K_Q_BETA}, {K_VOID, K_Q_VOID}, {K_D, K_Q_D}};
    int use[K_COUNT];
    for (int k = 0; k < K_COUNT; k++) use[k] = last[k];
    if (quick)
        for (size_t q = 0; q < sizeof qmap / sizeof qmap[0]; q++)
            if (last[qmap[q][1]] >= 0) use[qmap[q][0]] = last[qmap[q][1]];
    for (int k = 0; k < K_COUNT; k++)
        if (last[k] >= 0 && spec_validate_key(k, &s->sweep[last[k]], err, n)) return -1;
    if (spec_apply(s, quick, last, use, sp, err, n)) return -1;
    return spec_read_points(s, sp, err, n);
}

/* --- the plan ----------------------------------------------------------------------------- */

void sweep_point_scene(const sweep_spec *sp, const sweep_point *p, scene *out) {
    *out = sp->base;
    out->gravity[0] = 0.0;
    out->gravity[1] = -sweep_env_gravity(p->env);
    out->vdw = sweep_env_vdw(p->env);
    snprintf(out->preset, sizeof out->preset, "%s", sweep_env_name(p->env));
    out->mu = p->mu;
    out->beta = p->beta;
    out->micro_separation = p->micro_separation;
    out->void_ratio = p->void_ratio;
    out->prepare_vdw = p->prepare_vdw;
}

static int same(double a, double b) { return a == b || fabs(a - b) <= 1e-12 * fabs(b); }

static int add_point(sweep_plan *pl, sweep_env env, double mu, double beta, double d, double e,
                     int prep_vdw, sweep_factor f, const char *label, char *err, size_t n) {
    /* one point per parameter set, except labelled points (a Table 1 row may repeat one) */
    if (!label || !*label)
        for (int i = 0; i < pl->n_points; i++) {
            const sweep_point *q = &pl->points[i];
            if (q->env == env && same(q->mu, mu) && same(q->beta, beta) &&
                same(q->micro_separation, d) && same(q->void_ratio, e) &&
                q->prepare_vdw == prep_vdw && !*q->label)
                return 0;
        }
    if (pl->n_points >= SWEEP_MAX_POINTS)
        return snprintf(
                   err, n,
                   "the sweep has more than %d points: use mode = one_at_a_time or fewer values",
                   SWEEP_MAX_POINTS),
               -1;
    sweep_point *p = &pl->points[pl->n_points++];
    memset(p, 0, sizeof *p);
    p->env = env;
    p->mu = mu;
    p->beta = beta;
    p->micro_separation = d;
    p->void_ratio = e;
    p->prepare_vdw = prep_vdw;
    p->factor = f;
    if (label) snprintf(p->label, sizeof p->label, "%s", label);
    return 0;
}

/* A list with the centre's value added when missing. */
static sweep_list with_centre(const sweep_list *l, double c) {
    sweep_list r = *l;
    int has = 0;
    for (int i = 0; i < r.n; i++) has |= same(r.v[i], c);
    if (!has && r.n < SWEEP_MAX_VALUES) r.v[r.n++] = c;
    if (r.n == 0) r.v[r.n++] = c;
    return r;
}

int sweep_plan_make(const sweep_spec *sp, sweep_plan *pl, char *err, size_t n) {
    memset(pl, 0, sizeof *pl);
    pl->points = calloc(SWEEP_MAX_POINTS, sizeof *pl->points);
    if (!pl->points) return snprintf(err, n, "out of memory"), -1;
    const scene *b = &sp->base;
    pl->mu0 = b->mu;
    pl->beta0 = b->beta;
    pl->d0 = b->micro_separation;
    pl->e0 = b->void_ratio;
    const sweep_list mu = with_centre(&sp->mu, pl->mu0), beta = with_centre(&sp->beta, pl->beta0),
                     ev = with_centre(&sp->void_ratio, pl->e0),
                     dd = with_centre(&sp->micro_separation, pl->d0);
    int rc = 0;
    for (int k = 0; k < sp->n_env && !rc; k++) {
        const sweep_env env = sp->env[k];
        const int vdw = sweep_env_vdw(env);
        if (sp->mode == SWEEP_ONE_AT_A_TIME) {
            rc |= add_point(pl, env, pl->mu0, pl->beta0, pl->d0, pl->e0, b->prepare_vdw,
                            SWEEP_F_CENTRE, NULL, err, n);
            for (int i = 0; i < mu.n && !rc; i++)
                rc |= add_point(pl, env, mu.v[i], pl->beta0, pl->d0, pl->e0, b->prepare_vdw,
                                SWEEP_F_MU, NULL, err, n);
            for (int i = 0; i < beta.n && !rc; i++)
                rc |= add_point(pl, env, pl->mu0, beta.v[i], pl->d0, pl->e0, b->prepare_vdw,
                                SWEEP_F_BETA, NULL, err, n);
            for (int i = 0; i < ev.n && !rc; i++)
                rc |= add_point(pl, env, pl->mu0, pl->beta0, pl->d0, ev.v[i], b->prepare_vdw,
                                SWEEP_F_VOID, NULL, err, n);
            for (int i = 0; i < dd.n && vdw && !rc; i++)
                rc |= add_point(pl, env, pl->mu0, pl->beta0, dd.v[i], pl->e0, b->prepare_vdw,
                                SWEEP_F_D, NULL, err, n);
        } else if (sp->mode == SWEEP_FULL) {
            const int nd = vdw ? dd.n : 1;
            for (int a = 0; a < mu.n && !rc; a++)
                for (int c = 0; c < beta.n && !rc; c++)
                    for (int e = 0; e < ev.n && !rc; e++)
                        for (int d = 0; d < nd && !rc; d++)
                            rc |= add_point(pl, env, mu.v[a], beta.v[c], vdw ? dd.v[d] : pl->d0,
                                            ev.v[e], b->prepare_vdw, SWEEP_F_FULL, NULL, err, n);
        }
    }
    for (int i = 0; i < sp->n_points && !rc; i++) {
        const sweep_point_spec *q = &sp->points[i];
        const sweep_env env = q->env >= 0 ? (sweep_env)q->env : sp->env[0];
        rc |=
            add_point(pl, env, isnan(q->mu) ? pl->mu0 : q->mu, isnan(q->beta) ? pl->beta0 : q->beta,
                      isnan(q->micro_separation) ? pl->d0 : q->micro_separation,
                      isnan(q->void_ratio) ? pl->e0 : q->void_ratio,
                      q->prepare_vdw >= 0 ? q->prepare_vdw : b->prepare_vdw, SWEEP_F_POINT,
                      *q->label ? q->label : NULL, err, n);
    }
    if (rc) {
        sweep_plan_free(pl);
        return -1;
    }
    /* The tests: one per point and confining stress, shared between points with the same
     * parameters (the configurations compare equal field by field). */
    const int nc = b->n_confining;
    const long cap = (long)pl->n_points * nc;
    if (cap > SWEEP_MAX_TESTS) {
        snprintf(err, n, "the sweep has %ld tests (more than %d)", cap, SWEEP_MAX_TESTS);
        sweep_plan_free(pl);
        return -1;
    }
    pl->tests = calloc((size_t)cap, sizeof *pl->tests);
    if (!pl->tests) {
        sweep_plan_free(pl);
        return snprintf(err, n, "out of memory"), -1;
    }
    static scene ps; /* large: not on the stack (the plan is made on one thread) */
    static char key[SWEEP_KEY_MAX], key2[SWEEP_KEY_MAX];
    unsigned long long *hash = calloc((size_t)cap, sizeof *hash);
    if (!hash) {
        sweep_plan_free(pl);
        return snprintf(err, n, "out of memory"), -1;
    }
    for (int i = 0; i < pl->n_points; i++) {
        sweep_point *p = &pl->points[i];
        sweep_point_scene(sp, p, &ps);
        p->n_tests = nc;
        for (int t = 0; t < nc; t++) {
            bx_config c;
            scene_bx_config(&ps, t, 0, &c);
            c.threads = 1;          /* one test per core */
            c.track_rotation = 0;
            /* The same inertial number at every confining stress, I = rate d_mean sqrt(rho /
             * sigma3) (d_mean = radius_min + radius_max, as app_run.c): a quasi-static test
             * needs I below 1e-3, so the higher stresses can shear faster. */
            if (sp->inertial_number > 0)
                c.strain_rate = sp->inertial_number /
                                ((c.radius_min + c.radius_max) * sqrt(c.mat.density / c.sigma3));
            /* SWEEP_ROWS history rows over the shear, whatever the time step */
            double dtc, dt, fv0, kv;
            const char *bind;
            if (bx_estimate(&c, &dtc, &dt, &fv0, &kv, &bind, err, n)) {
                free(hash);
                sweep_plan_free(pl);
                return -1;
            }
            const double shear = c.max_axial_strain / (c.strain_rate * dt);
            c.output_every = (int)fmax(1.0, floor(shear / SWEEP_ROWS));
            sweep_cache_key(&c, key, sizeof key);
            const unsigned long long h = sweep_hash(key);
            int k;
            for (k = 0; k < pl->n_tests; k++) {
                if (hash[k] != h) continue;
                sweep_cache_key(&pl->tests[k].cfg, key2, sizeof key2);
                if (!strcmp(key, key2)) break;
            }
            if (k == pl->n_tests) {
                pl->tests[k].cfg = c;
                pl->tests[k].env = p->env;
                hash[k] = h;
                pl->n_tests++;
            }
            p->test[t] = k;
        }
    }
    free(hash);
    return 0;
}

void sweep_plan_free(sweep_plan *pl) {
    free(pl->points);
    free(pl->tests);
    memset(pl, 0, sizeof *pl);
}
