use super::physics_args::parse_engine;
use super::{Outcome, PhysicsArgs};
use clap::Args;
use nudge::physics::describe_physics;
use nudge::plan::{self, Plan};
use std::path::PathBuf;

#[derive(Args, Debug)]
pub struct CrosscheckArgs {
    /// The plan file (nudge-plan/1) to replay open loop elsewhere.
    pub plan: PathBuf,
    /// The engine to replay it in: mujoco or rapier (the plan's own engine with other physics
    /// flags checks it under another contact model).
    #[arg(long, value_name = "ENGINE")]
    pub against: String,
    /// A target more than this far (m) from the plan's rest position marks the first
    /// divergent action.
    #[arg(long, default_value_t = 0.02)]
    pub threshold: f64,
    /// Use this scene file instead of the one the plan names (it must have the same sha256).
    #[arg(long)]
    pub scene: Option<PathBuf>,
    /// Print the report as JSON.
    #[arg(long)]
    pub json: bool,
    /// The other run's physics (its contact overrides replace the plan's).
    #[command(flatten)]
    pub physics: PhysicsArgs,
}

pub fn run(args: CrosscheckArgs) -> Result<Outcome, nudge::Error> {
    let against = parse_engine("--against", &args.against)?;
    if !(args.threshold.is_finite() && args.threshold > 0.0) {
        return Err(nudge::Error::Usage(format!("--threshold must be a positive distance in metres, got {}", args.threshold)));
    }
    let overrides = args.physics.overrides()?;
    let settings = args.physics.settings()?;
    let plan = Plan::read(&args.plan)?;
    let scene_path = args.scene.clone().unwrap_or_else(|| plan.resolve_scene(&args.plan));
    plan.check_scene(&args.plan, &scene_path)?;
    // The plan's vectors must fit the scene as the plan's own physics compiles it.
    let own = nudge::open_scene(&scene_path, &plan.physics_overrides).map_err(|e| match e {
        nudge::Error::Override(o) => nudge::Error::from(plan::PlanError::Inconsistent { path: args.plan.clone(), message: format!("physics_overrides: {o}") }),
        other => other,
    })?;
    plan::check_fits(&plan, &args.plan, &own.scene)?;
    if against == plan.engine && overrides == plan.physics_overrides && settings == Default::default() {
        eprintln!("nudge: note: {}: replaying in the engine and physics that made the plan (every divergence should be 0)", args.plan.display());
    }
    let loaded = nudge::open_scene(&scene_path, &overrides)?;
    let mut engine = nudge::physics::open_engine(against, &loaded, &overrides, settings)?;
    let physics = describe_physics(&overrides, &settings);
    let report = nudge::crosscheck::crosscheck(&plan, &loaded.scene, engine.as_mut(), physics, args.threshold);
    if args.json {
        println!("{}", serde_json::to_string_pretty(&report).expect("serialisable"));
        return Ok(Outcome::Success);
    }
    let physics = if report.physics.is_empty() { "the scene's own contact model".to_string() } else { report.physics.clone() };
    println!("plan made in {}, replayed open loop in {} ({physics})", report.plan_engine, report.against);
    let names: Vec<&str> = loaded.scene.objects.iter().map(|o| o.name.as_str()).collect();
    print!("{:>6}  {:<9} {:<7} {:>9} {:>9} {:>9}", "action", "kind", "valid", "rest plan", "rest here", "robot m");
    for n in &names {
        print!("  {:>18}", format!("{n} m / rad"));
    }
    println!();
    for a in &report.actions {
        let rest = a.rest_time_other_s.map_or("-".to_string(), |t| format!("{t:.3}"));
        print!("{:>6}  {:<9} {:<7} {:>9.3} {:>9} {:>9.4}", a.index, format!("{:?}", a.kind).to_lowercase(), if a.valid { "yes" } else { "NO" }, a.rest_time_plan_s, rest, a.robot.position_m);
        for o in &a.objects {
            print!("  {:>18}", format!("{:.4} / {:.3}", o.position_m, o.yaw_rad));
        }
        println!();
    }
    for a in report.actions.iter().filter(|a| !a.valid) {
        println!("action {} is invalid here: {}", a.index, a.invalid.as_deref().unwrap_or(""));
    }
    match report.first_target_divergence {
        Some(i) => println!("first action with a target more than {} m from the plan's rest pose: {i}", report.threshold_m),
        None => println!("no target strays more than {} m from the plan's rest poses", report.threshold_m),
    }
    println!("every target in its goal: plan {}, here {}", if report.solved_in_plan { "yes" } else { "no" }, if report.solved_against { "yes" } else { "no" });
    Ok(Outcome::Success)
}
