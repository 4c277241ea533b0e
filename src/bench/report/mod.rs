//! Reporting on benchmark records, with one entry point, [`write_report`], that writes a
//! study's summary, plots, OMPL logs and CSV records into a folder. This module holds the
//! statistics: per (scene, configuration), the success rate as a function of the iteration
//! budget and of time with 95 % Wilson intervals (the paper's Fig. 2b), medians of time to
//! solution, plan length and physics share, and a Markdown summary; [`plot`] draws the success
//! curves, [`ompl_log`] writes logs for OMPL's Planner Arena, [`wilson`] is the interval.
//!
//! Conventions:
//! * A trial *succeeds within budget k* when its `first_solution_iteration <= k` (within time t:
//!   `first_solution_time_s <= t`). The rate at k is the fraction of the group's trials, so a
//!   curve is the empirical probability of solving within k iterations.
//! * Trials that ended `interrupted` without a solution (Ctrl-C) are left out of every
//!   statistic — we do not know how they would have ended — and counted separately.
//! * Trials stopped by the time cap (`time_limit`) or the step cap (`step_limit`) count as
//!   failures at every budget; the summary says how many there were, since they make the
//!   iteration curve pessimistic.
//! * Comparing times to solution across configurations treats unsolved trials as censored
//!   (solved "later than anything observed"): the censored median is the smallest time by which
//!   at least half of the trials had solved, and exists only when at least half solved.

pub mod ompl_log;
pub mod plot;
pub mod wilson;

use crate::bench::record::{ExitReason, TrialRecord};
use std::path::{Path, PathBuf};
use wilson::wilson95;
use std::collections::BTreeMap;
use std::fmt::{self, Write};

/// A success rate with its 95 % Wilson interval.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Rate {
    pub successes: u64,
    pub n: u64,
    /// successes / n (0 when n = 0).
    pub rate: f64,
    pub low: f64,
    pub high: f64,
}

impl Rate {
    pub fn new(successes: u64, n: u64) -> Rate {
        let (low, high) = wilson95(successes, n);
        let rate = if n == 0 { 0.0 } else { successes as f64 / n as f64 };
        Rate { successes, n, rate, low, high }
    }
}

impl fmt::Display for Rate {
    /// `0.45 [0.26, 0.66]`.
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        write!(f, "{:.2} [{:.2}, {:.2}]", self.rate, self.low, self.high)
    }
}

/// One step of a success curve: from `x` on (until the next point) the rate is `rate`.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct CurvePoint {
    pub x: f64,
    pub rate: Rate,
}

/// Where known configurations go in tables, plots and legends (others follow, sorted): the
/// paper's algorithm first, then its baselines.
pub const CONFIGURATION_ORDER: [&str; 5] = ["slice-rrt:learned", "slice-rrt:simple", "hybrid-rrt:learned", "hybrid-rrt:simple", "rrt"];

/// A sort key putting configuration labels in [`CONFIGURATION_ORDER`], then alphabetically.
pub fn configuration_rank(label: &str) -> (usize, String) {
    let i = CONFIGURATION_ORDER.iter().position(|c| *c == label).unwrap_or(CONFIGURATION_ORDER.len());
    (i, label.to_string())
}

/// The trials of one configuration on one scene.
#[derive(Clone, Debug)]
pub struct Group<'a> {
    pub scene: String,
    pub configuration: String,
    /// The trials the statistics use (all but unsolved interrupted ones), by trial index.
    pub trials: Vec<&'a TrialRecord>,
    /// Trials that ended interrupted without a solution (left out).
    pub interrupted: usize,
}

fn counted(r: &TrialRecord) -> bool {
    r.exit_reason != ExitReason::Interrupted || r.first_solution_iteration.is_some()
}

/// Groups records by (scene, configuration): scenes alphabetically, configurations in
/// [`CONFIGURATION_ORDER`]. A group whose trials were all interrupted is kept (with no trials).
pub fn groups(records: &[TrialRecord]) -> Vec<Group<'_>> {
    let mut map: BTreeMap<(String, (usize, String)), Group> = BTreeMap::new();
    for r in records {
        let g = map.entry((r.scene.clone(), configuration_rank(&r.configuration))).or_insert_with(|| Group {
            scene: r.scene.clone(),
            configuration: r.configuration.clone(),
            trials: Vec::new(),
            interrupted: 0,
        });
        if counted(r) {
            g.trials.push(r);
        } else {
            g.interrupted += 1;
        }
    }
    let mut out: Vec<Group> = map.into_values().collect();
    for g in &mut out {
        g.trials.sort_by_key(|r| r.trial);
    }
    out
}

/// The groups of one scene.
pub fn scene_groups<'a>(records: &'a [TrialRecord], scene: &str) -> Vec<Group<'a>> {
    groups(records).into_iter().filter(|g| g.scene == scene).collect()
}

/// The scenes of the records, sorted.
pub fn scenes(records: &[TrialRecord]) -> Vec<String> {
    let mut s: Vec<String> = records.iter().map(|r| r.scene.clone()).collect();
    s.sort();
    s.dedup();
    s
}

/// The median of values (mean of the two middle ones for an even count); `None` when empty.
pub fn median(values: impl IntoIterator<Item = f64>) -> Option<f64> {
    let mut v: Vec<f64> = values.into_iter().collect();
    if v.is_empty() {
        return None;
    }
    v.sort_by(f64::total_cmp);
    let m = v.len() / 2;
    Some(if v.len() % 2 == 1 { v[m] } else { (v[m - 1] + v[m]) / 2.0 })
}

/// The `q` quantile (0 <= q <= 1) of values, by linear interpolation between order statistics
/// (as [`quartiles`]); `None` when empty.
pub fn quantile(values: impl IntoIterator<Item = f64>, q: f64) -> Option<f64> {
    let mut v: Vec<f64> = values.into_iter().collect();
    if v.is_empty() {
        return None;
    }
    v.sort_by(f64::total_cmp);
    let h = q.clamp(0.0, 1.0) * (v.len() - 1) as f64;
    let (lo, hi) = (h.floor() as usize, h.ceil() as usize);
    Some(v[lo] + (h - lo as f64) * (v[hi] - v[lo]))
}

/// The quartiles (first, median, third) of values, by linear interpolation between order
/// statistics (the median is [`median`]'s); `None` when empty.
pub fn quartiles(values: impl IntoIterator<Item = f64>) -> Option<(f64, f64, f64)> {
    let mut v: Vec<f64> = values.into_iter().collect();
    if v.is_empty() {
        return None;
    }
    v.sort_by(f64::total_cmp);
    let at = |q: f64| {
        let h = q * (v.len() - 1) as f64;
        let (lo, hi) = (h.floor() as usize, h.ceil() as usize);
        v[lo] + (h - lo as f64) * (v[hi] - v[lo])
    };
    Some((at(0.25), at(0.5), at(0.75)))
}

/// What a plan-quality column shows of the solved trials of a cell.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum PlanMeasure {
    /// Actions of the written plan (after shortcutting).
    Actions,
    /// Its motion time, seconds (push and settle steps).
    MotionTime,
    /// The same two for the search's first solution, before shortcutting.
    ActionsBefore,
    MotionTimeBefore,
    /// MuJoCo steps spent after the first solution (shortcutting and improvement) over the
    /// steps the search took to it.
    ShortcutStepShare,
}

impl PlanMeasure {
    fn of(self, r: &TrialRecord) -> Option<f64> {
        match self {
            PlanMeasure::Actions => Some(r.plan_actions as f64),
            PlanMeasure::MotionTime => Some(r.plan_duration),
            PlanMeasure::ActionsBefore => Some(r.plan_actions_before_shortcut as f64),
            PlanMeasure::MotionTimeBefore => Some(r.plan_duration_before_shortcut),
            PlanMeasure::ShortcutStepShare => {
                let to_solution = r.first_solution_mj_steps?;
                (to_solution > 0).then(|| r.mj_steps.saturating_sub(to_solution) as f64 / to_solution as f64)
            }
        }
    }
}

/// `median [q1, q3]` of a cell's solved trials, counts whole or to one decimal, seconds to 3
/// significant digits, shares to 2 decimals; `—` when none solved.
fn quartile_cell(g: &Group, measure: PlanMeasure) -> String {
    match g.plan_quartiles(measure) {
        None => "—".into(),
        Some((a, m, b)) => {
            let f = |v: f64| match measure {
                PlanMeasure::Actions | PlanMeasure::ActionsBefore => count(v),
                PlanMeasure::MotionTime | PlanMeasure::MotionTimeBefore => sig(v, 3),
                PlanMeasure::ShortcutStepShare => format!("{v:.2}"),
            };
            format!("{} [{}, {}]", f(m), f(a), f(b))
        }
    }
}

/// Step curve through the sorted solve points `xs` (one per solved trial) over `n` trials,
/// starting at 0 and ending at `end`.
fn step_curve(mut xs: Vec<f64>, n: u64, end: f64) -> Vec<CurvePoint> {
    xs.sort_by(f64::total_cmp);
    let mut out = vec![CurvePoint { x: 0.0, rate: Rate::new(0, n) }];
    let mut i = 0;
    while i < xs.len() {
        let x = xs[i];
        while i < xs.len() && xs[i] == x {
            i += 1;
        }
        let p = CurvePoint { x, rate: Rate::new(i as u64, n) };
        if x <= 0.0 {
            out[0] = p;
        } else {
            out.push(p);
        }
    }
    let last = *out.last().expect("at least the start");
    if end > last.x {
        out.push(CurvePoint { x: end, rate: last.rate });
    }
    out
}

impl Group<'_> {
    /// Number of trials counted.
    pub fn n(&self) -> u64 {
        self.trials.len() as u64
    }

    /// Trials with a solution.
    pub fn solved(&self) -> u64 {
        self.trials.iter().filter(|r| r.first_solution_iteration.is_some()).count() as u64
    }

    /// The largest iteration budget of the group's trials (0 when empty).
    pub fn max_iterations(&self) -> u64 {
        self.trials.iter().map(|r| r.max_iterations).max().unwrap_or(0)
    }

    /// The success rate within `k` iterations.
    pub fn success_at_iterations(&self, k: u64) -> Rate {
        let s = self.trials.iter().filter(|r| r.first_solution_iteration.is_some_and(|i| i <= k)).count();
        Rate::new(s as u64, self.n())
    }

    /// The success rate within `t` seconds.
    pub fn success_at_time(&self, t: f64) -> Rate {
        let s = self.trials.iter().filter(|r| r.first_solution_time_s.is_some_and(|x| x <= t)).count();
        Rate::new(s as u64, self.n())
    }

    /// The success rate against the iteration budget, as steps: one point at 0, one at every
    /// iteration where some trial found its first solution, one at [`Group::max_iterations`].
    pub fn iteration_curve(&self) -> Vec<CurvePoint> {
        let xs = self.trials.iter().filter_map(|r| r.first_solution_iteration).map(|i| i as f64).collect();
        step_curve(xs, self.n(), self.max_iterations() as f64)
    }

    /// The success rate against wall-clock time, as steps up to `end` seconds.
    pub fn time_curve(&self, end: f64) -> Vec<CurvePoint> {
        let xs = self.trials.iter().filter_map(|r| r.first_solution_time_s).collect();
        step_curve(xs, self.n(), end)
    }

    /// The longest time the group's trials ran for: the time cap when there is one, else the
    /// longest search (first solution time, or the whole planning time when unsolved).
    pub fn time_extent(&self) -> f64 {
        self.trials
            .iter()
            .map(|r| if r.time_cap_s > 0.0 { r.time_cap_s } else { r.first_solution_time_s.unwrap_or(r.planning_time_s) })
            .fold(0.0, f64::max)
    }

    /// The longest time any of the group's trials was observed for: its first solution's time,
    /// or its whole planning time when unsolved (whatever ended it). The time curve ends here.
    pub fn observed_time(&self) -> f64 {
        self.trials.iter().map(|r| r.first_solution_time_s.unwrap_or(r.planning_time_s)).fold(0.0, f64::max)
    }

    /// Median seconds to the first solution among solved trials.
    pub fn median_time_to_solution(&self) -> Option<f64> {
        median(self.trials.iter().filter_map(|r| r.first_solution_time_s))
    }

    /// The censored median time to solution over all trials (unsolved ones as never solving):
    /// the smallest time by which at least half of the trials had solved; `None` when fewer
    /// than half solved (or there are no trials).
    pub fn censored_median_time(&self) -> Option<f64> {
        self.censored_median(Cost::Seconds)
    }

    /// Whether every solved trial records `cost` at its first solution (records written
    /// before `first_solution_mj_steps` existed do not).
    pub fn has_cost(&self, cost: Cost) -> bool {
        self.trials.iter().filter(|r| r.first_solution_iteration.is_some()).all(|r| cost.to_solution(r).is_some())
    }

    /// The censored median of `cost` to the first solution: the smallest cost by which at
    /// least half of the trials had solved; `None` when fewer than half solved, there are no
    /// trials, or the records lack the cost ([`Group::has_cost`]).
    pub fn censored_median(&self, cost: Cost) -> Option<f64> {
        if !self.has_cost(cost) {
            return None;
        }
        let mut t: Vec<f64> = self.trials.iter().filter_map(|r| cost.to_solution(r)).collect();
        t.sort_by(f64::total_cmp);
        let need = self.trials.len().div_ceil(2);
        if need == 0 || t.len() < need {
            return None;
        }
        Some(t[need - 1])
    }

    /// When fewer than half of the trials solved, a lower bound on the censored median: the
    /// smallest cost of a whole unsolved run. Until then every unsolved trial was still
    /// searching, so fewer than half had solved. `None` when the median exists.
    pub fn censored_median_lower_bound(&self, cost: Cost) -> Option<f64> {
        if !self.has_cost(cost) || self.censored_median(cost).is_some() {
            return None;
        }
        self.trials.iter().filter(|r| r.first_solution_iteration.is_none()).map(|r| cost.of_unsolved_run(r)).min_by(f64::total_cmp)
    }

    /// Quartiles of a plan measure over the solved trials (`None` when none solved or the records
    /// lack what the measure needs).
    pub fn plan_quartiles(&self, measure: PlanMeasure) -> Option<(f64, f64, f64)> {
        quartiles(self.trials.iter().filter(|r| r.solved).filter_map(|r| measure.of(r)))
    }

    /// Median physics share over all counted trials.
    pub fn median_physics_share(&self) -> Option<f64> {
        median(self.trials.iter().map(|r| r.physics_share))
    }

    /// The rates at which the trials stepped MuJoCo (steps per second of physics time), sorted:
    /// a fingerprint of the machine and its load.
    fn physics_rates(&self) -> Vec<f64> {
        let mut rates: Vec<f64> = self.trials.iter().filter(|r| r.physics_time_s > 0.0 && r.mj_steps > 0).map(|r| r.mj_steps as f64 / r.physics_time_s).collect();
        rates.sort_by(f64::total_cmp);
        rates
    }

    /// The median of [`Self::physics_rates`].
    pub fn median_physics_rate(&self) -> Option<f64> {
        median(self.physics_rates())
    }

    /// The lower and upper quartiles of [`Self::physics_rates`] (nearest rank).
    pub fn physics_rate_quartiles(&self) -> Option<(f64, f64)> {
        let rates = self.physics_rates();
        let last = rates.len().checked_sub(1)?;
        Some((rates[last / 4], rates[3 * last / 4]))
    }

    /// Trials that the time cap or the step cap stopped.
    pub fn cap_hits(&self) -> usize {
        self.trials.iter().filter(|r| matches!(r.exit_reason, ExitReason::TimeLimit | ExitReason::StepLimit)).count()
    }

    /// How many trials ended for each reason, e.g. `solved 7, iterations 3`.
    pub fn exit_reasons(&self) -> String {
        let mut counts: Vec<(&str, usize)> = Vec::new();
        for r in &self.trials {
            let name = r.exit_reason.name();
            match counts.iter_mut().find(|(n, _)| *n == name) {
                Some((_, c)) => *c += 1,
                None => counts.push((name, 1)),
            }
        }
        counts.iter().map(|(n, c)| format!("{n} {c}")).collect::<Vec<_>>().join(", ")
    }
}

/// What a solution costs, for comparing configurations: wall-clock seconds, or MuJoCo steps
/// (which machine load cannot touch).
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Cost {
    Seconds,
    MujocoSteps,
}

impl Cost {
    /// The cost up to a trial's first solution, if it solved (and the record has it).
    pub fn to_solution(self, r: &TrialRecord) -> Option<f64> {
        match self {
            Cost::Seconds => r.first_solution_time_s,
            Cost::MujocoSteps => r.first_solution_mj_steps.map(|v| v as f64),
        }
    }

    /// The cost of a whole unsolved run (no shortcutting follows a run without a solution).
    pub fn of_unsolved_run(self, r: &TrialRecord) -> f64 {
        match self {
            Cost::Seconds => r.planning_time_s,
            Cost::MujocoSteps => r.mj_steps as f64,
        }
    }

    fn name(self) -> &'static str {
        match self {
            Cost::Seconds => "time",
            Cost::MujocoSteps => "MuJoCo steps",
        }
    }

    /// `3.20 s` or `1.2 M`.
    fn show(self, v: f64) -> String {
        match self {
            Cost::Seconds => format!("{} s", sig(v, 3)),
            Cost::MujocoSteps if v >= 1e6 => format!("{} M", sig(v / 1e6, 3)),
            Cost::MujocoSteps => format!("{} k", sig(v / 1e3, 3)),
        }
    }
}

/// The ratio of the censored median costs to solution of two configurations on one scene.
#[derive(Clone, Debug, PartialEq)]
pub struct MedianRatio {
    pub scene: String,
    pub cost: Cost,
    pub a: String,
    pub b: String,
    pub a_solved: u64,
    pub a_n: u64,
    pub b_solved: u64,
    pub b_n: u64,
    /// Censored medians ([`Group::censored_median`]).
    pub a_median: Option<f64>,
    pub b_median: Option<f64>,
    /// a / b, when both medians exist (and b's is positive).
    pub ratio: Option<f64>,
    /// When b solved fewer than half of its trials: its median is at least this
    /// ([`Group::censored_median_lower_bound`]) ...
    pub b_median_at_least: Option<f64>,
    /// ... and so, when a's median exists, a / b is below this.
    pub ratio_below: Option<f64>,
    /// Whether both groups' records hold the cost ([`Group::has_cost`]).
    pub available: bool,
}

impl fmt::Display for MedianRatio {
    /// `slice-rrt:learned / hybrid-rrt:simple: censored median time to solution 3.20 s / 9.60 s = 0.333`,
    /// or why the ratio is undefined.
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        let (name, show) = (self.cost.name(), |v: f64| self.cost.show(v));
        write!(f, "{} / {}: ", self.a, self.b)?;
        if !self.available {
            return write!(f, "the records hold no {name} to solution");
        }
        match (self.a_median, self.b_median, self.ratio, self.ratio_below) {
            (Some(ta), Some(tb), Some(r), _) => write!(f, "censored median {name} to solution {} / {} = {}", show(ta), show(tb), sig(r, 3)),
            (Some(ta), None, _, Some(below)) => write!(
                f,
                "censored median {name} to solution {} / more than {} = below {} ({} solved {} of {}; its median is beyond its shortest unsolved run)",
                show(ta),
                show(self.b_median_at_least.unwrap_or(0.0)),
                sig(below, 3),
                self.b,
                self.b_solved,
                self.b_n
            ),
            _ => {
                let mut why = Vec::new();
                for (who, s, n, m) in [(&self.a, self.a_solved, self.a_n, self.a_median), (&self.b, self.b_solved, self.b_n, self.b_median)] {
                    if m.is_none() {
                        why.push(format!("{who} solved {s} of {n}"));
                    }
                }
                if why.is_empty() {
                    why.push(format!("{}'s median is 0", self.b));
                }
                write!(f, "ratio of median {name} undefined ({}; a median needs at least half of the trials solved)", why.join(", "))
            }
        }
    }
}

/// The ratio of the median time to solution of configuration `a` to `b` on `scene`, unsolved
/// trials censored (see [`Group::censored_median`]); `None` when either has no records there.
pub fn median_time_ratio(records: &[TrialRecord], scene: &str, a: &str, b: &str) -> Option<MedianRatio> {
    median_ratio(records, scene, a, b, Cost::Seconds)
}

/// As [`median_time_ratio`], for any [`Cost`].
pub fn median_ratio(records: &[TrialRecord], scene: &str, a: &str, b: &str, cost: Cost) -> Option<MedianRatio> {
    let gs = scene_groups(records, scene);
    let ga = gs.iter().find(|g| g.configuration == a)?;
    let gb = gs.iter().find(|g| g.configuration == b)?;
    let (ma, mb) = (ga.censored_median(cost), gb.censored_median(cost));
    let over = |x: Option<f64>, y: Option<f64>| match (x, y) {
        (Some(x), Some(y)) if y > 0.0 => Some(x / y),
        _ => None,
    };
    let b_median_at_least = gb.censored_median_lower_bound(cost);
    Some(MedianRatio {
        scene: scene.into(),
        cost,
        a: a.into(),
        b: b.into(),
        a_solved: ga.solved(),
        a_n: ga.n(),
        b_solved: gb.solved(),
        b_n: gb.n(),
        a_median: ma,
        b_median: mb,
        ratio: over(ma, mb),
        b_median_at_least,
        ratio_below: over(ma, b_median_at_least),
        available: ga.has_cost(cost) && gb.has_cost(cost),
    })
}

/// A headline cell: `0.29 (3.4x less)`, `2.51 (2.5x more)`, `< 0.31 (> 3.2x less)` when only
/// a bound is known, `—` otherwise.
fn ratio_cell(r: &MedianRatio) -> String {
    match (r.ratio, r.ratio_below) {
        _ if !r.available => "n/a".into(),
        (Some(x), _) if x < 1.0 => format!("{} ({:.1}x less)", sig(x, 2), 1.0 / x),
        (Some(x), _) => format!("{} ({:.1}x more)", sig(x, 3), x),
        (None, Some(x)) if x < 1.0 => format!("< {} (> {:.1}x less)", sig(x, 2), 1.0 / x),
        (None, Some(x)) => format!("< {}", sig(x, 3)),
        (None, None) if r.a_median.is_none() => format!("— ({} solved {} of {})", r.a, r.a_solved, r.a_n),
        (None, None) => "—".into(),
    }
}

/// The study's headline: per scene, the censored median time to solution of the first
/// configuration (in [`CONFIGURATION_ORDER`]) over that of every other one, and the same for
/// MuJoCo steps, as two tables (wall-clock ratios that compare machines marked †), then the
/// solved / run trials of every cell. Empty when the records hold fewer than two configurations.
pub fn headline_markdown(records: &[TrialRecord]) -> String {
    let all = groups(records);
    let mut configurations: Vec<&str> = all.iter().map(|g| g.configuration.as_str()).collect();
    configurations.sort_by_key(|c| configuration_rank(c));
    configurations.dedup();
    let Some((&first, others)) = configurations.split_first() else { return String::new() };
    if others.is_empty() {
        return String::new();
    }
    let mut out = String::new();
    let _ = writeln!(out, "## Headline: `{first}` against each configuration\n");
    let _ = writeln!(
        out,
        "The censored median cost to a first solution of `{first}` over that of each configuration, per scene: below 1, `{first}` needs less. \
         `< r` when the other configuration solved fewer than half of its trials, so that its median is only known to lie beyond its cheapest unsolved run; \
         `n/a` where the records hold no step counts to the first solution (written before they were recorded).\n"
    );
    for cost in [Cost::Seconds, Cost::MujocoSteps] {
        let what = match cost {
            Cost::Seconds => "Wall-clock time to solution",
            Cost::MujocoSteps => "MuJoCo steps to solution (machine load cannot touch these)",
        };
        let _ = writeln!(out, "{what}:\n");
        let mut header = vec!["scene".to_string()];
        header.extend(others.iter().map(|c| format!("vs `{c}`")));
        let _ = writeln!(out, "| {} |", header.join(" | "));
        let _ = writeln!(out, "| :-- |{}", " --: |".repeat(others.len()));
        let mut other_machines = Vec::new();
        for scene in scenes(records) {
            let mut row = vec![format!("`{scene}`")];
            for &other in others {
                let ratio = median_ratio(records, &scene, first, other, cost);
                let mut cell = ratio.as_ref().map(ratio_cell).unwrap_or_else(|| "—".into());
                let has_ratio = ratio.is_some_and(|r| r.available && (r.ratio.is_some() || r.ratio_below.is_some()));
                if let (Cost::Seconds, true, Some(why)) = (cost, has_ratio, machines_apart(&all, &scene, first, other)) {
                    cell.push_str(" †");
                    other_machines.push(format!("`{scene}` vs `{other}`: {why}"));
                }
                row.push(cell);
            }
            let _ = writeln!(out, "| {} |", row.join(" | "));
        }
        out.push('\n');
        if !other_machines.is_empty() {
            let _ = writeln!(
                out,
                "† The trials behind this ratio stepped MuJoCo at rates more than {MACHINE_RATE_GAP}x apart (between the two configurations' medians, \
                 or between the quartiles of one configuration's own trials), so they ran on different machines or under different loads, \
                 and the wall-clock ratio compares machines as much as planners; the steps table does not. {}.\n",
                other_machines.join("; ")
            );
        }
    }
    out.push_str(&plan_quality_markdown(&all, &scenes(records), &configurations));
    out.push_str(&cells_markdown(&all, &scenes(records), &configurations));
    out
}

/// Plan quality per scene and configuration, over solved trials: the written plan's actions and
/// motion time, the search's first solution's, and the MuJoCo steps spent after the first
/// solution over those spent to it, each `median [q1, q3]`.
fn plan_quality_markdown(all: &[Group], scenes: &[String], configurations: &[&str]) -> String {
    let mut out = String::from(
        "Plan quality over solved trials, `median [first quartile, third quartile]`: actions and motion time (s, push and settle) of the plan written, \
         then of the search's first solution before shortcutting, and the MuJoCo steps spent after the first solution (shortcutting and any improvement) \
         over the steps the search took to it:\n\n",
    );
    let _ = writeln!(out, "| scene | configuration | actions | motion time (s) | first solution: actions | first solution: motion time (s) | steps after / steps to solution |");
    let _ = writeln!(out, "| :-- | :-- | --: | --: | --: | --: | --: |");
    for scene in scenes {
        for &configuration in configurations {
            let Some(g) = all.iter().find(|g| &g.scene == scene && g.configuration == configuration) else { continue };
            let cells: Vec<String> = [PlanMeasure::Actions, PlanMeasure::MotionTime, PlanMeasure::ActionsBefore, PlanMeasure::MotionTimeBefore, PlanMeasure::ShortcutStepShare].into_iter().map(|m| quartile_cell(g, m)).collect();
            let _ = writeln!(out, "| `{scene}` | `{configuration}` | {} |", cells.join(" | "));
        }
    }
    out.push('\n');
    out
}

/// How far apart physics rates may be before a wall-clock ratio is flagged: in the study, the
/// configurations of one scene on one machine have median rates within 1.5x of each other and
/// quartiles within 1.5x of each other, and the two machines it ran on were 2.6-4.5x apart.
pub const MACHINE_RATE_GAP: f64 = 2.0;

/// Why a wall-clock ratio between configurations `a` and `b` on `scene` compares machines:
/// their median physics rates are more than [`MACHINE_RATE_GAP`] apart, or the quartiles of
/// one's own rates are (its trials ran on more than one machine). `None` when neither holds.
fn machines_apart(all: &[Group], scene: &str, a: &str, b: &str) -> Option<String> {
    let group = |c: &str| all.iter().find(|g| g.scene == scene && g.configuration == c);
    let (ga, gb) = (group(a)?, group(b)?);
    let apart = |x: f64, y: f64| x.max(y) > MACHINE_RATE_GAP * x.min(y);
    let k = |v: f64| format!("{} k", sig(v / 1e3, 3));
    if let (Some(ra), Some(rb)) = (ga.median_physics_rate(), gb.median_physics_rate()) {
        if apart(ra, rb) {
            return Some(format!("median {} against {} steps/s", k(ra), k(rb)));
        }
    }
    [ga, gb].into_iter().find_map(|g| {
        let (q1, q3) = g.physics_rate_quartiles()?;
        apart(q1, q3).then(|| format!("`{}`'s own trials from {} to {} steps/s (quartiles)", g.configuration, k(q1), k(q3)))
    })
}

/// The study's state at a glance: per scene and configuration, solved trials of those run,
/// with the cap hits and the interrupted trials (left out of every statistic).
fn cells_markdown(all: &[Group], scenes: &[String], configurations: &[&str]) -> String {
    let mut out = String::from("Trials per cell: solved / run (cap hits, `+k` interrupted and left out):\n\n");
    let mut header = vec!["scene".to_string()];
    header.extend(configurations.iter().map(|c| format!("`{c}`")));
    let _ = writeln!(out, "| {} |", header.join(" | "));
    let _ = writeln!(out, "| :-- |{}", " --: |".repeat(configurations.len()));
    for scene in scenes {
        let mut row = vec![format!("`{scene}`")];
        for &configuration in configurations {
            let cell = match all.iter().find(|g| &g.scene == scene && g.configuration == configuration) {
                None => "—".to_string(),
                Some(g) => {
                    let mut cell = format!("{} / {}", g.solved(), g.n());
                    if g.cap_hits() > 0 {
                        cell.push_str(&format!(" ({} capped)", g.cap_hits()));
                    }
                    if g.interrupted > 0 {
                        cell.push_str(&format!(" +{}", g.interrupted));
                    }
                    cell
                }
            };
            row.push(cell);
        }
        let _ = writeln!(out, "| {} |", row.join(" | "));
    }
    out.push('\n');
    out
}

/// `v` with `digits` significant digits, without an exponent for everyday magnitudes.
pub fn sig(v: f64, digits: usize) -> String {
    if v == 0.0 || !v.is_finite() {
        return format!("{v}");
    }
    let mag = v.abs().log10().floor() as i32;
    let decimals = (digits as i32 - 1 - mag).max(0) as usize;
    format!("{v:.decimals$}")
}

/// A median of counts: whole, or with one decimal when it falls between two counts.
fn count(v: f64) -> String {
    if v.fract() == 0.0 {
        format!("{v:.0}")
    } else {
        format!("{v:.1}")
    }
}

/// The budgets of a scene's columns: those of `budgets` within the scene's largest iteration
/// budget, plus that largest budget when it is not among them.
fn scene_budgets(budgets: &[u64], max_iterations: u64) -> Vec<u64> {
    let mut b: Vec<u64> = budgets.iter().copied().filter(|&k| k <= max_iterations).collect();
    if !b.contains(&max_iterations) && max_iterations > 0 {
        b.push(max_iterations);
    }
    b.sort_unstable();
    b.dedup();
    b
}

/// The caps the records ran with, e.g. `, time cap 120 s, step cap 10000000 MuJoCo steps`
/// (`cap hit` counts the trials they stopped); empty when there were none.
fn caps_text(records: &[&TrialRecord]) -> String {
    let mut time: Vec<f64> = records.iter().map(|r| r.time_cap_s).filter(|&t| t > 0.0).collect();
    time.sort_by(f64::total_cmp);
    time.dedup();
    let mut steps: Vec<u64> = records.iter().map(|r| r.step_cap).filter(|&s| s > 0).collect();
    steps.sort_unstable();
    steps.dedup();
    let mut out = String::new();
    if !time.is_empty() {
        out.push_str(&format!(", time cap {} s", time.iter().map(f64::to_string).collect::<Vec<_>>().join(" s / ")));
    }
    if !steps.is_empty() {
        out.push_str(&format!(", step cap {} MuJoCo steps", steps.iter().map(u64::to_string).collect::<Vec<_>>().join(" / ")));
    }
    out
}

/// A Markdown summary: per scene a table with one row per configuration — trials, success
/// rate within each iteration budget `budgets` (those within the scene's largest budget, plus
/// that budget) as `rate [low, high]` (95 % Wilson), median time to solution among solved
/// trials, plan actions and motion time after shortcutting (median and quartiles), median
/// physics share and time-cap hits —
/// then the censored median-time ratios of the first configuration (in
/// [`CONFIGURATION_ORDER`]) to each other one.
pub fn summary_markdown(records: &[TrialRecord], budgets: &[u64]) -> String {
    let mut out = String::new();
    let all = groups(records);
    if all.is_empty() {
        return "No benchmark records.\n".into();
    }
    if scenes(records).len() > 1 {
        out.push_str(&headline_markdown(records));
    }
    for scene in scenes(records) {
        let gs: Vec<&Group> = all.iter().filter(|g| g.scene == scene).collect();
        let max_it = gs.iter().map(|g| g.max_iterations()).max().unwrap_or(0);
        let cols = scene_budgets(budgets, max_it);
        let total: u64 = gs.iter().map(|g| g.n()).sum();
        let _ = writeln!(out, "## Scene `{scene}`\n");
        let caps = caps_text(&records.iter().filter(|r| r.scene == scene).collect::<Vec<_>>());
        let _ = writeln!(out, "{} configurations, {} trials in all (per configuration: the `trials` column), iteration budget {}{caps}.\n", gs.len(), total, max_it);
        let mut physics: Vec<&str> = records.iter().filter(|r| r.scene == scene && !r.physics.is_empty()).map(|r| r.physics.as_str()).collect();
        physics.sort_unstable();
        physics.dedup();
        if !physics.is_empty() {
            let list: Vec<String> = physics.iter().map(|p| format!("`{p}`")).collect();
            let _ = writeln!(out, "Physics flags: {}.\n", list.join(", "));
        }
        let mut header = vec!["configuration".to_string(), "trials".into()];
        header.extend(cols.iter().map(|k| format!("success ≤ {k} it.")));
        header.extend(["median time to solution (s)", "plan actions", "plan motion time (s)", "median physics share", "cap hit"].map(String::from));
        let _ = writeln!(out, "| {} |", header.join(" | "));
        let align: Vec<&str> = header.iter().enumerate().map(|(i, _)| if i == 0 { ":--" } else { "--:" }).collect();
        let _ = writeln!(out, "| {} |", align.join(" | "));
        for g in &gs {
            let mut row = vec![format!("`{}`", g.configuration)];
            row.push(if g.interrupted > 0 { format!("{} (+{} interrupted)", g.n(), g.interrupted) } else { g.n().to_string() });
            for &k in &cols {
                row.push(if g.n() == 0 || g.max_iterations() < k { "—".into() } else { g.success_at_iterations(k).to_string() });
            }
            row.push(match g.median_time_to_solution() {
                Some(t) => format!("{} ({}/{} solved)", sig(t, 3), g.solved(), g.n()),
                None => "—".into(),
            });
            row.push(quartile_cell(g, PlanMeasure::Actions));
            row.push(quartile_cell(g, PlanMeasure::MotionTime));
            row.push(g.median_physics_share().map(|v| format!("{v:.2}")).unwrap_or_else(|| "—".into()));
            row.push(g.cap_hits().to_string());
            let _ = writeln!(out, "| {} |", row.join(" | "));
        }
        let _ = writeln!(
            out,
            "\nSuccess: fraction of the trials whose first solution came within the budget, with its 95 % Wilson interval; trials stopped by a cap count as failures, interrupted unsolved trials are left out. The median time is over solved trials; plan actions and motion time (push and settle, after shortcutting) are `median [first quartile, third quartile]` over solved trials.\n"
        );
        if gs.len() >= 2 {
            let _ = writeln!(out, "Ratios of censored median times to solution (unsolved trials count as slower than any solved one; the median is the time by which half of the trials had solved):\n");
            for g in &gs[1..] {
                if let Some(r) = median_time_ratio(records, &scene, &gs[0].configuration, &g.configuration) {
                    let _ = writeln!(out, "- {r}");
                }
            }
            out.push('\n');
        }
    }
    out
}

/// What [`write_report`] wrote, and the summary's text.
pub struct Report {
    pub summary: String,
    /// Every file written (summary.md, the plots, the OMPL logs' folder, records.csv).
    pub files: Vec<PathBuf>,
}

/// Writes the report of `records` into `out_dir` (created if missing): `summary.md`
/// ([`summary_markdown`] at `budgets`), a success plot per scene against iterations and seconds
/// (`SCENE-iterations.png`/`.svg`, `SCENE-seconds.*`), OMPL logs under `ompl/` (with `meta`),
/// and all records as `records.csv`.
///
/// # Errors
/// The path that could not be written, with what went wrong.
pub fn write_report(records: &[TrialRecord], budgets: &[u64], out_dir: &Path, meta: &ompl_log::OmplLogMeta) -> Result<Report, (PathBuf, String)> {
    std::fs::create_dir_all(out_dir).map_err(|e| (out_dir.to_path_buf(), e.to_string()))?;
    let mut files = Vec::new();
    let summary = summary_markdown(records, budgets);
    let summary_path = out_dir.join("summary.md");
    std::fs::write(&summary_path, &summary).map_err(|e| (summary_path.clone(), e.to_string()))?;
    files.push(summary_path);
    for scene in scenes(records) {
        for (axis, tag) in [(plot::Axis::Iterations, "iterations"), (plot::Axis::Seconds, "seconds")] {
            for ext in ["png", "svg"] {
                let out = out_dir.join(format!("{scene}-{tag}.{ext}"));
                plot::success_plot(records, &scene, axis, &out).map_err(|e| (out.clone(), e.to_string()))?;
                files.push(out);
            }
        }
    }
    let ompl = out_dir.join("ompl");
    ompl_log::write_ompl_logs(records, &ompl, meta).map_err(|e| (out_dir.to_path_buf(), e.to_string()))?;
    files.push(ompl);
    let csv = out_dir.join("records.csv");
    crate::bench::io::write_records(&csv, records).map_err(|e| (csv.clone(), e.to_string()))?;
    files.push(csv);
    Ok(Report { summary, files })
}

#[cfg(test)]
pub(crate) mod tests {
    use super::*;
    use crate::bench::io::tests::sample;

    #[test]
    fn quartiles_interpolate_between_order_statistics() {
        assert_eq!(quartiles([4.0, 1.0, 3.0, 2.0, 5.0]), Some((2.0, 3.0, 4.0)));
        assert_eq!(quartiles([1.0, 2.0, 3.0, 4.0]), Some((1.75, 2.5, 3.25)));
        assert_eq!(quartiles([7.0]), Some((7.0, 7.0, 7.0)));
        assert_eq!(quartiles(Vec::<f64>::new()), None);
        let v = [3.0, 9.0, 1.0, 4.0];
        assert_eq!(quartiles(v).map(|q| q.1), median(v));
    }

    #[test]
    fn plan_quality_table_shows_medians_and_quartiles_of_solved_trials() {
        let mut records = Vec::new();
        for (i, actions) in [10u64, 12, 14].into_iter().enumerate() {
            let mut r = trial("slalom", "slice-rrt:learned", i as u32, Some(100));
            r.plan_actions = actions;
            r.plan_duration = actions as f64 * 0.5;
            r.plan_actions_before_shortcut = 50;
            r.plan_duration_before_shortcut = 30.0;
            r.first_solution_mj_steps = Some(1000);
            r.mj_steps = 1500;
            records.push(r);
        }
        records.push(trial("slalom", "slice-rrt:learned", 3, None)); // unsolved: left out
        records.push(trial("slalom", "slice-rrt:simple", 0, Some(200)));
        let all = groups(&records);
        let text = plan_quality_markdown(&all, &["slalom".to_string()], &["slice-rrt:learned", "slice-rrt:simple"]);
        assert!(text.contains("| `slalom` | `slice-rrt:learned` | 12 [11, 13] | 6.00 [5.50, 6.50] | 50 [50, 50] | 30.0 [30.0, 30.0] | 0.50 [0.50, 0.50] |"), "{text}");
        assert!(text.contains("| `slalom` | `slice-rrt:simple` |"), "{text}");
    }

    /// A trial solved at `iteration` (time = iteration / 1000 s), or unsolved when `None`.
    pub(crate) fn trial(scene: &str, configuration: &str, trial: u32, iteration: Option<u64>) -> TrialRecord {
        let mut r = sample(scene, configuration, trial);
        r.max_iterations = 10_000;
        r.first_solution_iteration = iteration;
        r.first_solution_time_s = iteration.map(|i| i as f64 / 1000.0);
        r.solved = iteration.is_some();
        r.exit_reason = if r.solved { ExitReason::Solved } else { ExitReason::Iterations };
        r.iterations = iteration.unwrap_or(10_000);
        r.planning_time_s = r.iterations as f64 / 1000.0;
        r.physics_time_s = r.planning_time_s;
        r.first_solution_mj_steps = iteration.map(|i| i * 100);
        r.mj_steps = r.iterations * 100;
        r.plan_actions = 5 + trial as u64;
        r.physics_share = 0.5 + 0.1 * (trial % 5) as f64;
        r
    }

    fn set(scene: &str, configuration: &str, its: &[Option<u64>]) -> Vec<TrialRecord> {
        its.iter().enumerate().map(|(i, &it)| trial(scene, configuration, i as u32, it)).collect()
    }

    #[test]
    fn a_time_curve_ends_where_the_groups_last_trial_ended() {
        // rrt: two unsolved trials that ran out of iterations after 3 s, one solved at 1.2 s,
        // under a 300 s time cap; slice-rrt ran one trial to the cap.
        let mut records = set("s", "rrt", &[None, Some(1200), None]);
        for r in records.iter_mut().filter(|r| !r.solved) {
            r.planning_time_s = 3.0;
        }
        let mut capped = trial("s", "slice-rrt:simple", 0, None);
        capped.planning_time_s = 300.0;
        capped.exit_reason = ExitReason::TimeLimit;
        records.push(capped);
        let groups = scene_groups(&records, "s");
        let rrt = groups.iter().find(|g| g.configuration == "rrt").unwrap();
        assert_eq!(rrt.observed_time(), 3.0);
        let xmax = groups.iter().map(|g| g.time_extent()).fold(0.0, f64::max);
        assert_eq!(xmax, 600.0, "the axis still runs to the largest time cap");
        let curve = rrt.time_curve(rrt.observed_time().min(xmax));
        assert_eq!(curve.last().unwrap().x, 3.0);
        assert_eq!(curve.last().unwrap().rate.successes, 1);
    }

    #[test]
    fn success_counts_first_solutions_within_the_budget() {
        let rs = set("s", "rrt", &[Some(100), Some(500), Some(500), None, Some(9000)]);
        let g = &groups(&rs)[0];
        assert_eq!(g.n(), 5);
        assert_eq!(g.success_at_iterations(99).successes, 0);
        assert_eq!(g.success_at_iterations(100).successes, 1);
        assert_eq!(g.success_at_iterations(500).successes, 3);
        assert_eq!(g.success_at_iterations(10_000), Rate::new(4, 5));
        assert_eq!(g.success_at_time(0.5).successes, 3);
        assert_eq!(g.success_at_time(0.4999).successes, 1);
        let r = g.success_at_iterations(500);
        assert_eq!((r.low, r.high), wilson95(3, 5));
        assert_eq!(r.to_string(), format!("0.60 [{:.2}, {:.2}]", r.low, r.high));
    }

    #[test]
    fn curves_step_at_solutions() {
        let rs = set("s", "rrt", &[Some(100), Some(500), Some(500), None]);
        let g = &groups(&rs)[0];
        let c = g.iteration_curve();
        let xs: Vec<f64> = c.iter().map(|p| p.x).collect();
        let ss: Vec<u64> = c.iter().map(|p| p.rate.successes).collect();
        assert_eq!(xs, [0.0, 100.0, 500.0, 10_000.0]);
        assert_eq!(ss, [0, 1, 3, 3]);
        assert!(c.iter().all(|p| p.rate.n == 4));
        let t = g.time_curve(2.0);
        assert_eq!(t.iter().map(|p| p.x).collect::<Vec<_>>(), [0.0, 0.1, 0.5, 2.0]);
        // A curve never falls.
        assert!(c.windows(2).all(|w| w[1].rate.rate >= w[0].rate.rate));
    }

    #[test]
    fn the_scene_line_names_each_distinct_cap_once_and_no_cap_as_nothing() {
        let mut rs = set("s", "rrt", &[Some(100), None, None, None]);
        rs[0].time_cap_s = 0.0;
        rs[1].time_cap_s = 120.0;
        rs[2].time_cap_s = 120.0;
        rs[3].time_cap_s = 60.0;
        rs[0].step_cap = 0;
        rs[1].step_cap = 0;
        rs[2].step_cap = 5_000_000;
        rs[3].step_cap = 5_000_000;
        let refs: Vec<&TrialRecord> = rs.iter().collect();
        assert_eq!(caps_text(&refs), ", time cap 60 s / 120 s, step cap 5000000 MuJoCo steps");
        let uncapped: Vec<&TrialRecord> = refs[..1].to_vec();
        assert_eq!(caps_text(&uncapped), "");
    }

    #[test]
    fn medians_and_interrupted_and_time_caps() {
        let mut rs = set("s", "slice-rrt:learned", &[Some(1000), Some(3000), None, Some(2000)]);
        let mut capped = trial("s", "slice-rrt:learned", 4, None);
        capped.exit_reason = ExitReason::TimeLimit;
        rs.push(capped);
        let mut cut = trial("s", "slice-rrt:learned", 5, None);
        cut.exit_reason = ExitReason::Interrupted;
        rs.push(cut);
        let g = &groups(&rs)[0];
        assert_eq!((g.n(), g.interrupted, g.solved(), g.cap_hits()), (5, 1, 3, 1));
        assert_eq!(g.median_time_to_solution(), Some(2.0));
        // 3 of 5 solved: the 3rd smallest time.
        assert_eq!(g.censored_median_time(), Some(3.0));
        assert_eq!(g.plan_quartiles(PlanMeasure::Actions).map(|q| q.1), Some(6.0)); // 5, 6, 8
        assert_eq!(g.median_physics_share(), Some(0.5 + 0.1 * 2.0));
        assert_eq!(g.exit_reasons(), "solved 3, iterations 1, time_limit 1");
        assert_eq!(median([4.0, 1.0, 3.0, 2.0]), Some(2.5));
        assert_eq!(median([]), None);
    }

    #[test]
    fn censored_median_needs_half_solved() {
        let g4 = set("s", "rrt", &[Some(1000), Some(4000), None, None]);
        assert_eq!(groups(&g4)[0].censored_median_time(), Some(4.0));
        let g5 = set("s", "rrt", &[Some(1000), Some(4000), None, None, None]);
        assert_eq!(groups(&g5)[0].censored_median_time(), None);
    }

    #[test]
    fn ratio_of_medians() {
        let mut rs = set("s", "slice-rrt:learned", &[Some(1000), Some(2000), Some(3000)]);
        rs.extend(set("s", "hybrid-rrt:simple", &[Some(4000), Some(8000), None]));
        rs.extend(set("s", "rrt", &[Some(4000), None, None]));
        let r = median_time_ratio(&rs, "s", "slice-rrt:learned", "hybrid-rrt:simple").unwrap();
        assert_eq!((r.a_median, r.b_median), (Some(2.0), Some(8.0)));
        assert_eq!(r.ratio, Some(0.25));
        assert_eq!(r.to_string(), "slice-rrt:learned / hybrid-rrt:simple: censored median time to solution 2.00 s / 8.00 s = 0.250");
        let r = median_time_ratio(&rs, "s", "slice-rrt:learned", "rrt").unwrap();
        assert_eq!(r.ratio, None);
        // rrt's two unsolved trials ran 10 s each (10,000 iterations at 1 ms): its median is beyond.
        assert_eq!((r.b_median_at_least, r.ratio_below), (Some(10.0), Some(0.2)));
        assert_eq!(
            r.to_string(),
            "slice-rrt:learned / rrt: censored median time to solution 2.00 s / more than 10.0 s = below 0.200 (rrt solved 1 of 3; its median is beyond its shortest unsolved run)"
        );
        let r = median_time_ratio(&rs, "s", "rrt", "slice-rrt:learned").unwrap();
        assert_eq!((r.ratio, r.ratio_below), (None, None));
        assert!(r.to_string().contains("undefined (rrt solved 1 of 3;"), "{r}");
        assert!(median_time_ratio(&rs, "s", "slice-rrt:learned", "nope").is_none());
        assert!(median_time_ratio(&rs, "other", "slice-rrt:learned", "rrt").is_none());
    }

    #[test]
    fn markdown_table() {
        let mut rs = set("slalom", "rrt", &[Some(6000), None]);
        rs.extend(set("slalom", "slice-rrt:learned", &[Some(800), Some(4000)]));
        rs.extend(set("abc", "rrt", &[None, None]));
        for r in rs.iter_mut().filter(|r| r.scene == "abc") {
            r.max_iterations = 2000;
        }
        let md = summary_markdown(&rs, &[1000, 5000, 10_000, 20_000]);
        // Scenes alphabetically; abc gets only the 1000 column plus its own budget 2000.
        let abc = md.find("## Scene `abc`").unwrap();
        let slalom = md.find("## Scene `slalom`").unwrap();
        assert!(abc < slalom);
        assert!(md[abc..slalom].contains("| configuration | trials | success ≤ 1000 it. | success ≤ 2000 it. | median time"), "{md}");
        assert!(md[abc..slalom].contains("| `rrt` | 2 | 0.00 [0.00, 0.66] | 0.00 [0.00, 0.66] | — | — | — | 0.55 | 0 |"), "{md}");
        let s = &md[slalom..];
        assert!(s.contains("success ≤ 1000 it. | success ≤ 5000 it. | success ≤ 10000 it. | median"), "{md}");
        assert!(!s.contains("20000"));
        // slice-rrt:learned is listed first.
        let learned = s.find("| `slice-rrt:learned` | 2 | 0.50 [0.09, 0.91] | 1.00 [0.34, 1.00] | 1.00 [0.34, 1.00] | 2.40 (2/2 solved) | 5.5 [5.2, 5.8] | 4.25 [4.25, 4.25] | 0.55 | 0 |");
        let rrt = s.find("| `rrt` | 2 | 0.00 [0.00, 0.66] | 0.00 [0.00, 0.66] | 0.50 [0.09, 0.91] | 6.00 (1/2 solved) | 5 [5, 5] | 4.25 [4.25, 4.25] | 0.55 | 0 |");
        assert!(learned.is_some() && rrt.is_some() && learned < rrt, "{md}");
        assert!(s.contains("- slice-rrt:learned / rrt: censored median time to solution 0.800 s / 6.00 s = 0.133"), "{md}");
        assert_eq!(summary_markdown(&[], &[1000]), "No benchmark records.\n");
        assert!(!md.contains("Physics flags"));
        let mut slow = rs.clone();
        slow[0].physics = "--rest-velocity 0.005".into();
        assert!(summary_markdown(&slow, &[1000]).contains("Physics flags: `--rest-velocity 0.005`.\n"));
    }

    #[test]
    fn the_lower_bound_is_the_shortest_unsolved_run() {
        let mut rs = set("s", "rrt", &[Some(1000), None, None]);
        rs[1].planning_time_s = 7.5;
        rs[2].exit_reason = ExitReason::TimeLimit;
        rs[2].planning_time_s = 120.0;
        assert_eq!(groups(&rs)[0].censored_median_lower_bound(Cost::Seconds), Some(7.5));
        let solved = set("s", "rrt", &[Some(1000), Some(2000), None]);
        assert_eq!(groups(&solved)[0].censored_median_lower_bound(Cost::Seconds), None);
    }

    #[test]
    fn headline_table_over_scenes() {
        let mut rs = set("slalom", "slice-rrt:learned", &[Some(1000), Some(2000), Some(3000)]);
        rs.extend(set("slalom", "hybrid-rrt:simple", &[Some(4000), Some(8000), None]));
        rs.extend(set("slalom", "slice-rrt:simple", &[Some(1000), Some(1000), Some(1000)]));
        rs.extend(set("dual", "slice-rrt:learned", &[Some(1000), Some(2000), None]));
        rs.extend(set("dual", "hybrid-rrt:simple", &[None, None, Some(500)]));
        rs.extend(set("dual", "slice-rrt:simple", &[None, None, None]));
        let h = headline_markdown(&rs);
        assert!(h.starts_with("## Headline: `slice-rrt:learned` against each configuration\n"), "{h}");
        assert!(h.contains("| scene | vs `slice-rrt:simple` | vs `hybrid-rrt:simple` |\n| :-- | --: | --: |\n"), "{h}");
        // dual: simple never solved (bound 10 s), hybrid solved 1 of 3 (bound 10 s); median 2 s.
        // Steps are 100 per iteration and seconds 1 ms: both tables have the same rows.
        let time_table = h.find("Wall-clock time to solution:").unwrap();
        let steps_table = h.find("MuJoCo steps to solution").unwrap();
        for part in [&h[time_table..steps_table], &h[steps_table..]] {
            assert!(part.contains("| `dual` | < 0.20 (> 5.0x less) | < 0.20 (> 5.0x less) |"), "{h}");
            assert!(part.contains("| `slalom` | 2.00 (2.0x more) | 0.25 (4.0x less) |"), "{h}");
        }
        // Records without step counts at the first solution: n/a in the steps table only.
        let mut old = rs.clone();
        for r in &mut old {
            r.first_solution_mj_steps = None;
        }
        let h = headline_markdown(&old);
        let (time_table, steps_table) = (h.find("Wall-clock time to solution:").unwrap(), h.find("MuJoCo steps to solution").unwrap());
        assert!(!h[time_table..steps_table].contains("n/a") && h[steps_table..].contains("| `slalom` | n/a | n/a |"), "{h}");
        let r = median_ratio(&old, "slalom", "slice-rrt:learned", "hybrid-rrt:simple", Cost::MujocoSteps).unwrap();
        assert_eq!(r.to_string(), "slice-rrt:learned / hybrid-rrt:simple: the records hold no MuJoCo steps to solution");
        let r = median_ratio(&rs, "slalom", "slice-rrt:learned", "hybrid-rrt:simple", Cost::MujocoSteps).unwrap();
        assert_eq!(r.to_string(), "slice-rrt:learned / hybrid-rrt:simple: censored median MuJoCo steps to solution 200 k / 800 k = 0.250");
        // Same physics rates everywhere (100 steps per ms): no machine note. Three times the
        // rate for one configuration on one scene: its wall-clock cells are flagged, not its steps.
        assert!(!headline_markdown(&rs).contains('†'));
        let mut faster = rs.clone();
        for r in faster.iter_mut().filter(|r| r.scene == "slalom" && r.configuration == "hybrid-rrt:simple") {
            r.physics_time_s = r.mj_steps as f64 / 300_000.0;
        }
        let h = headline_markdown(&faster);
        let steps_table = h.find("MuJoCo steps to solution").unwrap();
        assert!(h[..steps_table].contains("| `slalom` | 2.00 (2.0x more) | 0.25 (4.0x less) † |"), "{h}");
        assert!(h[..steps_table].contains("`slalom` vs `hybrid-rrt:simple`: median 100 k against 300 k steps/s."), "{h}");
        assert!(!h[steps_table..].contains('†'), "{h}");
        // One configuration whose own trials ran at two rates: flagged by its quartiles, though
        // its median stays close to the other's.
        let mut mixed = rs.clone();
        let slalom_simple = mixed.iter_mut().filter(|r| r.scene == "slalom" && r.configuration == "slice-rrt:simple");
        for r in slalom_simple.take(1) {
            r.physics_time_s = r.mj_steps as f64 / 30_000.0;
        }
        let h = headline_markdown(&mixed);
        assert!(h.contains("| `slalom` | 2.00 (2.0x more) † | 0.25 (4.0x less) |"), "{h}");
        assert!(h.contains("`slalom` vs `slice-rrt:simple`: `slice-rrt:simple`'s own trials from 30.0 k to 100 k steps/s (quartiles)."), "{h}");
        // The cells table: solved / run, cap hits and interrupted trials, configurations in order.
        let mut cells = rs.clone();
        cells[5].exit_reason = ExitReason::StepLimit;
        let mut cut = trial("dual", "slice-rrt:simple", 3, None);
        cut.exit_reason = ExitReason::Interrupted;
        cells.push(cut);
        let h = headline_markdown(&cells);
        assert!(h.contains("| scene | `slice-rrt:learned` | `slice-rrt:simple` | `hybrid-rrt:simple` |\n"), "{h}");
        assert!(h.contains("| `dual` | 2 / 3 | 0 / 3 +1 | 1 / 3 |\n"), "{h}");
        assert!(h.contains("| `slalom` | 3 / 3 | 3 / 3 | 2 / 3 (1 capped) |\n"), "{h}");
        assert!(summary_markdown(&rs, &[1000]).starts_with("## Headline"));
        // One configuration, or one scene: no headline.
        assert_eq!(headline_markdown(&set("s", "rrt", &[Some(1)])), "");
        assert!(summary_markdown(&set("s", "rrt", &[Some(1)]), &[1000]).starts_with("## Scene"));
    }

    #[test]
    fn significant_digits() {
        assert_eq!(sig(0.012345, 3), "0.0123");
        assert_eq!(sig(12.345, 3), "12.3");
        assert_eq!(sig(12345.0, 3), "12345");
        assert_eq!(sig(1.0, 3), "1.00");
    }
}
