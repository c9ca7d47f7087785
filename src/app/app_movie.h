/* app_movie.h - the movie and the poster of a run: movie.mp4 and poster.png beside its
 * frames (frame_NNNNN.png). */
#ifndef APP_MOVIE_H
#define APP_MOVIE_H

#include <stddef.h>

#include "probe.h"

/* Encode dir/frame_%05d.png into dir/movie.mp4 at fps (H.264, crf 20, veryfast: the flags of
 * render.mk's make movie). ffmpeg is $REGOLITH_FFMPEG if set, else the ffmpeg on PATH,
 * installed first by tools/deps.sh movie (from the current folder) when missing.
 * Returns 0 written, 1 skipped (no ffmpeg to be had: the message in err says so), -1 failed. */
int app_movie_write(const char *frames, const char *dir, int fps, char *err, size_t errlen);

/* The frame the poster shows: the frame nearest `poster` (a time or a strain; interval per
 * frame) when poster >= 0; else, with probes, the frame where the first probe of sets[0]
 * changes fastest (the largest |dv / dt| between two samples); else the last frame. */
long app_poster_frame(const probe_set *ps, double poster, double interval, long n_frames);

/* Copy dir/frame_NNNNN.png (frame) to dir/poster.png, whole or not at all. 0 or -1 with err. */
int app_poster_write(const char *frames, const char *dir, long frame, char *err, size_t errlen);

#endif
