#!/usr/bin/env bash
# Runs every test of nudge: set-up (idempotent), the Rust unit and integration tests, the
# Python training pipeline's self-test, and the learned-guidance chain's smoke test.
# Exit code 0 only if all pass.
set -euo pipefail
cd "$(dirname "$0")/.."
scripts/setup.sh
cargo build --release --locked
.venv/bin/python train/test_pipeline.py
scripts/smoke_learned.sh
# Last, so that the closing lines are cargo's test summary (--all-targets: there are no doc
# tests, and their empty run would otherwise close the output).
cargo test --release --locked --all-targets
