//! The `[draw]` table of an exercise file: the parameters each student draws for their own
//! version of the exercise, and the conditions the draws must meet.
//!
//! ```toml
//! seed = "fall-2027"                      # top level: the course seed (optional)
//!
//! [draw]
//! m = { range = [1, 10], step = 0.5 }     # 1, 1.5, 2, ..., 10
//! k = { range = [5, 50] }                 # integer ends: step 1
//! c = { choose = [2, 4, 6, 8] }
//! b = { value = "c/(2*m)" }               # computed from the names above
//! require = "c^2 < 4*m*k"                 # or a list of conditions
//! ```
//!
//! This module checks the table's shape and keeps its values exact: numbers written in the
//! file are read as the decimals they are written as (`0.1` is 1/10, not the double
//! nearest to it), and a string may hold a fraction (`step = "1/3"`). Expressions
//! (computed values, conditions) stay strings; [`crate::grade::variant`] reads them,
//! draws, and reports an infeasible `require` when the file loads.

use serde::Serialize;
use toml::Spanned;

use super::raw::{Ctx, Raw};
use super::table::{symbol_problem, Table};
use super::{ExerciseError, Scope};
use crate::symbolic::Number;

/// The keys of one drawn name's table.
const ENTRY_KEYS: &[&str] = &["range", "step", "choose", "value"];

/// The most values one `range` may have; more is almost surely a mistaken step.
pub const MAX_GRID: u64 = 1_000_000_000;

/// The `[draw]` table: drawn and computed names in file order, and the conditions.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct DrawSpec {
    /// The names, in file order (a computed value may use the names before it).
    pub entries: Vec<DrawEntry>,
    /// Conditions every draw must satisfy (`c^2 < 4*m*k`), with their lines.
    pub require: Vec<(String, usize)>,
    /// The 1-based line of the `[draw]` header.
    pub line: usize,
}

/// One name of the `[draw]` table.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct DrawEntry {
    /// The symbol (`m`).
    pub name: String,
    /// Where its value comes from.
    pub source: DrawSource,
    /// The 1-based line of the name.
    pub line: usize,
}

/// How a name gets its value.
#[derive(Debug, Clone, PartialEq, Serialize)]
#[serde(tag = "kind", rename_all = "lowercase")]
pub enum DrawSource {
    /// `lo, lo + step, …` up to `hi` (inclusive when it is on the grid).
    Range {
        /// The first value.
        #[serde(serialize_with = "exact")]
        lo: Number,
        /// The last value allowed.
        #[serde(serialize_with = "exact")]
        hi: Number,
        /// The spacing, > 0.
        #[serde(serialize_with = "exact")]
        step: Number,
        /// How many values the grid has.
        count: u64,
    },
    /// One of a list.
    Choose {
        /// The values.
        #[serde(serialize_with = "exact_list")]
        values: Vec<Number>,
    },
    /// Computed from the names before it: an expression.
    Value {
        /// The expression (`c/(2*m)`).
        expression: String,
    },
}

impl DrawSource {
    /// How many values a drawn (not computed) name can take.
    pub fn count(&self) -> Option<u64> {
        match self {
            DrawSource::Range { count, .. } => Some(*count),
            DrawSource::Choose { values } => Some(values.len() as u64),
            DrawSource::Value { .. } => None,
        }
    }

    /// The `index`-th value of a drawn name (`None` for a computed one).
    pub fn value(&self, index: u64) -> Option<Number> {
        match self {
            DrawSource::Range { lo, step, .. } => {
                let i = Number::integer(i64::try_from(index).ok()?);
                Some(lo.add(&step.mul(&i)))
            }
            DrawSource::Choose { values } => values.get(usize::try_from(index).ok()?).cloned(),
            DrawSource::Value { .. } => None,
        }
    }
}

fn exact<S: serde::Serializer>(n: &Number, s: S) -> Result<S::Ok, S::Error> {
    s.serialize_str(&crate::symbolic::print::ascii(&crate::symbolic::Expr::Num(
        n.clone(),
    )))
}

fn exact_list<S: serde::Serializer>(ns: &[Number], s: S) -> Result<S::Ok, S::Error> {
    use serde::ser::SerializeSeq;
    let mut seq = s.serialize_seq(Some(ns.len()))?;
    for n in ns {
        seq.serialize_element(&crate::symbolic::print::ascii(&crate::symbolic::Expr::Num(
            n.clone(),
        )))?;
    }
    seq.end()
}

/// A number written in the file, exactly: an integer, a float read as the decimal it is
/// written as (the shortest text that reads back to the same double), or a string
/// holding an integer, a decimal or a fraction (`"1/3"`, `"-2.5"`).
pub(super) fn exact_number(raw: &Raw) -> Option<Number> {
    match raw {
        Raw::Int(i) => Some(Number::integer(*i)),
        Raw::Float(x) if x.is_finite() => literal(&format!("{x}")),
        Raw::Str(s) => {
            let s = s.trim();
            match s.split_once('/') {
                Some((p, q)) => literal(p.trim())?.div(&literal(q.trim())?),
                None => literal(s),
            }
        }
        _ => None,
    }
}

/// A signed decimal literal (`-2.5`, `3`, `1e-3`).
fn literal(text: &str) -> Option<Number> {
    let (negative, body) = match text.strip_prefix('-') {
        Some(rest) => (true, rest),
        None => (false, text.strip_prefix('+').unwrap_or(text)),
    };
    let n = Number::parse_literal(body)?;
    Some(if negative { n.neg() } else { n })
}

const NUMBER: &str = "a number (or a string holding a fraction, e.g. \"1/3\")";

/// Parses the `[draw]` table. `reserved` names cannot be drawn (`t`, `x`).
pub(super) fn parse_draw(
    ctx: &Ctx<'_>,
    node: Spanned<Raw>,
    reserved: &[&str],
) -> Result<DrawSpec, ExerciseError> {
    let line = ctx.line(node.span());
    let entries = ctx.table_entries(
        node,
        line,
        "draw",
        "a table ([draw]) of names, e.g. m = { range = [1, 10], step = 0.5 }",
    )?;
    let mut spec = DrawSpec {
        entries: Vec::new(),
        require: Vec::new(),
        line,
    };
    for (key, value) in entries {
        let name = key.get_ref().clone();
        let key_line = ctx.line(key.span());
        if name == "require" {
            spec.require = conditions(ctx, value)?;
            continue;
        }
        if let Some(why) = symbol_problem(&name, reserved) {
            return Err(ExerciseError::BadName {
                file: ctx.file.to_string(),
                line: key_line,
                scope: Scope::Draw,
                key: format!("draw.{name}"),
                name,
                why,
            });
        }
        let source = entry(ctx, &name, key_line, value)?;
        spec.entries.push(DrawEntry {
            name,
            source,
            line: key_line,
        });
    }
    if spec.entries.is_empty() {
        return Err(ctx.empty(
            Scope::Draw,
            line,
            "draw",
            "a [draw] table needs at least one drawn name, e.g. m = { range = [1, 10], step = 0.5 }",
        ));
    }
    if spec.entries.iter().all(|e| e.source.count().is_none()) {
        return Err(ExerciseError::InfeasibleDraw {
            file: ctx.file.to_string(),
            line,
            scope: Scope::Draw,
            key: "value".to_string(),
            why: "every name of the table is computed (`value = …`), so nothing is drawn; give at least one a range or a choice, e.g. m = { range = [1, 10], step = 0.5 }".to_string(),
        });
    }
    Ok(spec)
}

/// `require = "…"` or `require = ["…", "…"]`.
fn conditions(ctx: &Ctx<'_>, node: Spanned<Raw>) -> Result<Vec<(String, usize)>, ExerciseError> {
    let line = ctx.line(node.span());
    let wrong = |found: &Raw, line: usize| {
        ctx.wrong_type(
            Scope::Draw,
            line,
            "require",
            "a string holding a condition (\"c^2 < 4*m*k\") or an array of them",
            found,
        )
    };
    let items = match node.into_inner() {
        Raw::Str(s) => vec![(s, line)],
        Raw::Array(items) => {
            let mut out = Vec::new();
            for item in items {
                let item_line = ctx.line(item.span());
                match item.into_inner() {
                    Raw::Str(s) => out.push((s, item_line)),
                    other => return Err(wrong(&other, item_line)),
                }
            }
            out
        }
        other => return Err(wrong(&other, line)),
    };
    for (text, line) in &items {
        if text.trim().is_empty() {
            return Err(ctx.empty(
                Scope::Draw,
                *line,
                "require",
                "write a condition on the drawn names, e.g. \"c^2 < 4*m*k\"",
            ));
        }
    }
    Ok(items)
}

fn entry(
    ctx: &Ctx<'_>,
    name: &str,
    line: usize,
    node: Spanned<Raw>,
) -> Result<DrawSource, ExerciseError> {
    let dotted = format!("draw.{name}");
    let node_line = ctx.line(node.span());
    let entries = match node.into_inner() {
        Raw::Table(entries) => entries,
        other => {
            return Err(ctx.wrong_type(
                Scope::Draw,
                node_line,
                &dotted,
                "a table: { range = [lo, hi], step = s }, { choose = [...] } or { value = \"expression\" }",
                &other,
            ))
        }
    };
    let mut table = Table::new(ctx, Scope::Draw, line, entries);
    // Typos in the entry's keys are reported with the dotted key, like every other key.
    for (key, _) in &table.entries {
        let k = key.get_ref().as_str();
        if !ENTRY_KEYS.contains(&k) {
            return Err(ExerciseError::UnknownKey {
                file: ctx.file.to_string(),
                line: ctx.line(key.span()),
                scope: Scope::Draw,
                key: format!("{dotted}.{k}"),
                suggestion: super::table::suggest(k, ENTRY_KEYS).map(str::to_string),
                known: ENTRY_KEYS.iter().map(|s| s.to_string()).collect(),
            });
        }
    }
    let given: Vec<&str> = ["range", "choose", "value"]
        .into_iter()
        .filter(|k| table.entries.iter().any(|(key, _)| key.get_ref() == k))
        .collect();
    match given.as_slice() {
        [] => {
            return Err(ctx.missing(
                Scope::Draw,
                line,
                &dotted,
                "give `range` (with `step`), `choose` or `value`",
            ))
        }
        [_] => {}
        [first, second, ..] => {
            return Err(ExerciseError::ConflictingKeys {
                file: ctx.file.to_string(),
                line,
                scope: Scope::Draw,
                key: format!("{dotted}.{second}"),
                other: format!("{dotted}.{first}"),
                why: "a name is drawn from a `range`, chosen from a list (`choose`) or computed (`value`): one of them",
            })
        }
    }
    let number_at = |raw: &Raw, line: usize, key: &str| -> Result<Number, ExerciseError> {
        exact_number(raw).ok_or_else(|| ExerciseError::WrongType {
            file: ctx.file.to_string(),
            line,
            scope: Scope::Draw,
            key: key.to_string(),
            expected: NUMBER,
            found: match raw {
                Raw::Str(_) => "a string that is not a number",
                Raw::Float(_) => "a float that is not finite",
                other => other.type_name(),
            },
        })
    };
    // `step` belongs to `range`: given with `value` or `choose`, it is an
    // error at the line of the `step`.
    let step = table.take("step");
    let step_only_with_range = |with: &str| match &step {
        Some((line, _)) => Err(ExerciseError::ConflictingKeys {
            file: ctx.file.to_string(),
            line: *line,
            scope: Scope::Draw,
            key: format!("{dotted}.step"),
            other: format!("{dotted}.{with}"),
            why: "`step` belongs to `range`",
        }),
        None => Ok(()),
    };
    if let Some((_, node)) = table.take("value") {
        step_only_with_range("value")?;
        let value_line = ctx.line(node.span());
        return match node.into_inner() {
            Raw::Str(s) if s.trim().is_empty() => Err(ctx.empty(
                Scope::Draw,
                value_line,
                &format!("{dotted}.value"),
                "write an expression in the names above, e.g. \"c/(2*m)\"",
            )),
            Raw::Str(expression) => Ok(DrawSource::Value { expression }),
            other => Err(ctx.wrong_type(
                Scope::Draw,
                value_line,
                &format!("{dotted}.value"),
                "a string holding an expression in the names above (\"c/(2*m)\")",
                &other,
            )),
        };
    }
    if let Some((_, node)) = table.take("choose") {
        step_only_with_range("choose")?;
        let choose_line = ctx.line(node.span());
        let key = format!("{dotted}.choose");
        let Raw::Array(items) = node.into_inner() else {
            return Err(ExerciseError::WrongType {
                file: ctx.file.to_string(),
                line: choose_line,
                scope: Scope::Draw,
                key,
                expected: "an array of numbers, e.g. [2, 4, 6, 8]",
                found: "something else",
            });
        };
        if items.is_empty() {
            return Err(ctx.empty(
                Scope::Draw,
                choose_line,
                &key,
                "list at least one value to choose from",
            ));
        }
        let mut values = Vec::with_capacity(items.len());
        for item in &items {
            values.push(number_at(item.get_ref(), ctx.line(item.span()), &key)?);
        }
        return Ok(DrawSource::Choose { values });
    }
    // A range.
    let Some((_, node)) = table.take("range") else {
        return Err(ctx.missing(Scope::Draw, line, &dotted, "give `range`"));
    };
    let range_line = ctx.line(node.span());
    let key = format!("{dotted}.range");
    let (lo, hi) = match node.get_ref() {
        Raw::Array(items) if items.len() == 2 => (
            number_at(items[0].get_ref(), range_line, &key)?,
            number_at(items[1].get_ref(), range_line, &key)?,
        ),
        other => {
            return Err(ExerciseError::WrongType {
                file: ctx.file.to_string(),
                line: range_line,
                scope: Scope::Draw,
                key,
                expected: "a range [lo, hi] of two numbers",
                found: match other {
                    Raw::Array(_) => "an array that is not two numbers",
                    other => other.type_name(),
                },
            })
        }
    };
    if lo > hi {
        return Err(ExerciseError::BadRange {
            file: ctx.file.to_string(),
            line: range_line,
            scope: Scope::Draw,
            key,
            lo: lo.to_f64(),
            hi: hi.to_f64(),
        });
    }
    let step = match step {
        Some((step_line, node)) => {
            let step = number_at(node.get_ref(), step_line, &format!("{dotted}.step"))?;
            if !step.is_positive() {
                return Err(ExerciseError::BadStep {
                    file: ctx.file.to_string(),
                    line: step_line,
                    scope: Scope::Draw,
                    key: format!("{dotted}.step"),
                    why: format!(
                        "is {}; a step must be greater than 0",
                        crate::symbolic::print::ascii(&crate::symbolic::Expr::Num(step))
                    ),
                });
            }
            step
        }
        None if lo.is_integer() && hi.is_integer() => Number::integer(1),
        None => return Err(ctx.missing(
            Scope::Draw,
            line,
            &format!("{dotted}.step"),
            "a range whose ends are not integers needs a `step` (the spacing of the values drawn)",
        )),
    };
    // The number of grid values: floor((hi − lo)/step) + 1, exactly.
    let span = hi.sub(&lo).div(&step).unwrap_or_else(Number::zero).value();
    let steps = span.floor().to_integer();
    let count = u64::try_from(steps)
        .ok()
        .and_then(|n| n.checked_add(1))
        .filter(|&n| n <= MAX_GRID);
    let Some(count) = count else {
        return Err(ExerciseError::BadStep {
            file: ctx.file.to_string(),
            line: table.line_of("step"),
            scope: Scope::Draw,
            key: format!("{dotted}.step"),
            why: format!("gives more than {MAX_GRID} values; use a larger step"),
        });
    };
    Ok(DrawSource::Range {
        lo,
        hi,
        step,
        count,
    })
}
