//! Planar poses in SE(2) and the small amount of geometry the planner needs.

use serde::{Deserialize, Serialize};
use std::f64::consts::PI;

/// Wraps an angle into [-pi, pi).
pub fn wrap_angle(a: f64) -> f64 {
    let w = (a + PI).rem_euclid(2.0 * PI) - PI;
    // rem_euclid can return exactly 2*pi - tiny rounding for inputs just below -pi.
    if w >= PI {
        w - 2.0 * PI
    } else {
        w
    }
}

/// A planar pose (x, y, yaw) in metres and radians; serialised as `[x, y, yaw]`.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize, Default)]
#[serde(from = "[f64; 3]", into = "[f64; 3]")]
pub struct Pose2 {
    pub x: f64,
    pub y: f64,
    pub yaw: f64,
}

impl From<[f64; 3]> for Pose2 {
    fn from(a: [f64; 3]) -> Self {
        Pose2 { x: a[0], y: a[1], yaw: a[2] }
    }
}
impl From<Pose2> for [f64; 3] {
    fn from(p: Pose2) -> Self {
        [p.x, p.y, p.yaw]
    }
}

impl Pose2 {
    pub const fn new(x: f64, y: f64, yaw: f64) -> Self {
        Pose2 { x, y, yaw }
    }

    pub fn is_finite(&self) -> bool {
        self.x.is_finite() && self.y.is_finite() && self.yaw.is_finite()
    }

    /// The pose `other` expressed in this pose's frame.
    pub fn relative(&self, other: &Pose2) -> Pose2 {
        let (s, c) = self.yaw.sin_cos();
        let dx = other.x - self.x;
        let dy = other.y - self.y;
        Pose2 {
            x: c * dx + s * dy,
            y: -s * dx + c * dy,
            yaw: wrap_angle(other.yaw - self.yaw),
        }
    }

    /// Composes this pose with a pose given in its frame (inverse of [`Pose2::relative`]).
    pub fn compose(&self, local: &Pose2) -> Pose2 {
        let (s, c) = self.yaw.sin_cos();
        Pose2 {
            x: self.x + c * local.x - s * local.y,
            y: self.y + s * local.x + c * local.y,
            yaw: wrap_angle(self.yaw + local.yaw),
        }
    }

    /// Rotates a world-frame vector into this pose's frame.
    pub fn rotate_into(&self, v: [f64; 2]) -> [f64; 2] {
        let (s, c) = self.yaw.sin_cos();
        [c * v[0] + s * v[1], -s * v[0] + c * v[1]]
    }

    /// Rotates a vector from this pose's frame into the world frame.
    pub fn rotate_out(&self, v: [f64; 2]) -> [f64; 2] {
        let (s, c) = self.yaw.sin_cos();
        [c * v[0] - s * v[1], s * v[0] + c * v[1]]
    }

    /// Euclidean distance between the positions.
    pub fn position_distance(&self, other: &Pose2) -> f64 {
        (self.x - other.x).hypot(self.y - other.y)
    }
}

/// Weighted SE(2) distance: sqrt(dx^2 + dy^2 + (w_yaw * dyaw)^2), yaw wrapped.
pub fn se2_distance(a: &Pose2, b: &Pose2, yaw_weight: f64) -> f64 {
    let dx = a.x - b.x;
    let dy = a.y - b.y;
    let dyaw = yaw_weight * wrap_angle(a.yaw - b.yaw);
    (dx * dx + dy * dy + dyaw * dyaw).sqrt()
}

/// Distance from point `p` to the segment from `a` to `b`.
pub fn point_segment_distance(p: [f64; 2], a: [f64; 2], b: [f64; 2]) -> f64 {
    let (dx, dy) = (b[0] - a[0], b[1] - a[1]);
    let len2 = dx * dx + dy * dy;
    let f = if len2 > 0.0 { (((p[0] - a[0]) * dx + (p[1] - a[1]) * dy) / len2).clamp(0.0, 1.0) } else { 0.0 };
    (p[0] - a[0] - f * dx).hypot(p[1] - a[1] - f * dy)
}

/// An axis-aligned rectangle in some frame, given by its centre and half-extents.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
pub struct Rect {
    pub center: [f64; 2],
    pub half: [f64; 2],
}

impl Rect {
    pub fn contains(&self, x: f64, y: f64) -> bool {
        (x - self.center[0]).abs() <= self.half[0] && (y - self.center[1]).abs() <= self.half[1]
    }
    pub fn min(&self) -> [f64; 2] {
        [self.center[0] - self.half[0], self.center[1] - self.half[1]]
    }
    pub fn max(&self) -> [f64; 2] {
        [self.center[0] + self.half[0], self.center[1] + self.half[1]]
    }
}

/// Yaw of a rotation matrix stored row-major (MuJoCo's `xmat`), about world z.
pub fn yaw_of_mat(m: &[f64]) -> f64 {
    m[3].atan2(m[0])
}

/// Yaw of a unit quaternion (w, x, y, z) about world z.
pub fn yaw_of_quat(q: &[f64]) -> f64 {
    let (w, x, y, z) = (q[0], q[1], q[2], q[3]);
    (2.0 * (w * z + x * y)).atan2(1.0 - 2.0 * (y * y + z * z))
}

#[cfg(test)]
mod tests {
    #[test]
    fn point_segment_distance_measures_to_the_nearest_point_of_the_segment() {
        use super::point_segment_distance as d;
        assert!((d([0.5, 0.3], [0.0, 0.0], [1.0, 0.0]) - 0.3).abs() < 1e-12);
        assert!((d([2.0, 0.0], [0.0, 0.0], [1.0, 0.0]) - 1.0).abs() < 1e-12);
        assert!((d([-3.0, 4.0], [0.0, 0.0], [1.0, 0.0]) - 5.0).abs() < 1e-12);
        assert!((d([1.0, 1.0], [0.0, 0.0], [0.0, 0.0]) - 2f64.sqrt()).abs() < 1e-12);
    }

    use super::*;

    #[test]
    fn wrap_angle_stays_in_half_open_interval() {
        for a in [-10.0, -PI, -PI + 1e-12, 0.0, PI - 1e-12, PI, 3.0 * PI, 100.0] {
            let w = wrap_angle(a);
            assert!((-PI..PI).contains(&w), "{a} -> {w}");
            assert!(((a - w) / (2.0 * PI)).fract().abs() < 1e-9 || ((a - w) / (2.0 * PI)).fract().abs() > 1.0 - 1e-9);
        }
        assert_eq!(wrap_angle(PI), -PI);
        assert!((wrap_angle(1.5 * PI) + 0.5 * PI).abs() < 1e-12);
    }

    #[test]
    fn relative_and_compose_are_inverse() {
        let a = Pose2::new(0.3, -0.2, 2.5);
        let b = Pose2::new(-1.0, 0.7, -2.9);
        let r = a.relative(&b);
        let back = a.compose(&r);
        assert!(se2_distance(&back, &b, 1.0) < 1e-12);
    }

    #[test]
    fn se2_distance_wraps_yaw() {
        let a = Pose2::new(0.0, 0.0, PI - 0.01);
        let b = Pose2::new(0.0, 0.0, -PI + 0.01);
        assert!((se2_distance(&a, &b, 1.0) - 0.02).abs() < 1e-9);
    }

    #[test]
    fn yaw_from_quat_and_mat_agree() {
        let yaw: f64 = 0.7;
        let q = [(yaw / 2.0).cos(), 0.0, 0.0, (yaw / 2.0).sin()];
        let m = [yaw.cos(), -yaw.sin(), 0.0, yaw.sin(), yaw.cos(), 0.0, 0.0, 0.0, 1.0];
        assert!((yaw_of_quat(&q) - yaw).abs() < 1e-12);
        assert!((yaw_of_mat(&m) - yaw).abs() < 1e-12);
    }
}
