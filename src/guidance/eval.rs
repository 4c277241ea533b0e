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
/// +x, coloured by orientation, one panel per generator. The scale fits every sample inside its
/// panel; each panel has a scale bar, and a key below says what colour and tick mean. SVG text.
pub fn figure_2a(panels: &[(String, Vec<Pose2>)], half: [f64; 2], push: f64) -> String {
    let (w, h) = (360.0, 360.0);
    let tick = 0.025;
    // The farthest thing drawn from the object, in metres, sets the scale (at most 600 px/m).
    let reach = panels
        .iter()
        .flat_map(|(_, poses)| poses.iter())
        .filter(|p| p.x.is_finite() && p.y.is_finite())
        .map(|p| p.x.abs().max(p.y.abs()) + tick)
        .fold(push.max(half[0]).max(half[1]), f64::max);
    let scale = ((w / 2.0 - 14.0) / reach).min(600.0);
    let mut s = format!(r#"<svg xmlns="http://www.w3.org/2000/svg" width="{}" height="{}" viewBox="0 0 {} {}" font-family="Helvetica, Arial, sans-serif">"#, w * panels.len() as f64, h + 44.0, w * panels.len() as f64, h + 44.0);
    s += r#"<rect width="100%" height="100%" fill="white"/>"#;
    // A scale bar of a round length near a fifth of the panel.
    let bar_m = [0.01, 0.02, 0.05, 0.1, 0.2, 0.5, 1.0].into_iter().rev().find(|&m| m * scale <= 0.3 * w).unwrap_or(0.01);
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
            let (tx, ty) = px(p.x + tick * p.yaw.cos(), p.y + tick * p.yaw.sin());
            s += &format!(r#"<line x1="{x:.1}" y1="{y:.1}" x2="{tx:.1}" y2="{ty:.1}" stroke="hsl({hue:.0},80%,40%)" stroke-width="1"/><circle class="sample" cx="{x:.1}" cy="{y:.1}" r="2.2" fill="hsl({hue:.0},80%,45%)"/>"#);
        }
        s += "</g>";
        // Scale bar, bottom left of the panel.
        let (bx, by) = (w * i as f64 + 14.0, h + 10.0);
        s += &format!(r##"<path d="M{bx:.1},{:.1} V{by:.1} H{:.1} V{:.1}" fill="none" stroke="#222" stroke-width="1.4"/><text x="{:.1}" y="{:.1}" font-size="11">{}</text>"##, by - 5.0, bx + bar_m * scale, by - 5.0, bx + bar_m * scale + 5.0, by + 1.0, length_words(bar_m));
    }
    // Orientation key: a ring of ticks at eight yaws in their colours, then the words.
    let (kx, ky) = (22.0, h + 32.0);
    for k in 0..8 {
        let yaw = k as f64 * std::f64::consts::FRAC_PI_4;
        let hue = yaw.to_degrees();
        s += &format!(r#"<line x1="{kx:.1}" y1="{ky:.1}" x2="{:.1}" y2="{:.1}" stroke="hsl({hue:.0},80%,40%)" stroke-width="2"/>"#, kx + 9.0 * yaw.cos(), ky - 9.0 * yaw.sin());
    }
    s += &format!(r#"<text x="{}" y="{}" font-size="11">robot yaw: colour and tick direction (0 deg = +x, the push direction, red); arrow = desired push; green = the object</text>"#, kx + 16.0, ky + 4.0);
    s += "</svg>\n";
    s
}

fn length_words(m: f64) -> String {
    if m < 1.0 {
        format!("{:.0} cm", m * 100.0)
    } else {
        format!("{m:.0} m")
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The (cx, cy) of every sample circle of a Fig. 2a SVG.
    fn samples(svg: &str) -> Vec<(f64, f64)> {
        svg.split(r#"<circle class="sample" cx=""#)
            .skip(1)
            .map(|rest| {
                let cx: f64 = rest.split('"').next().unwrap().parse().unwrap();
                let cy: f64 = rest.split("cy=\"").nth(1).unwrap().split('"').next().unwrap().parse().unwrap();
                (cx, cy)
            })
            .collect()
    }

    #[test]
    fn figure_2a_keeps_every_sample_inside_its_panel_and_has_a_scale_and_a_key() {
        let far = vec![Pose2::new(-0.5, 0.3, 1.0), Pose2::new(0.1, -0.45, -2.0), Pose2::new(-0.08, 0.0, 0.0)];
        let svg = figure_2a(&[("a".into(), far.clone()), ("b".into(), far)], [0.05, 0.05], 0.2);
        let pts = samples(&svg);
        assert_eq!(pts.len(), 6);
        for (k, (x, y)) in pts.iter().enumerate() {
            let panel = (k / 3) as f64;
            assert!(*x > 360.0 * panel + 4.0 && *x < 360.0 * (panel + 1.0) - 4.0, "sample {k} at x {x} leaves its panel");
            assert!(*y > 20.0 && *y < 380.0, "sample {k} at y {y} leaves its panel");
        }
        assert!(svg.contains(" cm</text>"), "a scale bar");
        assert!(svg.contains("robot yaw: colour and tick direction"), "an orientation key");
        // Samples near the object keep the old, close-up scale.
        let near = figure_2a(&[("a".into(), vec![Pose2::new(-0.1, 0.0, 0.0)])], [0.05, 0.05], 0.2);
        assert_eq!(samples(&near), [(180.0 - 60.0, 200.0)]);
    }
}
