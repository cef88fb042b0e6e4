//! Checking an exercise file: the top level, each `[[part]]` and the `figure` table.

use std::collections::BTreeMap;

use crate::check::FeedbackPolicy;
use toml::Spanned;

use super::raw::{Ctx, Raw};
use super::table::{is_id, suggest, symbol_problem, Table};
use super::{
    parse_regime, Exercise, ExerciseError, FigureSpec, Kind, Part, PartSpec, Scope, DEFAULT_POINTS,
    MAX_POINTS, REGIMES,
};

/// Parses the text of one exercise file. `source_name` (usually the file name) is used
/// only in error messages and stored in [`Exercise::file`]. Pure: no IO, no panics.
///
/// Errors come in document order where that is possible: unknown keys of a table first
/// (so a misspelt key is reported as a typo, not as a missing key), then the values, then
/// what is missing.
pub fn parse_exercise(source_name: &str, text: &str) -> Result<Exercise, ExerciseError> {
    let ctx = Ctx::new(source_name, text);
    let root: Spanned<Raw> = toml::from_str(text).map_err(|e| ctx.toml_error(&e))?;
    let line = ctx.line(root.span());
    let entries = match root.into_inner() {
        Raw::Table(entries) => entries,
        // A TOML document is always a table; this arm only keeps the match total.
        _ => Vec::new(),
    };
    let mut top = Table::new(&ctx, Scope::Exercise, line, entries);
    top.check_keys(TOP_KEYS, &[], None)?;

    let (id, id_line) = top.id(top.line)?;
    let title = top.required_string("title", "every exercise needs a `title`")?;
    let source = top.string("source")?.map(|(s, _)| s);
    let statement = top.string("statement")?.map(|(s, _)| s);
    let feedback = policy(&mut top)?;
    let seed = top.string("seed")?.map(|(s, _)| s);
    let draw = match top.take("draw") {
        None => None,
        Some((_, node)) => Some(super::draw::parse_draw(&ctx, node, RESERVED_IN_EQUATIONS)?),
    };

    let (part_nodes, part_line) = match top.take("part") {
        None => {
            return Err(ctx.missing(
                Scope::Exercise,
                top.line,
                "part",
                "an exercise needs at least one [[part]] table",
            ))
        }
        Some((key_line, node)) => match node.get_ref() {
            Raw::Array(_) => match node.into_inner() {
                Raw::Array(items) => (items, key_line),
                _ => (Vec::new(), key_line),
            },
            other => {
                return Err(ctx.wrong_type(
                    Scope::Exercise,
                    ctx.line(node.span()),
                    "part",
                    "an array of tables ([[part]])",
                    other,
                ))
            }
        },
    };
    if part_nodes.is_empty() {
        return Err(ctx.empty(
            Scope::Exercise,
            part_line,
            "part",
            "an exercise needs at least one [[part]] table",
        ));
    }

    let mut parts: Vec<Part> = Vec::with_capacity(part_nodes.len());
    let mut first_lines: BTreeMap<String, usize> = BTreeMap::new();
    for (position, node) in part_nodes.into_iter().enumerate() {
        let part = parse_part(&ctx, position + 1, node)?;
        if let Some(&first_line) = first_lines.get(&part.id) {
            return Err(ExerciseError::DuplicatePartId {
                file: ctx.file.to_string(),
                line: part.line_of("id"),
                key: "id".to_string(),
                id: part.id,
                first_line,
            });
        }
        first_lines.insert(part.id.clone(), part.line_of("id"));
        parts.push(part);
    }

    let figure = match top.take("figure") {
        None => None,
        Some((_, node)) => Some(parse_figure(&ctx, node, &parts)?),
    };

    if let Some(draw) = &draw {
        drawn_names_are_free(&ctx, draw, &parts)?;
    }
    params_are_used(&ctx, &parts)?;
    let exercise = Exercise {
        id,
        title: title.0,
        source,
        statement,
        feedback,
        parts,
        figure,
        seed,
        draw,
        lines: top.lines,
        file: source_name.to_string(),
        line: id_line,
    };
    // Templates, computed values and conditions are read now, and an infeasible
    // `require` is found now, so that a bad draw is an error when the file loads.
    if exercise.draw.is_some() {
        crate::grade::variant::Drawer::new(&exercise)?;
    }
    Ok(exercise)
}

/// Every name a part fixes in `params` is a symbol of what the part reads
/// (its equation, x0, v0, answer, or another param's value): `params = { K =
/// "3" }` for an equation in `k` would be silently unused, and `k` left a
/// letter. Texts that do not read are left to the errors that name them.
fn params_are_used(ctx: &Ctx<'_>, parts: &[Part]) -> Result<(), ExerciseError> {
    for (index, part) in parts.iter().enumerate() {
        let (params, equation, others): (_, Option<&String>, Vec<&String>) = match &part.spec {
            PartSpec::Function {
                params,
                equation,
                x0,
                v0,
                answer,
                ..
            } => (
                params,
                equation.as_ref(),
                [x0, v0, answer].into_iter().flatten().collect(),
            ),
            PartSpec::Regime {
                params, equation, ..
            } => (params, equation.as_ref(), Vec::new()),
            PartSpec::Roots {
                params, equation, ..
            } => (params, equation.as_ref(), Vec::new()),
            PartSpec::General { params, equation } => (params, Some(equation), Vec::new()),
            _ => continue,
        };
        if params.is_empty() {
            continue;
        }
        let texts = others
            .into_iter()
            .chain(params.values())
            .map(String::as_str);
        let Some(symbols) = crate::syntax::symbols_read(equation.map(String::as_str), texts) else {
            continue;
        };
        if let Some(name) = params.keys().find(|name| !symbols.contains(*name)) {
            return Err(ExerciseError::BadName {
                file: ctx.file.to_string(),
                line: part.line_of("params"),
                scope: Scope::Part {
                    index: index + 1,
                    id: Some(part.id.clone()),
                },
                key: format!("params.{name}"),
                name: name.clone(),
                why: "the part never reads: it is in none of its equation, x0, v0, answer or other params (names are case-sensitive); fix the name or drop it",
            });
        }
    }
    Ok(())
}

/// A drawn name is the part's value of that symbol: a part cannot fix it again
/// (`params`) or sample it (`variables`).
fn drawn_names_are_free(
    ctx: &Ctx<'_>,
    draw: &super::DrawSpec,
    parts: &[Part],
) -> Result<(), ExerciseError> {
    for (index, part) in parts.iter().enumerate() {
        let (params, variables) = match &part.spec {
            PartSpec::Function {
                params, variables, ..
            } => (Some(params), Some(variables)),
            PartSpec::Formula { variables, .. } => (None, Some(variables)),
            PartSpec::Regime { params, .. }
            | PartSpec::General { params, .. }
            | PartSpec::Roots { params, .. } => (Some(params), None),
            _ => (None, None),
        };
        for entry in &draw.entries {
            let (key, clash) = if params.is_some_and(|p| p.contains_key(&entry.name)) {
                ("params", true)
            } else if variables.is_some_and(|v| v.contains_key(&entry.name)) {
                ("variables", true)
            } else {
                ("", false)
            };
            if clash {
                return Err(ExerciseError::ConflictingKeys {
                    file: ctx.file.to_string(),
                    line: part.line_of(key),
                    scope: Scope::Part {
                        index: index + 1,
                        id: Some(part.id.clone()),
                    },
                    key: format!("{key}.{}", entry.name),
                    other: format!("draw.{}", entry.name),
                    why: "a drawn name already has each student's value; drop it from the part",
                });
            }
        }
    }
    Ok(())
}

const TOP_KEYS: &[&str] = &[
    "id",
    "title",
    "source",
    "statement",
    "feedback",
    "part",
    "figure",
    "seed",
    "draw",
];
pub(super) const PART_COMMON_KEYS: &[&str] =
    &["id", "prompt", "kind", "points", "tolerance", "feedback"];
const FIGURE_KEYS: &[&str] = &[
    "title", "vary", "values", "until", "equation", "x0", "v0", "params",
];
/// Symbols a function or regime part may not bind: `t` is time and `x` the unknown.
const RESERVED_IN_EQUATIONS: &[&str] = &["t", "x"];

const FUNCTION_NEEDS: &str =
    "a function part needs either `answer` or all of `equation`, `x0` and `v0`";
const REFERENCE_CHOICE: &str =
    "`answer` gives the reference outright and replaces `equation`, `x0` and `v0`";
const REGIME_NEEDS: &str = "a regime part needs `equation` (the regime is computed from it) or `answer` (the regime named outright)";

fn parse_part(ctx: &Ctx<'_>, index: usize, node: Spanned<Raw>) -> Result<Part, ExerciseError> {
    let header_line = ctx.line(node.span());
    let entries = ctx.table_entries(node, header_line, "part", "an array of tables ([[part]])")?;
    // Peek at the id first so that every later message can name the part.
    let id_peek = entries.iter().find_map(|(k, v)| match v.get_ref() {
        Raw::Str(s) if k.get_ref() == "id" && is_id(s) => Some(s.clone()),
        _ => None,
    });
    let scope = Scope::Part { index, id: id_peek };
    let mut table = Table::new(ctx, scope, header_line, entries);

    // Peek at the kind so that suggestions for typos come from the keys of this kind.
    let kind_peek = table.entries.iter().find_map(|(k, v)| match v.get_ref() {
        Raw::Str(s) if k.get_ref() == "kind" => Kind::from_name(s),
        _ => None,
    });
    let mut all_part_keys: Vec<&'static str> = PART_COMMON_KEYS.to_vec();
    for key in Kind::ALL.into_iter().flat_map(|kind| kind.keys().iter()) {
        if !all_part_keys.contains(key) {
            all_part_keys.push(key);
        }
    }
    table.check_keys(&all_part_keys, &[], kind_peek)?;

    let (id, _) = table.id(header_line)?;
    let kind = table.kind()?;
    let kind_keys: Vec<&'static str> = PART_COMMON_KEYS
        .iter()
        .chain(kind.keys())
        .copied()
        .collect();
    table.check_keys(&kind_keys, &all_part_keys, Some(kind))?;

    let prompt = table.string("prompt")?.map(|(s, _)| s);
    let feedback = policy(&mut table)?;
    let points = match table.number("points")? {
        None => DEFAULT_POINTS,
        Some((value, line)) if !(0.0..=MAX_POINTS).contains(&value) => {
            return Err(ExerciseError::BadPoints {
                file: ctx.file.to_string(),
                line,
                scope: table.scope.clone(),
                key: "points".to_string(),
                value,
            })
        }
        Some((value, _)) => value,
    };
    let tolerance = match table.number("tolerance")? {
        None => None,
        Some((value, line)) if !value.is_finite() || value <= 0.0 => {
            return Err(ExerciseError::BadTolerance {
                file: ctx.file.to_string(),
                line,
                scope: table.scope.clone(),
                key: "tolerance".to_string(),
                value,
            })
        }
        Some((value, _)) => Some(value),
    };

    let spec = match kind {
        Kind::Function => parse_function(&mut table)?,
        Kind::Formula => {
            let answer = table.required_expression("answer", "a formula part needs `answer`")?;
            let variables = table.ranges("variables", &[])?.ok_or_else(|| {
                ctx.missing(
                    table.scope.clone(),
                    header_line,
                    "variables",
                    "a formula part needs `variables`, each with a range [lo, hi] to sample",
                )
            })?;
            if variables.is_empty() {
                return Err(ctx.empty(
                    table.scope.clone(),
                    table.line_of("variables"),
                    "variables",
                    "a formula part needs at least one variable; an answer without variables is a number part",
                ));
            }
            let require = table.expression("require")?;
            PartSpec::Formula {
                answer,
                variables,
                require,
            }
        }
        Kind::Number => super::kinds::parse_number(&mut table)?,
        Kind::Regime => parse_regime_part(&mut table)?,
        Kind::General => super::kinds::parse_general(&mut table)?,
        Kind::Roots => super::kinds::parse_roots(&mut table)?,
        Kind::Equation => super::kinds::parse_equation(&mut table)?,
    };

    Ok(Part {
        id,
        prompt,
        feedback,
        points,
        tolerance,
        spec,
        line: header_line,
        lines: table.lines,
    })
}

/// The `feedback` key of an exercise or a part: `verdict`, `hint` or `full`.
fn policy(table: &mut Table<'_>) -> Result<Option<FeedbackPolicy>, ExerciseError> {
    let Some((value, line)) = table.string("feedback")? else {
        return Ok(None);
    };
    match FeedbackPolicy::parse(&value) {
        Some(p) => Ok(Some(p)),
        None => Err(ExerciseError::UnknownPolicy {
            file: table.ctx.file.to_string(),
            line,
            scope: table.scope.clone(),
            key: "feedback".to_string(),
            value,
        }),
    }
}

fn parse_function(table: &mut Table<'_>) -> Result<PartSpec, ExerciseError> {
    let answer = table.expression("answer")?;
    let equation = table.expression("equation")?;
    let x0 = table.expression("x0")?;
    let v0 = table.expression("v0")?;
    if answer.is_some() {
        for (key, value) in [("equation", &equation), ("x0", &x0), ("v0", &v0)] {
            if value.is_some() {
                return Err(table.conflict(key, "answer", REFERENCE_CHOICE));
            }
        }
    } else {
        for (key, value) in [("equation", &equation), ("x0", &x0), ("v0", &v0)] {
            if value.is_none() {
                return Err(table.ctx.missing(
                    table.scope.clone(),
                    table.line,
                    key,
                    FUNCTION_NEEDS,
                ));
            }
        }
    }
    let params = table
        .expression_map("params", RESERVED_IN_EQUATIONS)?
        .unwrap_or_default();
    let variables = table
        .ranges("variables", RESERVED_IN_EQUATIONS)?
        .unwrap_or_default();
    if let Some(name) = params.keys().find(|name| variables.contains_key(*name)) {
        let key = format!("variables.{name}");
        let other = format!("params.{name}");
        return Err(ExerciseError::ConflictingKeys {
            file: table.ctx.file.to_string(),
            line: table.line_of("variables"),
            scope: table.scope.clone(),
            key,
            other,
            why: "a symbol is either fixed (`params`) or sampled (`variables`), not both",
        });
    }
    let until = table.until()?;
    let partial_credit = table.boolean("partial_credit")?.unwrap_or(false);
    let model = match table.string("model")? {
        None => crate::ode::Model::FromEquation,
        Some(_) if answer.is_some() => {
            return Err(table.conflict(
                "model",
                "answer",
                "`model` says what `equation` models, and `answer` replaces the equation",
            ))
        }
        Some((value, line)) => match crate::ode::Model::parse(&value) {
            Some(model) => model,
            None => {
                return Err(ExerciseError::BadChoice {
                    file: table.ctx.file.to_string(),
                    line,
                    scope: table.scope.clone(),
                    key: "model".to_string(),
                    suggestion: suggest(&value, crate::ode::Model::NAMES).map(str::to_string),
                    value,
                    choices: crate::ode::Model::NAMES.join(", "),
                })
            }
        },
    };
    Ok(PartSpec::Function {
        equation,
        x0,
        v0,
        answer,
        params,
        variables,
        until,
        partial_credit,
        model,
    })
}

fn parse_regime_part(table: &mut Table<'_>) -> Result<PartSpec, ExerciseError> {
    let equation = table.expression("equation")?;
    let answer = match table.string("answer")? {
        None => None,
        Some((value, line)) => match parse_regime(&value) {
            Some(canonical) => Some(canonical.to_string()),
            None => {
                let suggestion = suggest(&value, &REGIMES).map(str::to_string);
                return Err(ExerciseError::UnknownRegime {
                    file: table.ctx.file.to_string(),
                    line,
                    scope: table.scope.clone(),
                    key: "answer".to_string(),
                    value,
                    suggestion,
                });
            }
        },
    };
    match (&equation, &answer) {
        (Some(_), Some(_)) => {
            return Err(table.conflict(
                "answer",
                "equation",
                "`answer` names the regime outright and replaces `equation`",
            ))
        }
        (None, None) => {
            return Err(table.ctx.missing(
                table.scope.clone(),
                table.line,
                "equation",
                REGIME_NEEDS,
            ))
        }
        _ => {}
    }
    let params = table
        .expression_map("params", RESERVED_IN_EQUATIONS)?
        .unwrap_or_default();
    Ok(PartSpec::Regime {
        equation,
        params,
        answer,
    })
}

fn parse_figure(
    ctx: &Ctx<'_>,
    node: Spanned<Raw>,
    parts: &[Part],
) -> Result<FigureSpec, ExerciseError> {
    let line = ctx.line(node.span());
    let entries = ctx.table_entries(
        node,
        line,
        "figure",
        "a table, e.g. figure = { vary = \"c\", values = [0, 5] }",
    )?;
    let mut table = Table::new(ctx, Scope::Figure, line, entries);
    table.check_keys(FIGURE_KEYS, &[], None)?;

    let title = table.string("title")?.map(|(s, _)| s);
    let vary = match table.string("vary")? {
        None => None,
        Some((name, line)) => {
            if let Some(why) = symbol_problem(&name, &[]) {
                return Err(ExerciseError::BadName {
                    file: ctx.file.to_string(),
                    line,
                    scope: Scope::Figure,
                    key: "vary".to_string(),
                    name,
                    why,
                });
            }
            Some(name)
        }
    };
    let values = table.number_list("values")?;
    let until = table.until()?;
    let equation = table.expression("equation")?;
    let x0 = table.expression("x0")?;
    let v0 = table.expression("v0")?;
    let params = table.expression_map("params", &[])?.unwrap_or_default();

    match (&vary, &values) {
        (Some(_), None) => {
            return Err(ctx.missing(
                Scope::Figure,
                line,
                "values",
                "`vary` needs the list of `values` it takes, one curve each",
            ))
        }
        (None, Some(_)) => {
            return Err(ctx.missing(
                Scope::Figure,
                line,
                "vary",
                "`values` needs `vary`, the symbol they are values of",
            ))
        }
        (Some(_), Some(v)) if v.is_empty() => {
            return Err(ctx.empty(
                Scope::Figure,
                table.line_of("values"),
                "values",
                "list at least one value for the symbol named by `vary`",
            ))
        }
        (_, Some(v)) if v.len() > crate::plot::MOST_CURVES => {
            return Err(ExerciseError::TooManyCurves {
                file: ctx.file.to_string(),
                line: table.line_of("values"),
                scope: Scope::Figure,
                key: "values".to_string(),
                values: v.len(),
                most: crate::plot::MOST_CURVES,
            })
        }
        _ => {}
    }
    let given = [
        ("equation", equation.is_some()),
        ("x0", x0.is_some()),
        ("v0", v0.is_some()),
    ];
    if given.iter().any(|(_, present)| *present) {
        if let Some((key, _)) = given.iter().find(|(_, present)| !*present) {
            return Err(ctx.missing(
                Scope::Figure,
                line,
                key,
                "a figure with its own initial-value problem needs all of `equation`, `x0` and `v0`",
            ));
        }
    } else if let Some(values) = &values {
        let function_parts = parts
            .iter()
            .filter(|part| part.kind() == Kind::Function)
            .count();
        if values.len() != function_parts {
            return Err(ExerciseError::FigureMismatch {
                file: ctx.file.to_string(),
                line: table.line_of("values"),
                scope: Scope::Figure,
                key: "values".to_string(),
                values: values.len(),
                function_parts,
            });
        }
    }

    Ok(FigureSpec {
        title,
        vary,
        values: values.unwrap_or_default(),
        until,
        equation,
        x0,
        v0,
        params,
        line,
    })
}
