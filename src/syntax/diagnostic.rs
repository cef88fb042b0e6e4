//! Rendering a parse error for a terminal: the message, the offending line,
//! and a caret under the offending text.
//!
//! A span may point one past the end of the input (an unclosed bracket, a
//! missing operand at the end); the caret is then drawn just after the last
//! character rather than dropped.

use super::error::{ParseError, Warning};
use super::span::{column, floor_boundary, Span};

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
    let col = column(source, start);
    let width = source[start..end.min(line_end)].chars().count().max(1);
    let mut out = format!("{label}: {message}\n");
    out.push_str("  | ");
    out.push_str(line);
    out.push('\n');
    out.push_str("  | ");
    out.push_str(&" ".repeat(col - 1));
    out.push_str(&"^".repeat(width));
    out
}
