use super::physics_args::parse_engine;
use super::Outcome;
use clap::Args;
use nudge::physics::{EngineKind, PhysicsOverrides};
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
    /// The engines to measure, comma-separated (`mujoco,rapier`): several are measured in one
    /// run, interleaved round by round, and the table gives each one's propagate step rate over
    /// the first's.
    #[arg(long = "engine", value_name = "ENGINE[,ENGINE]", value_delimiter = ',', default_value = "mujoco")]
    pub engines: Vec<String>,
}

pub fn run(args: BenchPhysicsArgs) -> Result<Outcome, nudge::Error> {
    let mut engines = Vec::new();
    for name in &args.engines {
        let e = parse_engine("--engine", name.trim())?;
        if engines.contains(&e) {
            return Err(nudge::Error::Usage(format!("--engine {}: {} is named twice", args.engines.join(","), e)));
        }
        engines.push(e);
    }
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
    // What is measured side by side: each engine with the scene's own physics, or MuJoCo with
    // sleeping off and on.
    let variants: Vec<(EngineKind, PhysicsOverrides)> = if args.compare_sleep {
        if engines != [EngineKind::Mujoco] {
            return Err(nudge::Error::Usage("--compare-sleep measures MuJoCo's island sleeping: it needs --engine mujoco".into()));
        }
        [false, true].into_iter().map(|on| (EngineKind::Mujoco, PhysicsOverrides { sleep: Some(on), ..Default::default() })).collect()
    } else {
        engines.iter().map(|&e| (e, PhysicsOverrides::default())).collect()
    };
    if !args.json {
        outln!("{:<34} {:>7} {:<7} {:<11} {:>7} {:>7} {:>12} {:>12} {:>14} {:>10} {:>9} {:>9}", "scene", "objects", "engine", "physics", "actions", "valid", "steps/action", "bare step/s", "propagate st/s", "ratio", "ms/action", "vs first");
    }
    for path in &scenes {
        let mut sims = Vec::new();
        let mut scene = None;
        for (e, o) in &variants {
            let loaded = nudge::open_scene(path, o)?;
            sims.push(nudge::physics::open_engine(*e, &loaded, o, Default::default())?);
            scene.get_or_insert(loaded.scene.clone());
        }
        let scene = scene.expect("at least one variant");
        let mut refs: Vec<&mut dyn nudge::physics::Engine> = sims.iter_mut().map(|e| -> &mut dyn nudge::physics::Engine { e.as_mut() }).collect();
        let benches = nudge::bench::physics::run_side_by_side(&scene, &mut refs, args.actions, args.rounds, args.seed);
        for (mut b, (_, o)) in benches.into_iter().zip(&variants) {
            b.physics = o.flags().join(" ");
            if args.json {
                outln!("{}", serde_json::to_string(&b).expect("serialisable"));
            } else {
                outln!(
                    "{:<34} {:>7} {:<7} {:<11} {:>7} {:>7} {:>12.0} {:>12.0} {:>14.0} {:>10.3} {:>9.3} {:>9}",
                    path.display(), b.objects, b.engine, if b.physics.is_empty() { "scene's own" } else { &b.physics }, b.actions, b.valid_actions, b.mean_steps_per_action, b.bare_steps_per_s, b.propagate_steps_per_s, b.overhead_ratio, b.mean_propagate_ms,
                    b.propagate_rate_vs_first.map_or("-".to_string(), |r| format!("{r:.3}x"))
                );
            }
        }
    }
    if !args.json && variants.len() > 1 {
        outln!("vs first: propagate steps/s over the first row's of the scene, measured interleaved round by round on the same actions");
    }
    Ok(Outcome::Success)
}
