/* io_results.c - see io_results.h. */
#include "io_results.h"
#include "dem_world_impl.h"

#include <cJSON.h>
#include <math.h>
#include <string.h>
#include <sys/resource.h>

const char io_particle_header[] = "step,time,id,x,y,vx,vy,omega,theta,r\n";

int io_write_history(const char *path, const bx_result *res, const bx_config *cfg,
                     const char *const *env_name, int n_tests, char *err, size_t errlen) {
    io_file f;
    if (io_open(&f, path, err, errlen)) return -1;
    fputs("test,step,time,axial_strain,volumetric_strain,sigma1,sigma3,q,p,phi_mobilized_deg,"
          "void_ratio,coordination,sliding_fraction,kinetic_energy,environment,sigma3_target\n",
          f.fp);
    for (int t = 0; t < n_tests; t++) {
        for (int i = 0; i < res[t].n_rows; i++) {
            const bx_row *r = &res[t].rows[i];
            fprintf(f.fp,
                    "%d,%ld,%.17g,%.17g,%.17g,%.17g,%.17g,%.17g,%.17g,%.17g,%.17g,%.17g,%.17g,%."
                    "17g,%s,%.17g\n",
                    t, r->step, r->time, r->axial_strain, r->volumetric_strain, r->sigma1,
                    r->sigma3, r->q, r->p, r->phi_mobilized_deg, r->void_ratio, r->coordination,
                    r->sliding_fraction, r->kinetic_energy, env_name[t], cfg[t].sigma3);
        }
    }
    return io_commit(&f, err, errlen);
}

static cJSON *num(double v) {
    return isfinite(v) ? cJSON_CreateNumber(v) : cJSON_CreateNull();
}

static cJSON *str_or_null(const char *v) { return v ? cJSON_CreateString(v) : cJSON_CreateNull(); }

/* "scene_resolved": {section: {key: value}}, each repeated section ([wall], [probe], [check])
 * as an array of such objects, [render] as given (the renderer's defaults are its own). Values
 * are strings, as in a scene file. */
static cJSON *scene_resolved(const scene *s) {
    cJSON *o = cJSON_CreateObject();
    char v[4200];
    const char *sec, *key;
    for (size_t k = 0; k < scene_key_count(); k++) {
        const int n = scene_key_instances(s, k);
        for (int i = 0; i < n; i++) {
            if (scene_key_resolved(s, k, i, &sec, &key, v, sizeof v)) continue;
            cJSON *so;
            if (scene_key_repeated(k)) {
                cJSON *arr = cJSON_GetObjectItemCaseSensitive(o, sec);
                if (!arr) arr = cJSON_AddArrayToObject(o, sec);
                while (cJSON_GetArraySize(arr) <= i)
                    cJSON_AddItemToArray(arr, cJSON_CreateObject());
                so = cJSON_GetArrayItem(arr, i);
            } else {
                so = cJSON_GetObjectItemCaseSensitive(o, sec);
                if (!so) so = cJSON_AddObjectToObject(o, sec);
            }
            cJSON_AddStringToObject(so, key, v);
        }
    }
    if (s->n_render > 0) {
        cJSON *r = cJSON_AddObjectToObject(o, "render");
        for (int i = 0; i < s->n_render; i++)
            cJSON_AddStringToObject(r, s->render[i].key, s->render[i].value);
    }
    return o;
}

static void add_common(cJSON *o, const scene *s, int particles, double dt, double dt_crit,
                       long steps, double wall_seconds, const io_provenance *prov) {
    cJSON_AddItemToObject(o, "regolith_version", str_or_null(prov ? prov->version : NULL));
    cJSON_AddItemToObject(o, "command_line", str_or_null(prov ? prov->command_line : NULL));
    if (s->seed <= (1ul << 53)) { /* exact as a JSON number (a double) */
        cJSON_AddNumberToObject(o, "seed", (double)s->seed);
    } else {
        char seed[32];
        snprintf(seed, sizeof seed, "%lu", s->seed);
        cJSON_AddStringToObject(o, "seed", seed);
    }
    cJSON_AddStringToObject(o, "scene", s->name);
    cJSON_AddStringToObject(o, "type", s->type == SCENE_BIAXIAL ? "biaxial" : "free");
    cJSON_AddStringToObject(o, "environment", s->preset);
    cJSON *env = cJSON_AddObjectToObject(o, "environment_detail");
    cJSON *g = cJSON_AddArrayToObject(env, "gravity");
    cJSON_AddItemToArray(g, num(s->gravity[0]));
    cJSON_AddItemToArray(g, num(s->gravity[1]));
    cJSON_AddBoolToObject(env, "vdw", s->vdw);
    cJSON_AddItemToObject(env, "hamaker", num(s->hamaker));
    cJSON_AddItemToObject(env, "micro_separation", num(s->micro_separation));
    cJSON_AddNumberToObject(o, "particles", particles);
    cJSON_AddItemToObject(o, "dt", num(dt));
    cJSON_AddItemToObject(o, "dt_critical", num(dt_crit));
    cJSON_AddNumberToObject(o, "steps", (double)steps);
    cJSON_AddItemToObject(o, "wall_seconds", num(wall_seconds));
    cJSON_AddItemToObject(o, "scene_resolved", scene_resolved(s));
}

static cJSON *envelope_json(const bx_envelope *env) {
    cJSON *st = cJSON_CreateObject();
    cJSON_AddItemToObject(st, "friction_angle_deg", num(env->friction_angle_deg));
    cJSON_AddItemToObject(st, "cohesion", num(env->cohesion));
    cJSON_AddItemToObject(st, "fit_r2", num(env->fit_r2));
    return st;
}

int io_write_summary_biaxial(const char *path, const scene *s, const bx_result *res,
                             const bx_summary *sum, const char *const *env_name, int n_tests,
                             int n_env, const bx_envelope *env, const bx_envelope *env_ols,
                             const int *have_env, double wall_seconds, const io_provenance *prov,
                             char *err, size_t errlen) {
    cJSON *o = cJSON_CreateObject();
    long steps = 0;
    double dt = n_tests ? res[0].dt : 0, dtc = n_tests ? res[0].dt_crit : 0;
    for (int t = 0; t < n_tests; t++) steps += res[t].steps;
    add_common(o, s, s->particles, dt, dtc, steps, wall_seconds, prov);
    cJSON *tests = cJSON_AddArrayToObject(o, "tests");
    for (int t = 0; t < n_tests; t++) {
        const bx_summary *m = &sum[t];
        cJSON *e = cJSON_CreateObject();
        cJSON_AddStringToObject(e, "environment", env_name[t]);
        cJSON_AddItemToObject(e, "sigma3", num(m->sigma3));
        cJSON_AddItemToObject(e, "void_ratio_initial", num(m->void_ratio_initial));
        cJSON_AddItemToObject(e, "peak_q", num(m->peak_q));
        cJSON_AddItemToObject(e, "peak_axial_strain", num(m->peak_axial_strain));
        cJSON_AddItemToObject(e, "peak_phi_deg", num(m->peak_phi_deg));
        cJSON_AddItemToObject(e, "residual_phi_deg", num(m->residual_phi_deg));
        cJSON_AddItemToObject(e, "max_dilatancy_deg", num(m->max_dilatancy_deg));
        cJSON_AddItemToObject(e, "residual_q", num(m->residual_q));
        cJSON_AddItemToObject(e, "inertial_number", num(res[t].inertial_number));
        cJSON_AddBoolToObject(e, "quasi_static", res[t].inertial_number < 1e-3);
        cJSON_AddItemToObject(e, "max_servo_error", num(res[t].max_servo_error));
        cJSON_AddNumberToObject(e, "steps", (double)res[t].steps);
        cJSON_AddNumberToObject(e, "shear_steps", (double)res[t].shear_steps);
        cJSON_AddItemToObject(e, "wall_seconds", num(res[t].wall_seconds));
        cJSON_AddItemToArray(tests, e);
    }
    if (n_env == 1 && have_env[0]) {
        cJSON_AddItemToObject(o, "strength", envelope_json(&env[0]));
        cJSON_AddItemToObject(o, "strength_unweighted", envelope_json(&env_ols[0]));
    } else if (n_env > 1) {
        cJSON *by = cJSON_AddObjectToObject(o, "strength_by_environment");
        for (int e = 0; e < n_env; e++)
            if (have_env[e]) {
                cJSON *both = envelope_json(&env[e]);
                cJSON_AddItemToObject(both, "unweighted", envelope_json(&env_ols[e]));
                cJSON_AddItemToObject(by, env_name[e * (n_tests / n_env)], both);
            }
    }
    return io_write_json(path, o, err, errlen);
}

double io_peak_rss_mb(void) {
    struct rusage u;
    if (getrusage(RUSAGE_SELF, &u) != 0) return NAN;
    return u.ru_maxrss / 1024.0; /* kilobytes on Linux */
}

int io_write_summary_free(const char *path, const scene *s, int particles, double dt,
                          double dt_crit, long steps, double wall_seconds, double loop_seconds,
                          const io_provenance *prov, char *err, size_t errlen) {
    cJSON *o = cJSON_CreateObject();
    add_common(o, s, particles, dt, dt_crit, steps, wall_seconds, prov);
    cJSON_AddItemToObject(o, "loop_seconds", num(loop_seconds));
    cJSON_AddItemToObject(o, "particle_steps_per_second",
                          num(loop_seconds > 0 ? steps * (double)particles / loop_seconds : NAN));
    cJSON_AddItemToObject(o, "peak_rss_mb", num(io_peak_rss_mb()));
    return io_write_json(path, o, err, errlen);
}

int io_write_summary_free_compare(const char *path, const scene *s, const io_free_env *e, int n,
                                  double wall_seconds, const io_provenance *prov, char *err,
                                  size_t errlen) {
    cJSON *o = cJSON_CreateObject();
    cJSON_AddItemToObject(o, "regolith_version", str_or_null(prov ? prov->version : NULL));
    cJSON_AddItemToObject(o, "command_line", str_or_null(prov ? prov->command_line : NULL));
    cJSON_AddStringToObject(o, "scene", s->name);
    cJSON_AddStringToObject(o, "type", "free");
    cJSON *cmp = cJSON_AddArrayToObject(o, "compare");
    for (int k = 0; k < n; k++) cJSON_AddItemToArray(cmp, cJSON_CreateString(e[k].env->preset));
    if (s->bed.on)
        cJSON_AddStringToObject(o, "bed_settle",
                                s->bed.settle == SCENE_SETTLE_SHARED ? "shared" : "each");
    cJSON_AddItemToObject(o, "wall_seconds", num(wall_seconds));
    cJSON *arr = cJSON_AddArrayToObject(o, "environments");
    for (int k = 0; k < n; k++) {
        const io_free_env *f = &e[k];
        cJSON *x = cJSON_CreateObject();
        add_common(x, f->env, f->particles, f->dt, f->dt_crit, f->steps, f->wall_seconds, prov);
        cJSON_DeleteItemFromObject(x, "regolith_version");
        cJSON_DeleteItemFromObject(x, "command_line");
        cJSON_DeleteItemFromObject(x, "scene");
        cJSON_DeleteItemFromObject(x, "type");
        cJSON_AddItemToObject(x, "loop_seconds", num(f->loop_seconds));
        char name[96];
        snprintf(name, sizeof name, "final_particles%s.csv", f->suffix);
        cJSON_AddStringToObject(x, "final_particles", name);
        snprintf(name, sizeof name, "trajectory%s.csv", f->suffix);
        cJSON_AddStringToObject(x, "trajectory", s->trajectory ? name : "");
        if (f->has_bed) {
            cJSON *b = cJSON_AddObjectToObject(x, "bed");
            cJSON_AddNumberToObject(b, "generated", f->bed_generated);
            cJSON_AddNumberToObject(b, "removed", f->bed_removed);
            cJSON_AddNumberToObject(b, "settle_steps", (double)f->bed_steps);
            cJSON_AddItemToObject(b, "settle_time", num(f->bed_sim_time));
            cJSON_AddItemToObject(b, "settle_wall_seconds", num(f->bed_seconds));
            cJSON_AddBoolToObject(b, "at_rest", f->bed_at_rest);
        }
        cJSON_AddItemToArray(arr, x);
    }
    cJSON_AddItemToObject(o, "peak_rss_mb", num(io_peak_rss_mb()));
    return io_write_json(path, o, err, errlen);
}

void io_write_particles(FILE *fp, const dem_world *w) {
    for (int id = 0; id < w->n; id++) {
        int i = w->slot_of_id[id];
        const dem_body *b = &w->b[i];
        fprintf(fp, "%ld,%.17g,%d,%.17g,%.17g,%.17g,%.17g,%.17g,%.17g,%.17g\n", w->step, w->time,
                id, b->x, b->y, b->vx, b->vy, b->w, w->theta[i], b->r);
    }
}
