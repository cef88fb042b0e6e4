//! Taking a `word` apart: its name (plain, Greek, a LaTeX command, a
//! dotted letter), its derivative marks, and whether it is a function.
//! The grammar has already checked the word's shape; this only reads it.
//! Leibniz notation (`dx/dt`, `\frac{d^2x}{dt^2}`) is read here too.

use std::borrow::Cow;

use crate::suggest::did_you_mean;
use crate::symbolic::print::{greek_letter, GREEK};
use crate::symbolic::Function;
use crate::syntax::ast::NodeKind;
use crate::syntax::error::{ParseError, ParseErrorKind, Warning, WarningKind};
use crate::syntax::span::Span;
use pest::iterators::Pair;

use super::builder::Builder;
use super::generated::Rule;
use super::pratt::PRIME;

/// The font commands whose braces hold a name (`\mathrm{e}`).
const FONT_COMMANDS: [&str; 4] = ["mathrm", "operatorname", "mathit", "text"];

/// The LaTeX structures and operators this grammar reads, for the hint of
/// an unknown command.
const STRUCTURE_COMMANDS: [&str; 12] = [
    "frac", "dfrac", "tfrac", "sqrt", "dot", "ddot", "cdot", "times", "div", "left", "right",
    "mathrm",
];

impl<'s> Builder<'s> {
    /// The meaning of a `word` or `latex_word` token.
    pub(super) fn word(&mut self, text: &'s str, span: Span) -> Result<NodeKind<'s>, ParseError> {
        let (head, marks) = split_head(text);
        let order = derivative_order(marks);
        let (name, latex) = match head.strip_prefix('\\') {
            Some(command) => (Cow::Owned(self.latex_head(command, span)?), true),
            None => match decode_dotted(head) {
                Some((letter, dots)) => {
                    return Ok(NodeKind::Derivative {
                        name: Cow::Owned(letter.to_string()),
                        order: dots + order,
                    })
                }
                None => (plain_name(head), false),
            },
        };
        if order > 0 {
            return Ok(NodeKind::Derivative { name, order });
        }
        // `log_10(t)`, `\log_{10} t`, `log10(t)`: a logarithm to a base,
        // which nothing here reads; say so rather than read ln·10.
        if is_logarithm_base(&name) {
            return Err(ParseError::new(
                ParseErrorKind::LogarithmBase {
                    text: head.to_string(),
                },
                span,
            ));
        }
        if let Some((function, _)) = Function::entry(&name) {
            return Ok(NodeKind::BareFunction(function));
        }
        // `Cos(3t)`, `SIN t`: a known function in capitals. (A LaTeX
        // command's case is its meaning: `\Pi` is not `\pi`.)
        if !latex {
            if let Some((function, _)) = Function::from_name_ignoring_case(&name) {
                self.warnings.push(Warning {
                    kind: WarningKind::FunctionCase {
                        typed: name.into_owned(),
                        read: function.to_string(),
                    },
                    span,
                });
                return Ok(NodeKind::BareFunction(function));
            }
        }
        Ok(NodeKind::Name(name))
    }

    /// One character as a LaTeX argument (`\frac12`): a digit or a letter.
    pub(super) fn latex_char(
        &mut self,
        text: &'s str,
        span: Span,
    ) -> Result<NodeKind<'s>, ParseError> {
        if text.bytes().all(|b| b.is_ascii_digit()) {
            Ok(NodeKind::Number(Cow::Borrowed(text)))
        } else {
            self.word(text, span)
        }
    }

    /// The name a LaTeX command stands for, from `command` (what follows the
    /// backslash, with any subscript): a Greek letter, `\pi`, a function, or
    /// a name in a font command. Anything else is an error that says what to
    /// type.
    fn latex_head(&mut self, command: &str, span: Span) -> Result<String, ParseError> {
        for font in FONT_COMMANDS {
            let Some(rest) = command.strip_prefix(font).and_then(|r| r.strip_prefix('{')) else {
                continue;
            };
            return match rest.split_once('}') {
                Some((name, subscript)) => {
                    Ok(format!("{}{}", plain_name(name), plain_name(subscript)))
                }
                None => Err(ParseError::impossible(
                    "a font command without its closing brace",
                    span,
                )),
            };
        }
        let letters = command.len()
            - command
                .trim_start_matches(|c: char| c.is_ascii_alphabetic())
                .len();
        let (word, subscript) = command.split_at(letters);
        let subscript = plain_name(subscript);
        // `\prime`, as in `x^{\prime}`: see `pratt::primed`.
        if word == "prime" && subscript.is_empty() {
            return Ok(PRIME.to_string());
        }
        if let Some(letter) = greek_letter(word) {
            return Ok(format!("{letter}{subscript}"));
        }
        if Function::from_name(word).is_some() {
            return Ok(format!("{word}{subscript}"));
        }
        Err(ParseError::new(
            ParseErrorKind::UnknownLatexCommand {
                command: word.to_string(),
                hint: latex_hint(word),
            },
            span,
        ))
    }

    /// Leibniz notation, plain (`d^2x/dt^2`) or as a LaTeX fraction
    /// (`\frac{d^2x}{dt^2}`): the orders on top and bottom must agree, the
    /// variable must be `t`, and there must be a function on top.
    pub(super) fn leibniz(
        &mut self,
        pair: Pair<'s, Rule>,
        span: Span,
    ) -> Result<NodeKind<'s>, ParseError> {
        let text = pair.as_str().to_string();
        let mut name = None;
        let mut var = String::new();
        let mut top_order = 1;
        let mut bottom_order = 1;
        for child in pair.into_inner() {
            match child.as_rule() {
                Rule::leibniz_order => {
                    // The digit: `^2`, `^{2}`, `²` and `2` all say 2.
                    let digit = child.as_str().chars().find_map(|c| {
                        if c == '\u{00B2}' {
                            Some(2)
                        } else {
                            c.to_digit(10)
                        }
                    });
                    let Some(digit) = digit else {
                        return Err(ParseError::impossible("an order without a digit", span));
                    };
                    if var.is_empty() {
                        top_order = digit;
                    } else {
                        bottom_order = digit;
                    }
                }
                Rule::name => name = Some(plain_name(child.as_str())),
                Rule::leibniz_name => {
                    let text = child.as_str();
                    name = Some(match text.strip_prefix('\\') {
                        Some(command) => Cow::Owned(self.latex_head(command, span)?),
                        None => plain_name(text),
                    });
                }
                Rule::leibniz_var => var = child.as_str().to_string(),
                _ => {}
            }
        }
        let Some(name) = name else {
            return Err(ParseError::new(
                ParseErrorKind::DerivativeOperator { text },
                span,
            ));
        };
        if top_order != bottom_order {
            return Err(ParseError::new(
                ParseErrorKind::MismatchedLeibniz { text },
                span,
            ));
        }
        if var != "t" {
            return Err(ParseError::new(
                ParseErrorKind::WrongIndependentVariable {
                    text,
                    found: var,
                    expected: "t".to_string(),
                },
                span,
            ));
        }
        Ok(NodeKind::Derivative {
            name,
            order: top_order,
        })
    }

    /// The target of `\dot` or `\ddot`: a letter or a LaTeX letter.
    pub(super) fn dot_target(
        &mut self,
        text: &'s str,
        span: Span,
    ) -> Result<Cow<'s, str>, ParseError> {
        match text.strip_prefix('\\') {
            Some(command) => Ok(Cow::Owned(self.latex_head(command, span)?)),
            None => Ok(Cow::Borrowed(text)),
        }
    }
}

/// Splits a word into its head (the name, LaTeX command or dotted letter)
/// and its derivative marks.
fn split_head(text: &str) -> (&str, &str) {
    let mut in_braces = false;
    let end = text
        .char_indices()
        .skip(1)
        .find(|&(_, c)| {
            match c {
                '{' => in_braces = true,
                '}' => in_braces = false,
                _ => {}
            }
            !in_braces && is_mark(c)
        })
        .map_or(text.len(), |(i, _)| i);
    text.split_at(end)
}

/// A character that starts derivative marks: a prime, a double quote, a
/// combining dot, or the `^` of LaTeX's `^{\prime}` (which a name never
/// contains: `^` is an operator).
fn is_mark(c: char) -> bool {
    matches!(
        c,
        '\'' | '"' | '\u{2019}' | '\u{2032}' | '\u{2033}' | '\u{0307}' | '\u{0308}' | '^'
    )
}

/// How many times the marks differentiate: each prime once, `″` and `"`
/// twice, each `\prime` once; a combining dot once, a diaeresis twice. The
/// bracket of `x''(t)` ends them.
fn derivative_order(marks: &str) -> u32 {
    if marks.is_empty() {
        return 0;
    }
    let marks = marks.split_once('(').map_or(marks, |(marks, _)| marks);
    let primes = marks.matches("\\prime").count() as u32;
    primes
        + marks
            .chars()
            .map(|c| match c {
                '\'' | '\u{2019}' | '\u{2032}' | '\u{0307}' => 1,
                '"' | '\u{2033}' | '\u{0308}' => 2,
                _ => 0,
            })
            .sum::<u32>()
}

/// A precomposed dotted letter and how many dots it has.
fn decode_dotted(head: &str) -> Option<(char, u32)> {
    let mut chars = head.chars();
    let c = chars.next()?;
    if chars.next().is_some() {
        return None;
    }
    Some(match c {
        '\u{1E8B}' => ('x', 1),
        '\u{1E8C}' => ('X', 2),
        '\u{1E8D}' => ('x', 2),
        '\u{1E8E}' => ('Y', 1),
        '\u{1E8F}' => ('y', 1),
        '\u{00FF}' => ('y', 2),
        _ => return None,
    })
}

/// A name as the rest of the program knows it: a braced subscript as LaTeX
/// writes it is the plain one (`x_{0}` is `x_0`).
fn plain_name(text: &str) -> Cow<'_, str> {
    let subscript = |c: char| ('\u{2080}'..='\u{2089}').contains(&c);
    if text.contains(['{', '}']) || text.contains(subscript) {
        Cow::Owned(
            text.chars()
                .filter(|c| !matches!(c, '{' | '}'))
                .map(|c| match c {
                    // `₁` (U+2081) is `1`.
                    c if subscript(c) => char::from(b'0' + (c as u32 - 0x2080) as u8),
                    c => c,
                })
                .collect(),
        )
    } else {
        Cow::Borrowed(text)
    }
}

/// `log_10`, `ln_2`, `log10`, `log2`: a logarithm with a base.
fn is_logarithm_base(name: &str) -> bool {
    let base = |rest: &str| {
        !rest.is_empty()
            && rest
                .trim_start_matches('_')
                .bytes()
                .all(|b| b.is_ascii_alphanumeric())
    };
    match name.strip_prefix("log").or_else(|| name.strip_prefix("ln")) {
        Some(rest) if rest.starts_with('_') => base(rest),
        // `ln2` is ln(2), as `sin2t` is sin(2t); `log10` is the base.
        Some(rest) => {
            name.starts_with("log") && !rest.is_empty() && rest.bytes().all(|b| b.is_ascii_digit())
        }
        None => false,
    }
}

/// What to type instead of the unknown command `\word`.
fn latex_hint(word: &str) -> String {
    let known = || {
        GREEK
            .iter()
            .map(|&(_, c)| c.trim_start_matches('\\'))
            .chain(Function::NAMES.iter().map(|&(n, _)| n))
            .chain(STRUCTURE_COMMANDS)
    };
    // `\omegat`: a known command run into the letters after it.
    if let Some(command) = known()
        .filter(|c| word.len() > c.len() && word.starts_with(c))
        .max_by_key(|c| c.len())
    {
        return format!(
            "put a space after `\\{command}`, as in `\\{command} {}`",
            &word[command.len()..]
        );
    }
    let candidates: Vec<&str> = known().collect();
    if let Some(close) = did_you_mean(word, &candidates) {
        return format!("did you mean `\\{close}`?");
    }
    "this program reads `\\frac`, `\\sqrt`, `\\dot`, `\\ddot`, `\\cdot`, `\\times`, `\\left(…\\right)`, `\\left|…\\right|`, Greek letters such as `\\omega` and functions such as `\\sin`; type anything else without LaTeX".to_string()
}
