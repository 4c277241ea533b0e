//! Algorithm 1: the slice-based rearrangement RRT, step for step.

use super::context::Search;
use crate::plan::ActionKind;
use rand::Rng;

pub fn iteration(search: &mut Search) {
    // 5-6: a target slice s^d and the closest explored slice s^a.
    let desired = search.sample_arrangement();
    let t0 = std::time::Instant::now();
    let slice = search.tree.nearest_slice(&desired);
    search.stats.tree_time_s += t0.elapsed().as_secs_f64();
    let representative = search.tree.nodes[search.tree.slices[slice].nodes[0]].state.clone();

    // 7-11: what to move, and the robot state to go to.
    let target = search.choose_target(&representative.objects);
    let robot_goal = match target {
        None => search.uniform_robot_pose(),
        Some(t) => search.generate(&representative, t, &desired[t]),
    };

    // 12: the closest robot state in s^a.
    let t0 = std::time::Instant::now();
    let near = search.tree.nearest_in_slice(slice, &robot_goal);
    search.stats.tree_time_s += t0.elapsed().as_secs_f64();

    // 14-15: a random control with probability p_rand.
    if search.rng.gen_bool(search.params.p_rand) {
        let u = search.random_command();
        search.extend(near, u, ActionKind::Random);
        return;
    }

    // 18-19: transit towards the generated state (a chain of STEER actions).
    let from = search.tree.nodes[near].state.robot;
    let mut reached = Some(near);
    for command in search.steer(&from, &robot_goal) {
        let at = reached.expect("only continued while valid");
        reached = search.extend(at, command, ActionKind::Transit);
        if reached.is_none() || search.solution.is_some() {
            break;
        }
    }

    // 20-22: transfer with the policy.
    if let (Some(t), Some(b)) = (target, reached) {
        if search.solution.is_some() {
            return;
        }
        let state = search.tree.nodes[b].state.clone();
        let u = search.policy(&state.robot, &state.objects[t], t, &desired[t]);
        search.extend(b, u, ActionKind::Transfer);
    }
}
