"""Shared set-up of the package tests: the nudge binary of this checkout and scratch folders
holding copies of scenes/ and mjcf/ (so that tests may edit them)."""

import os
import shutil
import subprocess
from pathlib import Path

# MuJoCo picks its OpenGL platform when first imported: offscreen through EGL without a
# display (the tests import mujoco before nudge, which would set this itself).
if not os.environ.get("DISPLAY"):
    os.environ.setdefault("MUJOCO_GL", "egl")

import pytest

REPO = Path(__file__).resolve().parents[2]
BINARY = REPO / "target" / "release" / "nudge"


def run_nudge(cwd, *args, check=True):
    """Runs the nudge binary in `cwd`; with `check`, exit 0 is required."""
    assert BINARY.is_file(), f"{BINARY} is missing: build with cargo build --release first"
    done = subprocess.run([str(BINARY), *map(str, args)], cwd=cwd, capture_output=True, text=True)
    if check:
        assert done.returncode == 0, f"nudge {args}: exit {done.returncode}\n{done.stderr}"
    return done


@pytest.fixture
def work(tmp_path):
    """A scratch folder with copies of scenes/ and mjcf/."""
    shutil.copytree(REPO / "scenes", tmp_path / "scenes")
    shutil.copytree(REPO / "mjcf", tmp_path / "mjcf")
    return tmp_path
