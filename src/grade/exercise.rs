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
//! Expressions stay strings here, because parsing them belongs to the symbolic core and
//! this module depends only on `serde`, `toml` and `thiserror`. When the grading layer
//! finds that a reference does not parse, [`Exercise::expression_error`] builds an error
//! pointing at the line of the offending key.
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

use std::collections::BTreeMap;
use std::fmt;
use std::ops::Range;

use serde::de::{Deserialize, Deserializer, MapAccess, SeqAccess, Visitor};
use toml::Spanned;

/// Relative tolerance of a `function` part when the file gives none: the answer may differ
/// from the reference by this fraction of the size (largest magnitude) of the motion.
pub const DEFAULT_FUNCTION_TOLERANCE: f64 = 1e-3;
/// Relative tolerance of a `formula` part when the file gives none.
pub const DEFAULT_FORMULA_TOLERANCE: f64 = 1e-6;
/// Relative tolerance of a `number` part when the file gives none.
pub const DEFAULT_NUMBER_TOLERANCE: f64 = 1e-3;
/// Relative tolerance of a `regime` part when the file gives none. It matters only when
/// the discriminant cannot be decided exactly and the grader falls back to floats: the
/// motion counts as critically damped when |c² − 4mk| ≤ tolerance · 4mk.
pub const DEFAULT_REGIME_TOLERANCE: f64 = 1e-9;
/// Points a part is worth when the file gives none.
pub const DEFAULT_POINTS: f64 = 1.0;
/// The canonical names of the four regimes, as stored in [`PartSpec::Regime`] answers.
pub const REGIMES: [&str; 4] = ["undamped", "underdamped", "critically damped", "overdamped"];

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
    /// The parts, in file order.
    pub parts: Vec<Part>,
    /// A plot for the exercise key (reserved; not graded).
    pub figure: Option<FigureSpec>,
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
    /// Points the part is worth (default [`DEFAULT_POINTS`]).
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
        /// The reference, an expression without variables.
        answer: String,
        /// The unit the answer is expected in, shown to the student.
        unit: Option<String>,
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

/// The four kinds of part.
#[derive(Debug, Clone, Copy, PartialEq, Eq, PartialOrd, Ord, Hash, serde::Serialize)]
#[serde(rename_all = "lowercase")]
pub enum Kind {
    /// An answer x(t), compared with the reference over time.
    Function,
    /// An expression in variables, compared at sampled points.
    Formula,
    /// A single number.
    Number,
    /// The name of a regime of damped motion.
    Regime,
}

impl Kind {
    /// All kinds, in the order the documentation lists them.
    pub const ALL: [Kind; 4] = [Kind::Function, Kind::Formula, Kind::Number, Kind::Regime];

    /// The name used for `kind` in exercise files.
    pub fn name(self) -> &'static str {
        match self {
            Kind::Function => "function",
            Kind::Formula => "formula",
            Kind::Number => "number",
            Kind::Regime => "regime",
        }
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
            ],
            Kind::Formula => &["answer", "variables", "require"],
            Kind::Number => &["answer", "unit"],
            Kind::Regime => &["equation", "params", "answer"],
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

/// Where in an exercise file an error is: at the top level, in a part, or in the figure.
#[derive(Debug, Clone, PartialEq, Eq)]
pub enum Scope {
    /// The top-level table.
    Exercise,
    /// A `[[part]]` table.
    Part {
        /// The 1-based position of the part in the file.
        index: usize,
        /// The part's id, when it has a usable one.
        id: Option<String>,
    },
    /// The `figure` table.
    Figure,
}

impl fmt::Display for Scope {
    /// Renders the prefix of a message: empty, `part "c5": `, `part 2: ` or `figure: `.
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            Scope::Exercise => Ok(()),
            Scope::Part { id: Some(id), .. } => write!(f, "part \"{id}\": "),
            Scope::Part { index, id: None } => write!(f, "part {index}: "),
            Scope::Figure => f.write_str("figure: "),
        }
    }
}

/// A mistake in an exercise file. Every variant names the file and the 1-based line;
/// `key` is the offending key relative to its `scope` (nested keys are dotted, as in
/// `variables.m`).
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum ExerciseError {
    /// The text is not valid TOML.
    #[error("{file}:{line}: invalid TOML: {message}")]
    Toml {
        /// The source name.
        file: String,
        /// The 1-based line.
        line: usize,
        /// The TOML parser's message.
        message: String,
    },
    /// A value is a TOML date-time; exercise files use only strings, numbers, booleans,
    /// arrays and tables.
    #[error("{file}:{line}: `{key}` is a TOML date-time; write it as a quoted string")]
    Datetime {
        /// The source name.
        file: String,
        /// The 1-based line.
        line: usize,
        /// The key holding the date-time (empty if it could not be told).
        key: String,
    },
    /// A key the format does not know (usually a typo).
    #[error("{file}:{line}: {scope}unknown key `{key}`{}", suggestion_or_known(.suggestion, .known))]
    UnknownKey {
        /// The source name.
        file: String,
        /// The 1-based line.
        line: usize,
        /// Where the key is.
        scope: Scope,
        /// The unknown key.
        key: String,
        /// The closest known key, if one is close.
        suggestion: Option<String>,
        /// The keys accepted here.
        known: Vec<String>,
    },
    /// A key the format knows, but not for this kind of part.
    #[error("{file}:{line}: {scope}key `{key}` does not apply to {kind} parts (it belongs to {} parts)", kinds_taking(.key))]
    KeyNotForKind {
        /// The source name.
        file: String,
        /// The 1-based line.
        line: usize,
        /// Where the key is.
        scope: Scope,
        /// The key.
        key: String,
        /// The kind of the part.
        kind: Kind,
    },
    /// A required key is absent.
    #[error("{file}:{line}: {scope}missing key `{key}`: {why}")]
    MissingKey {
        /// The source name.
        file: String,
        /// The 1-based line of the table that lacks the key.
        line: usize,
        /// Where the key should be.
        scope: Scope,
        /// The missing key.
        key: String,
        /// What the format requires here.
        why: &'static str,
    },
    /// A value has the wrong TOML type.
    #[error("{file}:{line}: {scope}`{key}` should be {expected}, not {found}")]
    WrongType {
        /// The source name.
        file: String,
        /// The 1-based line of the value.
        line: usize,
        /// Where the key is.
        scope: Scope,
        /// The key.
        key: String,
        /// What the format expects.
        expected: &'static str,
        /// What the file gave.
        found: &'static str,
    },
    /// `kind` is not one of the four kinds.
    #[error("{file}:{line}: {scope}unknown kind `{kind}`{}; use one of function, formula, number, regime", did_you_mean(.suggestion))]
    UnknownKind {
        /// The source name.
        file: String,
        /// The 1-based line.
        line: usize,
        /// Where the key is.
        scope: Scope,
        /// Always `kind`.
        key: String,
        /// The kind the file gave.
        kind: String,
        /// The closest kind, if one is close.
        suggestion: Option<String>,
    },
    /// A regime part's `answer` is not a regime name.
    #[error("{file}:{line}: {scope}`{value}` is not a regime{}; use one of undamped, underdamped, critically damped, overdamped", did_you_mean(.suggestion))]
    UnknownRegime {
        /// The source name.
        file: String,
        /// The 1-based line.
        line: usize,
        /// Where the key is.
        scope: Scope,
        /// Always `answer`.
        key: String,
        /// The value the file gave.
        value: String,
        /// The closest regime name, if one is close.
        suggestion: Option<String>,
    },
    /// Two parts of one exercise share an id.
    #[error("{file}:{line}: duplicate part id `{id}` (first used on line {first_line}); part ids must be unique within an exercise")]
    DuplicatePartId {
        /// The source name.
        file: String,
        /// The 1-based line of the second use.
        line: usize,
        /// Always `id`.
        key: String,
        /// The repeated id.
        id: String,
        /// The line of the first use.
        first_line: usize,
    },
    /// Two exercises share an id (see [`check_unique_ids`]).
    #[error("{file}:{line}: duplicate exercise id `{id}` (also used at {first_file}:{first_line}); exercise ids must be unique")]
    DuplicateExerciseId {
        /// The source name of the second exercise.
        file: String,
        /// The line of its `id`.
        line: usize,
        /// Always `id`.
        key: String,
        /// The repeated id.
        id: String,
        /// The source name of the first exercise with this id.
        first_file: String,
        /// The line of its `id`.
        first_line: usize,
    },
    /// A variable range `[lo, hi]` is inverted or not finite.
    #[error("{file}:{line}: {scope}range [{lo}, {hi}] for `{key}` {}", range_problem(*.lo, *.hi))]
    BadRange {
        /// The source name.
        file: String,
        /// The 1-based line.
        line: usize,
        /// Where the key is.
        scope: Scope,
        /// The dotted key, e.g. `variables.m`.
        key: String,
        /// The lower end given.
        lo: f64,
        /// The upper end given.
        hi: f64,
    },
    /// `tolerance` is not a finite number greater than 0.
    #[error("{file}:{line}: {scope}`{key}` must be a finite number greater than 0 (it is relative), not {value}")]
    BadTolerance {
        /// The source name.
        file: String,
        /// The 1-based line.
        line: usize,
        /// Where the key is.
        scope: Scope,
        /// Always `tolerance`.
        key: String,
        /// The value given.
        value: f64,
    },
    /// `points` is negative or not finite.
    #[error("{file}:{line}: {scope}`{key}` must be a finite number of at least 0, not {value}")]
    BadPoints {
        /// The source name.
        file: String,
        /// The 1-based line.
        line: usize,
        /// Where the key is.
        scope: Scope,
        /// Always `points`.
        key: String,
        /// The value given.
        value: f64,
    },
    /// `until` is not a finite time greater than 0.
    #[error("{file}:{line}: {scope}`{key}` must be a finite time greater than 0, not {value}")]
    BadUntil {
        /// The source name.
        file: String,
        /// The 1-based line.
        line: usize,
        /// Where the key is.
        scope: Scope,
        /// Always `until`.
        key: String,
        /// The value given.
        value: f64,
    },
    /// A number in a list (the figure's `values`) is not finite.
    #[error("{file}:{line}: {scope}`{key}` holds {value}; use finite numbers")]
    NonFiniteValue {
        /// The source name.
        file: String,
        /// The 1-based line.
        line: usize,
        /// Where the key is.
        scope: Scope,
        /// The key.
        key: String,
        /// The value given.
        value: f64,
    },
    /// Two keys were given that exclude each other.
    #[error("{file}:{line}: {scope}`{key}` cannot be given together with `{other}`: {why}")]
    ConflictingKeys {
        /// The source name.
        file: String,
        /// The 1-based line of `key`.
        line: usize,
        /// Where the keys are.
        scope: Scope,
        /// The key reported.
        key: String,
        /// The key it conflicts with.
        other: String,
        /// Why they exclude each other.
        why: &'static str,
    },
    /// A string, list or table that must have content is empty.
    #[error("{file}:{line}: {scope}`{key}` is empty: {why}")]
    EmptyValue {
        /// The source name.
        file: String,
        /// The 1-based line.
        line: usize,
        /// Where the key is.
        scope: Scope,
        /// The key.
        key: String,
        /// What belongs there.
        why: &'static str,
    },
    /// An exercise or part id with characters other than letters, digits, `-`, `_`, `.`.
    #[error("{file}:{line}: {scope}`{id}` is not a usable id: use letters, digits, `-`, `_` and `.`, starting with a letter or digit")]
    BadId {
        /// The source name.
        file: String,
        /// The 1-based line.
        line: usize,
        /// Where the key is.
        scope: Scope,
        /// Always `id`.
        key: String,
        /// The id given.
        id: String,
    },
    /// A name in `params` or `variables` that is not a usable symbol.
    #[error("{file}:{line}: {scope}`{key}` names a symbol `{name}` that {why}")]
    BadName {
        /// The source name.
        file: String,
        /// The 1-based line.
        line: usize,
        /// Where the key is.
        scope: Scope,
        /// The dotted key, e.g. `params.t`.
        key: String,
        /// The name given.
        name: String,
        /// What is wrong with it.
        why: &'static str,
    },
    /// The figure's labels do not match the function parts it overlays.
    #[error("{file}:{line}: {scope}`{key}` has {values} values but the exercise has {function_parts} function parts; without `equation` the figure overlays the function parts, one value each")]
    FigureMismatch {
        /// The source name.
        file: String,
        /// The 1-based line.
        line: usize,
        /// Always [`Scope::Figure`].
        scope: Scope,
        /// Always `values`.
        key: String,
        /// How many values the figure lists.
        values: usize,
        /// How many function parts the exercise has.
        function_parts: usize,
    },
    /// An expression does not parse (reported by the grading layer through
    /// [`Exercise::expression_error`]; the loader itself never parses expressions).
    #[error("{file}:{line}: {scope}`{key}` is not a valid expression: {message}")]
    BadExpression {
        /// The source name.
        file: String,
        /// The 1-based line.
        line: usize,
        /// Where the key is.
        scope: Scope,
        /// The key holding the expression.
        key: String,
        /// The parser's message.
        message: String,
    },
}

impl ExerciseError {
    /// The source name the error is in.
    pub fn file(&self) -> &str {
        self.parts().0
    }

    /// The 1-based line the error is on.
    pub fn line(&self) -> usize {
        self.parts().1
    }

    /// The offending key, when the error concerns one.
    pub fn key(&self) -> Option<&str> {
        self.parts().2.filter(|key| !key.is_empty())
    }

    fn parts(&self) -> (&str, usize, Option<&str>) {
        use ExerciseError as E;
        #[rustfmt::skip]
        let parts = match self {
            E::Toml { file, line, .. } => (file, *line, None),
            E::Datetime { file, line, key } => (file, *line, Some(key)),
            E::UnknownKey { file, line, key, .. } => (file, *line, Some(key)),
            E::KeyNotForKind { file, line, key, .. } => (file, *line, Some(key)),
            E::MissingKey { file, line, key, .. } => (file, *line, Some(key)),
            E::WrongType { file, line, key, .. } => (file, *line, Some(key)),
            E::UnknownKind { file, line, key, .. } => (file, *line, Some(key)),
            E::UnknownRegime { file, line, key, .. } => (file, *line, Some(key)),
            E::DuplicatePartId { file, line, key, .. } => (file, *line, Some(key)),
            E::DuplicateExerciseId { file, line, key, .. } => (file, *line, Some(key)),
            E::BadRange { file, line, key, .. } => (file, *line, Some(key)),
            E::BadTolerance { file, line, key, .. } => (file, *line, Some(key)),
            E::BadPoints { file, line, key, .. } => (file, *line, Some(key)),
            E::BadUntil { file, line, key, .. } => (file, *line, Some(key)),
            E::NonFiniteValue { file, line, key, .. } => (file, *line, Some(key)),
            E::ConflictingKeys { file, line, key, .. } => (file, *line, Some(key)),
            E::EmptyValue { file, line, key, .. } => (file, *line, Some(key)),
            E::BadId { file, line, key, .. } => (file, *line, Some(key)),
            E::BadName { file, line, key, .. } => (file, *line, Some(key)),
            E::FigureMismatch { file, line, key, .. } => (file, *line, Some(key)),
            E::BadExpression { file, line, key, .. } => (file, *line, Some(key)),
        };
        (parts.0.as_str(), parts.1, parts.2.map(String::as_str))
    }
}

fn did_you_mean(suggestion: &Option<String>) -> String {
    match suggestion {
        Some(s) => format!(" (did you mean `{s}`?)"),
        None => String::new(),
    }
}

fn suggestion_or_known(suggestion: &Option<String>, known: &[String]) -> String {
    match suggestion {
        Some(_) => did_you_mean(suggestion),
        None if known.is_empty() => String::new(),
        None => format!(" (known keys here: {})", known.join(", ")),
    }
}

fn kinds_taking(key: &str) -> String {
    let kinds: Vec<&str> = Kind::ALL
        .into_iter()
        .filter(|kind| kind.keys().contains(&key))
        .map(Kind::name)
        .collect();
    kinds.join(" and ")
}

fn range_problem(lo: f64, hi: f64) -> &'static str {
    if !lo.is_finite() || !hi.is_finite() {
        "is not finite; both ends must be finite numbers"
    } else {
        "has its lower end above its upper end; write [lo, hi] with lo <= hi"
    }
}

/// Accepts a regime name as a teacher or student may write it and returns its canonical
/// form from [`REGIMES`]: case is ignored, and spaces, hyphens and underscores may appear
/// anywhere (`Critically-Damped`, `over_damped`); `critical` and `critical damping` mean
/// critically damped, `no damping` means undamped, and `-ing` forms (`overdamping`) are
/// accepted too.
pub fn parse_regime(name: &str) -> Option<&'static str> {
    let squashed: String = name
        .chars()
        .filter(|c| !matches!(c, ' ' | '-' | '_' | '\t'))
        .flat_map(char::to_lowercase)
        .collect();
    match squashed.as_str() {
        "undamped" | "nodamping" | "undamping" => Some(REGIMES[0]),
        "underdamped" | "underdamping" => Some(REGIMES[1]),
        "criticallydamped" | "critical" | "criticaldamping" | "criticallydamping" => {
            Some(REGIMES[2])
        }
        "overdamped" | "overdamping" => Some(REGIMES[3]),
        _ => None,
    }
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

/// Parses the text of one exercise file. `source_name` (usually the file name) is used
/// only in error messages and stored in [`Exercise::file`]. Pure: no IO, no panics.
///
/// Errors come in document order where that is possible: unknown keys of a table first
/// (so a misspelt key is reported as a typo, not as a missing key), then the values, then
/// what is missing.
pub fn parse_exercise(source_name: &str, text: &str) -> Result<Exercise, ExerciseError> {
    let ctx = Ctx {
        file: source_name,
        text,
    };
    let root: Spanned<Raw> = toml::from_str(text).map_err(|e| ctx.toml_error(&e))?;
    let line = ctx.line(root.span());
    let entries = match root.into_inner() {
        Raw::Table(entries) => entries,
        // A TOML document is always a table; this arm only keeps the match total.
        _ => Vec::new(),
    };
    let mut top = Table::new(&ctx, Scope::Exercise, line, entries);
    top.check_keys(TOP_KEYS, &[], None)?;

    let (id, id_line) = top.id(top.line)?;
    let title = top.required_string("title", "every exercise needs a `title`")?;
    let source = top.string("source")?.map(|(s, _)| s);
    let statement = top.string("statement")?.map(|(s, _)| s);

    let (part_nodes, part_line) = match top.take("part") {
        None => {
            return Err(ctx.missing(
                Scope::Exercise,
                top.line,
                "part",
                "an exercise needs at least one [[part]] table",
            ))
        }
        Some((key_line, node)) => match node.get_ref() {
            Raw::Array(_) => match node.into_inner() {
                Raw::Array(items) => (items, key_line),
                _ => (Vec::new(), key_line),
            },
            other => {
                return Err(ctx.wrong_type(
                    Scope::Exercise,
                    ctx.line(node.span()),
                    "part",
                    "an array of tables ([[part]])",
                    other,
                ))
            }
        },
    };
    if part_nodes.is_empty() {
        return Err(ctx.empty(
            Scope::Exercise,
            part_line,
            "part",
            "an exercise needs at least one [[part]] table",
        ));
    }

    let mut parts: Vec<Part> = Vec::with_capacity(part_nodes.len());
    let mut first_lines: BTreeMap<String, usize> = BTreeMap::new();
    for (position, node) in part_nodes.into_iter().enumerate() {
        let part = parse_part(&ctx, position + 1, node)?;
        if let Some(&first_line) = first_lines.get(&part.id) {
            return Err(ExerciseError::DuplicatePartId {
                file: ctx.file.to_string(),
                line: part.line_of("id"),
                key: "id".to_string(),
                id: part.id,
                first_line,
            });
        }
        first_lines.insert(part.id.clone(), part.line_of("id"));
        parts.push(part);
    }

    let figure = match top.take("figure") {
        None => None,
        Some((_, node)) => Some(parse_figure(&ctx, node, &parts)?),
    };

    Ok(Exercise {
        id,
        title: title.0,
        source,
        statement,
        parts,
        figure,
        file: source_name.to_string(),
        line: id_line,
    })
}

const TOP_KEYS: &[&str] = &["id", "title", "source", "statement", "part", "figure"];
const PART_COMMON_KEYS: &[&str] = &["id", "prompt", "kind", "points", "tolerance"];
const FIGURE_KEYS: &[&str] = &[
    "title", "vary", "values", "until", "equation", "x0", "v0", "params",
];
/// Symbols a function or regime part may not bind: `t` is time and `x` the unknown.
const RESERVED_IN_EQUATIONS: &[&str] = &["t", "x"];

const FUNCTION_NEEDS: &str =
    "a function part needs either `answer` or all of `equation`, `x0` and `v0`";
const REFERENCE_CHOICE: &str =
    "`answer` gives the reference outright and replaces `equation`, `x0` and `v0`";
const REGIME_NEEDS: &str = "a regime part needs `equation` (the regime is computed from it) or `answer` (the regime named outright)";

fn parse_part(ctx: &Ctx<'_>, index: usize, node: Spanned<Raw>) -> Result<Part, ExerciseError> {
    let header_line = ctx.line(node.span());
    let entries = match node.get_ref() {
        Raw::Table(_) => match node.into_inner() {
            Raw::Table(entries) => entries,
            _ => Vec::new(),
        },
        other => {
            return Err(ctx.wrong_type(
                Scope::Exercise,
                header_line,
                "part",
                "an array of tables ([[part]])",
                other,
            ))
        }
    };
    // Peek at the id first so that every later message can name the part.
    let id_peek = entries.iter().find_map(|(k, v)| match v.get_ref() {
        Raw::Str(s) if k.get_ref() == "id" && is_id(s) => Some(s.clone()),
        _ => None,
    });
    let scope = Scope::Part { index, id: id_peek };
    let mut table = Table::new(ctx, scope, header_line, entries);

    // Peek at the kind so that suggestions for typos come from the keys of this kind.
    let kind_peek = table.entries.iter().find_map(|(k, v)| match v.get_ref() {
        Raw::Str(s) if k.get_ref() == "kind" => Kind::from_name(s),
        _ => None,
    });
    let mut all_part_keys: Vec<&'static str> = PART_COMMON_KEYS.to_vec();
    for key in Kind::ALL.into_iter().flat_map(|kind| kind.keys().iter()) {
        if !all_part_keys.contains(key) {
            all_part_keys.push(key);
        }
    }
    table.check_keys(&all_part_keys, &[], kind_peek)?;

    let (id, _) = table.id(header_line)?;
    let kind = table.kind()?;
    let kind_keys: Vec<&'static str> = PART_COMMON_KEYS
        .iter()
        .chain(kind.keys())
        .copied()
        .collect();
    table.check_keys(&kind_keys, &all_part_keys, Some(kind))?;

    let prompt = table.string("prompt")?.map(|(s, _)| s);
    let points = match table.number("points")? {
        None => DEFAULT_POINTS,
        Some((value, line)) if !value.is_finite() || value < 0.0 => {
            return Err(ExerciseError::BadPoints {
                file: ctx.file.to_string(),
                line,
                scope: table.scope.clone(),
                key: "points".to_string(),
                value,
            })
        }
        Some((value, _)) => value,
    };
    let tolerance = match table.number("tolerance")? {
        None => None,
        Some((value, line)) if !value.is_finite() || value <= 0.0 => {
            return Err(ExerciseError::BadTolerance {
                file: ctx.file.to_string(),
                line,
                scope: table.scope.clone(),
                key: "tolerance".to_string(),
                value,
            })
        }
        Some((value, _)) => Some(value),
    };

    let spec = match kind {
        Kind::Function => parse_function(&mut table)?,
        Kind::Formula => {
            let answer = table.required_expression("answer", "a formula part needs `answer`")?;
            let variables = table.ranges("variables", &[])?.ok_or_else(|| {
                ctx.missing(
                    table.scope.clone(),
                    header_line,
                    "variables",
                    "a formula part needs `variables`, each with a range [lo, hi] to sample",
                )
            })?;
            if variables.is_empty() {
                return Err(ctx.empty(
                    table.scope.clone(),
                    table.line_of("variables"),
                    "variables",
                    "a formula part needs at least one variable; an answer without variables is a number part",
                ));
            }
            let require = table.expression("require")?;
            PartSpec::Formula {
                answer,
                variables,
                require,
            }
        }
        Kind::Number => PartSpec::Number {
            answer: table.required_expression("answer", "a number part needs `answer`")?,
            unit: table.string("unit")?.map(|(s, _)| s),
        },
        Kind::Regime => parse_regime_part(&mut table)?,
    };

    Ok(Part {
        id,
        prompt,
        points,
        tolerance,
        spec,
        line: header_line,
        lines: table.lines,
    })
}

fn parse_function(table: &mut Table<'_>) -> Result<PartSpec, ExerciseError> {
    let answer = table.expression("answer")?;
    let equation = table.expression("equation")?;
    let x0 = table.expression("x0")?;
    let v0 = table.expression("v0")?;
    if answer.is_some() {
        for (key, value) in [("equation", &equation), ("x0", &x0), ("v0", &v0)] {
            if value.is_some() {
                return Err(table.conflict(key, "answer", REFERENCE_CHOICE));
            }
        }
    } else {
        for (key, value) in [("equation", &equation), ("x0", &x0), ("v0", &v0)] {
            if value.is_none() {
                return Err(table.ctx.missing(
                    table.scope.clone(),
                    table.line,
                    key,
                    FUNCTION_NEEDS,
                ));
            }
        }
    }
    let params = table
        .expression_map("params", RESERVED_IN_EQUATIONS)?
        .unwrap_or_default();
    let variables = table
        .ranges("variables", RESERVED_IN_EQUATIONS)?
        .unwrap_or_default();
    if let Some(name) = params.keys().find(|name| variables.contains_key(*name)) {
        let key = format!("variables.{name}");
        let other = format!("params.{name}");
        return Err(ExerciseError::ConflictingKeys {
            file: table.ctx.file.to_string(),
            line: table.line_of("variables"),
            scope: table.scope.clone(),
            key,
            other,
            why: "a symbol is either fixed (`params`) or sampled (`variables`), not both",
        });
    }
    let until = table.until()?;
    let partial_credit = table.boolean("partial_credit")?.unwrap_or(false);
    Ok(PartSpec::Function {
        equation,
        x0,
        v0,
        answer,
        params,
        variables,
        until,
        partial_credit,
    })
}

fn parse_regime_part(table: &mut Table<'_>) -> Result<PartSpec, ExerciseError> {
    let equation = table.expression("equation")?;
    let answer = match table.string("answer")? {
        None => None,
        Some((value, line)) => match parse_regime(&value) {
            Some(canonical) => Some(canonical.to_string()),
            None => {
                let suggestion = suggest(&value, &REGIMES).map(str::to_string);
                return Err(ExerciseError::UnknownRegime {
                    file: table.ctx.file.to_string(),
                    line,
                    scope: table.scope.clone(),
                    key: "answer".to_string(),
                    value,
                    suggestion,
                });
            }
        },
    };
    match (&equation, &answer) {
        (Some(_), Some(_)) => {
            return Err(table.conflict(
                "answer",
                "equation",
                "`answer` names the regime outright and replaces `equation`",
            ))
        }
        (None, None) => {
            return Err(table.ctx.missing(
                table.scope.clone(),
                table.line,
                "equation",
                REGIME_NEEDS,
            ))
        }
        _ => {}
    }
    let params = table
        .expression_map("params", RESERVED_IN_EQUATIONS)?
        .unwrap_or_default();
    Ok(PartSpec::Regime {
        equation,
        params,
        answer,
    })
}

fn parse_figure(
    ctx: &Ctx<'_>,
    node: Spanned<Raw>,
    parts: &[Part],
) -> Result<FigureSpec, ExerciseError> {
    let line = ctx.line(node.span());
    let entries = match node.get_ref() {
        Raw::Table(_) => match node.into_inner() {
            Raw::Table(entries) => entries,
            _ => Vec::new(),
        },
        other => {
            return Err(ctx.wrong_type(
                Scope::Exercise,
                line,
                "figure",
                "a table, e.g. figure = { vary = \"c\", values = [0, 5] }",
                other,
            ))
        }
    };
    let mut table = Table::new(ctx, Scope::Figure, line, entries);
    table.check_keys(FIGURE_KEYS, &[], None)?;

    let title = table.string("title")?.map(|(s, _)| s);
    let vary = match table.string("vary")? {
        None => None,
        Some((name, line)) => {
            if let Some(why) = symbol_problem(&name, &[]) {
                return Err(ExerciseError::BadName {
                    file: ctx.file.to_string(),
                    line,
                    scope: Scope::Figure,
                    key: "vary".to_string(),
                    name,
                    why,
                });
            }
            Some(name)
        }
    };
    let values = table.number_list("values")?;
    let until = table.until()?;
    let equation = table.expression("equation")?;
    let x0 = table.expression("x0")?;
    let v0 = table.expression("v0")?;
    let params = table.expression_map("params", &[])?.unwrap_or_default();

    match (&vary, &values) {
        (Some(_), None) => {
            return Err(ctx.missing(
                Scope::Figure,
                line,
                "values",
                "`vary` needs the list of `values` it takes, one curve each",
            ))
        }
        (None, Some(_)) => {
            return Err(ctx.missing(
                Scope::Figure,
                line,
                "vary",
                "`values` needs `vary`, the symbol they are values of",
            ))
        }
        (Some(_), Some(v)) if v.is_empty() => {
            return Err(ctx.empty(
                Scope::Figure,
                table.line_of("values"),
                "values",
                "list at least one value for the symbol named by `vary`",
            ))
        }
        _ => {}
    }
    let given = [
        ("equation", equation.is_some()),
        ("x0", x0.is_some()),
        ("v0", v0.is_some()),
    ];
    if given.iter().any(|(_, present)| *present) {
        if let Some((key, _)) = given.iter().find(|(_, present)| !*present) {
            return Err(ctx.missing(
                Scope::Figure,
                line,
                key,
                "a figure with its own initial-value problem needs all of `equation`, `x0` and `v0`",
            ));
        }
    } else if let Some(values) = &values {
        let function_parts = parts
            .iter()
            .filter(|part| part.kind() == Kind::Function)
            .count();
        if values.len() != function_parts {
            return Err(ExerciseError::FigureMismatch {
                file: ctx.file.to_string(),
                line: table.line_of("values"),
                scope: Scope::Figure,
                key: "values".to_string(),
                values: values.len(),
                function_parts,
            });
        }
    }

    Ok(FigureSpec {
        title,
        vary,
        values: values.unwrap_or_default(),
        until,
        equation,
        x0,
        v0,
        params,
        line,
    })
}

// ---------------------------------------------------------------------------------------
// Reading TOML with spans.

/// A TOML value with the span of every key and value, so that errors can name lines.
/// toml 0.8 fills `Spanned<T>` at any depth, keys included, which a plain `toml::Table`
/// cannot do.
#[derive(Debug)]
enum Raw {
    Str(String),
    Int(i64),
    Float(f64),
    Bool(bool),
    Array(Vec<Spanned<Raw>>),
    Table(Vec<(Spanned<String>, Spanned<Raw>)>),
}

impl Raw {
    fn type_name(&self) -> &'static str {
        match self {
            Raw::Str(_) => "a string",
            Raw::Int(_) => "an integer",
            Raw::Float(_) => "a float",
            Raw::Bool(_) => "a boolean",
            Raw::Array(_) => "an array",
            Raw::Table(_) => "a table",
        }
    }

    fn as_f64(&self) -> Option<f64> {
        match self {
            // Integers in exercise files are small; the conversion is exact below 2^53.
            Raw::Int(i) => Some(*i as f64),
            Raw::Float(x) => Some(*x),
            _ => None,
        }
    }
}

impl<'de> Deserialize<'de> for Raw {
    fn deserialize<D: Deserializer<'de>>(deserializer: D) -> Result<Self, D::Error> {
        struct RawVisitor;

        impl<'de> Visitor<'de> for RawVisitor {
            type Value = Raw;

            fn expecting(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
                f.write_str("a TOML value")
            }

            fn visit_bool<E>(self, v: bool) -> Result<Raw, E> {
                Ok(Raw::Bool(v))
            }

            fn visit_i64<E>(self, v: i64) -> Result<Raw, E> {
                Ok(Raw::Int(v))
            }

            fn visit_u64<E: serde::de::Error>(self, v: u64) -> Result<Raw, E> {
                i64::try_from(v)
                    .map(Raw::Int)
                    .map_err(|_| E::custom("integer out of range"))
            }

            fn visit_f64<E>(self, v: f64) -> Result<Raw, E> {
                Ok(Raw::Float(v))
            }

            fn visit_str<E>(self, v: &str) -> Result<Raw, E> {
                Ok(Raw::Str(v.to_string()))
            }

            fn visit_string<E>(self, v: String) -> Result<Raw, E> {
                Ok(Raw::Str(v))
            }

            fn visit_seq<A: SeqAccess<'de>>(self, mut seq: A) -> Result<Raw, A::Error> {
                let mut items = Vec::new();
                while let Some(item) = seq.next_element()? {
                    items.push(item);
                }
                Ok(Raw::Array(items))
            }

            fn visit_map<A: MapAccess<'de>>(self, mut map: A) -> Result<Raw, A::Error> {
                let mut entries = Vec::new();
                while let Some(key) = map.next_key::<Spanned<String>>()? {
                    let value = map.next_value()?;
                    entries.push((key, value));
                }
                Ok(Raw::Table(entries))
            }
        }

        deserializer.deserialize_any(RawVisitor)
    }
}

/// The file being parsed: its name for messages and its text for line numbers.
struct Ctx<'a> {
    file: &'a str,
    text: &'a str,
}

impl Ctx<'_> {
    /// The 1-based line holding byte `span.start`.
    fn line(&self, span: Range<usize>) -> usize {
        let end = span.start.min(self.text.len());
        let newlines = self.text.as_bytes()[..end]
            .iter()
            .filter(|&&b| b == b'\n')
            .count();
        newlines + 1
    }

    fn toml_error(&self, error: &toml::de::Error) -> ExerciseError {
        let span = error.span().unwrap_or(0..0);
        let line = self.line(span.clone());
        // toml 0.8 presents a date-time to serde as a map with a private marker key, which
        // `Spanned<String>` keys reject; recognise that and say what is actually wrong.
        if error.message().contains("$__toml_private_datetime") {
            return ExerciseError::Datetime {
                file: self.file.to_string(),
                line,
                key: self.key_before(span.start),
            };
        }
        ExerciseError::Toml {
            file: self.file.to_string(),
            line,
            // Some toml messages span lines; keep ours to one line, like every other error.
            message: error
                .message()
                .trim()
                .lines()
                .map(str::trim)
                .collect::<Vec<_>>()
                .join("; "),
        }
    }

    /// Best effort: the bare key written before the `=` that precedes byte `offset`.
    fn key_before(&self, offset: usize) -> String {
        let before = self.text.get(..offset).unwrap_or("");
        let line_start = before.rfind('\n').map_or(0, |i| i + 1);
        let head = before[line_start..].trim_end();
        let Some(head) = head.strip_suffix('=') else {
            return String::new();
        };
        let head = head.trim_end();
        let start = head
            .rfind(|c: char| !(c.is_ascii_alphanumeric() || matches!(c, '_' | '-' | '.')))
            .map_or(0, |i| i + 1);
        head[start..].to_string()
    }

    fn missing(&self, scope: Scope, line: usize, key: &str, why: &'static str) -> ExerciseError {
        ExerciseError::MissingKey {
            file: self.file.to_string(),
            line,
            scope,
            key: key.to_string(),
            why,
        }
    }

    fn empty(&self, scope: Scope, line: usize, key: &str, why: &'static str) -> ExerciseError {
        ExerciseError::EmptyValue {
            file: self.file.to_string(),
            line,
            scope,
            key: key.to_string(),
            why,
        }
    }

    fn wrong_type(
        &self,
        scope: Scope,
        line: usize,
        key: &str,
        expected: &'static str,
        found: &Raw,
    ) -> ExerciseError {
        ExerciseError::WrongType {
            file: self.file.to_string(),
            line,
            scope,
            key: key.to_string(),
            expected,
            found: found.type_name(),
        }
    }
}

/// Symbol names and their sampling ranges `[lo, hi]`.
type Ranges = BTreeMap<String, (f64, f64)>;

/// One TOML table being read: keys are taken out as they are used, and the line of each
/// taken key is remembered.
struct Table<'a> {
    ctx: &'a Ctx<'a>,
    scope: Scope,
    line: usize,
    entries: Vec<(Spanned<String>, Spanned<Raw>)>,
    lines: BTreeMap<String, usize>,
}

impl<'a> Table<'a> {
    fn new(
        ctx: &'a Ctx<'a>,
        scope: Scope,
        line: usize,
        entries: Vec<(Spanned<String>, Spanned<Raw>)>,
    ) -> Self {
        Table {
            ctx,
            scope,
            line,
            entries,
            lines: BTreeMap::new(),
        }
    }

    fn line_of(&self, key: &str) -> usize {
        self.lines.get(key).copied().unwrap_or(self.line)
    }

    /// Rejects, in document order, any key not in `allowed`: keys in `elsewhere` are known
    /// to other kinds of part and get [`ExerciseError::KeyNotForKind`]; the rest are
    /// unknown, with a suggestion drawn from the keys of `kind` when it is known.
    fn check_keys(
        &self,
        allowed: &[&str],
        elsewhere: &[&str],
        kind: Option<Kind>,
    ) -> Result<(), ExerciseError> {
        for (key, _) in &self.entries {
            let name = key.get_ref().as_str();
            if allowed.contains(&name) {
                continue;
            }
            let line = self.ctx.line(key.span());
            if let (true, Some(kind)) = (elsewhere.contains(&name), kind) {
                return Err(ExerciseError::KeyNotForKind {
                    file: self.ctx.file.to_string(),
                    line,
                    scope: self.scope.clone(),
                    key: name.to_string(),
                    kind,
                });
            }
            let candidates: Vec<&str> = match kind {
                Some(kind) => PART_COMMON_KEYS
                    .iter()
                    .chain(kind.keys())
                    .copied()
                    .collect(),
                None => allowed.to_vec(),
            };
            let suggestion = suggest(name, &candidates)
                .or_else(|| suggest(name, allowed))
                .map(str::to_string);
            return Err(ExerciseError::UnknownKey {
                file: self.ctx.file.to_string(),
                line,
                scope: self.scope.clone(),
                key: name.to_string(),
                suggestion,
                known: candidates.iter().map(|s| s.to_string()).collect(),
            });
        }
        Ok(())
    }

    /// Removes `key` and returns the line of the key and its value.
    fn take(&mut self, key: &str) -> Option<(usize, Spanned<Raw>)> {
        let position = self.entries.iter().position(|(k, _)| k.get_ref() == key)?;
        let (k, value) = self.entries.remove(position);
        let line = self.ctx.line(k.span());
        self.lines.insert(key.to_string(), line);
        Some((line, value))
    }

    fn conflict(&self, key: &str, other: &str, why: &'static str) -> ExerciseError {
        ExerciseError::ConflictingKeys {
            file: self.ctx.file.to_string(),
            line: self.line_of(key),
            scope: self.scope.clone(),
            key: key.to_string(),
            other: other.to_string(),
            why,
        }
    }

    fn string(&mut self, key: &str) -> Result<Option<(String, usize)>, ExerciseError> {
        let Some((_, node)) = self.take(key) else {
            return Ok(None);
        };
        let line = self.ctx.line(node.span());
        match node.into_inner() {
            Raw::Str(s) => Ok(Some((s, line))),
            other => Err(self
                .ctx
                .wrong_type(self.scope.clone(), line, key, "a string", &other)),
        }
    }

    fn required_string(
        &mut self,
        key: &str,
        why: &'static str,
    ) -> Result<(String, usize), ExerciseError> {
        match self.string(key)? {
            None => Err(self.ctx.missing(self.scope.clone(), self.line, key, why)),
            Some((s, line)) if s.trim().is_empty() => {
                Err(self.ctx.empty(self.scope.clone(), line, key, why))
            }
            Some(found) => Ok(found),
        }
    }

    /// A string holding an expression: must not be blank.
    fn expression(&mut self, key: &str) -> Result<Option<String>, ExerciseError> {
        let Some((_, node)) = self.take(key) else {
            return Ok(None);
        };
        let line = self.ctx.line(node.span());
        match node.into_inner() {
            Raw::Str(s) if s.trim().is_empty() => Err(self.ctx.empty(
                self.scope.clone(),
                line,
                key,
                "write an expression, e.g. \"10\" or \"exp(-t)*cos(2*t)\"",
            )),
            Raw::Str(s) => Ok(Some(s)),
            other => Err(self.ctx.wrong_type(
                self.scope.clone(),
                line,
                key,
                "a string holding an expression (quote it: \"10\")",
                &other,
            )),
        }
    }

    fn required_expression(
        &mut self,
        key: &str,
        why: &'static str,
    ) -> Result<String, ExerciseError> {
        self.expression(key)?
            .ok_or_else(|| self.ctx.missing(self.scope.clone(), self.line, key, why))
    }

    fn number(&mut self, key: &str) -> Result<Option<(f64, usize)>, ExerciseError> {
        let Some((_, node)) = self.take(key) else {
            return Ok(None);
        };
        let line = self.ctx.line(node.span());
        match node.get_ref().as_f64() {
            Some(x) => Ok(Some((x, line))),
            None => {
                Err(self
                    .ctx
                    .wrong_type(self.scope.clone(), line, key, "a number", node.get_ref()))
            }
        }
    }

    fn boolean(&mut self, key: &str) -> Result<Option<bool>, ExerciseError> {
        let Some((_, node)) = self.take(key) else {
            return Ok(None);
        };
        let line = self.ctx.line(node.span());
        match node.get_ref() {
            Raw::Bool(b) => Ok(Some(*b)),
            other => Err(self.ctx.wrong_type(
                self.scope.clone(),
                line,
                key,
                "a boolean (true or false)",
                other,
            )),
        }
    }

    fn until(&mut self) -> Result<Option<f64>, ExerciseError> {
        match self.number("until")? {
            Some((value, line)) if !value.is_finite() || value <= 0.0 => {
                Err(ExerciseError::BadUntil {
                    file: self.ctx.file.to_string(),
                    line,
                    scope: self.scope.clone(),
                    key: "until".to_string(),
                    value,
                })
            }
            other => Ok(other.map(|(value, _)| value)),
        }
    }

    fn number_list(&mut self, key: &str) -> Result<Option<Vec<f64>>, ExerciseError> {
        let Some((_, node)) = self.take(key) else {
            return Ok(None);
        };
        let line = self.ctx.line(node.span());
        let Raw::Array(items) = node.get_ref() else {
            return Err(self.ctx.wrong_type(
                self.scope.clone(),
                line,
                key,
                "an array of numbers",
                node.get_ref(),
            ));
        };
        let mut values = Vec::with_capacity(items.len());
        for item in items {
            let item_line = self.ctx.line(item.span());
            let Some(value) = item.get_ref().as_f64() else {
                return Err(self.ctx.wrong_type(
                    self.scope.clone(),
                    item_line,
                    key,
                    "an array of numbers",
                    item.get_ref(),
                ));
            };
            if !value.is_finite() {
                return Err(ExerciseError::NonFiniteValue {
                    file: self.ctx.file.to_string(),
                    line: item_line,
                    scope: self.scope.clone(),
                    key: key.to_string(),
                    value,
                });
            }
            values.push(value);
        }
        Ok(Some(values))
    }

    /// A table whose entries each pass through `entry`, keyed by valid symbol names.
    fn symbol_table<T>(
        &mut self,
        key: &str,
        reserved: &[&str],
        expected: &'static str,
        mut entry: impl FnMut(&Self, String, usize, &Raw) -> Result<T, ExerciseError>,
    ) -> Result<Option<BTreeMap<String, T>>, ExerciseError> {
        let Some((_, node)) = self.take(key) else {
            return Ok(None);
        };
        let line = self.ctx.line(node.span());
        let Raw::Table(entries) = node.get_ref() else {
            return Err(self.ctx.wrong_type(
                self.scope.clone(),
                line,
                key,
                expected,
                node.get_ref(),
            ));
        };
        let mut map = BTreeMap::new();
        for (name, value) in entries {
            let dotted = format!("{key}.{}", name.get_ref());
            let name_line = self.ctx.line(name.span());
            if let Some(why) = symbol_problem(name.get_ref(), reserved) {
                return Err(ExerciseError::BadName {
                    file: self.ctx.file.to_string(),
                    line: name_line,
                    scope: self.scope.clone(),
                    key: dotted,
                    name: name.get_ref().clone(),
                    why,
                });
            }
            let value_line = self.ctx.line(value.span());
            let item = entry(self, dotted, value_line, value.get_ref())?;
            map.insert(name.get_ref().clone(), item);
        }
        Ok(Some(map))
    }

    fn expression_map(
        &mut self,
        key: &str,
        reserved: &[&str],
    ) -> Result<Option<BTreeMap<String, String>>, ExerciseError> {
        self.symbol_table(
            key,
            reserved,
            "a table of expressions, e.g. { m = \"5\", k = \"10\" }",
            |table, dotted, line, value| match value {
                Raw::Str(s) if s.trim().is_empty() => Err(table.ctx.empty(
                    table.scope.clone(),
                    line,
                    &dotted,
                    "give the symbol's value as an expression, e.g. \"5\"",
                )),
                Raw::Str(s) => Ok(s.clone()),
                other => Err(table.ctx.wrong_type(
                    table.scope.clone(),
                    line,
                    &dotted,
                    "a string holding an expression (quote it: \"5\")",
                    other,
                )),
            },
        )
    }

    fn ranges(&mut self, key: &str, reserved: &[&str]) -> Result<Option<Ranges>, ExerciseError> {
        self.symbol_table(
            key,
            reserved,
            "a table of ranges, e.g. { m = [1, 10] }",
            |table, dotted, line, value| {
                let ends = match value {
                    Raw::Array(items) if items.len() == 2 => {
                        items[0].get_ref().as_f64().zip(items[1].get_ref().as_f64())
                    }
                    _ => None,
                };
                let Some((lo, hi)) = ends else {
                    let found = match value {
                        Raw::Array(_) => "an array that is not two numbers",
                        other => other.type_name(),
                    };
                    return Err(ExerciseError::WrongType {
                        file: table.ctx.file.to_string(),
                        line,
                        scope: table.scope.clone(),
                        key: dotted,
                        expected: "a range [lo, hi] of two numbers",
                        found,
                    });
                };
                if !lo.is_finite() || !hi.is_finite() || lo > hi {
                    return Err(ExerciseError::BadRange {
                        file: table.ctx.file.to_string(),
                        line,
                        scope: table.scope.clone(),
                        key: dotted,
                        lo,
                        hi,
                    });
                }
                Ok((lo, hi))
            },
        )
    }

    /// The table's `id`: required, a non-empty run of letters, digits, `-`, `_`, `.`.
    fn id(&mut self, table_line: usize) -> Result<(String, usize), ExerciseError> {
        let why = match self.scope {
            Scope::Exercise => "every exercise needs an `id`, which submissions name",
            _ => "every part needs an `id`, unique within the exercise",
        };
        let Some((id, _)) = self.string("id")? else {
            return Err(self.ctx.missing(self.scope.clone(), table_line, "id", why));
        };
        let line = self.line_of("id");
        if !is_id(&id) {
            return Err(ExerciseError::BadId {
                file: self.ctx.file.to_string(),
                line,
                scope: self.scope.clone(),
                key: "id".to_string(),
                id,
            });
        }
        Ok((id, line))
    }

    fn kind(&mut self) -> Result<Kind, ExerciseError> {
        let Some((name, line)) = self.string("kind")? else {
            return Err(self.ctx.missing(
                self.scope.clone(),
                self.line,
                "kind",
                "every part needs a `kind`: function, formula, number or regime",
            ));
        };
        Kind::from_name(&name).ok_or_else(|| {
            let names = Kind::ALL.map(Kind::name);
            ExerciseError::UnknownKind {
                file: self.ctx.file.to_string(),
                line,
                scope: self.scope.clone(),
                key: "kind".to_string(),
                suggestion: suggest(&name, &names).map(str::to_string),
                kind: name,
            }
        })
    }
}

fn is_id(s: &str) -> bool {
    let mut chars = s.chars();
    matches!(chars.next(), Some(c) if c.is_ascii_alphanumeric())
        && chars.all(|c| c.is_ascii_alphanumeric() || matches!(c, '-' | '_' | '.'))
}

/// Why `name` cannot be a symbol, if it cannot: symbols are ASCII identifiers, and the
/// `reserved` ones already mean something.
fn symbol_problem(name: &str, reserved: &[&str]) -> Option<&'static str> {
    let mut chars = name.chars();
    let identifier = matches!(chars.next(), Some(c) if c.is_ascii_alphabetic())
        && chars.all(|c| c.is_ascii_alphanumeric() || c == '_');
    if !identifier {
        Some("is not a name: use a letter followed by letters, digits or `_`")
    } else if reserved.contains(&name) {
        Some("is reserved here: `t` is time and `x` the unknown function")
    } else {
        None
    }
}

/// The candidate closest to `word` by optimal-string-alignment distance (a typo counts an
/// insertion, deletion, substitution or swap of neighbours as one edit), if it is close
/// enough to be a plausible typo: at most 1 edit for words of up to 4 characters, 2 up to
/// 8, 3 beyond.
fn suggest<'c>(word: &str, candidates: &[&'c str]) -> Option<&'c str> {
    let lower = word.to_lowercase();
    let limit = match lower.chars().count() {
        0..=4 => 1,
        5..=8 => 2,
        _ => 3,
    };
    candidates
        .iter()
        .map(|&c| (edit_distance(&lower, c), c))
        .filter(|&(d, _)| d <= limit)
        .min_by_key(|&(d, _)| d)
        .map(|(_, c)| c)
}

fn edit_distance(a: &str, b: &str) -> usize {
    let a: Vec<char> = a.chars().collect();
    let b: Vec<char> = b.chars().collect();
    // Keys longer than this are not typos of ours; skip the quadratic table for them.
    if a.len() > 64 || b.len() > 64 {
        return usize::MAX;
    }
    let width = b.len() + 1;
    let mut d = vec![0usize; (a.len() + 1) * width];
    for i in 0..=a.len() {
        d[i * width] = i;
    }
    for (j, cell) in d.iter_mut().enumerate().take(width) {
        *cell = j;
    }
    for i in 1..=a.len() {
        for j in 1..=b.len() {
            let cost = usize::from(a[i - 1] != b[j - 1]);
            let mut best = (d[(i - 1) * width + j] + 1)
                .min(d[i * width + j - 1] + 1)
                .min(d[(i - 1) * width + j - 1] + cost);
            if i > 1 && j > 1 && a[i - 1] == b[j - 2] && a[i - 2] == b[j - 1] {
                best = best.min(d[(i - 2) * width + j - 2] + 1);
            }
            d[i * width + j] = best;
        }
    }
    d[a.len() * width + b.len()]
}

#[cfg(test)]
mod tests {
    use super::*;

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
        let ctx = Ctx {
            file: "f",
            text: "a = 1\nwhen = 1979-05-27\n",
        };
        assert_eq!(ctx.key_before(13), "when");
        assert_eq!(ctx.key_before(0), "");
    }
}
