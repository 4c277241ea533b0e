#!/usr/bin/env bash
# What the propagation settings cost and change, side by side in one run: the same trials (the
# same seeds) under the default physics and under each variant of rest detection, timestep and
# integrator below. Per scene, configuration and variant it prints MuJoCo steps per propagation
# and per iteration of the search (shortcutting left out), success within the budget and the
# censored median MuJoCo steps to a first solution: counts, which machine load cannot touch.
# Wall-clock milliseconds per iteration are printed for scale (a step at another timestep or
# with another integrator does not cost the same). Raw records: results/settings/<variant>.jsonl.
#   scripts/bench_settings.sh [TRIALS] [ITERATIONS] [SCENE...]
# results/settings/ holds committed records (BENCHMARKS.md's table is made from them): the script
# refuses to replace them unless NUDGE_OVERWRITE_SETTINGS=1 is set, and says so before any work.
set -euo pipefail
cd "$(dirname "$0")/.."
trials="${1:-8}"
iterations="${2:-1000}"
shift 2 2>/dev/null || shift $#
scenes=("$@")
(( ${#scenes[@]} )) || scenes=(scenes/slalom.xml scenes/dual_slalom.xml)
# name and physics flags of each variant; the first is the reference
variants=(
    "default|"
    "rest_velocity_0.005|--rest-velocity 0.005"
    "rest_velocity_0.02|--rest-velocity 0.02"
    "timestep_0.004|--timestep 0.004"
    "integrator_euler|--integrator euler"
)
if compgen -G "results/settings/*.jsonl" > /dev/null && [[ "${NUDGE_OVERWRITE_SETTINGS:-}" != 1 ]]; then
    echo "scripts/bench_settings.sh: results/settings/ holds the committed records of BENCHMARKS.md; set NUDGE_OVERWRITE_SETTINGS=1 to replace them" >&2
    exit 2
fi
cargo build --release --locked --quiet
rm -rf results/settings
mkdir -p results/settings
for v in "${variants[@]}"; do
    name="${v%%|*}"
    read -r -a flags <<< "${v#*|}"
    records="results/settings/$name.jsonl"
    rm -f "$records"
    ./target/release/nudge bench run --scenes "${scenes[@]}" --configs slice-rrt:simple,slice-rrt:learned \
        --trials "$trials" --iterations "$iterations" --time-cap 0 --seed 1 --quiet \
        ${flags[@]+"${flags[@]}"} --records "$records" >/dev/null
done
printf 'scenes: %s; %s trials x 2 configurations x %s iterations per variant; load before the summary: %s\n\n' \
    "${scenes[*]}" "$trials" "$iterations" "$(cut -d' ' -f1-3 /proc/loadavg)"
.venv/bin/python scripts/settings_summary.py
