//! `nudge bench` end to end on `scenes/push_one.xml` with tiny budgets (40 iterations, no time
//! cap, simple guidance, so no model is needed): records do not depend on the thread count,
//! `--resume` and `--shard` + `merge` give the same records and summary as one run, a Slurm
//! array task takes its shard from the array variables unless `--shard` is given, Ctrl-C
//! keeps the finished trials and `--resume` re-runs the interrupted ones, the OMPL log parses,
//! the study's scripts (`records_diff.py`, `study_step_cap.py`) read real records,
//! `bench_moves.py` tabulates what moved the objects, and bad input exits 2 with one line
//! naming what is wrong.
//!
//! Records are compared without their wall-clock fields (`*_s` except the `time_cap_s`
//! setting, and `physics_share`), as sets sorted by (scene, configuration, trial). One
//! reference run (2 configurations x 4 trials) is shared by the tests; benchmark processes run
//! one at a time, each with at most 2 threads.

mod common;

use common::{assert_bad_input, repo, Out, TempDir};
use serde_json::Value;
use std::collections::BTreeSet;
use std::path::{Path, PathBuf};
use std::process::{Child, Command, Stdio};
use std::sync::{Mutex, MutexGuard, OnceLock};
use std::time::{Duration, Instant};

const CONFIGS: &str = "slice-rrt:simple,rrt";
const ITERATIONS: &str = "40";
const TRIALS: u32 = 4;

// ---------------------------------------------------------------------------------------------
// helpers

fn scene() -> String {
    repo().join("scenes/push_one.xml").display().to_string()
}

/// One benchmark process at a time (the machine has 2 cores); a failed test does not poison it.
fn one_at_a_time() -> MutexGuard<'static, ()> {
    static LOCK: Mutex<()> = Mutex::new(());
    LOCK.lock().unwrap_or_else(|e| e.into_inner())
}

fn output(o: std::process::Output, args: &[String]) -> Out {
    Out::from_output(o, &args)
}

/// Runs `nudge ARGS` (in the repository, one process at a time).
fn nudge(args: &[String]) -> Out {
    let _guard = one_at_a_time();
    output(Command::new(env!("CARGO_BIN_EXE_nudge")).args(args).current_dir(repo()).output().expect("run nudge"), args)
}

fn strings(args: &[&str]) -> Vec<String> {
    args.iter().map(|s| s.to_string()).collect()
}

/// The arguments of `nudge bench run` on push_one with the tests' budgets; `extra` flags
/// replace those of the same name (clap refuses a flag given twice) or are added.
fn run_args(records: &Path, trials: u32, threads: usize, extra: &[&str]) -> Vec<String> {
    let mut a = strings(&["bench", "run", "--scenes", &scene(), "--configs", CONFIGS, "--iterations", ITERATIONS, "--time-cap", "0", "--seed", "7"]);
    a.extend(strings(&["--trials", &trials.to_string(), "--threads", &threads.to_string(), "--records", &records.display().to_string()]));
    let mut i = 0;
    while i < extra.len() {
        let flag = extra[i];
        let value = extra.get(i + 1).filter(|v| !v.starts_with("--"));
        match (a.iter().position(|x| x == flag), value) {
            (Some(at), Some(v)) => a[at + 1] = v.to_string(),
            (Some(_), None) => {}
            (None, Some(v)) => a.extend(strings(&[flag, v])),
            (None, None) => a.push(flag.into()),
        }
        i += if value.is_some() { 2 } else { 1 };
    }
    a
}

/// `nudge bench run`, which must succeed.
fn bench_run(records: &Path, trials: u32, threads: usize, extra: &[&str]) -> Out {
    let args = run_args(records, trials, threads, extra);
    let out = nudge(&args);
    assert_eq!(out.code, 0, "nudge {args:?}: {out:?}");
    out
}

/// The number of trials `bench run` says it ran.
fn trials_run(out: &Out) -> usize {
    let line = out.stderr.lines().find(|l| l.contains("trials run")).unwrap_or_else(|| panic!("no 'trials run' line: {out:?}"));
    line.split_whitespace().next().and_then(|n| n.parse().ok()).unwrap_or_else(|| panic!("bad line '{line}'"))
}

/// The raw JSON lines of a records file.
fn lines(path: &Path) -> Vec<Value> {
    let text = std::fs::read_to_string(path).unwrap_or_else(|e| panic!("{}: {e}", path.display()));
    text.lines().filter(|l| !l.trim().is_empty()).map(|l| serde_json::from_str(l).unwrap_or_else(|e| panic!("{}: {e}: {l}", path.display()))).collect()
}

/// Wall-clock measurements (and what is derived from them); `time_cap_s` is a setting.
fn is_timing(field: &str) -> bool {
    (field.ends_with("_s") && field != "time_cap_s") || field == "physics_share"
}

fn key(r: &Value) -> (String, String, u64) {
    (r["scene"].as_str().unwrap().into(), r["configuration"].as_str().unwrap().into(), r["trial"].as_u64().unwrap())
}

/// Records without timing, sorted by (scene, configuration, trial); a key may occur once.
fn without_timing(records: &[Value]) -> Vec<Value> {
    let mut out: Vec<Value> = records
        .iter()
        .map(|r| {
            let mut r = r.clone();
            r.as_object_mut().expect("a record is an object").retain(|k, _| !is_timing(k));
            r
        })
        .collect();
    out.sort_by_key(key);
    for w in out.windows(2) {
        assert_ne!(key(&w[0]), key(&w[1]), "a trial recorded twice");
    }
    out
}

fn records(path: &Path) -> Vec<Value> {
    without_timing(&lines(path))
}

/// `nudge bench report FILES --out-dir DIR`: its stdout (the Markdown summary).
fn report(inputs: &[&Path], out_dir: &Path) -> String {
    let mut args = strings(&["bench", "report"]);
    args.extend(inputs.iter().map(|p| p.display().to_string()));
    args.extend(strings(&["--out-dir", &out_dir.display().to_string(), "--budgets", "10,20"]));
    let out = nudge(&args);
    assert_eq!(out.code, 0, "nudge {args:?}: {out:?}");
    assert_eq!(std::fs::read_to_string(out_dir.join("summary.md")).unwrap(), out.stdout, "stdout is summary.md");
    out.stdout
}

/// The summary without what depends on timing: the table columns of times and physics share,
/// and the lines of median-time ratios.
fn summary_without_timing(summary: &str) -> Vec<String> {
    let mut timing_columns: Vec<usize> = Vec::new();
    let mut out = Vec::new();
    for line in summary.lines() {
        if line.starts_with("- ") {
            continue;
        }
        if let Some(inner) = line.strip_prefix('|') {
            let cells: Vec<&str> = inner.trim_end_matches('|').split('|').map(str::trim).collect();
            if cells[0] == "configuration" {
                timing_columns = cells.iter().enumerate().filter(|(_, c)| c.contains("time to solution") || c.contains("physics share")).map(|(i, _)| i).collect();
                assert_eq!(timing_columns.len(), 2, "the summary's header changed: {line}");
            }
            let kept: Vec<&str> = cells.iter().enumerate().filter(|(i, _)| !timing_columns.contains(i)).map(|(_, c)| *c).collect();
            out.push(kept.join(" | "));
        } else {
            out.push(line.to_string());
        }
    }
    out
}

/// The reference: one run of every trial with 2 threads, its records file, records and summary.
struct Reference {
    _dir: TempDir,
    file: PathBuf,
    raw: Vec<Value>,
    records: Vec<Value>,
    summary: String,
}

fn reference() -> &'static Reference {
    static REFERENCE: OnceLock<Reference> = OnceLock::new();
    REFERENCE.get_or_init(|| {
        let dir = TempDir::new("reference");
        let file = dir.join("all.jsonl");
        let out = bench_run(&file, TRIALS, 2, &[]);
        assert_eq!(trials_run(&out), 2 * TRIALS as usize, "{out:?}");
        let raw = lines(&file);
        let records = without_timing(&raw);
        assert_eq!(records.len(), 2 * TRIALS as usize);
        // The comparisons mean something only when the trials differ.
        let solved = records.iter().filter(|r| r["solved"] == true).count();
        assert!(solved > 0 && solved < records.len(), "want solved and unsolved trials, got {solved} of {} solved", records.len());
        // A solved trial says what moved the objects on its first solution's way; an unsolved one has no first solution.
        for r in &records {
            let moves: Vec<&Value> = ["transfer", "transit", "random"].iter().map(|k| &r[format!("first_solution_{k}_moves")]).collect();
            if r["solved"] == true {
                let total: u64 = moves.iter().map(|m| m.as_u64().unwrap_or_else(|| panic!("{r}"))).sum();
                assert!(total > 0 && total <= r["plan_actions_before_shortcut"].as_u64().unwrap(), "{r}");
            } else {
                assert!(moves.iter().all(|m| m.is_null()), "{r}");
            }
        }
        let summary = report(&[&file], &dir.join("report"));
        Reference { _dir: dir, file, raw, records, summary }
    })
}

// ---------------------------------------------------------------------------------------------
// records do not depend on how the trials are run

#[test]
fn records_do_not_depend_on_the_thread_count() {
    let r = reference();
    let t = TempDir::new("threads");
    let one = t.join("one.jsonl");
    let out = bench_run(&one, TRIALS, 1, &[]);
    assert_eq!(trials_run(&out), r.records.len());
    assert_eq!(records(&one), r.records, "--threads 1 against --threads 2");
    // Every trial has its own seed, so the comparison covers different searches.
    let seeds: BTreeSet<u64> = r.records.iter().map(|x| x["seed"].as_u64().unwrap()).collect();
    assert_eq!(seeds.len(), r.records.len());
}

#[test]
fn resume_adds_the_missing_trials_and_gives_the_same_records_and_summary() {
    let r = reference();
    let t = TempDir::new("resume");
    let file = t.join("r.jsonl");
    assert_eq!(trials_run(&bench_run(&file, 2, 2, &[])), 4);
    let first = lines(&file);
    assert_eq!(first.len(), 4);
    let out = bench_run(&file, TRIALS, 2, &["--resume"]);
    assert_eq!(trials_run(&out), 4, "resume runs only the 4 missing trials: {out:?}");
    // Standard error is a pipe here, not a terminal: a log gets a line per finished trial.
    let progress: Vec<&str> = out.stderr.lines().filter(|l| l.starts_with("[0:") && l.contains("/4 trials")).collect();
    assert_eq!(progress.len(), 4, "a progress line per trial: {out:?}");
    assert!(progress[3].contains(" 4/4 trials  last: push_one "), "{out:?}");
    let all = lines(&file);
    assert_eq!(all.len(), 8, "no finished trial is run again");
    assert_eq!(all[..4], first[..], "resume appends; the first run's lines stay as they were");
    let new_keys: BTreeSet<_> = all[4..].iter().map(key).collect();
    let want: BTreeSet<_> = r.records.iter().map(key).filter(|k| k.2 >= 2).collect();
    assert_eq!(new_keys, want, "resume ran trials 2 and 3 of each configuration");
    assert_eq!(records(&file), r.records);
    assert_eq!(summary_without_timing(&report(&[&file], &t.join("report"))), summary_without_timing(&r.summary));
    // Resuming a complete file runs nothing.
    assert_eq!(trials_run(&bench_run(&file, TRIALS, 2, &["--resume"])), 0);
    assert_eq!(lines(&file).len(), 8);
}

#[test]
fn two_shards_merged_give_the_same_records_and_summary() {
    let r = reference();
    let t = TempDir::new("shards");
    let (a, b, merged) = (t.join("a.jsonl"), t.join("b.jsonl"), t.join("merged.jsonl"));
    bench_run(&a, TRIALS, 1, &["--shard", "1/2"]);
    bench_run(&b, TRIALS, 2, &["--shard", "2/2"]);
    let (ka, kb): (BTreeSet<_>, BTreeSet<_>) = (lines(&a).iter().map(key).collect(), lines(&b).iter().map(key).collect());
    assert_eq!((ka.len(), kb.len()), (4, 4), "each shard runs half of the trials");
    assert!(ka.is_disjoint(&kb), "the shards share trials: {ka:?} {kb:?}");
    let args = strings(&["bench", "merge", &a.display().to_string(), &b.display().to_string(), "--out", &merged.display().to_string()]);
    let out = nudge(&args);
    assert_eq!(out.code, 0, "{out:?}");
    assert_eq!(records(&merged), r.records);
    assert_eq!(summary_without_timing(&report(&[&merged], &t.join("merged-report"))), summary_without_timing(&r.summary));
    // The report merges its inputs itself.
    assert_eq!(summary_without_timing(&report(&[&a, &b], &t.join("report"))), summary_without_timing(&r.summary));
}

/// `nudge ARGS` with these Slurm array variables (and no others), one process at a time.
fn nudge_in_array(args: &[String], vars: &[(&str, &str)]) -> Out {
    let _guard = one_at_a_time();
    let mut c = Command::new(env!("CARGO_BIN_EXE_nudge"));
    for name in nudge::shard::SLURM_VARIABLES {
        c.env_remove(name);
    }
    output(c.args(args).envs(vars.iter().copied()).current_dir(repo()).output().expect("run nudge"), args)
}

#[test]
fn a_slurm_array_task_takes_its_shard_from_the_environment_and_the_flag_wins() {
    let r = reference();
    let t = TempDir::new("slurm-env");
    // Task 2 of --array=1-2 (an array starting at 1).
    let task2 = [("SLURM_ARRAY_TASK_ID", "2"), ("SLURM_ARRAY_TASK_COUNT", "2"), ("SLURM_ARRAY_TASK_MIN", "1"), ("SLURM_ARRAY_TASK_MAX", "2"), ("SLURM_ARRAY_TASK_STEP", "1")];
    // Trial i of the study's order (configuration-major) is in shard 2/2 when i is odd: here, the odd trials.
    let shard = |k: u64| -> Vec<Value> { r.records.iter().filter(|x| x["trial"].as_u64().unwrap() % 2 == k).cloned().collect() };
    let (env_file, flag_file) = (t.join("env.jsonl"), t.join("flag.jsonl"));
    let out = nudge_in_array(&run_args(&env_file, TRIALS, 2, &[]), &task2);
    assert_eq!(out.code, 0, "{out:?}");
    assert!(out.stderr.contains("nudge: shard 2/2 from SLURM_ARRAY_TASK_ID=2 (array 1-2): 4 trials to run"), "{out:?}");
    assert_eq!(records(&env_file), shard(1));
    let out = nudge_in_array(&run_args(&flag_file, TRIALS, 2, &["--shard", "1/2"]), &task2);
    assert_eq!(out.code, 0, "{out:?}");
    assert!(out.stderr.contains("nudge: shard 1/2 from --shard: 4 trials to run"), "the flag wins: {out:?}");
    assert_eq!(records(&flag_file), shard(0));
    // A half-set or malformed environment: exit 2, one line naming the variable, no records.
    let bad = t.join("bad.jsonl");
    for (vars, needle) in [
        (&task2[..1], "SLURM_ARRAY_TASK_COUNT is not set but SLURM_ARRAY_TASK_ID is"),
        (&task2[1..], "SLURM_ARRAY_TASK_ID is not set but SLURM_ARRAY_TASK_COUNT is"),
        (&[("SLURM_ARRAY_TASK_ID", "2"), ("SLURM_ARRAY_TASK_COUNT", "two"), ("SLURM_ARRAY_TASK_MIN", "1")][..], "SLURM_ARRAY_TASK_COUNT='two'"),
    ] {
        let out = nudge_in_array(&run_args(&bad, TRIALS, 1, &[]), vars);
        assert_bad_input(&out, &[needle], needle);
        assert!(!bad.exists(), "{needle}: no records for bad input");
    }
}

#[test]
fn ctrl_c_keeps_the_finished_trials_and_resume_reruns_the_interrupted_ones() {
    let r = reference();
    let t = TempDir::new("interrupt");
    let file = t.join("i.jsonl");
    // rrt only: its unsolved trials search for the whole budget, so the signal most likely
    // lands in a search (an interrupted trial), not in shortcutting.
    let mut args = run_args(&file, TRIALS, 1, &[]);
    let at = args.iter().position(|a| a == CONFIGS).unwrap();
    args[at] = "rrt".into();
    let out = {
        let _guard = one_at_a_time();
        let mut child: Child = Command::new(env!("CARGO_BIN_EXE_nudge")).args(&args).current_dir(repo()).stdout(Stdio::piped()).stderr(Stdio::piped()).spawn().expect("run nudge");
        let started = Instant::now();
        while std::fs::read_to_string(&file).map(|s| s.lines().count()).unwrap_or(0) == 0 && started.elapsed() < Duration::from_secs(60) {
            std::thread::sleep(Duration::from_millis(10));
        }
        let kill = Command::new("kill").args(["-INT", &child.id().to_string()]).status().expect("run kill");
        assert!(kill.success());
        let waited = Instant::now();
        while child.try_wait().expect("wait").is_none() {
            assert!(waited.elapsed() < Duration::from_secs(30), "nudge did not stop after SIGINT");
            std::thread::sleep(Duration::from_millis(10));
        }
        output(child.wait_with_output().expect("wait"), &args)
    };
    let kept = lines(&file);
    let finished: Vec<&Value> = kept.iter().filter(|x| x["exit_reason"] != "interrupted").collect();
    let interrupted = kept.len() - finished.len();
    if finished.len() < TRIALS as usize {
        assert_eq!(out.code, 1, "an interrupted run exits 1: {out:?}");
        assert!(out.stderr.contains("interrupted (Ctrl-C); the finished trials are recorded"), "{out:?}");
    }
    assert!(!finished.is_empty(), "the first trial finished before the signal");
    let want: Vec<Value> = r.records.iter().filter(|x| x["configuration"] == "rrt").cloned().collect();
    let finished_keys: BTreeSet<_> = finished.iter().map(|x| key(x)).collect();
    // Finished trials are recorded as one run records them.
    let finished_records = without_timing(&finished.iter().map(|x| (*x).clone()).collect::<Vec<_>>());
    let want_finished: Vec<Value> = want.iter().filter(|x| finished_keys.contains(&key(x))).cloned().collect();
    assert_eq!(finished_records, want_finished);

    eprintln!("SIGINT after the first trial: {} finished, {interrupted} interrupted", finished.len());
    let out = bench_run(&file, TRIALS, 1, &["--configs", "rrt", "--resume"]);
    assert_eq!(trials_run(&out), TRIALS as usize - finished.len(), "resume re-runs the {interrupted} interrupted and the unstarted trials, not the finished ones: {out:?}");
    let merged = t.join("merged.jsonl");
    let m = nudge(&strings(&["bench", "merge", &file.display().to_string(), "--out", &merged.display().to_string()]));
    assert_eq!(m.code, 0, "{m:?}");
    assert_eq!(records(&merged), want, "after resuming, the records are those of one uninterrupted run ({interrupted} were interrupted)");
}

// ---------------------------------------------------------------------------------------------
// what the report writes

#[test]
fn the_ompl_log_parses_and_holds_every_trial() {
    let r = reference();
    let t = TempDir::new("ompl");
    report(&[&r.file], &t.join("report"));
    let log = t.join("report/ompl/push_one.log");
    let text = std::fs::read_to_string(&log).unwrap_or_else(|e| panic!("{}: {e}", log.display()));
    let planners = nudge::bench::report::ompl_log::parse_ompl_log(&text).unwrap_or_else(|e| panic!("{}: {e}\n{text}", log.display()));
    let names: Vec<&str> = planners.iter().map(|(n, _)| n.as_str()).collect();
    assert_eq!(names, ["slice-rrt:simple", "rrt"]);
    for (name, runs) in &planners {
        let mut want: Vec<&Value> = r.raw.iter().filter(|x| x["configuration"] == name.as_str()).collect();
        want.sort_by_key(|x| x["trial"].as_u64());
        assert_eq!(runs.len(), want.len(), "{name}: one run per trial");
        for (run, w) in runs.iter().zip(want) {
            let solved = w["solved"] == true;
            assert_eq!(run["trial"], w["trial"].to_string(), "{name}");
            assert_eq!(run["solved"], if solved { "1" } else { "0" }, "{name}");
            for (property, field) in [("iterations", "iterations"), ("propagations", "propagations"), ("mj_steps", "mj_steps"), ("graph states", "nodes"), ("slices", "slices")] {
                assert_eq!(run[property], w[field].to_string(), "{name} trial {}: {property}", w["trial"]);
            }
            assert_eq!(run["solution length"], if solved { w["plan_actions"].to_string() } else { String::new() }, "{name}");
            let time: f64 = run["time"].parse().unwrap();
            assert_eq!(time, w["first_solution_time_s"].as_f64().unwrap_or_else(|| w["planning_time_s"].as_f64().unwrap()));
        }
    }
    // The format itself, checked here line by line rather than only through the crate's reader.
    let ls: Vec<&str> = text.lines().collect();
    assert!(ls[0].starts_with("nudge version "), "{}", ls[0]);
    assert_eq!(ls[1], "Experiment push_one");
    assert!(ls[2].starts_with("Running on ") && ls[2].split_whitespace().count() == 3, "{}", ls[2]);
    assert!(ls[3].starts_with("Starting at "));
    assert_eq!(ls[4], "<<<|");
    let end = ls.iter().position(|l| *l == "|>>>").expect("the setup block ends");
    let header = &ls[end + 1..end + 9];
    assert!(header[0].ends_with(" is the random seed") && header[0].split_whitespace().next().unwrap().parse::<u64>().is_ok(), "{}", header[0]);
    assert_eq!(header[1..4], ["inf seconds per run", "0 MB per run", "4 runs per planner"]);
    assert!(header[4].ends_with(" seconds spent to collect the data"));
    assert_eq!(header[5..], ["1 enum type", "status|solved|iteration budget|time limit|interrupted|step limit", "2 planners"]);
    let mut i = end + 9;
    for name in ["slice-rrt:simple", "rrt"] {
        assert_eq!(ls[i], name);
        let n: usize = ls[i + 1].strip_suffix(" common properties").expect("common properties").parse().unwrap();
        assert!(ls[i + 2..i + 2 + n].iter().all(|l| l.contains(" = ")));
        i += 2 + n;
        let n: usize = ls[i].strip_suffix(" properties for each run").expect("run properties").parse().unwrap();
        for l in &ls[i + 1..i + 1 + n] {
            let ty = l.rsplit(' ').next().unwrap();
            assert!(["BOOLEAN", "INTEGER", "REAL", "ENUM"].contains(&ty), "property line '{l}'");
        }
        i += 1 + n;
        assert_eq!(ls[i], "4 runs");
        for l in &ls[i + 1..i + 5] {
            assert!(l.ends_with("; ") && l.matches("; ").count() == n, "run line '{l}' should hold {n} values each followed by '; '");
        }
        assert_eq!(ls[i + 5], ".");
        i += 6;
    }
    assert_eq!(i, ls.len(), "nothing after the last planner");
}

#[test]
fn the_reports_csv_reads_back_to_the_same_records_bit_for_bit() {
    let r = reference();
    let t = TempDir::new("csv");
    report(&[&r.file], &t.join("report"));
    let back = t.join("back.jsonl");
    let out = nudge(&strings(&["bench", "merge", &t.join("report/records.csv").display().to_string(), "--out", &back.display().to_string()]));
    assert_eq!(out.code, 0, "{out:?}");
    let mut want = r.raw.clone();
    want.sort_by_key(key);
    assert_eq!(lines(&back), want, "timing included");
}

/// Runs one of the study's Python scripts (standard library only) from the repository root.
fn script(name: &str, args: &[&str]) -> Out {
    let mut all = vec![repo().join("scripts").join(name).display().to_string()];
    all.extend(args.iter().map(|a| a.to_string()));
    output(Command::new("python3").current_dir(repo()).args(&all).output().expect("python3 runs"), &all)
}

#[test]
fn the_study_scripts_read_real_records() {
    let r = reference();
    let t = TempDir::new("scripts");
    let file = r.file.display().to_string();
    let n = r.raw.len();
    let same = script("records_diff.py", &[&file, &file]);
    assert_eq!(same.code, 0, "{same:?}");
    assert!(same.stdout.contains(&format!("{n} compared: {n} the same, 0 different")), "{same:?}");
    // A step cap far above every trial's steps keeps every record, with only its caps changed.
    let capped = t.join("capped.jsonl");
    let carried = script("study_step_cap.py", &["1000000000", &file, &capped.display().to_string()]);
    assert_eq!(carried.code, 0, "{carried:?}");
    assert!(carried.stdout.contains(&format!("kept {n} records; dropped none")), "{carried:?}");
    assert!(lines(&capped).iter().all(|x| x["step_cap"] == 1_000_000_000u64 && x["time_cap_s"] == 0.0));
    let after = script("records_diff.py", &[&file, &capped.display().to_string()]);
    assert_eq!(after.code, 0, "{after:?}");
    // One search field changed in one trial: named, exit 1.
    let mut changed = r.raw.clone();
    let nodes = changed[0]["nodes"].as_u64().unwrap();
    changed[0]["nodes"] = Value::from(nodes + 1);
    let other = t.join("changed.jsonl");
    std::fs::write(&other, changed.iter().map(|x| format!("{x}\n")).collect::<String>()).unwrap();
    let differs = script("records_diff.py", &[&file, &other.display().to_string()]);
    assert_eq!(differs.code, 1, "{differs:?}");
    let (scene, configuration, trial) = key(&changed[0]);
    assert!(differs.stdout.contains(&format!("{scene} {configuration} trial {trial}: nodes {nodes} against {}", nodes + 1)), "{differs:?}");
    assert!(differs.stdout.contains(&format!("{} the same, 1 different", n - 1)), "{differs:?}");
    // The same trial twice in one file is bad input.
    std::fs::write(&other, format!("{}\n{}\n", changed[0], changed[0])).unwrap();
    assert_eq!(script("records_diff.py", &[&file, &other.display().to_string()]).code, 2);
}

#[test]
fn plan_quality_compares_two_record_files_cell_by_cell() {
    let r = reference();
    let t = TempDir::new("plan-quality");
    let after = r.file.display().to_string();
    // "Before": the same trials with 10 more actions each.
    let mut longer = r.raw.clone();
    for x in longer.iter_mut() {
        x["plan_actions"] = Value::from(x["plan_actions"].as_u64().unwrap() + 10);
    }
    let before = t.join("before.jsonl");
    std::fs::write(&before, longer.iter().map(|x| format!("{x}\n")).collect::<String>()).unwrap();
    let out = script("plan_quality.py", &[&before.display().to_string(), &after]);
    assert_eq!(out.code, 0, "{out:?}");
    let solved: Vec<f64> = r.raw.iter().filter(|x| x["configuration"] == "slice-rrt:simple" && x["solved"] == true).map(|x| x["plan_actions"].as_f64().unwrap()).collect();
    let row = out.stdout.lines().find(|l| l.starts_with("| `push_one` | `slice-rrt:simple` |")).unwrap_or_else(|| panic!("{out:?}"));
    let cells: Vec<&str> = row.split(" | ").collect();
    assert_eq!(cells[2], format!("{n}/{TRIALS} / {n}/{TRIALS}", n = solved.len()), "{row}");
    let median = |v: &mut Vec<f64>| {
        v.sort_by(f64::total_cmp);
        let m = v.len() / 2;
        if v.len() % 2 == 1 { v[m] } else { (v[m - 1] + v[m]) / 2.0 }
    };
    let m_after = median(&mut solved.clone());
    assert!(cells[3].starts_with(&format!("{:.0} [", m_after + 10.0)), "{row}");
    assert!(cells[4].starts_with(&format!("{m_after:.0} [")), "{row}");
    // rrt is not slice-rrt: no row unless asked for.
    assert!(!out.stdout.contains("`rrt`"), "{out:?}");
    assert!(script("plan_quality.py", &[&after, &after, "--algorithm", "rrt"]).stdout.contains("`rrt`"));
    // Bad input: exit 2.
    std::fs::write(t.join("bad.jsonl"), "not json\n").unwrap();
    assert_eq!(script("plan_quality.py", &[&t.join("bad.jsonl").display().to_string(), &after]).code, 2);
    assert_eq!(script("plan_quality.py", &[&after]).code, 2);
}

#[test]
fn bench_moves_tabulates_what_moved_the_objects_on_the_way() {
    let t = TempDir::new("moves");
    let out_file = t.join("moves.jsonl");
    let out = script("bench_moves.py", &["--scenes", "scenes/push_one.xml", "--guidances", "simple", "--seeds", "2", "--out", &out_file.display().to_string()]);
    assert_eq!(out.code, 0, "{out:?}");
    let rows = lines(&out_file);
    assert_eq!(rows.len(), 2, "one record a seed: {rows:?}");
    // The table's counts are the solved plans' sums.
    let solved: Vec<&Value> = rows.iter().filter(|r| r["solved"] == true).collect();
    assert!(!solved.is_empty(), "{rows:?}");
    let sum = |k: &str| solved.iter().map(|r| r["moves"][k].as_u64().unwrap_or_else(|| panic!("{r}"))).sum::<u64>();
    let cells = format!("| {}/2 | {} | {} | {} |", solved.len(), sum("transfers"), sum("transits"), sum("random"));
    assert!(out.stdout.lines().any(|l| l.starts_with("| `push_one` | simple |") && l.contains(&cells)), "{cells} in {out:?}");
    // Bad input: exit 2, naming what is wrong.
    let missing = script("bench_moves.py", &["--scenes", "scenes/no_such_scene.xml"]);
    assert_eq!(missing.code, 2, "{missing:?}");
    assert!(missing.stderr.contains("scenes/no_such_scene.xml"), "{missing:?}");
}

#[test]
fn bench_reshortcut_plans_the_recorded_searches_again_and_shortcuts_them_per_chain() {
    let r = reference();
    let t = TempDir::new("reshortcut");
    let file = r.file.display().to_string();
    let scenes = repo().join("scenes").display().to_string();
    let out_file = t.join("out.jsonl");
    let args = |records: &str| -> Vec<String> {
        strings(&["--records", records, "--configuration", "slice-rrt:simple", "--scenes", "push_one", "--scene-dir", &scenes, "--trials", "2", "--chains", "naive", "none", "--out", &out_file.display().to_string()])
    };
    let a = args(&file);
    let out = script("bench_reshortcut.py", &a.iter().map(String::as_str).collect::<Vec<_>>());
    assert_eq!(out.code, 0, "{out:?}");
    assert!(out.stdout.lines().any(|l| l.starts_with("| `push_one` | 2 |")), "{out:?}");
    let rows = lines(&out_file);
    let solved: Vec<&Value> = r.raw.iter().filter(|x| x["configuration"] == "slice-rrt:simple" && x["solved"] == true).collect();
    assert_eq!(rows.len(), solved.len().min(2));
    for (row, record) in rows.iter().zip(&solved) {
        // The search is the recorded one, and the empty chain leaves the raw plan as it is.
        assert_eq!(row["same_search"], true, "{row}");
        assert_eq!(row["seed"], record["seed"], "{row}");
        assert_eq!(row["first_solution_mj_steps"], record["first_solution_mj_steps"], "{row}");
        assert_eq!(row["chains"]["none"]["plan_actions"], row["raw_actions"], "{row}");
        let naive = row["chains"]["naive"]["plan_actions"].as_u64().unwrap();
        assert!(naive <= row["raw_actions"].as_u64().unwrap(), "{row}");
        assert!(row["chains"]["naive"]["mj_steps"].as_u64().unwrap() <= row["chains"]["naive"]["budget_steps"].as_u64().unwrap(), "{row}");
    }
    // A record whose search is not what the seed gives: named, exit 1.
    let mut changed = r.raw.clone();
    let first = changed.iter().position(|x| x["configuration"] == "slice-rrt:simple" && x["solved"] == true).unwrap();
    let steps = changed[first]["first_solution_mj_steps"].as_u64().unwrap();
    changed[first]["first_solution_mj_steps"] = Value::from(steps + 1);
    let other = t.join("changed.jsonl");
    std::fs::write(&other, changed.iter().map(|x| format!("{x}\n")).collect::<String>()).unwrap();
    let a = args(&other.display().to_string());
    let differs = script("bench_reshortcut.py", &a.iter().map(String::as_str).collect::<Vec<_>>());
    assert_eq!(differs.code, 1, "{differs:?}");
    assert!(differs.stderr.contains("the search is not the recorded one"), "{differs:?}");
    // Bad input: exit 2, naming what is wrong.
    let missing = script("bench_reshortcut.py", &["--records", &file, "--scenes", "no_such_scene", "--scene-dir", &scenes]);
    assert_eq!(missing.code, 2, "{missing:?}");
    assert!(missing.stderr.contains("no_such_scene.xml: no such scene"), "{missing:?}");
    std::fs::write(t.join("bad.jsonl"), "not json\n").unwrap();
    let bad = script("bench_reshortcut.py", &["--records", &t.join("bad.jsonl").display().to_string()]);
    assert_eq!(bad.code, 2, "{bad:?}");
}

// ---------------------------------------------------------------------------------------------
// bad input: exit 2, one line naming what is wrong, no trial run

#[test]
fn bad_bench_input_exits_2_naming_what_is_wrong() {
    let t = TempDir::new("bad");
    let file = t.join("x.jsonl");
    let run = |extra: &[&str], needles: &[&str]| {
        let out = nudge(&run_args(&file, 2, 1, extra));
        assert_bad_input(&out, needles, &format!("{extra:?}"));
        assert!(!file.exists(), "{extra:?}: no records for bad input");
    };
    run(&["--shard", "3/2"], &["--shard", "3/2"]);
    run(&["--shard", "0/2"], &["--shard", "0/2"]);
    run(&["--shard", "half"], &["--shard", "half"]);
    run(&["--configs", "slice-rrt:simple,astar:simple"], &["--configs", "astar"]);
    run(&["--configs", "slice-rrt:magic"], &["--configs", "slice-rrt:magic"]);
    run(&["--scenes", "nosuch.xml"], &["nosuch.xml"]);
    run(&["--trials", "0"], &["--trials"]);
    // A records file must be JSON lines: `report` and `merge` read a `.csv` as CSV.
    let csv = t.join("x.csv");
    let out = nudge(&run_args(&csv, 2, 1, &[]));
    assert_bad_input(&out, &["x.csv", ".jsonl"], "--records x.csv");
    assert!(!csv.exists());
}

#[test]
fn an_existing_records_file_needs_resume_and_the_same_settings() {
    let t = TempDir::new("settings");
    let file = t.join("s.jsonl");
    let small = ["--configs", "rrt", "--iterations", "2"];
    assert_eq!(trials_run(&bench_run(&file, 1, 1, &small)), 1);
    let before = std::fs::read_to_string(&file).unwrap();
    let name = file.display().to_string();
    let out = nudge(&run_args(&file, 1, 1, &small));
    assert_bad_input(&out, &[&name, "--resume"], "an existing file without --resume");
    // Resuming with another budget, seed, time or step cap would mix trials of two studies.
    for (extra, needle) in [
        (&["--iterations", "3"][..], "--iterations"),
        (&["--seed", "8"][..], "--seed"),
        (&["--time-cap", "100"][..], "--time-cap"),
        (&["--step-cap", "5000"][..], "--step-cap"),
        (&["--rest-velocity", "0.005"][..], "flags '--rest-velocity 0.005'"),
        (&["--param", "p_rand=0.2"][..], "flags '--param p_rand=0.2'"),
    ] {
        let mut flags = small.to_vec();
        flags.push("--resume");
        flags.extend(extra);
        let out = nudge(&run_args(&file, 2, 1, &flags));
        assert_bad_input(&out, &[&name, needle], &format!("{extra:?}"));
    }
    assert_eq!(std::fs::read_to_string(&file).unwrap(), before, "bad input leaves the records as they were");
    assert_eq!(records(&file)[0]["physics"], "", "default physics is recorded as empty");
}

#[test]
fn the_physics_flags_are_applied_and_recorded() {
    let t = TempDir::new("physics");
    let small = ["--configs", "rrt", "--iterations", "3"];
    let (default, loose) = (t.join("default.jsonl"), t.join("loose.jsonl"));
    assert_eq!(trials_run(&bench_run(&default, 2, 1, &small)), 2);
    let mut flags = small.to_vec();
    flags.extend(["--rest-velocity", "0.02"]);
    assert_eq!(trials_run(&bench_run(&loose, 2, 1, &flags)), 2);
    let (a, b) = (records(&default), records(&loose));
    for r in &b {
        assert_eq!(r["physics"], "--rest-velocity 0.02");
    }
    // A looser rest threshold ends the settling sooner: fewer MuJoCo steps for the same seeds.
    let steps = |rs: &[Value]| rs.iter().map(|r| r["mj_steps"].as_u64().unwrap()).sum::<u64>();
    assert!(steps(&b) < steps(&a), "{} vs {}", steps(&b), steps(&a));
    let summary = report(&[&loose], &t.join("report"));
    assert!(summary.contains("Physics flags: `--rest-velocity 0.02`."), "{summary}");
    // Merging the two studies would mix physics: refused.
    let out = nudge(&strings(&["bench", "merge", &default.display().to_string(), &loose.display().to_string(), "--out", &t.join("m.jsonl").display().to_string()]));
    assert_bad_input(&out, &["physics"], "merging two physics");
    let bad = nudge(&run_args(&t.join("bad.jsonl"), 1, 1, &["--rest-velocity", "0"]));
    assert_bad_input(&bad, &["--rest-velocity"], "a negative rest threshold");
}

#[test]
fn merging_conflicting_records_exits_2_naming_both_files() {
    let r = reference();
    let t = TempDir::new("conflict");
    let other = t.join("other.jsonl");
    // The same trial with another outcome, e.g. from a run with other settings.
    let mut changed = r.raw.clone();
    let n = changed[0]["iterations"].as_u64().unwrap();
    changed[0]["iterations"] = (n + 1).into();
    std::fs::write(&other, changed.iter().map(|v| format!("{v}\n")).collect::<String>()).unwrap();
    let (a, b) = (r.file.display().to_string(), other.display().to_string());
    let out = nudge(&strings(&["bench", "merge", &a, &b, "--out", &t.join("m.jsonl").display().to_string()]));
    assert_bad_input(&out, &["conflicting records", &a, &b, "iterations"], "merge");
    assert!(!t.join("m.jsonl").exists());
}

#[test]
fn a_torn_last_line_is_refused_and_repair_drops_it_and_resumes() {
    let r = reference();
    let t = TempDir::new("torn");
    let file = t.join("r.jsonl");
    assert_eq!(trials_run(&bench_run(&file, 2, 2, &[])), 4);
    // A run killed while appending leaves half a line and no newline.
    let whole = std::fs::read_to_string(&file).unwrap();
    let last = whole.trim_end().lines().last().unwrap().to_string();
    std::fs::write(&file, format!("{whole}{}", &last[..last.len() / 2])).unwrap();
    let refused = nudge(&run_args(&file, TRIALS, 2, &["--resume"]));
    assert_eq!(refused.code, 2, "{refused:?}");
    assert!(refused.stderr.contains("line 5 is torn") && refused.stderr.contains("--repair"), "{refused:?}");
    let out = bench_run(&file, TRIALS, 2, &["--resume", "--repair"]);
    assert_eq!(out.code, 0, "{out:?}");
    assert!(out.stderr.contains("dropped the torn line 5"), "{out:?}");
    assert_eq!(records(&file), r.records, "the repaired and resumed file is the whole study");
}
