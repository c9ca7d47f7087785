/* scene_bed_compact.h - compacting a deposited bed to a target void ratio ([bed] void_ratio).
 *
 * The method: the biaxial protocol's friction decay, under the scene's gravity instead of a
 * servo. The void ratio a granular packing comes to rest at is set mainly by the friction
 * active while it packs (frictionless disks jam densest, e ~ 0.19 for radii spread 2:1;
 * frictional ones looser, e ~ 0.33 for the lunar material). So the deposit, at rest with the
 * material's friction, has its inter-particle and wall friction (and the rolling cap with it:
 * rolling resistance alone holds a frictionless packing loose) lowered in stages; at each
 * stage gravity drives the grains that no longer hold into a denser packing. As soon as the
 * interior's void ratio reaches the target (plus a little, for the last creep) the material's
 * friction is restored, which freezes the packing: raising friction never loosens a static
 * packing. Chosen over tapping or vibration because it compacts the whole depth alike (a tap's
 * wave decays downwards and densifies the top first), needs no new boundary motion, and is the
 * protocol the calibration's samples were made with, so a bed compacted to their e is made the
 * same way.
 *
 * Measured in the bed's interior (away from walls, floor and surface, where the packing is
 * looser): e = (A - A_s) / A_s over a window of area A holding solid area A_s (each disk
 * clipped to the window). */
#ifndef SCENE_BED_COMPACT_H
#define SCENE_BED_COMPACT_H

#include <stddef.h>

#include "dem_world.h"
#include "scene.h"

/* The void ratio in win (xmin ymin xmax ymax) of the world's grains. */
double scene_bed_void_ratio(const dem_world *w, const double win[4]);

/* The void ratio of a cut bed's standing block (the grains left of [bed] remove's x: the
 * face), inside two largest diameters from its side, floor and top (the crest level `top`),
 * into *e_block; of its wedge, the x range of [run] ramp_probe at the same depths, into
 * *e_wedge; and of the block behind the wedge into *e_back (NaN when the scene has no cut or
 * the window is empty). The gravity ramp measures them as g rises: the state the wall fails
 * in, the wedge (which shears, and dilates) apart from the rest (which only carries weight). */
void scene_bed_cut_void_ratio(const scene *env, const dem_world *w, double top, double *e_block,
                              double *e_wedge, double *e_back);

/* The interior window of a settled bed: [bed] void_window, or the grains' x span less three
 * largest diameters each side, from three diameters above the floor (the lowest grain) to three
 * below the surface (the mean of the highest grain top in bins of two diameters); in a box
 * under eight diameters across, the margins shrink (to one diameter) so that two diameters
 * are left. 0, or -1 when the bed is under four diameters tall or wide. */
int scene_bed_interior(const scene *s, const dem_world *w, double win[4]);

/* Reads the window the void ratio is measured in again from the world (a moving lid). */
typedef void (*scene_window_fn)(const dem_world *w, void *user, double win[4]);

/* The friction-decay stages on any world: the method above, shared by scene_bed_compact and
 * the shear box's sample (shear_box.c). Friction (grains, walls, rolling cap) is lowered by
 * x 0.6 a stage, to 0 below 0.002 of the material's; each stage steps until the void ratio in
 * win (read again by fn before each reading when fn is given) reaches e_stop, the grains are at
 * rest (mean kinetic energy per grain below rest_ke after t_min) or t_cap has passed; then the
 * material's friction is restored. 1 reached (at once, or at stage *stages with friction
 * factor *f), 0 not even without friction, -1 a blow-up or a signal (err). *e: the last
 * reading. */
int scene_friction_decay(const scene *s, dem_world *w, double win[4], scene_window_fn fn,
                         void *user, double e_stop, double rest_ke, double t_min, double t_cap,
                         double *e, double *f, int *stages, char *err, size_t errlen);

typedef struct {
    double e_deposit; /* the interior's void ratio as deposited */
    double e_final;   /* after compaction (or e_deposit without void_ratio) */
    double mu_final;  /* the friction at which the target was reached (the material's
                             * when the deposit was already there) */
    double window[4];
    int stages;
    long steps;
} scene_bed_compaction;

/* Compact the settled bed of w (at rest, the material's friction, the settling damping) to
 * s->bed.void_ratio. rest_ke: the rest threshold per grain (J/m); t_min: the least time a stage
 * runs before it may be at rest (s). 0, or -1 with err saying what was reached. */
int scene_bed_compact(const scene *s, dem_world *w, double rest_ke, double t_min,
                      scene_bed_compaction *out, char *err, size_t errlen);

#endif
