//! A seeded mutation fuzzer for the four readers a user feeds: scenes (MJCF), plans (JSON),
//! planner configs (TOML) and model folders (model.json). Each input is a structured mutation
//! of a real file (bytes flipped, ranges cut or repeated, numbers replaced by extreme values,
//! the file truncated), given to the `nudge` binary in its own process under a 10 s timeout and
//! a 2 GiB address-space limit. Every run must end with exit 0, 1 or 2 (never a panic, a signal,
//! a timeout or an allocation failure), and an exit 2 must print exactly one line.
//!
//! `cargo test --release --test fuzz` runs a short round per reader (NUDGE_FUZZ_SECONDS, default
//! 8 s each, seed NUDGE_FUZZ_SEED, default 1); the longer run of BENCHMARKS.md is
//! `NUDGE_FUZZ_SECONDS=600 cargo test --release --test fuzz -- --nocapture --test-threads 1`.
//! Failing inputs are kept under `target/fuzz-failures/`.

mod common;

use common::{repo, TempDir};
use rand::{Rng, SeedableRng};
use rand_chacha::ChaCha8Rng;
use std::path::{Path, PathBuf};
use std::process::Command;
use std::time::{Duration, Instant};

const EXTREMES: [&str; 12] = ["NaN", "inf", "-inf", "-1", "0", "1e308", "-1e308", "4294967296", "18446744073709551616", "1e-300", "0.0000001", "99999999999"];

/// One structured mutation of `input`.
fn mutate(input: &[u8], rng: &mut ChaCha8Rng) -> Vec<u8> {
    let mut b = input.to_vec();
    let rounds = rng.gen_range(1..=4);
    for _ in 0..rounds {
        if b.is_empty() {
            b.push(b'{');
        }
        let n = b.len();
        match rng.gen_range(0..7) {
            0 => {
                let i = rng.gen_range(0..n);
                b[i] ^= 1 << rng.gen_range(0..8);
            }
            1 => {
                let i = rng.gen_range(0..n);
                let j = (i + rng.gen_range(1..=64.min(n - i))).min(n);
                b.drain(i..j);
            }
            2 => {
                let i = rng.gen_range(0..n);
                let j = (i + rng.gen_range(1..=256.min(n - i))).min(n);
                let piece: Vec<u8> = b[i..j].to_vec();
                let at = rng.gen_range(0..=b.len());
                b.splice(at..at, piece.iter().copied().cycle().take(piece.len() * rng.gen_range(1..=8)));
            }
            3 => {
                let at = rng.gen_range(0..=n);
                let junk: Vec<u8> = (0..rng.gen_range(1..16)).map(|_| rng.gen()).collect();
                b.splice(at..at, junk);
            }
            4 | 5 => {
                // Replace a number (a run of digits, signs, dots and exponents) by an extreme.
                let starts: Vec<usize> = (0..n).filter(|&i| b[i].is_ascii_digit() && (i == 0 || !b[i - 1].is_ascii_alphanumeric())).collect();
                if let Some(&i) = starts.get(rng.gen_range(0..starts.len().max(1))) {
                    let mut j = i;
                    while j < n && (b[j].is_ascii_digit() || b".-+eE".contains(&b[j])) {
                        j += 1;
                    }
                    let with = EXTREMES[rng.gen_range(0..EXTREMES.len())].as_bytes().to_vec();
                    b.splice(i..j, with);
                }
            }
            _ => {
                b.truncate(rng.gen_range(0..n));
            }
        }
    }
    b
}

/// Runs `nudge ARGS` in `dir` under the limits; `Err` says what went wrong.
fn run_limited(dir: &Path, args: &[String]) -> Result<(), String> {
    let bin = env!("CARGO_BIN_EXE_nudge");
    let quoted: Vec<String> = std::iter::once(bin.to_string()).chain(args.iter().cloned()).map(|a| format!("'{}'", a.replace('\'', "'\\''"))).collect();
    // 2 GiB of address space (ONNX Runtime and MuJoCo reserve some up front), 10 s of wall clock.
    let script = format!("ulimit -v 2097152; exec timeout -s KILL 10 {}", quoted.join(" "));
    let o = Command::new("sh").arg("-c").arg(&script).current_dir(dir).output().map_err(|e| e.to_string())?;
    let err = String::from_utf8_lossy(&o.stderr);
    match o.status.code() {
        Some(0) | Some(1) => {}
        Some(2) => {
            let lines = err.lines().filter(|l| !l.trim().is_empty()).count();
            if lines != 1 || !err.starts_with("nudge: error: ") {
                return Err(format!("exit 2 with {lines} lines: {err}"));
            }
        }
        Some(137) | None => return Err(format!("killed (timeout or signal): {err}")),
        Some(c) => return Err(format!("exit {c}: {err}")),
    }
    if err.contains("panicked") || err.contains("memory allocation") {
        return Err(format!("panic or allocation failure: {err}"));
    }
    Ok(())
}

fn seconds() -> f64 {
    std::env::var("NUDGE_FUZZ_SECONDS").ok().and_then(|s| s.parse().ok()).unwrap_or(8.0)
}

fn seed() -> u64 {
    std::env::var("NUDGE_FUZZ_SEED").ok().and_then(|s| s.parse().ok()).unwrap_or(1)
}

/// Mutates `original` into `dir/target` again and again for the time budget and runs `args`
/// on each; returns (inputs tried, slowest run).
fn fuzz(name: &str, dir: &Path, original: &[u8], target: &Path, args: &[String]) -> (usize, Duration) {
    let mut rng = ChaCha8Rng::seed_from_u64(seed() ^ name.bytes().fold(0u64, |h, b| h.wrapping_mul(31).wrapping_add(b as u64)));
    let budget = Duration::from_secs_f64(seconds());
    let started = Instant::now();
    let (mut n, mut slowest) = (0, Duration::ZERO);
    let mut failures: Vec<String> = Vec::new();
    while started.elapsed() < budget {
        let input = mutate(original, &mut rng);
        std::fs::write(target, &input).unwrap();
        let t = Instant::now();
        let r = run_limited(dir, args);
        slowest = slowest.max(t.elapsed());
        if let Err(why) = r {
            let keep = repo().join("target/fuzz-failures").join(format!("{name}-{n}-{}", target.file_name().unwrap().to_string_lossy()));
            std::fs::create_dir_all(keep.parent().unwrap()).unwrap();
            std::fs::write(&keep, &input).unwrap();
            failures.push(format!("{}: {why}", keep.display()));
        }
        n += 1;
    }
    println!("fuzz {name}: {n} inputs in {:.0} s, slowest {:.2} s, {} failures", started.elapsed().as_secs_f64(), slowest.as_secs_f64(), failures.len());
    assert!(failures.is_empty(), "{name}: {} of {n} inputs failed:\n{}", failures.len(), failures.join("\n"));
    (n, slowest)
}

fn strings(args: &[&str]) -> Vec<String> {
    args.iter().map(|s| s.to_string()).collect()
}

#[test]
fn fuzz_the_scene_reader() {
    let dir = TempDir::with_scenes("fuzz-scene");
    let original = std::fs::read(repo().join("scenes/two_boxes_wall.xml")).unwrap();
    let target: PathBuf = dir.join("scenes/fuzzed.xml");
    let (n, _) = fuzz("scene", &dir, &original, &target, &strings(&["inspect", "scenes/fuzzed.xml"]));
    assert!(n > 0);
}

#[test]
fn fuzz_the_plan_reader() {
    let dir = TempDir::with_scenes("fuzz-plan");
    let o = Command::new(env!("CARGO_BIN_EXE_nudge")).args(["simulate", "scenes/push_one.xml", "--action", "0.3,0,0,0.5", "--action", "0.2,0.1,0.5,0.3", "--out", "plan.json"]).current_dir(dir.path()).output().unwrap();
    assert_eq!(o.status.code(), Some(0), "{}", String::from_utf8_lossy(&o.stderr));
    let original = std::fs::read(dir.join("plan.json")).unwrap();
    let target = dir.join("fuzzed.json");
    let (n, _) = fuzz("plan", &dir, &original, &target, &strings(&["replay", "fuzzed.json", "--allow-unsolved"]));
    assert!(n > 0);
}

#[test]
fn fuzz_the_config_reader() {
    let dir = TempDir::with_scenes("fuzz-config");
    let original = b"# planner parameters\niterations = 20\ngoal_bias = 0.1\ntarget_bias = 0.1\nrobot_bias = 0.1\np_rand = 0.1\nmax_duration = 0.6\nmin_duration = 0.05\nshortcutters = \"carry,steer\"\nshortcut_step_ratio = 1.0\nshortcut_tolerance = 0.05\nplan_cost = \"time\"\n".to_vec();
    let target = dir.join("fuzzed.toml");
    let args = strings(&["plan", "scenes/push_one.xml", "--guidance", "simple", "--config", "fuzzed.toml", "--iterations", "5", "--time-limit", "5", "--quiet", "--out", "p.json"]);
    let (n, _) = fuzz("config", &dir, &original, &target, &args);
    assert!(n > 0);
}

#[test]
fn fuzz_the_model_loader() {
    let dir = TempDir::with_scenes("fuzz-model");
    let models = dir.join("model");
    common::copy_dir(&repo().join("tests/fixtures/model_tiny"), &models);
    let original = std::fs::read(models.join("model.json")).unwrap();
    let args = strings(&["plan", "scenes/push_one.xml", "--models", "model", "--iterations", "5", "--time-limit", "5", "--quiet", "--out", "p.json"]);
    let (n, _) = fuzz("model", &dir, &original, &models.join("model.json"), &args);
    assert!(n > 0);
}
