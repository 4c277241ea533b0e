//! The naive kinodynamic rearrangement RRT: composite-state samples, random controls, best of k.

use super::context::{Progress, Search};

pub fn run(search: &mut Search, progress: &mut dyn Progress) {
    super::hybrid_rrt::run(search, progress, 0.0);
}
