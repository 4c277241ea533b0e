//! Running benchmark trials: scenes x configurations x trials, in parallel over the cores,
//! each trial seeded from (base seed, scene, configuration, trial index) so that records do
//! not depend on the thread count; finished trials are appended as JSON lines at once.

use super::record::{Configuration, TrialRecord};
use crate::physics::{open_engine, EngineKind, PhysicsOverrides, PropagationSettings};
use crate::planner::{self, Algorithm, PlannerParams, Silent};
use crate::scene::LoadedScene;
use rayon::prelude::*;
use sha2::{Digest, Sha256};
use std::collections::HashSet;
use std::sync::atomic::{AtomicBool, AtomicUsize, Ordering};
use std::sync::Mutex;

/// Makes the generator and policy of a configuration for one trial (the CLI knows where
/// learned models live).
pub type GuidanceFactory<'f> = dyn Fn(&LoadedScene, &str, crate::guidance::onnx::Selection) -> Result<(Box<dyn crate::guidance::Generator + Send>, Box<dyn crate::guidance::Policy + Send>), String> + Sync + 'f;

pub struct BenchPlan<'a> {
    pub scenes: Vec<(String, LoadedScene)>,
    pub configurations: Vec<Configuration>,
    pub trials: u32,
    /// The planner parameters per scene, in the order of `scenes`: the defaults under each
    /// scene's own `nudge_params`, under the budget (which is the same for every scene).
    pub params: Vec<PlannerParams>,
    pub settings: PropagationSettings,
    /// The engine every trial plans in, and the contact overrides the scenes were opened with
    /// (MuJoCo has applied them to the compiled models; rapier refuses any).
    pub engine: EngineKind,
    pub overrides: PhysicsOverrides,
    /// [`crate::physics::describe_physics`] of the scenes' overrides and `settings`, for the records.
    pub physics: String,
    pub base_seed: u64,
    pub threads: usize,
    /// Run only trials whose global index i satisfies i % count == index.
    pub shard: (usize, usize),
    /// (scene, configuration label, trial) already recorded: skipped.
    pub done: HashSet<(String, String, u32)>,
    pub guidance: &'a GuidanceFactory<'a>,
}

/// The seed of one trial: the first 8 bytes of sha256(base, scene, configuration, trial).
pub fn trial_seed(base: u64, scene: &str, configuration: &str, trial: u32) -> u64 {
    let digest = Sha256::digest(format!("nudge-bench/1 {base} {scene} {configuration} {trial}").as_bytes());
    u64::from_le_bytes(digest[..8].try_into().expect("8 bytes"))
}

/// Parses `slice-rrt:learned,hybrid-rrt:simple,rrt`.
pub fn parse_configurations(text: &str) -> Result<Vec<Configuration>, String> {
    let mut out = Vec::new();
    for part in text.split(',').map(str::trim).filter(|p| !p.is_empty()) {
        let (algorithm, guidance) = match part.split_once(':') {
            Some((a, g)) => (a, g),
            None if part == "rrt" => ("rrt", "none"),
            None => return Err(format!("configuration '{part}': expected ALGORITHM:GUIDANCE (e.g. slice-rrt:simple) or rrt")),
        };
        algorithm.parse::<Algorithm>()?;
        if algorithm != "rrt" {
            crate::guidance::parse_name(guidance).map_err(|e| format!("configuration '{part}': {e}"))?;
        }
        let c = Configuration { algorithm: algorithm.into(), guidance: if algorithm == "rrt" { "none".into() } else { guidance.into() } };
        if !out.contains(&c) {
            out.push(c);
        }
    }
    if out.is_empty() {
        return Err("no configuration given".into());
    }
    Ok(out)
}

struct Job {
    scene: usize,
    configuration: usize,
    trial: u32,
}

/// Runs every pending trial on a rayon pool of `plan.threads` workers; `on_record` is called
/// (under a lock) as each finishes. Returns the number of trials run. Stops starting new trials
/// when `stop` is set; running trials end at their next iteration and are recorded as
/// interrupted. Each trial builds its own propagator (its own `MjData`) and draws only from its
/// own seed, so which worker runs it, and when, does not change its record.
///
/// # Errors
/// The first error of a trial or of `on_record`; no new trial starts after it.
pub fn run(plan: &BenchPlan, stop: &AtomicBool, on_record: &(dyn Fn(&TrialRecord) -> Result<(), String> + Sync)) -> Result<usize, String> {
    let mut jobs = Vec::new();
    let mut index = 0usize;
    for (si, (scene, _)) in plan.scenes.iter().enumerate() {
        for (ci, c) in plan.configurations.iter().enumerate() {
            for trial in 0..plan.trials {
                let mine = index % plan.shard.1 == plan.shard.0;
                index += 1;
                if mine && !plan.done.contains(&(scene.clone(), c.label(), trial)) {
                    jobs.push(Job { scene: si, configuration: ci, trial });
                }
            }
        }
    }
    let pool = rayon::ThreadPoolBuilder::new()
        .num_threads(plan.threads.max(1))
        .thread_name(|i| format!("nudge-bench-{i}"))
        .build()
        .map_err(|e| format!("cannot start {} worker threads: {e}", plan.threads))?;
    let ran = AtomicUsize::new(0);
    let failed = AtomicBool::new(false);
    let lock = Mutex::new(());
    // One job at a time per worker (`with_max_len(1)`): trials take seconds to minutes, and
    // workers take the next job as they finish, as a queue would.
    let result = pool.install(|| {
        jobs.par_iter().with_max_len(1).try_for_each(|job| {
            if stop.load(Ordering::Relaxed) || failed.load(Ordering::Relaxed) {
                return Ok(());
            }
            let record = run_trial(plan, job, stop).inspect_err(|_| failed.store(true, Ordering::Relaxed))?;
            let _guard = lock.lock().unwrap_or_else(|e| e.into_inner());
            on_record(&record).inspect_err(|_| failed.store(true, Ordering::Relaxed))?;
            ran.fetch_add(1, Ordering::Relaxed);
            Ok(())
        })
    });
    result.map(|()| ran.into_inner())
}

fn run_trial(plan: &BenchPlan, job: &Job, stop: &AtomicBool) -> Result<TrialRecord, String> {
    let (scene_name, loaded) = &plan.scenes[job.scene];
    let c = &plan.configurations[job.configuration];
    let label = c.label();
    let seed = trial_seed(plan.base_seed, scene_name, &label, job.trial);
    let algorithm: Algorithm = c.algorithm.parse()?;
    let guidance_name = if c.algorithm == "rrt" { "simple" } else { c.guidance.as_str() };
    let params = &plan.params[job.scene];
    let (mut generator, mut policy) = (plan.guidance)(loaded, guidance_name, crate::guidance::onnx::Selection::of(params))?;
    let guidance = planner::Guidance { name: guidance_name.into(), generator: generator.as_mut(), policy: policy.as_mut() };
    let mut sim = open_engine(plan.engine, loaded, &plan.overrides, plan.settings).map_err(|e| e.to_string())?;
    let r = planner::plan(algorithm, &loaded.scene, sim.as_mut(), guidance, params, seed, stop, &mut Silent);
    let s = &r.stats;
    let moves = s.first_solution_object_moves.filter(|_| r.solved);
    Ok(TrialRecord {
        scene: scene_name.clone(),
        configuration: label,
        algorithm: c.algorithm.clone(),
        guidance: c.guidance.clone(),
        trial: job.trial,
        seed,
        max_iterations: params.iterations,
        time_cap_s: params.time_limit_s,
        step_cap: params.step_limit,
        solved: r.solved,
        first_solution_iteration: s.first_solution_iteration,
        first_solution_time_s: s.first_solution_time_s,
        first_solution_mj_steps: s.first_solution_mj_steps,
        first_solution_propagations: s.first_solution_propagations,
        iterations: s.iterations,
        propagations: s.propagations,
        mj_steps: s.mj_steps,
        nodes: s.nodes as u64,
        slices: s.slices as u64,
        plan_actions_before_shortcut: s.plan_actions_before_shortcut as u64,
        plan_actions: s.plan_actions as u64,
        plan_duration_before_shortcut: s.plan_duration_before_shortcut,
        plan_duration: s.plan_duration,
        planning_time_s: s.planning_time_s,
        physics_time_s: s.physics_time_s,
        guidance_time_s: s.guidance_time_s,
        // Over the whole trial: physics_time_s also counts shortcutting's propagations, so
        // dividing it by the search time alone overshot 1 (and was clamped) for solved trials.
        physics_share: if s.planning_time_s > 0.0 { (s.physics_time_s / s.planning_time_s).min(1.0) } else { 0.0 },
        exit_reason: s.stop_reason,
        physics: plan.physics.clone(),
        shortcut_wall_cap_hit: s.shortcut.wall_cap_hit,
        first_solution_transfer_moves: moves.map(|m| m.transfers as u64),
        first_solution_transit_moves: moves.map(|m| m.transits as u64),
        first_solution_random_moves: moves.map(|m| m.random as u64),
    })
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::bench::record::ExitReason;

    #[test]
    fn trial_seeds_differ_by_every_part() {
        let a = trial_seed(1, "slalom", "slice-rrt:simple", 0);
        assert_eq!(a, trial_seed(1, "slalom", "slice-rrt:simple", 0));
        assert_ne!(a, trial_seed(2, "slalom", "slice-rrt:simple", 0));
        assert_ne!(a, trial_seed(1, "abc", "slice-rrt:simple", 0));
        assert_ne!(a, trial_seed(1, "slalom", "hybrid-rrt:simple", 0));
        assert_ne!(a, trial_seed(1, "slalom", "slice-rrt:simple", 1));
    }

    /// rrt on push_one, `trials` trials of `iterations` iterations, on `threads` workers.
    fn with_plan<T>(trials: u32, iterations: u64, threads: usize, f: impl FnOnce(&BenchPlan) -> T) -> T {
        with_step_cap(trials, iterations, 0, threads, f)
    }

    /// As [`with_plan`], with a step cap (0 = none).
    fn with_step_cap<T>(trials: u32, iterations: u64, step_limit: u64, threads: usize, f: impl FnOnce(&BenchPlan) -> T) -> T {
        let loaded = crate::scene::load(&std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("scenes/push_one.xml")).unwrap();
        let factory = |l: &LoadedScene, g: &str, selection| crate::guidance::build(g, &l.scene, None, std::path::Path::new("models"), selection);
        let plan = BenchPlan {
            scenes: vec![("push_one".into(), loaded)],
            configurations: parse_configurations("rrt").unwrap(),
            trials,
            params: vec![PlannerParams { iterations, time_limit_s: 0.0, step_limit, ..PlannerParams::default() }],
            settings: PropagationSettings::default(),
            engine: EngineKind::Mujoco,
            overrides: PhysicsOverrides::default(),
            physics: String::new(),
            base_seed: 1,
            threads,
            shard: (0, 1),
            done: HashSet::new(),
            guidance: &factory,
        };
        f(&plan)
    }

    #[test]
    fn a_failing_record_stops_new_trials_and_is_returned() {
        let calls = AtomicUsize::new(0);
        let r = with_plan(6, 1, 2, |plan| {
            run(plan, &AtomicBool::new(false), &|_| {
                calls.fetch_add(1, Ordering::SeqCst);
                Err("disk full".into())
            })
        });
        assert_eq!(r, Err("disk full".to_string()));
        // At most the trials already running on the two workers finish.
        assert!((1..=2).contains(&calls.load(Ordering::SeqCst)), "{calls:?}");
    }

    #[test]
    fn a_set_stop_flag_starts_no_trial_and_every_trial_runs_otherwise() {
        let seen = Mutex::new(Vec::new());
        let on_record = |r: &TrialRecord| {
            seen.lock().unwrap().push(r.trial);
            Ok(())
        };
        assert_eq!(with_plan(3, 1, 2, |plan| run(plan, &AtomicBool::new(true), &on_record)), Ok(0));
        assert!(seen.lock().unwrap().is_empty());
        assert_eq!(with_plan(3, 1, 2, |plan| run(plan, &AtomicBool::new(false), &on_record)), Ok(3));
        let mut trials = seen.into_inner().unwrap();
        trials.sort_unstable();
        assert_eq!(trials, [0, 1, 2]);
    }

    #[test]
    fn the_step_cap_stops_every_trial_at_the_same_point_on_any_thread_count() {
        const CAP: u64 = 3000;
        let records = |threads| {
            let seen = Mutex::new(Vec::new());
            let on_record = |r: &TrialRecord| {
                seen.lock().unwrap().push(r.clone());
                Ok(())
            };
            assert_eq!(with_step_cap(3, 1_000_000, CAP, threads, |plan| run(plan, &AtomicBool::new(false), &on_record)), Ok(3));
            let mut rs = seen.into_inner().unwrap();
            rs.sort_by_key(|r| r.trial);
            // Wall-clock fields aside, a record is a function of the seed and the caps.
            for r in &mut rs {
                (r.first_solution_time_s, r.planning_time_s, r.physics_time_s, r.guidance_time_s, r.physics_share) = (None, 0.0, 0.0, 0.0, 0.0);
            }
            rs
        };
        let one = records(1);
        for r in &one {
            assert_eq!((r.exit_reason, r.step_cap, r.solved), (ExitReason::StepLimit, CAP, false), "{r:?}");
            // Checked before each iteration: the cap is passed by at most one iteration's steps.
            assert!(r.mj_steps >= CAP && r.iterations < 1_000_000, "{r:?}");
        }
        assert_eq!(one, records(2));
    }

    #[test]
    fn configurations_parse() {
        let c = parse_configurations("slice-rrt:learned, hybrid-rrt:simple,rrt,rrt").unwrap();
        assert_eq!(c.iter().map(|c| c.label()).collect::<Vec<_>>(), ["slice-rrt:learned", "hybrid-rrt:simple", "rrt"]);
        assert!(parse_configurations("slice-rrt").is_err());
        assert!(parse_configurations("astar:simple").is_err());
        assert!(parse_configurations("slice-rrt:magic").is_err());
    }
}
