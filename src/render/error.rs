//! Why a picture could not be made; every variant names the output file.

use std::path::PathBuf;

#[derive(Debug, thiserror::Error)]
#[non_exhaustive]
pub enum RenderError {
    #[error("{path}: cannot write the picture: {source}")]
    Io { path: PathBuf, source: std::io::Error },
    #[error("{path}: unsupported picture format (the extension must be .svg, .png or .gif)")]
    UnsupportedExtension { path: PathBuf },
    #[error("{path}: cannot encode the picture: {message}")]
    Encode { path: PathBuf, message: String },
    #[error("{path}: invalid render options: {message}")]
    InvalidOptions { path: PathBuf, message: String },
    #[error("{path}: the plan does not fit the scene: {message}")]
    PlanMismatch { path: PathBuf, message: String },
    /// The plan's engine cannot run the scene (an animation re-simulates it there).
    #[error(transparent)]
    Engine(#[from] crate::physics::EngineError),
}
