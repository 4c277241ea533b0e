//! Which part of a job this process runs: `--shard K/N`, or, when that flag is absent, the
//! Slurm job array this process is a task of.
//!
//! Precedence (`bench run` and `datagen` alike):
//! 1. `--shard K/N` (1 <= K <= N) always wins; the Slurm variables are then not read at all, so
//!    `--shard 1/1` runs everything even inside an array task.
//! 2. Otherwise, when `SLURM_ARRAY_TASK_ID` is set, the array: shard
//!    `(SLURM_ARRAY_TASK_ID - SLURM_ARRAY_TASK_MIN) / SLURM_ARRAY_TASK_STEP + 1` of
//!    `SLURM_ARRAY_TASK_COUNT`. Slurm 22.05 sets all five array variables (and
//!    `SLURM_ARRAY_TASK_MAX`) in every array task; arrays may start at any index (`--array=0-3`
//!    and `--array=1-4` both give shards 1/4..4/4) and have a step (`--array=2-8:3`). The array
//!    must be a regular range: a list with gaps (`--array=1,3,4`) is refused, since its tasks
//!    could not tell which shards are missing.
//! 3. Otherwise (no `SLURM_ARRAY_*` variable set) the whole job, shard 1/1.
//!
//! An empty variable counts as unset. A half-set environment (some array variables but not
//! `SLURM_ARRAY_TASK_ID`, or `SLURM_ARRAY_TASK_ID` without `SLURM_ARRAY_TASK_COUNT` or
//! `SLURM_ARRAY_TASK_MIN`) and a malformed value are errors naming the variable.

use std::fmt;

/// The variables read, in the order they are checked.
pub const SLURM_VARIABLES: [&str; 5] = ["SLURM_ARRAY_TASK_ID", "SLURM_ARRAY_TASK_COUNT", "SLURM_ARRAY_TASK_MIN", "SLURM_ARRAY_TASK_MAX", "SLURM_ARRAY_TASK_STEP"];

/// Shard `index` (0-based) of `count`.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct Shard {
    pub index: usize,
    pub count: usize,
}

impl Shard {
    pub const WHOLE: Shard = Shard { index: 0, count: 1 };

    pub fn is_whole(&self) -> bool {
        self.count == 1
    }

    /// The contiguous part `[lo, hi)` of `0..items` this shard takes when items are split into
    /// `count` runs as even as possible (the first `items % count` shards one longer).
    pub fn range(&self, items: usize) -> std::ops::Range<usize> {
        let (base, extra) = (items / self.count, items % self.count);
        let lo = self.index * base + self.index.min(extra);
        lo..lo + base + usize::from(self.index < extra)
    }
}

impl fmt::Display for Shard {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        write!(f, "{}/{}", self.index + 1, self.count)
    }
}

/// Where the shard came from.
#[derive(Clone, Debug, PartialEq, Eq)]
pub enum ShardSource {
    /// `--shard K/N`.
    Flag,
    /// The Slurm array task `task_id` of the array `min`-`max`:`step`.
    Slurm { task_id: u64, min: u64, max: u64, step: u64 },
    /// Neither: the whole job.
    Whole,
}

/// The shard this process runs and why.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct ShardChoice {
    pub shard: Shard,
    pub source: ShardSource,
}

impl fmt::Display for ShardChoice {
    /// `shard 2/4 from --shard`, `shard 2/4 from SLURM_ARRAY_TASK_ID=1 (array 0-3)`, `the whole job (no --shard, no Slurm array)`.
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match &self.source {
            ShardSource::Flag => write!(f, "shard {} from --shard", self.shard),
            ShardSource::Slurm { task_id, min, max, step } => {
                write!(f, "shard {} from SLURM_ARRAY_TASK_ID={task_id} (array {min}-{max}", self.shard)?;
                if *step != 1 {
                    write!(f, ":{step}")?;
                }
                write!(f, ")")
            }
            ShardSource::Whole => write!(f, "the whole job (no --shard, no Slurm array)"),
        }
    }
}

#[derive(Debug, Clone, PartialEq, Eq, thiserror::Error)]
#[non_exhaustive]
pub enum ShardError {
    #[error("--shard '{text}': expected K/N with 1 <= K <= N")]
    Flag { text: String },
    #[error("{name}='{value}': {message}; pass --shard K/N to choose the shard yourself")]
    Malformed { name: &'static str, value: String, message: String },
    #[error("{name} is not set but {present} is: a half-set Slurm array environment; pass --shard K/N, or unset the SLURM_ARRAY_* variables")]
    Missing { name: &'static str, present: &'static str },
    #[error("SLURM_ARRAY_TASK_MIN={min}, SLURM_ARRAY_TASK_MAX={max}, SLURM_ARRAY_TASK_STEP={step} and SLURM_ARRAY_TASK_COUNT={count} are not a regular range (an array with gaps, like --array=1,3,4?): submit --array=A-B[:S], or pass --shard K/N")]
    Irregular { min: u64, max: u64, step: u64, count: u64 },
}

/// Parses `--shard K/N` (1-based K).
///
/// # Errors
/// [`ShardError::Flag`] unless `1 <= K <= N`.
pub fn parse_flag(text: &str) -> Result<Shard, ShardError> {
    let bad = || ShardError::Flag { text: text.to_string() };
    let (k, n) = text.split_once('/').ok_or_else(bad)?;
    let (k, n): (usize, usize) = (k.trim().parse().map_err(|_| bad())?, n.trim().parse().map_err(|_| bad())?);
    if k == 0 || n == 0 || k > n {
        return Err(bad());
    }
    Ok(Shard { index: k - 1, count: n })
}

/// The shard, from the flag if given, else from the Slurm array variables `env` returns (an
/// empty value counts as unset), else the whole job. See the module documentation.
///
/// # Errors
/// A bad flag, or (without the flag) a half-set or malformed Slurm array environment.
pub fn resolve(flag: Option<&str>, env: impl Fn(&str) -> Option<String>) -> Result<ShardChoice, ShardError> {
    if let Some(text) = flag {
        return Ok(ShardChoice { shard: parse_flag(text)?, source: ShardSource::Flag });
    }
    let get = |name: &str| env(name).filter(|v| !v.trim().is_empty());
    let number = |name: &'static str| -> Result<Option<u64>, ShardError> {
        match get(name) {
            None => Ok(None),
            Some(v) => v.trim().parse::<u64>().map(Some).map_err(|_| ShardError::Malformed { name, value: v, message: "expected a non-negative integer".into() }),
        }
    };
    let Some(task_id) = number("SLURM_ARRAY_TASK_ID")? else {
        return match SLURM_VARIABLES[1..].iter().copied().find(|n| get(n).is_some()) {
            Some(present) => Err(ShardError::Missing { name: "SLURM_ARRAY_TASK_ID", present }),
            None => Ok(ShardChoice { shard: Shard::WHOLE, source: ShardSource::Whole }),
        };
    };
    let required = |name: &'static str| number(name)?.ok_or(ShardError::Missing { name, present: "SLURM_ARRAY_TASK_ID" });
    let count = required("SLURM_ARRAY_TASK_COUNT")?;
    let min = required("SLURM_ARRAY_TASK_MIN")?;
    let step = number("SLURM_ARRAY_TASK_STEP")?.unwrap_or(1);
    if count == 0 {
        return Err(ShardError::Malformed { name: "SLURM_ARRAY_TASK_COUNT", value: count.to_string(), message: "an array has at least one task".into() });
    }
    if step == 0 {
        return Err(ShardError::Malformed { name: "SLURM_ARRAY_TASK_STEP", value: step.to_string(), message: "the step is at least 1".into() });
    }
    let last = (count - 1).checked_mul(step).and_then(|d| d.checked_add(min));
    let max = number("SLURM_ARRAY_TASK_MAX")?.or(last).unwrap_or(u64::MAX);
    if last != Some(max) {
        return Err(ShardError::Irregular { min, max, step, count });
    }
    if task_id < min || task_id > max || (task_id - min) % step != 0 {
        return Err(ShardError::Malformed {
            name: "SLURM_ARRAY_TASK_ID",
            value: task_id.to_string(),
            message: format!("not a task of the array {min}-{max}:{step} (SLURM_ARRAY_TASK_MIN, _MAX, _STEP)"),
        });
    }
    let index = (task_id - min) / step;
    let too_big = |name: &'static str, v: u64| ShardError::Malformed { name, value: v.to_string(), message: "too large".into() };
    Ok(ShardChoice {
        shard: Shard { index: usize::try_from(index).map_err(|_| too_big("SLURM_ARRAY_TASK_ID", task_id))?, count: usize::try_from(count).map_err(|_| too_big("SLURM_ARRAY_TASK_COUNT", count))? },
        source: ShardSource::Slurm { task_id, min, max, step },
    })
}

/// [`resolve`] with this process's environment (a value that is not UTF-8 is malformed).
///
/// # Errors
/// As [`resolve`].
pub fn from_environment(flag: Option<&str>) -> Result<ShardChoice, ShardError> {
    resolve(flag, |name| std::env::var_os(name).map(|v| v.to_string_lossy().into_owned()))
}

#[cfg(test)]
mod tests {
    use super::*;

    fn env<'a>(vars: &'a [(&'a str, &'a str)]) -> impl Fn(&str) -> Option<String> + 'a {
        move |name| vars.iter().find(|(n, _)| *n == name).map(|(_, v)| v.to_string())
    }

    /// The variables Slurm 22.05 sets in task `id` of `--array=min-max:step` (as printed by a
    /// real array job; see tests/slurm.rs).
    fn array(id: u64, min: u64, max: u64, step: u64) -> Vec<(String, String)> {
        let count = (max - min) / step + 1;
        [("SLURM_ARRAY_TASK_ID", id), ("SLURM_ARRAY_TASK_COUNT", count), ("SLURM_ARRAY_TASK_MIN", min), ("SLURM_ARRAY_TASK_MAX", max), ("SLURM_ARRAY_TASK_STEP", step)]
            .iter()
            .map(|(n, v)| (n.to_string(), v.to_string()))
            .collect()
    }

    fn resolve_array(flag: Option<&str>, vars: &[(String, String)]) -> Result<ShardChoice, ShardError> {
        resolve(flag, |name| vars.iter().find(|(n, _)| n == name).map(|(_, v)| v.clone()))
    }

    #[test]
    fn no_flag_and_no_array_is_the_whole_job() {
        let c = resolve(None, env(&[("SLURM_JOB_ID", "7"), ("SLURM_ARRAY_TASK_ID", "")])).unwrap();
        assert_eq!(c, ShardChoice { shard: Shard::WHOLE, source: ShardSource::Whole });
    }

    #[test]
    fn the_flag_wins_over_the_array_even_a_broken_one() {
        let vars = array(2, 0, 3, 1);
        assert_eq!(resolve_array(Some("1/2"), &vars).unwrap(), ShardChoice { shard: Shard { index: 0, count: 2 }, source: ShardSource::Flag });
        assert_eq!(resolve(Some("1/1"), env(&[("SLURM_ARRAY_TASK_ID", "x")])).unwrap().shard, Shard::WHOLE);
        assert_eq!(resolve(Some("3/2"), env(&[])), Err(ShardError::Flag { text: "3/2".into() }));
        for bad in ["0/2", "half", "1/0", "/", "1/2/3"] {
            assert!(matches!(resolve(Some(bad), env(&[])), Err(ShardError::Flag { .. })), "{bad}");
        }
    }

    #[test]
    fn arrays_starting_at_zero_or_one_or_with_a_step_give_shards_one_to_n() {
        for (min, max, step) in [(0, 3, 1), (1, 4, 1), (2, 11, 3), (5, 5, 1)] {
            let count = ((max - min) / step + 1) as usize;
            let got: Vec<Shard> = (0..count as u64).map(|i| resolve_array(None, &array(min + i * step, min, max, step)).unwrap().shard).collect();
            let want: Vec<Shard> = (0..count).map(|index| Shard { index, count }).collect();
            assert_eq!(got, want, "--array={min}-{max}:{step}");
        }
        let c = resolve_array(None, &array(1, 0, 3, 1)).unwrap();
        assert_eq!(c.to_string(), "shard 2/4 from SLURM_ARRAY_TASK_ID=1 (array 0-3)");
        assert_eq!(resolve_array(None, &array(5, 2, 8, 3)).unwrap().to_string(), "shard 2/3 from SLURM_ARRAY_TASK_ID=5 (array 2-8:3)");
    }

    #[test]
    fn max_and_step_may_be_absent() {
        let c = resolve(None, env(&[("SLURM_ARRAY_TASK_ID", "3"), ("SLURM_ARRAY_TASK_COUNT", "4"), ("SLURM_ARRAY_TASK_MIN", "1")])).unwrap();
        assert_eq!(c.shard, Shard { index: 2, count: 4 });
    }

    #[test]
    fn a_half_set_environment_names_the_missing_variable() {
        let e = resolve(None, env(&[("SLURM_ARRAY_TASK_COUNT", "4")])).unwrap_err();
        assert_eq!(e, ShardError::Missing { name: "SLURM_ARRAY_TASK_ID", present: "SLURM_ARRAY_TASK_COUNT" });
        assert!(e.to_string().starts_with("SLURM_ARRAY_TASK_ID is not set but SLURM_ARRAY_TASK_COUNT is"), "{e}");
        let e = resolve(None, env(&[("SLURM_ARRAY_TASK_ID", "1"), ("SLURM_ARRAY_TASK_MIN", "0")])).unwrap_err();
        assert_eq!(e, ShardError::Missing { name: "SLURM_ARRAY_TASK_COUNT", present: "SLURM_ARRAY_TASK_ID" });
        let e = resolve(None, env(&[("SLURM_ARRAY_TASK_ID", "1"), ("SLURM_ARRAY_TASK_COUNT", "4")])).unwrap_err();
        assert_eq!(e, ShardError::Missing { name: "SLURM_ARRAY_TASK_MIN", present: "SLURM_ARRAY_TASK_ID" });
    }

    #[test]
    fn malformed_values_name_the_variable_and_the_value() {
        let mut vars = array(1, 0, 3, 1);
        vars[1].1 = "four".into();
        let e = resolve_array(None, &vars).unwrap_err();
        assert!(matches!(&e, ShardError::Malformed { name: "SLURM_ARRAY_TASK_COUNT", value, .. } if value == "four"), "{e:?}");
        assert!(e.to_string().starts_with("SLURM_ARRAY_TASK_COUNT='four': expected a non-negative integer"), "{e}");
        for (i, value) in [(0, "-1"), (0, "1.5"), (2, "0x1"), (4, "0")] {
            let mut vars = array(1, 0, 3, 1);
            vars[i].1 = value.into();
            let e = resolve_array(None, &vars).unwrap_err();
            assert!(e.to_string().contains(&vars[i].0), "{value}: {e}");
        }
        // A task id outside the array, or between its steps.
        let mut vars = array(1, 0, 3, 1);
        vars[0].1 = "7".into();
        assert!(matches!(resolve_array(None, &vars), Err(ShardError::Malformed { name: "SLURM_ARRAY_TASK_ID", .. })));
        let mut vars = array(5, 2, 8, 3);
        vars[0].1 = "4".into();
        assert!(matches!(resolve_array(None, &vars), Err(ShardError::Malformed { name: "SLURM_ARRAY_TASK_ID", .. })));
    }

    #[test]
    fn an_array_with_gaps_is_refused() {
        // --array=1,3,4 as Slurm 22.05 describes it: min 1, max 4, step 1, count 3.
        let vars = [("SLURM_ARRAY_TASK_ID", "3"), ("SLURM_ARRAY_TASK_COUNT", "3"), ("SLURM_ARRAY_TASK_MIN", "1"), ("SLURM_ARRAY_TASK_MAX", "4"), ("SLURM_ARRAY_TASK_STEP", "1")];
        let e = resolve(None, env(&vars)).unwrap_err();
        assert_eq!(e, ShardError::Irregular { min: 1, max: 4, step: 1, count: 3 });
    }

    #[test]
    fn ranges_split_items_into_contiguous_even_runs() {
        for (items, count) in [(10, 4), (3, 4), (8, 4), (1, 1), (0, 3)] {
            let ranges: Vec<_> = (0..count).map(|index| Shard { index, count }.range(items)).collect();
            assert_eq!(ranges.first().unwrap().start, 0);
            assert_eq!(ranges.last().unwrap().end, items);
            for w in ranges.windows(2) {
                assert_eq!(w[0].end, w[1].start);
            }
            let lens: Vec<usize> = ranges.iter().map(|r| r.len()).collect();
            assert!(lens.iter().max().unwrap() - lens.iter().min().unwrap() <= 1, "{lens:?}");
        }
        assert_eq!(Shard { index: 1, count: 4 }.range(10), 3..6);
    }
}
