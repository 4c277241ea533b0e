//! Helpers shared by the command-line integration tests (`mod common;` in each test file).
#![allow(dead_code)] // each test file uses a different part

use std::path::{Path, PathBuf};

pub fn repo() -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR"))
}

/// A fresh folder under the system temp dir (the `tempfile` crate's: a unique name, removed
/// when dropped).
pub struct TempDir(tempfile::TempDir);

impl TempDir {
    pub fn new(name: &str) -> TempDir {
        TempDir(tempfile::Builder::new().prefix(&format!("nudge-test-{name}-")).tempdir().expect("create temp dir"))
    }
    /// A temp dir holding copies of `scenes/` and `mjcf/`, so scenes can be edited there.
    pub fn with_scenes(name: &str) -> TempDir {
        let t = TempDir::new(name);
        copy_dir(&repo().join("scenes"), &t.join("scenes"));
        copy_dir(&repo().join("mjcf"), &t.join("mjcf"));
        t
    }
    pub fn path(&self) -> &Path {
        self.0.path()
    }
    pub fn join(&self, p: impl AsRef<Path>) -> PathBuf {
        self.0.path().join(p)
    }
}

/// A `&TempDir` goes wherever a `&Path` does.
impl std::ops::Deref for TempDir {
    type Target = Path;
    fn deref(&self) -> &Path {
        self.0.path()
    }
}

pub fn copy_dir(from: &Path, to: &Path) {
    std::fs::create_dir_all(to).expect("create dir");
    for entry in std::fs::read_dir(from).expect("read dir") {
        let entry = entry.expect("dir entry");
        let target = to.join(entry.file_name());
        if entry.file_type().expect("file type").is_dir() {
            copy_dir(&entry.path(), &target);
        } else {
            std::fs::copy(entry.path(), &target).expect("copy file");
        }
    }
}

/// A finished `nudge` process: exit code and its output as text.
pub struct Out {
    pub code: i32,
    pub stdout: String,
    pub stderr: String,
}

impl std::fmt::Debug for Out {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        write!(f, "exit {}\n--- stdout\n{}\n--- stderr\n{}", self.code, self.stdout, self.stderr)
    }
}

impl Out {
    /// The process's result; never a panic, never a signal (`args` name it in the failure).
    pub fn from_output(o: std::process::Output, args: &dyn std::fmt::Debug) -> Out {
        let out = Out { code: o.status.code().unwrap_or(-1), stdout: String::from_utf8_lossy(&o.stdout).into_owned(), stderr: String::from_utf8_lossy(&o.stderr).into_owned() };
        assert!(!out.stderr.contains("panicked"), "nudge {args:?} panicked: {out:?}");
        assert!(out.code >= 0, "nudge {args:?} was killed by a signal: {out:?}");
        out
    }
}

/// Exit 2 with exactly one line on stderr: an error line (`nudge: error: ...`) containing every
/// needle. `what` names the case in the failure.
pub fn assert_bad_input(out: &Out, needles: &[&str], what: &str) {
    assert_eq!(out.code, 2, "{what}: expected exit 2 (bad input): {out:?}");
    let lines: Vec<&str> = out.stderr.lines().filter(|l| !l.trim().is_empty()).collect();
    assert_eq!(lines.len(), 1, "{what}: expected a one-line message on stderr: {out:?}");
    assert!(lines[0].starts_with("nudge: error: "), "{what}: {out:?}");
    for n in needles {
        assert!(lines[0].contains(n), "{what}: stderr should mention {n:?}: {out:?}");
    }
}
