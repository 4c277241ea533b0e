"""Reading nudge-plan/1 files (docs/plan-format.md)."""

from __future__ import annotations

import hashlib
import json
from dataclasses import dataclass, field
from pathlib import Path
from typing import Dict, List, Optional, Tuple

FORMAT = "nudge-plan/1"

Pose = Tuple[float, float, float]


class PlanError(ValueError):
    """A plan that cannot be used: its message names the file and what is wrong."""


@dataclass(frozen=True)
class Action:
    """One action of a plan and the rest state it led to."""

    index: int
    kind: str  # "transit", "transfer" or "random"
    ctrl: Tuple[float, float, float]  # robot velocity (vx, vy, vyaw), world frame
    push_steps: int
    settle_steps: int
    qpos: List[float]  # the full state at rest after the action (the scene's MuJoCo layout)
    robot: Pose
    objects: Dict[str, Pose]


@dataclass(frozen=True)
class RestState:
    """A state at rest: the start (index -1, kind "start") or the end of action `index`."""

    index: int
    kind: str
    qpos: List[float]
    robot: Optional[Pose]
    objects: Dict[str, Pose]


@dataclass
class Plan:
    """A nudge-plan/1 file as read; `path` is where it was read from."""

    path: Path
    scene: str
    scene_sha256: str
    mujoco_version: str
    physics_overrides: dict
    timestep: float
    algorithm: str
    guidance: str
    seed: int
    solved: bool
    stats: dict
    start_qpos: List[float]
    actions: List[Action]
    engine: str = "mujoco"
    engine_version: Optional[str] = None
    scene_includes: List[dict] = field(default_factory=list)
    models: Optional[dict] = None
    raw: dict = field(default_factory=dict, repr=False)

    def scene_path(self) -> Path:
        """The scene file: `scene` is relative to the plan file's folder (as nudge writes it);
        a path relative to the current folder is tried second, for plans written by hand."""
        scene = Path(self.scene)
        if scene.is_absolute():
            return scene
        beside = self.path.parent / scene
        if beside.exists() or not scene.exists():
            return beside
        return scene

    def rest_states(self):
        """The start, then the rest state after each action, in order."""
        yield RestState(-1, "start", list(self.start_qpos), None, {})
        for a in self.actions:
            yield RestState(a.index, a.kind, list(a.qpos), a.robot, dict(a.objects))

    def check_scene(self, scene_path: Optional[Path] = None) -> Path:
        """Checks that the scene file, and every file it included when the plan was made, are
        unchanged (sha256); returns the scene's path.

        Raises PlanError naming the file that changed or is missing.
        """
        scene_path = Path(scene_path) if scene_path is not None else self.scene_path()
        found = _sha256(scene_path, self.path, "the scene")
        if found != self.scene_sha256:
            raise PlanError(f"{self.path}: the scene {scene_path} changed since the plan was made (sha256 {found}, plan says {self.scene_sha256})")
        for inc in self.scene_includes:
            file = scene_path.parent / inc["file"]
            found = _sha256(file, self.path, "the included file")
            if found != inc["sha256"]:
                raise PlanError(f"{self.path}: the file {file} that the scene includes changed since the plan was made (sha256 {found}, plan says {inc['sha256']})")
        return scene_path


def _sha256(path: Path, plan_path: Path, what: str) -> str:
    try:
        return hashlib.sha256(Path(path).read_bytes()).hexdigest()
    except OSError as e:
        raise PlanError(f"{plan_path}: cannot read {what} {path}: {e.strerror}") from None


def _pose(value, where: str, path: Path) -> Pose:
    if not (isinstance(value, list) and len(value) == 3):
        raise PlanError(f"{path}: {where}: a pose is [x, y, yaw]")
    return (float(value[0]), float(value[1]), float(value[2]))


def load_plan(path) -> Plan:
    """Reads a nudge-plan/1 file.

    Raises PlanError (a ValueError) for a file that is not JSON, of another format, or missing
    a field; the message names the file.
    """
    path = Path(path)
    try:
        raw = json.loads(path.read_text())
    except OSError as e:
        raise PlanError(f"{path}: cannot read the plan: {e.strerror}") from None
    except json.JSONDecodeError as e:
        raise PlanError(f"{path}: not a nudge-plan/1 file: {e}") from None
    if not isinstance(raw, dict):
        raise PlanError(f"{path}: not a nudge-plan/1 file: not a JSON object")
    if raw.get("format") != FORMAT:
        raise PlanError(f"{path}: format is {raw.get('format')!r}, this package reads only {FORMAT!r}")
    try:
        actions = [
            Action(
                index=i,
                kind=a["kind"],
                ctrl=tuple(float(c) for c in a["ctrl"]),
                push_steps=int(a["push_steps"]),
                settle_steps=int(a["settle_steps"]),
                qpos=[float(q) for q in a["qpos"]],
                robot=_pose(a["robot"], f"actions[{i}].robot", path),
                objects={name: _pose(p, f"actions[{i}].objects.{name}", path) for name, p in a["objects"].items()},
            )
            for i, a in enumerate(raw["actions"])
        ]
        return Plan(
            path=path,
            scene=raw["scene"],
            scene_sha256=raw["scene_sha256"],
            mujoco_version=raw["mujoco_version"],
            physics_overrides=dict(raw.get("physics_overrides") or {}),
            timestep=float(raw["timestep"]),
            algorithm=raw["algorithm"],
            guidance=raw["guidance"],
            seed=int(raw["seed"]),
            solved=bool(raw["solved"]),
            stats=raw.get("stats") or {},
            start_qpos=[float(q) for q in raw["start_qpos"]],
            actions=actions,
            engine=raw.get("engine", "mujoco"),
            engine_version=raw.get("engine_version"),
            scene_includes=list(raw.get("scene_includes") or []),
            models=raw.get("models"),
            raw=raw,
        )
    except KeyError as e:
        raise PlanError(f"{path}: not a nudge-plan/1 file: the field {e.args[0]!r} is missing") from None
    except (TypeError, ValueError) as e:
        raise PlanError(f"{path}: not a nudge-plan/1 file: {e}") from None


def rest_states(plan: Plan):
    """The start, then the rest state after each action (RestState), in order."""
    return plan.rest_states()
