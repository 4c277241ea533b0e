//! End-to-end tests of the public render API on the shipped scenes.

use super::*;
use crate::scene::LoadedScene;
use crate::physics::{Action, MujocoPropagator, PropagationSettings, Propagator};
use crate::plan::{self, ActionKind, Plan, PlanAction};
use std::path::PathBuf;

fn load(path: &str) -> LoadedScene {
    crate::scene::load(Path::new(path)).expect("shipped scene loads")
}

fn temp(name: &str) -> PathBuf {
    let dir = std::env::temp_dir().join("nudge-render-tests");
    std::fs::create_dir_all(&dir).unwrap();
    dir.join(name)
}

/// A plan made the way `nudge simulate` makes one: propagate each action, record its rest state.
fn plan_of(loaded: &LoadedScene, scene_file: &str, actions: &[([f64; 3], f64)]) -> Plan {
    let scene = loaded.scene.clone();
    let mut sim = MujocoPropagator::new(loaded, PropagationSettings::default());
    let mut state = sim.start_state(&scene.start_qpos);
    let names: Vec<String> = scene.objects.iter().map(|o| o.name.clone()).collect();
    let mut out = Vec::new();
    for (ctrl, duration) in actions {
        let action = Action::from_duration(*ctrl, *duration, sim.timestep());
        let p = sim.propagate(&state, &action);
        let end = p.outcome.expect("test actions are valid");
        let kind = if plan::objects_moved(&state.objects, &end.objects) { ActionKind::Transfer } else { ActionKind::Transit };
        out.push(PlanAction::new(kind, &action, p.settle_steps, &end, &names));
        state = end;
    }
    Plan {
        format: plan::FORMAT.into(),
        scene: scene_file.into(),
        scene_sha256: plan::sha256_file(Path::new(scene_file)).unwrap(),
        mujoco_version: plan::mujoco_version(),
        engine: Default::default(),
        engine_version: None,
        physics_overrides: Default::default(),
        timestep: sim.timestep(),
        algorithm: "hand-given".into(),
        guidance: "none".into(),
        seed: 0,
        solved: scene.is_goal(&state.objects),
        stats: serde_json::json!({}),
        start_qpos: scene.start_qpos.clone(),
        actions: out,
        scene_includes: nudge_scene_includes(scene_file),
        models: None,
    }
}

/// push_one: a transit towards the box, then a push of the box towards its goal.
fn push_one_plan(loaded: &LoadedScene) -> Plan {
    let p = plan_of(loaded, "scenes/push_one.xml", &[([0.3, 0.05, 0.0], 0.5), ([0.4, -0.03, 0.0], 1.4)]);
    assert_eq!(p.actions.iter().map(|a| a.kind).collect::<Vec<_>>(), [ActionKind::Transit, ActionKind::Transfer]);
    p
}

/// The bodies of all `<g class="NAME"...>` groups, one after the other.
fn group(svg: &str, name: &str) -> String {
    let open = format!("<g class=\"{name}\"");
    let bodies: Vec<&str> = svg.match_indices(&open).map(|(start, _)| &svg[start..start + svg[start..].find("</g>").unwrap()]).collect();
    assert!(!bodies.is_empty(), "no group {name} in\n{svg}");
    bodies.concat()
}

#[test]
fn scene_svg_has_workspace_rect_goal_circle_and_robot_polygons() {
    let loaded = load("scenes/push_one.xml");
    let out = temp("push_one.svg");
    render_scene(&loaded, &out, &RenderOptions::default()).unwrap();
    let svg = std::fs::read_to_string(&out).unwrap();
    assert!(svg.starts_with("<?xml") && svg.trim_end().ends_with("</svg>"));

    // The workspace (2 m x 1.2 m) is an axis-aligned rectangle; the plot is its width plus a
    // 7 cm margin on each side, so the rectangle is 2.0 / 2.14 of the plot width.
    let ws = group(&svg, "workspace");
    assert!(ws.contains("<rect "), "{ws}");
    let v = layout::Layout::new(&loaded.scene.workspace, 1200, false, &[]).view;
    let corner = v.px([-0.5, 0.6]);
    assert!(ws.contains(&format!("x=\"{}\"", svg_num(corner[0]))), "workspace corner {corner:?} not in {ws}");
    assert!(ws.contains(&format!("width=\"{}\"", svg_num(v.len(2.0)))), "{ws}");

    // The goal disc of radius 10 cm, dashed.
    let goals = group(&svg, "goals");
    let goal_center = v.px([1.0, 0.0]);
    assert!(goals.contains(&format!("<circle cx=\"{}\" cy=\"{}\" r=\"{}\"", svg_num(goal_center[0]), svg_num(goal_center[1]), svg_num(v.len(0.1)))), "{goals}");
    assert!(goals.contains("stroke-dasharray"), "{goals}");

    // The gripper's palm and two fingers.
    let robot = group(&svg, "robot");
    assert_eq!(robot.matches("<rect ").count() + robot.matches("<polygon ").count(), 3, "{robot}");
    // The box, a target: drawn in the target colour.
    assert!(group(&svg, "objects").contains(&palette::TARGET.hex()));
    // Legend and scale bar are there.
    assert!(svg.contains(">Robot</text>") && svg.contains(">Goal region</text>") && svg.contains(">20 cm</text>"), "{svg}");
    // push_one has no static obstacle, so the legend does not offer one.
    assert!(!svg.contains("Static obstacle"));
}

fn svg_num(v: f64) -> String {
    let s = format!("{v:.3}");
    s.trim_end_matches('0').trim_end_matches('.').to_string()
}

#[test]
fn rotated_robot_is_drawn_as_polygons() {
    let loaded = load("scenes/push_one.xml");
    let mut qpos = loaded.scene.start_qpos.clone();
    qpos[loaded.scene.robot.qpos[2]] = 0.6;
    let d = figure::scene_picture(&loaded, &qpos, &RenderOptions::default());
    let svg = svg::to_svg(&d);
    assert_eq!(group(&svg, "robot").matches("<polygon ").count(), 3);
}

#[test]
fn png_has_the_requested_width_and_shows_the_scene() {
    let loaded = load("scenes/two_boxes_wall.xml");
    let opts = RenderOptions { width_px: 900, title: Some("two_boxes_wall".into()), ..RenderOptions::default() };
    let out = temp("two_boxes_wall.png");
    render_scene(&loaded, &out, &opts).unwrap();
    let bytes = std::fs::read(&out).unwrap();
    assert_eq!(&bytes[..8], b"\x89PNG\r\n\x1a\n");
    let pm = tiny_skia::Pixmap::decode_png(&bytes).expect("a valid PNG");
    assert_eq!(pm.width(), 900);
    assert!(pm.height() > 300 && pm.height() < 900, "height {}", pm.height());
    let first = pm.pixels()[0];
    assert!(pm.pixels().iter().any(|p| *p != first), "a single colour");
    // The wall, the robot and the targets are all visible in their colours.
    for c in [palette::OBSTACLE, palette::ROBOT, palette::TARGET] {
        let n = pm.pixels().iter().filter(|p| (p.red(), p.green(), p.blue()) == (c.r, c.g, c.b)).count();
        assert!(n > 50, "only {n} pixels of {}", c.hex());
    }
}

#[test]
fn gif_of_a_two_action_plan_has_more_frames_than_actions() {
    let loaded = load("scenes/push_one.xml");
    let plan = push_one_plan(&loaded);
    let out = temp("push_one_plan.gif");
    let opts = RenderOptions { width_px: 400, frame_every_steps: 50, ..RenderOptions::default() };
    render_plan(&loaded, &plan, &out, &opts).unwrap();
    let file = std::fs::File::open(&out).unwrap();
    let mut dec = gif::DecodeOptions::new().read_info(std::io::BufReader::new(file)).expect("a valid GIF");
    assert_eq!(dec.width(), 400);
    let mut frames = 0;
    let mut total_delay = 0u32;
    while let Some(f) = dec.read_next_frame().unwrap() {
        frames += 1;
        total_delay += f.delay as u32;
    }
    let steps: u32 = plan.actions.iter().map(|a| a.push_steps + a.settle_steps).sum();
    assert!(frames > plan.actions.len(), "{frames} frames");
    assert!(frames as u32 >= steps / 50, "{frames} frames for {steps} steps");
    // Played at 20 fps plus the holds at both ends.
    let expected = steps as f64 / 50.0 * 5.0 + 250.0;
    assert!((total_delay as f64 - expected).abs() < 15.0, "total delay {total_delay} cs, expected about {expected}");
}

#[test]
fn plan_svg_shows_both_action_kinds_and_the_faded_start() {
    let loaded = load("scenes/push_one.xml");
    let plan = push_one_plan(&loaded);
    let out = temp("push_one_plan.svg");
    render_plan(&loaded, &plan, &out, &RenderOptions { title: Some("push_one & friends".into()), ..RenderOptions::default() }).unwrap();
    let svg = std::fs::read_to_string(&out).unwrap();
    let path = group(&svg, "robot-path");
    assert!(path.contains(&palette::TRANSIT.hex()) && path.contains(&palette::TRANSFER.hex()), "{path}");
    assert!(svg.contains("<g class=\"objects-start\"") && svg.contains("<g class=\"robot-start\""));
    assert!(svg.contains("<g class=\"robot-rest-poses\""));
    assert!(svg.contains(">Transit</text>") && svg.contains(">Transfer</text>"));
    assert!(svg.contains(">push_one &amp; friends</text>"));
}

#[test]
fn plan_png_is_written() {
    let loaded = load("scenes/push_one.xml");
    let plan = push_one_plan(&loaded);
    let out = temp("push_one_plan.png");
    render_plan(&loaded, &plan, &out, &RenderOptions { width_px: 640, ..RenderOptions::default() }).unwrap();
    let pm = tiny_skia::Pixmap::load_png(&out).unwrap();
    assert_eq!(pm.width(), 640);
}

#[test]
fn bad_extension_is_refused_naming_the_file() {
    let loaded = load("scenes/push_one.xml");
    for name in ["picture.jpg", "picture", "picture.svg.txt"] {
        let out = temp(name);
        let err = render_scene(&loaded, &out, &RenderOptions::default()).unwrap_err();
        assert!(matches!(&err, RenderError::UnsupportedExtension { path } if path == &out), "{err:?}");
        assert!(err.to_string().contains(name), "{err}");
        assert!(!out.exists());
    }
    // Extensions are case-insensitive.
    assert_eq!(Format::of(Path::new("a.PNG")).unwrap(), Format::Png);
}

#[test]
fn plan_for_another_model_is_refused() {
    let loaded = load("scenes/push_one.xml");
    let mut plan = push_one_plan(&loaded);
    plan.actions[1].qpos.pop();
    let out = temp("mismatch.png");
    let err = render_plan(&loaded, &plan, &out, &RenderOptions::default()).unwrap_err();
    assert!(matches!(err, RenderError::PlanMismatch { .. }), "{err:?}");
    assert!(err.to_string().contains("actions[1].qpos"), "{err}");
}

#[test]
fn silly_options_are_refused() {
    let loaded = load("scenes/push_one.xml");
    let out = temp("tiny.png");
    for opts in [
        RenderOptions { width_px: 10, ..RenderOptions::default() },
        RenderOptions { fps: 0, ..RenderOptions::default() },
        RenderOptions { frame_every_steps: 0, ..RenderOptions::default() },
    ] {
        assert!(matches!(render_scene(&loaded, &out, &opts), Err(RenderError::InvalidOptions { .. })));
    }
}

#[test]
fn unwritable_output_is_an_io_error_naming_the_file() {
    let loaded = load("scenes/push_one.xml");
    let out = temp("no-such-folder").join("x.svg");
    let err = render_scene(&loaded, &out, &RenderOptions::default()).unwrap_err();
    assert!(matches!(&err, RenderError::Io { path, .. } if path == &out), "{err:?}");
}

/// Writes sample pictures for a person to look at:
/// `cargo test --lib render::tests::write_samples -- --ignored`.
#[test]
#[ignore = "writes sample pictures to /tmp/nudge-render-samples"]
fn write_samples() {
    let dir = Path::new("/tmp/nudge-render-samples");
    std::fs::create_dir_all(dir).unwrap();
    let push_one = load("scenes/push_one.xml");
    let plan = push_one_plan(&push_one);
    let two = load("scenes/two_boxes_wall.xml");
    let two_plan = plan_of(
        &two,
        "scenes/two_boxes_wall.xml",
        &[([0.3, 0.35, 0.0], 0.6), ([0.0, 0.0, 0.8], 0.5), ([0.4, 0.0, -0.6], 0.8), ([0.35, -0.05, 0.0], 1.2), ([0.0, -0.45, 0.0], 0.8)],
    );
    let titled = RenderOptions { title: Some("push_one".into()), ..RenderOptions::default() };
    for ext in ["svg", "png"] {
        render_scene(&push_one, &dir.join(format!("push_one_scene.{ext}")), &titled).unwrap();
        render_scene(&two, &dir.join(format!("two_boxes_wall_scene.{ext}")), &RenderOptions::default()).unwrap();
        render_plan(&push_one, &plan, &dir.join(format!("push_one_plan.{ext}")), &titled).unwrap();
        render_plan(&two, &two_plan, &dir.join(format!("two_boxes_wall_plan.{ext}")), &RenderOptions { title: Some("two_boxes_wall: hand-given plan".into()), ..RenderOptions::default() }).unwrap();
    }
    render_plan(&push_one, &plan, &dir.join("push_one_plan.gif"), &RenderOptions { width_px: 800, ..titled.clone() }).unwrap();
    render_plan(&two, &two_plan, &dir.join("two_boxes_wall_plan.gif"), &RenderOptions { width_px: 800, ..RenderOptions::default() }).unwrap();
}

/// A self-contained scene with every obstacle shape, a movable non-target object, a rotated
/// rectangular goal and a round robot.
fn shapes_scene() -> LoadedScene {
    let xml = r#"<mujoco model="shapes">
  <option timestep="0.002"/>
  <worldbody>
    <geom name="floor" type="plane" size="3 3 0.1" contype="1" conaffinity="1"/>
    <site name="workspace" type="box" pos="0 0 0.001" size="0.8 0.5 0.001"/>
    <site name="goal_puck" type="box" pos="0.5 0.25 0.001" euler="0 0 30" size="0.12 0.06 0.001"/>
    <geom name="crate" type="box" pos="-0.45 0.25 0.05" euler="0 0 30" size="0.1 0.05 0.05" contype="3" conaffinity="3"/>
    <geom name="post" type="cylinder" pos="0.0 0.3 0.05" size="0.04 0.05" contype="3" conaffinity="3"/>
    <geom name="ball" type="sphere" pos="0.3 -0.3 0.05" size="0.05" contype="3" conaffinity="3"/>
    <geom name="log" type="capsule" fromto="-0.5 -0.3 0.04 -0.2 -0.35 0.04" size="0.04" contype="3" conaffinity="3"/>
    <geom name="pipe" type="cylinder" fromto="0.45 -0.1 0.03 0.65 -0.1 0.03" size="0.03" contype="3" conaffinity="3"/>
    <body name="robot" pos="0 0 0.035">
      <joint name="robot_x" type="slide" axis="1 0 0" damping="0.5"/>
      <joint name="robot_y" type="slide" axis="0 1 0" damping="0.5"/>
      <joint name="robot_yaw" type="hinge" axis="0 0 1" damping="0.01"/>
      <geom name="disk" type="cylinder" size="0.05 0.025" mass="1" contype="2" conaffinity="2"/>
    </body>
    <body name="puck" pos="0.2 0.0 0.03">
      <freejoint/>
      <geom type="cylinder" size="0.04 0.03" mass="0.2" contype="3" conaffinity="3" priority="1"/>
    </body>
    <body name="brick" pos="-0.2 0.0 0.03" euler="0 0 20">
      <freejoint/>
      <geom type="box" size="0.06 0.03 0.03" mass="0.2" contype="3" conaffinity="3" priority="1"/>
    </body>
  </worldbody>
  <actuator>
    <velocity name="robot_vx" joint="robot_x" kv="40" ctrlrange="-0.6 0.6"/>
    <velocity name="robot_vy" joint="robot_y" kv="40" ctrlrange="-0.6 0.6"/>
    <velocity name="robot_vyaw" joint="robot_yaw" kv="0.3" ctrlrange="-1.4 1.4"/>
  </actuator>
</mujoco>
"#;
    let path = temp("shapes.xml");
    std::fs::write(&path, xml).unwrap();
    crate::scene::load(&path).expect("the test scene follows the conventions")
}

#[test]
fn every_obstacle_shape_is_drawn_by_its_true_footprint() {
    use footprint::Footprint;
    let loaded = shapes_scene();
    let shapes = loaded.scene.shapes.clone();
    let by_name = |n: &str| {
        let i = loaded.scene.obstacles.iter().position(|o| o.name == n).unwrap();
        shapes.obstacles[i].clone()
    };
    let close = |a: f64, b: f64| (a - b).abs() < 1e-6;
    // The crate: a 20 x 10 cm rectangle turned by 30 degrees.
    let Footprint::Polygon(c) = by_name("crate") else { panic!() };
    assert_eq!(c.len(), 4);
    let edge = (c[1][0] - c[0][0]).hypot(c[1][1] - c[0][1]);
    assert!(close(edge, 0.2) || close(edge, 0.1), "edge {edge}");
    let (lo, hi) = by_name("crate").bounds();
    let (s, co) = (30f64.to_radians().sin(), 30f64.to_radians().cos());
    assert!(close(hi[0] - lo[0], 2.0 * (0.1 * co + 0.05 * s)) && close(hi[1] - lo[1], 2.0 * (0.1 * s + 0.05 * co)));
    // Upright cylinder and sphere: discs.
    assert!(matches!(by_name("post"), Footprint::Circle { radius, center } if close(radius, 0.04) && close(center[1], 0.3)));
    assert!(matches!(by_name("ball"), Footprint::Circle { radius, .. } if close(radius, 0.05)));
    // The lying capsule: a stadium from (-0.5, -0.3) to (-0.2, -0.35), 4 cm radius.
    let (lo, hi) = by_name("log").bounds();
    assert!((lo[0] + 0.54).abs() < 1e-3 && (hi[0] + 0.16).abs() < 1e-3 && (lo[1] + 0.39).abs() < 1e-3 && (hi[1] + 0.26).abs() < 1e-3, "{lo:?} {hi:?}");
    // The lying cylinder: a 20 x 6 cm rectangle.
    let (lo, hi) = by_name("pipe").bounds();
    assert!(close(lo[0], 0.45) && close(hi[0], 0.65) && close(lo[1], -0.13) && close(hi[1], -0.07), "{lo:?} {hi:?}");

    let out = temp("shapes.svg");
    render_scene(&loaded, &out, &RenderOptions::default()).unwrap();
    let svg = std::fs::read_to_string(&out).unwrap();
    let obstacles = group(&svg, "obstacles");
    assert_eq!(obstacles.matches("<circle ").count(), 2, "{obstacles}");
    assert_eq!(obstacles.matches("<polygon ").count() + obstacles.matches("<rect ").count(), 3, "{obstacles}");
    // The rotated goal is a polygon, the non-target object is blue-grey, and both are named.
    assert!(group(&svg, "goals").contains("<polygon "));
    assert!(group(&svg, "objects").contains(&palette::MOVABLE.hex()));
    assert!(svg.contains(">Movable object</text>") && svg.contains(">Static obstacle</text>"));
    render_scene(&loaded, &temp("shapes.png"), &RenderOptions::default()).unwrap();
}

fn nudge_scene_includes(scene_file: &str) -> Vec<crate::scene::SceneFile> {
    crate::scene::included_files(Path::new(scene_file)).expect("the scene's includes are readable")
}

#[test]
fn a_plan_picture_names_each_object_path_marks_an_unsolved_plan_and_colours_rest_poses() {
    let loaded = load("scenes/push_one.xml");
    let plan = push_one_plan(&loaded);
    assert!(!plan.solved, "two pushes do not reach push_one's goal");
    let svg = svg::to_svg(&figure::plan_picture(&loaded, &plan, &RenderOptions::default()));
    assert!(svg.contains(">NOT SOLVED: the closest approach</text>"), "{svg}");
    assert!(svg.contains(">Path of box</text>"), "{svg}");
    assert!(group(&svg, "object-paths").contains(&palette::PATHS[0].hex()), "the box's path in its legend colour");
    // The rest-pose outlines and their legend swatch share the action kind's colour, not grey.
    assert!(svg.contains(">Robot rest poses</text>"));
    assert!(!group(&svg, "legend").contains(&palette::TEXT_MUTED.hex()), "{}", group(&svg, "legend"));
    // A solved plan carries no mark.
    let solved = Plan { solved: true, ..plan };
    let svg = svg::to_svg(&figure::plan_picture(&loaded, &solved, &RenderOptions::default()));
    assert!(!svg.contains("NOT SOLVED"));
}

#[test]
fn the_frame_carries_world_coordinates_at_the_grid_lines() {
    // push_one's workspace is x -0.5..1.5, y -0.6..0.6 (2 m x 1.2 m) with a 20 cm grid: the
    // x labels run -0.4..1.4 under the bottom edge, the y labels -0.4..0.4 left of the left edge.
    let loaded = load("scenes/push_one.xml");
    let out = temp("coordinates.svg");
    render_scene(&loaded, &out, &RenderOptions::default()).unwrap();
    let svg = std::fs::read_to_string(&out).unwrap();
    let labels = group(&svg, "coordinates");
    for text in ["-0.4", "0", "0.6", "1.4", "m"] {
        assert!(labels.contains(&format!(">{text}</text>")), "no coordinate {text} in {labels}");
    }
    assert!(!labels.contains(">1.5</text>") && !labels.contains(">-0.6</text>"), "a label on the workspace's edge: {labels}");
    // x labels sit below the workspace's bottom edge, in the margin.
    let v = layout::Layout::new(&loaded.scene.workspace, 1200, false, &[]).view;
    let bottom = v.px([0.0, -0.6])[1];
    let x_label = labels.split("<text ").find(|t| t.contains(">1.4</text>")).unwrap();
    let y: f64 = x_label.split("y=\"").nth(1).unwrap().split('"').next().unwrap().parse().unwrap();
    assert!(y > bottom, "label at y {y} px is not below the edge at {bottom} px");
    assert_eq!(figure::coordinate_label(-0.0), "0");
    assert_eq!(figure::coordinate_label(0.6000000000000001), "0.6");
    assert_eq!(figure::coordinate_label(-1.2), "-1.2");
}
