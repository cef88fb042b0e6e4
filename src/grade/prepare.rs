//! From an exercise file's parts to references ready to grade against: each
//! function part solved and compiled, each number evaluated, each regime
//! decided, once per part. A reference that fails to prepare is an error
//! naming the file, the line and the key.

use super::exercise::{Exercise, ExerciseError, PartSpec};
use crate::check::formula::PreparedFormula;
use crate::check::function::{FunctionSpec, PreparedFunction};
use crate::check::number::check_number;
use crate::check::regime::check_regime;
use crate::check::{FeedbackPolicy, Outcome, PrepareError};
use crate::ode::{solve_text, Regime, SolveError};
use crate::symbolic::eval::{evaluate, Bindings, Value};
use crate::symbolic::print::unicode;
use crate::syntax::{read_expression, Context, Mode};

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
    },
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
    /// The parts, in file order.
    pub parts: Vec<PreparedPart>,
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

/// The key whose expression is to blame for a failure, for the line number.
fn blamed_key(error: &PrepareError, default: &str) -> String {
    match error {
        PrepareError::Parse { what, .. } if what.contains("x0") => "x0".to_string(),
        PrepareError::Parse { what, .. } if what.contains("v0") => "v0".to_string(),
        PrepareError::Parse { what, .. } if what.contains("param") => "params".to_string(),
        _ => default.to_string(),
    }
}

/// Prepares every part of `exercise`.
pub fn prepare(exercise: &Exercise) -> Result<PreparedExercise, ExerciseError> {
    let mut parts = Vec::with_capacity(exercise.parts.len());
    for part in &exercise.parts {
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
            } => {
                let spec = FunctionSpec {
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
                let prepared = PreparedFunction::prepare(&spec, &seed)
                    .map_err(|e| failure(exercise, &part.id, &blamed_key(&e, key), e))?;
                Reference::Function(prepared)
            }
            PartSpec::Formula {
                answer,
                variables,
                require,
            } => {
                let prepared = PreparedFormula::prepare(answer, variables, require.as_deref(), tolerance, &seed)
                    .map_err(|e| {
                        let key = if matches!(&e, PrepareError::Parse { what, .. } if what.contains("constraint")) {
                            "require"
                        } else {
                            "answer"
                        };
                        failure(exercise, &part.id, key, e)
                    })?;
                Reference::Formula(prepared)
            }
            PartSpec::Number { answer, unit } => {
                let expected =
                    number_value(answer).map_err(|e| failure(exercise, &part.id, "answer", e))?;
                Reference::Number {
                    expected,
                    tolerance,
                    unit: unit.clone(),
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
                        let (accepted, sides) = regime_of(equation, params).map_err(|e| {
                            failure(exercise, &part.id, &blamed_key(&e, "equation"), e)
                        })?;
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
        };
        parts.push(PreparedPart {
            id: part.id.clone(),
            points: part.points,
            policy: part.feedback.or(exercise.feedback).unwrap_or_default(),
            reference,
        });
    }
    Ok(PreparedExercise {
        id: exercise.id.clone(),
        parts,
    })
}

/// The value of a number reference.
pub fn number_value(answer: &str) -> Result<f64, PrepareError> {
    let e = read_expression(answer, &Context::new(Mode::Expression, &[]))
        .map_err(|error| PrepareError::Parse {
            what: "the reference number".to_string(),
            text: answer.to_string(),
            error,
        })?
        .value;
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
    let params: Vec<(String, String)> =
        params.iter().map(|(k, v)| (k.clone(), v.clone())).collect();
    let solution = solve_text(equation, None, None, &params).map_err(|e| match e {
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

impl PreparedPart {
    /// Checks one answer (without caching: see [`super::batch`] for that)
    /// at the points of `student`.
    pub fn check(&self, exercise: &str, student: &str, answer: &str) -> Outcome {
        if answer.trim().is_empty() {
            return Outcome::empty();
        }
        match &self.reference {
            Reference::Function(f) => match f.read(answer) {
                Ok(a) => f.check(&a, &[exercise, &self.id, student]),
                Err(e) => Outcome::unparsed(answer, &e),
            },
            Reference::Formula(f) => f.check(answer),
            Reference::Number {
                expected,
                tolerance,
                unit,
            } => check_number(answer, *expected, *tolerance, unit.as_deref()),
            Reference::Regime { accepted, sides } => check_regime(answer, accepted, sides.clone()),
        }
    }
}
