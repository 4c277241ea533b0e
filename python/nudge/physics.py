"""The scene's MuJoCo model with a plan's physics, and replaying a plan (docs/replay.md)."""

from __future__ import annotations

import math
from dataclasses import dataclass
from pathlib import Path
from typing import Dict, List, Optional

import mujoco
import numpy as np

from .plan import Plan, PlanError

#: A replayed qpos must match the plan's to this, in the engine that made the plan.
REPLAY_TOLERANCE = 1e-9

_CONE = {"pyramidal": mujoco.mjtCone.mjCONE_PYRAMIDAL, "elliptic": mujoco.mjtCone.mjCONE_ELLIPTIC}
_INTEGRATOR = {
    "euler": mujoco.mjtIntegrator.mjINT_EULER,
    "rk4": mujoco.mjtIntegrator.mjINT_RK4,
    "implicit": mujoco.mjtIntegrator.mjINT_IMPLICIT,
    "implicitfast": mujoco.mjtIntegrator.mjINT_IMPLICITFAST,
}
_KEYS = {"cone", "impratio", "noslip_iterations", "timestep", "integrator", "condim", "torsional_friction", "rolling_friction", "object_friction", "solref", "solimp", "sleep", "sleep_tolerance"}


def object_bodies(model: mujoco.MjModel) -> Dict[str, int]:
    """The movable objects (scene conventions): direct children of the world body other than
    `robot` whose subtree has joints, by name."""
    out = {}
    for b in range(1, model.nbody):
        if model.body_parentid[b] != 0:
            continue
        name = mujoco.mj_id2name(model, mujoco.mjtObj.mjOBJ_BODY, b)
        if name == "robot":
            continue
        if any(model.body_rootid[c] == b and model.body_jntnum[c] > 0 for c in range(model.nbody)):
            out[name] = b
    return out


def _colliding(model: mujoco.MjModel, g: int) -> bool:
    return model.geom_contype[g] != 0 or model.geom_conaffinity[g] != 0


def apply_overrides(model: mujoco.MjModel, plan: Plan) -> mujoco.MjModel:
    """Applies the plan's `physics_overrides` to a compiled model of its scene, in place, as
    nudge does (docs/plan-format.md, "physics_overrides"); returns the model.

    Raises PlanError for an unknown key or object name.
    """
    o = plan.physics_overrides
    unknown = set(o) - _KEYS
    if unknown:
        raise PlanError(f"{plan.path}: physics_overrides: unknown key {sorted(unknown)[0]!r}")
    if "cone" in o:
        model.opt.cone = _CONE[o["cone"]]
    if "impratio" in o:
        model.opt.impratio = o["impratio"]
    if "noslip_iterations" in o:
        model.opt.noslip_iterations = o["noslip_iterations"]
    if "timestep" in o:
        model.opt.timestep = o["timestep"]
    if "integrator" in o:
        model.opt.integrator = _INTEGRATOR[o["integrator"]]
    objects = object_bodies(model)
    floors = [g for g in range(model.ngeom) if model.geom_type[g] == mujoco.mjtGeom.mjGEOM_PLANE]
    object_geoms = {name: [g for g in range(model.ngeom) if model.body_rootid[model.geom_bodyid[g]] == b and _colliding(model, g)] for name, b in objects.items()}
    contact = floors + [g for gs in object_geoms.values() for g in gs]
    for g in contact:
        if "condim" in o:
            model.geom_condim[g] = o["condim"]
        if "torsional_friction" in o:
            model.geom_friction[g, 1] = o["torsional_friction"]
        if "rolling_friction" in o:
            model.geom_friction[g, 2] = o["rolling_friction"]
    for name, mu in (o.get("object_friction") or {}).items():
        if name not in object_geoms:
            raise PlanError(f"{plan.path}: physics_overrides: the scene has no movable object {name!r}")
        for g in object_geoms[name]:
            model.geom_friction[g, 0] = mu
    if "solref" in o:
        model.geom_solref[:] = o["solref"]
    if "solimp" in o:
        model.geom_solimp[:] = o["solimp"]
    if "sleep" in o:
        bit = int(mujoco.mjtEnableBit.mjENBL_SLEEP)
        model.opt.enableflags = (model.opt.enableflags | bit) if o["sleep"] else (model.opt.enableflags & ~bit)
    if "sleep_tolerance" in o:
        model.opt.sleep_tolerance = o["sleep_tolerance"]
    return model


def load_model(plan: Plan, scene: Optional[Path] = None, check: bool = True) -> mujoco.MjModel:
    """The compiled model of the plan's scene (or of `scene`) with the plan's physics.

    With `check`, the scene and every file it included when the plan was made must be
    unchanged (PlanError names the one that is not), and the timestep must be the plan's.
    """
    path = plan.check_scene(scene) if check else Path(scene or plan.scene_path())
    model = mujoco.MjModel.from_xml_path(str(path))
    apply_overrides(model, plan)
    if check and abs(model.opt.timestep - plan.timestep) > 1e-15:
        raise PlanError(f"{plan.path}: timestep {plan.timestep} differs from the scene's {model.opt.timestep} (with the plan's physics_overrides)")
    return model


@dataclass(frozen=True)
class ReplayedAction:
    index: int
    kind: str
    max_qpos_deviation: float  # largest |qpos - the plan's qpos| at the action's end


@dataclass(frozen=True)
class Replay:
    actions: List[ReplayedAction]
    max_qpos_deviation: float
    solved: bool  # every target in its goal at the end
    final_qpos: np.ndarray

    @property
    def deviations(self) -> List[float]:
        return [a.max_qpos_deviation for a in self.actions]

    @property
    def reproduces(self) -> bool:
        return self.max_qpos_deviation <= REPLAY_TOLERANCE


def run_action(model: mujoco.MjModel, data: mujoco.MjData, ctrl, push_steps: int, settle_steps: int, on_step=None) -> None:
    """One action as the plan format defines it: `push_steps` steps with `ctrl`, then
    `settle_steps` steps with zero control. `on_step(data)` is called after every step."""
    data.ctrl[:] = ctrl
    for _ in range(push_steps):
        mujoco.mj_step(model, data)
        if on_step:
            on_step(data)
    data.ctrl[:] = 0.0
    for _ in range(settle_steps):
        mujoco.mj_step(model, data)
        if on_step:
            on_step(data)


def start_data(model: mujoco.MjModel, plan: Plan) -> mujoco.MjData:
    """Reset, `start_qpos` with zero velocity, `mj_forward`."""
    if len(plan.start_qpos) != model.nq:
        raise PlanError(f"{plan.path}: start_qpos has {len(plan.start_qpos)} entries, the scene's model has nq = {model.nq}")
    data = mujoco.MjData(model)
    mujoco.mj_resetData(model, data)
    data.qpos[:] = plan.start_qpos
    data.qvel[:] = 0.0
    mujoco.mj_forward(model, data)
    return data


def replay(plan: Plan, model: Optional[mujoco.MjModel] = None) -> Replay:
    """Re-simulates the plan as any MuJoCo client would (reset, `start_qpos`, `mj_forward`, then
    per action `push_steps` steps with `ctrl` and `settle_steps` with zero control) and returns
    each action's largest qpos deviation from the plan and whether every target ends in its goal.

    A plan made by another engine (`engine` other than "mujoco") replays as a cross-check: the
    deviation is the result, not an error.
    """
    model = model if model is not None else load_model(plan)
    data = start_data(model, plan)
    out = []
    for a in plan.actions:
        if len(a.qpos) != model.nq:
            raise PlanError(f"{plan.path}: actions[{a.index}].qpos has {len(a.qpos)} entries, the scene's model has nq = {model.nq}")
        run_action(model, data, a.ctrl, a.push_steps, a.settle_steps)
        dev = float(np.max(np.abs(data.qpos - np.asarray(a.qpos)))) if model.nq else 0.0
        out.append(ReplayedAction(a.index, a.kind, dev if not math.isnan(dev) else math.inf))
    mujoco.mj_forward(model, data)
    return Replay(out, max((a.max_qpos_deviation for a in out), default=0.0), every_target_in_goal(model, data), data.qpos.copy())


def every_target_in_goal(model: mujoco.MjModel, data: mujoco.MjData) -> bool:
    """Every object with a site `goal_<name>` lies in it (a disc of radius size[0] for a sphere
    or cylinder site, the site's rectangle for a box site), judged by the body's (x, y)."""
    for name, b in object_bodies(model).items():
        s = mujoco.mj_name2id(model, mujoco.mjtObj.mjOBJ_SITE, f"goal_{name}")
        if s < 0:
            continue
        x, y = data.xpos[b][:2]
        cx, cy = data.site_xpos[s][:2]
        size = model.site_size[s]
        if model.site_type[s] == mujoco.mjtGeom.mjGEOM_BOX:
            mat = data.site_xmat[s].reshape(3, 3)
            yaw = math.atan2(mat[1, 0], mat[0, 0])
            dx, dy = x - cx, y - cy
            lx = math.cos(yaw) * dx + math.sin(yaw) * dy
            ly = -math.sin(yaw) * dx + math.cos(yaw) * dy
            if abs(lx) > size[0] or abs(ly) > size[1]:
                return False
        elif math.hypot(x - cx, y - cy) > size[0]:
            return False
    return True
