//! Footprints read from a compiled MuJoCo model (the `mujoco` feature).

use super::{convex_hull, circle_points, Footprint, SceneShapes, ARC_SAMPLES};
use crate::scene::mjcf::{box_corners, ModelView};
use crate::scene::read::{GEOM_BOX as BOX, GEOM_CAPSULE as CAPSULE, GEOM_CYLINDER as CYLINDER, GEOM_ELLIPSOID as ELLIPSOID, GEOM_MESH as MESH, GEOM_PLANE as PLANE, GEOM_SPHERE as SPHERE};
use crate::scene::{Object, Obstacle, Robot};
use nalgebra::{Isometry3, Point3, Quaternion, Translation3, UnitQuaternion, Vector3};

impl SceneShapes {
    pub(in crate::scene) fn new(v: &ModelView, robot: &Robot, objects: &[Object], obstacles: &[Obstacle]) -> SceneShapes {
        let of = |geoms: &[usize], body: usize| geoms.iter().filter_map(|&g| geom_footprint(v, g, body)).collect::<Vec<_>>();
        SceneShapes {
            robot: of(&robot.geoms, robot.body),
            objects: objects.iter().map(|o| of(&o.geoms, o.body)).collect(),
            obstacles: obstacles.iter().filter_map(|o| geom_footprint(v, o.geom, 0)).collect(),
        }
    }
}

/// A MuJoCo quaternion (w, x, y, z) as a rotation. MuJoCo normalises them when it compiles; a
/// zero quaternion (never compiled, but read defensively) is no rotation.
fn rotation(q: &[f64]) -> UnitQuaternion<f64> {
    UnitQuaternion::try_new(Quaternion::new(q[0], q[1], q[2], q[3]), 0.0).unwrap_or_else(UnitQuaternion::identity)
}

fn pose(pos: &[f64], quat: &[f64]) -> Isometry3<f64> {
    Isometry3::from_parts(Translation3::new(pos[0], pos[1], pos[2]), rotation(quat))
}

/// The geom's 3-D pose in the frame of `frame_body`, an ancestor of the geom's body (0 for the
/// world), composed through the welded bodies between them.
fn geom_pose_in(v: &ModelView, g: usize, frame_body: usize) -> Isometry3<f64> {
    let mut p = pose(v.geom_pos(g), v.geom_quat(g));
    let mut b = v.geom_body(g)[0] as usize;
    while b != frame_body && b != 0 {
        p = pose(v.body_pos(b), v.body_quat(b)) * p;
        b = v.body_parent(b)[0] as usize;
    }
    p
}

/// The top-down footprint of geom `g` in the frame of body `frame_body` (None for planes and
/// degenerate geoms).
pub fn geom_footprint(v: &ModelView, g: usize, frame_body: usize) -> Option<Footprint> {
    let kind = v.geom_type(g)[0];
    if kind == PLANE {
        return None;
    }
    let s = v.geom_size(g);
    let frame = geom_pose_in(v, g, frame_body);
    let p = frame.translation.vector;
    // A point of the geom frame, projected to the body frame's x-y.
    let proj = |l: [f64; 3]| {
        let w = frame * Point3::from(l);
        [w.x, w.y]
    };
    let axis = frame.rotation * Vector3::z();
    let upright = axis.x.hypot(axis.y) < 1e-9;
    let circle = |radius: f64| Footprint::Circle { center: [p[0], p[1]], radius };
    let fp = match kind {
        SPHERE => circle(s[0]),
        CAPSULE | CYLINDER if upright => circle(s[0]),
        CAPSULE => {
            // The projection of a capsule is the hull of the two end spheres' circles.
            let (a, b) = (proj([0.0, 0.0, s[1]]), proj([0.0, 0.0, -s[1]]));
            let mut pts = circle_points(a, s[0]);
            pts.extend(circle_points(b, s[0]));
            Footprint::Polygon(convex_hull(pts))
        }
        CYLINDER => {
            let mut pts = Vec::with_capacity(2 * ARC_SAMPLES);
            for z in [s[1], -s[1]] {
                for k in 0..ARC_SAMPLES {
                    let t = 2.0 * std::f64::consts::PI * k as f64 / ARC_SAMPLES as f64;
                    pts.push(proj([s[0] * t.cos(), s[0] * t.sin(), z]));
                }
            }
            Footprint::Polygon(convex_hull(pts))
        }
        BOX => Footprint::Polygon(convex_hull(box_corners([0.0; 3], [s[0], s[1], s[2]]).into_iter().map(proj).collect())),
        ELLIPSOID => {
            let mut pts = Vec::new();
            for i in 0..=12 {
                let phi = std::f64::consts::PI * i as f64 / 12.0;
                for k in 0..ARC_SAMPLES {
                    let t = 2.0 * std::f64::consts::PI * k as f64 / ARC_SAMPLES as f64;
                    pts.push(proj([s[0] * phi.sin() * t.cos(), s[1] * phi.sin() * t.sin(), s[2] * phi.cos()]));
                }
            }
            Footprint::Polygon(convex_hull(pts))
        }
        MESH if v.geom_dataid(g)[0] >= 0 => Footprint::Polygon(convex_hull(v.mesh_vertices(v.geom_dataid(g)[0] as usize).into_iter().map(proj).collect())),
        _ => {
            // Height fields, SDFs: the geom's bounding box in its own frame.
            let a = v.geom_aabb(g);
            Footprint::Polygon(convex_hull(box_corners([a[0], a[1], a[2]], [a[3], a[4], a[5]]).into_iter().map(proj).collect()))
        }
    };
    match &fp {
        Footprint::Circle { radius, .. } if radius.is_nan() || *radius <= 0.0 => None,
        Footprint::Polygon(ps) if ps.len() < 3 => None,
        _ => Some(fp),
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use std::path::Path;

    #[test]
    fn push_one_footprints_are_true_sizes() {
        let loaded = crate::scene::load(Path::new("scenes/push_one.xml")).expect("scene loads");
        let shapes = loaded.scene.shapes.clone();
        // The gripper: palm 4 x 17 cm and two fingers 10 x 2.4 cm, all rectangles.
        assert_eq!(shapes.robot.len(), 3);
        for f in &shapes.robot {
            let Footprint::Polygon(ps) = f else { panic!("robot box drawn as {f:?}") };
            assert_eq!(ps.len(), 4);
        }
        let (lo, hi) = shapes.robot[0].bounds();
        assert!(((hi[0] - lo[0]) - 0.04).abs() < 1e-9 && ((hi[1] - lo[1]) - 0.17).abs() < 1e-9);
        let (lo, hi) = shapes.robot[1].bounds();
        assert!((lo[0] - 0.02).abs() < 1e-9 && (hi[0] - 0.12).abs() < 1e-9 && (lo[1] - 0.061).abs() < 1e-9);
        // The box: 10 x 10 cm about its body origin.
        let (lo, hi) = shapes.objects[0][0].bounds();
        assert!((lo[0] + 0.05).abs() < 1e-9 && (hi[1] - 0.05).abs() < 1e-9);
    }

    #[test]
    fn wall_obstacle_is_its_rectangle_in_the_world() {
        let loaded = crate::scene::load(Path::new("scenes/two_boxes_wall.xml")).expect("scene loads");
        let shapes = loaded.scene.shapes.clone();
        assert_eq!(shapes.obstacles.len(), 1);
        let (lo, hi) = shapes.obstacles[0].bounds();
        assert!((lo[0] - 0.77).abs() < 1e-9 && (hi[0] - 0.83).abs() < 1e-9 && (lo[1] + 0.25).abs() < 1e-9 && (hi[1] - 0.25).abs() < 1e-9);
        // The heavy "box" is an upright cylinder: a circle.
        assert!(matches!(shapes.objects[1][0], Footprint::Circle { radius, .. } if (radius - 0.05).abs() < 1e-12));
    }
}
