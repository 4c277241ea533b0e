//! The planners: slice-based RRT (Algorithm 1 of the paper) and its two baselines, over one
//! shared search context (propagator, guidance, statistics); then shortcutting and, on request,
//! anytime improvement.

mod context;
#[cfg(test)]
mod fake_tests;
mod hybrid_rrt;
mod parallel;
pub mod params;
mod rrt;
pub mod shortcut;
mod slice_rrt;
pub mod tree;

pub use context::{steer, Explorer, Guidance, Progress, Search, Silent, StopReason};
pub use params::{Algorithm, GoalSampleTarget, PlannerParams};

use crate::physics::Propagator;
use crate::scene::Scene;
use std::sync::Arc;
use serde::Serialize;
use shortcut::{is_improvement, motion_steps, ShortcutStats};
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
    /// The first solution as the search found it: actions and motion time (s).
    pub plan_actions_before_shortcut: usize,
    pub plan_duration_before_shortcut: f64,
    /// The first solution's actions (unsolved: the path to the node nearest the goal) that
    /// moved an object, by what they were drawn as; `None` when the path came from a plan
    /// file, which records only what actions did.
    pub first_solution_object_moves: Option<ObjectMoves>,
    /// The plan written: actions and motion time (s), after shortcutting and improvement.
    pub plan_actions: usize,
    pub plan_duration: f64,
    /// Shortcut candidates tried and accepted, over all shortcutters.
    pub shortcut_attempts: u32,
    pub shortcuts_accepted: u32,
    /// Shortcutting in detail: budget, steps spent, per-shortcutter counts, safety cap.
    pub shortcut: ShortcutStats,
    /// Anytime improvement: MuJoCo steps spent, re-searches started, solutions they found, and
    /// how many of those (after shortcutting) replaced the plan.
    pub improve_mj_steps: u64,
    pub improve_searches: u32,
    pub improve_solutions: u32,
    pub improve_accepted: u32,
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
    /// Wall-clock of shortcutting and of improvement (improvement's shortcutting included there).
    pub shortcut_time_s: f64,
    pub improve_time_s: f64,
    /// Threads the search ran on (`nudge plan --threads`); with more than one, the `_time_s`
    /// fields of physics and guidance add up over threads.
    pub threads: usize,
    /// With several threads: iterations run on all threads (ahead of time, and again when an
    /// earlier one changed what they would have chosen), and how many were run again. They
    /// depend on timing, so plan files leave them out; `nudge plan` prints them.
    #[serde(skip)]
    pub parallel_runs: u64,
    #[serde(skip)]
    pub parallel_reruns: u64,
    /// Of those run again, how many because a nearer slice had been added (the rest: a nearer
    /// node in the chosen slice, or for hybrid-rrt a nearer composite state).
    #[serde(skip)]
    pub parallel_reruns_nearer_slice: u64,
}

/// How many actions of a path moved an object (by more than [`crate::plan::MOVED_TOLERANCE`]),
/// by what each was drawn as. In slice-rrt a transit towards a generated robot state often
/// drives through an object on its way and pushes it: then `transits` counts it, while
/// `transfers` counts only the policy's own pushes, the moves the guidance chose.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, Serialize)]
pub struct ObjectMoves {
    pub transfers: usize,
    pub transits: usize,
    pub random: usize,
}

impl ObjectMoves {
    /// The moves along `path`, which starts at `start`.
    pub fn of(start: &crate::physics::RestState, path: &[EdgeStep]) -> ObjectMoves {
        let mut moves = ObjectMoves::default();
        let mut before = &start.objects;
        for step in path {
            if crate::plan::objects_moved(before, &step.end.objects) {
                match step.intended {
                    crate::plan::ActionKind::Transfer => moves.transfers += 1,
                    crate::plan::ActionKind::Transit => moves.transits += 1,
                    crate::plan::ActionKind::Random => moves.random += 1,
                }
            }
            before = &step.end.objects;
        }
        moves
    }
}

/// A planner's answer: the actions to the goal, or to the node closest to it (approximate).
pub struct PlanResult {
    pub solved: bool,
    pub actions: Vec<EdgeStep>,
    pub stats: Stats,
}

/// One iteration of `algorithm` against `tree` (read only): what it would add.
pub(crate) fn explore(algorithm: Algorithm, ex: &mut context::Explorer, tree: &tree::Tree) -> context::Extension {
    match algorithm {
        Algorithm::SliceRrt => slice_rrt::explore(ex, tree),
        Algorithm::HybridRrt => hybrid_rrt::explore(ex, tree, 1.0 - ex.params.action_noise),
        Algorithm::Rrt => rrt::explore(ex, tree),
    }
}

/// Runs the search loop of `algorithm` until a solution, a budget, or Ctrl-C: each iteration
/// explores against the tree as it is and is added to it before the next one starts.
pub(crate) fn search_loop(algorithm: Algorithm, search: &mut Search, progress: &mut dyn Progress) {
    let mut j = 0;
    while !search.should_stop(j) {
        let extension = explore(algorithm, &mut search.ex, &search.tree);
        search.commit(extension);
        search.found_at(j);
        search.report(j, progress);
        j += 1;
    }
}

/// [`search_loop`] on one stream, or iteration by iteration on streams of their own, with the
/// helpers running iterations ahead ([`parallel`]).
fn run_loop(algorithm: Algorithm, search: &mut Search, helpers: &mut [context::Explorer], seed: u64, progress: &mut dyn Progress) {
    if helpers.is_empty() && !search.params.iteration_streams {
        search_loop(algorithm, search, progress);
    } else {
        parallel::search_loop(algorithm, search, helpers, seed, progress);
    }
}

/// The shortcut budget after a search that took `search_steps` MuJoCo steps to its solution.
pub fn shortcut_budget(params: &PlannerParams, search_steps: u64) -> u64 {
    ((search_steps as f64 * params.shortcut_step_ratio) as u64).min(params.shortcut_max_steps)
}

/// Runs `algorithm` from the scene's start state, shortcuts a solution and, with
/// `improve_steps`, keeps searching anew for cheaper plans within that budget.
pub fn plan<'a>(
    algorithm: Algorithm,
    scene: &Arc<Scene>,
    sim: &'a mut (dyn Propagator + Send),
    guidance: Guidance<'a>,
    params: &'a PlannerParams,
    seed: u64,
    stop: &'a AtomicBool,
    progress: &mut dyn Progress,
) -> PlanResult {
    plan_parallel(algorithm, scene, sim, guidance, Vec::new(), params, seed, stop, progress)
}

/// [`plan`] on `1 + helpers.len()` threads, each helper with a propagator and guidance of its
/// own for the same scene (see [`parallel`]): the same seed and thread count give the same
/// plan. Shortcutting runs on the calling thread.
#[allow(clippy::too_many_arguments)]
pub fn plan_parallel<'a>(
    algorithm: Algorithm,
    scene: &Arc<Scene>,
    sim: &'a mut (dyn Propagator + Send),
    guidance: Guidance<'a>,
    helpers: Vec<(&'a mut (dyn Propagator + Send), Guidance<'a>)>,
    params: &'a PlannerParams,
    seed: u64,
    stop: &'a AtomicBool,
    progress: &mut dyn Progress,
) -> PlanResult {
    let started = std::time::Instant::now();
    let mut helpers: Vec<context::Explorer> = helpers.into_iter().map(|(sim, guidance)| context::Explorer::new(scene, sim, guidance, params, seed)).collect();
    let mut search = Search::new(scene, sim, guidance, params, seed, stop);
    search.stats.threads = helpers.len() + 1;
    run_loop(algorithm, &mut search, &mut helpers, seed, progress);
    let (solved, node) = search.result_node();
    let mut actions = search.tree.path_to(node);
    let dt = search.timestep();
    let seconds = |a: &[EdgeStep]| motion_steps(a) as f64 * dt;
    search.stats.plan_actions_before_shortcut = actions.len();
    search.stats.plan_duration_before_shortcut = seconds(&actions);
    let start = search.tree.nodes[0].state.clone();
    search.stats.first_solution_object_moves = Some(ObjectMoves::of(&start, &actions));
    if solved {
        let t = std::time::Instant::now();
        let budget = shortcut_budget(params, search.stats.first_solution_mj_steps.unwrap_or(0));
        let mut sc = std::mem::take(&mut search.stats.shortcut);
        actions = shortcut::shortcut(&mut search, &start, actions, budget, &mut sc, progress);
        search.stats.shortcut = sc;
        search.stats.shortcut_time_s = t.elapsed().as_secs_f64();
        if params.improve_steps > 0 {
            let t = std::time::Instant::now();
            actions = improve(algorithm, &mut search, &mut helpers, &start, actions, seed, progress);
            search.stats.improve_time_s = t.elapsed().as_secs_f64();
        }
    }
    close_stats(&mut search, &actions, started);
    PlanResult { solved, actions, stats: std::mem::take(&mut search.stats) }
}

/// The statistics of the plan written, once shortcutting (and improvement) are done.
fn close_stats(search: &mut Search, actions: &[EdgeStep], started: std::time::Instant) {
    search.stats.shortcut_attempts = search.stats.shortcut.attempts.iter().map(|(_, n)| n).sum();
    search.stats.shortcuts_accepted = search.stats.shortcut.accepted.iter().map(|(_, n)| n).sum();
    search.stats.plan_actions = actions.len();
    search.stats.plan_duration = motion_steps(actions) as f64 * search.timestep();
    search.stats.planning_time_s = started.elapsed().as_secs_f64();
    search.finish_stats();
}

/// Why an existing plan cannot be shortcut.
#[derive(Debug, Clone, PartialEq)]
pub enum ReplanError {
    /// Action `index` is invalid when propagated from the state before it (its message).
    Invalid { index: usize, message: String },
    /// Action `index` comes to rest at another state than the plan recorded (largest qpos
    /// deviation): the plan was made with other physics or propagation settings.
    Diverges { index: usize, deviation: f64 },
    /// The plan does not bring every target into its goal.
    Unsolved,
}

impl std::fmt::Display for ReplanError {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        match self {
            ReplanError::Invalid { index, message } => write!(f, "actions[{index}] is invalid when propagated: {message}"),
            ReplanError::Diverges { index, deviation } => write!(f, "actions[{index}] does not come to rest where the plan says (qpos deviates by {deviation:.3e}); was it made with other physics settings?"),
            ReplanError::Unsolved => write!(f, "the plan does not bring every target into its goal, so there is nothing to shortcut"),
        }
    }
}

/// Shortcuts an existing solution: `actions` (control, push steps, recorded rest qpos and
/// kind) are propagated from the scene's start state as the planner would, checked against the
/// recorded rest states, and then shortcut within `budget_steps` MuJoCo steps with the given
/// guidance (the oracle and carry shortcutters query it). The same plan, parameters and seed
/// give the same result.
#[allow(clippy::too_many_arguments)]
pub fn shortcut_existing<'a>(
    scene: &Arc<Scene>,
    sim: &'a mut (dyn Propagator + Send),
    guidance: Guidance<'a>,
    params: &'a PlannerParams,
    seed: u64,
    stop: &'a AtomicBool,
    actions: &[(crate::physics::Action, crate::plan::ActionKind, Vec<f64>)],
    budget_steps: u64,
    progress: &mut dyn Progress,
) -> Result<PlanResult, ReplanError> {
    let started = std::time::Instant::now();
    let mut search = Search::new(scene, sim, guidance, params, seed, stop);
    search.stats.threads = 1;
    let start = search.tree.nodes[0].state.clone();
    let mut state = start.clone();
    let mut path = Vec::with_capacity(actions.len());
    for (index, (action, kind, qpos)) in actions.iter().enumerate() {
        let p = search.sim.propagate(&state, action);
        let end = p.outcome.map_err(|e| ReplanError::Invalid { index, message: e.to_string() })?;
        let deviation = end.qpos.iter().zip(qpos).map(|(a, b)| (a - b).abs()).fold(0.0, f64::max);
        if !(deviation <= crate::plan::REPLAY_TOLERANCE) || end.qpos.len() != qpos.len() {
            return Err(ReplanError::Diverges { index, deviation });
        }
        // A plan file records what each action did, not what it was drawn as.
        path.push(EdgeStep { action: *action, kind: *kind, intended: *kind, settle_steps: p.settle_steps, end: end.clone() });
        state = end;
    }
    if !search.scene.is_goal(&state.objects) {
        return Err(ReplanError::Unsolved);
    }
    let dt = search.timestep();
    let seconds = |a: &[EdgeStep]| motion_steps(a) as f64 * dt;
    search.stats.plan_actions_before_shortcut = path.len();
    search.stats.plan_duration_before_shortcut = seconds(&path);
    let mut sc = ShortcutStats::default();
    let actions = shortcut::shortcut(&mut search, &start, path, budget_steps, &mut sc, progress);
    search.stats.shortcut = sc;
    search.stats.shortcut_time_s = started.elapsed().as_secs_f64();
    close_stats(&mut search, &actions, started);
    Ok(PlanResult { solved: true, actions, stats: std::mem::take(&mut search.stats) })
}

/// The seed of re-search `round` (1, 2, ...): a SplitMix64 mix of the plan's seed and the round, so
/// that rounds are independent streams and the same seed gives the same rounds.
fn improve_seed(seed: u64, round: u64) -> u64 {
    let mut z = seed ^ round.wrapping_mul(0x9E37_79B9_7F4A_7C15);
    z = (z ^ (z >> 30)).wrapping_mul(0xBF58_476D_1CE4_E5B9);
    z = (z ^ (z >> 27)).wrapping_mul(0x94D0_49BB_1331_11EB);
    z ^ (z >> 31)
}

/// Anytime improvement: independent re-searches (seeds derived from the plan's seed and the
/// round), each solution shortcut and kept when it is an improvement on the best plan so far,
/// until `improve_steps` MuJoCo steps are spent or Ctrl-C. A fresh tree each round gives
/// routes the first tree would not (RRT trees are not rewired, so a grown tree's later
/// solutions mostly extend its first one).
fn improve(algorithm: Algorithm, search: &mut Search, helpers: &mut [context::Explorer], start: &crate::physics::RestState, mut best: Vec<EdgeStep>, seed: u64, progress: &mut dyn Progress) -> Vec<EdgeStep> {
    let params = search.params;
    let steps0 = search.sim.counters().mj_steps;
    let until = steps0.saturating_add(params.improve_steps);
    // The first search's tree and statistics are what the plan's stats describe.
    let (iterations, stop_reason) = (search.stats.iterations, search.stats.stop_reason);
    let first = search.take_tree();
    let mut round: u64 = 0;
    while search.sim.counters().mj_steps < until && !search.interrupted() {
        round += 1;
        search.stats.improve_searches += 1;
        let steps_before = search.sim.counters().mj_steps;
        let round_seed = improve_seed(seed, round);
        search.restart(round_seed, until);
        run_loop(algorithm, search, helpers, round_seed, &mut Silent);
        let (solved, node) = search.result_node();
        if !solved {
            // A re-search that spent nothing, or ran into the run's own time or step limit,
            // ends improvement (the next would end the same way at once).
            let ended = matches!(search.stats.stop_reason, StopReason::TimeLimit | StopReason::Interrupted);
            if ended || search.sim.counters().mj_steps == steps_before || (params.step_limit > 0 && search.sim.counters().mj_steps >= params.step_limit) {
                break;
            }
            continue;
        }
        search.stats.improve_solutions += 1;
        let path = search.tree.path_to(node);
        let spent = search.sim.counters().mj_steps - steps_before;
        let budget = shortcut_budget(params, spent).min(until.saturating_sub(search.sim.counters().mj_steps));
        let mut sc = std::mem::take(&mut search.stats.shortcut);
        let candidate = shortcut::shortcut(search, start, path, budget, &mut sc, progress);
        search.stats.shortcut = sc;
        if is_improvement(&candidate, &best, params.plan_cost) {
            search.stats.improve_accepted += 1;
            let dt = search.timestep();
            progress.message(&format!("improvement (re-search {round}): {} -> {} actions, {:.1} -> {:.1} s", best.len(), candidate.len(), motion_steps(&best) as f64 * dt, motion_steps(&candidate) as f64 * dt));
            best = candidate;
        }
    }
    search.restore_tree(first);
    search.stats.iterations = iterations;
    search.stats.stop_reason = stop_reason;
    search.stats.improve_mj_steps = search.sim.counters().mj_steps - steps0;
    best
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::geometry::Pose2;
    use crate::physics::{Action, RestState};
    use crate::plan::ActionKind;

    #[test]
    fn object_moves_count_what_each_moving_action_was_drawn_as() {
        let at = |x: f64| RestState { integration: vec![], qpos: vec![], robot: Pose2::default(), objects: vec![Pose2::new(x, 0.0, 0.0)] };
        let step = |intended: ActionKind, x: f64| EdgeStep { action: Action { ctrl: [0.0; 3], push_steps: 1 }, kind: ActionKind::Transit, intended, settle_steps: 0, end: at(x) };
        let path = [
            step(ActionKind::Transit, 0.0),   // a clean transit: not a move
            step(ActionKind::Transit, 0.1),   // a transit that pushed the object
            step(ActionKind::Transfer, 0.3),  // the policy's push
            step(ActionKind::Transfer, 0.3),  // a push that missed: not a move
            step(ActionKind::Random, 0.25),   // a random control that moved it
            step(ActionKind::Transit, 0.2505), // under the 1 mm tolerance: not a move
        ];
        assert_eq!(ObjectMoves::of(&at(0.0), &path), ObjectMoves { transfers: 1, transits: 1, random: 1 });
        assert_eq!(ObjectMoves::of(&at(0.0), &[]), ObjectMoves::default());
    }
}
