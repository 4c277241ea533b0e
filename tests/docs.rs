//! The documentation a user reads is the project's own and true: the command reference is the
//! program's current one, nothing points outside the repository, and every relative link of the
//! README and docs/ leads to a file that exists.

mod common;

use common::repo;
use std::path::{Path, PathBuf};
use std::process::Command;

fn user_docs() -> Vec<PathBuf> {
    let mut files = vec![repo().join("README.md"), repo().join("python/README.md"), repo().join("scenes/README.md")];
    let mut docs: Vec<PathBuf> = std::fs::read_dir(repo().join("docs")).unwrap().map(|e| e.unwrap().path()).filter(|p| p.extension().is_some_and(|e| e == "md")).collect();
    docs.sort();
    files.extend(docs);
    files
}

#[test]
fn the_committed_command_reference_is_current() {
    let out = Command::new(env!("CARGO_BIN_EXE_nudge")).arg("markdown-help").output().expect("run nudge");
    assert_eq!(out.status.code(), Some(0));
    let generated = String::from_utf8(out.stdout).unwrap();
    let committed = std::fs::read_to_string(repo().join("docs/commands.md")).unwrap();
    assert!(
        generated == committed,
        "docs/commands.md is out of date: run `target/release/nudge markdown-help > docs/commands.md` (first differing line: {:?})",
        generated.lines().zip(committed.lines()).find(|(a, b)| a != b)
    );
    // Every command and every flag of `plan` is in it.
    for needle in ["## `nudge plan`", "## `nudge replay`", "## `nudge render`", "`--step-limit <STEP_LIMIT>`", "`--frame-every <FRAME_EVERY>`", "`--budgets", "## `nudge bench-physics`"] {
        assert!(committed.contains(needle), "{needle}");
    }
}

#[test]
fn the_docs_never_send_a_user_outside_the_repository() {
    for file in user_docs() {
        let text = std::fs::read_to_string(&file).unwrap();
        for outside in ["shared/guide.md", "shared/anchors.md", "/work/"] {
            assert!(!text.contains(outside), "{} mentions {outside}, which a user's checkout does not have", file.display());
        }
    }
}

/// The targets of `[text](target)` links that are not URLs or anchors.
fn relative_links(text: &str) -> Vec<String> {
    let mut out = Vec::new();
    let mut rest = text;
    while let Some(i) = rest.find("](") {
        rest = &rest[i + 2..];
        let Some(end) = rest.find(')') else { break };
        let target = rest[..end].split('#').next().unwrap_or("").trim();
        if !target.is_empty() && !target.contains("://") && !target.starts_with("mailto:") && !target.contains(' ') {
            out.push(target.to_string());
        }
    }
    out
}

#[test]
fn every_relative_link_of_the_docs_leads_to_a_file() {
    let mut checked = 0;
    for file in user_docs() {
        let text = std::fs::read_to_string(&file).unwrap();
        let folder = file.parent().unwrap_or(Path::new("."));
        for target in relative_links(&text) {
            assert!(folder.join(&target).exists(), "{}: the link {target} leads nowhere", file.display());
            checked += 1;
        }
    }
    assert!(checked > 20, "only {checked} links found: is the link reader broken?");
}
