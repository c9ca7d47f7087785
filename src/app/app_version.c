/* app_version.c - the version the program reports (--version, summary.json). The Makefile
 * writes version.h from the VERSION file and `git describe --always --dirty` ("unknown"
 * outside a git checkout), and rewrites it only when either changes. */
#include "app.h"

#include "version.h"

const char *app_version(void) { return REGOLITH_VERSION " (git " REGOLITH_GIT ")"; }
