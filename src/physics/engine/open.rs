//! Opening the engines on a loaded scene, and their versions (the `mujoco` feature).

use super::{Engine, EngineError, EngineKind};
use crate::physics::{MujocoPropagator, PhysicsOverrides, PropagationSettings, RapierPropagator};
use crate::scene::LoadedScene;

impl EngineKind {
    /// The version of the engine this nudge is built with (a plan's `engine_version`).
    pub fn version(self) -> String {
        match self {
            EngineKind::Mujoco => crate::physics::mujoco_version(),
            EngineKind::Rapier => crate::physics::RAPIER_VERSION.to_string(),
        }
    }
}

/// The MuJoCo engine for `loaded`: every scene that loads runs in it (training data and the
/// guidance evaluation are made in it).
pub fn mujoco_engine(loaded: &LoadedScene, settings: PropagationSettings) -> Box<dyn Engine> {
    Box::new(MujocoPropagator::new(loaded, settings))
}

/// An engine of `kind` for `loaded`, whose model already carries `overrides` (MuJoCo applies
/// them to the compiled model; rapier runs the scene's own contact model and refuses them).
///
/// # Errors
/// [`EngineError`] when rapier cannot load the scene or an override has no rapier counterpart.
pub fn open_engine(kind: EngineKind, loaded: &LoadedScene, overrides: &PhysicsOverrides, settings: PropagationSettings) -> Result<Box<dyn Engine>, EngineError> {
    match kind {
        EngineKind::Mujoco => Ok(mujoco_engine(loaded, settings)),
        EngineKind::Rapier => {
            if let Some(flag) = overrides.flags().into_iter().next() {
                return Err(EngineError::UnsupportedOverride { flag });
            }
            Ok(Box::new(RapierPropagator::new(&loaded.scene, settings)?))
        }
    }
}
