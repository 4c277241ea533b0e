use super::Outcome;
use super::physics_args::parse_engine;
use clap::Args;
use nudge::plan::{self, Plan};
use std::path::PathBuf;

pub use nudge::plan::REPLAY_TOLERANCE;

#[derive(Args, Debug)]
pub struct ReplayArgs {
    /// The plan file (nudge-plan/1).
    pub plan: PathBuf,
    /// Use this scene file instead of the one the plan names (it must have the same sha256).
    #[arg(long)]
    pub scene: Option<PathBuf>,
    /// Exit 0 for a plan that reproduces but leaves a target outside its goal.
    #[arg(long)]
    pub allow_unsolved: bool,
    /// Print the report as JSON.
    #[arg(long)]
    pub json: bool,
    /// The engine to replay in; it must be the one that made the plan (the plan's `engine`,
    /// which is also the default). `nudge crosscheck` replays in another engine.
    #[arg(long)]
    pub engine: Option<String>,
}

pub fn run(args: ReplayArgs) -> Result<Outcome, nudge::Error> {
    let plan = Plan::read(&args.plan)?;
    if let Some(name) = &args.engine {
        plan.check_engine(&args.plan, parse_engine("--engine", name)?)?;
    }
    let scene_path = args.scene.clone().unwrap_or_else(|| plan.resolve_scene(&args.plan));
    plan.check_scene(&args.plan, &scene_path)?;
    let loaded = nudge::open_scene(&scene_path, &plan.physics_overrides).map_err(|e| match e {
        nudge::Error::Override(o) => nudge::Error::from(plan::PlanError::Inconsistent { path: args.plan.clone(), message: format!("physics_overrides: {o}") }),
        other => other,
    })?;
    if (loaded.scene.timestep - plan.timestep).abs() > 1e-15 {
        return Err(plan::PlanError::Inconsistent {
            path: args.plan.clone(),
            message: format!("timestep {} differs from the scene's {} (with the plan's physics_overrides)", plan.timestep, loaded.scene.timestep),
        }
        .into());
    }
    plan::check_fits(&plan, &args.plan, &loaded.scene)?;
    let mut engine = nudge::physics::open_engine(plan.engine, &loaded, &plan.physics_overrides, Default::default())?;
    let report = plan::replay(&plan, &args.plan, &loaded.scene, engine.as_mut())?;
    if args.json {
        outln!("{}", serde_json::to_string_pretty(&report).expect("serialisable"));
    } else {
        outln!("{:>6}  {:<9} max |qpos - plan|", "action", "kind");
        for a in &report.actions {
            outln!("{:>6}  {:<9} {:.3e}", a.index, a.kind.name(), a.max_qpos_deviation);
        }
        outln!("largest deviation {:.3e} (tolerance {:.0e}); every target in its goal: {}", report.max_qpos_deviation, REPLAY_TOLERANCE, if report.solved { "yes" } else { "no" });
    }
    if !(report.max_qpos_deviation <= REPLAY_TOLERANCE) {
        return Ok(Outcome::Failure(format!("{}: the replay does not reproduce the plan (largest qpos deviation {:.3e})", args.plan.display(), report.max_qpos_deviation)));
    }
    if !report.solved && !args.allow_unsolved {
        return Ok(Outcome::Failure(format!("{}: the plan reproduces but not every target ends in its goal (--allow-unsolved accepts that)", args.plan.display())));
    }
    Ok(Outcome::Success)
}
