//! `oscillate eval`: the student's way to see an answer as the checker sees it.

use super::output::{ExitCode, Format, Output};
use oscillate::render::error::InputError;
use oscillate::render::eval::{self as render, EvalReport};
use oscillate::syntax::diagnostic;

/// Arguments of `oscillate eval`.
#[derive(clap::Args, Debug)]
#[command(
    after_help = "Without values for its names, eval shows how the expression is read (value none, exit 0). An `x(t) =` or `x =` prefix is read as on any answer.\n\nExamples:\n  oscillate eval \"2t e^(-t)\" --at t=1\n  oscillate eval \"-t^2\"\n  oscillate eval \"x(t) = 2cos(t)\" --at t=pi\n  oscillate eval \"sqrt(200)\" --format json"
)]
pub struct EvalArgs {
    /// The expression, as you would type it (`3 t exp(-2 t)`, `√2/2`, `-t^2`,
    /// `x(t) = 2cos(t)`).
    #[arg(allow_hyphen_values = true)]
    expression: String,
    /// A value for a name: NAME=VALUE, the value itself an expression
    /// (`--at t=pi/2`). Repeatable, once per name (a name given twice is an
    /// error: eval evaluates at one point). Declaring `e` makes it a parameter
    /// instead of Euler's number.
    #[arg(long = "at", value_name = "NAME=VALUE", allow_hyphen_values = true)]
    at: Vec<String>,
    /// Output format.
    #[arg(long, value_enum, default_value_t = Format::Text)]
    format: Format,
}

/// Splits `--at NAME=VALUE` items. A name given twice is an error: eval
/// evaluates at one point, and which value was meant cannot be guessed.
pub fn parse_at(items: &[String]) -> Result<Vec<(String, String)>, InputError> {
    let mut out: Vec<(String, String)> = Vec::with_capacity(items.len());
    for item in items {
        let (name, value) = match item.split_once('=') {
            Some((name, value)) if !name.trim().is_empty() => (name.trim(), value),
            _ => {
                return Err(InputError::invalid(format!(
                    "`--at {item}` needs the form NAME=VALUE"
                )))
            }
        };
        if let Some((_, first)) = out.iter().find(|(n, _)| n == name) {
            return Err(InputError::invalid(format!(
                "--at {name} is given twice (`{name}={first}` and `{name}={value}`); eval evaluates at one point: give each name one value, and run eval once per point"
            )));
        }
        out.push((name.to_string(), value.to_string()));
    }
    Ok(out)
}

/// Runs `oscillate eval`.
pub fn run(args: EvalArgs, out: &mut Output) -> ExitCode {
    let report = match parse_at(&args.at).and_then(|at| EvalReport::new(&args.expression, &at)) {
        Ok(r) => r,
        Err(e) => return out.input_failure(&e, args.format),
    };
    for w in &report.warnings {
        out.note(&diagnostic::render_warning(&args.expression, w));
    }
    match args.format {
        Format::Text => out.print_text(&render::text(&report)),
        Format::Json => out.json(&render::json(&report)),
    }
    ExitCode::Success
}
