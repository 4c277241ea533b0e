#!/usr/bin/env bash
# A speed change, before and after, side by side in one run: `nudge plan` with two binaries on
# the same scenes and seeds, alternating (old, new, old, new, ...) so that machine load falls on
# both alike. Prints per run the counts (MuJoCo steps of the search and of shortcutting, plan
# length), the wall-clock times, and the totals' ratios new/old.
#   scripts/bench_before_after.sh OLD_BINARY NEW_BINARY SEEDS SCENE... [-- PLAN_FLAGS...]
# e.g. scripts/bench_before_after.sh /tmp/nudge-old target/release/nudge 5 scenes/slalom.xml -- --param shortcut_time_s=1000
set -euo pipefail
cd "$(dirname "$0")/.."
old="$1"; new="$2"; seeds="$3"; shift 3
scenes=()
while (( $# )) && [[ "$1" != "--" ]]; do scenes+=("$1"); shift; done
(( $# )) && shift
flags=("$@")
out="$(mktemp -d /tmp/nudge-before-after.XXXXXX)"
trap 'rm -rf "$out"' EXIT
for scene in "${scenes[@]}"; do
    for seed in $(seq 1 "$seeds"); do
        for which in old new; do
            bin="$old"; [[ "$which" == new ]] && bin="$new"
            name="$(basename "$scene" .xml)-$seed-$which"
            # exit 1 (unsolved) still writes the plan and its stats
            "$bin" plan "$scene" --seed "$seed" --quiet ${flags[@]+"${flags[@]}"} --out "$out/$name.json" || [[ $? == 1 ]]
        done
    done
done
python3 - "$out" "${scenes[@]}" <<'PY'
import json, os, sys
out, scenes = sys.argv[1], [os.path.basename(s)[:-4] for s in sys.argv[2:]]
runs = sorted(f for f in os.listdir(out) if f.endswith(".json"))
total = {"old": {}, "new": {}}
print("| run | solved | plan actions | search steps | shortcut steps | shortcut attempts / accepted | shortcut s | planning s |")
print("|---|---|---:|---:|---:|---:|---:|---:|")
def key(f):
    scene, seed, which = f[:-5].rsplit("-", 2)
    return (scenes.index(scene), int(seed), which != "old")
for f in sorted(runs, key=key):
    p = json.load(open(os.path.join(out, f)))
    s = p["stats"]
    search = s["first_solution_mj_steps"] if s.get("first_solution_mj_steps") is not None else s["mj_steps"]
    shortcut = s["mj_steps"] - search
    which = f[:-5].rsplit("-", 1)[1]
    t = total[which]
    for k, v in [("actions", s["plan_actions"]), ("search", search), ("shortcut", shortcut), ("shortcut_s", s["shortcut_time_s"]), ("planning_s", s["planning_time_s"])]:
        t[k] = t.get(k, 0) + v
    print(f"| {f[:-5]} | {p['solved']} | {s['plan_actions']} | {search} | {shortcut} | {s['shortcut_attempts']} / {s['shortcuts_accepted']} | {s['shortcut_time_s']:.2f} | {s['planning_time_s']:.2f} |")
print()
print("| total | old | new | new / old |")
print("|---|---:|---:|---:|")
for k in ["actions", "search", "shortcut", "shortcut_s", "planning_s"]:
    a, b = total["old"][k], total["new"][k]
    print(f"| {k} | {a:.6g} | {b:.6g} | {b / a if a else float('nan'):.3f} |")
PY
