//! Object routes: where an object can be carried, from where it lies to a point, round the
//! static obstacles and the other objects where they lie.
//!
//! A search's object paths find the way round the walls, but they wander; where two objects
//! travel together (dual_slalom: one pushed ahead of the other through both gaps) they are no
//! path for either alone. The carry shortcutter then needs a way of its own: an A* search over
//! a grid of object positions that keep the carry's clearance from every obstacle footprint, cut
//! down by string pulling to the few straight lines between the corners where the object turns
//! round a wall's end. Purely geometric (the scene's footprints), so it costs no MuJoCo steps.

use crate::geometry::Pose2;
use crate::scene::footprint::Footprint;
use crate::scene::Scene;
use super::transit::Open;
use std::collections::{BinaryHeap, HashMap};

/// Grid spacing of the search (m): fine enough to find a 0.35 m gap for a 0.23 m wide carry.
const SPACING: f64 = 0.025;
/// What the carry keeps from every obstacle beyond its own half-width (m): the robot steered
/// with an object lags and swings by a few centimetres.
const MARGIN: f64 = 0.06;
/// Within this distance of its start and its end, the route only needs to keep the object
/// itself off obstacles (m): an object may start, or have its goal, near a wall.
const END_RELIEF: f64 = 0.1;
/// Points of a straight line checked per metre.
const CHECKS_PER_M: f64 = 100.0;
/// The most grid positions the search expands before it gives up.
const MOST_EXPANSIONS: usize = 20_000;

/// The clearances of one carry: the half-width of object and robot together, and the object's
/// own radius.
#[derive(Clone, Copy, Debug)]
struct Clearance {
    carry: f64,
    object: f64,
}

/// What a route for object `t` must keep clear of, with everything else where `places` has it.
struct World<'a> {
    scene: &'a Scene,
    others: Vec<Footprint>,
    clearance: Clearance,
    ends: [[f64; 2]; 2],
}

impl World<'_> {
    /// Whether the object may be at `p`: inside the workspace and `clearance.carry` off every
    /// obstacle and other object (only `clearance.object`, near the route's ends).
    fn allows(&self, p: [f64; 2]) -> bool {
        self.allows_with(p, self.clearance.carry)
    }

    /// [`World::allows`] with clearance `carry` instead of the carry's own.
    fn allows_with(&self, p: [f64; 2], carry: f64) -> bool {
        let near_end = self.ends.iter().any(|e| (p[0] - e[0]).hypot(p[1] - e[1]) <= END_RELIEF);
        let c = if near_end { self.clearance.object } else { carry };
        if !self.scene.workspace.contains_within(p[0], p[1], self.clearance.object) {
            return false;
        }
        self.scene.shapes.obstacles.iter().chain(&self.others).all(|f| distance(f, p) >= c)
    }

    fn line_allowed(&self, a: [f64; 2], b: [f64; 2]) -> bool {
        self.line_allowed_with(a, b, self.clearance.carry)
    }

    fn line_allowed_with(&self, a: [f64; 2], b: [f64; 2], carry: f64) -> bool {
        points_on(a, b).all(|p| self.allows_with(p, carry))
    }
}

/// The points of the line from `a` to `b` that are checked, both ends included
/// (`CHECKS_PER_M` a metre).
fn points_on(a: [f64; 2], b: [f64; 2]) -> impl Iterator<Item = [f64; 2]> {
    let n = (((b[0] - a[0]).hypot(b[1] - a[1])) * CHECKS_PER_M).ceil().max(1.0) as usize;
    (0..=n).map(move |i| {
        let f = i as f64 / n as f64;
        [a[0] + f * (b[0] - a[0]), a[1] + f * (b[1] - a[1])]
    })
}

/// A way for object `t` from where `places` has it to `to`, keeping the carry's clearance from
/// static obstacles and from the other objects at their `places`: the corners to pass in turn,
/// `to` last (just `[to]` when the straight line is clear). `None` when there is no such way.
pub(crate) fn object_route(scene: &Scene, places: &[Pose2], t: usize, to: [f64; 2]) -> Option<Vec<[f64; 2]>> {
    let from = [places[t].x, places[t].y];
    let radius = footprints(scene, t).iter().map(reach).fold(0.0, f64::max);
    let clearance = Clearance { carry: radius.max(scene.robot.half_extents[1]) + MARGIN, object: radius };
    let others = places.iter().enumerate().filter(|&(j, _)| j != t).flat_map(|(j, pose)| footprints(scene, j).into_iter().map(move |f| f.placed(pose))).collect();
    let world = World { scene, others, clearance, ends: [from, to] };
    if world.line_allowed(from, to) {
        return Some(vec![to]);
    }
    let path = grid_path(&world, from, to)?;
    // String pulling: from each point, the furthest later point in a straight allowed line.
    let mut out = Vec::new();
    let mut i = 0;
    while i + 1 < path.len() {
        let j = (i + 1..path.len()).rev().find(|&j| j == i + 1 || world.line_allowed(path[i], path[j])).expect("i + 1 is in range");
        out.push(path[j]);
        i = j;
    }
    Some(without_slight_bends(&world, from, out))
}

/// Whether object `t`, carried in a straight line from `from` to `to`, must run into a static
/// obstacle: its centre passes nearer one than the object's inscribed radius (its smallest
/// half-extent), so some part of it would overlap the obstacle whatever its yaw. A carry along
/// such a line cannot land; the caller skips it without spending a step.
pub(crate) fn straight_hits_obstacle(scene: &Scene, t: usize, from: [f64; 2], to: [f64; 2]) -> bool {
    let h = scene.objects[t].properties.half_extents;
    let inscribed = h[0].min(h[1]);
    points_on(from, to).any(|p| scene.shapes.obstacles.iter().any(|o| distance(o, p) < inscribed))
}

/// A turn of less than this at a corner is a slight bend (rad).
const SLIGHT_BEND: f64 = 0.5;

/// The corners with the slight bends taken out where the straight line past them keeps the
/// clearance less its margin: string pulling round a wall's rounded clearance leaves several
/// close corners, and every corner can cost the carry a new grasp.
fn without_slight_bends(world: &World, from: [f64; 2], mut corners: Vec<[f64; 2]>) -> Vec<[f64; 2]> {
    let heading = |a: [f64; 2], b: [f64; 2]| (b[1] - a[1]).atan2(b[0] - a[0]);
    let mut k = 0;
    while k + 1 < corners.len() {
        let a = if k == 0 { from } else { corners[k - 1] };
        let (b, c) = (corners[k], corners[k + 1]);
        let turn = crate::geometry::wrap_angle(heading(b, c) - heading(a, b)).abs();
        if turn < SLIGHT_BEND && world.line_allowed_with(a, c, world.clearance.carry - MARGIN) {
            corners.remove(k);
        } else {
            k += 1;
        }
    }
    corners
}

/// Object `j`'s footprints in its body frame; for a scene read without them (a toy world), the
/// disc round its half-extents.
fn footprints(scene: &Scene, j: usize) -> Vec<Footprint> {
    match scene.shapes.objects.get(j) {
        Some(f) if !f.is_empty() => f.clone(),
        _ => {
            let h = scene.objects[j].properties.half_extents;
            vec![Footprint::Circle { center: [0.0, 0.0], radius: h[0].hypot(h[1]) }]
        }
    }
}

/// How far a footprint reaches from its body's origin (m).
fn reach(f: &Footprint) -> f64 {
    match f {
        Footprint::Circle { center, radius } => center[0].hypot(center[1]) + radius,
        Footprint::Polygon(ps) => ps.iter().map(|p| p[0].hypot(p[1])).fold(0.0, f64::max),
    }
}

/// Distance from a point to a footprint (0 inside it).
fn distance(f: &Footprint, p: [f64; 2]) -> f64 {
    match f {
        Footprint::Circle { center, radius } => ((p[0] - center[0]).hypot(p[1] - center[1]) - radius).max(0.0),
        Footprint::Polygon(ps) => {
            let n = ps.len();
            // Counter-clockwise: inside when left of (or on) every edge.
            let inside = n >= 3 && (0..n).all(|i| {
                let (a, b) = (ps[i], ps[(i + 1) % n]);
                (b[0] - a[0]) * (p[1] - a[1]) - (b[1] - a[1]) * (p[0] - a[0]) >= 0.0
            });
            if inside {
                return 0.0;
            }
            (0..n).map(|i| crate::geometry::point_segment_distance(p, ps[i], ps[(i + 1) % n])).fold(f64::INFINITY, f64::min)
        }
    }
}

/// A* over allowed grid positions, 8-connected, from the cell nearest `from` to the cell nearest
/// `to`: the path as points, `from` and `to` included.
fn grid_path(world: &World, from: [f64; 2], to: [f64; 2]) -> Option<Vec<[f64; 2]>> {
    let (lo, _) = world.scene.workspace.bounds();
    let point = |c: (i32, i32)| [lo[0] + c.0 as f64 * SPACING, lo[1] + c.1 as f64 * SPACING];
    let cell = |p: [f64; 2]| (((p[0] - lo[0]) / SPACING).round() as i32, ((p[1] - lo[1]) / SPACING).round() as i32);
    let (start, goal) = (cell(from), cell(to));
    let mut allowed: HashMap<(i32, i32), bool> = HashMap::new();
    let mut is_allowed = |c: (i32, i32)| *allowed.entry(c).or_insert_with(|| world.allows(point(c)));
    if !is_allowed(start) || !is_allowed(goal) {
        return None;
    }
    let h = |c: (i32, i32)| {
        let p = point(c);
        (p[0] - to[0]).hypot(p[1] - to[1])
    };
    let mut g: HashMap<(i32, i32), f64> = HashMap::from([(start, 0.0)]);
    let mut parent: HashMap<(i32, i32), (i32, i32)> = HashMap::new();
    let mut open = BinaryHeap::from([Open { f: h(start), cell: start }]);
    let mut closed: HashMap<(i32, i32), ()> = HashMap::new();
    let mut expansions = 0;
    while let Some(Open { cell: c, .. }) = open.pop() {
        if closed.insert(c, ()).is_some() {
            continue;
        }
        if c == goal {
            let mut cells = vec![c];
            while let Some(p) = parent.get(cells.last().expect("non-empty")) {
                cells.push(*p);
            }
            cells.reverse();
            // The end cells stand for the ends themselves.
            if cells.len() < 2 {
                return Some(vec![from, to]);
            }
            let mut path: Vec<[f64; 2]> = cells.into_iter().map(point).collect();
            let last = path.len() - 1;
            (path[0], path[last]) = (from, to);
            return Some(path);
        }
        expansions += 1;
        if expansions > MOST_EXPANSIONS {
            return None;
        }
        let gc = g[&c];
        for (dx, dy) in [(1, 0), (-1, 0), (0, 1), (0, -1), (1, 1), (1, -1), (-1, 1), (-1, -1)] {
            let q = (c.0 + dx, c.1 + dy);
            if closed.contains_key(&q) || !is_allowed(q) {
                continue;
            }
            // Diagonal moves must not cut a corner between two cells that are not allowed.
            if dx != 0 && dy != 0 && !(is_allowed((c.0 + dx, c.1)) && is_allowed((c.0, c.1 + dy))) {
                continue;
            }
            let gq = gc + SPACING * ((dx * dx + dy * dy) as f64).sqrt();
            if g.get(&q).is_some_and(|&old| old <= gq) {
                continue;
            }
            g.insert(q, gq);
            parent.insert(q, c);
            open.push(Open { f: gq + h(q), cell: q });
        }
    }
    None
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn distances_to_footprints_are_zero_inside_and_euclidean_outside() {
        let square = Footprint::Polygon(vec![[0.0, 0.0], [1.0, 0.0], [1.0, 1.0], [0.0, 1.0]]);
        assert_eq!(distance(&square, [0.5, 0.5]), 0.0);
        assert!((distance(&square, [2.0, 0.5]) - 1.0).abs() < 1e-12);
        assert!((distance(&square, [2.0, 2.0]) - 2f64.sqrt()).abs() < 1e-12);
        let disc = Footprint::Circle { center: [1.0, 0.0], radius: 0.5 };
        assert!((distance(&disc, [3.0, 0.0]) - 1.5).abs() < 1e-12);
        assert_eq!(distance(&disc, [1.2, 0.0]), 0.0);
        assert!((reach(&disc) - 1.5).abs() < 1e-12 && (reach(&square) - 2f64.sqrt()).abs() < 1e-12);
    }

    /// The tests that route through shipped scenes, loaded through MuJoCo.
    #[cfg(feature = "mujoco")]
    mod scenes {
        use super::*;

        fn scene(name: &str) -> std::sync::Arc<Scene> {
            let root = std::path::Path::new(env!("CARGO_MANIFEST_DIR"));
            crate::open_scene(&root.join(name), &Default::default()).unwrap().scene
        }

        /// The least distance from the line a-b to any static obstacle (points 1 mm apart).
        fn line_clearance(scene: &Scene, a: [f64; 2], b: [f64; 2]) -> f64 {
            let n = ((b[0] - a[0]).hypot(b[1] - a[1]) * 1000.0).ceil() as usize;
            (0..=n).map(|i| i as f64 / n.max(1) as f64).map(|f| [a[0] + f * (b[0] - a[0]), a[1] + f * (b[1] - a[1])]).flat_map(|p| scene.shapes.obstacles.iter().map(move |o| distance(o, p))).fold(f64::INFINITY, f64::min)
        }

        #[test]
        fn a_route_round_the_slalom_walls_keeps_the_carry_clear_of_them() {
            let scene = scene("scenes/slalom.xml");
            let goal = scene.objects[0].goal.unwrap().center();
            let route = object_route(&scene, &scene.start_objects, 0, goal).expect("a way through both gaps");
            assert_eq!(*route.last().unwrap(), goal);
            // Two walls to pass: a few corners, not the grid's many steps, and longer than straight.
            assert!((2..=6).contains(&route.len()), "{route:?}");
            let radius = scene.shapes.objects[0].iter().map(reach).fold(0.0, f64::max);
            let carry = radius.max(scene.robot.half_extents[1]) + MARGIN;
            let from = [scene.start_objects[0].x, scene.start_objects[0].y];
            let mut a = from;
            for &b in &route {
                // The slight bends were taken out where the line keeps the clearance less its margin.
                assert!(line_clearance(&scene, a, b) >= carry - MARGIN - 1e-9, "{a:?} -> {b:?} in {route:?}");
                assert!(scene.workspace.contains_within(b[0], b[1], radius), "{b:?}");
                a = b;
            }
            // The straight line would cross a wall.
            assert!(line_clearance(&scene, from, goal) < radius);
        }

        #[test]
        fn on_an_open_table_the_route_is_the_straight_line_and_a_closed_goal_has_none() {
            let open = scene("scenes/push_one.xml");
            let goal = open.objects[0].goal.unwrap().center();
            assert_eq!(object_route(&open, &open.start_objects, 0, goal), Some(vec![goal]));
            // Inside a wall there is no way.
            let slalom = scene("scenes/slalom.xml");
            let wall = slalom.obstacles[0].pose;
            assert_eq!(object_route(&slalom, &slalom.start_objects, 0, [wall.x, wall.y]), None);
        }

        #[test]
        fn a_straight_way_into_a_wall_is_told_from_one_beside_it() {
            let slalom = scene("scenes/slalom.xml");
            let from = [slalom.start_objects[0].x, slalom.start_objects[0].y];
            assert!(straight_hits_obstacle(&slalom, 0, from, slalom.objects[0].goal.unwrap().center()));
            // Short of the first wall, and on the open table, nothing is in the way.
            let wall = slalom.obstacles[0].pose;
            assert!(!straight_hits_obstacle(&slalom, 0, from, [wall.x - 0.3, from[1]]));
            let open = scene("scenes/push_one.xml");
            assert!(!straight_hits_obstacle(&open, 0, [open.start_objects[0].x, open.start_objects[0].y], open.objects[0].goal.unwrap().center()));
        }

        #[test]
        fn a_route_keeps_clear_of_the_other_objects_where_they_lie() {
            // dual_slalom: the cylinder's way to its goal passes the box's goal; with the box there,
            // the route keeps the carry's clearance from it.
            let scene = scene("scenes/dual_slalom.xml");
            let (boxed, cylinder) = (0, 1);
            let mut places = scene.start_objects.clone();
            let box_goal = scene.objects[boxed].goal.unwrap().center();
            places[boxed] = Pose2::new(box_goal[0], box_goal[1], 0.0);
            let goal = scene.objects[cylinder].goal.unwrap().center();
            let route = object_route(&scene, &places, cylinder, goal).expect("a way");
            let placed: Vec<Footprint> = scene.shapes.objects[boxed].iter().map(|f| f.placed(&places[boxed])).collect();
            let mut a = [places[cylinder].x, places[cylinder].y];
            for &b in &route {
                let n = 200;
                for i in 0..=n {
                    let f = i as f64 / n as f64;
                    let p = [a[0] + f * (b[0] - a[0]), a[1] + f * (b[1] - a[1])];
                    if (p[0] - goal[0]).hypot(p[1] - goal[1]) > END_RELIEF {
                        assert!(placed.iter().all(|o| distance(o, p) >= 0.05 + MARGIN), "{p:?} in {route:?}");
                    }
                }
                a = b;
            }
        }
    }
}
