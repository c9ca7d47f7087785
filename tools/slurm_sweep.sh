#!/bin/bash
# tools/slurm_sweep.sh - one test of a regolith sweep per task of a Slurm job array.
#
#   n=$(regolith sweep SCENE [options] --list | wc -l)
#   sbatch --array=1-$n tools/slurm_sweep.sh SCENE [options]     # the tests, on the cluster
#   regolith sweep SCENE [options]                                # then: gather and draw
#
# Task k runs line k of `regolith sweep SCENE [options] --list`, that is `--shard k/n` of the
# sweep; every result lands in the sweep's cache folder (-o DIR/cache, on a file system every
# node sees), written atomically with a temporary named by host and process. The options must be
# the same in all three commands (they choose the tests and the folder). REGOLITH names the
# program (default: regolith on the PATH); SLURM_SWEEP_DRY=1 prints the task's command instead
# of running it (tests/test_sweep_shard.c checks it is the --list line).
#SBATCH --job-name=regolith-sweep
#SBATCH --ntasks=1
#SBATCH --cpus-per-task=1
#SBATCH --output=regolith-sweep-%A_%a.out
set -euo pipefail
: "${SLURM_ARRAY_TASK_ID:?run this as a job array: sbatch --array=1-N $0 SCENE [options]}"
cmd=$("${REGOLITH:-regolith}" sweep "$@" --list | sed -n "${SLURM_ARRAY_TASK_ID}p")
if [ -z "$cmd" ]; then
    echo "slurm_sweep.sh: the sweep has no test $SLURM_ARRAY_TASK_ID (see --list)" >&2
    exit 1
fi
if [ -n "${SLURM_SWEEP_DRY:-}" ]; then
    printf '%s\n' "$cmd"
    exit 0
fi
exec bash -c "$cmd"
