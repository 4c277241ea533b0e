//! `nudge robot import`: URDF robots cross-checked against MuJoCo's own URDF loader, every
//! class of bad URDF refused with one line naming the element (tests/fixtures/urdf/), and the
//! shipped URDF robot (mjcf/robots/urdf/spatula.urdf) planning scenes/push_urdf.xml with a plan
//! that replays exactly in the official MuJoCo Python bindings. Needs `.venv` (scripts/setup.sh).

mod common;

use common::{repo, Out, TempDir};
use serde_json::Value;
use std::path::Path;
use std::process::Command;

fn nudge(dir: &Path, args: &[&str]) -> Out {
    Out::from_output(Command::new(env!("CARGO_BIN_EXE_nudge")).args(args).current_dir(dir).output().expect("nudge runs"), &args)
}

fn python() -> std::path::PathBuf {
    let p = repo().join(".venv/bin/python");
    assert!(p.exists(), "{} is missing: run scripts/setup.sh", p.display());
    p
}

/// Runs a Python script of the repository with the official `mujoco` bindings; its stdout.
fn run_python(dir: &Path, args: &[&str]) -> String {
    let o = Command::new(python()).args(args).current_dir(dir).output().expect("python runs");
    let stderr = String::from_utf8_lossy(&o.stderr);
    assert!(o.status.success(), "python {args:?} failed: {stderr}");
    String::from_utf8(o.stdout).expect("utf-8")
}

fn f(v: &Value) -> f64 {
    v.as_f64().unwrap_or_else(|| panic!("not a number: {v}"))
}

fn vec_of(v: &Value) -> Vec<f64> {
    v.as_array().unwrap_or_else(|| panic!("not an array: {v}")).iter().map(f).collect()
}

/// The comparison's tolerance: everything agrees to about 1e-16 in practice (the same doubles
/// composed in another order); mesh vertices are float32 in both models, and MuJoCo moves them
/// into the mesh's inertial frame in double before storing them, so they too agree far below
/// this.
const TOL: f64 = 1e-9;

fn close(what: &str, a: &[f64], b: &[f64]) {
    assert_eq!(a.len(), b.len(), "{what}: lengths differ: {a:?} vs {b:?}");
    let d = a.iter().zip(b).map(|(x, y)| (x - y).abs()).fold(0.0, f64::max);
    assert!(d <= TOL, "{what}: differs by {d:e}: {a:?} vs {b:?}");
}

/// Imports `urdf` with the CLI into `dir`, has MuJoCo read the URDF and the import
/// (tests/urdf_compare.py), and compares total mass, each link's mass and inertia, MuJoCo's
/// own fusion of the links with the import's body, and the collision geoms.
fn compare_with_mujoco(urdf: &Path, dir: &TempDir) -> String {
    let out = dir.join("robot.xml");
    let o = nudge(dir, &["robot", "import", urdf.to_str().unwrap(), "--out", out.to_str().unwrap()]);
    assert_eq!(o.code, 0, "{o:?}");
    let robot = nudge::robot::urdf::read(urdf, &[]).expect("the library reads it too");
    let json = run_python(dir, &[repo().join("tests/urdf_compare.py").to_str().unwrap(), urdf.to_str().unwrap(), &robot.base, out.to_str().unwrap(), dir.join("robot.actuators.xml").to_str().unwrap()]);
    let v: Value = serde_json::from_str(&json).expect("JSON from urdf_compare.py");
    let name = urdf.display();

    // Total mass, and MuJoCo's own merge against the import's one body.
    let (fused, imported) = (&v["fused"], &v["imported"]);
    assert_eq!(fused["bodies"], 2, "{name}: MuJoCo fused every link into the base: {fused}");
    close(&format!("{name}: total mass"), &[f(&imported["mass"]), f(&imported["subtree_mass"])], &[f(&fused["mass"]), f(&fused["mass"])]);
    close(&format!("{name}: centre of mass"), &vec_of(&imported["com"]), &vec_of(&fused["com"]));
    close(&format!("{name}: inertia about the centre of mass"), &vec_of(&imported["inertia"]), &vec_of(&fused["inertia"]));

    // Each link: MuJoCo's body for it (fusestatic off) against what the import carried over.
    let links = v["links"].as_object().unwrap();
    assert_eq!(links.len(), robot.links.len(), "{name}: one MuJoCo body per merged link: {:?}", links.keys());
    for l in &robot.links {
        let m = &links[&l.name];
        match &l.inertial {
            Some(i) => {
                close(&format!("{name}: link {} mass", l.name), &[i.mass], &[f(&m["mass"])]);
                close(&format!("{name}: link {} centre of mass", l.name), i.com.as_slice(), &vec_of(&m["com"]));
                // nalgebra is column-major; the matrix is symmetric, so the order is the same.
                close(&format!("{name}: link {} inertia", l.name), i.inertia.as_slice(), &vec_of(&m["inertia"]));
            }
            None => assert_eq!(f(&m["mass"]), 0.0, "{name}: link {} has no mass in MuJoCo either", l.name),
        }
    }

    // Collision geoms: types, sizes, poses (and mesh vertices) in the robot frame, one to one.
    let (ours, theirs) = (v["imported_geoms"].as_array().unwrap(), v["urdf_geoms"].as_array().unwrap());
    assert_eq!(ours.len(), theirs.len(), "{name}: geom counts");
    let mut used = vec![false; theirs.len()];
    for g in ours {
        let pos = vec_of(&g["pos"]);
        let k = (0..theirs.len())
            .find(|&k| !used[k] && theirs[k]["type"] == g["type"] && vec_of(&theirs[k]["pos"]).iter().zip(&pos).all(|(a, b)| (a - b).abs() <= TOL))
            .unwrap_or_else(|| panic!("{name}: no geom of MuJoCo's URDF model matches {g}"));
        used[k] = true;
        let t = &theirs[k];
        close(&format!("{name}: geom size"), &vec_of(&g["size"]), &vec_of(&t["size"]));
        close(&format!("{name}: geom orientation"), &vec_of(&g["mat"]), &vec_of(&t["mat"]));
        if let Some(vs) = g["vertices"].as_array() {
            let tv = t["vertices"].as_array().unwrap();
            assert_eq!(vs.len(), tv.len(), "{name}: mesh vertex counts");
            for p in vs {
                let p = vec_of(p);
                let d = tv.iter().map(|q| vec_of(q).iter().zip(&p).map(|(a, b)| (a - b).powi(2)).sum::<f64>().sqrt()).fold(f64::INFINITY, f64::min);
                assert!(d <= TOL, "{name}: mesh vertex {p:?} is {d:e} from MuJoCo's nearest");
            }
        }
    }
    std::fs::read_to_string(&out).unwrap()
}

/// The part of a generated file after its header comment (the header names the paths used).
fn body(xml: &str) -> &str {
    xml.split_once("-->").map_or(xml, |(_, b)| b)
}

#[test]
fn the_shipped_spatula_matches_mujocos_urdf_loader_and_its_committed_import() {
    let t = TempDir::new("urdf-spatula");
    let urdf = repo().join("mjcf/robots/urdf/spatula.urdf");
    let fresh = compare_with_mujoco(&urdf, &t);
    let committed = std::fs::read_to_string(repo().join("mjcf/robots/urdf/spatula.xml")).unwrap();
    assert_eq!(body(&fresh), body(&committed), "mjcf/robots/urdf/spatula.xml is not the import of spatula.urdf: run the README's import command");
    let fresh_act = std::fs::read_to_string(t.join("robot.actuators.xml")).unwrap();
    let committed_act = std::fs::read_to_string(repo().join("mjcf/robots/urdf/spatula.actuators.xml")).unwrap();
    assert_eq!(body(&fresh_act), body(&committed_act));
    assert!(committed.contains("sha256 ") && committed.contains(&nudge::plan::sha256_file(&urdf).unwrap()), "the header records the URDF's sha256");
    for default in ["velocity limits 0.6 0.6 1.4", "kv 40 40 0.3 (default)", "forcerange +-6 6 0.2 (default)", "friction 0.6 0.005 0.0001", "height 0.03 m (default"] {
        assert!(committed.contains(default), "the header records {default:?}");
    }
}

#[test]
fn rotated_chains_off_diagonal_inertias_every_shape_and_a_scaled_obj_match_mujoco() {
    let t = TempDir::new("urdf-tilted");
    let xml = compare_with_mujoco(&repo().join("tests/fixtures/urdf/tilted.urdf"), &t);
    assert!(xml.contains("joint 'float' (floating) from the world to the base"), "{xml}");
}

#[test]
fn bad_urdfs_exit_2_with_one_line_naming_the_file_and_the_element() {
    let t = TempDir::new("urdf-bad");
    let cases: [(&str, &str, &str); 16] = [
        ("revolute.urdf", "joint 'knuckle' (revolute)", "only fixed joints are merged"),
        ("world_revolute.urdf", "joint 'turntable' (continuous)", "must be fixed, floating or planar"),
        ("floating_inside.urdf", "joint 'loose_joint' (floating)", "only between the link 'world' and the base"),
        ("planar_wall.urdf", "joint 'wall_plane' (planar)", "floor plane"),
        ("missing_link.urdf", "joint 'mount' (fixed)", "child link 'ghost' is not a link"),
        ("loop.urdf", "joints 'a_b', 'b_a'", "form a cycle"),
        ("cycle.urdf", "joint 'c_b' (fixed)", "already has the parent joint 'a_b'"),
        ("two_trees.urdf", "link 'stray'", "no joint connects it"),
        ("package_missing.urdf", "link 'blade' collision 1 mesh", "package 'no_such_package' not found"),
        ("mesh_missing.urdf", "link 'blade' collision 1 mesh", "not_there.stl does not exist"),
        ("mesh_dae.urdf", "link 'blade' collision 1 mesh", "only STL and OBJ"),
        ("bad_inertia.urdf", "link 'base' inertial", "principal moments"),
        ("no_mass.urdf", "robot 'ghost'", "no link has an <inertial>"),
        ("zero_box.urdf", "link 'base' collision 1", "box size 0.1 0 0.04 must be positive"),
        ("malformed.urdf", "not a readable URDF", "expected 3 found 2"),
        ("does_not_exist.urdf", "cannot read the URDF", "No such file"),
    ];
    for (file, element, rule) in cases {
        let urdf = repo().join("tests/fixtures/urdf").join(file);
        let out = t.join(file.replace(".urdf", ".xml"));
        let o = nudge(&t, &["robot", "import", urdf.to_str().unwrap(), "--out", out.to_str().unwrap()]);
        assert_eq!(o.code, 2, "{file}: {o:?}");
        assert_eq!(o.stderr.lines().count(), 1, "{file}: one line: {o:?}");
        let line = o.stderr.trim_end();
        assert!(line.starts_with("nudge: error: "), "{file}: {o:?}");
        for needle in [urdf.to_str().unwrap(), element, rule] {
            assert!(line.contains(needle), "{file}: the message should name {needle:?}: {line}");
        }
        assert!(!out.exists() && !t.join(file.replace(".urdf", ".actuators.xml")).exists(), "{file}: nothing written");
    }
    // Bad flags are refused before the URDF is read.
    let urdf = repo().join("mjcf/robots/urdf/spatula.urdf");
    for (flags, needle) in [
        (&["--contact-bits", "3"][..], "--contact-bits 3"),
        (&["--velocity", "0.6,0,1"][..], "--velocity"),
        (&["--kv", "40,40"][..], "--kv '40,40'"),
        (&["--package", "nopath"][..], "--package 'nopath'"),
    ] {
        let mut args = vec!["robot", "import", urdf.to_str().unwrap(), "--out", "x.xml"];
        args.extend_from_slice(flags);
        let o = nudge(&t, &args);
        assert_eq!(o.code, 2, "{flags:?}: {o:?}");
        assert!(o.stderr.lines().count() == 1 && o.stderr.contains(needle), "{flags:?}: {o:?}");
    }
    let o = nudge(&t, &["robot", "import", urdf.to_str().unwrap(), "--out", urdf.to_str().unwrap()]);
    assert!(o.code == 2 && o.stderr.contains("refusing to overwrite an input"), "{o:?}");
}

#[test]
fn package_uris_resolve_through_the_flag_and_the_urdfs_own_package_and_planar_bases_are_taken() {
    let t = TempDir::new("urdf-package");
    let fixtures = repo().join("tests/fixtures/urdf");
    let urdf = fixtures.join("package_found.urdf");
    let out = t.join("p.xml");
    let flag = format!("nudge_test={}", fixtures.display());
    let o = nudge(&t, &["robot", "import", urdf.to_str().unwrap(), "--out", out.to_str().unwrap(), "--package", &flag]);
    assert_eq!(o.code, 0, "{o:?}");
    let xml = std::fs::read_to_string(&out).unwrap();
    assert_eq!(xml.matches("<mesh name=").count(), 2, "{xml}");
    assert!(xml.contains("package nudge_test="), "the header records the flag: {xml}");
    let o = nudge(&t, &["robot", "import", urdf.to_str().unwrap(), "--out", out.to_str().unwrap()]);
    assert!(o.code == 2 && o.stderr.contains("package 'nudge_test' not found"), "without the flag: {o:?}");

    let o = nudge(&t, &["robot", "import", fixtures.join("planar_floor.urdf").to_str().unwrap(), "--out", t.join("planar.xml").to_str().unwrap(), "--height", "0.05"]);
    assert_eq!(o.code, 0, "{o:?}");
    assert!(o.stdout.contains("joint 'floor_plane' (planar)") && o.stdout.contains("inside <worldbody>"), "{o:?}");
    let xml = std::fs::read_to_string(t.join("planar.xml")).unwrap();
    assert!(xml.contains(r#"<body name="robot" pos="0 0 0.05">"#) && !xml.contains("<asset>"), "{xml}");
}

#[test]
fn push_urdf_plans_with_simple_and_learned_guidance_and_replays_exactly_in_mujocos_python_bindings() {
    for (guidance, threads) in [("simple", "1"), ("learned", "2")] {
        push_urdf_plan_replays_in_the_bindings(guidance, threads);
    }
}

fn push_urdf_plan_replays_in_the_bindings(guidance: &str, threads: &str) {
    let t = TempDir::with_scenes(&format!("urdf-plan-{guidance}"));
    let o = nudge(&t, &["plan", "scenes/push_urdf.xml", "--guidance", guidance, "--threads", threads, "--seed", "1", "--quiet", "--out", "plan.json"]);
    assert_eq!(o.code, 0, "{guidance}: {o:?}");
    let plan: Value = serde_json::from_str(&std::fs::read_to_string(t.join("plan.json")).unwrap()).unwrap();
    assert_eq!(plan["guidance"], guidance);
    let script = r#"
import json, sys, os, mujoco, numpy as np
path = sys.argv[1]
plan = json.load(open(path))
assert plan["solved"] and plan["physics_overrides"] == {}, plan["physics_overrides"]
m = mujoco.MjModel.from_xml_path(os.path.join(os.path.dirname(os.path.abspath(path)), plan["scene"]))
d = mujoco.MjData(m)
mujoco.mj_resetData(m, d); d.qpos[:] = plan["start_qpos"]; d.qvel[:] = 0; mujoco.mj_forward(m, d)
worst = 0.0
for a in plan["actions"]:
    d.ctrl[:] = a["ctrl"]
    for _ in range(a["push_steps"]): mujoco.mj_step(m, d)
    d.ctrl[:] = 0
    for _ in range(a["settle_steps"]): mujoco.mj_step(m, d)
    worst = max(worst, float(np.abs(d.qpos - np.array(a["qpos"])).max()))
box = d.qpos[3:5]
print(json.dumps({"actions": len(plan["actions"]), "worst": worst, "box": box.tolist()}))
"#;
    std::fs::write(t.join("replay.py"), script).unwrap();
    let v: Value = serde_json::from_str(&run_python(&t, &["replay.py", "plan.json"])).unwrap();
    assert!(v["actions"].as_u64().unwrap() >= 1, "{v}");
    assert_eq!(f(&v["worst"]), 0.0, "the official bindings replay the plan exactly: {v}");
    let b = vec_of(&v["box"]);
    assert!((b[0] - 1.0).hypot(b[1]) <= 0.1, "the box ends in its goal disc: {v}");
    // nudge's own replay agrees.
    let r = nudge(&t, &["replay", "plan.json"]);
    assert_eq!(r.code, 0, "{r:?}");
}

#[test]
fn datagen_takes_the_imported_robot_from_its_subfolder_with_its_own_actuators() {
    let t = TempDir::new("urdf-datagen");
    let o = nudge(&repo(), &["datagen", "--robot", "mjcf/robots/urdf/spatula.xml", "--samples", "200", "--out", t.join("x.npz").to_str().unwrap()]);
    assert_eq!(o.code, 0, "{o:?}");
    assert!(o.stderr.contains("200 samples"), "{o:?}");
    let parts = nudge::datagen::WorldParts::for_robot(&repo().join("mjcf/robots/urdf/spatula.xml"), None).unwrap();
    assert_eq!(parts.table, repo().join("mjcf/table.xml").canonicalize().unwrap());
    assert_eq!(parts.actuators, repo().join("mjcf/robots/urdf/spatula.actuators.xml").canonicalize().unwrap());
    let gripper = nudge::datagen::WorldParts::for_robot(&repo().join("mjcf/robots/gripper.xml"), None).unwrap();
    assert_eq!(gripper.actuators, repo().join("mjcf/robot_actuators.xml").canonicalize().unwrap(), "the shared actuators for the hand-written robots");
}
