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
/* mkdir -p. Returns 0 or -1 with a message naming the folder. */
int io_mkdirs(const char *dir, char *err, size_t errlen);

#endif
