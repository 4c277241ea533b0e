"""nudge: read, replay and render plans of the nudge pushing planner with the official MuJoCo
bindings (mujoco==3.17.0), and plan through the nudge binary.

    import nudge
    plan = nudge.load_plan("out/slalom.plan.json")
    result = nudge.replay(plan)              # per-action qpos deviations, solved
    for state in nudge.rest_states(plan):    # the start, then each action's rest state
        print(state.index, state.kind, state.objects)

The formats are described in docs/ of the nudge repository.
"""

import os as _os

# Offscreen rendering (nudge.video) without a display goes through EGL; MuJoCo reads this when
# it is first imported.
if not _os.environ.get("MUJOCO_GL") and not _os.environ.get("DISPLAY"):
    _os.environ["MUJOCO_GL"] = "egl"

from .plan import FORMAT, Action, Plan, PlanError, RestState, load_plan, rest_states
from .physics import REPLAY_TOLERANCE, Replay, ReplayedAction, apply_overrides, load_model, replay, run_action, start_data
from .run import NudgeError, plan

__all__ = [
    "FORMAT", "Action", "Plan", "PlanError", "RestState", "load_plan", "rest_states",
    "REPLAY_TOLERANCE", "Replay", "ReplayedAction", "apply_overrides", "load_model", "replay", "run_action", "start_data",
    "NudgeError", "plan",
]
__version__ = "0.2.0"
