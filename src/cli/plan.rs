use super::{EngineArg, Outcome, PhysicsArgs};
use clap::Args;
use nudge::physics::{open_engine, Engine, Propagator};
use nudge::plan::{self, Plan, PlanAction};
use nudge::planner::{self, Algorithm, Guidance, PlannerParams, Progress};
use std::path::PathBuf;
use std::sync::atomic::{AtomicBool, Ordering};
use std::sync::Arc;

#[derive(Args, Debug)]
pub struct PlanArgs {
    /// The MJCF scene file.
    pub scene: PathBuf,
    /// slice-rrt (the paper's Algorithm 1), hybrid-rrt (King et al.) or rrt (naive).
    #[arg(long, default_value = "slice-rrt")]
    pub algorithm: Algorithm,
    /// simple (hand-made generator and policy), learned (ONNX models), or a GENERATOR/POLICY
    /// mix such as learned/simple; default: learned when models/ holds a model trained for the
    /// scene's robot, else simple (rrt: simple, which only its shortcutting asks). The plan
    /// records the guidance queried, `none` if nothing was.
    #[arg(long)]
    pub guidance: Option<String>,
    /// A model folder for learned guidance (default: the one under models/ for this robot).
    #[arg(long)]
    pub models: Option<PathBuf>,
    /// n_max: iterations of the outer loop (default 10000).
    #[arg(long)]
    pub iterations: Option<u64>,
    /// Wall-clock limit in seconds, 0 for none (default 180).
    #[arg(long)]
    pub time_limit: Option<f64>,
    /// Budget of MuJoCo steps for the search, 0 for none (default 0); unlike the time
    /// limit it stops a run at the same point on any machine.
    #[arg(long)]
    pub step_limit: Option<u64>,
    /// The random seed; the same scene, flags, seed and thread count give the same plan.
    #[arg(long, default_value_t = 1)]
    pub seed: u64,
    /// Threads for the search (default: all cores). The plan depends on the count, not on the
    /// machine or its load: give it to get the same plan on a machine with other cores.
    #[arg(long)]
    pub threads: Option<usize>,
    #[command(flatten)]
    pub parameters: ParamArgs,
    /// Where to write the plan (written also when no solution is found).
    #[arg(long, default_value = "plan.json")]
    pub out: PathBuf,
    /// No progress bar or messages (for scripts).
    #[arg(long, short)]
    pub quiet: bool,
    #[command(flatten)]
    pub engine: EngineArg,
    #[command(flatten)]
    pub physics: PhysicsArgs,
}

/// Planner parameters from a file and from the command line (`plan`, `shortcut`).
#[derive(Args, Debug)]
pub struct ParamArgs {
    /// A TOML file of planner parameters (docs/planning.md, "Planner parameters").
    #[arg(long)]
    pub config: Option<PathBuf>,
    /// One planner parameter, KEY=VALUE (repeatable; overrides --config), for example
    /// `shortcutters=carry,steer`.
    #[arg(long = "param", value_name = "KEY=VALUE")]
    pub params: Vec<String>,
}

/// The budget flags, which win over --config and --param.
#[derive(Debug, Default, Clone, Copy)]
pub struct Budget {
    pub iterations: Option<u64>,
    pub time_limit_s: Option<f64>,
    pub step_limit: Option<u64>,
}

/// Reads --config and --param into validated parameters. An error names the key and where it
/// was given: `--iterations`, `--param KEY`, or the config file and its key.
///
/// The layers, each overriding the one before: the defaults, the scene's own `nudge_params`
/// (`scene_defaults`: the scene file and its KEY=VALUE items), the config file, `--param`, and
/// the budget flags.
pub fn planner_params(scene_defaults: Option<(&std::path::Path, &[String])>, config: Option<&PathBuf>, params: &[String], budget: Budget) -> Result<PlannerParams, nudge::Error> {
    let config_table: toml::Table = match config {
        Some(path) => {
            let text = nudge::files::read_text(path, "config", nudge::files::MAX_CONFIG_BYTES)?;
            text.parse().map_err(|e: toml::de::Error| {
                // toml's messages span lines; one line, with the line it is about.
                let line = e.span().map(|s| format!(" (line {})", text.as_bytes()[..s.start.min(text.len())].iter().filter(|&&b| b == b'\n').count() + 1)).unwrap_or_default();
                nudge::Error::Io { path: path.clone(), message: format!("not a valid TOML config: {}{line}", e.message().split_whitespace().collect::<Vec<_>>().join(" ")) }
            })?
        }
        None => toml::Table::new(),
    };
    let mut table = toml::Table::new();
    let mut origin: std::collections::BTreeMap<String, String> = std::collections::BTreeMap::new();
    if let Some((scene, items)) = scene_defaults {
        for p in items {
            let (k, v) = p.split_once('=').ok_or_else(|| nudge::Error::Usage(format!("{}: text 'nudge_params': '{p}': expected KEY=VALUE", scene.display())))?;
            table.insert(k.trim().to_string(), param_value(v));
            origin.insert(k.trim().to_string(), format!("{}: nudge_params `{}`", scene.display(), k.trim()));
        }
    }
    for (k, v) in config_table {
        origin.insert(k.clone(), format!("{}: key `{k}`", config.map(|p| p.display().to_string()).unwrap_or_default()));
        table.insert(k, v);
    }
    for p in params {
        let (k, v) = p.split_once('=').ok_or_else(|| nudge::Error::Usage(format!("--param '{p}': expected KEY=VALUE")))?;
        table.insert(k.trim().to_string(), param_value(v));
        origin.insert(k.trim().to_string(), format!("--param {}", k.trim()));
    }
    // TOML integers are i64; a larger count is no different from i64::MAX in practice.
    let integer = |n: u64| toml::Value::Integer(n.min(i64::MAX as u64) as i64);
    for (key, flag, value) in [
        ("iterations", "--iterations", budget.iterations.map(integer)),
        ("time_limit_s", "--time-limit", budget.time_limit_s.map(toml::Value::Float)),
        ("step_limit", "--step-limit", budget.step_limit.map(integer)),
    ] {
        if let Some(v) = value {
            table.insert(key.into(), v);
            origin.insert(key.into(), flag.into());
        }
    }
    let named = |key: &str| origin.get(key).cloned().unwrap_or_else(|| format!("`{key}`"));
    let params: PlannerParams = match table.clone().try_into() {
        Ok(p) => p,
        Err(e) => {
            let e: toml::de::Error = e;
            // Find the key at fault: the first that alone does not fit.
            let culprit = table.iter().find(|(k, v)| {
                let mut one = toml::Table::new();
                one.insert((*k).clone(), (*v).clone());
                one.try_into::<PlannerParams>().is_err()
            });
            return Err(nudge::Error::Usage(match culprit {
                Some((k, _)) if origin.contains_key(k) => format!("{}: {}", named(k), e.message().split_whitespace().collect::<Vec<_>>().join(" ")),
                _ => format!("{}: {}", config.map(|p| p.display().to_string()).unwrap_or_else(|| "the planner parameters".into()), e.message().split_whitespace().collect::<Vec<_>>().join(" ")),
            }));
        }
    };
    params.validate().map_err(|m| {
        // Validation messages start with or mention the key; name where it was given.
        let key = origin.keys().filter(|k| m.contains(k.as_str())).max_by_key(|k| k.len()).cloned();
        nudge::Error::Usage(match key {
            Some(k) => format!("{}: {m}", named(&k)),
            None => format!("{}: {m}", config.map(|p| p.display().to_string()).unwrap_or_else(|| "the planner parameters".into())),
        })
    })?;
    Ok(params)
}

/// A `--param` value: a number or boolean as TOML reads it; anything else is a string
/// (`shortcutters=steer,naive`).
fn param_value(v: &str) -> toml::Value {
    format!("v = {}", v.trim()).parse::<toml::Table>().ok().and_then(|mut t| t.remove("v")).unwrap_or_else(|| toml::Value::String(v.trim().to_string()))
}

struct Bar {
    bar: super::progress::Progress,
    total: u64,
}

impl Progress for Bar {
    fn iteration(&mut self, iteration: u64, nodes: usize, slices: usize, best: f64) {
        self.bar.update(iteration.min(self.total), || format!("nodes {nodes}  slices {slices}  goal distance {best:.3} m"));
    }
    fn message(&mut self, text: &str) {
        self.bar.println(text);
    }
}

/// The most search threads `--threads` takes: each holds a MuJoCo model's data and its own
/// guidance networks.
const MAX_THREADS: usize = 256;

pub fn run(args: PlanArgs) -> Result<Outcome, nudge::Error> {
    let engine = args.engine.kind()?;
    let overrides = args.physics.overrides()?;
    let settings = args.physics.settings()?;
    let budget = Budget { iterations: args.iterations, time_limit_s: args.time_limit, step_limit: args.step_limit };
    let mut inputs: Vec<(&std::path::Path, &'static str)> = vec![(&args.scene, "scene")];
    if let Some(c) = &args.parameters.config {
        inputs.push((c, "config"));
    }
    nudge::files::check_output(&args.out, &inputs)?;
    nudge::files::check_extension(&args.out, "plan", "JSON", &["json"])?;
    let loaded = nudge::open_scene(&args.scene, &overrides)?;
    let scene = loaded.scene.clone();
    let params = planner_params(Some((&args.scene, &scene.planner_defaults)), args.parameters.config.as_ref(), &args.parameters.params, budget)?;
    if scene.targets().next().is_none() {
        return Err(nudge::Error::Usage(format!("{}: no object has a goal (add a site goal_<object>), so there is nothing to plan", args.scene.display())));
    }
    for w in &scene.warnings {
        eprintln!("nudge: warning: {}: {w}", args.scene.display());
    }
    let problems = super::inspect::start_problems(&loaded);
    if let Some(p) = problems.first() {
        return Err(nudge::Error::Usage(format!("{}: invalid start state: {p}", args.scene.display())));
    }
    // The scene's files hashed before the search, so that an unreadable one fails at once.
    let provenance = Plan::for_scene(&args.scene, &args.out, overrides.clone(), scene.timestep, scene.start_qpos.clone())?;
    let root = nudge::guidance::default_models_root();
    let guidance_name = match (&args.guidance, &args.models) {
        (Some(g), _) => g.clone(),
        (None, Some(_)) => "learned".to_string(),
        // rrt's search asks no guidance; only its shortcutting does, with the simple pair
        // unless told otherwise (as `bench run` does), so that a baseline plan owes nothing
        // to the learned models.
        (None, None) if args.algorithm == Algorithm::Rrt => "simple".to_string(),
        (None, None) => nudge::guidance::default_name(&scene, &root).to_string(),
    };
    let threads = match args.threads {
        Some(0) => return Err(nudge::Error::Usage("--threads must be at least 1".into())),
        Some(n) if n > MAX_THREADS => return Err(nudge::Error::Usage(format!("--threads {n}: at most {MAX_THREADS}"))),
        Some(n) => n,
        None => std::thread::available_parallelism().map(|n| n.get()).unwrap_or(1).min(MAX_THREADS),
    };
    // Two or more threads always give each iteration its own stream: the plan records it, so
    // that it reads as the one-thread run that makes the same plan.
    let mut params = params;
    if threads > 1 {
        params.iteration_streams = true;
    }
    let (mut generator, mut policy) = nudge::guidance::build(&guidance_name, &scene, args.models.as_deref(), &root, nudge::guidance::onnx::Selection::of(&params)).map_err(nudge::Error::Usage)?;
    // Each helper thread has guidance of its own (ONNX sessions are not shared between threads).
    let mut helper_guidance = Vec::with_capacity(threads - 1);
    for _ in 1..threads {
        helper_guidance.push(nudge::guidance::build(&guidance_name, &scene, args.models.as_deref(), &root, nudge::guidance::onnx::Selection::of(&params)).map_err(nudge::Error::Usage)?);
    }
    if !args.quiet {
        for note in nudge::guidance::notes(&guidance_name, &scene, args.models.as_deref(), &root) {
            eprintln!("nudge: note: {}: {note}", args.scene.display());
        }
    }
    let guidance = Guidance { name: guidance_name.clone(), generator: generator.as_mut(), policy: policy.as_mut() };
    // The model folder's files, hashed before the search (a plan records them if it used them).
    let models = match nudge::guidance::model_folder(&guidance_name, &scene, args.models.as_deref(), &root) {
        Some(folder) => {
            let files = nudge::guidance::onnx::model_files(&folder).map_err(|e| nudge::Error::Usage(e.to_string()))?;
            Some(plan::ModelsUsed { folder: plan::scene_path_for_plan(&folder, &args.out), files })
        }
        None => None,
    };

    let stop = Arc::new(AtomicBool::new(false));
    {
        let stop = stop.clone();
        // A second Ctrl-C while stopping falls through to the default (abort) only if the
        // handler cannot be installed; the planner checks the flag every iteration.
        let _ = ctrlc::set_handler(move || stop.store(true, Ordering::Relaxed));
    }
    let bar = super::progress::Progress::new(args.quiet, params.iterations, "it", false, "{elapsed_precise} [{bar:30}] {pos}/{len} it  {msg}");
    let mut progress = Bar { bar, total: params.iterations };
    let mut sim = open_engine(engine, &loaded, &overrides, settings)?;
    let mut helper_sims: Vec<Box<dyn Engine>> = (1..threads).map(|_| open_engine(engine, &loaded, &overrides, settings)).collect::<Result<_, _>>()?;
    let helpers = helper_sims
        .iter_mut()
        .zip(helper_guidance.iter_mut())
        .map(|(sim, (generator, policy))| (sim.as_mut() as &mut (dyn Propagator + Send), Guidance { name: guidance_name.clone(), generator: generator.as_mut(), policy: policy.as_mut() }))
        .collect();
    let result = planner::plan_parallel(args.algorithm, &loaded.scene, sim.as_mut(), guidance, helpers, &params, args.seed, &stop, &mut progress);
    progress.bar.finish();

    let names: Vec<String> = scene.objects.iter().map(|o| o.name.clone()).collect();
    let actions: Vec<PlanAction> = result.actions.iter().map(|s| PlanAction::new(s.kind, &s.action, s.settle_steps, &s.end, &names)).collect();
    let mut stats = serde_json::to_value(&result.stats).expect("serialisable");
    stats["params"] = serde_json::to_value(&params).expect("serialisable");
    // What guided the search, as it ran: `none` when nothing was asked (rrt), and the model
    // folder with its files' hashes when a learned network was.
    let guidance_used = nudge::guidance::used_name(&guidance_name, result.stats.generator_queries, result.stats.policy_queries);
    let models = if guidance_used == "none" { None } else { models };
    let plan = Plan {
        algorithm: args.algorithm.name().into(),
        guidance: guidance_used,
        seed: args.seed,
        solved: result.solved,
        stats,
        actions,
        models,
        ..provenance.with_engine(engine)
    };
    plan.write(&args.out)?;
    let s = &result.stats;
    if !args.quiet {
        eprintln!(
            "{} with {} guidance on {} thread{}: {} after {} iterations ({}), {} propagations, {} nodes, {} slices, {:.2} s (physics {:.0}%)",
            plan.algorithm,
            plan.guidance,
            threads,
            if threads == 1 { "" } else { "s" },
            if result.solved { "solved" } else { "not solved" },
            s.iterations,
            super::output::stop_reason_words(s.stop_reason),
            s.propagations,
            s.nodes,
            s.slices,
            s.planning_time_s,
            100.0 * s.physics_time_s / (threads as f64 * s.planning_time_s).max(1e-12),
        );
        if threads > 1 && s.parallel_runs > 0 {
            eprintln!(
                "threads: {} iterations run for the {} added ({} run ahead of time and not needed, {} run again because an earlier one changed their choice: {} a nearer slice, {} a nearer node)",
                s.parallel_runs,
                s.iterations,
                s.parallel_runs.saturating_sub(s.iterations + s.parallel_reruns),
                s.parallel_reruns,
                s.parallel_reruns_nearer_slice,
                s.parallel_reruns - s.parallel_reruns_nearer_slice
            );
        }
        if result.solved {
            let search = s.first_solution_mj_steps.unwrap_or(0);
            let after = s.mj_steps.saturating_sub(search);
            eprintln!(
                "plan: {} actions, {:.1} s of motion (first solution {} actions, {:.1} s; shortcutting{} took {} MuJoCo steps, the search {}){}",
                s.plan_actions,
                s.plan_duration,
                s.plan_actions_before_shortcut,
                s.plan_duration_before_shortcut,
                if s.improve_searches > 0 { " and improvement" } else { "" },
                after,
                search,
                if s.shortcut.wall_cap_hit { "; the shortcut_time_s safety cap ended shortcutting, so this plan depends on the machine" } else { "" },
            );
            if let Some(m) = s.first_solution_object_moves {
                eprintln!(
                    "first solution's object moves: {} by the policy's transfers, {} by transits that pushed on their way, {} by random controls",
                    m.transfers, m.transits, m.random
                );
            }
        }
        eprintln!("wrote {}", args.out.display());
    }
    Ok(if result.solved {
        Outcome::Success
    } else {
        Outcome::failure(args.quiet, unsolved_message(s.stop_reason, &args.out))
    })
}

/// What an unsolved search says: why it stopped, in words, and where the closest approach is.
fn unsolved_message(reason: planner::StopReason, out: &std::path::Path) -> String {
    let why = match reason {
        planner::StopReason::Interrupted => "interrupted (Ctrl-C) before a solution was found".to_string(),
        other => format!("no solution: {}", super::output::stop_reason_words(other)),
    };
    format!("{why}; wrote the closest approach to {}", out.display())
}
