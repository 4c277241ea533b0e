//! Cross-checks: a plan's actions replayed open loop in another engine (or the same engine
//! under another contact model), action by action, against the rest states the plan recorded.
//! The divergence is the result, not an error (guide part 5). [`pushes`] measures single
//! pushes from datagen's distribution in both engines.

pub mod pushes;

use crate::geometry::{wrap_angle, Pose2};
use crate::physics::{Action, Engine, EngineKind};
use crate::plan::{ActionKind, Plan};
use crate::render::figure::RestPoses;
use crate::scene::Scene;
use serde::Serialize;

/// How far one object's rest pose is from the plan's.
#[derive(Clone, Debug, Serialize)]
pub struct PoseDivergence {
    pub name: String,
    pub target: bool,
    /// Distance of the (x, y) positions, m.
    pub position_m: f64,
    /// |yaw difference|, wrapped to [0, pi], rad.
    pub yaw_rad: f64,
    /// The rest pose in the plan and in the other run.
    pub plan_pose: Pose2,
    pub other_pose: Pose2,
}

/// One action in the other engine.
#[derive(Clone, Debug, Serialize)]
pub struct ActionCheck {
    pub index: usize,
    pub kind: ActionKind,
    /// Whether the action is valid in the other engine (from the state that engine reached).
    pub valid: bool,
    /// Why not, when it is not.
    pub invalid: Option<String>,
    /// Time to rest after the push: the plan's, and the other engine's (None when invalid).
    pub rest_time_plan_s: f64,
    pub rest_time_other_s: Option<f64>,
    pub robot: PoseDivergence,
    pub objects: Vec<PoseDivergence>,
}

#[derive(Clone, Debug, Serialize)]
pub struct CrossCheck {
    pub plan_engine: EngineKind,
    pub against: EngineKind,
    /// The physics flags of the other run (`--cone elliptic`, ...); empty for the scene's own.
    pub physics: String,
    pub threshold_m: f64,
    pub actions: Vec<ActionCheck>,
    /// The first action after which some target is more than `threshold_m` from where the plan
    /// put it.
    pub first_target_divergence: Option<usize>,
    /// Whether every target ends in its goal in the plan and in the other engine.
    pub solved_in_plan: bool,
    pub solved_against: bool,
    /// Every action valid in the other engine.
    pub all_valid: bool,
}

fn divergence(name: &str, target: bool, plan: &Pose2, other: &Pose2) -> PoseDivergence {
    PoseDivergence { name: name.to_string(), target, position_m: plan.position_distance(other), yaw_rad: wrap_angle(plan.yaw - other.yaw).abs(), plan_pose: *plan, other_pose: *other }
}

/// Replays `plan` open loop in `engine` (built for `scene`, which may carry other physics):
/// per action, the push (its duration at the scene's timestep), then settling to rest under
/// the engine's rest rule; an action invalid there is still run (push, then the plan's settle
/// time) so that the replay goes on from where the engine got to.
pub fn crosscheck(plan: &Plan, scene: &Scene, engine: &mut dyn Engine, physics: String, threshold_m: f64) -> CrossCheck {
    let dt = scene.timestep;
    let mut state = engine.start_state(scene, &plan.start_qpos);
    let mut actions = Vec::with_capacity(plan.actions.len());
    let mut first = None;
    for (i, a) in plan.actions.iter().enumerate() {
        let action = Action::from_duration(a.ctrl, a.push_steps as f64 * plan.timestep, dt);
        let p = engine.propagate(&state, &action);
        let (valid, invalid, rest) = match p.outcome {
            Ok(end) => {
                state = end;
                (true, None, Some(p.settle_steps as f64 * dt))
            }
            Err(why) => {
                let settle = (a.settle_steps as f64 * plan.timestep / dt).round() as u32;
                state = engine.run_open_loop(&state, a.ctrl, action.push_steps, settle);
                (false, Some(why.to_string()), None)
            }
        };
        let objects: Vec<PoseDivergence> = scene
            .objects
            .iter()
            .enumerate()
            .map(|(k, o)| {
                let planned = a.objects.get(&o.name).copied().unwrap_or_else(|| o.pose_from_qpos(&a.qpos));
                divergence(&o.name, o.is_target(), &planned, &state.objects[k])
            })
            .collect();
        if first.is_none() && objects.iter().any(|o| o.target && o.position_m > threshold_m) {
            first = Some(i);
        }
        actions.push(ActionCheck {
            index: i,
            kind: a.kind,
            valid,
            invalid,
            rest_time_plan_s: a.settle_steps as f64 * plan.timestep,
            rest_time_other_s: rest,
            robot: divergence("robot", false, &a.robot, &state.robot),
            objects,
        });
    }
    let solved_in_plan = plan.actions.last().map_or(scene.is_goal(&scene.start_objects), |a| scene.is_goal(&scene.object_poses(&a.qpos)));
    CrossCheck {
        plan_engine: plan.engine,
        against: engine.kind(),
        physics,
        threshold_m,
        all_valid: actions.iter().all(|a| a.valid),
        actions,
        first_target_divergence: first,
        solved_in_plan,
        solved_against: scene.is_goal(&state.objects),
    }
}

impl CrossCheck {
    /// The rest poses of both runs, action by action, for a picture (`plan_label` and
    /// `other_label` name them in its legend).
    pub fn rest_poses(&self, plan_label: &str, other_label: &str) -> (RestPoses, RestPoses) {
        let run = |label: &str, pick: fn(&PoseDivergence) -> Pose2| RestPoses {
            label: label.to_string(),
            robot: self.actions.iter().map(|a| pick(&a.robot)).collect(),
            objects: self.actions.iter().map(|a| a.objects.iter().map(pick).collect()).collect(),
        };
        (run(plan_label, |d| d.plan_pose), run(other_label, |d| d.other_pose))
    }
}
