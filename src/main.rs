//! The `nudge` command: parse, run, and map every error to an exit code in one place
//! (0 success, 1 valid input but no solution or a replay mismatch, 2 bad input).

mod cli;

use clap::error::ErrorKind;
use clap::Parser;
use std::process::ExitCode;

fn main() -> ExitCode {
    let args = match cli::Cli::try_parse() {
        Ok(a) => a,
        Err(e) if !e.use_stderr() => {
            // --help and --version.
            let _ = e.print();
            return ExitCode::SUCCESS;
        }
        Err(e) if e.kind() == ErrorKind::DisplayHelpOnMissingArgumentOrSubcommand => {
            // Plain `nudge` (or `nudge bench`): the usage and the list of commands, as cargo
            // does, on stderr with exit 2.
            eprint!("{}", e.render());
            return ExitCode::from(2);
        }
        Err(e) => {
            eprintln!("nudge: error: {}", clap_one_line(&e.render().to_string()));
            return ExitCode::from(2);
        }
    };
    match cli::run(args) {
        Ok(cli::Outcome::Success) => ExitCode::SUCCESS,
        Ok(cli::Outcome::Failure(message)) => {
            eprintln!("nudge: {}", one_line(&message));
            ExitCode::from(1)
        }
        Ok(cli::Outcome::QuietFailure) => ExitCode::from(1),
        Err(e) => {
            eprintln!("nudge: error: {}", one_line(&e.to_string()));
            ExitCode::from(e.exit_code() as u8)
        }
    }
}

/// clap's message in one line: its first line says what is wrong; a first line ending in a
/// colon ("the following required arguments were not provided:") takes the indented lines
/// after it (the arguments), so that the line names them. The usage and the hint are dropped.
fn clap_one_line(text: &str) -> String {
    let mut lines = text.lines().filter(|l| !l.trim().is_empty());
    let first = lines.next().unwrap_or("invalid arguments").trim_start_matches("error: ").trim_end().to_string();
    if !first.ends_with(':') {
        return first;
    }
    let named: Vec<&str> = lines.take_while(|l| l.starts_with(' ')).map(str::trim).collect();
    if named.is_empty() {
        first.trim_end_matches(':').to_string()
    } else {
        format!("{} {}", first, named.join(", "))
    }
}

/// A message is one line, whatever it quotes: a name in a scene may hold a line break.
fn one_line(message: &str) -> String {
    message.replace('\r', "\\r").replace('\n', "\\n")
}
