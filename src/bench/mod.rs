//! Benchmarks that report ratios measured side by side in one run, and counts noise cannot
//! touch (steps, propagations): the bridge's overhead (`physics`) and planner trials
//! (`run`, `record`), the latency of guidance queries (`guidance`), and the open-loop transfer
//! of plans to other engines and contact models (`transfer`).

#[cfg(feature = "mujoco")]
pub mod guidance;
pub mod physics;
pub mod record;
#[cfg(feature = "mujoco")]
pub mod run;
pub mod transfer;
pub mod io;
pub mod report;
