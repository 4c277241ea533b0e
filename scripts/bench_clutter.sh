#!/usr/bin/env bash
# Cost as scenes grow (BENCHMARKS.md, "Cost as scenes grow"): the clutter family
# scenes/clutter/clutter_NN.xml (one target among NN movable boxes), with MuJoCo's island
# sleeping off (the default) and on (--sleep on), side by side in one run:
#   1. `nudge bench-physics --compare-sleep`: steps per second inside `propagate`, the same random
#      actions with sleeping off and on, alternating round by round (results/clutter/physics.jsonl,
#      and for the six study scenes results/clutter/physics_study_scenes.jsonl);
#   2. `nudge bench run` of the same trials (the same seeds) with sleeping off and on, the two runs
#      at the same time with one worker each, so machine load falls on both alike
#      (results/clutter/<variant>.jsonl), shortcutting off (the search's own plan length);
#   3. the table (scripts/clutter_summary.py): success, steps to a first solution, plan length
#      and planning step rate against the object count.
#   scripts/bench_clutter.sh [TRIALS] [ITERATIONS] [STEP_CAP] [CONFIGS] [NUDGE_BINARY]
# results/clutter/ holds committed records: the script refuses to replace them unless
# NUDGE_OVERWRITE_CLUTTER=1 is set.
set -euo pipefail
cd "$(dirname "$0")/.."
trials="${1:-5}"
iterations="${2:-5000}"
step_cap="${3:-600000}"
configs="${4:-slice-rrt:simple}"
nudge="${5:-./target/release/nudge}"
scenes=(scenes/clutter/clutter_00.xml scenes/clutter/clutter_02.xml scenes/clutter/clutter_04.xml
        scenes/clutter/clutter_08.xml scenes/clutter/clutter_12.xml scenes/clutter/clutter_16.xml)
if compgen -G "results/clutter/*.jsonl" > /dev/null && [[ "${NUDGE_OVERWRITE_CLUTTER:-}" != 1 ]]; then
    echo "scripts/bench_clutter.sh: results/clutter/ holds the committed records of BENCHMARKS.md; set NUDGE_OVERWRITE_CLUTTER=1 to replace them" >&2
    exit 2
fi
[[ "$nudge" != ./target/release/nudge ]] || cargo build --release --locked --quiet
rm -rf results/clutter
mkdir -p results/clutter
printf 'cores %s, load before: %s\n' "$(nproc)" "$(cut -d' ' -f1-3 /proc/loadavg)"
"$nudge" bench-physics "${scenes[@]}" --compare-sleep --actions 100 --rounds 2 --json > results/clutter/physics.jsonl
"$nudge" bench-physics scenes/slalom.xml scenes/slalom_slippery.xml scenes/long_slalom.xml scenes/dual_slalom.xml \
    scenes/abc.xml scenes/movable_wall.xml --compare-sleep --actions 100 --rounds 2 --json > results/clutter/physics_study_scenes.jsonl
run() {
    local name="$1"; shift
    "$nudge" bench run --scenes "${scenes[@]}" --configs "$configs" --trials "$trials" \
        --iterations "$iterations" --step-cap "$step_cap" --time-cap 0 --seed 1 --threads 1 --quiet \
        --param shortcutters=none "$@" --records "results/clutter/$name.jsonl" >/dev/null
}
run default &
off=$!
run sleep --sleep on &
on=$!
wait "$off" "$on"
printf 'load after: %s\n\n' "$(cut -d' ' -f1-3 /proc/loadavg)"
.venv/bin/python scripts/clutter_summary.py
