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
    let dir = std::env::temp_dir().join(format!("nudge-datagen-test-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let (a, b, c) = (dir.join("a.npz"), dir.join("b.npz"), dir.join("c.npz"));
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
