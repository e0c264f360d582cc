#!/bin/bash
# A suite as a Slurm array job: one shard per task (every N-th episode of the fixed episode
# order, so the shards are balanced and independent), then one merge into a single database.
#
#   tools/cluster/slurm_bench.sh [SUITE [SHARDS [DB]]]
#       SUITE   default scenarios/paper.yaml
#       SHARDS  default 16 (array tasks, 2 CPUs each)
#       DB      default results/<suite>.sqlite
#   Environment: VIGO (the binary, default build/src/app/vigo), SHARD_DIR (default shards),
#   SBATCH_ARGS (more sbatch options, e.g. "--partition=cpu --time=1:00:00").
#
# Run from the repository root, on a filesystem the nodes share. A task that died is re-run
# by running this again: every shard continues with --resume, and the merge refuses shards of
# different suites, seeds or code versions. Exit status: sbatch's (non-zero if a task failed)
# or merge's.
set -euo pipefail
suite=${1:-scenarios/paper.yaml}
shards=${2:-16}
name=$(basename "$suite" .yaml)
db=${3:-results/$name.sqlite}
vigo=${VIGO:-build/src/app/vigo}
dir=${SHARD_DIR:-shards}
mkdir -p "$dir"
# shellcheck disable=SC2086
sbatch --wait --array=1-"$shards" --cpus-per-task=2 --job-name="vigo-$name" \
  --output="$dir/${name}_%a.log" ${SBATCH_ARGS:-} \
  --wrap="$vigo bench $suite --jobs 2 -q --shard \$SLURM_ARRAY_TASK_ID/$shards \
--db $dir/${name}_\$SLURM_ARRAY_TASK_ID.sqlite --resume"
mapfile -t parts < <(seq -f "$dir/${name}_%g.sqlite" 1 "$shards")
"$vigo" merge "$db" "${parts[@]}"
