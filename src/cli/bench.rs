use super::{Outcome, PhysicsArgs};
use clap::{Args, Subcommand};
use nudge::bench::io::RecordFormat;
use nudge::bench::record::{ExitReason, TrialRecord};
use nudge::bench::run::{self as bench_run, BenchPlan};
use std::collections::HashSet;
use std::path::{Path, PathBuf};
use std::sync::atomic::{AtomicBool, Ordering};
use std::sync::Arc;

#[derive(Args, Debug)]
pub struct BenchArgs {
    #[command(subcommand)]
    pub command: BenchCommand,
}

#[derive(Subcommand, Debug)]
pub enum BenchCommand {
    /// Run trials: scenes x configurations x trials, in parallel, appending JSON-lines records.
    Run(RunArgs),
    /// Join record files (JSON lines or CSV; shards, resumed runs) into one, de-duplicated.
    Merge(MergeArgs),
    /// Success curves (PNG and SVG), a Markdown summary and OMPL logs from records.
    Report(ReportArgs),
    /// The open-loop transfer table of plans replayed in other engines and contact models
    /// (the records of scripts/bench_crosscheck.sh), with 95 % Wilson intervals.
    Transfer(TransferArgs),
}

#[derive(Args, Debug)]
pub struct TransferArgs {
    /// Transfer records (JSON lines: one plan replayed one way per line).
    #[arg(required = true)]
    pub inputs: Vec<PathBuf>,
    /// Write the Markdown table here too (it is always printed).
    #[arg(long)]
    pub out: Option<PathBuf>,
}

#[derive(Args, Debug)]
pub struct MergeArgs {
    /// Record files (.jsonl or .csv).
    #[arg(required = true)]
    pub inputs: Vec<PathBuf>,
    /// The merged file (.jsonl or .csv).
    #[arg(long)]
    pub out: PathBuf,
}

#[derive(Args, Debug)]
pub struct ReportArgs {
    /// Record files (.jsonl or .csv), merged first.
    #[arg(required = true)]
    pub inputs: Vec<PathBuf>,
    /// Folder for summary.md, <scene>-iterations.{png,svg}, <scene>-seconds.{png,svg}, ompl/<scene>.log, records.csv.
    #[arg(long)]
    pub out_dir: PathBuf,
    /// Iteration budgets of the summary's success columns.
    #[arg(long, value_delimiter = ',', default_value = "1000,5000,10000")]
    pub budgets: Vec<u64>,
}

#[derive(Args, Debug)]
pub struct RunArgs {
    /// Scene files.
    #[arg(long, num_args = 1.., required = true)]
    pub scenes: Vec<PathBuf>,
    /// Configurations, e.g. slice-rrt:learned,slice-rrt:simple,hybrid-rrt:learned,hybrid-rrt:simple,rrt
    #[arg(long, default_value = "slice-rrt:simple,hybrid-rrt:simple,rrt")]
    pub configs: String,
    /// Trials per scene and configuration.
    #[arg(long, default_value_t = 10)]
    pub trials: u32,
    /// Iteration budget per trial.
    #[arg(long, default_value_t = 5000)]
    pub iterations: u64,
    /// Per-trial wall-clock cap, seconds (0 = none); reported in the records when it bites.
    #[arg(long, default_value_t = 300.0)]
    pub time_cap: f64,
    /// Per-trial budget of MuJoCo steps for the search (0 = none). Unlike --time-cap it stops a
    /// trial at the same point on any machine and under any load, so capped records reproduce.
    #[arg(long, default_value_t = 0)]
    pub step_cap: u64,
    /// Base seed; each trial's seed derives from (seed, scene, configuration, trial).
    #[arg(long, default_value_t = 1)]
    pub seed: u64,
    /// Worker threads (default: all cores). Records do not depend on it.
    #[arg(long)]
    pub threads: Option<usize>,
    /// Run only shard K of N (K in 1..=N) of the trials (trial i of the study's order when
    /// i % N == K - 1), to split a study over machines. Without it, a Slurm array task takes
    /// its shard from SLURM_ARRAY_TASK_ID, _MIN, _STEP and _COUNT; the flag always wins.
    #[arg(long, value_name = "K/N")]
    pub shard: Option<String>,
    /// The records file (JSON lines); must not exist unless --resume.
    #[arg(long)]
    pub records: PathBuf,
    /// Add to an existing records file, skipping the trials it already holds.
    #[arg(long)]
    pub resume: bool,
    /// With --resume: drop a torn last line of the records file (one a killed run left half
    /// written) before resuming. Without it such a file is refused.
    #[arg(long, requires = "resume")]
    pub repair: bool,
    /// A model folder for learned guidance (default: the one under models/ for each robot).
    #[arg(long)]
    pub models: Option<PathBuf>,
    /// One planner parameter for every trial, KEY=VALUE (repeatable; over each scene's own
    /// nudge_params, under the budget flags). Records carry these flags, so that a resumed
    /// study never mixes parameters.
    #[arg(long = "param", value_name = "KEY=VALUE")]
    pub params: Vec<String>,
    /// No progress bar or summary line (for scripts).
    #[arg(long, short)]
    pub quiet: bool,
    /// The engine every trial plans in (a record of another engine than MuJoCo carries
    /// `--engine NAME` first in its `physics`).
    #[command(flatten)]
    pub engine: super::EngineArg,
    /// The physics every trial runs with (recorded in each record's `physics`).
    #[command(flatten)]
    pub physics: PhysicsArgs,
}

pub fn run(args: BenchArgs) -> Result<Outcome, nudge::Error> {
    match args.command {
        BenchCommand::Run(a) => run_trials(a),
        BenchCommand::Merge(a) => merge(a),
        BenchCommand::Report(a) => report(a),
        BenchCommand::Transfer(a) => transfer(a),
    }
}

fn usage(m: impl Into<String>) -> nudge::Error {
    nudge::Error::Usage(m.into())
}

/// The trials an existing records file holds, for `--resume`: finished trials are skipped,
/// interrupted ones (Ctrl-C) run again. Every record of a scene and configuration of this run
/// must have been run with this run's settings, else the file would mix two studies.
fn read_done(path: &Path, plan: &BenchPlan) -> Result<HashSet<(String, String, u32)>, nudge::Error> {
    if let Some((line, bytes)) = nudge::bench::io::torn_tail(path).map_err(|e| usage(e.to_string()))? {
        return Err(nudge::Error::Io { path: path.to_path_buf(), message: format!("line {line} is torn ({bytes} bytes and no newline: a run killed while writing it?); pass --repair with --resume to drop it") });
    }
    let located = nudge::bench::io::read_located(path).map_err(|e| usage(e.to_string()))?;
    let labels: Vec<String> = plan.configurations.iter().map(|c| c.label()).collect();
    let mut done = HashSet::new();
    for (line, r) in located {
        let scene = plan.scenes.iter().position(|(s, _)| *s == r.scene);
        if let (Some(scene), true) = (scene, labels.contains(&r.configuration)) {
            let params = &plan.params[scene];
            let other = |what: String| {
                nudge::Error::Io {
                    path: path.to_path_buf(),
                    message: format!(
                        "line {line}: trial {} of {} {} was run with {what}; resume with the first run's settings or use another records file",
                        r.trial, r.scene, r.configuration
                    ),
                }
            };
            if r.max_iterations != params.iterations {
                return Err(other(format!("--iterations {}, not --iterations {}", r.max_iterations, params.iterations)));
            }
            if r.time_cap_s != params.time_limit_s {
                return Err(other(format!("--time-cap {}, not --time-cap {}", r.time_cap_s, params.time_limit_s)));
            }
            if r.step_cap != params.step_limit {
                return Err(other(format!("--step-cap {}, not --step-cap {}", r.step_cap, params.step_limit)));
            }
            if r.seed != bench_run::trial_seed(plan.base_seed, &r.scene, &r.configuration, r.trial) {
                return Err(other(format!("another base seed than --seed {}", plan.base_seed)));
            }
            if r.physics != plan.physics {
                let name = |p: &str| if p.is_empty() { "the default physics and parameters".to_string() } else { format!("flags '{p}'") };
                return Err(other(format!("{}, not {}", name(&r.physics), name(&plan.physics))));
            }
        }
        if r.exit_reason != ExitReason::Interrupted {
            done.insert((r.scene, r.configuration, r.trial));
        }
    }
    Ok(done)
}

fn run_trials(args: RunArgs) -> Result<Outcome, nudge::Error> {
    let configurations = bench_run::parse_configurations(&args.configs).map_err(|m| usage(format!("--configs: {m}")))?;
    if args.trials == 0 {
        return Err(usage("--trials must be at least 1"));
    }
    let budget = super::plan::Budget { iterations: Some(args.iterations), time_limit_s: Some(args.time_cap), step_limit: Some(args.step_cap) };
    // Checked before any scene is read, so that a bad budget flag is named as such.
    super::plan::planner_params(None, None, &args.params, budget)?;
    let engine = args.engine.kind()?;
    let overrides = args.physics.overrides()?;
    let settings = args.physics.settings()?;
    // --shard, else the Slurm array task this process is (nudge::shard has the precedence).
    let choice = nudge::shard::from_environment(args.shard.as_deref())?;
    let shard = (choice.shard.index, choice.shard.count);
    if !matches!(RecordFormat::of(&args.records), Ok(RecordFormat::JsonLines)) {
        return Err(usage(format!("--records {}: the records file must be JSON lines (.jsonl)", args.records.display())));
    }
    let mut scenes = Vec::new();
    let mut params = Vec::new();
    for path in &args.scenes {
        let loaded = nudge::open_scene(path, &overrides)?;
        if loaded.scene.targets().next().is_none() {
            return Err(usage(format!("{}: no object has a goal, so there is nothing to plan", path.display())));
        }
        let name = path.file_stem().map(|s| s.to_string_lossy().into_owned()).unwrap_or_default();
        if scenes.iter().any(|(n, _)| n == &name) {
            return Err(usage(format!("{}: two scenes named '{name}'", path.display())));
        }
        params.push(super::plan::planner_params(Some((path, &loaded.scene.planner_defaults)), None, &args.params, budget)?);
        // Checked once here, so that a scene the engine cannot load fails before any trial.
        nudge::physics::open_engine(engine, &loaded, &overrides, settings)?;
        scenes.push((name, loaded));
    }
    let inputs: Vec<(&std::path::Path, &'static str)> = args.scenes.iter().map(|s| (s.as_path(), "scene")).collect();
    nudge::files::check_output(&args.records, &inputs)?;
    if args.records.exists() && !args.resume {
        return Err(nudge::Error::Io { path: args.records.clone(), message: "the records file exists; pass --resume to add to it".into() });
    }
    let root = nudge::guidance::default_models_root();
    // Check learned guidance is loadable before hours of trials.
    for (name, loaded) in &scenes {
        for c in &configurations {
            if c.algorithm != "rrt" {
                nudge::guidance::build(&c.guidance, &loaded.scene, args.models.as_deref(), &root, nudge::guidance::onnx::Selection::DEFAULT).map_err(|m| usage(format!("{name}: {m}")))?;
            }
        }
    }
    let threads = args.threads.unwrap_or_else(|| std::thread::available_parallelism().map(|n| n.get()).unwrap_or(1));
    let models = args.models.clone();
    let factory = |loaded: &nudge::scene::LoadedScene, guidance: &str, selection| nudge::guidance::build(guidance, &loaded.scene, models.as_deref(), &root, selection);
    let mut plan = BenchPlan {
        scenes,
        configurations,
        trials: args.trials,
        params,
        settings,
        physics: describe_flags(engine, &overrides, &settings, &args.params),
        engine,
        overrides: overrides.clone(),
        base_seed: args.seed,
        threads,
        shard,
        done: HashSet::new(),
        guidance: &factory,
    };
    if args.records.exists() {
        if args.repair {
            if let Some((line, bytes)) = nudge::bench::io::repair_torn_tail(&args.records).map_err(|e| usage(e.to_string()))? {
                eprintln!("{}: dropped the torn line {line} ({bytes} bytes); its trial runs again", args.records.display());
            }
        }
        plan.done = read_done(&args.records, &plan)?;
    }
    let total_here = {
        let mut n = 0;
        let mut index = 0;
        for (s, _) in &plan.scenes {
            for c in &plan.configurations {
                for t in 0..plan.trials {
                    if index % shard.1 == shard.0 && !plan.done.contains(&(s.clone(), c.label(), t)) {
                        n += 1;
                    }
                    index += 1;
                }
            }
        }
        n
    };
    if choice.source != nudge::shard::ShardSource::Whole {
        // After every check, so that bad input still gets exactly one line.
        eprintln!("nudge: {choice}: {total_here} trials to run");
    }
    let stop = Arc::new(AtomicBool::new(false));
    {
        let stop = stop.clone();
        let _ = ctrlc::set_handler(move || stop.store(true, Ordering::Relaxed));
    }
    if let Some(dir) = args.records.parent().filter(|d| !d.as_os_str().is_empty()) {
        std::fs::create_dir_all(dir).map_err(|e| nudge::Error::Io { path: dir.to_path_buf(), message: e.to_string() })?;
    }
    // Create the file now, so that a path that cannot be written fails before any trial.
    std::fs::OpenOptions::new()
        .create(true)
        .append(true)
        .open(&args.records)
        .map_err(|e| nudge::Error::Io { path: args.records.clone(), message: format!("cannot open the records: {e}") })?;
    let bar = super::progress::Progress::new(args.quiet, total_here as u64, "trials", true, "{elapsed_precise} [{bar:30}] {pos}/{len} trials  {msg}");
    let solved = std::sync::atomic::AtomicUsize::new(0);
    let finished = std::sync::atomic::AtomicUsize::new(0);
    let ran = bench_run::run(&plan, &stop, &|r: &TrialRecord| {
        // One line, flushed at once: Ctrl-C (or a crash) keeps every finished trial.
        nudge::bench::io::append_jsonl(&args.records, r).map_err(|e| e.to_string())?;
        if r.solved {
            solved.fetch_add(1, Ordering::Relaxed);
        }
        let n = finished.fetch_add(1, Ordering::Relaxed) + 1;
        bar.event(n as u64, || format!("last: {} {} trial {} {}", r.scene, r.configuration, r.trial, if r.solved { "solved" } else { "unsolved" }));
        Ok(())
    })
    .map_err(usage)?;
    bar.finish();
    if !args.quiet {
        eprintln!("{} trials run ({} solved), appended to {}", ran, solved.into_inner(), args.records.display());
    }
    Ok(if stop.load(Ordering::Relaxed) { Outcome::failure(args.quiet, "interrupted (Ctrl-C); the finished trials are recorded (--resume continues)".into()) } else { Outcome::Success })
}

fn io_error(path: &std::path::Path, e: impl std::fmt::Display) -> nudge::Error {
    nudge::Error::Io { path: path.to_path_buf(), message: e.to_string() }
}

fn merge(args: MergeArgs) -> Result<Outcome, nudge::Error> {
    use nudge::bench::io;
    let records = io::merge(&args.inputs).map_err(|e| usage(e.to_string()))?;
    io::write_records(&args.out, &records).map_err(|e| io_error(&args.out, e))?;
    eprintln!("wrote {} ({} records from {} files)", args.out.display(), records.len(), args.inputs.len());
    Ok(Outcome::Success)
}

fn transfer(args: TransferArgs) -> Result<Outcome, nudge::Error> {
    use nudge::bench::transfer;
    let mut records = Vec::new();
    for path in &args.inputs {
        records.extend(transfer::read(path)?);
    }
    if records.is_empty() {
        return Err(usage(format!("{}: no records", args.inputs[0].display())));
    }
    let table = transfer::markdown(&records);
    if let Some(out) = &args.out {
        let inputs: Vec<(&Path, &'static str)> = args.inputs.iter().map(|p| (p.as_path(), "records")).collect();
        nudge::files::check_output(out, &inputs)?;
        std::fs::write(out, &table).map_err(|e| io_error(out, e))?;
    }
    out!("{table}");
    Ok(Outcome::Success)
}

fn report(args: ReportArgs) -> Result<Outcome, nudge::Error> {
    use nudge::bench::{io, report};
    let records = io::merge(&args.inputs).map_err(|e| usage(e.to_string()))?;
    if records.is_empty() {
        return Err(usage(format!("{}: no records", args.inputs[0].display())));
    }
    let meta = report::ompl_log::OmplLogMeta { seed: records[0].seed, ..Default::default() };
    let written = report::write_report(&records, &args.budgets, &args.out_dir, &meta).map_err(|(path, e)| io_error(&path, e))?;
    out!("{}", written.summary);
    eprintln!("wrote {} (summary.md, plots, ompl/, records.csv)", args.out_dir.display());
    Ok(Outcome::Success)
}

/// The flags a record carries: the physics that differ ([`nudge::physics::describe_physics`])
/// and then each `--param`, in the order given.
fn describe_flags(engine: nudge::physics::EngineKind, overrides: &nudge::physics::PhysicsOverrides, settings: &nudge::physics::PropagationSettings, params: &[String]) -> String {
    let mut flags = nudge::physics::describe_physics(overrides, settings);
    if !engine.is_default() {
        flags = if flags.is_empty() { format!("--engine {engine}") } else { format!("--engine {engine} {flags}") };
    }
    for p in params {
        let p: String = p.split_whitespace().collect();
        flags = if flags.is_empty() { format!("--param {p}") } else { format!("{flags} --param {p}") };
    }
    flags
}
