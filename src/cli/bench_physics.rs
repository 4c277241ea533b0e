use super::{EngineArg, Outcome};
use clap::Args;
use nudge::physics::PhysicsOverrides;
use std::path::PathBuf;

#[derive(Args, Debug)]
pub struct BenchPhysicsArgs {
    /// Scene files (default: every scene in scenes/).
    pub scenes: Vec<PathBuf>,
    /// Random actions per scene.
    #[arg(long, default_value_t = 200)]
    pub actions: usize,
    /// Times each action is run (alternating propagate and bare steps).
    #[arg(long, default_value_t = 3)]
    pub rounds: usize,
    /// The random seed of the actions (the same seed runs the same actions).
    #[arg(long, default_value_t = 1)]
    pub seed: u64,
    /// Print JSON lines instead of a table.
    #[arg(long)]
    pub json: bool,
    /// Measure every scene twice, with MuJoCo's island sleeping off and on (`--sleep off`,
    /// `--sleep on`), the same actions alternating round by round, and print the ratio.
    #[arg(long)]
    pub compare_sleep: bool,
    #[command(flatten)]
    pub engine: EngineArg,
}

pub fn run(args: BenchPhysicsArgs) -> Result<Outcome, nudge::Error> {
    let engine = args.engine.kind()?;
    let mut scenes = args.scenes.clone();
    if scenes.is_empty() {
        let dir = PathBuf::from("scenes");
        let entries = std::fs::read_dir(&dir).map_err(|e| nudge::Error::Io { path: dir.clone(), message: e.to_string() })?;
        scenes = entries.filter_map(|e| e.ok().map(|e| e.path())).filter(|p| p.extension().is_some_and(|x| x == "xml")).collect();
        scenes.sort();
    }
    if args.actions == 0 || args.rounds == 0 {
        return Err(nudge::Error::Usage("--actions and --rounds must be at least 1".into()));
    }
    let variants: Vec<PhysicsOverrides> = if args.compare_sleep {
        if engine != nudge::physics::EngineKind::Mujoco {
            return Err(nudge::Error::Usage("--compare-sleep measures MuJoCo's island sleeping: it needs --engine mujoco".into()));
        }
        [false, true].into_iter().map(|on| PhysicsOverrides { sleep: Some(on), ..Default::default() }).collect()
    } else {
        vec![PhysicsOverrides::default()]
    };
    if !args.json {
        outln!("{:<34} {:>7} {:<11} {:>7} {:>7} {:>12} {:>12} {:>14} {:>10} {:>9}", "scene", "objects", "physics", "actions", "valid", "steps/action", "bare step/s", "propagate st/s", "ratio", "ms/action");
    }
    for path in &scenes {
        let mut engines = Vec::new();
        let mut scene = None;
        for o in &variants {
            let loaded = nudge::open_scene(path, o)?;
            engines.push(nudge::physics::open_engine(engine, &loaded, o, Default::default())?);
            scene.get_or_insert(loaded.scene.clone());
        }
        let scene = scene.expect("at least one variant");
        let mut sims: Vec<&mut dyn nudge::physics::Engine> = engines.iter_mut().map(|e| -> &mut dyn nudge::physics::Engine { e.as_mut() }).collect();
        let benches = nudge::bench::physics::run_side_by_side(&scene, &mut sims, args.actions, args.rounds, args.seed);
        for (mut b, o) in benches.into_iter().zip(&variants) {
            b.physics = o.flags().join(" ");
            if args.json {
                outln!("{}", serde_json::to_string(&b).expect("serialisable"));
            } else {
                outln!(
                    "{:<34} {:>7} {:<11} {:>7} {:>7} {:>12.0} {:>12.0} {:>14.0} {:>10.3} {:>9.3}",
                    path.display(), b.objects, if b.physics.is_empty() { "scene's own" } else { &b.physics }, b.actions, b.valid_actions, b.mean_steps_per_action, b.bare_steps_per_s, b.propagate_steps_per_s, b.overhead_ratio, b.mean_propagate_ms
                );
            }
        }
    }
    Ok(Outcome::Success)
}
