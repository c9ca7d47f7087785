#!/bin/sh
# bench.sh - regolith's speed on the common 2D DEM benchmark (bench/peers/README.md), side
# by side with LAMMPS and LIGGGHTS when they are installed, in one invocation. Everything it
# reads is in the repository: the particle sets in bench/data, the peers' inputs in bench/peers.
#
# Usage (make bench calls this after building ./regolith):
#   tools/bench.sh                 every measurement, medians of RUNS=3 runs
#   QUICK=1 tools/bench.sh         a sanity run: a tenth of the steps, one run each
#   PEERS=1 tools/bench.sh         apt-get install lammps and liggghts first if missing
#   PEERS=0 tools/bench.sh         regolith only
#   (default PEERS=auto: the peers that are installed run, nothing is installed)
#   ONLY="hooke-rolling:40000"     restrict to some model:disks pairs (space separated)
#   THREADS="1 2"                  the thread (rank) counts to measure
#   FRAMES=0                       skip the frames measurement (default: on, off in QUICK)
#   SIZES=0                        skip the cost-against-size sweep (default: on, off in QUICK;
#                                  with ONLY, run when ONLY names "sizes")
#   PIN=0                          do not pin one-thread runs (default: round r's on CPU r mod n)
#
# Output on stdout, one line per measurement (medians of the runs):
#   bench code=regolith model=hooke-rolling disks=40000 threads=1 steps=5000 seconds=... \
#         particle_steps_per_s=... peak_rss_mb=...
# then the same lines for code=lammps and code=liggghts, then
#   ratio regolith/lammps model=hooke-rolling disks=40000 threads=1 value=...
#   ratio regolith/lammps model=jiang ...    (regolith's full Jiang model against LAMMPS's
#                                             benchmark law: the issue's ">= 2x" target)
#   speedup code=regolith model=... disks=... threads=2 value=...   (over its own one thread)
#   scale code=regolith model=hooke-rolling threads=... disks=400000/4000 value=...
#                                            (cost per particle-step, 400k over 4k)
#   (ratio, speedup and scale: value= is the median over the runs of the ratio within each
#   run, both cases measured minutes apart; of_medians= the ratio of the two medians, which
#   can pair one case's fast window with the other's slow one on this machine)
#   size code=regolith model=hooke-rolling disks=... threads=1 steps=... ns_per_particle_step=...
#         (the 4,000 set replicated 1x1, 2x1, 2x2, 3x3, 5x5, 10x10: where the cost per
#         particle-step changes with size: docs/performance.md)
#   frames code=regolith disks=40000 threads=... width=1280 height=720 draw_ms=... encode_ms=...
#         interval_ms=... held_median_ms=... held_max_ms=... particle_steps_per_s=...
#         (scenes/bench/frames_40000.scene: a frame every 100 steps while the cell shears; the
#         renderer's median draw and PNG encode times per frame, the mean time between frames,
#         and how long the simulation was held up per frame, median and worst: the wait for a
#         free frame plus the copy of the world; REGOLITH_FRAME_STATS in src/app/app_render_dl.c)
# Progress goes to stderr. The medians are also written, one row per measurement, to
# bench/results/<cpu>-<n>cpu.csv (replaced by a full run; a QUICK run writes
# build/bench/quick.csv and an ONLY run build/bench/only.csv instead, so neither overwrites
# real results).
#
# How each code is timed, so that the numbers compare:
#   seconds      the time-stepping loop only: regolith's summary.json loop_seconds (from the
#                first step to the last, after dem_world_setup has built the first neighbour
#                list), LAMMPS's and LIGGGHTS's "Loop time" (the same span: their set-up builds
#                the first list); set-up and file reading excluded
#   peak_rss_mb  the whole process's peak resident memory, libraries included, from
#                /usr/bin/time -f %M (getrusage of the child); with two MPI ranks it is the
#                largest single process
# The runs are interleaved (run 1 of every measurement, then run 2, ...), so a burst of load
# on this shared machine hits all codes alike; compare the ratios, not the absolute numbers.
set -eu
ROOT=$(cd "$(dirname "$0")/.." && pwd)
cd "$ROOT"
QUICK=${QUICK:-0}
PEERS=${PEERS:-auto}
RUNS=${RUNS:-3}
THREADS=${THREADS:-1 2}
[ "$QUICK" = 1 ] && RUNS=${QUICK_RUNS:-1}
OUT="$ROOT/build/bench"
mkdir -p "$OUT"
log() { echo "bench: $*" >&2; }

# --- data -----------------------------------------------------------------------------------
PEERS_DIR="$ROOT/bench/peers"
D4="$ROOT/bench/data/pack_4000.data"
D40="$OUT/pack_40000.data"
if [ ! -f "$D40" ] || [ "$ROOT/bench/data/pack_40000.data.gz" -nt "$D40" ]; then
    gunzip -c "$ROOT/bench/data/pack_40000.data.gz" > "$D40.tmp" && mv "$D40.tmp" "$D40"
fi

# --- tools ----------------------------------------------------------------------------------
apt_install() {
    log "installing Debian packages: $*"
    export DEBIAN_FRONTEND=noninteractive
    apt-get -o DPkg::Lock::Timeout=300 install -y --no-install-recommends "$@" >/dev/null 2>&1 ||
        { apt-get update -qq && apt-get -o DPkg::Lock::Timeout=300 install -y --no-install-recommends "$@" >/dev/null; }
}
if [ ! -x /usr/bin/time ]; then
    if [ "$(id -u)" = 0 ]; then apt_install time; else log "/usr/bin/time missing (apt-get install time)"; exit 1; fi
fi
HAVE_LMP=0
HAVE_LIGG=0
if [ "$PEERS" != 0 ]; then
    if [ "$PEERS" = 1 ] && [ "$(id -u)" = 0 ]; then
        want=""
        command -v lmp >/dev/null 2>&1 || want="$want lammps"
        command -v liggghts >/dev/null 2>&1 || want="$want liggghts"
        [ -n "$want" ] && apt_install $want
    fi
    command -v lmp >/dev/null 2>&1 && HAVE_LMP=1
    command -v liggghts >/dev/null 2>&1 && HAVE_LIGG=1
    [ $HAVE_LMP = 1 ] || log "lmp not installed: LAMMPS skipped (PEERS=1 installs it)"
    [ $HAVE_LIGG = 1 ] || log "liggghts not installed: LIGGGHTS skipped (PEERS=1 installs it)"
fi
if [ $HAVE_LIGG = 1 ]; then
    sed -e 's/^Atoms # sphere/Atoms/' "$D4" > "$OUT/pack_4000.ligg.data"
    sed -e 's/^Atoms # sphere/Atoms/' "$D40" > "$OUT/pack_40000.ligg.data"
fi
export OMP_NUM_THREADS=1 OMPI_ALLOW_RUN_AS_ROOT=1 OMPI_ALLOW_RUN_AS_ROOT_CONFIRM=1

# One-thread runs of round r go to CPU r mod the CPU count (PIN=1, the default where taskset
# exists): every one-thread case of a round, regolith's and the peers', then runs on the same
# CPU, and the rounds alternate CPUs. A cloud machine's vCPUs can differ by a third in speed
# and swap which is faster within minutes (docs/performance.md); unpinned, a one-thread run
# lands on either, so a ratio of two one-thread runs
# (the scale, regolith/LAMMPS) measured the vCPUs as much as the code. Runs on more threads
# are not pinned. PIN=0 leaves every run to the scheduler.
NCPU=$(getconf _NPROCESSORS_ONLN 2>/dev/null || echo 1)
PIN=${PIN:-$(command -v taskset >/dev/null 2>&1 && [ "$NCPU" -gt 1 ] && echo 1 || echo 0)}
pin_for() { # threads: the taskset prefix for a run of round $r, or nothing
    [ "$PIN" = 1 ] && [ "$1" = 1 ] && echo "taskset -c $((r % NCPU))"
    return 0
}

# --- the measurements -------------------------------------------------------------------------
# model:disks:steps. The 400,000 set is the 4,000 one replicated 10 x 10.
CASES="hooke-rolling:4000:20000 hooke-rolling:40000:5000 hooke-rolling:400000:1000 jiang:4000:20000 jiang:40000:5000"
want_case() {
    [ -z "${ONLY:-}" ] && return 0
    for o in $ONLY; do [ "$o" = "$1:$2" ] && return 0; done
    return 1
}
qsteps() { if [ "$QUICK" = 1 ]; then echo $(($1 / 10)); else echo "$1"; fi; }

RAW="$OUT/raw.txt"      # code model disks threads steps seconds rss_mb round, one line per run
: > "$RAW"

# One run of regolith: seconds and peak RSS into $RAW.
run_regolith() { # model disks steps threads
    scene="scenes/bench/$(echo "$1" | sed 's/-rolling//')_$2.scene"
    data="$D4"; [ "$2" = 40000 ] && data="$D40"
    dur=$(awk -v s="$3" 'BEGIN { printf "%.10g", s * 2e-7 }')
    dir="$OUT/regolith_$1_$2_$4"
    /usr/bin/time -f "%M" -o "$OUT/time.txt" $(pin_for "$4") ./regolith run "$scene" -o "$dir" --quiet --no-render \
        --threads "$4" --set "particles.file=$data" --set "run.duration=$dur" >/dev/null
    sec=$(sed -n 's/.*"loop_seconds":[[:space:]]*\([0-9.eE+-]*\).*/\1/p' "$dir/summary.json")
    steps=$(sed -n 's/.*"steps":[[:space:]]*\([0-9]*\).*/\1/p' "$dir/summary.json")
    echo "regolith $1 $2 $4 $steps $sec $(awk '{ printf "%.1f", $1 / 1024 }' "$OUT/time.txt") $r" >> "$RAW"
}

# One run of a peer from bench/peers exactly as its README says.
run_peer() { # code model disks steps threads
    code=$1 disks=$3 steps=$4 np=$5
    rep=""
    if [ "$code" = lammps ]; then
        dir="$PEERS_DIR/lammps" exe=lmp data="$D4"; [ "$disks" = 40000 ] && data="$D40"
    else
        dir="$PEERS_DIR/liggghts" exe=liggghts data="$OUT/pack_4000.ligg.data"
        [ "$disks" = 40000 ] && data="$OUT/pack_40000.ligg.data"
    fi
    [ "$disks" = 400000 ] && rep="-var rx 10 -var ry 10"
    mpi=$(pin_for "$np"); [ "$np" -gt 1 ] && mpi="mpirun -np $np"
    (cd "$dir" && /usr/bin/time -f "%M" -o "$OUT/time.txt" $mpi $exe -in in.bench -var data "$data" \
        -var nsteps "$steps" $rep -log none > "$OUT/peer.log" 2>&1) || {
        log "$code failed (disks=$disks np=$np): see $OUT/peer.log"; return 0; }
    sec=$(sed -n 's/^Loop time of \([0-9.eE+-]*\) on .*/\1/p' "$OUT/peer.log" | tail -n 1)
    [ -n "$sec" ] || { log "$code printed no Loop time: see $OUT/peer.log"; return 0; }
    echo "$code $2 $disks $np $steps $sec $(awk '{ printf "%.1f", $1 / 1024 }' "$OUT/time.txt") $r" >> "$RAW"
}

r=1
while [ $r -le "$RUNS" ]; do
    for c in $CASES; do
        model=${c%%:*} rest=${c#*:} disks=${rest%%:*} steps=$(qsteps "${rest#*:}")
        want_case "$model" "$disks" || continue
        for t in $THREADS; do
            log "run $r/$RUNS: regolith $model disks=$disks threads=$t steps=$steps"
            run_regolith "$model" "$disks" "$steps" "$t"
            [ "$model" = jiang ] && continue # the peers have no Jiang model
            if [ $HAVE_LMP = 1 ]; then
                log "run $r/$RUNS: lammps disks=$disks ranks=$t"
                run_peer lammps "$model" "$disks" "$steps" "$t"
            fi
            if [ $HAVE_LIGG = 1 ] && [ "$disks" != 400000 ]; then
                log "run $r/$RUNS: liggghts disks=$disks ranks=$t"
                run_peer liggghts "$model" "$disks" "$steps" "$t"
            fi
        done
    done
    r=$((r + 1))
done

# --- frames -------------------------------------------------------------------------------------
FRAMES=${FRAMES:-$([ "$QUICK" = 1 ] && echo 0 || echo 1)}
FRAME_LINES=""
if [ "$FRAMES" = 1 ] && want_case frames 40000; then
    fdur=$([ "$QUICK" = 1 ] && echo 0.0002 || echo 0.001)
    for t in $THREADS; do
        log "frames: 40,000 disks, threads=$t"
        dir="$OUT/frames_$t"
        REGOLITH_FRAME_STATS=1 ./regolith run scenes/bench/frames_40000.scene -o "$dir" --quiet --threads "$t" \
            --set "particles.file=$D40" --set "run.duration=$fdur" 2> "$OUT/frames.log" >/dev/null ||
            { log "frames run failed: see $OUT/frames.log"; continue; }
        st=$(grep '^frame-stats' "$OUT/frames.log" | tail -n 1)
        rate=$(sed -n 's/.*"particle_steps_per_second":[[:space:]]*\([0-9.eE+-]*\).*/\1/p' "$dir/summary.json")
        FRAME_LINES="$FRAME_LINES$(echo "$st" | awk -v t="$t" -v rate="$rate" '{
            for (i = 2; i <= NF; i++) { split($i, kv, "="); v[kv[1]] = kv[2] }
            printf "frames code=regolith disks=40000 threads=%s width=1280 height=720 frames=%s draw_ms=%s encode_ms=%s interval_ms=%s held_median_ms=%s held_max_ms=%s particle_steps_per_s=%.4g\n",
                   t, v["frames"], v["draw_median_ms"], v["encode_median_ms"], v["interval_mean_ms"], v["held_median_ms"], v["held_max_ms"], rate }')
"
    done
fi

# --- cost against size ------------------------------------------------------------------------
# regolith alone, one thread, the benchmark law on the 4,000 set tiled n x m (the way the
# 400,000 set is made), at least 400 steps and about 4e7 particle-steps per run, RUNS runs
# interleaved; median nanoseconds per particle-step.
SIZES=${SIZES:-$([ "$QUICK" = 1 ] && echo 0 || echo 1)}
SIZE_RAW="$OUT/sizes.txt"
: > "$SIZE_RAW"
case " ${ONLY:-sizes} " in *" sizes "*) ;; *) SIZES=0 ;; esac
if [ "$SIZES" = 1 ]; then
    r=1
    while [ $r -le "$RUNS" ]; do
        for rep in "1 1" "2 1" "2 2" "3 3" "5 5" "10 10"; do
            disks=$(echo "$rep" | awk '{ print 4000 * $1 * $2 }')
            steps=$((40000000 / disks)); [ $steps -lt 400 ] && steps=400
            dur=$(awk -v s="$steps" 'BEGIN { printf "%.10g", s * 2e-7 }')
            dir="$OUT/sizes_$disks"
            log "sizes run $r/$RUNS: regolith hooke-rolling disks=$disks steps=$steps"
            $(pin_for 1) ./regolith run scenes/bench/hooke_4000.scene -o "$dir" --quiet --no-render --threads 1 \
                --set "particles.file=$D4" --set "particles.replicate=$rep" --set "run.duration=$dur" >/dev/null
            sec=$(sed -n 's/.*"loop_seconds":[[:space:]]*\([0-9.eE+-]*\).*/\1/p' "$dir/summary.json")
            n=$(sed -n 's/.*"steps":[[:space:]]*\([0-9]*\).*/\1/p' "$dir/summary.json")
            echo "$disks $n $sec" >> "$SIZE_RAW"
        done
        r=$((r + 1))
    done
fi

# --- medians, ratios, CSV ---------------------------------------------------------------------
cpu=$(sed -n 's/^model name[[:space:]]*:[[:space:]]*//p' /proc/cpuinfo | head -n 1 |
      tr 'A-Z' 'a-z' | sed -e 's/([^)]*)//g' -e 's/[^a-z0-9]\{1,\}/-/g' -e 's/^-//' -e 's/-$//')
fam=$(sed -n 's/^cpu family[[:space:]]*:[[:space:]]*//p' /proc/cpuinfo | head -n 1)
name="${cpu:-cpu}-family${fam:-0}-$(getconf _NPROCESSORS_ONLN)cpu"
if [ "$QUICK" = 1 ]; then CSV="$OUT/quick.csv"
elif [ -n "${ONLY:-}" ]; then CSV="$OUT/only.csv" # a partial run never replaces the machine's results
else mkdir -p bench/results; CSV="bench/results/$name.csv"; fi
rev=$(git rev-parse --short HEAD 2>/dev/null || echo unknown)
when=$(date -u +%Y-%m-%dT%H:%M:%SZ)

# The median of a space-separated list (insertion sort; a handful of runs), for both tables.
AWK_MEDIAN='function median(s,   a, n, i, j, t) {
    n = split(s, a, " ")
    for (i = 2; i <= n; i++) { t = a[i]; for (j = i - 1; j >= 1 && a[j] > t; j--) a[j + 1] = a[j]; a[j + 1] = t }
    return n % 2 ? a[(n + 1) / 2] : (a[n / 2] + a[n / 2 + 1]) / 2
}
'
awk -v csv="$CSV" -v rev="$rev" -v when="$when" -v runs="$RUNS" "$AWK_MEDIAN"'
{
    k = $1 " " $2 " " $3 " " $4
    if (!(k in steps)) { order[++nk] = k; steps[k] = $5 }
    sec[k] = sec[k] " " $6; rss[k] = rss[k] " " $7; at[k, $8] = $6; rounds[$8] = 1
}
# The median over the rounds of the ratio of two measurements taken in the same round:
# a / b of cost per particle-step (seconds / (disks * steps)). This machine changes speed
# between rounds (its two vCPUs differ, and so do windows), so a ratio of two medians can
# set a fast round of one case against a slow round of the other; a ratio within a round
# cannot. The ratio of the medians is printed beside it (of_medians).
function round_ratio(a, b,   s, r, fa, fb) {
    s = ""
    split(a, fa, " "); split(b, fb, " ")
    for (r in rounds)
        if ((a, r) in at && (b, r) in at)
            s = s " " (at[a, r] / (fa[3] * steps[a])) / (at[b, r] / (fb[3] * steps[b]))
    return s == "" ? "na" : sprintf("%.2f", median(s)) # na: no run has both (a peer failed)
}
END {
    print "date,commit,code,model,disks,threads,steps,seconds,particle_steps_per_s,peak_rss_mb,runs" > csv
    for (i = 1; i <= nk; i++) {
        k = order[i]; split(k, f, " ")
        s = median(sec[k]); m = median(rss[k]); rate[k] = f[3] * steps[k] / s
        printf "bench code=%s model=%s disks=%s threads=%s steps=%s seconds=%.3f particle_steps_per_s=%.4g peak_rss_mb=%.1f\n",
               f[1], f[2], f[3], f[4], steps[k], s, rate[k], m
        printf "%s,%s,%s,%s,%s,%s,%s,%.4f,%.0f,%.1f,%d\n", when, rev, f[1], f[2], f[3], f[4], steps[k], s, rate[k], m, runs > csv
    }
    for (i = 1; i <= nk; i++) {
        k = order[i]; split(k, f, " ")
        if (f[1] != "regolith") continue
        for (p = 1; p <= 2; p++) {
            peer = p == 1 ? "lammps" : "liggghts"
            pk = peer " hooke-rolling " f[3] " " f[4]
            if (pk in rate)
                printf "ratio regolith/%s model=%s disks=%s threads=%s value=%s of_medians=%.2f\n", peer, f[2], f[3], f[4],
                       round_ratio(pk, k), rate[k] / rate[pk]
        }
    }
    for (i = 1; i <= nk; i++) {
        k = order[i]; split(k, f, " ")
        if (f[4] == 1) continue
        one = f[1] " " f[2] " " f[3] " 1"
        if (one in rate)
            printf "speedup code=%s model=%s disks=%s threads=%s value=%s of_medians=%.2f\n", f[1], f[2], f[3], f[4],
                   round_ratio(one, k), rate[k] / rate[one]
    }
    for (i = 1; i <= nk; i++) {
        k = order[i]; split(k, f, " ")
        if (f[1] != "regolith" || f[3] != 400000) continue
        small = f[1] " " f[2] " 4000 " f[4]
        if (small in rate)
            printf "scale code=%s model=%s threads=%s disks=400000/4000 value=%s of_medians=%.2f\n", f[1], f[2], f[4],
                   round_ratio(k, small), rate[small] / rate[k]
    }
}' "$RAW"
printf "%s" "$FRAME_LINES"
if [ -s "$SIZE_RAW" ]; then
    awk -v csv="$CSV" -v rev="$rev" -v when="$when" -v runs="$RUNS" "$AWK_MEDIAN"'
    { if (!($1 in steps)) { order[++nk] = $1; steps[$1] = $2 } sec[$1] = sec[$1] " " $3 }
    END {
        for (i = 1; i <= nk; i++) {
            d = order[i]; s = median(sec[d])
            printf "size code=regolith model=hooke-rolling disks=%s threads=1 steps=%s ns_per_particle_step=%.1f\n", d, steps[d], 1e9 * s / (d * steps[d])
            printf "%s,%s,regolith,hooke-rolling-tiled,%s,1,%s,%.4f,%.0f,,%d\n", when, rev, d, steps[d], s, d * steps[d] / s, runs >> csv
        }
    }' "$SIZE_RAW"
fi
log "medians of $RUNS run(s) written to $CSV"
