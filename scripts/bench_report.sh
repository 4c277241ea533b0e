#!/usr/bin/env bash
# Regenerates every curve and table of BENCHMARKS.md from the raw records in results/:
# results/report/<study>/ (summary.md, success curves as PNG and SVG, OMPL logs, CSV) and the
# generated section of BENCHMARKS.md between its BEGIN/END GENERATED markers.
set -euo pipefail
cd "$(dirname "$0")/.."
cargo build --release --locked --quiet
generated="$(mktemp)"
for records in results/*.jsonl; do
    study="$(basename "$records" .jsonl)"
    # success columns at 1,000 and 5,000 iterations, and at the budget itself when it is larger
    budget="$(python3 -c 'import json, sys; print(max(json.loads(l)["max_iterations"] for l in open(sys.argv[1]) if l.strip()))' "$records")"
    budgets="1000,5000"
    (( budget > 5000 )) && budgets="$budgets,$budget"
    ./target/release/nudge bench report "$records" --out-dir "results/report/$study" --budgets "$budgets" > /dev/null
    {
        echo "### Study \`$study\`"
        echo
        echo "Records: \`$records\`; plots: \`results/report/$study/\`."
        echo
        sed 's/^## /#### /' "results/report/$study/summary.md"
        for png in results/report/"$study"/*-iterations.png; do
            echo
            echo "![$(basename "$png" .png)]($png)"
        done
        echo
    } >> "$generated"
done
# The propagation settings side by side (scripts/bench_settings.sh ran them).
if [[ -f results/settings/default.jsonl ]]; then
    {
        echo "### Propagation settings side by side"
        echo
        echo "Records: \`results/settings/\`, from \`scripts/bench_settings.sh\`."
        echo
        python3 scripts/settings_summary.py
        echo
    } >> "$generated"
fi
# The obstacle-free evaluation of the shipped models (deterministic: seeded, and MuJoCo is).
for file in gripper disk claw urdf/spatula; do
    robot="$(basename "$file")"
    [[ -f "models/$robot/model.json" ]] || continue
    {
        echo "### Obstacle-free evaluation, \`$robot\`"
        echo
        echo "\`nudge eval-guidance --robot mjcf/robots/$file.xml --attempts 60 --seed 1 --picture results/fig2a_$robot.svg\`"
        echo
        ./target/release/nudge eval-guidance --robot "mjcf/robots/$file.xml" --attempts 60 --seed 1 \
            --picture "results/fig2a_$robot.svg" 2>/dev/null
        echo
        # The files the figures are of (tests/learned.rs checks them against models/).
        python3 - "models/$robot/model.json" <<'PY'
import json, sys
files = json.load(open(sys.argv[1]))["files"]
print("Models: " + ", ".join("`%s` %s" % (k, files[k]["sha256"][:16]) for k in sorted(files)) + ".")
PY
        echo
        echo "![Fig. 2a, $robot](results/fig2a_$robot.svg)"
        echo
    } >> "$generated"
    # The quick table tests/eval_guidance.rs compares the shipped models with.
    ./target/release/nudge eval-guidance --robot "mjcf/robots/$file.xml" --attempts 6 --seed 1 --json \
        > "results/eval_quick_$robot.json"
done
python3 - "$generated" <<'PY'
import sys, re
gen = open(sys.argv[1]).read()
text = open("BENCHMARKS.md").read()
begin, end = "<!-- BEGIN GENERATED (scripts/bench_report.sh) -->", "<!-- END GENERATED -->"
i, j = text.index(begin) + len(begin), text.index(end)
open("BENCHMARKS.md", "w").write(text[:i] + "\n" + gen + text[j:])
PY
rm -f "$generated"
echo "BENCHMARKS.md and results/report/ regenerated" >&2
