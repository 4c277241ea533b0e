//! Running benchmark trials: scenes x configurations x trials, in parallel over the cores,
//! each trial seeded from (base seed, scene, configuration, trial index) so that records do
//! not depend on the thread count; finished trials are appended as JSON lines at once.

use super::record::{Configuration, ExitReason, TrialRecord};
use crate::physics::{MujocoPropagator, PropagationSettings};
use crate::planner::{self, Algorithm, PlannerParams, Silent, StopReason};
use crate::scene::LoadedScene;
use sha2::{Digest, Sha256};
use std::collections::HashSet;
use std::sync::atomic::{AtomicBool, AtomicUsize, Ordering};
use std::sync::Mutex;

/// Makes the generator and policy of a configuration for one trial (the CLI knows where
/// learned models live).
pub type GuidanceFactory<'f> = dyn Fn(&LoadedScene, &str) -> Result<(Box<dyn crate::guidance::Generator + Send>, Box<dyn crate::guidance::Policy + Send>), String> + Sync + 'f;

pub struct BenchPlan<'a> {
    pub scenes: Vec<(String, LoadedScene)>,
    pub configurations: Vec<Configuration>,
    pub trials: u32,
    pub params: PlannerParams,
    pub settings: PropagationSettings,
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
        if algorithm != "rrt" && guidance != "simple" && guidance != "learned" {
            return Err(format!("configuration '{part}': guidance must be simple or learned"));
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

/// Runs every pending trial; `on_record` is called (under a lock) as each finishes.
/// Returns the number of trials run. Stops starting new trials when `stop` is set; running
/// trials end at their next iteration and are recorded as interrupted.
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
    let next = AtomicUsize::new(0);
    let ran = AtomicUsize::new(0);
    let error: Mutex<Option<String>> = Mutex::new(None);
    let lock = Mutex::new(());
    std::thread::scope(|s| {
        for _ in 0..plan.threads.max(1) {
            s.spawn(|| loop {
                if stop.load(Ordering::Relaxed) || error.lock().expect("lock").is_some() {
                    break;
                }
                let k = next.fetch_add(1, Ordering::Relaxed);
                let Some(job) = jobs.get(k) else { break };
                match run_trial(plan, job, stop) {
                    Ok(record) => {
                        let _guard = lock.lock().expect("lock");
                        if let Err(e) = on_record(&record) {
                            *error.lock().expect("lock") = Some(e);
                            break;
                        }
                        ran.fetch_add(1, Ordering::Relaxed);
                    }
                    Err(e) => {
                        *error.lock().expect("lock") = Some(e);
                        break;
                    }
                }
            });
        }
    });
    match error.into_inner().expect("lock") {
        Some(e) => Err(e),
        None => Ok(ran.into_inner()),
    }
}

fn run_trial(plan: &BenchPlan, job: &Job, stop: &AtomicBool) -> Result<TrialRecord, String> {
    let (scene_name, loaded) = &plan.scenes[job.scene];
    let c = &plan.configurations[job.configuration];
    let label = c.label();
    let seed = trial_seed(plan.base_seed, scene_name, &label, job.trial);
    let algorithm: Algorithm = c.algorithm.parse()?;
    let guidance_name = if c.algorithm == "rrt" { "simple" } else { c.guidance.as_str() };
    let (mut generator, mut policy) = (plan.guidance)(loaded, guidance_name)?;
    let guidance = planner::Guidance { name: guidance_name.into(), generator: generator.as_mut(), policy: policy.as_mut() };
    let mut sim = MujocoPropagator::new(loaded, plan.settings);
    let r = planner::plan(algorithm, &mut sim, guidance, &plan.params, seed, stop, &mut Silent);
    let s = &r.stats;
    let search_time = (s.planning_time_s - s.shortcut_time_s).max(1e-12);
    Ok(TrialRecord {
        scene: scene_name.clone(),
        configuration: label,
        algorithm: c.algorithm.clone(),
        guidance: c.guidance.clone(),
        trial: job.trial,
        seed,
        max_iterations: plan.params.iterations,
        time_cap_s: plan.params.time_limit_s,
        solved: r.solved,
        first_solution_iteration: s.first_solution_iteration,
        first_solution_time_s: s.first_solution_time_s,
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
        physics_share: (s.physics_time_s / search_time).min(1.0),
        exit_reason: match s.stop_reason {
            StopReason::Solved => ExitReason::Solved,
            StopReason::Iterations => ExitReason::Iterations,
            StopReason::TimeLimit => ExitReason::TimeLimit,
            StopReason::Interrupted => ExitReason::Interrupted,
        },
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn trial_seeds_differ_by_every_part() {
        let a = trial_seed(1, "slalom", "slice-rrt:simple", 0);
        assert_eq!(a, trial_seed(1, "slalom", "slice-rrt:simple", 0));
        assert_ne!(a, trial_seed(2, "slalom", "slice-rrt:simple", 0));
        assert_ne!(a, trial_seed(1, "abc", "slice-rrt:simple", 0));
        assert_ne!(a, trial_seed(1, "slalom", "hybrid-rrt:simple", 0));
        assert_ne!(a, trial_seed(1, "slalom", "slice-rrt:simple", 1));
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
