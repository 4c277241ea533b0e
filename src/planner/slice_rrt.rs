//! Algorithm 1: the slice-based rearrangement RRT, step for step.

use super::context::{Explorer, Extension, Read};
use super::tree::Tree;
use crate::geometry::Pose2;
use crate::physics::RestState;
use crate::plan::ActionKind;
use rand::Rng;

/// Lines 5-12 of an iteration: what it reads from the tree and decides from it.
pub struct Choice {
    desired: Vec<Pose2>,
    target: Option<usize>,
    robot_goal: Pose2,
    near: usize,
    start: RestState,
    pub read: Read,
}

/// One iteration against `tree`, which it only reads: the nodes it would add, for
/// [`super::Search::commit`]. An extension stops at the first node that reaches the goal.
pub fn explore(ex: &mut Explorer, tree: &Tree) -> Extension {
    let choice = choose(ex, tree);
    extend(ex, choice)
}

/// Lines 5-12: a target slice, the closest explored slice, what to move, the robot state to go
/// to, and the closest robot state in that slice.
pub fn choose(ex: &mut Explorer, tree: &Tree) -> Choice {
    let (nodes, slices) = (tree.nodes.len(), tree.slices.len());
    // 5-6: a target slice s^d and the closest explored slice s^a.
    let (desired, goal_sample) = ex.sample_slice();
    let t0 = std::time::Instant::now();
    let slice = tree.nearest_slice(&desired);
    ex.stats.tree_time_s += t0.elapsed().as_secs_f64();
    let representative = &tree.nodes[tree.slices[slice].nodes[0]].state;

    // 7-11: what to move, and the robot state to go to. Algorithm 1 as printed makes its
    // RANDOMCHOICE whatever the sample; after a goal sample the authors' code moves a target.
    let moved_by_goal = if goal_sample { ex.goal_target(&representative.objects, ex.params.goal_sample_target) } else { None };
    let target = moved_by_goal.or_else(|| ex.choose_target(&representative.objects));
    let robot_goal = match target {
        None => ex.uniform_robot_pose(),
        Some(t) => ex.generate(representative, t, &desired[t]),
    };

    // 12: the closest robot state in s^a.
    let t0 = std::time::Instant::now();
    let near = tree.nearest_in_slice(slice, &robot_goal);
    ex.stats.tree_time_s += t0.elapsed().as_secs_f64();
    let read = Read::Slice {
        nodes,
        slices,
        slice_distance: tree.slice_distance_to(slice, &desired),
        near_distance: tree.robot_distance_to(near, &robot_goal),
        desired: desired.clone(),
        slice,
        robot: robot_goal,
    };
    Choice { desired, target, robot_goal, near, start: tree.nodes[near].state.clone(), read }
}

/// Lines 14-22: a random control, or STEER towards the chosen robot state and the policy's
/// transfer; propagated from the chosen node without reading the tree.
pub fn extend(ex: &mut Explorer, choice: Choice) -> Extension {
    let Choice { desired, target, robot_goal, near, start, .. } = choice;
    let mut extension = Extension { from: near, nodes: Vec::new() };
    let mut at = start;

    // 14-15: a random control with probability p_rand.
    if ex.rng.gen_bool(ex.params.p_rand) {
        let u = ex.random_command();
        extension.nodes.extend(ex.step(&at, u, ActionKind::Random).map(|e| vec![e]));
        return extension;
    }

    // 18-19: transit towards the generated state (a chain of STEER actions).
    for command in ex.steer(&at.robot, &robot_goal) {
        let Some(edge) = ex.step(&at, command, ActionKind::Transit) else { return extension };
        at = edge.end.clone();
        extension.nodes.push(vec![edge]);
        if ex.scene.is_goal(&at.objects) {
            return extension;
        }
    }

    // 20-22: transfer with the policy.
    if let Some(t) = target {
        let u = ex.policy(&at.robot, &at.objects[t], t, &desired[t]);
        extension.nodes.extend(ex.step(&at, u, ActionKind::Transfer).map(|e| vec![e]));
    }
    extension
}
