//! `oscillate solve`: the section's derivation, done for the student's own
//! equation.

use super::args::{parse_params, SystemArgs};
use super::output::{ExitCode, Output};
use oscillate::ode::{solve_text, SolveError};
use oscillate::render;
use oscillate::syntax::diagnostic;

/// The section's overdamped example, solved when no equation is given.
pub const DEFAULT_EQUATION: &str = "5x'' + 20x' + 10x = 0";

/// Output formats of `solve`.
#[derive(clap::ValueEnum, Clone, Copy, Debug, PartialEq, Eq)]
pub enum SolveFormat {
    /// For a person in a terminal.
    Text,
    /// An `align*` fragment (`--standalone` for a whole document).
    Latex,
    /// Markdown with `$…$` math (renders on GitHub).
    Markdown,
    /// Machine-readable JSON.
    Json,
}

/// Arguments of `oscillate solve`.
#[derive(clap::Args, Debug)]
#[command(
    after_help = "With no equation, solves the section's overdamped example 5x'' + 20x' + 10x = 0 with x(0) = 2, x'(0) = 0.\n\nExamples:\n  oscillate solve \"5x'' + 20x' + 10x = 0\" --x0 2 --v0 0\n  oscillate solve \"m*x'' + c*x' + k*x = 0\" --param m=5 --param k=10\n  oscillate solve \"x'' = -(g/l)*sin(x)\" --param g=9.8 --param l=1 --x0 0.1 --v0 0 --format latex"
)]
pub struct SolveArgs {
    /// The equation, as you would type it: `5x'' + 20x' + 10x = 0`, `ẍ + bẋ + a²x = 0`,
    /// `d^2x/dt^2 + 4 dx/dt + 2x = 0`, `θ'' + (g/l) sin θ = 0`.
    #[arg(allow_hyphen_values = true)]
    equation: Option<String>,
    #[command(flatten)]
    system: SystemArgs,
    /// Output format.
    #[arg(long, value_enum, default_value_t = SolveFormat::Text)]
    format: SolveFormat,
    /// With `--format latex`, a whole compilable document.
    #[arg(long)]
    standalone: bool,
}

fn json_errors(format: SolveFormat) -> super::output::Format {
    if format == SolveFormat::Json {
        super::output::Format::Json
    } else {
        super::output::Format::Text
    }
}

/// Runs `oscillate solve`.
pub fn run(args: SolveArgs, out: &mut Output) -> ExitCode {
    let error_format = json_errors(args.format);
    if args.system.x0.is_some() != args.system.v0.is_some() {
        return out.failure(
            "give both initial values, --x0 and --v0 (or neither, for the general solution with constants C1, C2)",
            error_format,
        );
    }
    let (equation, x0, v0) = match &args.equation {
        Some(e) => (e.clone(), args.system.x0.clone(), args.system.v0.clone()),
        None => (
            DEFAULT_EQUATION.to_string(),
            Some(args.system.x0.clone().unwrap_or_else(|| "2".to_string())),
            Some(args.system.v0.clone().unwrap_or_else(|| "0".to_string())),
        ),
    };
    let params = match parse_params(&args.system.params) {
        Ok(p) => p,
        Err(message) => return out.failure(&message, error_format),
    };
    let solution = match solve_text(&equation, x0.as_deref(), v0.as_deref(), &params) {
        Ok(s) => s,
        Err(SolveError::Parse { what, text, error }) => {
            return out.parse_failure(&what, &text, &error, error_format)
        }
        Err(SolveError::Ode(e)) => return out.failure(&e.to_string(), error_format),
    };
    for w in &solution.warnings {
        out.note(&diagnostic::render_warning(&equation, w));
    }
    match args.format {
        SolveFormat::Text => out.print_text(&render::text::solution(&solution)),
        SolveFormat::Latex => out.print(&render::latex::solution(&solution, args.standalone)),
        SolveFormat::Markdown => out.print(&render::markdown::solution(&solution)),
        SolveFormat::Json => out.json(&render::json::solution(&solution)),
    }
    ExitCode::Success
}
