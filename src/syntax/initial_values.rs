//! An initial value problem typed as the book writes one: the equation,
//! then its initial values after commas or semicolons,
//! `x'' + 4x = 0, x(0) = 1, x'(0) = 0`.
//!
//! This is a split of the text, not a grammar of its own: the equation and
//! each value are then read by the grammar as usual. Text is split only
//! when every piece after the first is an initial value
//! ([`InitialValue::read`]); anything else (`x'' + 0,5x = 0`) is left
//! whole, so the grammar reports it as it always has.
//!
//! ```
//! use oscillate::syntax::initial_values::{split, Which};
//!
//! let (equation, given) = split("x'' + 4x = 0, x(0) = 1; x'(0) = -2").unwrap();
//! assert_eq!(equation, "x'' + 4x = 0");
//! assert_eq!((given[0].which, given[0].name, given[0].value), (Which::Position, "x", "1"));
//! assert_eq!((given[1].which, given[1].value), (Which::Velocity, "-2"));
//! assert!(split("x'' + 4x = 0").is_none());
//! ```

/// Which initial value a piece gives.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Which {
    /// x(0).
    Position,
    /// x'(0).
    Velocity,
}

impl Which {
    /// How the value is written: `x(0)` or `x'(0)` for the unknown `name`.
    pub fn written(self, name: &str) -> String {
        match self {
            Which::Position => format!("{name}(0)"),
            Which::Velocity => format!("{name}'(0)"),
        }
    }
}

/// One initial value as typed: `x'(0) = -2`.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct InitialValue<'a> {
    /// x(0) or x'(0).
    pub which: Which,
    /// The unknown function it is a value of, as typed (`x`, `θ`).
    pub name: &'a str,
    /// The value's text, trimmed, to be read as an expression.
    pub value: &'a str,
}

impl<'a> InitialValue<'a> {
    /// Reads `NAME(0) = VALUE` or a derivative at 0: `NAME'(0)`, `NAME′(0)`,
    /// `ẋ(0)`, `\dot{x}(0)` or `dx/dt(0)` (spaces anywhere on the left).
    /// `None` for anything else.
    pub fn read(piece: &'a str) -> Option<InitialValue<'a>> {
        let (left, value) = piece.split_once('=')?;
        let value = value.trim();
        if value.is_empty() || value.contains('=') {
            return None;
        }
        let left = left.trim();
        let at_zero = strip_at_zero(left)?.trim_end();
        let (which, name) = derivative_of(at_zero)
            .map(|name| (Which::Velocity, name))
            .unwrap_or((Which::Position, at_zero));
        is_name(name).then_some(InitialValue { which, name, value })
    }
}

/// `left` without its `(0)`, spaces inside the brackets allowed.
fn strip_at_zero(left: &str) -> Option<&str> {
    let inner = left.strip_suffix(')')?;
    let open = inner.rfind('(')?;
    (inner[open + 1..].trim() == "0").then(|| &inner[..open])
}

/// The name whose first derivative `e` is: `x'`, `x′`, `ẋ` (precomposed or
/// with a combining dot), `\dot{x}`, `dx/dt`.
fn derivative_of(e: &str) -> Option<&str> {
    if let Some(name) = e.strip_suffix('\'').or_else(|| e.strip_suffix('′')) {
        // One prime only: x''(0) is not an initial value of this problem.
        return (!name.ends_with(['\'', '′'])).then(|| name.trim_end());
    }
    if let Some(name) = e.strip_suffix('\u{307}') {
        return Some(name);
    }
    if e == "ẋ" {
        return Some("x");
    }
    if let Some(name) = e.strip_prefix("\\dot{").and_then(|r| r.strip_suffix('}')) {
        return Some(name.trim());
    }
    let compact: String = e.chars().filter(|c| !c.is_whitespace()).collect();
    let name = compact.strip_prefix('d')?.strip_suffix("/dt")?;
    // Found in `e` itself, so that the result borrows from the text.
    let start = e.find(name)?;
    Some(&e[start..start + name.len()])
}

/// A plain name: letters (Greek included), digits and `_`, not starting
/// with a digit.
fn is_name(s: &str) -> bool {
    let mut chars = s.chars();
    matches!(chars.next(), Some(c) if c.is_alphabetic())
        && chars.all(|c| c.is_alphanumeric() || c == '_')
}

/// The equation and the initial values typed after it, when the text has
/// any: pieces are separated by `,` or `;` outside brackets, and every
/// piece after the first must be an initial value. `None` when there are
/// none, or when a piece is not one (the text is then read whole).
pub fn split(text: &str) -> Option<(&str, Vec<InitialValue<'_>>)> {
    let mut pieces = Vec::new();
    let mut depth = 0usize;
    let mut start = 0;
    for (i, c) in text.char_indices() {
        match c {
            '(' | '[' | '{' => depth += 1,
            ')' | ']' | '}' => depth = depth.saturating_sub(1),
            ',' | ';' if depth == 0 => {
                pieces.push(&text[start..i]);
                start = i + 1;
            }
            _ => {}
        }
    }
    if pieces.is_empty() {
        return None;
    }
    pieces.push(&text[start..]);
    let equation = pieces[0].trim();
    let given = pieces[1..]
        .iter()
        .map(|p| InitialValue::read(p))
        .collect::<Option<Vec<_>>>()?;
    Some((equation, given))
}

#[cfg(test)]
mod tests {
    use super::*;

    fn read(piece: &str) -> Option<(Which, &str, &str)> {
        InitialValue::read(piece).map(|v| (v.which, v.name, v.value))
    }

    #[test]
    fn every_way_of_writing_the_two_values() {
        use Which::*;
        assert_eq!(read(" x(0) = 2 "), Some((Position, "x", "2")));
        assert_eq!(read("θ( 0 )=pi/4"), Some((Position, "θ", "pi/4")));
        assert_eq!(read("x'(0) = -3"), Some((Velocity, "x", "-3")));
        assert_eq!(read("x′(0)=0"), Some((Velocity, "x", "0")));
        assert_eq!(read("ẋ(0) = 1"), Some((Velocity, "x", "1")));
        assert_eq!(read("x\u{307}(0) = 1"), Some((Velocity, "x", "1")));
        assert_eq!(read("\\dot{y}(0) = 1"), Some((Velocity, "y", "1")));
        assert_eq!(read("dx/dt(0) = v0"), Some((Velocity, "x", "v0")));
        assert_eq!(read("d u / dt (0) = 5"), Some((Velocity, "u", "5")));
    }

    #[test]
    fn what_is_not_an_initial_value() {
        for piece in [
            "x(1) = 2",     // not at 0
            "x''(0) = 2",   // a second derivative
            "x(0)",         // no value
            "x(0) = ",      // an empty value
            "x(0) = 1 = 2", // two signs
            "2x(0) = 1",    // not a name
            "5x",           // a decimal comma: `0,5x`
            "(0) = 1",      // no name
        ] {
            assert_eq!(read(piece), None, "{piece}");
        }
    }

    #[test]
    fn split_only_when_every_piece_is_a_value() {
        let (eq, given) = split("x'' + 4x = 0, x(0) = 1").unwrap();
        assert_eq!((eq, given.len()), ("x'' + 4x = 0", 1));
        // A decimal comma keeps the text whole, for the grammar's own error.
        assert_eq!(split("x'' + 0,5x = 0"), None);
        assert_eq!(split("x'' + 0,5x = 0, x(0) = 1"), None);
        // Commas inside brackets are not separators.
        assert_eq!(split("x'' + f(1,2) x = 0"), None);
        let (eq, given) = split("x'' + x = 0, x(0) = max(1, 2)").unwrap();
        assert_eq!((eq, given[0].value), ("x'' + x = 0", "max(1, 2)"));
        // Brackets that do not balance cannot underflow the count.
        assert_eq!(split(")) x = 0, y"), None);
    }
}
