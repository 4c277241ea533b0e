//! The planners' named parameters, with documented defaults (from the paper's configuration
//! files) and ranges. Settable from a TOML file and from flags.

use serde::{Deserialize, Serialize};

#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "kebab-case")]
pub enum Algorithm {
    /// Algorithm 1: slice-based RRT guided by a generator and a policy.
    SliceRrt,
    /// King et al.'s HybridActionRRT: composite-state RRT, best of random controls and
    /// object-centric primitives.
    HybridRrt,
    /// Naive kinodynamic rearrangement RRT with random controls (best of k).
    Rrt,
}

impl Algorithm {
    pub fn name(&self) -> &'static str {
        match self {
            Algorithm::SliceRrt => "slice-rrt",
            Algorithm::HybridRrt => "hybrid-rrt",
            Algorithm::Rrt => "rrt",
        }
    }
}

impl std::str::FromStr for Algorithm {
    type Err = String;
    fn from_str(s: &str) -> Result<Self, String> {
        match s {
            "slice-rrt" => Ok(Algorithm::SliceRrt),
            "hybrid-rrt" => Ok(Algorithm::HybridRrt),
            "rrt" => Ok(Algorithm::Rrt),
            _ => Err(format!("unknown algorithm '{s}' (slice-rrt, hybrid-rrt or rrt)")),
        }
    }
}

/// slice-rrt's choice of t after a goal sample (every target in its goal in the desired slice).
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum GoalSampleTarget {
    /// Algorithm 1 as printed: RANDOMCHOICE with the robot and target biases, as after any sample.
    Choice,
    /// The authors' code (`sampleTargetObjectIndex`): a target drawn uniformly, in its goal or not.
    Any,
    /// A target drawn uniformly from those not yet in their goal in the slice being extended.
    Unsolved,
}

/// Every planner parameter. Unknown keys in a config file are errors.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct PlannerParams {
    /// n_max: iterations of the outer loop.
    pub iterations: u64,
    /// Wall-clock limit, seconds (0 = none). When it binds, results depend on machine speed.
    pub time_limit_s: f64,
    /// Budget of MuJoCo steps for the search (0 = none), checked before each iteration. Unlike
    /// the time limit it binds at the same point on every machine and under any load.
    pub step_limit: u64,
    /// Probability that a sampled slice puts every target in its goal.
    pub goal_bias: f64,
    /// Probability that t is a target object (beyond the uniform choice).
    pub target_bias: f64,
    /// Probability that t is the robot (beyond the uniform choice).
    pub robot_bias: f64,
    /// slice-rrt: what to move when SampleSlice put every target in its goal.
    pub goal_sample_target: GoalSampleTarget,
    /// p_rand: probability of a uniformly random control instead of steer + policy.
    pub p_rand: f64,
    /// Shortest and longest action, seconds.
    pub min_duration: f64,
    pub max_duration: f64,
    /// Most transit actions STEER chains to reach a generated robot state.
    pub max_steer_actions: u32,
    /// Tries to draw a generated robot state that touches no static obstacle.
    pub generator_tries: u32,
    /// Control samples per extension for hybrid-rrt and rrt (best of k).
    pub control_samples: u32,
    /// hybrid-rrt: probability that a control sample is a uniformly random control instead of
    /// an object-centric primitive (the authors' `action_noise`).
    pub action_noise: f64,
    /// hybrid-rrt: Gaussian noise on primitive actions, as a fraction of each control's
    /// half-range (0 = none, as in the authors' code; nudge's first HybridActionRRT used 0.5).
    pub primitive_noise: f64,
    /// Weight of yaw (m per rad) in robot distances d_Cr.
    pub robot_yaw_weight: f64,
    /// Weight of yaw (m per rad) in object distances (slice distance d_s).
    pub object_yaw_weight: f64,
    /// Weight of the robot in composite-state distances (hybrid-rrt, rrt).
    pub robot_weight: f64,
    /// The shortcutters to run, in order, as a comma-separated list of `carry`, `steer`,
    /// `oracle` and `naive` (`none` for no shortcutting); see `planner::shortcut`.
    pub shortcutters: String,
    /// What "cheaper" means for shortcutting and improvement: `time` (the robot's motion time,
    /// push and settle) or `actions` (the action count). A plan never gets longer in either.
    pub plan_cost: super::shortcut::PlanCost,
    /// Shortcutting's budget of MuJoCo steps, as a multiple of the steps the search took to its
    /// solution, and at most `shortcut_max_steps`. A step budget binds at the same point on
    /// every machine, so the same seed gives the same plan.
    pub shortcut_step_ratio: f64,
    pub shortcut_max_steps: u64,
    /// Shortcutting's budget of propagations (actions simulated, accepted or not), 0 = none.
    /// With it, shortcutting stops at whichever of this and the step budget binds first: a
    /// budget counted the way the paper authors' propagator ran, whatever each action costs.
    pub shortcut_propagations: u64,
    /// The naive shortcutter's most candidates per pass.
    pub shortcut_attempts: u32,
    /// Two states of a plan count as the same for the rest of it when the robot and every
    /// object are within this distance (m) and yaw (rad) (the jump shortcutters' test).
    pub shortcut_tolerance: f64,
    pub shortcut_yaw_tolerance: f64,
    /// Wall-clock safety cap on shortcutting, seconds (0 = none). It should never bind; when it
    /// does, `stats.shortcut.wall_cap_hit` says so and the plan depends on the machine.
    pub shortcut_time_s: f64,
    /// Anytime improvement: MuJoCo steps to spend after the first solution on fresh searches
    /// for cheaper plans (0 = off). The best plan so far is kept, also on Ctrl-C.
    pub improve_steps: u64,
    /// Each iteration draws from a random stream of its own (the seed and its index), as the
    /// search on several threads always does; with this on, one thread gives the same plan as
    /// any number of threads (see `planner::parallel`). Off: one stream for the whole search.
    pub iteration_streams: bool,
    /// Learned generator (`--guidance learned`): cGAN states drawn per query, of which those
    /// of low loss L under the forward models are kept (see `guidance::onnx::Selection`).
    pub selection_proposals: u32,
    /// ... and the temperature of that choice: each is kept with probability ∝ exp(-L/T),
    /// without replacement. 0 keeps the lowest; the cGAN's training target (MCMC) has T = 0.005.
    pub selection_temperature: f64,
    /// ... and whether the hand-made state (the simple generator's, centred behind the object
    /// and facing the push, without its noise) competes among the cGAN's proposals under the
    /// same loss: the forward models then choose between learned and hand-made states.
    pub selection_prior: bool,
}

impl Default for PlannerParams {
    fn default() -> Self {
        PlannerParams {
            iterations: 10_000,
            time_limit_s: 180.0,
            step_limit: 0,
            goal_bias: 0.1,
            target_bias: 0.1,
            robot_bias: 0.1,
            goal_sample_target: GoalSampleTarget::Choice,
            p_rand: 0.1,
            min_duration: 0.05,
            max_duration: 0.6,
            max_steer_actions: 6,
            generator_tries: 5,
            control_samples: 8,
            action_noise: 0.5,
            primitive_noise: 0.0,
            robot_yaw_weight: 0.1,
            object_yaw_weight: 0.02,
            robot_weight: 0.3,
            shortcutters: "carry,naive,steer,oracle".into(),
            plan_cost: super::shortcut::PlanCost::Time,
            shortcut_step_ratio: 1.0,
            shortcut_max_steps: 5_000_000,
            shortcut_propagations: 0,
            shortcut_attempts: 100,
            shortcut_tolerance: 0.05,
            shortcut_yaw_tolerance: 0.3,
            shortcut_time_s: 120.0,
            improve_steps: 0,
            iteration_streams: false,
            selection_proposals: crate::guidance::onnx::Selection::DEFAULT.proposals as u32,
            selection_temperature: crate::guidance::onnx::Selection::DEFAULT.temperature,
            selection_prior: crate::guidance::onnx::Selection::DEFAULT.prior,
        }
    }
}

impl PlannerParams {
    /// Checks every parameter's range; the message names the parameter.
    pub fn validate(&self) -> Result<(), String> {
        let prob = |name: &str, x: f64| {
            if (0.0..=1.0).contains(&x) {
                Ok(())
            } else {
                Err(format!("{name} must be a probability in [0, 1], got {x}"))
            }
        };
        prob("goal_bias", self.goal_bias)?;
        prob("target_bias", self.target_bias)?;
        prob("robot_bias", self.robot_bias)?;
        prob("p_rand", self.p_rand)?;
        prob("action_noise", self.action_noise)?;
        if self.robot_bias + self.target_bias > 1.0 {
            return Err("robot_bias + target_bias must be at most 1".into());
        }
        if self.iterations == 0 {
            return Err("iterations must be at least 1".into());
        }
        if !(self.time_limit_s.is_finite() && self.time_limit_s >= 0.0) {
            return Err(format!("time_limit_s must be >= 0 (0 = none), got {}", self.time_limit_s));
        }
        if !(self.min_duration > 0.0 && self.min_duration <= self.max_duration && self.max_duration <= 10.0) {
            return Err(format!("need 0 < min_duration <= max_duration <= 10 s, got {} and {}", self.min_duration, self.max_duration));
        }
        if self.max_steer_actions == 0 || self.max_steer_actions > 100 {
            return Err("max_steer_actions must be in 1..=100".into());
        }
        if self.generator_tries == 0 || self.generator_tries > 1000 {
            return Err("generator_tries must be in 1..=1000".into());
        }
        if self.control_samples == 0 || self.control_samples > 1000 {
            return Err("control_samples must be in 1..=1000".into());
        }
        for (name, x) in [
            ("primitive_noise", self.primitive_noise),
            ("robot_yaw_weight", self.robot_yaw_weight),
            ("object_yaw_weight", self.object_yaw_weight),
            ("robot_weight", self.robot_weight),
            ("shortcut_time_s", self.shortcut_time_s),
            ("shortcut_step_ratio", self.shortcut_step_ratio),
            ("shortcut_tolerance", self.shortcut_tolerance),
            ("shortcut_yaw_tolerance", self.shortcut_yaw_tolerance),
            ("selection_temperature", self.selection_temperature),
        ] {
            if !(x.is_finite() && x >= 0.0) {
                return Err(format!("{name} must be a non-negative number, got {x}"));
            }
        }
        super::shortcut::Shortcutter::parse_list(&self.shortcutters).map_err(|e| format!("shortcutters: {e}"))?;
        if self.selection_proposals == 0 || self.selection_proposals > 1024 {
            return Err(format!("selection_proposals must be in 1..=1024, got {}", self.selection_proposals));
        }
        if self.shortcut_propagations > 10_000_000 {
            return Err(format!("shortcut_propagations must be in [0, 10000000] (0 = none), got {}", self.shortcut_propagations));
        }
        if self.shortcut_step_ratio > 100.0 {
            return Err(format!("shortcut_step_ratio must be in [0, 100], got {}", self.shortcut_step_ratio));
        }
        Ok(())
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn defaults_are_valid_and_match_the_paper() {
        let p = PlannerParams::default();
        p.validate().unwrap();
        assert_eq!((p.goal_bias, p.target_bias, p.robot_bias), (0.1, 0.1, 0.1));
        assert_eq!((p.min_duration, p.max_duration), (0.05, 0.6));
        assert_eq!(p.control_samples, 8);
    }

    #[test]
    fn the_default_generator_selection_is_the_shipped_one_and_its_ranges_are_checked() {
        let p = PlannerParams::default();
        assert_eq!(crate::guidance::onnx::Selection::of(&p), crate::guidance::onnx::Selection::DEFAULT);
        let sel = toml::from_str::<PlannerParams>("selection_temperature = 0.005\nselection_proposals = 32\n").unwrap();
        sel.validate().unwrap();
        assert_eq!(crate::guidance::onnx::Selection::of(&sel), crate::guidance::onnx::Selection { proposals: 32, temperature: 0.005, prior: false });
        let prior = toml::from_str::<PlannerParams>("selection_prior = true\n").unwrap();
        assert!(crate::guidance::onnx::Selection::of(&prior).prior);
        assert!(toml::from_str::<PlannerParams>("selection_proposals = 0\n").unwrap().validate().is_err());
        assert!(toml::from_str::<PlannerParams>("selection_temperature = -1.0\n").unwrap().validate().is_err());
    }

    #[test]
    fn config_file_rejects_unknown_keys_and_bad_ranges() {
        assert!(toml::from_str::<PlannerParams>("goal_bias = 0.2\n").unwrap().validate().is_ok());
        assert!(toml::from_str::<PlannerParams>("gaol_bias = 0.2\n").is_err());
        assert!(toml::from_str::<PlannerParams>("goal_bias = 1.5\n").unwrap().validate().is_err());
        assert!(toml::from_str::<PlannerParams>("min_duration = 0.7\n").unwrap().validate().is_err());
        assert!(toml::from_str::<PlannerParams>("shortcut_propagations = 1240\n").unwrap().validate().is_ok());
        let e = toml::from_str::<PlannerParams>("shortcut_propagations = 20000000\n").unwrap().validate().unwrap_err();
        assert!(e.contains("shortcut_propagations"), "{e}");
    }
}
