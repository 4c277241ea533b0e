use super::Outcome;
use clap::{Args, Subcommand};
use nudge::datagen::{self, DatagenSettings, Ranges};
use std::path::PathBuf;
use std::sync::atomic::{AtomicBool, Ordering};
use std::sync::Arc;

#[derive(Args, Debug)]
#[command(args_conflicts_with_subcommands = true, subcommand_negates_reqs = true)]
pub struct DatagenArgs {
    #[command(subcommand)]
    pub command: Option<DatagenCommand>,
    /// The robot's MJCF include (e.g. mjcf/robots/gripper.xml).
    #[arg(long, required = true)]
    pub robot: Option<PathBuf>,
    /// The actuators include (default: NAME.actuators.xml beside the robot if it exists, else
    /// robot_actuators.xml beside table.xml).
    #[arg(long)]
    pub actuators: Option<PathBuf>,
    /// Number of interactions.
    #[arg(long, default_value_t = 200_000)]
    pub samples: usize,
    /// The random seed; the same seed and settings give the same file on any thread count.
    #[arg(long, default_value_t = 1)]
    pub seed: u64,
    /// Worker threads (default: all cores). The file does not depend on it.
    #[arg(long)]
    pub threads: Option<usize>,
    /// Samples per object (one compiled model each).
    #[arg(long, default_value_t = nudge::datagen::DEFAULT_CHUNK)]
    pub chunk: usize,
    /// Object masses, LO,HI kg, drawn log-uniformly (default 0.05,1).
    #[arg(long, value_name = "LO,HI")]
    pub mass_range: Option<String>,
    /// Object floor frictions, LO,HI, drawn log-uniformly (default 0.05,1).
    #[arg(long, value_name = "LO,HI")]
    pub friction_range: Option<String>,
    /// Push durations, LO,HI s, drawn uniformly (default 0.05,0.6). The trained policy's
    /// duration head spans this range, so it should cover the longest action the robot's scenes
    /// allow (the paper scenes allow 0.9 s).
    #[arg(long, value_name = "LO,HI")]
    pub duration_range: Option<String>,
    /// Make only shard K of N (K in 1..=N): a contiguous range of the tasks (of --chunk samples
    /// each), to split a job over machines; `nudge datagen merge` joins the shards into the file
    /// one run writes. Without it, a Slurm array task takes its shard from
    /// SLURM_ARRAY_TASK_ID, _MIN, _STEP and _COUNT; the flag always wins.
    #[arg(long, value_name = "K/N")]
    pub shard: Option<String>,
    /// Output file (.npz).
    #[arg(long, required = true)]
    pub out: Option<PathBuf>,
    /// No progress bar or summary line (for scripts).
    #[arg(long, short)]
    pub quiet: bool,
}

#[derive(Subcommand, Debug)]
pub enum DatagenCommand {
    /// Join the shards of one datagen job (every K of --shard K/N once, any order) into the
    /// file one run with the same settings writes, byte for byte.
    Merge(MergeArgs),
}

#[derive(Args, Debug)]
pub struct MergeArgs {
    /// The shard files (.npz).
    #[arg(required = true)]
    pub inputs: Vec<PathBuf>,
    /// The merged file (.npz).
    #[arg(long)]
    pub out: PathBuf,
}

pub fn run(args: DatagenArgs) -> Result<Outcome, nudge::Error> {
    if let Some(DatagenCommand::Merge(m)) = args.command {
        return merge(m);
    }
    let (Some(robot), Some(out)) = (args.robot.clone(), args.out.clone()) else {
        return Err(nudge::Error::Usage("datagen needs --robot and --out".into()));
    };
    if args.samples == 0 || args.chunk == 0 {
        return Err(nudge::Error::Usage("--samples and --chunk must be at least 1".into()));
    }
    if args.samples > nudge::datagen::MAX_SAMPLES {
        return Err(nudge::Error::Usage(format!("--samples {}: at most {} (the data is held in memory before it is written)", args.samples, nudge::datagen::MAX_SAMPLES)));
    }
    let mut inputs: Vec<(&std::path::Path, &'static str)> = vec![(&robot, "robot")];
    if let Some(a) = &args.actuators {
        inputs.push((a, "actuators file"));
    }
    nudge::files::check_output(&out, &inputs)?;
    nudge::files::check_extension(&out, "training data", "NumPy .npz", &["npz"])?;
    // --shard, else the Slurm array task this process is (nudge::shard has the precedence).
    let choice = nudge::shard::from_environment(args.shard.as_deref())?;
    let threads = args.threads.unwrap_or_else(|| std::thread::available_parallelism().map(|n| n.get()).unwrap_or(1));
    let mut ranges = Ranges::default();
    if let Some(text) = &args.mass_range {
        ranges.mass = positive_range("--mass-range", text)?;
    }
    if let Some(text) = &args.friction_range {
        ranges.friction = positive_range("--friction-range", text)?;
    }
    if let Some(text) = &args.duration_range {
        ranges.duration = positive_range("--duration-range", text)?;
        // The policy's duration head spans the range, so it must have a width.
        if ranges.duration[0] == ranges.duration[1] {
            return Err(nudge::Error::Usage(format!("--duration-range '{text}': expected LO,HI with 0 < LO < HI")));
        }
    }
    let settings = DatagenSettings { robot, actuators: args.actuators.clone(), samples: args.samples, seed: args.seed, threads, chunk: args.chunk, ranges, shard: choice.shard };
    if choice.source != nudge::shard::ShardSource::Whole {
        let (total, tasks) = settings.tasks();
        eprintln!("nudge: {choice}: tasks {}..{} of {total} ({} samples)", tasks.start, tasks.end, settings.shard_samples());
    }
    let stop = Arc::new(AtomicBool::new(false));
    {
        let stop = stop.clone();
        let _ = ctrlc::set_handler(move || stop.store(true, Ordering::Relaxed));
    }
    let bar = super::progress::Progress::new(args.quiet, settings.shard_samples() as u64, "samples", true, "{elapsed_precise} [{bar:30}] {pos}/{len} samples ({per_sec}, eta {eta})");
    let report = datagen::generate(&settings, &out, &stop, &|n| bar.update(n as u64, String::new))?;
    bar.finish();
    if !args.quiet {
        eprintln!("wrote {} ({} samples, {} valid{})", out.display(), report.samples, report.valid, if report.interrupted { ", interrupted: the tasks finished before Ctrl-C" } else { "" });
    }
    Ok(if report.interrupted { Outcome::failure(args.quiet, format!("interrupted (Ctrl-C); {} holds the tasks finished before it", out.display())) } else { Outcome::Success })
}

fn merge(args: MergeArgs) -> Result<Outcome, nudge::Error> {
    let inputs: Vec<(&std::path::Path, &'static str)> = args.inputs.iter().map(|p| (p.as_path(), "shard")).collect();
    nudge::files::check_output(&args.out, &inputs)?;
    nudge::files::check_extension(&args.out, "training data", "NumPy .npz", &["npz"])?;
    let report = datagen::merge(&args.inputs, &args.out)?;
    eprintln!("wrote {} ({} samples, {} valid, from {} shards)", args.out.display(), report.samples, report.valid, report.shards);
    Ok(Outcome::Success)
}

/// `LO,HI` with 0 < LO <= HI, both finite (log-uniform ranges).
fn positive_range(flag: &str, text: &str) -> Result<[f64; 2], nudge::Error> {
    let bad = || nudge::Error::Usage(format!("{flag} '{text}': expected LO,HI with 0 < LO <= HI"));
    let (lo, hi) = text.split_once(',').ok_or_else(bad)?;
    let (lo, hi): (f64, f64) = (lo.trim().parse().map_err(|_| bad())?, hi.trim().parse().map_err(|_| bad())?);
    if !(lo > 0.0 && lo <= hi && hi.is_finite()) {
        return Err(bad());
    }
    Ok([lo, hi])
}
