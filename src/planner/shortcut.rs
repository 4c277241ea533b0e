//! Naive shortcutting: replace the actions between two states of a solution by a direct
//! STEER, re-propagate the rest of the plan from there, and keep the result when it is valid,
//! still reaches the goal, and is shorter. Bounded by attempts and by wall-clock time.

use super::context::{Progress, Search};
use super::tree::EdgeStep;
use crate::plan::ActionKind;
use rand::Rng;
use std::time::Instant;

fn plan_duration(actions: &[EdgeStep]) -> u64 {
    actions.iter().map(|a| (a.action.push_steps + a.settle_steps) as u64).sum()
}

/// Shortens a solution. Never returns an invalid or longer plan: a candidate is accepted only
/// with fewer actions, or as many actions and fewer simulated steps.
pub fn shortcut(search: &mut Search, mut actions: Vec<EdgeStep>, progress: &mut dyn Progress) -> Vec<EdgeStep> {
    let started = Instant::now();
    let root = search.tree.nodes[0].state.clone();
    let mut attempts = 0;
    while attempts < search.params.shortcut_attempts && started.elapsed().as_secs_f64() < search.params.shortcut_time_s && actions.len() >= 2 {
        attempts += 1;
        let n = actions.len();
        // States are indexed 0 (start) ..= n (after the last action).
        let i = search.rng.gen_range(0..n - 1);
        let j = search.rng.gen_range(i + 2..=n);
        let from = if i == 0 { root.clone() } else { actions[i - 1].end.clone() };
        let target_robot = actions[j - 1].end.robot;
        let mut candidate: Vec<EdgeStep> = actions[..i].to_vec();
        let mut state = from;
        let mut ok = true;
        let direct = search.steer(&state.robot, &target_robot);
        // The candidate is actions[..i], then `direct` instead of actions[i..j], then actions[j..]
        // replayed: with `direct` longer than what it replaces it has more actions than the plan
        // (unless it reached the goal early, which a replay of the same pushes hardly does), so
        // nothing is propagated for it.
        if direct.len() > j - i {
            continue;
        }
        for command in direct {
            match search.propagate(&state, command) {
                Some((action, settle_steps, end)) => {
                    let kind = Search::kind_of(ActionKind::Transit, &state, &end);
                    candidate.push(EdgeStep { action, kind, settle_steps, end: end.clone() });
                    state = end;
                }
                None => {
                    ok = false;
                    break;
                }
            }
        }
        if !ok || candidate.len() >= n {
            continue;
        }
        for old in &actions[j..] {
            let command = crate::guidance::Command { ctrl: old.action.ctrl, duration: old.action.duration(search.timestep()) };
            match search.propagate(&state, command) {
                Some((action, settle_steps, end)) => {
                    let kind = Search::kind_of(old.kind, &state, &end);
                    candidate.push(EdgeStep { action, kind, settle_steps, end: end.clone() });
                    state = end;
                }
                None => {
                    ok = false;
                    break;
                }
            }
            // The rest would be cut at the goal anyway (below): do not propagate it.
            if candidate.len() >= n || search.scene.is_goal(&state.objects) {
                break;
            }
        }
        if !ok {
            continue;
        }
        // Trim at the first state that already reaches the goal.
        if let Some(k) = candidate.iter().position(|a| search.scene.is_goal(&a.end.objects)) {
            candidate.truncate(k + 1);
        } else {
            continue;
        }
        let shorter = candidate.len() < n || (candidate.len() == n && plan_duration(&candidate) < plan_duration(&actions));
        if shorter {
            search.stats.shortcuts_accepted += 1;
            progress.message(&format!("shortcut: {} -> {} actions", n, candidate.len()));
            actions = candidate;
        }
    }
    search.stats.shortcut_attempts = attempts;
    actions
}
