//! The paper authors' scenarios (`scenes/paper/`) against an independent transcription of their
//! files (`tests/fixtures/paper_scenarios.json`, read from planner_tests@b442c44 data/box2d), and
//! the scene settings those scenes use: `nudge_object_obstacle_contact` and `nudge_params`.

mod common;

use nudge::physics::{Action, InvalidAction, MujocoPropagator, Propagator};
use serde_json::Value;
use std::f64::consts::FRAC_PI_2;
use std::path::PathBuf;
use std::process::Command;

const MM: f64 = 1e-3;

/// The authors' problem file stem -> nudge's scene name.
const SCENES: [(&str, &str); 7] = [
    ("slalom", "slalom"),
    ("slalom_slippery", "slalom_slippery"),
    ("long_slalom", "long_slalom"),
    ("double_slalom", "dual_slalom"),
    ("kth", "abc"),
    ("obstacle_wall", "obstacle_wall"),
    ("door", "door"),
];

fn fixture() -> Value {
    let text = std::fs::read_to_string(common::repo().join("tests/fixtures/paper_scenarios.json")).expect("fixture");
    serde_json::from_str(&text).expect("fixture is JSON")
}

fn inspect(scene: &str) -> Value {
    let path = common::repo().join("scenes/paper").join(format!("{scene}.xml"));
    let out = Command::new(env!("CARGO_BIN_EXE_nudge")).args(["inspect", "--json", path.to_str().unwrap()]).output().unwrap();
    assert!(out.status.success(), "inspect {scene}: {}", String::from_utf8_lossy(&out.stderr));
    serde_json::from_slice(&out.stdout).expect("inspect --json is JSON")
}

fn f(v: &Value) -> f64 {
    v.as_f64().unwrap_or_else(|| panic!("not a number: {v}"))
}

fn close(what: &str, a: f64, b: f64, tol: f64) {
    assert!((a - b).abs() <= tol, "{what}: nudge {a}, authors {b} (tolerance {tol})");
}

fn wrap(a: f64) -> f64 {
    (a + std::f64::consts::PI).rem_euclid(2.0 * std::f64::consts::PI) - std::f64::consts::PI
}

/// The world-frame x-y bounds of an inspected box obstacle (pose + half sizes).
fn box_bounds(o: &Value) -> [[f64; 2]; 2] {
    let (x, y, yaw) = (f(&o["pose"][0]), f(&o["pose"][1]), f(&o["pose"][2]));
    let (hx, hy) = (f(&o["size"][0]), f(&o["size"][1]));
    let (c, s) = (yaw.cos(), yaw.sin());
    let ex = (c * hx).abs() + (s * hy).abs();
    let ey = (s * hx).abs() + (c * hy).abs();
    [[x - ex, x + ex], [y - ey, y + ey]]
}

#[test]
fn each_paper_scene_matches_the_authors_geometry_within_a_millimetre() {
    let fx = fixture();
    for (authors, ours) in SCENES {
        let want = &fx["scenarios"][authors];
        assert!(want.is_object(), "fixture has no scenario {authors}");
        let got = inspect(ours);
        let at = |what: &str| format!("{ours}: {what}");

        // workspace
        let ws = &got["workspace"];
        let (cx, cy, hx, hy) = (f(&ws["frame"][0]), f(&ws["frame"][1]), f(&ws["half"][0]), f(&ws["half"][1]));
        close(&at("workspace x min"), cx - hx, f(&want["workspace"]["x"][0]), MM);
        close(&at("workspace x max"), cx + hx, f(&want["workspace"]["x"][1]), MM);
        close(&at("workspace y min"), cy - hy, f(&want["workspace"]["y"][0]), MM);
        close(&at("workspace y max"), cy + hy, f(&want["workspace"]["y"][1]), MM);

        // robot start: the authors' claw opens along its +y, nudge's robot along +x
        let (rs, ws_) = (&got["robot"]["start"], &want["robot"]["start"]);
        close(&at("robot x"), f(&rs[0]), f(&ws_[0]), MM);
        close(&at("robot y"), f(&rs[1]), f(&ws_[1]), MM);
        close(&at("robot yaw"), wrap(f(&rs[2]) - FRAC_PI_2 - f(&ws_[2])), 0.0, MM);

        // static walls
        let walls = want["static_obstacles"].as_array().unwrap();
        let obstacles = got["obstacles"].as_array().unwrap();
        assert_eq!(obstacles.len(), walls.len(), "{ours}: static obstacles");
        for w in walls {
            let name = w["name"].as_str().unwrap();
            let o = obstacles.iter().find(|o| o["name"] == name).unwrap_or_else(|| panic!("{ours}: no obstacle {name}"));
            let b = box_bounds(o);
            for (axis, k) in [("x", 0), ("y", 1)] {
                close(&at(&format!("{name} {axis} min")), b[k][0], f(&w["aabb_world"][axis][0]), MM);
                close(&at(&format!("{name} {axis} max")), b[k][1], f(&w["aabb_world"][axis][1]), MM);
            }
        }

        // movable objects: mass, ground friction, extent, start at the centroid
        let objects = got["objects"].as_array().unwrap();
        let wanted = want["objects"].as_array().unwrap();
        assert_eq!(objects.len(), wanted.len(), "{ours}: movable objects");
        for w in wanted {
            let name = w["name"].as_str().unwrap();
            let o = objects.iter().find(|o| o["name"] == name).unwrap_or_else(|| panic!("{ours}: no object {name}"));
            close(&at(&format!("{name} mass")), f(&o["mass"]), f(&w["mass"]), 1e-9);
            close(&at(&format!("{name} floor friction")), f(&o["friction"]), f(&w["trans_friction"]), 1e-9);
            let extent = &w["aabb_local_about_centroid"];
            for (k, axis) in ["x", "y"].iter().enumerate() {
                let half = (f(&extent[axis][1]) - f(&extent[axis][0])) / 2.0;
                close(&at(&format!("{name} half-extent {axis}")), f(&o["half_extents"][k]), half, MM);
            }
            // Box2D's centroid (overlapping pieces counted twice) where it differs from the union's.
            let centre = w.get("centre_world_start").unwrap();
            close(&at(&format!("{name} start x")), f(&o["start"][0]), f(&centre[0]), MM);
            close(&at(&format!("{name} start y")), f(&o["start"][1]), f(&centre[1]), MM);
            close(&at(&format!("{name} start yaw")), wrap(f(&o["start"][2]) - f(&w["start"][2])), 0.0, MM);
        }

        // goals
        for g in want["goals"].as_array().unwrap() {
            let name = g["object"].as_str().unwrap();
            let o = objects.iter().find(|o| o["name"] == name).unwrap();
            let goal = &o["goal"];
            assert_eq!(goal["shape"], "disc", "{ours}: goal of {name}");
            close(&at(&format!("{name} goal x")), f(&goal["center"][0]), f(&g["position"][0]), MM);
            close(&at(&format!("{name} goal y")), f(&goal["center"][1]), f(&g["position"][1]), MM);
            close(&at(&format!("{name} goal radius")), f(&goal["radius"]), f(&g["radius"]), MM);
        }
        let targets = objects.iter().filter(|o| o["target"] == true).count();
        assert_eq!(targets, want["goals"].as_array().unwrap().len(), "{ours}: targets");
    }
}

#[test]
fn paper_scenes_carry_the_authors_contact_rule_and_planner_settings() {
    let fx = fixture();
    for (authors, ours) in SCENES {
        let want = &fx["scenarios"][authors];
        let got = inspect(ours);
        // static_collisions_allowed: false forbids every static contact; true with the robot
        // blacklisted is nudge's default (objects may, the robot may not).
        let allowed = want["planner"]["collision_policy"]["static_collisions_allowed"].as_bool().unwrap();
        assert_eq!(got["object_obstacle_contact"].as_bool().unwrap(), allowed, "{ours}: object-obstacle contact");
        let items: Vec<&str> = got["planner_defaults"].as_array().unwrap().iter().map(|v| v.as_str().unwrap()).collect();
        assert_eq!(items.len(), 4, "{ours}: nudge_params {items:?}");
        assert_eq!((items[0], items[2], items[3]), ("p_rand=0.001", "shortcutters=naive", "goal_sample_target=unsolved"), "{ours}: nudge_params {items:?}");
        // The authors' duration is a ramped velocity's plateau: their longest straight action
        // (top speed along x) reaches v (plateau + v / a), which a held velocity covers in
        // plateau + v / a.
        let limits = &want["planner"]["control_limits"];
        let (v, a) = (f(&limits["velocity_limits"][0]), f(&limits["acceleration_limits"][0]));
        let reach_s = f(&limits["duration_limits"][1]) + v / a;
        let held: f64 = items[1].strip_prefix("max_duration=").unwrap_or_else(|| panic!("{ours}: {items:?}")).parse().unwrap();
        assert!((held - reach_s).abs() < 1e-9, "{ours}: max_duration {held}, the authors' reach takes {reach_s} s");
        assert!(got["start_problems"].as_array().unwrap().is_empty(), "{ours}: {}", got["start_problems"]);
    }
}

#[test]
fn the_claw_is_the_authors_rigid_fingers_robot() {
    let fx = fixture();
    let want = &fx["robots"]["rigid_fingers_robot"];
    let loaded = nudge::scene::load(&common::repo().join("scenes/paper/slalom.xml")).unwrap();
    let mass = loaded.scene.robot.mass;
    close("claw mass", mass, f(&want["mass"]), 1e-9);
    // 0.32 m wide and 0.23 m deep: the authors' polygons' extent, about the centroid.
    let (mut lo, mut hi) = ([f64::MAX; 2], [f64::MIN; 2]);
    for poly in want["polygons_local"].as_array().unwrap() {
        for p in poly.as_array().unwrap() {
            for k in 0..2 {
                lo[k] = lo[k].min(f(&p[k]));
                hi[k] = hi[k].max(f(&p[k]));
            }
        }
    }
    let half = loaded.scene.robot.half_extents;
    // their y (depth) is nudge's x, their x (width) nudge's y
    close("claw half depth", half[0], (hi[1] - lo[1]) / 2.0, MM);
    close("claw half width", half[1], (hi[0] - lo[0]) / 2.0, MM);
    // the palm's front face: the authors' palm bar ends at y = 0.05, the centroid is at y = c
    let centroid_y = f(&want["centroid_local"][1]);
    close("claw push face", loaded.scene.robot.push_face, 0.05 - centroid_y, MM);
}

/// A box 2 cm in front of a wall, pushed into it by the disk robot, in a scene with the given contact setting.
fn push_into_wall(setting: Option<&str>) -> Result<(), InvalidAction> {
    let dir = common::TempDir::new("object-wall");
    let mjcf = common::repo().join("mjcf");
    let custom = setting.map(|d| format!(r#"<custom><numeric name="nudge_object_obstacle_contact" data="{d}"/></custom>"#)).unwrap_or_default();
    let xml = format!(
        r#"<mujoco model="push_into_wall">
  <include file="{m}/table.xml"/>
  {custom}
  <worldbody>
    <geom name="floor" type="plane" size="3 3 0.1" contype="1" conaffinity="1"/>
    <site name="workspace" type="box" pos="0.5 0 0.001" size="1.0 0.6 0.001"/>
    <site name="goal_box" type="cylinder" pos="0.2 0.4 0.001" size="0.1 0.001"/>
    <geom name="wall" class="wall" pos="0.495 0 0.05" size="0.025 0.4 0.05"/>
    <include file="{m}/robots/disk.xml"/>
    <body name="box" pos="0.4 0 0.03">
      <freejoint/>
      <geom name="box_geom" class="object" type="box" size="0.05 0.05 0.03" mass="0.2" friction="0.5 0.005 0.0001"/>
    </body>
  </worldbody>
  <include file="{m}/robot_actuators.xml"/>
  <keyframe><key name="start" qpos="0.295 0 0  0.4 0 0.03 1 0 0 0"/></keyframe>
</mujoco>
"#,
        m = mjcf.display()
    );
    let path: PathBuf = dir.join("push_into_wall.xml");
    std::fs::write(&path, xml).unwrap();
    let loaded = nudge::scene::load(&path).expect("the test scene loads");
    let mut sim = MujocoPropagator::new(&loaded, Default::default());
    let start = sim.start_state(&loaded.scene.start_qpos);
    // 0.2 m/s for 0.3 s: the disk (5 mm behind the box) drives the box about 5.5 cm, into the
    // wall 2 cm ahead of it, while the disk itself stays 6 cm clear of the wall.
    let action = Action::from_duration([0.2, 0.0, 0.0], 0.3, loaded.scene.timestep);
    sim.propagate(&start, &action).outcome.map(|_| ())
}

#[test]
fn a_push_into_a_wall_is_invalid_when_the_scene_forbids_object_obstacle_contact() {
    match push_into_wall(Some("0")) {
        Err(InvalidAction::ObjectHitObstacle { object, obstacle, .. }) => {
            assert_eq!(object, "box");
            assert_eq!(obstacle, "'wall'");
        }
        other => panic!("expected the box to hit the wall, got {other:?}"),
    }
    assert_eq!(push_into_wall(Some("1")), Ok(()), "allowed explicitly");
    assert_eq!(push_into_wall(None), Ok(()), "allowed by default");
}

#[test]
fn bad_nudge_settings_are_refused_with_the_element_named() {
    let dir = common::TempDir::new("bad-settings");
    let base = std::fs::read_to_string(common::repo().join("tests/fixtures/valid_base.xml")).unwrap().replace("../../mjcf", &common::repo().join("mjcf").display().to_string());
    for (custom, needle) in [
        (r#"<numeric name="nudge_object_obstacle_contact" data="2"/>"#, "numeric 'nudge_object_obstacle_contact': data must be one value, 0"),
        (r#"<numeric name="nudge_object_obstacle_contact" data="0 1"/>"#, "numeric 'nudge_object_obstacle_contact': data must be one value"),
        (r#"<numeric name="nudge_object_obstacle_contacts" data="0"/>"#, "numeric 'nudge_object_obstacle_contacts': is not a nudge setting"),
        (r#"<text name="nudge_params" data="p_rand 0.1"/>"#, "text 'nudge_params': data must be KEY=VALUE items"),
        (r#"<text name="nudge_parameters" data="p_rand=0.1"/>"#, "text 'nudge_parameters': is not a nudge setting"),
    ] {
        let path = dir.join("bad.xml");
        std::fs::write(&path, base.replace("<worldbody>", &format!("<custom>{custom}</custom>\n  <worldbody>"))).unwrap();
        let out = Command::new(env!("CARGO_BIN_EXE_nudge")).args(["inspect", path.to_str().unwrap()]).output().unwrap();
        let stderr = String::from_utf8_lossy(&out.stderr);
        assert_eq!(out.status.code(), Some(2), "{custom}: {stderr}");
        assert!(stderr.contains(needle) && stderr.contains("bad.xml"), "{custom}: {stderr}");
        assert_eq!(stderr.trim().lines().count(), 1, "one line: {stderr}");
    }
    // A bad value inside nudge_params is named by the scene and the key.
    let path = dir.join("bad_value.xml");
    std::fs::write(&path, base.replace("<worldbody>", "<custom><text name=\"nudge_params\" data=\"p_rand=2\"/></custom>\n  <worldbody>")).unwrap();
    let out = Command::new(env!("CARGO_BIN_EXE_nudge")).args(["plan", path.to_str().unwrap(), "--out", dir.join("p.json").to_str().unwrap(), "-q"]).output().unwrap();
    let stderr = String::from_utf8_lossy(&out.stderr);
    assert_eq!(out.status.code(), Some(2), "{stderr}");
    assert!(stderr.contains("bad_value.xml: nudge_params `p_rand`") && stderr.contains("probability"), "{stderr}");
}

#[test]
fn a_scenes_planner_settings_give_way_to_the_command_line() {
    let dir = common::TempDir::new("scene-params");
    let scene = common::repo().join("scenes/paper/slalom.xml");
    let run = |extra: &[&str]| -> Value {
        let out_path = dir.join("p.json");
        let mut args = vec!["plan", scene.to_str().unwrap(), "--guidance", "simple", "--iterations", "3", "--out", out_path.to_str().unwrap(), "-q"];
        args.extend_from_slice(extra);
        let out = Command::new(env!("CARGO_BIN_EXE_nudge")).args(&args).output().unwrap();
        assert!(out.status.code() == Some(0) || out.status.code() == Some(1), "{}", String::from_utf8_lossy(&out.stderr));
        let plan: Value = serde_json::from_str(&std::fs::read_to_string(&out_path).unwrap()).unwrap();
        plan["stats"]["params"].clone()
    };
    let p = run(&[]);
    assert_eq!(f(&p["p_rand"]), 0.001);
    assert_eq!(p["shortcutters"], "naive");
    let config = dir.join("c.toml");
    std::fs::write(&config, "p_rand = 0.05\n").unwrap();
    let p = run(&["--config", config.to_str().unwrap(), "--param", "shortcutters=steer"]);
    assert_eq!(f(&p["p_rand"]), 0.05, "the config file wins over the scene");
    assert_eq!(p["shortcutters"], "steer", "--param wins over the scene");
}

#[test]
fn plans_from_the_paper_scenes_replay_exactly() {
    // `nudge plan SCENE` with the scene's own settings (bounded by a step limit), then a replay
    // as any MuJoCo client does it (guide part 2): the claw's meshes and the letters too.
    let dir = common::TempDir::new("paper-replay");
    for (_, scene) in SCENES {
        let out = dir.join(format!("{scene}.json"));
        let path = format!("scenes/paper/{scene}.xml");
        let o = Command::new(env!("CARGO_BIN_EXE_nudge")).current_dir(common::repo()).args(["plan", &path, "--quiet", "--step-limit", "300000", "--out"]).arg(&out).output().unwrap();
        assert!(matches!(o.status.code(), Some(0 | 1)), "{scene}: {}", String::from_utf8_lossy(&o.stderr));
        let r = Command::new(env!("CARGO_BIN_EXE_nudge")).current_dir(common::repo()).args(["replay", "--allow-unsolved"]).arg(&out).output().unwrap();
        assert_eq!(r.status.code(), Some(0), "{scene}: {}", String::from_utf8_lossy(&r.stdout));
    }
}
