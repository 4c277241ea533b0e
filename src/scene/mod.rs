//! MJCF scene -> [`Scene`]: robot, movable objects and their physical properties, static
//! obstacles, goals, workspace and start state, per the nudge scene conventions (version 1).
//!
//! The types are plain data; reading them out of MJCF (MuJoCo compiles the file) is in
//! `read.rs` and `mjcf.rs`, built with the `mujoco` feature.

mod error;
mod includes;
pub mod footprint;
#[cfg(feature = "mujoco")]
pub mod mjcf;
#[cfg(feature = "mujoco")]
mod read;
mod region;

pub use error::SceneError;
pub use includes::{included_files, SceneFile};
#[cfg(feature = "mujoco")]
pub use read::{load, read_scene, LoadedScene};
pub use region::Region;

use crate::geometry::{yaw_of_quat, Pose2};
use serde::Serialize;
use std::path::PathBuf;


/// The robot: body `robot` with joints `robot_x`, `robot_y`, `robot_yaw` and velocity actuators.
#[derive(Clone, Debug, Serialize)]
pub struct Robot {
    pub body: usize,
    /// qpos addresses of robot_x, robot_y, robot_yaw.
    pub qpos: [usize; 3],
    /// dof addresses of robot_x, robot_y, robot_yaw.
    pub dof: [usize; 3],
    /// Actuator (and ctrl) indices of robot_vx, robot_vy, robot_vyaw.
    pub actuators: [usize; 3],
    /// Velocity limits from the actuators' ctrlrange: (min, max) for vx, vy, vyaw.
    pub velocity_limits: [[f64; 2]; 3],
    /// Position of the body frame at zero joint values (the body's `pos` in the MJCF).
    pub origin: [f64; 3],
    pub geoms: Vec<usize>,
    /// Half-extents (x, y) of the bounding box of the robot's collision geoms in its frame.
    pub half_extents: [f64; 2],
    /// Centre (x, y) of that bounding box in the robot frame.
    pub bbox_center: [f64; 2],
    /// x (robot frame) of the pushing face: the front of the geoms that cross the robot's
    /// centre line y = 0 (the palm of the gripper, the rim of the disk).
    pub push_face: f64,
    /// sha256 of the robot's compiled geometry, masses and actuators: learned models record
    /// the signature of the robot they were trained for, and are used only for that robot.
    pub signature: String,
    /// How the velocity actuators drive the joints, for engines that emulate them.
    #[serde(skip)]
    pub drive: RobotDrive,
    /// Mass of the robot's subtree, kg.
    #[serde(skip)]
    pub mass: f64,
}

/// The robot's velocity actuators and joint damping, per joint (x, y, yaw): the generalized
/// force is `clamp(gain * (ctrl - qvel), force_range) - damping * qvel`.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct RobotDrive {
    /// The actuators' `kv`.
    pub gain: [f64; 3],
    /// The actuators' `forcerange` (infinite when not force-limited).
    pub force_range: [[f64; 2]; 3],
    /// The joints' `damping`.
    pub damping: [f64; 3],
}

/// How a movable object is jointed.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize)]
#[serde(rename_all = "snake_case")]
pub enum ObjectJoints {
    /// One free joint: qpos is (x, y, z, qw, qx, qy, qz).
    Free,
    /// Slide x, y, z and hinge z.
    Planar,
}

/// Approximate shape class of an object, from its collision geoms.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize)]
#[serde(rename_all = "snake_case")]
pub enum ShapeKind {
    Box,
    Cylinder,
    Sphere,
    Other,
}

/// The physical properties the learned models are conditioned on (nu_o in the paper).
#[derive(Clone, Copy, Debug, PartialEq, Serialize)]
pub struct PhysicalProperties {
    /// Mass of the object's subtree, kg.
    pub mass: f64,
    /// Sliding friction coefficient of the object-floor contact as MuJoCo resolves it
    /// (explicit pair, else the higher-priority geom's, else the larger of the two).
    pub friction: f64,
    /// Half-extents (x, y) of the bounding box of the collision geoms in the body frame, m.
    pub half_extents: [f64; 2],
    pub shape: ShapeKind,
}

#[derive(Clone, Debug, Serialize)]
pub struct Object {
    pub name: String,
    pub body: usize,
    pub joints: ObjectJoints,
    /// First qpos address and number of qpos entries (7 for both joint kinds... see `joints`).
    pub qpos_adr: usize,
    pub nq: usize,
    pub dof_adr: usize,
    pub nv: usize,
    pub geoms: Vec<usize>,
    /// For planar joints: the body's `pos` (x, y) and yaw at zero joint values.
    pub origin: [f64; 2],
    pub yaw0: f64,
    pub properties: PhysicalProperties,
    /// The goal region, if the object is a target.
    pub goal: Option<Region>,
}

impl Object {
    pub fn is_target(&self) -> bool {
        self.goal.is_some()
    }

    /// The planning pose (x, y, yaw of the body frame) for a full qpos vector.
    pub fn pose_from_qpos(&self, qpos: &[f64]) -> Pose2 {
        match self.joints {
            ObjectJoints::Free => {
                let p = &qpos[self.qpos_adr..self.qpos_adr + 7];
                Pose2::new(p[0], p[1], yaw_of_quat(&p[3..7]))
            }
            ObjectJoints::Planar => {
                let p = &qpos[self.qpos_adr..self.qpos_adr + 4];
                Pose2::new(self.origin[0] + p[0], self.origin[1] + p[1], crate::geometry::wrap_angle(self.yaw0 + p[3]))
            }
        }
    }

    /// Writes a planning pose into qpos, keeping the height (and, for a free joint, turning the
    /// body about world z only).
    pub fn set_pose_in_qpos(&self, pose: &Pose2, qpos: &mut [f64]) {
        match self.joints {
            ObjectJoints::Free => {
                let p = &mut qpos[self.qpos_adr..self.qpos_adr + 7];
                p[0] = pose.x;
                p[1] = pose.y;
                let h = pose.yaw / 2.0;
                p[3] = h.cos();
                p[4] = 0.0;
                p[5] = 0.0;
                p[6] = h.sin();
            }
            ObjectJoints::Planar => {
                let p = &mut qpos[self.qpos_adr..self.qpos_adr + 4];
                p[0] = pose.x - self.origin[0];
                p[1] = pose.y - self.origin[1];
                p[3] = crate::geometry::wrap_angle(pose.yaw - self.yaw0);
            }
        }
    }
}

/// A static obstacle: a colliding non-plane geom that belongs to no robot or object.
#[derive(Clone, Debug, Serialize)]
pub struct Obstacle {
    pub geom: usize,
    pub name: String,
    /// MuJoCo geom type name (box, cylinder, sphere, capsule, ...).
    pub kind: String,
    /// World pose of the geom frame at the start (static, so always).
    pub pose: Pose2,
    /// MuJoCo geom size.
    pub size: [f64; 3],
}

/// Everything the planner knows about a problem, read from one MJCF file.
#[derive(Clone, Debug, Serialize)]
pub struct Scene {
    pub path: PathBuf,
    pub model_name: String,
    pub timestep: f64,
    pub robot: Robot,
    pub objects: Vec<Object>,
    pub obstacles: Vec<Obstacle>,
    /// Top-down footprints of the robot's, objects' and obstacles' collision geoms (for
    /// pictures; not part of `inspect --json`).
    #[serde(skip)]
    pub shapes: footprint::SceneShapes,
    /// Things the scene says that it probably does not mean (one line each; `inspect` and
    /// `plan` print them): a static obstacle the robot cannot collide with but objects can.
    pub warnings: Vec<String>,
    /// Plane geoms (the floor).
    pub floors: Vec<usize>,
    pub workspace: Region,
    /// Whether movable objects may touch static obstacles (`<custom><numeric
    /// name="nudge_object_obstacle_contact">`, default 1 = allowed). When false, an action during
    /// which any object touches a static obstacle is invalid, as in the paper authors' scenarios.
    pub object_obstacle_contact: bool,
    /// The scene's own planner parameters (`<custom><text name="nudge_params">`), as
    /// `KEY=VALUE` items in the `--param` syntax. They replace the defaults and give way to a
    /// config file and to `--param` flags.
    pub planner_defaults: Vec<String>,
    /// Where the start came from: `keyframe 'start'` or `qpos0`.
    pub start_source: String,
    pub start_qpos: Vec<f64>,
    pub start_robot: Pose2,
    pub start_objects: Vec<Pose2>,
    pub nq: usize,
    pub nv: usize,
    pub nu: usize,
}

impl Scene {
    pub fn robot_pose(&self, qpos: &[f64]) -> Pose2 {
        robot_pose_from_qpos(self.robot.qpos, [self.robot.origin[0], self.robot.origin[1]], qpos)
    }
    pub fn set_robot_pose(&self, pose: &Pose2, qpos: &mut [f64]) {
        qpos[self.robot.qpos[0]] = pose.x - self.robot.origin[0];
        qpos[self.robot.qpos[1]] = pose.y - self.robot.origin[1];
        qpos[self.robot.qpos[2]] = pose.yaw;
    }
    pub fn object_poses(&self, qpos: &[f64]) -> Vec<Pose2> {
        self.objects.iter().map(|o| o.pose_from_qpos(qpos)).collect()
    }
    /// True when every target's position lies in its goal region.
    pub fn is_goal(&self, objects: &[Pose2]) -> bool {
        self.targets().all(|(i, o)| o.goal.map_or(true, |g| g.contains(objects[i].x, objects[i].y)))
    }
    /// Sum over targets of the distance from the object's position to its goal region.
    pub fn goal_distance(&self, objects: &[Pose2]) -> f64 {
        self.targets().map(|(i, o)| o.goal.map_or(0.0, |g| g.distance(objects[i].x, objects[i].y))).sum()
    }
    pub fn targets(&self) -> impl Iterator<Item = (usize, &Object)> {
        self.objects.iter().enumerate().filter(|(_, o)| o.is_target())
    }
    pub fn object_index(&self, name: &str) -> Option<usize> {
        self.objects.iter().position(|o| o.name == name)
    }
}

/// The `<custom><numeric>` that forbids object-obstacle contact (guide part 1).
pub const OBJECT_OBSTACLE_CONTACT: &str = "nudge_object_obstacle_contact";
/// The `<custom><text>` holding the scene's planner parameters.
pub const PLANNER_PARAMS: &str = "nudge_params";

/// The finest simulation timestep accepted (s): at 1e-5 s one 0.6 s push already takes 60,000
/// steps.
pub const MIN_TIMESTEP: f64 = 1e-5;
/// The coarsest simulation timestep accepted (s): coarser steps break contact resolution.
pub const MAX_TIMESTEP: f64 = 0.05;

/// The world pose of the robot body frame for a qpos.
pub fn robot_pose_from_qpos(qpos_adr: [usize; 3], origin: [f64; 2], qpos: &[f64]) -> Pose2 {
    Pose2::new(origin[0] + qpos[qpos_adr[0]], origin[1] + qpos[qpos_adr[1]], crate::geometry::wrap_angle(qpos[qpos_adr[2]]))
}


pub fn geom_type_name(t: i32) -> &'static str {
    match t {
        0 => "plane",
        1 => "hfield",
        2 => "sphere",
        3 => "capsule",
        4 => "ellipsoid",
        5 => "cylinder",
        6 => "box",
        7 => "mesh",
        8 => "sdf",
        _ => "other",
    }
}
