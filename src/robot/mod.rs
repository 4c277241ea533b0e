//! Robots from other descriptions. [`urdf`] reads a URDF pusher into one rigid body (its
//! fixed-joint links merged, their collision geometry and inertials carried over), and
//! [`writer`] writes that body as a nudge robot include (README, "Robots from URDF").

mod error;
pub mod mesh;
mod package;
pub mod urdf;
#[cfg(feature = "mujoco")]
pub mod writer;

pub use error::RobotError;
pub use urdf::{Geom, Inertial, Link, RigidRobot, Shape};
#[cfg(feature = "mujoco")]
pub use writer::{ImportSettings, Written};
