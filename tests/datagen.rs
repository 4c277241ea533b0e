//! `nudge datagen`: real pushes, a file numpy reads, independent of the thread count.

use std::process::Command;

fn datagen(out: &std::path::Path, threads: &str, seed: &str) -> std::process::Output {
    Command::new(env!("CARGO_BIN_EXE_nudge"))
        .args(["datagen", "--robot", "mjcf/robots/gripper.xml", "--samples", "120", "--chunk", "30", "--quiet", "--seed", seed, "--threads", threads, "--out"])
        .arg(out)
        .output()
        .unwrap()
}

#[test]
fn same_seed_gives_the_same_file_with_one_or_two_threads() {
    let dir = tempfile::tempdir().unwrap();
    let (a, b, c) = (dir.path().join("a.npz"), dir.path().join("b.npz"), dir.path().join("c.npz"));
    assert_eq!(datagen(&a, "1", "5").status.code(), Some(0));
    assert_eq!(datagen(&b, "2", "5").status.code(), Some(0));
    assert_eq!(datagen(&c, "2", "6").status.code(), Some(0));
    let (ba, bb, bc) = (std::fs::read(&a).unwrap(), std::fs::read(&b).unwrap(), std::fs::read(&c).unwrap());
    assert_eq!(ba, bb, "thread count changed the data");
    assert_ne!(ba, bc, "another seed must give other data");
    assert_eq!(&ba[..4], b"PK\x03\x04");
}

#[test]
fn a_missing_robot_is_bad_input() {
    let o = Command::new(env!("CARGO_BIN_EXE_nudge")).args(["datagen", "--robot", "mjcf/robots/nosuch.xml", "--samples", "10", "--out", "/tmp/x.npz"]).output().unwrap();
    assert_eq!(o.status.code(), Some(2));
    assert!(String::from_utf8_lossy(&o.stderr).contains("nosuch.xml"));
}

/// `nudge datagen` of 110 samples (4 tasks of 30, 30, 30 and 20), seed 5, one thread, with
/// `extra` flags and environment variables (no Slurm variables but those given).
fn datagen_shard(out: &std::path::Path, extra: &[&str], env: &[(&str, &str)]) -> std::process::Output {
    let mut c = Command::new(env!("CARGO_BIN_EXE_nudge"));
    c.args(["datagen", "--robot", "mjcf/robots/gripper.xml", "--samples", "110", "--chunk", "30", "--quiet", "--seed", "5", "--threads", "1"]).args(extra).arg("--out").arg(out);
    for name in nudge::shard::SLURM_VARIABLES {
        c.env_remove(name);
    }
    c.envs(env.iter().copied()).output().unwrap()
}

fn sha256(path: &std::path::Path) -> String {
    use sha2::Digest;
    sha2::Sha256::digest(std::fs::read(path).unwrap()).iter().map(|b| format!("{b:02x}")).collect()
}

fn merge<P: AsRef<std::ffi::OsStr>>(inputs: &[P], out: &std::path::Path) -> std::process::Output {
    Command::new(env!("CARGO_BIN_EXE_nudge")).args(["datagen", "merge"]).args(inputs).arg("--out").arg(out).output().unwrap()
}

/// Exit 2 and one line on stderr, `nudge: error: ...`, holding every needle.
fn assert_bad(o: &std::process::Output, needles: &[&str]) {
    let stderr = String::from_utf8_lossy(&o.stderr);
    assert_eq!(o.status.code(), Some(2), "{stderr}");
    let lines: Vec<&str> = stderr.lines().filter(|l| !l.trim().is_empty()).collect();
    assert_eq!(lines.len(), 1, "one line: {stderr}");
    assert!(lines[0].starts_with("nudge: error: "), "{stderr}");
    for n in needles {
        assert!(lines[0].contains(n), "should name {n:?}: {stderr}");
    }
}

#[test]
fn shards_merged_are_the_one_run_file_byte_for_byte() {
    let dir = tempfile::tempdir().unwrap();
    let whole = dir.path().join("whole.npz");
    assert_eq!(datagen_shard(&whole, &[], &[]).status.code(), Some(0));
    // Five shards of four tasks: the last is empty. Shards come from the flag or from a Slurm
    // array (1-based here; the flag wins over the array variables).
    let array = |id: &'static str| vec![("SLURM_ARRAY_TASK_ID", id), ("SLURM_ARRAY_TASK_COUNT", "5"), ("SLURM_ARRAY_TASK_MIN", "1"), ("SLURM_ARRAY_TASK_MAX", "5"), ("SLURM_ARRAY_TASK_STEP", "1")];
    let shards: Vec<std::path::PathBuf> = (1..=5).map(|k| dir.path().join(format!("s{k}.npz"))).collect();
    type Run<'a> = (&'a [&'a str], Vec<(&'a str, &'a str)>);
    let runs: [Run; 5] = [(&["--shard", "1/5"], vec![]), (&[], array("2")), (&["--shard", "3/5"], array("5")), (&[], array("4")), (&[], array("5"))];
    for (k, (flags, env)) in runs.iter().enumerate() {
        let o = datagen_shard(&shards[k], flags, env);
        let stderr = String::from_utf8_lossy(&o.stderr);
        assert_eq!(o.status.code(), Some(0), "shard {}: {stderr}", k + 1);
        let from = if flags.is_empty() { format!("from SLURM_ARRAY_TASK_ID={} (array 1-5)", k + 1) } else { "from --shard".into() };
        assert!(stderr.contains(&format!("nudge: shard {}/5 {from}", k + 1)), "shard {}: {stderr}", k + 1);
    }
    let merged = dir.path().join("merged.npz");
    let o = merge(&[&shards[4], &shards[2], &shards[0], &shards[3], &shards[1]], &merged);
    assert_eq!(o.status.code(), Some(0), "{}", String::from_utf8_lossy(&o.stderr));
    assert_eq!(sha256(&merged), sha256(&whole), "merged shards differ from one run");
    assert_ne!(sha256(&shards[0]), sha256(&whole));

    // What merge refuses, naming the file: a missing shard, one given twice, a whole-run file,
    // a shard of another job, something that is not a data file.
    let out = dir.path().join("bad.npz");
    assert_bad(&merge(&[&shards[0], &shards[1], &shards[2], &shards[3]], &out), &["shard 5/5 is missing"]);
    assert_bad(&merge(&[&shards[0], &shards[1], &shards[1]], &out), &[&shards[1].display().to_string(), "given twice"]);
    assert_bad(&merge(&[&whole], &out), &[&whole.display().to_string(), "not a shard"]);
    let other = dir.path().join("other.npz");
    let o = Command::new(env!("CARGO_BIN_EXE_nudge"))
        .args(["datagen", "--robot", "mjcf/robots/gripper.xml", "--samples", "110", "--chunk", "30", "--quiet", "--seed", "6", "--threads", "1", "--shard", "2/5", "--out"])
        .arg(&other)
        .output()
        .unwrap();
    assert_eq!(o.status.code(), Some(0));
    assert_bad(&merge(&[&shards[0], &other], &out), &[&other.display().to_string(), "meta seed is 6, but 5", "not the same job"]);
    let text = dir.path().join("text.npz");
    std::fs::write(&text, "not a zip").unwrap();
    assert_bad(&merge(&[&text], &out), &[&text.display().to_string(), "not a nudge data file"]);
    assert!(!out.exists(), "no output for bad input");
}

#[test]
fn a_half_set_or_malformed_slurm_environment_is_bad_input() {
    let dir = tempfile::tempdir().unwrap();
    let out = dir.path().join("env.npz");
    assert_bad(&datagen_shard(&out, &[], &[("SLURM_ARRAY_TASK_ID", "1")]), &["SLURM_ARRAY_TASK_COUNT is not set but SLURM_ARRAY_TASK_ID is"]);
    assert_bad(&datagen_shard(&out, &[], &[("SLURM_ARRAY_TASK_COUNT", "4")]), &["SLURM_ARRAY_TASK_ID is not set"]);
    assert_bad(&datagen_shard(&out, &[], &[("SLURM_ARRAY_TASK_ID", "x"), ("SLURM_ARRAY_TASK_COUNT", "4"), ("SLURM_ARRAY_TASK_MIN", "0")]), &["SLURM_ARRAY_TASK_ID='x'"]);
    assert_bad(&datagen_shard(&out, &["--shard", "5/4"], &[]), &["--shard '5/4'"]);
    assert!(!out.exists());
}

/// `--duration-range` sets the push durations: every row's duration lies in it, and the file's
/// `meta` records it (training reads the policy's duration head from there). A reversed or
/// non-positive range is bad input that names the flag.
#[test]
fn the_duration_range_bounds_every_push_and_is_recorded() {
    let dir = tempfile::tempdir().unwrap();
    let out = dir.path().join("d.npz");
    let o = Command::new(env!("CARGO_BIN_EXE_nudge"))
        .args(["datagen", "--robot", "mjcf/robots/gripper.xml", "--samples", "60", "--chunk", "30", "--quiet", "--threads", "1", "--duration-range", "0.7,0.9", "--out"])
        .arg(&out)
        .output()
        .unwrap();
    assert_eq!(o.status.code(), Some(0), "{}", String::from_utf8_lossy(&o.stderr));
    let arrays = nudge::datagen::npz::read(&std::fs::read(&out).unwrap()).unwrap();
    let u = arrays.iter().find(|a| a.name == "u").unwrap();
    assert_eq!((u.descr.as_str(), u.shape.as_slice()), ("<f8", [60, 4].as_slice()));
    let values: Vec<f64> = u.data.chunks_exact(8).map(|b| f64::from_le_bytes(b.try_into().unwrap())).collect();
    // One step is 2 ms; an action holds a whole number of steps.
    let durations: Vec<f64> = values.chunks_exact(4).map(|row| row[3]).collect();
    assert!(durations.iter().all(|d| (0.7 - 0.002..=0.9 + 0.002).contains(d)), "{durations:?}");
    assert!(durations.iter().any(|d| *d > 0.8), "{durations:?}");
    let meta: serde_json::Value = serde_json::from_str(&arrays.iter().find(|a| a.name == "meta").unwrap().text().unwrap()).unwrap();
    assert_eq!(meta["ranges"]["duration"], serde_json::json!([0.7, 0.9]));
    for bad in ["0.9,0.7", "0,0.5", "0.2", "0.5,0.5"] {
        let o = Command::new(env!("CARGO_BIN_EXE_nudge"))
            .args(["datagen", "--robot", "mjcf/robots/gripper.xml", "--samples", "10", "--duration-range", bad, "--out"])
            .arg(dir.path().join("e.npz"))
            .output()
            .unwrap();
        assert_eq!(o.status.code(), Some(2), "{bad}");
        assert!(String::from_utf8_lossy(&o.stderr).contains("--duration-range"), "{bad}: {}", String::from_utf8_lossy(&o.stderr));
    }
}
