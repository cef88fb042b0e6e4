//! The keys of the answer kinds beyond x(t), formulas and regimes: `general`, `roots`,
//! `equation`, and the unit options of `number` parts.

use std::collections::BTreeMap;

use super::table::{suggest, Table};
use super::{ExerciseError, PartSpec};

pub use crate::check::number::MissingUnit;

/// Symbols a part's equation may not bind: `t` is time and `x` the unknown.
const RESERVED: &[&str] = &["t", "x"];

/// A `number` part: `answer`, and the optional `unit`, `symbol` and `missing_unit`.
pub(super) fn parse_number(table: &mut Table<'_>) -> Result<PartSpec, ExerciseError> {
    let answer = table.required_expression("answer", "a number part needs `answer`")?;
    let unit = match table.string("unit")? {
        None => None,
        Some((unit, line)) => {
            if let Err(problem) = crate::check::units::Unit::parse(&unit) {
                return Err(ExerciseError::UnknownUnit {
                    file: table.ctx.file.to_string(),
                    line,
                    scope: table.scope.clone(),
                    key: "unit".to_string(),
                    unit,
                    problem: problem.to_string(),
                });
            }
            Some(unit)
        }
    };
    let symbol = match table.string("symbol")? {
        None => None,
        Some((name, line)) => {
            if name.trim().is_empty() || name.chars().any(|c| !(c.is_alphanumeric() || c == '_')) {
                return Err(ExerciseError::BadName {
                    file: table.ctx.file.to_string(),
                    line,
                    scope: table.scope.clone(),
                    key: "symbol".to_string(),
                    name,
                    why: "is not a name: use letters (Greek ones too, such as ω), digits or `_`",
                });
            }
            Some(name)
        }
    };
    let missing_unit = match table.string("missing_unit")? {
        None => MissingUnit::default(),
        Some((value, line)) => match MissingUnit::parse(&value) {
            Some(policy) => {
                if unit.is_none() {
                    return Err(table.ctx.missing(
                        table.scope.clone(),
                        table.line,
                        "unit",
                        "`missing_unit` says what a number without a unit means, so the part needs a `unit`",
                    ));
                }
                policy
            }
            None => {
                return Err(ExerciseError::BadChoice {
                    file: table.ctx.file.to_string(),
                    line,
                    scope: table.scope.clone(),
                    key: "missing_unit".to_string(),
                    suggestion: suggest(&value, &MissingUnit::NAMES).map(str::to_string),
                    value,
                    choices: MissingUnit::NAMES.join(", "),
                })
            }
        },
    };
    Ok(PartSpec::Number {
        answer,
        unit,
        symbol,
        missing_unit,
    })
}

fn params(table: &mut Table<'_>) -> Result<BTreeMap<String, String>, ExerciseError> {
    Ok(table
        .expression_map("params", RESERVED)?
        .unwrap_or_default())
}

/// A `general` part: `equation` (required) and `params`.
pub(super) fn parse_general(table: &mut Table<'_>) -> Result<PartSpec, ExerciseError> {
    let equation = table.required_expression(
        "equation",
        "a general part needs `equation`, the equation whose general solution is asked for",
    )?;
    Ok(PartSpec::General {
        equation,
        params: params(table)?,
    })
}

/// A `roots` part: `equation` (the roots are its characteristic roots) or `answer` (the
/// roots written out), and `params`.
pub(super) fn parse_roots(table: &mut Table<'_>) -> Result<PartSpec, ExerciseError> {
    let equation = table.expression("equation")?;
    let answer = table.expression("answer")?;
    match (&equation, &answer) {
        (Some(_), Some(_)) => {
            return Err(table.conflict(
                "answer",
                "equation",
                "`answer` writes the roots outright and replaces `equation`",
            ))
        }
        (None, None) => {
            return Err(table.ctx.missing(
                table.scope.clone(),
                table.line,
                "equation",
                "a roots part needs `equation` (its characteristic roots are the answer) or `answer` (the roots, e.g. \"-2 ± sqrt(2)\")",
            ))
        }
        _ => {}
    }
    Ok(PartSpec::Roots {
        equation,
        params: params(table)?,
        answer,
    })
}

/// An `equation` part: `answer`, the reference equation.
pub(super) fn parse_equation(table: &mut Table<'_>) -> Result<PartSpec, ExerciseError> {
    let answer = table.required_expression(
        "answer",
        "an equation part needs `answer`, the equation, e.g. \"s^2 + 4*s + 2 = 0\"",
    )?;
    if !answer.contains('=') {
        return Err(ExerciseError::BadChoice {
            file: table.ctx.file.to_string(),
            line: table.line_of("answer"),
            scope: table.scope.clone(),
            key: "answer".to_string(),
            value: answer,
            suggestion: None,
            choices: "an equation with `=`, e.g. \"s^2 + 4*s + 2 = 0\"".to_string(),
        });
    }
    Ok(PartSpec::Equation { answer })
}
