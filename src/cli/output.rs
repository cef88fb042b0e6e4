//! Shared output helpers: formats, JSON printing, error reporting.

use oscillate::render::error::InputError;
use oscillate::syntax::ParseError;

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
    input_failure(
        &InputError::Parse {
            what: what.to_string(),
            text: source.to_string(),
            error: error.clone(),
        },
        format,
    )
}

/// Reports a plain error (no span): stderr, and `{"error": …}` on stdout
/// with JSON output. Returns exit code 2.
pub fn failure(message: &str, format: Format) -> i32 {
    input_failure(&InputError::invalid(message), format)
}

/// Reports bad input: its rendering on stderr (the caret diagnostic for a
/// parse error), and with JSON output `{"error": …}` on stdout (the one
/// JSON form of errors, [`InputError::json`]). Returns exit code 2.
pub fn input_failure(error: &InputError, format: Format) -> i32 {
    eprintln!("{}", error.text());
    if format == Format::Json {
        print_json(&error.json());
    }
    2
}
