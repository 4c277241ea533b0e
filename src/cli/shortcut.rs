//! `nudge shortcut`: shortcut a plan that is already written (one from `plan` with
//! `shortcutters=none`, from another run's budget, or from `simulate`).

use super::Outcome;
use clap::Args;
use nudge::physics::{open_engine, Action, PropagationSettings};
use nudge::plan::{self, Plan, PlanAction};
use nudge::planner::{self, Guidance, Progress};
use std::path::PathBuf;
use std::sync::atomic::{AtomicBool, Ordering};
use std::sync::Arc;

#[derive(Args, Debug)]
pub struct ShortcutArgs {
    /// The plan file (nudge-plan/1) to shortcut; it must reach every goal.
    pub plan: PathBuf,
    /// Where to write the shortcut plan.
    #[arg(long, default_value = "plan.json")]
    pub out: PathBuf,
    /// Use this scene file instead of the one the plan names (it must have the same sha256).
    #[arg(long)]
    pub scene: Option<PathBuf>,
    /// Budget of MuJoCo steps for shortcutting (default: the `shortcut_step_ratio` of the
    /// steps the plan's search took to its first solution, at most `shortcut_max_steps`).
    #[arg(long)]
    pub steps: Option<u64>,
    /// The guidance for the carry and oracle shortcutters: simple, learned or a
    /// GENERATOR/POLICY mix (default: the plan's).
    #[arg(long)]
    pub guidance: Option<String>,
    /// A model folder for learned guidance (default: the one under models/ for this robot).
    #[arg(long)]
    pub models: Option<PathBuf>,
    /// The random seed (default: the plan's).
    #[arg(long)]
    pub seed: Option<u64>,
    #[command(flatten)]
    pub parameters: super::plan::ParamArgs,
    /// No progress messages.
    #[arg(long, short)]
    pub quiet: bool,
}

struct Messages {
    quiet: bool,
}

impl Progress for Messages {
    fn message(&mut self, text: &str) {
        if !self.quiet {
            eprintln!("{text}");
        }
    }
}

pub fn run(args: ShortcutArgs) -> Result<Outcome, nudge::Error> {
    let input = Plan::read(&args.plan)?;
    let scene_path = args.scene.clone().unwrap_or_else(|| input.resolve_scene(&args.plan));
    let mut inputs: Vec<(&std::path::Path, &'static str)> = vec![(&args.plan, "plan"), (&scene_path, "scene")];
    if let Some(c) = &args.parameters.config {
        inputs.push((c, "config"));
    }
    nudge::files::check_output(&args.out, &inputs)?;
    nudge::files::check_extension(&args.out, "plan", "JSON", &["json"])?;
    input.check_scene(&args.plan, &scene_path)?;
    let inconsistent = |message: String| nudge::Error::from(plan::PlanError::Inconsistent { path: args.plan.clone(), message });
    let loaded = nudge::open_scene(&scene_path, &input.physics_overrides).map_err(|e| match e {
        nudge::Error::Override(o) => inconsistent(format!("physics_overrides: {o}")),
        other => other,
    })?;
    let scene = loaded.scene.clone();
    let params = super::plan::planner_params(Some((&scene_path, &scene.planner_defaults)), args.parameters.config.as_ref(), &args.parameters.params, Default::default())?;
    if (scene.timestep - input.timestep).abs() > 1e-15 {
        return Err(inconsistent(format!("timestep {} differs from the scene's {} (with the plan's physics_overrides)", input.timestep, scene.timestep)));
    }
    input.check_step_counts(&args.plan, scene.timestep)?;
    if input.start_qpos != scene.start_qpos {
        return Err(inconsistent("start_qpos is not the scene's start state (shortcutting starts from the scene's)".into()));
    }
    for (i, a) in input.actions.iter().enumerate() {
        if a.qpos.len() != scene.nq {
            return Err(inconsistent(format!("actions[{i}].qpos has {} entries, the scene's model has nq = {}", a.qpos.len(), scene.nq)));
        }
        if a.ctrl.iter().any(|c| !c.is_finite()) {
            return Err(inconsistent(format!("actions[{i}].ctrl is not finite")));
        }
    }
    let actions: Vec<(Action, plan::ActionKind, Vec<f64>)> = input.actions.iter().map(|a| (Action { ctrl: a.ctrl, push_steps: a.push_steps }, a.kind, a.qpos.clone())).collect();

    let search_steps = input.stats.get("first_solution_mj_steps").and_then(|v| v.as_u64());
    let budget = args.steps.unwrap_or_else(|| search_steps.map_or(params.shortcut_max_steps, |s| planner::shortcut_budget(&params, s)));
    let root = nudge::guidance::default_models_root();
    let guidance_name = match (&args.guidance, &args.models) {
        (Some(g), _) => g.clone(),
        (None, Some(_)) => "learned".to_string(),
        (None, None) if nudge::guidance::parse_name(&input.guidance).is_ok() => input.guidance.clone(),
        (None, None) => nudge::guidance::default_name(&scene, &root).to_string(),
    };
    let (mut generator, mut policy) = nudge::guidance::build(&guidance_name, &scene, args.models.as_deref(), &root, nudge::guidance::onnx::Selection::of(&params)).map_err(nudge::Error::Usage)?;
    let guidance = Guidance { name: guidance_name.clone(), generator: generator.as_mut(), policy: policy.as_mut() };
    let stop = Arc::new(AtomicBool::new(false));
    {
        let stop = stop.clone();
        let _ = ctrlc::set_handler(move || stop.store(true, Ordering::Relaxed));
    }
    let seed = args.seed.unwrap_or(input.seed);
    // Shortcutting re-propagates the plan: only in the engine that made it.
    let mut sim = open_engine(input.engine, &loaded, &input.physics_overrides, PropagationSettings::default())?;
    let mut progress = Messages { quiet: args.quiet };
    let result = planner::shortcut_existing(&loaded.scene, sim.as_mut(), guidance, &params, seed, &stop, &actions, budget, &mut progress)
        .map_err(|e| inconsistent(e.to_string()))?;

    let names: Vec<String> = scene.objects.iter().map(|o| o.name.clone()).collect();
    let mut stats = serde_json::to_value(&result.stats).expect("serialisable");
    stats["params"] = serde_json::to_value(&params).expect("serialisable");
    stats["shortcut_of"] = serde_json::Value::String(args.plan.display().to_string());
    // The plan keeps the search's algorithm, guidance and models; what shortcutting asked is here.
    let asked = |key: &str| stats.get(key).and_then(|v| v.as_u64()).unwrap_or(0);
    stats["shortcut_guidance"] = serde_json::Value::String(nudge::guidance::used_name(&guidance_name, asked("generator_queries"), asked("policy_queries")));
    let provenance = Plan::for_scene(&scene_path, &args.out, input.physics_overrides.clone(), scene.timestep, scene.start_qpos.clone())?;
    let out = Plan {
        algorithm: input.algorithm.clone(),
        guidance: input.guidance.clone(),
        seed: input.seed,
        solved: true,
        stats,
        actions: result.actions.iter().map(|s| PlanAction::new(s.kind, &s.action, s.settle_steps, &s.end, &names)).collect(),
        models: input.models.clone(),
        ..provenance.with_engine(input.engine)
    };
    out.write(&args.out)?;
    if !args.quiet {
        let s = &result.stats;
        eprintln!(
            "plan: {} actions, {:.1} s of motion (was {} actions, {:.1} s; shortcutting took {} of {} MuJoCo steps{}{})",
            s.plan_actions,
            s.plan_duration,
            s.plan_actions_before_shortcut,
            s.plan_duration_before_shortcut,
            s.shortcut.mj_steps,
            s.shortcut.budget_steps,
            if s.shortcut.budget_propagations > 0 { format!(", {} of {} propagations", s.shortcut.propagations, s.shortcut.budget_propagations) } else { String::new() },
            if s.shortcut.wall_cap_hit { "; the shortcut_time_s safety cap ended it, so this plan depends on the machine" } else { "" },
        );
        eprintln!("wrote {}", args.out.display());
    }
    Ok(Outcome::Success)
}
