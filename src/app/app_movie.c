/* app_movie.c - movie.mp4 and poster.png (see app_movie.h). */
#include "app_movie.h"

#include <errno.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/wait.h>
#include <unistd.h>

#include "io_atomic.h"

/* Is prog an executable, given as a path or found on PATH? */
static int have_program(const char *prog) {
    if (strchr(prog, '/')) return access(prog, X_OK) == 0;
    const char *path = getenv("PATH");
    if (!path) return 0;
    char buf[1200];
    while (*path) {
        size_t n = strcspn(path, ":");
        snprintf(buf, sizeof buf, "%.*s/%s", (int)n, path, prog);
        if (n && access(buf, X_OK) == 0) return 1;
        path += n;
        if (*path == ':') path++;
    }
    return 0;
}

/* Run argv, wait; its exit status, or -1 when it could not be started. No shell: the paths
 * go to the program as they are. */
static int run_argv(char *const argv[]) {
    pid_t pid = fork();
    if (pid < 0) return -1;
    if (pid == 0) {
        execvp(argv[0], argv);
        _exit(127);
    }
    int st;
    while (waitpid(pid, &st, 0) < 0)
        if (errno != EINTR) return -1;
    return WIFEXITED(st) ? WEXITSTATUS(st) : -1;
}

int app_movie_write(const char *frames, const char *dir, int fps, char *err, size_t errlen) {
    char first[1200];
    snprintf(first, sizeof first, "%s/frame_00000.png", frames);
    if (access(first, R_OK)) return snprintf(err, errlen, "movie: no %s to encode", first), -1;
    const char *env = getenv("REGOLITH_FFMPEG");
    const char *ffmpeg = env && *env ? env : "ffmpeg";
    if (!have_program(ffmpeg) && !(env && *env) && access("tools/deps.sh", X_OK) == 0) {
        char *const inst[] = {"tools/deps.sh", "movie", NULL};
        run_argv(inst); /* says what it installs, or why it cannot */
    }
    if (!have_program(ffmpeg))
        return snprintf(err, errlen, "movie: skipped: no ffmpeg (%s) and none could be installed "
                        "(apt-get install ffmpeg, then make movie FRAMES=%s)", ffmpeg, dir), 1;
    char in[1200], out[1200], tmp[1300], rate[16];
    snprintf(in, sizeof in, "%s/frame_%%05d.png", frames);
    snprintf(out, sizeof out, "%s/movie.mp4", dir);
    snprintf(tmp, sizeof tmp, "%s/movie.tmp.%ld.mp4", dir, (long)getpid());
    snprintf(rate, sizeof rate, "%d", fps);
    char *const argv[] = {(char *)ffmpeg,
                          "-y",
                          "-loglevel",
                          "error",
                          "-framerate",
                          rate,
                          "-start_number",
                          "0",
                          "-i",
                          in,
                          "-c:v",
                          "libx264",
                          "-preset",
                          "veryfast",
                          "-crf",
                          "20",
                          "-pix_fmt",
                          "yuv420p",
                          "-vf",
                          "pad=ceil(iw/2)*2:ceil(ih/2)*2",
                          "-movflags",
                          "+faststart",
                          tmp,
                          NULL};
    int rc = run_argv(argv);
    if (rc != 0) {
        unlink(tmp);
        return snprintf(err, errlen, "movie: %s exited with status %d encoding %s", ffmpeg, rc, in),
               -1;
    }
    if (rename(tmp, out)) {
        unlink(tmp);
        return snprintf(err, errlen, "movie: cannot move %s to %s", tmp, out), -1;
    }
    return 0;
}

long app_poster_frame(const probe_set *ps, double poster, double interval, long n_frames) {
    if (n_frames <= 0) return 0;
    double t = NAN;
    if (poster >= 0) {
        t = poster;
    } else if (ps && probe_set_count(ps) > 0 && probe_set_rows(ps) > 1) {
        const double *ts = probe_set_times(ps), *v = probe_set_values(ps, 0);
        double best = -1;
        for (int i = 1; i < probe_set_rows(ps); i++) {
            const double dt = ts[i] - ts[i - 1];
            if (!(dt > 0) || !isfinite(v[i]) || !isfinite(v[i - 1])) continue;
            const double rate = fabs(v[i] - v[i - 1]) / dt;
            if (rate > best) best = rate, t = ts[i];
        }
        if (best <= 0) t = NAN; /* nothing changed: the last frame */
    }
    if (isnan(t) || !(interval > 0)) return n_frames - 1;
    const double k = floor(t / interval + 0.5);
    return k < 0 ? 0 : k > n_frames - 1 ? n_frames - 1 : (long)k;
}

int app_poster_write(const char *frames, const char *dir, long frame, char *err, size_t errlen) {
    char src[1200], dst[1200];
    snprintf(src, sizeof src, "%s/frame_%05ld.png", frames, frame);
    snprintf(dst, sizeof dst, "%s/poster.png", dir);
    FILE *in = fopen(src, "rb");
    if (!in) return snprintf(err, errlen, "poster: cannot open %s", src), -1;
    io_file f;
    if (io_open(&f, dst, err, errlen)) {
        fclose(in);
        return -1;
    }
    char buf[65536];
    size_t n;
    while ((n = fread(buf, 1, sizeof buf, in)) > 0)
        if (fwrite(buf, 1, n, f.fp) != n) break;
    int bad = ferror(in);
    fclose(in);
    if (bad) {
        io_abort(&f);
        return snprintf(err, errlen, "poster: cannot read %s", src), -1;
    }
    return io_commit(&f, err, errlen);
}
