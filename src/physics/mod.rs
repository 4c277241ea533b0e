//! Propagating robot actions to rest states: the [`Propagator`] trait and its MuJoCo bridge.

mod mujoco;
pub mod overrides;

pub use self::mujoco::{MujocoPropagator, StepCounters};
pub use overrides::{OverrideError, PhysicsOverrides};

use crate::geometry::Pose2;
use serde::{Deserialize, Serialize};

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

/// A scene at rest: the full MuJoCo integration state and the poses read from it.
#[derive(Clone, Debug, PartialEq)]
pub struct RestState {
    /// `mjSTATE_INTEGRATION` (qpos, qvel, act, warmstart, ctrl, time, ...); restores bit exact.
    pub integration: Vec<f64>,
    pub qpos: Vec<f64>,
    pub robot: Pose2,
    pub objects: Vec<Pose2>,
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
/// One required method; the defaults cover what not every engine can do.
pub trait Propagator {
    /// Restores `from`, applies `action`, lets the scene settle, and reports where it came to
    /// rest or why the action is invalid.
    fn propagate(&mut self, from: &RestState, action: &Action) -> Propagation;

    /// What the robot would touch at `robot` with the objects of `at` (for transit checks).
    /// Engines without a static query report every pose free.
    fn robot_contact(&mut self, _at: &RestState, _robot: &Pose2) -> Contact {
        Contact::Free
    }

    /// The engine's step size, seconds.
    fn timestep(&self) -> f64;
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
    let o = overrides;
    let numbers = |v: &[f64]| v.iter().map(|x| x.to_string()).collect::<Vec<_>>().join(",");
    let optional: [(&str, Option<String>); 10] = [
        ("cone", o.cone.clone()),
        ("impratio", o.impratio.map(|v| v.to_string())),
        ("noslip-iterations", o.noslip_iterations.map(|v| v.to_string())),
        ("timestep", o.timestep.map(|v| v.to_string())),
        ("integrator", o.integrator.clone()),
        ("condim", o.condim.map(|v| v.to_string())),
        ("torsional-friction", o.torsional_friction.map(|v| v.to_string())),
        ("rolling-friction", o.rolling_friction.map(|v| v.to_string())),
        ("solref", o.solref.map(|v| numbers(&v))),
        ("solimp", o.solimp.map(|v| numbers(&v))),
    ];
    for (flag, value) in optional {
        if let Some(v) = value {
            flags.push(format!("--{flag} {v}"));
        }
    }
    for (name, mu) in &o.object_friction {
        flags.push(format!("--object-friction {name}={mu}"));
    }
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
