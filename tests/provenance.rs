//! Where a plan comes from: every file the scene includes, with sha256 (a replay refuses a
//! plan whose includes changed, naming the file), the learned models by folder and hash, and
//! the guidance the search really queried. Plans without the new fields still replay.

mod common;

use common::{assert_bad_input, repo, Out, TempDir};
use serde_json::Value;
use sha2::{Digest, Sha256};
use std::path::Path;
use std::process::Command;

fn nudge(dir: &Path, args: &[&str]) -> Out {
    Out::from_output(Command::new(env!("CARGO_BIN_EXE_nudge")).args(args).current_dir(dir).output().expect("run nudge"), &args)
}

fn read_json(path: &Path) -> Value {
    serde_json::from_str(&std::fs::read_to_string(path).unwrap_or_else(|e| panic!("{}: {e}", path.display()))).expect("JSON")
}

fn sha256(path: &Path) -> String {
    Sha256::digest(std::fs::read(path).unwrap()).iter().map(|b| format!("{b:02x}")).collect()
}

#[test]
fn plans_record_every_included_file_with_its_sha256() {
    let t = TempDir::with_scenes("prov-includes");
    assert_eq!(nudge(&t, &["simulate", "scenes/slalom.xml", "--action", "0.3,0,0,0.5", "--out", "s.json"]).code, 0);
    let plan = read_json(&t.join("s.json"));
    let includes = plan["scene_includes"].as_array().expect("scene_includes");
    let files: Vec<&str> = includes.iter().map(|i| i["file"].as_str().unwrap()).collect();
    assert_eq!(files, ["../mjcf/table.xml", "../mjcf/robots/gripper.xml", "../mjcf/robot_actuators.xml"], "slalom.xml's includes, as written there");
    for inc in includes {
        let path = t.join("scenes").join(inc["file"].as_str().unwrap());
        assert_eq!(inc["sha256"].as_str().unwrap(), sha256(&path), "{}", path.display());
    }
    assert_eq!(plan["guidance"], "none", "hand-given actions ask no guidance");
    assert!(plan.get("models").is_none());
}

#[test]
fn replay_refuses_a_plan_whose_included_file_changed_and_names_it() {
    let t = TempDir::with_scenes("prov-changed");
    assert_eq!(nudge(&t, &["simulate", "scenes/push_one.xml", "--action", "0.3,0,0,1", "--out", "s.json"]).code, 0);
    assert_eq!(nudge(&t, &["replay", "s.json", "--allow-unsolved"]).code, 0);
    let table = t.join("mjcf/table.xml");
    let original = std::fs::read(&table).unwrap();
    // Any change counts, even one MuJoCo ignores (a comment): the bytes are what is checked.
    let text = String::from_utf8(original.clone()).unwrap();
    let changed = text.replacen("<mujocoinclude>", "<mujocoinclude><!-- edited -->", 1);
    assert_ne!(changed, text);
    std::fs::write(&table, changed).unwrap();
    for args in [&["replay", "s.json", "--allow-unsolved"][..], &["render", "s.json", "--out", "s.png"][..], &["shortcut", "s.json", "--out", "short.json"][..]] {
        let out = nudge(&t, args);
        assert_bad_input(&out, &["s.json", "mjcf/table.xml", "changed since the plan was made"], &format!("{args:?}"));
        assert!(!out.stderr.contains("scenes/../"), "the file is named as a user writes it: {out:?}");
    }
    assert!(!t.join("s.png").exists());
    std::fs::remove_file(&table).unwrap();
    assert_bad_input(&nudge(&t, &["replay", "s.json"]), &["s.json", "mjcf/table.xml", "cannot read"], "include removed");
    std::fs::write(&table, original).unwrap();
    assert_eq!(nudge(&t, &["replay", "s.json", "--allow-unsolved"]).code, 0, "restored: replays again");
}

#[test]
fn plans_without_the_new_fields_still_replay() {
    let t = TempDir::with_scenes("prov-old");
    assert_eq!(nudge(&t, &["simulate", "scenes/push_one.xml", "--action", "0.3,0,0,1", "--out", "s.json"]).code, 0);
    let mut plan = read_json(&t.join("s.json"));
    let obj = plan.as_object_mut().unwrap();
    obj.remove("scene_includes");
    obj.remove("models");
    // And a field of a newer writer (the engine that made it) is read past.
    obj.insert("engine".into(), Value::String("mujoco".into()));
    std::fs::write(t.join("old.json"), serde_json::to_string_pretty(&plan).unwrap()).unwrap();
    let out = nudge(&t, &["replay", "old.json", "--allow-unsolved"]);
    assert_eq!(out.code, 0, "{out:?}");
    assert!(out.stdout.contains("largest deviation 0.000e0"), "{out:?}");
}

#[test]
fn an_rrt_plan_does_not_claim_learned_guidance() {
    let t = TempDir::with_scenes("prov-rrt");
    // models/ holds the gripper's networks, so learned is the default for slice-rrt; rrt's search
    // asks no guidance and its shortcutting asks the simple pair.
    let out = nudge(&t, &["plan", "scenes/push_one.xml", "--algorithm", "rrt", "--threads", "1", "--iterations", "30", "--out", "r.json"]);
    assert!(out.code <= 1, "{out:?}");
    assert!(out.stderr.contains("rrt with simple guidance") || out.stderr.contains("rrt with none guidance"), "{out:?}");
    let plan = read_json(&t.join("r.json"));
    assert_ne!(plan["guidance"], "learned", "{}", plan["guidance"]);
    assert!(plan.get("models").is_none(), "no learned network was asked: {}", plan["models"]);
    let asked = plan["stats"]["generator_queries"].as_u64().unwrap() + plan["stats"]["policy_queries"].as_u64().unwrap();
    assert_eq!(plan["guidance"] == "none", asked == 0, "`none` exactly when nothing was asked: {}", plan["stats"]);
}

#[test]
fn a_learned_plan_records_its_model_folder_and_the_networks_sha256() {
    let t = TempDir::with_scenes("prov-models");
    let out = nudge(&t, &["plan", "scenes/push_one.xml", "--threads", "1", "--iterations", "20", "--out", "l.json"]);
    assert!(out.code <= 1, "{out:?}");
    let plan = read_json(&t.join("l.json"));
    assert_eq!(plan["guidance"], "learned");
    let models = &plan["models"];
    let folder = t.path().join(models["folder"].as_str().expect("models.folder"));
    assert_eq!(std::fs::canonicalize(&folder).unwrap(), std::fs::canonicalize(repo().join("models/gripper")).unwrap(), "relative to the plan's folder");
    let files: Vec<&str> = models["files"].as_array().unwrap().iter().map(|f| f["file"].as_str().unwrap()).collect();
    for want in ["model.json", "generator.onnx", "policy.onnx"] {
        assert!(files.contains(&want), "{want} in {files:?}");
    }
    for f in models["files"].as_array().unwrap() {
        assert_eq!(f["sha256"].as_str().unwrap(), sha256(&folder.join(f["file"].as_str().unwrap())));
    }
    // Simple guidance records no models.
    let out = nudge(&t, &["plan", "scenes/push_one.xml", "--guidance", "simple", "--threads", "1", "--iterations", "20", "--out", "s.json"]);
    assert!(out.code <= 1, "{out:?}");
    let plan = read_json(&t.join("s.json"));
    assert_eq!(plan["guidance"], "simple");
    assert!(plan.get("models").is_none());
}
