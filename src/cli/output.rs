//! Writing command output to stdout, and the words messages use for the library's enums.

use std::io::Write;

/// Writes to stdout and flushes. A reader that went away (`EPIPE`: `nudge ... | head -1`) ends
/// the process with exit 0 and no message, like ripgrep and cargo; Rust's `println!` would
/// panic there. Any other error (a full disk) ends it with exit 2 and one line.
pub fn write_stdout(args: std::fmt::Arguments) {
    let mut out = std::io::stdout().lock();
    if let Err(e) = out.write_fmt(args).and_then(|_| out.flush()) {
        if e.kind() == std::io::ErrorKind::BrokenPipe {
            std::process::exit(0);
        }
        eprintln!("nudge: error: cannot write the output: {e}");
        std::process::exit(2);
    }
}

/// Why a search stopped, in the words a message uses ("stopped by ...").
pub fn stop_reason_words(reason: nudge::planner::StopReason) -> &'static str {
    use nudge::planner::StopReason;
    match reason {
        StopReason::Solved => "every target reached its goal",
        StopReason::Iterations => "the iteration limit was reached",
        StopReason::TimeLimit => "the time limit was reached",
        StopReason::StepLimit => "the MuJoCo step limit was reached",
        StopReason::Interrupted => "interrupted (Ctrl-C)",
    }
}
