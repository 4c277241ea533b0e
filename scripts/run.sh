#!/usr/bin/env bash
# The main job: set up (idempotent), build, plan a shipped scene and draw the plan.
#   scripts/run.sh [SCENE] [extra `nudge plan` flags...]
# Writes out/<scene>.plan.json and out/<scene>.svg (and .png), then replays the plan; a scene in a
# folder below scenes/ (scenes/paper/slalom.xml) is out/<folder>_<scene> (out/paper_slalom).
set -euo pipefail
cd "$(dirname "$0")/.."
scene="${1:-scenes/slalom.xml}"
shift || true
scripts/setup.sh
cargo build --release --locked
# scenes/slalom.xml -> slalom, scenes/paper/slalom.xml -> paper_slalom: one scene, one name.
name="$(basename "$scene" .xml)"
parent="$(basename "$(dirname "$scene")")"
[[ "$parent" != scenes && "$parent" != . ]] && name="${parent}_$name"
mkdir -p out
status=0
./target/release/nudge plan "$scene" --out "out/$name.plan.json" "$@" || status=$?
if [[ $status -gt 1 ]]; then exit $status; fi
if ./target/release/nudge help render >/dev/null 2>&1; then
    ./target/release/nudge render "out/$name.plan.json" --out "out/$name.svg"
    ./target/release/nudge render "out/$name.plan.json" --out "out/$name.png"
    echo "picture: out/$name.svg, out/$name.png" >&2
fi
./target/release/nudge replay "out/$name.plan.json" --allow-unsolved
exit $status
