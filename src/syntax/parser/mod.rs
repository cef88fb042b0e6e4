//! From text to syntax tree: limits and bracket matching first, then the pest
//! grammar (`grammar/expr.pest`) for tokens and shape, then the tree builder
//! (`builder.rs`; words and Leibniz notation in `words.rs`, LaTeX structures
//! in `latex.rs`), which folds each operand list with one Pratt table for
//! precedence (`pratt.rs`).
//!
//! The Pratt table, lowest to highest (left/right binding powers):
//!
//! | operators | binding | associativity |
//! | --- | --- | --- |
//! | `+` `-` | 10/11 | left |
//! | `*` `/` and implicit multiplication | 20/21 | left |
//! | prefix `-` `+` | operand at 30 | — |
//! | `^` `**` | 40/39 | right |
//!
//! Prefix minus sits *below* `^`, so `-2^2` is −4 and `-t^2` is −(t²), and
//! an exponent may start with a sign: `2^-1` is 1/2. (pest's own calculator
//! example puts prefix minus above `^`, which reads `-2^2` as 4.)

mod brackets;
mod builder;
mod latex;
mod pest_errors;
mod pratt;
mod skeleton;
mod words;

use super::ast::Parsed;
use super::error::{ParseError, ParseErrorKind};
use super::limits::MAX_INPUT_BYTES;
use super::span::Span;
use pest::Parser as _;

/// The generated pest parser; its rule names are documented in the grammar.
mod generated {
    #![allow(missing_docs)]
    #[derive(pest_derive::Parser)]
    #[grammar = "../grammar/expr.pest"]
    pub struct Grammar;
}
use generated::{Grammar, Rule};

use brackets::check_brackets;
use builder::Builder;
use pest_errors::convert_pest_error;

/// Parses `source` into sides separated by `=`, without giving names any
/// meaning yet.
pub fn parse(source: &str) -> Result<Parsed<'_>, ParseError> {
    // A text whose numbers alone differ from one read before is not read
    // again (see `skeleton.rs`).
    match skeleton::look_up(source) {
        skeleton::Looked::Read(parsed) => Ok(parsed),
        skeleton::Looked::NotKept => parse_afresh(source),
        skeleton::Looked::New(skeleton) => {
            let parsed = parse_afresh(source)?;
            skeleton.keep(source, &parsed);
            Ok(parsed)
        }
    }
}

/// [`parse`] through the grammar: the checks of emptiness, length and
/// brackets, then pest and the tree builder.
fn parse_afresh(source: &str) -> Result<Parsed<'_>, ParseError> {
    if source.trim().is_empty() {
        return Err(ParseError::new(
            ParseErrorKind::Empty,
            Span::new(0, source.len()),
        ));
    }
    if source.len() > MAX_INPUT_BYTES {
        return Err(ParseError::new(
            ParseErrorKind::TooLong {
                len: source.len(),
                max: MAX_INPUT_BYTES,
            },
            Span::new(MAX_INPUT_BYTES, source.len()),
        ));
    }
    check_brackets(source)?;
    let mut pairs =
        Grammar::parse(Rule::input, source).map_err(|e| convert_pest_error(source, &e))?;
    let input = pairs
        .next()
        .ok_or_else(|| ParseError::new(ParseErrorKind::Empty, Span::new(0, source.len())))?;
    let mut builder = Builder {
        source,
        warnings: Vec::new(),
    };
    let mut sides = Vec::new();
    let mut equals = Vec::new();
    for pair in input.into_inner() {
        match pair.as_rule() {
            Rule::expr => sides.push(builder.side(pair)?),
            Rule::equals => equals.push(Span::from(pair.as_span())),
            _ => {}
        }
    }
    Ok(Parsed {
        sides,
        equals,
        warnings: builder.warnings,
    })
}
