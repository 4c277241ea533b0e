use super::physics_args::parse_engine;
use super::{Outcome, PhysicsArgs};
use clap::{Args, Subcommand};
use nudge::crosscheck::pushes::{self, PushSettings, Spread};
use nudge::physics::describe_physics;
use nudge::plan::{self, Plan};
use std::path::PathBuf;

#[derive(Args, Debug)]
#[command(args_conflicts_with_subcommands = true, subcommand_negates_reqs = true)]
pub struct CrosscheckArgs {
    #[command(subcommand)]
    pub command: Option<CrosscheckCommand>,
    /// The plan file (nudge-plan/1) to replay open loop elsewhere.
    #[arg(required = true)]
    pub plan: Option<PathBuf>,
    /// The engine to replay it in: mujoco or rapier (the plan's own engine with other physics
    /// flags checks it under another contact model).
    #[arg(long, value_name = "ENGINE", required = true)]
    pub against: Option<String>,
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
    /// Also draw both runs' rest poses over each other (.svg or .png): the plan's filled, the
    /// other run's dashed outlines.
    #[arg(long, value_name = "FILE")]
    pub picture: Option<PathBuf>,
    /// The picture's width in pixels.
    #[arg(long, default_value_t = nudge::render::RenderOptions::default().width_px)]
    pub width: u32,
    /// The other run's physics (its contact overrides replace the plan's).
    #[command(flatten)]
    pub physics: PhysicsArgs,
}

#[derive(Subcommand, Debug)]
pub enum CrosscheckCommand {
    /// Single pushes from datagen's distribution (the pushes `nudge datagen --robot R --samples
    /// N --seed S` makes) in MuJoCo and in another engine or under other physics: per object
    /// class the median and 90th percentile of the rest-pose difference, agreement on validity,
    /// and the rest-time difference.
    Pushes(PushesArgs),
}

#[derive(Args, Debug)]
pub struct PushesArgs {
    /// The robot's MJCF include (e.g. mjcf/robots/gripper.xml), as `nudge datagen` takes it.
    #[arg(long)]
    pub robot: PathBuf,
    /// The actuators include (default: as `nudge datagen` finds it).
    #[arg(long)]
    pub actuators: Option<PathBuf>,
    /// Number of pushes.
    #[arg(long, default_value_t = 200)]
    pub samples: usize,
    /// The random seed (datagen's: the same seed draws the same pushes).
    #[arg(long, default_value_t = 1)]
    pub seed: u64,
    /// Worker threads (default: all cores). The report does not depend on it.
    #[arg(long)]
    pub threads: Option<usize>,
    /// The engine to compare MuJoCo with: rapier, or mujoco with other physics flags.
    #[arg(long, value_name = "ENGINE", default_value = "rapier")]
    pub against: String,
    /// Print the report as JSON.
    #[arg(long)]
    pub json: bool,
    /// The other run's physics (the datagen world's object is named `object`).
    #[command(flatten)]
    pub physics: PhysicsArgs,
}

pub fn run(args: CrosscheckArgs) -> Result<Outcome, nudge::Error> {
    if let Some(CrosscheckCommand::Pushes(p)) = args.command {
        return run_pushes(p);
    }
    let (Some(plan_path), Some(against)) = (args.plan.clone(), args.against.clone()) else {
        return Err(nudge::Error::Usage("crosscheck needs a plan file and --against".into()));
    };
    let against = parse_engine("--against", &against)?;
    if !(args.threshold.is_finite() && args.threshold > 0.0) {
        return Err(nudge::Error::Usage(format!("--threshold must be a positive distance in metres, got {}", args.threshold)));
    }
    let overrides = args.physics.overrides()?;
    let settings = args.physics.settings()?;
    let plan = Plan::read(&plan_path)?;
    let scene_path = args.scene.clone().unwrap_or_else(|| plan.resolve_scene(&plan_path));
    if let Some(picture) = &args.picture {
        nudge::files::check_output(picture, &[(&plan_path, "plan"), (&scene_path, "scene")])?;
        if nudge::render::Format::of(picture)? == nudge::render::Format::Gif {
            return Err(nudge::Error::Usage(format!("--picture {}: a cross-check picture is a still: use .svg or .png", picture.display())));
        }
    }
    plan.check_scene(&plan_path, &scene_path)?;
    // The plan's vectors must fit the scene as the plan's own physics compiles it.
    let own = nudge::open_scene(&scene_path, &plan.physics_overrides).map_err(|e| match e {
        nudge::Error::Override(o) => nudge::Error::from(plan::PlanError::Inconsistent { path: plan_path.clone(), message: format!("physics_overrides: {o}") }),
        other => other,
    })?;
    plan::check_fits(&plan, &plan_path, &own.scene)?;
    if against == plan.engine && overrides == plan.physics_overrides && settings == Default::default() {
        eprintln!("nudge: note: {}: replaying in the engine and physics that made the plan (every divergence should be 0)", plan_path.display());
    }
    let loaded = nudge::open_scene(&scene_path, &overrides)?;
    let mut engine = nudge::physics::open_engine(against, &loaded, &overrides, settings)?;
    let physics = describe_physics(&overrides, &settings);
    let report = nudge::crosscheck::crosscheck(&plan, &loaded.scene, engine.as_mut(), physics, args.threshold);
    if let Some(picture) = &args.picture {
        let other = if report.physics.is_empty() { report.against.to_string() } else { format!("{} {}", report.against, report.physics) };
        let (ours, theirs) = report.rest_poses(&format!("{} (the plan)", report.plan_engine), &other);
        let opts = nudge::render::RenderOptions { width_px: args.width, ..Default::default() };
        nudge::render::render_crosscheck(&own, &plan, &ours, &theirs, picture, &opts)?;
        eprintln!("wrote {}", picture.display());
    }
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

fn run_pushes(args: PushesArgs) -> Result<Outcome, nudge::Error> {
    let against = parse_engine("--against", &args.against)?;
    if args.samples == 0 {
        return Err(nudge::Error::Usage("--samples must be at least 1".into()));
    }
    if args.samples > nudge::datagen::MAX_SAMPLES {
        return Err(nudge::Error::Usage(format!("--samples {}: at most {}", args.samples, nudge::datagen::MAX_SAMPLES)));
    }
    if args.threads == Some(0) {
        return Err(nudge::Error::Usage("--threads must be at least 1".into()));
    }
    let overrides = args.physics.overrides()?;
    let settings = args.physics.settings()?;
    if against == nudge::physics::EngineKind::Mujoco && overrides.is_empty() && settings == Default::default() {
        eprintln!("nudge: note: --against mujoco with the world's own physics: every difference should be 0");
    }
    let threads = args.threads.unwrap_or_else(|| std::thread::available_parallelism().map(|n| n.get()).unwrap_or(1));
    let s = PushSettings {
        robot: args.robot.clone(),
        actuators: args.actuators.clone(),
        samples: args.samples,
        seed: args.seed,
        chunk: nudge::datagen::DEFAULT_CHUNK,
        threads,
        ranges: Default::default(),
        against,
        overrides,
        settings,
    };
    let (report, _) = pushes::measure(&s)?;
    if args.json {
        outln!("{}", serde_json::to_string_pretty(&report).expect("serialisable"));
        return Ok(Outcome::Success);
    }
    let physics = if report.physics.is_empty() { "the world's own contact model".to_string() } else { report.physics.clone() };
    outln!("{} pushes of {} from datagen's distribution (seed {}): MuJoCo against {} ({physics})", report.requested_samples, report.robot, report.seed, report.against);
    outln!("the object's rest pose and the rest time, difference between the two runs: median / 90th percentile");
    outln!("{:<9} {:>7} {:>8} {:>10} {:>17} {:>15} {:>6} {:>17} {:>15} {:>15} {:>10}", "class", "pushes", "valid 2x", "agree", "position m", "yaw rad", "moved", "moved: position", "moved: yaw", "|rest diff| s", "mean diff");
    let cell = |s: Option<Spread>, digits: usize| s.map_or("-".to_string(), |s| format!("{:.d$} / {:.d$}", s.median, s.p90, d = digits));
    for c in &report.classes {
        outln!(
            "{:<9} {:>7} {:>8} {:>10} {:>17} {:>15} {:>6} {:>17} {:>15} {:>15} {:>10}",
            c.class,
            c.samples,
            c.both_valid,
            c.validity_agreement.map_or("-".to_string(), |a| format!("{:.1} %", 100.0 * a)),
            cell(c.position_m, 4),
            cell(c.yaw_rad, 3),
            c.moved,
            cell(c.moved_position_m, 4),
            cell(c.moved_yaw_rad, 3),
            cell(c.rest_time_abs_diff_s, 3),
            c.rest_time_mean_diff_s.map_or("-".to_string(), |d| format!("{d:+.3}"))
        );
    }
    outln!("valid 2x: valid in both; agree: both valid or both invalid; moved: valid in both and the object moved over {} m in either", pushes::MOVED_M);
    outln!("mean diff: rest time there minus MuJoCo's, s (negative: it rests sooner)");
    Ok(Outcome::Success)
}
