#!/usr/bin/env bash
# Retrains a robot's learned guidance end to end, in one command:
#   scripts/train_robot.sh gripper [--samples N] [--quick]
#   scripts/train_robot.sh urdf/spatula    (a robot in a subfolder: data/spatula.npz, models/spatula/)
# 1. nudge datagen: N pushes (default 200000) of random objects by mjcf/robots/<robot>.xml
#    -> data/<robot>.npz (the claw's objects range lower in mass and friction, below)
# 2. train/train.py (full profile, or --quick): forward models, policy, MCMC, GAN, ONNX export
#    checked in onnxruntime -> models/<robot>/ (model.json, *.onnx, loss curves)
set -euo pipefail
cd "$(dirname "$0")/.."
robot="${1:?usage: scripts/train_robot.sh ROBOT [--samples N] [--quick]}"
shift
samples=200000
quick=()
while [[ $# -gt 0 ]]; do
    case "$1" in
        --samples) samples="$2"; shift 2 ;;
        --quick) quick=(--quick); shift ;;
        *) echo "scripts/train_robot.sh: unknown option $1" >&2; exit 2 ;;
    esac
done
name="$(basename "$robot")"
[[ -f "mjcf/robots/$robot.xml" ]] || { echo "scripts/train_robot.sh: mjcf/robots/$robot.xml does not exist" >&2; exit 2; }
scripts/setup.sh
cargo build --release --locked --quiet
mkdir -p data
# The claw's models serve the paper authors' scenarios (scenes/paper/), whose slippery box
# weighs 0.01 kg: its data reaches down to 8 g and a friction of 0.04. Those scenes hold an
# action up to 0.9 s (the authors' reach), so its pushes last up to 0.9 s too. Its MCMC chains
# start with the claw's back to the push (yaw offset pi): the automatic choice, by the mean loss
# at the start, picks the open claw (0) on this data; in the planner, pi needed fewer MuJoCo
# steps on slalom, slalom_slippery, dual_slalom and abc, 0 on door and obstacle_wall
# (BENCHMARKS.md §8.3).
ranges=()
training=()
if [[ "$robot" == claw ]]; then
    ranges=(--mass-range 0.008,1.0 --friction-range 0.04,1.0 --duration-range 0.05,0.9)
    training=(--mcmc-yaw-offset pi)
fi
./target/release/nudge datagen --robot "mjcf/robots/$robot.xml" --samples "$samples" --seed 1 "${ranges[@]}" --out "data/$name.npz"
.venv/bin/python train/train.py --data "data/$name.npz" --out "models/$name" --seed 1 "${training[@]}" "${quick[@]}"
