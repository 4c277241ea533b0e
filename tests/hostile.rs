//! Hostile input, one case per class of failure: an output that is an input, unbounded reads,
//! hangs from doctored step counts or timesteps, panics from oversized requests or fixed-batch
//! networks, MuJoCo's fatal errors, and messages that must name the key or file at fault. Each
//! case asserts exit code 2, a one-line message naming the culprit, no panic, input files
//! unchanged, and no file left behind in the working folder.

mod common;

use common::{repo, TempDir};
use sha2::{Digest, Sha256};
use std::path::{Path, PathBuf};
use std::process::Command;

fn sha(path: &Path) -> String {
    format!("{:x}", Sha256::digest(std::fs::read(path).unwrap()))
}

fn listing(dir: &Path) -> Vec<PathBuf> {
    let mut out: Vec<PathBuf> = std::fs::read_dir(dir).unwrap().map(|e| e.unwrap().path()).collect();
    out.sort();
    out
}

/// Runs `nudge ARGS` in `dir` and checks the bad-input contract; `inputs` must be unchanged.
fn refused(dir: &Path, args: &[&str], needles: &[&str], inputs: &[&Path]) {
    let before: Vec<String> = inputs.iter().map(|p| sha(p)).collect();
    let files = listing(dir);
    let started = std::time::Instant::now();
    let o = Command::new(env!("CARGO_BIN_EXE_nudge")).args(args).current_dir(dir).output().unwrap();
    let err = String::from_utf8_lossy(&o.stderr).to_string();
    assert_eq!(o.status.code(), Some(2), "{args:?}: {err}");
    assert!(!err.contains("panicked"), "{args:?}: {err}");
    let lines: Vec<&str> = err.lines().filter(|l| !l.trim().is_empty()).collect();
    assert_eq!(lines.len(), 1, "{args:?}: one line expected: {err}");
    assert!(lines[0].starts_with("nudge: error: "), "{args:?}: {err}");
    for n in needles {
        assert!(lines[0].contains(n), "{args:?}: expected {n:?} in: {err}");
    }
    for (p, h) in inputs.iter().zip(&before) {
        assert_eq!(&sha(p), h, "{args:?}: {} changed", p.display());
    }
    assert_eq!(listing(dir), files, "{args:?}: files left behind");
    assert!(!dir.join("MUJOCO_LOG.TXT").exists());
    // Refused up front: well under the time any planning or simulation would take.
    assert!(started.elapsed().as_secs() < 30, "{args:?}: took {:?}", started.elapsed());
}

#[test]
fn an_output_that_is_one_of_the_inputs_is_refused_before_any_work() {
    let dir = TempDir::with_scenes("hostile-out-is-input");
    let scene = dir.join("scenes/push_one.xml");
    let config = dir.join("c.toml");
    std::fs::write(&config, "iterations = 100\n").unwrap();
    refused(&dir, &["plan", "scenes/push_one.xml", "--out", "scenes/push_one.xml"], &["scenes/push_one.xml", "same file as the scene"], &[&scene]);
    // The same file by another name.
    refused(&dir, &["plan", "scenes/push_one.xml", "--out", "./scenes/../scenes/push_one.xml"], &["same file as the scene"], &[&scene]);
    refused(&dir, &["plan", "scenes/push_one.xml", "--config", "c.toml", "--out", "c.toml"], &["c.toml", "same file as the config"], &[&scene, &config]);
    refused(&dir, &["simulate", "scenes/push_one.xml", "--action", "0.1,0,0,0.5", "--out", "scenes/push_one.xml"], &["same file as the scene"], &[&scene]);
    let robot = dir.join("mjcf/robots/gripper.xml");
    refused(&dir, &["datagen", "--robot", "mjcf/robots/gripper.xml", "--samples", "10", "--out", "mjcf/robots/gripper.xml"], &["same file as the robot"], &[&robot]);
    refused(&dir, &["render", "scenes/push_one.xml", "--out", "scenes/push_one.xml"], &["same file as the scene"], &[&scene]);
}

#[test]
fn an_output_that_cannot_be_written_is_refused_before_the_search() {
    let dir = TempDir::with_scenes("hostile-out-folder");
    let scene = dir.join("scenes/push_one.xml");
    refused(&dir, &["plan", "scenes/push_one.xml", "--out", "missing/dir/p.json"], &["missing/dir/p.json", "does not exist"], &[&scene]);
    refused(&dir, &["simulate", "scenes/push_one.xml", "--action", "0.1,0,0,0.5", "--out", "scenes"], &["scenes", "is a directory"], &[&scene]);
}

#[test]
fn devices_and_directories_are_not_read_as_plans_configs_or_scenes() {
    let dir = TempDir::with_scenes("hostile-devices");
    refused(&dir, &["replay", "/dev/zero"], &["/dev/zero", "not a regular file"], &[]);
    refused(&dir, &["plan", "scenes/push_one.xml", "--config", "/dev/zero", "--out", "p.json"], &["/dev/zero", "not a regular file"], &[]);
    refused(&dir, &["plan", "/dev/zero", "--out", "p.json"], &["/dev/zero", "not a regular file"], &[]);
    refused(&dir, &["inspect", "scenes"], &["scenes", "not a regular file"], &[]);
}

#[test]
fn step_counts_and_timesteps_no_valid_action_can_have_are_refused() {
    let dir = TempDir::with_scenes("hostile-steps");
    let o = Command::new(env!("CARGO_BIN_EXE_nudge")).args(["simulate", "scenes/push_one.xml", "--action", "0.3,0,0,0.5", "--out", "p.json"]).current_dir(dir.path()).output().unwrap();
    assert_eq!(o.status.code(), Some(0), "{}", String::from_utf8_lossy(&o.stderr));
    let plan_path = dir.join("p.json");
    for field in ["push_steps", "settle_steps"] {
        let mut p: serde_json::Value = serde_json::from_str(&std::fs::read_to_string(&plan_path).unwrap()).unwrap();
        p["actions"][0][field] = serde_json::json!(4_294_967_295u64);
        let bad = dir.join(format!("{field}.json"));
        std::fs::write(&bad, serde_json::to_string(&p).unwrap()).unwrap();
        let name = format!("{field}.json");
        refused(&dir, &["replay", &name], &[&name, &format!("actions[0].{field}")], &[&bad]);
        refused(&dir, &["render", &name, "--out", "anim.gif"], &[&name, &format!("actions[0].{field}")], &[&bad]);
    }
    for t in ["1e-9", "1e-300"] {
        refused(&dir, &["plan", "scenes/push_one.xml", "--timestep", t, "--out", "q.json"], &["timestep", "too fine"], &[]);
    }
}

#[test]
fn oversized_requests_and_fixed_batch_networks_are_refused_not_panicked_on() {
    let dir = TempDir::with_scenes("hostile-sizes");
    for n in ["18446744073709551615", "100000000000"] {
        refused(&dir, &["datagen", "--robot", "mjcf/robots/gripper.xml", "--samples", n, "--out", "d.npz"], &["--samples", "at most"], &[]);
    }
    let models = repo().join("tests/fixtures/hostile/model_fixed_batch");
    refused(&dir, &["plan", "scenes/push_one.xml", "--models", models.to_str().unwrap(), "--out", "p.json"], &["generator.onnx", "is fixed at 2", "must be dynamic"], &[]);
    // A model.json naming an output the graph does not have (the fuzzer's find: it panicked).
    let renamed = dir.join("model_renamed");
    common::copy_dir(&repo().join("tests/fixtures/model_tiny"), &renamed);
    let json = std::fs::read_to_string(renamed.join("model.json")).unwrap().replace("\"action\"", "\"actin\"");
    assert!(json.contains("\"actin\""), "the fixture names the policy's output 'action'");
    std::fs::write(renamed.join("model.json"), json).unwrap();
    refused(&dir, &["plan", "scenes/push_one.xml", "--models", "model_renamed", "--out", "p.json"], &["policy.onnx", "no output named 'actin'"], &[]);
}

#[test]
fn a_mujoco_fatal_error_is_one_line_naming_the_scene_and_leaves_no_log() {
    let dir = TempDir::new("hostile-arena");
    let scene = repo().join("tests/fixtures/hostile/arena_too_small.xml");
    let s = scene.to_str().unwrap();
    refused(&dir, &["simulate", s, "--action", "0.4,0,0,1.0", "--out", "p.json"], &["arena_too_small.xml", "MuJoCo failed", "mj_stackAlloc"], &[&scene]);
}

#[test]
fn parameter_errors_name_the_key_and_where_it_was_given() {
    let dir = TempDir::with_scenes("hostile-params");
    std::fs::write(dir.join("c.toml"), "shortcut_attempts = -1\n").unwrap();
    let cases: &[(&[&str], &[&str])] = &[
        (&["--param", "iterations=1.5"], &["--param iterations", "1.5"]),
        (&["--param", "shortcut_attempts=-1"], &["--param shortcut_attempts"]),
        (&["--iterations", "0"], &["--iterations", "at least 1"]),
        (&["--config", "c.toml"], &["c.toml", "shortcut_attempts"]),
    ];
    for (extra, needles) in cases {
        let mut args = vec!["plan", "scenes/push_one.xml", "--out", "p.json"];
        args.extend_from_slice(extra);
        refused(&dir, &args, needles, &[]);
    }
}

#[test]
fn a_static_obstacle_the_robot_cannot_collide_with_is_warned_about() {
    let scene = repo().join("tests/fixtures/hostile/obstacle_robot_passes_through.xml");
    let o = Command::new(env!("CARGO_BIN_EXE_nudge")).arg("inspect").arg(&scene).output().unwrap();
    assert_eq!(o.status.code(), Some(0));
    let text = String::from_utf8_lossy(&o.stdout);
    let warnings: Vec<&str> = text.lines().filter(|l| l.starts_with("warning: ")).collect();
    assert_eq!(warnings.len(), 1, "{text}");
    assert!(warnings[0].contains("'ghost_wall'") && warnings[0].contains("robot cannot collide"), "{text}");
    // The shipped scenes mean what they say.
    for s in ["scenes/slalom.xml", "scenes/movable_wall.xml", "scenes/dual_slalom.xml"] {
        let o = Command::new(env!("CARGO_BIN_EXE_nudge")).arg("inspect").arg(repo().join(s)).output().unwrap();
        assert!(!String::from_utf8_lossy(&o.stdout).contains("warning:"), "{s}");
    }
}

#[test]
fn a_scene_with_more_bodies_than_nudge_takes_is_refused_before_mujoco_parses_it() {
    // MuJoCo's parser and compiler take minutes for 10,000 bodies; nudge counts first.
    let dir = TempDir::new("hostile-bodies");
    let bodies = |n: usize| (0..n).map(|i| format!("<body name=\"b{i}\" pos=\"{} {} 0.05\"><freejoint/><geom type=\"box\" size=\"0.03 0.03 0.03\"/></body>\n", (i % 100) as f64 * 0.1, (i / 100) as f64 * 0.1)).collect::<String>();
    let big = dir.join("big.xml");
    std::fs::write(&big, format!("<mujoco><worldbody><geom type=\"plane\" size=\"20 20 0.1\"/>\n<!-- <body name=\"commented\"/> -->\n{}</worldbody></mujoco>", bodies(10_000))).unwrap();
    refused(&dir, &["inspect", "big.xml"], &["big.xml", "10000 bodies", "at most 1000"], &[&big]);
    refused(&dir, &["plan", "big.xml", "--out", "p.json"], &["big.xml", "10000 bodies"], &[&big]);
    // The bodies of an included file count too.
    let part = dir.join("part.xml");
    std::fs::write(&part, format!("<mujoco>{}</mujoco>", bodies(1200))).unwrap();
    let host = dir.join("host.xml");
    std::fs::write(&host, "<mujoco><worldbody><geom type=\"plane\" size=\"20 20 0.1\"/><include file=\"part.xml\"/></worldbody></mujoco>").unwrap();
    refused(&dir, &["inspect", "host.xml"], &["host.xml", "1200 bodies"], &[&host, &part]);
}
