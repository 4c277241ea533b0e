//! King et al.'s HybridActionRRT: a kinodynamic RRT over full composite states, no slices.
//! Each extension draws `control_samples` candidates, each a robot-centric random control or
//! an object-centric primitive (a straight-line approach to a generated state concatenated
//! with the policy's action for that state, the policy queried before the approach is
//! simulated); every candidate is propagated as a black box and the one ending closest to the
//! sampled composite state is kept.

use super::context::{Explorer, Extension, Read, Search};
use super::tree::{composite_distance, EdgeStep, Tree};
use crate::guidance::simple::standard_normal;
use crate::guidance::Command;
use crate::plan::ActionKind;
use rand::Rng;

/// What an extension reads from the tree: the sampled composite state and the node closest to it.
pub struct Choice {
    robot_sample: crate::geometry::Pose2,
    objects_sample: Vec<crate::geometry::Pose2>,
    near: usize,
    start: crate::physics::RestState,
    pub read: Read,
}

/// One extension against `tree`, which it only reads; each control sample is a primitive with
/// probability `primitive_probability` (1 - `action_noise`), else a uniformly random control.
pub fn explore(search: &mut Explorer, tree: &Tree, primitive_probability: f64) -> Extension {
    let choice = choose(search, tree);
    extend(search, choice, primitive_probability)
}

/// The composite sample and the node closest to it.
pub fn choose(search: &mut Explorer, tree: &Tree) -> Choice {
    let nodes = tree.nodes.len();
    let robot_sample = search.uniform_robot_pose();
    let objects_sample = search.sample_arrangement();
    let t0 = std::time::Instant::now();
    let near = tree.nearest_composite(&robot_sample, &objects_sample, search.params.robot_weight);
    search.stats.tree_time_s += t0.elapsed().as_secs_f64();
    let distance = tree.composite_distance_to(near, &robot_sample, &objects_sample, search.params.robot_weight);
    let read = Read::Composite { nodes, robot: robot_sample, objects: objects_sample.clone(), robot_weight: search.params.robot_weight, distance };
    Choice { robot_sample, objects_sample, near, start: tree.nodes[near].state.clone(), read }
}

/// The best of `control_samples` candidates from the chosen node, without reading the tree.
pub fn extend(search: &mut Explorer, choice: Choice, primitive_probability: f64) -> Extension {
    let Choice { robot_sample, objects_sample, near, start, .. } = choice;
    let start = &start;
    let mut best: Option<(f64, Vec<EdgeStep>)> = None;
    for _ in 0..search.params.control_samples {
        let plan = if primitive_probability > 0.0 && search.rng.gen_bool(primitive_probability) {
            primitive(search, start, &objects_sample)
        } else {
            vec![(search.random_command(), ActionKind::Random)]
        };
        let Some(edge) = run_black_box(search, start, &plan) else { continue };
        let end = &edge.last().expect("non-empty").end;
        let p = search.params;
        let d = composite_distance(end, &robot_sample, &objects_sample, p.robot_weight, p.robot_yaw_weight, p.object_yaw_weight);
        if best.as_ref().map_or(true, |(bd, _)| d < *bd) {
            best = Some((d, edge));
        }
    }
    Extension { from: near, nodes: best.map(|(_, edge)| edge).into_iter().collect() }
}

/// An object-centric primitive for a random object (targets favoured by target_bias).
fn primitive(search: &mut Explorer, start: &crate::physics::RestState, desired: &[crate::geometry::Pose2]) -> Vec<(Command, ActionKind)> {
    let t = match search.choose_target(&start.objects) {
        Some(t) => t,
        None => {
            let m = search.scene.objects.len();
            search.rng.gen_range(0..m)
        }
    };
    let robot_goal = search.generate(start, t, &desired[t]);
    // Queried before the approach is simulated: the object is assumed where it is now.
    let mut push = search.policy(&robot_goal, &start.objects[t], t, &desired[t]);
    let noise = search.params.primitive_noise;
    if noise > 0.0 {
        let v = search.limits.velocity;
        for k in 0..3 {
            push.ctrl[k] += noise * 0.5 * (v[k][1] - v[k][0]) * 0.5 * standard_normal(&mut search.rng);
        }
        push.ctrl = search.limits.clamp_velocity(push.ctrl);
    }
    let mut plan: Vec<(Command, ActionKind)> = search.steer(&start.robot, &robot_goal).into_iter().map(|c| (c, ActionKind::Transit)).collect();
    plan.push((push, ActionKind::Transfer));
    plan
}

/// Propagates a sequence of commands; `None` if any is invalid.
fn run_black_box(search: &mut Explorer, start: &crate::physics::RestState, plan: &[(Command, ActionKind)]) -> Option<Vec<EdgeStep>> {
    let mut edge = Vec::with_capacity(plan.len());
    let mut state = start.clone();
    for &(command, intended) in plan {
        let (action, settle_steps, end) = search.propagate(&state, command)?;
        let kind = Search::kind_of(intended, &state, &end);
        edge.push(EdgeStep { action, kind, intended, settle_steps, end: end.clone() });
        state = end;
    }
    Some(edge)
}
