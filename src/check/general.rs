//! General solutions: with no initial values, an answer is right when it
//! solves the equation for every value of its arbitrary constants (C1, C2,
//! A, B, … — any name that is not a parameter) and its constants reach
//! every initial state: the map (C1, C2) → (x(0), x'(0)) is onto. For an
//! answer affine in its constants (`C1 e^(-t) + C2 e^(-2t)`, every form the
//! section writes) a rank of 2 at one point proves it; an answer whose
//! constants enter nonlinearly (`R cos(2t − φ)`, `C1² e^(−t) + C2 e^(−2t)`)
//! is also searched for constants that give a fixed set of initial states
//! (see `src/check/reach.rs`).

use super::feedback::{Check, CheckKind, Feedback, Finding, Secret};
use super::function::draw_value;
use super::function::shapes::Programs;
use super::function::shapes::{Failure, Shapes};
use super::letters::SolvedInLetters;
use super::points::{residual_past_horizon, sample_times, BEYOND};
use super::reach::{self, Searched, StateMap};
use super::{read_as, Outcome, PrepareError};
use crate::numeric::random::{seed_of, Rng};
use crate::ode::scales::{horizon, motion_span, time_scales};
use crate::ode::{RecentSolves, Regime, SolveError};
use crate::symbolic::budget::{gate, Budget, Complexity, Stage, ANSWER_LIMITS};
use crate::symbolic::compile::Scratch;
use crate::symbolic::eval::eval_real;
use crate::symbolic::print::ascii;
use crate::symbolic::template::template;
use crate::symbolic::Expr;
use crate::syntax::{read_answer, read_equation, Context, Mode};
use std::collections::BTreeMap;
use std::sync::Arc;

/// How many sets of random values of all the constants the equation is
/// checked with. Besides these, each constant is also drawn alone (the others
/// 0; see [`PreparedGeneral::check`]).
const DRAWS: usize = 3;
/// Points per draw.
const POINTS: usize = 16;

fn number(e: &Expr) -> Option<f64> {
    eval_real(e, &Default::default())
        .ok()
        .filter(|v| v.is_finite())
}

/// The refusal of an answer read as `interpreted`.
fn refusal(reason: &Complexity, interpreted: &str) -> Outcome {
    Outcome {
        interpreted: Some(interpreted.to_string()),
        ..Outcome::too_complex(reason)
    }
}

/// Checks `answer` as the general solution of `equation`. Symbols of the
/// equation without a value in `params` are drawn from [1, 10]; `seed`
/// names the check. The same as [`PreparedGeneral::prepare`] and then
/// [`PreparedGeneral::check`].
pub fn check_general(
    equation: &str,
    params: &[(String, String)],
    answer: &str,
    tolerance: f64,
    seed: &[&str],
) -> Result<Outcome, PrepareError> {
    PreparedGeneral::prepare(equation, params, seed)?.check(answer, tolerance)
}

/// What every general-solution answer to one equation is checked against:
/// the equation solved once (its coefficients, its time scales and the values
/// of its letters), so that each answer pays only for its own reading,
/// derivatives and evaluation.
#[derive(Debug)]
pub struct PreparedGeneral {
    /// Every letter's value as typed: the given `params`, then the drawn ones.
    values: BTreeMap<String, Expr>,
    /// The dependent variable's name (`x`, `y`, `θ`).
    dependent: String,
    /// Whether the equation is nonlinear and was linearised near 0.
    linearised: bool,
    /// The coefficients of m x'' + c x' + k x = 0.
    mck: (f64, f64, f64),
    /// The form of the characteristic roots, named by its regime (see
    /// [`crate::ode::Solution::regime`]): what a pair of independent terms
    /// looks like for this equation.
    regime: Option<Regime>,
    /// The characteristic roots, the time scales and the horizon.
    roots: Vec<num_complex::Complex64>,
    scales: Vec<f64>,
    end: f64,
    /// The generator after the letters' draws: each check starts from a copy,
    /// so every answer meets the same constants and points.
    rng: Rng,
    /// The answers' derivatives, compiled once per template; shared by the
    /// references of every general part, for every draw
    /// ([`PreparedGeneral::share_templates`]).
    shapes: Arc<Shapes>,
}

impl PreparedGeneral {
    /// Reads and solves `equation` with `params`; letters without a value are
    /// drawn from [1, 10] by a generator seeded by `seed`.
    pub fn prepare(
        equation: &str,
        params: &[(String, String)],
        seed: &[&str],
    ) -> Result<PreparedGeneral, PrepareError> {
        Self::prepare_with(equation, params, seed, &RecentSolves::none())
    }

    /// [`PreparedGeneral::prepare`], solving through `solves`.
    pub fn prepare_with(
        equation: &str,
        params: &[(String, String)],
        seed: &[&str],
        solves: &RecentSolves,
    ) -> Result<PreparedGeneral, PrepareError> {
        let parse_error = |what: &str, text: &str, error| PrepareError::Parse {
            what: what.to_string(),
            text: text.to_string(),
            error,
        };
        let read = read_equation(equation, &Context::open(Mode::Equation))
            .map_err(|e| parse_error("the equation", equation, e))?;
        let mut rng = Rng::new(seed_of(seed));
        let mut all: Vec<(String, String)> = params.to_vec();
        let mut letters = read.value.lhs.symbols();
        letters.extend(read.value.rhs.symbols());
        letters.remove("t");
        for name in &letters {
            if !all.iter().any(|(n, _)| n == name) {
                all.push((name.clone(), draw_value(&mut rng, 1.0, 10.0).0));
            }
        }
        let solution = solves
            .solve_text(equation, None, None, &all)
            .map_err(|e| match e {
                SolveError::Parse { what, text, error } => parse_error(&what, &text, error),
                SolveError::Ode(e) => PrepareError::Solve(e.to_string()),
            })?;
        let (Some(m), Some(c), Some(k)) = (
            number(&solution.form.m),
            number(&solution.form.c),
            number(&solution.form.k),
        ) else {
            return Err(PrepareError::Invalid(
                "the coefficients must be numbers; give symbols values".to_string(),
            ));
        };
        let mut values: BTreeMap<String, Expr> = BTreeMap::new();
        for (name, text) in &all {
            if let Ok(r) = crate::syntax::read_expression(text, &Context::open(Mode::Expression)) {
                values.insert(name.clone(), r.value);
            }
        }
        let (roots, scales, end) = motion_span(&solution);
        Ok(PreparedGeneral {
            values,
            dependent: solution.form.dependent.clone(),
            linearised: !solution.form.linearised.is_empty(),
            mck: (m, c, k),
            regime: solution.regime,
            roots,
            scales,
            end,
            rng,
            shapes: Arc::default(),
        })
    }

    /// The reference for one student's draw of a class with variants, from the
    /// part's equation solved in the drawn letters (see
    /// [`crate::check::letters`]): the same as [`PreparedGeneral::prepare`]
    /// with the drawn values among `params` gives, without solving. `None`
    /// when the letters leave that draw to the solve of its numbers.
    pub fn from_letters(
        letters: &SolvedInLetters,
        values: &BTreeMap<String, Expr>,
        seed: &[&str],
    ) -> Option<PreparedGeneral> {
        let decided = letters.decide(values)?;
        let [m, c, k] = decided.coefficients;
        let roots = decided.roots.to_vec();
        let scales = time_scales(&roots);
        let end = horizon(&scales, &roots);
        Some(PreparedGeneral {
            values: letters.fixed(values),
            dependent: letters.dependent.clone(),
            linearised: letters.linearised,
            mck: (m, c, k),
            regime: Some(decided.regime),
            roots,
            scales,
            end,
            // Every letter has a value: nothing is drawn from it.
            rng: Rng::new(seed_of(seed)),
            shapes: Arc::default(),
        })
    }

    /// Uses `shapes` for its answers' templates from now on. A template's
    /// programs depend only on the template (its constants are its own
    /// symbols, the equation's letters are substituted before it is taken)
    /// and the budget; the coefficients and times of a draw enter only at
    /// evaluation, so every general part's references may share one store.
    pub(crate) fn share_templates(&mut self, shapes: &Arc<Shapes>) {
        self.shapes = Arc::clone(shapes);
    }

    /// Its template store, for others to share.
    pub(crate) fn templates(&self) -> &Arc<Shapes> {
        &self.shapes
    }

    /// Checks one answer, right when it solves the equation to `tolerance`
    /// (relative) for every value of its constants and reaches every initial
    /// state.
    pub fn check(&self, answer: &str, tolerance: f64) -> Result<Outcome, PrepareError> {
        let (m, c, k) = self.mck;
        let (roots, scales, end) = (&self.roots, &self.scales, self.end);
        let mut rng = self.rng.clone();
        if answer.trim().is_empty() {
            return Ok(Outcome::empty());
        }
        // The answer may use the equation's letters (their values are
        // substituted) and any other names as its arbitrary constants.
        let mut ctx = Context::open(Mode::Answer);
        ctx.dependent = self.dependent.clone();
        let reading = match read_answer(answer, &ctx) {
            Ok(r) => r,
            Err(e) => return Ok(Outcome::unparsed(answer, &e)),
        };
        let e = reading.value.substitute(&self.values);
        let interpreted = ascii(&reading.value);
        let constants: Vec<String> = e.symbols().into_iter().filter(|s| s != "t").collect();
        let mut variables: Vec<&str> = vec!["t"];
        variables.extend(constants.iter().map(String::as_str));
        // Differentiating and compiling the answer (and its partial derivatives
        // by its constants) share one work budget; past it the answer is refused
        // as too complex, like a function answer. The work is done once per
        // template (the answer with its numbers as slots; see
        // `function/shapes.rs`) and charged to every answer of that template.
        let budget = Budget::answer();
        if let Err(refused) = gate(&e, &ANSWER_LIMITS) {
            return Ok(refusal(&refused.reason, &interpreted));
        }
        // The complex form C1 e^((−b+iα)t) + C2 e^((−b−iα)t): `i` would be
        // read as a third constant and the residual judged in real numbers.
        // The part asks for the real form, which Euler's formula gives.
        if constants.iter().any(|c| c == "i" || c == "j") {
            let mut outcome = Outcome {
                correct: false,
                score: 0.0,
                interpreted: Some(interpreted.clone()),
                feedback: vec![Feedback::ComplexGeneral],
                checks: vec![read_as(&interpreted)],
                too_complex: None,
            };
            outcome.warn(&reading.warnings);
            return Ok(outcome);
        }
        let constants_ok = constants.len() >= 2;
        let shaped = template(&e);
        let partials: &[&str] = if constants_ok { &variables[1..] } else { &[] };
        let programs = match self.shapes.programs(
            &shaped.expr,
            shaped.numbers.len(),
            &variables,
            partials,
            &budget,
        ) {
            Ok(p) => p,
            Err(Failure::TooComplex(refused)) => return Ok(refusal(&refused.reason, &interpreted)),
            Err(Failure::Unbound(name)) => return Err(PrepareError::Invalid(name)),
        };
        if budget.charge(programs.work).is_err() {
            return Ok(refusal(
                &budget.exhausted(Stage::Compiling).reason,
                &interpreted,
            ));
        }
        let evaluations =
            ((DRAWS + constants.len()) * (POINTS + BEYOND)) as u64 * programs.motion.len() as u64;
        if budget.charge(evaluations).is_err() {
            return Ok(refusal(
                &budget.exhausted(Stage::Evaluating).reason,
                &interpreted,
            ));
        }

        let mut checks = vec![read_as(&interpreted)];
        checks.push(Check {
            kind: CheckKind::Constants,
            passed: constants_ok,
            finding: Finding::Constants {
                names: constants.clone(),
            },
        });
        // The equation, for several values of the constants. The arguments are
        // t, the constants, then the answer's numbers for the template's slots.
        //
        // First DRAWS draws of every constant at random, then one draw per
        // constant with that constant alone nonzero (a "one-hot" draw). The
        // residual is relative to the largest terms of the draw's motion, so
        // when the roots are far apart a random draw sees mostly the fast
        // mode: a slow root 5.6% off (`C1 e^(-28.545t) + C2 e^(-0.43t)` for
        // x'' + 29x' + 13x = 0) left a residual below the tolerance of the
        // fast mode's terms, and passed. Drawn alone, each term must satisfy the equation on its own
        // scale. A right general solution solves the equation for every value
        // of its constants, 0 among them, so the one-hot draws cannot fail it
        // (a constant that enters nonlinearly, R e^(-t/2) cos(√7 t/2 − φ),
        // gives x ≡ 0 or a motion of the family; both solve it). Per-point
        // normalisation by |m x''| + |c x'| + |k x| was set aside: an
        // undamped motion's x and x'' pass through zero together, 0/0 there.
        let mut worst: f64 = 0.0;
        let mut args = vec![0.0; variables.len()];
        args.extend_from_slice(&shaped.numbers);
        let mut scratch = programs.motion.new_stack();
        let mut at = [f64::NAN; 3];
        // The rank is taken at the last random draw's constants: a one-hot
        // draw's zeros are where a constant entering nonlinearly (R and φ
        // of R cos(αt − φ)) loses a direction.
        let mut rank_args = args.clone();
        // The constants whose draw alone fails: their terms do not solve the
        // equation (`t²e^(−t)` of `C1 e^(−t) + C2 t² e^(−t)`), which the
        // feedback names.
        let mut failing_alone: Vec<usize> = Vec::new();
        for draw in 0..DRAWS + constants.len() {
            let alone = draw.checked_sub(DRAWS);
            for (i, slot) in args.iter_mut().take(variables.len()).skip(1).enumerate() {
                let v = rng.range(0.5, 2.0);
                let v = if rng.unit() < 0.5 { -v } else { v };
                *slot = match alone {
                    Some(j) if j != i => 0.0,
                    _ => v,
                };
            }
            if alone.is_none() {
                rank_args.clone_from(&args);
            }
            let times = sample_times(scales, end, POINTS, &mut rng);
            // A constant the answer cannot take as 0 (`C1 e^(-t) + e^(-3t)/C2`)
            // leaves its one-hot draws undefined at t = 0: no motion to judge,
            // and the random draws judge the answer.
            if alone.is_some() {
                args[0] = 0.0;
                programs.motion.eval_all_with(&args, &mut scratch, &mut at);
                if at.iter().any(|v| !v.is_finite()) {
                    continue;
                }
            }
            let mut size: f64 = 0.0;
            let mut largest: f64 = 0.0;
            for t in times {
                args[0] = t;
                programs.motion.eval_all_with(&args, &mut scratch, &mut at);
                let [cc, b, a] = at;
                let residual = m * a + c * b + k * cc;
                // As for x(t) answers (`function::facts`): a residual that is
                // not a finite number fails the answer, and only finite ones
                // measure the size. Taking the size of the infinite terms too
                // made the relative residual ∞/∞ = NaN, which `max` below
                // ignored: `C1 e^(-2t) + C2 e^(2t)` for x'' + 100x' + x = 0
                // overflowed within the horizon and passed. A right answer
                // whose factors overflow a double while their product does
                // not (`e^(-50t) cosh(49.99t)` far out) is evaluated in the
                // extended range (`symbolic::scaled`) and stays finite
                // (tests/check_general.rs holds both). Past the horizon the
                // loop below still stops at the first value it cannot judge.
                if !residual.is_finite() {
                    largest = f64::INFINITY;
                    continue;
                }
                size = size.max((m * a).abs() + (c * b).abs() + (k * cc).abs());
                largest = largest.max(residual.abs());
            }
            let mut relative = if size > 0.0 { largest / size } else { largest };
            // Past the horizon, where a growing term too small to see over
            // it shows (see `beyond_horizon`); only ever to fail an answer.
            if relative <= tolerance {
                let far = residual_past_horizon([m, c, k], end, size, tolerance, |t| {
                    args[0] = t;
                    programs
                        .motion
                        .eval_all_plain(&args, &mut scratch, &mut at)
                        .then_some(at)
                });
                if let Some((far, _)) = far {
                    relative = far;
                }
            }
            if let Some(j) = alone {
                if relative.is_nan() || relative > tolerance {
                    failing_alone.push(j);
                }
            }
            worst = worst.max(relative);
        }
        let ode_ok = worst <= tolerance;
        checks.push(Check {
            kind: CheckKind::Equation {
                linearised: self.linearised,
            },
            passed: ode_ok,
            finding: Finding::Residual {
                relative: worst,
                at: None,
                general: true,
            },
        });
        // Every initial state is reachable: rank 2 of ∂(x(0), x'(0))/∂(constants).
        let mut rank_ok = false;
        // Whether the answer is affine in two constants whose columns are
        // independent there.
        let mut affine_pair = false;
        if constants_ok {
            rank_args[0] = 0.0;
            let mut by_name = vec![f64::NAN; 2 * constants.len()];
            programs
                .partials
                .eval_all_with(&rank_args, &mut scratch, &mut by_name);
            let columns: Vec<(f64, f64)> = by_name.chunks(2).map(|c| (c[0], c[1])).collect();
            for i in 0..columns.len() {
                for j in i + 1..columns.len() {
                    let (a, b) = (columns[i], columns[j]);
                    let det = a.0 * b.1 - a.1 * b.0;
                    let scale = (a.0.hypot(a.1)) * (b.0.hypot(b.1));
                    if scale > 0.0 && (det / scale).abs() > 1e-6 {
                        rank_ok = true;
                        // Asked only of an answer that solves the equation
                        // (any other is wrong already), once one pair does.
                        affine_pair = affine_pair
                            || (ode_ok
                                && e.is_affine_in(&[constants[i].as_str(), constants[j].as_str()]));
                    }
                }
            }
        }
        // Rank 2 at one point proves every state reached when the answer is
        // affine in two constants whose columns are independent there: with
        // the others held, its map of those two is affine of rank 2, onto
        // (for two constants: the answer is affine in both; `(C1² − C3)
        // e^(−t) + C2 e^(−2t)` is affine in C2 and C3). Any other answer,
        // once it solves the equation with rank 2, is searched for constants
        // that give each of a fixed set of states (`reach`): `C1² e^(−t) +
        // C2 e^(−2t)` has rank 2 wherever C1 ≠ 0 and never gives a negative
        // multiple of e^(−t). The affine answers, the common ones, pay
        // nothing more.
        let mut tried = None;
        let mut missed = None;
        if ode_ok && rank_ok && !affine_pair {
            let rate = reach::rate(k / m);
            let targets = reach::targets(roots, rate);
            let n = constants.len();
            let starts = reach::starts(&rank_args[1..=n]);
            let mut at_zero = AtZero {
                programs: &programs,
                args: rank_args.clone(),
                scratch: programs.motion.new_stack(),
                budget: &budget,
                partials: vec![f64::NAN; 2 * n],
            };
            at_zero.args[0] = 0.0;
            match reach::search(&mut at_zero, &starts, &targets, rate) {
                Searched::Reached { tried: count } => tried = Some(count),
                Searched::Missed {
                    state,
                    tried: count,
                } => {
                    tried = Some(count);
                    missed = Some(state);
                }
                Searched::OutOfWork => {
                    return Ok(refusal(
                        &budget.exhausted(Stage::Evaluating).reason,
                        &interpreted,
                    ))
                }
            }
        }
        let reach_ok = rank_ok && missed.is_none();
        checks.push(Check {
            kind: CheckKind::General,
            passed: reach_ok,
            finding: Finding::Reach {
                reached: reach_ok,
                tried,
                missed,
            },
        });
        let correct = ode_ok && reach_ok;
        let mut feedback = Vec::new();
        let listed: Vec<(f64, f64)> = roots.iter().map(|z| (z.re, z.im.abs())).collect();
        if correct {
            feedback.push(Feedback::CorrectGeneral);
        } else {
            if !ode_ok {
                feedback.push(Feedback::NotAGeneralSolution {
                    roots: Secret(listed.clone()),
                });
                // Which term fails, when some do alone and others do not
                // (when every one fails, the line above says all there is).
                if failing_alone.len() < constants.len() {
                    for &j in &failing_alone {
                        let name = &constants[j];
                        feedback.push(Feedback::FailingTerm {
                            constant: name.clone(),
                            term: term_of(&reading.value, name, &constants).map(|t| ascii(&t)),
                        });
                    }
                }
            }
            if !constants_ok {
                let letters: Vec<String> = reading
                    .value
                    .symbols()
                    .into_iter()
                    .filter(|s| self.values.contains_key(s.as_str()))
                    .map(|s| s.to_string())
                    .collect();
                feedback.push(Feedback::TooFewConstants {
                    found: constants.len(),
                    letters,
                });
            } else if !rank_ok && ode_ok {
                // Only for an answer that solves the equation: then the terms
                // are solutions, and rank 1 means they are multiples of one
                // another. An answer that fails the equation may lose the rank
                // otherwise (`t²e^(−t)` is 0 with its derivative at t = 0).
                feedback.push(Feedback::DependentTerms {
                    regime: self.regime,
                    roots: Secret(listed),
                });
            } else if let Some(state) = missed {
                feedback.push(Feedback::Unreachable {
                    constants: constants.clone(),
                    dependent: self.dependent.clone(),
                    missed: state,
                    // With two constants, one that enters only as C1² is a
                    // coordinate of the answer's map that is never negative;
                    // with more, another constant may make up for it, and
                    // naming it would point at the wrong term.
                    restricted: if constants.len() == 2 {
                        reach::restrictions(&e, &constants)
                    } else {
                        Vec::new()
                    },
                });
            }
        }
        let mut outcome = Outcome {
            correct,
            score: if correct { 1.0 } else { 0.0 },
            interpreted: Some(interpreted),
            feedback,
            checks,
            too_complex: None,
        };
        outcome.warn(&reading.warnings);
        Ok(outcome)
    }
}

/// An answer at t = 0 as a function of its constants, for the search of
/// `reach`: each evaluation is charged to the answer's budget.
struct AtZero<'a> {
    programs: &'a Programs,
    /// t = 0, the constants, then the template's numbers.
    args: Vec<f64>,
    scratch: Scratch,
    budget: &'a Budget,
    /// ∂x/∂cᵢ, ∂x'/∂cᵢ for each constant, in that order.
    partials: Vec<f64>,
}

impl AtZero<'_> {
    fn set(&mut self, c: &[f64]) {
        if let Some(slots) = self.args.get_mut(1..=c.len()) {
            slots.copy_from_slice(c);
        }
    }
}

impl StateMap for AtZero<'_> {
    fn state(&mut self, c: &[f64]) -> Option<[f64; 2]> {
        self.budget.charge(self.programs.motion.len() as u64).ok()?;
        self.set(c);
        let mut at = [f64::NAN; 3];
        self.programs
            .motion
            .eval_all_with(&self.args, &mut self.scratch, &mut at);
        Some([at[0], at[1]])
    }

    fn columns(&mut self, c: &[f64], out: &mut Vec<[f64; 2]>) -> Option<()> {
        self.budget
            .charge(self.programs.partials.len() as u64)
            .ok()?;
        self.set(c);
        self.programs
            .partials
            .eval_all_with(&self.args, &mut self.scratch, &mut self.partials);
        out.clear();
        out.extend(self.partials.chunks(2).map(|p| [p[0], p[1]]));
        Some(())
    }
}

/// The term of `answer`, a sum, that holds the constant `name` and no other
/// of `constants` (`C2*t^2*exp(-t)` of `C1*exp(-t) + C2*t^2*exp(-t)`), or
/// the sum of such terms; `None` when the answer is no sum or the constant
/// is in a term with another (`(C1 + C2 t)·e^(−t)`).
fn term_of(answer: &Expr, name: &str, constants: &[String]) -> Option<Expr> {
    let Expr::Add(terms) = answer else {
        return None;
    };
    let mut own = Vec::new();
    for term in terms {
        let symbols = term.symbols();
        if !symbols.contains(name) {
            continue;
        }
        if constants
            .iter()
            .any(|c| c != name && symbols.contains(c.as_str()))
        {
            return None;
        }
        own.push(term.clone());
    }
    match own.len() {
        0 => None,
        1 => own.pop(),
        _ => Some(Expr::Add(own)),
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::check::letters::SolvedInLetters;

    /// A student's reference from the letters is the one the solve of the
    /// student's numbers prepares, and grades answers the same.
    #[test]
    fn a_reference_from_the_letters_is_the_one_solving_the_numbers_gives() {
        let equation = "m*x'' + c*x' + k*x = 0";
        let letters =
            SolvedInLetters::new(equation, None, &BTreeMap::new(), &["m", "c", "k"]).unwrap();
        let seed = ["exercise", "general"];
        for (m, c, k, answers) in [
            (
                "2",
                "8",
                "6",
                ["C1*exp(-t) + C2*exp(-3t)", "A*exp(-t) + B*exp(-2t)"],
            ),
            ("1", "4", "4", ["(C1 + C2*t)*exp(-2t)", "C1*exp(-2t)"]),
            (
                "5/2",
                "3",
                "40",
                ["exp(-3t/5)*(A*cos(3.95t) + B*sin(3.95t))", "A*cos(4t)"],
            ),
        ] {
            let drawn: BTreeMap<String, Expr> = [("m", m), ("c", c), ("k", k)]
                .into_iter()
                .map(|(n, v)| {
                    let value = crate::syntax::read_expression(v, &Context::open(Mode::Expression));
                    (n.to_string(), value.unwrap().value)
                })
                .collect();
            let params: Vec<(String, String)> =
                drawn.iter().map(|(n, v)| (n.clone(), ascii(v))).collect();
            let solved = PreparedGeneral::prepare(equation, &params, &seed).unwrap();
            let bound = PreparedGeneral::from_letters(&letters, &drawn, &seed).unwrap();
            assert_eq!(solved.values, bound.values);
            assert_eq!(solved.dependent, bound.dependent);
            assert_eq!(solved.mck, bound.mck);
            assert_eq!(solved.roots, bound.roots);
            assert_eq!(
                (solved.scales.clone(), solved.end),
                (bound.scales.clone(), bound.end)
            );
            for answer in answers {
                assert_eq!(
                    solved.check(answer, 1e-3).unwrap(),
                    bound.check(answer, 1e-3).unwrap(),
                    "{answer} with m = {m}, c = {c}, k = {k}"
                );
            }
        }
    }
}
