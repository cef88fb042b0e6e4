//! Turning pest's errors into [`ParseError`]s that name what went wrong.

use crate::symbolic::Function;
use crate::syntax::error::{ParseError, ParseErrorKind};
use crate::syntax::span::{floor_boundary, Span};

use super::generated::Rule;

pub(super) fn convert_pest_error(source: &str, e: &pest::error::Error<Rule>) -> ParseError {
    let at = match e.location {
        pest::error::InputLocation::Pos(p) => p,
        pest::error::InputLocation::Span((a, _)) => a,
    };
    let at = floor_boundary(source, at);
    // Inside a LaTeX command (pest read its backslash before it failed):
    // the whole command is what cannot stand here.
    let before = &source[..at];
    let letters = before.len()
        - before
            .trim_end_matches(|c: char| c.is_ascii_alphabetic())
            .len();
    let inside = letters == 0 || source[at..].starts_with(|c: char| c.is_ascii_alphabetic());
    let at = match before[..before.len() - letters].strip_suffix('\\') {
        Some(start) if inside => start.len(),
        _ => at,
    };
    let rest = &source[at..];
    let Some(c) = rest.chars().next() else {
        // The end of input: the last thing typed wants an operand.
        let last = source.trim_end();
        let operator = last
            .chars()
            .last()
            .map(|c| c.to_string())
            .unwrap_or_default();
        let span = Span::new(
            floor_boundary(source, last.len().saturating_sub(operator.len())),
            last.len(),
        );
        if is_operator_char(&operator) {
            return ParseError::new(ParseErrorKind::MissingOperand { operator }, span);
        }
        return ParseError::new(
            ParseErrorKind::UnexpectedEnd {
                expected: "a number, a name or `(`".to_string(),
            },
            Span::new(source.len(), source.len()),
        );
    };
    let span = Span::new(at, at + c.len_utf8());
    let found = c.to_string();
    if rest.starts_with("**") {
        return ParseError::new(
            ParseErrorKind::MissingOperand {
                operator: "**".to_string(),
            },
            Span::new(at, at + 2),
        );
    }
    if is_operator_char(&found) {
        return ParseError::new(ParseErrorKind::MissingOperand { operator: found }, span);
    }
    if c == '\\' {
        return latex_error(rest, at);
    }
    if c == ')' || c == ']' {
        // Empty brackets: `sin()` lacks its argument, `2()` its content.
        let before = source[..at].trim_end();
        if let Some(open_text) = before.strip_suffix(['(', '[']) {
            let open_at = open_text.len();
            let name_text = open_text.trim_end();
            let function = Function::NAMES
                .iter()
                .map(|&(name, _)| name)
                .find(|f| name_text.ends_with(f));
            return match function {
                Some(function) => ParseError::new(
                    ParseErrorKind::MissingArgument {
                        function: function.to_string(),
                    },
                    Span::new(name_text.len() - function.len(), at + 1),
                ),
                None => ParseError::new(
                    ParseErrorKind::UnexpectedChar {
                        found: source[open_at..at + 1].to_string(),
                        hint: "put an expression inside the brackets".to_string(),
                    },
                    Span::new(open_at, at + 1),
                ),
            };
        }
    }
    let hint = match c {
        ',' => "functions here take one argument, and decimals use `.`".to_string(),
        '|' => "write `abs(u)` for |u|".to_string(),
        '!' => "factorials are not supported".to_string(),
        '=' => "an equation has one `=` between two sides".to_string(),
        '\'' | '\u{2032}' | '\u{2019}' => "primes go right after a name, as in `x''`".to_string(),
        _ => "expected an operator, a number, a name or a bracket".to_string(),
    };
    ParseError::new(ParseErrorKind::UnexpectedChar { found, hint }, span)
}

pub(super) fn is_operator_char(s: &str) -> bool {
    matches!(
        s,
        "+" | "-"
            | "*"
            | "/"
            | "^"
            | "\u{2212}"
            | "\u{00B7}"
            | "\u{00D7}"
            | "\u{00F7}"
            | "\u{22C5}"
    )
}

/// A LaTeX command where pest could go no further: an operator with
/// nothing before it, a delimiter without its bracket, or a structure whose
/// argument does not read.
fn latex_error(rest: &str, at: usize) -> ParseError {
    let command: String = rest[1..]
        .chars()
        .take_while(char::is_ascii_alphabetic)
        .collect();
    let span = Span::new(at, at + 1 + command.len());
    let missing = |what: &str, example: &str| {
        ParseError::new(
            ParseErrorKind::LatexMissingArgument {
                command: command.clone(),
                what: what.to_string(),
                example: example.to_string(),
            },
            span,
        )
    };
    match command.as_str() {
        "cdot" | "times" | "div" => ParseError::new(
            ParseErrorKind::MissingOperand {
                operator: format!("\\{command}"),
            },
            span,
        ),
        "left" | "right" => missing("a bracket right after it", "\\left(t + 1\\right)"),
        "frac" | "dfrac" | "tfrac" => missing(
            "a numerator and a denominator, each in braces",
            "\\frac{1}{2}",
        ),
        "sqrt" => missing("its argument in braces", "\\sqrt{2}"),
        _ => ParseError::new(
            ParseErrorKind::UnexpectedChar {
                found: rest[..1 + command.len()].to_string(),
                hint: "expected an operator, a number, a name or a bracket".to_string(),
            },
            span,
        ),
    }
}
