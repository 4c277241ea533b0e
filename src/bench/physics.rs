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
    /// The physics flags that differ from the scene's own (`--sleep on`), empty for its own.
    pub physics: String,
    /// Movable objects in the scene (targets and obstacles).
    pub objects: usize,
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
    /// With several engines or physics in one run: this one's `propagate` step rate over the
    /// first's.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub propagate_rate_vs_first: Option<f64>,
}

/// Random actions (as the planners draw them) from the start state and from the states they
/// reach, each run once through `propagate` and once as bare steps, alternating, `rounds` times.
pub fn run(scene: &Scene, sim: &mut dyn Engine, actions: usize, rounds: usize, seed: u64) -> PhysicsBench {
    run_side_by_side(scene, &mut [sim], actions, rounds, seed).pop().expect("one engine")
}

/// [`run`] for several engines of one scene (the same scene under other physics, say with and
/// without sleeping), interleaved: every engine gets the same random actions (the draws do not
/// depend on outcomes; the states they start from are each engine's own), and round by round
/// each engine runs its whole workload before the next engine's, so machine load falls on all
/// alike. The engines after the first carry their `propagate` step rate over the first's.
pub fn run_side_by_side(scene: &Scene, sims: &mut [&mut dyn Engine], actions: usize, rounds: usize, seed: u64) -> Vec<PhysicsBench> {
    let works: Vec<(Vec<Work>, usize)> = sims.iter_mut().map(|sim| draw(scene, &mut **sim, actions, seed)).collect();
    let mut totals = vec![Totals::default(); sims.len()];
    for _ in 0..rounds {
        for ((sim, (work, _)), t) in sims.iter_mut().zip(&works).zip(totals.iter_mut()) {
            measure(&mut **sim, work, t);
        }
    }
    let mut out: Vec<PhysicsBench> = sims.iter().zip(works).zip(totals).map(|((sim, (_, valid)), t)| PhysicsBench {
        scene: scene.path.display().to_string(),
        engine: sim.kind().name().to_string(),
        physics: String::new(),
        objects: scene.objects.len(),
        actions,
        valid_actions: valid,
        mj_steps: t.steps,
        bare_steps_per_s: t.bare_steps as f64 / t.bare_time,
        propagate_steps_per_s: t.steps as f64 / t.propagate_time,
        overhead_ratio: (t.propagate_time / t.steps as f64) / (t.bare_time / t.bare_steps as f64),
        mean_propagate_ms: 1e3 * t.propagate_time / (rounds * actions) as f64,
        mean_steps_per_action: t.steps as f64 / (rounds * actions) as f64,
        propagate_rate_vs_first: None,
    }).collect();
    if let Some(first) = out.first().map(|b| b.propagate_steps_per_s) {
        for b in out.iter_mut().skip(1) {
            b.propagate_rate_vs_first = Some(b.propagate_steps_per_s / first);
        }
    }
    out
}

/// One action of the workload: (from state, action, push steps, settle steps).
type Work = (RestState, Action, u32, u32);

#[derive(Clone, Default)]
struct Totals {
    propagate_time: f64,
    bare_time: f64,
    steps: u64,
    bare_steps: u64,
}

/// Draws the workload once: `actions` random actions, each from the state the previous valid
/// one reached (from the start after an invalid one); also the number of valid actions.
fn draw(scene: &Scene, sim: &mut dyn Engine, actions: usize, seed: u64) -> (Vec<Work>, usize) {
    let start = sim.start_state(scene, &scene.start_qpos);
    let mut rng = rand_chacha::ChaCha8Rng::seed_from_u64(seed);
    let v = scene.robot.velocity_limits;
    let dt = scene.timestep;
    let mut work: Vec<Work> = Vec::with_capacity(actions);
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
    (work, valid)
}

/// One round: every action of `work` through `propagate`, then as bare steps.
fn measure(sim: &mut dyn Engine, work: &[Work], t: &mut Totals) {
    for (from, action, push, settle) in work {
        let before = sim.counters().mj_steps;
        let clock = Instant::now();
        let p = sim.propagate(from, action);
        t.propagate_time += clock.elapsed().as_secs_f64();
        let made = sim.counters().mj_steps - before;
        t.steps += made;
        std::hint::black_box(&p);
        // The bare run: restore and exactly the steps propagate made (an invalid action
        // stops early, so count what it did).
        let (push, settle) = if p.outcome.is_ok() { (*push, *settle) } else { (made.min(*push as u64) as u32, made.saturating_sub(*push as u64) as u32) };
        let clock = Instant::now();
        let end = sim.run_open_loop(from, action.ctrl, push, settle);
        t.bare_time += clock.elapsed().as_secs_f64();
        t.bare_steps += (push + settle) as u64;
        std::hint::black_box::<&Pose2>(&end.robot);
    }
}
