#!/bin/sh
# run_tests.sh - run cmocka test programs, two at a time (this machine has two cores),
# print each program's report in order, then a summary. Exit status 1 if any failed.
# Usage: tools/run_tests.sh BIN...
set -u
[ $# -gt 0 ] || { echo "run_tests: no test programs given" >&2; exit 2; }
out=$(mktemp -d)
trap 'rm -rf "$out"' EXIT
jobs=${TEST_JOBS:-2}
i=0
for t in "$@"; do
    i=$((i + 1))
    echo "$i $t"
done | xargs -P "$jobs" -n 2 sh -c '
    start=$(date +%s.%N)
    "$1" > "'"$out"'/$0.log" 2>&1; echo $? > "'"$out"'/$0.rc"
    end=$(date +%s.%N)
    echo "$end $start" | awk "{printf \"%.1f\", \$1 - \$2}" > "'"$out"'/$0.time"'
fail=0
i=0
for t in "$@"; do
    i=$((i + 1))
    rc=$(cat "$out/$i.rc" 2>/dev/null || echo 99)
    tm=$(cat "$out/$i.time" 2>/dev/null || echo "?")
    echo "==== $t (${tm} s, exit $rc)"
    cat "$out/$i.log"
    [ "$rc" = 0 ] || fail=$((fail + 1))
done
echo "==== $# test programs, $fail failed"
[ "$fail" = 0 ]
