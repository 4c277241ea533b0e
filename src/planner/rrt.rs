//! The naive kinodynamic rearrangement RRT: composite-state samples, random controls, best of k
//! (HybridActionRRT without primitives).

use super::context::{Explorer, Extension};
use super::tree::Tree;

pub fn explore(ex: &mut Explorer, tree: &Tree) -> Extension {
    super::hybrid_rrt::explore(ex, tree, 0.0)
}
