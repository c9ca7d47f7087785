/* io_atomic.h - output files that appear whole or not at all.
 *
 * A file is written to "<path>.tmp.<host>.<pid>" in the same folder and renamed over <path> only
 * when complete (rename within one file system is atomic), so a failed or interrupted run
 * leaves the earlier file in place and never a half-written one. */
#ifndef IO_ATOMIC_H
#define IO_ATOMIC_H

#include <stddef.h>
#include <stdio.h>

typedef struct {
    FILE *fp;
    char tmp[1100];
    char path[1024];
} io_file;

/* Open for writing. Returns 0, or -1 with a message naming the path. */
int io_open(io_file *f, const char *path, char *err, size_t errlen);
/* Flush, close and rename into place. Returns 0 or -1 (the temporary is removed). */
int io_commit(io_file *f, char *err, size_t errlen);
/* Close and remove the temporary; the earlier file at path is untouched. Safe to call twice. */
void io_abort(io_file *f);
struct cJSON;
/* A JSON document, printed (two-space indents, a final newline) and written as above; root is
 * deleted either way. Returns 0 or -1 with a message naming the path. */
int io_write_json(const char *path, struct cJSON *root, char *err, size_t errlen);
/* Remove what runs that no longer exist left in dir: "NAME.tmp.PID" files and
 * ".frames.new.PID" folders (a run's frames before they are moved into place) whose PID is
 * not a live process (SIGKILL gives a run no chance to clean up). A ".commit.PID" marker of a
 * dead run means it was killed while moving its frames into place: it is removed and the
 * return value is 1 (the folder may hold frames of two runs); otherwise 0. A missing folder
 * is no error. */
int io_clean_stale(const char *dir);
/* Remove a folder and the files in it (not sub-folders). 0 or -1. */
int io_remove_flat_dir(const char *dir);
/* mkdir -p. Returns 0 or -1 with a message naming the folder. */
int io_mkdirs(const char *dir, char *err, size_t errlen);

#endif
