use super::Outcome;
use clap::Args;
use nudge::bench::guidance::{self as latency, LatencySettings};
use nudge::datagen::WorldParts;
use nudge::guidance::{self, eval, ActionLimits};
use nudge::planner::PlannerParams;
use std::path::PathBuf;

#[derive(Args, Debug)]
pub struct BenchGuidanceArgs {
    /// The robot's MJCF include (e.g. mjcf/robots/gripper.xml).
    #[arg(long)]
    pub robot: PathBuf,
    /// The learned model folder (default: the one under models/ for this robot).
    #[arg(long)]
    pub models: Option<PathBuf>,
    /// Timed calls per guidance, query and batch size (after a warm-up of a tenth of them); the default takes about 1.5 s for the shipped gripper model.
    #[arg(long, default_value_t = 250)]
    pub queries: usize,
    /// The random seed of the conditions (the same seed times the same queries).
    #[arg(long, default_value_t = 1)]
    pub seed: u64,
    /// Print JSON instead of a Markdown table.
    #[arg(long)]
    pub json: bool,
}

pub fn run(args: BenchGuidanceArgs) -> Result<Outcome, nudge::Error> {
    if args.queries == 0 {
        return Err(nudge::Error::Usage("--queries must be at least 1".into()));
    }
    let parts = WorldParts::for_robot(&args.robot, None)?;
    let scene = parts.build(eval::CLASSES[0].1, "bench-guidance")?.scene;
    let root = guidance::default_models_root();
    let mut guidances = Vec::new();
    for name in ["learned", "simple"] {
        let (g, p) = guidance::build(name, &scene, args.models.as_deref(), &root, guidance::onnx::Selection::DEFAULT).map_err(nudge::Error::Usage)?;
        guidances.push((name.to_string(), g, p));
    }
    let params = PlannerParams::default();
    let limits = ActionLimits { velocity: scene.robot.velocity_limits, duration: [params.min_duration, params.max_duration] };
    let settings = LatencySettings::new(args.queries, args.seed, params.generator_tries as usize);
    let rows = latency::measure(&mut guidances, &limits, &settings);
    if args.json {
        outln!("{}", serde_json::to_string_pretty(&rows).expect("serialisable"));
    } else {
        out!("{}", latency::table(&rows));
    }
    Ok(Outcome::Success)
}
