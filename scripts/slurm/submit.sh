#!/usr/bin/env bash
# Submits a nudge study or datagen job to Slurm as a job array and a dependent merge job.
#
#   scripts/slurm/submit.sh study   TASKS OUT_DIR -- BENCH_RUN_FLAGS...
#   scripts/slurm/submit.sh datagen TASKS OUT_DIR -- DATAGEN_FLAGS...
#
# e.g.
#   scripts/slurm/submit.sh study 4 runs/study -- --scenes scenes/push_one.xml \
#       --configs slice-rrt:simple,rrt --trials 40 --iterations 2000 --step-cap 2000000 --time-cap 0
#   scripts/slurm/submit.sh datagen 8 runs/data -- --robot mjcf/robots/gripper.xml --samples 200000 --seed 1
#
# study:   the array runs study.sbatch (TASKS shards of `nudge bench run`, OUT_DIR/shard_<id>.jsonl);
#          the merge job, after every task succeeded (afterok), runs study_merge.sbatch:
#          OUT_DIR/records.jsonl (`nudge bench merge`) and OUT_DIR/report/ (`nudge bench report`).
# datagen: the array runs datagen.sbatch (OUT_DIR/shard_<id>.npz); the merge job runs
#          datagen_merge.sbatch: `nudge datagen merge` into $NUDGE_DATA_OUT (default OUT_DIR/data.npz).
# Slurm's logs go to OUT_DIR/logs/. Jobs run in the current folder, so relative paths in the
# flags are relative to where you submit. Prints "ARRAY_JOB_ID MERGE_JOB_ID" on stdout.
#
# Environment:
#   NUDGE_BIN          the nudge binary the jobs run (default: this checkout's target/release/nudge)
#   NUDGE_CPUS         CPUs per array task, its --threads (default 1)
#   NUDGE_ARRAY_FIRST  the array's first index (default 0: --array=0-(TASKS-1))
#   NUDGE_REPORT_FLAGS flags for `nudge bench report` (study only), e.g. "--budgets 10,20,40"
#   NUDGE_DATA_OUT     the merged data file (datagen only)
#   SBATCH_EXTRA       more sbatch options for every job, e.g. "--partition=long --time=4:00:00"
#   (sbatch's own SBATCH_* input variables work as usual)
set -euo pipefail
here="$(cd "$(dirname "$0")" && pwd)"
usage() { echo "usage: $0 study|datagen TASKS OUT_DIR -- FLAGS..." >&2; exit 2; }
[[ $# -ge 3 ]] || usage
kind="$1" tasks="$2" out_dir="$3"
shift 3
[[ "${1:-}" == "--" ]] && shift
[[ "$kind" == study || "$kind" == datagen ]] || usage
[[ "$tasks" =~ ^[1-9][0-9]*$ ]] || { echo "submit.sh: TASKS '$tasks' must be a positive integer" >&2; exit 2; }
command -v sbatch > /dev/null || { echo "submit.sh: sbatch not found (is Slurm installed? scripts/slurm/local_cluster.sh start sets up a local one)" >&2; exit 2; }
export NUDGE_BIN="${NUDGE_BIN:-$(cd "$here/../.." && pwd)/target/release/nudge}"
[[ -x "$NUDGE_BIN" ]] || command -v "$NUDGE_BIN" > /dev/null || { echo "submit.sh: NUDGE_BIN $NUDGE_BIN is not an executable (cargo build --release?)" >&2; exit 2; }
mkdir -p "$out_dir/logs"
out_dir="$(cd "$out_dir" && pwd)"
first="${NUDGE_ARRAY_FIRST:-0}"
cpus="${NUDGE_CPUS:-1}"
# shellcheck disable=SC2206 # SBATCH_EXTRA is a list of options
common=(--parsable --chdir="$PWD" --export=ALL ${SBATCH_EXTRA:-})
job_id() { local id; id="$("$@")"; echo "${id%%;*}"; }
if [[ "$kind" == study ]]; then
    array="$(job_id sbatch "${common[@]}" --array="$first-$((first + tasks - 1))" --cpus-per-task="$cpus" \
        --output="$out_dir/logs/study_%A_%a.out" "$here/study.sbatch" "$out_dir" "$@")"
    # shellcheck disable=SC2086 # NUDGE_REPORT_FLAGS is a list of flags
    merge="$(job_id sbatch "${common[@]}" --dependency=afterok:"$array" --kill-on-invalid-dep=yes \
        --output="$out_dir/logs/merge_%j.out" "$here/study_merge.sbatch" "$out_dir" "$tasks" ${NUDGE_REPORT_FLAGS:-})"
else
    array="$(job_id sbatch "${common[@]}" --array="$first-$((first + tasks - 1))" --cpus-per-task="$cpus" \
        --output="$out_dir/logs/datagen_%A_%a.out" "$here/datagen.sbatch" "$out_dir" "$@")"
    merge="$(job_id sbatch "${common[@]}" --dependency=afterok:"$array" --kill-on-invalid-dep=yes \
        --output="$out_dir/logs/merge_%j.out" "$here/datagen_merge.sbatch" "$out_dir" "$tasks" "${NUDGE_DATA_OUT:-$out_dir/data.npz}")"
fi
echo "submit.sh: $kind array job $array ($tasks tasks), merge job $merge after it; logs in $out_dir/logs/" >&2
echo "$array $merge"
