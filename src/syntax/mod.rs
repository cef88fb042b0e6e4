//! Reading what people type: the pest grammar (`grammar/expr.pest`), the
//! syntax tree with byte spans, typed parse errors and their rendering, and
//! the lowering of the tree to symbolic expressions.
//!
//! ```
//! use oscillate::syntax::{read_answer, Context, Mode};
//! use oscillate::symbolic::print::ascii;
//!
//! let ctx = Context::new(Mode::Answer, &[]);
//! let reading = read_answer("x(t) = 2t e^(-t)", &ctx).unwrap();
//! assert_eq!(ascii(&reading.value), "2*t*exp(-t)");
//! ```

pub mod ast;
pub mod diagnostic;
pub mod error;
pub mod initial_values;
mod kept;
pub mod limits;
pub mod lower;
pub mod parser;
pub mod span;

pub use error::{ParseError, ParseErrorKind, Warning, WarningKind};
pub use lower::{read_answer, read_equation, read_expression, Context, Equation, Mode, Reading};
pub use span::Span;

/// The names of the symbols that an equation (if any) and some expressions
/// read together, or `None` when one of the texts does not read: a caller
/// that asks "is this name used anywhere?" cannot answer for a text it
/// cannot read, and leaves that text to the error that names it.
///
/// An expression typed `x(t) = …` counts by its right side, and the unknown
/// x and its derivatives are no symbols.
///
/// ```
/// use oscillate::syntax::symbols_read;
///
/// let names = symbols_read(Some("m x'' + k x = 0"), ["A cos(w t)"]).unwrap();
/// assert_eq!(names.into_iter().collect::<Vec<_>>(), ["A", "k", "m", "t", "w"]);
/// assert!(symbols_read(None, ["2 +"]).is_none());
/// ```
pub fn symbols_read<'a>(
    equation: Option<&str>,
    expressions: impl IntoIterator<Item = &'a str>,
) -> Option<std::collections::BTreeSet<String>> {
    let mut symbols = std::collections::BTreeSet::new();
    if let Some(text) = equation {
        let reading = read_equation(text, &Context::open(Mode::Equation)).ok()?;
        symbols.extend(reading.value.lhs.symbols());
        symbols.extend(reading.value.rhs.symbols());
    }
    for text in expressions {
        let text = text.split_once('=').map_or(text, |(_, rhs)| rhs);
        let reading = read_expression(text, &Context::open(Mode::Expression)).ok()?;
        symbols.extend(reading.value.symbols());
    }
    Some(symbols)
}
