//! Open-loop transfer of plans to other engines and contact models (`nudge bench transfer`, the
//! summary of `scripts/bench_crosscheck.sh`): per scene, plan engine and replay variant, the
//! fraction of solved plans that still transfer (every action valid in the replay and every
//! target in its goal at its end), with its 95 % Wilson interval.

use super::report::{median, Rate};
use serde::Deserialize;
use std::fmt::Write;
use std::path::Path;

/// One plan replayed one way (a line of `records.jsonl`).
#[derive(Clone, Debug, Deserialize, PartialEq)]
pub struct TransferRecord {
    /// The scene's name (its file stem).
    pub scene: String,
    pub plan_engine: String,
    pub seed: u64,
    /// The replay's name: `rapier`, `elliptic`, `condim4`, ... (its engine and flags are
    /// `against` and `physics`).
    pub variant: String,
    pub against: String,
    pub physics: String,
    pub plan_solved: bool,
    pub actions: usize,
    pub all_valid: bool,
    pub solved_against: bool,
    pub first_invalid: Option<usize>,
    pub first_target_divergence: Option<usize>,
    /// The largest distance of a target from the plan's rest position after any action, m.
    pub max_target_divergence_m: f64,
}

impl TransferRecord {
    /// The plan still works open loop there: every action valid and every target in its goal.
    pub fn transferred(&self) -> bool {
        self.plan_solved && self.all_valid && self.solved_against
    }
}

/// Reads JSON-lines records.
///
/// # Errors
/// The file cannot be read, or a line is not a record (naming the line).
pub fn read(path: &Path) -> Result<Vec<TransferRecord>, crate::Error> {
    let text = crate::files::read_text(path, "records", crate::files::MAX_PLAN_BYTES)?;
    let mut out = Vec::new();
    for (i, line) in text.lines().enumerate().filter(|(_, l)| !l.trim().is_empty()) {
        let r: TransferRecord = serde_json::from_str(line).map_err(|e| crate::Error::Io { path: path.to_path_buf(), message: format!("line {}: not a transfer record: {e}", i + 1) })?;
        out.push(r);
    }
    Ok(out)
}

/// The plans of one scene and plan engine, replayed one way.
#[derive(Clone, Debug, PartialEq)]
pub struct Cell {
    pub plans: usize,
    /// Among the solved plans: how many transferred.
    pub transfer: Rate,
    /// The median over the solved plans of their largest target divergence, m.
    pub median_divergence_m: Option<f64>,
}

fn cell(records: &[&TransferRecord]) -> Cell {
    let solved: Vec<&&TransferRecord> = records.iter().filter(|r| r.plan_solved).collect();
    Cell {
        plans: records.len(),
        transfer: Rate::new(solved.iter().filter(|r| r.transferred()).count() as u64, solved.len() as u64),
        median_divergence_m: median(solved.iter().map(|r| r.max_target_divergence_m)),
    }
}

/// Values in order of first appearance.
fn ordered<'a>(values: impl Iterator<Item = &'a str>) -> Vec<&'a str> {
    let mut out: Vec<&str> = Vec::new();
    for v in values {
        if !out.contains(&v) {
            out.push(v);
        }
    }
    out
}

/// The Markdown tables: per plan engine, one row per scene (and one for all of them pooled),
/// one column per variant; a cell is `transferred/solved rate [low, high]` (`-` without solved
/// plans), and a second table
/// gives the median largest target divergence.
pub fn markdown(records: &[TransferRecord]) -> String {
    let mut s = String::new();
    for engine in ordered(records.iter().map(|r| r.plan_engine.as_str())) {
        let mine: Vec<&TransferRecord> = records.iter().filter(|r| r.plan_engine == engine).collect();
        let variants = ordered(mine.iter().map(|r| r.variant.as_str()));
        let scenes = ordered(mine.iter().map(|r| r.scene.as_str()));
        // A variant's flags, or each scene's when they differ (friction +-20 % of each object's own).
        let replay = |v: &str| {
            let flags = ordered(mine.iter().filter(|r| r.variant == v).map(|r| r.physics.as_str()));
            let against = mine.iter().find(|r| r.variant == v).map_or("", |r| r.against.as_str());
            let one = |p: &str| if p.is_empty() { format!("`{against}`") } else { format!("`{against} {p}`") };
            match flags.as_slice() {
                [p] => one(p),
                many => many
                    .iter()
                    .map(|p| format!("{} ({})", one(p), ordered(mine.iter().filter(|r| r.variant == v && r.physics == *p).map(|r| r.scene.as_str())).join(", ")))
                    .collect::<Vec<_>>()
                    .join(", "),
            }
        };
        let _ = writeln!(s, "Plans made in {engine}, replayed open loop. A cell: plans that transfer (every action valid, every target in its goal) / plans solved in {engine}, the rate and its 95 % Wilson interval.\n");
        let _ = writeln!(s, "| scene | plans (solved) | {} |", variants.join(" | "));
        let _ = writeln!(s, "|---|---:|{}", "---:|".repeat(variants.len()));
        let mut rows: Vec<(String, Vec<&TransferRecord>)> = scenes.iter().map(|sc| (sc.to_string(), mine.iter().copied().filter(|r| r.scene == *sc).collect())).collect();
        if scenes.len() > 1 {
            rows.push(("all scenes".to_string(), mine.clone()));
        }
        let mut divergence = String::new();
        for (name, rs) in &rows {
            let cells: Vec<Cell> = variants.iter().map(|v| cell(&rs.iter().copied().filter(|r| r.variant == *v).collect::<Vec<_>>())).collect();
            let plans: usize = cells.first().map_or(0, |c| c.plans);
            let solved = cells.first().map_or(0, |c| c.transfer.n);
            let texts: Vec<String> = cells.iter().map(|c| if c.transfer.n == 0 { "-".to_string() } else { format!("{}/{} {}", c.transfer.successes, c.transfer.n, c.transfer) }).collect();
            let _ = writeln!(s, "| {name} | {plans} ({solved}) | {} |", texts.join(" | "));
            let cms: Vec<String> = cells.iter().map(|c| c.median_divergence_m.map_or("-".to_string(), |m| format!("{:.1}", 100.0 * m))).collect();
            let _ = writeln!(divergence, "| {name} | {} |", cms.join(" | "));
        }
        let _ = writeln!(s, "\nThe replays: {}.\n", variants.iter().map(|v| format!("{v} = {}", replay(v))).collect::<Vec<_>>().join("; "));
        let _ = writeln!(s, "Median over the solved plans of the largest distance of a target from the plan's rest position after any action (cm):\n");
        let _ = writeln!(s, "| scene | {} |", variants.join(" | "));
        let _ = writeln!(s, "|---|{}", "---:|".repeat(variants.len()));
        s.push_str(&divergence);
        s.push('\n');
    }
    s
}

#[cfg(test)]
mod tests {
    use super::*;

    fn record(scene: &str, engine: &str, seed: u64, variant: &str, solved: bool, valid: bool, there: bool, divergence: f64) -> TransferRecord {
        TransferRecord {
            scene: scene.into(),
            plan_engine: engine.into(),
            seed,
            variant: variant.into(),
            against: if variant == "rapier" { "rapier".into() } else { "mujoco".into() },
            physics: if variant == "elliptic" { "--cone elliptic".into() } else { String::new() },
            plan_solved: solved,
            actions: 5,
            all_valid: valid,
            solved_against: there,
            first_invalid: (!valid).then_some(2),
            first_target_divergence: None,
            max_target_divergence_m: divergence,
        }
    }

    #[test]
    fn transfer_counts_solved_plans_that_stay_valid_and_solve_and_the_table_has_wilson_intervals() {
        let rs = vec![
            record("slalom", "mujoco", 1, "rapier", true, true, true, 0.01),
            record("slalom", "mujoco", 2, "rapier", true, false, true, 0.30),
            record("slalom", "mujoco", 3, "rapier", false, true, true, 0.50),
            record("slalom", "mujoco", 1, "elliptic", true, true, true, 0.002),
            record("slalom", "mujoco", 2, "elliptic", true, true, true, 0.004),
            record("slalom", "mujoco", 3, "elliptic", false, true, false, 0.0),
            record("abc", "mujoco", 1, "rapier", true, true, false, 0.2),
            record("abc", "mujoco", 1, "elliptic", true, true, true, 0.01),
            record("slalom", "rapier", 1, "mujoco", true, true, true, 0.02),
        ];
        assert!(rs[0].transferred() && !rs[1].transferred() && !rs[2].transferred() && !rs[6].transferred());
        let c = cell(&rs.iter().filter(|r| r.scene == "slalom" && r.plan_engine == "mujoco" && r.variant == "rapier").collect::<Vec<_>>());
        assert_eq!((c.plans, c.transfer.successes, c.transfer.n), (3, 1, 2));
        assert_eq!(c.median_divergence_m, Some(0.155), "the unsolved plan's divergence is left out");
        let md = markdown(&rs);
        assert!(md.contains("Plans made in mujoco") && md.contains("Plans made in rapier"), "{md}");
        assert!(md.contains("| scene | plans (solved) | rapier | elliptic |"), "{md}");
        assert!(md.contains(&format!("| slalom | 3 (2) | 1/2 {} | 2/2 {} |", Rate::new(1, 2), Rate::new(2, 2))), "{md}");
        assert!(md.contains(&format!("| all scenes | 4 (3) | 1/3 {} | 3/3 {} |", Rate::new(1, 3), Rate::new(3, 3))), "{md}");
        assert!(md.contains("elliptic = `mujoco --cone elliptic`"), "{md}");
        assert!(md.contains("| slalom | 15.5 | 0.3 |"), "{md}");
        let mut none = rs.clone();
        none.push(record("dual", "mujoco", 1, "rapier", false, false, false, 0.0));
        none.push(record("dual", "mujoco", 1, "elliptic", false, false, false, 0.0));
        assert!(markdown(&none).contains("| dual | 1 (0) | - | - |"), "no solved plan, no rate");
        let mut per_scene = rs.clone();
        per_scene[6].physics = "--object-friction a=1".into();
        assert!(markdown(&per_scene).contains("rapier = `rapier` (slalom), `rapier --object-friction a=1` (abc)"), "{}", markdown(&per_scene));
    }
}
