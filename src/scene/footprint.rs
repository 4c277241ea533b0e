//! Top-down footprints of MuJoCo geoms: the outline of a geom's projection onto the x-y plane,
//! read from the compiled model (`geom_type`, `geom_size`, `geom_pos`, `geom_quat`,
//! `geom_bodyid`) and expressed in the frame of the body that carries it (robot, object) or in
//! the world (static obstacles).
//!
//! Spheres and upright cylinders and capsules are circles; boxes are their rotated rectangles
//! (the hull of all eight corners, so a tilted box is right too); lying capsules are stadiums and
//! lying cylinders rectangles; ellipsoids are sampled; meshes are the hull of their vertices;
//! other types fall back to the hull of their bounding box.
//!
//! Reading them out of a compiled model is in `footprint/read.rs` (the `mujoco` feature).

use crate::geometry::Pose2;

#[cfg(feature = "mujoco")]
mod read;
#[cfg(feature = "mujoco")]
pub use read::geom_footprint;

/// Points sampled on a circle when a round shape becomes part of a polygon.
const ARC_SAMPLES: usize = 48;

/// A planar outline, in metres.
#[derive(Clone, Debug, PartialEq)]
pub enum Footprint {
    Circle { center: [f64; 2], radius: f64 },
    /// A convex polygon, counter-clockwise.
    Polygon(Vec<[f64; 2]>),
}

impl Footprint {
    /// The footprint moved from a body frame into the world by the body's planar pose.
    pub fn placed(&self, pose: &Pose2) -> Footprint {
        let map = |p: [f64; 2]| {
            let w = pose.compose(&Pose2::new(p[0], p[1], 0.0));
            [w.x, w.y]
        };
        match self {
            Footprint::Circle { center, radius } => Footprint::Circle { center: map(*center), radius: *radius },
            Footprint::Polygon(ps) => Footprint::Polygon(ps.iter().map(|&p| map(p)).collect()),
        }
    }

    /// Axis-aligned bounds (min, max).
    pub fn bounds(&self) -> ([f64; 2], [f64; 2]) {
        match self {
            Footprint::Circle { center, radius } => ([center[0] - radius, center[1] - radius], [center[0] + radius, center[1] + radius]),
            Footprint::Polygon(ps) => ps.iter().fold(([f64::INFINITY; 2], [f64::NEG_INFINITY; 2]), |(lo, hi), p| {
                ([lo[0].min(p[0]), lo[1].min(p[1])], [hi[0].max(p[0]), hi[1].max(p[1])])
            }),
        }
    }
}

/// The footprints of everything that is drawn, computed once per scene (when it is read), so
/// that pictures need no engine.
#[derive(Clone, Debug, Default)]
pub struct SceneShapes {
    /// In the robot body frame.
    pub robot: Vec<Footprint>,
    /// Per object (as `scene.objects`), in the object's body frame.
    pub objects: Vec<Vec<Footprint>>,
    /// In the world frame.
    pub obstacles: Vec<Footprint>,
}

/// Points on a circle, counter-clockwise.
pub fn circle_points(c: [f64; 2], r: f64) -> Vec<[f64; 2]> {
    (0..ARC_SAMPLES)
        .map(|k| {
            let t = 2.0 * std::f64::consts::PI * k as f64 / ARC_SAMPLES as f64;
            [c[0] + r * t.cos(), c[1] + r * t.sin()]
        })
        .collect()
}

/// Andrew's monotone chain: the convex hull, counter-clockwise, without repeated or collinear
/// points.
pub fn convex_hull(mut pts: Vec<[f64; 2]>) -> Vec<[f64; 2]> {
    pts.retain(|p| p[0].is_finite() && p[1].is_finite());
    pts.sort_by(|a, b| a[0].total_cmp(&b[0]).then(a[1].total_cmp(&b[1])));
    let scale = pts.iter().fold(0.0f64, |m, p| m.max(p[0].abs()).max(p[1].abs())).max(1e-12);
    let eps = 1e-12 * scale * scale;
    let cross = |o: [f64; 2], a: [f64; 2], b: [f64; 2]| (a[0] - o[0]) * (b[1] - o[1]) - (a[1] - o[1]) * (b[0] - o[0]);
    let mut hull: Vec<[f64; 2]> = Vec::with_capacity(pts.len() + 1);
    for pass in 0..2 {
        let start = hull.len();
        let iter: Box<dyn Iterator<Item = &[f64; 2]>> = if pass == 0 { Box::new(pts.iter()) } else { Box::new(pts.iter().rev()) };
        for &p in iter {
            while hull.len() >= start + 2 && cross(hull[hull.len() - 2], hull[hull.len() - 1], p) <= eps {
                hull.pop();
            }
            hull.push(p);
        }
        hull.pop();
    }
    hull
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn hull_of_square_with_duplicates_and_inner_points() {
        let pts = vec![[0.0, 0.0], [1.0, 0.0], [1.0, 1.0], [0.0, 1.0], [0.5, 0.5], [1.0, 1.0], [0.0, 0.0], [0.5, 0.0]];
        let h = convex_hull(pts);
        assert_eq!(h, vec![[0.0, 0.0], [1.0, 0.0], [1.0, 1.0], [0.0, 1.0]]);
    }

    #[test]
    fn placed_circle_and_polygon_follow_the_pose() {
        let pose = Pose2::new(1.0, 2.0, std::f64::consts::FRAC_PI_2);
        let c = Footprint::Circle { center: [0.1, 0.0], radius: 0.05 }.placed(&pose);
        let Footprint::Circle { center, radius } = c else { panic!() };
        assert!((center[0] - 1.0).abs() < 1e-12 && (center[1] - 2.1).abs() < 1e-12 && radius == 0.05);
        let p = Footprint::Polygon(vec![[0.0, 0.0], [0.2, 0.0], [0.2, 0.1]]).placed(&pose);
        let Footprint::Polygon(ps) = p else { panic!() };
        assert!((ps[1][0] - 1.0).abs() < 1e-12 && (ps[1][1] - 2.2).abs() < 1e-12);
    }
}
