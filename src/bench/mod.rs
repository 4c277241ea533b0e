//! Benchmarks that report ratios measured side by side in one run, and counts noise cannot
//! touch (steps, propagations).

pub mod physics;
