//! Reading a [`Scene`] out of a compiled MuJoCo model: the conventions, checked element by
//! element (built with the `mujoco` feature).

use super::mjcf::{self, ModelView};
use super::{footprint, Object, ObjectJoints, Obstacle, PhysicalProperties, Region, Robot, RobotDrive, Scene, SceneError, ShapeKind};
use super::{geom_type_name, robot_pose_from_qpos, MAX_TIMESTEP, MIN_TIMESTEP, OBJECT_OBSTACLE_CONTACT, PLANNER_PARAMS};
use crate::geometry::{yaw_of_quat, Pose2};
use mujoco_rs::mujoco_c as ffi;
use mujoco_rs::prelude::MjModel;
use std::path::Path;
use std::sync::Arc;

const JNT_FREE: i32 = ffi::mjtJoint::mjJNT_FREE as i32;
const JNT_SLIDE: i32 = ffi::mjtJoint::mjJNT_SLIDE as i32;
const JNT_HINGE: i32 = ffi::mjtJoint::mjJNT_HINGE as i32;
// MuJoCo's geom types, once for the scene reader and the footprints.
pub(crate) const GEOM_PLANE: i32 = ffi::mjtGeom::mjGEOM_PLANE as i32;
pub(crate) const GEOM_SPHERE: i32 = ffi::mjtGeom::mjGEOM_SPHERE as i32;
pub(crate) const GEOM_CYLINDER: i32 = ffi::mjtGeom::mjGEOM_CYLINDER as i32;
pub(crate) const GEOM_BOX: i32 = ffi::mjtGeom::mjGEOM_BOX as i32;
pub(crate) const GEOM_CAPSULE: i32 = ffi::mjtGeom::mjGEOM_CAPSULE as i32;
pub(crate) const GEOM_ELLIPSOID: i32 = ffi::mjtGeom::mjGEOM_ELLIPSOID as i32;
pub(crate) const GEOM_MESH: i32 = ffi::mjtGeom::mjGEOM_MESH as i32;
const TRN_JOINT: i32 = ffi::mjtTrn::mjTRN_JOINT as i32;

impl SceneError {
    fn convention(path: &Path, element: impl Into<String>, rule: impl Into<String>) -> Self {
        SceneError::Convention { path: path.to_path_buf(), element: element.into(), rule: rule.into() }
    }
}

/// A compiled scene: what was read from it, and the compiled MuJoCo model (shared read-only),
/// which only the scene reader and the MuJoCo bridge look at.
#[derive(Clone)]
pub struct LoadedScene {
    pub(crate) model: Arc<MjModel>,
    pub scene: Arc<Scene>,
}

/// Compiles and checks a scene file.
///
/// # Errors
/// [`SceneError`] for an unreadable file, a MuJoCo compile error or warning, or any broken
/// convention (each naming the element and the rule).
pub fn load(path: &Path) -> Result<LoadedScene, SceneError> {
    let model = mjcf::compile(path)?;
    let scene = read_scene(path, &model)?;
    Ok(LoadedScene { model: Arc::new(model), scene: Arc::new(scene) })
}

/// Reads the conventions out of an already compiled model (which may carry physics overrides).
pub fn read_scene(path: &Path, model: &MjModel) -> Result<Scene, SceneError> {
    let v = ModelView::new(model);
    let err = |element: String, rule: &str| SceneError::convention(path, element, rule);

    // --- robot ---
    let robot_body = (1..v.nbody())
        .find(|&b| v.body_name(b) == "robot")
        .ok_or_else(|| err("worldbody".into(), "there is no body named 'robot' (nudge scene v1 needs one)"))?;
    if v.body_parent(robot_body)[0] != 0 {
        return Err(err("body 'robot'".into(), "must be a direct child of worldbody"));
    }
    let q = v.body_quat(robot_body);
    if (q[0] - 1.0).abs() > 1e-9 || q[1].abs() > 1e-9 || q[2].abs() > 1e-9 || q[3].abs() > 1e-9 {
        return Err(err(
            "body 'robot'".into(),
            "must carry no rotation of its own (its joint axes are the world axes; give a start yaw in the 'start' keyframe)",
        ));
    }
    let (jadr, jnum) = (v.body_jntadr(robot_body)[0] as usize, v.body_jntnum(robot_body)[0] as usize);
    let expected = [("robot_x", JNT_SLIDE, [1.0, 0.0, 0.0]), ("robot_y", JNT_SLIDE, [0.0, 1.0, 0.0]), ("robot_yaw", JNT_HINGE, [0.0, 0.0, 1.0])];
    let names: Vec<String> = (jadr..jadr + jnum).map(|j| v.jnt_name(j)).collect();
    if jnum != 3 || names.iter().zip(expected.iter()).any(|(n, e)| n != e.0) {
        return Err(err(
            "body 'robot'".into(),
            &format!("must have exactly the joints robot_x, robot_y, robot_yaw in this order (found: {})", names.join(", ")),
        ));
    }
    let mut robot_qpos = [0usize; 3];
    let mut robot_dof = [0usize; 3];
    for (k, (name, kind, axis)) in expected.iter().enumerate() {
        let j = jadr + k;
        let a = v.jnt_axis(j);
        if v.jnt_type(j)[0] != *kind || (0..3).any(|i| (a[i] - axis[i]).abs() > 1e-9) {
            let what = if *kind == JNT_SLIDE { "slide" } else { "hinge" };
            return Err(err(format!("joint '{name}'"), &format!("must be a {what} joint with axis {} {} {}", axis[0], axis[1], axis[2])));
        }
        if *kind == JNT_HINGE && v.jnt_pos(j).iter().any(|p| p.abs() > 1e-9) {
            return Err(err(format!("joint '{name}'"), "must turn about the body origin (pos 0 0 0)"));
        }
        robot_qpos[k] = v.jnt_qposadr(j)[0] as usize;
        robot_dof[k] = v.jnt_dofadr(j)[0] as usize;
    }
    let mut actuators = [0usize; 3];
    let mut limits = [[0.0; 2]; 3];
    let mut drive = RobotDrive::default();
    for (k, act_name) in ["robot_vx", "robot_vy", "robot_vyaw"].iter().enumerate() {
        let a = (0..v.nu())
            .find(|&a| v.actuator_name(a) == *act_name)
            .ok_or_else(|| err("actuator".into(), &format!("there is no actuator named '{act_name}'")))?;
        let joint = jadr + k;
        if v.actuator_trntype(a)[0] != TRN_JOINT || v.actuator_trnid(a)[0] as usize != joint {
            return Err(err(format!("actuator '{act_name}'"), &format!("must act on joint '{}'", expected[k].0)));
        }
        let kv = v.actuator_gainprm(a)[0];
        let bias = v.actuator_biasprm(a);
        if !(kv > 0.0) || bias[1] != 0.0 || (bias[2] + kv).abs() > 1e-12 * kv.max(1.0) {
            return Err(err(format!("actuator '{act_name}'"), "must be a velocity actuator (<velocity kv=...>)"));
        }
        if !v.actuator_ctrllimited(a)[0] {
            return Err(err(format!("actuator '{act_name}'"), "needs a ctrlrange: it is the robot's velocity limit"));
        }
        let r = v.actuator_ctrlrange(a);
        if !(r[0] < 0.0 && r[1] > 0.0) {
            return Err(err(format!("actuator '{act_name}'"), "ctrlrange must contain 0 (it is a velocity range)"));
        }
        actuators[k] = a;
        limits[k] = [r[0], r[1]];
        drive.gain[k] = kv;
        drive.force_range[k] = if v.actuator_forcelimited(a)[0] { [v.actuator_forcerange(a)[0], v.actuator_forcerange(a)[1]] } else { [f64::NEG_INFINITY, f64::INFINITY] };
        drive.damping[k] = v.dof_damping(robot_dof[k])[0];
    }
    // A plan's `ctrl` is the model's whole control vector: replaying clients set it as is.
    if v.nu() != 3 || actuators != [0, 1, 2] {
        return Err(err(
            "actuator".into(),
            "the model's actuators must be exactly robot_vx, robot_vy, robot_vyaw in this order (a plan's ctrl is the whole control vector)",
        ));
    }

    // --- geoms: robot, objects, floors, obstacles ---
    let colliding = |g: usize| v.geom_contype(g)[0] != 0 || v.geom_conaffinity(g)[0] != 0;
    let root_of_geom = |g: usize| v.body_root(v.geom_body(g)[0] as usize)[0] as usize;
    let subtree_has_joints = |root: usize| (0..v.nbody()).any(|b| v.body_root(b)[0] as usize == root && v.body_jntnum(b)[0] > 0);

    let floors: Vec<usize> = (0..v.ngeom()).filter(|&g| v.geom_type(g)[0] == GEOM_PLANE).collect();
    if floors.is_empty() {
        return Err(err("worldbody".into(), "there is no plane geom (the floor)"));
    }
    let robot_geoms: Vec<usize> = (0..v.ngeom()).filter(|&g| root_of_geom(g) == robot_body && colliding(g)).collect();
    if robot_geoms.is_empty() {
        return Err(err("body 'robot'".into(), "has no colliding geom"));
    }
    for &g in &robot_geoms {
        for &f in &floors {
            if v.geom_contype(g)[0] & v.geom_conaffinity(f)[0] != 0 || v.geom_contype(f)[0] & v.geom_conaffinity(g)[0] != 0 {
                return Err(err(
                    v.geom_label(g),
                    &format!("robot geoms must not collide with the floor {} (set contype/conaffinity so that neither's contype meets the other's conaffinity)", v.geom_label(f)),
                ));
            }
        }
    }
    let (robot_center, robot_half) = bounding_box(&v, &robot_geoms, robot_body);
    let push_face = robot_geoms
        .iter()
        .map(|&g| bounding_box(&v, &[g], robot_body))
        .filter(|(c, h)| c[1] - h[1] <= 0.0 && 0.0 <= c[1] + h[1])
        .map(|(c, h)| c[0] + h[0])
        .fold(f64::NAN, f64::max);
    let push_face = if push_face.is_finite() { push_face } else { robot_center[0] + robot_half[0] };

    // --- objects ---
    let mut objects = Vec::new();
    for b in 1..v.nbody() {
        if b == robot_body || v.body_parent(b)[0] != 0 || !subtree_has_joints(b) {
            continue;
        }
        let name = v.body_name(b);
        let element = if name.is_empty() { format!("body #{b}") } else { format!("body '{name}'") };
        if name.is_empty() {
            return Err(err(element, "a movable object needs a name (goals refer to it as goal_<name>)"));
        }
        if (0..v.nbody()).any(|c| c != b && v.body_root(c)[0] as usize == b && v.body_jntnum(c)[0] > 0) {
            return Err(err(element, "joints are allowed only on the object's own body, not on its child bodies"));
        }
        let (jadr, jnum) = (v.body_jntadr(b)[0] as usize, v.body_jntnum(b)[0] as usize);
        let joints = classify_object_joints(&v, jadr, jnum).map_err(|rule| err(element.clone(), &rule))?;
        let geoms: Vec<usize> = (0..v.ngeom()).filter(|&g| root_of_geom(g) == b && colliding(g)).collect();
        if geoms.is_empty() {
            return Err(err(element, "a movable object needs at least one colliding geom"));
        }
        let (_, half) = bounding_box(&v, &geoms, b);
        let friction = object_floor_friction(&v, &geoms, &floors);
        let shape = match v.geom_type(geoms[0])[0] {
            t if geoms.len() > 1 && geoms.iter().any(|&g| v.geom_type(g)[0] != t) => ShapeKind::Other,
            GEOM_BOX => ShapeKind::Box,
            GEOM_CYLINDER | GEOM_CAPSULE => ShapeKind::Cylinder,
            GEOM_SPHERE => ShapeKind::Sphere,
            _ => ShapeKind::Other,
        };
        let qpos_adr = v.jnt_qposadr(jadr)[0] as usize;
        let dof_adr = v.jnt_dofadr(jadr)[0] as usize;
        let (nq, nv) = match joints {
            ObjectJoints::Free => (7, 6),
            ObjectJoints::Planar => (4, 4),
        };
        objects.push(Object {
            name,
            body: b,
            joints,
            qpos_adr,
            nq,
            dof_adr,
            nv,
            geoms,
            origin: [v.body_pos(b)[0], v.body_pos(b)[1]],
            yaw0: yaw_of_quat(v.body_quat(b)),
            properties: PhysicalProperties { mass: v.body_subtreemass(b)[0], friction, half_extents: half, shape },
            goal: None,
        });
    }

    // --- sites: workspace and goals ---
    let mut workspace = None;
    for s in 0..v.nsite() {
        let name = v.site_name(s);
        if name == "workspace" {
            if v.site_body(s)[0] != 0 {
                return Err(err("site 'workspace'".into(), "must be a site of worldbody"));
            }
            if v.site_type(s)[0] != GEOM_BOX {
                return Err(err("site 'workspace'".into(), "must be a box site (its x-y rectangle bounds the workspace)"));
            }
            workspace = Some(site_region(&v, s));
        } else if let Some(target) = name.strip_prefix("goal_") {
            let element = format!("site '{name}'");
            if v.site_body(s)[0] != 0 {
                return Err(err(element, "goal sites must be sites of worldbody"));
            }
            let Some(o) = objects.iter_mut().find(|o| o.name == target) else {
                return Err(err(element, &format!("names no movable object '{target}'")));
            };
            if o.goal.is_some() {
                return Err(err(element, "a second goal for the same object"));
            }
            let t = v.site_type(s)[0];
            if t != GEOM_BOX && t != GEOM_SPHERE && t != GEOM_CYLINDER {
                return Err(err(element, "a goal site must be a sphere, cylinder (disc of radius size[0]) or box (rectangle)"));
            }
            o.goal = Some(site_region(&v, s));
        }
    }
    let workspace = workspace.ok_or_else(|| err("worldbody".into(), "there is no box site named 'workspace'"))?;

    // --- obstacles ---
    let object_bodies: Vec<usize> = objects.iter().map(|o| o.body).collect();
    let mut obstacles = Vec::new();
    for g in 0..v.ngeom() {
        let root = root_of_geom(g);
        if v.geom_type(g)[0] == GEOM_PLANE || !colliding(g) || root == robot_body || object_bodies.contains(&root) {
            continue;
        }
        let pose = static_geom_pose(&v, g);
        obstacles.push(Obstacle {
            geom: g,
            name: v.geom_name(g),
            kind: geom_type_name(v.geom_type(g)[0]).to_string(),
            pose,
            size: [v.geom_size(g)[0], v.geom_size(g)[1], v.geom_size(g)[2]],
        });
    }

    // A static obstacle whose contype/conaffinity bits never meet the robot's is passed through
    // by the robot (and the planner plans through it), while objects stop at it.
    let meets = |a: usize, b: usize| v.geom_contype(a)[0] & v.geom_conaffinity(b)[0] != 0 || v.geom_contype(b)[0] & v.geom_conaffinity(a)[0] != 0;
    let object_geoms: Vec<usize> = objects.iter().flat_map(|o| o.geoms.iter().copied()).collect();
    let warnings: Vec<String> = obstacles
        .iter()
        .filter(|o| v.npair() == 0 && !robot_geoms.iter().any(|&r| meets(r, o.geom)) && object_geoms.iter().any(|&g| meets(g, o.geom)))
        .map(|o| format!("static obstacle {}: the robot cannot collide with it (no contype/conaffinity bit in common with the robot's geoms), so the robot passes through it while objects stop at it", v.geom_label(o.geom)))
        .collect();

    // --- nudge settings in <custom> ---
    let mut object_obstacle_contact = true;
    for i in 0..v.nnumeric() {
        let name = v.numeric_name(i);
        if name == OBJECT_OBSTACLE_CONTACT {
            object_obstacle_contact = match v.numeric_data(i) {
                [x] if *x == 0.0 => false,
                [x] if *x == 1.0 => true,
                other => return Err(err(format!("numeric '{name}'"), &format!("data must be one value, 0 (objects may not touch static obstacles) or 1 (they may), got {other:?}"))),
            };
        } else if name.starts_with("nudge_") {
            return Err(err(format!("numeric '{name}'"), &format!("is not a nudge setting (the numeric nudge setting is {OBJECT_OBSTACLE_CONTACT}; a typo would be silently ignored)")));
        }
    }
    let mut planner_defaults = Vec::new();
    for i in 0..v.ntext() {
        let name = v.text_name(i);
        if name == PLANNER_PARAMS {
            planner_defaults = v.text_data(i).split_whitespace().map(str::to_string).collect();
            if let Some(bad) = planner_defaults.iter().find(|p| !p.contains('=') || p.starts_with('=')) {
                return Err(err(format!("text '{name}'"), &format!("data must be KEY=VALUE items separated by spaces, got '{bad}'")));
            }
        } else if name.starts_with("nudge_") {
            return Err(err(format!("text '{name}'"), &format!("is not a nudge setting (the text nudge setting is {PLANNER_PARAMS}; a typo would be silently ignored)")));
        }
    }

    // --- start ---
    let (start_source, start_qpos) = match (0..v.nkey()).find(|&k| v.key_name(k) == "start") {
        Some(k) => {
            if v.key_qvel(k).iter().any(|&x| x != 0.0) {
                return Err(err("keyframe 'start'".into(), "qvel must be zero: a start state is at rest"));
            }
            ("keyframe 'start'".to_string(), v.key_qpos(k).to_vec())
        }
        None => ("qpos0".to_string(), v.qpos0().to_vec()),
    };
    if let Some(i) = start_qpos.iter().position(|x| !x.is_finite()) {
        return Err(err(start_source.clone(), &format!("qpos[{i}] is not finite ({})", start_qpos[i])));
    }
    let start_robot = robot_pose_from_qpos(robot_qpos, [v.body_pos(robot_body)[0], v.body_pos(robot_body)[1]], &start_qpos);
    let start_objects = objects.iter().map(|o| o.pose_from_qpos(&start_qpos)).collect();
    let signature = robot_signature(&v, robot_body, &robot_geoms, &actuators);

    let timestep = v.m.opt.timestep;
    if !(MIN_TIMESTEP..=MAX_TIMESTEP).contains(&timestep) {
        return Err(err("option".into(), &format!("timestep {timestep} s is outside [{MIN_TIMESTEP}, {MAX_TIMESTEP}] s (finer makes every action take millions of steps, coarser breaks contact)")));
    }

    let robot = Robot {
        body: robot_body,
        qpos: robot_qpos,
        dof: robot_dof,
        actuators,
        velocity_limits: limits,
        origin: [v.body_pos(robot_body)[0], v.body_pos(robot_body)[1], v.body_pos(robot_body)[2]],
        geoms: robot_geoms,
        half_extents: robot_half,
        bbox_center: robot_center,
        push_face,
        signature,
        drive,
        mass: v.body_subtreemass(robot_body)[0],
    };
    let shapes = footprint::SceneShapes::new(&v, &robot, &objects, &obstacles);
    Ok(Scene {
        path: path.to_path_buf(),
        model_name: path.file_stem().map(|s| s.to_string_lossy().into_owned()).unwrap_or_default(),
        timestep: v.m.opt.timestep,
        robot,
        shapes,
        objects,
        obstacles,
        warnings,
        floors,
        workspace,
        object_obstacle_contact,
        planner_defaults,
        start_source,
        start_qpos,
        start_robot,
        start_objects,
        nq: v.m.nq as usize,
        nv: v.m.nv as usize,
        nu: v.m.nu as usize,
    })
}

fn classify_object_joints(v: &ModelView, jadr: usize, jnum: usize) -> Result<ObjectJoints, String> {
    let rule = "joints must be one free joint, or slide x, slide y, slide z then hinge z (slide x/y + hinge z alone gets no normal force, so no floor friction)";
    if jnum == 1 && v.jnt_type(jadr)[0] == JNT_FREE {
        return Ok(ObjectJoints::Free);
    }
    if jnum != 4 {
        return Err(rule.into());
    }
    let axes = [[1.0, 0.0, 0.0], [0.0, 1.0, 0.0], [0.0, 0.0, 1.0]];
    for (k, axis) in axes.iter().enumerate() {
        let a = v.jnt_axis(jadr + k);
        if v.jnt_type(jadr + k)[0] != JNT_SLIDE || (0..3).any(|i| (a[i] - axis[i]).abs() > 1e-9) {
            return Err(rule.into());
        }
    }
    let a = v.jnt_axis(jadr + 3);
    if v.jnt_type(jadr + 3)[0] != JNT_HINGE || a[0].abs() > 1e-9 || a[1].abs() > 1e-9 || (a[2] - 1.0).abs() > 1e-9 {
        return Err(rule.into());
    }
    if v.jnt_pos(jadr + 3).iter().any(|p| p.abs() > 1e-9) {
        return Err("the hinge z joint must turn about the body origin (pos 0 0 0)".into());
    }
    // The four joints must be consecutive in qpos for the planar pose read-out.
    let q0 = v.jnt_qposadr(jadr)[0];
    if (1..4).any(|k| v.jnt_qposadr(jadr + k)[0] != q0 + k as i32) {
        return Err(rule.into());
    }
    Ok(ObjectJoints::Planar)
}

/// Bounding box (centre, half-extents) in the body frame of `body` of the geoms' own boxes.
fn bounding_box(v: &ModelView, geoms: &[usize], body: usize) -> ([f64; 2], [f64; 2]) {
    let mut lo = [f64::INFINITY; 2];
    let mut hi = [f64::NEG_INFINITY; 2];
    for &g in geoms {
        // Child bodies without joints are welded; their geoms' frames relative to `body` need
        // the chain of body poses. Only geoms of `body` itself and welded children one level
        // down are common; compose the chain generally.
        let mut frame = Pose2::new(0.0, 0.0, 0.0);
        let mut b = v.geom_body(g)[0] as usize;
        while b != body && b != 0 {
            let bp = v.body_pos(b);
            frame = Pose2::new(bp[0], bp[1], yaw_of_quat(v.body_quat(b))).compose(&frame);
            b = v.body_parent(b)[0] as usize;
        }
        for q in v.geom_hull_points(g) {
            let p = frame.compose(&Pose2::new(q[0], q[1], 0.0));
            lo = [lo[0].min(p.x), lo[1].min(p.y)];
            hi = [hi[0].max(p.x), hi[1].max(p.y)];
        }
    }
    ([(lo[0] + hi[0]) / 2.0, (lo[1] + hi[1]) / 2.0], [(hi[0] - lo[0]) / 2.0, (hi[1] - lo[1]) / 2.0])
}

fn local_geom_pose(v: &ModelView, g: usize) -> Pose2 {
    let p = v.geom_pos(g);
    Pose2::new(p[0], p[1], yaw_of_quat(v.geom_quat(g)))
}

/// World pose of a geom that never moves (of worldbody or of a jointless body chain).
fn static_geom_pose(v: &ModelView, g: usize) -> Pose2 {
    let mut pose = local_geom_pose(v, g);
    let mut b = v.geom_body(g)[0] as usize;
    while b != 0 {
        let bp = v.body_pos(b);
        pose = Pose2::new(bp[0], bp[1], yaw_of_quat(v.body_quat(b))).compose(&pose);
        b = v.body_parent(b)[0] as usize;
    }
    pose
}

fn site_region(v: &ModelView, s: usize) -> Region {
    let p = v.site_pos(s);
    let size = v.site_size(s);
    if v.site_type(s)[0] == GEOM_BOX {
        Region::Rect { frame: Pose2::new(p[0], p[1], yaw_of_quat(v.site_quat(s))), half: [size[0], size[1]] }
    } else {
        Region::Disc { center: [p[0], p[1]], radius: size[0] }
    }
}

/// The sliding friction MuJoCo uses between the object's first geom and the floor.
fn object_floor_friction(v: &ModelView, geoms: &[usize], floors: &[usize]) -> f64 {
    let (g, f) = (geoms[0], floors[0]);
    for p in 0..v.npair() {
        let (a, b) = (v.pair_geom1(p)[0] as usize, v.pair_geom2(p)[0] as usize);
        if (a == g && b == f) || (a == f && b == g) {
            return v.pair_friction(p)[0];
        }
    }
    let (pg, pf) = (v.geom_priority(g)[0], v.geom_priority(f)[0]);
    if pg > pf {
        v.geom_friction(g)[0]
    } else if pf > pg {
        v.geom_friction(f)[0]
    } else {
        v.geom_friction(g)[0].max(v.geom_friction(f)[0])
    }
}

fn robot_signature(v: &ModelView, body: usize, geoms: &[usize], actuators: &[usize; 3]) -> String {
    use sha2::{Digest, Sha256};
    // Rounded so that a recompile of the same MJCF, or the same robot in another scene, agrees.
    let r = |x: f64| format!("{:.6}", x);
    let mut text = format!("mass {}\n", r(v.body_subtreemass(body)[0]));
    for &g in geoms {
        let (s, p, q) = (v.geom_size(g), v.geom_pos(g), v.geom_quat(g));
        text += &format!("geom {} {} {} {}\n", v.geom_type(g)[0], s.iter().map(|x| r(*x)).collect::<Vec<_>>().join(" "), p.iter().map(|x| r(*x)).collect::<Vec<_>>().join(" "), q.iter().map(|x| r(*x)).collect::<Vec<_>>().join(" "));
    }
    for &a in actuators {
        text += &format!("actuator {} {} {}\n", r(v.actuator_gainprm(a)[0]), r(v.actuator_ctrlrange(a)[0]), r(v.actuator_ctrlrange(a)[1]));
    }
    Sha256::digest(text.as_bytes()).iter().map(|b| format!("{b:02x}")).collect()
}
