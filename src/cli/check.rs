//! `oscillate check`: one answer against the solution of an initial value
//! problem, with every check and feedback that names the mistake.

use super::args::{parse_params, SystemArgs};
use super::output::{ExitCode, Format, Output};
use oscillate::check::function::{FunctionSpec, PreparedFunction, DEFAULT_TOLERANCE};
use oscillate::check::{FeedbackPolicy, Outcome, PrepareError};
use oscillate::render;
use oscillate::syntax::diagnostic::{abbreviate, ECHO_LIMIT, FEEDBACK_LIMIT};
use oscillate::syntax::{read_equation, Context, Mode};
use std::collections::BTreeMap;

/// The range symbols without a value are drawn from (positive, as physical
/// constants are).
pub const DEFAULT_RANGE: (f64, f64) = (1.0, 10.0);

/// Arguments of `oscillate check`.
#[derive(clap::Args, Debug)]
#[command(
    after_help = "Exit status: 0 the answer is right, 1 it is wrong (an answer that does not parse is wrong), 2 the command's own input is bad.\n\nSymbols without a --param value (in the equation, x0 or v0) are drawn from [1, 10]; the answer may use them.\n\nWith neither --x0 nor --v0 the answer is checked as a general solution: it must solve the equation for all values of its constants (C1, C2, …) and reach every initial state.\n\nExamples:\n  oscillate check \"5x'' + 20x' + 10x = 0\" --x0 2 --v0 0 --answer \"(1-sqrt(2))e^(-(2+sqrt(2))t) + (1+sqrt(2))e^(-(2-sqrt(2))t)\"\n  oscillate check \"x'' + 4x = 0\" --x0 x0 --v0 0 --answer \"x0 cos(2t)\""
)]
pub struct CheckArgs {
    /// The equation whose solution is expected.
    #[arg(allow_hyphen_values = true)]
    equation: String,
    /// The answer x(t), as typed (`x(t) = …` allowed).
    #[arg(long, allow_hyphen_values = true, value_name = "EXPR")]
    answer: String,
    #[command(flatten)]
    system: SystemArgs,
    /// Tolerance relative to the size of the motion.
    #[arg(long, default_value_t = DEFAULT_TOLERANCE)]
    tolerance: f64,
    /// How much feedback to show: verdict (right or wrong), hint (the
    /// mistake named, without the reference's values) or full.
    #[arg(long, value_parser = parse_policy, default_value = "hint", value_name = "POLICY")]
    feedback: FeedbackPolicy,
    /// Output format.
    #[arg(long, value_enum, default_value_t = Format::Text)]
    format: Format,
}

/// Reads `--feedback`.
pub fn parse_policy(text: &str) -> Result<FeedbackPolicy, String> {
    FeedbackPolicy::parse(text)
        .ok_or_else(|| format!("`{text}` is not a feedback policy; use verdict, hint or full"))
}

/// Runs `oscillate check`.
pub fn run(args: CheckArgs, out: &mut Output) -> ExitCode {
    let (x0, v0) = match (args.system.x0.clone(), args.system.v0.clone()) {
        (Some(x0), Some(v0)) => (x0, v0),
        (None, None) => return general(&args, out),
        _ => {
            return out.failure(
                "give both initial values, --x0 and --v0 (or neither, to check a general solution with constants such as C1, C2)",
                args.format,
            )
        }
    };
    if !(args.tolerance > 0.0 && args.tolerance.is_finite()) {
        return out.failure("--tolerance must be a positive number", args.format);
    }
    let params = match parse_params(&args.system.params) {
        Ok(p) => p,
        Err(message) => return out.failure(&message, args.format),
    };
    // Symbols the user left without a value are drawn from a range.
    let mut symbols = match read_equation(&args.equation, &Context::open(Mode::Equation)) {
        Ok(r) => {
            let mut s = r.value.lhs.symbols();
            s.extend(r.value.rhs.symbols());
            s
        }
        Err(e) => return out.parse_failure("the equation", &args.equation, &e, args.format),
    };
    for text in [&x0, &v0] {
        if let Ok(r) = oscillate::syntax::read_expression(text, &Context::open(Mode::Expression)) {
            symbols.extend(r.value.symbols());
        }
    }
    let given: BTreeMap<String, String> = params.into_iter().collect();
    let variables: BTreeMap<String, (f64, f64)> = symbols
        .into_iter()
        .filter(|s| s != "t" && !given.contains_key(s))
        .map(|s| (s, DEFAULT_RANGE))
        .collect();
    let spec = FunctionSpec {
        equation: Some(args.equation.clone()),
        x0: Some(x0),
        v0: Some(v0),
        params: given,
        variables,
        tolerance: args.tolerance,
        ..FunctionSpec::default()
    };
    let prepared = match PreparedFunction::prepare(&spec, &["check", &args.equation]) {
        Ok(p) => p,
        Err(PrepareError::Parse { what, text, error }) => {
            return out.parse_failure(&what, &text, &error, args.format)
        }
        Err(e) => return out.failure(&e.to_string(), args.format),
    };
    let outcome = match prepared.read(&args.answer) {
        Ok(answer) => prepared.check(&answer, &["check", &args.answer]),
        Err(e) => Outcome::unparsed(&args.answer, &e),
    };
    print_outcome(&outcome, &args, out)
}

/// Without initial values: the answer is checked as a general solution.
fn general(args: &CheckArgs, out: &mut Output) -> ExitCode {
    if !(args.tolerance > 0.0 && args.tolerance.is_finite()) {
        return out.failure("--tolerance must be a positive number", args.format);
    }
    let params = match parse_params(&args.system.params) {
        Ok(p) => p,
        Err(message) => return out.failure(&message, args.format),
    };
    let outcome = match oscillate::check::general::check_general(
        &args.equation,
        &params,
        &args.answer,
        args.tolerance,
        &["check", &args.equation, &args.answer],
    ) {
        Ok(o) => o,
        Err(PrepareError::Parse { what, text, error }) => {
            return out.parse_failure(&what, &text, &error, args.format)
        }
        Err(e) => return out.failure(&e.to_string(), args.format),
    };
    print_outcome(&outcome, args, out)
}

/// Prints the outcome under the `--feedback` policy and returns the exit
/// code that goes with it. Echoes are capped as in grade reports: exact
/// arithmetic can make the reading, and feedback that quotes it, millions
/// of characters long.
fn print_outcome(outcome: &Outcome, args: &CheckArgs, out: &mut Output) -> ExitCode {
    let mut shown = outcome.clone();
    shown.interpreted = shown
        .interpreted
        .map(|i| abbreviate(&i, ECHO_LIMIT).into_owned());
    match args.format {
        Format::Json => {
            let mut value = render::json::outcome(&shown, args.feedback);
            cap_strings(&mut value);
            out.json(&value)
        }
        Format::Text => {
            let text = render::text::outcome(&shown, args.feedback);
            let lines: Vec<_> = text
                .split('\n')
                .map(|line| abbreviate(line, FEEDBACK_LIMIT))
                .collect();
            out.print_text(&lines.join("\n"));
        }
    }
    ExitCode::verdict(outcome.correct)
}

/// Cuts every string of a JSON value to [`FEEDBACK_LIMIT`] characters.
fn cap_strings(value: &mut serde_json::Value) {
    match value {
        serde_json::Value::String(s) => {
            if let std::borrow::Cow::Owned(cut) = abbreviate(s, FEEDBACK_LIMIT) {
                *s = cut;
            }
        }
        serde_json::Value::Array(items) => items.iter_mut().for_each(cap_strings),
        serde_json::Value::Object(map) => map.values_mut().for_each(cap_strings),
        _ => {}
    }
}
