use super::{Outcome, PhysicsArgs};
use clap::Args;
use nudge::geometry::Pose2;
use nudge::scene::{Region, Scene};
use serde::Serialize;
use std::path::PathBuf;

#[derive(Args, Debug)]
pub struct InspectArgs {
    /// The MJCF scene file.
    pub scene: PathBuf,
    /// Print JSON for programs instead of a table.
    #[arg(long)]
    pub json: bool,
    #[command(flatten)]
    pub physics: PhysicsArgs,
}

#[derive(Serialize)]
struct ObjectReport<'a> {
    name: &'a str,
    target: bool,
    joints: nudge::scene::ObjectJoints,
    shape: nudge::scene::ShapeKind,
    mass: f64,
    friction: f64,
    half_extents: [f64; 2],
    start: Pose2,
    goal: Option<Region>,
}

#[derive(Serialize)]
struct ObstacleReport<'a> {
    name: &'a str,
    kind: &'a str,
    pose: Pose2,
    size: [f64; 3],
}

#[derive(Serialize)]
struct Report<'a> {
    scene: &'a std::path::Path,
    timestep: f64,
    start_source: &'a str,
    robot: RobotReport,
    objects: Vec<ObjectReport<'a>>,
    obstacles: Vec<ObstacleReport<'a>>,
    workspace: Region,
    /// False when the scene makes any object-obstacle contact invalid.
    object_obstacle_contact: bool,
    /// The scene's own planner parameters (`nudge_params`), KEY=VALUE.
    planner_defaults: &'a [String],
    start_problems: Vec<String>,
    warnings: &'a [String],
}

#[derive(Serialize)]
struct RobotReport {
    start: Pose2,
    velocity_limits: [[f64; 2]; 3],
    half_extents: [f64; 2],
    push_face: f64,
    signature: String,
}

/// Problems of the start state that make planning from it impossible.
pub fn start_problems(loaded: &nudge::scene::LoadedScene) -> Vec<String> {
    use nudge::physics::Contact;
    let scene = &loaded.scene;
    let mut problems = Vec::new();
    // The static checks of the scene conventions, made in MuJoCo whichever engine plans.
    let mut sim = nudge::physics::mujoco_engine(loaded, Default::default());
    let start = sim.start_state(scene, &scene.start_qpos);
    if !scene.workspace.contains(start.robot.x, start.robot.y) {
        problems.push("the robot starts outside the workspace".to_string());
    }
    for (o, p) in scene.objects.iter().zip(&start.objects) {
        if !scene.workspace.contains(p.x, p.y) {
            problems.push(format!("object '{}' starts outside the workspace", o.name));
        }
    }
    if let Contact::Obstacle(name) = sim.robot_contact(&start, &start.robot) {
        problems.push(format!("the robot starts touching static obstacle {name}"));
    }
    if !scene.object_obstacle_contact {
        for (object, obstacle) in sim.object_obstacle_contacts(&start) {
            problems.push(format!("object '{object}' starts touching static obstacle {obstacle}, which the scene forbids (nudge_object_obstacle_contact 0)"));
        }
    }
    problems
}

pub fn run(args: InspectArgs) -> Result<Outcome, nudge::Error> {
    let overrides = args.physics.overrides()?;
    let loaded = nudge::open_scene(&args.scene, &overrides)?;
    let s: &Scene = &loaded.scene;
    let report = Report {
        scene: &s.path,
        timestep: s.timestep,
        start_source: &s.start_source,
        robot: RobotReport {
            start: s.start_robot,
            velocity_limits: s.robot.velocity_limits,
            half_extents: s.robot.half_extents,
            push_face: s.robot.push_face,
            signature: s.robot.signature.clone(),
        },
        objects: s
            .objects
            .iter()
            .zip(&s.start_objects)
            .map(|(o, p)| ObjectReport {
                name: &o.name,
                target: o.is_target(),
                joints: o.joints,
                shape: o.properties.shape,
                mass: o.properties.mass,
                friction: o.properties.friction,
                half_extents: o.properties.half_extents,
                start: *p,
                goal: o.goal,
            })
            .collect(),
        obstacles: s.obstacles.iter().map(|o| ObstacleReport { name: &o.name, kind: &o.kind, pose: o.pose, size: o.size }).collect(),
        workspace: s.workspace,
        object_obstacle_contact: s.object_obstacle_contact,
        planner_defaults: &s.planner_defaults,
        start_problems: start_problems(&loaded),
        warnings: &s.warnings,
    };
    if args.json {
        outln!("{}", serde_json::to_string_pretty(&report).expect("serialisable"));
        return Ok(Outcome::Success);
    }
    outln!("scene      {}", s.path.display());
    outln!("timestep   {} s    start from {}", s.timestep, s.start_source);
    outln!("workspace  {}", region_text(&s.workspace));
    if !s.object_obstacle_contact {
        outln!("contact    objects may not touch static obstacles (nudge_object_obstacle_contact 0)");
    }
    if !s.planner_defaults.is_empty() {
        outln!("planner    {} (the scene's nudge_params)", s.planner_defaults.join(" "));
    }
    let l = s.robot.velocity_limits;
    outln!(
        "robot      start {}    velocity limits vx [{}, {}] m/s, vy [{}, {}] m/s, vyaw [{}, {}] rad/s",
        pose_text(&s.start_robot), l[0][0], l[0][1], l[1][0], l[1][1], l[2][0], l[2][1]
    );
    outln!();
    outln!("{:<16} {:<8} {:<9} {:<8} {:>8} {:>9} {:>15}  {:<24} goal", "object", "role", "shape", "joints", "mass kg", "friction", "half-extents m", "start (x, y, yaw)");
    for o in &report.objects {
        outln!(
            "{:<16} {:<8} {:<9} {:<8} {:>8.4} {:>9.4} {:>15}  {:<24} {}",
            o.name,
            if o.target { "target" } else { "obstacle" },
            format!("{:?}", o.shape).to_lowercase(),
            format!("{:?}", o.joints).to_lowercase(),
            o.mass,
            o.friction,
            format!("{:.3} x {:.3}", o.half_extents[0], o.half_extents[1]),
            pose_text(&o.start),
            o.goal.map(|g| region_text(&g)).unwrap_or_else(|| "-".into())
        );
    }
    outln!();
    if s.obstacles.is_empty() {
        outln!("static obstacles: none");
    } else {
        outln!("{:<16} {:<9} {:<24} size", "static obstacle", "kind", "pose (x, y, yaw)");
        for o in &report.obstacles {
            let name = if o.name.is_empty() { "(unnamed)" } else { o.name };
            outln!("{:<16} {:<9} {:<24} {:.3} {:.3} {:.3}", name, o.kind, pose_text(&o.pose), o.size[0], o.size[1], o.size[2]);
        }
    }
    for w in report.warnings {
        outln!("warning: {w}");
    }
    if !report.start_problems.is_empty() {
        outln!();
        for p in &report.start_problems {
            outln!("start problem: {p}");
        }
    }
    Ok(Outcome::Success)
}

fn pose_text(p: &Pose2) -> String {
    format!("({:.3}, {:.3}, {:.3})", p.x, p.y, p.yaw)
}

fn region_text(r: &Region) -> String {
    match r {
        Region::Disc { center, radius } => format!("disc r={radius:.3} at ({:.3}, {:.3})", center[0], center[1]),
        Region::Rect { frame, half } => {
            let (lo, hi) = r.bounds();
            if frame.yaw.abs() < 1e-12 {
                format!("x [{:.3}, {:.3}] y [{:.3}, {:.3}]", lo[0], hi[0], lo[1], hi[1])
            } else {
                format!("rect {:.3} x {:.3} at {}", 2.0 * half[0], 2.0 * half[1], pose_text(frame))
            }
        }
    }
}
