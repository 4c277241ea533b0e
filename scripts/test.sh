#!/usr/bin/env bash
# Runs every test of nudge: set-up (idempotent), the Rust unit and integration tests, and the
# Python training pipeline's self-test. Exit code 0 only if all pass.
set -euo pipefail
cd "$(dirname "$0")/.."
scripts/setup.sh
cargo test --release --locked
if [[ -f train/test_pipeline.py ]]; then
    .venv/bin/python train/test_pipeline.py
fi
