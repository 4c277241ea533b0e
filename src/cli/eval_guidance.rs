use super::Outcome;
use clap::Args;
use nudge::datagen::WorldParts;
use nudge::geometry::Pose2;
use nudge::guidance::{self, eval, ObjectQuery};
use nudge::scene::{PhysicalProperties, ShapeKind};
use rand::SeedableRng;
use std::path::PathBuf;

#[derive(Args, Debug)]
pub struct EvalArgs {
    /// The robot's MJCF include (e.g. mjcf/robots/gripper.xml).
    #[arg(long)]
    pub robot: PathBuf,
    /// The learned model folder (default: the one under models/ for this robot).
    #[arg(long)]
    pub models: Option<PathBuf>,
    /// Attempts per object class.
    #[arg(long, default_value_t = 100)]
    pub attempts: usize,
    /// The random seed of the attempts and of the picture's samples.
    #[arg(long, default_value_t = 1)]
    pub seed: u64,
    /// Write Fig. 2a (generated robot poses for a desired push) to this SVG file (.svg).
    #[arg(long)]
    pub picture: Option<PathBuf>,
    /// The guidances to compare, comma-separated: simple, learned, or a GENERATOR/POLICY mix
    /// such as learned/simple.
    #[arg(long, default_value = "learned,simple", value_delimiter = ',')]
    pub guidance: Vec<String>,
    /// Print JSON instead of a Markdown table.
    #[arg(long)]
    pub json: bool,
    /// A planner parameter of the learned generator's selection, KEY=VALUE (repeatable):
    /// `selection_proposals`, `selection_temperature` or `selection_prior`, so that the
    /// evaluation measures the generator a search with those parameters uses.
    #[arg(long = "param", value_name = "KEY=VALUE")]
    pub params: Vec<String>,
}

pub fn run(args: EvalArgs) -> Result<Outcome, nudge::Error> {
    if args.attempts == 0 {
        return Err(nudge::Error::Usage("--attempts must be at least 1".into()));
    }
    if let Some(picture) = &args.picture {
        nudge::files::check_output(picture, &[(&args.robot, "robot")])?;
        nudge::files::check_extension(picture, "picture (Fig. 2a)", "SVG", &["svg"])?;
    }
    const SELECTION: [&str; 3] = ["selection_proposals", "selection_temperature", "selection_prior"];
    if let Some(p) = args.params.iter().find(|p| !SELECTION.contains(&p.split_once('=').map_or(p.as_str(), |(k, _)| k.trim()))) {
        return Err(nudge::Error::Usage(format!("--param '{p}': eval-guidance takes only the learned generator's selection parameters ({})", SELECTION.join(", "))));
    }
    let params = super::plan::planner_params(None, None, &args.params, super::plan::Budget::default())?;
    let parts = WorldParts::for_robot(&args.robot, None)?;
    let probe = parts.build(eval::CLASSES[0].1, "eval-probe")?;
    let scene = probe.scene.clone();
    let root = guidance::default_models_root();
    let mut guidances = Vec::new();
    for name in &args.guidance {
        let (g, p) = guidance::build(name, &scene, args.models.as_deref(), &root, guidance::onnx::Selection::of(&params)).map_err(nudge::Error::Usage)?;
        guidances.push((name.to_string(), g, p));
    }
    if let Some(path) = &args.picture {
        let props = PhysicalProperties { mass: 0.2, friction: 0.4, half_extents: [0.05, 0.05], shape: ShapeKind::Box };
        let query = ObjectQuery { object: Pose2::default(), desired: Pose2::new(0.2, 0.0, 0.0), properties: &props };
        let mut rng = rand_chacha::ChaCha8Rng::seed_from_u64(args.seed);
        let panels: Vec<(String, Vec<Pose2>)> = guidances.iter_mut().map(|(n, g, _)| (format!("{n} generator"), g.sample_many(&query, 300, &mut rng))).collect();
        std::fs::write(path, eval::figure_2a(&panels, props.half_extents, 0.2)).map_err(|e| nudge::Error::Io { path: path.clone(), message: e.to_string() })?;
        eprintln!("wrote {}", path.display());
    }
    let rows = eval::evaluate(&parts, &mut guidances, args.attempts, args.seed)?;
    if args.json {
        outln!("{}", serde_json::to_string_pretty(&rows).expect("serialisable"));
    } else {
        out!("{}", eval::table(&rows));
    }
    Ok(Outcome::Success)
}
