//! The `nudge` command: parse, run, and map every error to an exit code in one place
//! (0 success, 1 valid input but no solution or a replay mismatch, 2 bad input).

mod cli;

use clap::Parser;
use std::process::ExitCode;

fn main() -> ExitCode {
    let args = cli::Cli::parse();
    match cli::run(args) {
        Ok(cli::Outcome::Success) => ExitCode::SUCCESS,
        Ok(cli::Outcome::Failure(message)) => {
            eprintln!("nudge: {message}");
            ExitCode::from(1)
        }
        Err(e) => {
            eprintln!("nudge: error: {e}");
            ExitCode::from(e.exit_code() as u8)
        }
    }
}
