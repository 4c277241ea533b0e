use std::path::PathBuf;

/// Why a URDF could not be imported. Every variant names the file, and those about its
/// content name the element (`joint 'wrist' (revolute)`, `link 'blade' collision 1`).
#[derive(Debug, thiserror::Error)]
#[non_exhaustive]
pub enum RobotError {
    #[error(transparent)]
    File(#[from] crate::files::FileError),
    /// urdf-rs could not read the XML (malformed, a required attribute missing).
    #[error("{path}: not a readable URDF: {message}")]
    Parse { path: PathBuf, message: String },
    /// The URDF is well formed but cannot be a nudge robot.
    #[error("{path}: {element}: {rule}")]
    Element { path: PathBuf, element: String, rule: String },
    /// A mesh file the URDF names is missing or unreadable.
    #[error("{path}: {element}: {message}")]
    Mesh { path: PathBuf, element: String, message: String },
    /// The MJCF written from the URDF does not compile or breaks a scene convention.
    #[error("{path}: the imported robot does not load in a test world: {source}")]
    Check { path: PathBuf, source: Box<crate::scene::SceneError> },
    #[error("{path}: cannot write: {source}")]
    Write { path: PathBuf, source: std::io::Error },
}

impl RobotError {
    pub(crate) fn element(path: &std::path::Path, element: impl Into<String>, rule: impl Into<String>) -> Self {
        RobotError::Element { path: path.to_path_buf(), element: element.into(), rule: rule.into() }
    }
}
