//! The planners: slice-based RRT (Algorithm 1 of the paper) and its two baselines, over one
//! shared search context (propagator, guidance, statistics), plus shortcutting.

mod context;
mod hybrid_rrt;
pub mod params;
mod rrt;
pub mod shortcut;
mod slice_rrt;
pub mod tree;

pub use context::{steer, Guidance, Progress, Search, Silent, StopReason};
pub use params::{Algorithm, PlannerParams};

use crate::physics::MujocoPropagator;
use serde::Serialize;
use std::sync::atomic::AtomicBool;
use tree::EdgeStep;

/// What a planner measured (wall-clock fields end in `_s`).
#[derive(Clone, Debug, Default, Serialize)]
pub struct Stats {
    pub iterations: u64,
    pub first_solution_iteration: Option<u64>,
    pub first_solution_time_s: Option<f64>,
    /// MuJoCo steps and propagations up to the first solution (before shortcutting): the
    /// cost of a solution in counts that machine load cannot touch.
    pub first_solution_mj_steps: Option<u64>,
    pub first_solution_propagations: Option<u64>,
    pub propagations: u64,
    pub invalid_propagations: u64,
    pub mj_steps: u64,
    /// The part of `mj_steps` spent waiting for rest after pushes.
    pub settle_steps: u64,
    pub collision_queries: u64,
    pub nodes: usize,
    pub slices: usize,
    pub best_goal_distance: f64,
    pub stop_reason: StopReason,
    pub plan_actions_before_shortcut: usize,
    pub plan_duration_before_shortcut: f64,
    pub plan_actions: usize,
    pub plan_duration: f64,
    pub shortcut_attempts: u32,
    pub shortcuts_accepted: u32,
    pub planning_time_s: f64,
    pub physics_time_s: f64,
    /// `generator_time_s + policy_time_s`.
    pub guidance_time_s: f64,
    /// Wall-clock inside the generator's `sample_many` (all queries).
    pub generator_time_s: f64,
    /// Wall-clock inside the policy's `action` (all queries).
    pub policy_time_s: f64,
    /// Generator queries (calls of `sample_many`, one per QUERYGENERATOR).
    pub generator_queries: u64,
    /// Robot states the generator drew in total (`generator_tries` per query).
    pub generator_samples: u64,
    /// Policy queries (one action each).
    pub policy_queries: u64,
    pub tree_time_s: f64,
    pub shortcut_time_s: f64,
}

/// A planner's answer: the actions to the goal, or to the node closest to it (approximate).
pub struct PlanResult {
    pub solved: bool,
    pub actions: Vec<EdgeStep>,
    pub stats: Stats,
}

/// Runs `algorithm` from the scene's start state, then shortcuts a solution.
pub fn plan<'a>(
    algorithm: Algorithm,
    sim: &'a mut MujocoPropagator,
    guidance: Guidance<'a>,
    params: &'a PlannerParams,
    seed: u64,
    stop: &'a AtomicBool,
    progress: &mut dyn Progress,
) -> PlanResult {
    let started = std::time::Instant::now();
    let mut search = Search::new(sim, guidance, params, seed, stop);
    match algorithm {
        Algorithm::SliceRrt => slice_rrt::run(&mut search, progress),
        Algorithm::HybridRrt => hybrid_rrt::run(&mut search, progress, params.primitive_probability),
        Algorithm::Rrt => rrt::run(&mut search, progress),
    }
    let (solved, node) = search.result_node();
    let mut actions = search.tree.path_to(node);
    let duration = |a: &[EdgeStep], dt: f64| a.iter().map(|s| (s.action.push_steps + s.settle_steps) as f64 * dt).sum::<f64>();
    let dt = search.timestep();
    search.stats.plan_actions_before_shortcut = actions.len();
    search.stats.plan_duration_before_shortcut = duration(&actions, dt);
    if solved {
        let t = std::time::Instant::now();
        actions = shortcut::shortcut(&mut search, actions, progress);
        search.stats.shortcut_time_s = t.elapsed().as_secs_f64();
    }
    search.stats.plan_actions = actions.len();
    search.stats.plan_duration = duration(&actions, dt);
    search.stats.planning_time_s = started.elapsed().as_secs_f64();
    search.finish_stats();
    PlanResult { solved, actions, stats: search.stats }
}
