//! Rendering a parse error for a terminal: the message, the offending line,
//! and a caret under the offending text; and [`escape`], which every message
//! that quotes what someone typed goes through.
//!
//! A span may point one past the end of the input (an unclosed bracket, a
//! missing operand at the end); the caret is then drawn just after the last
//! character rather than dropped.
//!
//! Input is hostile: a student's answer or name may hold an escape sequence
//! (ESC `[2J` clears an instructor's terminal) or a bidirectional override
//! (U+202E shows `t*2` as `2*t`, the "Trojan Source" trick). Such characters
//! are shown as escapes (`\u{1b}`, `\u{202e}`, `\t`), never raw, and the
//! caret is placed under the escaped text so it still points at the mistake.

use super::error::{ParseError, Warning};
use super::span::{floor_boundary, Span};
use std::borrow::Cow;

/// `error: <message>`, the line, and carets under the span.
pub fn render(source: &str, error: &ParseError) -> String {
    render_labelled(source, "error", &error.to_string(), error.span)
}

/// `warning: <message>`, the line, and carets under the span.
pub fn render_warning(source: &str, warning: &Warning) -> String {
    render_labelled(source, "warning", &warning.kind.to_string(), warning.span)
}

fn render_labelled(source: &str, label: &str, message: &str, span: Span) -> String {
    let start = floor_boundary(source, span.start);
    let end = floor_boundary(source, span.end.max(start));
    let line_start = source[..start].rfind('\n').map(|i| i + 1).unwrap_or(0);
    let line_end = source[start..]
        .find('\n')
        .map(|i| start + i)
        .unwrap_or(source.len());
    let line = &source[line_start..line_end];
    // Columns are counted on the line as it is shown, escapes included, so
    // the caret stays under the offending text when the line holds a tab or
    // a control character.
    let col = escape(&source[line_start..start]).chars().count();
    let width = escape(&source[start..end.min(line_end)])
        .chars()
        .count()
        .max(1);
    let mut out = format!("{label}: {}\n", escape(message));
    out.push_str("  | ");
    out.push_str(&escape(line));
    out.push('\n');
    out.push_str("  | ");
    out.push_str(&" ".repeat(col));
    out.push_str(&"^".repeat(width));
    out
}

/// Whether `c` must not reach a terminal or a spreadsheet cell raw: the C0
/// and C1 control characters (tab, carriage return and ESC among them),
/// DEL, the bidirectional formatting characters (U+061C, U+200E, U+200F,
/// U+202A–U+202E, U+2066–U+2069), the line and paragraph separators
/// U+2028 and U+2029, which some terminals and editors treat as line breaks,
/// and the format characters that show as nothing, so that an answer or a
/// name could hide text in them: the soft hyphen U+00AD, U+180E, the
/// zero-width space, non-joiner and joiner U+200B–U+200D, the word joiner
/// and invisible operators U+2060–U+2064, the deprecated format characters
/// U+206A–U+206F, the byte order mark U+FEFF, the interlinear annotation
/// marks U+FFF9–U+FFFB, and the tag characters U+E0000–U+E007F (which spell
/// invisible ASCII). Visible non-ASCII text (é, ², √, π) is safe.
pub fn is_unsafe(c: char) -> bool {
    matches!(c,
        '\u{0}'..='\u{1f}'
        | '\u{7f}'..='\u{9f}'
        | '\u{ad}'
        | '\u{61c}'
        | '\u{180e}'
        | '\u{200b}'..='\u{200f}'
        | '\u{202a}'..='\u{202e}'
        | '\u{2060}'..='\u{2064}'
        | '\u{2066}'..='\u{206f}'
        | '\u{2028}' | '\u{2029}'
        | '\u{feff}'
        | '\u{fff9}'..='\u{fffb}'
        | '\u{e0000}'..='\u{e007f}')
}

/// `text` with every [unsafe](is_unsafe) character written as an escape:
/// `\t`, `\n`, `\r`, and `\u{…}` (hexadecimal) for the others, so that
/// `a\u{202e}b` reads as exactly that. Borrowed when there is nothing to
/// escape (the common case).
///
/// ```
/// use oscillate::syntax::diagnostic::escape;
/// assert_eq!(escape("10cos(t)"), "10cos(t)");
/// assert_eq!(escape("\u{1b}[2J\t=1"), "\\u{1b}[2J\\t=1");
/// assert_eq!(escape("t\u{202e}2"), "t\\u{202e}2");
/// assert_eq!(escape("2\u{200b}t"), "2\\u{200b}t");
/// assert_eq!(escape("é² √π"), "é² √π");
/// ```
pub fn escape(text: &str) -> Cow<'_, str> {
    escape_except(text, None)
}

/// Like [`escape`], but line breaks (`\n`) are kept: for multi-line
/// messages (a caret diagnostic, feedback with several lines) whose own
/// structure uses them.
pub fn escape_keeping_lines(text: &str) -> Cow<'_, str> {
    escape_except(text, Some('\n'))
}

fn escape_except(text: &str, keep: Option<char>) -> Cow<'_, str> {
    let needs = |c: char| is_unsafe(c) && Some(c) != keep;
    // Printable ASCII (almost every report cell) is decided byte by byte.
    if text.bytes().all(|b| (0x20..0x7f).contains(&b)) || !text.chars().any(needs) {
        return Cow::Borrowed(text);
    }
    let mut out = String::with_capacity(text.len() + 8);
    for c in text.chars() {
        if !needs(c) {
            out.push(c);
            continue;
        }
        match c {
            '\t' => out.push_str("\\t"),
            '\n' => out.push_str("\\n"),
            '\r' => out.push_str("\\r"),
            other => out.push_str(&format!("\\u{{{:x}}}", other as u32)),
        }
    }
    Cow::Owned(out)
}

/// How many characters of an echo of the student's answer (`read as …`)
/// are shown. Exact arithmetic can make the reading far longer than the
/// answer (`1e4000` multiplied 1,400 times reads as 5.6 million digits), and
/// a report must stay proportional to its input.
pub const ECHO_LIMIT: usize = 300;

/// The longest feedback line a report or `check` shows, in characters:
/// room for the caret diagnostic of the longest answer the parser accepts
/// (its line and the caret line under it), while a line that quotes a
/// number exact arithmetic made huge is cut.
pub const FEEDBACK_LIMIT: usize = 2 * super::limits::MAX_INPUT_BYTES + 1_000;

/// `text` cut to its first `limit` characters, followed by `…` and the full
/// length when it is longer, so the cut is visible.
///
/// ```
/// use oscillate::syntax::diagnostic::abbreviate;
/// assert_eq!(abbreviate("2*t", 10), "2*t");
/// assert_eq!(abbreviate("123456789012", 5), "12345… (12 characters in all)");
/// ```
pub fn abbreviate(text: &str, limit: usize) -> Cow<'_, str> {
    match text.char_indices().nth(limit) {
        None => Cow::Borrowed(text),
        Some((cut, _)) => Cow::Owned(format!(
            "{}… ({} characters in all)",
            &text[..cut],
            text.chars().count()
        )),
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::syntax::ParseErrorKind;

    #[test]
    fn every_unsafe_character_is_escaped_and_nothing_else() {
        for c in (0u32..0x3000).filter_map(char::from_u32) {
            let shown = escape(&c.to_string()).into_owned();
            if is_unsafe(c) {
                assert!(shown.starts_with('\\'), "{c:?} shown as {shown:?}");
                assert!(!shown.chars().any(is_unsafe), "{c:?}");
            } else {
                assert_eq!(shown, c.to_string());
            }
        }
        assert_eq!(escape_keeping_lines("a\nb\rc"), "a\nb\\rc");
    }

    #[test]
    fn the_caret_stays_under_the_mistake_after_escapes() {
        let source = "\t\u{202e}2*+t";
        let error = ParseError::new(
            ParseErrorKind::UnexpectedChar {
                found: "+".to_string(),
                hint: String::new(),
            },
            Span::new(6, 7),
        );
        let rendered = render(source, &error);
        let lines: Vec<&str> = rendered.lines().collect();
        assert_eq!(lines[1], "  | \\t\\u{202e}2*+t");
        let caret = lines[2].find('^').unwrap();
        assert_eq!(&lines[1][caret..caret + 1], "+", "{rendered}");
        assert!(!rendered.chars().any(|c| is_unsafe(c) && c != '\n'));
    }
}
