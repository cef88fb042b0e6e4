//! Reading numeric command-line values that may be expressions (`pi/4`).

use oscillate::symbolic::eval::{evaluate, Bindings, Value};
use oscillate::syntax::{diagnostic, read_expression, Context, Mode};

/// Evaluates an expression without variables to a finite real number.
pub fn real(what: &str, text: &str) -> Result<f64, String> {
    let e = read_expression(text, &Context::new(Mode::Expression, &[]))
        .map_err(|err| format!("{what}:\n{}", diagnostic::render(text, &err)))?
        .value;
    match evaluate(&e, &Bindings::new()) {
        Ok(Value::Real { value }) => Ok(value),
        _ => Err(format!("{what} `{text}` is not a finite real number")),
    }
}

/// A comma-separated list of expressions (`pi/4, pi/6`). An empty item
/// between commas (`0.1,,0.2`) is an error, not skipped: it is most likely
/// a value lost in typing. A trailing comma is allowed.
pub fn list(what: &str, text: &str) -> Result<Vec<f64>, String> {
    items(what, text)?
        .into_iter()
        .map(|item| real(what, item))
        .collect()
}

/// The items of a comma-separated list, trimmed, as [`list`] reads them.
pub fn items<'a>(what: &str, text: &'a str) -> Result<Vec<&'a str>, String> {
    let items: Vec<&str> = text.trim().trim_end_matches(',').split(',').collect();
    if items.len() > 1 {
        if let Some(n) = items.iter().position(|s| s.trim().is_empty()) {
            return Err(format!(
                "{what} `{text}`: item {} of the list is empty; separate the values by single commas",
                n + 1
            ));
        }
    }
    Ok(items
        .into_iter()
        .map(str::trim)
        .filter(|s| !s.is_empty())
        .collect())
}
