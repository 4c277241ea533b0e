#!/usr/bin/env bash
# Throughput of `nudge bench` from one to two worker threads, measured side by side in one run:
# the same trials (scene x configuration x trial seeds) with --threads 1 and then --threads 2,
# wall-clock time of each, their ratio, and a check that both produced the same records
# (timing fields aside). Run it on an otherwise idle machine: other load takes cores away.
#   scripts/bench_scaling.sh [SCENE] [TRIALS] [ITERATIONS]
set -euo pipefail
cd "$(dirname "$0")/.."
scene="${1:-scenes/slalom.xml}"
trials="${2:-8}"
iterations="${3:-300}"
cargo build --release --locked --quiet
out="$(mktemp -d /tmp/nudge-scaling.XXXXXX)"
trap 'rm -rf "$out"' EXIT
run() {
    local threads="$1"
    local t0 t1
    t0=$(date +%s%N)
    ./target/release/nudge bench run --scenes "$scene" --configs slice-rrt:simple,hybrid-rrt:simple \
        --trials "$trials" --iterations "$iterations" --time-cap 0 --seed 1 --threads "$threads" \
        --quiet --records "$out/threads$threads.jsonl" >/dev/null
    t1=$(date +%s%N)
    echo $(( (t1 - t0) / 1000000 ))
}
one=$(run 1)
two=$(run 2)
strip() { .venv/bin/python - "$1" <<'PY'
import json, sys
rows = []
for line in open(sys.argv[1]):
    r = json.loads(line)
    rows.append({k: v for k, v in r.items() if not (k.endswith("_s") and k != "time_cap_s") and k != "physics_share"})
rows.sort(key=lambda r: (r["scene"], r["configuration"], r["trial"]))
print(json.dumps(rows, sort_keys=True))
PY
}
same=no
[[ "$(strip "$out/threads1.jsonl")" == "$(strip "$out/threads2.jsonl")" ]] && same=yes
printf 'scene %s, %s trials x 2 configurations, %s iterations, cores %s, load before: %s\n' \
    "$scene" "$trials" "$iterations" "$(nproc)" "$(cut -d' ' -f1-3 /proc/loadavg)"
.venv/bin/python -c "import sys; a, b = int(sys.argv[1]), int(sys.argv[2]); print(f'threads 1: {a / 1e3:.2f} s\nthreads 2: {b / 1e3:.2f} s\nthroughput ratio (1-thread time / 2-thread time): {a / b:.3f}')" "$one" "$two"
echo "same records: $same"
