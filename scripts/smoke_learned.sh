#!/usr/bin/env bash
# Smoke test of the whole learned-guidance chain, quick profile (about two minutes on 2 cores):
# nudge datagen -> train/train.py --quick (forward models, policy, MCMC, GAN, ONNX export and
# onnxruntime check) -> the Rust planner loading the result and solving push_one -> replay.
set -euo pipefail
cd "$(dirname "$0")/.."
tmp="$(mktemp -d /tmp/nudge-smoke-XXXXXX)"
trap 'rm -rf "$tmp"' EXIT
./target/release/nudge datagen --robot mjcf/robots/gripper.xml --samples 3000 --seed 3 --quiet --out "$tmp/data.npz"
.venv/bin/python train/train.py --data "$tmp/data.npz" --out "$tmp/model" --quick --seed 3 > "$tmp/train.log" 2>&1 || { cat "$tmp/train.log" >&2; exit 1; }
./target/release/nudge plan scenes/push_one.xml --models "$tmp/model" --seed 1 --iterations 2000 --time-limit 0 --quiet --out "$tmp/plan.json"
grep -q '"guidance": "learned"' "$tmp/plan.json"
./target/release/nudge replay "$tmp/plan.json"
echo "smoke: datagen -> train --quick -> onnxruntime check -> plan with learned guidance -> replay: 1 passed, 0 failed"
