//! The forward "jump" shortcutter: walk the plan from its start and, at each state, try to
//! connect directly to a later state of the plan, furthest first. A connection is worth a
//! full check only when it takes fewer actions than it skips and leaves the robot and every
//! object where they were at that later state (within `shortcut_tolerance` and
//! `shortcut_yaw_tolerance`), or puts every target in its goal. The full check re-propagates
//! the rest of the plan from the connection's end; the result replaces the plan when it still
//! reaches the goal and is an improvement ([`super::is_improvement`]). The walk then goes on
//! from the end of the connection, in the new plan, so every state it starts from is one the
//! plan really reaches: pushing is chaotic, and a walk over re-propagated but unchecked states
//! drifts off the plan within a few actions.
//!
//! Most connections fail the cheap tests (an object that is not carried, a line through a
//! wall, an end state far from the plan's), so few pay for a re-propagation of the rest.

use super::{furthest_first, is_improvement, line_is_clear, replay_one, steer_chain, step, Budget};
use crate::geometry::wrap_angle;
use crate::physics::RestState;
use crate::plan::ActionKind;
use crate::planner::context::Search;
use crate::planner::tree::EdgeStep;

/// How two states of the plan are connected.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Connector {
    /// Robot-only straight-line steering to the later robot pose (objects the robot carries
    /// come along).
    Steer,
    /// A generated manipulation state, a policy push of the object that moved most, then
    /// steering to the later robot pose (the paper authors' oracle shortcutter).
    Oracle,
}

/// Whether `a` is `b` for the rest of the plan: robot and every object within the tolerances.
fn same_state(search: &Search, a: &RestState, b: &RestState) -> bool {
    let (tol, yaw_tol) = (search.params.shortcut_tolerance, search.params.shortcut_yaw_tolerance);
    let close = |p: &crate::geometry::Pose2, q: &crate::geometry::Pose2| p.position_distance(q) <= tol && wrap_angle(p.yaw - q.yaw).abs() <= yaw_tol;
    close(&a.robot, &b.robot) && a.objects.iter().zip(&b.objects).all(|(p, q)| close(p, q))
}

/// Whether every object that moved between `from` and `to` sits in the same place relative to
/// the robot in both: then robot-only steering may carry it along.
fn carried(search: &Search, from: &RestState, to: &RestState) -> bool {
    let tol = search.params.shortcut_tolerance;
    let yaw_tol = search.params.shortcut_yaw_tolerance;
    from.objects.iter().zip(&to.objects).all(|(a, b)| {
        if a.position_distance(b) <= tol && wrap_angle(a.yaw - b.yaw).abs() <= yaw_tol {
            return true;
        }
        let (ra, rb) = (from.robot.relative(a), to.robot.relative(b));
        ra.position_distance(&rb) <= tol && wrap_angle(ra.yaw - rb.yaw).abs() <= yaw_tol
    })
}

/// Tries to connect `from` to `to` in fewer than `most` actions; the propagated actions, or
/// `None` when the connector cannot or an action is invalid.
fn connect(search: &mut Search, connector: Connector, from: &RestState, to: &RestState, most: usize) -> Option<Vec<EdgeStep>> {
    match connector {
        Connector::Steer => {
            // Cheap tests first: every object that moves must keep its place relative to the
            // robot (it is carried), and the robot's straight line must be clear of static
            // obstacles. Only then is the line simulated.
            if !carried(search, from, to) || !line_is_clear(search, from, &to.robot) {
                return None;
            }
            steer_chain(search, from, &to.robot, most)
        }
        Connector::Oracle => {
            // The object that moved most between the two states; nothing to push if none did.
            let (t, moved) = from.objects.iter().zip(&to.objects).map(|(p, q)| p.position_distance(q)).enumerate().fold((0, 0.0), |best, (i, d)| if d > best.1 { (i, d) } else { best });
            if moved <= search.params.shortcut_tolerance {
                return None;
            }
            let desired = to.objects[t];
            let pose = search.generate(from, t, &desired);
            // The approach leaves room for the push and the way back.
            let mut chain = steer_chain(search, from, &pose, most.saturating_sub(1))?;
            let at = chain.last().map_or_else(|| from.clone(), |s| s.end.clone());
            let push = search.policy(&at.robot, &at.objects[t], t, &desired);
            let pushed = step(search, &at, push, ActionKind::Transfer)?;
            let after = pushed.end.clone();
            chain.push(pushed);
            let back = steer_chain(search, &after, &to.robot, most.saturating_sub(chain.len()))?;
            chain.extend(back);
            Some(chain)
        }
    }
}

/// The plan's state `i`: the start, or the rest state after action `i`.
fn state(start: &RestState, actions: &[EdgeStep], i: usize) -> RestState {
    if i == 0 {
        start.clone()
    } else {
        actions[i - 1].end.clone()
    }
}

/// One walk over the plan. Returns (connections tried, connections accepted).
pub fn run(search: &mut Search, start: &RestState, actions: &mut Vec<EdgeStep>, connector: Connector, budget: &mut Budget) -> (u32, u32) {
    let (mut tried, mut accepted) = (0u32, 0u32);
    let mut k = 0;
    while k + 2 <= actions.len() {
        let mut moved_on = false;
        for j in furthest_first(k + 2, actions.len()) {
            if budget.exhausted(search) {
                return (tried, accepted);
            }
            tried += 1;
            let (from, to) = (state(start, actions, k), state(start, actions, j));
            let Some(segment) = connect(search, connector, &from, &to, j - k) else { continue };
            let end = segment.last().map_or(from, |s| s.end.clone());
            if !(same_state(search, &end, &to) || search.scene.is_goal(&end.objects)) {
                continue;
            }
            let length = segment.len();
            let mut candidate: Vec<EdgeStep> = actions[..k].to_vec();
            candidate.extend(segment);
            if !finish(search, &mut candidate, end, &actions[j..], budget) {
                continue;
            }
            if is_improvement(&candidate, actions, search.params.plan_cost) {
                *actions = candidate;
                accepted += 1;
                k += length.max(1);
                moved_on = true;
                break;
            }
        }
        if !moved_on {
            k += 1;
        }
    }
    (tried, accepted)
}

/// Re-propagates `rest` after `candidate` (which ends in `state`) until every target is in its
/// goal. False when an action becomes invalid, the goal is missed, or the budget runs out.
fn finish(search: &mut Search, candidate: &mut Vec<EdgeStep>, mut state: RestState, rest: &[EdgeStep], budget: &mut Budget) -> bool {
    for old in rest {
        if search.scene.is_goal(&state.objects) {
            return true;
        }
        if budget.exhausted(search) {
            return false;
        }
        let Some(s) = replay_one(search, &state, old) else { return false };
        state = s.end.clone();
        candidate.push(s);
    }
    search.scene.is_goal(&state.objects)
}
