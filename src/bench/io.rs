//! Reading and writing trial records: CSV and JSON lines, chosen by the file's extension.
//!
//! * CSV (`.csv`): RFC 4180 — a header of the [`TrialRecord`] field names in declaration order
//!   ([`CSV_FIELDS`]), one record per row, fields quoted only when they hold a comma, a quote or
//!   a line break; `first_solution_iteration` and `first_solution_time_s` are empty when `None`,
//!   booleans are `true`/`false`, `exit_reason` is snake case (`time_limit`), floats are
//!   written in their shortest round-trip form (`ryu`: reading them back gives the same bits).
//!   The `csv` crate reads and writes it, through the record's serde fields.
//!   Reading accepts the columns in any order but requires every field exactly once.
//! * JSON lines (`.jsonl`): one `serde_json` object per line; blank lines are skipped.
//!   [`append_jsonl`] appends one line and flushes it, so an interrupted benchmark keeps every
//!   finished trial. JSON has no NaN or infinity, so writing a record with a non-finite float
//!   is refused ([`RecordIoError::NonFinite`]) rather than silently written as `null`.
//!
//! [`merge`] combines record files: duplicates of a (scene, configuration, trial) key are fine
//! when identical, an error when two finished ones differ. A finished trial supersedes an
//! `interrupted` record of the same key (the trial was re-run after a Ctrl-C), and of two
//! interrupted records the later is kept.

use super::record::{ExitReason, TrialRecord};
use std::collections::BTreeMap;
use std::fs::OpenOptions;
use std::io::Write;
use std::path::{Path, PathBuf};

/// Why records could not be read, written or merged; every variant names the file.
#[derive(Debug, thiserror::Error)]
#[non_exhaustive]
pub enum RecordIoError {
    #[error("{path}: {source}")]
    Io { path: PathBuf, source: std::io::Error },
    #[error("{path}: unsupported record file (the extension must be .csv or .jsonl)")]
    UnsupportedExtension { path: PathBuf },
    #[error("{path}:{line}: {message}")]
    Parse { path: PathBuf, line: usize, message: String },
    #[error("{path}: record (scene {scene}, configuration {configuration}, trial {trial}): {field} is {value}, which JSON cannot hold")]
    NonFinite { path: PathBuf, scene: String, configuration: String, trial: u32, field: &'static str, value: f64 },
    #[error("{0}")]
    Conflict(Box<RecordConflict>),
}

/// Two different records of one (scene, configuration, trial), and where each was read.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
#[error(
    "conflicting records for (scene {scene}, configuration {configuration}, trial {trial}): {first_path}:{first_line} and {second_path}:{second_line} differ ({fields})"
)]
pub struct RecordConflict {
    pub scene: String,
    pub configuration: String,
    pub trial: u32,
    pub first_path: PathBuf,
    pub first_line: usize,
    pub second_path: PathBuf,
    pub second_line: usize,
    /// The fields that differ, comma-separated.
    pub fields: String,
}

/// The record file formats.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum RecordFormat {
    Csv,
    JsonLines,
}

impl RecordFormat {
    /// The format of `path` from its extension (case-insensitive): `.csv` or `.jsonl`.
    ///
    /// # Errors
    /// [`RecordIoError::UnsupportedExtension`] otherwise.
    pub fn of(path: &Path) -> Result<RecordFormat, RecordIoError> {
        match path.extension().and_then(|e| e.to_str()).map(str::to_ascii_lowercase).as_deref() {
            Some("csv") => Ok(RecordFormat::Csv),
            Some("jsonl") => Ok(RecordFormat::JsonLines),
            _ => Err(RecordIoError::UnsupportedExtension { path: path.into() }),
        }
    }
}

/// The [`TrialRecord`] field names in declaration order: the CSV header.
pub const CSV_FIELDS: [&str; 33] = [
    "scene",
    "configuration",
    "algorithm",
    "guidance",
    "trial",
    "seed",
    "max_iterations",
    "time_cap_s",
    "step_cap",
    "solved",
    "first_solution_iteration",
    "first_solution_time_s",
    "first_solution_mj_steps",
    "first_solution_propagations",
    "iterations",
    "propagations",
    "mj_steps",
    "nodes",
    "slices",
    "plan_actions_before_shortcut",
    "plan_actions",
    "plan_duration_before_shortcut",
    "plan_duration",
    "planning_time_s",
    "physics_time_s",
    "guidance_time_s",
    "physics_share",
    "exit_reason",
    "physics",
    "shortcut_wall_cap_hit",
    "first_solution_transfer_moves",
    "first_solution_transit_moves",
    "first_solution_random_moves",
];

/// Columns a CSV file may lack (written before they existed); they read as empty.
const OPTIONAL_CSV_FIELDS: [&str; 8] = [
    "step_cap",
    "first_solution_mj_steps",
    "first_solution_propagations",
    "physics",
    "shortcut_wall_cap_hit",
    "first_solution_transfer_moves",
    "first_solution_transit_moves",
    "first_solution_random_moves",
];

/// The float fields of a record, by name.
fn float_fields(r: &TrialRecord) -> [(&'static str, f64); 8] {
    [
        ("time_cap_s", r.time_cap_s),
        ("first_solution_time_s", r.first_solution_time_s.unwrap_or(0.0)),
        ("plan_duration_before_shortcut", r.plan_duration_before_shortcut),
        ("plan_duration", r.plan_duration),
        ("planning_time_s", r.planning_time_s),
        ("physics_time_s", r.physics_time_s),
        ("guidance_time_s", r.guidance_time_s),
        ("physics_share", r.physics_share),
    ]
}

/// Records as CSV text (header line, then one row per record, `\n` line ends), written by the
/// `csv` crate through the record's serde fields.
pub fn to_csv(records: &[TrialRecord]) -> String {
    let mut w = csv::WriterBuilder::new().has_headers(false).terminator(csv::Terminator::Any(b'\n')).from_writer(Vec::new());
    // The header is written even for no records (serde's header comes with the first row only).
    w.write_record(CSV_FIELDS).expect("writing to memory");
    for r in records {
        w.serialize(r).expect("a TrialRecord always serialises to CSV");
    }
    String::from_utf8(w.into_inner().expect("writing to memory")).expect("records are UTF-8")
}

/// Records with the (1-based) line each starts on.
pub type Located = Vec<(usize, TrialRecord)>;

/// Parses CSV text; `path` only names the source in errors.
///
/// # Errors
/// [`RecordIoError::Parse`] with the line for a missing, unknown or repeated column, a row
/// with the wrong number of fields or a value that does not parse.
pub fn parse_csv(text: &str, path: &Path) -> Result<Located, RecordIoError> {
    let err = |line: usize, message: String| RecordIoError::Parse { path: path.into(), line, message };
    // Lines from byte offsets (the csv reader's own line count skips blank lines); a row's
    // offset is where the reader started on it, before the blank lines ahead of it.
    let line_at = |p: Option<&csv::Position>| {
        let bytes = text.as_bytes();
        let mut at = p.map_or(0, |p| p.byte() as usize).min(bytes.len());
        while at < bytes.len() && matches!(bytes[at], b'\n' | b'\r') {
            at += 1;
        }
        bytes[..at].iter().filter(|&&b| b == b'\n').count() + 1
    };
    let line_of = |e: &csv::Error| line_at(e.position());
    if text.trim().is_empty() {
        return Err(err(1, "empty file: expected a header line".into()));
    }
    if let Some(at) = unterminated_quote(text) {
        return Err(err(text[..at].matches('\n').count() + 1, "unterminated quoted field".into()));
    }
    let mut reader = csv::ReaderBuilder::new().has_headers(true).from_reader(text.as_bytes());
    let header = reader.headers().map_err(|e| err(line_of(&e), csv_message(&e)))?.clone();
    let hline = line_at(header.position());
    for (i, h) in header.iter().enumerate() {
        if !CSV_FIELDS.contains(&h) {
            return Err(err(hline, format!("unknown column '{h}'")));
        }
        if header.iter().take(i).any(|g| g == h) {
            return Err(err(hline, format!("column '{h}' appears twice")));
        }
    }
    if let Some(missing) = CSV_FIELDS.iter().find(|f| !OPTIONAL_CSV_FIELDS.contains(f) && !header.iter().any(|h| h == **f)) {
        return Err(err(hline, format!("missing column '{missing}'")));
    }
    let mut out = Vec::new();
    for row in reader.records() {
        let row = row.map_err(|e| err(line_of(&e), csv_message(&e)))?;
        let line = line_at(row.position());
        let record: TrialRecord = row.deserialize(Some(&header)).map_err(|e| err(line, field_message(&e, &header, &row)))?;
        out.push((line, record));
    }
    Ok(out)
}

/// The byte offset of a quote that opens a field and is never closed (the csv reader takes
/// the rest of the file as that field): quotes pair up in valid CSV, `""` inside a quoted field
/// included.
fn unterminated_quote(text: &str) -> Option<usize> {
    let mut open = None;
    for (i, b) in text.bytes().enumerate() {
        if b == b'"' {
            open = if open.is_some() { None } else { Some(i) };
        }
    }
    open
}

/// What is wrong with a CSV row, in the words of the old reader (the line is added by the caller).
fn csv_message(e: &csv::Error) -> String {
    match e.kind() {
        csv::ErrorKind::UnequalLengths { expected_len, len, .. } => format!("{len} fields, the header has {expected_len}"),
        csv::ErrorKind::Utf8 { .. } => "not UTF-8".into(),
        _ => e.to_string(),
    }
}

/// A value that does not parse, named by its column: `trial = 'one': ...`.
fn field_message(e: &csv::Error, header: &csv::StringRecord, row: &csv::StringRecord) -> String {
    if let csv::ErrorKind::Deserialize { err, .. } = e.kind() {
        if let Some(i) = err.field() {
            let i = i as usize;
            let (name, value) = (header.get(i).unwrap_or("?"), row.get(i).unwrap_or(""));
            let why = err.kind().to_string();
            return format!("{name} = '{value}': {why}");
        }
        // An enum's unknown value comes without its field; exit_reason is the only enum.
        if let Some(i) = header.iter().position(|h| h == "exit_reason") {
            let value = row.get(i).unwrap_or("");
            if ExitReason::from_name(value).is_none() {
                return format!("exit_reason = '{value}': expected one of {}", ExitReason::ALL.map(ExitReason::name).join(", "));
            }
        }
        return err.to_string();
    }
    csv_message(e)
}

/// Parses JSON lines; `path` only names the source in errors. Blank lines are skipped.
///
/// # Errors
/// [`RecordIoError::Parse`] with the line of the first line that is not a record.
pub fn parse_jsonl(text: &str, path: &Path) -> Result<Located, RecordIoError> {
    let mut out = Vec::new();
    for (i, l) in text.lines().enumerate() {
        if l.trim().is_empty() {
            continue;
        }
        let r: TrialRecord = serde_json::from_str(l).map_err(|e| RecordIoError::Parse { path: path.into(), line: i + 1, message: e.to_string() })?;
        out.push((i + 1, r));
    }
    Ok(out)
}

fn read_text(path: &Path) -> Result<String, RecordIoError> {
    // Records of the largest studies are tens of MB; a device or pipe is no records file.
    crate::files::read_text(path, "records", 1 << 32).map_err(|e| match e {
        crate::files::FileError::Io { source, .. } => RecordIoError::Io { path: path.into(), source },
        other => RecordIoError::Io { path: path.into(), source: std::io::Error::other(other.to_string().trim_start_matches(&format!("{}: ", path.display())).to_string()) },
    })
}

/// The last line of a JSON-lines record file when it is torn: no newline after it and not a
/// record (a run killed while appending). Returns its line number and length in bytes.
pub fn torn_tail(path: &Path) -> Result<Option<(usize, usize)>, RecordIoError> {
    let text = read_text(path)?;
    if text.is_empty() || text.ends_with('\n') {
        return Ok(None);
    }
    let start = text.rfind('\n').map_or(0, |i| i + 1);
    let tail = &text[start..];
    if tail.trim().is_empty() || serde_json::from_str::<TrialRecord>(tail).is_ok() {
        return Ok(None);
    }
    Ok(Some((text[..start].lines().count() + 1, tail.len())))
}

/// Drops a torn last line ([`torn_tail`]) from a JSON-lines record file; returns what it dropped.
pub fn repair_torn_tail(path: &Path) -> Result<Option<(usize, usize)>, RecordIoError> {
    let Some((line, bytes)) = torn_tail(path)? else { return Ok(None) };
    let len = std::fs::metadata(path).map_err(|source| RecordIoError::Io { path: path.into(), source })?.len();
    let file = std::fs::OpenOptions::new().write(true).open(path).map_err(|source| RecordIoError::Io { path: path.into(), source })?;
    file.set_len(len - bytes as u64).map_err(|source| RecordIoError::Io { path: path.into(), source })?;
    Ok(Some((line, bytes)))
}

/// Reads a record file with the lines its records start on (format by extension).
///
/// # Errors
/// As [`read_records`].
pub fn read_located(path: &Path) -> Result<Located, RecordIoError> {
    let format = RecordFormat::of(path)?;
    let text = read_text(path)?;
    match format {
        RecordFormat::Csv => parse_csv(&text, path),
        RecordFormat::JsonLines => parse_jsonl(&text, path),
    }
}

/// Reads a `.csv` or `.jsonl` record file, in file order.
///
/// # Errors
/// [`RecordIoError::UnsupportedExtension`], [`RecordIoError::Io`] and [`RecordIoError::Parse`]
/// (with the line).
pub fn read_records(path: &Path) -> Result<Vec<TrialRecord>, RecordIoError> {
    Ok(read_located(path)?.into_iter().map(|(_, r)| r).collect())
}

fn check_finite(path: &Path, r: &TrialRecord) -> Result<(), RecordIoError> {
    match float_fields(r).into_iter().find(|(_, v)| !v.is_finite()) {
        None => Ok(()),
        Some((field, value)) => Err(RecordIoError::NonFinite {
            path: path.into(),
            scene: r.scene.clone(),
            configuration: r.configuration.clone(),
            trial: r.trial,
            field,
            value,
        }),
    }
}

/// One record as a JSON line (with the trailing `\n`).
fn json_line(r: &TrialRecord) -> String {
    let mut s = serde_json::to_string(r).expect("a TrialRecord always serialises");
    s.push('\n');
    s
}

/// Records as JSON lines text.
///
/// # Errors
/// [`RecordIoError::NonFinite`] (naming `path`) for a record with a NaN or infinite float.
pub fn to_jsonl(records: &[TrialRecord], path: &Path) -> Result<String, RecordIoError> {
    let mut out = String::new();
    for r in records {
        check_finite(path, r)?;
        out.push_str(&json_line(r));
    }
    Ok(out)
}

/// Writes records to a new (or truncated) `.csv` or `.jsonl` file.
///
/// # Errors
/// [`RecordIoError::UnsupportedExtension`], [`RecordIoError::NonFinite`] (JSON lines only) and
/// [`RecordIoError::Io`].
pub fn write_records(path: &Path, records: &[TrialRecord]) -> Result<(), RecordIoError> {
    let text = match RecordFormat::of(path)? {
        RecordFormat::Csv => to_csv(records),
        RecordFormat::JsonLines => to_jsonl(records, path)?,
    };
    std::fs::write(path, text).map_err(|source| RecordIoError::Io { path: path.into(), source })
}

/// Appends one record as a JSON line to `path` (created if missing) and flushes it to the
/// operating system, so the line survives the process being interrupted. The line goes out in
/// one `write_all`, so concurrent appenders holding the same lock never interleave.
///
/// # Errors
/// [`RecordIoError::NonFinite`] and [`RecordIoError::Io`].
pub fn append_jsonl(path: &Path, record: &TrialRecord) -> Result<(), RecordIoError> {
    check_finite(path, record)?;
    let io = |source| RecordIoError::Io { path: path.into(), source };
    let mut f = OpenOptions::new().create(true).append(true).open(path).map_err(io)?;
    f.write_all(json_line(record).as_bytes()).map_err(io)?;
    f.flush().map_err(io)?;
    f.sync_data().map_err(io)
}

/// The identity of a trial: (scene, configuration, trial).
pub type TrialKey = (String, String, u32);

pub fn key(r: &TrialRecord) -> TrialKey {
    (r.scene.clone(), r.configuration.clone(), r.trial)
}

/// Names of the fields two records differ in.
pub fn differing_fields(a: &TrialRecord, b: &TrialRecord) -> Vec<&'static str> {
    let (va, vb) = (serde_json::to_value(a).expect("a TrialRecord serialises"), serde_json::to_value(b).expect("a TrialRecord serialises"));
    CSV_FIELDS.into_iter().filter(|f| va.get(f) != vb.get(f)).collect()
}

/// Merges records from several sources (each a path, naming it in errors, and its located
/// records): de-duplicated by (scene, configuration, trial) and sorted by that key.
///
/// # Errors
/// [`RecordIoError::Conflict`] naming the key and both places when two finished records of a
/// key differ. An `interrupted` record yields to a finished one, and of two interrupted ones
/// the later is kept (a trial stopped twice before `--resume` finished it).
pub fn merge_located(sources: Vec<(PathBuf, Located)>) -> Result<Vec<TrialRecord>, RecordIoError> {
    let mut by_key: BTreeMap<TrialKey, (PathBuf, usize, TrialRecord)> = BTreeMap::new();
    for (path, records) in sources {
        for (line, r) in records {
            let k = key(&r);
            match by_key.get_mut(&k) {
                None => {
                    by_key.insert(k, (path.clone(), line, r));
                }
                Some((p0, l0, r0)) => {
                    if *r0 == r {
                        continue;
                    }
                    let interrupted = |x: &TrialRecord| x.exit_reason == ExitReason::Interrupted;
                    match (interrupted(r0), interrupted(&r)) {
                        // An interrupted record gives way to any later one.
                        (true, _) => {
                            (*p0, *l0, *r0) = (path.clone(), line, r);
                        }
                        (false, true) => {}
                        (false, false) => {
                            return Err(RecordIoError::Conflict(Box::new(RecordConflict {
                                fields: differing_fields(r0, &r).join(", "),
                                scene: k.0,
                                configuration: k.1,
                                trial: k.2,
                                first_path: p0.clone(),
                                first_line: *l0,
                                second_path: path.clone(),
                                second_line: line,
                            })))
                        }
                    }
                }
            }
        }
    }
    Ok(by_key.into_values().map(|(_, _, r)| r).collect())
}

/// Reads and merges record files (`.csv` and `.jsonl` may be mixed): see [`merge_located`].
///
/// # Errors
/// Any error of [`read_records`], and [`RecordIoError::Conflict`].
pub fn merge<P: AsRef<Path>>(inputs: &[P]) -> Result<Vec<TrialRecord>, RecordIoError> {
    let mut sources = Vec::with_capacity(inputs.len());
    for p in inputs {
        let p = p.as_ref();
        sources.push((p.to_path_buf(), read_located(p)?));
    }
    merge_located(sources)
}

/// Merges records already in memory (sources unnamed in conflict errors: `<memory>`).
///
/// # Errors
/// [`RecordIoError::Conflict`].
pub fn merge_records(records: impl IntoIterator<Item = TrialRecord>) -> Result<Vec<TrialRecord>, RecordIoError> {
    let located: Located = records.into_iter().enumerate().map(|(i, r)| (i + 1, r)).collect();
    merge_located(vec![(PathBuf::from("<memory>"), located)])
}

#[cfg(test)]
pub(crate) mod tests {
    use super::*;

    /// A record with every field distinct, for tests across the bench modules.
    pub(crate) fn sample(scene: &str, configuration: &str, trial: u32) -> TrialRecord {
        let (algorithm, guidance) = configuration.split_once(':').unwrap_or((configuration, "none"));
        TrialRecord {
            scene: scene.into(),
            configuration: configuration.into(),
            algorithm: algorithm.into(),
            guidance: guidance.into(),
            trial,
            seed: 0xDEAD_BEEF_0000_0000 + trial as u64,
            max_iterations: 10_000,
            time_cap_s: 600.0,
            step_cap: 25_000_000,
            solved: true,
            first_solution_iteration: Some(1234 + trial as u64),
            first_solution_time_s: Some(12.345678901234567),
            first_solution_mj_steps: Some(900_000),
            first_solution_propagations: Some(4000),
            iterations: 1234 + trial as u64,
            propagations: 5000,
            mj_steps: 1_000_000,
            nodes: 800,
            slices: 40,
            plan_actions_before_shortcut: 17,
            plan_actions: 9,
            plan_duration_before_shortcut: 8.5,
            plan_duration: 4.25,
            planning_time_s: 20.1,
            physics_time_s: 16.0,
            guidance_time_s: 0.1 + 0.2,
            physics_share: 0.8,
            exit_reason: ExitReason::Solved,
            physics: String::new(),
            shortcut_wall_cap_hit: true,
            first_solution_transfer_moves: Some(3),
            first_solution_transit_moves: Some(11),
            first_solution_random_moves: Some(1),
        }
    }

    fn unsolved(scene: &str, configuration: &str, trial: u32) -> TrialRecord {
        TrialRecord {
            solved: false,
            first_solution_iteration: None,
            first_solution_time_s: None,
            first_solution_mj_steps: None,
            first_solution_propagations: None,
            first_solution_transfer_moves: None,
            first_solution_transit_moves: None,
            first_solution_random_moves: None,
            iterations: 10_000,
            exit_reason: ExitReason::Iterations,
            ..sample(scene, configuration, trial)
        }
    }

    /// CSV text with only the columns `keep`, in that order (header and rows alike).
    fn columns(text: &str, keep: &[usize]) -> String {
        let mut reader = csv::ReaderBuilder::new().has_headers(false).from_reader(text.as_bytes());
        let mut w = csv::WriterBuilder::new().terminator(csv::Terminator::Any(b'\n')).from_writer(Vec::new());
        for row in reader.records() {
            let row = row.unwrap();
            w.write_record(keep.iter().map(|&i| &row[i])).unwrap();
        }
        String::from_utf8(w.into_inner().unwrap()).unwrap()
    }

    fn tmp(name: &str) -> PathBuf {
        let dir = std::env::temp_dir().join(format!("nudge-bench-io-{}", std::process::id()));
        std::fs::create_dir_all(&dir).unwrap();
        let p = dir.join(name);
        let _ = std::fs::remove_file(&p);
        p
    }

    #[test]
    fn csv_header_is_the_struct_fields_in_declaration_order() {
        let r = sample("s", "rrt", 0);
        let v = serde_json::to_value(&r).unwrap();
        assert_eq!(v.as_object().unwrap().len(), CSV_FIELDS.len(), "TrialRecord gained or lost a field");
        // serde_json writes struct fields in declaration order.
        let json = serde_json::to_string(&r).unwrap();
        let positions: Vec<usize> = CSV_FIELDS.iter().map(|f| json.find(&format!("\"{f}\":")).unwrap_or_else(|| panic!("no field {f}"))).collect();
        assert!(positions.windows(2).all(|w| w[0] < w[1]), "CSV_FIELDS out of declaration order");
        assert!(to_csv(&[]).starts_with("scene,configuration,algorithm,guidance,trial,seed,"));
    }

    #[test]
    fn csv_round_trip_is_exact_and_none_is_empty() {
        let mut weird = sample("a,b \"quoted\"", "slice-rrt:learned", 3);
        weird.guidance = "line\nbreak".into();
        weird.physics_share = 1.0 / 3.0;
        weird.time_cap_s = 1e-300;
        weird.physics = "--rest-velocity 0.005 --solref 0.02,1".into();
        let records = vec![sample("slalom", "slice-rrt:learned", 0), unsolved("slalom", "rrt", 1), weird];
        let text = to_csv(&records);
        let row = text.lines().nth(2).unwrap();
        assert!(row.contains(",false,,,,,10000,"), "None not empty: {row}");
        assert!(row.ends_with(",iterations,,true,,,"), "{row}");
        let back: Vec<TrialRecord> = parse_csv(&text, Path::new("x.csv")).unwrap().into_iter().map(|(_, r)| r).collect();
        assert_eq!(back, records);
        // CRLF line ends read the same.
        let crlf = text.replace('\n', "\r\n").replace("line\r\nbreak", "line\nbreak");
        let back: Vec<TrialRecord> = parse_csv(&crlf, Path::new("x.csv")).unwrap().into_iter().map(|(_, r)| r).collect();
        assert_eq!(back, records);
    }

    #[test]
    fn records_from_before_the_optional_fields_read_as_absent() {
        let r = TrialRecord {
            step_cap: 0,
            first_solution_mj_steps: None,
            first_solution_propagations: None,
            shortcut_wall_cap_hit: false,
            first_solution_transfer_moves: None,
            first_solution_transit_moves: None,
            first_solution_random_moves: None,
            ..sample("s", "rrt", 4)
        };
        let kept: Vec<usize> = (0..CSV_FIELDS.len()).filter(|&i| !OPTIONAL_CSV_FIELDS.contains(&CSV_FIELDS[i])).collect();
        let old_csv = columns(&to_csv(std::slice::from_ref(&r)), &kept);
        assert!(!old_csv.contains("physics,") && !old_csv.contains("mj_steps,first"), "{old_csv}");
        assert_eq!(parse_csv(&old_csv, Path::new("old.csv")).unwrap()[0].1, r);
        let mut json = serde_json::to_value(&r).unwrap();
        for f in OPTIONAL_CSV_FIELDS {
            json.as_object_mut().unwrap().remove(f);
        }
        assert_eq!(parse_jsonl(&json.to_string(), Path::new("old.jsonl")).unwrap()[0].1, r);
    }

    #[test]
    fn csv_columns_in_any_order() {
        let r = sample("s", "rrt", 2);
        let mut idx: Vec<usize> = (0..CSV_FIELDS.len()).collect();
        idx.reverse();
        let text = columns(&to_csv(std::slice::from_ref(&r)), &idx);
        assert_eq!(parse_csv(&text, Path::new("r.csv")).unwrap()[0].1, r);
    }

    #[test]
    fn csv_errors_name_file_and_line() {
        let good = to_csv(&[sample("s", "rrt", 0), sample("s", "rrt", 1)]);
        let bad = good.replace(",solved,,true,", ",exploded,,true,");
        let e = parse_csv(&bad, Path::new("runs.csv")).unwrap_err();
        assert!(matches!(e, RecordIoError::Parse { line: 2, .. }), "{e}");
        assert!(e.to_string().starts_with("runs.csv:2: exit_reason = 'exploded'"), "{e}");

        let mut lines: Vec<String> = good.lines().map(String::from).collect();
        lines[2] = lines[2].replacen(",1,", ",one,", 1);
        let e = parse_csv(&lines.join("\n"), Path::new("runs.csv")).unwrap_err();
        assert!(e.to_string().starts_with("runs.csv:3: trial = 'one'"), "{e}");

        let short = format!("{}\n\n{}\n", good.lines().next().unwrap(), "a,b,c");
        let e = parse_csv(&short, Path::new("runs.csv")).unwrap_err();
        assert!(e.to_string().starts_with("runs.csv:3: 3 fields, the header has 33"), "{e}");

        let e = parse_csv(&good.replacen("nodes", "knots", 1), Path::new("runs.csv")).unwrap_err();
        assert!(e.to_string().contains("runs.csv:1: unknown column 'knots'"), "{e}");
        let e = parse_csv(&good.replacen(",nodes", "", 1), Path::new("runs.csv")).unwrap_err();
        assert!(e.to_string().contains("missing column 'nodes'"), "{e}");
        let e = parse_csv("", Path::new("runs.csv")).unwrap_err();
        assert!(e.to_string().contains("empty file"), "{e}");
        let e = parse_csv("scene\n\"open", Path::new("runs.csv")).unwrap_err();
        assert!(e.to_string().contains("runs.csv:2: unterminated"), "{e}");
    }

    #[test]
    fn jsonl_round_trip_and_errors() {
        let records = vec![sample("slalom", "slice-rrt:learned", 0), unsolved("abc", "rrt", 7)];
        let text = to_jsonl(&records, Path::new("x.jsonl")).unwrap();
        assert_eq!(text.lines().count(), 2);
        assert!(text.lines().nth(1).unwrap().contains("\"first_solution_iteration\":null"));
        assert!(text.contains("\"exit_reason\":\"iterations\""));
        let with_blank = format!("\n{text}\n");
        let back: Vec<TrialRecord> = parse_jsonl(&with_blank, Path::new("x.jsonl")).unwrap().into_iter().map(|(_, r)| r).collect();
        assert_eq!(back, records);
        let broken = format!("{text}{{\"scene\": 1}}\n");
        let e = parse_jsonl(&broken, Path::new("x.jsonl")).unwrap_err();
        assert!(e.to_string().starts_with("x.jsonl:3: "), "{e}");
        let mut nan = sample("s", "rrt", 0);
        nan.physics_share = f64::NAN;
        let e = to_jsonl(&[nan.clone()], Path::new("x.jsonl")).unwrap_err();
        assert!(matches!(e, RecordIoError::NonFinite { field: "physics_share", .. }), "{e}");
        let p = tmp("nan.jsonl");
        assert!(append_jsonl(&p, &nan).is_err());
        assert!(!p.exists() || std::fs::read_to_string(&p).unwrap().is_empty());
    }

    #[test]
    fn files_by_extension_and_append() {
        let records = vec![sample("slalom", "slice-rrt:learned", 0), unsolved("slalom", "hybrid-rrt:simple", 1)];
        for name in ["r.csv", "r.jsonl", "R.CSV"] {
            let p = tmp(name);
            write_records(&p, &records).unwrap();
            assert_eq!(read_records(&p).unwrap(), records, "{name}");
        }
        let p = tmp("appended.jsonl");
        for r in &records {
            append_jsonl(&p, r).unwrap();
        }
        assert_eq!(read_records(&p).unwrap(), records);
        append_jsonl(&p, &records[0]).unwrap();
        assert_eq!(read_records(&p).unwrap().len(), 3);
        let e = read_records(Path::new("records.txt")).unwrap_err();
        assert!(matches!(e, RecordIoError::UnsupportedExtension { .. }), "{e}");
        let e = read_records(&tmp("missing.csv")).unwrap_err();
        assert!(matches!(e, RecordIoError::Io { .. }) && e.to_string().contains("missing.csv"), "{e}");
    }

    #[test]
    fn merge_dedups_sorts_and_reports_conflicts() {
        let a = tmp("m1.jsonl");
        let b = tmp("m2.csv");
        let r = |s: &str, c: &str, t| sample(s, c, t);
        write_records(&a, &[r("slalom", "rrt", 1), r("abc", "rrt", 0), r("slalom", "rrt", 0)]).unwrap();
        write_records(&b, &[r("slalom", "rrt", 0), r("abc", "hybrid-rrt:simple", 0)]).unwrap();
        let m = merge(&[&a, &b]).unwrap();
        let keys: Vec<TrialKey> = m.iter().map(key).collect();
        assert_eq!(
            keys,
            [
                ("abc".into(), "hybrid-rrt:simple".into(), 0),
                ("abc".into(), "rrt".into(), 0),
                ("slalom".into(), "rrt".into(), 0),
                ("slalom".into(), "rrt".into(), 1)
            ]
        );

        let mut changed = r("slalom", "rrt", 1);
        changed.nodes += 1;
        changed.plan_actions += 1;
        write_records(&b, &[changed]).unwrap();
        let e = merge(&[&a, &b]).unwrap_err();
        let msg = e.to_string();
        assert!(matches!(&e, RecordIoError::Conflict(c) if c.trial == 1 && c.first_line == 1 && c.second_line == 2), "{msg}");
        assert!(msg.contains("scene slalom, configuration rrt, trial 1") && msg.contains("m1.jsonl:1") && msg.contains("m2.csv:2"), "{msg}");
        assert!(msg.contains("(nodes, plan_actions)"), "{msg}");
    }

    #[test]
    fn finished_trials_supersede_interrupted_ones() {
        let done = sample("s", "rrt", 0);
        let cut = TrialRecord { exit_reason: ExitReason::Interrupted, solved: false, first_solution_iteration: None, first_solution_time_s: None, iterations: 5, ..done.clone() };
        assert_eq!(merge_records([cut.clone(), done.clone()]).unwrap(), std::slice::from_ref(&done));
        assert_eq!(merge_records([done.clone(), cut.clone()]).unwrap(), std::slice::from_ref(&done));
        // A trial stopped twice, then finished: the finished record, whatever the order; two
        // interrupted ones alone give the later.
        let cut2 = TrialRecord { iterations: 6, ..cut.clone() };
        assert_eq!(merge_records([cut.clone(), cut2.clone()]).unwrap(), std::slice::from_ref(&cut2));
        for order in [[cut.clone(), cut2.clone(), done.clone()], [cut.clone(), done.clone(), cut2.clone()], [done.clone(), cut2.clone(), cut.clone()]] {
            assert_eq!(merge_records(order).unwrap(), std::slice::from_ref(&done));
        }
        // Two finished records that differ still conflict.
        let other = TrialRecord { iterations: 7, ..done.clone() };
        assert!(merge_records([done, other]).is_err());
    }
}
