/* app_strength.h - `regolith strength` (app_strength.c) and its picture (app_strength_chart.c). */
#ifndef APP_STRENGTH_H
#define APP_STRENGTH_H

#include <stddef.h>

#include "strength.h"

/* DIR/strength.png from the results of n environments and DIR/curves_<env>.csv. 0 or -1. */
int app_strength_chart(const strength_result *r, int n, const char *dir, char *err, size_t errlen);

/* The gallery card (app_strength_frames.c): the frames of one shear test per environment, drawn
 * side by side as it shears by the frame pipeline of regolith run (app_frames.h). */
typedef struct app_strength_card app_strength_card;
/* For scene s's [render], n environments (panels), the frames staged for dir. NULL with err. */
app_strength_card *app_strength_card_create(const scene *s, const char *const *envs, int n,
                                            const char *dir, char *err, size_t errlen);
/* Have so draw panel's test (the one at so->observe_point) into the card. */
void app_strength_card_watch(app_strength_card *c, int panel, strength_options *so);
/* ok: every test ran: the frames close with two seconds of the last one with the n
 * environments' envelopes r (panel k's is r[k]: its points and fitted line, c and phi) and go
 * into dir with poster.png (the last frame: the box sheared, the envelopes) and movie.mp4 when
 * movie (skipped with a message without ffmpeg); else they are dropped. Frees c. 0 or -1 with
 * err. */
int app_strength_card_finish(app_strength_card *c, const strength_result *r, int n, int ok,
                             int movie, int quiet, char *err, size_t errlen);

/* DIR/checks.json (app_strength_checks.c), the card's verdicts on the fitted envelopes of the n
 * environments, in the format the gallery page reads. 0 or -1 with err. */
int app_strength_checks(const strength_result *r, int n, const char *dir, char *err,
                        size_t errlen);

#endif
