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
    /// With several engines in one run: this engine's `propagate` step rate over the first's.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub propagate_rate_vs_first: Option<f64>,
}

/// A workload: random actions (as the planners draw them) from the start state and from the
/// states they reach in one engine.
pub struct Workload {
    /// (from state, action, push steps, settle steps) of each action.
    work: Vec<(RestState, Action, u32, u32)>,
    valid: usize,
}

/// The time spent so far on a workload, and the steps made.
#[derive(Clone, Copy, Debug, Default)]
pub struct Timing {
    propagate_s: f64,
    bare_s: f64,
    steps: u64,
    bare_steps: u64,
    rounds: usize,
}

/// Draws `actions` random actions from `seed` and runs them once in `sim`, each from the state
/// the last valid one reached (from the start after an invalid one). The draws do not depend on
/// the engine: two engines given the same seed get the same actions (from their own states).
pub fn prepare(scene: &Scene, sim: &mut dyn Engine, actions: usize, seed: u64) -> Workload {
    let start = sim.start_state(scene, &scene.start_qpos);
    let mut rng = rand_chacha::ChaCha8Rng::seed_from_u64(seed);
    let v = scene.robot.velocity_limits;
    let dt = scene.timestep;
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
    Workload { work, valid }
}

/// One round: every action of the workload once through `propagate` and once as bare steps,
/// alternating.
pub fn round(sim: &mut dyn Engine, w: &Workload, t: &mut Timing) {
    for (from, action, push, settle) in &w.work {
        let before = sim.counters().mj_steps;
        let clock = Instant::now();
        let p = sim.propagate(from, action);
        t.propagate_s += clock.elapsed().as_secs_f64();
        let made = sim.counters().mj_steps - before;
        t.steps += made;
        std::hint::black_box(&p);
        // The bare run: restore and exactly the steps propagate made (an invalid action
        // stops early, so count what it did).
        let (push, settle) = if p.outcome.is_ok() { (*push, *settle) } else { (made.min(*push as u64) as u32, made.saturating_sub(*push as u64) as u32) };
        let clock = Instant::now();
        let end = sim.run_open_loop(from, action.ctrl, push, settle);
        t.bare_s += clock.elapsed().as_secs_f64();
        t.bare_steps += (push + settle) as u64;
        std::hint::black_box::<&Pose2>(&end.robot);
    }
    t.rounds += 1;
}

/// The figures of a workload's rounds.
pub fn summary(scene: &Scene, sim: &dyn Engine, w: &Workload, t: &Timing) -> PhysicsBench {
    let runs = (t.rounds * w.work.len()).max(1) as f64;
    PhysicsBench {
        scene: scene.path.display().to_string(),
        engine: sim.kind().name().to_string(),
        actions: w.work.len(),
        valid_actions: w.valid,
        mj_steps: t.steps,
        bare_steps_per_s: t.bare_steps as f64 / t.bare_s,
        propagate_steps_per_s: t.steps as f64 / t.propagate_s,
        overhead_ratio: (t.propagate_s / t.steps as f64) / (t.bare_s / t.bare_steps as f64),
        mean_propagate_ms: 1e3 * t.propagate_s / runs,
        mean_steps_per_action: t.steps as f64 / runs,
        propagate_rate_vs_first: None,
    }
}

/// Random actions (as the planners draw them) from the start state and from the states they
/// reach, each run once through `propagate` and once as bare steps, alternating, `rounds` times.
pub fn run(scene: &Scene, sim: &mut dyn Engine, actions: usize, rounds: usize, seed: u64) -> PhysicsBench {
    let w = prepare(scene, sim, actions, seed);
    let mut t = Timing::default();
    for _ in 0..rounds {
        round(sim, &w, &mut t);
    }
    summary(scene, sim, &w, &t)
}

/// [`run`] for several engines of one scene in one run, interleaved: round r of every engine
/// before round r + 1 of any, so that a change of machine load falls on all of them alike.
/// Each engine's workload has the same actions (the same seed); the engines after the first
/// carry their `propagate` step rate over the first's.
pub fn run_interleaved(scene: &Scene, sims: &mut [Box<dyn Engine>], actions: usize, rounds: usize, seed: u64) -> Vec<PhysicsBench> {
    let loads: Vec<Workload> = sims.iter_mut().map(|sim| prepare(scene, sim.as_mut(), actions, seed)).collect();
    let mut times = vec![Timing::default(); sims.len()];
    for _ in 0..rounds {
        for ((sim, w), t) in sims.iter_mut().zip(&loads).zip(times.iter_mut()) {
            round(sim.as_mut(), w, t);
        }
    }
    let mut out: Vec<PhysicsBench> = sims.iter().zip(&loads).zip(&times).map(|((sim, w), t)| summary(scene, sim.as_ref(), w, t)).collect();
    if let Some(first) = out.first().map(|b| b.propagate_steps_per_s) {
        for b in out.iter_mut().skip(1) {
            b.propagate_rate_vs_first = Some(b.propagate_steps_per_s / first);
        }
    }
    out
}
