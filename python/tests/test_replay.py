"""load_plan, apply_overrides, replay and rest states against plans the nudge binary wrote."""

import json

import mujoco
import numpy as np
import pytest

import nudge
from conftest import REPO, run_nudge

# Every physics override nudge has, each set to a value that differs from the scene's.
OVERRIDES = [
    "--cone", "elliptic", "--impratio", "2", "--noslip-iterations", "3", "--timestep", "0.001",
    "--integrator", "implicitfast", "--condim", "4", "--torsional-friction", "0.02",
    "--rolling-friction", "0.001", "--object-friction", "box=0.3", "--solref", "0.01,1",
    "--solimp", "0.9,0.95,0.001,0.5,2", "--sleep", "on", "--sleep-tolerance", "0.002",
]
PUSHES = ["--action", "0.3,0,0,1", "--action", "0.2,0.1,0.3,0.6"]


def simulate(work, out, *flags):
    run_nudge(work, "simulate", "scenes/push_one.xml", *PUSHES, *flags, "--out", out)
    return nudge.load_plan(work / out)


def test_plans_of_nudge_replay_to_zero_deviation(work):
    plan = simulate(work, "plain.json")
    result = nudge.replay(plan)
    assert len(result.actions) == 2
    assert result.deviations == [0.0, 0.0]
    assert result.reproduces
    assert result.solved is False  # two pushes do not reach the goal 0.6 m ahead
    assert np.array_equal(result.final_qpos, plan.actions[-1].qpos)


def test_every_physics_override_is_applied_as_nudge_applies_it(work):
    plan = simulate(work, "overrides.json", *OVERRIDES)
    assert len(plan.physics_overrides) == 13, plan.physics_overrides
    model = nudge.load_model(plan)
    assert model.opt.cone == mujoco.mjtCone.mjCONE_ELLIPTIC
    assert model.opt.integrator == mujoco.mjtIntegrator.mjINT_IMPLICITFAST
    assert model.opt.timestep == 0.001
    box = mujoco.mj_name2id(model, mujoco.mjtObj.mjOBJ_BODY, "box")
    box_geoms = [g for g in range(model.ngeom) if model.geom_bodyid[g] == box]
    assert all(model.geom_friction[g, 0] == 0.3 for g in box_geoms)
    assert model.opt.enableflags & int(mujoco.mjtEnableBit.mjENBL_SLEEP) and model.opt.sleep_tolerance == 0.002
    assert nudge.replay(plan, model).deviations == [0.0, 0.0]
    # Without the overrides, the same actions end elsewhere: they matter, and were applied.
    bare = mujoco.MjModel.from_xml_path(str(plan.scene_path()))
    assert max(nudge.replay(plan, bare).deviations) > 1e-6


def test_a_plan_made_with_sleeping_replays_to_zero_only_with_it(work):
    # Through the target and the first clutter boxes, then away: some boxes fall asleep.
    pushes = ["0.4,0,0,1.2", "0.3,0.1,0,0.6", "0,0.3,0.5,0.5", "-0.3,-0.2,0,0.8", "0.4,0,-0.4,0.6"]
    flags = [x for p in pushes for x in ("--action", p)]
    run_nudge(work, "simulate", "scenes/clutter/clutter_08.xml", *flags, "--sleep", "on", "--out", "sleep.json")
    plan = nudge.load_plan(work / "sleep.json")
    assert plan.physics_overrides == {"sleep": True}
    assert nudge.replay(plan).deviations == [0.0] * len(pushes)
    bare = mujoco.MjModel.from_xml_path(str(plan.scene_path()))
    assert max(nudge.replay(plan, bare).deviations) > 1e-9


def test_a_tampered_action_shows_at_its_index(work):
    simulate(work, "plan.json")
    raw = json.loads((work / "plan.json").read_text())
    raw["actions"][1]["qpos"][0] += 0.01
    (work / "tampered.json").write_text(json.dumps(raw))
    result = nudge.replay(nudge.load_plan(work / "tampered.json"))
    assert result.deviations[0] == 0.0
    assert result.deviations[1] == pytest.approx(0.01)
    assert not result.reproduces


def test_rest_states_are_the_start_then_every_action(work):
    plan = simulate(work, "plan.json")
    states = list(nudge.rest_states(plan))
    assert [(s.index, s.kind) for s in states] == [(-1, "start"), (0, plan.actions[0].kind), (1, plan.actions[1].kind)]
    assert states[0].qpos == plan.start_qpos
    assert states[2].objects["box"] == plan.actions[1].objects["box"]
    assert states[1].robot == plan.actions[0].robot


def test_a_changed_include_is_refused_naming_the_file(work):
    plan = simulate(work, "plan.json")
    table = work / "mjcf" / "table.xml"
    table.write_text(table.read_text() + "<!-- edited -->\n")
    with pytest.raises(nudge.PlanError, match=r"plan\.json: the file .*table\.xml that the scene includes changed"):
        nudge.replay(plan)


def test_bad_plans_are_refused_naming_the_file(tmp_path):
    bad = tmp_path / "bad.json"
    bad.write_text('{"format": "nudge-plan/2"}')
    with pytest.raises(nudge.PlanError, match="bad.json: format is 'nudge-plan/2'"):
        nudge.load_plan(bad)
    bad.write_text("{ not json")
    with pytest.raises(nudge.PlanError, match="bad.json: not a nudge-plan/1 file"):
        nudge.load_plan(bad)
    bad.write_text('{"format": "nudge-plan/1", "scene": "x.xml"}')
    with pytest.raises(nudge.PlanError, match="bad.json: not a nudge-plan/1 file: the field 'actions' is missing"):
        nudge.load_plan(bad)


def test_the_engine_field_defaults_to_mujoco(work):
    simulate(work, "plan.json")
    raw = json.loads((work / "plan.json").read_text())
    assert nudge.load_plan(work / "plan.json").engine == "mujoco"
    raw["engine"], raw["engine_version"] = "rapier", "0.36.1"
    (work / "rapier.json").write_text(json.dumps(raw))
    plan = nudge.load_plan(work / "rapier.json")
    assert (plan.engine, plan.engine_version) == ("rapier", "0.36.1")


def test_the_planning_wrapper_returns_the_plan_of_the_binary(work):
    plan = nudge.plan(work / "scenes" / "push_one.xml", guidance="simple", seed=3, threads=1, iterations=2)
    assert plan["format"] == "nudge-plan/1"
    assert plan["seed"] == 3 and plan["guidance"] in ("simple", "none")
    assert plan["stats"]["params"]["iterations"] == 2
    with pytest.raises(nudge.NudgeError, match="nosuch"):
        nudge.plan(work / "scenes" / "push_one.xml", nosuch_parameter=1)
