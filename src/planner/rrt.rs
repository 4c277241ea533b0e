//! The naive kinodynamic rearrangement RRT: composite-state samples, random controls, best of k
//! (HybridActionRRT without primitives).

use super::context::Search;

pub fn iteration(search: &mut Search) {
    super::hybrid_rrt::iteration(search, 0.0);
}
