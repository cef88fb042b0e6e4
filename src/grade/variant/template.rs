//! Statements and prompts as templates: `m = {m} kg`, computed values `{c^2 - 4*m*k}`,
//! and values to stated digits: `{T:.3}` (three digits after the point) or `{T:3sig}`
//! (three significant digits). `{{` and `}}` are literal braces.

use crate::symbolic::eval::eval_real;
use crate::symbolic::print::ascii;
use crate::symbolic::simplify::simplify;
use crate::symbolic::Expr;
use crate::syntax::{read_expression, Context, Mode};
use std::collections::BTreeMap;

/// How a placeholder's value is written.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Format {
    /// Exactly: `5/2`, `2.5` (a value drawn from a decimal step), `2*sqrt(10)`.
    Exact,
    /// Rounded to this many digits after the decimal point (`{T:.3}` → `4.443`).
    Decimals(usize),
    /// Rounded to this many significant digits (`{T:3sig}` → `4.44`).
    Significant(usize),
}

/// One piece of a template.
#[derive(Clone, Debug, PartialEq)]
enum Piece {
    Text(String),
    Value { expr: Expr, format: Format },
}

/// A statement or prompt with its placeholders read.
#[derive(Clone, Debug, PartialEq)]
pub struct Template {
    pieces: Vec<Piece>,
}

/// Why a template does not read: the placeholder and what is wrong with it.
#[derive(Clone, Debug, PartialEq)]
pub struct TemplateError {
    /// The placeholder's text, without the braces.
    pub placeholder: String,
    /// What is wrong.
    pub why: String,
}

fn format_of(spec: &str) -> Option<Format> {
    let spec = spec.trim();
    if let Some(n) = spec.strip_prefix('.') {
        return n.parse().ok().filter(|&n| n <= 15).map(Format::Decimals);
    }
    if let Some(n) = spec.strip_suffix("sig") {
        return n
            .trim()
            .parse()
            .ok()
            // A double holds 15 significant digits for certain; more would
            // print digits of the rounding, not of the value.
            .filter(|&n| (1..=15).contains(&n))
            .map(Format::Significant);
    }
    None
}

impl Template {
    /// Reads `text`, whose placeholders may use `names` (and `pi`, `e`).
    pub fn parse(text: &str, names: &[&str]) -> Result<Template, TemplateError> {
        let mut ctx = Context::new(Mode::Expression, names);
        ctx.independent = String::new();
        let mut pieces = Vec::new();
        let mut literal = String::new();
        let mut chars = text.char_indices().peekable();
        while let Some((i, c)) = chars.next() {
            match c {
                '{' if chars.peek().map(|&(_, d)| d) == Some('{') => {
                    chars.next();
                    literal.push('{');
                }
                '}' if chars.peek().map(|&(_, d)| d) == Some('}') => {
                    chars.next();
                    literal.push('}');
                }
                '}' => {
                    return Err(TemplateError {
                        placeholder: String::new(),
                        why: "is a `}` without its `{`; write `}}` for a literal brace".to_string(),
                    })
                }
                '{' => {
                    // The placeholder runs to the matching `}` (the grammar allows braces
                    // as brackets, so `{e^{-b}}` is one placeholder).
                    let mut depth = 1;
                    let mut end = None;
                    for (j, d) in chars.by_ref() {
                        match d {
                            '{' => depth += 1,
                            '}' => {
                                depth -= 1;
                                if depth == 0 {
                                    end = Some(j);
                                    break;
                                }
                            }
                            _ => {}
                        }
                    }
                    let Some(end) = end else {
                        return Err(TemplateError {
                            placeholder: text[i + 1..].to_string(),
                            why: "has no closing `}`; write `{{` for a literal brace".to_string(),
                        });
                    };
                    let inside = &text[i + 1..end];
                    let (body, format) = match inside.rsplit_once(':') {
                        Some((body, spec)) => match format_of(spec) {
                            Some(f) => (body, f),
                            None => {
                                return Err(TemplateError {
                                    placeholder: inside.to_string(),
                                    why: format!("has the format `{spec}`; use `.N` (N from 0 to 15 digits after the point) or `Nsig` (N from 1 to 15 significant digits)"),
                                })
                            }
                        },
                        None => (inside, Format::Exact),
                    };
                    let expr = read_expression(body, &ctx)
                        .map_err(|e| TemplateError {
                            placeholder: inside.to_string(),
                            why: format!("does not read: {e}"),
                        })?
                        .value;
                    if !literal.is_empty() {
                        pieces.push(Piece::Text(std::mem::take(&mut literal)));
                    }
                    pieces.push(Piece::Value { expr, format });
                }
                c => literal.push(c),
            }
        }
        if !literal.is_empty() {
            pieces.push(Piece::Text(literal));
        }
        Ok(Template { pieces })
    }

    /// Whether the template has any placeholder.
    pub fn has_placeholders(&self) -> bool {
        self.pieces.iter().any(|p| matches!(p, Piece::Value { .. }))
    }

    /// The first placeholder that has no finite real value with `values` (a
    /// division by zero, the square root of a negative number), with its text
    /// and what it came to.
    pub fn first_without_value(&self, values: &BTreeMap<String, Expr>) -> Option<TemplateError> {
        self.placeholders()
            .find_map(|expr| placeholder_without_value(expr, values))
    }

    /// The placeholders' expressions, in order.
    pub fn placeholders(&self) -> impl Iterator<Item = &Expr> {
        self.pieces.iter().filter_map(|piece| match piece {
            Piece::Value { expr, .. } => Some(expr),
            Piece::Text(_) => None,
        })
    }

    /// The text with the values filled in. A value that does not evaluate is written
    /// as the expression (so nothing is ever lost from a statement).
    pub fn render(&self, values: &BTreeMap<String, Expr>) -> String {
        let mut out = String::new();
        for (i, piece) in self.pieces.iter().enumerate() {
            match piece {
                Piece::Text(t) => out.push_str(t),
                Piece::Value { expr, format } => {
                    let text = value_text(&expr.substitute(values), *format);
                    // A fraction or an expression right before a letter or a bracket
                    // (`{m}x''` with m = 5/2) is bracketed, so that `(5/2)x''` does not
                    // read as 5/(2x'').
                    let glued = matches!(self.pieces.get(i + 1), Some(Piece::Text(next))
                        if next.starts_with(|c: char| c.is_alphanumeric() || c == '('));
                    let compound = text.contains(['/', '*', '+', '('])
                        || text.get(1..).is_some_and(|t| t.contains('-'));
                    if glued && text == "1" {
                        // A coefficient of 1 is not written (`{m}x''` with m = 1 is
                        // x'', not 1x''), nor the 1 of -1.
                    } else if glued && text == "-1" {
                        out.push('-');
                    } else if glued && compound {
                        out.push_str(&format!("({text})"));
                    } else {
                        out.push_str(&text);
                    }
                }
            }
        }
        out
    }
}

/// Why the placeholder `expr` has no finite real value with `values`, decided
/// exactly (the values are exact, so a division by zero is one), or `None`
/// when it has one.
pub fn placeholder_without_value(
    expr: &Expr,
    values: &BTreeMap<String, Expr>,
) -> Option<TemplateError> {
    let exact = simplify(&expr.substitute(values));
    match eval_real(&exact, &Default::default()) {
        Ok(v) if v.is_finite() => None,
        _ => Some(TemplateError {
            placeholder: ascii(expr),
            why: format!(
                "has no value: it comes to `{}`, which is not a finite real number",
                ascii(&exact)
            ),
        }),
    }
}

/// A value as a template writes it.
pub fn value_text(e: &Expr, format: Format) -> String {
    let exact = simplify(e);
    match format {
        Format::Exact => ascii(&exact),
        Format::Decimals(n) => match eval_real(&exact, &Default::default()) {
            Ok(v) if v.is_finite() => {
                let s = format!("{v:.n$}");
                // `-0.000` reads as a sign error; zero has no sign.
                if s.trim_start_matches('-')
                    .chars()
                    .all(|c| c == '0' || c == '.')
                {
                    s.trim_start_matches('-').to_string()
                } else {
                    s
                }
            }
            _ => ascii(&exact),
        },
        Format::Significant(n) => match eval_real(&exact, &Default::default()) {
            Ok(v) if v.is_finite() => significant(v, n),
            _ => ascii(&exact),
        },
    }
}

/// `v` to `n` significant digits, in plain notation (`0.000123`, `17700`).
fn significant(v: f64, n: usize) -> String {
    if v == 0.0 {
        return "0".to_string();
    }
    let magnitude = v.abs().log10().floor() as i32;
    let decimals = (n as i32 - 1 - magnitude).max(0) as usize;
    let scale = 10f64.powi(n as i32 - 1 - magnitude);
    let rounded = (v * scale).round() / scale;
    if rounded.is_finite() && rounded.abs() < 1e15 {
        return format!("{rounded:.decimals$}");
    }
    // Near the ends of the doubles' range (1e-320, 1e308) the scale itself
    // overflows, and from 1e15 on a double's integer digits are not the
    // rounded ones (1e23 is 99999999999999991611392): round through the
    // decimal exponent form instead, which holds any finite value, and
    // write it out plainly.
    let text = format!("{:.*e}", n.saturating_sub(1), v);
    let Some((mantissa, exponent)) = text.split_once('e') else {
        return text;
    };
    let exponent: i32 = exponent.parse().unwrap_or(0);
    let (sign, mantissa) = match mantissa.strip_prefix('-') {
        Some(rest) => ("-", rest),
        None => ("", mantissa),
    };
    let digits: String = mantissa.chars().filter(char::is_ascii_digit).collect();
    let point = 1 + exponent;
    let plain = if point <= 0 {
        format!("0.{}{digits}", "0".repeat(point.unsigned_abs() as usize))
    } else if point as usize >= digits.len() {
        format!("{digits}{}", "0".repeat(point as usize - digits.len()))
    } else {
        format!(
            "{}.{}",
            &digits[..point as usize],
            &digits[point as usize..]
        )
    };
    format!("{sign}{plain}")
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::symbolic::Number;

    fn render(text: &str) -> String {
        let values = BTreeMap::from([
            (
                "m".to_string(),
                Expr::Num(Number::parse_literal("2.5").unwrap()),
            ),
            ("k".to_string(), Expr::int(10)),
            ("c".to_string(), Expr::int(4)),
        ]);
        Template::parse(text, &["m", "k", "c"])
            .unwrap()
            .render(&values)
    }

    #[test]
    fn templates_fill_in_values() {
        assert_eq!(render("m = {m} kg, k = {k} N/m"), "m = 2.5 kg, k = 10 N/m");
        assert_eq!(render("c^2 - 4mk = {c^2 - 4*m*k}"), "c^2 - 4mk = -84");
        assert_eq!(render("T = {2*pi*sqrt(m/k):.3} s"), "T = 3.142 s");
        assert_eq!(render("T = {2*pi*sqrt(m/k):3sig} s"), "T = 3.14 s");
        assert_eq!(render("a = {k/m}, b = {c/(2*m)}"), "a = 4, b = 0.8");
        assert_eq!(render("{{literal}} {{m}}"), "{literal} {m}");
        assert_eq!(render("{sqrt(k*m)}"), "5");
        assert_eq!(render("{k/4}x'' + {m}x = 0"), "(5/2)x'' + 2.5x = 0");
        assert_eq!(render("{2000*k:2sig}"), "20000");
        // At the ends of the doubles' range, still the digits, never NaN.
        assert_eq!(significant(1.5e-320, 2), format!("0.{}15", "0".repeat(319)));
        assert_eq!(significant(-1.7e308, 2), format!("-17{}", "0".repeat(307)));
        assert_eq!(
            significant(1.234e-310, 3),
            format!("0.{}123", "0".repeat(309))
        );
        assert_eq!(significant(1e23, 2), format!("1{}", "0".repeat(23)));
        assert_eq!(significant(123456789012345680.0, 3), "123000000000000000");
        // A coefficient of 1 or -1 before a letter is written as the book does.
        assert_eq!(render("{k/10}x'' + {c-5}x' + {k}x"), "x'' + -x' + 10x");
        assert_eq!(render("k/10 = {k/10}, {k/10} m"), "k/10 = 1, 1 m");
        for bad in ["{q}", "{m", "m}", "{m:.x}", "{m +}"] {
            assert!(Template::parse(bad, &["m"]).is_err(), "{bad}");
        }
    }
}
