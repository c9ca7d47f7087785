/* scene_ramp.h - the gravity ramp of a free scene ([run] gravity_ramp): a geotechnical
 * centrifuge in software. Gravity's factor n(t) = start for t < hold, then
 * start exp(rate (t - hold)): a constant relative rate d ln g / dt, because the critical
 * heights it must find span a decade and more (a weak bed fails below the environment's g, the
 * shipped Moon's at several times it), and the quasi-static condition is on the relative
 * change of g over the wall's own time sqrt(H / g), which an exponential keeps below
 * rate sqrt(H / g) everywhere. The wall fails when a height probe (its crest) has dropped by more
 * than `drop` below its first value. The failure's factor n_fail gives the critical height at
 * the environment's own g:
 *     H_c(g) = H n_fail,   H = the probe's first value less `floor`,
 * because a Mohr-Coulomb soil's H_c = (4 c / (rho g)) tan(45 + phi / 2) goes as 1 / g when c
 * and phi do not change with g. Here they do not: van der Waals' pull-off and the contact
 * laws hold no g, so raising g is the centrifuge's similitude (gamma grows, c and phi stay).
 * The ramp must be slow against the wall's own time sqrt(H / g) for the failure to be the
 * quasi-static one (docs/building_blocks.md "Gravity ramp").
 *
 * Deterministic: a pure function of the samples it is given. */
#ifndef SCENE_RAMP_H
#define SCENE_RAMP_H

#include <stddef.h>

#include "scene.h"

void scene_ramp_defaults(scene_ramp *r);

/* The ramp's keys: rate > 0 with a height probe of the scene and a drop; none of the others
 * without rate. at: where gravity_ramp is (file:line) or NULL; file for the rest. 0 or -1. */
int scene_ramp_validate(const scene *s, const char *at, const char *file, char *err, size_t n);

/* The gravity factor at time t. */
double scene_ramp_factor(const scene_ramp *r, double t);

/* The ramp's state while a world runs. */
typedef struct {
    int started; /* a first sample was seen */
    double y0;   /* the probe's first value (m) */
    int failed;
    double t_fail;    /* s */
    double n_fail;    /* the factor at the failure */
    double drop_fail; /* m: the drop when it was seen */
    /* The void ratio of the standing block (interior: two largest diameters from its sides,
     * floor and top) and of its wedge (the ramp probe's x range, the same depths), at the
     * first sample, at the last sample before the failure (the state that fails: the one the
     * failure is seen in has already moved by ramp_drop) and at the failure; app_ramp_sample
     * measures them at every sample (read them only when started, failed) */
    double e_start, e_before, e_fail, e_wedge_start, e_wedge_before, e_wedge_fail;
    double e_back_start, e_back_before;    /* the block behind the wedge */
    double e_now, e_wedge_now, e_back_now; /* at the latest sample */
} scene_ramp_state;

/* One sample of the probe (value y at time t): records the failure at the first sample whose
 * drop y0 - y exceeds r->drop. Returns 1 when the failure was seen at this sample. NaN samples
 * (no grain in the band) are skipped. */
int scene_ramp_observe(const scene_ramp *r, scene_ramp_state *st, double t, double y);

/* Whether the run should end at time t: `after` seconds past the failure. */
int scene_ramp_done(const scene_ramp *r, const scene_ramp_state *st, double t);

/* H (m), and the critical height H n_fail at the environment's g (NAN before a failure). */
double scene_ramp_height(const scene_ramp *r, const scene_ramp_state *st);
double scene_ramp_critical_height(const scene_ramp *r, const scene_ramp_state *st);

#endif
