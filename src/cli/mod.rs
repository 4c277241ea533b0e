//! Command-line arguments, parsed once into validated settings, and the commands.

/// `println!` for command output: a closed pipe (`nudge ... | head -1`) ends the process
/// quietly with exit 0, as the reader has all it wanted; any other write error is reported.
macro_rules! outln {
    () => {
        $crate::cli::output::write_stdout(format_args!("\n"))
    };
    ($($arg:tt)*) => {
        $crate::cli::output::write_stdout(format_args!("{}\n", format_args!($($arg)*)))
    };
}

/// `print!` for command output, with [`outln!`]'s handling of a closed pipe.
macro_rules! out {
    ($($arg:tt)*) => {
        $crate::cli::output::write_stdout(format_args!($($arg)*))
    };
}

mod bench;
mod bench_guidance;
mod bench_physics;
mod crosscheck;
mod datagen;
mod eval_guidance;
mod inspect;
pub mod output;
mod physics_args;
mod plan;
mod progress;
mod render;
mod replay;
mod robot;
mod shortcut;
mod simulate;

use clap::{Parser, Subcommand};
pub use physics_args::{EngineArg, PhysicsArgs};

/// What a command that ran to the end found.
pub enum Outcome {
    Success,
    /// Valid input, but no solution or a replay that does not reproduce (exit 1).
    Failure(String),
    /// A failure the user asked not to be told about (`--quiet`): exit 1, nothing printed.
    QuietFailure,
}

impl Outcome {
    /// A failure, said or not: `--quiet` keeps the exit code and drops the message.
    pub fn failure(quiet: bool, message: String) -> Outcome {
        if quiet {
            Outcome::QuietFailure
        } else {
            Outcome::Failure(message)
        }
    }
}

#[derive(Parser, Debug)]
#[command(name = "nudge", version, arg_required_else_help = true, about = "Non-prehensile rearrangement planning in MuJoCo: push objects into their goals")]
pub struct Cli {
    #[command(subcommand)]
    pub command: Command,
}

#[derive(Subcommand, Debug)]
pub enum Command {
    /// Print what the planner sees in a scene (robot, objects and properties, goals, obstacles).
    Inspect(inspect::InspectArgs),
    /// Propagate hand-given actions through MuJoCo and write them as a plan.
    Simulate(simulate::SimulateArgs),
    /// Plan pushing actions that bring every target into its goal.
    Plan(plan::PlanArgs),
    /// Generate training data: robot-object pushes in an obstacle-free world (.npz).
    Datagen(datagen::DatagenArgs),
    /// Benchmark planners: trials, records, reports.
    Bench(bench::BenchArgs),
    /// Compare learned and simple guidance in the obstacle-free world (and draw Fig. 2a).
    EvalGuidance(eval_guidance::EvalArgs),
    /// Measure the MuJoCo bridge: bare mj_step rate against propagate, side by side.
    BenchPhysics(bench_physics::BenchPhysicsArgs),
    /// Measure guidance latency: generator per call and per sample by batch size, policy per query.
    BenchGuidance(bench_guidance::BenchGuidanceArgs),
    /// Draw a scene or a plan top-down (.svg, .png, or an animated .gif of a plan).
    Render(render::RenderArgs),
    /// Shortcut a written plan (one planned with `shortcutters=none`, say) within a step budget.
    Shortcut(shortcut::ShortcutArgs),
    /// Robots from other descriptions: `nudge robot import ROBOT.urdf --out mjcf/robots/NAME.xml`.
    Robot(robot::RobotArgs),
    /// Re-simulate a plan and check that it reproduces (to 1e-9) and reaches every goal.
    Replay(replay::ReplayArgs),
    /// Replay a plan open loop in another engine (or under other physics) and report, action
    /// by action, how far every rest pose, rest time and validity diverge.
    Crosscheck(crosscheck::CrosscheckArgs),
    /// Print this command reference as Markdown (docs/commands.md is its output).
    #[command(hide = true)]
    MarkdownHelp,
}

/// The command reference, generated from the argument definitions (docs/commands.md).
pub fn markdown_help() -> String {
    let options = clap_markdown::MarkdownOptions::new().title("nudge command reference".into()).show_footer(false).show_table_of_contents(true);
    let text = clap_markdown::help_markdown_custom::<Cli>(&options);
    let intro = "Generated from the command's own argument definitions by `nudge markdown-help` (a test checks that this copy is current; after changing a flag run `target/release/nudge markdown-help > docs/commands.md`). Exit codes, the physics flags and the plan format are described in [the user guide](README.md).\n\n";
    match text.split_once("\n\n") {
        Some((title, rest)) => format!("{title}\n\n{intro}{rest}"),
        None => text,
    }
}

pub fn run(cli: Cli) -> Result<Outcome, nudge::Error> {
    match cli.command {
        Command::Inspect(a) => inspect::run(a),
        Command::Simulate(a) => simulate::run(a),
        Command::Replay(a) => replay::run(a),
        Command::Plan(a) => plan::run(a),
        Command::BenchPhysics(a) => bench_physics::run(a),
        Command::BenchGuidance(a) => bench_guidance::run(a),
        Command::Datagen(a) => datagen::run(a),
        Command::Bench(a) => bench::run(a),
        Command::EvalGuidance(a) => eval_guidance::run(a),
        Command::Render(a) => render::run(a),
        Command::Shortcut(a) => shortcut::run(a),
        Command::Robot(a) => robot::run(a),
        Command::MarkdownHelp => {
            out!("{}", markdown_help());
            Ok(Outcome::Success)
        }
        Command::Crosscheck(a) => crosscheck::run(a),
    }
}
