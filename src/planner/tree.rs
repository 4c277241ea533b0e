//! The search tree over composite rest states, grouped into slices (object arrangements).

use crate::geometry::{se2_distance, Pose2};
use crate::physics::{Action, RestState};
use crate::plan::ActionKind;

/// One propagated action on an edge, with the rest state it led to.
#[derive(Clone, Debug)]
pub struct EdgeStep {
    pub action: Action,
    pub kind: ActionKind,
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
    pub slices: Vec<Slice>,
    /// Two arrangements are the same slice when every object is within this (m, and rad).
    pub tolerance: f64,
    pub object_yaw_weight: f64,
    pub robot_yaw_weight: f64,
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
        let slice = Slice { arrangement: root.objects.clone(), nodes: vec![0] };
        Tree {
            nodes: vec![Node { state: root, parent: None, edge: Vec::new(), slice: 0 }],
            slices: vec![slice],
            tolerance,
            object_yaw_weight,
            robot_yaw_weight,
        }
    }

    /// Adds a node below `parent`, placing it in the parent's slice, another matching slice,
    /// or a new one. Returns the new node's index.
    pub fn add(&mut self, parent: usize, edge: Vec<EdgeStep>) -> usize {
        let state = edge.last().expect("an edge has at least one action").end.clone();
        let parent_slice = self.nodes[parent].slice;
        let slice = if same_arrangement(&self.slices[parent_slice].arrangement, &state.objects, self.tolerance) {
            parent_slice
        } else if let Some(s) = self.slices.iter().position(|s| same_arrangement(&s.arrangement, &state.objects, self.tolerance)) {
            s
        } else {
            self.slices.push(Slice { arrangement: state.objects.clone(), nodes: Vec::new() });
            self.slices.len() - 1
        };
        let id = self.nodes.len();
        self.slices[slice].nodes.push(id);
        self.nodes.push(Node { state, parent: Some(parent), edge, slice });
        id
    }

    /// The slice closest to a desired arrangement (first of equals, so deterministic).
    pub fn nearest_slice(&self, desired: &[Pose2]) -> usize {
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
        vec![EdgeStep { action: Action { ctrl: [0.0; 3], push_steps: 1 }, kind: ActionKind::Transit, settle_steps: 0, end }]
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

    #[test]
    fn slice_distance_wraps_yaw_and_weights_it() {
        let a = [Pose2::new(0.0, 0.0, 3.1), Pose2::new(1.0, 0.0, 0.0)];
        let b = [Pose2::new(0.0, 0.0, -3.1), Pose2::new(1.0, 0.3, 0.0)];
        let d = slice_distance(&a, &b, 0.5);
        let expected = 0.5 * (2.0 * std::f64::consts::PI - 6.2) + 0.3;
        assert!((d - expected).abs() < 1e-9, "{d} vs {expected}");
    }
}
