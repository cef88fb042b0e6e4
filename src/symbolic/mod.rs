//! The exact symbolic core: numbers, expressions, simplification,
//! differentiation, substitution, evaluation (extended-range real, complex,
//! compiled) and printing.

pub mod compile;
pub mod diff;
pub mod eval;
pub mod expr;
pub mod formula;
pub mod number;
pub mod print;
pub mod scaled;
pub mod simplify;
pub mod surd;

pub use expr::{Constant, Expr, Func, Function};
pub use number::Number;
