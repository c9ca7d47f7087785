/* app_checkpoint.c - see app_checkpoint.h. */
#include "app_checkpoint.h"

#include <errno.h>
#include <math.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include <unistd.h>

#include "io_state.h"

/* The loop's own state beside the world's: where it stands and how much of the trajectory is
 * its own. */
typedef struct {
    int64_t k;
    int64_t traj_bytes;
} run_free_state;

/* Settings that change what a resumed run writes: they must be the ones the state was made
 * with (the duration may differ: a run can be extended). */
static void output_params(const scene *s, double v[4]) {
    v[0] = (double)s->output_every;
    v[1] = s->trajectory;
    v[2] = s->vtk;
    v[3] = (double)(s->vtk_every > 0 ? s->vtk_every : s->output_every);
}
static const char *const output_names[4] = {"run.output_every", "run.trajectory", "output.vtk",
                                            "output.vtk_every"};

int app_ckpt_due(const scene *s, const dem_world *w) {
    if (s->checkpoint_steps > 0) return dem_world_steps(w) % s->checkpoint_steps == 0;
    if (s->checkpoint_seconds > 0)
        return floor(dem_world_time(w) / s->checkpoint_seconds) !=
               floor((dem_world_time(w) - dem_world_dt(w)) / s->checkpoint_seconds);
    return 0;
}

/* Copy the first n bytes of the file at from into fp. */
static int copy_prefix(const char *from, FILE *fp, int64_t n, char *err, size_t errlen) {
    FILE *in = fopen(from, "rb");
    if (!in) return snprintf(err, errlen, "cannot read %s: %s", from, strerror(errno)), -1;
    char buf[65536];
    int64_t left = n;
    while (left > 0) {
        size_t want = left < (int64_t)sizeof buf ? (size_t)left : sizeof buf;
        size_t got = fread(buf, 1, want, in);
        if (got == 0) break;
        if (fwrite(buf, 1, got, fp) != got) break;
        left -= (int64_t)got;
    }
    fclose(in);
    if (left > 0)
        return snprintf(err, errlen, "%s is shorter than the checkpoint says (%lld bytes missing)",
                        from, (long long)left),
               -1;
    return 0;
}

int app_ckpt_save_free(const scene *s, const char *dir, const dem_world *w, long k, io_file *traj,
                       const io_vtk *vtk) {
    char err[1400], path[1200];
    run_free_state rs = {k, 0};
    if (traj && traj->fp) {
        /* the rows so far, copied whole beside the state (the trajectory itself is committed
         * only when the run ends) */
        if (fflush(traj->fp)) {
            fprintf(stderr, "regolith: cannot write %s: %s\n", traj->path, strerror(errno));
            return -1;
        }
        rs.traj_bytes = (int64_t)ftell(traj->fp);
        io_file f;
        snprintf(path, sizeof path, "%s/checkpoint.trajectory", dir);
        if (io_open(&f, path, err, sizeof err) ||
            copy_prefix(traj->tmp, f.fp, rs.traj_bytes, err, sizeof err) ||
            io_commit(&f, err, sizeof err)) {
            io_abort(&f);
            fprintf(stderr, "regolith: %s\n", err);
            return -1;
        }
    }
    const size_t nv = vtk ? io_vtk_state_size(vtk) : 0;
    void *vb = vtk ? malloc(nv) : NULL;
    io_state_out *o = vtk && !vb ? NULL : io_state_begin("free");
    if (!o) {
        free(vb);
        fprintf(stderr, "regolith: out of memory writing the checkpoint\n");
        return -1;
    }
    double v[4];
    output_params(s, v);
    for (int q = 0; q < 4; q++) io_state_put_param(o, output_names[q], v[q]);
    io_state_put_blob(o, "RUNF", &rs, sizeof rs);
    if (vtk) {
        io_vtk_state_get(vtk, vb);
        io_state_put_blob(o, "VTKS", vb, nv);
        free(vb);
    }
    snprintf(path, sizeof path, "%s/checkpoint.state", dir);
    if (io_state_commit(o, w, path, err, sizeof err)) {
        fprintf(stderr, "regolith: %s\n", err);
        return -1;
    }
    return 0;
}

int app_ckpt_resume_free(const scene *s, const char *dir, dem_world *w, long nsteps, io_file *traj,
                         io_vtk *vtk, long *k) {
    char err[1400], path[1200];
    snprintf(path, sizeof path, "%s/checkpoint.state", dir);
    io_state *st = io_state_read(path, err, sizeof err);
    if (!st) {
        fprintf(stderr, "regolith: --resume: %s\n", err);
        return -1;
    }
    int rc = -1;
    size_t len = 0;
    const void *blob = io_state_blob(st, "RUNF", &len);
    run_free_state rs;
    if (strcmp(io_state_kind(st), "free") || !blob || len != sizeof rs) {
        fprintf(stderr,
                "regolith: --resume: %s is a state of a %s run, not of a free scene's run\n", path,
                io_state_kind(st));
        goto out;
    }
    memcpy(&rs, blob, sizeof rs);
    double v[4];
    output_params(s, v);
    for (int q = 0; q < 4; q++) {
        double had;
        if (io_state_param(st, output_names[q], &had) || had != v[q]) {
            fprintf(stderr,
                    "regolith: --resume: %s was made with %s = %g, this scene has %g: the outputs "
                    "would "
                    "not continue the same files\n",
                    path, output_names[q], had, v[q]);
            goto out;
        }
    }
    if (rs.k < 0 || rs.k > nsteps) {
        fprintf(stderr,
                "regolith: --resume: %s is at step %lld, past this scene's duration (%ld steps)\n",
                path, (long long)rs.k, nsteps);
        goto out;
    }
    if (io_state_apply(st, w, err, sizeof err)) {
        fprintf(stderr, "regolith: --resume: %s\n", err);
        goto out;
    }
    if (traj && traj->fp) {
        snprintf(path, sizeof path, "%s/checkpoint.trajectory", dir);
        rewind(traj->fp); /* the saved rows start with the header written already */
        if (copy_prefix(path, traj->fp, rs.traj_bytes, err, sizeof err)) {
            fprintf(stderr, "regolith: --resume: %s\n", err);
            goto out;
        }
    }
    blob = io_state_blob(st, "VTKS", &len);
    if (vtk && (!blob || io_vtk_state_set(vtk, blob, len))) {
        fprintf(stderr,
                "regolith: --resume: %s/checkpoint.state holds no usable ParaView series state\n",
                dir);
        goto out;
    }
    *k = (long)rs.k;
    rc = 0;
out:
    io_state_free(st);
    return rc;
}

void app_ckpt_biaxial_files(const app_options *o, const scene *s, const char *sample,
                            const char *ckpt, bx_files *f) {
    memset(f, 0, sizeof *f);
    f->save_sample = sample;
    f->from_sample = s->sample_from[0] ? s->sample_from : NULL;
    f->checkpoint = ckpt;
    f->checkpoint_steps = s->checkpoint_steps;
    f->checkpoint_seconds = s->checkpoint_seconds;
    if (!o->resume) return;
    if (access(ckpt, R_OK) == 0)
        f->resume = ckpt;
    else if (access(sample, R_OK) == 0)
        f->from_sample = sample;
}
