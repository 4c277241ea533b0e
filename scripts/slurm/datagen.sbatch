#!/usr/bin/env bash
# One task of `nudge datagen` run as a Slurm job array: the data of this task's shard.
#
#   sbatch --array=0-3 [--cpus-per-task=C] scripts/slurm/datagen.sbatch OUT_DIR DATAGEN_FLAGS...
#
# (scripts/slurm/submit.sh datagen submits it together with the dependent merge.)
#
# Arguments: OUT_DIR, the folder for the shard files (it must exist), then the flags of
# `nudge datagen` except --out, --shard and --quiet, e.g.
#   --robot mjcf/robots/gripper.xml --samples 200000 --seed 1
# Environment: NUDGE_BIN, the nudge binary (default: `nudge` on PATH).
#
# The task writes OUT_DIR/shard_${SLURM_ARRAY_TASK_ID}.npz, a contiguous range of datagen's
# tasks (--chunk samples each); nudge takes the shard from the array variables. Unless the
# flags say otherwise, --threads is the task's --cpus-per-task (the data does not depend on it).
#SBATCH --job-name=nudge-datagen
#SBATCH --cpus-per-task=1
set -euo pipefail
[[ $# -ge 1 ]] || { echo "usage: sbatch --array=A-B datagen.sbatch OUT_DIR DATAGEN_FLAGS..." >&2; exit 2; }
[[ -n "${SLURM_ARRAY_TASK_ID:-}" ]] || { echo "datagen.sbatch: not a job array task (submit it with --array)" >&2; exit 2; }
out_dir="$1"
shift
nudge="${NUDGE_BIN:-nudge}"
extra=()
[[ " $* " == *" --threads "* ]] || extra+=(--threads "${SLURM_CPUS_PER_TASK:-1}")
out="$out_dir/shard_${SLURM_ARRAY_TASK_ID}.npz"
echo "datagen.sbatch: array job ${SLURM_ARRAY_JOB_ID:-?} task $SLURM_ARRAY_TASK_ID on $(hostname -s): $nudge datagen $* ${extra[*]} --out $out" >&2
exec "$nudge" datagen "$@" "${extra[@]}" --out "$out" --quiet
