/* study_components.h - what each optional physics component costs per step ("Model
 * no more than a scene needs"), measured on a dense periodic packing (a free scene, e.g.
 * scenes/study/components_4000.scene, with every component off).
 *
 * The components: rolling resistance (beta = 1.5, zeta_r = 1 if the scene has none), van der
 * Waals (the moon preset's A and D unless the scene sets them), gravity (9.81 m/s^2), the
 * normal dashpot (zeta_n = 0.2), local damping (alpha = 0.1), rotation tracking (theta per
 * particle, for frames coloured by rotation). Each is timed switched on alone, against the
 * scene with all off ("base"), and all of them together ("all"). Measurements are
 * interleaved (repeat 1 of every variant, then repeat 2, ...) so a burst of load on a shared
 * machine hits all alike; each variant's speed is the median over the repeats, its cost the
 * ratio of the fastest repeats (on a loaded machine medians of three moved by +-15 %).
 * Force-chain lists are not a step cost: frames build them from the neighbour list when they
 * capture a frame (app_frames.c), and nothing else does. */
#ifndef STUDY_COMPONENTS_H
#define STUDY_COMPONENTS_H

#include <stddef.h>

enum {
    STUDY_COMP_BASE = 0,
    STUDY_COMP_ROLLING,
    STUDY_COMP_VDW,
    STUDY_COMP_GRAVITY,
    STUDY_COMP_DASHPOT,
    STUDY_COMP_LOCAL_DAMPING,
    STUDY_COMP_ROTATION,
    STUDY_COMP_ALL,
    STUDY_N_COMP
};

const char *study_component_key(int c);   /* "base", "rolling", "vdw", ... */
const char *study_component_name(int c);  /* "rolling resistance", ... */

typedef struct {
    int component;
    int disks;
    long steps;
    int repeats;
    double seconds_median;
    double particle_steps_per_s;    /* median */
    double seconds_min;             /* the fastest repeat: the least disturbed by other load */
    double cost_pct;                /* extra time per step against "base", per cent, from the
                                     * fastest repeats (medians move with the machine's load) */
} study_cost;

/* Time every variant: `steps` steps each, `repeats` times. out has STUDY_N_COMP entries.
 * Returns 0 or -1 with err (the scene could not be loaded or built). */
int study_component_costs(const char *scene_path, long steps, int repeats, study_cost *out,
                          char *err, size_t errlen);

#endif
