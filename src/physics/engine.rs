//! Which engine runs a scene, and what the commands need of it besides propagation.

use super::{PropagationSettings, Propagator, RestState};
use serde::{Deserialize, Serialize};
use std::path::PathBuf;

#[cfg(feature = "mujoco")]
mod open;
#[cfg(feature = "mujoco")]
pub use open::{mujoco_engine, open_engine};

/// A physics engine nudge can simulate a scene in. Plans name the one that made them
/// (`"engine"`, absent for MuJoCo so that older plans stay valid).
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, Hash, Serialize, Deserialize)]
#[serde(rename_all = "lowercase")]
pub enum EngineKind {
    #[default]
    Mujoco,
    Rapier,
}

impl EngineKind {
    pub const ALL: [EngineKind; 2] = [EngineKind::Mujoco, EngineKind::Rapier];

    /// The name plans, records and the `--engine` flag use.
    pub fn name(self) -> &'static str {
        match self {
            EngineKind::Mujoco => "mujoco",
            EngineKind::Rapier => "rapier",
        }
    }

    pub fn from_name(name: &str) -> Option<EngineKind> {
        EngineKind::ALL.into_iter().find(|e| e.name() == name)
    }

    /// Whether this is the default engine (a plan then leaves the field out).
    pub fn is_default(&self) -> bool {
        *self == EngineKind::default()
    }
}

impl std::fmt::Display for EngineKind {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.write_str(self.name())
    }
}

/// Why an engine cannot run a scene.
#[derive(Debug, thiserror::Error)]
#[non_exhaustive]
pub enum EngineError {
    /// The rapier MJCF loader refused the file, or the scene uses an element it cannot
    /// represent; `element` names it.
    #[error("{path}: rapier cannot load {element}: {message}")]
    RapierLoad { path: PathBuf, element: String, message: String },
    /// A contact-model setting of the command line that the engine has no counterpart for.
    #[error("{flag} is a MuJoCo contact setting that rapier has no counterpart for (the rapier engine runs the scene's own contact model)")]
    UnsupportedOverride { flag: String },
}

/// A whole engine behind the commands: propagation ([`Propagator`]) plus open-loop replay
/// (plans, animations, cross-checks) and the static object-obstacle query.
pub trait Engine: Propagator + Send {
    fn kind(&self) -> EngineKind;

    fn settings(&self) -> &PropagationSettings;

    /// Open-loop re-simulation as a replaying client does it: restore `from`, `push_steps`
    /// steps with `ctrl`, then `settle_steps` with zero control, no rest detection and no
    /// validity checks, calling `on_step` with qpos (MuJoCo layout) after every step.
    fn run_open_loop_with(&mut self, from: &RestState, ctrl: [f64; 3], push_steps: u32, settle_steps: u32, on_step: &mut dyn FnMut(&[f64])) -> RestState;

    /// [`Engine::run_open_loop_with`] without watching the steps.
    fn run_open_loop(&mut self, from: &RestState, ctrl: [f64; 3], push_steps: u32, settle_steps: u32) -> RestState {
        self.run_open_loop_with(from, ctrl, push_steps, settle_steps, &mut |_| {})
    }

    /// The (object, obstacle) pairs in contact at `state`.
    fn object_obstacle_contacts(&mut self, state: &RestState) -> Vec<(String, String)>;
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn engine_names_round_trip_and_mujoco_is_the_default() {
        for e in EngineKind::ALL {
            assert_eq!(EngineKind::from_name(e.name()), Some(e));
            assert_eq!(serde_json::to_string(&e).unwrap(), format!("\"{}\"", e.name()));
        }
        assert_eq!(EngineKind::from_name("bullet"), None);
        assert!(EngineKind::Mujoco.is_default() && !EngineKind::Rapier.is_default());
    }
}
