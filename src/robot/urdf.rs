//! A URDF pusher -> one rigid body ([`RigidRobot`]), read with urdf-rs.
//!
//! A nudge robot is one rigid body that nudge's own planar joints move (README, "Scene
//! conventions"). So the URDF's links must hang together by fixed joints: they are merged into
//! the base link's frame, each keeping its collision geometry (pose composed through the fixed
//! joints) and its inertial (mass, full inertia, frame). The base may be attached to a link
//! named `world` by a fixed, floating or planar joint (the usual way to say "this robot moves
//! freely"); nudge's robot_x, robot_y and robot_yaw take that joint's place. Every other moving
//! joint, a joint naming a missing link, a cycle, a second tree and a mesh that cannot be found
//! is refused, naming the element.
//!
//! Poses: URDF `rpy` is roll, pitch, yaw about the fixed X, Y, Z axes, R = Rz(yaw) Ry(pitch)
//! Rx(roll), which is nalgebra's `from_euler_angles(roll, pitch, yaw)`.

use super::{mesh, package, RobotError};
use nalgebra::{Isometry3, Matrix3, Point3, SymmetricEigen, Translation3, UnitQuaternion, Vector3};
use std::collections::HashMap;
use std::path::{Path, PathBuf};

/// The largest URDF read: a robot description is a few hundred kB at most.
pub const MAX_URDF_BYTES: u64 = 16 << 20;

/// A URDF robot merged into one rigid body, everything in the base link's frame.
#[derive(Clone, Debug)]
pub struct RigidRobot {
    /// The URDF's `<robot name>`.
    pub name: String,
    /// The base link (the robot frame).
    pub base: String,
    /// The merged links, base first, in the order the fixed joints reach them.
    pub links: Vec<Link>,
    /// Collision geometry of every link.
    pub geoms: Vec<Geom>,
    /// Each fixed joint that was merged, with the link it brought in.
    pub merged_joints: Vec<(String, String)>,
    /// What the import left out or read in a particular way (written into the MJCF header).
    pub notes: Vec<String>,
}

/// One merged link.
#[derive(Clone, Debug)]
pub struct Link {
    pub name: String,
    /// The link frame in the robot frame.
    pub pose: Isometry3<f64>,
    /// None for a link without mass (no `<inertial>`, or mass 0).
    pub inertial: Option<Inertial>,
}

/// Mass, centre of mass and inertia about it, in the robot frame's axes.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Inertial {
    pub mass: f64,
    pub com: Vector3<f64>,
    pub inertia: Matrix3<f64>,
}

impl Inertial {
    /// The inertial of several parts of one rigid body (parallel-axis theorem).
    pub fn combine(parts: &[Inertial]) -> Option<Inertial> {
        let mass: f64 = parts.iter().map(|p| p.mass).sum();
        if !(mass > 0.0) {
            return None;
        }
        let com = parts.iter().map(|p| p.com * p.mass).sum::<Vector3<f64>>() / mass;
        let inertia = parts
            .iter()
            .map(|p| {
                let d = p.com - com;
                p.inertia + (Matrix3::identity() * d.dot(&d) - d * d.transpose()) * p.mass
            })
            .sum();
        Some(Inertial { mass, com, inertia })
    }
}

/// A collision geom in the robot frame.
#[derive(Clone, Debug)]
pub struct Geom {
    /// The MJCF geom name (`robot_<link>`, `robot_<link>_<k>` or `robot_<collision name>`).
    pub name: String,
    /// Where it came from, as errors name it: `link 'blade' collision 1`.
    pub element: String,
    pub pose: Isometry3<f64>,
    pub shape: Shape,
    /// The link's visual colour, if it has one.
    pub rgba: Option<[f64; 4]>,
}

/// MuJoCo geom shapes, in MuJoCo's sizes.
#[derive(Clone, Debug, PartialEq)]
pub enum Shape {
    Box { half: [f64; 3] },
    /// Axis along the geom's z, as in URDF and MuJoCo.
    Cylinder { radius: f64, half_length: f64 },
    /// `half_length` is half the cylinder part, as MuJoCo's URDF loader reads a URDF capsule's
    /// `length`.
    Capsule { radius: f64, half_length: f64 },
    Sphere { radius: f64 },
    /// The mesh file's vertices (scaled), in the geom frame; MuJoCo collides with their hull.
    Mesh { file: PathBuf, vertices: Vec<[f64; 3]> },
}

impl Shape {
    pub fn mujoco_type(&self) -> &'static str {
        match self {
            Shape::Box { .. } => "box",
            Shape::Cylinder { .. } => "cylinder",
            Shape::Capsule { .. } => "capsule",
            Shape::Sphere { .. } => "sphere",
            Shape::Mesh { .. } => "mesh",
        }
    }

    /// The lowest point (z) of the shape placed at `pose`.
    pub fn lowest_z(&self, pose: &Isometry3<f64>) -> f64 {
        let r = pose.rotation.to_rotation_matrix();
        let axis_z = r[(2, 2)].abs();
        // A cylinder's disc of radius r tilted off the vertical reaches r * sin(tilt) down.
        let disc = |radius: f64| radius * (1.0 - axis_z * axis_z).max(0.0).sqrt();
        let z = pose.translation.z;
        match self {
            Shape::Box { half } => {
                let reach: f64 = (0..3).map(|k| r[(2, k)].abs() * half[k]).sum();
                z - reach
            }
            Shape::Cylinder { radius, half_length } => z - axis_z * half_length - disc(*radius),
            Shape::Capsule { radius, half_length } => z - axis_z * half_length - radius,
            Shape::Sphere { radius } => z - radius,
            Shape::Mesh { vertices, .. } => vertices.iter().map(|v| (pose * Point3::new(v[0], v[1], v[2])).z).fold(f64::INFINITY, f64::min),
        }
    }

    /// The highest point (z) of the shape placed at `pose`.
    pub fn highest_z(&self, pose: &Isometry3<f64>) -> f64 {
        // Turned upside down, the highest point is the lowest.
        let flip = Isometry3::from_parts(Translation3::new(0.0, 0.0, 0.0), UnitQuaternion::from_euler_angles(std::f64::consts::PI, 0.0, 0.0));
        -self.lowest_z(&(flip * pose))
    }
}

/// URDF `rpy` (fixed axes X, Y, Z) as a rotation.
pub fn rpy_rotation(rpy: [f64; 3]) -> UnitQuaternion<f64> {
    UnitQuaternion::from_euler_angles(rpy[0], rpy[1], rpy[2])
}

/// A URDF `<origin>` as a pose.
pub fn origin_pose(origin: &urdf_rs::Pose) -> Isometry3<f64> {
    Isometry3::from_parts(Translation3::new(origin.xyz[0], origin.xyz[1], origin.xyz[2]), rpy_rotation(origin.rpy.0))
}

fn joint_type_name(t: &urdf_rs::JointType) -> &'static str {
    use urdf_rs::JointType::*;
    match t {
        Revolute => "revolute",
        Continuous => "continuous",
        Prismatic => "prismatic",
        Fixed => "fixed",
        Floating => "floating",
        Planar => "planar",
        Spherical => "spherical",
    }
}

fn joint_element(j: &urdf_rs::Joint) -> String {
    format!("joint '{}' ({})", j.name, joint_type_name(&j.joint_type))
}

/// The link a URDF calls `world` is the world frame, not a part of the robot.
pub const WORLD_LINK: &str = "world";

/// Reads and merges a URDF. `packages` resolves `package://NAME/` (see `package.rs`).
///
/// # Errors
/// [`RobotError`] naming the file and the element: unreadable or malformed XML, a joint naming
/// a missing link, a cycle, two trees, a moving joint other than the base's, non-physical
/// inertials, degenerate geometry, meshes that are missing or not STL/OBJ, no mass at all.
pub fn read(path: &Path, packages: &[(String, PathBuf)]) -> Result<RigidRobot, RobotError> {
    let text = crate::files::read_text(path, "URDF", MAX_URDF_BYTES)?;
    // urdf-rs's messages quote the XML parser over several lines; the first says what is wrong.
    let urdf = urdf_rs::read_from_string(&text).map_err(|e| RobotError::Parse {
        path: path.to_path_buf(),
        message: e.to_string().lines().map(str::trim).filter(|l| !l.is_empty()).collect::<Vec<_>>().join("; "),
    })?;
    let base_dir = path.parent().map(|p| if p.as_os_str().is_empty() { Path::new(".") } else { p }).unwrap_or(Path::new("."));
    let err = |element: String, rule: String| RobotError::element(path, element, rule);

    // --- the tree: every joint names two links, every link has at most one parent ---
    let mut link_index: HashMap<&str, usize> = HashMap::new();
    for (i, l) in urdf.links.iter().enumerate() {
        if link_index.insert(l.name.as_str(), i).is_some() {
            return Err(err(format!("link '{}'", l.name), "a second link of this name (link names must be unique)".into()));
        }
    }
    if urdf.links.is_empty() {
        return Err(err(format!("robot '{}'", urdf.name), "has no link".into()));
    }
    let mut joint_names = std::collections::HashSet::new();
    let mut parent_joint: Vec<Option<usize>> = vec![None; urdf.links.len()];
    let mut children: Vec<Vec<usize>> = vec![Vec::new(); urdf.links.len()];
    for (ji, j) in urdf.joints.iter().enumerate() {
        if !joint_names.insert(j.name.as_str()) {
            return Err(err(joint_element(j), "a second joint of this name (joint names must be unique)".into()));
        }
        let parent = *link_index
            .get(j.parent.link.as_str())
            .ok_or_else(|| err(joint_element(j), format!("its parent link '{}' is not a link of this URDF", j.parent.link)))?;
        let child = *link_index
            .get(j.child.link.as_str())
            .ok_or_else(|| err(joint_element(j), format!("its child link '{}' is not a link of this URDF", j.child.link)))?;
        if parent == child {
            return Err(err(joint_element(j), format!("joins link '{}' to itself (a cycle)", j.parent.link)));
        }
        if let Some(other) = parent_joint[child] {
            return Err(err(
                joint_element(j),
                format!("link '{}' already has the parent joint '{}' (a link has one parent: two make a cycle or a graph that is not a tree)", j.child.link, urdf.joints[other].name),
            ));
        }
        parent_joint[child] = Some(ji);
        children[parent].push(ji);
    }
    // A cycle: walking up from some link never ends.
    for start in 0..urdf.links.len() {
        let mut at = start;
        for _ in 0..=urdf.links.len() {
            match parent_joint[at] {
                Some(j) => at = link_index[urdf.joints[j].parent.link.as_str()],
                None => break,
            }
        }
        if let Some(first) = parent_joint[at] {
            // `at` lies on the cycle: collect its joints once round.
            let mut names = vec![urdf.joints[first].name.clone()];
            let mut l = link_index[urdf.joints[first].parent.link.as_str()];
            while l != at {
                let j = parent_joint[l].expect("on the cycle");
                names.push(urdf.joints[j].name.clone());
                l = link_index[urdf.joints[j].parent.link.as_str()];
            }
            names.reverse();
            let list = names.iter().map(|n| format!("'{n}'")).collect::<Vec<_>>().join(", ");
            return Err(err(format!("joints {list}"), "form a cycle (the links of a URDF form a tree)".into()));
        }
    }
    let roots: Vec<usize> = (0..urdf.links.len()).filter(|&l| parent_joint[l].is_none()).collect();
    if roots.len() > 1 {
        let names = roots.iter().map(|&l| format!("'{}'", urdf.links[l].name)).collect::<Vec<_>>().join(", ");
        return Err(err(
            format!("link '{}'", urdf.links[roots[1]].name),
            format!("no joint connects it to link '{}' (a URDF robot is one tree of links; the roots are {names})", urdf.links[roots[0]].name),
        ));
    }
    let root = roots[0];

    // --- the base: the root, or the one child of a `world` root ---
    let mut notes = Vec::new();
    let base = if urdf.links[root].name == WORLD_LINK {
        let world = &urdf.links[root];
        if !world.collision.is_empty() || world.inertial.mass.value != 0.0 {
            return Err(err(format!("link '{WORLD_LINK}'"), "carries collision geometry or mass, but in URDF 'world' is the world frame".into()));
        }
        let [j] = children[root].as_slice() else {
            return Err(err(format!("link '{WORLD_LINK}'"), format!("has {} child joints; nudge attaches one base link to the world", children[root].len())));
        };
        let joint = &urdf.joints[*j];
        use urdf_rs::JointType::*;
        match joint.joint_type {
            Fixed | Floating => {}
            Planar => {
                let a = Vector3::from(joint.axis.xyz.0);
                if !(a.norm() > 0.0) || (a.normalize().z.abs() - 1.0).abs() > 1e-9 {
                    return Err(err(joint_element(joint), format!("moves in the plane normal to axis {} {} {}; a nudge robot moves in the floor plane (axis 0 0 1)", a.x, a.y, a.z)));
                }
            }
            _ => {
                return Err(err(
                    joint_element(joint),
                    "attaches the base to the world with a moving joint; nudge's planar joints move the robot, so the base joint must be fixed, floating or planar".into(),
                ))
            }
        }
        let r = joint.origin.rpy.0;
        if r[0].abs() > 1e-12 || r[1].abs() > 1e-12 {
            return Err(err(joint_element(joint), format!("its origin tilts the base (rpy {} {} {}); a nudge robot stands level: tilt its links instead", r[0], r[1], r[2])));
        }
        notes.push(format!(
            "joint '{}' ({}) from the world to the base: replaced by robot_x, robot_y, robot_yaw; its origin is not used (the scene's start keyframe places the robot, the height is set below)",
            joint.name,
            joint_type_name(&joint.joint_type)
        ));
        link_index[joint.child.link.as_str()]
    } else {
        root
    };

    // --- merge the fixed-joint links into the base frame, depth first, in file order ---
    let mut links = Vec::new();
    let mut geoms = Vec::new();
    let mut merged_joints = Vec::new();
    let mut names_taken = std::collections::HashSet::new();
    let mut stack = vec![(base, Isometry3::identity(), None)];
    let mut visuals = 0;
    while let Some((li, pose, joint)) = stack.pop() {
        let link = &urdf.links[li];
        if let Some(j) = joint {
            merged_joints.push((j, link.name.clone()));
        }
        visuals += link.visual.len();
        links.push(Link { name: link.name.clone(), pose, inertial: link_inertial(path, link, &pose)? });
        let rgba = link_rgba(&urdf, link);
        for (k, c) in link.collision.iter().enumerate() {
            let element = format!("link '{}' collision {}", link.name, k + 1);
            check_finite_origin(path, &element, &c.origin)?;
            let shape = collision_shape(path, &element, &c.geometry, base_dir, packages)?;
            if matches!(shape, Shape::Capsule { .. }) && !notes.iter().any(|n: &String| n.starts_with("capsule")) {
                notes.push("capsule length read as MuJoCo's URDF loader reads it: the length of the cylinder part, between the two sphere centres".into());
            }
            let wanted = match &c.name {
                Some(n) if !n.is_empty() => format!("robot_{n}"),
                _ if link.collision.len() == 1 => format!("robot_{}", link.name),
                _ => format!("robot_{}_{}", link.name, k + 1),
            };
            let mut name = wanted.clone();
            let mut n = 2;
            while !names_taken.insert(name.clone()) {
                name = format!("{wanted}_{n}");
                n += 1;
            }
            geoms.push(Geom { name, element, pose: pose * origin_pose(&c.origin), shape, rgba });
        }
        // Reversed so that the stack pops the children in file order.
        for &ji in children[li].iter().rev() {
            let j = &urdf.joints[ji];
            if j.joint_type != urdf_rs::JointType::Fixed {
                let rule = match j.joint_type {
                    urdf_rs::JointType::Floating | urdf_rs::JointType::Planar => "a floating or planar joint is taken only between the link 'world' and the base".to_string(),
                    _ => "a nudge robot is one rigid body: only fixed joints are merged into it (fix this joint in the URDF, or leave the moving part out)".to_string(),
                };
                return Err(err(joint_element(j), rule));
            }
            check_finite_origin(path, &joint_element(j), &j.origin)?;
            stack.push((link_index[j.child.link.as_str()], pose * origin_pose(&j.origin), Some(j.name.clone())));
        }
    }
    if geoms.is_empty() {
        return Err(err(format!("robot '{}'", urdf.name), "no link has collision geometry (a pusher needs something to push with)".into()));
    }
    if links.iter().all(|l| l.inertial.is_none()) {
        return Err(err(format!("robot '{}'", urdf.name), "no link has an <inertial> with a mass (the robot's mass sets how it pushes)".into()));
    }
    if visuals > 0 {
        notes.push(format!("{visuals} <visual> element(s) not imported (collision geometry is drawn instead, in the link's visual colour)"));
    }
    Ok(RigidRobot { name: urdf.name.clone(), base: urdf.links[base].name.clone(), links, geoms, merged_joints, notes })
}

impl RigidRobot {
    /// The whole body's inertial (None when no link has mass).
    pub fn inertial(&self) -> Option<Inertial> {
        Inertial::combine(&self.links.iter().filter_map(|l| l.inertial).collect::<Vec<_>>())
    }

    /// Whether the MJCF needs `<asset>` (a mesh), so a top-level include.
    pub fn has_meshes(&self) -> bool {
        self.geoms.iter().any(|g| matches!(g.shape, Shape::Mesh { .. }))
    }
}

fn check_finite_origin(path: &Path, element: &str, o: &urdf_rs::Pose) -> Result<(), RobotError> {
    if o.xyz.iter().chain(o.rpy.iter()).any(|x| !x.is_finite()) {
        return Err(RobotError::element(path, element, format!("origin xyz {:?} rpy {:?} is not finite", o.xyz.0, o.rpy.0)));
    }
    Ok(())
}

/// The link's inertial in the robot frame; checked to be a body's (MuJoCo refuses others).
fn link_inertial(path: &Path, link: &urdf_rs::Link, pose: &Isometry3<f64>) -> Result<Option<Inertial>, RobotError> {
    let element = format!("link '{}' inertial", link.name);
    let i = &link.inertial;
    let m = i.mass.value;
    let t = &i.inertia;
    let local = Matrix3::new(t.ixx, t.ixy, t.ixz, t.ixy, t.iyy, t.iyz, t.ixz, t.iyz, t.izz);
    if !m.is_finite() || m < 0.0 || local.iter().any(|x| !x.is_finite()) {
        return Err(RobotError::element(path, element, format!("mass {m} and inertia must be finite, the mass at least 0")));
    }
    check_finite_origin(path, &element, &i.origin)?;
    if m == 0.0 {
        return Ok(None);
    }
    let moments = SymmetricEigen::new(local).eigenvalues;
    let (a, b, c) = (moments[0], moments[1], moments[2]);
    let tol = 1e-12 * (a.abs() + b.abs() + c.abs()).max(f64::MIN_POSITIVE);
    if a < -tol || b < -tol || c < -tol || a + b < c - tol || a + c < b - tol || b + c < a - tol {
        return Err(RobotError::element(
            path,
            element,
            format!("the principal moments {a:e}, {b:e}, {c:e} are not a body's (each at least 0 and none larger than the other two together)"),
        ));
    }
    let frame = pose * origin_pose(&i.origin);
    let r = frame.rotation.to_rotation_matrix().into_inner();
    Ok(Some(Inertial { mass: m, com: frame.translation.vector, inertia: r * local * r.transpose() }))
}

fn collision_shape(path: &Path, element: &str, g: &urdf_rs::Geometry, base_dir: &Path, packages: &[(String, PathBuf)]) -> Result<Shape, RobotError> {
    let bad = |what: String| RobotError::element(path, element, what);
    let positive = |x: f64| x.is_finite() && x > 0.0;
    Ok(match g {
        urdf_rs::Geometry::Box { size } => {
            if !size.iter().all(|&s| positive(s)) {
                return Err(bad(format!("box size {} {} {} must be positive", size[0], size[1], size[2])));
            }
            Shape::Box { half: [size[0] / 2.0, size[1] / 2.0, size[2] / 2.0] }
        }
        urdf_rs::Geometry::Cylinder { radius, length } => {
            if !positive(*radius) || !positive(*length) {
                return Err(bad(format!("cylinder radius {radius} and length {length} must be positive")));
            }
            Shape::Cylinder { radius: *radius, half_length: length / 2.0 }
        }
        urdf_rs::Geometry::Capsule { radius, length } => {
            if !positive(*radius) || !positive(*length) {
                return Err(bad(format!("capsule radius {radius} and length {length} must be positive")));
            }
            Shape::Capsule { radius: *radius, half_length: length / 2.0 }
        }
        urdf_rs::Geometry::Sphere { radius } => {
            if !positive(*radius) {
                return Err(bad(format!("sphere radius {radius} must be positive")));
            }
            Shape::Sphere { radius: *radius }
        }
        urdf_rs::Geometry::Mesh { filename, scale } => {
            let scale = scale.map(|s| s.0).unwrap_or([1.0; 3]);
            if !scale.iter().all(|s| s.is_finite() && *s != 0.0) {
                return Err(bad(format!("mesh scale {} {} {} must be finite and non-zero", scale[0], scale[1], scale[2])));
            }
            let mesh_element = format!("{element} mesh");
            let file = package::resolve(filename, base_dir, packages).map_err(|message| RobotError::Mesh { path: path.to_path_buf(), element: mesh_element.clone(), message })?;
            let raw = mesh::read_vertices(&file).map_err(|message| RobotError::Mesh { path: path.to_path_buf(), element: mesh_element, message })?;
            let vertices = raw.iter().map(|v| [f64::from(v[0]) * scale[0], f64::from(v[1]) * scale[1], f64::from(v[2]) * scale[2]]).collect();
            Shape::Mesh { file, vertices }
        }
    })
}

/// The colour of the link's first visual: its material's own, or the robot-level material it
/// names.
fn link_rgba(urdf: &urdf_rs::Robot, link: &urdf_rs::Link) -> Option<[f64; 4]> {
    let material = link.visual.iter().find_map(|v| v.material.as_ref())?;
    let color = material.color.as_ref().or_else(|| urdf.materials.iter().find(|m| m.name == material.name).and_then(|m| m.color.as_ref()))?;
    let c = color.rgba.0;
    c.iter().all(|x| x.is_finite() && (0.0..=1.0).contains(x)).then_some(c)
}

#[cfg(test)]
mod tests {
    use super::*;
    use nalgebra::Rotation3;

    #[test]
    fn rpy_is_roll_pitch_yaw_about_the_fixed_axes() {
        let (r, p, y) = (0.3, -0.7, 1.9);
        let expected = Rotation3::from_axis_angle(&Vector3::z_axis(), y) * Rotation3::from_axis_angle(&Vector3::y_axis(), p) * Rotation3::from_axis_angle(&Vector3::x_axis(), r);
        assert!((rpy_rotation([r, p, y]).to_rotation_matrix().into_inner() - expected.into_inner()).abs().max() < 1e-15);
    }

    #[test]
    fn combining_two_point_masses_gives_the_parallel_axis_inertia() {
        let part = |x: f64| Inertial { mass: 1.0, com: Vector3::new(x, 0.0, 0.0), inertia: Matrix3::zeros() };
        let all = Inertial::combine(&[part(-1.0), part(1.0)]).unwrap();
        assert_eq!(all.mass, 2.0);
        assert_eq!(all.com, Vector3::zeros());
        assert_eq!(all.inertia, Matrix3::from_diagonal(&Vector3::new(0.0, 2.0, 2.0)));
        assert!(Inertial::combine(&[]).is_none());
    }

    #[test]
    fn lowest_and_highest_points_of_tilted_shapes() {
        let at = |z: f64, rpy: [f64; 3]| Isometry3::from_parts(Translation3::new(0.0, 0.0, z), rpy_rotation(rpy));
        let b = Shape::Box { half: [0.1, 0.2, 0.3] };
        assert!((b.lowest_z(&at(1.0, [0.0; 3])) - 0.7).abs() < 1e-12);
        assert!((b.highest_z(&at(1.0, [0.0; 3])) - 1.3).abs() < 1e-12);
        let lying = at(0.0, [std::f64::consts::FRAC_PI_2, 0.0, 0.0]);
        assert!((Shape::Cylinder { radius: 0.05, half_length: 0.2 }.lowest_z(&lying) + 0.05).abs() < 1e-12);
        assert!((Shape::Capsule { radius: 0.05, half_length: 0.2 }.lowest_z(&at(0.0, [0.0; 3])) + 0.25).abs() < 1e-12);
    }
}
