//! The `nudge` binary end to end, each test in its own temporary folder: inspect, simulate,
//! replay, exit codes (0 success, 1 valid input but failure, 2 bad input) and their messages.

mod common;

use common::{assert_bad_input, repo, Out, TempDir};
use serde_json::Value;
use sha2::{Digest, Sha256};
use std::path::{Path, PathBuf};
use std::process::Command;

// ---------------------------------------------------------------------------------------------
// helpers

/// Runs `nudge ARGS` in `dir`. Never a panic, never a signal.
fn nudge(dir: &Path, args: &[&str]) -> Out {
    Out::from_output(Command::new(env!("CARGO_BIN_EXE_nudge")).args(args).current_dir(dir).output().expect("run nudge"), &args)
}

fn read_json(path: &Path) -> Value {
    let text = std::fs::read_to_string(path).unwrap_or_else(|e| panic!("{}: {e}", path.display()));
    serde_json::from_str(&text).unwrap_or_else(|e| panic!("{}: not JSON: {e}", path.display()))
}

fn write_json(path: &Path, v: &Value) {
    std::fs::write(path, serde_json::to_string_pretty(v).unwrap()).expect("write json");
}

fn num(v: &Value) -> f64 {
    v.as_f64().unwrap_or_else(|| panic!("not a number: {v}"))
}

fn pose(v: &Value) -> [f64; 3] {
    let a = v.as_array().unwrap_or_else(|| panic!("not a pose: {v}"));
    assert_eq!(a.len(), 3, "a pose is [x, y, yaw]: {v}");
    [num(&a[0]), num(&a[1]), num(&a[2])]
}

fn last_box_pose(plan: &Value) -> [f64; 3] {
    let actions = plan["actions"].as_array().expect("actions");
    pose(&actions.last().expect("at least one action")["objects"]["box"])
}

fn simulate(dir: &Path, scene: &str, actions: &[&str], out: &str, extra: &[&str]) -> Out {
    let mut args = vec!["simulate", scene];
    for a in actions {
        args.push("--action");
        args.push(a);
    }
    args.extend_from_slice(&["--out", out]);
    args.extend_from_slice(extra);
    nudge(dir, &args)
}

/// Every `*.xml` under `scenes/`, subfolders included.
fn shipped_scenes() -> Vec<PathBuf> {
    fn walk(dir: &Path, out: &mut Vec<PathBuf>) {
        for entry in std::fs::read_dir(dir).unwrap_or_else(|e| panic!("{}: {e}", dir.display())) {
            let p = entry.expect("entry").path();
            if p.is_dir() {
                walk(&p, out);
            } else if p.extension().is_some_and(|e| e == "xml") {
                out.push(p);
            }
        }
    }
    let mut v = Vec::new();
    walk(&repo().join("scenes"), &mut v);
    v.sort();
    v
}

const PUSH_ONE: &str = "scenes/push_one.xml";
/// Two straight pushes in +x that bring push_one's box into its goal disc (r = 0.1 at x = 1).
const TO_GOAL: [&str; 2] = ["0.3,0,0,2", "0.3,0,0,1"];

// ---------------------------------------------------------------------------------------------
// inspect

#[test]
fn inspect_succeeds_on_every_shipped_scene_in_text_and_json() {
    let t = TempDir::new("inspect");
    let scenes = shipped_scenes();
    assert!(scenes.len() >= 2, "expected the shipped scenes in scenes/: {scenes:?}");
    for scene in &scenes {
        let s = scene.to_str().unwrap();
        let text = nudge(t.path(), &["inspect", s]);
        assert_eq!(text.code, 0, "inspect {s}: {text:?}");
        assert!(text.stdout.contains("workspace") && text.stdout.contains("robot"), "inspect {s}: {text:?}");

        let out = nudge(t.path(), &["inspect", "--json", s]);
        assert_eq!(out.code, 0, "inspect --json {s}: {out:?}");
        let v: Value = serde_json::from_str(&out.stdout).unwrap_or_else(|e| panic!("inspect --json {s}: not JSON ({e}): {out:?}"));
        let objects = v["objects"].as_array().unwrap_or_else(|| panic!("{s}: no objects array: {v}"));
        assert!(!objects.is_empty(), "{s}: no objects");
        for o in objects {
            assert!(o["name"].as_str().is_some_and(|n| !n.is_empty()), "{s}: object without a name: {o}");
            assert!(num(&o["mass"]) > 0.0, "{s}: mass: {o}");
            assert!(num(&o["friction"]) >= 0.0, "{s}: friction: {o}");
            let h = o["half_extents"].as_array().unwrap_or_else(|| panic!("{s}: half_extents: {o}"));
            assert_eq!(h.len(), 2, "{s}: {o}");
            assert!(h.iter().all(|x| num(x) > 0.0), "{s}: half_extents: {o}");
            assert!(o["target"].is_boolean(), "{s}: {o}");
            if o["target"] == Value::Bool(true) {
                assert!(o["goal"].is_object(), "{s}: a target needs a goal: {o}");
            }
            pose(&o["start"]);
        }
        // Problems sit in scenes/ itself and have targets; subfolders (calibration pushes) may not.
        if scene.parent() == Some(repo().join("scenes").as_path()) {
            assert!(objects.iter().any(|o| o["target"] == Value::Bool(true)), "{s}: a problem scene without targets");
        }
        assert!(v["obstacles"].is_array(), "{s}: obstacles: {v}");
        assert!(v["workspace"]["shape"].as_str() == Some("rect"), "{s}: workspace: {v}");
        assert_eq!(v["start_problems"].as_array().map(Vec::len), Some(0), "{s}: the shipped start is plannable: {v}");
    }
}

#[test]
fn inspect_json_reads_the_properties_written_in_the_scenes() {
    let t = TempDir::new("inspect-values");
    let scene = repo().join(PUSH_ONE);
    let v: Value = serde_json::from_str(&nudge(t.path(), &["inspect", "--json", scene.to_str().unwrap()]).stdout).unwrap();
    let b = &v["objects"][0];
    assert_eq!(b["name"], "box");
    assert_eq!(num(&b["mass"]), 0.2);
    assert_eq!(num(&b["friction"]), 0.4, "object geoms have priority 1: their friction wins over the floor's");
    assert!((num(&b["half_extents"][0]) - 0.05).abs() < 1e-9 && (num(&b["half_extents"][1]) - 0.05).abs() < 1e-9, "{b}");
    assert_eq!(b["goal"]["shape"], "disc");
    assert_eq!(num(&b["goal"]["radius"]), 0.1);
    assert_eq!(v["obstacles"].as_array().unwrap().len(), 0, "push_one has no static obstacles: {v}");

    let scene = repo().join("scenes/two_boxes_wall.xml");
    let v: Value = serde_json::from_str(&nudge(t.path(), &["inspect", "--json", scene.to_str().unwrap()]).stdout).unwrap();
    let obstacles = v["obstacles"].as_array().unwrap();
    assert_eq!(obstacles.len(), 1, "{v}");
    assert_eq!(obstacles[0]["name"], "wall");
    assert!((pose(&obstacles[0]["pose"])[0] - 0.8).abs() < 1e-12);
    let names: Vec<&str> = v["objects"].as_array().unwrap().iter().map(|o| o["name"].as_str().unwrap()).collect();
    assert_eq!(names, ["light_box", "heavy_box"]);
    assert_eq!(v["objects"][1]["goal"]["shape"], "rect");
}

#[test]
fn inspect_reports_overridden_object_friction() {
    let t = TempDir::new("inspect-override");
    let scene = repo().join(PUSH_ONE);
    let out = nudge(t.path(), &["inspect", "--json", scene.to_str().unwrap(), "--object-friction", "box=0.05"]);
    assert_eq!(out.code, 0, "{out:?}");
    let v: Value = serde_json::from_str(&out.stdout).unwrap();
    assert_eq!(num(&v["objects"][0]["friction"]), 0.05, "{v}");
}

// ---------------------------------------------------------------------------------------------
// simulate and replay

#[test]
fn simulate_writes_a_complete_plan_and_replay_reproduces_it() {
    let t = TempDir::with_scenes("roundtrip");
    let out = simulate(t.path(), PUSH_ONE, &["0.3,0,0,2"], "plan.json", &[]);
    assert_eq!(out.code, 0, "{out:?}");
    let plan = read_json(&t.join("plan.json"));
    assert_eq!(plan["format"], "nudge-plan/1");
    assert_eq!(plan["scene"], PUSH_ONE);
    let sha: String = Sha256::digest(std::fs::read(t.join(PUSH_ONE)).unwrap()).iter().map(|b| format!("{b:02x}")).collect();
    assert_eq!(plan["scene_sha256"].as_str(), Some(sha.as_str()));
    assert_eq!(plan["mujoco_version"], "3.17.0");
    assert_eq!(plan["physics_overrides"], serde_json::json!({}));
    assert_eq!(num(&plan["timestep"]), 0.002);
    assert_eq!(plan["solved"], Value::Bool(false));
    assert_eq!(plan["start_qpos"].as_array().unwrap().len(), 10, "robot 3 + free joint 7");
    let a = &plan["actions"][0];
    assert_eq!(a["kind"], "transfer");
    assert_eq!(a["push_steps"], 1000, "2 s at 0.002 s");
    assert!(a["settle_steps"].as_u64().is_some_and(|s| s > 0), "{a}");
    assert_eq!(a["qpos"].as_array().unwrap().len(), 10);
    pose(&a["robot"]);

    let ok = nudge(t.path(), &["replay", "plan.json", "--allow-unsolved"]);
    assert_eq!(ok.code, 0, "{ok:?}");
    let json = nudge(t.path(), &["replay", "plan.json", "--allow-unsolved", "--json"]);
    let report: Value = serde_json::from_str(&json.stdout).unwrap_or_else(|e| panic!("replay --json: {e}: {json:?}"));
    assert_eq!(num(&report["max_qpos_deviation"]), 0.0, "restores and replays are bit exact: {report}");
    assert_eq!(report["solved"], Value::Bool(false));

    let unsolved = nudge(t.path(), &["replay", "plan.json"]);
    assert_eq!(unsolved.code, 1, "the box is not in its goal: {unsolved:?}");
    assert!(unsolved.stderr.contains("goal") && unsolved.stderr.contains("plan.json"), "{unsolved:?}");
}

#[test]
fn a_plan_made_with_sleep_records_it_replays_exactly_and_is_flagged_without_it() {
    let t = TempDir::with_scenes("sleep-replay");
    // Through the target and the first boxes, then away from them: some boxes fall asleep.
    let actions = ["0.4,0,0,1.2", "0.3,0.1,0,0.6", "0,0.3,0.5,0.5", "-0.3,-0.2,0,0.8", "0.4,0,-0.4,0.6"];
    let made = simulate(t.path(), "scenes/clutter/clutter_08.xml", &actions, "plan.json", &["--sleep", "on"]);
    assert_eq!(made.code, 0, "{made:?}");
    let mut plan: Value = serde_json::from_str(&std::fs::read_to_string(t.join("plan.json")).unwrap()).unwrap();
    assert_eq!(plan["physics_overrides"]["sleep"], Value::Bool(true), "the plan records the setting: {}", plan["physics_overrides"]);
    let json = nudge(t.path(), &["replay", "plan.json", "--allow-unsolved", "--json"]);
    let report: Value = serde_json::from_str(&json.stdout).unwrap_or_else(|e| panic!("replay --json: {e}: {json:?}"));
    assert_eq!(num(&report["max_qpos_deviation"]), 0.0, "replay re-applies sleeping: {report}");
    // The same plan without the setting: the replay runs other physics and says so.
    plan["physics_overrides"].as_object_mut().unwrap().remove("sleep");
    std::fs::write(t.join("awake.json"), serde_json::to_string_pretty(&plan).unwrap()).unwrap();
    let awake = nudge(t.path(), &["replay", "awake.json", "--allow-unsolved"]);
    assert_eq!(awake.code, 1, "{awake:?}");
    assert!(awake.stderr.contains("awake.json") && awake.stderr.contains("does not reproduce"), "{awake:?}");
    // An engine without MuJoCo's sleeping refuses the flag.
    let rapier = simulate(t.path(), "scenes/clutter/clutter_08.xml", &actions[..1], "r.json", &["--sleep", "on", "--engine", "rapier"]);
    assert_bad_input(&rapier, &["--sleep on", "rapier"], "--sleep on with rapier");
    let typo = simulate(t.path(), "scenes/clutter/clutter_08.xml", &actions[..1], "x.json", &["--sleep", "yes"]);
    assert_bad_input(&typo, &["--sleep yes", "on or off"], "--sleep yes");
}

#[test]
fn replay_refuses_a_plan_whose_scene_file_changed() {
    let t = TempDir::with_scenes("sha");
    assert_eq!(simulate(t.path(), PUSH_ONE, &["0.3,0,0,1"], "plan.json", &[]).code, 0);
    assert_eq!(nudge(t.path(), &["replay", "plan.json", "--allow-unsolved"]).code, 0, "unchanged scene replays");
    let scene = t.join(PUSH_ONE);
    let mut text = std::fs::read_to_string(&scene).unwrap();
    text.push_str("<!-- an edit that changes nothing but the bytes -->\n");
    std::fs::write(&scene, text).unwrap();
    let out = nudge(t.path(), &["replay", "plan.json", "--allow-unsolved"]);
    assert_bad_input(&out, &["plan.json", "sha256", "push_one.xml"], "changed scene");
}

#[test]
fn replay_reports_a_tampered_qpos_as_a_mismatch() {
    let t = TempDir::with_scenes("tamper");
    assert_eq!(simulate(t.path(), PUSH_ONE, &TO_GOAL, "plan.json", &[]).code, 0);
    let mut plan = read_json(&t.join("plan.json"));
    // Control: re-writing the JSON through serde_json keeps every number exact.
    write_json(&t.join("same.json"), &plan);
    assert_eq!(nudge(t.path(), &["replay", "same.json"]).code, 0, "a rewritten but unchanged plan must still replay");

    let q = &mut plan["actions"][0]["qpos"][3];
    *q = Value::from(q.as_f64().unwrap() + 1e-6);
    write_json(&t.join("tampered.json"), &plan);
    let out = nudge(t.path(), &["replay", "tampered.json"]);
    assert_eq!(out.code, 1, "a qpos off by 1e-6 is a mismatch (tolerance 1e-9): {out:?}");
    assert!(out.stderr.contains("tampered.json") && out.stderr.contains("does not reproduce"), "{out:?}");
}

#[test]
fn replay_reports_a_tampered_ctrl_as_a_mismatch() {
    let t = TempDir::with_scenes("tamper-ctrl");
    assert_eq!(simulate(t.path(), PUSH_ONE, &TO_GOAL, "plan.json", &[]).code, 0);
    let mut plan = read_json(&t.join("plan.json"));
    plan["actions"][1]["ctrl"][0] = Value::from(0.31);
    write_json(&t.join("tampered.json"), &plan);
    assert_eq!(nudge(t.path(), &["replay", "tampered.json", "--allow-unsolved"]).code, 1);
}

#[test]
fn a_straight_push_moves_the_box_forward_by_a_plausible_distance() {
    // push_one: robot (gripper, palm front at x = 0.02) at the origin, box of half-size 0.05 at
    // x = 0.4. 0.3 m/s for 2 s: the robot covers a bit under 0.6 m, so the box moves 0.1..0.6 m.
    let t = TempDir::with_scenes("push");
    let out = simulate(t.path(), PUSH_ONE, &["0.3,0,0,2"], "plan.json", &[]);
    assert_eq!(out.code, 0, "{out:?}");
    let plan = read_json(&t.join("plan.json"));
    let [x, y, yaw] = last_box_pose(&plan);
    let dx = x - 0.4;
    assert!((0.1..0.6).contains(&dx), "box moved {dx} m forward");
    assert!(y.abs() < 0.01, "a straight push keeps the box on its line: dy = {y}");
    assert!(yaw.abs() < 0.05, "a straight centred push does not turn the box: yaw = {yaw}");
    let robot = pose(&plan["actions"][0]["robot"]);
    assert!(robot[0] > 0.3 && robot[0] < x, "the robot ends behind the box it pushed: robot {robot:?}, box x {x}");
}

#[test]
fn a_move_away_from_the_box_is_a_transit_that_leaves_it_in_place() {
    let t = TempDir::with_scenes("transit");
    let out = simulate(t.path(), PUSH_ONE, &["-0.2,0.1,0,1"], "plan.json", &[]);
    assert_eq!(out.code, 0, "{out:?}");
    let plan = read_json(&t.join("plan.json"));
    assert_eq!(plan["actions"][0]["kind"], "transit");
    let [x, y, _] = last_box_pose(&plan);
    assert!((x - 0.4).abs() < 1e-3 && y.abs() < 1e-3, "box moved to ({x}, {y})");
    let robot = pose(&plan["actions"][0]["robot"]);
    assert!(robot[0] < -0.05 && robot[1] > 0.03, "robot at {robot:?}");
}

#[test]
fn hand_given_pushes_reach_the_goal_and_replay_accepts_them() {
    let t = TempDir::with_scenes("goal");
    let out = simulate(t.path(), PUSH_ONE, &TO_GOAL, "plan.json", &[]);
    assert_eq!(out.code, 0, "{out:?}");
    let plan = read_json(&t.join("plan.json"));
    assert_eq!(plan["solved"], Value::Bool(true), "{plan}");
    assert_eq!(plan["actions"].as_array().unwrap().len(), 2);
    let [x, y, _] = last_box_pose(&plan);
    assert!((x - 1.0).hypot(y) <= 0.1, "box at ({x}, {y}) is not in the goal disc");
    let replay = nudge(t.path(), &["replay", "plan.json"]);
    assert_eq!(replay.code, 0, "a solved plan replays without --allow-unsolved: {replay:?}");
}

#[test]
fn driving_the_robot_into_the_wall_is_invalid_and_names_the_wall() {
    // two_boxes_wall: the wall spans x 0.77..0.83, y -0.25..0.25; y = 0 passes between the boxes.
    let t = TempDir::with_scenes("wall");
    let out = simulate(t.path(), "scenes/two_boxes_wall.xml", &["0.5,0,0,3"], "plan.json", &[]);
    assert_eq!(out.code, 1, "valid input, invalid action: {out:?}");
    assert!(out.stderr.contains("action 0 is invalid") && out.stderr.contains("'wall'"), "{out:?}");
    let plan = read_json(&t.join("plan.json"));
    assert_eq!(plan["actions"].as_array().unwrap().len(), 0, "the plan holds the actions before the invalid one");
    assert_eq!(plan["solved"], Value::Bool(false));
}

#[test]
fn an_invalid_action_keeps_the_valid_actions_before_it() {
    let t = TempDir::with_scenes("wall-later");
    let out = simulate(t.path(), "scenes/two_boxes_wall.xml", &["0.3,0,0,0.5", "0.5,0,0,3"], "plan.json", &[]);
    assert_eq!(out.code, 1, "{out:?}");
    assert!(out.stderr.contains("action 1 is invalid") && out.stderr.contains("'wall'"), "{out:?}");
    let plan = read_json(&t.join("plan.json"));
    assert_eq!(plan["actions"].as_array().unwrap().len(), 1);
    assert_eq!(nudge(t.path(), &["replay", "plan.json", "--allow-unsolved"]).code, 0, "the partial plan replays");
}

#[test]
fn driving_the_robot_out_of_the_workspace_is_invalid() {
    // push_one's workspace spans x -0.5..1.5; backing off at 0.5 m/s for 3 s leaves it.
    let t = TempDir::with_scenes("leave");
    let out = simulate(t.path(), PUSH_ONE, &["-0.5,0,0,3"], "plan.json", &[]);
    assert_eq!(out.code, 1, "{out:?}");
    assert!(out.stderr.contains("the robot left the workspace"), "{out:?}");
}

#[test]
fn contact_model_overrides_change_the_push_and_replay_reapplies_them() {
    let t = TempDir::with_scenes("overrides");
    // A push that also turns the robot, so that torsional friction and the cone matter.
    let push = ["0.3,0.05,0.2,2"];
    assert_eq!(simulate(t.path(), PUSH_ONE, &push, "default.json", &[]).code, 0);
    let soft = ["--cone", "elliptic", "--condim", "6", "--torsional-friction", "0.05", "--rolling-friction", "0.01"];
    let out = simulate(t.path(), PUSH_ONE, &push, "elliptic.json", &soft);
    assert_eq!(out.code, 0, "{out:?}");
    let out = simulate(t.path(), PUSH_ONE, &push, "slippery.json", &["--object-friction", "box=0.05"]);
    assert_eq!(out.code, 0, "{out:?}");

    let default = last_box_pose(&read_json(&t.join("default.json")));
    let elliptic_plan = read_json(&t.join("elliptic.json"));
    let slippery_plan = read_json(&t.join("slippery.json"));
    for (name, plan) in [("elliptic", &elliptic_plan), ("slippery", &slippery_plan)] {
        let p = last_box_pose(plan);
        let d = (p[0] - default[0]).hypot(p[1] - default[1]);
        assert!(d > 1e-2, "{name}: the box ends at {p:?}, default at {default:?}: the contact model had no effect");
    }
    assert_eq!(
        elliptic_plan["physics_overrides"],
        serde_json::json!({"cone": "elliptic", "condim": 6, "torsional_friction": 0.05, "rolling_friction": 0.01})
    );
    assert_eq!(slippery_plan["physics_overrides"], serde_json::json!({"object_friction": {"box": 0.05}}));

    for name in ["elliptic.json", "slippery.json"] {
        let out = nudge(t.path(), &["replay", name, "--allow-unsolved", "--json"]);
        assert_eq!(out.code, 0, "{name}: {out:?}");
        let report: Value = serde_json::from_str(&out.stdout).unwrap();
        assert_eq!(num(&report["max_qpos_deviation"]), 0.0, "{name}: {report}");
    }
    // Without the recorded overrides the same actions do not reproduce: replay really uses them.
    let mut stripped = slippery_plan.clone();
    stripped["physics_overrides"] = serde_json::json!({});
    write_json(&t.join("stripped.json"), &stripped);
    assert_eq!(nudge(t.path(), &["replay", "stripped.json", "--allow-unsolved"]).code, 1);
}

#[test]
fn a_changed_timestep_is_recorded_and_replayed() {
    let t = TempDir::with_scenes("timestep");
    let out = simulate(t.path(), PUSH_ONE, &["0.3,0,0,1"], "plan.json", &["--timestep", "0.001"]);
    assert_eq!(out.code, 0, "{out:?}");
    let plan = read_json(&t.join("plan.json"));
    assert_eq!(num(&plan["timestep"]), 0.001);
    assert_eq!(plan["actions"][0]["push_steps"], 1000, "1 s at 0.001 s");
    assert_eq!(nudge(t.path(), &["replay", "plan.json", "--allow-unsolved"]).code, 0);
}

// ---------------------------------------------------------------------------------------------
// bad input: exit 2 and one line naming what is wrong

#[test]
fn a_missing_scene_file_is_bad_input_naming_it() {
    let t = TempDir::new("missing");
    assert_bad_input(&nudge(t.path(), &["inspect", "nosuch.xml"]), &["nosuch.xml"], "inspect");
    let out = simulate(t.path(), "nosuch.xml", &["0.3,0,0,1"], "plan.json", &[]);
    assert_bad_input(&out, &["nosuch.xml"], "simulate");
    assert!(!t.join("plan.json").exists(), "no plan for bad input");
}

#[test]
fn a_non_xml_scene_file_is_bad_input_naming_it() {
    let t = TempDir::new("nonxml");
    std::fs::write(t.join("notes.xml"), "this is not XML\n").unwrap();
    let out = nudge(t.path(), &["inspect", "notes.xml"]);
    assert_eq!(out.code, 2, "{out:?}");
    let first = out.stderr.lines().next().unwrap_or("");
    assert!(first.starts_with("nudge: error: notes.xml:") && first.contains("MuJoCo cannot compile"), "{out:?}");
    std::fs::write(t.join("empty.xml"), "").unwrap();
    let out = nudge(t.path(), &["inspect", "empty.xml"]);
    assert_bad_input(&out, &["empty.xml"], "empty file");
}

#[test]
fn compile_errors_are_reported_on_one_line() {
    let t = TempDir::new("oneline");
    std::fs::write(t.join("notes.xml"), "this is not XML\n").unwrap();
    assert_bad_input(&nudge(t.path(), &["inspect", "notes.xml"]), &["notes.xml", "XML"], "non-XML");
    let fixture = repo().join("tests/fixtures/compile_unknown_attribute.xml");
    assert_bad_input(&nudge(t.path(), &["inspect", fixture.to_str().unwrap()]), &["compile_unknown_attribute.xml", "bogus"], "unknown attribute");
}

#[test]
fn a_plan_that_is_not_json_is_bad_input_naming_it() {
    let t = TempDir::new("notjson");
    std::fs::write(t.join("plan.json"), "{ \"format\": \"nudge-plan/1\", ").unwrap();
    assert_bad_input(&nudge(t.path(), &["replay", "plan.json"]), &["plan.json"], "truncated JSON");
    std::fs::write(t.join("words.json"), "hello").unwrap();
    assert_bad_input(&nudge(t.path(), &["replay", "words.json"]), &["words.json"], "not JSON");
    assert_bad_input(&nudge(t.path(), &["replay", "nosuch.json"]), &["nosuch.json"], "missing plan");
    std::fs::write(t.join("partial.json"), "{\"format\": \"nudge-plan/1\", \"actions\": []}").unwrap();
    assert_bad_input(&nudge(t.path(), &["replay", "partial.json"]), &["partial.json"], "JSON missing plan fields");
}

#[test]
fn a_plan_of_another_format_is_bad_input_naming_it() {
    let t = TempDir::with_scenes("format");
    assert_eq!(simulate(t.path(), PUSH_ONE, &["0.3,0,0,1"], "plan.json", &[]).code, 0);
    let mut plan = read_json(&t.join("plan.json"));
    plan["format"] = Value::from("nudge-plan/2");
    write_json(&t.join("v2.json"), &plan);
    assert_bad_input(&nudge(t.path(), &["replay", "v2.json"]), &["v2.json", "nudge-plan/2"], "format");
}

#[test]
fn a_plan_whose_vectors_do_not_fit_the_scene_is_bad_input() {
    let t = TempDir::with_scenes("inconsistent");
    assert_eq!(simulate(t.path(), PUSH_ONE, &["0.3,0,0,1"], "plan.json", &[]).code, 0);
    let mut plan = read_json(&t.join("plan.json"));
    plan["start_qpos"].as_array_mut().unwrap().pop();
    write_json(&t.join("short.json"), &plan);
    assert_bad_input(&nudge(t.path(), &["replay", "short.json"]), &["short.json", "start_qpos"], "short start_qpos");
}

#[test]
fn a_plan_whose_scene_is_missing_is_bad_input_naming_the_scene() {
    let t = TempDir::with_scenes("plan-scene-missing");
    assert_eq!(simulate(t.path(), PUSH_ONE, &["0.3,0,0,1"], "plan.json", &[]).code, 0);
    std::fs::remove_file(t.join(PUSH_ONE)).unwrap();
    let out = nudge(t.path(), &["replay", "plan.json"]);
    assert_bad_input(&out, &["push_one.xml"], "missing scene");
}

#[test]
fn a_missing_scene_of_a_plan_is_not_reported_as_an_unreadable_plan() {
    let t = TempDir::with_scenes("plan-scene-wording");
    assert_eq!(simulate(t.path(), PUSH_ONE, &["0.3,0,0,1"], "plan.json", &[]).code, 0);
    std::fs::remove_file(t.join(PUSH_ONE)).unwrap();
    let out = nudge(t.path(), &["replay", "plan.json"]);
    assert_bad_input(&out, &["push_one.xml", "cannot read the scene"], "missing scene");
    assert!(!out.stderr.contains("cannot read the plan"), "the plan was read fine: {out:?}");
}

#[test]
fn a_plan_written_to_another_folder_replays_from_there() {
    let t = TempDir::with_scenes("plan-folder");
    std::fs::create_dir_all(t.join("plans")).unwrap();
    assert_eq!(simulate(t.path(), PUSH_ONE, &TO_GOAL, "plans/plan.json", &[]).code, 0);
    let out = nudge(&t.join("plans"), &["replay", "plan.json"]);
    assert_eq!(out.code, 0, "replay from the plan's folder: {out:?}");
    let out = nudge(&repo(), &["replay", t.join("plans/plan.json").to_str().unwrap()]);
    assert_eq!(out.code, 0, "replay from elsewhere: {out:?}");
}

#[test]
fn malformed_action_values_are_bad_input() {
    let t = TempDir::with_scenes("actions");
    let cases: &[(&str, &str)] = &[
        ("0.3,0,0", "4 comma-separated"),
        ("0.3,0,0,1,1", "4 comma-separated"),
        ("", "4 comma-separated"),
        ("0.3,x,0,1", "'x' is not a number"),
        ("0.3,0,0,nan", "not finite"),
        ("inf,0,0,1", "not finite"),
        ("0.9,0,0,1", "vx = 0.9 is outside"),
        ("-0.61,0,0,1", "vx = -0.61 is outside"),
        ("0,0.7,0,1", "vy = 0.7 is outside"),
        ("0,0,2,1", "vyaw = 2 is outside"),
        ("0.3,0,0,0", "duration"),
        ("0.3,0,0,-1", "duration"),
        ("0.3,0,0,61", "duration"),
    ];
    for (action, phrase) in cases {
        let out = simulate(t.path(), PUSH_ONE, &[action], "plan.json", &[]);
        assert_bad_input(&out, &["--action", phrase], &format!("--action {action:?}"));
        assert!(out.stderr.contains(&format!("'{action}'")), "the message quotes the action: {out:?}");
        assert!(!t.join("plan.json").exists(), "--action {action:?}: no plan for bad input");
    }
    // A bad action after good ones is still refused before anything runs.
    let out = simulate(t.path(), PUSH_ONE, &["0.3,0,0,1", "0.3,0,0"], "plan.json", &[]);
    assert_bad_input(&out, &["0.3,0,0"], "second action");
    assert!(!t.join("plan.json").exists());
}

#[test]
fn bad_physics_overrides_are_bad_input() {
    let t = TempDir::with_scenes("overrides-bad");
    let cases: &[(&[&str], &[&str])] = &[
        (&["--cone", "round"], &["--cone", "round"]),
        (&["--condim", "5"], &["--condim", "5"]),
        (&["--object-friction", "nosuch=0.3"], &["--object-friction", "nosuch"]),
        (&["--object-friction", "box"], &["--object-friction", "NAME=MU"]),
        (&["--object-friction", "box=-1"], &["--object-friction", "-1"]),
        (&["--object-friction", "box=slippery"], &["--object-friction", "slippery"]),
        (&["--impratio", "0.5"], &["--impratio", "0.5"]),
        (&["--timestep", "0"], &["--timestep"]),
        (&["--timestep", "0.1"], &["--timestep", "0.1"]),
        (&["--integrator", "leapfrog"], &["--integrator", "leapfrog"]),
        (&["--solref", "0.02"], &["--solref"]),
        (&["--solref", "0.02,-1"], &["--solref"]),
        (&["--solimp", "0.9,0.95,0.001,0.5,0.5"], &["--solimp"]),
        (&["--torsional-friction=-0.1"], &["--torsional-friction"]),
        (&["--noslip-iterations=-1"], &["--noslip-iterations"]),
        (&["--t-max", "0"], &["--t-max"]),
        (&["--rest-velocity=-1"], &["--rest-velocity"]),
    ];
    for (flags, needles) in cases {
        let out = simulate(t.path(), PUSH_ONE, &["0.3,0,0,1"], "plan.json", flags);
        assert_bad_input(&out, needles, &format!("simulate {flags:?}"));
        assert!(!t.join("plan.json").exists(), "{flags:?}: no plan for bad input");
    }
    for flags in [["--cone", "round"], ["--condim", "5"], ["--object-friction", "nosuch=0.3"]] {
        let mut args = vec!["inspect", PUSH_ONE];
        args.extend_from_slice(&flags);
        assert_bad_input(&nudge(t.path(), &args), &[flags[0]], &format!("inspect {flags:?}"));
    }
}

#[test]
fn a_plan_that_cannot_be_written_is_bad_input_naming_the_file() {
    let t = TempDir::with_scenes("unwritable");
    let out = simulate(t.path(), PUSH_ONE, &["0.3,0,0,1"], "no/such/folder/plan.json", &[]);
    // Checked before anything is simulated: the error is the only line.
    assert_bad_input(&out, &["no/such/folder/plan.json", "cannot write here", "does not exist"], "unwritable output");
}

#[test]
fn a_broken_scene_is_bad_input_for_simulate_too() {
    let t = TempDir::new("broken-simulate");
    let fixture = repo().join("tests/fixtures/no_workspace.xml");
    let out = simulate(t.path(), fixture.to_str().unwrap(), &["0.3,0,0,1"], "plan.json", &[]);
    assert_bad_input(&out, &["no_workspace.xml", "workspace"], "broken scene");
    assert!(!t.join("plan.json").exists());
}

#[test]
fn a_plan_with_bad_physics_overrides_is_bad_input() {
    let t = TempDir::with_scenes("plan-overrides");
    assert_eq!(simulate(t.path(), PUSH_ONE, &["0.3,0,0,1"], "plan.json", &[]).code, 0);
    let mut plan = read_json(&t.join("plan.json"));
    plan["physics_overrides"] = serde_json::json!({"bogus": 1});
    write_json(&t.join("unknown_key.json"), &plan);
    assert_bad_input(&nudge(t.path(), &["replay", "unknown_key.json"]), &["unknown_key.json", "bogus"], "unknown override key");
    plan["physics_overrides"] = serde_json::json!({"cone": "round"});
    write_json(&t.join("round.json"), &plan);
    assert_bad_input(&nudge(t.path(), &["replay", "round.json"]), &["round"], "bad override value");
}

#[test]
fn bad_physics_overrides_in_a_plan_name_the_plan() {
    let t = TempDir::with_scenes("plan-overrides-named");
    assert_eq!(simulate(t.path(), PUSH_ONE, &["0.3,0,0,1"], "plan.json", &[]).code, 0);
    let mut plan = read_json(&t.join("plan.json"));
    plan["physics_overrides"] = serde_json::json!({"cone": "round"});
    write_json(&t.join("round.json"), &plan);
    assert_bad_input(&nudge(t.path(), &["replay", "round.json"]), &["round.json", "physics_overrides", "round"], "bad override value");
    plan["physics_overrides"] = serde_json::json!({"object_friction": {"nosuch": 0.3}});
    write_json(&t.join("nosuch.json"), &plan);
    assert_bad_input(&nudge(t.path(), &["replay", "nosuch.json"]), &["nosuch.json", "nosuch"], "unknown object");
}
