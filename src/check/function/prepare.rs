//! Preparing a function part: the reference solved (or read), its drawn
//! parameter values, the size of its motion and its wrong variants.

use super::sizes::{compiled_motion_sizes, motion_sizes};
use super::{
    Draw, FunctionSpec, Mistakes, PreparedFunction, ReferenceText, DEFAULT_TOLERANCE, DRAWS, POINTS,
};
use crate::check::diagnose::mistakes;
use crate::check::letters::SolvedInLetters;
use crate::check::points::sample_times;
use crate::check::PrepareError;
use crate::numeric::random::{seed_of, Rng};
use crate::ode::scales::motion_span;
use crate::ode::{solve_text, SolveError};
use crate::symbolic::compile::Program;
use crate::symbolic::diff::{derivative_for_evaluation, differentiate};
use crate::symbolic::eval::eval_real;
use crate::symbolic::print::ascii;
use crate::symbolic::Expr;
use crate::syntax::{read_answer, Context, Mode, ParseError};
use std::collections::BTreeMap;

fn parse_error(what: &str, text: &str, error: ParseError) -> PrepareError {
    PrepareError::Parse {
        what: what.to_string(),
        text: text.to_string(),
        error,
    }
}

/// Draws a value in [lo, hi] with three significant digits, so it is an
/// exact, short rational and the reference stays exact.
pub(crate) fn draw_value(rng: &mut Rng, lo: f64, hi: f64) -> (String, f64) {
    let v = rng.range(lo, hi);
    if v == 0.0 || !v.is_finite() {
        return ("0".to_string(), 0.0);
    }
    let magnitude = 10f64.powi(2 - v.abs().log10().floor() as i32);
    let scaled = (v * magnitude).round();
    let text = if magnitude >= 1.0 {
        format!("{}/{}", scaled as i64, magnitude as i64)
    } else {
        format!("{}", (scaled / magnitude) as i64)
    };
    let value = scaled / magnitude;
    (text, value)
}

impl PreparedFunction {
    /// Prepares a part. `seed` names it (exercise and part) and decides the
    /// drawn parameter values, which are shared by every student so that
    /// identical answers are identical checks.
    pub fn prepare(spec: &FunctionSpec, seed: &[&str]) -> Result<PreparedFunction, PrepareError> {
        let symbols: Vec<String> = spec.variables.keys().cloned().collect();
        let mut rng = Rng::new(seed_of(seed));
        let draws_wanted = if symbols.is_empty() { 1 } else { DRAWS };
        let mut draws = Vec::with_capacity(draws_wanted);
        let mut dependent = "x".to_string();
        let mut linearised = false;
        let mut reference_text = String::new();
        for _ in 0..draws_wanted {
            let mut params: Vec<(String, String)> = spec
                .params
                .iter()
                .map(|(k, v)| (k.clone(), v.clone()))
                .collect();
            let mut values = Vec::with_capacity(symbols.len());
            for name in &symbols {
                let (lo, hi) = spec.variables[name];
                let (text, value) = draw_value(&mut rng, lo, hi);
                params.push((name.clone(), text));
                values.push(value);
            }
            let draw = match (&spec.equation, &spec.answer) {
                (Some(equation), None) => {
                    let x0 = spec.x0.as_deref().ok_or_else(|| {
                        PrepareError::Invalid(
                            "a function part with an equation needs x0".to_string(),
                        )
                    })?;
                    let v0 = spec.v0.as_deref().ok_or_else(|| {
                        PrepareError::Invalid(
                            "a function part with an equation needs v0".to_string(),
                        )
                    })?;
                    let (draw, dep, text, nonlinear) =
                        Self::from_equation(equation, x0, v0, &params, values, spec.until)?;
                    dependent = dep;
                    linearised = nonlinear;
                    if reference_text.is_empty() {
                        reference_text = text;
                    }
                    draw
                }
                (_, Some(answer)) => {
                    let (draw, text) = Self::from_expression(answer, &params, values, spec.until)?;
                    if reference_text.is_empty() {
                        reference_text = text;
                    }
                    draw
                }
                (None, None) => {
                    return Err(PrepareError::Invalid(
                        "a function part needs an equation (with x0 and v0) or an answer"
                            .to_string(),
                    ))
                }
            };
            let mut draw = draw;
            // Seeded by the part alone, separately from the drawn values.
            let mut ode_rng = Rng::new(seed_of(seed) ^ 0x6f64_6521);
            draw.ode_times = sample_times(&draw.scales, draw.end, POINTS, &mut ode_rng);
            draws.push(draw);
        }
        Ok(PreparedFunction {
            symbols,
            fixed: fixed_values(spec)?,
            draws,
            dependent,
            linearised,
            tolerance: tolerance_of(spec),
            partial_credit: spec.partial_credit,
            reference_text: ReferenceText::Ready(reference_text),
            shapes: Default::default(),
        })
    }

    /// Prepares a part with an equation for one student's draw of a class
    /// with variants: `letters` is the part's equation solved in the drawn
    /// letters, whose solution of the draw's regime is bound to its numbers,
    /// so that the reference, its size, points and x(0), x'(0) are those of
    /// the student's numbers. `None` when the letters do not cover the draw,
    /// which is then solved with its numbers ([`Self::prepare`] with the
    /// drawn values among the params; `grade::prepare::prepare_part_drawn`
    /// does both). `spec`'s params are not read: the letters have the part's
    /// own, and the draw's are `values`.
    pub fn bound(
        spec: &FunctionSpec,
        seed: &[&str],
        letters: &SolvedInLetters,
        values: &BTreeMap<String, Expr>,
    ) -> Option<PreparedFunction> {
        let (Some(_), Some(_), Some(_), None, true) = (
            &spec.equation,
            &spec.x0,
            &spec.v0,
            &spec.answer,
            spec.variables.is_empty(),
        ) else {
            return None;
        };
        let drawn = letters.draw(values)?;
        let scales = crate::ode::scales::time_scales(&drawn.roots);
        let end = spec
            .until
            .unwrap_or_else(|| crate::ode::scales::horizon(&scales, &drawn.roots));
        let (size, velocity_size) = compiled_motion_sizes(
            &drawn.motion,
            &drawn.roots,
            &scales,
            end,
            [drawn.x0, drawn.v0],
        );
        let (regime, ode, x0v, v0v) = (drawn.regime, drawn.ode, drawn.x0, drawn.v0);
        let mistakes = Mistakes::later(move || mistakes(regime, ode, x0v, v0v));
        let mut ode_rng = Rng::new(seed_of(seed) ^ 0x6f64_6521);
        let mut draw = Draw {
            values: Vec::new(),
            reference: drawn.reference,
            size,
            velocity_size,
            ode: Some(drawn.ode),
            ode_times: Vec::new(),
            x0: drawn.x0,
            v0: drawn.v0,
            scales,
            end,
            mistakes,
        };
        draw.ode_times = sample_times(&draw.scales, draw.end, POINTS, &mut ode_rng);
        Some(PreparedFunction {
            symbols: Vec::new(),
            fixed: letters.fixed(values),
            draws: vec![draw],
            dependent: letters.dependent.clone(),
            linearised: letters.linearised,
            tolerance: tolerance_of(spec),
            partial_credit: spec.partial_credit,
            reference_text: ReferenceText::Drawn {
                particular: drawn.particular,
                values: values.clone(),
            },
            shapes: Default::default(),
        })
    }

    fn from_equation(
        equation: &str,
        x0: &str,
        v0: &str,
        params: &[(String, String)],
        values: Vec<f64>,
        until: Option<f64>,
    ) -> Result<(Draw, String, String, bool), PrepareError> {
        let solution = solve_text(equation, Some(x0), Some(v0), params).map_err(|e| match e {
            SolveError::Parse { what, text, error } => parse_error(&what, &text, error),
            SolveError::Ode(e) => PrepareError::Solve(e.to_string()),
        })?;
        let particular = solution.particular.clone().ok_or_else(|| {
            PrepareError::Invalid(format!(
                "the regime of `{equation}` depends on symbols; give them values (params) or ranges (variables)"
            ))
        })?;
        let leftover = particular.symbols();
        if let Some(name) = leftover.iter().find(|s| s.as_str() != "t") {
            // Said of the initial value that brought the name in, when one did, so
            // that the error points at its key.
            let uses = |value: &Option<Expr>| {
                value
                    .as_ref()
                    .is_some_and(|v| v.symbols().iter().any(|s| s == name))
            };
            let message = if uses(&solution.x0) {
                format!("x0 = `{x0}` uses `{name}`, which has no value; give it one (params) or draw it")
            } else if uses(&solution.v0) {
                format!("v0 = `{v0}` uses `{name}`, which has no value; give it one (params) or draw it")
            } else {
                format!("the reference still contains `{name}`; give it a value or a range")
            };
            return Err(PrepareError::Invalid(message));
        }
        let constant = |e: &Expr, what: &str| -> Result<f64, PrepareError> {
            eval_real(e, &Default::default())
                .ok()
                .filter(|v| v.is_finite())
                .ok_or_else(|| PrepareError::Invalid(format!("{what} is not a finite number")))
        };
        let m = constant(&solution.form.m, "m")?;
        let c = constant(&solution.form.c, "c")?;
        let k = constant(&solution.form.k, "k")?;
        let x0v = eval_reference(&particular, 0.0)?;
        let velocity = derivative_for_evaluation(&particular, "t", "t");
        // x'(0) is the given v0 (exactly, where the rounding of the velocity's
        // unsimplified form at 0 would say -8.9e-16 for 0 in feedback).
        let v0v = match solution.v0.as_ref().map(|v0| constant(v0, "v0")) {
            Some(value) => value?,
            None => eval_reference(&velocity, 0.0)?,
        };
        let (roots, scales, horizon_end) = motion_span(&solution);
        let end = until.unwrap_or(horizon_end);
        let reference = compile_t(&particular)?;
        let (size, velocity_size) =
            motion_sizes(&particular, &velocity, &roots, &scales, end, [x0v, v0v])?;
        if solution.regime.is_none() {
            return Err(PrepareError::Invalid(
                "the regime is not decided".to_string(),
            ));
        }
        let draw = Draw {
            values,
            reference,
            size,
            velocity_size,
            ode: Some([m, c, k]),
            ode_times: Vec::new(),
            x0: x0v,
            v0: v0v,
            scales,
            end,
            mistakes: Mistakes::now(match solution.regime {
                Some(regime) => mistakes(regime, [m, c, k], x0v, v0v),
                None => Vec::new(),
            }),
        };
        Ok((
            draw,
            solution.form.dependent.clone(),
            ascii(&particular),
            !solution.form.linearised.is_empty(),
        ))
    }

    fn from_expression(
        answer: &str,
        params: &[(String, String)],
        values: Vec<f64>,
        until: Option<f64>,
    ) -> Result<(Draw, String), PrepareError> {
        let ctx = Context::open(Mode::Answer);
        let mut reference = read_answer(answer, &ctx)
            .map_err(|e| parse_error("the reference answer", answer, e))?
            .value;
        let mut substitutions = BTreeMap::new();
        for (name, text) in params {
            let value = crate::syntax::read_expression(text, &Context::open(Mode::Expression))
                .map_err(|e| parse_error(&format!("the value of `{name}`"), text, e))?
                .value;
            substitutions.insert(name.clone(), value);
        }
        reference = reference.substitute(&substitutions);
        if let Some(name) = reference.symbols().iter().find(|s| s.as_str() != "t") {
            return Err(PrepareError::Invalid(format!(
                "the reference answer contains `{name}`; give it a value or a range"
            )));
        }
        let velocity = differentiate(&reference, "t", "t");
        let x0 = eval_reference(&reference, 0.0)?;
        let v0 = eval_reference(&velocity, 0.0)?;
        let end = until.unwrap_or(10.0);
        let scales = vec![end / 100.0, end / 10.0, end];
        let compiled = compile_t(&reference)?;
        // No roots: the sizes come from a grid.
        let (size, velocity_size) =
            motion_sizes(&reference, &velocity, &[], &scales, end, [x0, v0])?;
        let draw = Draw {
            values,
            reference: compiled,
            size,
            velocity_size,
            ode: None,
            ode_times: Vec::new(),
            x0,
            v0,
            scales,
            end,
            mistakes: Mistakes::now(Vec::new()),
        };
        Ok((draw, ascii(&reference)))
    }
}

/// The part's fixed values (its `params`, with a student's drawn values):
/// an answer may use their names.
fn fixed_values(spec: &FunctionSpec) -> Result<BTreeMap<String, Expr>, PrepareError> {
    let mut fixed = BTreeMap::new();
    for (name, text) in &spec.params {
        let value = crate::syntax::read_expression(text, &Context::open(Mode::Expression))
            .map_err(|e| parse_error(&format!("the value of `{name}`"), text, e))?
            .value;
        fixed.insert(name.clone(), value);
    }
    Ok(fixed)
}

fn tolerance_of(spec: &FunctionSpec) -> f64 {
    if spec.tolerance > 0.0 {
        spec.tolerance
    } else {
        DEFAULT_TOLERANCE
    }
}

fn compile_t(e: &Expr) -> Result<Program, PrepareError> {
    Program::compile(e, &["t"]).map_err(|err| PrepareError::Invalid(err.to_string()))
}

fn eval_reference(e: &Expr, t: f64) -> Result<f64, PrepareError> {
    let env = BTreeMap::from([("t".to_string(), t)]);
    eval_real(e, &env)
        .ok()
        .filter(|v| v.is_finite())
        .ok_or_else(|| PrepareError::Invalid(format!("the reference is not finite at t = {t}")))
}
