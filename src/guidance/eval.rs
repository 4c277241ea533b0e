//! Evaluating guidance in the obstacle-free world: single steer-then-push attempts with a
//! generator and a policy, per object class, and the picture of the paper's Fig. 2a.

use super::{ActionLimits, Generator, ObjectQuery, Policy};
use crate::datagen::{DatagenError, WorldParts};
use crate::geometry::Pose2;
use crate::physics::{mujoco_engine, Action, Contact, Engine, PropagationSettings, RestState};
use crate::planner::steer;
use crate::scene::LoadedScene;
use rand::{Rng, SeedableRng};
use sha2::Digest;
use rand_chacha::ChaCha8Rng;
use serde::Serialize;

/// Object classes of the evaluation (MJCF geom of class "object"; half-height 0.03 m).
pub const CLASSES: [(&str, &str); 5] = [
    ("box", BOX),
    ("heavy box", r#"<geom class="object" type="box" size="0.05 0.05 0.03" mass="1.0" friction="0.8 0.005 0.0001"/>"#),
    ("sliding box", r#"<geom class="object" type="box" size="0.05 0.05 0.03" mass="0.1" friction="0.05 0.005 0.0001"/>"#),
    ("cylinder", r#"<geom class="object" type="cylinder" size="0.05 0.03" mass="0.3" friction="0.4 0.005 0.0001"/>"#),
    ("wide box", r#"<geom class="object" type="box" size="0.08 0.04 0.03" mass="0.3" friction="0.3 0.005 0.0001"/>"#),
];

const BOX: &str = r#"<geom class="object" type="box" size="0.05 0.05 0.03" mass="0.2" friction="0.4 0.005 0.0001"/>"#;

/// One evaluation case: an object class, what else is in the world, and the directions (rad,
/// from +x, an interval) the desired displacements are drawn from.
#[derive(Clone, Copy, Debug)]
pub struct Case {
    pub name: &'static str,
    pub object_geom: &'static str,
    pub extra: &'static str,
    pub directions: [f64; 2],
}

/// The cases: the five classes on an open floor, and two with obstacles the guidance cannot
/// see (it is conditioned on the pushed object alone): the box 1 cm from a static wall on its
/// +x side, pushed along the wall (+y, up to 0.1 rad into it, so the targets lie at most 3 cm
/// inside it: the robot cannot stand between box and wall, so pushes away from the wall are
/// impossible, and pushes into it cannot move the box), and the box touching
/// a second, free box on its +x side, pushed anywhere.
pub fn cases() -> Vec<Case> {
    let full = [-std::f64::consts::PI, std::f64::consts::PI];
    let mut out: Vec<Case> = CLASSES.iter().map(|&(name, object_geom)| Case { name, object_geom, extra: "", directions: full }).collect();
    out.push(Case {
        name: "box at a wall",
        object_geom: BOX,
        extra: r#"<geom name="eval_wall" class="wall" pos="0.085 0 0.05" size="0.025 0.5 0.05"/>"#,
        directions: [std::f64::consts::FRAC_PI_2 - 0.1, std::f64::consts::FRAC_PI_2],
    });
    out.push(Case {
        name: "box against a box",
        object_geom: BOX,
        extra: r#"<body name="neighbour" pos="0.1005 0 0.03"><freejoint/><geom class="object" type="box" size="0.05 0.05 0.03" mass="0.2" friction="0.4 0.005 0.0001"/></body>"#,
        directions: full,
    });
    out
}

#[derive(Clone, Debug, Serialize)]
pub struct EvalRow {
    pub class: String,
    pub guidance: String,
    pub attempts: usize,
    /// Attempts that left the object closer to its desired position (by more than 5 mm).
    pub closer: usize,
    /// Mean of (distance before - distance after), m; invalid attempts count as 0.
    pub mean_gain: f64,
    pub invalid: usize,
}

impl EvalRow {
    pub fn closer_fraction(&self) -> f64 {
        self.closer as f64 / self.attempts.max(1) as f64
    }
}

/// Desired object positions (at 0.1–0.3 m in a direction uniform in `directions`), shared by
/// every guidance so that they meet the same problems.
fn desired_positions(n: usize, directions: [f64; 2], rng: &mut ChaCha8Rng) -> Vec<Pose2> {
    (0..n)
        .map(|_| {
            let b: f64 = rng.gen_range(directions[0]..directions[1]);
            let dist = rng.gen_range(0.1..0.3);
            Pose2::new(dist * b.cos(), dist * b.sin(), 0.0)
        })
        .collect()
}

/// The robot starts 15 cm behind the generated state (along its heading), as after a transit
/// towards it, and STEER closes the gap; a start that would touch the object falls back to
/// the generated state itself.
const APPROACH: f64 = 0.15;

fn start_for(loaded: &LoadedScene, sim: &mut dyn Engine, goal: &Pose2) -> RestState {
    let scene = &loaded.scene;
    let mut qpos = scene.start_qpos.clone();
    qpos[scene.objects[0].qpos_adr + 2] = 0.03;
    for back in [APPROACH, 0.0] {
        let robot = goal.compose(&Pose2::new(-back, 0.0, 0.0));
        scene.set_robot_pose(&robot, &mut qpos);
        let s = sim.start_state(scene, &qpos);
        if sim.robot_contact(&s, &robot) == Contact::Free {
            return s;
        }
    }
    sim.start_state(scene, &qpos)
}

/// Runs `n` attempts per class for each named guidance.
///
/// # Errors
/// The robot's world cannot be built.
pub fn evaluate(parts: &WorldParts, guidances: &mut [(String, Box<dyn Generator + Send>, Box<dyn Policy + Send>)], n: usize, seed: u64) -> Result<Vec<EvalRow>, DatagenError> {
    let mut rows = Vec::new();
    for (ci, case) in cases().iter().enumerate() {
        let class = case.name;
        let loaded = parts.build_with(case.object_geom, case.extra, &format!("eval-{ci}"))?;
        let scene = loaded.scene.clone();
        let props = scene.objects[0].properties;
        let mut sim = mujoco_engine(&loaded, PropagationSettings::default());
        let mut rng = ChaCha8Rng::seed_from_u64(seed);
        rng.set_stream(ci as u64);
        let set = desired_positions(n, case.directions, &mut rng);
        let limits = ActionLimits { velocity: scene.robot.velocity_limits, duration: [0.05, 0.6] };
        for (name, generator, policy) in guidances.iter_mut() {
            let mut grng = ChaCha8Rng::seed_from_u64(seed ^ 0x9e37_79b9_7f4a_7c15);
            // A guidance's stream follows its name, not its place in the list: the same name
            // gives the same figures in any company.
            let digest = sha2::Sha256::digest(format!("nudge-eval/1 {ci} {name}").as_bytes());
            grng.set_stream(u64::from_le_bytes(digest[..8].try_into().expect("8 bytes")));
            let mut row = EvalRow { class: class.to_string(), guidance: name.clone(), attempts: n, closer: 0, mean_gain: 0.0, invalid: 0 };
            let rest = start_for(&loaded, sim.as_mut(), &Pose2::new(-1.0, 0.0, 0.0));
            for desired in &set {
                let object = rest.objects[0];
                let query = ObjectQuery { object, desired: *desired, properties: &props };
                // The planner's QUERYGENERATOR: up to 5 samples, the first that is free.
                let samples = generator.sample_many(&query, 5, &mut grng);
                let goal = samples.iter().copied().find(|s| sim.robot_contact(&rest, s) == Contact::Free).unwrap_or(samples[0]);
                let start = start_for(&loaded, sim.as_mut(), &goal);
                let mut state = start.clone();
                let mut ok = true;
                for c in steer(&start.robot, &goal, &limits, 6) {
                    match sim.propagate(&state, &Action::from_duration(c.ctrl, c.duration, scene.timestep)).outcome {
                        Ok(s) => state = s,
                        Err(_) => {
                            ok = false;
                            break;
                        }
                    }
                }
                let before = object.position_distance(desired);
                if ok {
                    let q = ObjectQuery { object: state.objects[0], desired: *desired, properties: &props };
                    let c = policy.action(&state.robot, &q, &limits);
                    match sim.propagate(&state, &Action::from_duration(c.ctrl, c.duration, scene.timestep)).outcome {
                        Ok(s) => state = s,
                        Err(_) => ok = false,
                    }
                }
                if !ok {
                    row.invalid += 1;
                    continue;
                }
                let after = state.objects[0].position_distance(desired);
                if after < before - 0.005 {
                    row.closer += 1;
                }
                row.mean_gain += (before - after) / n as f64;
            }
            rows.push(row);
        }
    }
    Ok(rows)
}

/// The Markdown table of an evaluation: one line per class and guidance.
pub fn table(rows: &[EvalRow]) -> String {
    let mut s = String::from("| object class | guidance | attempts | closer | mean gain (m) | invalid |\n|---|---|---:|---:|---:|---:|\n");
    for r in rows {
        s += &format!("| {} | {} | {} | {:.2} | {:.3} | {} |\n", r.class, r.guidance, r.attempts, r.closer_fraction(), r.mean_gain, r.invalid);
    }
    s
}

/// Fig. 2a: generated robot poses around an object (at the origin) for a desired push along
/// +x, coloured by orientation, one panel per generator. SVG text.
pub fn figure_2a(panels: &[(String, Vec<Pose2>)], half: [f64; 2], push: f64) -> String {
    let (w, h, scale) = (360.0, 360.0, 600.0);
    let mut s = format!(r#"<svg xmlns="http://www.w3.org/2000/svg" width="{}" height="{}" viewBox="0 0 {} {}" font-family="Helvetica, Arial, sans-serif">"#, w * panels.len() as f64, h + 40.0, w * panels.len() as f64, h + 40.0);
    s += r#"<rect width="100%" height="100%" fill="white"/>"#;
    for (i, (title, poses)) in panels.iter().enumerate() {
        let (ox, oy) = (w * i as f64 + w / 2.0, h / 2.0 + 20.0);
        let px = |x: f64, y: f64| (ox + scale * x, oy - scale * y);
        s += &format!(r#"<text x="{}" y="16" text-anchor="middle" font-size="14">{}</text>"#, ox, title);
        s += &format!(r##"<clipPath id="panel{i}"><rect x="{}" y="20" width="{}" height="{}"/></clipPath>"##, w * i as f64 + 4.0, w - 8.0, h);
        s += &format!(r##"<rect x="{}" y="20" width="{}" height="{}" fill="#f7f7f7" stroke="#bbb"/><g clip-path="url(#panel{i})">"##, w * i as f64 + 4.0, w - 8.0, h);
        let (x0, y0) = px(-half[0], half[1]);
        s += &format!(r##"<rect x="{x0:.1}" y="{y0:.1}" width="{:.1}" height="{:.1}" fill="#009E73" stroke="#004d38"/>"##, 2.0 * half[0] * scale, 2.0 * half[1] * scale);
        let (ax, ay) = px(push, 0.0);
        s += &format!(r##"<line x1="{ox}" y1="{oy}" x2="{ax:.1}" y2="{ay:.1}" stroke="#222" stroke-width="2.5"/><polygon points="{:.1},{:.1} {:.1},{:.1} {:.1},{:.1}" fill="#222"/>"##, ax + 8.0, ay, ax - 4.0, ay - 6.0, ax - 4.0, ay + 6.0);
        for p in poses {
            let hue = (p.yaw.to_degrees() + 360.0) % 360.0;
            let (x, y) = px(p.x, p.y);
            let (tx, ty) = px(p.x + 0.025 * p.yaw.cos(), p.y + 0.025 * p.yaw.sin());
            s += &format!(r#"<line x1="{x:.1}" y1="{y:.1}" x2="{tx:.1}" y2="{ty:.1}" stroke="hsl({hue:.0},80%,40%)" stroke-width="1"/><circle cx="{x:.1}" cy="{y:.1}" r="2.2" fill="hsl({hue:.0},80%,45%)"/>"#);
        }
        s += "</g>";
    }
    // Orientation key: hue = robot yaw.
    let kx = 12.0;
    s += &format!(r#"<text x="{kx}" y="{}" font-size="11">colour = robot yaw (hue 0..360 deg), tick = heading; arrow = desired push</text>"#, h + 36.0);
    s += "</svg>\n";
    s
}
