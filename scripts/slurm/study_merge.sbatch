#!/usr/bin/env bash
# The merge and report of a study run as a job array (study.sbatch): submitted with
# --dependency=afterok:<array job id>, so it runs once every task has succeeded.
#
#   sbatch --dependency=afterok:ARRAY_JOB scripts/slurm/study_merge.sbatch OUT_DIR TASKS [BENCH_REPORT_FLAGS...]
#
# Arguments: OUT_DIR (where the tasks wrote shard_*.jsonl), TASKS (the array's task count:
# exactly that many shard files must be there), then flags for `nudge bench report`
# (e.g. --budgets 10,20,40).
# Environment: NUDGE_BIN, the nudge binary (default: `nudge` on PATH).
#
# Writes OUT_DIR/records.jsonl (`nudge bench merge` of the shards: de-duplicated, sorted by
# scene, configuration and trial) and OUT_DIR/report/ (`nudge bench report`).
#SBATCH --job-name=nudge-study-merge
#SBATCH --cpus-per-task=1
set -euo pipefail
[[ $# -ge 2 ]] || { echo "usage: sbatch study_merge.sbatch OUT_DIR TASKS [BENCH_REPORT_FLAGS...]" >&2; exit 2; }
out_dir="$1" tasks="$2"
shift 2
nudge="${NUDGE_BIN:-nudge}"
shopt -s nullglob
shards=("$out_dir"/shard_*.jsonl)
if [[ "${#shards[@]}" != "$tasks" ]]; then
    echo "study_merge.sbatch: $out_dir holds ${#shards[@]} shard files, expected $tasks" >&2
    exit 1
fi
"$nudge" bench merge "${shards[@]}" --out "$out_dir/records.jsonl"
"$nudge" bench report "$out_dir/records.jsonl" --out-dir "$out_dir/report" "$@" > /dev/null
echo "study_merge.sbatch: wrote $out_dir/records.jsonl and $out_dir/report/" >&2
