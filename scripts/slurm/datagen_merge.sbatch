#!/usr/bin/env bash
# The merge of a datagen job run as a job array (datagen.sbatch): submitted with
# --dependency=afterok:<array job id>.
#
#   sbatch --dependency=afterok:ARRAY_JOB scripts/slurm/datagen_merge.sbatch OUT_DIR TASKS OUT_FILE
#
# Arguments: OUT_DIR (where the tasks wrote shard_*.npz), TASKS (the array's task count:
# exactly that many shard files must be there), OUT_FILE (the merged .npz).
# Environment: NUDGE_BIN, the nudge binary (default: `nudge` on PATH).
#
# `nudge datagen merge` checks that the shards are those of one job, every shard once, and
# writes the file one `nudge datagen` run with the same flags writes, byte for byte.
#SBATCH --job-name=nudge-datagen-merge
#SBATCH --cpus-per-task=1
set -euo pipefail
[[ $# -eq 3 ]] || { echo "usage: sbatch datagen_merge.sbatch OUT_DIR TASKS OUT_FILE" >&2; exit 2; }
out_dir="$1" tasks="$2" out="$3"
nudge="${NUDGE_BIN:-nudge}"
shopt -s nullglob
shards=("$out_dir"/shard_*.npz)
if [[ "${#shards[@]}" != "$tasks" ]]; then
    echo "datagen_merge.sbatch: $out_dir holds ${#shards[@]} shard files, expected $tasks" >&2
    exit 1
fi
"$nudge" datagen merge "${shards[@]}" --out "$out"
