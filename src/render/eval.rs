//! The result of `eval`: how an expression is read (ASCII, Unicode, LaTeX,
//! MathML, warnings) and, when every name has a value, what it is worth.
//!
//! ```
//! use oscillate::render::eval::{json, EvalReport};
//!
//! let r = EvalReport::new("x(t) = -t^2", &[]).unwrap();
//! let j = json(&r);
//! assert_eq!(j["interpreted"], "-t^2");
//! assert!(j["value"].is_null());
//! assert_eq!(j["unbound"][0], "t");
//! ```

use super::error::InputError;
use super::mathml;
use crate::symbolic::eval::{evaluate, Bindings, Value};
use crate::symbolic::print::{ascii, float, latex, unicode};
use crate::symbolic::Expr;
use crate::syntax::{read_answer, read_expression, Context, Mode, Warning};
use serde_json::json;

/// An expression as read, with its value when it has one.
#[derive(Clone, Debug, PartialEq)]
pub struct EvalReport {
    /// The expression as typed.
    pub source: String,
    /// What it was read as (the right-hand side of an `x(t) =` prefix).
    pub expr: Expr,
    /// Readings that may not be what was meant, with spans in `source`.
    pub warnings: Vec<Warning>,
    /// The value, when every name has one.
    pub value: Option<Value>,
    /// Names left without a value, in order.
    pub unbound: Vec<String>,
}

impl EvalReport {
    /// Reads `expression` (an `x(t) =` or `x =` prefix allowed, as on any
    /// answer) and evaluates it at `at`, a list of `(name, value)` whose
    /// values are themselves expressions without names (`pi/2`). Names
    /// without a value are not an error: the reading is shown without a
    /// value. Text that does not parse, or a value that is not a finite real
    /// number, is an [`InputError`].
    pub fn new(expression: &str, at: &[(String, String)]) -> Result<EvalReport, InputError> {
        let mut bindings = Bindings::new();
        for (name, value_text) in at {
            let what = format!("the value of `{name}`");
            let value = read_expression(value_text, &Context::new(Mode::Expression, &[]))
                .map_err(|error| InputError::Parse {
                    what: what.clone(),
                    text: value_text.clone(),
                    error,
                })?
                .value;
            match evaluate(&value, &Bindings::new()) {
                Ok(Value::Real { value }) => {
                    bindings.insert(name.clone(), value);
                }
                _ => {
                    return Err(InputError::invalid(format!(
                        "{what} must be a finite real number"
                    )))
                }
            }
        }
        let known: Vec<&str> = bindings.keys().map(String::as_str).collect();
        let mut ctx = Context::new(Mode::Answer, &known);
        // Any name may appear: a reading is worth showing before values are
        // given (`-t^2`), and the names left over are listed, not refused.
        ctx.open_names = true;
        let reading = read_answer(expression, &ctx).map_err(|error| InputError::Parse {
            what: "the expression".to_string(),
            text: expression.to_string(),
            error,
        })?;
        // `eval` shows an answer as the checker sees it, refusals included
        // (crate::symbolic::budget).
        crate::symbolic::budget::gate(&reading.value, &crate::symbolic::budget::ANSWER_LIMITS)
            .map_err(InputError::invalid)?;
        let unbound: Vec<String> = reading
            .value
            .symbols()
            .into_iter()
            .filter(|s| !bindings.contains_key(s))
            .collect();
        let value = if unbound.is_empty() {
            Some(evaluate(&reading.value, &bindings).map_err(InputError::invalid)?)
        } else {
            None
        };
        Ok(EvalReport {
            source: expression.to_string(),
            expr: reading.value,
            warnings: reading.warnings,
            value,
            unbound,
        })
    }
}

/// `value` for a person: `0.5`, `0 + 2i`, `∞ (infinite)`,
/// `≈ 1.97007×10^434 (finite, but too large for a double)`, `undefined`.
pub fn value_text(value: &Value) -> String {
    match *value {
        Value::Real { value } => float(value),
        Value::Complex { re, im } => {
            let sign = if im < 0.0 { "-" } else { "+" };
            format!("{} {sign} {}i", float(re), float(im.abs()))
        }
        Value::Infinite { negative: true } => "-∞ (infinite)".to_string(),
        Value::Infinite { negative: false } => "∞ (infinite)".to_string(),
        Value::OutOfRange { negative, log10 } => format!(
            "≈ {}{} (finite, but too large for a double)",
            if negative { "-" } else { "" },
            power_of_ten(log10)
        ),
        Value::Undefined => "undefined".to_string(),
    }
}

/// 10^log10 written as `1.97007×10^434` (six digits), or `10^369693100`
/// when the exponent is so large that the digits after it say nothing.
pub(crate) fn power_of_ten(log10: f64) -> String {
    let exponent = log10.floor();
    if exponent > 1e15 {
        return format!("10^{log10:e}");
    }
    let mantissa = 10f64.powf(log10 - exponent);
    // Rounding may carry the mantissa to 10.0.
    let (mantissa, exponent) = if format!("{mantissa:.5}").starts_with("10") {
        (1.0, exponent + 1.0)
    } else {
        (mantissa, exponent)
    };
    if exponent >= 1e7 {
        format!("10^{exponent}")
    } else {
        format!("{mantissa:.5}×10^{exponent}")
    }
}

/// For a terminal: `read as`, `ascii`, `latex` and `value` lines. Without
/// a value, the `value` line names what is missing and how to give it.
pub fn text(r: &EvalReport) -> String {
    let shown = match &r.value {
        Some(v) => value_text(v),
        None => {
            let list = r
                .unbound
                .iter()
                .map(|s| format!("`{s}`"))
                .collect::<Vec<_>>()
                .join(", ");
            let example = r
                .unbound
                .iter()
                .map(|s| format!("--at {s}=1"))
                .collect::<Vec<_>>()
                .join(" ");
            format!("none: {list} left without a value (give values with {example})")
        }
    };
    format!(
        "read as: {}\nascii:   {}\nlatex:   {}\nvalue:   {shown}\n",
        unicode(&r.expr),
        ascii(&r.expr),
        latex(&r.expr)
    )
}

/// The JSON documented in the README: `{"interpreted", "unicode", "latex",
/// "mathml", "value", "status", "unbound", "warnings"}`.
pub fn json(r: &EvalReport) -> serde_json::Value {
    let value = match r.value {
        Some(Value::Real { value }) => json!(value),
        Some(Value::Complex { re, im }) => json!({"re": re, "im": im}),
        Some(Value::OutOfRange { negative, log10 }) => {
            json!({"negative": negative, "log10": log10})
        }
        _ => serde_json::Value::Null,
    };
    let status = match r.value {
        None => "unevaluated",
        Some(Value::Real { .. }) => "real",
        Some(Value::Complex { .. }) => "complex",
        Some(Value::Infinite { negative: false }) => "infinite",
        Some(Value::Infinite { negative: true }) => "negative_infinite",
        Some(Value::OutOfRange { .. }) => "out_of_range",
        Some(Value::Undefined) => "undefined",
    };
    let warnings: Vec<String> = r.warnings.iter().map(|w| w.kind.to_string()).collect();
    json!({
        "interpreted": ascii(&r.expr),
        "unicode": unicode(&r.expr),
        "latex": latex(&r.expr),
        "mathml": mathml::math(&r.expr),
        "value": value,
        "status": status,
        "unbound": r.unbound,
        "warnings": warnings,
    })
}
