//! `oscillate check`: one answer against the solution of an initial value
//! problem, with every check and feedback that names the mistake.

use super::args::{parse_params, SystemArgs};
use super::output::{ExitCode, Format, Output};
use oscillate::check::function::{FunctionSpec, PreparedFunction, DEFAULT_TOLERANCE};
use oscillate::check::{Feedback, FeedbackPolicy, Outcome};
use oscillate::ode::initial_value_problem;
use oscillate::render;
use oscillate::render::error::InputError;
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
    #[arg(long, default_value_t = DEFAULT_TOLERANCE, allow_negative_numbers = true)]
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

/// One `check` request, as typed: what both the CLI and the web server's
/// `/api/check` read before calling the checker.
pub struct CheckRequest<'a> {
    /// The equation whose solution is expected.
    pub equation: &'a str,
    /// The answer x(t).
    pub answer: &'a str,
    /// x(0); with `v0` absent too, the answer is checked as a general solution.
    pub x0: Option<&'a str>,
    /// x'(0).
    pub v0: Option<&'a str>,
    /// `(name, value)` parameter values.
    pub params: &'a [(String, String)],
    /// Tolerance relative to the size of the motion.
    pub tolerance: f64,
}

/// Checks one answer: against the initial value problem when both initial
/// values are given, as a general solution when neither is. Symbols the
/// request leaves without a value are drawn from [`DEFAULT_RANGE`].
pub fn outcome(r: &CheckRequest<'_>) -> Result<Outcome, InputError> {
    if !(r.tolerance > 0.0 && r.tolerance.is_finite()) {
        return Err(InputError::invalid("--tolerance must be a positive number"));
    }
    super::args::refuse_unknown_params(r.params, r.equation, r.x0, r.v0, &[r.answer])
        .map_err(InputError::Invalid)?;
    // Initial values may follow the equation, as for `solve`.
    let (equation, [x0, v0]) = initial_value_problem(r.equation, r.x0, r.v0)?;
    let (x0, v0) = match (x0, v0) {
        (Some(x0), Some(v0)) => (x0.text.to_string(), v0.text.to_string()),
        (None, None) => {
            return Ok(oscillate::check::general::check_general(
                equation,
                r.params,
                r.answer,
                r.tolerance,
                &["check", equation, r.answer],
            )?)
        }
        _ => {
            return Err(InputError::invalid(
                "give both initial values, --x0 and --v0 (or neither, to check a general solution with constants such as C1, C2)",
            ))
        }
    };
    // Symbols the user left without a value are drawn from a range.
    let reading = match read_equation(equation, &Context::open(Mode::Equation)) {
        Ok(reading) => reading,
        Err(error) => {
            return Err(InputError::Parse {
                what: "the equation".to_string(),
                text: equation.to_string(),
                error,
            })
        }
    };
    let mut symbols = reading.value.lhs.symbols();
    symbols.extend(reading.value.rhs.symbols());
    // (An initial value that does not read is reported when the spec is built.)
    for text in [&x0, &v0] {
        symbols.extend(oscillate::syntax::symbols_read(None, [text.as_str()]).unwrap_or_default());
    }
    let given: BTreeMap<String, String> = r.params.iter().cloned().collect();
    let variables: BTreeMap<String, (f64, f64)> = symbols
        .into_iter()
        .filter(|s| s != "t" && !given.contains_key(s))
        .map(|s| (s, DEFAULT_RANGE))
        .collect();
    let spec = FunctionSpec {
        equation: Some(equation.to_string()),
        x0: Some(x0.clone()),
        v0: Some(v0),
        params: given,
        variables,
        tolerance: r.tolerance,
        ..FunctionSpec::default()
    };
    let prepared = PreparedFunction::prepare(&spec, &["check", equation])?;
    let mut outcome = match prepared.read(r.answer) {
        Ok(answer) => prepared.check(&answer, &["check", r.answer]),
        Err(e) => e.outcome(r.answer),
    };
    // The reference of a nonlinear equation is its linearisation's: a
    // verdict of "correct" is about that model, and the student is told.
    // (The equation's form, not a second solve, says whether it was
    // linearised.)
    if oscillate::ode::linear_form(&reading.value).is_ok_and(|form| !form.linearised.is_empty()) {
        let start = super::numbers::real("--x0", &x0).ok();
        outcome.feedback.push(Feedback::Linearised {
            large_start: start.filter(|v| v.abs() >= 0.5),
        });
    }
    Ok(outcome)
}

/// Runs `oscillate check`.
pub fn run(args: CheckArgs, out: &mut Output) -> ExitCode {
    let params = match parse_params(&args.system.params) {
        Ok(p) => p,
        Err(message) => return out.failure(&message, args.format),
    };
    let request = CheckRequest {
        equation: &args.equation,
        answer: &args.answer,
        x0: args.system.x0.as_deref(),
        v0: args.system.v0.as_deref(),
        params: &params,
        tolerance: args.tolerance,
    };
    let outcome = match outcome(&request) {
        Ok(o) => o,
        Err(e) => return out.input_failure(&e, args.format),
    };
    match args.format {
        Format::Json => out.json(&outcome_json(&outcome, args.feedback)),
        Format::Text => {
            let text = render::text::outcome(&capped(&outcome), args.feedback);
            let lines: Vec<_> = text
                .split('\n')
                .map(|line| abbreviate(line, FEEDBACK_LIMIT))
                .collect();
            out.print_text(&lines.join("\n"));
        }
    }
    ExitCode::verdict(outcome.correct)
}

/// The outcome with its echo capped as in grade reports: exact arithmetic
/// can make the reading, and feedback that quotes it, millions of
/// characters long.
fn capped(outcome: &Outcome) -> Outcome {
    let mut shown = outcome.clone();
    shown.interpreted = shown
        .interpreted
        .map(|i| abbreviate(&i, ECHO_LIMIT).into_owned());
    shown
}

/// The JSON of an outcome under `policy`, every string capped: what
/// `check --format json` prints and `/api/check` sends.
pub fn outcome_json(outcome: &Outcome, policy: FeedbackPolicy) -> serde_json::Value {
    let mut value = render::json::outcome(&capped(outcome), policy);
    cap_strings(&mut value);
    value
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
