#!/bin/sh
# bench_components.sh - what each physics component of regolith costs per step:
# the dense 4,000-disk periodic packing of scenes/study/components_4000.scene (the benchmark
# packing of scenes/bench/hooke_4000.scene, under the same pure shear) with every component
# off, and with each switched on alone: rolling resistance, van der Waals, gravity, a dashpot,
# local damping, rotation tracking, and all of them. One thread; the runs are interleaved
# (repeat 1 of every variant, then repeat 2, ...) so a burst of load on a shared machine hits
# them alike; each figure is the median of RUNS=3.
#
# Usage: tools/bench_components.sh          (make bench-components; make bench may call it)
#        STEPS=2000 RUNS=1 tools/bench_components.sh    a quick look
# Output, one line per component and state:
#   bench component=rolling state=off disks=4000 steps=5000 particle_steps_per_s=2.3e+07
#   bench component=rolling state=on disks=4000 steps=5000 particle_steps_per_s=2.1e+07 cost_pct=9.5
set -eu
ROOT=$(cd "$(dirname "$0")/.." && pwd)
cd "$ROOT"
STEPS=${STEPS:-5000}
RUNS=${RUNS:-3}
make -s --no-print-directory build/bench/bench_components >&2
exec build/bench/bench_components scenes/study/components_4000.scene "$STEPS" "$RUNS"
