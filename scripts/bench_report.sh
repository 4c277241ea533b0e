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
    ./target/release/nudge bench report "$records" --out-dir "results/report/$study" --budgets 1000,5000 > /dev/null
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
