"""Planning from Python: a thin wrapper over the `nudge` binary (not bindings). It runs
`nudge plan`, reads the plan file it writes and returns it as a dict."""

from __future__ import annotations

import json
import os
import shutil
import subprocess
import tempfile
from pathlib import Path
from typing import Optional


class NudgeError(RuntimeError):
    """The binary refused its input (exit 2): the message is its one line."""


def binary() -> str:
    """The `nudge` binary: $NUDGE_BIN, else target/release/nudge of the checkout this package
    lives in, else `nudge` on the PATH."""
    if os.environ.get("NUDGE_BIN"):
        return os.environ["NUDGE_BIN"]
    here = Path(__file__).resolve().parents[2] / "target" / "release" / "nudge"
    if here.is_file():
        return str(here)
    found = shutil.which("nudge")
    if found:
        return found
    raise NudgeError("no nudge binary: build it (cargo build --release) or set NUDGE_BIN")


def plan(scene, out: Optional[str] = None, *, algorithm: Optional[str] = None, guidance: Optional[str] = None,
         seed: Optional[int] = None, threads: Optional[int] = None, iterations: Optional[int] = None,
         time_limit: Optional[float] = None, step_limit: Optional[int] = None, **params) -> dict:
    """Plans `scene` with `nudge plan` and returns the plan (nudge-plan/1) as a dict.

    The keyword arguments are the command's flags; any other keyword is a planner parameter
    (`--param KEY=VALUE`, docs/commands.md). `out` keeps the plan file (default: a temporary
    file, removed). An unsolved search still returns its plan (`"solved": False`). Raises
    NudgeError with the binary's message for bad input.
    """
    keep = out is not None
    tmp = None
    if not keep:
        tmp = tempfile.mkdtemp(prefix="nudge-plan-")
        out = os.path.join(tmp, "plan.json")
    args = [binary(), "plan", str(scene), "--out", str(out), "--quiet"]
    for flag, value in [("--algorithm", algorithm), ("--guidance", guidance), ("--seed", seed), ("--threads", threads),
                        ("--iterations", iterations), ("--time-limit", time_limit), ("--step-limit", step_limit)]:
        if value is not None:
            args += [flag, str(value)]
    for key, value in params.items():
        if isinstance(value, bool):
            value = "true" if value else "false"
        args += ["--param", f"{key}={value}"]
    try:
        done = subprocess.run(args, capture_output=True, text=True)
        if done.returncode not in (0, 1):
            raise NudgeError(done.stderr.strip() or f"nudge plan exited with {done.returncode}")
        return json.loads(Path(out).read_text())
    finally:
        if tmp is not None:
            shutil.rmtree(tmp, ignore_errors=True)
