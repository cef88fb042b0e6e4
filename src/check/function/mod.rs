//! Function answers x(t): compared with the reference at t = 0 and at points
//! spread over every time scale of the motion, with independent checks of
//! x(0), x'(0) (from the answer's symbolic derivative) and the ODE residual.
//!
//! Preparation is split so a batch does the expensive work once: a
//! [`PreparedFunction`] (the reference solved, compiled and its wrong
//! variants built) per part; the answer's derivatives, differentiated twice
//! and compiled, once per *template* (the answer with its fractions as
//! parameters, which a class of calculator decimals shares); a
//! [`PreparedAnswer`] (parsed, with its numbers, its x'(0) and ODE residual,
//! which do not depend on the student) per distinct answer text; and then a
//! cheap comparison per student at that student's own points.
//!
//! The stages, one file each: `prepare.rs` solves and compiles the reference
//! (once per part), `shapes.rs` derives and compiles a template (once per
//! shape), this file reads an answer (once per text), and `verdict.rs`
//! compares it at a student's points and explains a mismatch, asking
//! `rounding.rs` whether the decimals typed explain it.

mod prepare;
mod rounding;
pub(crate) mod shapes;
mod sizes;
mod verdict;

pub(crate) use prepare::draw_value;

use super::diagnose::WrongSolution;
use super::points::{residual_past_horizon, BEYOND};
use super::AnswerError;
use crate::symbolic::budget::{gate, Budget, Stage, TooComplex, ANSWER_LIMITS};
use crate::symbolic::compile::Program;
use crate::symbolic::print::ascii;
use crate::symbolic::template::template;
use crate::symbolic::Expr;
use crate::syntax::{read_answer, Context, Mode, ParseError, Warning};
use shapes::{Failure, Programs, Shapes};
use std::collections::BTreeMap;
use std::sync::Arc;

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
    /// Whether partial credit is given (see [`Outcome::score`](super::Outcome::score)).
    pub partial_credit: bool,
}

/// One set of values for the drawn symbols, with its reference.
pub(crate) struct Draw {
    pub(crate) values: Vec<f64>,
    pub(crate) reference: Program,
    /// The size of the motion, max |x(t)|, and of its velocity, max |x'(t)|,
    /// over a dense fixed grid of the horizon: the tolerances are relative
    /// to these, the same for every student.
    pub(crate) size: f64,
    pub(crate) velocity_size: f64,
    /// m, c, k when the reference solves an equation.
    pub(crate) ode: Option<[f64; 3]>,
    /// Where the ODE residual of an answer is evaluated: fixed per part
    /// (seeded by it), since satisfying the equation does not depend on who
    /// typed the answer.
    pub(crate) ode_times: Vec<f64>,
    pub(crate) x0: f64,
    pub(crate) v0: f64,
    pub(crate) scales: Vec<f64>,
    pub(crate) end: f64,
    pub(crate) mistakes: Mistakes,
}

/// A draw's wrong solutions, the typical mistakes an answer that does not
/// agree with the reference is compared with: listed when the draw is
/// prepared, or when an answer first needs them (a student's draw of a class
/// with variants, where most right answers never do).
pub(crate) struct Mistakes {
    listed: std::sync::OnceLock<Vec<WrongSolution>>,
    list: Option<Box<dyn Fn() -> Vec<WrongSolution> + Send + Sync>>,
}

impl Mistakes {
    fn now(list: Vec<WrongSolution>) -> Mistakes {
        Mistakes {
            listed: std::sync::OnceLock::from(list),
            list: None,
        }
    }

    fn later(list: impl Fn() -> Vec<WrongSolution> + Send + Sync + 'static) -> Mistakes {
        Mistakes {
            listed: std::sync::OnceLock::new(),
            list: Some(Box::new(list)),
        }
    }

    pub(crate) fn get(&self) -> &[WrongSolution] {
        self.listed
            .get_or_init(|| self.list.as_ref().map(|list| list()).unwrap_or_default())
    }
}

/// A function part ready to check answers against.
pub struct PreparedFunction {
    symbols: Vec<String>,
    /// Symbols with a fixed value (`--param g=9.8`, a part's `params`): an
    /// answer may use them, and their values are substituted.
    pub(crate) fixed: BTreeMap<String, Expr>,
    pub(crate) draws: Vec<Draw>,
    pub(crate) dependent: String,
    /// Whether the equation is nonlinear and its linearisation near 0 is the
    /// reference (the `ode` check says so).
    pub(crate) linearised: bool,
    tolerance: f64,
    partial_credit: bool,
    /// The reference of the first draw, for display (see
    /// [`PreparedFunction::reference_text`]).
    reference_text: ReferenceText,
    /// The answers' derivatives, compiled once per template; shared by the
    /// references of every part with the same symbols, for every draw
    /// ([`PreparedFunction::share_templates`]).
    shapes: Arc<Shapes>,
}

/// How a reference is shown.
enum ReferenceText {
    /// As solved (or given).
    Ready(String),
    /// A student's draw of a class with variants: the regime's solution in
    /// the drawn letters and the draw's values, written in when asked for
    /// (grading never shows it).
    Drawn {
        particular: Arc<Expr>,
        values: BTreeMap<String, Expr>,
    },
}

/// An answer read and compiled once, for any number of students.
pub struct PreparedAnswer {
    interpreted: String,
    /// The compiled template (shared by every answer of its shape) and the
    /// answer's own numbers for its slots.
    programs: Arc<Programs>,
    numbers: Vec<f64>,
    /// The answer as typed, from which the digits below are counted.
    text: Box<str>,
    /// The significant digits of each slot typed as a decimal with a point,
    /// 0 for an exact one; empty when none is (see `rounding.rs`). Counted
    /// only when feedback asks whether rounding explains a miss: most
    /// answers never need them, and counting them for every answer of a
    /// class of decimals was 4% of its grading.
    digits: std::sync::OnceLock<Vec<u8>>,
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
    /// The residual past the horizon (see `beyond_horizon`), where it fails:
    /// looked at only for an answer every other check passes, once.
    far: std::sync::OnceLock<Option<(f64, f64)>>,
    /// The largest size of the residual's terms over the horizon, which the
    /// residual past it is measured against too.
    terms: f64,
}

impl PreparedAnswer {
    /// The significant digits of each slot (see the field `digits`).
    fn digits(&self) -> &[u8] {
        self.digits
            .get_or_init(|| rounding::slot_digits(&self.text, &self.numbers))
    }

    /// The heap bytes the reading holds, counting its compiled template in
    /// full even where other answers of its shape share it: what a cache of
    /// readings counts to bound its memory.
    pub fn heap_bytes(&self) -> usize {
        use std::mem::size_of;
        self.interpreted.capacity()
            + self.programs.value.heap_bytes()
            + self.programs.motion.heap_bytes()
            + self.numbers.capacity() * size_of::<f64>()
            + self.text.len()
            + self.digits.get().map_or(0, Vec::capacity)
            + self.facts.capacity() * size_of::<AnswerFacts>()
            + self.warnings.capacity() * size_of::<Warning>()
    }
}

impl PreparedFunction {
    /// The reference x(t) of the first draw, for display (`x(t) = …`).
    pub fn reference_text(&self) -> String {
        match &self.reference_text {
            ReferenceText::Ready(text) => text.clone(),
            ReferenceText::Drawn { particular, values } => ascii(
                &crate::symbolic::simplify::simplify(&particular.substitute(values)),
            ),
        }
    }

    /// The names an answer may use besides `t`.
    pub fn symbols(&self) -> &[String] {
        &self.symbols
    }

    /// Reads and compiles an answer (once per distinct text), within one
    /// work [`Budget`] of [`ANSWER_WORK`](crate::symbolic::budget::ANSWER_WORK):
    /// the shape gate, both derivatives, the three compilations and the
    /// evaluations of x'(0) and the ODE residual are charged to it, and so
    /// is one student's check (so that checking each student stays within
    /// the budget too). Refused with [`AnswerError::TooComplex`] past it.
    pub fn read(&self, text: &str) -> Result<PreparedAnswer, AnswerError> {
        self.read_within(text, &Budget::answer())
    }

    /// Uses `shapes` for its answers' templates from now on, when `symbols` are
    /// its own, and says whether it did. A template's programs depend only on
    /// the template, the variables (`t` and the part's symbols) and the budget;
    /// a draw's numbers, and the part's fixed values (substituted before the
    /// template is taken), enter only at evaluation. So references of any part
    /// with the same symbols, for any draw, may share one store, and the
    /// verdicts are those of separate stores.
    pub(crate) fn share_templates(&mut self, symbols: &[String], shapes: &Arc<Shapes>) -> bool {
        if self.symbols != symbols {
            return false;
        }
        self.shapes = Arc::clone(shapes);
        true
    }

    /// Its symbols and its template store, for others to share (see
    /// [`PreparedFunction::share_templates`]).
    pub(crate) fn templates(&self) -> (&[String], &Arc<Shapes>) {
        (&self.symbols, &self.shapes)
    }

    /// [`PreparedFunction::read`] within a given budget (for tests of the
    /// budget's two sides, and callers with their own).
    pub fn read_within(&self, text: &str, budget: &Budget) -> Result<PreparedAnswer, AnswerError> {
        let known: Vec<&str> = self.symbols.iter().map(String::as_str).collect();
        let mut names = known.clone();
        names.extend(self.fixed.keys().map(String::as_str));
        let mut ctx = Context::new(Mode::Answer, &names);
        ctx.dependent = self.dependent.clone();
        let reading = read_answer(text, &ctx)?;
        // How the answer was read is shown in the student's own letters (a
        // refusal shows it too); the fixed values are substituted only for
        // evaluation.
        let interpreted = ascii(&reading.value);
        let refused = |refusal: TooComplex| AnswerError::TooComplex {
            reason: refusal.reason,
            interpreted: Some(interpreted.clone()),
        };
        // The shape as typed (the fixed values substituted below are the
        // part's own, small numbers).
        let shape = gate(&reading.value, &ANSWER_LIMITS).map_err(refused)?;
        budget
            .charge(shape.size as u64)
            .map_err(|_| refused(budget.exhausted(Stage::Reading)))?;
        let e = if self.fixed.is_empty() {
            reading.value
        } else {
            reading.value.substitute(&self.fixed)
        };
        let mut variables: Vec<&str> = vec!["t"];
        variables.extend(known.iter());
        // Differentiated and compiled once per template: the answer with its
        // numbers as parameters (see `shapes.rs`).
        let template = template(&e);
        let slots = template.numbers.len();
        let programs = self
            .shapes
            .programs(&template.expr, slots, &variables, &[], budget);
        let compiled = match programs {
            Ok(compiled) => compiled,
            Err(Failure::TooComplex(refusal)) => return Err(refused(refusal)),
            // Every symbol is known, so compiling cannot fail but for the
            // budget; an unexpected failure is reported as a parse error of
            // the whole answer.
            Err(Failure::Unbound(name)) => {
                return Err(AnswerError::Parse(ParseError::new(
                    crate::syntax::ParseErrorKind::UnknownName {
                        name,
                        suggestion: None,
                        known: Vec::new(),
                    },
                    crate::syntax::Span::new(0, text.len()),
                )))
            }
        };
        budget
            .charge(compiled.work)
            .map_err(|_| refused(budget.exhausted(Stage::Compiling)))?;
        // The evaluations below and one student's check, before any is made.
        let per_draw = 1 + BEYOND + self.draws.first().map_or(0, |d| d.ode_times.len());
        let evaluations = self.draws.len() as u64
            * (per_draw as u64 * compiled.motion.len() as u64
                + POINTS as u64 * compiled.value.len() as u64);
        budget
            .charge(evaluations)
            .map_err(|_| refused(budget.exhausted(Stage::Evaluating)))?;
        let facts = self.facts(&compiled.motion, &template.numbers);
        Ok(PreparedAnswer {
            interpreted,
            numbers: template.numbers,
            text: text.into(),
            digits: std::sync::OnceLock::new(),
            programs: compiled,
            facts,
            warnings: reading.warnings,
        })
    }

    /// x'(0) and the ODE residual m·x'' + c·x' + k·x (relative to the size
    /// of its terms, at the draw's fixed points) of an answer, per draw, from
    /// its `motion` program (x, x', x'').
    fn facts(&self, motion: &Program, numbers: &[f64]) -> Vec<AnswerFacts> {
        let mut scratch = motion.new_stack();
        let mut args = Vec::new();
        self.draws
            .iter()
            .map(|draw| {
                let mut at = |t: f64| {
                    args.clear();
                    args.push(t);
                    args.extend_from_slice(&draw.values);
                    args.extend_from_slice(numbers);
                    let mut out = [f64::NAN; 3];
                    motion.eval_all_with(&args, &mut scratch, &mut out);
                    out
                };
                let v0 = at(0.0)[1];
                let ode = draw.ode.map(|[m, c, k]| {
                    let mut worst = 0.0f64;
                    let mut size = 0.0f64;
                    let mut worst_t = 0.0;
                    for &t in &draw.ode_times {
                        let [y, yd, ydd] = at(t);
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
                    (if size > 0.0 { worst / size } else { worst }, worst_t, size)
                });
                AnswerFacts {
                    v0,
                    ode: ode.map(|(relative, at, _)| (relative, at)),
                    far: std::sync::OnceLock::new(),
                    terms: ode.map_or(0.0, |(_, _, size)| size),
                }
            })
            .collect()
    }

    /// The relative ODE residual of an answer past the horizon in `draw`
    /// and where, when it exceeds the tolerance there (`None` when the
    /// motion may grow, or the answer stays a solution): 2, 4, … 1024 times
    /// the horizon, stopping at the first point where the answer leaves the
    /// range of plain doubles (1e±300: `e^(−3t)·cosh(√5 t)` far out), which
    /// is not judged. The
    /// size the residual is measured against is the horizon's, `size`, or
    /// the answer's own there when larger.
    fn residual_far_out(
        &self,
        answer: &PreparedAnswer,
        draw: &Draw,
        size: f64,
    ) -> Option<(f64, f64)> {
        let motion = &answer.programs.motion;
        let mut scratch = motion.new_stack();
        let mut args = vec![0.0];
        args.extend_from_slice(&draw.values);
        args.extend_from_slice(&answer.numbers);
        residual_past_horizon(draw.ode?, draw.end, size, self.tolerance, |t| {
            args[0] = t;
            let mut out = [f64::NAN; 3];
            motion
                .eval_all_plain(&args, &mut scratch, &mut out)
                .then_some(out)
        })
    }
}
