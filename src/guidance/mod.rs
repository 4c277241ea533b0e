//! Guidance for transfer actions: a [`Generator`] of robot manipulation states and a
//! [`Policy`] of robot actions, both conditioned on the object's physical properties.
//! [`simple`] holds the paper's hand-made pair; learned ones plug into the same traits.

pub mod simple;

use crate::scene::Scene;

use crate::geometry::Pose2;
use crate::scene::PhysicalProperties;
use rand::RngCore;

/// The limits an action must respect: the robot's velocity limits and the duration range.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct ActionLimits {
    /// (min, max) of vx, vy (m/s) and vyaw (rad/s), from the actuators' ctrlrange.
    pub velocity: [[f64; 2]; 3],
    /// (min, max) action duration, seconds.
    pub duration: [f64; 2],
}

impl ActionLimits {
    /// Clamps a velocity command into the limits, scaling the translation uniformly so that
    /// the direction is kept.
    pub fn clamp_velocity(&self, v: [f64; 3]) -> [f64; 3] {
        let mut scale: f64 = 1.0;
        for k in 0..2 {
            let lim = if v[k] >= 0.0 { self.velocity[k][1] } else { -self.velocity[k][0] };
            if v[k].abs() > lim {
                scale = scale.min(lim / v[k].abs());
            }
        }
        let yaw = v[2].clamp(self.velocity[2][0], self.velocity[2][1]);
        [v[0] * scale, v[1] * scale, yaw]
    }
    pub fn clamp_duration(&self, d: f64) -> f64 {
        d.clamp(self.duration[0], self.duration[1])
    }
}

/// A robot action before discretisation: world-frame velocity and duration in seconds.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Command {
    pub ctrl: [f64; 3],
    pub duration: f64,
}

/// What a guidance query is about: one object, where it is and where it should go.
#[derive(Clone, Copy, Debug)]
pub struct ObjectQuery<'a> {
    pub object: Pose2,
    pub desired: Pose2,
    pub properties: &'a PhysicalProperties,
}

/// Proposes robot states from which object `query.object` can be pushed towards
/// `query.desired` in one action (the paper's QUERYGENERATOR). World frame in, world frame out.
pub trait Generator {
    fn sample(&mut self, query: &ObjectQuery, rng: &mut dyn RngCore) -> Pose2;

    /// Several samples for one query (learned generators batch them in one network call).
    fn sample_many(&mut self, query: &ObjectQuery, n: usize, rng: &mut dyn RngCore) -> Vec<Pose2> {
        (0..n).map(|_| self.sample(query, rng)).collect()
    }

    fn name(&self) -> &str;
}

/// The action that pushes the object towards its desired state from robot state `robot`
/// (the paper's QUERYPOLICY). Deterministic.
pub trait Policy {
    fn action(&mut self, robot: &Pose2, query: &ObjectQuery, limits: &ActionLimits) -> Command;

    fn name(&self) -> &str;
}

/// Builds the named guidance for a scene's robot: `simple`, or `learned` (not yet available).
///
/// # Errors
/// An unknown name, or learned guidance without models for this robot.
pub fn build(name: &str, scene: &Scene) -> Result<(Box<dyn Generator + Send>, Box<dyn Policy + Send>), String> {
    match name {
        "simple" => Ok((Box::new(simple::SimpleGenerator::new(scene.robot.push_face)), Box::new(simple::SimplePolicy))),
        "learned" => Err("--guidance learned: no trained models are available for this robot yet (models/ holds none); use --guidance simple".into()),
        other => Err(format!("--guidance '{other}': expected simple or learned")),
    }
}
