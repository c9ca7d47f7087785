#!/bin/sh
# test_private.sh - the world's state is the core's own: no file outside src/core includes
# src/core/dem_world_impl.h (the struct behind the opaque dem_world of dem_world.h), nor a
# core header that includes it directly or through another (dem_integrate.h, dem_force.h, ...:
# the set is found from the includes, not listed). Outside the core the world is used through
# dem_world.h's functions.
#
# Two white-box tests are let in, by name: they test the core's force stage itself, below the
# public step (the pair loops against the contact law on hand-set pairs and histories, and the
# pair loops' builds and plans against each other), which no public function exposes.
#
# The check is tested first on scratch trees: one with a planted include must fail (directly
# and through a header), a clean one must pass. Run from anywhere (make test runs it).
set -u
ROOT=$(cd "$(dirname "$0")/.." && pwd)
WHITE_BOX="tests/test_laws.c tests/test_determinism.c"
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
fails=0
ok() { echo "[       OK ] $*"; }
bad() { echo "[  FAILED  ] $*"; fails=$((fails + 1)); }

# The private headers of the tree at $1, one name a line: dem_world_impl.h and every core
# header that includes one of them, to a fixed point.
private_headers() {
    echo dem_world_impl.h > "$tmp/set"
    while :; do
        n=$(wc -l < "$tmp/set")
        for h in "$1"/src/core/*.h; do
            [ -e "$h" ] || continue
            b=$(basename "$h")
            grep -qx "$b" "$tmp/set" && continue
            sed -n 's/^[[:space:]]*#[[:space:]]*include[[:space:]]*"\([^"]*\)".*/\1/p' "$h" | sed 's#.*/##' |
                grep -qxF -f "$tmp/set" && echo "$b" >> "$tmp/set"
        done
        [ "$(wc -l < "$tmp/set")" = "$n" ] && break
    done
    cat "$tmp/set"
}

# Every include of a private header by a file outside src/core of the tree at $1, as
# file:line: header (the white-box tests left out); exit status 1 when there is one.
violations() {
    private_headers "$1" > "$tmp/private"
    found=0
    for f in $(cd "$1" && find src tests bench tools fuzz -name '*.[ch]' 2>/dev/null | sort); do
        case "$f" in src/core/*) continue ;; esac
        white=0
        for t in $WHITE_BOX; do [ "$f" = "$t" ] && white=1; done
        [ $white = 1 ] && continue
        grep -n '^[[:space:]]*#[[:space:]]*include[[:space:]]*"' "$1/$f" |
            sed 's/^\([0-9]*\):.*"\([^"]*\)".*/\1 \2/' | while read -r line inc; do
                base=${inc##*/}
                grep -qxF "$base" "$tmp/private" && echo "$f:$line: $inc"
            done > "$tmp/hits"
        if [ -s "$tmp/hits" ]; then cat "$tmp/hits"; found=1; fi
    done
    [ $found = 0 ]
}

# The check itself, on scratch trees.
s="$tmp/scratch"
mkdir -p "$s/src/core" "$s/src/app" "$s/tests"
printf 'struct dem_world { int n; };\n' > "$s/src/core/dem_world_impl.h"
printf '#include "dem_world_impl.h"\n' > "$s/src/core/dem_inner.h"
printf '#include "dem_inner.h"\n' > "$s/src/core/dem_outer.h"
printf '#include "dem_world.h"\n' > "$s/src/core/dem_world.h"
printf '#include "dem_world.h"\nint main(void) { return 0; }\n' > "$s/src/app/app_x.c"
printf '#include "dem_world_impl.h"\n' > "$s/src/core/dem_world.c"
if violations "$s" > "$tmp/out"; then ok "a clean tree passes"; else bad "a clean tree passes"; cat "$tmp/out"; fi
printf '#include "dem_world.h"\n#include "dem_world_impl.h"\n' > "$s/src/app/app_x.c"
if violations "$s" > "$tmp/out"; then bad "a planted #include \"dem_world_impl.h\" fails"
else ok "a planted #include \"dem_world_impl.h\" fails ($(cat "$tmp/out"))"; fi
printf '#include "../core/dem_outer.h"\n' > "$s/tests/test_x.c"
printf '#include "dem_world.h"\n' > "$s/src/app/app_x.c"
if violations "$s" > "$tmp/out"; then bad "an include through a core header that includes it fails"
else ok "an include through a core header that includes it fails ($(cat "$tmp/out"))"; fi

# The repository.
if violations "$ROOT" > "$tmp/out"; then
    ok "no file outside src/core includes the world's private state ($(private_headers "$ROOT" | tr '\n' ' '))"
else
    bad "files outside src/core include the world's private state (use dem_world.h's functions):"
    sed 's/^/    /' "$tmp/out"
fi
[ $fails = 0 ]
