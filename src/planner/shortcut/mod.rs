//! Shortcutting: making a solution cheaper to execute without losing it.
//!
//! Three shortcutters share one budget of MuJoCo steps (never wall-clock time, so the same seed
//! gives the same plan on any machine and under any load):
//! - [`jump`] with the `steer` connector: walks the plan forward and, from each state, steers the
//!   robot in a straight line to the pose it has at a later state (furthest first). When the
//!   objects then lie where they lay at that later state, the actions in between are dropped.
//!   This merges transit runs, removes detours, and merges pushes of an object the robot carries.
//! - [`jump`] with the `oracle` connector: the same walk, but connects two states by asking the
//!   generator for a manipulation state and the policy for a push of the object that moved most,
//!   then steering to the later robot pose (the paper authors' oracle shortcutter).
//! - [`naive`]: the authors' naive shortcutter: random pairs of states, robot-only steering between
//!   them, and a full re-propagation of the rest of the plan.
//!
//! Every candidate plan is propagated through the physics from the start of its changed segment
//! to its end; it replaces the current plan only when it is valid, reaches the goal, and is
//! cheaper (see [`is_improvement`]). So a plan never gets longer, slower or invalid.

mod carry;
mod jump;
mod naive;
mod object_route;
mod transit;

use super::context::{Progress, Search};
use super::tree::EdgeStep;
use crate::geometry::{wrap_angle, Pose2};
use crate::physics::{Contact, RestState};
use crate::plan::ActionKind;
use serde::{Deserialize, Serialize};
use std::time::Instant;

/// What a plan costs, for shortcutting and anytime improvement.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum PlanCost {
    /// The robot's motion time: every action's push and settle steps, in seconds.
    Time,
    /// The number of actions (ties broken by motion time).
    Actions,
}

/// One shortcutting pass, by its configuration name.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Shortcutter {
    Carry,
    Steer,
    Oracle,
    Naive,
}

impl Shortcutter {
    pub const ALL: [Shortcutter; 4] = [Shortcutter::Carry, Shortcutter::Steer, Shortcutter::Oracle, Shortcutter::Naive];

    pub fn name(self) -> &'static str {
        match self {
            Shortcutter::Carry => "carry",
            Shortcutter::Steer => "steer",
            Shortcutter::Oracle => "oracle",
            Shortcutter::Naive => "naive",
        }
    }

    /// Parses a comma-separated list (`steer,oracle,naive`); empty or `none` is no shortcutting.
    pub fn parse_list(text: &str) -> Result<Vec<Shortcutter>, String> {
        let text = text.trim();
        if text.is_empty() || text == "none" {
            return Ok(Vec::new());
        }
        text.split(',')
            .map(|name| {
                let name = name.trim();
                Shortcutter::ALL.into_iter().find(|s| s.name() == name).ok_or_else(|| format!("unknown shortcutter '{name}' (carry, steer, oracle, naive, or none)"))
            })
            .collect()
    }
}

/// Simulated steps of a plan's actions (push and settle): its motion time in steps.
pub fn motion_steps(actions: &[EdgeStep]) -> u64 {
    actions.iter().map(|a| a.action.push_steps as u64 + a.settle_steps as u64).sum()
}

/// Whether `candidate` may replace `current`: not more actions, not more motion time, and
/// strictly cheaper under `cost`.
pub fn is_improvement(candidate: &[EdgeStep], current: &[EdgeStep], cost: PlanCost) -> bool {
    let (cn, ct) = (candidate.len(), motion_steps(candidate));
    let (n, t) = (current.len(), motion_steps(current));
    if cn > n || ct > t {
        return false;
    }
    match cost {
        PlanCost::Time => ct < t || (ct == t && cn < n),
        PlanCost::Actions => cn < n || (cn == n && ct < t),
    }
}

/// A budget of MuJoCo steps (the step counter's value at which to stop) and, when the
/// parameters set `shortcut_propagations`, of propagations too, plus the wall-clock safety cap
/// that only binds when something is wrong (it makes results machine dependent, so a plan's
/// stats record when it bit). While shortcutting runs, the search's `propagation_cap` holds
/// both budgets too, so that no propagation can end past the steps or start past the count:
/// neither is ever exceeded, by any step or any propagation.
pub struct Budget {
    until_steps: u64,
    until_propagations: u64,
    deadline: Option<Instant>,
    pub wall_cap_hit: bool,
}

impl Budget {
    pub fn new(search: &Search, steps: u64, wall_cap_s: f64) -> Budget {
        // A cap too large for the clock is no cap.
        let deadline = if wall_cap_s > 0.0 { std::time::Duration::try_from_secs_f64(wall_cap_s).ok().and_then(|d| Instant::now().checked_add(d)) } else { None };
        let counters = search.sim.counters();
        let until_propagations = match search.params.shortcut_propagations {
            0 => u64::MAX,
            n => counters.propagations.saturating_add(n),
        };
        Budget { until_steps: counters.mj_steps.saturating_add(steps), until_propagations, deadline, wall_cap_hit: false }
    }

    /// A budget of `fraction` of what is left of this one (same wall-clock cap): a shortcutter
    /// that could spend it all on candidates leaves the rest to the others.
    pub fn share(&self, search: &Search, fraction: f64) -> Budget {
        let counters = search.sim.counters();
        // Saturating: an unset propagation budget (u64::MAX) stays out of reach.
        let part = |until: u64, now: u64| now.saturating_add((until.saturating_sub(now) as f64 * fraction) as u64);
        Budget { until_steps: part(self.until_steps, counters.mj_steps), until_propagations: part(self.until_propagations, counters.propagations), deadline: self.deadline, wall_cap_hit: false }
    }

    /// Whether no more may be spent: fewer steps left than the longest action can take (its
    /// longest push and settling), no propagation left, Ctrl-C, or the wall-clock cap.
    pub fn exhausted(&mut self, search: &Search) -> bool {
        let most = search.limits.duration[1] / search.timestep() + search.sim.settle_limit() as f64;
        let counters = search.sim.counters();
        if counters.mj_steps as f64 + most > self.until_steps as f64 || counters.propagations >= self.until_propagations || search.interrupted() {
            return true;
        }
        if self.deadline.is_some_and(|d| Instant::now() >= d) {
            self.wall_cap_hit = true;
            return true;
        }
        false
    }
}

/// Indices from `hi` down to `lo`, furthest first: `hi`, then halfway, a quarter of the way,
/// ..., and `lo` last (empty when `hi < lo`): a few tries that find a far target when there is
/// one, without trying every index.
pub(crate) fn furthest_first(lo: usize, hi: usize) -> Vec<usize> {
    let mut out = Vec::new();
    if hi < lo {
        return out;
    }
    let mut gap = hi - lo;
    loop {
        out.push(lo + gap);
        if gap == 0 {
            break;
        }
        gap /= 2;
    }
    out
}

/// What a robot line may touch besides free space.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub(crate) enum Touch {
    /// Any object (pushing and carrying lines).
    Objects,
    /// Only this object (leaving a grasp, or closing in on one).
    Only(usize),
    /// Only these two objects (leaving one grasp and closing in on another in one line).
    Either(usize, usize),
    /// Nothing (a transit that must leave every object where it is).
    Nothing,
}

/// Whether the robot's straight line from `from`'s robot pose to `to` (yaw the short way) stays
/// in the workspace and off static obstacles, checked at poses 1 cm / 0.05 rad apart.
pub(crate) fn line_is_clear(search: &mut Search, from: &RestState, to: &Pose2) -> bool {
    line_is_free(search, from, &from.robot, to, Touch::Objects)
}

/// Whether the robot's straight line from `a` to `b`, among the objects of `at`, stays in the
/// workspace, off static obstacles and off the objects that `touch` does not allow (poses 1 cm /
/// 0.05 rad apart; a static check of poses, not of the motion's dynamics).
pub(crate) fn line_is_free(search: &mut Search, at: &RestState, a: &Pose2, b: &Pose2, touch: Touch) -> bool {
    let dyaw = wrap_angle(b.yaw - a.yaw);
    let n = ((a.position_distance(b) / 0.01).max(dyaw.abs() / 0.05).ceil() as usize).max(1);
    (1..=n).all(|i| {
        let f = i as f64 / n as f64;
        let pose = Pose2::new(a.x + f * (b.x - a.x), a.y + f * (b.y - a.y), wrap_angle(a.yaw + f * dyaw));
        match search.sim.robot_contact(at, &pose) {
            Contact::Free => true,
            Contact::Object(i) => match touch {
                Touch::Objects => true,
                Touch::Only(j) => i == j,
                Touch::Either(j, k) => i == j || i == k,
                Touch::Nothing => false,
            },
            Contact::Obstacle(_) | Contact::OutsideWorkspace => false,
        }
    })
}

/// Propagates `command` from `state` as an action of intended kind `intended`.
pub(crate) fn step(search: &mut Search, state: &RestState, command: crate::guidance::Command, intended: ActionKind) -> Option<EdgeStep> {
    search.ex.step(state, command, intended)
}

/// Re-propagates an old action (same control and step count) from `state`.
pub(crate) fn replay_one(search: &mut Search, state: &RestState, old: &EdgeStep) -> Option<EdgeStep> {
    let command = crate::guidance::Command { ctrl: old.action.ctrl, duration: old.action.duration(search.timestep()) };
    step(search, state, command, old.kind)
}

/// How close steering must bring the robot to its target pose before a correction is added
/// (m, rad). A velocity-controlled robot that carries or pushes an object lags behind its
/// command, so one straight line can fall centimetres short.
pub(crate) const STEER_REACH: (f64, f64) = (0.005, 0.05);

/// Robot-only straight-line steering from `state` to robot pose `to` in fewer than `most`
/// actions, propagated, with one correcting line from where the robot came to rest when it
/// fell short. `None` when that takes `most` actions or more, or an action is invalid.
pub(crate) fn steer_chain(search: &mut Search, state: &RestState, to: &crate::geometry::Pose2, most: usize) -> Option<Vec<EdgeStep>> {
    steer_line(search, state, to, most, true)
}

/// [`steer_chain`], with the correcting line only when `correct` (a pose passed on the way
/// need not be hit to the millimetre).
pub(crate) fn steer_line(search: &mut Search, state: &RestState, to: &crate::geometry::Pose2, most: usize, correct: bool) -> Option<Vec<EdgeStep>> {
    let commands = super::context::steer(&state.robot, to, &search.limits, u32::MAX);
    if commands.len() >= most {
        return None;
    }
    let mut chain = Vec::with_capacity(commands.len() + 1);
    let mut at = state.clone();
    for command in commands {
        let s = step(search, &at, command, ActionKind::Transit)?;
        at = s.end.clone();
        chain.push(s);
    }
    if correct {
        correct_line(search, &mut chain, to, most)?;
    }
    Some(chain)
}

/// Adds to a steered line (`chain`, not empty) the correcting line from where the robot came
/// to rest to `to`, when it rests further than `STEER_REACH` from it and the chain stays under
/// `most` actions. `None` when a correcting action is invalid. A carry line asks for this only
/// when its object falls short: where it lands anyway, the robot's last millimetres are not
/// worth an action.
pub(crate) fn correct_line(search: &mut Search, chain: &mut Vec<EdgeStep>, to: &crate::geometry::Pose2, most: usize) -> Option<()> {
    let Some(last) = chain.last() else { return Some(()) };
    let mut at = last.end.clone();
    let off = at.robot.position_distance(to) > STEER_REACH.0 || crate::geometry::wrap_angle(at.robot.yaw - to.yaw).abs() > STEER_REACH.1;
    if !off {
        return Some(());
    }
    let correction = super::context::steer(&at.robot, to, &search.limits, u32::MAX);
    if chain.len() + correction.len() < most {
        for command in correction {
            let s = step(search, &at, command, ActionKind::Transit)?;
            at = s.end.clone();
            chain.push(s);
        }
    }
    Some(())
}

/// What shortcutting did (a plan's `stats`).
#[derive(Clone, Debug, Default, Serialize)]
pub struct ShortcutStats {
    /// The MuJoCo step budget it was given, its propagation budget (0: none), and what it
    /// spent.
    pub budget_steps: u64,
    pub budget_propagations: u64,
    pub mj_steps: u64,
    pub propagations: u64,
    /// Candidates tried and accepted, per shortcutter (in the order they ran).
    pub attempts: Vec<(String, u32)>,
    pub accepted: Vec<(String, u32)>,
    /// Whether the wall-clock safety cap (`shortcut_time_s`) ended it (then the plan depends
    /// on the machine).
    pub wall_cap_hit: bool,
}

/// The most of what is left of the budget that one carry pass may spend (it tries several
/// object orders, each a whole new plan).
const CARRY_SHARE: f64 = 0.6;

/// Runs the configured shortcutters in rounds (each takes what the previous one left) until
/// a round changes nothing or the budget is spent. Returns the shortened plan.
pub fn shortcut(search: &mut Search, start: &RestState, actions: Vec<EdgeStep>, budget_steps: u64, stats: &mut ShortcutStats, progress: &mut dyn Progress) -> Vec<EdgeStep> {
    // The list was validated with the parameters.
    let passes = Shortcutter::parse_list(&search.params.shortcutters).unwrap_or_default();
    shortcut_with(search, &passes, start, actions, budget_steps, stats, progress)
}

/// [`shortcut`] with the given shortcutters instead of the parameters' list.
pub fn shortcut_with(search: &mut Search, passes: &[Shortcutter], start: &RestState, mut actions: Vec<EdgeStep>, budget_steps: u64, stats: &mut ShortcutStats, progress: &mut dyn Progress) -> Vec<EdgeStep> {
    let steps0 = search.sim.counters().mj_steps;
    let props0 = search.sim.counters().propagations;
    let mut budget = Budget::new(search, budget_steps, search.params.shortcut_time_s);
    stats.budget_steps += budget_steps;
    stats.budget_propagations += search.params.shortcut_propagations;
    search.propagation_cap = Some(crate::planner::context::PropagationCap { mj_steps: budget.until_steps, propagations: budget.until_propagations });
    const MAX_ROUNDS: usize = 4;
    const MAX_REPEATS: usize = 8;
    for _round in 0..MAX_ROUNDS {
        let mut changed = false;
        for &pass in passes {
            // Each pass runs again on its own output while it improves it: a carry pass
            // re-synthesises along the object paths of the plan it gets, so the next carry sees
            // straighter paths (slalom: 76 -> 26 -> 20 -> 18 -> 12 actions), while another pass
            // in between (naive's robot-only steering) can leave paths that no carry improves.
            for repeat in 0..MAX_REPEATS {
                if budget.exhausted(search) || actions.is_empty() {
                    break;
                }
                let before = actions.len();
                let (tried, took) = match pass {
                    Shortcutter::Carry => {
                        // A repeat that fails spends its share for nothing: each repeat may
                        // spend half what the one before it might.
                        let mut share = budget.share(search, CARRY_SHARE * 0.5f64.powi(repeat as i32));
                        let r = carry::run(search, start, &mut actions, &mut share);
                        budget.wall_cap_hit |= share.wall_cap_hit;
                        r
                    }
                    Shortcutter::Steer => jump::run(search, start, &mut actions, jump::Connector::Steer, &mut budget),
                    Shortcutter::Oracle => jump::run(search, start, &mut actions, jump::Connector::Oracle, &mut budget),
                    Shortcutter::Naive => naive::run(search, start, &mut actions, &mut budget),
                };
                add(&mut stats.attempts, pass.name(), tried);
                add(&mut stats.accepted, pass.name(), took);
                if took == 0 {
                    break;
                }
                changed = true;
                progress.message(&format!("shortcut ({}): {} -> {} actions", pass.name(), before, actions.len()));
            }
        }
        if !changed || budget.exhausted(search) {
            break;
        }
    }
    search.propagation_cap = None;
    stats.mj_steps += search.sim.counters().mj_steps - steps0;
    stats.propagations += search.sim.counters().propagations - props0;
    stats.wall_cap_hit |= budget.wall_cap_hit;
    actions
}

fn add(counts: &mut Vec<(String, u32)>, name: &str, n: u32) {
    match counts.iter_mut().find(|(k, _)| k == name) {
        Some((_, c)) => *c += n,
        None => counts.push((name.to_string(), n)),
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::physics::Action;

    fn edge(push: u32, settle: u32) -> EdgeStep {
        let end = RestState { integration: vec![], qpos: vec![], robot: Default::default(), objects: vec![] };
        EdgeStep { action: Action { ctrl: [0.0; 3], push_steps: push }, kind: ActionKind::Transit, intended: ActionKind::Transit, settle_steps: settle, end }
    }

    #[test]
    fn an_improvement_is_never_longer_nor_slower() {
        let current = vec![edge(100, 10), edge(100, 10)];
        // Fewer actions but more time: refused under either cost.
        assert!(!is_improvement(&[edge(300, 10)], &current, PlanCost::Actions));
        assert!(!is_improvement(&[edge(300, 10)], &current, PlanCost::Time));
        // Fewer actions and less time: accepted under both.
        assert!(is_improvement(&[edge(150, 10)], &current, PlanCost::Actions));
        assert!(is_improvement(&[edge(150, 10)], &current, PlanCost::Time));
        // Same count, less time.
        assert!(is_improvement(&[edge(100, 10), edge(50, 10)], &current, PlanCost::Actions));
        // Identical: not an improvement (so passes end).
        assert!(!is_improvement(&current, &current, PlanCost::Time));
        assert!(!is_improvement(&[edge(100, 10), edge(100, 10), edge(1, 0)], &current, PlanCost::Time));
    }

    #[test]
    fn furthest_first_runs_from_the_far_end_down_to_the_near_one() {
        assert_eq!(furthest_first(2, 50), vec![50, 26, 14, 8, 5, 3, 2]);
        assert_eq!(furthest_first(12, 12), vec![12]);
        assert_eq!(furthest_first(12, 13), vec![13, 12]);
        assert!(furthest_first(13, 12).is_empty());
        for (lo, hi) in [(2, 50), (5, 40), (9, 9)] {
            let t = furthest_first(lo, hi);
            assert!(t.windows(2).all(|w| w[0] > w[1]), "{t:?}");
            assert_eq!((t[0], *t.last().unwrap()), (hi, lo));
        }
    }

    #[test]
    fn shortcutter_lists_parse_and_name_the_culprit() {
        assert_eq!(Shortcutter::parse_list("carry,steer,oracle,naive").unwrap(), Shortcutter::ALL.to_vec());
        assert_eq!(Shortcutter::parse_list(" naive ").unwrap(), vec![Shortcutter::Naive]);
        assert!(Shortcutter::parse_list("none").unwrap().is_empty());
        assert!(Shortcutter::parse_list("").unwrap().is_empty());
        let e = Shortcutter::parse_list("steer,local").unwrap_err();
        assert!(e.contains("'local'"), "{e}");
    }
}

/// Property tests over random plans and scenes: whatever the shortcutters do, the plan that
/// comes out replays exactly from the start, reaches the goal, and is no longer and no slower
/// than the plan that went in.
#[cfg(all(test, feature = "mujoco"))]
mod properties {
    use super::*;
    use crate::guidance::simple::{SimpleGenerator, SimplePolicy};
    use crate::physics::MujocoPropagator;
    use crate::planner::{Guidance, PlannerParams, Silent};
    use rand::{Rng, SeedableRng};
    use std::sync::atomic::AtomicBool;

    /// Re-propagates `actions` from `start` and checks that every rest state is reproduced
    /// bit for bit; returns whether the last one reaches the goal.
    fn replays_exactly(search: &mut Search, start: &RestState, actions: &[EdgeStep]) -> bool {
        let mut state = start.clone();
        for (i, a) in actions.iter().enumerate() {
            let p = search.sim.propagate(&state, &a.action);
            let end = p.outcome.unwrap_or_else(|e| panic!("action {i} became invalid on replay: {e}"));
            assert_eq!(p.settle_steps, a.settle_steps, "action {i}: settle steps");
            assert_eq!(end.qpos, a.end.qpos, "action {i}: rest state");
            state = end;
        }
        search.scene.is_goal(&state.objects)
    }

    /// A random plan: a solution of the planner with random robot-only detours (valid random
    /// controls) inserted at random places, re-propagated from the start and cut at the goal;
    /// `None` when the detours lost the goal.
    fn random_plan(search: &mut Search, start: &RestState, rng: &mut rand_chacha::ChaCha8Rng) -> Option<Vec<EdgeStep>> {
        let (solved, node) = search.result_node();
        assert!(solved, "the planner must solve the test scene");
        let base = search.tree.path_to(node);
        let mut plan: Vec<EdgeStep> = Vec::new();
        let mut state = start.clone();
        for old in &base {
            if rng.gen_bool(0.3) {
                // A detour: a random move and the move back (both dropped if either is invalid).
                let v = search.limits.velocity;
                let out = crate::guidance::Command { ctrl: [rng.gen_range(v[0][0]..=v[0][1]) * 0.5, rng.gen_range(v[1][0]..=v[1][1]) * 0.5, 0.0], duration: rng.gen_range(0.05..0.4) };
                let back = crate::guidance::Command { ctrl: [-out.ctrl[0], -out.ctrl[1], 0.0], duration: out.duration };
                if let Some(a) = step(search, &state, out, ActionKind::Random) {
                    if let Some(b) = step(search, &a.end, back, ActionKind::Random) {
                        state = b.end.clone();
                        plan.push(a);
                        plan.push(b);
                    }
                }
            }
            let s = replay_one(search, &state, old)?;
            state = s.end.clone();
            plan.push(s);
            if search.scene.is_goal(&state.objects) {
                return Some(plan);
            }
        }
        None
    }

    #[test]
    fn shortcutters_never_lengthen_slow_down_or_invalidate_a_plan() {
        let root = std::path::Path::new(env!("CARGO_MANIFEST_DIR"));
        let mut checked = 0;
        for (scene, seed) in [("scenes/push_one.xml", 1u64), ("scenes/push_one.xml", 2), ("scenes/slalom.xml", 1)] {
            let loaded = crate::open_scene(&root.join(scene), &Default::default()).unwrap();
            let mut sim = MujocoPropagator::new(&loaded, Default::default());
            let mut generator = SimpleGenerator::new(loaded.scene.robot.push_face);
            let mut policy = SimplePolicy;
            let params = PlannerParams { iterations: 3000, time_limit_s: 0.0, shortcut_time_s: 0.0, ..Default::default() };
            let stop = AtomicBool::new(false);
            let mut rng = rand_chacha::ChaCha8Rng::seed_from_u64(seed);
            let guidance = Guidance { name: "simple".into(), generator: &mut generator, policy: &mut policy };
            let mut search = Search::new(&loaded.scene, &mut sim, guidance, &params, seed, &stop);
            crate::planner::search_loop(crate::planner::Algorithm::SliceRrt, &mut search, &mut Silent);
            let start = search.tree.nodes[0].state.clone();
            for _ in 0..4 {
                let Some(input) = random_plan(&mut search, &start, &mut rng) else { continue };
                for list in ["carry", "steer", "oracle", "naive", "carry,naive,steer,oracle"] {
                    let passes = Shortcutter::parse_list(list).unwrap();
                    let mut stats = ShortcutStats::default();
                    let output = shortcut_with(&mut search, &passes, &start, input.clone(), 200_000, &mut stats, &mut Silent);
                    assert!(output.len() <= input.len(), "{scene} {list}: {} -> {} actions", input.len(), output.len());
                    assert!(motion_steps(&output) <= motion_steps(&input), "{scene} {list}: slower");
                    assert!(replays_exactly(&mut search, &start, &output), "{scene} {list}: the goal is lost");
                    assert!(stats.mj_steps <= stats.budget_steps, "{scene} {list}: {} steps for a budget of {}", stats.mj_steps, stats.budget_steps);
                    checked += 1;
                }
            }
        }
        assert!(checked >= 10, "only {checked} random plans kept the goal");
    }

    #[test]
    fn a_propagation_budget_binds_and_is_never_exceeded() {
        let root = std::path::Path::new(env!("CARGO_MANIFEST_DIR"));
        let loaded = crate::open_scene(&root.join("scenes/slalom.xml"), &Default::default()).unwrap();
        let mut spent = Vec::new();
        for cap in [0u64, 25] {
            let mut sim = MujocoPropagator::new(&loaded, Default::default());
            let mut generator = SimpleGenerator::new(loaded.scene.robot.push_face);
            let mut policy = SimplePolicy;
            let params = PlannerParams { iterations: 3000, time_limit_s: 0.0, shortcut_time_s: 0.0, shortcut_propagations: cap, ..Default::default() };
            let stop = AtomicBool::new(false);
            let guidance = Guidance { name: "simple".into(), generator: &mut generator, policy: &mut policy };
            let mut search = Search::new(&loaded.scene, &mut sim, guidance, &params, 1, &stop);
            crate::planner::search_loop(crate::planner::Algorithm::SliceRrt, &mut search, &mut Silent);
            let start = search.tree.nodes[0].state.clone();
            let (solved, node) = search.result_node();
            assert!(solved);
            let found = search.tree.path_to(node);
            let mut stats = ShortcutStats::default();
            let passes = Shortcutter::parse_list("naive,steer").unwrap();
            let output = shortcut_with(&mut search, &passes, &start, found.clone(), 10_000_000, &mut stats, &mut Silent);
            assert_eq!(stats.budget_propagations, cap);
            assert!(output.len() <= found.len());
            assert!(replays_exactly(&mut search, &start, &output), "cap {cap}: the goal is lost");
            spent.push(stats.propagations);
        }
        // Unbounded, shortcutting spends more than 25 propagations on this plan; bounded, it
        // spends at most 25.
        assert!(spent[0] > 25 && spent[1] <= 25, "propagations spent without and with the cap: {spent:?}");
    }

    #[test]
    fn a_plan_that_is_already_short_stays_as_it_is() {
        let root = std::path::Path::new(env!("CARGO_MANIFEST_DIR"));
        let loaded = crate::open_scene(&root.join("scenes/push_one.xml"), &Default::default()).unwrap();
        let mut sim = MujocoPropagator::new(&loaded, Default::default());
        let mut generator = SimpleGenerator::new(loaded.scene.robot.push_face);
        let mut policy = SimplePolicy;
        let params = PlannerParams { iterations: 3000, time_limit_s: 0.0, shortcut_time_s: 0.0, ..Default::default() };
        let stop = AtomicBool::new(false);
        let guidance = Guidance { name: "simple".into(), generator: &mut generator, policy: &mut policy };
        let mut search = Search::new(&loaded.scene, &mut sim, guidance, &params, 1, &stop);
        crate::planner::search_loop(crate::planner::Algorithm::SliceRrt, &mut search, &mut Silent);
        let start = search.tree.nodes[0].state.clone();
        let (_, node) = search.result_node();
        let found = search.tree.path_to(node);
        let once = shortcut(&mut search, &start, found, 400_000, &mut ShortcutStats::default(), &mut Silent);
        let mut stats = ShortcutStats::default();
        let twice = shortcut(&mut search, &start, once.clone(), 400_000, &mut stats, &mut Silent);
        assert_eq!(twice.len(), once.len());
        for (a, b) in twice.iter().zip(&once) {
            assert_eq!((a.action, a.settle_steps, &a.end.qpos), (b.action, b.settle_steps, &b.end.qpos));
        }
        assert!(stats.accepted.iter().all(|(_, n)| *n == 0), "{:?}", stats.accepted);
    }
}
