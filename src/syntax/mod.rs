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
