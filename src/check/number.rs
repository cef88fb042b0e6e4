//! Number answers: a value, typed as a number or an expression
//! (`4*pi^2*0.5/1.4^2`), within a relative tolerance, optionally followed by
//! the expected unit.

use super::feedback::{Check, CheckKind, Feedback, Finding, NumberHint};
use super::{read_as, Outcome};
use crate::symbolic::eval::{evaluate, Bindings, Value};
use crate::symbolic::print::ascii;
use crate::syntax::{read_expression, Context, Mode};

/// The default relative tolerance of number answers.
pub const DEFAULT_TOLERANCE: f64 = 1e-3;

/// Removes a trailing unit (`10.07 m/s^2` with unit `m/s^2`), comparing
/// without spaces; returns the rest and whether a unit was found.
fn strip_unit<'a>(answer: &'a str, unit: Option<&str>) -> (&'a str, bool) {
    let Some(unit) = unit else {
        return (answer, false);
    };
    let squeezed_unit: String = unit.chars().filter(|c| !c.is_whitespace()).collect();
    if squeezed_unit.is_empty() {
        return (answer, false);
    }
    let trimmed = answer.trim_end();
    // Walk back over the answer's characters until the non-space suffix
    // equals the unit.
    let mut collected = String::new();
    for (i, c) in trimmed.char_indices().rev() {
        if c.is_whitespace() {
            continue;
        }
        collected.insert(0, c);
        if collected == squeezed_unit {
            return (&trimmed[..i], true);
        }
        if collected.len() > squeezed_unit.len() {
            break;
        }
    }
    (answer, false)
}

/// The context numbers are read in: no names at all, not even `t`, so that a
/// stray word is reported as unknown without "known here: t".
fn number_context() -> Context {
    let mut ctx = Context::new(Mode::Expression, &[]);
    ctx.independent = String::new();
    ctx
}

/// The value of a constant expression, if `text` is one.
fn constant(text: &str) -> Option<f64> {
    let reading = read_expression(text, &number_context()).ok()?;
    match evaluate(&reading.value, &Bindings::new()) {
        Ok(Value::Real { value }) if value.is_finite() => Some(value),
        _ => None,
    }
}

/// An answer written with another unit than the expected one (`10.07 kg`
/// where the unit is m/s^2): the number followed by a word that does not
/// read. Wrong, but the feedback says whether the number itself is right.
fn other_unit(answer: &str, expected: f64, tolerance: f64, unit: Option<&str>) -> Option<Outcome> {
    let trimmed = answer.trim();
    // The first place where a space is followed by a letter starts the unit.
    let split = trimmed
        .char_indices()
        .zip(trimmed.chars().skip(1))
        .find(|((_, c), next)| c.is_whitespace() && next.is_alphabetic())
        .map(|((i, _), _)| i)?;
    let (number, written) = (trimmed[..split].trim(), trimmed[split..].trim());
    let value = constant(number)?;
    let right = (value - expected).abs() <= tolerance * expected.abs();
    Some(Outcome {
        correct: false,
        score: 0.0,
        interpreted: Some(format!(
            "{} {written}",
            crate::symbolic::print::float(value)
        )),
        feedback: vec![Feedback::OtherUnit {
            value,
            written: written.to_string(),
            wanted: unit.map(str::to_string),
            number_right: right,
        }],
        checks: vec![
            Check {
                kind: CheckKind::Parses,
                passed: true,
                finding: Finding::ReadWithUnit {
                    value,
                    unit: written.to_string(),
                },
            },
            Check {
                kind: CheckKind::Unit,
                passed: false,
                finding: Finding::ExpectedUnit {
                    unit: unit.map(str::to_string),
                },
            },
        ],
    })
}

/// Checks a number answer against `expected`.
pub fn check_number(answer: &str, expected: f64, tolerance: f64, unit: Option<&str>) -> Outcome {
    if answer.trim().is_empty() {
        return Outcome::empty();
    }
    let (body, had_unit) = strip_unit(answer, unit);
    let reading = match read_expression(body, &number_context()) {
        Ok(r) => r,
        Err(mut e) => {
            if let Some(outcome) = other_unit(answer, expected, tolerance, unit) {
                return outcome;
            }
            // No name is known in a number (the context's empty independent
            // variable stands for "no t"); do not list it.
            if let crate::syntax::ParseErrorKind::UnknownName {
                known, suggestion, ..
            } = &mut e.kind
            {
                known.retain(|k| !k.is_empty());
                if suggestion.as_deref() == Some("") {
                    *suggestion = None;
                }
            }
            let mut outcome = Outcome::unparsed(body, &e);
            if let Some(u) = unit {
                outcome.feedback.push(Feedback::TypeANumber {
                    unit: u.to_string(),
                });
            }
            return outcome;
        }
    };
    let value = match evaluate(&reading.value, &Bindings::new()) {
        Ok(Value::Real { value }) => value,
        _ => f64::NAN,
    };
    let interpreted = ascii(&reading.value);
    let error = ((value - expected) / expected).abs();
    let correct =
        value.is_finite() && (error <= tolerance || (expected == 0.0 && value.abs() <= tolerance));
    let mut feedback = Vec::new();
    if correct {
        feedback.push(Feedback::Correct);
    } else if !value.is_finite() {
        feedback.push(Feedback::NotFinite {
            interpreted: interpreted.clone(),
        });
    } else {
        let ratio = value / expected;
        let hint = if (ratio - 1000.0).abs() < 1.0
            || (ratio - 0.001).abs() < 1e-6
            || (ratio - 100.0).abs() < 0.1
            || (ratio - 0.01).abs() < 1e-5
        {
            Some(NumberHint::Units)
        } else if (ratio + 1.0).abs() <= tolerance {
            Some(NumberHint::Sign)
        } else if (ratio - 60.0).abs() < 0.1
            || (ratio - 1.0 / 60.0).abs() < 1e-4
            || (ratio - 3600.0).abs() < 1.0
        {
            Some(NumberHint::TimeUnits)
        } else if (ratio / (180.0 / std::f64::consts::PI) - 1.0).abs() <= tolerance.max(1e-3) {
            Some(NumberHint::Degrees)
        } else {
            None
        };
        feedback.push(Feedback::NumberOff {
            value,
            error,
            allowed: tolerance,
            hint,
        });
    }
    if let (Some(u), false) = (unit, had_unit) {
        if correct {
            feedback.push(Feedback::UnitNote {
                unit: u.to_string(),
            });
        }
    }
    let mut outcome = Outcome {
        correct,
        score: if correct { 1.0 } else { 0.0 },
        interpreted: Some(interpreted.clone()),
        feedback,
        checks: vec![
            read_as(&interpreted),
            Check {
                kind: CheckKind::Value,
                passed: correct,
                finding: Finding::RelativeError { error },
            },
        ],
    };
    outcome.warn(&reading.warnings);
    outcome
}
