//! What every planner shares: the propagator, guidance, random numbers, the tree, the
//! extension step (EXTENDSTEP), STEER, random controls, slice sampling and statistics.

use super::tree::{EdgeStep, Tree};
use super::{GoalSampleTarget, PlannerParams, Stats};
use crate::geometry::{wrap_angle, Pose2};
use crate::guidance::{ActionLimits, Command, Generator, ObjectQuery, Policy};
use crate::physics::{Action, Contact, Propagator, RestState};
use crate::plan::{objects_moved, ActionKind, MOVED_TOLERANCE};
use crate::scene::Scene;
use rand::{Rng, SeedableRng};
use rand_chacha::ChaCha8Rng;
use serde::{Deserialize, Serialize};
use std::sync::atomic::{AtomicBool, Ordering};
use std::sync::Arc;
use std::time::Instant;

/// Why the search loop ended: a plan's `stats.stop_reason` and a benchmark record's
/// `exit_reason`.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum StopReason {
    #[default]
    Solved,
    Iterations,
    TimeLimit,
    StepLimit,
    Interrupted,
}

impl StopReason {
    pub const ALL: [StopReason; 5] = [StopReason::Solved, StopReason::Iterations, StopReason::TimeLimit, StopReason::StepLimit, StopReason::Interrupted];

    /// The snake-case name serde writes (plans, JSON lines) and CSV records use.
    pub fn name(self) -> &'static str {
        match self {
            StopReason::Solved => "solved",
            StopReason::Iterations => "iterations",
            StopReason::TimeLimit => "time_limit",
            StopReason::StepLimit => "step_limit",
            StopReason::Interrupted => "interrupted",
        }
    }

    pub fn from_name(name: &str) -> Option<StopReason> {
        StopReason::ALL.into_iter().find(|r| r.name() == name)
    }
}

/// The generator and policy a search uses.
pub struct Guidance<'g> {
    pub name: String,
    pub generator: &'g mut (dyn Generator + Send),
    pub policy: &'g mut (dyn Policy + Send),
}

/// Progress reports from the search loop (the CLI draws a bar; tests ignore them).
pub trait Progress {
    fn iteration(&mut self, _iteration: u64, _nodes: usize, _slices: usize, _best_goal_distance: f64) {}
    fn message(&mut self, _text: &str) {}
}

/// A no-op progress sink.
pub struct Silent;
impl Progress for Silent {}

/// What one iteration of a planner needs besides the tree: the propagator, the guidance, its
/// own random numbers, the limits and statistics. A search has one; a parallel search has one
/// per thread, all reading the same tree (see [`super::parallel`]).
pub struct Explorer<'a> {
    pub sim: &'a mut (dyn Propagator + Send),
    pub guidance: Guidance<'a>,
    pub params: &'a PlannerParams,
    pub scene: Arc<Scene>,
    pub limits: ActionLimits,
    pub rng: ChaCha8Rng,
    pub stats: Stats,
    /// While set, no propagation starts that could end past its step counter value (its push
    /// and the longest settling) or past its propagation count: shortcutting's budget, kept to
    /// the step and to the propagation.
    pub propagation_cap: Option<PropagationCap>,
}

/// Counter values that no propagation may pass (see [`Explorer::propagation_cap`]).
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct PropagationCap {
    pub mj_steps: u64,
    pub propagations: u64,
}

/// What one iteration found: the node it extends and the actions it propagated from there,
/// each a new node that extends the one before. An iteration only reads the tree; its
/// extension is added afterwards ([`Search::commit`]), so iterations can run side by side.
pub struct Extension {
    pub from: usize,
    pub nodes: Vec<Vec<EdgeStep>>,
}

/// What an iteration read from the tree: enough to tell, once other iterations have added
/// nodes, whether it would have chosen the same (see [`super::parallel`]). The tree only grows,
/// and the nearest-neighbour queries take the first of equally near candidates, so a new slice
/// or node changes a choice only when it is at least as near as the one chosen.
#[derive(Clone, Debug)]
pub enum Read {
    /// slice-rrt: the tree had `nodes` nodes and `slices` slices; the slice nearest `desired`
    /// was `slice` (at `slice_distance`), and its node nearest `robot` was at `near_distance`.
    Slice { nodes: usize, slices: usize, desired: Vec<Pose2>, slice: usize, slice_distance: f64, robot: Pose2, near_distance: f64 },
    /// hybrid-rrt and rrt: the node nearest the composite sample was at `distance`.
    Composite { nodes: usize, robot: Pose2, objects: Vec<Pose2>, robot_weight: f64, distance: f64 },
}

/// Why a read no longer holds ([`Read::stale`]).
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Stale {
    /// A slice added since is at least as near the sampled arrangement as the one chosen.
    NearerSlice,
    /// A node added since (to the chosen slice, for slice-rrt) is at least as near the robot
    /// state or composite state the iteration steered from.
    NearerNode,
}

impl Read {
    /// What the nodes and slices `tree` gained since the read changed about its choices, if
    /// anything (a nearer slice first: it changes everything after it); `None` when every
    /// choice is as it was.
    pub fn stale(&self, tree: &Tree) -> Option<Stale> {
        match self {
            Read::Slice { nodes, slices, desired, slice, slice_distance, robot, near_distance } => {
                if !(*slices..tree.slices.len()).all(|s| tree.slice_distance_to(s, desired) > *slice_distance) {
                    Some(Stale::NearerSlice)
                } else if !(*nodes..tree.nodes.len()).all(|n| tree.nodes[n].slice != *slice || tree.robot_distance_to(n, robot) > *near_distance) {
                    Some(Stale::NearerNode)
                } else {
                    None
                }
            }
            Read::Composite { nodes, robot, objects, robot_weight, distance } => {
                (!(*nodes..tree.nodes.len()).all(|n| tree.composite_distance_to(n, robot, objects, *robot_weight) > *distance)).then_some(Stale::NearerNode)
            }
        }
    }
}

pub struct Search<'a> {
    pub ex: Explorer<'a>,
    pub tree: Tree,
    pub solution: Option<usize>,
    best: (f64, usize),
    stop: &'a AtomicBool,
    /// A step counter value at which the loop stops (anytime improvement's re-searches).
    step_cap_until: Option<u64>,
    started: Instant,
}

/// A search reads and writes its explorer's fields as its own (`search.sim`, `search.rng`).
impl<'a> std::ops::Deref for Search<'a> {
    type Target = Explorer<'a>;
    fn deref(&self) -> &Explorer<'a> {
        &self.ex
    }
}

impl std::ops::DerefMut for Search<'_> {
    fn deref_mut(&mut self) -> &mut Self::Target {
        &mut self.ex
    }
}

impl<'a> Search<'a> {
    pub fn new(scene: &Arc<Scene>, sim: &'a mut (dyn Propagator + Send), guidance: Guidance<'a>, params: &'a PlannerParams, seed: u64, stop: &'a AtomicBool) -> Self {
        let root = sim.start_state(scene, &scene.start_qpos);
        let best = (scene.goal_distance(&root.objects), 0);
        let solution = scene.is_goal(&root.objects).then_some(0);
        let tree = Tree::new(root, MOVED_TOLERANCE, params.object_yaw_weight, params.robot_yaw_weight);
        Search {
            ex: Explorer::new(scene, sim, guidance, params, seed),
            tree,
            solution,
            best,
            stop,
            step_cap_until: None,
            started: Instant::now(),
        }
    }

    /// Whether Ctrl-C asked the run to stop.
    pub fn interrupted(&self) -> bool {
        self.stop.load(Ordering::Relaxed)
    }

    /// Takes the tree (with its solution and closest node) out, for [`Search::restore_tree`].
    pub fn take_tree(&mut self) -> (Tree, Option<usize>, (f64, usize)) {
        let fresh = self.fresh_tree();
        (std::mem::replace(&mut self.tree, fresh), self.solution, self.best)
    }

    /// An empty tree at the start state (the root every tree of this search has).
    pub(crate) fn fresh_tree(&self) -> Tree {
        Tree::new(self.tree.nodes[0].state.clone(), MOVED_TOLERANCE, self.params.object_yaw_weight, self.params.robot_yaw_weight)
    }

    pub fn restore_tree(&mut self, (tree, solution, best): (Tree, Option<usize>, (f64, usize))) {
        self.tree = tree;
        self.solution = solution;
        self.best = best;
        self.step_cap_until = None;
    }

    /// A fresh search from the start state with its own random stream, stopping when the step
    /// counter reaches `until_steps` (anytime improvement). Statistics keep accumulating.
    pub fn restart(&mut self, seed: u64, until_steps: u64) {
        self.tree = self.fresh_tree();
        let root = &self.tree.nodes[0].state.objects;
        self.best = (self.scene.goal_distance(root), 0);
        self.solution = self.scene.is_goal(root).then_some(0);
        self.rng = ChaCha8Rng::seed_from_u64(seed);
        self.step_cap_until = Some(until_steps);
    }

    /// Whether the loop must end before iteration `iteration` (0-based).
    pub fn should_stop(&mut self, iteration: u64) -> bool {
        let reason = if self.solution.is_some() {
            Some(StopReason::Solved)
        } else if self.stop.load(Ordering::Relaxed) {
            Some(StopReason::Interrupted)
        } else if iteration >= self.params.iterations {
            Some(StopReason::Iterations)
        } else if self.params.time_limit_s > 0.0 && self.started.elapsed().as_secs_f64() > self.params.time_limit_s {
            Some(StopReason::TimeLimit)
        } else if self.params.step_limit > 0 && self.sim.counters().mj_steps >= self.params.step_limit {
            Some(StopReason::StepLimit)
        } else if self.step_cap_until.is_some_and(|s| self.sim.counters().mj_steps >= s) {
            Some(StopReason::StepLimit)
        } else {
            None
        };
        match reason {
            Some(r) => {
                self.stats.stop_reason = r;
                self.stats.iterations = iteration;
                true
            }
            None => false,
        }
    }

    pub fn report(&mut self, iteration: u64, progress: &mut dyn Progress) {
        if iteration % 16 == 0 || self.solution.is_some() {
            progress.iteration(iteration, self.tree.nodes.len(), self.tree.slices.len(), self.best.0);
        }
    }

    pub fn found_at(&mut self, iteration: u64) {
        if self.solution.is_some() && self.stats.first_solution_iteration.is_none() {
            self.stats.first_solution_iteration = Some(iteration + 1);
            self.stats.first_solution_time_s = Some(self.started.elapsed().as_secs_f64());
            self.stats.first_solution_mj_steps = Some(self.sim.counters().mj_steps);
            self.stats.first_solution_propagations = Some(self.sim.counters().propagations);
        }
    }

    /// The solution node, or the node closest to the goal.
    pub fn result_node(&self) -> (bool, usize) {
        match self.solution {
            Some(n) => (true, n),
            None => (false, self.best.1),
        }
    }

    pub fn finish_stats(&mut self) {
        let c = self.sim.counters();
        self.stats.propagations = c.propagations;
        self.stats.mj_steps = c.mj_steps;
        self.stats.settle_steps = c.settle_steps;
        self.stats.guidance_time_s = self.stats.generator_time_s + self.stats.policy_time_s;
        self.stats.collision_queries = c.collision_queries;
        self.stats.nodes = self.tree.nodes.len();
        self.stats.slices = self.tree.slices.len();
        self.stats.best_goal_distance = self.best.0;
    }

    /// The plan-file kind of an action: random as intended, else by its effect.
    pub fn kind_of(intended: ActionKind, before: &RestState, after: &RestState) -> ActionKind {
        match intended {
            ActionKind::Random => ActionKind::Random,
            _ if objects_moved(&before.objects, &after.objects) => ActionKind::Transfer,
            _ => ActionKind::Transit,
        }
    }

    /// EXTENDSTEP for a whole iteration: adds its extension to the tree, node by node, each
    /// tested against the goal, until one reaches it.
    pub fn commit(&mut self, extension: Extension) {
        let mut parent = extension.from;
        for edge in extension.nodes {
            parent = self.add_node(parent, edge);
            if self.solution.is_some() {
                break;
            }
        }
    }

    /// Adds an edge (one or more propagated actions) to the tree and tests the goal.
    pub fn add_node(&mut self, from: usize, edge: Vec<EdgeStep>) -> usize {
        let t = Instant::now();
        let id = self.tree.add(from, edge);
        self.stats.tree_time_s += t.elapsed().as_secs_f64();
        let objects = &self.tree.nodes[id].state.objects;
        let d = self.scene.goal_distance(objects);
        if d < self.best.0 {
            self.best = (d, id);
        }
        if self.solution.is_none() && self.scene.is_goal(objects) {
            self.solution = Some(id);
        }
        id
    }
}

impl<'a> Explorer<'a> {
    pub fn new(scene: &Arc<Scene>, sim: &'a mut (dyn Propagator + Send), guidance: Guidance<'a>, params: &'a PlannerParams, seed: u64) -> Self {
        let scene = scene.clone();
        let limits = ActionLimits { velocity: scene.robot.velocity_limits, duration: [params.min_duration, params.max_duration] };
        Explorer { sim, guidance, params, scene, limits, rng: ChaCha8Rng::seed_from_u64(seed), stats: Stats::default(), propagation_cap: None }
    }

    pub fn timestep(&self) -> f64 {
        self.scene.timestep
    }

    /// Propagates one action from `state`; the rest state or `None` when it is invalid.
    pub fn propagate(&mut self, state: &RestState, command: Command) -> Option<(Action, u32, RestState)> {
        let action = Action::from_duration(command.ctrl, command.duration, self.timestep());
        if let Some(cap) = self.propagation_cap {
            let most = action.push_steps as u64 + self.sim.settle_limit() as u64;
            let counters = self.sim.counters();
            if counters.mj_steps.saturating_add(most) > cap.mj_steps || counters.propagations >= cap.propagations {
                return None;
            }
        }
        let t = Instant::now();
        let p = self.sim.propagate(state, &action);
        self.stats.physics_time_s += t.elapsed().as_secs_f64();
        match p.outcome {
            Ok(end) => Some((action, p.settle_steps, end)),
            Err(_) => {
                self.stats.invalid_propagations += 1;
                None
            }
        }
    }

    /// Propagates `command` from `state` as an action of intended kind `intended`.
    pub fn step(&mut self, state: &RestState, command: Command, intended: ActionKind) -> Option<EdgeStep> {
        let (action, settle_steps, end) = self.propagate(state, command)?;
        let kind = Search::kind_of(intended, state, &end);
        Some(EdgeStep { action, kind, intended, settle_steps, end })
    }

    /// A uniformly random control in U.
    pub fn random_command(&mut self) -> Command {
        let v = self.limits.velocity;
        let ctrl = [self.rng.gen_range(v[0][0]..=v[0][1]), self.rng.gen_range(v[1][0]..=v[1][1]), self.rng.gen_range(v[2][0]..=v[2][1])];
        Command { ctrl, duration: self.rng.gen_range(self.limits.duration[0]..=self.limits.duration[1]) }
    }

    /// STEER: straight-line transit commands from robot pose `a` to `b` (yaw the short way),
    /// at most `max_steer_actions` of them; empty when `a` is already at `b`.
    pub fn steer(&self, a: &Pose2, b: &Pose2) -> Vec<Command> {
        steer(a, b, &self.limits, self.params.max_steer_actions)
    }

    /// A robot pose drawn uniformly over the workspace and yaw.
    pub fn uniform_robot_pose(&mut self) -> Pose2 {
        let p = self.scene.workspace.sample(self.rng.gen(), self.rng.gen());
        Pose2::new(p[0], p[1], self.rng.gen_range(-std::f64::consts::PI..std::f64::consts::PI))
    }

    /// SAMPLESLICE: an object arrangement; with probability goal_bias every target lies in
    /// its goal, else every object is uniform over the workspace (yaw uniform).
    pub fn sample_arrangement(&mut self) -> Vec<Pose2> {
        self.sample_slice().0
    }

    /// SAMPLESLICE, and whether the goal bias drew it (every target in its goal).
    pub fn sample_slice(&mut self) -> (Vec<Pose2>, bool) {
        let goal = self.rng.gen_bool(self.params.goal_bias);
        let scene = self.scene.clone();
        let arrangement = scene
            .objects
            .iter()
            .map(|o| {
                let region = match (goal, o.goal) {
                    (true, Some(g)) => g,
                    _ => scene.workspace,
                };
                let p = region.sample(self.rng.gen(), self.rng.gen());
                Pose2::new(p[0], p[1], self.rng.gen_range(-std::f64::consts::PI..std::f64::consts::PI))
            })
            .collect();
        (arrangement, goal)
    }

    /// What a goal sample moves under `rule`: for `any` a target drawn uniformly (the authors'
    /// `sampleTargetObjectIndex`), for `unsolved` one of those not in their goal in
    /// `arrangement` (all of them if none is). `None` for `choice`, or without targets: then
    /// RANDOMCHOICE decides. `choice` draws nothing, so its plans are Algorithm 1's.
    pub fn goal_target(&mut self, arrangement: &[Pose2], rule: GoalSampleTarget) -> Option<usize> {
        let targets = match rule {
            GoalSampleTarget::Choice => return None,
            GoalSampleTarget::Any => self.scene.targets().map(|(i, _)| i).collect(),
            GoalSampleTarget::Unsolved => self.unsolved_targets(arrangement),
        };
        (!targets.is_empty()).then(|| targets[self.rng.gen_range(0..targets.len())])
    }

    /// The targets outside their goal in `arrangement`, or every target if none is.
    fn unsolved_targets(&self, arrangement: &[Pose2]) -> Vec<usize> {
        let outside: Vec<usize> = self.scene.targets().filter(|(i, o)| o.goal.is_some_and(|g| !g.contains(arrangement[*i].x, arrangement[*i].y))).map(|(i, _)| i).collect();
        if outside.is_empty() { self.scene.targets().map(|(i, _)| i).collect() } else { outside }
    }

    /// RANDOMCHOICE over {robot} and the objects, with robot and target biases:
    /// `None` is the robot, `Some(i)` object i. The target bias picks among the targets that
    /// are not yet in their goal in `arrangement` (all targets when every one is).
    pub fn choose_target(&mut self, arrangement: &[Pose2]) -> Option<usize> {
        let u: f64 = self.rng.gen();
        let targets = self.unsolved_targets(arrangement);
        if u < self.params.robot_bias {
            return None;
        }
        if u < self.params.robot_bias + self.params.target_bias && !targets.is_empty() {
            return Some(targets[self.rng.gen_range(0..targets.len())]);
        }
        let m = self.scene.objects.len();
        let k = self.rng.gen_range(0..=m);
        (k < m).then_some(k)
    }

    /// QUERYGENERATOR with a static-obstacle check: up to `generator_tries` samples, the first
    /// that touches no static obstacle and lies in the workspace (else the last one).
    pub fn generate(&mut self, at: &RestState, object: usize, desired: &Pose2) -> Pose2 {
        let props = self.scene.objects[object].properties;
        let query = ObjectQuery { object: at.objects[object], desired: *desired, properties: &props };
        let t = Instant::now();
        let tries = self.params.generator_tries as usize;
        let samples = self.guidance.generator.sample_many(&query, tries, &mut self.rng);
        self.stats.generator_time_s += t.elapsed().as_secs_f64();
        self.stats.generator_queries += 1;
        self.stats.generator_samples += samples.len() as u64;
        let t = Instant::now();
        let mut chosen = *samples.last().expect("at least one try");
        for s in &samples {
            if matches!(self.sim.robot_contact(at, s), Contact::Free | Contact::Object(_)) {
                chosen = *s;
                break;
            }
        }
        self.stats.physics_time_s += t.elapsed().as_secs_f64();
        chosen
    }

    /// QUERYPOLICY for object `object` of `at` towards `desired`, from robot pose `robot`.
    pub fn policy(&mut self, robot: &Pose2, object_pose: &Pose2, object: usize, desired: &Pose2) -> Command {
        let props = self.scene.objects[object].properties;
        let query = ObjectQuery { object: *object_pose, desired: *desired, properties: &props };
        let t = Instant::now();
        let c = self.guidance.policy.action(robot, &query, &self.limits);
        self.stats.policy_time_s += t.elapsed().as_secs_f64();
        self.stats.policy_queries += 1;
        Command { ctrl: self.limits.clamp_velocity(c.ctrl), duration: self.limits.clamp_duration(c.duration) }
    }
}

/// STEER: straight-line transit commands from robot pose `a` to `b` (yaw the short way), each
/// within the velocity limits and the duration range, at most `max_actions` of them; empty
/// when `a` is already at `b`.
pub fn steer(a: &Pose2, b: &Pose2, limits: &ActionLimits, max_actions: u32) -> Vec<Command> {
    let delta = [b.x - a.x, b.y - a.y, wrap_angle(b.yaw - a.yaw)];
    let v = limits.velocity;
    let mut needed: f64 = 0.0;
    for k in 0..3 {
        let lim = if delta[k] >= 0.0 { v[k][1] } else { -v[k][0] };
        needed = needed.max(delta[k].abs() / lim);
    }
    if needed < 1e-6 {
        return Vec::new();
    }
    let (dmin, dmax) = (limits.duration[0], limits.duration[1]);
    let n = ((needed / dmax).ceil() as u32).max(1);
    let per = (needed / n as f64).max(dmin);
    let total = needed.max(dmin);
    let ctrl = [delta[0] / total, delta[1] / total, delta[2] / total];
    (0..n.min(max_actions)).map(|_| Command { ctrl, duration: per }).collect()
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_read_goes_stale_by_a_nearer_slice_or_a_nearer_node_and_says_which() {
        let state = |robot: Pose2, object: Pose2| RestState { integration: vec![], qpos: vec![], robot, objects: vec![object] };
        let step = |end: RestState| vec![EdgeStep { action: Action { ctrl: [0.0; 3], push_steps: 1 }, kind: ActionKind::Transit, intended: ActionKind::Transit, settle_steps: 0, end }];
        let box_at = |x: f64| Pose2::new(x, 0.0, 0.0);
        let mut tree = Tree::new(state(Pose2::default(), box_at(0.0)), 1e-3, 0.02, 0.1);
        // An iteration read the one-slice tree: desired box at x = 1, robot wanted at (0.5, 0.5).
        let (desired, robot) = (vec![box_at(1.0)], Pose2::new(0.5, 0.5, 0.0));
        let slice = tree.nearest_slice(&desired);
        let near = tree.nearest_in_slice(slice, &robot);
        let read = Read::Slice { nodes: 1, slices: 1, slice_distance: tree.slice_distance_to(slice, &desired), near_distance: tree.robot_distance_to(near, &robot), desired, slice, robot };
        assert_eq!(read.stale(&tree), None);
        // A node in the same slice but further from the robot state leaves the choice as it was.
        tree.add(0, step(state(Pose2::new(-1.0, 0.0, 0.0), box_at(0.0))));
        assert_eq!(read.stale(&tree), None);
        // One nearer the robot state changes the node it steers from.
        tree.add(0, step(state(Pose2::new(0.4, 0.4, 0.0), box_at(0.0))));
        assert_eq!(read.stale(&tree), Some(Stale::NearerNode));
        // A slice nearer the desired arrangement changes everything; it is the reason given.
        tree.add(0, step(state(Pose2::default(), box_at(0.8))));
        assert_eq!(read.stale(&tree), Some(Stale::NearerSlice));
    }

    #[test]
    fn stop_reason_names_are_the_ones_serde_writes_and_read_back() {
        for r in StopReason::ALL {
            assert_eq!(serde_json::to_value(r).unwrap(), r.name());
            assert_eq!(StopReason::from_name(r.name()), Some(r));
            assert_eq!(serde_json::from_value::<StopReason>(serde_json::Value::from(r.name())).unwrap(), r);
        }
        assert_eq!(StopReason::from_name("timeout"), None);
    }

    const LIMITS: ActionLimits = ActionLimits { velocity: [[-0.6, 0.6], [-0.6, 0.6], [-1.4, 1.4]], duration: [0.05, 0.6] };

    #[test]
    fn steer_reaches_the_target_within_limits() {
        let (a, b) = (Pose2::new(0.0, 0.0, 0.0), Pose2::new(0.9, -0.3, 3.0));
        let cmds = steer(&a, &b, &LIMITS, 10);
        let mut moved = [0.0; 3];
        for c in &cmds {
            assert!(c.ctrl[0].abs() <= 0.6 + 1e-12 && c.ctrl[1].abs() <= 0.6 + 1e-12 && c.ctrl[2].abs() <= 1.4 + 1e-12);
            assert!((0.05..=0.6 + 1e-12).contains(&c.duration));
            for k in 0..3 {
                moved[k] += c.ctrl[k] * c.duration;
            }
        }
        assert!((moved[0] - 0.9).abs() < 1e-9 && (moved[1] + 0.3).abs() < 1e-9 && (moved[2] - 3.0).abs() < 1e-9, "{moved:?}");
    }

    #[test]
    fn steer_turns_the_short_way_and_is_capped() {
        let cmds = steer(&Pose2::new(0.0, 0.0, 3.0), &Pose2::new(0.0, 0.0, -3.0), &LIMITS, 10);
        assert!(cmds.iter().all(|c| c.ctrl[2] > 0.0));
        assert_eq!(steer(&Pose2::default(), &Pose2::new(5.0, 0.0, 0.0), &LIMITS, 3).len(), 3);
        assert!(steer(&Pose2::default(), &Pose2::default(), &LIMITS, 3).is_empty());
        // A tiny move still lasts the shortest duration.
        let c = steer(&Pose2::default(), &Pose2::new(0.001, 0.0, 0.0), &LIMITS, 3);
        assert_eq!(c.len(), 1);
        assert!((c[0].duration - 0.05).abs() < 1e-12);
    }
}
