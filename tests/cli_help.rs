//! A command line that helps (a newcomer's first contact): usage and the command list with no
//! arguments, missing arguments named, a closed pipe ending quietly with exit 0, `--quiet`
//! quiet, outputs checked against their extensions, and messages in words, not enum names.

mod common;

use common::{assert_bad_input, repo, Out, TempDir};
use std::io::{BufRead, BufReader};
use std::path::Path;
use std::process::{Command, Stdio};

fn bin() -> &'static str {
    env!("CARGO_BIN_EXE_nudge")
}

fn nudge(dir: &Path, args: &[&str]) -> Out {
    Out::from_output(Command::new(bin()).args(args).current_dir(dir).output().expect("run nudge"), &args)
}

#[test]
fn plain_nudge_prints_the_usage_and_every_command() {
    let out = nudge(&repo(), &[]);
    assert_eq!(out.code, 2, "{out:?}");
    assert!(out.stderr.contains("Usage: nudge <COMMAND>"), "{out:?}");
    for command in ["inspect", "simulate", "plan", "replay", "render", "shortcut", "datagen", "bench", "eval-guidance", "bench-physics", "bench-guidance", "robot"] {
        assert!(out.stderr.lines().any(|l| l.trim_start().starts_with(&format!("{command} "))), "{command} missing from the command list: {out:?}");
    }
    assert!(!out.stderr.contains("markdown-help"), "the hidden command stays hidden: {out:?}");
    // A command group without its subcommand lists them too.
    let out = nudge(&repo(), &["bench"]);
    assert_eq!(out.code, 2, "{out:?}");
    for sub in ["run", "merge", "report"] {
        assert!(out.stderr.lines().any(|l| l.trim_start().starts_with(&format!("{sub} "))), "{sub}: {out:?}");
    }
}

#[test]
fn missing_required_arguments_are_named() {
    let r = repo();
    assert_bad_input(&nudge(&r, &["plan"]), &["required", "<SCENE>"], "plan");
    assert_bad_input(&nudge(&r, &["simulate", "scenes/push_one.xml"]), &["--action", "--out"], "simulate");
    assert_bad_input(&nudge(&r, &["render", "scenes/push_one.xml"]), &["--out"], "render");
    assert_bad_input(&nudge(&r, &["replay"]), &["<PLAN>"], "replay");
}

#[test]
fn a_closed_pipe_ends_quietly_with_exit_0() {
    // `nudge bench-physics --json | head -1`: the reader takes one line and goes; the next
    // line meets a closed pipe.
    let mut child = Command::new(bin())
        .args(["bench-physics", "scenes/push_one.xml", "scenes/slalom.xml", "scenes/two_boxes_wall.xml", "--json", "--actions", "3", "--rounds", "1"])
        .current_dir(repo())
        .stdout(Stdio::piped())
        .stderr(Stdio::piped())
        .spawn()
        .expect("run nudge");
    let mut first = String::new();
    BufReader::new(child.stdout.take().expect("stdout")).read_line(&mut first).expect("one line");
    assert!(first.starts_with('{'), "{first}");
    // The reader is dropped here: the pipe is closed.
    let out = Out::from_output(child.wait_with_output().expect("wait"), &"bench-physics | head -1");
    assert_eq!(out.code, 0, "{out:?}");
    assert!(out.stderr.trim().is_empty(), "nothing to say about a reader that left: {out:?}");
}

#[test]
fn quiet_plans_and_benchmarks_print_nothing() {
    let t = TempDir::with_scenes("quiet");
    let out = nudge(&t, &["plan", "scenes/push_one.xml", "--guidance", "simple", "--threads", "1", "--iterations", "2", "--out", "p.json", "--quiet"]);
    assert_eq!(out.code, 1, "two iterations do not solve push_one: {out:?}");
    assert_eq!(out.stderr, "", "--quiet: {out:?}");
    assert!(t.join("p.json").exists());
    let out = nudge(&t, &["bench", "run", "--scenes", "scenes/push_one.xml", "--configs", "rrt", "--trials", "1", "--iterations", "2", "--time-cap", "0", "--threads", "1", "--records", "r.jsonl", "--quiet"]);
    assert_eq!(out.code, 0, "{out:?}");
    assert_eq!(out.stderr, "", "--quiet: {out:?}");
    assert_eq!(std::fs::read_to_string(t.join("r.jsonl")).unwrap().lines().count(), 1);
    // Without --quiet, both say what happened.
    let out = nudge(&t, &["bench", "run", "--scenes", "scenes/push_one.xml", "--configs", "rrt", "--trials", "1", "--iterations", "2", "--time-cap", "0", "--threads", "1", "--records", "r2.jsonl"]);
    assert!(out.stderr.contains("1 trials run"), "{out:?}");
}

#[test]
fn outputs_are_checked_against_their_extensions_before_any_work() {
    let t = TempDir::with_scenes("extensions");
    let cases: &[(&[&str], &str, &[&str])] = &[
        (&["eval-guidance", "--robot", "mjcf/robots/gripper.xml", "--attempts", "1", "--picture", "fig.png"], "fig.png", &["fig.png", "SVG", ".svg"]),
        (&["plan", "scenes/push_one.xml", "--out", "plan.png"], "plan.png", &["plan.png", "JSON", ".json"]),
        (&["simulate", "scenes/push_one.xml", "--action", "0.3,0,0,1", "--out", "plan.txt"], "plan.txt", &["plan.txt", ".json"]),
        (&["datagen", "--robot", "mjcf/robots/gripper.xml", "--samples", "10", "--out", "data.csv"], "data.csv", &["data.csv", ".npz"]),
        (&["render", "scenes/push_one.xml", "--out", "scene.jpg"], "scene.jpg", &["scene.jpg"]),
    ];
    for (args, file, needles) in cases {
        assert_bad_input(&nudge(&t, args), needles, &format!("{args:?}"));
        assert!(!t.join(file).exists(), "{args:?}: nothing written to {file}");
    }
    // The right extension, in any case, is taken.
    let out = nudge(&t, &["eval-guidance", "--robot", "mjcf/robots/gripper.xml", "--guidance", "simple", "--attempts", "1", "--picture", "fig.SVG"]);
    assert_eq!(out.code, 0, "{out:?}");
    assert!(std::fs::read_to_string(t.join("fig.SVG")).unwrap().starts_with("<svg"));
}

#[test]
fn messages_use_words_not_enum_names() {
    let t = TempDir::with_scenes("words");
    let out = nudge(&t, &["plan", "scenes/push_one.xml", "--guidance", "simple", "--threads", "1", "--iterations", "2", "--out", "p.json"]);
    assert_eq!(out.code, 1, "{out:?}");
    assert!(out.stderr.contains("no solution: the iteration limit was reached; wrote the closest approach to p.json"), "{out:?}");
    for internal in ["Iterations", "Solved", "StepLimit", "TimeLimit", "Interrupted", "within the budget ("] {
        assert!(!out.stderr.contains(internal), "{internal}: {out:?}");
    }
    let out = nudge(&t, &["plan", "scenes/push_one.xml", "--guidance", "simple", "--threads", "1", "--step-limit", "3000", "--out", "p.json"]);
    assert!(out.stderr.contains("the MuJoCo step limit was reached"), "{out:?}");
    let out = nudge(&t, &["simulate", "scenes/push_one.xml", "--action", "0.3,0,0,1", "--out", "s.json"]);
    assert!(out.stderr.contains("action 0: transit ctrl"), "{out:?}");
}

#[test]
fn ctrl_c_before_a_solution_says_interrupted_not_out_of_budget() {
    let t = TempDir::with_scenes("words-interrupt");
    let mut child = Command::new(bin())
        .args(["plan", "scenes/slalom.xml", "--algorithm", "rrt", "--threads", "1", "--time-limit", "0", "--iterations", "1000000", "--out", "p.json"])
        .current_dir(t.path())
        .stderr(Stdio::piped())
        .spawn()
        .expect("run nudge");
    std::thread::sleep(std::time::Duration::from_millis(1500));
    assert!(child.try_wait().unwrap().is_none(), "rrt solved slalom before the signal");
    assert!(Command::new("kill").args(["-INT", &child.id().to_string()]).status().unwrap().success());
    let out = Out::from_output(child.wait_with_output().expect("wait"), &"plan slalom, Ctrl-C");
    assert_eq!(out.code, 1, "{out:?}");
    assert!(out.stderr.contains("not solved after"), "{out:?}");
    assert!(out.stderr.contains("interrupted (Ctrl-C) before a solution was found; wrote the closest approach to p.json"), "{out:?}");
    assert!(!out.stderr.contains("budget"), "{out:?}");
}
