//! Limits on what is read, so that no input can exhaust time or stack.
//!
//! Typed answers are short; these limits are far above anything a person
//! types and far below what could hurt. Every recursive walk over an
//! expression is bounded by [`MAX_DEPTH`] (plus a small constant per
//! symbolic operation), which is what keeps the recursive functions and the
//! recursive `Drop` of the tree within the stack of a 2 MiB thread.

/// The longest input read, in bytes (10,000).
pub const MAX_INPUT_BYTES: usize = 10_000;
/// The deepest bracket nesting read (64).
pub const MAX_BRACKET_DEPTH: usize = 64;
/// The deepest syntax tree built: brackets, powers (`2^2^2^…`) and function
/// calls together (150).
pub const MAX_DEPTH: usize = 150;
