//! [`RigidRobot`] -> a nudge robot include: `NAME.xml` (body `robot`, its planar joints, the
//! merged inertial and the collision geoms) and `NAME.actuators.xml` (the three velocity
//! actuators), checked by compiling them in a test world through nudge's own scene reader
//! before either file is written.
//!
//! Without meshes, `NAME.xml` is a body for `<worldbody>`, like gripper.xml. A mesh needs an
//! `<asset>`, which cannot stand inside `<worldbody>`; such a robot is then a top-level include
//! with its own `<asset>` and `<worldbody>` sections (MuJoCo merges worldbody sections), like
//! claw.xml. The mesh vertices are written into the `<mesh vertex=...>` itself, not as a file
//! reference: MuJoCo 3.17 resolves a file named by an included file against the including
//! scene's path, and from a scene given by a relative path (`scenes/x.xml` including
//! `../mjcf/...`) it looks in the wrong folder. MuJoCo collides with the vertices' convex hull,
//! the same hull it takes from the file.

use super::urdf::{RigidRobot, Shape};
use super::RobotError;
use nalgebra::{Isometry3, Matrix3};
use std::fmt::Write as _;
use std::path::{Path, PathBuf};

/// The flags of `nudge robot import`; [`Default`] matches gripper.xml and robot_actuators.xml.
#[derive(Clone, Debug, PartialEq)]
pub struct ImportSettings {
    /// Velocity limits vx (m/s), vy (m/s), vyaw (rad/s): the actuators' ctrlrange.
    pub velocity: [f64; 3],
    /// Velocity actuator gains.
    pub kv: [f64; 3],
    /// Actuator force limits (N, N, N m), symmetric.
    pub force: [f64; 3],
    /// Joint damping of robot_x, robot_y, robot_yaw.
    pub damping: [f64; 3],
    /// Geom friction: sliding, torsional, rolling.
    pub friction: [f64; 3],
    /// contype = conaffinity of every robot geom. Never the floor's bit 1.
    pub contact_bits: i32,
    /// The body's height; None: the lowest collision point 1 cm above the floor, as the gripper.
    pub height: Option<f64>,
}

impl Default for ImportSettings {
    fn default() -> Self {
        ImportSettings {
            velocity: [0.6, 0.6, 1.4],
            kv: [40.0, 40.0, 0.3],
            force: [6.0, 6.0, 0.2],
            damping: [0.5, 0.5, 0.01],
            friction: [0.6, 0.005, 0.0001],
            contact_bits: 2,
            height: None,
        }
    }
}

/// The clearance under the robot when the height is chosen for it (m): the gripper's.
pub const AUTO_CLEARANCE: f64 = 0.01;

/// What was written.
#[derive(Clone, Debug)]
pub struct Written {
    pub robot: PathBuf,
    pub actuators: PathBuf,
    /// Include at the top level of a scene (meshes), else inside `<worldbody>`.
    pub top_level: bool,
    pub height: f64,
    /// The robot as nudge's scene reader sees it in the test world.
    pub scene_robot: crate::scene::Robot,
    /// Its mass as MuJoCo compiled it.
    pub mass: f64,
}

/// `spatula.xml` -> `spatula.actuators.xml` beside it.
pub fn actuators_path(robot: &Path) -> PathBuf {
    let stem = robot.file_stem().map(|s| s.to_string_lossy().into_owned()).unwrap_or_default();
    robot.with_file_name(format!("{stem}.actuators.xml"))
}

/// Checks the settings: limits and gains positive and finite, contact bits that never meet the
/// floor's (bit 1) and do meet objects and walls (bit 2).
///
/// # Errors
/// A message naming the setting.
pub fn check_settings(s: &ImportSettings) -> Result<(), String> {
    let positive = |name: &str, v: &[f64]| {
        if v.iter().all(|x| x.is_finite() && *x > 0.0) {
            Ok(())
        } else {
            Err(format!("--{name} {}: every value must be positive and finite", v.iter().map(f64::to_string).collect::<Vec<_>>().join(",")))
        }
    };
    positive("velocity", &s.velocity)?;
    positive("kv", &s.kv)?;
    positive("force-range", &s.force)?;
    if !s.damping.iter().all(|x| x.is_finite() && *x >= 0.0) {
        return Err("--damping: every value must be at least 0 and finite".into());
    }
    if !(s.friction.iter().all(|x| x.is_finite() && *x >= 0.0) && s.friction[0] > 0.0) {
        return Err("--friction: the sliding coefficient must be positive, the others at least 0, all finite".into());
    }
    if s.contact_bits <= 0 || s.contact_bits & 1 != 0 || s.contact_bits & 2 == 0 {
        return Err(format!("--contact-bits {}: must include bit 2 (objects and walls, contype 3) and not bit 1 (the floor): 2, 6, 10, ...", s.contact_bits));
    }
    if let Some(h) = s.height {
        if !h.is_finite() {
            return Err(format!("--height {h}: must be finite"));
        }
    }
    Ok(())
}

/// Writes `out` and its actuators file beside it, after compiling both in a test world.
///
/// # Errors
/// The test world does not load (a MuJoCo error, a broken convention), or a file cannot be
/// written.
pub fn write(robot: &RigidRobot, urdf: &Path, settings: &ImportSettings, command: &str, out: &Path) -> Result<Written, RobotError> {
    let height = settings.height.unwrap_or_else(|| AUTO_CLEARANCE - lowest_z(robot));
    let body = robot_xml(robot, urdf, settings, command, height);
    let actuators = actuators_xml(robot, settings, command);
    let actuators_out = actuators_path(out);

    // The test world: a floor, the workspace and the robot, read by nudge's scene reader.
    let dir = std::env::temp_dir().join(format!("nudge-import-{}-{}", std::process::id(), unique()));
    std::fs::create_dir_all(&dir).map_err(|source| RobotError::Write { path: dir.clone(), source })?;
    let result = (|| {
        let (r, a, w) = (dir.join("robot.xml"), dir.join("robot.actuators.xml"), dir.join("world.xml"));
        for (p, text) in [(&r, &body), (&a, &actuators), (&w, &test_world(&r, &a, robot.has_meshes()))] {
            std::fs::write(p, text).map_err(|source| RobotError::Write { path: p.clone(), source })?;
        }
        crate::scene::load(&w).map_err(|e| RobotError::Check { path: urdf.to_path_buf(), source: Box::new(e) })
    })();
    let _ = std::fs::remove_dir_all(&dir);
    let loaded = result?;

    std::fs::write(out, &body).map_err(|source| RobotError::Write { path: out.to_path_buf(), source })?;
    std::fs::write(&actuators_out, &actuators).map_err(|source| RobotError::Write { path: actuators_out.clone(), source })?;
    let v = crate::scene::mjcf::ModelView::new(&loaded.model);
    let mass = v.body_subtreemass(loaded.scene.robot.body)[0];
    Ok(Written { robot: out.to_path_buf(), actuators: actuators_out, top_level: robot.has_meshes(), height, scene_robot: loaded.scene.robot.clone(), mass })
}

fn unique() -> usize {
    static N: std::sync::atomic::AtomicUsize = std::sync::atomic::AtomicUsize::new(0);
    N.fetch_add(1, std::sync::atomic::Ordering::Relaxed)
}

fn test_world(robot: &Path, actuators: &Path, top_level: bool) -> String {
    let include = format!(r#"<include file="{}"/>"#, attr(&robot.display().to_string()));
    let (top, inside) = if top_level { (include, String::new()) } else { (String::new(), include) };
    format!(
        r#"<mujoco model="import-check">
  {top}
  <worldbody>
    <geom name="floor" type="plane" size="5 5 0.1" contype="1" conaffinity="1"/>
    <site name="workspace" type="box" pos="0 0 0.001" size="3 3 0.001"/>
    {inside}
  </worldbody>
  <include file="{}"/>
</mujoco>
"#,
        attr(&actuators.display().to_string())
    )
}

/// The lowest point of the collision geometry in the robot frame.
pub fn lowest_z(robot: &RigidRobot) -> f64 {
    robot.geoms.iter().map(|g| g.shape.lowest_z(&g.pose)).fold(f64::INFINITY, f64::min)
}

/// The highest point of the collision geometry in the robot frame.
pub fn highest_z(robot: &RigidRobot) -> f64 {
    robot.geoms.iter().map(|g| g.shape.highest_z(&g.pose)).fold(f64::NEG_INFINITY, f64::max)
}

/// An XML attribute value.
fn attr(s: &str) -> String {
    s.replace('&', "&amp;").replace('<', "&lt;").replace('>', "&gt;").replace('"', "&quot;")
}

/// Text for an XML comment, which may not hold `--`.
fn comment(s: &str) -> String {
    let mut t = s.replace("--", "- -");
    while t.contains("--") {
        t = t.replace("--", "- -");
    }
    t
}

/// Numbers as MJCF attributes: the shortest text that reads back to the same f64 (so MuJoCo
/// compiles exactly these values), small ones in exponent form; `+ 0.0` drops a `-0`.
fn nums(v: &[f64]) -> String {
    v.iter()
        .map(|x| {
            let x = x + 0.0;
            if x != 0.0 && x.abs() < 1e-4 {
                format!("{x:e}")
            } else {
                format!("{x}")
            }
        })
        .collect::<Vec<_>>()
        .join(" ")
}

/// `pos` and `quat` attributes of a pose (left out when zero / identity).
fn pose_attrs(p: &Isometry3<f64>) -> String {
    let t = p.translation.vector;
    let q = p.rotation.quaternion();
    let mut s = String::new();
    if t.iter().any(|x| *x != 0.0) {
        s += &format!(r#" pos="{}""#, nums(t.as_slice()));
    }
    if q.i != 0.0 || q.j != 0.0 || q.k != 0.0 {
        s += &format!(r#" quat="{}""#, nums(&[q.w, q.i, q.j, q.k]));
    }
    s
}

fn fullinertia(i: &Matrix3<f64>) -> String {
    nums(&[i[(0, 0)], i[(1, 1)], i[(2, 2)], i[(0, 1)], i[(0, 2)], i[(1, 2)]])
}

fn header(robot: &RigidRobot, urdf: &Path, settings: &ImportSettings, command: &str, height: f64) -> String {
    let urdf_sha = crate::plan::sha256_file(urdf).unwrap_or_default();
    let d = ImportSettings::default();
    let mark = |given: bool| if given { "" } else { " (default)" };
    let mut h = String::new();
    let _ = writeln!(h, "nudge robot '{}', imported from URDF by nudge robot import (src/robot/); edit the URDF and import again", robot.name);
    let _ = writeln!(h, "     (flags without their two dashes, which an XML comment cannot hold):");
    let _ = writeln!(h, "       {}", command.replace(" --", " "));
    let _ = writeln!(h, "     source: {} (sha256 {urdf_sha})", urdf.display());
    let _ = writeln!(h, "     settings:");
    let _ = writeln!(h, "       velocity limits {} (vx m/s, vy m/s, vyaw rad/s: the actuators' ctrlrange){}", nums(&settings.velocity), mark(settings.velocity != d.velocity));
    let _ = writeln!(h, "       actuator kv {}{}, forcerange +-{}{}", nums(&settings.kv), mark(settings.kv != d.kv), nums(&settings.force), mark(settings.force != d.force));
    let _ = writeln!(h, "       joint damping {}{}", nums(&settings.damping), mark(settings.damping != d.damping));
    let _ = writeln!(h, "       friction {} (sliding, torsional, rolling){}", nums(&settings.friction), mark(settings.friction != d.friction));
    let _ = writeln!(h, "       contact bits: contype = conaffinity = {}{} (the floor's bit 1 never, objects' and walls' bit 2)", settings.contact_bits, mark(settings.contact_bits != d.contact_bits));
    match settings.height {
        Some(z) => {
            let _ = writeln!(h, "       height {z} m (given)");
        }
        None => {
            let _ = writeln!(h, "       height {height} m (default: the lowest collision point {AUTO_CLEARANCE} m above the floor)");
        }
    }
    let _ = writeln!(h, "     collision geometry spans z {} to {} m above the floor (nudge's objects are 0.06 m high)", height + lowest_z(robot), height + highest_z(robot));
    if robot.has_meshes() {
        let _ = writeln!(h, "     include at the TOP LEVEL of a scene, not inside the worldbody: it brings its mesh assets and its own");
        let _ = writeln!(h, "     worldbody section, which MuJoCo merges with the scene's; the actuators file goes after the worldbody.");
    } else {
        let _ = writeln!(h, "     include inside the scene's worldbody; the actuators file goes after the worldbody.");
    }
    let merged = robot.merged_joints.iter().map(|(j, l)| format!("'{l}' (joint '{j}')")).collect::<Vec<_>>();
    let _ = writeln!(h, "     body 'robot' = base link '{}'{}", robot.base, if merged.is_empty() { String::new() } else { format!(" + fixed links {}", merged.join(", ")) });
    if let Some(all) = robot.inertial() {
        let _ = writeln!(h, "     mass {} kg, centre of mass {} (robot frame); the links' inertials (robot frame, about their centres of mass):", all.mass, nums(all.com.as_slice()));
    }
    for l in &robot.links {
        match &l.inertial {
            Some(i) => {
                let _ = writeln!(h, "       {}: mass {} kg at {}, fullinertia {}", l.name, i.mass, nums(i.com.as_slice()), fullinertia(&i.inertia));
            }
            None => {
                let _ = writeln!(h, "       {}: no mass", l.name);
            }
        }
    }
    let _ = writeln!(h, "     collision geoms:");
    for g in &robot.geoms {
        let source = match &g.shape {
            Shape::Mesh { file, vertices } => format!(", {} vertices of {}", vertices.len(), file.display()),
            _ => String::new(),
        };
        let _ = writeln!(h, "       {} ({}, from {}{source})", g.name, g.shape.mujoco_type(), g.element);
    }
    for n in &robot.notes {
        let _ = writeln!(h, "     note: {n}");
    }
    format!("<!-- {}-->\n", comment(&h))
}

/// The body include (`NAME.xml`).
pub fn robot_xml(robot: &RigidRobot, urdf: &Path, s: &ImportSettings, command: &str, height: f64) -> String {
    let top = robot.has_meshes();
    let mut x = header(robot, urdf, s, command, height);
    x += "<mujocoinclude>\n";
    let ind = if top { "    " } else { "  " };
    if top {
        x += "  <asset>\n";
        for g in &robot.geoms {
            if let Shape::Mesh { vertices, .. } = &g.shape {
                let flat: Vec<f64> = vertices.iter().flatten().copied().collect();
                let _ = writeln!(x, r#"    <mesh name="{}_mesh" vertex="{}"/>"#, attr(&g.name), nums(&flat));
            }
        }
        x += "  </asset>\n  <worldbody>\n";
    }
    let _ = writeln!(x, r#"{ind}<body name="robot" pos="0 0 {}">"#, height + 0.0);
    for (k, (name, kind, axis)) in [("robot_x", "slide", "1 0 0"), ("robot_y", "slide", "0 1 0"), ("robot_yaw", "hinge", "0 0 1")].iter().enumerate() {
        let _ = writeln!(x, r#"{ind}  <joint name="{name}" type="{kind}" axis="{axis}" damping="{}"/>"#, s.damping[k]);
    }
    if let Some(i) = robot.inertial() {
        let _ = writeln!(x, r#"{ind}  <inertial pos="{}" mass="{}" fullinertia="{}"/>"#, nums(i.com.as_slice()), i.mass, fullinertia(&i.inertia));
    }
    for g in &robot.geoms {
        let shape = match &g.shape {
            Shape::Box { half } => format!(r#"type="box" size="{}""#, nums(half)),
            Shape::Cylinder { radius, half_length } => format!(r#"type="cylinder" size="{}""#, nums(&[*radius, *half_length])),
            Shape::Capsule { radius, half_length } => format!(r#"type="capsule" size="{}""#, nums(&[*radius, *half_length])),
            Shape::Sphere { radius } => format!(r#"type="sphere" size="{}""#, nums(&[*radius])),
            Shape::Mesh { .. } => format!(r#"type="mesh" mesh="{}_mesh""#, attr(&g.name)),
        };
        let rgba = g.rgba.unwrap_or([0.25, 0.35, 0.8, 1.0]);
        let _ = writeln!(
            x,
            r#"{ind}  <geom name="{}" {shape}{} contype="{b}" conaffinity="{b}" friction="{}" rgba="{}"/>"#,
            attr(&g.name),
            pose_attrs(&g.pose),
            nums(&s.friction),
            nums(&rgba),
            b = s.contact_bits
        );
    }
    let _ = writeln!(x, "{ind}</body>");
    if top {
        x += "  </worldbody>\n";
    }
    x += "</mujocoinclude>\n";
    x
}

/// The actuators include (`NAME.actuators.xml`).
pub fn actuators_xml(robot: &RigidRobot, s: &ImportSettings, command: &str) -> String {
    let mut x = format!(
        "<!-- {}-->\n<mujocoinclude>\n  <actuator>\n",
        comment(&format!(
            "The velocity actuators of nudge robot '{}' (nudge scene convention: world-frame vx, vy and yaw rate),\n     written by (flags without their dashes): {}\n     ctrlrange is the velocity limit; forcerange bounds the push. Include after the scene's worldbody.\n",
            robot.name,
            command.replace(" --", " ")
        ))
    );
    for (k, (name, joint)) in [("robot_vx", "robot_x"), ("robot_vy", "robot_y"), ("robot_vyaw", "robot_yaw")].iter().enumerate() {
        let _ = writeln!(
            x,
            r#"    <velocity name="{name}" joint="{joint}" kv="{}" ctrlrange="{} {}" forcerange="{} {}"/>"#,
            s.kv[k],
            -s.velocity[k],
            s.velocity[k],
            -s.force[k],
            s.force[k]
        );
    }
    x += "  </actuator>\n</mujocoinclude>\n";
    x
}
