//! `oscillate eval`: the student's way to see an answer as the checker sees it.

use super::output::{ExitCode, Format, Output};
use oscillate::symbolic::eval::{evaluate, Bindings, Value};
use oscillate::symbolic::print::{ascii, float, latex, unicode};
use oscillate::syntax::{diagnostic, read_expression, Context, Mode, ParseError, ParseErrorKind};

/// Arguments of `oscillate eval`.
#[derive(clap::Args, Debug)]
#[command(
    after_help = "Examples:\n  oscillate eval \"2t e^(-t)\" --at t=1\n  oscillate eval \"-t^2\" --at t=3\n  oscillate eval \"sqrt(200)\" --format json"
)]
pub struct EvalArgs {
    /// The expression, as you would type it (`3 t exp(-2 t)`, `√2/2`, `-t^2`).
    #[arg(allow_hyphen_values = true)]
    expression: String,
    /// A value for a name: NAME=VALUE, the value itself an expression
    /// (`--at t=pi/2`). Repeatable. Declaring `e` makes it a parameter
    /// instead of Euler's number.
    #[arg(long = "at", value_name = "NAME=VALUE", allow_hyphen_values = true)]
    at: Vec<String>,
    /// Output format.
    #[arg(long, value_enum, default_value_t = Format::Text)]
    format: Format,
}

/// Runs `oscillate eval`.
pub fn run(args: EvalArgs, out: &mut Output) -> ExitCode {
    let mut bindings = Bindings::new();
    for item in &args.at {
        let Some((name, value_text)) = item.split_once('=') else {
            return out.failure(
                &format!("`--at {item}` needs the form NAME=VALUE"),
                args.format,
            );
        };
        let name = name.trim();
        let value_ctx = Context::new(Mode::Expression, &[]);
        let value = match read_expression(value_text, &value_ctx) {
            Ok(r) => r.value,
            Err(e) => {
                return out.parse_failure(
                    &format!("the value of `{name}`"),
                    value_text,
                    &e,
                    args.format,
                )
            }
        };
        match evaluate(&value, &Bindings::new()) {
            Ok(Value::Real { value }) => {
                bindings.insert(name.to_string(), value);
            }
            _ => {
                return out.failure(
                    &format!("the value of `{name}` must be a finite real number"),
                    args.format,
                )
            }
        }
    }
    let known: Vec<&str> = bindings.keys().map(String::as_str).collect();
    let mut ctx = Context::new(Mode::Expression, &known);
    // Names without a value are reported as unbound after reading, so that
    // the message lists them all rather than the first only.
    ctx.open_names = true;
    let reading = match read_expression(&args.expression, &ctx) {
        Ok(r) => r,
        Err(e) => return out.parse_failure("the expression", &args.expression, &e, args.format),
    };
    for w in &reading.warnings {
        out.note(&diagnostic::render_warning(&args.expression, w));
    }
    let e = &reading.value;
    let unbound: Vec<String> = e
        .symbols()
        .into_iter()
        .filter(|s| !bindings.contains_key(s))
        .collect();
    if !unbound.is_empty() {
        let list = unbound
            .iter()
            .map(|s| format!("`{s}`"))
            .collect::<Vec<_>>()
            .join(", ");
        let example = unbound
            .iter()
            .map(|s| format!("--at {s}=1"))
            .collect::<Vec<_>>()
            .join(" ");
        let message = format!(
            "{list} left without a value (read as {}); give values with {example}",
            ascii(e)
        );
        return unbound_failure(&args.expression, &known, &message, args.format, out);
    }
    let value = match evaluate(e, &bindings) {
        Ok(v) => v,
        Err(err) => return out.failure(&err.to_string(), args.format),
    };
    match args.format {
        Format::Text => {
            out.print(&format!("read as: {}\n", unicode(e)));
            out.print(&format!("ascii:   {}\n", ascii(e)));
            out.print(&format!("latex:   {}\n", latex(e)));
            let shown = match value {
                Value::Real { value } => float(value),
                Value::Complex { re, im } => {
                    let sign = if im < 0.0 { "-" } else { "+" };
                    format!("{} {sign} {}i", float(re), float(im.abs()))
                }
                Value::Infinite { negative } => if negative {
                    "-∞ (infinite)"
                } else {
                    "∞ (infinite)"
                }
                .to_string(),
                Value::Undefined => "undefined".to_string(),
            };
            out.print(&format!("value:   {shown}\n"));
        }
        Format::Json => {
            let json_value = match value {
                Value::Real { value } => serde_json::json!(value),
                Value::Complex { re, im } => serde_json::json!({"re": re, "im": im}),
                Value::Infinite { .. } | Value::Undefined => serde_json::Value::Null,
            };
            let status = match value {
                Value::Real { .. } => "real",
                Value::Complex { .. } => "complex",
                Value::Infinite { negative: false } => "infinite",
                Value::Infinite { negative: true } => "negative_infinite",
                Value::Undefined => "undefined",
            };
            let warnings: Vec<String> = reading
                .warnings
                .iter()
                .map(|w| w.kind.to_string())
                .collect();
            out.json(&serde_json::json!({
                "interpreted": ascii(e),
                "latex": latex(e),
                "value": json_value,
                "status": status,
                "warnings": warnings,
            }));
        }
    }
    ExitCode::Success
}

/// Reports names left without a value like a parse error: the caret under
/// the first such name on stderr, and `{"error": {message, start, end}}`
/// with JSON output, as the issue asks of both kinds of bad input. The span
/// comes from reading again with only the bound names known, which makes
/// the first unbound name an `UnknownName` error at its position (the whole
/// input if that reading finds nothing more precise).
fn unbound_failure(
    source: &str,
    known: &[&str],
    message: &str,
    format: Format,
    out: &mut Output,
) -> ExitCode {
    let closed = Context::new(Mode::Expression, known);
    let span = match read_expression(source, &closed) {
        Err(e) => e.span,
        Ok(_) => oscillate::syntax::Span::new(0, source.len()),
    };
    let located = ParseError::new(
        ParseErrorKind::UnexpectedChar {
            found: String::new(),
            hint: String::new(),
        },
        span,
    );
    // The rendering's first line is the placeholder error's message; the
    // rest is the line and the caret, which are what is wanted here.
    let rendered = diagnostic::render(source, &located);
    let caret = rendered.split_once('\n').map_or("", |(_, rest)| rest);
    out.note(&format!("the expression:\nerror: {message}\n{caret}"));
    if format == Format::Json {
        out.json(&serde_json::json!({
            "error": {
                "message": message,
                "start": span.start,
                "end": span.end,
                "input": "the expression",
            }
        }));
    }
    ExitCode::BadInput
}
