//! `oscillate solve`: the section's derivation, done for the student's own
//! equation.

use super::args::{parse_params, SystemArgs};
use super::output::{ExitCode, Output};
use oscillate::grade::submission::ObjectLine;
use oscillate::ode::{solve_text_as, Model, Solution};
use oscillate::render;
use oscillate::render::error::InputError;
use oscillate::syntax::diagnostic;
use oscillate::syntax::initial_values;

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

/// What `solve --model` may say the equation models.
#[derive(clap::ValueEnum, Clone, Copy, Debug, PartialEq, Eq)]
pub enum ModelArg {
    /// Read from the equation: the pendulum when linearised from sin x,
    /// else a mass–spring system.
    Spring,
    /// The linearised pendulum x'' = -(g/l)*x (8.5.12): the steps speak of
    /// g/l and cite 8.5.12, 8.5.18 and 8.5.19. The equation must be
    /// undamped with a positive stiffness (`x'' + 9.8*x = 0`).
    Pendulum,
}

/// A model named in text, as `--model` names it: `/api/solve?model=`, the
/// web page's Model field and a `--batch` line's `"model"` read the flag's
/// own names (`spring`, `pendulum`), and anything else is an error that
/// lists them.
pub fn parse_model(name: &str) -> Result<Model, InputError> {
    use clap::ValueEnum;
    ModelArg::from_str(name.trim(), false)
        .map(Model::from)
        .map_err(|_| {
            InputError::invalid(format!(
                "unknown model `{}`: use {}",
                name.trim(),
                model_names()
            ))
        })
}

/// `--model`'s names as clap shows them, for messages: `spring or pendulum`.
fn model_names() -> String {
    use clap::ValueEnum;
    let names: Vec<String> = ModelArg::value_variants()
        .iter()
        .filter_map(|m| m.to_possible_value())
        .map(|v| v.get_name().to_string())
        .collect();
    names.join(" or ")
}

impl From<ModelArg> for Model {
    fn from(m: ModelArg) -> Model {
        match m {
            ModelArg::Spring => Model::FromEquation,
            ModelArg::Pendulum => Model::Pendulum,
        }
    }
}

/// Arguments of `oscillate solve`.
#[derive(clap::Args, Debug)]
#[command(
    after_help = "With no equation, solves the section's overdamped example 5x'' + 20x' + 10x = 0 with x(0) = 2, x'(0) = 0.\n\nExamples:\n  oscillate solve \"5x'' + 20x' + 10x = 0\" --x0 2 --v0 0\n  oscillate solve \"x'' + 4x = 0, x(0) = 1, x'(0) = 0\"\n  oscillate solve \"m*x'' + c*x' + k*x = 0\" --param m=5 --param k=10\n  oscillate solve \"x'' = -(g/l)*sin(x)\" --param g=9.8 --param l=1 --x0 0.1 --v0 0 --format latex"
)]
pub struct SolveArgs {
    /// The equation, as you would type it: `5x'' + 20x' + 10x = 0`, `ẍ + bẋ + a²x = 0`,
    /// `d^2x/dt^2 + 4 dx/dt + 2x = 0`, `θ'' + (g/l) sin θ = 0`. The initial values
    /// may follow it: `x'' + 4x = 0, x(0) = 1, x'(0) = 0`.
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
    /// What the equation models, for the steps' wording and citations
    /// (the solution is the same). `/api/solve?model=`, the web page's
    /// Model field and a `--batch` line's `"model"` take the same names.
    #[arg(long, value_enum, default_value_t = ModelArg::Spring)]
    model: ModelArg,
    /// Solve every line of a JSON Lines file (`-` for standard input):
    /// `{"equation", "x0", "v0", "params": {"m": "5", …}, "model": "pendulum"}` in, one line of
    /// `solve --format json` (or an error object) out per line, in order.
    #[arg(long, value_name = "FILE", conflicts_with_all = ["equation", "format", "standalone", "model"])]
    batch: Option<std::path::PathBuf>,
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
    model: Model,
) -> Result<Solution, InputError> {
    // With values typed after the equation (`x'' + x = 0, x(0) = 1`) the
    // two are counted together, by `solve_text`.
    let typed = equation.and_then(initial_values::split).is_some();
    if x0.is_some() != v0.is_some() && !typed {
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
    super::args::refuse_unknown_params(params, equation, x0, v0, &[])
        .map_err(InputError::Invalid)?;
    Ok(solve_text_as(equation, x0, v0, params, model)?)
}

/// Runs `oscillate solve`.
pub fn run(args: SolveArgs, out: &mut Output) -> ExitCode {
    if let Some(path) = &args.batch {
        if args.system.x0.is_some() || args.system.v0.is_some() || !args.system.params.is_empty() {
            return out.failure(
                "with --batch each line gives its own x0, v0 and params",
                super::output::Format::Text,
            );
        }
        return batch(path, out);
    }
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
        args.model.into(),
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

/// Lines solved in parallel at a time: large enough to keep every core busy,
/// small enough that memory stays bounded whatever the file's length.
const BATCH_CHUNK: usize = 256;

/// `solve --batch`: every line of the file is one request and gets one line
/// of output, `{"line": N, …the solve JSON…}` or `{"line": N, "error": …}`,
/// in input order (a blank or malformed line is an error line, never
/// dropped). Lines are solved in parallel, a chunk at a time.
fn batch(path: &std::path::Path, out: &mut Output) -> ExitCode {
    use rayon::prelude::*;
    // Standard input (`-`) too is read by `Lines`, so that a line that is
    // not UTF-8 is a line like any other, not the end of the input.
    let mut source = match super::files::Lines::open(path) {
        Ok(lines) => lines,
        Err(message) => {
            out.error(&message);
            return ExitCode::BadInput;
        }
    };
    let mut lines = source.by_ref().enumerate();
    loop {
        let chunk: Vec<(usize, String)> = lines.by_ref().take(BATCH_CHUNK).collect();
        if chunk.is_empty() {
            break;
        }
        let answers: Vec<String> = chunk
            .par_iter()
            .map(|(i, line)| {
                let mut value = match request(line).and_then(|r| {
                    solution(
                        r.equation.as_deref(),
                        r.x0.as_deref(),
                        r.v0.as_deref(),
                        &r.params,
                        r.model,
                    )
                }) {
                    Ok(s) => render::json::solution(&s),
                    Err(e) => e.json(),
                };
                if let Some(object) = value.as_object_mut() {
                    object.insert("line".to_string(), serde_json::json!(i + 1));
                }
                render::safe_json::compact(&value) + "\n"
            })
            .collect();
        for answer in answers {
            out.print(&answer);
        }
    }
    // A read error ends the lines: said, not taken for the end of the file.
    if let Some(e) = &source.error {
        out.error(&format!("{}: cannot read: {e}", path.display()));
        return ExitCode::BadInput;
    }
    ExitCode::Success
}

/// A request line: `{"equation"?, "x0"?, "v0"?, "params"?, "model"?}`,
/// where values are strings of the grammar or JSON numbers, `params` an
/// object of NAME: VALUE and `model` a name of `--model`. Unknown keys are
/// errors, so a typo is not ignored.
#[derive(Default)]
struct Request {
    equation: Option<String>,
    x0: Option<String>,
    v0: Option<String>,
    params: Vec<(String, String)>,
    model: Model,
}

fn request(line: &str) -> Result<Request, InputError> {
    use serde_json::Value;
    if line.trim().is_empty() {
        return Err(InputError::invalid(
            "the line is empty: give a JSON object such as {\"equation\": \"x'' + 4x = 0\", \"x0\": \"1\", \"v0\": \"0\"}",
        ));
    }
    // Read keeping every key given twice: serde_json's map would keep the
    // last value silently, and which one was meant cannot be known.
    let fields = match ObjectLine::parse(line) {
        Ok(object) => {
            if let Some(key) = object.repeated.first() {
                return Err(InputError::invalid(format!(
                    "the key `{key}` is given twice with different values; which one is meant cannot be known: give it once"
                )));
            }
            object.map
        }
        Err(_) => {
            return Err(match serde_json::from_str::<Value>(line) {
                Ok(_) => InputError::invalid(
                    "the line must be a JSON object with the keys equation, x0, v0, params, model",
                ),
                Err(e) => InputError::invalid(format!("the line is not valid JSON: {e}")),
            })
        }
    };
    let text = |key: &str, v: &Value| -> Result<String, InputError> {
        match v {
            Value::String(s) => Ok(s.clone()),
            Value::Number(n) => Ok(n.to_string()),
            _ => Err(InputError::invalid(format!(
                "`{key}` must be a string (an expression) or a number"
            ))),
        }
    };
    let mut request = Request::default();
    for (key, v) in &fields {
        match key.as_str() {
            "equation" => request.equation = Some(text(key, v)?),
            "x0" => request.x0 = Some(text(key, v)?),
            "v0" => request.v0 = Some(text(key, v)?),
            "model" => {
                let Value::String(name) = v else {
                    return Err(InputError::invalid(format!(
                        "`model` must be a string: {}",
                        model_names()
                    )));
                };
                request.model = parse_model(name)?;
            }
            "params" => {
                let Value::Object(params) = v else {
                    return Err(InputError::invalid(
                        "`params` must be an object of NAME: VALUE, as {\"m\": \"5\", \"k\": 10}",
                    ));
                };
                for (name, value) in params {
                    request
                        .params
                        .push((name.clone(), text(&format!("params.{name}"), value)?));
                }
            }
            other => {
                return Err(InputError::invalid(format!(
                    "unknown key `{other}`; a line may have equation, x0, v0, params and model"
                )))
            }
        }
    }
    Ok(request)
}
