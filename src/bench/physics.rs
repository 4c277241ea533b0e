//! The bridge's overhead: `propagate` (restore, push, rest detection, validity checks at every
//! step) against the bare `mj_step` calls it makes, on the same actions, interleaved.

use crate::geometry::Pose2;
use crate::physics::{Action, Engine, RestState};
use crate::scene::Scene;
use rand::{Rng, SeedableRng};
use serde::Serialize;
use std::time::Instant;

#[derive(Clone, Debug, Serialize)]
pub struct PhysicsBench {
    pub scene: String,
    /// The engine measured (`mujoco`, `rapier`).
    pub engine: String,
    pub actions: usize,
    pub valid_actions: usize,
    pub mj_steps: u64,
    /// Bare `mj_step` calls per second (restore + the same step counts, no checks).
    pub bare_steps_per_s: f64,
    /// Steps per second inside `propagate`.
    pub propagate_steps_per_s: f64,
    /// Time of `propagate` over time of the bare steps it needs (1.0 = no overhead).
    pub overhead_ratio: f64,
    pub mean_propagate_ms: f64,
    pub mean_steps_per_action: f64,
}

/// Random actions (as the planners draw them) from the start state and from the states they
/// reach, each run once through `propagate` and once as bare steps, alternating, `rounds` times.
pub fn run(scene: &Scene, sim: &mut dyn Engine, actions: usize, rounds: usize, seed: u64) -> PhysicsBench {
    let start = sim.start_state(scene, &scene.start_qpos);
    let mut rng = rand_chacha::ChaCha8Rng::seed_from_u64(seed);
    let v = scene.robot.velocity_limits;
    let dt = scene.timestep;
    // Draw the workload once: (from state, action, push, settle).
    let mut work: Vec<(RestState, Action, u32, u32)> = Vec::with_capacity(actions);
    let mut state = start.clone();
    let mut valid = 0;
    for _ in 0..actions {
        let ctrl = [rng.gen_range(v[0][0]..=v[0][1]), rng.gen_range(v[1][0]..=v[1][1]), rng.gen_range(v[2][0]..=v[2][1])];
        let action = Action::from_duration(ctrl, rng.gen_range(0.05..=0.6), dt);
        let p = sim.propagate(&state, &action);
        work.push((state.clone(), action, p.push_steps, p.settle_steps));
        if let Ok(end) = p.outcome {
            valid += 1;
            state = end;
        } else {
            state = start.clone();
        }
    }
    let mut propagate_time = 0.0;
    let mut bare_time = 0.0;
    let mut steps = 0u64;
    let mut bare_steps = 0u64;
    for _ in 0..rounds {
        for (from, action, push, settle) in &work {
            let before = sim.counters().mj_steps;
            let t = Instant::now();
            let p = sim.propagate(from, action);
            propagate_time += t.elapsed().as_secs_f64();
            let made = sim.counters().mj_steps - before;
            steps += made;
            std::hint::black_box(&p);
            // The bare run: restore and exactly the steps propagate made (an invalid action
            // stops early, so count what it did).
            let (push, settle) = if p.outcome.is_ok() { (*push, *settle) } else { (made.min(*push as u64) as u32, made.saturating_sub(*push as u64) as u32) };
            let t = Instant::now();
            let end = sim.run_open_loop(from, action.ctrl, push, settle);
            bare_time += t.elapsed().as_secs_f64();
            bare_steps += (push + settle) as u64;
            std::hint::black_box::<&Pose2>(&end.robot);
        }
    }
    PhysicsBench {
        scene: scene.path.display().to_string(),
        engine: sim.kind().name().to_string(),
        actions,
        valid_actions: valid,
        mj_steps: steps,
        bare_steps_per_s: bare_steps as f64 / bare_time,
        propagate_steps_per_s: steps as f64 / propagate_time,
        overhead_ratio: (propagate_time / steps as f64) / (bare_time / bare_steps as f64),
        mean_propagate_ms: 1e3 * propagate_time / (rounds * actions) as f64,
        mean_steps_per_action: steps as f64 / (rounds * actions) as f64,
    }
}
