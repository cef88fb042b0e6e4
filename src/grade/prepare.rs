//! From an exercise file's parts to references ready to grade against: each
//! function part solved and compiled, each number evaluated, each regime
//! decided, once per part (and, for an exercise with a `[draw]`, once per
//! distinct draw of the names the part reads: see [`super::variant`]). A
//! reference that fails to prepare is an error naming the file, the line and
//! the key.

use super::exercise::{Exercise, ExerciseError, PartSpec};
use super::variant::{Drawer, Variants};
use crate::check::equation::PreparedEquation;
use crate::check::formula::PreparedFormula;
use crate::check::function::shapes::Shapes;
use crate::check::function::{FunctionSpec, PreparedFunction};
use crate::check::general::PreparedGeneral;
use crate::check::letters::SolvedInLetters;
use crate::check::number::{check_number_spec, MissingUnit, NumberSpec};
use crate::check::regime::check_regime;
use crate::check::roots::PreparedRoots;
use crate::check::{Feedback, FeedbackPolicy, Outcome, PrepareError};
use crate::ode::{RecentSolves, Regime, SolveError};
use crate::symbolic::eval::{evaluate, Bindings, Value};
use crate::symbolic::print::{ascii, unicode};
use crate::symbolic::Expr;
use crate::syntax::{read_expression, Context, Mode};
use std::collections::BTreeMap;
use std::sync::Arc;

/// A part's reference, ready to check answers against.
pub enum Reference {
    /// x(t).
    Function(PreparedFunction),
    /// A formula in variables.
    Formula(PreparedFormula),
    /// A number.
    Number {
        /// The value.
        expected: f64,
        /// The relative tolerance.
        tolerance: f64,
        /// The unit, if any.
        unit: Option<String>,
        /// The asked quantity's name, if the part gives one.
        symbol: Option<String>,
        /// What a number without a unit means.
        missing_unit: MissingUnit,
    },
    /// A general solution of an equation.
    General {
        /// The equation, solved once.
        prepared: PreparedGeneral,
        /// The residual tolerance.
        tolerance: f64,
    },
    /// The characteristic roots.
    Roots(PreparedRoots),
    /// An equation up to a factor.
    Equation(PreparedEquation),
    /// A regime.
    Regime {
        /// The regimes accepted: the decided one first, and for decimal input
        /// on the boundary also the one of the numbers exactly as typed.
        accepted: Vec<Regime>,
        /// c² and 4mk of the equation (Unicode), for feedback under the
        /// `full` policy.
        sides: Option<(String, String)>,
    },
}

/// A part with its reference.
pub struct PreparedPart {
    /// The part id.
    pub id: String,
    /// Points it is worth.
    pub points: f64,
    /// How much feedback its students see.
    pub policy: FeedbackPolicy,
    /// The reference.
    pub reference: Reference,
}

/// An exercise with every part prepared.
pub struct PreparedExercise {
    /// The exercise id.
    pub id: String,
    /// The parts, in file order. For an exercise with a `[draw]` these are prepared
    /// for the draw of the empty student id (a specimen that checks the references
    /// when the file loads); each student is graded against their own draw through
    /// [`PreparedExercise::variants`].
    pub parts: Vec<PreparedPart>,
    /// The per-student versions, for an exercise with a `[draw]`.
    pub variants: Option<Variants>,
}

impl PreparedExercise {
    /// The part with `id`.
    pub fn part(&self, id: &str) -> Option<&PreparedPart> {
        self.parts.iter().find(|p| p.id == id)
    }
}

fn failure(exercise: &Exercise, part: &str, key: &str, error: PrepareError) -> ExerciseError {
    let message = match &error {
        PrepareError::Parse { what, text, error } => {
            format!("{what} `{text}` does not parse: {error}")
        }
        other => other.to_string(),
    };
    exercise.expression_error(part, key, &message)
}

/// `model = "pendulum"` on an equation that is not one, at the line of
/// `model` (located as [`Exercise::expression_error`] locates a key).
fn not_a_pendulum(exercise: &Exercise, part: &str, error: &crate::ode::OdeError) -> ExerciseError {
    match exercise.expression_error(part, "model", "") {
        ExerciseError::BadExpression {
            file, line, scope, ..
        } => ExerciseError::BadChoice {
            file,
            line,
            scope,
            key: "model".to_string(),
            value: "pendulum".to_string(),
            suggestion: None,
            choices: format!("\"spring\" (the default), as {error}"),
        },
        other => other,
    }
}

/// The key whose expression is to blame for a failure, for the line number.
fn blamed_key(error: &PrepareError, default: &str) -> String {
    match error {
        PrepareError::Parse { what, .. } if what.contains("x0") => "x0".to_string(),
        PrepareError::Parse { what, .. } if what.contains("v0") => "v0".to_string(),
        PrepareError::Parse { what, .. } if what.contains("param") => "params".to_string(),
        PrepareError::Invalid(why) if why.starts_with("x0 = ") => "x0".to_string(),
        PrepareError::Invalid(why) if why.starts_with("v0 = ") => "v0".to_string(),
        _ => default.to_string(),
    }
}

/// How many solves the preparation of one exercise keeps for its next parts
/// (see [`RecentSolves`]): enough for the parts of a few draws being prepared at
/// once on every thread.
pub const RECENT_SOLVES: usize = 64;

/// Prepares every part of `exercise` (for an exercise with a `[draw]`, the
/// specimen draw's parts and the means to prepare any student's).
pub fn prepare(exercise: &Exercise) -> Result<PreparedExercise, ExerciseError> {
    let drawer = match &exercise.draw {
        Some(_) => Some(Drawer::new(exercise)?),
        None => None,
    };
    let values = drawer
        .as_ref()
        .map(|d| d.draw("").map())
        .unwrap_or_default();
    let mut parts = Vec::with_capacity(exercise.parts.len());
    let solves = RecentSolves::new(RECENT_SOLVES);
    for index in 0..exercise.parts.len() {
        parts.push(prepare_part_with(exercise, index, &values, &solves)?);
    }
    Ok(PreparedExercise {
        id: exercise.id.clone(),
        parts,
        variants: drawer.map(|d| Variants::new(exercise.clone(), d)),
    })
}

/// The drawn values as `params` entries (exact text, re-readable), after the
/// part's own.
fn with_drawn(
    params: &BTreeMap<String, String>,
    values: &BTreeMap<String, Expr>,
) -> BTreeMap<String, String> {
    let mut all = params.clone();
    for (name, value) in values {
        all.entry(name.clone()).or_insert_with(|| ascii(value));
    }
    all
}

/// Prepares part `index` of `exercise` with the drawn `values` (empty for an
/// exercise without a draw).
pub fn prepare_part(
    exercise: &Exercise,
    index: usize,
    values: &BTreeMap<String, Expr>,
) -> Result<PreparedPart, ExerciseError> {
    prepare_part_with(exercise, index, values, &RecentSolves::none())
}

/// [`prepare_part`], solving through `solves`: the parts of one draw that read
/// the same equation solve it once between them.
pub fn prepare_part_with(
    exercise: &Exercise,
    index: usize,
    values: &BTreeMap<String, Expr>,
    solves: &RecentSolves,
) -> Result<PreparedPart, ExerciseError> {
    prepare_part_drawn(exercise, index, values, solves, None)
}

/// [`prepare_part_with`] for one student's draw, a function part's reference
/// bound from its equation solved in the drawn `letters` when they are given
/// (see [`SolvedInLetters`]).
pub fn prepare_part_drawn(
    exercise: &Exercise,
    index: usize,
    values: &BTreeMap<String, Expr>,
    solves: &RecentSolves,
    letters: Option<&SolvedInLetters>,
) -> Result<PreparedPart, ExerciseError> {
    let part = &exercise.parts[index];
    let tolerance = part.tolerance_or_default();
    let seed = [exercise.id.as_str(), part.id.as_str()];
    let reference = match &part.spec {
        PartSpec::Function {
            equation,
            x0,
            v0,
            answer,
            params,
            variables,
            until,
            partial_credit,
            // What the equation models words the key's steps only: the
            // reference the grader compares against is the same. It is
            // checked here, when the file loads, rather than in the key.
            model,
        } => {
            if let (crate::ode::Model::Pendulum, Some(equation)) = (model, equation) {
                let all: Vec<(String, String)> = with_drawn(params, values).into_iter().collect();
                if let Err(crate::ode::SolveError::Ode(
                    e @ crate::ode::OdeError::NotAPendulum { .. },
                )) = crate::ode::solve_text_as(
                    equation,
                    x0.as_deref(),
                    v0.as_deref(),
                    &all,
                    crate::ode::Model::Pendulum,
                ) {
                    return Err(not_a_pendulum(exercise, &part.id, &e));
                }
            }
            // The part's own params first: a draw the letters cover reads
            // no others (and writing the drawn values out as params is a
            // tenth of preparing it).
            let mut spec = FunctionSpec {
                equation: equation.clone(),
                x0: x0.clone(),
                v0: v0.clone(),
                answer: answer.clone(),
                params: params.clone(),
                variables: variables.clone(),
                until: *until,
                tolerance,
                partial_credit: *partial_credit,
            };
            let key = if answer.is_some() {
                "answer"
            } else {
                "equation"
            };
            let bound = letters.and_then(|l| PreparedFunction::bound(&spec, &seed, l, values));
            let prepared = match bound {
                Some(prepared) => Ok(prepared),
                None => {
                    spec.params = with_drawn(params, values);
                    PreparedFunction::prepare(&spec, &seed)
                }
            }
            .map_err(|e| failure(exercise, &part.id, &blamed_key(&e, key), e))?;
            Reference::Function(prepared)
        }
        PartSpec::Formula {
            answer,
            variables,
            require,
        } => {
            let prepared = PreparedFormula::prepare_with(
                answer,
                variables,
                require.as_deref(),
                tolerance,
                &seed,
                values,
            )
            .map_err(|e| {
                let key = if matches!(&e, PrepareError::Parse { what, .. } if what.contains("constraint"))
                {
                    "require"
                } else {
                    "answer"
                };
                failure(exercise, &part.id, key, e)
            })?;
            Reference::Formula(prepared)
        }
        PartSpec::Number {
            answer,
            unit,
            symbol,
            missing_unit,
        } => {
            let expected = number_value_with(answer, values)
                .map_err(|e| failure(exercise, &part.id, "answer", e))?;
            Reference::Number {
                expected,
                tolerance,
                unit: unit.clone(),
                symbol: symbol.clone(),
                missing_unit: *missing_unit,
            }
        }
        PartSpec::Regime {
            equation,
            params,
            answer,
        } => {
            let (accepted, sides) = match (answer, equation) {
                (Some(name), _) => {
                    let regime = Regime::parse(name).ok_or_else(|| {
                        failure(
                            exercise,
                            &part.id,
                            "answer",
                            PrepareError::Invalid(format!("`{name}` is not a regime")),
                        )
                    })?;
                    (vec![regime], None)
                }
                (None, Some(equation)) => {
                    let decided = letters.and_then(|l| Some((l.decide(values)?, l)));
                    let (accepted, sides) = match decided {
                        // Decided from the letters (decimals within rounding
                        // of critical damping are left to the solve).
                        Some((decided, letters)) => {
                            (letters.accepted(&decided), letters.sides(values))
                        }
                        None => regime_with(equation, &with_drawn(params, values), solves)
                            .map_err(|e| {
                                failure(exercise, &part.id, &blamed_key(&e, "equation"), e)
                            })?,
                    };
                    (accepted, Some(sides))
                }
                (None, None) => {
                    return Err(failure(
                        exercise,
                        &part.id,
                        "equation",
                        PrepareError::Invalid(
                            "a regime part needs an equation or an answer".to_string(),
                        ),
                    ))
                }
            };
            Reference::Regime { accepted, sides }
        }
        PartSpec::General { equation, params } => {
            let from_letters =
                letters.and_then(|l| PreparedGeneral::from_letters(l, values, &seed));
            let prepared = match from_letters {
                Some(prepared) => prepared,
                None => {
                    let params: Vec<(String, String)> =
                        with_drawn(params, values).into_iter().collect();
                    // Solved once here, for every answer; a bad reference is found
                    // when the file loads.
                    PreparedGeneral::prepare_with(equation, &params, &seed, solves)
                        .map_err(|e| failure(exercise, &part.id, &blamed_key(&e, "equation"), e))?
                }
            };
            Reference::General {
                prepared,
                tolerance,
            }
        }
        PartSpec::Roots {
            equation,
            params,
            answer,
        } => {
            let prepared = match (equation, answer) {
                (Some(equation), _) => match letters.and_then(|l| l.decide(values)) {
                    Some(decided) => PreparedRoots::new(decided.roots, tolerance),
                    None => {
                        let params: Vec<(String, String)> =
                            with_drawn(params, values).into_iter().collect();
                        PreparedRoots::from_equation_with(equation, &params, tolerance, solves)
                            .map_err(|e| {
                                failure(exercise, &part.id, &blamed_key(&e, "equation"), e)
                            })?
                    }
                },
                (None, Some(answer)) => {
                    let substituted = substitute_text(answer, values);
                    PreparedRoots::from_answer(&substituted, tolerance)
                        .map_err(|e| failure(exercise, &part.id, "answer", e))?
                }
                (None, None) => {
                    return Err(failure(
                        exercise,
                        &part.id,
                        "equation",
                        PrepareError::Invalid(
                            "a roots part needs an equation or an answer".to_string(),
                        ),
                    ))
                }
            };
            Reference::Roots(prepared)
        }
        PartSpec::Equation { answer } => Reference::Equation(
            PreparedEquation::prepare(answer, values, tolerance, &seed)
                .map_err(|e| failure(exercise, &part.id, "answer", e))?,
        ),
    };
    Ok(PreparedPart {
        id: part.id.clone(),
        points: part.points,
        policy: part.feedback.or(exercise.feedback).unwrap_or_default(),
        reference,
    })
}

/// A list of roots with drawn values written in: each item read, the values
/// substituted, and printed back (the list's commas and `±` kept).
fn substitute_text(text: &str, values: &BTreeMap<String, Expr>) -> String {
    if values.is_empty() {
        return text.to_string();
    }
    let mut out = String::new();
    let mut item = String::new();
    let flush = |item: &mut String, out: &mut String| {
        let trimmed = item.trim();
        if !trimmed.is_empty() {
            let known: Vec<&str> = values
                .keys()
                .map(String::as_str)
                .chain(["i", "j"])
                .collect();
            match read_expression(trimmed, &Context::new(Mode::Expression, &known)) {
                Ok(r) => out.push_str(&format!("({})", ascii(&r.value.substitute(values)))),
                Err(_) => out.push_str(trimmed),
            }
        }
        item.clear();
    };
    for c in text.chars() {
        match c {
            ',' | ';' | '±' | '{' | '}' => {
                flush(&mut item, &mut out);
                out.push(c);
            }
            c => item.push(c),
        }
    }
    flush(&mut item, &mut out);
    out
}

/// The value of a number reference.
pub fn number_value(answer: &str) -> Result<f64, PrepareError> {
    number_value_with(answer, &BTreeMap::new())
}

/// The value of a number reference that may use drawn names.
pub fn number_value_with(
    answer: &str,
    values: &BTreeMap<String, Expr>,
) -> Result<f64, PrepareError> {
    let known: Vec<&str> = values.keys().map(String::as_str).collect();
    // A number part is read once per student's draw, with other values; the
    // reader keeps the reading.
    let e = read_expression(answer, &Context::new(Mode::Expression, &known))
        .map(|r| r.value)
        .map_err(|error| PrepareError::Parse {
            what: "the reference number".to_string(),
            text: answer.to_string(),
            error,
        })?
        .substitute(values);
    match evaluate(&e, &Bindings::new()) {
        Ok(Value::Real { value }) => Ok(value),
        _ => Err(PrepareError::Invalid(format!(
            "the reference `{answer}` is not a finite real number"
        ))),
    }
}

/// The regimes a regime part accepts for an equation (the decided one
/// first; see [`crate::ode::regime::Decision::accepted`]), with its c² and
/// 4mk (Unicode). An equation that cannot be solved, whose regime depends on
/// symbols, or that is not a damped oscillator (`x'' - x = 0`) has no regime
/// to ask for and is refused.
pub fn regime_of(
    equation: &str,
    params: &std::collections::BTreeMap<String, String>,
) -> Result<(Vec<Regime>, (String, String)), PrepareError> {
    regime_with(equation, params, &RecentSolves::none())
}

/// [`regime_of`], solving through `solves`.
fn regime_with(
    equation: &str,
    params: &std::collections::BTreeMap<String, String>,
    solves: &RecentSolves,
) -> Result<(Vec<Regime>, (String, String)), PrepareError> {
    let params: Vec<(String, String)> =
        params.iter().map(|(k, v)| (k.clone(), v.clone())).collect();
    let solution = solves
        .solve_text(equation, None, None, &params)
        .map_err(|e| match e {
            SolveError::Parse { what, text, error } => PrepareError::Parse { what, text, error },
            SolveError::Ode(e) => PrepareError::Solve(e.to_string()),
        })?;
    let motion = solution.motion.ok_or_else(|| {
        PrepareError::Invalid(format!(
            "the regime of `{equation}` depends on symbols; give them values"
        ))
    })?;
    let regime = motion.regime().ok_or_else(|| {
        PrepareError::Invalid(format!(
            "`{equation}` is not a damped oscillator ({}), so it has no damping regime to ask for",
            motion.words()
        ))
    })?;
    let q = &solution.q;
    Ok((
        solution.decision.accepted(regime),
        (unicode(&q.c_squared), unicode(&q.four_mk)),
    ))
}

/// Template stores for references to share (see
/// [`PreparedPart::share_templates`]): one per set of symbols for x(t) parts,
/// one for general solutions.
#[derive(Default)]
pub struct TemplatePool {
    functions: Vec<(Vec<String>, Arc<Shapes>)>,
    general: Option<Arc<Shapes>>,
}

impl PreparedPart {
    /// Uses the answer templates of the first reference in `pool` that may
    /// share them (an x(t) part's with the same symbols, a general solution's
    /// with any), or adds its own to the pool: an answer shape met in any part
    /// of any exercise, for any student's draw, is then derived once. The
    /// verdicts are those of separate stores: a template's programs depend only
    /// on the template, the variables and the budget.
    pub fn share_templates(&mut self, pool: &mut TemplatePool) {
        match &mut self.reference {
            Reference::Function(mine) => {
                let shared = pool
                    .functions
                    .iter()
                    .any(|(symbols, shapes)| mine.share_templates(symbols, shapes));
                if !shared {
                    let (symbols, shapes) = mine.templates();
                    pool.functions.push((symbols.to_vec(), Arc::clone(shapes)));
                }
            }
            Reference::General { prepared, .. } => match &pool.general {
                Some(shapes) => prepared.share_templates(shapes),
                None => pool.general = Some(Arc::clone(prepared.templates())),
            },
            _ => {}
        }
    }

    /// Checks one answer (without caching: see [`super::batch`] for that)
    /// at the points of `student`.
    pub fn check(&self, exercise: &str, student: &str, answer: &str) -> Outcome {
        if answer.trim().is_empty() {
            return Outcome::empty();
        }
        match &self.reference {
            Reference::Function(f) => match f.read(answer) {
                Ok(a) => f.check(&a, &[exercise, &self.id, student]),
                Err(e) => e.outcome(answer),
            },
            Reference::Formula(f) => f.check(answer),
            Reference::Number {
                expected,
                tolerance,
                unit,
                symbol,
                missing_unit,
            } => check_number_spec(
                answer,
                &NumberSpec {
                    expected: *expected,
                    tolerance: *tolerance,
                    unit: unit.as_deref(),
                    symbol: symbol.as_deref(),
                    missing_unit: *missing_unit,
                },
            ),
            Reference::Regime { accepted, sides } => check_regime(answer, accepted, sides.clone()),
            Reference::General {
                prepared,
                tolerance,
            } => match prepared.check(answer, *tolerance) {
                Ok(outcome) => outcome,
                Err(e) => Outcome {
                    correct: false,
                    score: 0.0,
                    interpreted: None,
                    feedback: vec![Feedback::RowError {
                        reason: format!("the reference cannot be prepared: {e}"),
                    }],
                    checks: Vec::new(),
                    too_complex: None,
                },
            },
            Reference::Roots(r) => r.check(answer),
            Reference::Equation(e) => e.check(answer),
        }
    }
}
