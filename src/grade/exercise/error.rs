//! The error an exercise file can produce, where it is, and the helpers its messages use.

use std::fmt;

use super::Kind;
#[cfg(doc)]
use super::{check_unique_ids, Exercise};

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
    /// The `[draw]` table.
    Draw,
}

impl fmt::Display for Scope {
    /// Renders the prefix of a message: empty, `part "c5": `, `part 2: ` or `figure: `.
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            Scope::Exercise => Ok(()),
            Scope::Part { id: Some(id), .. } => write!(f, "part \"{id}\": "),
            Scope::Part { index, id: None } => write!(f, "part {index}: "),
            Scope::Figure => f.write_str("figure: "),
            Scope::Draw => f.write_str("draw: "),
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
    #[error("{file}:{line}: {scope}unknown kind `{kind}`{}; use one of {}", did_you_mean(.suggestion), Kind::names())]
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
    /// A `feedback` value that is not a policy.
    #[error("{file}:{line}: {scope}`feedback = \"{value}\"` is not a feedback policy; use \"verdict\" (right or wrong only), \"hint\" (the mistake named, without the reference's values; the default) or \"full\" (with the values)")]
    UnknownPolicy {
        /// The source name.
        file: String,
        /// The 1-based line.
        line: usize,
        /// Where the key is.
        scope: Scope,
        /// Always `feedback`.
        key: String,
        /// The value the file gave.
        value: String,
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
    /// `points` is not a number from 0 to [`super::MAX_POINTS`].
    #[error("{file}:{line}: {scope}`{key}` must be a number from 0 to 1000, not {}", crate::symbolic::print::float(*value))]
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
    /// A `step` of a drawn range that is not greater than 0, or that gives too many values.
    #[error("{file}:{line}: {scope}`{key}` {why}")]
    BadStep {
        /// The source name.
        file: String,
        /// The 1-based line.
        line: usize,
        /// Where the key is.
        scope: Scope,
        /// The dotted key, e.g. `draw.m.step`.
        key: String,
        /// What is wrong.
        why: String,
    },
    /// A figure's `values` list more curves than a figure draws
    /// ([`crate::plot::MOST_CURVES`]).
    #[error("{file}:{line}: {scope}`{key}` lists {values} values, one curve each; a figure draws at most {most}")]
    TooManyCurves {
        /// The source name.
        file: String,
        /// The 1-based line.
        line: usize,
        /// Always [`Scope::Figure`].
        scope: Scope,
        /// Always `values`.
        key: String,
        /// How many values it lists.
        values: usize,
        /// The most a figure draws.
        most: usize,
    },
    /// No draw satisfies the `[draw]` table's `require`, or none gives its computed
    /// values finite values.
    #[error("{file}:{line}: {scope}no draw was found: {why}")]
    InfeasibleDraw {
        /// The source name.
        file: String,
        /// The 1-based line of `require`.
        line: usize,
        /// Always [`Scope::Draw`].
        scope: Scope,
        /// `require`, or `value` when the computed values are to blame.
        key: String,
        /// What failed and what was tried.
        why: String,
    },
    /// A computed value or a `require` of the `[draw]` table that is not a finite
    /// number for a large share of the combinations (more than
    /// [`crate::grade::variant::UNTOLD_REFUSALS`]), which would narrow the draw
    /// without a word.
    #[error("{file}:{line}: {scope}`{key}` narrows the draw: {why}")]
    NarrowedDraw {
        /// The source name.
        file: String,
        /// The 1-based line of the computed value or of the condition.
        line: usize,
        /// Always [`Scope::Draw`].
        scope: Scope,
        /// `draw.NAME.value` or `require`.
        key: String,
        /// Which expression, how often and where.
        why: String,
    },
    /// A `{…}` placeholder of a statement or prompt that cannot be filled in.
    #[error("{file}:{line}: {scope}`{key}`: the placeholder `{{{placeholder}}}` {why}")]
    BadTemplate {
        /// The source name.
        file: String,
        /// The 1-based line of the key.
        line: usize,
        /// Where the key is.
        scope: Scope,
        /// `statement` or `prompt`.
        key: String,
        /// The placeholder's text, without the braces.
        placeholder: String,
        /// What is wrong with it.
        why: String,
    },
    /// A `unit` the unit table does not know.
    #[error("{file}:{line}: {scope}`{unit}` is not a unit this program knows: {problem}")]
    UnknownUnit {
        /// The source name.
        file: String,
        /// The 1-based line.
        line: usize,
        /// Where the key is.
        scope: Scope,
        /// Always `unit`.
        key: String,
        /// The unit given.
        unit: String,
        /// Why it does not read (names the known units).
        problem: String,
    },
    /// A value that must be one of a few words.
    #[error("{file}:{line}: {scope}`{key} = \"{value}\"`{} is not allowed here; use {choices}", did_you_mean(.suggestion))]
    BadChoice {
        /// The source name.
        file: String,
        /// The 1-based line.
        line: usize,
        /// Where the key is.
        scope: Scope,
        /// The key.
        key: String,
        /// The value given.
        value: String,
        /// The closest allowed value, if one is close.
        suggestion: Option<String>,
        /// What is allowed.
        choices: String,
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
            E::UnknownPolicy { file, line, key, .. } => (file, *line, Some(key)),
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
            E::TooManyCurves { file, line, key, .. } => (file, *line, Some(key)),
            E::BadExpression { file, line, key, .. } => (file, *line, Some(key)),
            E::BadStep { file, line, key, .. } => (file, *line, Some(key)),
            E::InfeasibleDraw { file, line, key, .. } => (file, *line, Some(key)),
            E::NarrowedDraw { file, line, key, .. } => (file, *line, Some(key)),
            E::BadTemplate { file, line, key, .. } => (file, *line, Some(key)),
            E::UnknownUnit { file, line, key, .. } => (file, *line, Some(key)),
            E::BadChoice { file, line, key, .. } => (file, *line, Some(key)),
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
