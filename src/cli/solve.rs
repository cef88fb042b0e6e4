//! `oscillate solve`: the section's derivation, done for the student's own
//! equation.

use super::args::{parse_params, SystemArgs};
use super::output::{ExitCode, Output};
use oscillate::ode::{solve_text, Solution};
use oscillate::render;
use oscillate::render::error::InputError;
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

/// Reads and solves a request as typed: with no equation, the section's
/// overdamped example with x(0) = 2, x'(0) = 0 (unless given). What the CLI
/// and `/api/solve` both compute.
pub fn solution(
    equation: Option<&str>,
    x0: Option<&str>,
    v0: Option<&str>,
    params: &[(String, String)],
) -> Result<Solution, InputError> {
    if x0.is_some() != v0.is_some() {
        return Err(InputError::invalid(
            "give both initial values, --x0 and --v0 (or neither, for the general solution with constants C1, C2)",
        ));
    }
    let (equation, x0, v0) = match equation {
        Some(e) => (e, x0, v0),
        None => (
            DEFAULT_EQUATION,
            Some(x0.unwrap_or("2")),
            Some(v0.unwrap_or("0")),
        ),
    };
    Ok(solve_text(equation, x0, v0, params)?)
}

/// Runs `oscillate solve`.
pub fn run(args: SolveArgs, out: &mut Output) -> ExitCode {
    let error_format = json_errors(args.format);
    let params = match parse_params(&args.system.params) {
        Ok(p) => p,
        Err(message) => return out.failure(&message, error_format),
    };
    let solution = match solution(
        args.equation.as_deref(),
        args.system.x0.as_deref(),
        args.system.v0.as_deref(),
        &params,
    ) {
        Ok(s) => s,
        Err(e) => return out.input_failure(&e, error_format),
    };
    let equation = args.equation.as_deref().unwrap_or(DEFAULT_EQUATION);
    for w in &solution.warnings {
        out.note(&diagnostic::render_warning(equation, w));
    }
    match args.format {
        SolveFormat::Text => out.print_text(&render::text::solution(&solution)),
        SolveFormat::Latex => out.print(&render::latex::solution(&solution, args.standalone)),
        SolveFormat::Markdown => out.print(&render::markdown::solution(&solution)),
        SolveFormat::Json => out.json(&render::json::solution(&solution)),
    }
    ExitCode::Success
}
