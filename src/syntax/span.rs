//! Byte spans into the typed input.

/// A half-open byte range `start..end` of the input.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, Default, serde::Serialize)]
pub struct Span {
    /// First byte.
    pub start: usize,
    /// One past the last byte.
    pub end: usize,
}

impl Span {
    /// The span `start..end`.
    pub fn new(start: usize, end: usize) -> Span {
        Span { start, end }
    }

    /// The smallest span covering both.
    pub fn join(self, other: Span) -> Span {
        Span {
            start: self.start.min(other.start),
            end: self.end.max(other.end),
        }
    }

    /// The text of the span, or "" if it is not on character boundaries.
    pub fn text(self, source: &str) -> &str {
        source.get(self.start..self.end).unwrap_or("")
    }
}

impl From<pest::Span<'_>> for Span {
    fn from(s: pest::Span<'_>) -> Span {
        Span::new(s.start(), s.end())
    }
}

/// The 1-based column (in characters) of byte offset `at` in its line.
pub fn column(source: &str, at: usize) -> usize {
    let at = at.min(source.len());
    let line_start = source[..floor_boundary(source, at)]
        .rfind('\n')
        .map(|i| i + 1)
        .unwrap_or(0);
    source[line_start..floor_boundary(source, at)]
        .chars()
        .count()
        + 1
}

/// The largest char boundary ≤ `at`.
pub fn floor_boundary(source: &str, at: usize) -> usize {
    let mut at = at.min(source.len());
    while !source.is_char_boundary(at) {
        at -= 1;
    }
    at
}
