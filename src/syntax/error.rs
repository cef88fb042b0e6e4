//! Parse errors and warnings as data: a kind with named fields, and the span
//! of the offending text. Rendering (the caret, the line) is separate, in
//! [`super::diagnostic`].

use super::span::Span;

/// Something wrong with typed input, and where.
#[derive(Clone, Debug, PartialEq, Eq, thiserror::Error, serde::Serialize)]
#[error("{kind}")]
pub struct ParseError {
    /// What is wrong.
    pub kind: ParseErrorKind,
    /// Where, in bytes of the input.
    pub span: Span,
}

impl ParseError {
    /// An error of `kind` at `span`.
    pub fn new(kind: ParseErrorKind, span: Span) -> Self {
        ParseError { kind, span }
    }

    /// A case the grammar rules out, reached anyway: a bug, not a mistake
    /// in the input. Debug builds and tests stop here (rust-analyzer's
    /// `never!` habit), so that the bug is found; a release build returns
    /// this typed error rather than inventing a reading.
    pub(crate) fn impossible(what: &str, span: Span) -> Self {
        debug_assert!(false, "impossible case reached: {what}");
        ParseError::new(
            ParseErrorKind::Internal {
                what: what.to_string(),
            },
            span,
        )
    }
}

/// The mistakes a person can make when typing an expression or equation.
/// Messages are lowercase and say what to do.
#[derive(Clone, Debug, PartialEq, Eq, thiserror::Error, serde::Serialize)]
#[serde(tag = "kind", rename_all = "snake_case")]
pub enum ParseErrorKind {
    /// Nothing was typed.
    #[error("the input is empty; type an expression such as `2*exp(-t)`")]
    Empty,
    /// The input is longer than [`super::limits::MAX_INPUT_BYTES`].
    #[error("the input is {len} bytes long; at most {max} are read")]
    TooLong {
        /// Its length.
        len: usize,
        /// The limit.
        max: usize,
    },
    /// Brackets or operators nest deeper than the limit.
    #[error("the expression nests more than {max} levels deep; simplify it")]
    TooDeep {
        /// The limit.
        max: usize,
    },
    /// A `(` without its `)`.
    #[error("missing `{close}` for the `{open}` at column {column}")]
    MissingClosingParen {
        /// The opening bracket.
        open: char,
        /// The bracket that would close it.
        close: char,
        /// Its 1-based column.
        column: usize,
    },
    /// A `)` without a `(`.
    #[error("`{close}` has no matching `{open}`; remove it or add the `{open}`")]
    UnmatchedClosingParen {
        /// The closing bracket.
        close: char,
        /// The bracket it needs before it.
        open: char,
    },
    /// `(` closed by `]` or the like.
    #[error("`{found}` closes the `{open}` at column {column}; use `{expected}`")]
    MismatchedBracket {
        /// The bracket found.
        found: char,
        /// The bracket that would match.
        expected: char,
        /// The opening bracket.
        open: char,
        /// Its 1-based column.
        column: usize,
    },
    /// The input stops where something more is needed.
    #[error("the input ends too early: {expected} is missing at the end")]
    UnexpectedEnd {
        /// What was expected.
        expected: String,
    },
    /// A character that cannot stand here.
    #[error("`{found}` cannot stand here; {hint}")]
    UnexpectedChar {
        /// The character.
        found: String,
        /// What could stand here instead.
        hint: String,
    },
    /// An operator with no operand after it (or before it).
    #[error("`{operator}` needs something on both sides")]
    MissingOperand {
        /// The operator.
        operator: String,
    },
    /// Two numbers next to each other, as in `2 3`.
    #[error("two numbers side by side; write `{left}*{right}` or join them")]
    AdjacentNumbers {
        /// The first number.
        left: String,
        /// The second number.
        right: String,
    },
    /// A name that means nothing here.
    #[error("unknown name `{name}`{}", suggestion_text(suggestion, known))]
    UnknownName {
        /// The name.
        name: String,
        /// The closest known name, if one is close.
        suggestion: Option<String>,
        /// The names that are known here.
        known: Vec<String>,
    },
    /// `i` or `j` where only real quantities are read (x(t), a number): the
    /// imaginary unit is read only in roots.
    #[error("`{name}` is not the imaginary unit here: the answer is a real quantity, written with real functions; by Euler's formula e^(i·t) + e^(−i·t) is 2·cos(t) and e^(i·t) − e^(−i·t) is 2i·sin(t)")]
    ImaginaryUnit {
        /// `i` or `j`.
        name: String,
    },
    /// A known function written without an argument.
    #[error("`{function}` needs an argument, as in `{function}(t)`")]
    MissingArgument {
        /// The function.
        function: String,
    },
    /// A power written on a function name, as in `sin^2(t)`.
    #[error("write `{function}(…)^{power}` for a power of `{function}`, or an inverse function by its name (`asin`, `acos`, `atan`); `{function}^{power}(…)` is not read")]
    PowerOfFunction {
        /// The function.
        function: String,
        /// The power as typed, but a superscript in plain digits (`⁻¹` is
        /// `-1`).
        power: String,
    },
    /// A number literal that cannot be read (an exponent beyond ±4000).
    #[error("the number `{text}` is too large to read exactly")]
    NumberTooLarge {
        /// The literal.
        text: String,
    },
    /// `=` in something that is not an equation.
    #[error("`=` is not allowed in an answer; type only the right-hand side, or `x(t) = …`")]
    EqualsInAnswer,
    /// `=` in a plain expression.
    #[error("`=` is not allowed in an expression")]
    EqualsInExpression,
    /// An equation without `=`.
    #[error("an equation needs `=`, as in `x'' + 4x = 0`")]
    MissingEquals,
    /// More than one `=`.
    #[error("an equation has exactly one `=`; this one has {count}")]
    TooManyEquals {
        /// How many.
        count: usize,
    },
    /// A derivative where only values may appear.
    #[error("the derivative `{text}` is only allowed in an equation")]
    DerivativeNotAllowed {
        /// The derivative as typed.
        text: String,
    },
    /// A derivative with respect to a variable other than the independent one.
    #[error("`{text}` differentiates with respect to `{found}`; the independent variable is `{expected}`")]
    WrongIndependentVariable {
        /// The derivative as typed.
        text: String,
        /// The variable found.
        found: String,
        /// The independent variable.
        expected: String,
    },
    /// A LaTeX command that is not read, as in `\int`.
    #[error("`\\{command}` is not read here; {hint}")]
    UnknownLatexCommand {
        /// The command, without its backslash.
        command: String,
        /// What to type instead.
        hint: String,
    },
    /// A LaTeX command without the arguments it takes, as in `\frac{1}`.
    #[error("`\\{command}` needs {what}, as in `{example}`")]
    LatexMissingArgument {
        /// The command, without its backslash.
        command: String,
        /// What is missing.
        what: String,
        /// A complete example.
        example: String,
    },
    /// `\frac{d}{dt}` alone: the operator, not a derivative.
    #[error("`{text}` is the operator d/dt; write the derivative of the function, as in `\\frac{{dx}}{{dt}}` or `dx/dt`")]
    DerivativeOperator {
        /// The operator as typed.
        text: String,
    },
    /// A logarithm to a base, as in `\log_{10}` or `log_10`.
    #[error("`{text}` is not read: `log` and `ln` are the natural logarithm here; write `ln(u)/ln(10)` for the logarithm to base 10")]
    LogarithmBase {
        /// The logarithm as typed.
        text: String,
    },
    /// A case the parser believed impossible. Reaching it is a bug in this
    /// program, not in the input; debug builds and tests panic instead.
    #[error("internal error while reading ({what}); please report this input")]
    Internal {
        /// Which impossible case was reached.
        what: String,
    },
    /// Leibniz notation with mismatched orders, as in `d^2x/dt`.
    #[error("`{text}` has different orders on top and bottom; write `d^2x/dt^2` or `dx/dt`")]
    MismatchedLeibniz {
        /// The derivative as typed.
        text: String,
    },
}

fn suggestion_text(suggestion: &Option<String>, known: &[String]) -> String {
    match suggestion {
        Some(s) => format!("; did you mean `{s}`?"),
        None if known.is_empty() => String::new(),
        None => format!("; known here: {}", known.join(", ")),
    }
}

/// Something that parsed but may not mean what the person intended.
#[derive(Clone, Debug, PartialEq, Eq, serde::Serialize)]
pub struct Warning {
    /// What may be unintended.
    pub kind: WarningKind,
    /// Where.
    pub span: Span,
}

/// The kinds of warning.
#[derive(Clone, Debug, PartialEq, Eq, thiserror::Error, serde::Serialize)]
#[serde(tag = "kind", rename_all = "snake_case")]
pub enum WarningKind {
    /// `1/2t` reads as (1/2)·t.
    #[error("`{text}` is read as {read}; write `{alternative}` if you meant that")]
    AmbiguousDivision {
        /// The text as typed.
        text: String,
        /// How it was read.
        read: String,
        /// What the person may have meant.
        alternative: String,
    },
    /// `e^-2t` reads as e^(−2)·t.
    #[error("`{text}` is read as {read}; write `{alternative}` if you meant that")]
    AmbiguousExponent {
        /// The text as typed.
        text: String,
        /// How it was read.
        read: String,
        /// What the person may have meant.
        alternative: String,
    },
    /// A name that is not known was split into known ones.
    #[error("`{name}` is read as the product {parts}")]
    SplitName {
        /// The name.
        name: String,
        /// The product it was read as.
        parts: String,
    },
    /// `sin^2(t)`, read as sin(t)².
    #[error("`{text}` is read as {read}")]
    PowerOfCall {
        /// The text as typed.
        text: String,
        /// How it was read.
        read: String,
    },
    /// An angle in degrees, `45°`, read as radians.
    #[error("`{text}` is read as {read} (in radians)")]
    Degrees {
        /// The angle as typed.
        text: String,
        /// How it was read.
        read: String,
    },
    /// A function name in capitals, as in `Cos(3t)` or `SIN t`.
    #[error("`{typed}` is read as the function `{read}`")]
    FunctionCase {
        /// The name as typed.
        typed: String,
        /// The function it was read as.
        read: String,
    },
    /// A function name run into its argument, as in `sin2t`.
    #[error("`{name}` is read as {read}; write it with brackets to say so")]
    ImplicitCall {
        /// The name as typed.
        name: String,
        /// How it was read.
        read: String,
    },
}
