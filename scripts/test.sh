#!/usr/bin/env bash
# Runs every test of nudge: set-up (idempotent), the Rust unit and integration tests, the
# Python package's tests (pytest), the Python training pipeline's self-test, the
# learned-guidance chain's smoke test, and the library's unit tests without MuJoCo.
# Exit code 0 only if all pass.
set -euo pipefail
cd "$(dirname "$0")/.."
# tests/slurm.rs starts a local Slurm cluster (scripts/slurm/local_cluster.sh) and stops it
# itself; should the test process be killed, this stops what it left (unless another live test
# process holds the cluster's lock), so nothing keeps running.
stop_test_cluster() {
    local base holder
    base="${TMPDIR:-/tmp}/nudge-slurm-test-$(id -u)"
    holder="$(cat "$base.lock/pid" 2> /dev/null || true)"
    if [[ -n "$holder" ]] && kill -0 "$holder" 2> /dev/null; then return 0; fi
    NUDGE_SLURM_DIR="$base" scripts/slurm/local_cluster.sh stop > /dev/null 2>&1 || true
}
trap stop_test_cluster EXIT
scripts/setup.sh
cargo build --release --locked
# The Python package (python/): the README's snippet, replays, overrides, 3-D frames. No cache
# folder is left in the checkout.
.venv/bin/python -m pytest -q -p no:cacheprovider python/tests
.venv/bin/python train/test_pipeline.py
scripts/smoke_learned.sh
# The library without the mujoco feature: its unit tests run, and link no MuJoCo.
scripts/test_no_mujoco.sh
# Last, so that the closing lines are cargo's test summary (--all-targets: there are no doc
# tests, and their empty run would otherwise close the output).
cargo test --release --locked --all-targets
