//! One benchmark trial's record: what `nudge bench` writes per trial (CSV and JSON lines).

use serde::{Deserialize, Serialize};

/// A planner configuration of a benchmark: algorithm and guidance, e.g. `slice-rrt:learned`.
/// `rrt` has no guidance (its label is just `rrt`).
#[derive(Clone, Debug, PartialEq, Eq, Hash, PartialOrd, Ord, Serialize, Deserialize)]
pub struct Configuration {
    pub algorithm: String,
    pub guidance: String,
}

impl Configuration {
    pub fn label(&self) -> String {
        if self.algorithm == "rrt" {
            "rrt".into()
        } else {
            format!("{}:{}", self.algorithm, self.guidance)
        }
    }
}

/// Why a trial ended: the planner's stop reason, under the name records have always used
/// (the values and their serde names are the plan's `stats.stop_reason`).
pub type ExitReason = crate::planner::StopReason;

#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct TrialRecord {
    /// Scene file name without folder and extension, e.g. `slalom`.
    pub scene: String,
    /// `Configuration::label()`.
    pub configuration: String,
    pub algorithm: String,
    pub guidance: String,
    pub trial: u32,
    /// The seed the trial ran with, derived from (base seed, scene, configuration, trial).
    pub seed: u64,
    /// Iteration budget and per-trial time cap (s, 0 = none).
    pub max_iterations: u64,
    pub time_cap_s: f64,
    /// Per-trial budget of MuJoCo steps for the search (0 = none; records written before the
    /// field existed had none).
    #[serde(default)]
    pub step_cap: u64,
    pub solved: bool,
    /// Iteration (1-based) at which the first solution was found.
    pub first_solution_iteration: Option<u64>,
    /// Wall-clock seconds to the first solution (before shortcutting).
    pub first_solution_time_s: Option<f64>,
    /// MuJoCo steps and propagations up to the first solution (before shortcutting; `mj_steps`
    /// and `propagations` count the whole trial). Absent in records written before them.
    #[serde(default)]
    pub first_solution_mj_steps: Option<u64>,
    #[serde(default)]
    pub first_solution_propagations: Option<u64>,
    pub iterations: u64,
    pub propagations: u64,
    pub mj_steps: u64,
    pub nodes: u64,
    pub slices: u64,
    pub plan_actions_before_shortcut: u64,
    pub plan_actions: u64,
    pub plan_duration_before_shortcut: f64,
    pub plan_duration: f64,
    pub planning_time_s: f64,
    pub physics_time_s: f64,
    pub guidance_time_s: f64,
    /// physics_time_s / planning_time_s: the share of the whole trial (search and shortcutting)
    /// spent in MuJoCo.
    pub physics_share: f64,
    pub exit_reason: ExitReason,
    /// The physics and planner flags the trial ran with, as on the command line
    /// ([`crate::physics::describe_physics`], then any `--param`, e.g. `--rest-velocity 0.005
    /// --cone elliptic --param primitive_noise=0.5`); empty for the scene's own contact model,
    /// the default rest detection and the scene's own planner parameters (and in records
    /// written before the field existed). The name is older than the `--param` part.
    #[serde(default)]
    pub physics: String,
    /// Whether the wall-clock safety cap `shortcut_time_s` ended shortcutting. When it did, the
    /// plan's length depends on the machine and its load (false in records written before the
    /// field existed).
    #[serde(default)]
    pub shortcut_wall_cap_hit: bool,
    /// The first solution's object-moving actions by what they were drawn as (the plan's
    /// `stats.first_solution_object_moves`): the policy's transfers, transits that pushed on
    /// their way, random controls. `None` when unsolved (and in records written before the
    /// fields existed).
    #[serde(default)]
    pub first_solution_transfer_moves: Option<u64>,
    #[serde(default)]
    pub first_solution_transit_moves: Option<u64>,
    #[serde(default)]
    pub first_solution_random_moves: Option<u64>,
}
