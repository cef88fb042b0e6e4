//! Number answers: a value, typed as a number or an expression
//! (`4*pi^2*0.5/1.4^2`), within a relative tolerance, optionally followed by
//! a unit (converted to the part's: `5,059 s` for a part in minutes) and
//! optionally preceded by the quantity's name (`T = 1.57 s`).
//!
//! A degree sign after the number (`173.47°`, `5 º`) is the unit `deg`, not the
//! grammar's multiplication by π/180: a number answer's unit is checked against the
//! part's, so an angle is never taken for a time or a pure number. Inside the expression
//! (`sin(30°)`, `30° + 15°`) the sign keeps the grammar's meaning.

use super::feedback::{Check, CheckKind, Feedback, Finding, NumberHint};
use super::units::{is_degree_sign, units_of, with_unit, Dimension, Unit, UnitError};
use super::{read_as, Outcome};
use crate::symbolic::budget::{gate, ANSWER_LIMITS};
use crate::symbolic::eval::{evaluate, Bindings, Value};
use crate::symbolic::print::ascii;
use crate::syntax::diagnostic::abbreviate;
use crate::syntax::{read_expression, Context, Mode};

/// The default relative tolerance of number answers.
pub const DEFAULT_TOLERANCE: f64 = 1e-3;

/// How many characters of a number too large to be a measurement feedback shows
/// (`1e400` reads as 401 digits).
const LARGE_ECHO: usize = 24;

/// What a number answer without a unit means, for a part that has a unit
/// (`missing_unit = "accept" | "reject"` in exercise files).
#[derive(Debug, Clone, Copy, Default, PartialEq, Eq, serde::Serialize)]
#[serde(rename_all = "lowercase")]
pub enum MissingUnit {
    /// The bare number is taken to be in the part's unit; a right one is
    /// right, with a note that names the unit (the default).
    #[default]
    Accept,
    /// The answer must carry a unit: a bare number scores 0, with feedback
    /// that asks for the unit.
    Reject,
}

impl MissingUnit {
    /// The policies' names in files.
    pub const NAMES: [&'static str; 2] = ["accept", "reject"];

    /// The policy called `name`.
    pub fn parse(name: &str) -> Option<MissingUnit> {
        match name.trim() {
            "accept" => Some(MissingUnit::Accept),
            "reject" => Some(MissingUnit::Reject),
            _ => None,
        }
    }
}

/// What a number part asks for.
#[derive(Clone, Copy, Debug)]
pub struct NumberSpec<'a> {
    /// The reference value, in `unit`.
    pub expected: f64,
    /// The relative tolerance.
    pub tolerance: f64,
    /// The unit of the reference, if any.
    pub unit: Option<&'a str>,
    /// The asked quantity's name (`T`), if the part gives it.
    pub symbol: Option<&'a str>,
    /// What a bare number means.
    pub missing_unit: MissingUnit,
}

/// `T = 1.57 s` → (`T`, `1.57 s`): a leading name and `=`. A measured value
/// is often written with `≈` or `~` (`T ≈ 1.57 s`, `≈ 1.57 s`): they read as
/// `=`, with or without the name, as a student means them.
fn split_name(answer: &str) -> (Option<&str>, &str) {
    let trimmed = answer.trim_start();
    if let Some(rest) = trimmed
        .strip_prefix('\u{2248}')
        .or_else(|| trimmed.strip_prefix('~'))
    {
        return (None, rest);
    }
    let Some((name, rest)) = answer.split_once(['=', '\u{2248}', '~']) else {
        return (None, answer);
    };
    let name = name.trim();
    let mut chars = name.chars();
    let is_name = matches!(chars.next(), Some(c) if c.is_alphabetic())
        && chars.all(|c| c.is_alphanumeric() || c == '_');
    if is_name && !rest.contains(['=', '\u{2248}', '~']) {
        (Some(name), rest)
    } else {
        (None, answer)
    }
}

/// Words a measured value is often introduced by (`about 7044 s`), read
/// through as `≈` is.
const APPROXIMATELY: [&str; 7] = [
    "approximately",
    "approx.",
    "approx",
    "about",
    "roughly",
    "around",
    "ca.",
];

/// A number answer as students write it beyond the grammar: a leading
/// `about` (see [`APPROXIMATELY`]), a full stop after the unit (`7044 sec.`,
/// the end of a sentence), the unit in brackets as lab reports have it
/// (`7044 (s)`, `7044 [s]`), and a quantity in two units of one dimension
/// (`1 h 57 min`, `117 min 24 s`, `5 ft 3 in`), which is their sum in the
/// first (`1.95 h`).
fn loosened(answer: &str) -> std::borrow::Cow<'_, str> {
    let mut text = answer.trim();
    for word in APPROXIMATELY {
        if let Some(rest) = text
            .get(..word.len())
            .filter(|w| w.eq_ignore_ascii_case(word))
            .map(|_| &text[word.len()..])
        {
            if rest.starts_with(char::is_whitespace) || word.ends_with('.') {
                text = rest.trim_start();
                break;
            }
        }
    }
    if let Some(rest) = text.strip_suffix('.') {
        if rest.ends_with(char::is_alphabetic) {
            text = rest;
        }
    }
    if let Some(unbracketed) = bracketed_unit(text) {
        return std::borrow::Cow::Owned(unbracketed);
    }
    if let Some(sum) = compound(text) {
        return std::borrow::Cow::Owned(sum);
    }
    std::borrow::Cow::Borrowed(text)
}

/// `7044 (s)` → `7044 s`: a unit in brackets at the end.
fn bracketed_unit(text: &str) -> Option<String> {
    let close = text.chars().next_back()?;
    let open = match close {
        ')' => '(',
        ']' => '[',
        _ => return None,
    };
    let at = text.rfind(open)?;
    let (before, inside) = (text[..at].trim_end(), &text[at + 1..text.len() - 1]);
    let unit = inside.trim();
    if before.is_empty() || !unit.contains(char::is_alphabetic) || Unit::parse(unit).is_err() {
        return None;
    }
    Some(format!("{before} {unit}"))
}

/// `1 h 57 min` → `1.95 h`: two or more plain numbers, each followed by a
/// unit of the same dimension, each unit smaller than the one before.
fn compound(text: &str) -> Option<String> {
    let mut rest = text.trim();
    let mut pairs: Vec<(f64, &str, Unit)> = Vec::new();
    while !rest.is_empty() {
        let number_end = rest
            .find(|c: char| !(c.is_ascii_digit() || c == '.'))
            .unwrap_or(rest.len());
        let value: f64 = rest[..number_end].parse().ok()?;
        rest = rest[number_end..].trim_start();
        let unit_end = rest
            .find(|c: char| !c.is_alphabetic())
            .unwrap_or(rest.len());
        let written = &rest[..unit_end];
        let unit = Unit::parse(written).ok().filter(|_| !written.is_empty())?;
        if let Some((_, _, previous)) = pairs.last() {
            if unit.dimension != previous.dimension || unit.factor >= previous.factor {
                return None;
            }
        }
        pairs.push((value, written, unit));
        rest = rest[unit_end..].trim_start();
    }
    let (_, first_written, first) = *pairs.first()?;
    if pairs.len() < 2 {
        return None;
    }
    let total: f64 = pairs
        .iter()
        .map(|(v, _, u)| u.convert(*v, &first))
        .sum::<Option<f64>>()?;
    Some(format!("{total} {first_written}"))
}

/// `2,15 s` → `2.15 s`: every comma between two digits as a decimal point;
/// `None` when there is none.
fn with_decimal_commas(text: &str) -> Option<String> {
    let bytes = text.as_bytes();
    let decimal = |i: usize| {
        bytes[i] == b','
            && i > 0
            && bytes[i - 1].is_ascii_digit()
            && bytes.get(i + 1).is_some_and(u8::is_ascii_digit)
    };
    if !(0..bytes.len()).any(decimal) {
        return None;
    }
    Some(
        text.char_indices()
            .map(|(i, c)| if decimal(i) { '.' } else { c })
            .collect(),
    )
}

/// `8.549 x 10^3` → `8.549 * 10^3`: a letter x between a number and a power
/// of ten is the times sign of scientific notation as typed without `×`. (No
/// number answer has a name x, so nothing else is read differently.)
fn with_times_ten(text: &str) -> std::borrow::Cow<'_, str> {
    let bytes = text.as_bytes();
    let mut out: Option<String> = None;
    let mut copied = 0;
    for (i, &b) in bytes.iter().enumerate() {
        if b != b'x' && b != b'X' {
            continue;
        }
        let before = text[..i].trim_end();
        let after = text[i + 1..].trim_start();
        let digit_before = before
            .as_bytes()
            .last()
            .is_some_and(|d| d.is_ascii_digit() || *d == b'.');
        if digit_before
            && after.starts_with("10")
            && after[2..].trim_start().starts_with(['^', '*'])
        {
            let o = out.get_or_insert_with(String::new);
            o.push_str(&text[copied..i]);
            o.push('*');
            copied = i + 1;
        }
    }
    match out {
        Some(mut o) => {
            o.push_str(&text[copied..]);
            std::borrow::Cow::Owned(o)
        }
        None => std::borrow::Cow::Borrowed(text),
    }
}

/// `5,059` → `5059`: commas that separate groups of three digits in a number
/// (`17,660 mph`). Any other comma is left for the parser to report.
fn without_thousands(text: &str) -> String {
    let chars: Vec<char> = text.chars().collect();
    let mut out = String::with_capacity(text.len());
    for (i, &c) in chars.iter().enumerate() {
        if c == ',' {
            let before = i > 0 && chars[i - 1].is_ascii_digit();
            let group = chars.len() >= i + 4
                && chars[i + 1..i + 4].iter().all(char::is_ascii_digit)
                && chars.get(i + 4).is_none_or(|d| !d.is_ascii_digit());
            if before && group {
                continue;
            }
        }
        out.push(c);
    }
    out
}

/// The same name, with Greek letters spelled out read as the letter (`omega`
/// is ω), for comparing a typed name with the asked one.
fn canonical_name(name: &str) -> String {
    const GREEK: &[(&str, &str)] = &[
        ("alpha", "α"),
        ("beta", "β"),
        ("gamma", "γ"),
        ("delta", "δ"),
        ("theta", "θ"),
        ("lambda", "λ"),
        ("mu", "μ"),
        ("nu", "ν"),
        ("pi", "π"),
        ("rho", "ρ"),
        ("tau", "τ"),
        ("phi", "φ"),
        ("omega", "ω"),
    ];
    GREEK
        .iter()
        .find(|(word, _)| *word == name)
        .map(|(_, letter)| letter.to_string())
        .unwrap_or_else(|| name.to_string())
}

/// Splits `1.57 s`, `1570ms`, `45°` into the number's text and a unit that
/// reads, taking the longest unit (so `1570 ms` is milliseconds, not a
/// number ending in `m` times seconds).
fn split_unit(text: &str) -> Option<(&str, &str, Unit)> {
    let trimmed = text.trim();
    for (i, c) in trimmed.char_indices() {
        if i == 0 || !(c.is_alphabetic() || is_degree_sign(c) || c == '1' || c == '/') {
            continue;
        }
        let before = trimmed[..i].chars().next_back()?;
        let starts = before.is_whitespace()
            || (c != '1' && (before.is_ascii_digit() || before == '.' || before == ')'));
        if !starts {
            continue;
        }
        let (number, unit) = (trimmed[..i].trim(), trimmed[i..].trim());
        if let Ok(u) = Unit::parse(unit) {
            if constant(number).is_some() {
                return Some((number, unit, u));
            }
        }
    }
    None
}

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
    // A space between two letters parts two words (`84.32 m in` is metres
    // times inches, not minutes), so it ends the match; spaces next to a
    // sign (`m / s ^ 2`) do not.
    let mut spaced = false;
    for (i, c) in trimmed.char_indices().rev() {
        if c.is_whitespace() {
            spaced = !collected.is_empty();
            continue;
        }
        if spaced && c.is_alphabetic() && collected.starts_with(char::is_alphabetic) {
            break;
        }
        spaced = false;
        collected.insert(0, c);
        if collected == squeezed_unit {
            // The unit is a word of its own: `s` does not end `seconds`, nor
            // the quotient `rev/s` or the product `N*s`.
            let before = trimmed[..i].chars().next_back();
            if before.is_some_and(|b| {
                b.is_alphabetic() || matches!(b, '/' | '*' | '·' | '⋅' | '×' | '^')
            }) {
                break;
            }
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
    let shown = format!("{} {written}", crate::symbolic::print::float(value));
    let reads = match Unit::parse(written) {
        // A word that is no unit: say so, and which units the part takes; whether the
        // number is right cannot be said, as nothing says what the word means.
        Err(UnitError::Unknown { word, suggestion }) => {
            let wanted = unit.and_then(|u| Unit::parse(u).ok());
            let dimension = wanted.map(|u| u.shown_dimension());
            return Some(refused_unit(
                value,
                written,
                unit.map(str::to_string),
                shown,
                Feedback::UnknownUnit {
                    written: written.to_string(),
                    word,
                    suggestion: suggestion.map(str::to_string),
                    wanted: unit.map(str::to_string),
                    dimension,
                    spellings: dimension
                        .map(|d| units_of(d).into_iter().map(str::to_string).collect())
                        .unwrap_or_default(),
                },
            ));
        }
        Err(_) => false,
        Ok(_) => true,
    };
    // The number is judged only when what follows it reads as a unit.
    let right = reads && within(value, expected, tolerance);
    Some(refused_unit(
        value,
        written,
        unit.map(str::to_string),
        format!("{} {written}", crate::symbolic::print::float(value)),
        Feedback::OtherUnit {
            value,
            written: written.to_string(),
            wanted: unit.map(str::to_string),
            number_right: right,
        },
    ))
}

/// |value − expected| within `tolerance` of |expected|: whether the number
/// alone would be right.
fn within(value: f64, expected: f64, tolerance: f64) -> bool {
    (value - expected).abs() <= tolerance * expected.abs()
}

/// A number read with a unit (`written`) that is not the one asked for
/// (`wanted`): score 0, `feedback` saying how, and the two checks (read,
/// and the wrong unit).
fn refused_unit(
    value: f64,
    written: &str,
    wanted: Option<String>,
    interpreted: String,
    feedback: Feedback,
) -> Outcome {
    Outcome {
        correct: false,
        score: 0.0,
        interpreted: Some(interpreted),
        feedback: vec![feedback],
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
                finding: Finding::ExpectedUnit { unit: wanted },
            },
        ],
        too_complex: None,
    }
}

/// Checks a number answer against `expected` (in `unit`, when given).
pub fn check_number(answer: &str, expected: f64, tolerance: f64, unit: Option<&str>) -> Outcome {
    check_number_spec(
        answer,
        &NumberSpec {
            expected,
            tolerance,
            unit,
            symbol: None,
            missing_unit: MissingUnit::Accept,
        },
    )
}

/// Checks a number answer against a part's [`NumberSpec`].
pub fn check_number_spec(answer: &str, spec: &NumberSpec<'_>) -> Outcome {
    if answer.trim().is_empty() {
        return Outcome::empty();
    }
    let (name, rest) = split_name(answer);
    let loosened = loosened(rest);
    let typed = with_times_ten(&loosened);
    let mut outcome = value_and_unit(&without_thousands(&typed), spec);
    // Where the comma is the decimal separator, `2,15 s` is 2.15 s: read so
    // when the answer does not read otherwise, or is right only so (2,152 is
    // 2152 by the thousands rule above, 2.152 with a decimal comma).
    if !outcome.correct {
        if let Some(decimal) = with_decimal_commas(&typed) {
            let mut other = value_and_unit(&decimal, spec);
            if other.correct || (outcome.interpreted.is_none() && other.interpreted.is_some()) {
                other.feedback.push(Feedback::DecimalComma {
                    typed: typed.trim().to_string(),
                    read: decimal.trim().to_string(),
                });
                outcome = other;
            }
        }
    }
    if let (Some(typed), Some(asked)) = (name, spec.symbol) {
        if canonical_name(typed) != canonical_name(asked) {
            outcome.feedback.push(Feedback::QuantityName {
                typed: typed.to_string(),
                asked: asked.to_string(),
            });
        }
    }
    outcome
}

fn value_and_unit(answer: &str, spec: &NumberSpec<'_>) -> Outcome {
    let NumberSpec {
        expected,
        tolerance,
        unit,
        ..
    } = *spec;
    let wanted = unit.and_then(|u| Unit::parse(u).ok());
    let (body, mut had_unit) = strip_unit(answer, unit);
    // A unit other than the part's, spelled differently or of the same
    // dimension: the number is converted to the part's unit.
    let mut written: Option<(String, Unit)> = None;
    let mut body = body.to_string();
    // A trailing degree sign is a unit even though the grammar reads `45°` (as
    // 45·π/180): otherwise an angle would pass for any dimension. A split that
    // leaves a degree sign in the number (`30° + 15°`) is the grammar's.
    // The part's unit found at the end may also end a longer unit (`s` ends
    // `meters per s`): when what is left does not read, the whole answer is
    // split again.
    let degrees = body.trim_end().ends_with(is_degree_sign);
    let mut read = read_expression(&body, &number_context());
    if (degrees && !had_unit) || read.is_err() {
        if let Some((number, unit_text, u)) = split_unit(answer) {
            if !(degrees && number.contains(is_degree_sign)) {
                written = Some((unit_text.to_string(), u));
                body = number.to_string();
                had_unit = false;
                read = read_expression(&body, &number_context());
            }
        }
    }
    let reading = match read {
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
            let mut outcome = Outcome::unparsed(&body, &e);
            if let Some(u) = unit {
                outcome.feedback.push(Feedback::TypeANumber {
                    unit: u.to_string(),
                });
            }
            return outcome;
        }
    };
    // The same shape limits as every answer; evaluating once is then
    // linear in the size of what was read.
    if let Err(refused) = gate(&reading.value, &ANSWER_LIMITS) {
        return Outcome {
            interpreted: Some(ascii(&reading.value)),
            ..Outcome::too_complex(&refused.reason)
        };
    }
    let typed = match evaluate(&reading.value, &Bindings::new()) {
        Ok(Value::Real { value }) => value,
        // A real number beyond the double's range (`1e400`): too large to be a
        // measurement, which the infinity says below.
        Ok(Value::OutOfRange { negative, .. }) => {
            if negative {
                f64::NEG_INFINITY
            } else {
                f64::INFINITY
            }
        }
        _ => f64::NAN,
    };
    let mut interpreted = ascii(&reading.value);
    let mut converted_from = None;
    let value = match (&written, wanted) {
        (Some((text, given)), Some(part_unit)) => match given.convert(typed, &part_unit) {
            Some(v) => {
                interpreted = with_unit(&interpreted, text);
                converted_from = Some(text.clone());
                v
            }
            None => {
                return wrong_dimension(
                    typed,
                    text,
                    *given,
                    unit.unwrap_or(""),
                    part_unit,
                    expected,
                    tolerance,
                    &interpreted,
                );
            }
        },
        (Some((text, given)), None) if unit.is_none() => {
            // The part asks for a pure number: a unit of cycles counts them (`3
            // cycles` is 3); any other unit is of the wrong dimension.
            let counted = given.counted();
            if counted.dimension != Dimension::NONE {
                return wrong_dimension(
                    typed,
                    text,
                    *given,
                    "",
                    Unit::ONE,
                    expected,
                    tolerance,
                    &interpreted,
                );
            }
            interpreted = with_unit(&interpreted, text);
            converted_from = Some(text.clone());
            typed * counted.factor
        }
        (Some((text, _)), None) => {
            // The part's unit is not in the table.
            if let Some(outcome) = other_unit(answer, expected, tolerance, unit) {
                return outcome;
            }
            interpreted = with_unit(&interpreted, text);
            typed
        }
        (None, _) => {
            // The part's own unit, typed (`2.007 s`): echoed with the
            // number, as a converted unit is (`2007 ms`).
            if had_unit {
                if let Some(u) = unit {
                    interpreted = with_unit(&interpreted, u.trim());
                }
            }
            typed
        }
    };
    let error = ((value - expected) / expected).abs();
    let within =
        value.is_finite() && (error <= tolerance || (expected == 0.0 && value.abs() <= tolerance));
    let bare = written.is_none() && !had_unit;
    let unit_missing = bare && unit.is_some() && spec.missing_unit == MissingUnit::Reject;
    let correct = within && !unit_missing;
    if value.is_infinite() {
        // `1e400` prints as 401 digits: show the start only.
        interpreted = abbreviate(&interpreted, LARGE_ECHO).into_owned();
    }
    let mut feedback = Vec::new();
    if correct {
        feedback.push(Feedback::Correct);
        if let (Some(from), Some(to)) = (&converted_from, unit) {
            feedback.push(Feedback::Converted {
                value: typed,
                written: from.clone(),
                converted: value,
                unit: to.to_string(),
            });
        }
    } else if unit_missing && within {
        feedback.push(Feedback::UnitMissing {
            unit: unit.unwrap_or_default().to_string(),
        });
    } else if value.is_infinite() {
        feedback.push(Feedback::TooLarge {
            interpreted: interpreted.clone(),
        });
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
        let rounded = match hint {
            None if typed != 0.0 => {
                rounded_too_far(&body, typed, expected * typed / value, tolerance)
            }
            _ => None,
        };
        feedback.push(Feedback::NumberOff {
            value,
            error,
            allowed: tolerance,
            hint,
            // (Not for the part's unit spelled otherwise, `1.55 sec` for s.)
            converted: converted_from
                .as_ref()
                .zip(unit)
                .filter(|_| value != typed)
                .map(|(from, to)| {
                    (
                        format!("{} {from}", crate::symbolic::print::float(typed)),
                        to.to_string(),
                    )
                }),
        });
        if let Some((digits, needed)) = rounded {
            feedback.push(Feedback::RoundedTooFar { digits, needed });
        }
        if unit_missing {
            feedback.push(Feedback::UnitMissing {
                unit: unit.unwrap_or_default().to_string(),
            });
        }
    }
    if let (Some(u), true, false) = (unit, bare, unit_missing) {
        if correct {
            feedback.push(Feedback::UnitNote {
                unit: u.to_string(),
            });
        }
    }
    let mut checks = vec![
        read_as(&interpreted),
        Check {
            kind: CheckKind::Value,
            passed: within,
            finding: Finding::RelativeError { error },
        },
    ];
    if unit_missing {
        checks.push(Check {
            kind: CheckKind::Unit,
            passed: false,
            finding: Finding::ExpectedUnit {
                unit: unit.map(str::to_string),
            },
        });
    }
    let mut outcome = Outcome {
        correct,
        score: if correct { 1.0 } else { 0.0 },
        interpreted: Some(interpreted.clone()),
        feedback,
        checks,
        too_complex: None,
    };
    outcome.warn(&reading.warnings);
    outcome
}

/// The significant digits of a plain decimal as typed (`1.55`, `-0.0698`,
/// `7044`, `1.5e3`), or `None` for anything else (an expression, `2π`) and
/// for an integer ending in zeros, whose count is not sure.
pub(crate) fn significant_digits(text: &str) -> Option<usize> {
    let text = text.trim().trim_start_matches(['-', '+', '−']);
    let mantissa = match text.find(['e', 'E']) {
        Some(at) => {
            let exponent = text[at + 1..].trim_start_matches(['-', '+']);
            if exponent.is_empty() || !exponent.bytes().all(|b| b.is_ascii_digit()) {
                return None;
            }
            &text[..at]
        }
        None => text,
    };
    let (whole, fraction) = mantissa.split_once('.').unwrap_or((mantissa, ""));
    let digits = |s: &str| s.bytes().all(|b| b.is_ascii_digit());
    if (whole.is_empty() && fraction.is_empty()) || !digits(whole) || !digits(fraction) {
        return None;
    }
    // An integer's trailing zeros may or may not be significant (`10`,
    // `7000`): no count is sure.
    if !mantissa.contains('.') && whole.ends_with('0') {
        return None;
    }
    let all: String = format!("{whole}{fraction}");
    let significant = all.trim_start_matches('0');
    Some(significant.len()).filter(|&n| n > 0)
}

/// `v` rounded to `digits` significant digits.
pub(crate) fn round_significant(v: f64, digits: usize) -> f64 {
    if v == 0.0 || !v.is_finite() {
        return v;
    }
    let scale = 10f64.powi(digits as i32 - 1 - v.abs().log10().floor() as i32);
    (v * scale).round() / scale
}

/// For a wrong number typed as the plain decimal `text` (value `typed`),
/// whether it is `expected` (in the unit typed) rounded to the digits it
/// has, and if so those digits and the fewest that meet `tolerance`.
fn rounded_too_far(
    text: &str,
    typed: f64,
    expected: f64,
    tolerance: f64,
) -> Option<(usize, usize)> {
    let digits = significant_digits(text)?;
    if !expected.is_finite() || expected == 0.0 {
        return None;
    }
    // Half a unit of its last digit, and a little for the decimal's binary
    // rounding.
    let last = 10f64.powi(typed.abs().log10().floor() as i32 + 1 - digits as i32);
    if (typed - expected).abs() > 0.5 * last * (1.0 + 1e-9) {
        return None;
    }
    let needed = (digits + 1..=15).find(|&n| {
        let r = round_significant(expected, n);
        (r - expected).abs() <= tolerance * expected.abs()
    })?;
    Some((digits, needed))
}

/// A number with a unit of another dimension than the part's: wrong, with
/// feedback that names both dimensions (and whether the number would be
/// right in the part's unit). An empty `wanted_text` is a part that asks for a
/// pure number.
#[allow(clippy::too_many_arguments)]
fn wrong_dimension(
    value: f64,
    written: &str,
    given: Unit,
    wanted_text: &str,
    wanted: Unit,
    expected: f64,
    tolerance: f64,
    interpreted: &str,
) -> Outcome {
    let number_right = within(value, expected, tolerance);
    refused_unit(
        value,
        written,
        (!wanted_text.is_empty()).then(|| wanted_text.to_string()),
        with_unit(interpreted, written),
        Feedback::WrongDimension {
            value,
            written: written.to_string(),
            given: given.shown_dimension(),
            wanted: wanted.dimension,
            unit: wanted_text.to_string(),
            number_right,
        },
    )
}
