//! The naive shortcutter of the paper authors' suite: pick a random pair of states (i, j >=
//! i + 2), steer the robot alone in a straight line from state i to state j's robot pose,
//! re-propagate the plan's actions after j, and keep the result when it still reaches the
//! goal and is an improvement. Each candidate costs a re-propagation of the rest of the plan,
//! so it runs after the cheaper walks of [`super::jump`] and takes what budget they leave.

use super::{is_improvement, replay_one, steer_chain, Budget};
use crate::physics::RestState;
use crate::planner::context::Search;
use crate::planner::tree::EdgeStep;
use rand::Rng;

/// Up to `shortcut_attempts` candidates. Returns (candidates tried, accepted).
pub fn run(search: &mut Search, start: &RestState, actions: &mut Vec<EdgeStep>, budget: &mut Budget) -> (u32, u32) {
    let (mut tried, mut accepted) = (0u32, 0u32);
    while tried < search.params.shortcut_attempts && actions.len() >= 2 && !budget.exhausted(search) {
        tried += 1;
        let n = actions.len();
        // States are indexed 0 (start) ..= n (after the last action).
        let i = search.rng.gen_range(0..n - 1);
        let j = search.rng.gen_range(i + 2..=n);
        let from = if i == 0 { start.clone() } else { actions[i - 1].end.clone() };
        let to = actions[j - 1].end.robot;
        // A direct connection as long as what it replaces cannot make the plan shorter.
        let Some(direct) = steer_chain(search, &from, &to, j - i) else { continue };
        let mut candidate: Vec<EdgeStep> = actions[..i].to_vec();
        let mut state = direct.last().map_or(from, |s| s.end.clone());
        candidate.extend(direct);
        let mut ok = true;
        for old in &actions[j..] {
            // Stop as soon as the goal is reached (the rest would be cut) or the candidate
            // can no longer be an improvement.
            if search.scene.is_goal(&state.objects) || candidate.len() >= n {
                break;
            }
            match replay_one(search, &state, old) {
                Some(s) => {
                    state = s.end.clone();
                    candidate.push(s);
                }
                None => {
                    ok = false;
                    break;
                }
            }
        }
        if !ok || !search.scene.is_goal(&state.objects) {
            continue;
        }
        if is_improvement(&candidate, actions, search.params.plan_cost) {
            accepted += 1;
            *actions = candidate;
        }
    }
    (tried, accepted)
}
