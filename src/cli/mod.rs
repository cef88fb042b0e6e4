//! Command-line parsing (clap derive) and dispatch. Exit codes, for every
//! command: 0 success, 1 a checked answer is wrong (`check`), 2 the command's
//! own input is bad (it does not parse, a file is missing, a value is out of
//! range), with the reason on stderr.

mod args;
// The commands whose request functions the web server calls too.
pub mod check;
mod eval;
mod exercises;
mod files;
mod grade;
mod identities;
mod numbers;
mod output;
pub mod period;
pub mod plot;
mod serve;
mod simulate;
pub mod solve;

use clap::{Parser, Subcommand};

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
    let cli = match Cli::try_parse() {
        Ok(cli) => cli,
        Err(e) => {
            let code = if e.use_stderr() { 2 } else { 0 };
            let _ = e.print();
            return code;
        }
    };
    match cli.command {
        Command::Eval(args) => eval::run(args),
        Command::Solve(args) => solve::run(args),
        Command::Check(args) => check::run(args),
        Command::Grade(args) => grade::run(args),
        Command::Exercises(args) => exercises::run(args),
        Command::Period(args) => period::run(args),
        Command::Simulate(args) => simulate::run(args),
        Command::Identities(args) => identities::run(args),
        Command::Plot(args) => plot::run(args),
        Command::Serve(args) => serve::run(args),
    }
}
