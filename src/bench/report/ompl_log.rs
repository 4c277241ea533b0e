//! Benchmark records in OMPL's benchmark log format, the text that `ompl_benchmark_statistics.py`
//! turns into an SQLite database for Planner Arena (plannerarena.org). The format follows the
//! EBNF of OMPL's `doc/markdown/benchmark.md` ("The benchmark logfile format") and the checks
//! its reader makes, line by line:
//!
//! ```text
//! nudge version 0.1.0                          library " version " version
//! Experiment slalom                            one token: the scene
//! Running on HOST                              one token
//! Starting at 2026-03-21 10:00:00              UTC
//! <<<|                                         the setup, a multi-line string
//! ...
//! |>>>
//! 0 is the random seed                         the base seed
//! 600 seconds per run                          the time cap (inf when there is none)
//! 0 MB per run                                 no memory limit is measured
//! 20 runs per planner                          the largest run count
//! 1234.5 seconds spent to collect the data     sum of the trials' planning times
//! 1 enum type
//! status|solved|iteration budget|time limit|interrupted|step limit
//! 3 planners
//! slice-rrt:learned                            planner = configuration label
//! 5 common properties
//! algorithm = slice-rrt                        planner settings
//! ...
//! 18 properties for each run
//! solved BOOLEAN                               name TYPE
//! ...
//! 20 runs
//! 1; 12.3; 1234; ...;                          values, each followed by "; "
//! .
//! ```
//!
//! One log per scene, one planner per configuration, one run per trial (sorted by trial). Run
//! properties (see [`RUN_PROPERTIES`]): `solved` (0/1), `time` (seconds to the first solution,
//! or of the whole search when unsolved — OMPL's planner time), `iterations`, `propagations`,
//! `mj_steps`, `graph states` (tree nodes), `solution length` (actions after shortcutting),
//! `physics share`, and more; values that do not exist (solution length of an unsolved trial)
//! are empty, which the reader stores as NULL. `status` is an ENUM of the exit reason, as
//! OMPL's own planner status is.

use crate::bench::record::{ExitReason, TrialRecord};
use std::collections::HashMap;
use std::fmt::Write;
use std::path::{Path, PathBuf};

/// Why a log could not be written or parsed.
#[derive(Debug, thiserror::Error)]
#[non_exhaustive]
pub enum OmplLogError {
    #[error("{path}: {source}")]
    Io { path: PathBuf, source: std::io::Error },
    #[error("line {line}: {message}")]
    Parse { line: usize, message: String },
    #[error("no records of scene {scene}")]
    NoRecords { scene: String },
}

/// The types a run property can have.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum PropertyType {
    Boolean,
    Integer,
    Real,
    /// An index into the log's enum of the same name.
    Enum,
}

impl PropertyType {
    pub fn name(self) -> &'static str {
        match self {
            PropertyType::Boolean => "BOOLEAN",
            PropertyType::Integer => "INTEGER",
            PropertyType::Real => "REAL",
            PropertyType::Enum => "ENUM",
        }
    }
}

/// The exit reasons in the order of the `status` enum's values.
pub const STATUS_VALUES: [(ExitReason, &str); 5] = [
    (ExitReason::Solved, "solved"),
    (ExitReason::Iterations, "iteration budget"),
    (ExitReason::TimeLimit, "time limit"),
    (ExitReason::Interrupted, "interrupted"),
    (ExitReason::StepLimit, "step limit"),
];

fn real(v: f64) -> String {
    if v.is_nan() {
        "nan".into()
    } else if v.is_infinite() {
        if v > 0.0 { "inf" } else { "-inf" }.into()
    } else {
        format!("{v}")
    }
}

fn boolean(b: bool) -> String {
    if b { "1" } else { "0" }.into()
}

fn solved(r: &TrialRecord) -> bool {
    r.first_solution_iteration.is_some()
}

/// A value that exists only for solved trials.
fn if_solved(r: &TrialRecord, v: impl FnOnce() -> String) -> String {
    if solved(r) {
        v()
    } else {
        String::new()
    }
}

type Extract = fn(&TrialRecord) -> String;

/// The run properties written for every trial: name, type, value.
pub const RUN_PROPERTIES: [(&str, PropertyType, Extract); 18] = [
    ("solved", PropertyType::Boolean, |r| boolean(solved(r))),
    ("time", PropertyType::Real, |r| real(r.first_solution_time_s.unwrap_or(r.planning_time_s))),
    ("iterations", PropertyType::Integer, |r| r.iterations.to_string()),
    ("propagations", PropertyType::Integer, |r| r.propagations.to_string()),
    ("mj_steps", PropertyType::Integer, |r| r.mj_steps.to_string()),
    ("graph states", PropertyType::Integer, |r| r.nodes.to_string()),
    ("solution length", PropertyType::Integer, |r| if_solved(r, || r.plan_actions.to_string())),
    ("physics share", PropertyType::Real, |r| real(r.physics_share)),
    ("status", PropertyType::Enum, |r| STATUS_VALUES.iter().position(|(e, _)| *e == r.exit_reason).expect("every exit reason").to_string()),
    ("trial", PropertyType::Integer, |r| r.trial.to_string()),
    ("first solution iteration", PropertyType::Integer, |r| r.first_solution_iteration.map(|i| i.to_string()).unwrap_or_default()),
    ("first solution mj_steps", PropertyType::Integer, |r| r.first_solution_mj_steps.map(|i| i.to_string()).unwrap_or_default()),
    ("solution length before shortcut", PropertyType::Integer, |r| if_solved(r, || r.plan_actions_before_shortcut.to_string())),
    ("solution duration", PropertyType::Real, |r| if_solved(r, || real(r.plan_duration))),
    ("slices", PropertyType::Integer, |r| r.slices.to_string()),
    ("physics time", PropertyType::Real, |r| real(r.physics_time_s)),
    ("guidance time", PropertyType::Real, |r| real(r.guidance_time_s)),
    ("total time", PropertyType::Real, |r| real(r.planning_time_s)),
];

/// The experiment-level lines of a log.
#[derive(Clone, Debug, PartialEq)]
pub struct OmplLogMeta {
    /// Written as `LIBRARY version VERSION`.
    pub library: String,
    pub version: String,
    /// Host name (whitespace becomes `_`).
    pub hostname: String,
    /// `Starting at DATE`.
    pub date: String,
    /// The benchmark's base seed.
    pub seed: u64,
    /// Extra lines for the setup block (the scene and configurations are always listed).
    pub setup: Vec<String>,
}

impl Default for OmplLogMeta {
    /// `nudge version <crate version>`, this machine's host name, now (UTC), seed 0.
    fn default() -> Self {
        OmplLogMeta { library: "nudge".into(), version: env!("CARGO_PKG_VERSION").into(), hostname: hostname(), date: utc_now(), seed: 0, setup: Vec::new() }
    }
}

/// This machine's name (the `gethostname` crate: the kernel's host name), else `unknown`.
pub fn hostname() -> String {
    let name = gethostname::gethostname().to_string_lossy().trim().to_string();
    if name.is_empty() {
        "unknown".into()
    } else {
        name
    }
}

/// `YYYY-MM-DD HH:MM:SS` of a Unix time (UTC), by the `time` crate; a time outside its range
/// (years beyond 9999) is the epoch.
pub fn utc_date(unix_seconds: i64) -> String {
    let format = time::macros::format_description!("[year]-[month]-[day] [hour]:[minute]:[second]");
    let t = time::OffsetDateTime::from_unix_timestamp(unix_seconds).unwrap_or(time::OffsetDateTime::UNIX_EPOCH);
    t.format(&format).expect("a date always formats")
}

fn utc_now() -> String {
    utc_date(time::OffsetDateTime::now_utc().unix_timestamp())
}

/// One token: whitespace replaced by `_` (names the reader takes as the line's last word).
fn token(s: &str) -> String {
    let t: String = s.split_whitespace().collect::<Vec<_>>().join("_");
    if t.is_empty() {
        "unnamed".into()
    } else {
        t
    }
}

/// The log of one scene: its records grouped into planners by configuration (in
/// [`super::CONFIGURATION_ORDER`]), runs sorted by trial.
///
/// # Errors
/// [`OmplLogError::NoRecords`] when no record is of `scene`.
pub fn ompl_log(records: &[TrialRecord], scene: &str, meta: &OmplLogMeta) -> Result<String, OmplLogError> {
    let mine: Vec<&TrialRecord> = records.iter().filter(|r| r.scene == scene).collect();
    if mine.is_empty() {
        return Err(OmplLogError::NoRecords { scene: scene.into() });
    }
    let mut planners: Vec<(String, Vec<&TrialRecord>)> = Vec::new();
    for r in &mine {
        match planners.iter_mut().find(|(c, _)| *c == r.configuration) {
            Some((_, v)) => v.push(r),
            None => planners.push((r.configuration.clone(), vec![r])),
        }
    }
    planners.sort_by_key(|(c, _)| super::configuration_rank(c));
    for (_, runs) in &mut planners {
        runs.sort_by_key(|r| r.trial);
    }
    let cap = mine.iter().map(|r| r.time_cap_s).fold(0.0, f64::max);
    let runs_per_planner = planners.iter().map(|(_, v)| v.len()).max().unwrap_or(0);
    let total: f64 = mine.iter().map(|r| r.planning_time_s).sum();

    let mut out = String::new();
    let _ = writeln!(out, "{} version {}", token(&meta.library), token(&meta.version));
    let _ = writeln!(out, "Experiment {}", token(scene));
    let _ = writeln!(out, "Running on {}", token(&meta.hostname));
    let _ = writeln!(out, "Starting at {}", meta.date.trim());
    let _ = writeln!(out, "<<<|");
    let _ = writeln!(out, "scene: {scene}");
    let labels: Vec<&str> = planners.iter().map(|(c, _)| c.as_str()).collect();
    let _ = writeln!(out, "configurations: {}", labels.join(", "));
    let its: Vec<u64> = {
        let mut v: Vec<u64> = mine.iter().map(|r| r.max_iterations).collect();
        v.sort_unstable();
        v.dedup();
        v
    };
    let _ = writeln!(out, "iteration budget: {}", its.iter().map(u64::to_string).collect::<Vec<_>>().join(", "));
    for l in &meta.setup {
        // A line starting with the end marker would end the block early.
        let l = if l.starts_with("|>>>") { format!(" {l}") } else { l.clone() };
        let _ = writeln!(out, "{}", l.replace('\n', " "));
    }
    let _ = writeln!(out, "|>>>");
    let _ = writeln!(out, "{} is the random seed", meta.seed);
    let _ = writeln!(out, "{} seconds per run", if cap > 0.0 { real(cap) } else { "inf".into() });
    let _ = writeln!(out, "0 MB per run");
    let _ = writeln!(out, "{runs_per_planner} runs per planner");
    let _ = writeln!(out, "{} seconds spent to collect the data", real(total));
    let _ = writeln!(out, "1 enum type");
    let _ = writeln!(out, "status|{}", STATUS_VALUES.iter().map(|(_, n)| *n).collect::<Vec<_>>().join("|"));
    let _ = writeln!(out, "{} planners", planners.len());
    for (label, runs) in &planners {
        let first = runs[0];
        let _ = writeln!(out, "{label}");
        let _ = writeln!(out, "5 common properties");
        let _ = writeln!(out, "algorithm = {}", token(&first.algorithm));
        let _ = writeln!(out, "guidance = {}", token(&first.guidance));
        let _ = writeln!(out, "max_iterations = {}", runs.iter().map(|r| r.max_iterations).max().unwrap_or(0));
        let _ = writeln!(out, "time_cap_s = {}", real(runs.iter().map(|r| r.time_cap_s).fold(0.0, f64::max)));
        let _ = writeln!(out, "step_cap = {}", runs.iter().map(|r| r.step_cap).max().unwrap_or(0));
        let _ = writeln!(out, "{} properties for each run", RUN_PROPERTIES.len());
        for (name, ty, _) in RUN_PROPERTIES {
            let _ = writeln!(out, "{name} {}", ty.name());
        }
        let _ = writeln!(out, "{} runs", runs.len());
        for r in runs {
            for (_, _, value) in RUN_PROPERTIES {
                let _ = write!(out, "{}; ", value(r));
            }
            out.push('\n');
        }
        let _ = writeln!(out, ".");
    }
    Ok(out)
}

/// Writes `DIR/SCENE.log` for every scene of the records; returns the paths in scene order.
///
/// # Errors
/// [`OmplLogError::Io`] naming the file.
pub fn write_ompl_logs(records: &[TrialRecord], dir: &Path, meta: &OmplLogMeta) -> Result<Vec<PathBuf>, OmplLogError> {
    let mut out = Vec::new();
    std::fs::create_dir_all(dir).map_err(|source| OmplLogError::Io { path: dir.into(), source })?;
    for scene in super::scenes(records) {
        let path = dir.join(format!("{}.log", token(&scene)));
        let text = ompl_log(records, &scene, meta)?;
        std::fs::write(&path, text).map_err(|source| OmplLogError::Io { path: path.clone(), source })?;
        out.push(path);
    }
    Ok(out)
}

/// A cursor over a log's lines that knows their numbers.
struct Lines<'a> {
    lines: Vec<&'a str>,
    next: usize,
}

impl<'a> Lines<'a> {
    fn err<T>(&self, message: impl Into<String>) -> Result<T, OmplLogError> {
        Err(OmplLogError::Parse { line: self.next.min(self.lines.len().max(1)), message: message.into() })
    }
    fn peek(&self) -> Option<&'a str> {
        self.lines.get(self.next).copied()
    }
    fn take(&mut self, what: &str) -> Result<&'a str, OmplLogError> {
        match self.peek() {
            Some(l) => {
                self.next += 1;
                Ok(l)
            }
            None => {
                self.next += 1;
                self.err(format!("the log ends where {what} should be"))
            }
        }
    }
    /// A line `<number> <suffix words>` (whitespace-separated), returning the number.
    fn counted(&mut self, suffix: &str) -> Result<&'a str, OmplLogError> {
        let l = self.take(&format!("'<n> {suffix}'"))?;
        let tokens: Vec<&str> = l.split_whitespace().collect();
        let want: Vec<&str> = suffix.split_whitespace().collect();
        if tokens.len() != want.len() + 1 || tokens[1..] != want[..] {
            return self.err(format!("expected '<n> {suffix}', found '{l}'"));
        }
        Ok(tokens[0])
    }
    fn count(&mut self, suffix: &str) -> Result<usize, OmplLogError> {
        let n = self.counted(suffix)?;
        n.parse().or_else(|_| self.err(format!("'{n}' is not a count")))
    }
    fn real(&mut self, suffix: &str) -> Result<f64, OmplLogError> {
        let n = self.counted(suffix)?;
        n.parse().or_else(|_| self.err(format!("'{n}' is not a number")))
    }
    fn multiline(&mut self) -> Result<(), OmplLogError> {
        self.take("'<<<|'")?;
        loop {
            if self.take("'|>>>'")?.starts_with("|>>>") {
                return Ok(());
            }
        }
    }
}

/// One planner's runs: property name (without its type) to value, as written.
pub type PlannerRuns = (String, Vec<HashMap<String, String>>);

/// Reads an OMPL benchmark log (as written by [`ompl_log`] or by OMPL itself): the planners in
/// file order, each with its runs as maps from property name to value (empty when missing).
/// The experiment header is checked the way `ompl_benchmark_statistics.py` checks it; planner
/// progress properties are skipped.
///
/// # Errors
/// [`OmplLogError::Parse`] with the line number for anything out of format.
pub fn parse_ompl_log(text: &str) -> Result<Vec<PlannerRuns>, OmplLogError> {
    let mut ls = Lines { lines: text.lines().collect(), next: 0 };
    // Optional "LIB version V".
    if ls.peek().is_some_and(|l| l.split_whitespace().nth(1) == Some("version")) {
        ls.next += 1;
    }
    let l = ls.take("'Experiment NAME'")?;
    if l.split_whitespace().next() != Some("Experiment") {
        return ls.err(format!("expected 'Experiment NAME', found '{l}'"));
    }
    if ls.peek().is_some_and(|l| l.trim_end().ends_with("experiment properties")) {
        let n = ls.count("experiment properties")?;
        for _ in 0..n {
            ls.take("an experiment property")?;
        }
    }
    for prefix in ["Running", "Starting"] {
        let l = ls.take(&format!("'{prefix} ...'"))?;
        if !l.starts_with(prefix) {
            return ls.err(format!("expected '{prefix} ...', found '{l}'"));
        }
    }
    if !ls.peek().is_some_and(|l| l.starts_with("<<<|")) {
        ls.next += 1;
        return ls.err("expected the setup block '<<<|'");
    }
    ls.multiline()?;
    if ls.peek().is_some_and(|l| l.starts_with("<<<|")) {
        ls.multiline()?;
    }
    let seed = ls.counted("is the random seed")?;
    if seed.parse::<u64>().is_err() {
        return ls.err(format!("random seed '{seed}' is not an integer"));
    }
    ls.real("seconds per run")?;
    ls.real("MB per run")?;
    if ls.peek().is_some_and(|l| l.trim_end().ends_with("runs per planner")) {
        ls.count("runs per planner")?;
    }
    ls.real("seconds spent to collect the data")?;
    if ls.peek().is_some_and(|l| l.split_whitespace().rev().nth(1) == Some("enum")) {
        let l = ls.take("the enum count")?;
        let n: usize = l.split_whitespace().next().and_then(|n| n.parse().ok()).map_or_else(|| ls.err(format!("bad enum count line '{l}'")), Ok)?;
        for _ in 0..n {
            if !ls.take("an enum")?.contains('|') {
                return ls.err("an enum line must be NAME|VALUE|...");
            }
        }
    }
    let planners = ls.count("planners")?;
    let mut out = Vec::with_capacity(planners);
    for _ in 0..planners {
        let name = ls.take("a planner name")?.to_string();
        let common = ls.count("common properties")?;
        for _ in 0..common {
            ls.take("a common property")?;
        }
        let nprops = ls.count("properties for each run")?;
        let mut names = Vec::with_capacity(nprops);
        for _ in 0..nprops {
            let l = ls.take("a run property")?;
            let tokens: Vec<&str> = l.split_whitespace().collect();
            if tokens.len() < 2 {
                return ls.err(format!("expected 'NAME TYPE', found '{l}'"));
            }
            names.push(tokens[..tokens.len() - 1].join(" "));
        }
        let nruns = ls.count("runs")?;
        let mut runs = Vec::with_capacity(nruns);
        for _ in 0..nruns {
            let l = ls.take("a run")?;
            let values: Vec<&str> = l.split("; ").collect();
            // Every value is followed by "; ", so the last piece is what follows the last one.
            if values.len() != nprops + 1 || !values[nprops].trim().is_empty() {
                return ls.err(format!("a run of planner {name} needs {nprops} values each followed by '; ', found '{l}'"));
            }
            runs.push(names.iter().cloned().zip(values[..nprops].iter().map(|v| v.to_string())).collect());
        }
        let l = ls.take("'.'")?;
        if l.trim() != "." {
            // Progress properties: a count line, names, a run count, data lines, then '.'.
            ls.next -= 1;
            let n = ls.count("progress properties for each run")?;
            for _ in 0..n {
                ls.take("a progress property")?;
            }
            let r = ls.count("runs")?;
            for _ in 0..r {
                ls.take("progress data")?;
            }
            if ls.take("'.'")?.trim() != "." {
                return ls.err(format!("expected '.' after the runs of planner {name}"));
            }
        }
        out.push((name, runs));
    }
    if let Some(l) = ls.lines[ls.next..].iter().find(|l| !l.trim().is_empty()) {
        ls.next += 1;
        return ls.err(format!("text after the last planner: '{l}'"));
    }
    Ok(out)
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::bench::report::tests::trial;

    fn meta() -> OmplLogMeta {
        OmplLogMeta { hostname: "test host".into(), date: "2026-03-21 10:00:00".into(), seed: 42, ..OmplLogMeta::default() }
    }

    fn records() -> Vec<TrialRecord> {
        let mut rs = vec![
            trial("slalom", "rrt", 1, None),
            trial("slalom", "rrt", 0, Some(7000)),
            trial("slalom", "slice-rrt:learned", 0, Some(300)),
            trial("slalom", "slice-rrt:learned", 1, Some(900)),
            trial("slalom", "slice-rrt:learned", 2, None),
            trial("abc", "rrt", 0, None),
        ];
        rs[4].exit_reason = ExitReason::TimeLimit;
        rs[2].physics_share = 1.0 / 3.0;
        rs
    }

    #[test]
    fn write_then_parse_round_trips() {
        let rs = records();
        let text = ompl_log(&rs, "slalom", &meta()).unwrap();
        let planners = parse_ompl_log(&text).unwrap();
        let names: Vec<&str> = planners.iter().map(|(n, _)| n.as_str()).collect();
        assert_eq!(names, ["slice-rrt:learned", "rrt"]);
        for (name, runs) in &planners {
            let mut want: Vec<&TrialRecord> = rs.iter().filter(|r| r.scene == "slalom" && &r.configuration == name).collect();
            want.sort_by_key(|r| r.trial);
            assert_eq!(runs.len(), want.len());
            for (run, r) in runs.iter().zip(want) {
                assert_eq!(run.len(), RUN_PROPERTIES.len());
                assert_eq!(run["solved"], if r.solved { "1" } else { "0" });
                assert_eq!(run["trial"].parse::<u32>().unwrap(), r.trial);
                assert_eq!(run["iterations"].parse::<u64>().unwrap(), r.iterations);
                assert_eq!(run["propagations"].parse::<u64>().unwrap(), r.propagations);
                assert_eq!(run["mj_steps"].parse::<u64>().unwrap(), r.mj_steps);
                assert_eq!(run["graph states"].parse::<u64>().unwrap(), r.nodes);
                assert_eq!(run["physics share"].parse::<f64>().unwrap(), r.physics_share);
                let time: f64 = run["time"].parse().unwrap();
                assert_eq!(time, r.first_solution_time_s.unwrap_or(r.planning_time_s));
                if r.solved {
                    assert_eq!(run["solution length"].parse::<u64>().unwrap(), r.plan_actions);
                } else {
                    assert_eq!(run["solution length"], "");
                    assert_eq!(run["first solution iteration"], "");
                }
                let status: usize = run["status"].parse().unwrap();
                assert_eq!(STATUS_VALUES[status].0, r.exit_reason);
            }
        }
    }

    #[test]
    fn header_lines_follow_the_format() {
        let text = ompl_log(&records(), "slalom", &meta()).unwrap();
        let total: f64 = records().iter().filter(|r| r.scene == "slalom").map(|r| r.planning_time_s).sum();
        let lines: Vec<&str> = text.lines().collect();
        assert_eq!(lines[0], format!("nudge version {}", env!("CARGO_PKG_VERSION")));
        assert_eq!(lines[1], "Experiment slalom");
        assert_eq!(lines[2], "Running on test_host");
        assert_eq!(lines[3], "Starting at 2026-03-21 10:00:00");
        assert_eq!(lines[4], "<<<|");
        let end = lines.iter().position(|l| *l == "|>>>").unwrap();
        assert_eq!(
            &lines[end + 1..end + 10],
            [
                "42 is the random seed",
                "600 seconds per run",
                "0 MB per run",
                "3 runs per planner",
                &format!("{total} seconds spent to collect the data"),
                "1 enum type",
                "status|solved|iteration budget|time limit|interrupted|step limit",
                "2 planners",
                "slice-rrt:learned",
            ]
        );
        assert_eq!(lines[end + 10], "5 common properties");
        assert_eq!(lines[end + 15], "step_cap = 25000000");
        assert_eq!(lines[end + 16], "18 properties for each run");
        assert_eq!(lines[end + 17], "solved BOOLEAN");
        assert_eq!(lines[end + 22], "graph states INTEGER");
        assert_eq!(lines[end + 25], "status ENUM");
        assert_eq!(lines[end + 35], "3 runs");
        assert!(lines[end + 36].starts_with("1; 0.3; 300; ") && lines[end + 36].ends_with("; "), "{}", lines[end + 36]);
        assert_eq!(lines.last(), Some(&"."));
        assert!(matches!(ompl_log(&records(), "nowhere", &meta()), Err(OmplLogError::NoRecords { .. })));
    }

    #[test]
    fn reader_rejects_broken_logs() {
        let text = ompl_log(&records(), "slalom", &meta()).unwrap();
        let err = |t: &str| parse_ompl_log(t).unwrap_err().to_string();
        // A run line without its trailing "; ".
        let lines: Vec<&str> = text.lines().collect();
        let run = lines.iter().position(|l| l.starts_with("1; 0.3;")).unwrap();
        let mut broken: Vec<String> = lines.iter().map(|s| s.to_string()).collect();
        broken[run] = broken[run].trim_end_matches("; ").to_string();
        let e = err(&broken.join("\n"));
        assert!(e.starts_with(&format!("line {}: a run of planner slice-rrt:learned needs 18 values", run + 1)), "{e}");
        // A missing '.'.
        let e = err(text.trim_end().trim_end_matches('.'));
        assert!(e.contains("where '.' should be") || e.contains("expected '<n> progress properties"), "{e}");
        // Missing the random seed line.
        let e = err(&text.replace("42 is the random seed\n", ""));
        assert!(e.contains("is the random seed"), "{e}");
        // More planners announced than present.
        let e = err(&text.replace("2 planners", "3 planners"));
        assert!(e.contains("a planner name"), "{e}");
        assert!(err("").contains("Experiment"));
        // Trailing junk.
        let e = err(&format!("{text}junk\n"));
        assert!(e.contains("text after the last planner"), "{e}");
    }

    #[test]
    fn reads_ompl_style_logs_with_progress_properties() {
        let text = "\
OMPL version 1.6.0
Experiment my_experiment
2 experiment properties
num_dofs INTEGER = 6
num_obstacles INTEGER = 10
Running on host
Starting at 2013-Jun-05 15:47:21.712306
<<<|
Properties of the state space
|>>>
<<<|
cpu
|>>>
1234 is the random seed
5 seconds per run
100 MB per run
2 runs per planner
10.5 seconds spent to collect the data
1 enum type
status|Unknown status|Exact solution
1 planners
geometric_RRTstar
1 common properties
range = 0.5
2 properties for each run
time REAL
solved BOOLEAN
2 runs
1.5; 1; 
5; ; 
2 progress properties for each run
time REAL
best cost REAL
2 runs
0.1,inf,;0.2,3.5,;
0.1,inf,;
.
";
        let p = parse_ompl_log(text).unwrap();
        assert_eq!(p.len(), 1);
        assert_eq!(p[0].0, "geometric_RRTstar");
        assert_eq!(p[0].1[0]["time"], "1.5");
        assert_eq!(p[0].1[1]["solved"], "");
    }

    #[test]
    fn one_log_file_per_scene() {
        let dir = std::env::temp_dir().join(format!("nudge-ompl-{}", std::process::id()));
        let paths = write_ompl_logs(&records(), &dir, &meta()).unwrap();
        assert_eq!(paths, [dir.join("abc.log"), dir.join("slalom.log")]);
        let abc = parse_ompl_log(&std::fs::read_to_string(&paths[0]).unwrap()).unwrap();
        assert_eq!(abc.len(), 1);
        assert_eq!(abc[0].1.len(), 1);
        let text = std::fs::read_to_string(&paths[0]).unwrap();
        assert!(text.contains("\n600 seconds per run\n"));
        let mut no_cap = records();
        no_cap.iter_mut().for_each(|r| r.time_cap_s = 0.0);
        assert!(ompl_log(&no_cap, "abc", &meta()).unwrap().contains("\ninf seconds per run\n"));
    }

    #[test]
    fn utc_dates() {
        assert_eq!(utc_date(0), "1970-01-01 00:00:00");
        assert_eq!(utc_date(951_782_400), "2000-02-29 00:00:00");
        assert_eq!(utc_date(1_700_000_000), "2023-11-14 22:13:20");
        assert_eq!(utc_date(-1), "1969-12-31 23:59:59");
    }
}
