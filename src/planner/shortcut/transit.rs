//! Transit routes: where the robot goes, alone and touching nothing, from where it is to a pose
//! near an object it is about to grasp.
//!
//! The robot's poses are checked statically against the present arrangement (the objects do not
//! move during a transit), so a route costs collision queries, never MuJoCo steps. A straight
//! line is tried first; then an A* search over a grid of positions at the goal's yaw finds a way
//! round objects and walls, and string pulling cuts the grid path down to the few straight lines
//! that the robot then steers along.

use super::{line_is_free, Touch};
use crate::geometry::Pose2;
use crate::physics::{Contact, RestState};
use crate::planner::context::Search;
use std::cmp::Ordering;
use std::collections::{BinaryHeap, HashMap};

/// Grid spacing of the search (m): about a third of the gripper's width, fine enough to pass
/// between two objects a robot can pass between.
const SPACING: f64 = 0.05;
/// How far from the start and the goal the grid is joined to them (m).
const JOIN_RADIUS: f64 = 0.16;
/// How far grid positions keep from the workspace's edge (m): a robot steered along the edge
/// overshoots it by a few millimetres.
const EDGE_MARGIN: f64 = 0.03;
/// What the robot keeps from everything on the lines that string pulling draws between grid
/// positions, where it touches nothing (m): a velocity-driven robot steered along a line
/// strays from it by a centimetre or two, and a line that grazes a wall's end then hits it.
/// Through a gap the robot fits with less to spare, the line keeps what there is ([`route`]).
const MARGIN: f64 = 0.02;
/// The most grid positions the search expands before it gives up.
const MOST_EXPANSIONS: usize = 4000;

/// What the route's first and last lines may touch: the first may leave the object the robot
/// holds, the last may close in on the object it is going to grasp.
#[derive(Clone, Copy, Debug)]
pub(crate) struct Ends {
    pub first: Touch,
    pub last: Touch,
}

/// A route from `start` to `goal` through the arrangement of `at`: the poses to steer through
/// (the last is `goal`), as few straight lines as string pulling leaves; `None` when the search
/// finds none within its limits. From each pose the pulling takes the furthest line that keeps
/// `MARGIN`; where none beyond the next grid cell does (a gap or a corridor that the robot fits
/// with less than the margin), the furthest free line, one action where grid hops took one
/// every 5 cm.
pub(crate) fn route(search: &mut Search, at: &RestState, start: &Pose2, goal: &Pose2, ends: Ends) -> Option<Vec<Pose2>> {
    if line_is_free(search, at, start, goal, combine(ends.first, ends.last)) {
        return Some(vec![*goal]);
    }
    let path = grid_path(search, at, start, goal, ends)?;
    // String pulling: from each pose, the furthest later pose of the path in a straight free line.
    let mut out = Vec::new();
    let mut i = 0;
    let n = path.len();
    // What the line from path[i] to path[j] may touch: the first leaves, the last closes in.
    let touch = |i: usize, j: usize| match (i == 0, j == n - 1) {
        (true, true) => combine(ends.first, ends.last),
        (true, false) => ends.first,
        (false, true) => ends.last,
        (false, false) => Touch::Nothing,
    };
    while i + 1 < n {
        let mut j = n - 1;
        while j > i + 1 {
            let t = touch(i, j);
            // A line that touches nothing keeps a margin: a steered robot strays from it.
            let free = if t == Touch::Nothing { line_keeps_margin(search, at, &path[i], &path[j]) } else { line_is_free(search, at, &path[i], &path[j], t) };
            if free {
                break;
            }
            j -= 1;
        }
        if j == i + 1 {
            // No longer line keeps the margin (a narrow place): the furthest free line
            // (grid hops through it would keep no margin either, an action every 5 cm).
            j = (i + 1..n).rev().find(|&k| line_is_free(search, at, &path[i], &path[k], touch(i, k)))?;
        }
        out.push(path[j]);
        i = j;
    }
    Some(out)
}

/// Whether the robot's line from `a` to `b` touches nothing, nor do the lines `MARGIN` to
/// either side of it.
fn line_keeps_margin(search: &mut Search, at: &RestState, a: &Pose2, b: &Pose2) -> bool {
    let len = a.position_distance(b);
    let n = if len > 1e-9 { [-(b.y - a.y) / len, (b.x - a.x) / len] } else { [0.0, 0.0] };
    [0.0, MARGIN, -MARGIN].into_iter().all(|d| {
        let shift = |p: &Pose2| Pose2::new(p.x + d * n[0], p.y + d * n[1], p.yaw);
        line_is_free(search, at, &shift(a), &shift(b), Touch::Nothing)
    })
}

/// What a single line that is both the first and the last may touch.
pub(crate) fn combine(a: Touch, b: Touch) -> Touch {
    match (a, b) {
        (Touch::Nothing, t) | (t, Touch::Nothing) => t,
        (Touch::Only(i), Touch::Only(j)) if i == j => Touch::Only(i),
        (Touch::Only(i), Touch::Only(j)) => Touch::Either(i, j),
        _ => Touch::Objects,
    }
}

/// An open grid cell of an A* search, by its estimated total cost `f` (also the object
/// routes' search).
#[derive(Clone, Copy, PartialEq)]
pub(super) struct Open {
    pub f: f64,
    pub cell: (i32, i32),
}
impl Eq for Open {}
impl Ord for Open {
    fn cmp(&self, other: &Self) -> Ordering {
        // A min-heap on f, ties broken by cell so that the order is deterministic.
        other.f.total_cmp(&self.f).then_with(|| other.cell.cmp(&self.cell))
    }
}
impl PartialOrd for Open {
    fn partial_cmp(&self, other: &Self) -> Option<Ordering> {
        Some(self.cmp(other))
    }
}

/// A* over grid positions at the goal's yaw, joined to the start and the goal by free lines
/// within `JOIN_RADIUS`: the path as poses, start and goal included.
fn grid_path(search: &mut Search, at: &RestState, start: &Pose2, goal: &Pose2, ends: Ends) -> Option<Vec<Pose2>> {
    let (lo, hi) = search.scene.workspace.bounds();
    let (lo, hi) = ([lo[0] + EDGE_MARGIN, lo[1] + EDGE_MARGIN], [hi[0] - EDGE_MARGIN, hi[1] - EDGE_MARGIN]);
    let yaw = goal.yaw;
    let pose = |c: (i32, i32)| Pose2::new(lo[0] + c.0 as f64 * SPACING, lo[1] + c.1 as f64 * SPACING, yaw);
    let cells = (((hi[0] - lo[0]) / SPACING) as i32, ((hi[1] - lo[1]) / SPACING) as i32);
    let inside = |c: (i32, i32)| c.0 >= 0 && c.1 >= 0 && c.0 <= cells.0 && c.1 <= cells.1;
    let near = |p: &Pose2| {
        let r = (JOIN_RADIUS / SPACING).ceil() as i32;
        let c = (((p.x - lo[0]) / SPACING).round() as i32, ((p.y - lo[1]) / SPACING).round() as i32);
        let mut out = Vec::new();
        for dx in -r..=r {
            for dy in -r..=r {
                let q = (c.0 + dx, c.1 + dy);
                if inside(q) && pose(q).position_distance(p) <= JOIN_RADIUS {
                    out.push(q);
                }
            }
        }
        // Nearest first, so that the joins tried first are the short ones.
        out.sort_by(|a, b| pose(*a).position_distance(p).total_cmp(&pose(*b).position_distance(p)).then(a.cmp(b)));
        out
    };
    let mut free: HashMap<(i32, i32), bool> = HashMap::new();
    let mut is_free = |search: &mut Search, c: (i32, i32)| *free.entry(c).or_insert_with(|| search.sim.robot_contact(at, &pose(c)) == Contact::Free);

    // Cells from which the goal is reached by a free line.
    let mut exits: HashMap<(i32, i32), ()> = HashMap::new();
    for c in near(goal) {
        if is_free(search, c) && line_is_free(search, at, &pose(c), goal, ends.last) {
            exits.insert(c, ());
        }
    }
    if exits.is_empty() {
        return None;
    }
    let h = |c: (i32, i32)| pose(c).position_distance(goal);
    let mut g: HashMap<(i32, i32), f64> = HashMap::new();
    let mut parent: HashMap<(i32, i32), Option<(i32, i32)>> = HashMap::new();
    let mut open = BinaryHeap::new();
    for c in near(start) {
        if is_free(search, c) && line_is_free(search, at, start, &pose(c), ends.first) {
            let d = start.position_distance(&pose(c));
            g.insert(c, d);
            parent.insert(c, None);
            open.push(Open { f: d + h(c), cell: c });
        }
    }
    let mut expansions = 0;
    let mut closed: HashMap<(i32, i32), ()> = HashMap::new();
    while let Some(Open { cell, .. }) = open.pop() {
        if closed.insert(cell, ()).is_some() {
            continue;
        }
        if exits.contains_key(&cell) {
            let mut cells = vec![cell];
            while let Some(Some(p)) = parent.get(cells.last().expect("non-empty")) {
                cells.push(*p);
            }
            cells.reverse();
            let mut path = vec![*start];
            path.extend(cells.into_iter().map(pose));
            path.push(*goal);
            return Some(path);
        }
        expansions += 1;
        if expansions > MOST_EXPANSIONS {
            return None;
        }
        let gc = g[&cell];
        for (dx, dy) in [(1, 0), (-1, 0), (0, 1), (0, -1), (1, 1), (1, -1), (-1, 1), (-1, -1)] {
            let q = (cell.0 + dx, cell.1 + dy);
            if !inside(q) || closed.contains_key(&q) || !is_free(search, q) {
                continue;
            }
            let step = SPACING * ((dx * dx + dy * dy) as f64).sqrt();
            let gq = gc + step;
            if g.get(&q).is_some_and(|&old| old <= gq) {
                continue;
            }
            // Diagonal moves must not cut a corner between two occupied cells.
            if dx != 0 && dy != 0 && !(is_free(search, (cell.0 + dx, cell.1)) && is_free(search, (cell.0, cell.1 + dy))) {
                continue;
            }
            g.insert(q, gq);
            parent.insert(q, Some(cell));
            open.push(Open { f: gq + h(q), cell: q });
        }
    }
    None
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn combining_touch_rules_allows_what_either_allows() {
        assert_eq!(combine(Touch::Nothing, Touch::Only(2)), Touch::Only(2));
        assert_eq!(combine(Touch::Only(1), Touch::Nothing), Touch::Only(1));
        assert_eq!(combine(Touch::Only(1), Touch::Only(1)), Touch::Only(1));
        assert_eq!(combine(Touch::Only(1), Touch::Only(2)), Touch::Either(1, 2));
        assert_eq!(combine(Touch::Nothing, Touch::Nothing), Touch::Nothing);
    }

    /// The tests that search a shipped scene or a fixture, loaded through MuJoCo.
    #[cfg(feature = "mujoco")]
    mod scenes {
        use super::*;
        use crate::guidance::simple::{SimpleGenerator, SimplePolicy};
        use crate::physics::MujocoPropagator;
        use crate::planner::{Guidance, PlannerParams};
        use std::sync::atomic::AtomicBool;

        /// Runs `f` on a search of the scene at `path` (from the repository's root), at its start.
        fn with_scene(path: &str, f: impl FnOnce(&mut Search, &RestState)) {
            let root = std::path::Path::new(env!("CARGO_MANIFEST_DIR"));
            let loaded = crate::open_scene(&root.join(path), &Default::default()).unwrap();
            let mut sim = MujocoPropagator::new(&loaded, Default::default());
            let (mut generator, mut policy) = (SimpleGenerator::new(loaded.scene.robot.push_face), SimplePolicy);
            let params = PlannerParams::default();
            let stop = AtomicBool::new(false);
            let guidance = Guidance { name: "simple".into(), generator: &mut generator, policy: &mut policy };
            let mut search = Search::new(&loaded.scene, &mut sim, guidance, &params, 1, &stop);
            let at = search.tree.nodes[0].state.clone();
            f(&mut search, &at);
        }

        #[test]
        fn a_route_through_a_corridor_too_narrow_for_the_margin_takes_a_few_lines() {
            // The corridor (tests/fixtures/corridor.xml) is 3 cm wider than the gripper, so no
            // line through it keeps the margin; pulled by margins alone, the route hopped
            // through it from grid cell to grid cell, an action every 5 cm.
            with_scene("tests/fixtures/corridor.xml", |search, at| {
                let (start, goal) = (at.robot, Pose2::new(1.3, -0.3, 0.0));
                assert!(!line_is_free(search, at, &start, &goal, Touch::Nothing), "the test needs the walls in the way");
                let route = route(search, at, &start, &goal, Ends { first: Touch::Nothing, last: Touch::Nothing }).expect("a way through the corridor");
                assert!(route.len() <= 4, "a few lines: {route:?}");
                let mut a = start;
                for (k, b) in route.iter().enumerate() {
                    assert!(line_is_free(search, at, &a, b, Touch::Nothing), "line {k} of {route:?}");
                    a = *b;
                }
                assert_eq!(*route.last().unwrap(), goal);
            });
        }

        #[test]
        fn a_route_round_a_wall_is_free_everywhere_and_costs_no_physics_steps() {
            with_scene("scenes/slalom.xml", |search, at| {
                // From the start, left of slalom's first wall, to a pose right of it.
                let (start, goal) = (at.robot, Pose2::new(1.0, 0.0, 0.0));
                assert!(!line_is_free(search, at, &start, &goal, Touch::Only(0)), "the test needs a wall in the way");
                let steps = search.sim.counters().mj_steps;
                let route = route(search, at, &start, &goal, Ends { first: Touch::Only(0), last: Touch::Nothing }).expect("a way round the wall");
                assert_eq!(search.sim.counters().mj_steps, steps, "a route is found by collision queries alone");
                assert_eq!(*route.last().unwrap(), goal);
                assert!(route.len() <= 5, "string pulling leaves a few lines: {route:?}");
                let mut a = start;
                for (k, b) in route.iter().enumerate() {
                    assert!(line_is_free(search, at, &a, b, if k == 0 { Touch::Only(0) } else { Touch::Nothing }), "line {k} of {route:?}");
                    // The lines that touch nothing keep a margin to either side.
                    assert!(k == 0 || line_keeps_margin(search, at, &a, b), "line {k} of {route:?}");
                    a = *b;
                }
            });
        }
    }
}
