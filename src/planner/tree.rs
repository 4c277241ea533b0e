//! The search tree over composite rest states, grouped into slices (object arrangements).
//!
//! Slices are indexed by a grid over the first object's position, so that finding a new
//! node's slice and the slice nearest to a desired arrangement do not scan every slice: a tree
//! of 10,000 iterations on a two-object scene holds about 11,000 slices, and the scans took
//! 11 % of planning time there. The grid answers exactly what the scans answered (the same
//! slice, the first of equals by index), so plans do not change.

use crate::geometry::{se2_distance, Pose2};
use std::collections::HashMap;
use crate::physics::{Action, RestState};
use crate::plan::ActionKind;

/// One propagated action on an edge, with the rest state it led to.
#[derive(Clone, Debug)]
pub struct EdgeStep {
    pub action: Action,
    /// What the action did: a transfer when it moved an object, whatever it was drawn as.
    pub kind: ActionKind,
    /// What the action was drawn as: a STEER transit, the policy's transfer, or a random
    /// control. A transit that pushed an object on its way is a transfer by `kind` and a
    /// transit here; plan files record `kind` only.
    pub intended: ActionKind,
    pub settle_steps: u32,
    pub end: RestState,
}

#[derive(Clone, Debug)]
pub struct Node {
    pub state: RestState,
    pub parent: Option<usize>,
    /// The actions from the parent to this node (one for slice-rrt; a whole primitive for
    /// hybrid-rrt, which treats it as a black box).
    pub edge: Vec<EdgeStep>,
    pub slice: usize,
}

/// A slice: the nodes that share one object arrangement (within the tolerance).
#[derive(Clone, Debug)]
pub struct Slice {
    pub arrangement: Vec<Pose2>,
    pub nodes: Vec<usize>,
}

#[derive(Clone, Debug)]
pub struct Tree {
    pub nodes: Vec<Node>,
    /// In creation order; add slices only through `Tree::add`, which keeps the grid in step.
    pub slices: Vec<Slice>,
    /// Two arrangements are the same slice when every object is within this (m, and rad).
    pub tolerance: f64,
    pub object_yaw_weight: f64,
    pub robot_yaw_weight: f64,
    grid: SliceGrid,
}

/// The slices by the grid cell of their first object's position (cells of `cell` metres, at
/// least the slice tolerance, so that a matching arrangement is at most one cell away).
#[derive(Clone, Debug)]
struct SliceGrid {
    cell: f64,
    cells: HashMap<(i64, i64), Vec<usize>>,
    /// The occupied cells' bounds (min x, min y, max x, max y), to end ring searches.
    bounds: Option<(i64, i64, i64, i64)>,
}

/// Cell size of the slice grid: coarse enough that a ring search visits few empty cells, fine
/// enough that one cell holds few slices.
const SLICE_GRID_CELL: f64 = 0.05;

impl SliceGrid {
    fn new(tolerance: f64) -> Self {
        SliceGrid { cell: SLICE_GRID_CELL.max(tolerance), cells: HashMap::new(), bounds: None }
    }

    fn key(&self, arrangement: &[Pose2]) -> (i64, i64) {
        match arrangement.first() {
            Some(p) => ((p.x / self.cell).floor() as i64, (p.y / self.cell).floor() as i64),
            None => (0, 0),
        }
    }

    fn insert(&mut self, arrangement: &[Pose2], slice: usize) {
        let k = self.key(arrangement);
        self.cells.entry(k).or_default().push(slice);
        self.bounds = Some(match self.bounds {
            None => (k.0, k.1, k.0, k.1),
            Some((x0, y0, x1, y1)) => (x0.min(k.0), y0.min(k.1), x1.max(k.0), y1.max(k.1)),
        });
    }

    /// The slices in the cells at Chebyshev distance exactly `ring` from `centre`.
    fn ring(&self, centre: (i64, i64), ring: i64, mut visit: impl FnMut(usize)) {
        let mut cell = |x: i64, y: i64| {
            if let Some(v) = self.cells.get(&(x, y)) {
                v.iter().for_each(|&s| visit(s));
            }
        };
        if ring == 0 {
            cell(centre.0, centre.1);
            return;
        }
        let (cx, cy) = centre;
        for x in cx - ring..=cx + ring {
            cell(x, cy - ring);
            cell(x, cy + ring);
        }
        for y in cy - ring + 1..=cy + ring - 1 {
            cell(cx - ring, y);
            cell(cx + ring, y);
        }
    }

    /// The largest ring around `centre` that still holds occupied cells.
    fn last_ring(&self, centre: (i64, i64)) -> i64 {
        match self.bounds {
            None => -1,
            Some((x0, y0, x1, y1)) => (centre.0 - x0).abs().max((x1 - centre.0).abs()).max((centre.1 - y0).abs()).max((y1 - centre.1).abs()),
        }
    }
}

/// Slice distance d_s: sum over objects of sqrt(dx^2 + dy^2 + (w * dyaw)^2), yaw wrapped.
pub fn slice_distance(a: &[Pose2], b: &[Pose2], yaw_weight: f64) -> f64 {
    a.iter().zip(b).map(|(p, q)| se2_distance(p, q, yaw_weight)).sum()
}

pub fn same_arrangement(a: &[Pose2], b: &[Pose2], tolerance: f64) -> bool {
    a.iter().zip(b).all(|(p, q)| p.position_distance(q) <= tolerance && crate::geometry::wrap_angle(p.yaw - q.yaw).abs() <= tolerance)
}

impl Tree {
    pub fn new(root: RestState, tolerance: f64, object_yaw_weight: f64, robot_yaw_weight: f64) -> Self {
        let mut grid = SliceGrid::new(tolerance);
        grid.insert(&root.objects, 0);
        let slice = Slice { arrangement: root.objects.clone(), nodes: vec![0] };
        Tree {
            nodes: vec![Node { state: root, parent: None, edge: Vec::new(), slice: 0 }],
            slices: vec![slice],
            tolerance,
            object_yaw_weight,
            robot_yaw_weight,
            grid,
        }
    }

    /// Adds a node below `parent`, placing it in the parent's slice, another matching slice,
    /// or a new one. Returns the new node's index.
    pub fn add(&mut self, parent: usize, edge: Vec<EdgeStep>) -> usize {
        let state = edge.last().expect("an edge has at least one action").end.clone();
        let parent_slice = self.nodes[parent].slice;
        let slice = if same_arrangement(&self.slices[parent_slice].arrangement, &state.objects, self.tolerance) {
            parent_slice
        } else if let Some(s) = self.matching_slice(&state.objects) {
            s
        } else {
            self.grid.insert(&state.objects, self.slices.len());
            self.slices.push(Slice { arrangement: state.objects.clone(), nodes: Vec::new() });
            self.slices.len() - 1
        };
        let id = self.nodes.len();
        self.slices[slice].nodes.push(id);
        self.nodes.push(Node { state, parent: Some(parent), edge, slice });
        id
    }

    /// The first slice (by index) with the same arrangement, if any: a match lies within the
    /// tolerance, so in the 3 x 3 cells around the arrangement's own.
    fn matching_slice(&self, objects: &[Pose2]) -> Option<usize> {
        let centre = self.grid.key(objects);
        let mut first: Option<usize> = None;
        for ring in 0..=1 {
            self.grid.ring(centre, ring, |s| {
                if first.is_none_or(|f| s < f) && same_arrangement(&self.slices[s].arrangement, objects, self.tolerance) {
                    first = Some(s);
                }
            });
        }
        first
    }

    /// The slice closest to a desired arrangement (first of equals, so deterministic).
    ///
    /// Rings of grid cells outwards from the desired first object's cell: a slice `r` rings
    /// away is at least (r - 1) cells from it, and d_s is at least that object's distance, so
    /// the search ends once that bound exceeds the best distance found.
    pub fn nearest_slice(&self, desired: &[Pose2]) -> usize {
        let centre = self.grid.key(desired);
        let mut best = (f64::INFINITY, 0);
        let last = self.grid.last_ring(centre);
        let mut ring = 0;
        while ring <= last && ((ring - 1).max(0) as f64) * self.grid.cell <= best.0 {
            self.grid.ring(centre, ring, |i| {
                let d = slice_distance(&self.slices[i].arrangement, desired, self.object_yaw_weight);
                if d < best.0 || (d == best.0 && i < best.1) {
                    best = (d, i);
                }
            });
            ring += 1;
        }
        best.1
    }

    /// `nearest_slice` by scanning every slice: the definition the grid search must match.
    #[cfg(test)]
    fn nearest_slice_by_scan(&self, desired: &[Pose2]) -> usize {
        let mut best = (f64::INFINITY, 0);
        for (i, s) in self.slices.iter().enumerate() {
            let d = slice_distance(&s.arrangement, desired, self.object_yaw_weight);
            if d < best.0 {
                best = (d, i);
            }
        }
        best.1
    }

    /// The node of `slice` whose robot state is closest to `robot` (d_Cr).
    pub fn nearest_in_slice(&self, slice: usize, robot: &Pose2) -> usize {
        let mut best = (f64::INFINITY, self.slices[slice].nodes[0]);
        for &n in &self.slices[slice].nodes {
            let d = se2_distance(&self.nodes[n].state.robot, robot, self.robot_yaw_weight);
            if d < best.0 {
                best = (d, n);
            }
        }
        best.1
    }

    /// The node closest to a composite state (robot_weight * d_Cr + d_s).
    pub fn nearest_composite(&self, robot: &Pose2, objects: &[Pose2], robot_weight: f64) -> usize {
        let mut best = (f64::INFINITY, 0);
        for (i, n) in self.nodes.iter().enumerate() {
            let d = composite_distance(&n.state, robot, objects, robot_weight, self.robot_yaw_weight, self.object_yaw_weight);
            if d < best.0 {
                best = (d, i);
            }
        }
        best.1
    }

    /// d_s from slice `slice` to the arrangement `desired` (what [`Tree::nearest_slice`] minimises).
    pub fn slice_distance_to(&self, slice: usize, desired: &[Pose2]) -> f64 {
        slice_distance(&self.slices[slice].arrangement, desired, self.object_yaw_weight)
    }

    /// d_Cr from node `node`'s robot state to `robot` (what [`Tree::nearest_in_slice`] minimises).
    pub fn robot_distance_to(&self, node: usize, robot: &Pose2) -> f64 {
        se2_distance(&self.nodes[node].state.robot, robot, self.robot_yaw_weight)
    }

    /// The composite distance of node `node` (what [`Tree::nearest_composite`] minimises).
    pub fn composite_distance_to(&self, node: usize, robot: &Pose2, objects: &[Pose2], robot_weight: f64) -> f64 {
        composite_distance(&self.nodes[node].state, robot, objects, robot_weight, self.robot_yaw_weight, self.object_yaw_weight)
    }

    /// The actions from the root to `node`, in order.
    pub fn path_to(&self, node: usize) -> Vec<EdgeStep> {
        let mut chain = Vec::new();
        let mut n = Some(node);
        while let Some(i) = n {
            chain.push(i);
            n = self.nodes[i].parent;
        }
        chain.iter().rev().flat_map(|&i| self.nodes[i].edge.iter().cloned()).collect()
    }
}

pub fn composite_distance(state: &RestState, robot: &Pose2, objects: &[Pose2], robot_weight: f64, robot_yaw_weight: f64, object_yaw_weight: f64) -> f64 {
    robot_weight * se2_distance(&state.robot, robot, robot_yaw_weight) + slice_distance(&state.objects, objects, object_yaw_weight)
}

#[cfg(test)]
mod tests {
    use super::*;

    fn state(robot: Pose2, objects: Vec<Pose2>) -> RestState {
        RestState { integration: vec![], qpos: vec![], robot, objects }
    }
    fn step(end: RestState) -> Vec<EdgeStep> {
        vec![EdgeStep { action: Action { ctrl: [0.0; 3], push_steps: 1 }, kind: ActionKind::Transit, intended: ActionKind::Transit, settle_steps: 0, end }]
    }

    #[test]
    fn transit_stays_in_slice_and_transfer_makes_a_new_one() {
        let o = vec![Pose2::new(1.0, 0.0, 0.0)];
        let mut t = Tree::new(state(Pose2::default(), o.clone()), 1e-3, 0.02, 0.1);
        let a = t.add(0, step(state(Pose2::new(0.3, 0.0, 0.0), vec![Pose2::new(1.0, 0.0005, 0.0)])));
        assert_eq!(t.nodes[a].slice, 0);
        let b = t.add(a, step(state(Pose2::new(0.5, 0.0, 0.0), vec![Pose2::new(1.2, 0.0, 0.0)])));
        assert_eq!(t.nodes[b].slice, 1);
        // Coming back to the first arrangement finds slice 0 again.
        let c = t.add(b, step(state(Pose2::new(0.5, 0.0, 0.0), o.clone())));
        assert_eq!(t.nodes[c].slice, 0);
        assert_eq!(t.path_to(c).len(), 3);
    }

    #[test]
    fn nearest_queries() {
        let mut t = Tree::new(state(Pose2::default(), vec![Pose2::new(0.0, 0.0, 0.0)]), 1e-3, 0.02, 0.1);
        t.add(0, step(state(Pose2::new(1.0, 0.0, 0.0), vec![Pose2::new(0.0, 0.0, 0.0)])));
        t.add(0, step(state(Pose2::new(0.0, 0.0, 0.0), vec![Pose2::new(1.0, 1.0, 0.0)])));
        assert_eq!(t.slices.len(), 2);
        assert_eq!(t.nearest_slice(&[Pose2::new(0.9, 0.8, 3.0)]), 1);
        assert_eq!(t.nearest_in_slice(0, &Pose2::new(0.8, 0.1, 0.0)), 1);
        assert_eq!(t.nearest_in_slice(0, &Pose2::new(0.1, 0.1, 0.0)), 0);
        assert_eq!(t.nearest_composite(&Pose2::new(0.0, 0.0, 0.0), &[Pose2::new(1.0, 1.0, 0.0)], 0.3), 2);
    }

    /// Random trees whose arrangements cluster (as a search's do, many within the tolerance
    /// of each other) and spread (far from any query): the grid gives the scan's answers.
    #[test]
    fn the_slice_grid_answers_what_a_scan_answers() {
        use rand::{Rng, SeedableRng};
        let mut rng = rand_chacha::ChaCha8Rng::seed_from_u64(5);
        for objects in 1..=3usize {
            let pose = |rng: &mut rand_chacha::ChaCha8Rng, spread: f64| Pose2::new(rng.gen_range(-spread..spread), rng.gen_range(-spread..spread), rng.gen_range(-3.2..3.2));
            let root: Vec<Pose2> = (0..objects).map(|_| pose(&mut rng, 1.0)).collect();
            let mut t = Tree::new(state(Pose2::default(), root.clone()), 1e-3, 0.02, 0.1);
            let mut arrangements = vec![root];
            for _ in 0..3000 {
                let parent = rng.gen_range(0..t.nodes.len());
                let base = arrangements[rng.gen_range(0..arrangements.len())].clone();
                // near duplicates (same slice or just outside the tolerance), moves, far jumps
                let next: Vec<Pose2> = match rng.gen_range(0..4) {
                    0 => base.iter().map(|p| Pose2::new(p.x + rng.gen_range(-8e-4..8e-4), p.y + rng.gen_range(-8e-4..8e-4), p.yaw)).collect(),
                    1 => base.iter().map(|p| Pose2::new(p.x + rng.gen_range(-3e-3..3e-3), p.y, p.yaw + rng.gen_range(-3e-3..3e-3))).collect(),
                    2 => base.iter().map(|p| Pose2::new(p.x + rng.gen_range(-0.1..0.1), p.y + rng.gen_range(-0.1..0.1), p.yaw)).collect(),
                    _ => (0..objects).map(|_| pose(&mut rng, 3.0)).collect(),
                };
                let before = t.slices.iter().position(|s| same_arrangement(&s.arrangement, &next, 1e-3));
                let id = t.add(parent, step(state(Pose2::default(), next.clone())));
                let parent_slice = t.nodes[parent].slice;
                let expected = if same_arrangement(&t.slices[parent_slice].arrangement, &next, 1e-3) { Some(parent_slice) } else { before };
                match expected {
                    Some(s) => assert_eq!(t.nodes[id].slice, s),
                    None => assert_eq!(t.nodes[id].slice, t.slices.len() - 1),
                }
                arrangements.push(next);
            }
            assert!(t.slices.len() > 500 && t.slices.len() < t.nodes.len(), "{} slices of {} nodes", t.slices.len(), t.nodes.len());
            for _ in 0..2000 {
                let spread = if rng.gen_bool(0.5) { 1.0 } else { 6.0 };
                let q: Vec<Pose2> = (0..objects).map(|_| pose(&mut rng, spread)).collect();
                assert_eq!(t.nearest_slice(&q), t.nearest_slice_by_scan(&q), "query {q:?}");
            }
            // a query exactly at an existing arrangement, and ties between equal slices
            let a = t.slices[7].arrangement.clone();
            assert_eq!(t.nearest_slice(&a), t.nearest_slice_by_scan(&a));
        }
    }

    #[test]
    fn slice_distance_wraps_yaw_and_weights_it() {
        let a = [Pose2::new(0.0, 0.0, 3.1), Pose2::new(1.0, 0.0, 0.0)];
        let b = [Pose2::new(0.0, 0.0, -3.1), Pose2::new(1.0, 0.3, 0.0)];
        let d = slice_distance(&a, &b, 0.5);
        let expected = 0.5 * (2.0 * std::f64::consts::PI - 6.2) + 0.3;
        assert!((d - expected).abs() < 1e-9, "{d} vs {expected}");
    }
}
