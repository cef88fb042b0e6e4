//! An exercise's key: the worked solution of every part (solve's steps for an
//! x(t) part, the regime with c² and 4mk, the roots, the general solution, a
//! number's formula with the student's numbers written in), with a student's
//! own numbers when the exercise draws them. `oscillate exercises key` prints
//! it; the fuzz tests run it on hostile exercise files.

use crate::grade::exercise::{Exercise, PartSpec};
use crate::grade::prepare::{number_value_with, regime_of};
use crate::grade::variant::{params_with, Drawer};
use crate::ode::{solve_text_as, Model};
use crate::render;
use crate::symbolic::print::{unicode, Style};
use crate::symbolic::Expr;
use crate::syntax::{read_expression, Context, Mode};
use std::collections::BTreeMap;

/// The worked solution of every part, with `student`'s numbers when the
/// exercise draws them.
pub fn key(e: &Exercise, student: Option<&str>) -> Result<String, String> {
    let drawer = Drawer::new(e).map_err(|err| err.to_string())?;
    if e.draw.is_some() && student.is_none() {
        return Err(format!(
            "exercise `{}` gives each student their own numbers; name the student: `exercises key {} --student ID`",
            e.id, e.id
        ));
    }
    let variant = drawer.draw(student.unwrap_or(""));
    if let Some(problem) = drawer.template_problem(e, &variant, None) {
        return Err(format!(
            "student `{}`'s version of exercise `{}` cannot be filled in: {problem}",
            student.unwrap_or(""),
            e.id
        ));
    }
    let values: BTreeMap<String, Expr> = variant.map();
    let mut out = format!("Key to {} — {}\n", e.id, e.title);
    if let Some(s) = student.filter(|_| e.draw.is_some()) {
        let listed: Vec<String> = variant
            .texts()
            .iter()
            .map(|(n, v)| format!("{n} = {v}"))
            .collect();
        out.push_str(&format!("for {s}: {}\n", listed.join(", ")));
    }
    for (index, p) in e.parts.iter().enumerate() {
        let prompt = drawer.prompt(e, index, &variant);
        out.push_str(&format!(
            "\n== {}: {}\n",
            p.id,
            prompt.as_deref().unwrap_or("")
        ));
        out.push_str(&part_key(&p.spec, &values));
    }
    Ok(out)
}

fn solved(
    equation: &str,
    x0: Option<&str>,
    v0: Option<&str>,
    params: &BTreeMap<String, String>,
    values: &BTreeMap<String, Expr>,
    model: Model,
) -> Result<crate::ode::Solution, String> {
    solve_text_as(equation, x0, v0, &params_with(params, values), model).map_err(|e| e.to_string())
}

fn part_key(spec: &PartSpec, values: &BTreeMap<String, Expr>) -> String {
    match spec {
        PartSpec::Function {
            equation: Some(eq),
            x0,
            v0,
            params,
            model,
            ..
        } => match solved(eq, x0.as_deref(), v0.as_deref(), params, values, *model) {
            Ok(s) => render::text::solution(&s),
            Err(err) => format!("(the reference cannot be solved: {err})\n"),
        },
        PartSpec::Function {
            answer: Some(a), ..
        } => format!("x(t) = {a}\n"),
        PartSpec::Function { .. } => "(no reference)\n".to_string(),
        PartSpec::Formula {
            answer, require, ..
        } => {
            let condition = require
                .as_ref()
                .map(|r| format!(" (for {r})"))
                .unwrap_or_default();
            format!("{answer}{condition}\n")
        }
        PartSpec::Number { answer, unit, .. } => match number_value_with(answer, values) {
            Ok(v) => format!(
                "{answer}{} ≈ {}{}\n",
                with_numbers(answer, values)
                    .map(|w| format!(" = {w}"))
                    .unwrap_or_default(),
                render::text::significant(v),
                unit.as_ref().map(|u| format!(" {u}")).unwrap_or_default()
            ),
            Err(err) => format!("{answer} ({err})\n"),
        },
        PartSpec::Regime {
            answer: Some(a), ..
        } => format!("{a}\n"),
        PartSpec::Regime {
            equation: Some(eq),
            params,
            ..
        } => {
            let all: BTreeMap<String, String> = params_with(params, values).into_iter().collect();
            match regime_of(eq, &all) {
                Ok((accepted, (c2, mk))) => {
                    let names: Vec<&str> = accepted.iter().map(|r| r.words()).collect();
                    format!("{}: here c² = {c2} and 4mk = {mk}\n", names.join(" or "))
                }
                Err(err) => format!("({err})\n"),
            }
        }
        PartSpec::Regime { .. } => "(no reference)\n".to_string(),
        PartSpec::General { equation, params } => {
            match solved(equation, None, None, params, values, Model::FromEquation) {
                Ok(s) => format!(
                    "{}(t) = {}   (C1, C2 arbitrary)\n",
                    s.form.dependent,
                    unicode(&s.general)
                ),
                Err(err) => format!("(the reference cannot be solved: {err})\n"),
            }
        }
        PartSpec::Roots {
            equation: Some(eq),
            params,
            ..
        } => match solved(eq, None, None, params, values, Model::FromEquation) {
            Ok(s) => match &s.roots {
                Some([r1, r2]) => format!(
                    "s1 = {}, s2 = {}   (the roots of {} = 0)\n",
                    render::formula::complex(&r1.re, &r1.im, false, Style::Unicode),
                    render::formula::complex(&r2.re, &r2.im, false, Style::Unicode),
                    unicode(&s.characteristic())
                ),
                None => "(the roots depend on symbols)\n".to_string(),
            },
            Err(err) => format!("(the reference cannot be solved: {err})\n"),
        },
        PartSpec::Roots {
            answer: Some(a), ..
        } => format!("{a}\n"),
        PartSpec::Roots { .. } => "(no reference)\n".to_string(),
        PartSpec::Equation { answer } => {
            match crate::check::equation::PreparedEquation::prepare(answer, values, 1e-3, &[]) {
                Ok(p) => format!("{}   (or any nonzero multiple of it)\n", p.shown()),
                Err(err) => format!("{answer} ({err})\n"),
            }
        }
    }
}

/// A number part's formula with the student's numbers written in, exactly
/// (`2*pi*sqrt(m/k)` with m = 1, k = 4 is `π`), for the key; `None` when the
/// formula uses no drawn name, or the result is too long to help.
fn with_numbers(answer: &str, values: &BTreeMap<String, Expr>) -> Option<String> {
    let known: Vec<&str> = values.keys().map(String::as_str).collect();
    let formula = read_expression(answer, &Context::new(Mode::Expression, &known))
        .ok()?
        .value;
    if !formula
        .symbols()
        .iter()
        .any(|s| values.contains_key(s.as_str()))
    {
        return None;
    }
    let exact = crate::symbolic::simplify::simplify(&formula.substitute(values));
    let text = unicode(&exact);
    (text.chars().count() <= 80).then_some(text)
}
