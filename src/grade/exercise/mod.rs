//! Exercise files: the TOML format teachers write, and the loader that checks it.
//!
//! An exercise file holds one exercise: an `id`, a `title`, a `statement` and a list of
//! `[[part]]` tables. Each part has one of four kinds, `function`, `formula`, `number` or
//! `regime`, and carries its reference: an explicit answer, or an equation with initial
//! conditions from which the solver derives it. `exercises/README.md` documents every key;
//! this module is the executable definition of that format.
//!
//! [`parse_exercise`] turns the text of one file into an [`Exercise`]. It does no IO (the
//! CLI reads the files) and never panics: every mistake becomes an [`ExerciseError`] whose
//! named fields give the file, the 1-based line and the key, and whose message reads like
//! ``p3.toml:14: part "c5": unknown key `equaton` (did you mean `equation`?)``.
//!
//! Expressions stay strings here: reading them belongs to the symbolic core, and the
//! grading layer ([`super::prepare`]) reads them. When it finds that a reference does not
//! parse, [`Exercise::expression_error`] builds an error pointing at the line of the
//! offending key. Besides `serde`, `toml` and `thiserror`, this module depends on the
//! crate's vocabulary only: [`crate::ode::Regime`] (one reading of regime names),
//! [`crate::check::FeedbackPolicy`] and the checkers' default tolerances.
//!
//! ```
//! use oscillate::grade::exercise::{parse_exercise, ExerciseError, PartSpec};
//!
//! let text = r#"
//! id = "p1"
//! title = "Measuring g"
//!
//! [[part]]
//! id = "g"
//! kind = "number"
//! answer = "4*pi^2*0.5/1.4^2"
//! unit = "m/s^2"
//! "#;
//! let exercise = parse_exercise("p1.toml", text).unwrap();
//! assert!(matches!(exercise.parts[0].spec, PartSpec::Number { .. }));
//!
//! let err = parse_exercise("p1.toml", "id = \"p1\"\ntitel = \"Measuring g\"\n").unwrap_err();
//! assert_eq!(err.to_string(), "p1.toml:2: unknown key `titel` (did you mean `title`?)");
//! assert!(matches!(err, ExerciseError::UnknownKey { line: 2, .. }));
//! ```

// Errors are returned once per file and carry owned strings so that callers can match on
// them and render them without the source; boxing them would only make matching clumsier.
#![allow(clippy::result_large_err)]

mod draw;
mod error;
mod kinds;
mod raw;
mod table;
mod validate;

pub use draw::{DrawEntry, DrawSource, DrawSpec, MAX_GRID};
pub use error::{ExerciseError, Scope};
pub use kinds::MissingUnit;
pub use validate::parse_exercise;

use crate::check::FeedbackPolicy;
use std::collections::BTreeMap;
use std::fmt;

/// Relative tolerance of a `function` part when the file gives none: the answer may differ
/// from the reference by this fraction of the size (largest magnitude) of the motion.
/// Defined once, by the checker of the kind.
pub const DEFAULT_FUNCTION_TOLERANCE: f64 = crate::check::function::DEFAULT_TOLERANCE;
/// Relative tolerance of a `formula` part when the file gives none.
pub const DEFAULT_FORMULA_TOLERANCE: f64 = crate::check::formula::DEFAULT_TOLERANCE;
/// Relative tolerance of a `number` part when the file gives none.
pub const DEFAULT_NUMBER_TOLERANCE: f64 = crate::check::number::DEFAULT_TOLERANCE;
/// Relative tolerance of a `general` part: the largest relative residual of the
/// equation its answer may leave, as `check` without initial values uses.
pub const DEFAULT_GENERAL_TOLERANCE: f64 = crate::check::function::DEFAULT_TOLERANCE;
/// Relative tolerance of a `roots` part: each root within this fraction of its own size
/// (so `-0.586` passes for −2 + √2 = −0.585786, and `-0.43` fails for −0.455428 beside
/// −28.5446).
pub const DEFAULT_ROOTS_TOLERANCE: f64 = crate::check::roots::DEFAULT_TOLERANCE;
/// Relative tolerance of an `equation` part (see [`crate::check::equation`]).
pub const DEFAULT_EQUATION_TOLERANCE: f64 = crate::check::equation::DEFAULT_TOLERANCE;
/// Relative tolerance of a `regime` part: the solver's own boundary tolerance, so a regime
/// part decides exactly as `solve` does (it matters only for decimal input near the
/// boundary or coefficients with π; see [`crate::ode::regime::BOUNDARY_TOLERANCE`]).
pub const DEFAULT_REGIME_TOLERANCE: f64 = crate::ode::regime::BOUNDARY_TOLERANCE;
/// Points a part is worth when the file gives none.
pub const DEFAULT_POINTS: f64 = 1.0;
/// The most points a part may be worth. A bound keeps every total finite
/// and printable (`points = 1.7e308` summed to `inf`, and `inf − inf` to
/// `NaN`): a million parts at this bound still total 1e9, far inside what a
/// double holds exactly to the 1e-6 reports print.
pub const MAX_POINTS: f64 = 1000.0;
/// The canonical names of the four regimes, as stored in [`PartSpec::Regime`] answers.
pub const REGIMES: [&str; 4] = [
    crate::ode::Regime::ALL[0].words(),
    crate::ode::Regime::ALL[1].words(),
    crate::ode::Regime::ALL[2].words(),
    crate::ode::Regime::ALL[3].words(),
];

/// One exercise, loaded from one file.
#[derive(Debug, Clone, PartialEq, serde::Serialize)]
pub struct Exercise {
    /// The unique id that submissions name (`id = "p3"`).
    pub id: String,
    /// A short title.
    pub title: String,
    /// Where the exercise comes from, e.g. `Section 8.5, Problem 3`.
    pub source: Option<String>,
    /// The text shown to the student.
    pub statement: Option<String>,
    /// The feedback policy of every part that does not set its own
    /// (`feedback = "verdict" | "hint" | "full"`; default hint).
    pub feedback: Option<FeedbackPolicy>,
    /// The parts, in file order.
    pub parts: Vec<Part>,
    /// A plot for the exercise key (reserved; not graded).
    pub figure: Option<FigureSpec>,
    /// The course seed (`seed = "fall-2027"`): with the exercise id and the student's id
    /// it decides each student's draw. A run may override it (`grade --seed`).
    pub seed: Option<String>,
    /// The names each student draws (`[draw]`); `None` for an exercise that is the same
    /// for everyone. With a draw, the statement and prompts are templates (see
    /// [`crate::grade::variant`]).
    pub draw: Option<DrawSpec>,
    /// The 1-based line of each top-level key the file gave, for later diagnostics.
    pub lines: BTreeMap<String, usize>,
    /// The source name the exercise was parsed from, used in later error messages.
    pub file: String,
    /// The 1-based line of the exercise's `id` key.
    pub line: usize,
}

/// One gradable part of an exercise.
#[derive(Debug, Clone, PartialEq, serde::Serialize)]
pub struct Part {
    /// The part's id, unique within the exercise (`id = "c5"`).
    pub id: String,
    /// The question shown to the student.
    pub prompt: Option<String>,
    /// The part's own feedback policy, overriding the exercise's.
    pub feedback: Option<FeedbackPolicy>,
    /// Points the part is worth (default [`DEFAULT_POINTS`], at most
    /// [`MAX_POINTS`]).
    pub points: f64,
    /// The relative tolerance given in the file, if any; see [`Part::tolerance_or_default`].
    pub tolerance: Option<f64>,
    /// What kind of answer the part takes, and its reference.
    pub spec: PartSpec,
    /// The 1-based line of the part's `[[part]]` header.
    pub line: usize,
    /// The 1-based line of each key the part gave, for later diagnostics.
    pub lines: BTreeMap<String, usize>,
}

/// The kind-specific content of a part.
#[derive(Debug, Clone, PartialEq, serde::Serialize)]
#[serde(tag = "kind", rename_all = "lowercase")]
pub enum PartSpec {
    /// The answer is a function of time, x(t).
    Function {
        /// The differential equation whose solution is the reference, e.g. `10x'' + 5x' + 10x = 0`.
        equation: Option<String>,
        /// The initial position x(0), an expression.
        x0: Option<String>,
        /// The initial velocity x'(0), an expression.
        v0: Option<String>,
        /// An explicit reference x(t), given instead of `equation`, `x0` and `v0`.
        answer: Option<String>,
        /// Fixed values substituted for symbols, as expression strings.
        params: BTreeMap<String, String>,
        /// Symbolic parameters and the ranges `[lo, hi]` the grader samples them from.
        variables: BTreeMap<String, (f64, f64)>,
        /// Overrides the time horizon the grader compares over.
        until: Option<f64>,
        /// Whether a partly right answer earns partial credit.
        partial_credit: bool,
        /// What `equation` models (`model = "pendulum"`): the key's steps
        /// read and cite it so. Grading does not depend on it.
        #[serde(skip_serializing_if = "crate::ode::Model::is_from_equation")]
        model: crate::ode::Model,
    },
    /// The answer is an expression in the listed variables.
    Formula {
        /// The reference expression.
        answer: String,
        /// The variables and the ranges `[lo, hi]` the grader samples them from.
        variables: BTreeMap<String, (f64, f64)>,
        /// A condition the sampled variables must satisfy, e.g. `c^2 < 4*m*k`.
        require: Option<String>,
    },
    /// The answer is one number.
    Number {
        /// The reference, an expression without variables (but with drawn names).
        answer: String,
        /// The unit the reference is in (`min`, `m/s^2`): answers in other units of the
        /// same dimension are converted to it (see [`crate::check::units`]).
        unit: Option<String>,
        /// The asked quantity's name (`T`): an answer typed `T = 1.57 s` is read without
        /// a warning; another name gets one.
        symbol: Option<String>,
        /// What a number without a unit means (for parts with a `unit`).
        missing_unit: MissingUnit,
    },
    /// The answer is a general solution with two arbitrary constants.
    General {
        /// The equation.
        equation: String,
        /// Fixed values substituted for symbols in the equation.
        params: BTreeMap<String, String>,
    },
    /// The answer lists the characteristic roots.
    Roots {
        /// The equation whose characteristic roots are the reference.
        equation: Option<String>,
        /// Fixed values substituted for symbols in the equation.
        params: BTreeMap<String, String>,
        /// The roots written outright (`-2 ± sqrt(2)`), instead of `equation`.
        answer: Option<String>,
    },
    /// The answer is an equation, right up to a nonzero factor and rearrangement.
    Equation {
        /// The reference equation (`s^2 + 4*s + 2 = 0`).
        answer: String,
    },
    /// The answer names a regime: undamped, underdamped, critically damped or overdamped.
    Regime {
        /// The equation whose regime is the reference.
        equation: Option<String>,
        /// Fixed values substituted for symbols in the equation, as expression strings.
        params: BTreeMap<String, String>,
        /// The expected regime, one of [`REGIMES`], given instead of `equation`.
        answer: Option<String>,
    },
}

/// A plot for the exercise key. The `figure` table is reserved for plot specifications:
/// it is checked for typos but never graded, and later versions may add keys to it.
///
/// With `equation`, `x0` and `v0` the figure draws that initial-value problem once per
/// entry of `values`, substituting each for the symbol named by `vary` (or once, without
/// `vary`). Without them it overlays the exercise's `function` parts in file order, and
/// `vary` and `values` only label the curves, so there must be one value per function part.
#[derive(Debug, Clone, PartialEq, serde::Serialize)]
pub struct FigureSpec {
    /// A title for the plot.
    pub title: Option<String>,
    /// The symbol that changes from curve to curve, e.g. `c`.
    pub vary: Option<String>,
    /// The values `vary` takes, one curve each.
    pub values: Vec<f64>,
    /// The end of the time axis.
    pub until: Option<f64>,
    /// The equation to plot, usually containing the `vary` symbol.
    pub equation: Option<String>,
    /// The initial position, an expression.
    pub x0: Option<String>,
    /// The initial velocity, an expression.
    pub v0: Option<String>,
    /// Fixed values substituted for symbols, as expression strings.
    pub params: BTreeMap<String, String>,
    /// The 1-based line where the figure table starts.
    pub line: usize,
}

/// The kinds of part.
#[derive(Debug, Clone, Copy, PartialEq, Eq, PartialOrd, Ord, Hash, serde::Serialize)]
#[serde(rename_all = "lowercase")]
pub enum Kind {
    /// An answer x(t), compared with the reference over time.
    Function,
    /// An expression in variables, compared at sampled points.
    Formula,
    /// A single number, with or without a unit.
    Number,
    /// The name of a regime of damped motion.
    Regime,
    /// A general solution with arbitrary constants.
    General,
    /// The characteristic roots, as a list.
    Roots,
    /// An equation, right up to a nonzero factor.
    Equation,
}

impl Kind {
    /// All kinds, in the order the documentation lists them.
    pub const ALL: [Kind; 7] = [
        Kind::Function,
        Kind::Formula,
        Kind::Number,
        Kind::Regime,
        Kind::General,
        Kind::Roots,
        Kind::Equation,
    ];

    /// The name used for `kind` in exercise files.
    pub fn name(self) -> &'static str {
        match self {
            Kind::Function => "function",
            Kind::Formula => "formula",
            Kind::Number => "number",
            Kind::Regime => "regime",
            Kind::General => "general",
            Kind::Roots => "roots",
            Kind::Equation => "equation",
        }
    }

    /// The kinds' names, `function, formula, …`, for messages.
    pub fn names() -> String {
        Kind::ALL.map(Kind::name).join(", ")
    }

    /// The kind called `name` in exercise files (exact, lowercase).
    pub fn from_name(name: &str) -> Option<Kind> {
        Kind::ALL.into_iter().find(|kind| kind.name() == name)
    }

    /// The relative tolerance a part of this kind uses when the file gives none.
    pub fn default_tolerance(self) -> f64 {
        match self {
            Kind::Function => DEFAULT_FUNCTION_TOLERANCE,
            Kind::Formula => DEFAULT_FORMULA_TOLERANCE,
            Kind::Number => DEFAULT_NUMBER_TOLERANCE,
            Kind::Regime => DEFAULT_REGIME_TOLERANCE,
            Kind::General => DEFAULT_GENERAL_TOLERANCE,
            Kind::Roots => DEFAULT_ROOTS_TOLERANCE,
            Kind::Equation => DEFAULT_EQUATION_TOLERANCE,
        }
    }

    /// The kind-specific keys a part of this kind accepts (besides the common ones).
    fn keys(self) -> &'static [&'static str] {
        match self {
            Kind::Function => &[
                "equation",
                "x0",
                "v0",
                "answer",
                "params",
                "variables",
                "until",
                "partial_credit",
                "model",
            ],
            Kind::Formula => &["answer", "variables", "require"],
            Kind::Number => &["answer", "unit", "symbol", "missing_unit"],
            Kind::Regime => &["equation", "params", "answer"],
            Kind::General => &["equation", "params"],
            Kind::Roots => &["equation", "params", "answer"],
            Kind::Equation => &["answer"],
        }
    }
}

impl fmt::Display for Kind {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(self.name())
    }
}

impl PartSpec {
    /// The kind of this part.
    pub fn kind(&self) -> Kind {
        match self {
            PartSpec::Function { .. } => Kind::Function,
            PartSpec::Formula { .. } => Kind::Formula,
            PartSpec::Number { .. } => Kind::Number,
            PartSpec::Regime { .. } => Kind::Regime,
            PartSpec::General { .. } => Kind::General,
            PartSpec::Roots { .. } => Kind::Roots,
            PartSpec::Equation { .. } => Kind::Equation,
        }
    }
}

impl Part {
    /// The kind of this part.
    pub fn kind(&self) -> Kind {
        self.spec.kind()
    }

    /// The tolerance the file gave, or the kind's default ([`Kind::default_tolerance`]).
    pub fn tolerance_or_default(&self) -> f64 {
        self.tolerance
            .unwrap_or_else(|| self.kind().default_tolerance())
    }

    /// The line of `key` in this part, or the line of the part's header if it has no such key.
    pub fn line_of(&self, key: &str) -> usize {
        self.lines.get(key).copied().unwrap_or(self.line)
    }
}

impl Exercise {
    /// The part with this id.
    pub fn part(&self, id: &str) -> Option<&Part> {
        self.parts.iter().find(|part| part.id == id)
    }

    /// The line of the top-level `key`, or of the exercise's `id` if the file has no such key.
    pub fn line_of(&self, key: &str) -> usize {
        self.lines.get(key).copied().unwrap_or(self.line)
    }

    /// The sum of the parts' points.
    pub fn total_points(&self) -> f64 {
        self.parts.iter().map(|part| part.points).sum()
    }

    /// An [`ExerciseError::BadExpression`] for `key` of the part with id `part_id`, at the
    /// line where the file gave that key; for use by the grading layer, which parses the
    /// expressions this module keeps as strings. An unknown `part_id` points at the
    /// exercise's own line.
    pub fn expression_error(&self, part_id: &str, key: &str, message: &str) -> ExerciseError {
        let (scope, line) = match self.parts.iter().position(|part| part.id == part_id) {
            Some(index) => {
                let part = &self.parts[index];
                let scope = Scope::Part {
                    index: index + 1,
                    id: Some(part.id.clone()),
                };
                (scope, part.line_of(key))
            }
            None => (Scope::Exercise, self.line),
        };
        ExerciseError::BadExpression {
            file: self.file.clone(),
            line,
            scope,
            key: key.to_string(),
            message: message.to_string(),
        }
    }
}

/// Accepts a regime name as a teacher or student may write it and returns its canonical
/// form from [`REGIMES`]: case is ignored, and spaces, hyphens and underscores may appear
/// anywhere (`Critically-Damped`, `over_damped`); `critical` and `critical damping` mean
/// critically damped, `no damping` means undamped, and `-ing` forms (`overdamping`) are
/// accepted too.
pub fn parse_regime(name: &str) -> Option<&'static str> {
    // One reading of regime names for the whole crate: the one students'
    // answers get (`crate::ode::Regime::parse`), in canonical words.
    crate::ode::Regime::parse(name).map(crate::ode::Regime::words)
}

/// Checks that no two exercises share an id; the error names the later one and points
/// back at the first.
pub fn check_unique_ids(exercises: &[Exercise]) -> Result<(), ExerciseError> {
    let mut seen: BTreeMap<&str, &Exercise> = BTreeMap::new();
    for exercise in exercises {
        if let Some(first) = seen.get(exercise.id.as_str()) {
            return Err(ExerciseError::DuplicateExerciseId {
                file: exercise.file.clone(),
                line: exercise.line,
                key: "id".to_string(),
                id: exercise.id.clone(),
                first_file: first.file.clone(),
                first_line: first.line,
            });
        }
        seen.insert(&exercise.id, exercise);
    }
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::raw::Ctx;
    use super::table::suggest;
    use super::*;
    use crate::suggest::edit_distance;

    #[test]
    fn edit_distance_counts_typos() {
        assert_eq!(edit_distance("equaton", "equation"), 1);
        assert_eq!(edit_distance("titel", "title"), 1);
        assert_eq!(edit_distance("", "abc"), 3);
        assert_eq!(
            suggest("tolerence", &["tolerance", "title"]),
            Some("tolerance")
        );
        assert_eq!(suggest("zzz", &["title"]), None);
    }

    #[test]
    fn regime_names_are_normalised() {
        assert_eq!(parse_regime("Critically-Damped"), Some("critically damped"));
        assert_eq!(parse_regime("critical"), Some("critically damped"));
        assert_eq!(parse_regime("over_damped"), Some("overdamped"));
        assert_eq!(parse_regime("No damping"), Some("undamped"));
        assert_eq!(parse_regime("under damped"), Some("underdamped"));
        assert_eq!(parse_regime("damped"), None);
    }

    #[test]
    fn key_before_finds_the_key_of_a_value() {
        let ctx = Ctx::new("f", "a = 1\nwhen = 1979-05-27\n");
        assert_eq!(ctx.key_before(13), "when");
        assert_eq!(ctx.key_before(0), "");
    }
}
