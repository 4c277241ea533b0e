//! nudge: non-prehensile rearrangement planning with learned manipulation states and actions,
//! every action simulated in MuJoCo (Haustein et al., arXiv 1901.03557).
//!
//! Architecture: [`scene`] reads MJCF scenes, [`physics`] propagates actions to rest states,
//! [`plan`] reads, writes and replays plan files.

pub mod bench;
pub mod crosscheck;
pub mod datagen;
pub mod error;
pub mod files;
pub mod geometry;
pub mod guidance;
pub mod physics;
pub mod plan;
pub mod planner;
pub mod render;
pub mod robot;
pub mod scene;
pub mod shard;

pub use error::Error;

use physics::PhysicsOverrides;
use scene::{LoadedScene, SceneError};
use std::path::Path;
use std::sync::Arc;

/// Loads a scene and applies contact-model overrides to its compiled model.
///
/// # Errors
/// Scene errors (file, compile, conventions) and override errors (bad values, unknown object).
pub fn open_scene(path: &Path, overrides: &PhysicsOverrides) -> Result<LoadedScene, Error> {
    let loaded = scene::load(path)?;
    if overrides.is_empty() {
        return Ok(loaded);
    }
    let mut model = Arc::try_unwrap(loaded.model).map_err(|_| SceneError::Compile { path: path.into(), message: "model shared".into() })?;
    overrides.apply(&mut model, &loaded.scene)?;
    let scene = scene::read_scene(path, &model)?;
    Ok(LoadedScene { model: Arc::new(model), scene: Arc::new(scene) })
}
