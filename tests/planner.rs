//! Whole plans: every algorithm solves push_one, plans replay exactly, runs are deterministic,
//! shortcutting never makes a plan invalid or longer, and `nudge plan` exit codes.

mod common;

use common::TempDir;
use std::path::Path;
use std::process::Command;

fn bin() -> &'static str {
    env!("CARGO_BIN_EXE_nudge")
}

fn plan(scene: &str, algorithm: &str, seed: u64, out: &Path, extra: &[&str]) -> std::process::Output {
    Command::new(bin())
        .args(["plan", scene, "--algorithm", algorithm, "--guidance", "simple", "--seed", &seed.to_string(), "--quiet", "--time-limit", "0", "--out"])
        .arg(out)
        .args(extra)
        .output()
        .unwrap()
}

fn read_json(path: &Path) -> serde_json::Value {
    serde_json::from_str(&std::fs::read_to_string(path).unwrap()).unwrap()
}

fn without_wall_clock(mut v: serde_json::Value) -> serde_json::Value {
    let stats = v["stats"].as_object_mut().unwrap();
    stats.retain(|k, _| !k.ends_with("_s") || k == "params");
    v
}

#[test]
fn every_algorithm_solves_push_one_and_its_plan_replays_exactly() {
    let dir = TempDir::new("planner-solve");
    for algorithm in ["slice-rrt", "hybrid-rrt", "rrt"] {
        for seed in [1, 2] {
            let out = dir.join(format!("{algorithm}-{seed}.json"));
            let o = plan("scenes/push_one.xml", algorithm, seed, &out, &["--iterations", "1500"]);
            assert_eq!(o.status.code(), Some(0), "{algorithm} seed {seed}: {}", String::from_utf8_lossy(&o.stderr));
            let p = read_json(&out);
            assert_eq!(p["solved"], true);
            assert_eq!(p["algorithm"], algorithm);
            assert!(!p["actions"].as_array().unwrap().is_empty());
            let r = Command::new(bin()).arg("replay").arg(&out).output().unwrap();
            assert_eq!(r.status.code(), Some(0), "replay of {algorithm} seed {seed}: {}{}", String::from_utf8_lossy(&r.stdout), String::from_utf8_lossy(&r.stderr));
        }
    }
}

#[test]
fn same_seed_gives_the_same_plan() {
    let dir = TempDir::new("planner-determinism");
    for algorithm in ["slice-rrt", "hybrid-rrt"] {
        let (a, b) = (dir.join(format!("{algorithm}-a.json")), dir.join(format!("{algorithm}-b.json")));
        assert_eq!(plan("scenes/push_one.xml", algorithm, 7, &a, &["--iterations", "1500"]).status.code(), Some(0));
        assert_eq!(plan("scenes/push_one.xml", algorithm, 7, &b, &["--iterations", "1500"]).status.code(), Some(0));
        assert_eq!(without_wall_clock(read_json(&a)), without_wall_clock(read_json(&b)), "{algorithm}");
    }
    // A different seed explores differently (compared before shortcutting, which may turn
    // two searches' solutions into the same short plan).
    let (c, d) = (dir.join("c.json"), dir.join("d.json"));
    let raw = ["--iterations", "1500", "--param", "shortcutters=none"];
    assert_eq!(plan("scenes/push_one.xml", "slice-rrt", 7, &c, &raw).status.code(), Some(0));
    assert_eq!(plan("scenes/push_one.xml", "slice-rrt", 8, &d, &raw).status.code(), Some(0));
    assert_ne!(read_json(&c)["actions"], read_json(&d)["actions"]);
}

#[test]
fn shortcutting_never_makes_a_plan_invalid_or_longer() {
    let dir = TempDir::new("planner-shortcut");
    for seed in 1..=4 {
        let out = dir.join(format!("s{seed}.json"));
        let o = plan("scenes/push_one.xml", "slice-rrt", seed, &out, &["--iterations", "1500", "--param", "shortcut_attempts=200"]);
        assert_eq!(o.status.code(), Some(0));
        let p = read_json(&out);
        let s = &p["stats"];
        assert!(s["plan_actions"].as_u64() <= s["plan_actions_before_shortcut"].as_u64(), "{s}");
        assert!(s["plan_duration"].as_f64().unwrap() <= s["plan_duration_before_shortcut"].as_f64().unwrap() + 1e-9 || s["plan_actions"].as_u64() < s["plan_actions_before_shortcut"].as_u64());
        assert_eq!(s["plan_actions"].as_u64().unwrap() as usize, p["actions"].as_array().unwrap().len());
        let r = Command::new(bin()).arg("replay").arg(&out).output().unwrap();
        assert_eq!(r.status.code(), Some(0), "{}", String::from_utf8_lossy(&r.stdout));
    }
}

/// Two threads spinning until dropped: background load on this machine's cores.
struct BusyLoad(std::sync::Arc<std::sync::atomic::AtomicBool>, Vec<std::thread::JoinHandle<()>>);

impl BusyLoad {
    fn start(threads: usize) -> BusyLoad {
        let stop = std::sync::Arc::new(std::sync::atomic::AtomicBool::new(false));
        let handles = (0..threads)
            .map(|_| {
                let stop = stop.clone();
                std::thread::spawn(move || {
                    let mut x: u64 = 1;
                    while !stop.load(std::sync::atomic::Ordering::Relaxed) {
                        x = std::hint::black_box(x.wrapping_mul(6364136223846793005).wrapping_add(1));
                    }
                })
            })
            .collect();
        BusyLoad(stop, handles)
    }
}

impl Drop for BusyLoad {
    fn drop(&mut self) {
        self.0.store(true, std::sync::atomic::Ordering::Relaxed);
        for h in self.1.drain(..) {
            let _ = h.join();
        }
    }
}

#[test]
fn the_same_seed_gives_the_same_shortcut_plan_under_background_load() {
    // Shortcutting and improvement are bounded by MuJoCo steps, not by the clock, so a loaded
    // machine writes the same plan, byte for byte apart from wall-clock fields.
    let dir = TempDir::new("planner-load");
    let (a, b) = (dir.join("a.json"), dir.join("b.json"));
    let flags = ["--iterations", "3000", "--param", "improve_steps=150000"];
    assert_eq!(plan("scenes/slalom.xml", "slice-rrt", 3, &a, &flags).status.code(), Some(0));
    {
        let _load = BusyLoad::start(2);
        assert_eq!(plan("scenes/slalom.xml", "slice-rrt", 3, &b, &flags).status.code(), Some(0));
    }
    let (pa, pb) = (without_wall_clock(read_json(&a)), without_wall_clock(read_json(&b)));
    assert_eq!(pa, pb);
    assert_eq!(pa["stats"]["shortcut"]["wall_cap_hit"], false);
    assert!(pa["stats"]["improve_searches"].as_u64().unwrap() >= 1, "{}", pa["stats"]);
    assert!(pa["stats"]["plan_actions"].as_u64() < pa["stats"]["plan_actions_before_shortcut"].as_u64(), "{}", pa["stats"]);
}

#[test]
fn every_thread_count_gives_the_same_plan_under_load_and_it_replays() {
    // With two or more threads (or one with iteration_streams) every iteration has its own
    // random stream and the tree grows as one thread would grow it, so the plan is the same for
    // every thread count, and a loaded machine (two busy threads beside the planner's) writes it
    // byte for byte, apart from wall-clock fields and the thread count.
    let dir = TempDir::new("planner-threads");
    let same = |v: serde_json::Value| {
        let mut v = without_wall_clock(v);
        v["stats"].as_object_mut().unwrap().remove("threads");
        v
    };
    for (algorithm, scene) in [("slice-rrt", "scenes/slalom.xml"), ("hybrid-rrt", "scenes/push_one.xml")] {
        let run = |name: &str, extra: &[&str]| {
            let out = dir.join(format!("{algorithm}-{name}.json"));
            let flags = [&["--iterations", "3000"][..], extra].concat();
            assert_eq!(plan(scene, algorithm, 4, &out, &flags).status.code(), Some(0), "{algorithm} {scene} {name}");
            read_json(&out)
        };
        let two = run("2", &["--threads", "2"]);
        let loaded = {
            let _load = BusyLoad::start(2);
            run("2-loaded", &["--threads", "2"])
        };
        let three = run("3", &["--threads", "3"]);
        let one = run("1-streams", &["--threads", "1", "--param", "iteration_streams=true"]);
        assert_eq!(two["stats"]["threads"], 2);
        assert_eq!(three["stats"]["threads"], 3);
        assert_eq!(same(two.clone()), same(loaded), "{algorithm}: two threads under load");
        assert_eq!(same(two.clone()), same(three), "{algorithm}: three threads");
        assert_eq!(same(two.clone()), same(one), "{algorithm}: one thread with iteration streams");
        let r = Command::new(bin()).arg("replay").arg(dir.join(format!("{algorithm}-2.json"))).output().unwrap();
        assert_eq!(r.status.code(), Some(0), "{}", String::from_utf8_lossy(&r.stdout));
    }
    // One thread on one stream is the plain search: another plan.
    let (one, two) = (dir.join("one.json"), dir.join("two.json"));
    let raw = ["--iterations", "3000", "--param", "shortcutters=none"];
    assert_eq!(plan("scenes/slalom.xml", "slice-rrt", 4, &one, &[&raw[..], &["--threads", "1"]].concat()).status.code(), Some(0));
    assert_eq!(plan("scenes/slalom.xml", "slice-rrt", 4, &two, &[&raw[..], &["--threads", "2"]].concat()).status.code(), Some(0));
    assert_eq!(read_json(&one)["stats"]["threads"], 1);
    assert_ne!(read_json(&one)["actions"], read_json(&two)["actions"]);
}

#[test]
fn a_bad_thread_count_is_refused_in_one_line() {
    let dir = TempDir::new("planner-threads-bad");
    for (threads, expect) in [("0", "--threads must be at least 1"), ("100000", "--threads 100000: at most 256"), ("two", "--threads")] {
        let out = dir.join("t.json");
        let o = plan("scenes/push_one.xml", "slice-rrt", 1, &out, &["--threads", threads]);
        let err = String::from_utf8_lossy(&o.stderr);
        assert_eq!(o.status.code(), Some(2), "{threads}: {err}");
        assert!(err.contains(expect), "{threads}: {err}");
        assert!(!out.exists(), "{threads}: a plan was written");
    }
}

#[test]
fn ctrl_c_during_improvement_writes_the_best_plan_so_far_and_it_replays() {
    let dir = TempDir::new("planner-improve-int");
    let out = dir.join("i.json");
    // How long the search and shortcutting take here, to signal well after them.
    let t = std::time::Instant::now();
    assert_eq!(plan("scenes/push_one.xml", "slice-rrt", 1, &dir.join("quick.json"), &["--iterations", "1500"]).status.code(), Some(0));
    let wait = (t.elapsed() * 3).max(std::time::Duration::from_secs(2));
    let mut child = Command::new(bin())
        .args(["plan", "scenes/push_one.xml", "--guidance", "simple", "--seed", "1", "--quiet", "--time-limit", "0", "--iterations", "1500", "--param", "improve_steps=1000000000", "--out"])
        .arg(&out)
        .spawn()
        .unwrap();
    std::thread::sleep(wait);
    assert!(child.try_wait().unwrap().is_none(), "improvement ended before the signal");
    assert!(Command::new("kill").args(["-INT", &child.id().to_string()]).status().unwrap().success());
    let started = std::time::Instant::now();
    let status = child.wait().unwrap();
    assert!(started.elapsed() < std::time::Duration::from_secs(30), "nudge did not stop after SIGINT");
    assert_eq!(status.code(), Some(0), "a solved plan stays solved when improvement is interrupted");
    let p = read_json(&out);
    assert_eq!(p["solved"], true);
    assert!(p["stats"]["improve_searches"].as_u64().unwrap() >= 1, "{}", p["stats"]);
    let r = Command::new(bin()).arg("replay").arg(&out).output().unwrap();
    assert_eq!(r.status.code(), Some(0), "{}", String::from_utf8_lossy(&r.stdout));
}

#[test]
fn every_shipped_scenes_readme_plan_replays_exactly() {
    // The README's main job on each shipped problem: `nudge plan SCENE` with its defaults
    // (bounded here by a step limit), then a replay as any MuJoCo client would do it.
    let dir = TempDir::new("planner-shipped");
    for scene in ["push_one", "slalom", "slalom_slippery", "slalom_disk", "two_boxes_wall", "movable_wall", "slalom_cylinder", "slalom_light"] {
        let out = dir.join(format!("{scene}.json"));
        let o = Command::new(bin()).args(["plan", &format!("scenes/{scene}.xml"), "--quiet", "--step-limit", "3000000", "--out"]).arg(&out).output().unwrap();
        assert!(matches!(o.status.code(), Some(0 | 1)), "{scene}: {}", String::from_utf8_lossy(&o.stderr));
        let r = Command::new(bin()).args(["replay", "--allow-unsolved"]).arg(&out).output().unwrap();
        assert_eq!(r.status.code(), Some(0), "{scene}: {}", String::from_utf8_lossy(&r.stdout));
    }
}

#[test]
fn unsolved_within_budget_exits_1_and_still_writes_the_plan() {
    let dir = TempDir::new("planner-unsolved");
    let out = dir.join("u.json");
    let o = plan("scenes/two_boxes_wall.xml", "rrt", 1, &out, &["--iterations", "2"]);
    assert_eq!(o.status.code(), Some(1), "{}", String::from_utf8_lossy(&o.stderr));
    let p = read_json(&out);
    assert_eq!(p["solved"], false);
    assert_eq!(p["stats"]["stop_reason"], "iterations");
    assert_eq!(p["stats"]["iterations"], 2);
    // An approximate plan replays too (it is not solved).
    let r = Command::new(bin()).args(["replay", "--allow-unsolved"]).arg(&out).output().unwrap();
    assert_eq!(r.status.code(), Some(0));
    // A budget of MuJoCo steps stops the search at the same iteration on every run.
    // The --step-limit flag wins over --param, as --iterations and --time-limit do.
    let capped = |name: &str, limit: &[&str]| {
        let out = dir.join(name);
        let o = plan("scenes/two_boxes_wall.xml", "rrt", 1, &out, limit);
        assert_eq!(o.status.code(), Some(1), "{}", String::from_utf8_lossy(&o.stderr));
        without_wall_clock(read_json(&out))
    };
    let p = capped("c1.json", &["--param", "step_limit=5000"]);
    assert_eq!(p["stats"]["stop_reason"], "step_limit");
    assert!(p["stats"]["mj_steps"].as_u64().unwrap() >= 5000 && p["stats"]["iterations"].as_u64().unwrap() < 10_000, "{}", p["stats"]);
    assert_eq!(p, capped("c2.json", &["--param", "step_limit=5000"]));
    assert_eq!(p, capped("c3.json", &["--param", "step_limit=1", "--step-limit", "5000"]));
}

#[test]
fn bad_planning_input_exits_2_with_its_own_message() {
    let dir = TempDir::new("planner-bad");
    let cases: &[(&[&str], &str)] = &[
        (&["tests/fixtures/plan_no_targets.xml"], "no object has a goal"),
        (&["tests/fixtures/plan_start_in_wall.xml"], "touching static obstacle 'wall'"),
        (&["tests/fixtures/plan_start_outside_workspace.xml"], "object 'box' starts outside the workspace"),
        (&["scenes/push_one.xml", "--algorithm", "astar"], "unknown algorithm"),
        (&["scenes/push_one.xml", "--guidance", "magic"], "expected simple, learned or GENERATOR/POLICY"),
        (&["scenes/push_one.xml", "--param", "goal_bias=2"], "goal_bias must be a probability"),
        (&["scenes/push_one.xml", "--param", "gaol_bias=0.2"], "unknown field"),
        (&["scenes/push_one.xml", "--param", "goal_bias"], "expected KEY=VALUE"),
        (&["scenes/push_one.xml", "--config", "does/not/exist.toml"], "cannot read the config"),
        (&["scenes/push_one.xml", "--iterations", "0"], "iterations must be at least 1"),
    ];
    for (args, needle) in cases {
        let o = Command::new(bin()).arg("plan").args(*args).arg("--quiet").arg("--out").arg(dir.join("x.json")).output().unwrap();
        let err = String::from_utf8_lossy(&o.stderr);
        assert_eq!(o.status.code(), Some(2), "{args:?}: {err}");
        assert!(err.contains(needle), "{args:?}: expected '{needle}' in: {err}");
        assert!(!err.contains("panicked"), "{err}");
        assert_eq!(err.trim().lines().count(), 1, "one-line error expected: {err}");
    }
}

#[test]
fn a_shortcut_safety_cap_too_large_for_the_clock_is_no_cap() {
    let dir = TempDir::new("planner-huge-cap");
    for cap in ["1e300", "1.7976931348623157e308"] {
        let out = dir.join("h.json");
        let o = plan("scenes/push_one.xml", "slice-rrt", 1, &out, &["--iterations", "1500", "--param", &format!("shortcut_time_s={cap}")]);
        assert_eq!(o.status.code(), Some(0), "{cap}: {}", String::from_utf8_lossy(&o.stderr));
        assert_eq!(read_json(&out)["stats"]["shortcut"]["wall_cap_hit"], false);
    }
}

#[test]
fn config_file_sets_parameters() {
    let dir = TempDir::new("planner-config");
    let cfg = dir.join("p.toml");
    std::fs::write(&cfg, "iterations = 3\ngoal_bias = 0.5\n").unwrap();
    let out = dir.join("c.json");
    let o = plan("scenes/two_boxes_wall.xml", "slice-rrt", 1, &out, &["--config", cfg.to_str().unwrap()]);
    assert_eq!(o.status.code(), Some(1));
    let p = read_json(&out);
    assert_eq!(p["stats"]["params"]["goal_bias"], 0.5);
    assert_eq!(p["stats"]["iterations"], 3);
}

#[test]
fn nudge_shortcut_shortens_a_written_plan_and_its_result_replays() {
    let dir = TempDir::new("planner-shortcut-command");
    let raw = dir.join("raw.json");
    let o = plan("scenes/slalom.xml", "slice-rrt", 1, &raw, &["--param", "shortcutters=none"]);
    assert_eq!(o.status.code(), Some(0), "{}", String::from_utf8_lossy(&o.stderr));
    let short = dir.join("short.json");
    let run = |out: &Path| Command::new(bin()).arg("shortcut").arg(&raw).arg("--out").arg(out).arg("--quiet").output().unwrap();
    let s = run(&short);
    assert_eq!(s.status.code(), Some(0), "{}", String::from_utf8_lossy(&s.stderr));
    let (before, after) = (read_json(&raw), read_json(&short));
    // Unshortened, the plan is the first solution: its object moves are its `transfer` actions
    // (whatever the planner drew them as) and at most its random ones.
    let moves = &before["stats"]["first_solution_object_moves"];
    let count = |kind: &str| before["actions"].as_array().unwrap().iter().filter(|a| a["kind"] == kind).count() as u64;
    let of = |key: &str| moves[key].as_u64().unwrap_or_else(|| panic!("{key} in {moves}"));
    assert_eq!(of("transfers") + of("transits"), count("transfer"), "{moves}");
    assert!(of("random") <= count("random"), "{moves}");
    assert!(after["stats"]["first_solution_object_moves"].is_null(), "a plan file does not say what its actions were drawn as");
    let n = |p: &serde_json::Value| p["actions"].as_array().unwrap().len();
    assert!(n(&after) < n(&before), "{} -> {} actions", n(&before), n(&after));
    assert_eq!(after["stats"]["plan_actions_before_shortcut"].as_u64(), Some(n(&before) as u64));
    let budget = after["stats"]["shortcut"]["budget_steps"].as_u64().unwrap();
    assert_eq!(budget, before["stats"]["first_solution_mj_steps"].as_u64().unwrap(), "the default budget is one search's steps");
    assert!(after["stats"]["shortcut"]["mj_steps"].as_u64().unwrap() <= budget);
    let r = Command::new(bin()).arg("replay").arg(&short).output().unwrap();
    assert_eq!(r.status.code(), Some(0), "{}", String::from_utf8_lossy(&r.stdout));
    // The same plan and seed give the same shortcut plan.
    let again = dir.join("again.json");
    assert_eq!(run(&again).status.code(), Some(0));
    assert_eq!(without_wall_clock(read_json(&again))["actions"], without_wall_clock(after)["actions"]);
}

#[test]
fn a_movable_obstacle_across_the_way_is_passed_off_centre_in_a_short_plan() {
    // movable_wall: the box's straight way to its goal crosses the movable wall, which jams in
    // the pocket's mouth when pushed square; the carry shortcutter sends the box through it off
    // centre, so that the wall swings aside, and the plan becomes a straight carry.
    let dir = TempDir::new("planner-movable-wall");
    let raw = dir.join("raw.json");
    let o = Command::new(bin()).args(["plan", "scenes/movable_wall.xml", "--seed", "6", "--threads", "1", "--time-limit", "0", "--quiet", "--param", "shortcutters=none", "--out"]).arg(&raw).output().unwrap();
    assert_eq!(o.status.code(), Some(0), "{}", String::from_utf8_lossy(&o.stderr));
    let short = dir.join("short.json");
    let s = Command::new(bin()).arg("shortcut").arg(&raw).args(["--param", "shortcutters=carry", "--quiet", "--out"]).arg(&short).output().unwrap();
    assert_eq!(s.status.code(), Some(0), "{}", String::from_utf8_lossy(&s.stderr));
    let after = read_json(&short);
    let n = after["actions"].as_array().unwrap().len();
    assert!(n <= 10, "{n} actions");
    assert_eq!(after["stats"]["shortcut"]["accepted"][0], serde_json::json!(["carry", 1]), "{}", after["stats"]["shortcut"]);
    let r = Command::new(bin()).arg("replay").arg(&short).output().unwrap();
    assert_eq!(r.status.code(), Some(0), "{}", String::from_utf8_lossy(&r.stdout));
}

#[test]
fn nudge_shortcut_refuses_a_plan_that_does_not_reach_the_goal_or_does_not_reproduce() {
    let dir = TempDir::new("planner-shortcut-bad");
    let raw = dir.join("raw.json");
    assert_eq!(plan("scenes/push_one.xml", "slice-rrt", 1, &raw, &["--param", "shortcutters=none"]).status.code(), Some(0));
    let mut p = read_json(&raw);
    let one_line = |path: &Path, needle: &str| {
        let o = Command::new(bin()).arg("shortcut").arg(path).arg("--out").arg(dir.join("x.json")).output().unwrap();
        let err = String::from_utf8_lossy(&o.stderr).to_string();
        assert_eq!(o.status.code(), Some(2), "{err}");
        assert_eq!(err.lines().count(), 1, "{err}");
        assert!(err.contains(&path.display().to_string()) && err.contains(needle), "{err}");
    };
    // Cut before the goal.
    let mut cut = p.clone();
    cut["actions"].as_array_mut().unwrap().truncate(1);
    let cut_path = dir.join("cut.json");
    std::fs::write(&cut_path, serde_json::to_string(&cut).unwrap()).unwrap();
    one_line(&cut_path, "does not bring every target into its goal");
    // A rest state that the physics does not give.
    p["actions"][0]["qpos"][0] = serde_json::json!(p["actions"][0]["qpos"][0].as_f64().unwrap() + 0.01);
    let bent = dir.join("bent.json");
    std::fs::write(&bent, serde_json::to_string(&p).unwrap()).unwrap();
    one_line(&bent, "actions[0] does not come to rest where the plan says");
}
