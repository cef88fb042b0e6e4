//! Shared output helpers: formats, JSON printing, error reporting.

use oscillate::syntax::{diagnostic, ParseError};

/// Output formats shared by the commands that print one result.
#[derive(clap::ValueEnum, Clone, Copy, Debug, PartialEq, Eq)]
pub enum Format {
    /// For a person in a terminal.
    Text,
    /// Machine-readable JSON.
    Json,
}

/// Prints a JSON value (pretty, with a trailing newline) to stdout.
pub fn print_json(value: &serde_json::Value) {
    println!(
        "{}",
        serde_json::to_string_pretty(value).unwrap_or_else(|_| "null".to_string())
    );
}

/// Reports a parse error of `source` (given as `what`): the caret diagnostic
/// on stderr, and with JSON output also `{"error": …}` on stdout. Returns
/// exit code 2.
pub fn parse_failure(what: &str, source: &str, error: &ParseError, format: Format) -> i32 {
    eprintln!("{what}:\n{}", diagnostic::render(source, error));
    if format == Format::Json {
        print_json(&serde_json::json!({
            "error": {
                "message": error.to_string(),
                "start": error.span.start,
                "end": error.span.end,
                "input": what,
            }
        }));
    }
    2
}

/// Reports a plain error (no span): stderr, and `{"error": …}` on stdout
/// with JSON output. Returns exit code 2.
pub fn failure(message: &str, format: Format) -> i32 {
    eprintln!("error: {message}");
    if format == Format::Json {
        print_json(&serde_json::json!({ "error": { "message": message } }));
    }
    2
}
