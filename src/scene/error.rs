use std::path::PathBuf;

/// Why a scene could not be loaded. Every variant names the file.
#[derive(Debug, thiserror::Error)]
#[non_exhaustive]
pub enum SceneError {
    #[error("{path}: cannot read the scene: {source}")]
    Io { path: PathBuf, source: std::io::Error },
    #[error(transparent)]
    File(#[from] crate::files::FileError),
    #[error("{path}: the path is not valid UTF-8 or contains a NUL byte")]
    BadPath { path: PathBuf },
    /// MuJoCo's own compiler refused the MJCF.
    #[error("{path}: MuJoCo cannot compile the scene: {message}")]
    Compile { path: PathBuf, message: String },
    /// MuJoCo compiled the MJCF but warned (for example about a NaN in an attribute).
    #[error("{path}: MuJoCo warns while compiling the scene: {message}")]
    CompileWarning { path: PathBuf, message: String },
    /// More bodies than nudge takes (README, "Resource limits").
    #[error("{path}: {bodies} bodies; nudge takes at most {limit} (MuJoCo's compile time grows with the square of the body count, and every propagation steps them all)")]
    TooManyBodies { path: PathBuf, bodies: usize, limit: usize },
    /// A nudge scene convention (README "Scene conventions") is broken.
    #[error("{path}: {element}: {rule}")]
    Convention { path: PathBuf, element: String, rule: String },
}
