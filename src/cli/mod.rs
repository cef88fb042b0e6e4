//! Command-line parsing (clap derive) and dispatch. Every command prints
//! through one [`output::Output`] and returns an [`output::ExitCode`]: 0
//! success, 1 a checked answer is wrong (`check`) or an identity fails
//! (`identities`), 2 the command's own input is bad or its output cannot be
//! written (the reason on stderr), 141 the reader of standard output went
//! away (nothing printed).

mod args;
// The commands whose request functions the web server calls too.
pub mod check;
mod encoding;
mod eval;
mod exercises;
mod files;
pub mod grade;
mod identities;
mod numbers;
pub mod output;
pub mod period;
pub mod plot;
mod serve;
mod simulate;
pub mod solve;

use clap::{Parser, Subcommand};
use output::{ExitCode, Output};

/// Teaches and checks the mathematics of pendulums and mass–spring systems.
#[derive(Parser, Debug)]
#[command(name = "oscillate", version, about, long_about = None)]
struct Cli {
    #[command(subcommand)]
    command: Command,
}

#[derive(Subcommand, Debug)]
enum Command {
    /// Show how an expression is read and what it is worth.
    Eval(eval::EvalArgs),
    /// Solve a linear second-order equation, with every step.
    Solve(solve::SolveArgs),
    /// Check an answer x(t) against the solution of an initial value problem.
    Check(check::CheckArgs),
    /// Grade a class's submissions against exercise files.
    Grade(grade::GradeArgs),
    /// List, show and key the exercises.
    Exercises(exercises::ExercisesArgs),
    /// The pendulum's small-angle and exact periods.
    Period(period::PeriodArgs),
    /// Integrate any second-order equation numerically.
    Simulate(simulate::SimulateArgs),
    /// Check Problem 5's identities about the maxima of underdamped motion.
    Identities(identities::IdentitiesArgs),
    /// Draw x(t), T(α) or the nonlinear pendulum to an SVG file.
    Plot(plot::PlotArgs),
    /// Serve the web page and JSON API (loopback by default).
    Serve(serve::ServeArgs),
}

/// Runs the command line and returns the process exit code.
pub fn run() -> i32 {
    let mut out = Output::new();
    let code = match Cli::try_parse() {
        Ok(cli) => dispatch(cli.command, &mut out),
        Err(e) => {
            // clap's help and errors go through the same writer as
            // everything else: `--help | head -1` must not panic, and an
            // error that quotes a bad argument shows it escaped.
            let text = e.render().to_string();
            if e.use_stderr() {
                out.note(text.trim_end());
                ExitCode::BadInput
            } else {
                out.print(&text);
                ExitCode::Success
            }
        }
    };
    out.finish(code).code()
}

fn dispatch(command: Command, out: &mut Output) -> ExitCode {
    match command {
        Command::Eval(args) => eval::run(args, out),
        Command::Solve(args) => solve::run(args, out),
        Command::Check(args) => check::run(args, out),
        Command::Grade(args) => grade::run(args, out),
        Command::Exercises(args) => exercises::run(args, out),
        Command::Period(args) => period::run(args, out),
        Command::Simulate(args) => simulate::run(args, out),
        Command::Identities(args) => identities::run(args, out),
        Command::Plot(args) => plot::run(args, out),
        Command::Serve(args) => serve::run(args, out),
    }
}
