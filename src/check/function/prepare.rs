//! Preparing a function part: the reference solved (or read), its drawn
//! parameter values, the size of its motion and its wrong variants.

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
use crate::symbolic::budget::Budget;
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
            fixed: fixed_values(spec)?,
            draws,
            dependent,
            tolerance: tolerance_of(spec),
            partial_credit: spec.partial_credit,
            reference_text: ReferenceText::Ready(reference_text),
            shapes: Default::default(),
        })
    }

    /// Prepares a part with an equation for one student's draw of a class
    /// with variants: `spec` has the drawn `values` among its params, and
    /// `letters` is the part's equation solved in the drawn letters. The
    /// letters' solution of the draw's regime is bound to its numbers; a draw
    /// they do not cover is solved with its numbers ([`Self::prepare`]).
    /// Either way the reference, its size, points and x(0), x'(0) are those
    /// of the student's numbers.
    pub fn prepare_drawn(
        spec: &FunctionSpec,
        seed: &[&str],
        letters: &SolvedInLetters,
        values: &BTreeMap<String, Expr>,
    ) -> Result<PreparedFunction, PrepareError> {
        let (Some(equation), Some(x0), Some(v0), None, true) = (
            &spec.equation,
            &spec.x0,
            &spec.v0,
            &spec.answer,
            spec.variables.is_empty(),
        ) else {
            return Self::prepare(spec, seed);
        };
        let Some(drawn) = letters.draw(values) else {
            return Self::prepare(spec, seed);
        };
        let scales = crate::ode::scales::time_scales(&drawn.roots);
        let end = spec
            .until
            .unwrap_or_else(|| crate::ode::scales::horizon(&scales, &drawn.roots));
        let (size, velocity_size) =
            compiled_motion_sizes(&drawn.motion, &scales, end, drawn.x0, drawn.v0);
        let params: Vec<(String, String)> = spec
            .params
            .iter()
            .map(|(k, v)| (k.clone(), v.clone()))
            .collect();
        let (equation, x0_text, v0_text) = (equation.clone(), x0.clone(), v0.clone());
        let (x0v, v0v) = (drawn.x0, drawn.v0);
        let mistakes = Mistakes::later(move || {
            solve_text(&equation, Some(&x0_text), Some(&v0_text), &params)
                .map(|solution| mistakes(&solution, x0v, v0v))
                .unwrap_or_default()
        });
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
        Ok(PreparedFunction {
            symbols: Vec::new(),
            fixed: letters.fixed(values),
            draws: vec![draw],
            dependent: letters.dependent.clone(),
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
        let (_, scales, horizon_end) = motion_span(&solution);
        let end = until.unwrap_or(horizon_end);
        let reference = compile_t(&particular)?;
        let (size, velocity_size) = motion_sizes(&particular, &velocity, &scales, end, x0v, v0v)?;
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
            mistakes: Mistakes::now(mistakes(&solution, x0v, v0v)),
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
        let (size, velocity_size) = motion_sizes(&reference, &velocity, &scales, end, x0, v0)?;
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

/// Grid points per time scale, and a quarter of the points over the whole
/// horizon, for the sizes.
const SIZE_GRID: usize = 8;
/// Golden-section steps that refine the grid's largest |x| and |x'| (each
/// shrinks the bracket by 0.618: 12 steps to 0.3% of it).
const SIZE_REFINEMENTS: usize = 12;

/// The size of the motion and of its velocity: their largest magnitudes on
/// [0, end], found on a fixed grid (t = 0, log-spaced around every time
/// scale, uniform over the horizon) and refined by a golden-section search
/// between the grid neighbours of each largest value. Computed once per part
/// (per draw), so every student's answer is judged against the same size; a
/// motion that is 0 everywhere has size 1. x(t) and x'(t) are compiled as
/// one program of two outputs, sharing their exponentials and sines.
///
/// A coarse grid refined where it matters finds the maxima closer than the
/// dense grid used until 2026-12 (448 points) did, for a fifth of the
/// evaluations: that grid was a third of preparing a function part, which a
/// class with variants does once per student.
fn motion_sizes(
    x: &Expr,
    velocity: &Expr,
    scales: &[f64],
    end: f64,
    x0: f64,
    v0: f64,
) -> Result<(f64, f64), PrepareError> {
    let motion = Program::compile_all(&[x, velocity], &["t"], &Budget::new(u64::MAX))
        .map_err(|err| PrepareError::Invalid(err.to_string()))?;
    Ok(compiled_motion_sizes(&motion, scales, end, x0, v0))
}

/// [`motion_sizes`] of x(t) and x'(t) compiled as one program of t with two
/// outputs.
fn compiled_motion_sizes(
    motion: &Program,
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
    times.retain(|t| (0.0..=end).contains(t));
    times.sort_by(f64::total_cmp);
    let mut stack = motion.new_stack();
    let mut at = [f64::NAN; 2];
    let mut magnitudes = |t: f64| {
        motion.eval_all_with(&[t], &mut stack, &mut at);
        at.map(|v| if v.is_finite() { v.abs() } else { 0.0 })
    };
    let grid: Vec<[f64; 2]> = times.iter().map(|&t| magnitudes(t)).collect();
    let mut sizes = [x0.abs(), v0.abs()];
    for (output, size) in sizes.iter_mut().enumerate() {
        let Some(best) =
            (0..grid.len()).max_by(|&i, &j| grid[i][output].total_cmp(&grid[j][output]))
        else {
            continue;
        };
        *size = size.max(grid[best][output]);
        // Between the neighbours of the largest grid value, which bracket a
        // maximum of a smooth motion.
        let (mut lo, mut hi) = (
            times[best.saturating_sub(1)],
            times[(best + 1).min(times.len() - 1)],
        );
        const INVERSE_PHI: f64 = 0.618_033_988_749_894_8;
        let (mut a, mut b) = (hi - INVERSE_PHI * (hi - lo), lo + INVERSE_PHI * (hi - lo));
        let (mut fa, mut fb) = (magnitudes(a)[output], magnitudes(b)[output]);
        for _ in 0..SIZE_REFINEMENTS {
            *size = size.max(fa).max(fb);
            if fa >= fb {
                (hi, b, fb) = (b, a, fa);
                a = hi - INVERSE_PHI * (hi - lo);
                fa = magnitudes(a)[output];
            } else {
                (lo, a, fa) = (a, b, fb);
                b = lo + INVERSE_PHI * (hi - lo);
                fb = magnitudes(b)[output];
            }
        }
        *size = size.max(fa).max(fb);
    }
    let [size, velocity_size] = sizes;
    let size = if size > 0.0 && size.is_finite() {
        size
    } else {
        1.0
    };
    let velocity_size = if velocity_size > 0.0 && velocity_size.is_finite() {
        velocity_size
    } else {
        size
    };
    (size, velocity_size)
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

#[cfg(test)]
mod tests {
    use super::*;

    fn read(text: &str) -> Expr {
        crate::syntax::read_expression(text, &Context::open(Mode::Expression))
            .expect("reads")
            .value
    }

    fn sizes(x: &str, scales: &[f64], end: f64) -> (f64, f64) {
        let x = read(x);
        let v = differentiate(&x, "t", "t");
        let at0 = |e: &Expr| eval_reference(e, 0.0).expect("finite");
        motion_sizes(&x, &v, scales, end, at0(&x), at0(&v)).expect("sizes")
    }

    #[test]
    fn sizes_find_a_maximum_between_grid_points() {
        // Underdamped from rest at 0 with x'(0) = 1: x = e^(-bt) sin(αt)/α
        // peaks at t* = atan(α/b)/α, where no grid point falls.
        let (b, alpha) = (0.5f64, 3.0f64);
        let peak = (alpha / b).atan() / alpha;
        let largest = (-b * peak).exp() * (alpha * peak).sin() / alpha;
        let (size, velocity_size) = sizes("exp(-t/2)*sin(3*t)/3", &[2.0, 2.0944], 12.0);
        assert!(size <= largest * (1.0 + 1e-12), "{size} > {largest}");
        assert!(size >= largest * (1.0 - 1e-6), "{size} < {largest}");
        // The velocity is largest at t = 0, where it is 1.
        assert!((velocity_size - 1.0).abs() < 1e-12, "{velocity_size}");
    }

    #[test]
    fn sizes_of_an_undamped_motion_are_its_amplitudes() {
        // 2cos(3t) + sin(3t) = √5 cos(3t - φ): amplitude √5, velocity 3√5.
        let (size, velocity_size) = sizes("2*cos(3*t) + sin(3*t)", &[2.0944], 10.0);
        let amplitude = 5f64.sqrt();
        assert!((size - amplitude).abs() < 1e-6 * amplitude, "{size}");
        assert!(
            (velocity_size - 3.0 * amplitude).abs() < 1e-6 * amplitude,
            "{velocity_size}"
        );
    }

    #[test]
    fn a_motion_that_is_zero_everywhere_has_size_one() {
        assert_eq!(sizes("0*t", &[1.0], 10.0), (1.0, 1.0));
    }
}
