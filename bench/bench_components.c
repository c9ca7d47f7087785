/* bench_components.c - what each physics component costs per step, for
 * tools/bench_components.sh and `make bench-components`: the dense 4,000-disk periodic
 * packing of scenes/study/components_4000.scene with every component off, then each switched
 * on alone (study_components.h says which values), runs interleaved, medians.
 *
 *   build/bench/bench_components [SCENE] [steps] [repeats]
 *
 * Prints, per component, the median with it off (the all-off packing) and on:
 *   bench component=rolling state=off disks=4000 steps=5000 particle_steps_per_s=...
 *   bench component=rolling state=on disks=4000 steps=5000 particle_steps_per_s=... cost_pct=...
 * and the same for vdw, gravity, dashpot, local_damping, rotation_tracking and all; cost_pct
 * compares the fastest repeats (the least disturbed on a shared machine). Links the
 * core only. Not part of make test (no timing is asserted anywhere in the suite). */
#include <stdio.h>
#include <stdlib.h>

#include "study_components.h"

int main(int argc, char **argv) {
    const char *scene = argc > 1 ? argv[1] : "scenes/study/components_4000.scene";
    const long steps = argc > 2 ? atol(argv[2]) : 5000;
    const int repeats = argc > 3 ? atoi(argv[3]) : 3;
    study_cost c[STUDY_N_COMP];
    char err[1024];
    if (study_component_costs(scene, steps, repeats, c, err, sizeof err)) {
        fprintf(stderr, "bench_components: %s\n", err);
        return 1;
    }
    const study_cost *base = &c[STUDY_COMP_BASE];
    for (int k = 1; k < STUDY_N_COMP; k++) {
        printf("bench component=%s state=off disks=%d steps=%ld particle_steps_per_s=%.4g\n",
               study_component_key(k), base->disks, base->steps, base->particle_steps_per_s);
        printf("bench component=%s state=on disks=%d steps=%ld particle_steps_per_s=%.4g "
               "cost_pct=%.1f\n",
               study_component_key(k), c[k].disks, c[k].steps, c[k].particle_steps_per_s,
               c[k].cost_pct);
    }
    return 0;
}
