//! One broken fixture per scene-convention rule (tests/fixtures/*.xml), each loaded through the
//! library (`nudge::scene::load`) and through `nudge inspect`: the error names the file, the
//! element and the rule, and the command exits 2 without panicking.

use nudge::scene::{self, SceneError};
use std::path::{Path, PathBuf};
use std::process::Command;

fn fixture(name: &str) -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("tests/fixtures").join(name)
}

/// Loads a fixture that must be refused, with the library API.
fn load_err(name: &str) -> SceneError {
    match scene::load(&fixture(name)) {
        Ok(_) => panic!("{name}: a broken scene loaded"),
        Err(e) => e,
    }
}

/// The library error is a convention error naming the file, the element and the rule.
fn assert_convention(name: &str, element: &str, rule: &str) {
    let e = load_err(name);
    let text = e.to_string();
    match &e {
        SceneError::Convention { path, element: el, rule: r } => {
            assert_eq!(path, &fixture(name), "{name}: the error names the file");
            assert_eq!(el, element, "{name}: the element ({text})");
            assert!(r.contains(rule), "{name}: the rule should say {rule:?}: {text}");
        }
        other => panic!("{name}: expected a convention error, got {other:?}"),
    }
    assert!(text.contains(&fixture(name).display().to_string()) && text.contains(element) && text.contains(rule), "{text}");
    assert_inspect_refuses(name, &[element, rule]);
}

/// `nudge inspect FIXTURE` exits 2 with an error line naming the file and every needle.
/// Runs in a temporary folder, so whatever MuJoCo leaves in the working folder stays there.
fn assert_inspect_refuses(name: &str, needles: &[&str]) -> String {
    let dir = tempfile::tempdir().unwrap();
    let path = fixture(name);
    let out = Command::new(env!("CARGO_BIN_EXE_nudge")).args(["inspect", path.to_str().unwrap()]).current_dir(dir.path()).output().unwrap();
    let stderr = String::from_utf8_lossy(&out.stderr).into_owned();
    assert!(!stderr.contains("panicked"), "{name}: inspect panicked: {stderr}");
    assert_eq!(out.status.code(), Some(2), "{name}: inspect should exit 2 (bad input): {stderr}");
    let line = stderr
        .lines()
        .find(|l| l.starts_with("nudge: error: "))
        .unwrap_or_else(|| panic!("{name}: no error line on stderr: {stderr}"));
    assert!(line.contains(&path.display().to_string()), "{name}: the message names the file: {stderr}");
    for n in needles {
        assert!(line.contains(n), "{name}: the message should mention {n:?}: {stderr}");
    }
    stderr
}

/// MuJoCo's default warning handler writes MUJOCO_LOG.TXT into the working folder; the library
/// tests run in the package root, so remove one they created (see the NaN tests).
fn without_mujoco_log<T>(f: impl FnOnce() -> T) -> T {
    struct Cleanup(Option<PathBuf>);
    impl Drop for Cleanup {
        fn drop(&mut self) {
            if let Some(log) = &self.0 {
                let _ = std::fs::remove_file(log);
            }
        }
    }
    // Serialised, so that one test's check cannot fall between another's write and removal.
    static LOCK: std::sync::Mutex<()> = std::sync::Mutex::new(());
    let _lock = LOCK.lock().unwrap_or_else(|e| e.into_inner());
    let log = Path::new(env!("CARGO_MANIFEST_DIR")).join("MUJOCO_LOG.TXT");
    let _cleanup = Cleanup(if log.exists() { None } else { Some(log) });
    f()
}

#[test]
fn the_base_fixture_is_valid_so_each_broken_one_breaks_only_its_rule() {
    let loaded = scene::load(&fixture("valid_base.xml")).expect("valid_base.xml loads");
    let s = &loaded.scene;
    assert_eq!(s.objects.len(), 1);
    assert_eq!(s.objects[0].name, "box");
    assert!(s.objects[0].is_target());
    assert!(s.obstacles.is_empty());
    assert_eq!(s.start_source, "qpos0");
    let out = Command::new(env!("CARGO_BIN_EXE_nudge")).args(["inspect", fixture("valid_base.xml").to_str().unwrap()]).output().unwrap();
    assert_eq!(out.status.code(), Some(0), "{}", String::from_utf8_lossy(&out.stderr));
}

// --- robot ---

#[test]
fn a_scene_without_a_robot_body_is_refused() {
    assert_convention("no_robot.xml", "worldbody", "no body named 'robot'");
}

#[test]
fn a_robot_below_another_body_is_refused() {
    assert_convention("robot_not_child_of_worldbody.xml", "body 'robot'", "direct child of worldbody");
}

#[test]
fn a_robot_rotated_by_quat_is_refused() {
    assert_convention("robot_rotated_quat.xml", "body 'robot'", "no rotation of its own");
}

#[test]
fn a_robot_rotated_by_euler_is_refused() {
    assert_convention("robot_rotated_euler.xml", "body 'robot'", "no rotation of its own");
}

#[test]
fn a_robot_missing_a_joint_is_refused() {
    assert_convention("robot_joint_missing.xml", "body 'robot'", "exactly the joints robot_x, robot_y, robot_yaw in this order (found: robot_x, robot_y)");
}

#[test]
fn robot_joints_in_the_wrong_order_are_refused() {
    assert_convention("robot_joints_wrong_order.xml", "body 'robot'", "(found: robot_y, robot_x, robot_yaw)");
}

#[test]
fn a_robot_joint_with_the_wrong_axis_is_refused() {
    assert_convention("robot_joint_wrong_axis.xml", "joint 'robot_x'", "slide joint with axis 1 0 0");
}

#[test]
fn a_robot_joint_of_the_wrong_type_is_refused() {
    assert_convention("robot_joint_wrong_type.xml", "joint 'robot_yaw'", "hinge joint with axis 0 0 1");
}

#[test]
fn a_missing_robot_actuator_is_refused() {
    assert_convention("actuator_missing.xml", "actuator", "no actuator named 'robot_vyaw'");
}

#[test]
fn a_robot_actuator_that_is_not_a_velocity_actuator_is_refused() {
    assert_convention("actuator_not_velocity.xml", "actuator 'robot_vx'", "must be a velocity actuator");
}

#[test]
fn a_robot_actuator_without_ctrlrange_is_refused() {
    assert_convention("actuator_without_ctrlrange.xml", "actuator 'robot_vx'", "needs a ctrlrange");
}

#[test]
fn an_extra_actuator_is_refused() {
    assert_convention("actuator_extra.xml", "actuator", "must be exactly robot_vx, robot_vy, robot_vyaw");
}

#[test]
fn a_robot_geom_colliding_with_the_floor_is_refused() {
    assert_convention("robot_collides_with_floor.xml", "geom 'robot_disk'", "must not collide with the floor geom 'floor'");
}

// --- floor, objects, goals, workspace ---

#[test]
fn a_scene_without_a_plane_is_refused() {
    assert_convention("no_plane.xml", "worldbody", "no plane geom");
}

#[test]
fn an_object_with_slide_xy_and_hinge_z_only_is_refused() {
    assert_convention("object_planar_without_z.xml", "body 'box'", "slide x/y + hinge z alone gets no normal force");
}

#[test]
fn an_object_without_a_name_is_refused() {
    let e = load_err("object_without_name.xml");
    match &e {
        SceneError::Convention { element, rule, .. } => {
            assert!(element.starts_with("body #"), "the element is the body's index: {e}");
            assert!(rule.contains("needs a name"), "{e}");
        }
        other => panic!("expected a convention error, got {other:?}"),
    }
    assert_inspect_refuses("object_without_name.xml", &["body #", "needs a name"]);
}

#[test]
fn a_goal_naming_no_object_is_refused() {
    assert_convention("goal_for_unknown_object.xml", "site 'goal_crate'", "names no movable object 'crate'");
}

#[test]
fn a_capsule_goal_is_refused() {
    assert_convention("goal_capsule.xml", "site 'goal_box'", "must be a sphere, cylinder");
}

#[test]
fn a_scene_without_a_workspace_is_refused() {
    assert_convention("no_workspace.xml", "worldbody", "no box site named 'workspace'");
}

#[test]
fn a_workspace_that_is_not_a_box_is_refused() {
    assert_convention("workspace_not_box.xml", "site 'workspace'", "must be a box site");
}

// --- start ---

#[test]
fn a_moving_start_keyframe_is_refused() {
    assert_convention("start_key_moving.xml", "keyframe 'start'", "qvel must be zero");
}

#[test]
fn a_nan_in_the_start_keyframe_is_refused() {
    // MuJoCo warns about the NaN while compiling; nudge refuses the scene on that warning.
    without_mujoco_log(|| {
        let e = load_err("start_key_nan.xml");
        match &e {
            SceneError::CompileWarning { path, message } => {
                assert_eq!(path, &fixture("start_key_nan.xml"));
                assert!(message.contains("NaN"), "{e}");
            }
            other => panic!("expected a compile warning, got {other:?}"),
        }
        assert_inspect_refuses("start_key_nan.xml", &["NaN"]);
    });
}

// --- MuJoCo's compiler ---

#[test]
fn a_mujoco_compile_error_names_the_path_and_mujocos_reason() {
    let e = load_err("compile_unknown_attribute.xml");
    match &e {
        SceneError::Compile { path, message } => {
            assert_eq!(path, &fixture("compile_unknown_attribute.xml"));
            assert!(message.contains("unrecognized attribute") && message.contains("bogus"), "{e}");
        }
        other => panic!("expected a compile error, got {other:?}"),
    }
    assert!(e.to_string().contains(&fixture("compile_unknown_attribute.xml").display().to_string()), "{e}");
    assert_inspect_refuses("compile_unknown_attribute.xml", &["MuJoCo cannot compile", "bogus"]);
}

/// MuJoCo 3.17 refuses a NaN geom size outright ("nan size in geom"), after warning through
/// `mju_warning` ("XML contains a 'NaN'"), which never reaches the error buffer.
#[test]
fn a_nan_geom_size_is_a_compile_error_naming_the_path() {
    let e = without_mujoco_log(|| load_err("nan_geom_size.xml"));
    match &e {
        SceneError::Compile { path, message } | SceneError::CompileWarning { path, message } => {
            assert_eq!(path, &fixture("nan_geom_size.xml"));
            assert!(message.to_lowercase().contains("nan"), "{e}");
        }
        other => panic!("expected a compile error or warning, got {other:?}"),
    }
    assert_inspect_refuses("nan_geom_size.xml", &["nan"]);
}

/// MuJoCo compiles a NaN body pos (with only an `mju_warning`); it must still not load: today
/// the NaN reaches qpos0 and the start check refuses it.
#[test]
fn a_nan_body_pos_is_refused_naming_the_path() {
    let e = without_mujoco_log(|| load_err("nan_body_pos.xml"));
    let text = e.to_string();
    assert!(text.contains(&fixture("nan_body_pos.xml").display().to_string()), "{text}");
    assert!(matches!(e, SceneError::Convention { .. } | SceneError::CompileWarning { .. } | SceneError::Compile { .. }), "{e:?}");
    assert!(text.contains("NaN") || text.contains("nan") || text.contains("not finite"), "{text}");
    assert_inspect_refuses("nan_body_pos.xml", &[]);
}

/// A NaN that reaches no qpos (here a static obstacle's pos) compiles with only an
/// `mju_warning`, and the scene loads with a NaN obstacle pose.
#[test]
fn a_nan_anywhere_in_the_scene_is_refused_naming_the_path() {
    let e = without_mujoco_log(|| load_err("nan_obstacle_pos.xml"));
    assert!(matches!(e, SceneError::CompileWarning { .. } | SceneError::Compile { .. }), "{e:?}");
    assert!(e.to_string().contains(&fixture("nan_obstacle_pos.xml").display().to_string()), "{e}");
    let stderr = assert_inspect_refuses("nan_obstacle_pos.xml", &["NaN"]);
    assert_eq!(stderr.lines().filter(|l| !l.trim().is_empty()).count(), 1, "one line, MuJoCo's own WARNING lines folded in: {stderr}");
}
