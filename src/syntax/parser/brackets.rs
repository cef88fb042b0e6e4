//! The pre-scan before pest: bracket matching and the nesting cap.

use crate::syntax::error::{ParseError, ParseErrorKind};
use crate::syntax::limits::MAX_BRACKET_DEPTH;
use crate::syntax::span::{column, Span};

/// Matches brackets before pest runs, so that the error names the bracket
/// (pest would only say what it expected at the end of the input), and caps
/// nesting so that no recursion below can run deep. LaTeX's `\left|` and
/// `\right|` nest like a bracket pair (written `|` in the errors).
pub(super) fn check_brackets(source: &str) -> Result<(), ParseError> {
    let mut open: Vec<(char, usize)> = Vec::new();
    let mut roots = 0usize;
    for (at, c) in source.char_indices() {
        match bracket(source, at, c) {
            Bracket::Open(o) => {
                open.push((o, at));
                if open.len() > MAX_BRACKET_DEPTH {
                    return Err(ParseError::new(
                        ParseErrorKind::TooDeep {
                            max: MAX_BRACKET_DEPTH,
                        },
                        Span::new(at, at + 1),
                    ));
                }
            }
            Bracket::Close(c) => {
                let expected_open = opening(c);
                match open.pop() {
                    None if c == '|' => return Err(lonely_right_bar(at)),
                    Some(('|', o_at)) if c != '|' => return Err(unclosed_left_bar(o_at)),
                    None => {
                        return Err(ParseError::new(
                            ParseErrorKind::UnmatchedClosingParen {
                                close: c,
                                open: expected_open,
                            },
                            Span::new(at, at + 1),
                        ))
                    }
                    Some((o, o_at)) if o != expected_open => {
                        return Err(ParseError::new(
                            ParseErrorKind::MismatchedBracket {
                                found: c,
                                expected: closing(o),
                                open: o,
                                column: column(source, o_at),
                            },
                            Span::new(at, at + 1),
                        ))
                    }
                    Some(_) => {}
                }
            }
            // A root sign nests its operand like a bracket does.
            Bracket::Root => {
                roots += 1;
                if roots > MAX_BRACKET_DEPTH {
                    return Err(ParseError::new(
                        ParseErrorKind::TooDeep {
                            max: MAX_BRACKET_DEPTH,
                        },
                        Span::new(at, at + c.len_utf8()),
                    ));
                }
            }
            Bracket::None => {}
        }
    }
    if let Some((o, at)) = open.pop() {
        if o == '|' {
            return Err(unclosed_left_bar(at));
        }
        return Err(ParseError::new(
            ParseErrorKind::MissingClosingParen {
                open: o,
                close: closing(o),
                column: column(source, at),
            },
            Span::new(at, at + 1),
        ));
    }
    Ok(())
}

/// `\left|` at `at` without its `\right|`.
fn unclosed_left_bar(at: usize) -> ParseError {
    ParseError::new(
        ParseErrorKind::LatexMissingArgument {
            command: "left|".to_string(),
            what: "its `\\right|`".to_string(),
            example: "\\left|t - 3\\right|".to_string(),
        },
        Span::new(at, at + "\\left|".len()),
    )
}

/// `\right|` at `at` without a `\left|` before it.
fn lonely_right_bar(at: usize) -> ParseError {
    ParseError::new(
        ParseErrorKind::LatexMissingArgument {
            command: "right|".to_string(),
            what: "a `\\left|` before it".to_string(),
            example: "\\left|t - 3\\right|".to_string(),
        },
        Span::new(at, at + "\\right|".len()),
    )
}

/// What a character does to the nesting.
enum Bracket {
    Open(char),
    Close(char),
    Root,
    None,
}

/// `c` at byte `at` of `source` as a bracket. LaTeX's `\left|` and
/// `\right|` (an absolute value) nest like a pair of brackets, written `|`
/// in the errors; `\left(` and `\right)` are counted by their bracket.
fn bracket(source: &str, at: usize, c: char) -> Bracket {
    match c {
        '(' | '[' | '{' => Bracket::Open(c),
        ')' | ']' | '}' => Bracket::Close(c),
        '\u{221A}' => Bracket::Root,
        '\\' if source[at..].starts_with("\\left|") => Bracket::Open('|'),
        '\\' if source[at..].starts_with("\\right|") => Bracket::Close('|'),
        _ => Bracket::None,
    }
}

fn opening(close: char) -> char {
    match close {
        ']' => '[',
        '}' => '{',
        '|' => '|',
        _ => '(',
    }
}

pub(super) fn closing(open: char) -> char {
    match open {
        '[' => ']',
        '{' => '}',
        '|' => '|',
        _ => ')',
    }
}
