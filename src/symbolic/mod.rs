//! The exact symbolic core: numbers, expressions, simplification,
//! differentiation, substitution, evaluation (extended-range real, complex,
//! compiled) and printing.

/// For a branch that cannot be taken (rust-analyzer's `never!`): evaluates
/// to whether `cond` holds. Debug builds, and so every test, panic with the
/// message there, so the impossible is noticed; release builds go on, and
/// the caller returns an honest value or a typed error instead of a made-up
/// one.
macro_rules! never {
    ($cond:expr, $($message:tt)+) => {{
        let hit: bool = $cond;
        if hit {
            debug_assert!(false, $($message)+);
        }
        hit
    }};
}
pub(crate) use never;

pub mod budget;
pub mod compile;
pub mod diff;
pub mod eval;
pub mod expr;
pub mod formula;
pub mod hash;
pub mod number;
pub mod print;
pub mod scaled;
pub mod simplify;
pub mod surd;
pub mod template;

pub use expr::{Constant, Expr, Func, Function};
pub use number::Number;
