//! A real Slurm cluster: `scripts/slurm/local_cluster.sh start` (installing Debian's slurm-wlm
//! and munge if missing) brings up slurmctld and slurmd on localhost; `scripts/slurm/submit.sh`
//! submits a small study (`scenes/push_one.xml`, slice-rrt:simple, 8 trials of 40 iterations)
//! as a 4-task job array with a dependent merge-and-report job, and a small datagen job (110
//! samples in 4 tasks) the same way. The test waits for them with a bounded timeout, then
//! checks that the merged records equal those of a local `bench run` of the same study (all
//! fields but the wall-clock ones: `*_s` except the `time_cap_s` setting, and `physics_share`,
//! their ratio) and that the merged data file is the local one-run file byte for byte (sha256).
//! The cluster is always stopped (a drop guard) and no daemon is left running.
//!
//! This is the only test that uses the cluster, and it takes a lock (a folder in the temp dir
//! holding its pid), so two test processes on one machine never run two clusters at once. It
//! does not skip: if Slurm cannot be installed or started, it fails with the reason.

mod common;

use common::{repo, TempDir};
use serde_json::Value;
use sha2::{Digest, Sha256};
use std::os::unix::fs::MetadataExt;
use std::path::{Path, PathBuf};
use std::process::Command;
use std::time::{Duration, Instant};

/// How long the submitted jobs may take, all together (they take about 20 s on 2 cores).
const JOB_TIMEOUT: Duration = Duration::from_secs(300);
const STUDY: [&str; 12] = ["--scenes", "scenes/push_one.xml", "--configs", "slice-rrt:simple", "--trials", "8", "--iterations", "40", "--time-cap", "0", "--seed", "3"];
const DATAGEN: [&str; 8] = ["--robot", "mjcf/robots/gripper.xml", "--samples", "110", "--chunk", "30", "--seed", "4"];

fn uid() -> u32 {
    std::fs::metadata("/proc/self").map(|m| m.uid()).unwrap_or(0)
}

/// A command without the Slurm and sbatch variables of whoever runs the tests (a test run
/// inside a Slurm job must not pick a shard or submit with that job's options).
fn clean(program: impl AsRef<std::ffi::OsStr>) -> Command {
    let mut c = Command::new(program);
    for (k, _) in std::env::vars_os() {
        let k = k.to_string_lossy();
        if k.starts_with("SLURM_") || k.starts_with("SBATCH_") || k.starts_with("SALLOC_") || k.starts_with("SRUN_") {
            c.env_remove(&*k);
        }
    }
    c.current_dir(repo());
    c
}

fn run(c: &mut Command) -> (i32, String, String) {
    let o = c.output().unwrap_or_else(|e| panic!("{c:?}: {e}"));
    (o.status.code().unwrap_or(-1), String::from_utf8_lossy(&o.stdout).into_owned(), String::from_utf8_lossy(&o.stderr).into_owned())
}

fn must(c: &mut Command) -> String {
    let (code, stdout, stderr) = run(c);
    assert_eq!(code, 0, "{c:?} failed:\n--- stdout\n{stdout}\n--- stderr\n{stderr}");
    stdout
}

/// A lock across processes: a folder that holds the holder's pid; a dead holder's lock is taken over.
struct Lock(PathBuf);

impl Lock {
    fn take(path: PathBuf, timeout: Duration) -> Lock {
        let t0 = Instant::now();
        loop {
            if std::fs::create_dir(&path).is_ok() {
                std::fs::write(path.join("pid"), std::process::id().to_string()).expect("write the lock's pid");
                return Lock(path);
            }
            let holder = std::fs::read_to_string(path.join("pid")).ok().and_then(|p| p.trim().parse::<u32>().ok());
            match holder {
                Some(pid) if Path::new(&format!("/proc/{pid}")).exists() => {}
                // A dead holder, or one that has not written its pid yet (give it a moment).
                _ if path.metadata().and_then(|m| m.modified()).is_ok_and(|t| t.elapsed().unwrap_or_default() > Duration::from_secs(5)) => {
                    let _ = std::fs::remove_dir_all(&path);
                    continue;
                }
                _ => {}
            }
            assert!(t0.elapsed() < timeout, "{}: another test process (pid {holder:?}) has held the Slurm cluster for {timeout:?}", path.display());
            std::thread::sleep(Duration::from_millis(500));
        }
    }
}

impl Drop for Lock {
    fn drop(&mut self) {
        let _ = std::fs::remove_dir_all(&self.0);
    }
}

/// The cluster of `scripts/slurm/local_cluster.sh`, stopped when dropped (also after a failure).
struct Cluster {
    dir: PathBuf,
    ports: [u16; 2],
    conf: PathBuf,
    stopped: bool,
}

fn free_port() -> u16 {
    std::net::TcpListener::bind("127.0.0.1:0").and_then(|l| l.local_addr()).expect("a free port").port()
}

impl Cluster {
    fn script(dir: &Path, ports: [u16; 2], action: &str) -> Command {
        let mut c = clean(repo().join("scripts/slurm/local_cluster.sh"));
        c.arg(action).env("NUDGE_SLURM_DIR", dir).env("NUDGE_SLURM_CTLD_PORT", ports[0].to_string()).env("NUDGE_SLURM_SLURMD_PORT", ports[1].to_string());
        c
    }

    fn start(dir: PathBuf) -> Cluster {
        // A cluster a killed earlier run left behind (we hold the lock, so it is nobody's).
        let (code, _, stderr) = run(&mut Cluster::script(&dir, [6817, 6818], "stop"));
        assert_eq!(code, 0, "local_cluster.sh stop (of a leftover): {stderr}");
        let ports = [free_port(), free_port()];
        let mut cluster = Cluster { dir, ports, conf: PathBuf::new(), stopped: false };
        let (code, stdout, stderr) = run(&mut Cluster::script(&cluster.dir, ports, "start"));
        assert_eq!(code, 0, "scripts/slurm/local_cluster.sh start failed (the Slurm test needs slurm-wlm and munge from the Debian mirror):\n{stderr}");
        let conf = stdout.lines().find_map(|l| l.strip_prefix("export SLURM_CONF=")).unwrap_or_else(|| panic!("local_cluster.sh start printed no SLURM_CONF: {stdout}"));
        cluster.conf = PathBuf::from(conf);
        cluster
    }

    /// A Slurm client command talking to this cluster.
    fn client(&self, program: &str) -> Command {
        let mut c = clean(program);
        c.env("SLURM_CONF", &self.conf);
        c
    }

    /// The daemons' pids, from their pid files.
    fn pids(&self) -> Vec<(String, u32)> {
        ["munged", "slurmctld", "slurmd"]
            .iter()
            .filter_map(|n| std::fs::read_to_string(self.dir.join(format!("run/{n}.pid"))).ok().and_then(|p| p.trim().parse().ok()).map(|p| (n.to_string(), p)))
            .collect()
    }

    fn logs(&self) -> String {
        let mut out = String::new();
        for n in ["slurmctld", "slurmd", "munged"] {
            let text = std::fs::read_to_string(self.dir.join(format!("log/{n}.log"))).unwrap_or_default();
            let tail: Vec<&str> = text.lines().rev().take(15).collect();
            out.push_str(&format!("--- {n}.log (last lines)\n{}\n", tail.into_iter().rev().collect::<Vec<_>>().join("\n")));
        }
        out
    }

    /// Stops the cluster; returns the daemons that still run afterwards (none, we check).
    fn stop(&mut self) -> Vec<(String, u32)> {
        if self.stopped {
            return Vec::new();
        }
        self.stopped = true;
        let pids = self.pids();
        let (code, _, stderr) = run(&mut Cluster::script(&self.dir, self.ports, "stop"));
        if code != 0 {
            eprintln!("local_cluster.sh stop: exit {code}: {stderr}");
        }
        pids.into_iter().filter(|(_, p)| Path::new(&format!("/proc/{p}")).exists()).collect()
    }
}

impl Drop for Cluster {
    fn drop(&mut self) {
        let left = self.stop();
        if !left.is_empty() {
            eprintln!("the Slurm daemons {left:?} still run after local_cluster.sh stop");
        }
    }
}

/// Wall-clock measurements (and what is derived from them); `time_cap_s` is a setting.
fn is_timing(field: &str) -> bool {
    (field.ends_with("_s") && field != "time_cap_s") || field == "physics_share"
}

/// The records of a JSON-lines file without timing, in file order.
fn records(path: &Path) -> Vec<Value> {
    let text = std::fs::read_to_string(path).unwrap_or_else(|e| panic!("{}: {e}", path.display()));
    text.lines()
        .filter(|l| !l.trim().is_empty())
        .map(|l| {
            let mut r: Value = serde_json::from_str(l).unwrap_or_else(|e| panic!("{}: {e}: {l}", path.display()));
            r.as_object_mut().expect("a record is an object").retain(|k, _| !is_timing(k));
            r
        })
        .collect()
}

fn sha256(path: &Path) -> String {
    let bytes = std::fs::read(path).unwrap_or_else(|e| panic!("{}: {e}", path.display()));
    Sha256::digest(&bytes).iter().map(|b| format!("{b:02x}")).collect()
}

/// The state of a job (`scontrol show job`), e.g. `COMPLETED`, or what scontrol said.
fn job_states(cluster: &Cluster, job: &str) -> Vec<String> {
    let (_, stdout, stderr) = run(cluster.client("scontrol").args(["show", "job", "-o", job]));
    let states: Vec<String> = stdout.split_whitespace().filter_map(|w| w.strip_prefix("JobState=")).map(String::from).collect();
    if states.is_empty() {
        vec![format!("unknown ({})", stderr.trim())]
    } else {
        states
    }
}

fn read_logs(dir: &Path) -> String {
    let mut out = String::new();
    let mut files: Vec<_> = std::fs::read_dir(dir).map(|d| d.filter_map(|e| e.ok()).map(|e| e.path()).collect()).unwrap_or_default();
    files.sort();
    for f in files {
        out.push_str(&format!("--- {}\n{}\n", f.display(), std::fs::read_to_string(&f).unwrap_or_default()));
    }
    out
}

#[test]
fn a_four_task_array_and_its_merge_give_the_records_and_data_of_one_local_run() {
    let t0 = Instant::now();
    let nudge = env!("CARGO_BIN_EXE_nudge");
    let t = TempDir::new("slurm");
    let base = std::env::temp_dir().join(format!("nudge-slurm-test-{}", uid()));
    let _lock = Lock::take(base.with_extension("lock"), Duration::from_secs(900));
    let mut cluster = Cluster::start(base);
    let started = t0.elapsed();

    // Submit first, so that the cluster's two CPUs are busy while the local runs wait for theirs.
    let submit = |kind: &str, out: &Path, flags: &[&str]| -> (String, String) {
        let mut c = cluster.client(repo().join("scripts/slurm/submit.sh").to_str().unwrap());
        c.args([kind, "4", out.to_str().unwrap(), "--"]).args(flags).env("NUDGE_BIN", nudge).env("NUDGE_REPORT_FLAGS", "--budgets 10,20,40");
        let stdout = must(&mut c);
        let ids: Vec<&str> = stdout.split_whitespace().collect();
        assert_eq!(ids.len(), 2, "submit.sh {kind} should print 'ARRAY MERGE': {stdout}");
        (ids[0].to_string(), ids[1].to_string())
    };
    let (study_dir, data_dir) = (t.join("study"), t.join("data"));
    let (study_array, study_merge) = submit("study", &study_dir, &STUDY);
    let (data_array, data_merge) = submit("datagen", &data_dir, &DATAGEN);

    // The same study and data on this machine, in one run each, outside Slurm.
    let local = t.join("local.jsonl");
    must(clean(nudge).args(["bench", "run"]).args(STUDY).args(["--threads", "1", "--quiet", "--records"]).arg(&local));
    let local_merged = t.join("local_merged.jsonl");
    must(clean(nudge).args(["bench", "merge"]).arg(&local).arg("--out").arg(&local_merged));
    let local_data = t.join("local.npz");
    must(clean(nudge).arg("datagen").args(DATAGEN).args(["--threads", "1", "--quiet", "--out"]).arg(&local_data));

    // Wait (bounded) until every job has left the queue.
    let jobs = [&study_array, &study_merge, &data_array, &data_merge];
    let list = jobs.iter().map(|j| j.as_str()).collect::<Vec<_>>().join(",");
    let deadline = Instant::now() + JOB_TIMEOUT;
    let describe = |cluster: &Cluster| {
        let states: Vec<String> = jobs.iter().map(|j| format!("job {j}: {:?}", job_states(cluster, j))).collect();
        format!("{}\n{}{}{}", states.join("\n"), read_logs(&study_dir.join("logs")), read_logs(&data_dir.join("logs")), cluster.logs())
    };
    loop {
        let (code, stdout, stderr) = run(cluster.client("squeue").args(["-h", "-o", "%i %T", "-j", &list]));
        if code == 0 && stdout.trim().is_empty() {
            break;
        }
        assert!(Instant::now() < deadline, "the jobs did not finish within {JOB_TIMEOUT:?} (squeue: {stdout}{stderr})\n{}", describe(&cluster));
        std::thread::sleep(Duration::from_secs(1));
    }
    let finished = t0.elapsed();
    for j in jobs {
        let states = job_states(&cluster, j);
        assert!(states.iter().all(|s| s == "COMPLETED"), "job {j} ended {states:?}\n{}", describe(&cluster));
    }

    // Four tasks, each of which took its shard from the array variables.
    let logs = read_logs(&study_dir.join("logs"));
    for k in 1..=4 {
        assert!(logs.contains(&format!("nudge: shard {k}/4 from SLURM_ARRAY_TASK_ID={} (array 0-3): 2 trials to run", k - 1)), "shard {k}/4 is missing from the logs:\n{logs}");
    }
    for k in 0..4 {
        assert_eq!(records(&study_dir.join(format!("shard_{k}.jsonl"))).len(), 2, "shard_{k}.jsonl");
    }

    // The merged records are the local run's, field for field but for wall-clock times.
    let (merged, want) = (records(&study_dir.join("records.jsonl")), records(&local_merged));
    assert_eq!(want.len(), 8);
    let solved = want.iter().filter(|r| r["solved"] == true).count();
    assert!(solved > 0, "no trial solved: the comparison would say little");
    assert_eq!(merged, want, "the array's merged records differ from the local run's");
    assert!(study_dir.join("report/summary.md").is_file(), "the merge job wrote no report:\n{}", describe(&cluster));

    // The merged data is the one-run file, byte for byte.
    let data_logs = read_logs(&data_dir.join("logs"));
    assert!(data_logs.contains("nudge: shard 4/4 from SLURM_ARRAY_TASK_ID=3 (array 0-3): tasks 3..4 of 4 (20 samples)"), "{data_logs}");
    assert_eq!(sha256(&data_dir.join("data.npz")), sha256(&local_data), "the merged data differs from the local run's");

    let left = cluster.stop();
    assert!(left.is_empty(), "daemons still running after local_cluster.sh stop: {left:?}");
    assert!(!cluster.dir.exists(), "local_cluster.sh stop left {}", cluster.dir.display());
    eprintln!(
        "slurm test: cluster up after {:.1} s, jobs done after {:.1} s, all done after {:.1} s ({solved}/8 trials solved)",
        started.as_secs_f64(),
        finished.as_secs_f64(),
        t0.elapsed().as_secs_f64()
    );
}
