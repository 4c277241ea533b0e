//! The paper's simple hand-made guidance: the generator puts the robot next to the object on
//! the side opposite the push direction, facing it; the policy drives straight towards the
//! object's target position.

use super::{ActionLimits, Command, Generator, ObjectQuery, Policy};
use crate::geometry::{wrap_angle, Pose2};
use rand::{Rng, RngCore};

/// Where the robot's pushing face is, in its own frame (read from the scene).
#[derive(Clone, Copy, Debug)]
pub struct SimpleGenerator {
    /// x of the robot's pushing face in its frame: the front of the geoms on its centre line.
    pub push_face: f64,
    /// Gap left between the pushing face and the object, m.
    pub clearance: f64,
    /// Spread of the generated states: lateral offset sd (m) and yaw sd (rad).
    pub lateral_sd: f64,
    pub yaw_sd: f64,
}

impl SimpleGenerator {
    pub fn new(push_face: f64) -> Self {
        SimpleGenerator { push_face, clearance: 0.02, lateral_sd: 0.01, yaw_sd: 0.1 }
    }
}

/// How far the object reaches from its centre along direction `dir` (object frame unit vector).
fn extent_along(half: [f64; 2], dir: [f64; 2]) -> f64 {
    half[0] * dir[0].abs() + half[1] * dir[1].abs()
}

impl SimpleGenerator {
    /// The state behind the object for a push along `heading` (world), shifted `lateral` m to
    /// the left of the push line and turned `yaw_offset` rad from facing along it.
    fn behind(&self, q: &ObjectQuery, heading: f64, lateral: f64, yaw_offset: f64) -> Pose2 {
        let dir = [heading.cos(), heading.sin()];
        let local = q.object.rotate_into(dir);
        let back = extent_along(q.properties.half_extents, local) + self.clearance + self.push_face;
        Pose2::new(q.object.x - back * dir[0] - lateral * dir[1], q.object.y - back * dir[1] + lateral * dir[0], wrap_angle(heading + yaw_offset))
    }

    /// The generator's state without its noise: centred behind the object and facing the push
    /// (along the object's own x when the query asks for no displacement). Draws nothing.
    pub fn centred(&self, q: &ObjectQuery) -> Pose2 {
        let (dx, dy) = (q.desired.x - q.object.x, q.desired.y - q.object.y);
        let heading = if dx.hypot(dy) > 1e-9 { dy.atan2(dx) } else { q.object.yaw };
        self.behind(q, heading, 0.0, 0.0)
    }
}

impl Generator for SimpleGenerator {
    fn sample(&mut self, q: &ObjectQuery, rng: &mut dyn RngCore) -> Pose2 {
        let (dx, dy) = (q.desired.x - q.object.x, q.desired.y - q.object.y);
        let heading = if dx.hypot(dy) > 1e-9 { dy.atan2(dx) } else { rng.gen_range(-std::f64::consts::PI..std::f64::consts::PI) };
        let lateral = self.lateral_sd * standard_normal(rng);
        let yaw_offset = self.yaw_sd * standard_normal(rng);
        self.behind(q, heading, lateral, yaw_offset)
    }
    fn name(&self) -> &str {
        "simple"
    }
}

/// Drives the robot in a straight line towards the object's target position.
#[derive(Clone, Copy, Debug, Default)]
pub struct SimplePolicy;

impl Policy for SimplePolicy {
    fn action(&mut self, robot: &Pose2, q: &ObjectQuery, limits: &ActionLimits) -> Command {
        let (dx, dy) = (q.desired.x - robot.x, q.desired.y - robot.y);
        let dist = dx.hypot(dy);
        // The object is to travel |desired - object|; the robot moves along with it.
        let travel = q.desired.position_distance(&q.object);
        if dist < 1e-9 {
            return Command { ctrl: [0.0; 3], duration: limits.duration[0] };
        }
        let v = limits.clamp_velocity([dx / dist * 10.0, dy / dist * 10.0, 0.0]);
        let speed = v[0].hypot(v[1]);
        Command { ctrl: v, duration: limits.clamp_duration(travel / speed) }
    }
    fn name(&self) -> &str {
        "simple"
    }
}

/// A standard normal sample (Box-Muller), so that guidance needs only `RngCore`.
pub fn standard_normal(rng: &mut dyn RngCore) -> f64 {
    let u1: f64 = rng.gen_range(f64::EPSILON..1.0);
    let u2: f64 = rng.gen();
    (-2.0 * u1.ln()).sqrt() * (2.0 * std::f64::consts::PI * u2).cos()
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::scene::{PhysicalProperties, ShapeKind};
    use rand::SeedableRng;

    fn props() -> PhysicalProperties {
        PhysicalProperties { mass: 0.2, friction: 0.4, half_extents: [0.05, 0.05], shape: ShapeKind::Box }
    }

    #[test]
    fn simple_generator_stands_behind_the_object_facing_the_push() {
        let p = props();
        let q = ObjectQuery { object: Pose2::new(1.0, 0.0, 0.3), desired: Pose2::new(1.0, 0.5, 0.0), properties: &p };
        let mut g = SimpleGenerator::new(0.02);
        g.lateral_sd = 0.0;
        g.yaw_sd = 0.0;
        let mut rng = rand_chacha::ChaCha8Rng::seed_from_u64(1);
        let r = g.sample(&q, &mut rng);
        assert!(r.y < 0.0, "robot must be on the side opposite the push: {r:?}");
        assert!((r.x - 1.0).abs() < 1e-9);
        assert!((r.yaw - std::f64::consts::FRAC_PI_2).abs() < 1e-9, "faces +y");
        // The centred state is that noise-free sample, and it draws nothing from the stream.
        let before = rng.clone();
        assert_eq!(SimpleGenerator::new(0.02).centred(&q), r);
        assert_eq!(rng, before);
    }

    #[test]
    fn simple_policy_respects_limits_and_heads_to_target() {
        let p = props();
        let limits = ActionLimits { velocity: [[-0.6, 0.6], [-0.6, 0.6], [-1.4, 1.4]], duration: [0.05, 0.6] };
        let q = ObjectQuery { object: Pose2::new(0.5, 0.0, 0.0), desired: Pose2::new(1.5, 1.0, 0.0), properties: &p };
        let c = SimplePolicy.action(&Pose2::new(0.4, -0.1, 0.0), &q, &limits);
        assert!(c.ctrl[0].abs() <= 0.6 + 1e-12 && c.ctrl[1].abs() <= 0.6 + 1e-12);
        assert!((c.ctrl[1] / c.ctrl[0] - 1.1 / 1.1).abs() < 1e-9);
        assert!(c.duration <= 0.6 && c.duration >= 0.05);
    }

    #[test]
    fn clamp_velocity_keeps_direction() {
        let limits = ActionLimits { velocity: [[-0.6, 0.6], [-0.3, 0.3], [-1.4, 1.4]], duration: [0.05, 0.6] };
        let v = limits.clamp_velocity([1.0, -1.0, 3.0]);
        assert!((v[0] + v[1]).abs() < 1e-12 && (v[1] + 0.3).abs() < 1e-12 && v[2] == 1.4);
    }
}
