//! `oscillate simulate`: numerical integration of any second-order equation.

use super::args::parse_params;
use super::numbers::real;
use super::output::{ExitCode, Output};
use oscillate::numeric::integrate::{integrate, IntegrateError, Tolerances};
use oscillate::numeric::simulate::Acceleration;
use oscillate::ode::{both_initial_values, solve_text, SolveError};
use oscillate::symbolic::compile::Program;
use oscillate::symbolic::Expr;
use oscillate::syntax::{read_equation, read_expression, Context, Mode};
use std::collections::BTreeMap;

/// Output formats of `simulate`.
#[derive(clap::ValueEnum, Clone, Copy, Debug, PartialEq, Eq)]
pub enum TableFormat {
    /// `t,x,v` rows (plus `linear` with `--compare linear`).
    Csv,
    /// `{"equation", "acceleration", "tolerances", "rows": [{"t","x","v"}]}`.
    Json,
}

/// What to compare the numerical solution with.
#[derive(clap::ValueEnum, Clone, Copy, Debug, PartialEq, Eq)]
pub enum Compare {
    /// The closed form of the linearised equation (sin x ≈ x).
    Linear,
}

/// Arguments of `oscillate simulate`.
#[derive(clap::Args, Debug)]
#[command(
    after_help = "Integrates with DOP853 (ode_solvers) at rtol = 1e-12, atol = 1e-14. Loose tolerances are not offered: SciPy's default rtol = 1e-3 sends a pendulum released at 179° over the top.\n\nExamples:\n  oscillate simulate \"x'' = -(9.8/0.5)*sin(x)\" --x0 pi/4 --v0 0 --until 10 --step 0.1\n  oscillate simulate \"x'' = -(g/l)*sin(x)\" --param g=9.8 --param l=1 --x0 0.1 --v0 0 --until 5 --compare linear"
)]
pub struct SimulateArgs {
    /// The equation: any second-order equation in x'' (linear or not).
    #[arg(allow_hyphen_values = true)]
    equation: String,
    /// x(0) (or typed after the equation: `x'' = -sin(x), x(0) = 1, x'(0) = 0`).
    #[arg(long, allow_hyphen_values = true, value_name = "EXPR")]
    x0: Option<String>,
    /// x'(0).
    #[arg(long, allow_hyphen_values = true, value_name = "EXPR")]
    v0: Option<String>,
    /// A value for a symbol: NAME=EXPR (repeatable).
    #[arg(long = "param", value_name = "NAME=EXPR", allow_hyphen_values = true)]
    params: Vec<String>,
    /// The end time T (the last row is at exactly T).
    #[arg(long, allow_hyphen_values = true, value_name = "EXPR")]
    until: String,
    /// The output step H (default T/100).
    #[arg(long, allow_hyphen_values = true, value_name = "EXPR")]
    step: Option<String>,
    /// Add a column with another solution.
    #[arg(long, value_enum)]
    compare: Option<Compare>,
    /// Output format.
    #[arg(long, value_enum, default_value_t = TableFormat::Csv)]
    format: TableFormat,
}

fn json_format(f: TableFormat) -> super::output::Format {
    if f == TableFormat::Json {
        super::output::Format::Json
    } else {
        super::output::Format::Text
    }
}

/// Runs `oscillate simulate`.
pub fn run(args: SimulateArgs, out: &mut Output) -> ExitCode {
    let errors = json_format(args.format);
    macro_rules! fail {
        ($m:expr) => {
            return out.failure($m, errors)
        };
    }
    let params = match parse_params(&args.params).and_then(|p| {
        super::args::refuse_unknown_params(
            &p,
            &args.equation,
            args.x0.as_deref(),
            args.v0.as_deref(),
            &[&args.until, args.step.as_deref().unwrap_or("0")],
        )
        .map(|()| p)
    }) {
        Ok(p) => p,
        Err(m) => fail!(&m),
    };
    let mut values: BTreeMap<String, Expr> = BTreeMap::new();
    for (name, text) in &params {
        match read_expression(text, &Context::open(Mode::Expression)) {
            Ok(r) => {
                values.insert(name.clone(), r.value);
            }
            Err(e) => return out.parse_failure(&format!("--param {name}"), text, &e, errors),
        }
    }
    // The initial values come from --x0 and --v0 or after the equation, as
    // for `solve`.
    let (equation_text, x0_given, v0_given) =
        match both_initial_values(&args.equation, args.x0.as_deref(), args.v0.as_deref()) {
            Ok(problem) => problem,
            Err(SolveError::Parse { what, text, error }) => {
                return out.parse_failure(&what, &text, &error, errors)
            }
            Err(e) => fail!(&e.to_string()),
        };
    let equation = match read_equation(equation_text, &Context::open(Mode::Equation)) {
        Ok(r) => r.value,
        Err(e) => return out.parse_failure("the equation", equation_text, &e, errors),
    };
    let acceleration = match Acceleration::from_equation(&equation, &values) {
        Ok(a) => a,
        Err(e) => fail!(&e.to_string()),
    };
    let number = |what: &str, text: &str| -> Result<f64, String> {
        let e = read_expression(text, &Context::open(Mode::Expression))
            .map_err(|e| format!("{what}: {e}"))?
            .value;
        let e = e.substitute(&values);
        real(what, &oscillate::symbolic::print::ascii(&e))
    };
    let (x0, v0, until) = match (
        number(&x0_given.what, x0_given.text),
        number(&v0_given.what, v0_given.text),
        number("--until", &args.until),
    ) {
        (Ok(a), Ok(b), Ok(c)) => (a, b, c),
        (Err(m), _, _) | (_, Err(m), _) | (_, _, Err(m)) => fail!(&m),
    };
    let step = match args
        .step
        .as_deref()
        .map(|s| number("--step", s))
        .transpose()
    {
        Ok(s) => s.unwrap_or(until / 100.0),
        Err(m) => fail!(&m),
    };
    let rows = match integrate(
        acceleration.function(),
        x0,
        v0,
        until,
        step,
        Tolerances::TIGHT,
    ) {
        Ok(r) => r,
        Err(e @ IntegrateError::StepLimit { .. }) => fail!(&format!(
            "{e}; ask for a shorter --until, or output rows closer together with a smaller --step"
        )),
        Err(e @ IntegrateError::TotalStepLimit { .. }) => {
            fail!(&format!("{e}; ask for a shorter --until"))
        }
        Err(e) => fail!(&e.to_string()),
    };
    let linear = match args.compare {
        Some(Compare::Linear) => {
            match solve_text(
                equation_text,
                Some(x0_given.text),
                Some(v0_given.text),
                &params,
            )
                .ok()
                .and_then(|s| s.particular)
                .and_then(|p| Program::compile(&p, &["t"]).ok())
            {
                Some(p) => Some(p),
                None => fail!("the linearised equation has no closed form here (it must be linear after sin x ≈ x, with numeric coefficients)"),
            }
        }
        None => None,
    };
    let x = &acceleration.dependent;
    match args.format {
        TableFormat::Csv => {
            let mut text = String::from("t,x,v");
            if linear.is_some() {
                text.push_str(",linear");
            }
            text.push('\n');
            for r in &rows {
                text.push_str(&format!("{},{},{}", r.t, r.x, r.v));
                if let Some(p) = &linear {
                    text.push_str(&format!(",{}", p.eval(&[r.t])));
                }
                text.push('\n');
            }
            out.print(&text);
        }
        TableFormat::Json => {
            let rows_json: Vec<serde_json::Value> = rows
                .iter()
                .map(|r| {
                    let mut v = serde_json::json!({"t": r.t, "x": r.x, "v": r.v});
                    if let Some(p) = &linear {
                        v["linear"] = serde_json::json!(p.eval(&[r.t]));
                    }
                    v
                })
                .collect();
            out.json(&serde_json::json!({
                "equation": equation_text,
                "dependent": x,
                "acceleration": format!("{x}'' = {}", acceleration.text),
                "method": "DOP853",
                "tolerances": Tolerances::TIGHT,
                "rows": rows_json,
            }));
        }
    }
    ExitCode::Success
}
