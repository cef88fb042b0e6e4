//! A part's equation solved once in the drawn letters, for a class whose
//! students each have their own numbers.
//!
//! Solving m x'' + c x' + k x = 0 exactly, simplifying the solution and
//! compiling it is most of what preparing a part costs; a class with
//! variants would do it once per student. Instead the part's equation is
//! solved once with the drawn names left as letters (`m`, `c`, `k`, `x0`),
//! and a student's draw decides the regime exactly (b² − a² with that
//! student's rationals, as the solve of the numbers decides it), from which
//! follow the roots and the coefficients a regime, roots or general-solution
//! part grades with. For a function part, the solution of each regime (the
//! cases `c² > 4km`, `c² = 4km`, `c² < 4km`) is compiled, with its velocity,
//! as a program of t and the letters, and the draw binds the letters of its
//! regime's program to the student's numbers ([`Program::bind`]): a program
//! of t as cheap to evaluate as one compiled from the numbers.
//!
//! A draw the letters do not cover exactly as the solve of its numbers would
//! is prepared the usual way, by that solve: where a coefficient's letter is
//! not positive (the letters' solution assumes it is), where the regime is
//! decided in floating point or within rounding of critical damping (where
//! the solve of the numbers may call decimals critical, or rewrites the form
//! that evaluates accurately), or where a bound program does not start at
//! the draw's x(0) and x'(0). The wrong solutions that feedback compares a
//! wrong x(t) with are listed from the draw's decided regime, m, c, k and
//! initial values ([`crate::check::diagnose::mistakes`]), when an answer
//! first needs them.

use crate::ode::regime::Decision;
use crate::ode::{numeric_roots, solve_text, Regime};
use crate::symbolic::budget::Budget;
use crate::symbolic::compile::Program;
use crate::symbolic::diff::derivative_for_evaluation;
use crate::symbolic::eval::eval_real;
use crate::symbolic::number::Number;
use crate::symbolic::print::{ascii, unicode};
use crate::symbolic::simplify::simplify;
use crate::symbolic::Expr;
use crate::syntax::{read_expression, Context, Mode};
use num_complex::Complex64;
use std::cmp::Ordering;
use std::collections::{BTreeMap, BTreeSet};
use std::sync::Arc;

/// One regime's solution in letters, compiled.
struct Case {
    regime: Regime,
    /// x(t) and x'(t) (the reference and, with the velocity, the motion's
    /// size).
    motion: Program,
    /// x(t), for display.
    particular: Arc<Expr>,
}

/// A part's equation solved with its drawn names as letters.
pub struct SolvedInLetters {
    /// The letters the solution reads, in the order of the programs'
    /// variables after t.
    names: Vec<String>,
    /// Which of them the solution takes as positive (the coefficients'
    /// letters: m, c, k and what they are made of).
    positive: Vec<usize>,
    /// m, c, k, b, a², x(0) and x'(0) (0 without initial values) in
    /// letters, evaluated exactly for each draw (as the solve of its numbers
    /// has them, to the last bit).
    exact: [Expr; 7],
    /// b² − a², b² and a² in letters, when the regime depends on them.
    decided_by: Option<[Expr; 3]>,
    /// The regime, when the letters decide it (the draws set only initial
    /// values), and how it was decided.
    regime: Option<(Regime, Decision)>,
    /// c² and 4mk in letters, which a regime part's feedback shows.
    sides: [Expr; 2],
    /// Each regime's solution, with initial values.
    cases: Vec<Case>,
    /// The part's own `params`, read.
    own: BTreeMap<String, Expr>,
    /// The dependent variable's name.
    pub dependent: String,
    /// Whether the equation is nonlinear and was linearised near 0.
    pub linearised: bool,
}

/// A draw's regime and numbers, decided from the letters.
pub struct Decided {
    /// The regime, decided exactly.
    pub regime: Regime,
    /// m, c, k.
    pub coefficients: [f64; 3],
    /// The characteristic roots, as [`crate::ode::Solution`]'s roots give
    /// them.
    pub roots: [Complex64; 2],
    /// The letters' values, in the order of [`SolvedInLetters::names`].
    numbers: Vec<f64>,
    /// b and a².
    b: f64,
    a2: f64,
    /// x(0) and x'(0) as given.
    x0: f64,
    v0: f64,
}

/// What a draw's numbers make of a function part's reference.
pub struct DrawnMotion {
    /// x(t), bound to the draw.
    pub reference: Program,
    /// x(t) and x'(t), bound.
    pub motion: Program,
    /// x(0) as the bound reference gives it, and x'(0) as given.
    pub x0: f64,
    /// x'(0).
    pub v0: f64,
    /// m, c, k.
    pub ode: [f64; 3],
    /// The regime, decided exactly.
    pub regime: Regime,
    /// The characteristic roots, as numbers.
    pub roots: [Complex64; 2],
    /// The regime's solution in letters, for display.
    pub particular: Arc<Expr>,
}

/// A draw is taken from the letters only when b² − a² is further than this
/// (relative to b² and |a²|) from zero, or exactly zero: nearer, the solve
/// of the numbers may call decimals critically damped (within 1e-9), or
/// write the overdamped motion in cosh and sinh (γ/b below 1e-3, that is
/// b² − a² below 1e-6·b²; twice that, clear of rounding), forms the
/// letters' cases do not have.
const CLEAR_OF_CRITICAL: f64 = 2e-6;

/// How closely a bound program must start at the draw's x(0) and x'(0),
/// relative to the motion's size: a self-check of every draw.
const START_AGREES: f64 = 1e-9;

impl SolvedInLetters {
    /// Solves `equation` (with x(0) = `x0`, x'(0) = `v0` when both are
    /// given), the part's own `params` substituted and the `drawn` names left
    /// as letters. `None` when the letters' solution is of no use (it does
    /// not solve, leaves a regime without a particular solution, or reads a
    /// name that is neither t nor drawn): every draw is then solved with its
    /// numbers.
    pub fn new(
        equation: &str,
        initial: Option<(&str, &str)>,
        params: &BTreeMap<String, String>,
        drawn: &[&str],
    ) -> Option<SolvedInLetters> {
        // The part's own values come before drawn ones of the same name (as
        // the students' params have them).
        let mut own = BTreeMap::new();
        for (name, text) in params {
            let value = read_expression(text, &Context::open(Mode::Expression)).ok()?;
            own.insert(name.clone(), value.value);
        }
        let params: Vec<(String, String)> =
            params.iter().map(|(k, v)| (k.clone(), v.clone())).collect();
        let (x0, v0) = initial.unzip();
        let solution = solve_text(equation, x0, v0, &params).ok()?;
        let cases: Vec<(Regime, Expr)> = match (initial, &solution.regime) {
            (None, _) => Vec::new(),
            (Some(_), Some(regime)) => vec![(*regime, solution.particular.clone()?)],
            // The case of damping 0 (the section's c = 0) is left out: a
            // drawn letter is positive, never 0.
            (Some(_), None) => solution
                .cases
                .iter()
                .filter(|case| !case.damping_zero)
                .map(|case| Some((case.regime, case.particular.clone()?)))
                .collect::<Option<_>>()?,
        };
        let form = &solution.form;
        let q = &solution.q;
        let given = |e: &Option<Expr>| match initial {
            Some(_) => e.clone(),
            None => Some(Expr::int(0)),
        };
        let sides = [q.c_squared.clone(), q.four_mk.clone()];
        let exact = [
            form.m.clone(),
            form.c.clone(),
            form.k.clone(),
            q.b.clone(),
            q.a2.clone(),
            given(&solution.x0)?,
            given(&solution.v0)?,
        ];
        let mut read: BTreeSet<String> = BTreeSet::new();
        for e in sides
            .iter()
            .chain(&exact)
            .chain(cases.iter().map(|(_, x)| x))
        {
            read.extend(e.symbols());
        }
        read.remove("t");
        if read
            .iter()
            .any(|name| !drawn.contains(&name.as_str()) || own.contains_key(name))
        {
            return None;
        }
        let names: Vec<String> = read.into_iter().collect();
        let mut coefficients = form.m.symbols();
        coefficients.extend(form.c.symbols());
        coefficients.extend(form.k.symbols());
        let positive = names
            .iter()
            .enumerate()
            .filter(|(_, n)| coefficients.contains(*n))
            .map(|(i, _)| i)
            .collect();
        let letters: Vec<&str> = names.iter().map(String::as_str).collect();
        let with_t: Vec<&str> = std::iter::once("t")
            .chain(letters.iter().copied())
            .collect();
        let unmetered = Budget::new(u64::MAX);
        let cases = cases
            .into_iter()
            .map(|(regime, x)| {
                let velocity = derivative_for_evaluation(&x, "t", "t");
                Some(Case {
                    regime,
                    motion: Program::compile_all(&[&x, &velocity], &with_t, &unmetered).ok()?,
                    particular: Arc::new(x),
                })
            })
            .collect::<Option<Vec<Case>>>()?;
        let decided_by = solution
            .regime
            .is_none()
            .then(|| [q.discriminant.clone(), q.b_squared.clone(), q.a2.clone()]);
        Some(SolvedInLetters {
            names,
            positive,
            exact,
            decided_by,
            regime: solution.regime.map(|r| (r, solution.decision.clone())),
            sides,
            cases,
            own,
            dependent: form.dependent.clone(),
            linearised: !form.linearised.is_empty(),
        })
    }

    /// The values an answer may use by name for the drawn `values`: the
    /// part's own and the drawn ones (as a student's params have them).
    pub fn fixed(&self, values: &BTreeMap<String, Expr>) -> BTreeMap<String, Expr> {
        let mut fixed = self.own.clone();
        for (name, value) in values {
            fixed
                .entry(name.clone())
                .or_insert_with(|| as_params_read_it(value));
        }
        fixed
    }

    /// The regime, coefficients and roots of the drawn `values` (every drawn
    /// name's exact value), or `None` when that draw is to be solved with its
    /// numbers (see the module's notes).
    pub fn decide(&self, values: &BTreeMap<String, Expr>) -> Option<Decided> {
        let numbers: Vec<f64> = self
            .names
            .iter()
            .map(|n| {
                values
                    .get(n)
                    .and_then(|v| eval_real(v, &Default::default()).ok())
            })
            .collect::<Option<_>>()?;
        if numbers.iter().any(|v| !v.is_finite())
            || self.positive.iter().any(|&i| numbers[i] <= 0.0)
        {
            return None;
        }
        // m, c, k, b, a², x(0) and x'(0) exactly, as the solve of the numbers
        // has them: in rationals where the values they read are rational
        // (decimals too: a decimal is its rational, and what the solve treats
        // differently about decimals, a regime within 1e-9 of critical, is left
        // to it below), else simplified.
        let exactly = |e: &Expr| -> Option<(f64, Option<Number>)> {
            if let Some(n) = rational_value(e, values) {
                return Some((n.to_f64(), Some(n)));
            }
            let v = eval_real(&simplify(&e.substitute(values)), &Default::default()).ok()?;
            Some((v, None))
        };
        let [(m, _), (c, _), (k, _), (b, b_exact), (a2, a2_exact), (x0, _), (v0, _)] = self
            .exact
            .each_ref()
            .map(|e| exactly(e).unwrap_or((f64::NAN, None)));
        if ![m, c, k, b, a2, x0, v0].iter().all(|v| v.is_finite()) {
            return None;
        }
        // A damped oscillator (b ≥ 0, a² > 0), as every positive m, c, k
        // make; anything else is left to the solve of its numbers, which says
        // what it is.
        if b < 0.0 || a2 <= 0.0 {
            return None;
        }
        let regime = match (&self.decided_by, &self.regime) {
            (None, regime) => regime.as_ref()?.0,
            (Some(exprs), _) => {
                let gap = b * b - a2;
                let scale = (b * b).max(a2.abs());
                let sign = match (b_exact, a2_exact) {
                    // b² − a² in rationals: its sign.
                    (Some(b), Some(a2)) => b.mul(&b).sub(&a2).value().cmp(&Default::default()),
                    _ => exact_sign(exprs, values)?,
                };
                // (NaN is not clear either.)
                let clear = gap.abs() > CLEAR_OF_CRITICAL * scale;
                if sign != Ordering::Equal && !clear {
                    return None;
                }
                match sign {
                    Ordering::Less => Regime::Underdamped,
                    Ordering::Equal => Regime::CriticallyDamped,
                    Ordering::Greater => Regime::Overdamped,
                }
            }
        };
        Some(Decided {
            regime,
            coefficients: [m, c, k],
            roots: numeric_roots(regime, b, a2),
            numbers,
            b,
            a2,
            x0,
            v0,
        })
    }

    /// The regimes a regime part accepts for a draw decided as `decided`
    /// ([`Decision::accepted`]): the decided one, and when the letters decide
    /// it from decimals within rounding of critical damping, also the one of
    /// the numbers exactly as typed. (A draw of the letters' regime is only
    /// ever decided exactly.)
    pub fn accepted(&self, decided: &Decided) -> Vec<Regime> {
        match &self.regime {
            Some((_, decision)) => decision.accepted(decided.regime),
            None => vec![decided.regime],
        }
    }

    /// c² and 4mk with the drawn `values` written in (Unicode), as a regime
    /// part's feedback shows them.
    pub fn sides(&self, values: &BTreeMap<String, Expr>) -> (String, String) {
        let [c2, four_mk] = &self.sides;
        let written = |e: &Expr| unicode(&simplify(&e.substitute(values)));
        (written(c2), written(four_mk))
    }

    /// A function part's reference for the drawn `values`, or `None` when
    /// that draw is to be solved with its numbers (see the module's notes).
    pub fn draw(&self, values: &BTreeMap<String, Expr>) -> Option<DrawnMotion> {
        let decided = self.decide(values)?;
        let case = self.cases.iter().find(|c| c.regime == decided.regime)?;
        let bound: Vec<Option<f64>> = std::iter::once(None)
            .chain(decided.numbers.iter().map(|&v| Some(v)))
            .collect();
        let motion = case.motion.bind(&bound);
        let mut start = [f64::NAN; 2];
        motion.eval_all_with(&[0.0], &mut motion.new_stack(), &mut start);
        let (b, a2, x0, v0) = (decided.b, decided.a2, decided.x0, decided.v0);
        // The bound solution starts where the draw says, to within rounding
        // of its terms: x0 and v0/ω for the position, v0 and ω·x0 for the
        // velocity (ω = b + √|a²|, the motion's fastest rate).
        let omega = b.abs() + a2.abs().sqrt();
        let agree = |value: f64, given: f64, scale: f64| {
            value.is_finite() && (value - given).abs() <= START_AGREES * scale
        };
        let position_scale = x0.abs() + v0.abs() / omega.max(f64::MIN_POSITIVE);
        let velocity_scale = v0.abs() + x0.abs() * omega;
        if !agree(start[0], x0, position_scale) || !agree(start[1], v0, velocity_scale) {
            return None;
        }
        Some(DrawnMotion {
            reference: motion.output(0)?,
            motion,
            x0: start[0],
            v0,
            ode: decided.coefficients,
            regime: decided.regime,
            roots: decided.roots,
            particular: Arc::clone(&case.particular),
        })
    }
}

/// A drawn value as a student's params have it: written out and read back.
/// A number reads back as itself; a computed value such as `sqrt(10)/2`
/// reads back as another tree of the same value (`√10·2⁻¹`, not `½·√10`),
/// which is what an answer using its name meets when the draw is solved with
/// its numbers, so the letters give it that tree too.
fn as_params_read_it(value: &Expr) -> Expr {
    if value.as_num().is_some() {
        return value.clone();
    }
    read_expression(&ascii(value), &Context::open(Mode::Expression))
        .map(|r| r.value)
        .unwrap_or_else(|_| value.clone())
}

/// The value of `e` in rationals for rational `values`: sums, products and
/// integer powers (no more than 64) of numbers and drawn names; `None` for
/// anything else (a square root), which is then simplified.
fn rational_value(e: &Expr, values: &BTreeMap<String, Expr>) -> Option<Number> {
    match e {
        Expr::Num(n) => Some(n.clone()),
        Expr::Sym(name) => values.get(name.as_str())?.as_num().cloned(),
        Expr::Add(xs) => xs.iter().try_fold(Number::zero(), |sum, x| {
            Some(sum.add(&rational_value(x, values)?))
        }),
        Expr::Mul(xs) => xs.iter().try_fold(Number::one(), |product, x| {
            Some(product.mul(&rational_value(x, values)?))
        }),
        Expr::Pow(base, exponent) => {
            let n = exponent.as_num()?.to_i64()?;
            if n.abs() > 64 {
                return None;
            }
            let base = rational_value(base, values)?;
            let power = (0..n.abs()).fold(Number::one(), |p, _| p.mul(&base));
            if n < 0 {
                Number::one().div(&power)
            } else {
                Some(power)
            }
        }
        _ => None,
    }
}

/// The sign of b² − a² for these exact values, as the solve of the numbers
/// decides it; `None` when that decision would not be exact.
fn exact_sign(
    [discriminant, b_squared, a2]: &[Expr; 3],
    values: &BTreeMap<String, Expr>,
) -> Option<Ordering> {
    let numeric = |e: &Expr| simplify(&e.substitute(values));
    let decision =
        crate::ode::regime::decide(&numeric(discriminant), &numeric(b_squared), &numeric(a2));
    match decision {
        Decision::Exact(sign) => Some(sign),
        _ => None,
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::check::function::{FunctionSpec, PreparedFunction};
    use crate::symbolic::print::ascii;

    fn exact(text: &str) -> Expr {
        read_expression(text, &Context::open(Mode::Expression))
            .unwrap()
            .value
    }

    fn values(pairs: &[(&str, &str)]) -> BTreeMap<String, Expr> {
        pairs
            .iter()
            .map(|(n, v)| (n.to_string(), exact(v)))
            .collect()
    }

    /// The part as a student's params have it: the drawn values written in.
    fn spec(equation: &str, x0: &str, v0: &str, drawn: &BTreeMap<String, Expr>) -> FunctionSpec {
        FunctionSpec {
            equation: Some(equation.to_string()),
            x0: Some(x0.to_string()),
            v0: Some(v0.to_string()),
            params: drawn.iter().map(|(n, v)| (n.clone(), ascii(v))).collect(),
            ..Default::default()
        }
    }

    /// A debug text with its numbers taken out (each replaced by `#`), and
    /// the numbers.
    fn numbers_apart(text: &str) -> (String, Vec<f64>) {
        let (mut skeleton, mut numbers, mut number) = (String::new(), Vec::new(), String::new());
        let mut flush = |number: &mut String, skeleton: &mut String| {
            match number.parse::<f64>() {
                Ok(value) => {
                    numbers.push(value);
                    skeleton.push('#');
                }
                // A lone `-`.
                Err(_) => skeleton.push_str(number),
            }
            number.clear();
        };
        for ch in text.chars() {
            let continues = !number.is_empty() && (ch == '.' || ch == 'e');
            if ch.is_ascii_digit()
                || continues
                || (ch == '-' && (number.is_empty() || number.ends_with('e')))
            {
                number.push(ch);
            } else {
                flush(&mut number, &mut skeleton);
                skeleton.push(ch);
            }
        }
        flush(&mut number, &mut skeleton);
        (skeleton, numbers)
    }

    fn close(a: f64, b: f64, tolerance: f64, what: &str) {
        assert!(
            (a - b).abs() <= tolerance * a.abs().max(b.abs()).max(1e-300),
            "{what}: {a} vs {b}"
        );
    }

    /// Whether the draw came from the letters, and (either way) that the
    /// reference it gives is the one solving its numbers gives: the same
    /// x(0), x'(0), sizes, coefficients, points and values, and the same
    /// typical mistakes.
    fn same_as_solving_the_numbers(
        letters: &SolvedInLetters,
        equation: &str,
        x0: &str,
        v0: &str,
        drawn: &BTreeMap<String, Expr>,
    ) -> bool {
        let spec = spec(equation, x0, v0, drawn);
        let seed = ["exercise", "part"];
        let solved = PreparedFunction::prepare(&spec, &seed).unwrap();
        // As a class grades it: bound when the letters cover the draw, else solved.
        let bound = PreparedFunction::bound(&spec, &seed, letters, drawn)
            .unwrap_or_else(|| PreparedFunction::prepare(&spec, &seed).unwrap());
        let (s, b) = (&solved.draws[0], &bound.draws[0]);
        let what = format!("{equation} with {drawn:?}");
        close(s.x0, b.x0, 1e-12, &format!("x0 of {what}"));
        close(s.v0, b.v0, 1e-12, &format!("v0 of {what}"));
        close(s.size, b.size, 1e-9, &format!("size of {what}"));
        close(
            s.velocity_size,
            b.velocity_size,
            1e-9,
            &format!("velocity size of {what}"),
        );
        close(s.end, b.end, 1e-12, &format!("horizon of {what}"));
        assert_eq!(s.scales.len(), b.scales.len(), "{what}");
        for (x, y) in s.scales.iter().zip(&b.scales) {
            close(*x, *y, 1e-12, &format!("scales of {what}"));
        }
        for (x, y) in s.ode_times.iter().zip(&b.ode_times) {
            close(*x, *y, 1e-12, &format!("ODE points of {what}"));
        }
        for (x, y) in s.ode.unwrap().iter().zip(b.ode.unwrap()) {
            close(*x, y, 1e-15, &format!("m, c, k of {what}"));
        }
        for i in 0..=60 {
            let t = s.end * i as f64 / 60.0;
            let (x, y) = (s.reference.eval(&[t]), b.reference.eval(&[t]));
            assert!(
                x == y || (x - y).abs() <= 1e-10 * s.size,
                "x({t}) of {what}: {x} vs {y}"
            );
        }
        // The same mistakes, with the same numbers to within rounding (each
        // path computes them from its own x(0), equal to the last bit or so).
        let kinds = |d: &crate::check::function::Draw| -> Vec<(String, Vec<f64>)> {
            d.mistakes
                .get()
                .iter()
                .map(|w| numbers_apart(&format!("{:?}", w.mistake)))
                .collect()
        };
        let (ks, kb) = (kinds(s), kinds(b));
        assert_eq!(ks.len(), kb.len(), "mistakes of {what}: {ks:?} vs {kb:?}");
        for ((text_s, numbers_s), (text_b, numbers_b)) in ks.iter().zip(&kb) {
            assert_eq!(text_s, text_b, "mistakes of {what}");
            for (x, y) in numbers_s.iter().zip(numbers_b) {
                close(*x, *y, 1e-12, &format!("{text_s} of {what}"));
            }
        }
        assert_eq!(solved.dependent, bound.dependent, "{what}");
        assert_eq!(solved.fixed, bound.fixed, "{what}");
        letters.draw(drawn).is_some()
    }

    /// m x'' + c x' + k x = 0 with x(0) = x0, x'(0) = v0, all five drawn.
    fn spring_in_letters() -> SolvedInLetters {
        SolvedInLetters::new(
            "m*x'' + c*x' + k*x = 0",
            Some(("x0", "v0")),
            &BTreeMap::new(),
            &["m", "c", "k", "x0", "v0"],
        )
        .expect("solves in letters")
    }

    #[test]
    fn every_regime_bound_from_the_letters_is_the_solve_of_its_numbers() {
        let equation = "m*x'' + c*x' + k*x = 0";
        let letters = spring_in_letters();
        // Underdamped, overdamped, critically damped exactly, stiff
        // overdamped, released from rest, at rest: all from the letters.
        for drawn in [
            [
                ("m", "5/2"),
                ("c", "3"),
                ("k", "40"),
                ("x0", "-3/2"),
                ("v0", "2"),
            ],
            [("m", "1"), ("c", "9"), ("k", "8"), ("x0", "2"), ("v0", "0")],
            [
                ("m", "2"),
                ("c", "8"),
                ("k", "8"),
                ("x0", "1"),
                ("v0", "-3"),
            ],
            [
                ("m", "1"),
                ("c", "1000"),
                ("k", "1"),
                ("x0", "1"),
                ("v0", "0"),
            ],
            [
                ("m", "7/2"),
                ("c", "1/10"),
                ("k", "12"),
                ("x0", "49/10"),
                ("v0", "0"),
            ],
            [("m", "1"), ("c", "3"), ("k", "2"), ("x0", "0"), ("v0", "0")],
            // Decimals, as a draw with a step of 0.5 writes them.
            [
                ("m", "2.5"),
                ("c", "3"),
                ("k", "40"),
                ("x0", "-1.5"),
                ("v0", "0.5"),
            ],
        ] {
            assert!(
                same_as_solving_the_numbers(&letters, equation, "x0", "v0", &values(&drawn)),
                "{drawn:?} is bound from the letters"
            );
        }
        // No damping (the letters' cases take c > 0), a negative mass, and
        // b² − a² within 1e-6 of zero (where solving the numbers writes
        // cosh and sinh): solved with the numbers, the same as before.
        for drawn in [
            [("m", "1"), ("c", "0"), ("k", "4"), ("x0", "1"), ("v0", "0")],
            [
                ("m", "-1"),
                ("c", "2"),
                ("k", "-4"),
                ("x0", "1"),
                ("v0", "0"),
            ],
            [
                ("m", "1"),
                ("c", "2000001/1000000"),
                ("k", "1"),
                ("x0", "1"),
                ("v0", "0"),
            ],
            // Decimals within 1e-9 of critical, which the solve calls critical.
            [
                ("m", "1"),
                ("c", "2.0000000001"),
                ("k", "1"),
                ("x0", "1"),
                ("v0", "0"),
            ],
        ] {
            assert!(
                !same_as_solving_the_numbers(&letters, equation, "x0", "v0", &values(&drawn)),
                "{drawn:?} is solved with its numbers"
            );
        }
    }

    #[test]
    fn random_draws_give_the_reference_their_numbers_give() {
        // 400 draws of every sign and regime, on a grid of tenths: where the
        // numbers solve, the letters give the same reference or leave the draw
        // to the numbers; where they do not, neither does the draw.
        let equation = "m*x'' + c*x' + k*x = 0";
        let letters = spring_in_letters();
        let mut rng = crate::numeric::random::Rng::new(20261221);
        let mut tenths =
            |lo: f64, hi: f64| format!("{}/10", (rng.range(lo, hi) * 10.0).round() as i64);
        let mut from_letters = 0;
        for _ in 0..400 {
            let (m, c, k) = (tenths(-1.0, 10.0), tenths(-2.0, 12.0), tenths(-5.0, 40.0));
            let (x0, v0) = (tenths(-5.0, 5.0), tenths(-5.0, 5.0));
            let drawn = values(&[("m", &m), ("c", &c), ("k", &k), ("x0", &x0), ("v0", &v0)]);
            let spec = spec(equation, "x0", "v0", &drawn);
            if PreparedFunction::prepare(&spec, &["exercise", "part"]).is_err() {
                assert!(letters.draw(&drawn).is_none(), "{drawn:?}");
                continue;
            }
            if same_as_solving_the_numbers(&letters, equation, "x0", "v0", &drawn) {
                from_letters += 1;
            }
        }
        // Most draws have positive coefficients and come from the letters.
        assert!(from_letters > 100, "{from_letters} of 400 from the letters");
    }

    #[test]
    fn without_initial_values_the_regime_roots_and_sides_are_those_of_the_numbers() {
        // What a regime, roots or general part grades with, for 300 draws of
        // every sign: where the letters decide, the solve of the numbers
        // decides the same regime, and gives the same coefficients, roots
        // and c², 4mk.
        let equation = "m*x'' + c*x' + k*x = 0";
        let letters =
            SolvedInLetters::new(equation, None, &BTreeMap::new(), &["m", "c", "k"]).unwrap();
        let mut rng = crate::numeric::random::Rng::new(7);
        let mut quarters =
            |lo: f64, hi: f64| format!("{}/4", (rng.range(lo, hi) * 4.0).round() as i64);
        let mut decided_count = 0;
        for _ in 0..300 {
            let (m, c, k) = (
                quarters(-1.0, 6.0),
                quarters(-1.0, 9.0),
                quarters(-2.0, 20.0),
            );
            let drawn = values(&[("m", &m), ("c", &c), ("k", &k)]);
            let Some(decided) = letters.decide(&drawn) else {
                continue;
            };
            decided_count += 1;
            let params: Vec<(String, String)> =
                drawn.iter().map(|(n, v)| (n.clone(), ascii(v))).collect();
            let solution = solve_text(equation, None, None, &params).unwrap();
            let what = format!("{drawn:?}");
            assert_eq!(solution.regime, Some(decided.regime), "{what}");
            assert_eq!(
                solution.decision.accepted(decided.regime),
                vec![decided.regime],
                "{what}"
            );
            // To the bit: b and a² are the same rationals, rounded once.
            let roots = solution.roots.as_ref().unwrap();
            let exact: Vec<Complex64> = roots.iter().map(|r| r.value.unwrap()).collect();
            assert_eq!(exact, decided.roots, "roots of {what}");
            let q = &solution.q;
            assert_eq!(
                letters.sides(&drawn),
                (unicode(&q.c_squared), unicode(&q.four_mk)),
                "{what}"
            );
            let number = |e: &Expr| eval_real(e, &Default::default()).unwrap();
            let form = &solution.form;
            let exact = [&form.m, &form.c, &form.k].map(number);
            assert_eq!(exact, decided.coefficients, "m, c, k of {what}");
        }
        assert!(decided_count > 100, "{decided_count} of 300 decided");
        // Decimals within rounding of critical damping, drawn only in what the
        // regime does not read: the letters decide as the solve does, and a
        // regime part accepts both readings, as it does without variants.
        let equation = "x'' + 2.0000000001*x' + k*x = 0";
        let letters = SolvedInLetters::new(equation, None, &BTreeMap::new(), &["k"]).unwrap();
        // k is a letter of the regime, and b² − a² is within rounding of 0:
        // left to the solve of the numbers, which accepts both readings.
        assert!(letters.decide(&values(&[("k", "1")])).is_none());
        let fixed_k = "x'' + 2.0000000001*x' + x = 0";
        let letters = SolvedInLetters::new(fixed_k, None, &BTreeMap::new(), &["x0"]).unwrap();
        let decided = letters.decide(&values(&[("x0", "1")])).unwrap();
        let solution = solve_text(fixed_k, None, None, &[]).unwrap();
        let accepted = solution.decision.accepted(solution.regime.unwrap());
        assert_eq!(accepted.len(), 2, "{accepted:?}");
        assert_eq!(letters.accepted(&decided), accepted);
    }

    #[test]
    fn computed_coefficients_and_the_parts_own_values_are_letters_too() {
        // The homework's critically damped spring: c = 2mb and k = mb² drawn
        // as computed values, g fixed by the part (its own value wins over a
        // drawn one of the same name).
        let equation = "m*x'' + c*x' + k*x + 0*g = 0";
        let params = BTreeMap::from([("g".to_string(), "49/5".to_string())]);
        let letters = SolvedInLetters::new(
            equation,
            Some(("x0", "0")),
            &params,
            &["m", "c", "k", "x0", "g"],
        )
        .expect("solves in letters");
        for (m, b, x0) in [("3", "1/2", "5/2"), ("7", "3", "1"), ("1", "5/2", "4")] {
            let (mv, bv) = (exact(m), exact(b));
            let c = simplify(&Expr::mul(vec![Expr::int(2), mv.clone(), bv.clone()]));
            let k = simplify(&Expr::mul(vec![mv.clone(), Expr::pow(bv, Expr::int(2))]));
            let mut drawn = values(&[("m", m), ("x0", x0), ("g", "1")]);
            drawn.insert("c".to_string(), c);
            drawn.insert("k".to_string(), k);
            let mut with_own = drawn.clone();
            with_own.insert("g".to_string(), exact("49/5"));
            let spec_params = spec(equation, "x0", "0", &with_own);
            let bound =
                PreparedFunction::bound(&spec_params, &["e", "p"], &letters, &drawn).unwrap();
            assert_eq!(bound.fixed["g"], exact("49/5"));
            assert!(letters.draw(&drawn).is_some(), "m = {m}, b = {b}");
        }
    }

    #[test]
    fn drawn_values_are_the_values_their_text_reads_as() {
        // A student's params carry the drawn values as text; the letters take
        // the values themselves. Both must be the same expressions, so that
        // an answer using a drawn name meets the same numbers either way.
        for value in [
            Expr::frac(5, 2),
            Expr::frac(-3, 7),
            Expr::int(12),
            exact("2.5"),
            exact("0.125"),
            simplify(&exact("sqrt(10)/2")),
            simplify(&exact("2*sqrt(3*5)")),
        ] {
            let letters = SolvedInLetters::new(
                "x'' + k*x = 0",
                Some(("1", "0")),
                &BTreeMap::new(),
                &["k", "w"],
            )
            .unwrap();
            let drawn = BTreeMap::from([("k".to_string(), Expr::int(4)), ("w".to_string(), value)]);
            let spec = spec("x'' + k*x = 0", "1", "0", &drawn);
            let solved = PreparedFunction::prepare(&spec, &["e", "p"]).unwrap();
            assert_eq!(letters.fixed(&drawn), solved.fixed, "{drawn:?}");
        }
    }

    #[test]
    fn a_solution_that_reads_an_undrawn_name_is_not_solved_in_letters() {
        // `w` is neither drawn nor given: every draw is solved with its
        // numbers (where the missing value is the error it always was).
        assert!(
            SolvedInLetters::new("x'' + w*x = 0", Some(("1", "0")), &BTreeMap::new(), &["k"])
                .is_none()
        );
        assert!(
            SolvedInLetters::new("x'' + k*x = 0", Some(("1", "0")), &BTreeMap::new(), &["k"])
                .is_some()
        );
    }
}
