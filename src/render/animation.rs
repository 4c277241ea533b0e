//! Re-simulating a plan for its animation: the plan replayed open loop through
//! [`Engine::run_open_loop_with`] exactly as `nudge replay` does (push steps with
//! `ctrl`, then the recorded settle steps), sampling the state every `frame_every_steps` steps
//! of the whole plan, so pushes and settling are seen, not only the rest states.

use crate::physics::Engine;
use crate::plan::{ActionKind, Plan};
use crate::scene::Scene;

/// One sampled state.
#[derive(Clone, Debug, PartialEq)]
pub struct Sample {
    pub qpos: Vec<f64>,
    /// Steps since the start of the plan.
    pub step: u64,
    /// The action being executed (None at the start state).
    pub action: Option<usize>,
}

/// Samples the plan's motion: the start state, every `every`-th step, and the final state.
pub fn sample_plan(scene: &Scene, engine: &mut dyn Engine, plan: &Plan, every: u32) -> Vec<Sample> {
    let every = every.max(1) as u64;
    let sim = engine;
    let mut state = sim.start_state(scene, &plan.start_qpos);
    let mut out = vec![Sample { qpos: state.qpos.clone(), step: 0, action: None }];
    let mut step = 0u64;
    for (k, a) in plan.actions.iter().enumerate() {
        state = sim.run_open_loop_with(&state, a.ctrl, a.push_steps, a.settle_steps, &mut |qpos: &[f64]| {
            step += 1;
            if step % every == 0 {
                out.push(Sample { qpos: qpos.to_vec(), step, action: Some(k) });
            }
        });
    }
    if out.last().map(|s| s.step) != Some(step) {
        out.push(Sample { qpos: state.qpos.clone(), step, action: plan.actions.len().checked_sub(1) });
    }
    out
}

/// The clock shown on a frame: simulated time and which action runs.
pub fn clock(sample: &Sample, plan: &Plan, timestep: f64) -> String {
    let t = sample.step as f64 * timestep;
    match sample.action {
        None => format!("t = {t:.2} s   start"),
        Some(k) => {
            let kind = match plan.actions[k].kind {
                ActionKind::Transit => "transit",
                ActionKind::Transfer => "transfer",
                ActionKind::Random => "random",
            };
            format!("t = {t:.2} s   action {} of {}: {kind}", k + 1, plan.actions.len())
        }
    }
}
