//! `oscillate serve`: the web page and JSON API (`src/server/`).

use super::files::load_exercises;
use super::output::{ExitCode, Output};
use std::net::IpAddr;
use std::path::PathBuf;

/// Arguments of `oscillate serve`.
#[derive(clap::Args, Debug)]
#[command(
    after_help = "Serves the page (Solve, Practice, Pendulum, Grade) and the JSON API (/api/solve, /api/eval, /api/check, /api/period, /api/plot, /api/grade) on loopback unless told otherwise. Everything is in the binary; it needs no network.\n\nExamples:\n  oscillate serve\n  oscillate serve --port 8080 --exercises exercises/"
)]
pub struct ServeArgs {
    /// The address to listen on. The default is loopback, reachable only
    /// from this machine; 0.0.0.0 opens it to the network (there is no
    /// login).
    #[arg(long, default_value = "127.0.0.1")]
    host: IpAddr,
    /// The port (0 picks a free one and prints it).
    #[arg(long, default_value_t = 8000)]
    port: u16,
    /// Exercise files or directories for Practice and Grade (default: the
    /// section's exercises built into the program); repeat for several.
    #[arg(long, value_name = "PATH")]
    exercises: Vec<PathBuf>,
    /// Seconds one class upload may take to grade (POST /api/grade and the
    /// Grade page); past them grading stops and the upload is answered 413
    /// with a message to grade the class with `oscillate grade`. Every other
    /// request gets 10 s.
    #[arg(long, value_name = "SECONDS", default_value_t = crate::server::DEFAULT_GRADE_SECONDS, value_parser = clap::value_parser!(u64).range(1..=3600))]
    grade_seconds: u64,
}

/// Runs `oscillate serve` until the process is stopped.
pub fn run(args: ServeArgs, out: &mut Output) -> ExitCode {
    let exercises = match load_exercises(&args.exercises) {
        Ok(e) => e,
        Err(message) => {
            out.error(&message);
            return ExitCode::BadInput;
        }
    };
    crate::server::run(
        crate::server::Config {
            host: args.host,
            port: args.port,
            exercises,
            grade_time: std::time::Duration::from_secs(args.grade_seconds),
        },
        out,
    )
}
