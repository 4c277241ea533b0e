#!/usr/bin/env bash
# One task of a nudge study run as a Slurm job array: `nudge bench run` of this task's shard.
#
#   sbatch --array=0-3 [--cpus-per-task=C] scripts/slurm/study.sbatch OUT_DIR BENCH_RUN_FLAGS...
#
# (scripts/slurm/submit.sh study submits it together with the dependent merge and report.)
#
# Arguments: OUT_DIR, the folder for the shards' records (it must exist), then the flags of
# `nudge bench run` except --records, --shard and --quiet, e.g.
#   --scenes scenes/push_one.xml --configs slice-rrt:simple --trials 8 --iterations 40 --time-cap 0
# Environment: NUDGE_BIN, the nudge binary (default: `nudge` on PATH).
#
# The task writes OUT_DIR/shard_${SLURM_ARRAY_TASK_ID}.jsonl. It passes no --shard: nudge
# takes its shard from the array variables (SLURM_ARRAY_TASK_ID, _MIN, _STEP, _COUNT), so
# --array=0-3 and --array=1-4 both split the study into shards 1/4..4/4. Unless the flags say
# otherwise, --threads is the task's --cpus-per-task. A requeued task (preemption, a node
# failure) finds its records file and resumes it (--resume --repair): finished trials are kept.
# Records do not depend on the shard count or the threads: merged, they are those of one run.
#SBATCH --job-name=nudge-study
#SBATCH --cpus-per-task=1
set -euo pipefail
[[ $# -ge 1 ]] || { echo "usage: sbatch --array=A-B study.sbatch OUT_DIR BENCH_RUN_FLAGS..." >&2; exit 2; }
[[ -n "${SLURM_ARRAY_TASK_ID:-}" ]] || { echo "study.sbatch: not a job array task (submit it with --array)" >&2; exit 2; }
out_dir="$1"
shift
nudge="${NUDGE_BIN:-nudge}"
records="$out_dir/shard_${SLURM_ARRAY_TASK_ID}.jsonl"
extra=()
[[ -e "$records" ]] && extra+=(--resume --repair)
[[ " $* " == *" --threads "* ]] || extra+=(--threads "${SLURM_CPUS_PER_TASK:-1}")
echo "study.sbatch: array job ${SLURM_ARRAY_JOB_ID:-?} task $SLURM_ARRAY_TASK_ID on $(hostname -s): $nudge bench run $* ${extra[*]} --records $records" >&2
exec "$nudge" bench run "$@" "${extra[@]}" --records "$records" --quiet
