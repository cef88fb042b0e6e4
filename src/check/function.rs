//! Function answers x(t): compared with the reference at t = 0 and at points
//! spread over every time scale of the motion, with independent checks of
//! x(0), x'(0) (from the answer's symbolic derivative) and the ODE residual.
//!
//! Preparation is split so a batch does the expensive work once: a
//! [`PreparedFunction`] (the reference solved, compiled and its wrong
//! variants built) per part, a [`PreparedAnswer`] (parsed, differentiated
//! twice, compiled, with its x'(0) and ODE residual, which do not depend on
//! the student) per distinct answer text, and then a cheap comparison per
//! student at that student's own points.

use super::diagnose::{mistakes, Mistake};
use super::points::{motion_span, sample_times, seed_of, Rng};
use super::{error_size, short, Check, Outcome, PrepareError};
use crate::ode::{solve_text, SolveError};
use crate::symbolic::compile::Program;
use crate::symbolic::diff::differentiate;
use crate::symbolic::eval::eval_real;
use crate::symbolic::print::ascii;
use crate::symbolic::Expr;
use crate::syntax::{read_answer, Context, Mode, ParseError, Warning};
use std::collections::BTreeMap;

/// The default tolerance, relative to the size of the motion.
pub const DEFAULT_TOLERANCE: f64 = 1e-3;
/// How many points (after t = 0) each answer is evaluated at, per draw.
pub const POINTS: usize = 24;
/// How many sets of values symbolic parameters are drawn for.
pub const DRAWS: usize = 3;

/// What a function part asks for.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct FunctionSpec {
    /// The equation, when the reference is its solution.
    pub equation: Option<String>,
    /// x(0) (with `equation`).
    pub x0: Option<String>,
    /// x'(0) (with `equation`).
    pub v0: Option<String>,
    /// An explicit reference x(t), instead of an equation.
    pub answer: Option<String>,
    /// Fixed values of symbols.
    pub params: BTreeMap<String, String>,
    /// Symbols drawn from ranges (the answer may use them).
    pub variables: BTreeMap<String, (f64, f64)>,
    /// The time horizon, instead of the one the roots suggest.
    pub until: Option<f64>,
    /// The tolerance relative to the size of the motion.
    pub tolerance: f64,
    /// Whether partial credit is given (see [`Outcome::score`]).
    pub partial_credit: bool,
}

/// One set of values for the drawn symbols, with its reference.
struct Draw {
    values: Vec<f64>,
    reference: Program,
    /// The size of the motion, max |x(t)|, and of its velocity, max |x'(t)|,
    /// over a dense fixed grid of the horizon: the tolerances are relative
    /// to these, the same for every student.
    size: f64,
    velocity_size: f64,
    /// m, c, k when the reference solves an equation.
    ode: Option<[f64; 3]>,
    /// Where the ODE residual of an answer is evaluated: fixed per part
    /// (seeded by it), since satisfying the equation does not depend on who
    /// typed the answer.
    ode_times: Vec<f64>,
    x0: f64,
    v0: f64,
    scales: Vec<f64>,
    end: f64,
    mistakes: Vec<Mistake>,
}

/// A function part ready to check answers against.
pub struct PreparedFunction {
    symbols: Vec<String>,
    draws: Vec<Draw>,
    dependent: String,
    tolerance: f64,
    partial_credit: bool,
    /// The reference of the first draw, for display (`x(t) = …`).
    pub reference_text: String,
}

/// An answer read and compiled once, for any number of students.
pub struct PreparedAnswer {
    interpreted: String,
    value: Program,
    /// x'(0) and the ODE residual for each draw: properties of the answer
    /// alone (not of a student's points), so they are computed once, when
    /// the answer is read.
    facts: Vec<AnswerFacts>,
    warnings: Vec<Warning>,
}

/// What an answer does in one draw, independent of the student.
struct AnswerFacts {
    /// x'(0), from the symbolic derivative.
    v0: f64,
    /// The ODE residual: the largest relative residual and where, when the
    /// reference solves an equation.
    ode: Option<(f64, f64)>,
}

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
                    let (draw, dep, text) =
                        Self::from_equation(equation, x0, v0, &params, values, spec.until)?;
                    dependent = dep;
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
            draws,
            dependent,
            tolerance: if spec.tolerance > 0.0 {
                spec.tolerance
            } else {
                DEFAULT_TOLERANCE
            },
            partial_credit: spec.partial_credit,
            reference_text,
        })
    }

    fn from_equation(
        equation: &str,
        x0: &str,
        v0: &str,
        params: &[(String, String)],
        values: Vec<f64>,
        until: Option<f64>,
    ) -> Result<(Draw, String, String), PrepareError> {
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
            return Err(PrepareError::Invalid(format!(
                "the reference still contains `{name}`; give it a value or a range"
            )));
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
        let b = constant(&solution.b, "b")?;
        let a2 = constant(&solution.a2, "a²")?;
        let x0v = eval_reference(&particular, 0.0)?;
        let velocity = differentiate(&particular, "t", "t");
        let v0v = eval_reference(&velocity, 0.0)?;
        let (_, scales, horizon_end) = motion_span(&solution);
        let end = until.unwrap_or(horizon_end);
        let reference = compile_t(&particular)?;
        let (size, velocity_size) =
            motion_sizes(&reference, &compile_t(&velocity)?, &scales, end, x0v, v0v);
        let regime = solution
            .regime
            .ok_or_else(|| PrepareError::Invalid("the regime is not decided".to_string()))?;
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
            mistakes: mistakes(regime, b, a2, x0v, v0v),
        };
        Ok((draw, solution.form.dependent.clone(), ascii(&particular)))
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
        let (size, velocity_size) =
            motion_sizes(&compiled, &compile_t(&velocity)?, &scales, end, x0, v0);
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
            mistakes: Vec::new(),
        };
        Ok((draw, ascii(&reference)))
    }

    /// The names an answer may use besides `t`.
    pub fn symbols(&self) -> &[String] {
        &self.symbols
    }

    /// Reads and compiles an answer (once per distinct text).
    pub fn read(&self, text: &str) -> Result<PreparedAnswer, ParseError> {
        let known: Vec<&str> = self.symbols.iter().map(String::as_str).collect();
        let mut ctx = Context::new(Mode::Answer, &known);
        ctx.dependent = self.dependent.clone();
        let reading = read_answer(text, &ctx)?;
        let e = reading.value;
        let mut variables: Vec<&str> = vec!["t"];
        variables.extend(known.iter());
        let velocity = differentiate(&e, "t", "t");
        let acceleration = differentiate(&velocity, "t", "t");
        // Every symbol is known, so compiling cannot fail; an unexpected
        // failure is reported as a parse error of the whole answer.
        let compile = |x: &Expr| {
            Program::compile(x, &variables).map_err(|err| {
                ParseError::new(
                    crate::syntax::ParseErrorKind::UnknownName {
                        name: err.to_string(),
                        suggestion: None,
                        known: Vec::new(),
                    },
                    crate::syntax::Span::new(0, text.len()),
                )
            })
        };
        let value = compile(&e)?;
        let facts = self.facts(&value, &compile(&velocity)?, &compile(&acceleration)?);
        Ok(PreparedAnswer {
            interpreted: ascii(&e),
            value,
            facts,
            warnings: reading.warnings,
        })
    }

    /// x'(0) and the ODE residual m·x'' + c·x' + k·x (relative to the size
    /// of its terms, at the draw's fixed points) of an answer, per draw.
    fn facts(
        &self,
        value: &Program,
        velocity: &Program,
        acceleration: &Program,
    ) -> Vec<AnswerFacts> {
        let mut stack = value.new_stack();
        let mut args = Vec::new();
        self.draws
            .iter()
            .map(|draw| {
                let mut at = |p: &Program, t: f64| {
                    args.clear();
                    args.push(t);
                    args.extend_from_slice(&draw.values);
                    p.eval_with(&args, &mut stack)
                };
                let v0 = at(velocity, 0.0);
                let ode = draw.ode.map(|[m, c, k]| {
                    let mut worst = 0.0f64;
                    let mut size = 0.0f64;
                    let mut worst_t = 0.0;
                    for &t in &draw.ode_times {
                        let (y, yd, ydd) = (at(value, t), at(velocity, t), at(acceleration, t));
                        let residual = m * ydd + c * yd + k * y;
                        let terms = (m * ydd).abs() + (c * yd).abs() + (k * y).abs();
                        if !residual.is_finite() {
                            worst = f64::INFINITY;
                            worst_t = t;
                            continue;
                        }
                        size = size.max(terms);
                        if residual.abs() > worst {
                            worst = residual.abs();
                            worst_t = t;
                        }
                    }
                    (if size > 0.0 { worst / size } else { worst }, worst_t)
                });
                AnswerFacts { v0, ode }
            })
            .collect()
    }

    /// Checks a prepared answer at the points of `student_seed`.
    pub fn check(&self, answer: &PreparedAnswer, student_seed: &[&str]) -> Outcome {
        let mut rng = Rng::new(seed_of(student_seed));
        let mut result: Option<Outcome> = None;
        for (draw, facts) in self.draws.iter().zip(&answer.facts) {
            let outcome = self.check_draw(answer, draw, facts, &mut rng);
            let failed = !outcome.correct;
            if result.is_none() || failed {
                result = Some(outcome);
            }
            if failed {
                break;
            }
        }
        let mut outcome = result.unwrap_or_else(Outcome::empty);
        for w in &answer.warnings {
            outcome.feedback.push(format!("note: {}", w.kind));
        }
        outcome
    }

    fn check_draw(
        &self,
        answer: &PreparedAnswer,
        draw: &Draw,
        facts: &AnswerFacts,
        rng: &mut Rng,
    ) -> Outcome {
        let tol = self.tolerance;
        let times = sample_times(&draw.scales, draw.end, POINTS, rng);
        let mut stack = answer.value.new_stack();
        let mut args = Vec::with_capacity(1 + draw.values.len());
        let mut at = |p: &Program, t: f64, stack: &mut Vec<_>| {
            args.clear();
            args.push(t);
            args.extend_from_slice(&draw.values);
            p.eval_with(&args, stack)
        };
        let reference: Vec<f64> = times
            .iter()
            .map(|&t| draw.reference.eval_with(&[t], &mut stack))
            .collect();
        let values: Vec<f64> = times
            .iter()
            .map(|&t| at(&answer.value, t, &mut stack))
            .collect();
        let scale = draw.size;
        let mut checks = vec![Check {
            name: "parses".to_string(),
            passed: true,
            detail: format!("read as {}", answer.interpreted),
        }];
        let mut feedback = Vec::new();
        let params_note = if self.symbols.is_empty() {
            String::new()
        } else {
            let listed: Vec<String> = self
                .symbols
                .iter()
                .zip(&draw.values)
                .map(|(n, v)| format!("{n} = {}", short(*v)))
                .collect();
            format!(" (with {})", listed.join(", "))
        };

        // Undefined or infinite values where the motion is finite.
        let bad = times
            .iter()
            .zip(values.iter().zip(&reference))
            .find(|(_, (y, r))| !y.is_finite() && r.is_finite());
        let undefined = bad.is_some();
        if let Some((t, (y, _))) = bad {
            let what = if y.is_nan() {
                "undefined (NaN)"
            } else {
                "infinite"
            };
            feedback.push(format!(
                "your answer is {what} at t = {}{params_note}, where the motion is finite; look for a division by zero, a square root or logarithm of a negative number, or an overflowing exponential",
                short(*t)
            ));
        }

        // x(0)
        let y0 = values[0];
        let x0_ok = (y0 - draw.x0).abs() <= tol * scale;
        checks.push(Check {
            name: format!("{}(0)", self.dependent),
            passed: x0_ok,
            detail: format!(
                "yours {}, expected {}",
                shown(y0, scale),
                shown(draw.x0, scale)
            ),
        });
        // x'(0), from the answer's symbolic derivative.
        let velocity_scale = draw.velocity_size;
        let yv0 = facts.v0;
        let v0_ok = (yv0 - draw.v0).abs() <= tol * velocity_scale;
        checks.push(Check {
            name: format!("{}'(0)", self.dependent),
            passed: v0_ok,
            detail: format!(
                "yours {}, expected {}",
                shown(yv0, velocity_scale),
                shown(draw.v0, velocity_scale)
            ),
        });
        // The ODE residual m y'' + c y' + k y, relative to its terms' size.
        let mut ode_ok = true;
        if let Some((relative, worst_t)) = facts.ode {
            ode_ok = relative <= tol;
            checks.push(Check {
                name: "ode".to_string(),
                passed: ode_ok,
                detail: if ode_ok {
                    format!(
                        "m·x'' + c·x' + k·x ≈ 0 (largest relative residual {})",
                        error_size(relative)
                    )
                } else {
                    format!(
                        "m·x'' + c·x' + k·x is not 0: relative residual {} at t = {}",
                        short(relative),
                        short(worst_t)
                    )
                },
            });
        }
        // The verdict: agreement with the reference at every point.
        let mut worst = (0.0f64, 0usize);
        for (i, (y, r)) in values.iter().zip(&reference).enumerate() {
            let e = if y.is_finite() {
                (y - r).abs() / scale
            } else {
                f64::INFINITY
            };
            if e > worst.0 || (e.is_nan() && !worst.0.is_nan()) {
                worst = (e, i);
            }
        }
        let matches = worst.0 <= tol;
        checks.push(Check {
            name: "matches".to_string(),
            passed: matches,
            detail: if matches {
                format!("agrees with the solution at {} points to {}", times.len(), error_size(worst.0.max(0.0)))
            } else {
                let i = worst.1;
                format!(
                    "differs at t = {}{params_note}: yours {}, expected {} (relative to the motion's size {})",
                    short(times[i]),
                    short(values[i]),
                    short(reference[i]),
                    short(scale)
                )
            },
        });
        if matches {
            feedback.insert(0, "correct".to_string());
        } else {
            let diagnosis = diagnose_with(draw, &times, &values, &reference, scale, tol);
            match diagnosis {
                // With drawn symbols, say for which values it was found.
                Some(text) if !params_note.is_empty() => feedback.push(format!(
                    "{text}{}",
                    params_note.replacen("(with", "(checked with", 1)
                )),
                Some(text) => feedback.push(text),
                // The undefined values already explain the failure; a list of
                // mismatches with NaN in it would only add noise.
                None if undefined => {}
                None => {
                    let mut parts = Vec::new();
                    let x = &self.dependent;
                    if !x0_ok {
                        parts.push(format!(
                            "{x}(0) should be {}, yours is {}",
                            shown(draw.x0, scale),
                            shown(y0, scale)
                        ));
                    }
                    if !v0_ok {
                        parts.push(format!(
                            "{x}'(0) should be {}, yours is {}",
                            shown(draw.v0, velocity_scale),
                            shown(yv0, velocity_scale)
                        ));
                    }
                    if !ode_ok {
                        parts.push("it does not satisfy the differential equation".to_string());
                    }
                    if parts.is_empty() {
                        parts.push("it does not match the solution at every time".to_string());
                    }
                    feedback.push(format!(
                        "not the solution{params_note}: {}",
                        parts.join("; ")
                    ));
                    if ode_ok && !(x0_ok && v0_ok) {
                        feedback.push("your function solves the equation, so the general solution is right; fix the constants C1, C2 from the initial values".to_string());
                    } else if !ode_ok && x0_ok && v0_ok && draw.ode.is_some() {
                        // Right initial values on a wrong curve: the roots
                        // (the exponents or the frequency) are what is off.
                        feedback.push("the initial values are right, so look at the exponents and the frequency: they come from the roots s = −b/2 ± √(b²/4 − a²) of s² + bs + a² = 0, with b = c/m and a² = k/m".to_string());
                    }
                }
            }
        }
        let score = if matches {
            1.0
        } else if self.partial_credit {
            // Partial credit: half for satisfying the equation, a quarter for
            // each initial value (documented in exercises/README.md).
            0.5 * f64::from(u8::from(ode_ok && draw.ode.is_some()))
                + 0.25 * f64::from(u8::from(x0_ok))
                + 0.25 * f64::from(u8::from(v0_ok))
        } else {
            0.0
        };
        Outcome {
            correct: matches,
            score: if matches { 1.0 } else { score.min(0.75) },
            interpreted: Some(answer.interpreted.clone()),
            feedback,
            checks,
        }
    }
}

fn diagnose_with(
    draw: &Draw,
    times: &[f64],
    values: &[f64],
    reference: &[f64],
    scale: f64,
    tol: f64,
) -> Option<String> {
    for mistake in &draw.mistakes {
        let agrees = times
            .iter()
            .zip(values)
            .all(|(&t, &y)| y.is_finite() && ((mistake.formula)(t) - y).abs() <= tol * scale);
        if agrees {
            return Some(mistake.feedback.clone());
        }
    }
    super::diagnose::constant_factor(values, reference, scale, tol)
}

/// Grid points per time scale and over the whole horizon, for the sizes.
const SIZE_GRID: usize = 64;

/// The size of the motion and of its velocity: their largest magnitudes at
/// t = 0 and on a fixed grid (log-spaced around every time scale, uniform
/// over the horizon). Computed once per part, so every student's answer is
/// judged against the same size; a motion that is 0 everywhere has size 1.
fn motion_sizes(
    reference: &Program,
    velocity: &Program,
    scales: &[f64],
    end: f64,
    x0: f64,
    v0: f64,
) -> (f64, f64) {
    let mut times = vec![0.0];
    for s in scales {
        let (lo, hi) = ((s / 10.0).ln(), (s * 3.0).min(end).max(s / 5.0).ln());
        times.extend((0..SIZE_GRID).map(|i| (lo + (hi - lo) * i as f64 / SIZE_GRID as f64).exp()));
    }
    times.extend((1..=SIZE_GRID * 4).map(|i| end * i as f64 / (SIZE_GRID * 4) as f64));
    let mut stack = reference.new_stack();
    let largest = |p: &Program, start: f64, stack: &mut Vec<_>| {
        times
            .iter()
            .filter(|&&t| t <= end)
            .map(|&t| p.eval_with(&[t], stack).abs())
            .filter(|v| v.is_finite())
            .fold(start.abs(), f64::max)
    };
    let size = largest(reference, x0, &mut stack);
    let size = if size > 0.0 && size.is_finite() {
        size
    } else {
        1.0
    };
    let velocity_size = largest(velocity, v0, &mut stack);
    let velocity_size = if velocity_size > 0.0 && velocity_size.is_finite() {
        velocity_size
    } else {
        size
    };
    (size, velocity_size)
}

/// A value for feedback, shown as 0 when it is rounding noise next to the
/// size of what it is compared with (`expected 1.8e-15` helps nobody).
fn shown(v: f64, scale: f64) -> String {
    if v.is_finite() && v.abs() <= 1e-12 * scale {
        "0".to_string()
    } else {
        short(v)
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
