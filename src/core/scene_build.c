/* scene_build.c - see scene_build.h. */
#include "scene_build.h"

#include <math.h>
#include <stdio.h>
#include <string.h>

void scene_material(const scene *s, dem_material *m) {
    memset(m, 0, sizeof *m);
    m->density = s->density;
    m->kn = s->kn;
    m->ks = s->ks_over_kn * s->kn;
    m->mu = s->mu;
    m->beta = s->beta;
    m->zeta_r = s->zeta_r;
    m->zeta_n = s->zeta_n;
    m->zeta_t = s->zeta_t;
    m->zeta_roll = s->rolling_damping;
    m->dashpot = s->dashpot == SCENE_DASHPOT_MASS ? DEM_DASHPOT_MASS : DEM_DASHPOT_RATIO;
    m->eta_n = s->eta_n;
    m->xt = s->eta_t_over_n;
    m->gamma_roll = s->gamma_roll;
    m->local_damping = s->local_damping;
    m->rolling = s->rolling;
}

void scene_env(const scene *s, dem_env *e) {
    memset(e, 0, sizeof *e);
    e->gx = s->gravity[0];
    e->gy = s->gravity[1];
    e->vdw = s->vdw;
    e->hamaker = s->hamaker;
    e->micro_separation = s->micro_separation;
    e->cut_fraction = s->vdw_cut_fraction;
}

void scene_bx_config(const scene *s, int test, int unsafe, bx_config *c) {
    bx_config_defaults(c);
    c->particles = s->particles;
    c->radius_min = s->radius_min;
    c->radius_max = s->radius_max;
    c->void_ratio = s->void_ratio;
    c->aspect = s->aspect;
    c->prepare_vdw = s->prepare_vdw;
    c->seed = s->seed;
    c->sigma3 = s->confining[test];
    c->strain_rate = s->strain_rate;
    c->max_axial_strain = s->max_axial_strain;
    c->servo_gain = s->servo_gain;
    c->wall_kn = s->walls_kn;
    c->wall_mu = s->walls_mu;
    scene_material(s, &c->mat);
    scene_env(s, &c->env);
    c->dt_safety = s->dt_safety;
    c->coordination = s->coordination;
    c->unsafe = unsafe;
    c->output_every = (int)s->output_every;
    c->threads = s->threads;
    c->overlap_limit = s->overlap_limit;
}

dem_world *scene_free_world(const scene *s, const scene_particles *p, int unsafe,
                            dem_timestep_info *ti, char *err, size_t errlen) {
    if (s->dt_safety > 1.0 && !unsafe) {
        snprintf(err, errlen, "%s: [run] dt_safety = %g is above 1 (the critical time step estimate); "
                 "refused unless --unsafe is given (for stability studies)", s->path, s->dt_safety);
        return NULL;
    }
    dem_world *w = dem_world_create(p->n);
    if (!w) {
        snprintf(err, errlen, "out of memory for %d particles", p->n);
        return NULL;
    }
    scene_material(s, &w->mat);
    scene_env(s, &w->env);
    w->threads = s->threads;
    w->overlap_limit = s->overlap_limit;
    w->keep.forces = 0; /* nothing a free scene writes or draws reads the particles' forces */
    for (int i = 0; i < p->n; i++) dem_world_add(w, p->x[i], p->y[i], p->r[i], p->vx[i], p->vy[i], p->omega[i]);
    int wall_rolling = 0;
    for (int k = 0; k < s->n_walls; k++) {
        const scene_wall *sw = &s->walls[k];
        int i = dem_world_add_wall(w, sw->from[0], sw->from[1], sw->to[0], sw->to[1]);
        if (i < 0) {
            dem_world_destroy(w);
            snprintf(err, errlen, "out of memory for the walls");
            return NULL;
        }
        /* docs/model.md: a disk-wall contact uses the particle material's kn, ks, beta, zeta_r and
         * zeta_n with the wall's own mu. */
        w->walls[i].kn = w->mat.kn;
        w->walls[i].ks = w->mat.ks;
        w->walls[i].mu = sw->mu;
        w->walls[i].rolling = sw->rolling;
        w->walls[i].vx = sw->velocity[0];
        w->walls[i].vy = sw->velocity[1];
        wall_rolling |= sw->rolling;
    }
    if (s->periodic) {
        w->cell.on = 1;
        w->cell.lx = p->box[1] - p->box[0];
        w->cell.ly = p->box[3] - p->box[2];
        w->cell.rate_x = s->cell_rate[0];
        w->cell.rate_y = s->cell_rate[1];
    }
    dem_world_prepare(w);
    dem_timestep_estimate(w, s->coordination, 0.0, wall_rolling, ti);
    if (s->dt_fixed > 0) {
        if (s->dt_fixed > ti->dt_crit && !unsafe) {
            snprintf(err, errlen, "%s: [run] dt = %g s is above the critical time step estimate %g s; refused "
                     "unless --unsafe is given (for stability studies)", s->path, s->dt_fixed, ti->dt_crit);
            dem_world_destroy(w);
            return NULL;
        }
        w->dt = s->dt_fixed;
    } else {
        w->dt = s->dt_safety * ti->dt_crit;
    }
    w->watch_rolling = w->dt > ti->dt_crit;
    return w;
}

dem_world *scene_free_world_load(const scene *s, int unsafe, dem_timestep_info *ti, char *err,
                                 size_t errlen) {
    scene_particles p;
    if (scene_particles_for(s, &p, err, errlen)) return NULL;
    dem_world *w = scene_free_world(s, &p, unsafe, ti, err, errlen);
    scene_particles_free(&p);
    return w;
}
