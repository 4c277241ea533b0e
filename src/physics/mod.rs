//! Propagating robot actions to rest states: the [`Propagator`] trait (what the planner needs),
//! the [`Engine`] trait (what replay, pictures and cross-checks need besides), and the two
//! bridges behind them, MuJoCo and rapier. This module and the scene reader are the only code
//! that names an engine's types; everything else holds a `dyn Propagator` or a `dyn Engine`.

mod engine;
pub mod overrides;
// The engines themselves, and opening them on a loaded scene (rapier reads the scene's MJCF
// with MuJoCo's help, so both come with the `mujoco` feature).
#[cfg(feature = "mujoco")]
mod mujoco;
#[cfg(feature = "mujoco")]
mod rapier;

pub use self::engine::{Engine, EngineError, EngineKind};
#[cfg(feature = "mujoco")]
pub use self::engine::{mujoco_engine, open_engine};
#[cfg(feature = "mujoco")]
pub use self::mujoco::{mujoco_version, MujocoPropagator};
#[cfg(feature = "mujoco")]
pub use self::rapier::{RapierPropagator, RAPIER_VERSION};
pub use overrides::{OverrideError, PhysicsOverrides};

use crate::geometry::Pose2;
use crate::scene::Scene;
use serde::{Deserialize, Serialize};

/// Counts that noise cannot touch, for statistics and benchmarks. `mj_steps` counts the
/// engine's steps of the scene's timestep, whichever engine runs (the name is the one plans and
/// benchmark records have always used).
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub struct StepCounters {
    pub propagations: u64,
    pub mj_steps: u64,
    /// The part of `mj_steps` spent waiting for rest after pushes (ctrl = 0).
    pub settle_steps: u64,
    pub collision_queries: u64,
}

/// A robot action: a world-frame velocity `ctrl = (vx, vy, vyaw)` held for `push_steps` steps.
/// Durations are integer steps of the model's timestep, as in OMPL's control planners.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
pub struct Action {
    pub ctrl: [f64; 3],
    pub push_steps: u32,
}

impl Action {
    /// An action of `duration` seconds: `push_steps = round(duration / timestep)`, at least 1.
    pub fn from_duration(ctrl: [f64; 3], duration: f64, timestep: f64) -> Action {
        let steps = (duration / timestep).round().max(1.0);
        Action { ctrl, push_steps: steps.min(u32::MAX as f64) as u32 }
    }
    pub fn duration(&self, timestep: f64) -> f64 {
        self.push_steps as f64 * timestep
    }
}

/// A scene at rest: the engine's full state and the poses read from it.
#[derive(Clone, Debug, PartialEq)]
pub struct RestState {
    /// The engine's own full state, opaque outside it; restores are bit exact. MuJoCo:
    /// `mjSTATE_INTEGRATION` (qpos, qvel, act, warmstart, ctrl, time, ...), then `tree_asleep`
    /// when island sleeping is on. Rapier: the
    /// serialised rigid bodies, colliders, joints, broad and narrow phase and solver caches.
    pub integration: Vec<f64>,
    /// In the scene's MuJoCo qpos layout whatever the engine (plans are read alike).
    pub qpos: Vec<f64>,
    pub robot: Pose2,
    pub objects: Vec<Pose2>,
}

impl RestState {
    /// A state that is nothing but `qpos` (its own integration state): what an engine without
    /// a state of its own, such as a test double, starts from.
    pub fn from_qpos(scene: &Scene, qpos: &[f64]) -> RestState {
        RestState { integration: qpos.to_vec(), qpos: qpos.to_vec(), robot: scene.robot_pose(qpos), objects: scene.object_poses(qpos) }
    }
}

/// Why an action is invalid (guide part 2).
#[derive(Clone, Debug, PartialEq, thiserror::Error, Serialize)]
#[non_exhaustive]
pub enum InvalidAction {
    #[error("the robot touched static obstacle {obstacle} at step {step}")]
    RobotHitObstacle { obstacle: String, step: u32 },
    /// Only in scenes that forbid it (`nudge_object_obstacle_contact` 0).
    #[error("object '{object}' touched static obstacle {obstacle} at step {step} (the scene forbids object-obstacle contact)")]
    ObjectHitObstacle { object: String, obstacle: String, step: u32 },
    #[error("{body} left the workspace at step {step}")]
    LeftWorkspace { body: String, step: u32 },
    #[error("the scene did not come to rest within t_max ({settle_limit} settle steps)")]
    NoRest { settle_limit: u32 },
    #[error("MuJoCo warned ({warning}) at step {step}")]
    MujocoWarning { warning: String, step: u32 },
    #[error("the state became non-finite at step {step}")]
    NonFinite { step: u32 },
}

/// What one propagation did: the step counts always, the rest state when the action is valid.
#[derive(Clone, Debug)]
pub struct Propagation {
    pub push_steps: u32,
    pub settle_steps: u32,
    pub outcome: Result<RestState, InvalidAction>,
}

/// What a robot pose would touch within an arrangement (a static check, no dynamics).
#[derive(Clone, Debug, PartialEq, Eq)]
pub enum Contact {
    Free,
    Obstacle(String),
    Object(usize),
    OutsideWorkspace,
}

/// Forward-propagates actions from rest states to rest states (OMPL's `StatePropagator`).
/// One required method; the defaults cover what not every engine can do. Steps are of the
/// scene's timestep ([`Scene::timestep`]).
pub trait Propagator {
    /// Restores `from`, applies `action`, lets the scene settle, and reports where it came to
    /// rest or why the action is invalid.
    fn propagate(&mut self, from: &RestState, action: &Action) -> Propagation;

    /// The state a replaying client starts from: `qpos` with zero velocity. The default is the
    /// bare configuration, for engines that keep no state beside it.
    fn start_state(&mut self, scene: &Scene, qpos: &[f64]) -> RestState {
        RestState::from_qpos(scene, qpos)
    }

    /// What the robot would touch at `robot` with the objects of `at` (for transit checks).
    /// Engines without a static query report every pose free.
    fn robot_contact(&mut self, _at: &RestState, _robot: &Pose2) -> Contact {
        Contact::Free
    }

    /// What the engine has done so far. Engines that count nothing report zeros, and then
    /// step budgets never run out.
    fn counters(&self) -> StepCounters {
        StepCounters::default()
    }

    /// Sets the counters (a parallel search writes back the counts of the work it kept).
    fn set_counters(&mut self, _counters: StepCounters) {}

    /// The most settle steps one propagation may take (t_max in steps), for step budgets that
    /// must not be overrun; 0 when the engine does not count steps.
    fn settle_limit(&self) -> u32 {
        0
    }
}

/// Settings of the MuJoCo propagation (named, with documented defaults).
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct PropagationSettings {
    /// The scene is at rest when every |qvel| entry is below this (m/s or rad/s).
    pub rest_velocity: f64,
    /// t_max: the longest wait for rest after the push, seconds.
    pub t_max: f64,
}

impl Default for PropagationSettings {
    fn default() -> Self {
        PropagationSettings { rest_velocity: 1e-3, t_max: 8.0 }
    }
}

/// The physics a run used that differs from the scene's own and the default rest detection,
/// as the command-line flags that select it, in a fixed order (`--rest-velocity 0.005 --cone
/// elliptic`); empty when nothing differs. Benchmark records carry it, so that studies of
/// different physics are never mixed, and a reader can rerun a trial.
pub fn describe_physics(overrides: &PhysicsOverrides, settings: &PropagationSettings) -> String {
    let mut flags: Vec<String> = Vec::new();
    let defaults = PropagationSettings::default();
    if settings.rest_velocity != defaults.rest_velocity {
        flags.push(format!("--rest-velocity {}", settings.rest_velocity));
    }
    if settings.t_max != defaults.t_max {
        flags.push(format!("--t-max {}", settings.t_max));
    }
    flags.extend(overrides.flags());
    flags.join(" ")
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn physics_is_described_by_the_flags_that_differ() {
        let defaults = PropagationSettings::default();
        assert_eq!(describe_physics(&PhysicsOverrides::default(), &defaults), "");
        let mut o = PhysicsOverrides { cone: Some("elliptic".into()), solref: Some([0.02, 1.0]), ..Default::default() };
        o.object_friction.insert("box".into(), 0.25);
        o.object_friction.insert("a".into(), 1.0);
        let settings = PropagationSettings { rest_velocity: 0.005, ..defaults };
        assert_eq!(describe_physics(&o, &settings), "--rest-velocity 0.005 --cone elliptic --solref 0.02,1 --object-friction a=1 --object-friction box=0.25");
        assert_eq!(describe_physics(&PhysicsOverrides::default(), &PropagationSettings { t_max: 4.0, ..defaults }), "--t-max 4");
    }
}
