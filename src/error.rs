//! The library's error type: one variant per module, each carrying the offending file or name.

use crate::physics::OverrideError;
use crate::plan::PlanError;
use crate::scene::SceneError;

#[derive(Debug, thiserror::Error)]
#[non_exhaustive]
pub enum Error {
    #[error(transparent)]
    Scene(#[from] SceneError),
    #[error(transparent)]
    Plan(#[from] PlanError),
    #[error(transparent)]
    Override(#[from] OverrideError),
    #[error(transparent)]
    Engine(#[from] crate::physics::EngineError),
    #[error(transparent)]
    Render(#[from] crate::render::RenderError),
    #[cfg(feature = "mujoco")]
    #[error(transparent)]
    Datagen(#[from] crate::datagen::DatagenError),
    #[error(transparent)]
    File(#[from] crate::files::FileError),
    #[error(transparent)]
    Robot(#[from] crate::robot::RobotError),
    #[error(transparent)]
    Shard(#[from] crate::shard::ShardError),
    /// Valid syntax, invalid meaning (a flag value, an action string, a config entry).
    #[error("{0}")]
    Usage(String),
    #[error("{path}: {message}")]
    Io { path: std::path::PathBuf, message: String },
}

impl Error {
    /// Every library error is bad input (exit code 2).
    pub fn exit_code(&self) -> i32 {
        2
    }
}
