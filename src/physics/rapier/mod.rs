//! The rapier bridge: the same propagation as the MuJoCo one (guide part 2) in `rapier3d`.
//!
//! - The robot is a dynamic body (x, y and yaw free) driven as MuJoCo's velocity actuators
//!   drive its joints: before each step the force `clamp(kv * (ctrl - v), forcerange) -
//!   damping * v` on x and y, with `v` the velocity of the body origin (where MuJoCo's slide
//!   joints act), is applied at the origin, and the same law gives the torque about z. `ctrl`
//!   is clamped to `ctrlrange` as MuJoCo clamps controls. So both robots turn about the body
//!   origin; MuJoCo integrates the actuators implicitly (`implicitfast`), the bridge explicitly,
//!   which leaves a sideways transit turning rapier's robot by about a milliradian more
//!   (docs/engines.md).
//! - Rest, t_max, validity (robot or, where the scene forbids it, an object touching a static
//!   obstacle; leaving the workspace; a non-finite state) follow the MuJoCo bridge's rules,
//!   with the rest threshold applied to every component of each object's linear and angular
//!   velocity.
//! - Touching is an exact shape intersection test (parry) between colliders whose collision
//!   groups meet, after every step.
//! - The full state is the robot's and the objects' poses and velocities, as the f32 bits
//!   rapier holds. A restore rebuilds the world from the loaded scene with those bodies set, and
//!   with empty broad phase, narrow phase, contact and solver caches, island manager and CCD
//!   state: a restore leaves nothing of what ran before, so restore-then-propagate gives the
//!   same result every time (warm starting begins anew from each rest state).
//! - `qpos` is written in the scene's MuJoCo layout (guide part 5); hinge angles are unwrapped
//!   from the restored state's.

mod include;
mod world;

use self::world::{Role, World};
use super::{Action, Contact, Engine, EngineError, EngineKind, InvalidAction, Propagation, PropagationSettings, Propagator, RestState, StepCounters};
use crate::geometry::{wrap_angle, Pose2};
use crate::scene::{ObjectJoints, Scene};
use rapier3d::parry::query;
use rapier3d::prelude::*;
use std::sync::Arc;

/// The rapier3d version this bridge is built with (Cargo.lock pins it; a test checks).
pub const RAPIER_VERSION: &str = "0.36.1";

/// f32 numbers per moving body in the state: translation 3, rotation quaternion (x, y, z, w)
/// 4, linear velocity 3, angular velocity 3.
const BODY_STATE: usize = 13;

/// The parts of a running rapier world (what a restore rebuilds).
struct Live {
    bodies: RigidBodySet,
    colliders: ColliderSet,
    islands: IslandManager,
    broad_phase: DefaultBroadPhase,
    narrow_phase: NarrowPhase,
    impulse_joints: ImpulseJointSet,
    multibody_joints: MultibodyJointSet,
    soft_bodies: SoftBodySet,
    ccd: CCDSolver,
    pipeline: PhysicsPipeline,
}

impl Live {
    fn from(world: &World) -> Live {
        Live {
            bodies: world.bodies.clone(),
            colliders: world.colliders.clone(),
            islands: IslandManager::new(),
            broad_phase: DefaultBroadPhase::default(),
            narrow_phase: NarrowPhase::new(),
            impulse_joints: ImpulseJointSet::new(),
            multibody_joints: MultibodyJointSet::new(),
            soft_bodies: SoftBodySet::new(),
            ccd: CCDSolver::new(),
            pipeline: PhysicsPipeline::new(),
        }
    }
}

pub struct RapierPropagator {
    scene: Arc<Scene>,
    world: World,
    live: Live,
    params: IntegrationParameters,
    settings: PropagationSettings,
    settle_limit: u32,
    /// qpos of the last restored state: hinge angles are unwrapped from it.
    base_qpos: Vec<f64>,
    /// The robot's velocity command (already clamped to ctrlrange).
    ctrl: [f64; 3],
    pub counters: StepCounters,
}

impl RapierPropagator {
    /// # Errors
    /// [`EngineError::RapierLoad`] when rapier3d-mjcf cannot load the scene file or drops a
    /// colliding geom (naming the body).
    pub fn new(scene: &Arc<Scene>, settings: PropagationSettings) -> Result<RapierPropagator, EngineError> {
        let world = World::load(scene)?;
        let live = Live::from(&world);
        let params = IntegrationParameters { dt: scene.timestep as Real, ..IntegrationParameters::default() };
        Ok(RapierPropagator {
            scene: scene.clone(),
            live,
            world,
            params,
            settle_limit: (settings.t_max / scene.timestep).round().max(1.0) as u32,
            settings,
            base_qpos: scene.start_qpos.clone(),
            ctrl: [0.0; 3],
            counters: StepCounters::default(),
        })
    }

    fn moving(&self) -> impl Iterator<Item = RigidBodyHandle> + '_ {
        std::iter::once(self.world.robot.handle).chain(self.world.objects.iter().map(|o| o.handle))
    }

    /// The state of `qpos` at rest: the inverse of [`Self::qpos_of`].
    fn state_of_qpos(&self, qpos: &[f64]) -> Vec<f64> {
        let s = &self.scene;
        let mut out = Vec::with_capacity(BODY_STATE * (1 + s.objects.len()));
        let robot = s.robot_pose(qpos);
        let z = self.world.robot.origin.translation.z;
        push_body(&mut out, Vec3::new(robot.x as Real, robot.y as Real, z), Rotation::from_rotation_z(robot.yaw as Real));
        for (o, body) in s.objects.iter().zip(&self.world.objects) {
            let p = &qpos[o.qpos_adr..o.qpos_adr + o.nq];
            match o.joints {
                ObjectJoints::Free => {
                    let q = Rotation::from_xyzw(p[4] as Real, p[5] as Real, p[6] as Real, p[3] as Real).normalize();
                    push_body(&mut out, Vec3::new(p[0] as Real, p[1] as Real, p[2] as Real), q);
                }
                ObjectJoints::Planar => {
                    let t = body.origin.translation + Vec3::new(p[0] as Real, p[1] as Real, p[2] as Real);
                    push_body(&mut out, t, Rotation::from_rotation_z(p[3] as Real) * body.origin.rotation);
                }
            }
        }
        out
    }

    /// Sets the live world to `integration` (poses and velocities) on a fresh copy of the scene.
    fn load_state(&mut self, integration: &[f64]) {
        assert_eq!(integration.len(), BODY_STATE * (1 + self.world.objects.len()), "state from another scene");
        self.live = Live::from(&self.world);
        let handles: Vec<RigidBodyHandle> = self.moving().collect();
        for (k, h) in handles.into_iter().enumerate() {
            let v: Vec<Real> = integration[BODY_STATE * k..BODY_STATE * (k + 1)].iter().map(|&x| x as Real).collect();
            let rb = self.live.bodies.get_mut(h).expect("the scene's bodies");
            rb.set_position(Pose::from_parts(Vec3::new(v[0], v[1], v[2]), Rotation::from_xyzw(v[3], v[4], v[5], v[6])), true);
            rb.set_linvel(Vec3::new(v[7], v[8], v[9]), true);
            rb.set_angvel(Vec3::new(v[10], v[11], v[12]), true);
        }
    }

    fn restore(&mut self, state: &RestState) {
        self.load_state(&state.integration);
        self.base_qpos.clone_from(&state.qpos);
    }

    /// The live bodies' poses in the MuJoCo qpos layout.
    fn qpos_of(&self) -> Vec<f64> {
        let s = &self.scene;
        let mut qpos = self.base_qpos.clone();
        let robot = self.live.bodies.get(self.world.robot.handle).expect("the robot").position();
        let [rx, ry, ryaw] = s.robot.qpos;
        qpos[rx] = robot.translation.x as f64 - s.robot.origin[0];
        qpos[ry] = robot.translation.y as f64 - s.robot.origin[1];
        qpos[ryaw] = unwrap(self.base_qpos[ryaw], yaw_of(&robot.rotation));
        for (o, body) in s.objects.iter().zip(&self.world.objects) {
            let pose = self.live.bodies.get(body.handle).expect("the object").position();
            let (t, q) = (pose.translation, pose.rotation);
            let p = &mut qpos[o.qpos_adr..o.qpos_adr + o.nq];
            match o.joints {
                ObjectJoints::Free => {
                    p.copy_from_slice(&[t.x as f64, t.y as f64, t.z as f64, q.w as f64, q.x as f64, q.y as f64, q.z as f64]);
                }
                ObjectJoints::Planar => {
                    let d = t - body.origin.translation;
                    let turn = yaw_of(&(q * body.origin.rotation.inverse()));
                    let hinge = unwrap(self.base_qpos[o.qpos_adr + 3], turn);
                    p.copy_from_slice(&[d.x as f64, d.y as f64, d.z as f64, hinge]);
                }
            }
        }
        qpos
    }

    fn capture(&self) -> RestState {
        let mut integration = Vec::with_capacity(BODY_STATE * (1 + self.world.objects.len()));
        for h in self.moving() {
            let rb = self.live.bodies.get(h).expect("the scene's bodies");
            let (t, q, v, w) = (rb.translation(), *rb.rotation(), rb.linvel(), rb.angvel());
            integration.extend([t.x, t.y, t.z, q.x, q.y, q.z, q.w, v.x, v.y, v.z, w.x, w.y, w.z].map(|x| x as f64));
        }
        let qpos = self.qpos_of();
        RestState { robot: self.scene.robot_pose(&qpos), objects: self.scene.object_poses(&qpos), integration, qpos }
    }

    fn set_ctrl(&mut self, ctrl: [f64; 3]) {
        let limits = self.scene.robot.velocity_limits;
        self.ctrl = std::array::from_fn(|k| ctrl[k].clamp(limits[k][0], limits[k][1]));
    }

    /// The velocity actuators' forces for the robot's present velocity (module docs).
    fn drive_robot(&mut self) {
        let drive = self.scene.robot.drive;
        let rb = self.live.bodies.get_mut(self.world.robot.handle).expect("the robot");
        let origin = rb.translation();
        let v = rb.velocity_at_point(origin);
        let velocity = [v.x as f64, v.y as f64, rb.angvel().z as f64];
        let force: [Real; 3] = std::array::from_fn(|k| {
            let [lo, hi] = drive.force_range[k];
            ((drive.gain[k] * (self.ctrl[k] - velocity[k])).clamp(lo, hi) - drive.damping[k] * velocity[k]) as Real
        });
        rb.reset_forces(false);
        rb.reset_torques(false);
        rb.add_force_at_point(Vec3::new(force[0], force[1], 0.0), origin, true);
        rb.add_torque(Vec3::new(0.0, 0.0, force[2]), true);
    }

    fn step(&mut self) {
        self.drive_robot();
        let l = &mut self.live;
        l.pipeline.step(
            self.world.gravity,
            &self.params,
            &mut l.islands,
            &mut l.broad_phase,
            &mut l.narrow_phase,
            &mut l.bodies,
            &mut l.colliders,
            &mut l.impulse_joints,
            &mut l.multibody_joints,
            &mut l.soft_bodies,
            &mut l.ccd,
            &self.world.friction,
            &(),
        );
        self.counters.mj_steps += 1;
    }

    /// World poses of the robot and the objects stored in a state (without loading it).
    fn body_poses(&self, integration: &[f64]) -> Vec<Pose> {
        integration
            .chunks(BODY_STATE)
            .map(|v| {
                let r = |i: usize| v[i] as Real;
                Pose::from_parts(Vec3::new(r(0), r(1), r(2)), Rotation::from_xyzw(r(3), r(4), r(5), r(6)))
            })
            .collect()
    }

    /// Whether two colliders at the given world poses touch (their groups meet and the shapes
    /// intersect).
    fn touching(&self, a: ColliderHandle, pa: &Pose, b: ColliderHandle, pb: &Pose) -> bool {
        let (ca, cb) = (&self.world.colliders[a], &self.world.colliders[b]);
        ca.collision_groups().test(cb.collision_groups()) && query::intersection_test(pa, ca.shape(), pb, cb.shape()).is_ok_and(|i| i.intersecting)
    }

    /// A collider's world pose with its body at `body`.
    fn placed(&self, c: ColliderHandle, body: &Pose) -> Pose {
        *body * self.world.colliders[c].position_wrt_parent().copied().unwrap_or(Pose::IDENTITY)
    }

    fn obstacle_pose(&self, c: ColliderHandle) -> Pose {
        *self.world.colliders[c].position()
    }

    /// The first static obstacle any collider of `of` (at the body pose `body`) touches.
    fn obstacle_touched(&self, of: &[ColliderHandle], body: &Pose) -> Option<String> {
        for &c in of {
            let pc = self.placed(c, body);
            for &o in &self.world.obstacle_colliders {
                if self.touching(c, &pc, o, &self.obstacle_pose(o)) {
                    let Some(Role::Obstacle(i)) = self.world.roles.get(&o) else { unreachable!("obstacle colliders have the obstacle role") };
                    return Some(self.world.obstacle_labels[*i].clone());
                }
            }
        }
        None
    }

    /// The (object, obstacle) pairs in contact with the bodies at `poses`.
    fn object_obstacle_pairs(&self, poses: &[Pose]) -> Vec<(usize, String)> {
        let mut out = Vec::new();
        for (i, colliders) in self.world.object_colliders.iter().enumerate() {
            if let Some(label) = self.obstacle_touched(colliders, &poses[1 + i]) {
                out.push((i, label));
            }
        }
        out
    }

    fn live_poses(&self) -> Vec<Pose> {
        self.moving().map(|h| *self.live.bodies[h].position()).collect()
    }

    /// The validity checks after a step.
    fn check_step(&self, step: u32) -> Option<InvalidAction> {
        let finite = self.moving().all(|h| {
            let rb = &self.live.bodies[h];
            let (t, v, w) = (rb.translation(), rb.linvel(), rb.angvel());
            [t.x, t.y, t.z, v.x, v.y, v.z, w.x, w.y, w.z].iter().all(|x| x.is_finite())
        });
        if !finite {
            return Some(InvalidAction::NonFinite { step });
        }
        let poses = self.live_poses();
        if let Some(obstacle) = self.obstacle_touched(&self.world.robot_colliders, &poses[0]) {
            return Some(InvalidAction::RobotHitObstacle { obstacle, step });
        }
        if !self.scene.object_obstacle_contact {
            if let Some((i, obstacle)) = self.object_obstacle_pairs(&poses).into_iter().next() {
                return Some(InvalidAction::ObjectHitObstacle { object: self.scene.objects[i].name.clone(), obstacle, step });
            }
        }
        let ws = self.scene.workspace;
        let labels = std::iter::once("the robot".to_string()).chain(self.scene.objects.iter().map(|o| format!("object '{}'", o.name)));
        for (pose, body) in poses.iter().zip(labels) {
            if !ws.contains(pose.translation.x as f64, pose.translation.y as f64) {
                return Some(InvalidAction::LeftWorkspace { body, step });
            }
        }
        None
    }

    fn at_rest(&self) -> bool {
        let threshold = self.settings.rest_velocity;
        self.moving().all(|h| {
            let rb = &self.live.bodies[h];
            let (v, w) = (rb.linvel(), rb.angvel());
            [v.x, v.y, v.z, w.x, w.y, w.z].iter().all(|x| (x.abs() as f64) < threshold)
        })
    }
}

/// Appends a body at rest (zero velocity) to a state vector.
fn push_body(out: &mut Vec<f64>, t: Vec3, q: Rotation) {
    out.extend([t.x, t.y, t.z, q.x, q.y, q.z, q.w, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0].map(|x| x as f64));
}

/// The rotation's angle about world z (its yaw), radians.
fn yaw_of(q: &Rotation) -> f64 {
    crate::geometry::yaw_of_quat(&[q.w as f64, q.x as f64, q.y as f64, q.z as f64])
}

/// The angle equal to `wrapped` modulo 2 pi that is nearest `near` (a hinge's qpos keeps
/// counting turns, as MuJoCo's does).
fn unwrap(near: f64, wrapped: f64) -> f64 {
    near + wrap_angle(wrapped - near)
}

impl Propagator for RapierPropagator {
    fn propagate(&mut self, from: &RestState, action: &Action) -> Propagation {
        self.counters.propagations += 1;
        self.restore(from);
        self.set_ctrl(action.ctrl);
        for k in 0..action.push_steps {
            self.step();
            if let Some(why) = self.check_step(k) {
                return Propagation { push_steps: action.push_steps, settle_steps: 0, outcome: Err(why) };
            }
        }
        self.set_ctrl([0.0; 3]);
        let mut settle = 0;
        while !self.at_rest() {
            if settle >= self.settle_limit {
                return Propagation { push_steps: action.push_steps, settle_steps: settle, outcome: Err(InvalidAction::NoRest { settle_limit: self.settle_limit }) };
            }
            self.step();
            self.counters.settle_steps += 1;
            settle += 1;
            if let Some(why) = self.check_step(action.push_steps + settle - 1) {
                return Propagation { push_steps: action.push_steps, settle_steps: settle, outcome: Err(why) };
            }
        }
        Propagation { push_steps: action.push_steps, settle_steps: settle, outcome: Ok(self.capture()) }
    }

    fn start_state(&mut self, _scene: &Scene, qpos: &[f64]) -> RestState {
        let integration = self.state_of_qpos(qpos);
        self.load_state(&integration);
        self.base_qpos = qpos.to_vec();
        self.capture()
    }

    fn robot_contact(&mut self, at: &RestState, robot: &Pose2) -> Contact {
        self.counters.collision_queries += 1;
        if !self.scene.workspace.contains(robot.x, robot.y) {
            return Contact::OutsideWorkspace;
        }
        let poses = self.body_poses(&at.integration);
        let z = self.world.robot.origin.translation.z;
        let body = Pose::from_parts(Vec3::new(robot.x as Real, robot.y as Real, z), Rotation::from_rotation_z(robot.yaw as Real));
        if let Some(label) = self.obstacle_touched(&self.world.robot_colliders, &body) {
            return Contact::Obstacle(label);
        }
        for &r in &self.world.robot_colliders {
            let pr = self.placed(r, &body);
            for (i, colliders) in self.world.object_colliders.iter().enumerate() {
                if colliders.iter().any(|&c| self.touching(r, &pr, c, &self.placed(c, &poses[1 + i]))) {
                    return Contact::Object(i);
                }
            }
        }
        Contact::Free
    }

    fn counters(&self) -> StepCounters {
        self.counters
    }

    fn set_counters(&mut self, counters: StepCounters) {
        self.counters = counters;
    }

    fn settle_limit(&self) -> u32 {
        self.settle_limit
    }
}

impl Engine for RapierPropagator {
    fn kind(&self) -> EngineKind {
        EngineKind::Rapier
    }

    fn settings(&self) -> &PropagationSettings {
        &self.settings
    }

    fn run_open_loop_with(&mut self, from: &RestState, ctrl: [f64; 3], push_steps: u32, settle_steps: u32, on_step: &mut dyn FnMut(&[f64])) -> RestState {
        self.restore(from);
        self.set_ctrl(ctrl);
        for _ in 0..push_steps {
            self.step();
            on_step(&self.qpos_of());
        }
        self.set_ctrl([0.0; 3]);
        for _ in 0..settle_steps {
            self.step();
            on_step(&self.qpos_of());
        }
        self.capture()
    }

    fn object_obstacle_contacts(&mut self, state: &RestState) -> Vec<(String, String)> {
        let poses = self.body_poses(&state.integration);
        self.object_obstacle_pairs(&poses).into_iter().map(|(i, label)| (self.scene.objects[i].name.clone(), label)).collect()
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_version_named_in_plans_is_the_one_cargo_lock_pins() {
        let lock = std::fs::read_to_string(concat!(env!("CARGO_MANIFEST_DIR"), "/Cargo.lock")).unwrap();
        assert!(lock.contains(&format!("name = \"rapier3d\"\nversion = \"{RAPIER_VERSION}\"")), "Cargo.lock pins another rapier3d");
    }

    #[test]
    fn unwrapped_angles_keep_counting_turns() {
        assert!((unwrap(6.2, -0.05) - (2.0 * std::f64::consts::PI - 0.05)).abs() < 1e-12);
        assert!((unwrap(0.1, 0.2) - 0.2).abs() < 1e-15);
    }
}
