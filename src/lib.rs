//! nudge: non-prehensile rearrangement planning with learned manipulation states and actions,
//! every action simulated in MuJoCo (Haustein et al., arXiv 1901.03557).
//!
//! Architecture: [`scene`] reads MJCF scenes, [`physics`] propagates actions to rest states,
//! [`plan`] reads, writes and replays plan files.

// What needs a scene loaded through MuJoCo (the `mujoco` feature, on by default) is gated by
// whole modules and items; without it the rest builds and its unit tests run with no physics
// library (docs/development.md).
pub mod bench;
#[cfg(feature = "mujoco")]
pub mod crosscheck;
#[cfg(feature = "mujoco")]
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

/// Loads a scene and applies contact-model overrides to its compiled model.
///
/// # Errors
/// Scene errors (file, compile, conventions) and override errors (bad values, unknown object).
#[cfg(feature = "mujoco")]
pub fn open_scene(path: &std::path::Path, overrides: &physics::PhysicsOverrides) -> Result<scene::LoadedScene, Error> {
    use scene::{LoadedScene, SceneError};
    use std::sync::Arc;
    let loaded = scene::load(path)?;
    if overrides.is_empty() {
        return Ok(loaded);
    }
    let mut model = Arc::try_unwrap(loaded.model).map_err(|_| SceneError::Compile { path: path.into(), message: "model shared".into() })?;
    overrides.apply(&mut model, &loaded.scene)?;
    let scene = scene::read_scene(path, &model)?;
    Ok(LoadedScene { model: Arc::new(model), scene: Arc::new(scene) })
}
