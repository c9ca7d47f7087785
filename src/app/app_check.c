/* app_check.c - `regolith check SCENE`: validate and print what the scene implies, without
 * running it: particles and masses, the critical and chosen time step (and which mode binds),
 * the van der Waals force Fv0 of a typical contact, each test's inertial number, the steps
 * to expect, and a time estimate from a short timing of this machine on such grains. */
#include <math.h>
#include <stdio.h>
#include <string.h>

#include "app.h"
#include "app_estimate.h"
#include "app_progress.h"
#include "bx_check.h"
#include "bx_test.h"
#include "dem_body.h"
#include "dem_rng.h"
#include "dem_timestep.h"
#include "scene_bed.h"
#include "scene_build.h"

/* What each [check] of a biaxial scene expects at each confining stress (bx_check.h), so a
 * scene's author sees the envelope's numbers before the run. */
static void print_bx_checks(const scene *s) {
    static const char *const qn[] = {"peak q", "peak phi", "residual phi", "max dilatancy"};
    for (int i = 0; i < s->n_checks; i++) {
        const scene_check *c = &s->checks[i];
        const int ratio = !strcmp(c->env, "ratio"), pa = c->quantity == CHECK_Q_PEAK_Q && !ratio;
        const char *where = ratio ? "Moon / Earth" : !strcmp(c->env, "difference") ? "Moon - Earth"
                            : c->env[0] ? c->env : "every environment";
        for (int t = 0; t < s->n_confining; t++) {
            double e, tol;
            bx_check_expect(c, s->confining[t], &e, &tol);
            const double u = pa ? 1e-3 : 1.0;
            printf("  check %-2d        %s, %s at sigma3 = %g Pa: expect %.4g +- %.3g%s%s\n", i + 1,
                   where, qn[c->quantity], s->confining[t], e * u, tol * u,
                   pa      ? " kPa"
                   : ratio ? ""
                           : " deg",
                   isnan(c->friction_angle[0]) ? "" : " (Mohr-Coulomb envelope)");
        }
    }
}

int app_check(const app_options *o, const scene *s) {
    char err[1024];
    printf("%s: valid %s scene '%s', environment %s (gravity %g %g m/s^2, van der Waals %s)\n",
           s->path, s->type == SCENE_BIAXIAL ? "biaxial" : "free", s->name, s->preset,
           s->gravity[0], s->gravity[1], s->vdw ? "on" : "off");
    double rate = app_measure_rate(s);
    if (s->type == SCENE_BIAXIAL) {
        bx_config c;
        scene_bx_config(s, 0, o->unsafe, &c);
        /* the step from a draw of at most 200,000 disks: check never allocates the full run */
        if (c.particles > 200000) c.particles = 200000;
        double dtc, dt, fv0, kv;
        const char *bind;
        if (bx_estimate(&c, &dtc, &dt, &fv0, &kv, &bind, err, sizeof err)) {
            fprintf(stderr, "regolith: %s: %s\n", s->path, err);
            return APP_EXIT_USAGE; /* the scene is refused */
        }
        const double rmean = 0.5 * (s->radius_min + s->radius_max);
        /* Mean disk area for radii uniform in [a, b]: pi (a^2 + ab + b^2) / 3. */
        const double a = s->radius_min, b = s->radius_max;
        const double mean_area = M_PI * (a * a + a * b + b * b) / 3.0;
        printf("  particles       %d disks, radius %g to %g m (uniform), density %g kg/m^3\n",
               s->particles, a, b, s->density);
        printf("  masses          %.4g to %.4g kg/m (mean %.4g), sample %.4g kg/m, solid area %.4g "
               "m^2\n",
               s->density * M_PI * a * a, s->density * M_PI * b * b, s->density * mean_area,
               s->density * mean_area * s->particles, mean_area * s->particles);
        printf("  sample          void ratio %.4f, about %.4g x %.4g m (aspect %g)\n",
               s->void_ratio, sqrt(mean_area * s->particles * (1 + s->void_ratio) / s->aspect),
               s->aspect * sqrt(mean_area * s->particles * (1 + s->void_ratio) / s->aspect),
               s->aspect);
        printf("  time step       critical %.4g s (%s binds", dtc, bind);
        if (kv > 0) printf("; van der Waals tail stiffness %.3g N/m per m vs kn %.3g", kv, s->kn);
        printf("), chosen %.4g s = %.2f x critical\n", dt, s->dt_safety);
        if (s->vdw)
            printf("  van der Waals   Fv0 = A B / (6 pi D^3) = %.4g N/m for two disks of radius "
                   "%.3g m "
                   "(A = %g J, D = %g m, beta = %g)\n",
                   fv0, rmean, s->hamaker, s->micro_separation, s->beta);
        else
            printf("  van der Waals   off\n");
        double total_steps = 0;
        for (int t = 0; t < s->n_confining; t++) {
            double I = s->strain_rate * 2 * rmean * sqrt(s->density / s->confining[t]);
            double shear = s->max_axial_strain / (s->strain_rate * dt);
            total_steps += shear + 130000.0;
            printf(
                "  test %-2d         sigma3 = %g Pa: inertial number %.3g (%s), %.3g shear steps\n",
                t, s->confining[t], I,
                I < 1e-3   ? "quasi-static"
                : I < 1e-2 ? "above 1e-3: not quasi-static"
                           : "above 1e-2: far too fast",
                shear);
        }
        double secs = rate > 0 ? total_steps * s->particles / rate : 0;
        printf("  expected        %.3g steps in all (about 1.3e5 of them preparing each sample)\n",
               total_steps);
        printf("  estimate        %.0f s on one core at %.3g particle-steps/s measured now; the "
               "tests run "
               "one per core\n",
               secs, rate);
        app_cost cost;
        if (app_cost_biaxial(o, s, 1, &cost, &dtc, &dt, err, sizeof err)) {
            fprintf(stderr, "regolith: %s: %s\n", s->path, err);
            return 1;
        }
        print_bx_checks(s);
        printf("  resources       about %.3g MB of memory (%d tests at once; %.3g MB available), "
               "%.3g s\n",
               cost.bytes / 1e6, cost.par, cost.mem_limit / 1e6, cost.seconds);
        if (app_cost_refuse(o, &cost, s->path, err, sizeof err)) {
            fprintf(stderr, "regolith: %s\n", err);
            return 1;
        }
    } else {
        dem_timestep_info ti;
        dem_world *w = NULL;
        if (s->bed.on) { /* the generated grains, not deposited: a check does not run the scene */
            scene_particles p;
            if (scene_bed_generate(s, &p, err, sizeof err) == 0) {
                w = app_free_world_from(o, s, &p, &ti, err,
                                        sizeof err); /* its cost refused if too high */
                scene_particles_free(&p);
            }
        } else {
            w = app_free_world(o, s, &ti, err, sizeof err); /* its cost refused if too high */
        }
        if (!w) {
            fprintf(stderr, "regolith: %s\n", err);
            return APP_EXIT_USAGE; /* the scene is refused */
        }
        double mmin = INFINITY, mmax = 0, mt = 0;
        const int n = dem_world_count(w);
        for (int i = 0; i < n; i++) {
            double m = 1.0 / dem_world_bodies(w)[i].inv_m;
            mmin = fmin(mmin, m);
            mmax = fmax(mmax, m);
            mt += m;
        }
        if (s->bed.on)
            printf("  particles       %d generated by [bed] (deposited when the scene runs), %d "
                   "walls\n",
                   n, s->n_walls);
        else
            printf("  particles       %d from %s, %d walls\n", n, s->particles_file, s->n_walls);
        printf("  masses          %.4g to %.4g kg/m, total %.4g kg/m\n", mmin, mmax, mt);
        for (int k = 0; k < dem_world_body_count(w); k++) {
            static const char *const drives[3] = {"velocity", "force", "free"};
            const dem_body_rigid *b = &dem_world_rigid_bodies(w)[k];
            char load[64] = "";
            if (b->drive == DEM_DRIVE_FORCE)
                snprintf(load, sizeof load, ", load %.4g N/m", b->load);
            char sched[96] = "";
            if (b->press_depth > 0)
                snprintf(sched, sizeof sched, ", pressed %.4g m, held %.4g s, lifted at %.4g m/s",
                         b->press_depth, b->hold, b->lift_speed);
            printf("  body %-2d         %s, %s drive, mass %.4g kg/m, width %.4g m%s%s\n", k + 1,
                   b->shape == DEM_BODY_DISK ? "disk" : "polyline", drives[b->drive], b->mass,
                   b->width, load, sched);
        }
        printf("  time step       critical %.4g s (%s binds), chosen %.4g s = %.2f x critical\n",
               ti.dt_crit, ti.binding, dem_world_dt(w), s->dt_safety);
        if (s->vdw)
            printf("  van der Waals   Fv0 = %.4g N/m for a typical contact\n", ti.fv0_typical);
        long steps = (long)ceil(s->duration / dem_world_dt(w));
        printf("  expected        %ld steps for %g s\n", steps, s->duration);
        printf("  estimate        %.2f s at %.3g particle-steps/s measured now\n",
               rate > 0 ? steps * (double)n / rate : 0, rate);
        dem_world_destroy(w);
    }
    return 0;
}
