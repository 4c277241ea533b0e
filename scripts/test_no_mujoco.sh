#!/usr/bin/env bash
# The library without its `mujoco` feature: builds and runs the unit tests that need no physics
# library (the planner against a toy propagator, geometry, plan files, guidance, the drawing
# backends, ...), then fails if the test binary links MuJoCo all the same (ldd).
set -euo pipefail
cd "$(dirname "$0")/.."
cargo=(cargo test --release --locked --no-default-features --lib)
# cargo names the test binary it builds in its JSON messages ("executable" is null for
# everything that is not a test binary).
bin="$("${cargo[@]}" --no-run --message-format=json | sed -n 's/.*"executable":"\([^"]*\)".*/\1/p' | tail -n 1)"
if [[ -z "$bin" || ! -x "$bin" ]]; then
    echo "test_no_mujoco.sh: cargo named no test binary for the library without the mujoco feature" >&2
    exit 1
fi
if ldd "$bin" | grep -i mujoco >&2; then
    echo "test_no_mujoco.sh: $bin links MuJoCo although it was built without the mujoco feature" >&2
    exit 1
fi
echo "test_no_mujoco.sh: $bin links no MuJoCo"
"${cargo[@]}"
