//! Benchmarks that report ratios measured side by side in one run, and counts noise cannot
//! touch (steps, propagations): the bridge's overhead (`physics`) and planner trials
//! (`run`, `record`), and the latency of guidance queries (`guidance`).

pub mod guidance;
pub mod physics;
pub mod record;
pub mod run;
pub mod io;
pub mod report;
