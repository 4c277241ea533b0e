//! Goal regions and the workspace: discs and rectangles in a site's frame.

use crate::geometry::Pose2;
use serde::{Deserialize, Serialize};

/// A planar region read from a site: a disc (sphere or cylinder site) or a rectangle (box site).
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
#[serde(tag = "shape", rename_all = "snake_case")]
pub enum Region {
    /// All points within `radius` of the centre.
    Disc { center: [f64; 2], radius: f64 },
    /// The rectangle with half-extents `half` in the frame `frame` (the site's pose).
    Rect { frame: Pose2, half: [f64; 2] },
}

impl Region {
    pub fn contains(&self, x: f64, y: f64) -> bool {
        match *self {
            Region::Disc { center, radius } => (x - center[0]).hypot(y - center[1]) <= radius,
            Region::Rect { frame, half } => {
                let local = frame.relative(&Pose2::new(x, y, 0.0));
                local.x.abs() <= half[0] && local.y.abs() <= half[1]
            }
        }
    }

    /// Whether a point lies in the region at least `margin` from its edge (or at its centre,
    /// for a region narrower than twice the margin).
    pub fn contains_within(&self, x: f64, y: f64, margin: f64) -> bool {
        match *self {
            Region::Disc { center, radius } => (x - center[0]).hypot(y - center[1]) <= (radius - margin).max(0.0),
            Region::Rect { frame, half } => {
                let local = frame.relative(&Pose2::new(x, y, 0.0));
                local.x.abs() <= (half[0] - margin).max(0.0) && local.y.abs() <= (half[1] - margin).max(0.0)
            }
        }
    }

    /// Distance from a point to the region (0 inside).
    pub fn distance(&self, x: f64, y: f64) -> f64 {
        match *self {
            Region::Disc { center, radius } => ((x - center[0]).hypot(y - center[1]) - radius).max(0.0),
            Region::Rect { frame, half } => {
                let local = frame.relative(&Pose2::new(x, y, 0.0));
                let dx = (local.x.abs() - half[0]).max(0.0);
                let dy = (local.y.abs() - half[1]).max(0.0);
                dx.hypot(dy)
            }
        }
    }

    pub fn center(&self) -> [f64; 2] {
        match *self {
            Region::Disc { center, .. } => center,
            Region::Rect { frame, .. } => [frame.x, frame.y],
        }
    }

    /// Maps a point of the unit square [0,1)^2 to a point of the region, uniformly by area.
    pub fn sample(&self, u: f64, v: f64) -> [f64; 2] {
        match *self {
            Region::Disc { center, radius } => {
                let r = radius * u.sqrt();
                let a = 2.0 * std::f64::consts::PI * v;
                [center[0] + r * a.cos(), center[1] + r * a.sin()]
            }
            Region::Rect { frame, half } => {
                let p = frame.compose(&Pose2::new((2.0 * u - 1.0) * half[0], (2.0 * v - 1.0) * half[1], 0.0));
                [p.x, p.y]
            }
        }
    }

    /// The axis-aligned bounding box (min, max) of the region in the world frame.
    pub fn bounds(&self) -> ([f64; 2], [f64; 2]) {
        match *self {
            Region::Disc { center, radius } => {
                ([center[0] - radius, center[1] - radius], [center[0] + radius, center[1] + radius])
            }
            Region::Rect { frame, half } => {
                let (s, c) = frame.yaw.sin_cos();
                let ex = c.abs() * half[0] + s.abs() * half[1];
                let ey = s.abs() * half[0] + c.abs() * half[1];
                ([frame.x - ex, frame.y - ey], [frame.x + ex, frame.y + ey])
            }
        }
    }
}

#[cfg(test)]
mod tests {
    #[test]
    fn contains_within_keeps_off_the_edge() {
        let disc = super::Region::Disc { center: [1.0, 0.0], radius: 0.15 };
        assert!(disc.contains(1.12, 0.0) && !disc.contains_within(1.12, 0.0, 0.05));
        assert!(disc.contains_within(1.09, 0.0, 0.05));
        let rect = super::Region::Rect { frame: crate::geometry::Pose2::new(0.0, 0.0, std::f64::consts::FRAC_PI_2), half: [0.2, 0.1] };
        assert!(rect.contains_within(0.04, 0.14, 0.05) && !rect.contains_within(0.06, 0.0, 0.05));
    }

    use super::*;

    #[test]
    fn disc_goal_contains_and_distance() {
        let g = Region::Disc { center: [1.4, 0.0], radius: 0.1 };
        assert!(g.contains(1.45, 0.05));
        assert!(!g.contains(1.52, 0.0));
        assert!((g.distance(1.7, 0.0) - 0.2).abs() < 1e-12);
        assert_eq!(g.distance(1.4, 0.0), 0.0);
    }

    #[test]
    fn rotated_box_goal_uses_site_frame() {
        let g = Region::Rect { frame: Pose2::new(1.0, 0.0, std::f64::consts::FRAC_PI_2), half: [0.3, 0.05] };
        // Rotated by 90 degrees: long along world y.
        assert!(g.contains(1.0, 0.25));
        assert!(!g.contains(1.25, 0.0));
        assert!((g.distance(1.0, 0.4) - 0.1).abs() < 1e-12);
    }

    #[test]
    fn samples_fall_inside() {
        let regions = [
            Region::Disc { center: [0.2, -0.1], radius: 0.15 },
            Region::Rect { frame: Pose2::new(0.0, 1.0, 0.4), half: [0.2, 0.1] },
        ];
        for r in regions {
            for i in 0..20 {
                for j in 0..20 {
                    let p = r.sample(i as f64 / 20.0, j as f64 / 20.0);
                    assert!(r.contains(p[0], p[1]) || r.distance(p[0], p[1]) < 1e-12);
                }
            }
        }
    }
}
