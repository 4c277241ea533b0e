//! Learned guidance through ONNX Runtime, with the tiny model in tests/fixtures/model_tiny
//! (trained by `train/train.py --quick` on `nudge datagen` data for the gripper).

mod common;

use common::TempDir;
use std::path::Path;
use std::process::Command;

fn bin() -> &'static str {
    env!("CARGO_BIN_EXE_nudge")
}

fn copy_model(to: &Path) {
    std::fs::create_dir_all(to).unwrap();
    for f in ["model.json", "generator.onnx", "policy.onnx", "forward_mu.onnx", "forward_sigma2.onnx"] {
        std::fs::copy(Path::new("tests/fixtures/model_tiny").join(f), to.join(f)).unwrap();
    }
}

fn plan_with(models: &Path, out: &Path, extra: &[&str]) -> std::process::Output {
    Command::new(bin())
        .args(["plan", "scenes/push_one.xml", "--quiet", "--iterations", "1500", "--time-limit", "0", "--models"])
        .arg(models)
        .arg("--out")
        .arg(out)
        .args(extra)
        .output()
        .unwrap()
}

#[test]
fn learned_guidance_solves_push_one_and_replays() {
    let dir = TempDir::new("learned-solve");
    for seed in ["1", "2"] {
        let out = dir.join(format!("p{seed}.json"));
        let o = plan_with(Path::new("tests/fixtures/model_tiny"), &out, &["--seed", seed]);
        assert_eq!(o.status.code(), Some(0), "{}", String::from_utf8_lossy(&o.stderr));
        let p: serde_json::Value = serde_json::from_str(&std::fs::read_to_string(&out).unwrap()).unwrap();
        assert_eq!(p["guidance"], "learned");
        let s = &p["stats"];
        assert!(s["guidance_time_s"].as_f64().unwrap() > 0.0);
        // Generator and policy are counted and timed apart; guidance time is their sum.
        let (gq, pq) = (s["generator_queries"].as_u64().unwrap(), s["policy_queries"].as_u64().unwrap());
        assert!(gq > 0 && pq > 0, "{s}");
        assert_eq!(s["generator_samples"].as_u64().unwrap(), gq * s["params"]["generator_tries"].as_u64().unwrap(), "{s}");
        let (gt, pt) = (s["generator_time_s"].as_f64().unwrap(), s["policy_time_s"].as_f64().unwrap());
        assert!(gt > 0.0 && pt > 0.0 && (s["guidance_time_s"].as_f64().unwrap() - (gt + pt)).abs() <= 1e-12, "{s}");
        let r = Command::new(bin()).arg("replay").arg(&out).output().unwrap();
        assert_eq!(r.status.code(), Some(0));
    }
}

#[test]
fn learned_plans_are_deterministic() {
    let dir = TempDir::new("learned-det");
    let (a, b) = (dir.join("a.json"), dir.join("b.json"));
    assert_eq!(plan_with(Path::new("tests/fixtures/model_tiny"), &a, &["--seed", "4"]).status.code(), Some(0));
    assert_eq!(plan_with(Path::new("tests/fixtures/model_tiny"), &b, &["--seed", "4"]).status.code(), Some(0));
    let read = |p: &Path| -> serde_json::Value { serde_json::from_str(&std::fs::read_to_string(p).unwrap()).unwrap() };
    assert_eq!(read(&a)["actions"], read(&b)["actions"]);
}

fn assert_refused(models: &Path, needle: &str) {
    // The plan goes beside, not into, the model folder (which may not exist).
    let out = models.with_extension("plan.json");
    let o = plan_with(models, &out, &[]);
    let err = String::from_utf8_lossy(&o.stderr);
    assert_eq!(o.status.code(), Some(2), "{err}");
    assert!(err.contains(needle), "expected '{needle}' in: {err}");
    assert!(!err.contains("panicked"), "{err}");
    assert_eq!(err.trim().lines().count(), 1, "{err}");
}

#[test]
fn a_missing_model_folder_is_bad_input() {
    assert_refused(&TempDir::new("learned-missing").join("nothing-here"), "no trained model here");
}

#[test]
fn a_model_for_another_robot_is_refused() {
    let d = TempDir::new("learned-robot");
    copy_model(&d);
    let path = d.join("model.json");
    let text = std::fs::read_to_string(&path).unwrap();
    let mut json: serde_json::Value = serde_json::from_str(&text).unwrap();
    json["data"]["meta"]["robot_signature"] = "0".repeat(64).into();
    json["robot"]["name"] = "disk".into();
    std::fs::write(&path, serde_json::to_string(&json).unwrap()).unwrap();
    assert_refused(&d, "trained for another robot ('disk'");
}

#[test]
fn wrong_tensor_shapes_are_refused() {
    let d = TempDir::new("learned-shape");
    copy_model(&d);
    let path = d.join("model.json");
    let mut json: serde_json::Value = serde_json::from_str(&std::fs::read_to_string(&path).unwrap()).unwrap();
    json["files"]["policy"]["inputs"][0]["shape"][1] = 12.into();
    std::fs::write(&path, serde_json::to_string(&json).unwrap()).unwrap();
    assert_refused(&d, "policy: expected inputs");
}

#[test]
fn an_unreadable_network_file_is_refused() {
    let d = TempDir::new("learned-corrupt");
    copy_model(&d);
    std::fs::write(d.join("policy.onnx"), b"not an onnx graph").unwrap();
    assert_refused(&d, "policy.onnx");
}

#[test]
fn a_broken_model_json_is_refused() {
    let d = TempDir::new("learned-json");
    copy_model(&d);
    std::fs::write(d.join("model.json"), b"{ not json").unwrap();
    assert_refused(&d, "model.json: not JSON");
}

#[test]
fn learned_guidance_is_the_default_when_models_hold_the_robots_model() {
    // models/gripper/ ships with the repository and matches the gripper of push_one.
    let dir = TempDir::new("learned-default");
    let out = dir.join("d.json");
    let o = Command::new(bin()).args(["plan", "scenes/push_one.xml", "--quiet", "--iterations", "1500", "--time-limit", "0", "--out"]).arg(&out).output().unwrap();
    assert_eq!(o.status.code(), Some(0), "{}", String::from_utf8_lossy(&o.stderr));
    let p: serde_json::Value = serde_json::from_str(&std::fs::read_to_string(&out).unwrap()).unwrap();
    assert_eq!(p["guidance"], "learned");
    // And an empty models folder falls back to simple.
    let empty = TempDir::new("learned-empty-models");
    let o = Command::new(bin()).env("NUDGE_MODELS", empty.path()).args(["plan", "scenes/push_one.xml", "--quiet", "--iterations", "1500", "--time-limit", "0", "--out"]).arg(&out).output().unwrap();
    assert_eq!(o.status.code(), Some(0));
    let p: serde_json::Value = serde_json::from_str(&std::fs::read_to_string(&out).unwrap()).unwrap();
    assert_eq!(p["guidance"], "simple");
}

fn bench_guidance(args: &[&str]) -> std::process::Output {
    Command::new(bin()).arg("bench-guidance").args(args).output().unwrap()
}

#[test]
fn bench_guidance_refuses_a_bad_models_folder_and_another_robot_in_one_line() {
    let missing = TempDir::new("learned-bench-missing").join("nothing-here");
    let cases = [
        (vec!["--robot", "mjcf/robots/gripper.xml", "--models", missing.to_str().unwrap()], "no trained model here"),
        (vec!["--robot", "mjcf/robots/disk.xml", "--models", "tests/fixtures/model_tiny"], "trained for another robot"),
        (vec!["--robot", "mjcf/robots/no_such_robot.xml"], "cannot read the robot"),
        (vec!["--robot", "mjcf/robots/gripper.xml", "--queries", "0"], "--queries"),
    ];
    for (args, needle) in cases {
        let o = bench_guidance(&args);
        let err = String::from_utf8_lossy(&o.stderr);
        assert_eq!(o.status.code(), Some(2), "{args:?}: {err}");
        assert!(err.starts_with("nudge: error: ") && err.contains(needle), "{args:?}: expected '{needle}' in: {err}");
        assert_eq!(err.trim().lines().count(), 1, "{err}");
        assert!(o.stdout.is_empty(), "{args:?}");
    }
}

#[test]
fn bench_guidance_reports_every_batch_size_as_json() {
    let o = bench_guidance(&["--robot", "mjcf/robots/gripper.xml", "--models", "tests/fixtures/model_tiny", "--queries", "5", "--json"]);
    assert_eq!(o.status.code(), Some(0), "{}", String::from_utf8_lossy(&o.stderr));
    let rows: serde_json::Value = serde_json::from_slice(&o.stdout).unwrap();
    let rows = rows.as_array().unwrap();
    // learned and simple: generator at 1, 5 (generator_tries), 64, 256, then the policy.
    assert_eq!(rows.len(), 10, "{rows:?}");
    let keys: Vec<(String, String, u64)> = rows.iter().map(|r| (r["guidance"].as_str().unwrap().into(), r["query"].as_str().unwrap().into(), r["batch"].as_u64().unwrap())).collect();
    assert_eq!(keys[..5], [("learned".into(), "generator".into(), 1), ("learned".into(), "generator".into(), 5), ("learned".into(), "generator".into(), 64), ("learned".into(), "generator".into(), 256), ("learned".into(), "policy".into(), 1)]);
    for r in rows {
        assert_eq!(r["calls"], 5);
        assert!(r["median_us_per_call"].as_f64().unwrap() > 0.0 && r["mean_us_per_sample"].as_f64().unwrap() > 0.0, "{r}");
    }
}

#[test]
fn every_shipped_model_matches_the_codes_input_layout_and_its_robot() {
    // models/<robot>/model.json must describe the graphs the code feeds (input names and
    // widths, output widths) and be trained for the robot of the scenes that use it: loading
    // checks both, and a query runs each network once at the planner's batch sizes.
    for (robot, scene) in [("gripper", "scenes/slalom.xml"), ("disk", "scenes/slalom_disk.xml"), ("claw", "scenes/paper/slalom.xml"), ("spatula", "scenes/push_urdf.xml")] {
        let loaded = nudge::open_scene(Path::new(scene), &Default::default()).unwrap();
        let root = Path::new(env!("CARGO_MANIFEST_DIR")).join("models");
        let dir = nudge::guidance::onnx::find_for_robot(&root, &loaded.scene).unwrap_or_else(|| panic!("no shipped model for the robot of {scene}"));
        assert_eq!(dir.file_name().unwrap(), robot, "{scene}");
        let (mut generator, mut policy) = nudge::guidance::onnx::load(&dir, &loaded.scene).unwrap_or_else(|e| panic!("models/{robot}: {e}"));
        // The shipped guidance selects states and refines actions with the forward models.
        generator.set_selection(Some(nudge::guidance::onnx::Selection::DEFAULT)).unwrap_or_else(|e| panic!("models/{robot}: {e}"));
        policy.set_refinement(true).unwrap_or_else(|e| panic!("models/{robot}: {e}"));
        let (object, at) = (&loaded.scene.objects[0], loaded.scene.start_objects[0]);
        let query = nudge::guidance::ObjectQuery { object: at, desired: nudge::geometry::Pose2::new(at.x + 0.3, at.y, 0.0), properties: &object.properties };
        let mut rng = <rand_chacha::ChaCha8Rng as rand::SeedableRng>::seed_from_u64(1);
        use nudge::guidance::{Generator, Policy};
        let samples = generator.sample_many(&query, 5, &mut rng);
        assert_eq!(samples.len(), 5);
        assert!(samples.iter().all(|s| s.is_finite()), "models/{robot}: {samples:?}");
        let limits = nudge::guidance::ActionLimits { velocity: loaded.scene.robot.velocity_limits, duration: [0.05, 0.6] };
        let c = policy.action(&samples[0], &query, &limits);
        assert!(c.ctrl.iter().all(|v| v.is_finite()) && c.duration.is_finite(), "models/{robot}: {c:?}");
    }
}

/// The quick evaluation table committed beside BENCHMARKS.md (`scripts/bench_report.sh`
/// writes both from the shipped models) must be what the shipped models give now, and the
/// generated section of BENCHMARKS.md must name the shipped files: a model retrained without
/// regenerating the report fails here.
#[test]
fn the_committed_evaluation_figures_are_those_of_the_shipped_models() {
    let repo = Path::new(env!("CARGO_MANIFEST_DIR"));
    let benchmarks = std::fs::read_to_string(repo.join("BENCHMARKS.md")).unwrap();
    for (robot, file) in [("gripper", "gripper"), ("disk", "disk"), ("claw", "claw"), ("spatula", "urdf/spatula")] {
        let model: serde_json::Value = serde_json::from_str(&std::fs::read_to_string(repo.join(format!("models/{robot}/model.json"))).unwrap()).unwrap();
        let files = model["files"].as_object().unwrap();
        let mut names: Vec<&String> = files.keys().collect();
        names.sort();
        let line = format!("Models: {}.", names.iter().map(|k| format!("`{k}` {}", &files[k.as_str()]["sha256"].as_str().unwrap()[..16])).collect::<Vec<_>>().join(", "));
        assert!(benchmarks.contains(&line), "BENCHMARKS.md does not name the shipped models/{robot} ({line}): run scripts/bench_report.sh");
        let out = Command::new(bin()).args(["eval-guidance", "--robot", &format!("mjcf/robots/{file}.xml"), "--attempts", "6", "--seed", "1", "--json"]).current_dir(repo).output().unwrap();
        assert!(out.status.success(), "{}", String::from_utf8_lossy(&out.stderr));
        let now: Vec<serde_json::Value> = serde_json::from_slice(&out.stdout).unwrap();
        let committed: Vec<serde_json::Value> = serde_json::from_str(&std::fs::read_to_string(repo.join(format!("results/eval_quick_{robot}.json"))).unwrap()).unwrap();
        assert_eq!(now.len(), committed.len(), "{robot}: rows");
        for (a, b) in now.iter().zip(&committed) {
            assert_eq!((&a["class"], &a["guidance"]), (&b["class"], &b["guidance"]), "{robot}");
            // Exact on this machine; the slack allows for ONNX Runtime's float paths on other CPUs.
            let gain = (a["mean_gain"].as_f64().unwrap() - b["mean_gain"].as_f64().unwrap()).abs();
            let closer = (a["closer"].as_i64().unwrap() - b["closer"].as_i64().unwrap()).abs();
            assert!(gain < 0.01 && closer <= 1, "{robot} {} {}: now {a}, committed {b} (run scripts/bench_report.sh)", a["class"], a["guidance"]);
        }
    }
}

/// `selection_prior`: the hand-made state competes among the cGAN's proposals. With it, the
/// learned pair catches up with the simple one on the plain box and the cylinder, where the
/// cGAN's own states leave it behind (BENCHMARKS.md §3.5; shipped gripper model, 20 attempts,
/// selection at temperature 0); and eval-guidance takes only the selection parameters.
#[test]
fn the_hand_made_state_competing_in_the_selection_closes_the_gap_on_plain_objects() {
    let repo = Path::new(env!("CARGO_MANIFEST_DIR"));
    let gains = |extra: &[&str]| -> std::collections::BTreeMap<(String, String), f64> {
        let out = Command::new(bin()).args(["eval-guidance", "--robot", "mjcf/robots/gripper.xml", "--attempts", "20", "--seed", "1", "--json", "--param", "selection_temperature=0"]).args(extra).current_dir(repo).output().unwrap();
        assert!(out.status.success(), "{}", String::from_utf8_lossy(&out.stderr));
        let rows: Vec<serde_json::Value> = serde_json::from_slice(&out.stdout).unwrap();
        rows.iter().map(|r| ((r["class"].as_str().unwrap().to_string(), r["guidance"].as_str().unwrap().to_string()), r["mean_gain"].as_f64().unwrap())).collect()
    };
    let (without, with) = (gains(&[]), gains(&["--param", "selection_prior=true"]));
    for class in ["box", "cylinder"] {
        let g = |m: &std::collections::BTreeMap<(String, String), f64>, guidance: &str| m[&(class.to_string(), guidance.to_string())];
        assert!(g(&without, "learned") < g(&without, "simple"), "{class}: without the prior learned is behind: {without:?}");
        assert!(g(&with, "learned") >= g(&with, "simple"), "{class}: with the prior learned catches up: {with:?}");
        assert_eq!(g(&with, "simple"), g(&without, "simple"), "{class}: the simple pair does not change");
    }
    for (param, needle) in [("goal_bias=1", "only the learned generator's selection parameters"), ("selection_prior=maybe", "selection_prior")] {
        let out = Command::new(bin()).args(["eval-guidance", "--robot", "mjcf/robots/gripper.xml", "--param", param]).current_dir(repo).output().unwrap();
        let err = String::from_utf8_lossy(&out.stderr);
        assert!(out.status.code() == Some(2) && err.lines().count() == 1 && err.contains(needle), "--param {param}: {out:?}");
    }
}

/// An object outside the shipped model's training range is named in a note, and the plan still
/// runs (the simple pair serves it); objects inside get no note.
#[test]
fn plan_notes_objects_outside_the_models_training_range() {
    let t = TempDir::new("domain-note");
    let run = |scene: &str| {
        let out = Command::new(bin()).args(["plan", scene, "--iterations", "2", "--time-limit", "0", "--out"]).arg(t.join("p.json")).current_dir(env!("CARGO_MANIFEST_DIR")).output().unwrap();
        assert!(out.status.code().is_some_and(|c| c <= 1), "{scene}: {out:?}");
        String::from_utf8_lossy(&out.stderr).to_string()
    };
    let wall = run("scenes/movable_wall.xml");
    let notes: Vec<&str> = wall.lines().filter(|l| l.contains("outside the learned model's training range")).collect();
    assert_eq!(notes.len(), 1, "{wall}");
    assert!(notes[0].starts_with("nudge: note: scenes/movable_wall.xml: object 'movable_wall'") && notes[0].contains("half_y 0.230 m (trained 0.030-0.080)"), "{wall}");
    assert!(!run("scenes/slalom.xml").contains("training range"));
}
