//! The second engine: the same push in MuJoCo and rapier within the documented tolerance,
//! rapier's restores bit exact, rapier plans replaying exactly in rapier, `nudge crosscheck`,
//! and the one-line refusals (unknown engine, a plan's engine, what rapier cannot load).

mod common;

use common::{assert_bad_input, repo, Out, TempDir};
use nudge::physics::{open_engine, Action, EngineKind, PhysicsOverrides, PropagationSettings};
use serde_json::Value;
use std::path::Path;
use std::process::Command;

fn nudge(dir: &Path, args: &[&str]) -> Out {
    Out::from_output(Command::new(env!("CARGO_BIN_EXE_nudge")).args(args).current_dir(dir).output().expect("run nudge"), &args)
}

fn read_json(path: &Path) -> Value {
    serde_json::from_str(&std::fs::read_to_string(path).unwrap()).unwrap()
}

/// The box of push_one after a transit to it and then `push` (vx, vy, vyaw, seconds), in an
/// engine: (x, y, yaw).
fn box_after(engine: EngineKind, push: [f64; 4]) -> [f64; 3] {
    object_after("scenes/push_one.xml", 0, engine, [0.3, 0.0, 0.0, 1.0], push)
}

/// The rest states after each of `actions` (vx, vy, vyaw, seconds), run in turn from a scene's
/// start in an engine, with the start state first.
fn rest_states(scene: &str, engine: EngineKind, actions: &[[f64; 4]]) -> Vec<nudge::physics::RestState> {
    let loaded = nudge::open_scene(&repo().join(scene), &PhysicsOverrides::default()).unwrap();
    let scene = loaded.scene.clone();
    let mut sim = open_engine(engine, &loaded, &PhysicsOverrides::default(), PropagationSettings::default()).unwrap();
    let mut states = vec![sim.start_state(&scene, &scene.start_qpos)];
    for a in actions {
        let next = sim.propagate(states.last().unwrap(), &Action::from_duration([a[0], a[1], a[2]], a[3], scene.timestep)).outcome.unwrap();
        states.push(next);
    }
    states
}

/// How far apart two poses (x, y, yaw) are: (position m, yaw rad).
fn pose_gap(m: [f64; 3], r: [f64; 3]) -> (f64, f64) {
    ((m[0] - r[0]).hypot(m[1] - r[1]), nudge::geometry::wrap_angle(m[2] - r[2]).abs())
}

/// Object `object` of a scene after the actions `approach` and `push` (vx, vy, vyaw, seconds)
/// from the start, in an engine: (x, y, yaw).
fn object_after(scene: &str, object: usize, engine: EngineKind, approach: [f64; 4], push: [f64; 4]) -> [f64; 3] {
    let b = rest_states(scene, engine, &[approach, push])[2].objects[object];
    [b.x, b.y, b.yaw]
}

/// Mesh geoms (inline vertices) load in rapier as their convex hulls, as MuJoCo collides with
/// them: the claw (a mesh robot) pushing the C-shaped letter of the paper's ABC (mesh pieces)
/// 7.7 cm ends within 1.5 cm and 0.03 rad in the two engines, the tolerance of the box above
/// (measured: 1.8 mm and 0.007 rad).
#[test]
fn mesh_robot_and_mesh_object_push_alike_in_both_engines() {
    let (approach, push) = ([0.3, 0.0, 0.0, 5.0 / 3.0], [0.0, 0.3, 0.0, 1.5]);
    let (m, r) = (object_after("scenes/paper/abc.xml", 0, EngineKind::Mujoco, approach, push), object_after("scenes/paper/abc.xml", 0, EngineKind::Rapier, approach, push));
    assert!((m[1] - 0.45).abs() > 0.05, "the push must move the letter ({m:?})");
    let (position, yaw) = pose_gap(m, r);
    assert!(position < 0.015 && yaw < 0.03, "MuJoCo {m:?}, rapier {r:?}: {position:.4} m, {yaw:.4} rad");
}

/// The robot's pose after an action in an engine, from the start of push_one, with each of
/// `actions` (vx, vy, vyaw, seconds) run in turn: (x, y, yaw) after each.
fn robot_after(engine: EngineKind, actions: &[[f64; 4]]) -> Vec<[f64; 3]> {
    let states = rest_states("scenes/push_one.xml", engine, actions);
    let start = states[0].objects[0];
    states[1..]
        .iter()
        .map(|state| {
            let moved = state.objects[0].position_distance(&start);
            assert!(moved < 1e-4, "{engine:?} {actions:?}: the robot must not touch the box (it moved {moved:.2e} m)");
            [state.robot.x, state.robot.y, state.robot.yaw]
        })
        .collect()
}

/// docs/engines.md "How close the engines are": away from contact the two robots follow the same
/// path. Both turn about the body origin (rapier's drive measures and pushes there); a pure turn
/// ends within 0.02 mm and 0.2 mrad, a transit sideways leaves rapier's robot turned by about
/// 1 mrad (MuJoCo's 0.03: its implicit integration answers the off-centre mass at once).
#[test]
fn away_from_contact_both_engines_move_the_robot_alike() {
    let cases: [&[[f64; 4]]; 4] = [
        &[[0.0, 0.0, 0.8, 1.0]],
        &[[0.0, 0.0, -1.4, 0.5]],
        &[[0.0, -0.2, 0.0, 0.5], [0.5, 0.0, 0.0, 0.3]],
        &[[0.0, -0.2, 0.0, 0.5], [0.1, 0.1, 0.6, 1.0]],
    ];
    for actions in cases {
        let (m, r) = (robot_after(EngineKind::Mujoco, actions), robot_after(EngineKind::Rapier, actions));
        for (m, r) in m.iter().zip(&r) {
            let (position, yaw) = pose_gap(*m, *r);
            println!("{actions:?}: {position:.2e} m, {yaw:.2e} rad");
            assert!(position < 1e-4 && yaw < 2e-3, "{actions:?}: MuJoCo {m:?}, rapier {r:?}: {position:.2e} m, {yaw:.2e} rad");
        }
    }
}

/// README "Engines": pushes without turning end within 1.5 cm and 0.03 rad of each other in the
/// two engines (measured: 1.0 mm and 0.6 mm in position, 0.000 and 0.017 rad); a push that
/// turns the robot differs more (2.2 cm, 0.16 rad): contact, since away from it the robots
/// move alike (the test above).
#[test]
fn a_box_pushed_by_the_same_action_ends_within_the_documented_tolerance_in_both_engines() {
    for push in [[0.3, 0.0, 0.0, 1.5], [0.2, 0.05, 0.0, 0.5], [0.4, -0.1, 0.0, 0.5]] {
        let (m, r) = (box_after(EngineKind::Mujoco, push), box_after(EngineKind::Rapier, push));
        let moved = ((m[0] - 0.4).powi(2) + m[1].powi(2)).sqrt();
        assert!(moved > 0.04, "{push:?}: the push must move the box ({m:?})");
        let (position, yaw) = pose_gap(m, r);
        assert!(position < 0.015 && yaw < 0.03, "{push:?}: MuJoCo {m:?}, rapier {r:?}: {position:.4} m, {yaw:.4} rad");
    }
}

#[test]
fn rapier_restores_are_bit_exact_and_leave_nothing_behind() {
    let loaded = nudge::open_scene(&repo().join("scenes/push_one.xml"), &PhysicsOverrides::default()).unwrap();
    let scene = loaded.scene.clone();
    let mut sim = open_engine(EngineKind::Rapier, &loaded, &PhysicsOverrides::default(), PropagationSettings::default()).unwrap();
    let start = sim.start_state(&scene, &scene.start_qpos);
    let push = Action::from_duration([0.35, 0.05, 0.3], 1.6, scene.timestep);
    let first = sim.propagate(&start, &push);
    // Something else in between: the next propagation from `start` must not see it.
    let _ = sim.propagate(&start, &Action::from_duration([-0.2, 0.3, -1.0], 0.8, scene.timestep));
    let again = sim.propagate(&start, &push);
    let mut fresh = open_engine(EngineKind::Rapier, &loaded, &PhysicsOverrides::default(), PropagationSettings::default()).unwrap();
    let fresh_start = fresh.start_state(&scene, &scene.start_qpos);
    let third = fresh.propagate(&fresh_start, &push);
    assert_eq!(start, fresh_start);
    let (a, b, c) = (first.outcome.unwrap(), again.outcome.unwrap(), third.outcome.unwrap());
    assert_eq!((first.settle_steps, &a), (again.settle_steps, &b));
    assert_eq!((first.settle_steps, &a), (third.settle_steps, &c));
    assert!(a.objects.iter().zip(&start.objects).any(|(p, q)| p.position_distance(q) > 0.01), "the push moves an object");
}

#[test]
fn a_rapier_plan_names_its_engine_and_replays_exactly_in_rapier_only() {
    let t = TempDir::with_scenes("rapier-plan");
    let out = nudge(&t, &["plan", "scenes/push_one.xml", "--engine", "rapier", "--seed", "2", "--threads", "1", "--out", "p.json", "-q"]);
    assert_eq!(out.code, 0, "{out:?}");
    let plan = read_json(&t.join("p.json"));
    assert_eq!(plan["engine"], "rapier");
    assert_eq!(plan["engine_version"], nudge::physics::RAPIER_VERSION);
    assert!(!plan["actions"].as_array().unwrap().is_empty());
    let replay = nudge(&t, &["replay", "p.json", "--json"]);
    assert_eq!(replay.code, 0, "{replay:?}");
    let report: Value = serde_json::from_str(&replay.stdout).unwrap();
    assert_eq!(report["max_qpos_deviation"].as_f64(), Some(0.0), "{report}");
    assert_eq!(report["solved"], true);
    // Also on two threads: the same plan as one thread with iteration streams.
    let two = nudge(&t, &["plan", "scenes/push_one.xml", "--engine", "rapier", "--seed", "2", "--threads", "2", "--out", "p2.json", "-q"]);
    assert_eq!(two.code, 0, "{two:?}");
    assert_eq!(nudge(&t, &["replay", "p2.json"]).code, 0);
    // Replaying it as a MuJoCo plan is refused, not silently diverging.
    assert_bad_input(&nudge(&t, &["replay", "p.json", "--engine", "mujoco"]), &["p.json", "'rapier'", "'mujoco'"], "replay --engine mujoco of a rapier plan");
    // Its picture and animation re-simulate it in rapier.
    assert_eq!(nudge(&t, &["render", "p.json", "--out", "p.gif", "--width", "320", "--frame-every", "100"]).code, 0);
}

#[test]
fn crosscheck_reports_per_action_divergence_and_whether_the_plan_still_solves() {
    let t = TempDir::with_scenes("crosscheck");
    let sim = nudge(&t, &["simulate", "scenes/push_one.xml", "--action", "0.3,0,0,1.0", "--action", "0.3,0,0,1.2", "--out", "m.json"]);
    assert!(sim.code == 0 || sim.code == 1, "{sim:?}");
    let same = nudge(&t, &["crosscheck", "m.json", "--against", "mujoco", "--json"]);
    assert_eq!(same.code, 0, "{same:?}");
    let r: Value = serde_json::from_str(&same.stdout).unwrap();
    for a in r["actions"].as_array().unwrap() {
        assert_eq!(a["valid"], true);
        assert_eq!(a["objects"][0]["position_m"].as_f64(), Some(0.0), "the same engine and physics reproduce the plan: {a}");
    }
    let other = nudge(&t, &["crosscheck", "m.json", "--against", "rapier", "--json", "--threshold", "0.0001"]);
    assert_eq!(other.code, 0, "{other:?}");
    let r: Value = serde_json::from_str(&other.stdout).unwrap();
    assert_eq!(r["plan_engine"], "mujoco");
    assert_eq!(r["against"], "rapier");
    assert_eq!(r["actions"].as_array().unwrap().len(), 2);
    let pushed = r["actions"][1]["objects"][0]["position_m"].as_f64().unwrap();
    assert!(pushed > 0.0001 && pushed < 0.015, "the push diverges, a little: {pushed}");
    assert_eq!(r["first_target_divergence"].as_u64(), Some(1));
    assert!(r["actions"][1]["rest_time_other_s"].as_f64().is_some());
    let elliptic = nudge(&t, &["crosscheck", "m.json", "--against", "mujoco", "--cone", "elliptic"]);
    assert_eq!(elliptic.code, 0, "{elliptic:?}");
    assert!(elliptic.stdout.contains("--cone elliptic") && elliptic.stdout.contains("every target in its goal"), "{elliptic:?}");
}

#[test]
fn bad_engine_input_exits_2_with_one_line() {
    let t = TempDir::with_scenes("engine-errors");
    assert_bad_input(&nudge(&t, &["plan", "scenes/push_one.xml", "--engine", "bullet", "--out", "p.json"]), &["--engine bullet", "unknown engine", "mujoco or rapier"], "unknown engine");
    assert_bad_input(&nudge(&t, &["crosscheck", "x.json", "--against", "ode"]), &["--against ode", "unknown engine"], "unknown --against");
    // A geom the bridge cannot build (a mesh read from a file): named, not dropped.
    let scene = std::fs::read_to_string(t.join("scenes/push_one.xml")).unwrap();
    let scene = scene
        .replace("<worldbody>", "<asset><mesh name=\"rock\" file=\"../mjcf/robots/urdf/meshes/spatula_blade.stl\"/></asset>\n  <worldbody>")
        .replace("<include file=\"../mjcf/robots/gripper.xml\"/>", "<include file=\"../mjcf/robots/gripper.xml\"/>\n    <geom name=\"rock\" class=\"wall\" type=\"mesh\" mesh=\"rock\" pos=\"0.8 0.4 0.03\"/>");
    std::fs::write(t.join("scenes/file_mesh.xml"), scene).unwrap();
    assert_eq!(nudge(&t, &["inspect", "scenes/file_mesh.xml"]).code, 0, "MuJoCo loads the scene");
    assert_bad_input(&nudge(&t, &["simulate", "scenes/file_mesh.xml", "--engine", "rapier", "--action", "0.1,0,0,0.1", "--out", "s.json"]), &["file_mesh.xml", "rapier cannot load 'rock'", "spatula_blade.stl", "inline vertex= data only"], "a mesh file in rapier");
    assert!(!t.join("s.json").exists());
    assert_bad_input(&nudge(&t, &["plan", "scenes/push_one.xml", "--engine", "rapier", "--cone", "elliptic", "--out", "p.json"]), &["--cone elliptic", "rapier has no counterpart"], "MuJoCo override in rapier");
}

#[test]
fn bench_records_name_a_non_default_engine_and_resume_keeps_engines_apart() {
    let t = TempDir::with_scenes("engine-bench");
    let run = |engine: &str, resume: bool| {
        let mut args = vec!["bench", "run", "--scenes", "scenes/push_one.xml", "--configs", "slice-rrt:simple", "--trials", "1", "--iterations", "200", "--records", "r.jsonl", "--threads", "1", "-q", "--engine", engine];
        if resume {
            args.push("--resume");
        }
        nudge(&t, &args)
    };
    let out = run("rapier", false);
    assert_eq!(out.code, 0, "{out:?}");
    let text = std::fs::read_to_string(t.join("r.jsonl")).unwrap();
    let record: Value = serde_json::from_str(text.lines().next().unwrap()).unwrap();
    assert_eq!(record["physics"], "--engine rapier", "{record}");
    let mixed = run("mujoco", true);
    assert_eq!(mixed.code, 2, "a MuJoCo run may not resume a rapier study: {mixed:?}");
    assert!(mixed.stderr.contains("--engine rapier"), "{mixed:?}");
}

#[test]
fn crosscheck_pushes_reports_each_object_class_as_a_table_and_as_json() {
    let t = TempDir::with_scenes("crosscheck-pushes");
    let args = ["crosscheck", "pushes", "--robot", "mjcf/robots/gripper.xml", "--samples", "60", "--seed", "3", "--json"];
    let one = nudge(&t, &[&args[..], &["--threads", "1"]].concat());
    assert_eq!(one.code, 0, "{one:?}");
    let r: Value = serde_json::from_str(&one.stdout).unwrap();
    assert_eq!((r["reference"].as_str(), r["against"].as_str(), r["requested_samples"].as_u64()), (Some("mujoco"), Some("rapier"), Some(60)), "{r}");
    let classes = r["classes"].as_array().unwrap();
    let names: Vec<&str> = classes.iter().map(|c| c["class"].as_str().unwrap()).collect();
    assert_eq!(names, ["box", "cylinder", "all"]);
    // Seed 3 draws a box for the first 50 pushes and a cylinder for the last 10 (datagen's tasks).
    assert_eq!((classes[0]["samples"].as_u64(), classes[1]["samples"].as_u64(), classes[2]["samples"].as_u64()), (Some(50), Some(10), Some(60)), "{r}");
    for c in classes {
        let agree = c["validity_agreement"].as_f64().unwrap();
        assert!((0.0..=1.0).contains(&agree), "{c}");
        assert!(c["moved"].as_u64().unwrap() > 0, "some pushes reach the object: {c}");
        for key in ["position_m", "yaw_rad", "moved_position_m", "rest_time_abs_diff_s"] {
            let (m, p) = (c[key]["median"].as_f64().unwrap(), c[key]["p90"].as_f64().unwrap());
            assert!(0.0 <= m && m <= p, "{key}: {c}");
        }
        assert!(c["moved_position_m"]["p90"].as_f64().unwrap() > 0.0, "the engines differ on pushes that move the object: {c}");
    }
    // The same report on two threads, and none of the pushes differs in the same engine and physics.
    let two = nudge(&t, &[&args[..], &["--threads", "2"]].concat());
    assert_eq!(two.stdout, one.stdout);
    let same = nudge(&t, &["crosscheck", "pushes", "--robot", "mjcf/robots/gripper.xml", "--samples", "60", "--seed", "3", "--against", "mujoco", "--json"]);
    let r: Value = serde_json::from_str(&same.stdout).unwrap();
    for c in r["classes"].as_array().unwrap() {
        assert_eq!(c["validity_agreement"].as_f64(), Some(1.0), "{c}");
        assert_eq!((c["position_m"]["p90"].as_f64(), c["rest_time_abs_diff_s"]["p90"].as_f64()), (Some(0.0), Some(0.0)), "{c}");
    }
    // Another contact model differs, and says which.
    let elliptic = nudge(&t, &["crosscheck", "pushes", "--robot", "mjcf/robots/gripper.xml", "--samples", "50", "--seed", "3", "--against", "mujoco", "--cone", "elliptic"]);
    assert_eq!(elliptic.code, 0, "{elliptic:?}");
    let lines: Vec<&str> = elliptic.stdout.lines().collect();
    assert!(lines[0].contains("MuJoCo against mujoco (--cone elliptic)"), "{elliptic:?}");
    assert!(lines.iter().any(|l| l.starts_with("class ") && l.contains("agree") && l.contains("position m")), "{elliptic:?}");
    for class in ["box ", "cylinder ", "all "] {
        assert!(lines.iter().any(|l| l.starts_with(class)), "a row for {class}: {elliptic:?}");
    }
    let cylinder = lines.iter().find(|l| l.starts_with("cylinder ")).unwrap();
    assert!(cylinder.contains(" - "), "50 pushes of seed 3 are all of a box: {elliptic:?}");
}

#[test]
fn crosscheck_pushes_refuses_bad_input_with_one_line() {
    let t = TempDir::with_scenes("crosscheck-pushes-errors");
    let pushes = |extra: &[&str]| nudge(&t, &[&["crosscheck", "pushes", "--samples", "5"][..], extra].concat());
    assert_bad_input(&pushes(&["--robot", "mjcf/robots/nosuch.xml"]), &["mjcf/robots/nosuch.xml", "cannot read the robot"], "unknown robot file");
    assert_bad_input(&nudge(&t, &["crosscheck", "pushes", "--robot", "mjcf/robots/gripper.xml", "--samples", "0"]), &["--samples", "at least 1"], "no samples");
    assert_bad_input(&pushes(&["--robot", "mjcf/robots/gripper.xml", "--against", "ode"]), &["--against ode", "unknown engine"], "unknown engine");
    assert_bad_input(&pushes(&["--robot", "mjcf/robots/gripper.xml", "--cone", "elliptic"]), &["--cone elliptic", "rapier has no counterpart"], "MuJoCo flag with rapier");
    assert_bad_input(&pushes(&["--robot", "mjcf/robots/gripper.xml", "--against", "mujoco", "--object-friction", "box=0.3"]), &["--object-friction", "'box'"], "an object the world does not have");
}

#[test]
fn crosscheck_draws_both_engines_rest_poses_over_each_other() {
    let t = TempDir::with_scenes("crosscheck-picture");
    let sim = nudge(&t, &["simulate", "scenes/push_one.xml", "--action", "0.3,0,0,1.0", "--action", "0.3,0,0,1.2", "--out", "m.json"]);
    assert!(sim.code == 0 || sim.code == 1, "{sim:?}");
    let out = nudge(&t, &["crosscheck", "m.json", "--against", "rapier", "--picture", "x.svg"]);
    assert_eq!(out.code, 0, "{out:?}");
    let svg = std::fs::read_to_string(t.join("x.svg")).unwrap();
    assert!(svg.starts_with("<svg") || svg.starts_with("<?xml"), "{}", &svg[..100.min(svg.len())]);
    for label in ["Rest poses: mujoco (the plan)", "Rest poses: rapier", "Robot path: rapier", "Object paths: rapier"] {
        assert!(svg.contains(label), "the legend names {label:?}");
    }
    // The other run's poses are drawn where that run put them: its last box pose is not the plan's.
    let r: Value = serde_json::from_str(&nudge(&t, &["crosscheck", "m.json", "--against", "rapier", "--json", "--picture", "x.png"]).stdout).unwrap();
    let last = &r["actions"][1]["objects"][0];
    assert_ne!(last["plan_pose"], last["other_pose"], "{last}");
    let png = std::fs::read(t.join("x.png")).unwrap();
    assert_eq!(&png[1..4], b"PNG");
    assert_bad_input(&nudge(&t, &["crosscheck", "m.json", "--against", "rapier", "--picture", "x.gif"]), &["--picture x.gif", ".svg or .png"], "an animated cross-check");
    assert_bad_input(&nudge(&t, &["crosscheck", "m.json", "--against", "rapier", "--picture", "x.txt"]), &["x.txt"], "an unknown picture format");
}

#[test]
fn bench_physics_measures_both_engines_in_one_run() {
    let out = nudge(&repo(), &["bench-physics", "scenes/push_one.xml", "--engine", "mujoco,rapier", "--actions", "6", "--rounds", "1", "--json"]);
    assert_eq!(out.code, 0, "{out:?}");
    let lines: Vec<Value> = out.stdout.lines().map(|l| serde_json::from_str(l).unwrap()).collect();
    assert_eq!(lines.len(), 2, "{out:?}");
    assert_eq!((lines[0]["engine"].as_str(), lines[1]["engine"].as_str()), (Some("mujoco"), Some("rapier")));
    assert!(lines[0].get("propagate_rate_vs_first").is_none());
    let ratio = lines[1]["propagate_rate_vs_first"].as_f64().unwrap();
    let want = lines[1]["propagate_steps_per_s"].as_f64().unwrap() / lines[0]["propagate_steps_per_s"].as_f64().unwrap();
    assert!((ratio - want).abs() < 1e-9 * want, "{ratio} vs {want}");
    assert_eq!(lines[0]["actions"], lines[1]["actions"]);
    assert_bad_input(&nudge(&repo(), &["bench-physics", "scenes/push_one.xml", "--engine", "mujoco,mujoco"]), &["--engine mujoco,mujoco", "twice"], "an engine named twice");
    assert_bad_input(&nudge(&repo(), &["bench-physics", "scenes/push_one.xml", "--engine", "mujoco,ode"]), &["--engine ode", "unknown engine"], "an unknown engine");
}

/// scripts/bench_crosscheck.sh in its small mode: one seed of push_one with a small step budget
/// of its own (`SCENE:STEPS`, over the default given first), which every record carries.
#[test]
fn the_crosscheck_study_runs_in_small_mode_and_writes_its_records_and_table() {
    let t = TempDir::new("crosscheck-study");
    let run = || {
        let o = Command::new("bash")
            .arg(repo().join("scripts/bench_crosscheck.sh"))
            .args(["1", "999", "scenes/push_one.xml:20000"])
            .env("NUDGE_BIN", env!("CARGO_BIN_EXE_nudge"))
            .env("NUDGE_CROSSCHECK_OUT", t.path())
            .output()
            .expect("run the script");
        Out::from_output(o, &"scripts/bench_crosscheck.sh")
    };
    let out = run();
    assert_eq!(out.code, 0, "{out:?}");
    let records: Vec<Value> = std::fs::read_to_string(t.join("records.jsonl")).unwrap().lines().map(|l| serde_json::from_str(l).unwrap()).collect();
    let variants: Vec<(&str, &str)> = records.iter().map(|r| (r["plan_engine"].as_str().unwrap(), r["variant"].as_str().unwrap())).collect();
    assert_eq!(
        variants,
        [("mujoco", "rapier"), ("mujoco", "elliptic"), ("mujoco", "condim4"), ("mujoco", "condim6"), ("mujoco", "friction+20"), ("mujoco", "friction-20"), ("rapier", "mujoco")]
    );
    assert!(records.iter().all(|r| r["step_limit"] == 20000), "the scene's own budget: {records:?}");
    let up = records.iter().find(|r| r["variant"] == "friction+20").unwrap();
    assert_eq!(up["physics"], "--object-friction box=0.48", "push_one's box has friction 0.4: {up}");
    let table = std::fs::read_to_string(t.join("transfer.md")).unwrap();
    assert!(table.contains("Plans made in mujoco") && table.contains("Plans made in rapier") && table.contains("| push_one |"), "{table}");
    assert_eq!(out.stdout, table, "the table is printed too");
    if records[0]["plan_solved"] == true {
        assert!(std::fs::read_to_string(t.join("push_one.mujoco.1.rapier.svg")).unwrap().contains("Rest poses: rapier"), "the scene's picture");
    }
    // A second run keeps what the first made and writes the same records.
    let before = std::fs::read_to_string(t.join("records.jsonl")).unwrap();
    assert_eq!(run().code, 0);
    assert_eq!(std::fs::read_to_string(t.join("records.jsonl")).unwrap(), before);
    assert_bad_input(&nudge(&repo(), &["bench", "transfer", t.join("transfer.md").to_str().unwrap()]), &["transfer.md", "not a transfer record"], "a file that is not records");
    let bad = Command::new("bash").arg(repo().join("scripts/bench_crosscheck.sh")).args(["1", "999", "scenes/push_one.xml:lots"]).env("NUDGE_BIN", env!("CARGO_BIN_EXE_nudge")).env("NUDGE_CROSSCHECK_OUT", t.path()).output().expect("run the script");
    let bad = Out::from_output(bad, &"scripts/bench_crosscheck.sh");
    assert_eq!(bad.code, 2, "a budget that is not a number: {bad:?}");
    assert!(bad.stderr.trim().lines().count() == 1 && bad.stderr.contains("push_one.xml:lots") && bad.stderr.contains("whole number of steps"), "{bad:?}");
    let twice = Command::new("bash").arg(repo().join("scripts/bench_crosscheck.sh")).args(["1", "999", "scenes/slalom.xml", "scenes/paper/slalom.xml"]).env("NUDGE_BIN", env!("CARGO_BIN_EXE_nudge")).env("NUDGE_CROSSCHECK_OUT", t.path()).output().expect("run the script");
    let twice = Out::from_output(twice, &"scripts/bench_crosscheck.sh");
    assert!(twice.code == 2 && twice.stderr.trim().lines().count() == 1 && twice.stderr.contains("same name 'slalom'"), "two scenes of one name: {twice:?}");
}
