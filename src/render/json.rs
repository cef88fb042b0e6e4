//! JSON for programs: a solution as the README documents it.

use super::formula::{complex, formula};
use super::markup::citation_text;
use super::prose::notes::note_in;
use super::prose::steps::paragraph;
use crate::ode::Solution;
use crate::symbolic::eval::eval_real;
use crate::symbolic::print::{ascii, Style};
use crate::symbolic::Expr;
use serde_json::{json, Value};

fn constant_value(e: &Expr) -> Value {
    if e.is_constant() {
        match eval_real(e, &Default::default()) {
            Ok(v) if v.is_finite() => json!(v),
            _ => Value::Null,
        }
    } else {
        Value::Null
    }
}

/// The JSON form of a solution, documented in the README.
pub fn solution(s: &Solution) -> Value {
    let roots: Value = match &s.roots {
        Some(roots) => roots
            .iter()
            .map(|r| {
                json!({
                    "re": r.value.map(|z| z.re),
                    "im": r.value.map(|z| z.im),
                    "exact": complex(&r.re, &r.im, false, Style::Ascii),
                })
            })
            .collect(),
        None => Value::Null,
    };
    let cases: Vec<Value> = s
        .cases
        .iter()
        .map(|c| {
            json!({
                "condition": formula(&c.condition, Style::Ascii),
                "regime": c.motion.code(),
                "solution": c.particular.as_ref().map(ascii),
                "general_solution": ascii(&c.general),
            })
        })
        .collect();
    let steps: Vec<Value> = s
        .steps()
        .iter()
        .map(|st| {
            let p = paragraph(st);
            json!({
                "title": super::text::markup(&p.title),
                "text": super::text::markup(&p.body),
                "latex": super::latex::display(&p.display),
                "cites": st.cites.iter().map(citation_text).collect::<Vec<_>>(),
            })
        })
        .collect();
    let notation = crate::ode::steps::notation(s);
    let notes: Vec<String> = s
        .notes
        .iter()
        .map(|n| super::text::markup(&note_in(n, &notation)))
        .collect();
    let mut out = json!({
        "equation": format!("{} = {}", ascii(&s.equation.lhs), ascii(&s.equation.rhs)),
        "dependent": s.form.dependent,
        "m": ascii(&s.form.m),
        "c": ascii(&s.form.c),
        "k": ascii(&s.form.k),
        "b": ascii(&s.q.b),
        "a2": ascii(&s.q.a2),
        "b_value": constant_value(&s.q.b),
        "a2_value": constant_value(&s.q.a2),
        "characteristic": format!("{} = 0", ascii(&s.characteristic())),
        "roots": roots,
        "regime": s.motion.map(|m| m.code()).unwrap_or("depends"),
        "oscillator": s.oscillator,
        "solution": s.particular.as_ref().map(ascii),
        "general_solution": ascii(&s.general),
        "amplitude_phase": s.amplitude_phase.as_ref().map(|a| ascii(&a.form)),
        "notes": notes,
        "steps": steps,
    });
    if !cases.is_empty() {
        out["cases"] = Value::Array(cases);
    }
    out
}

/// The JSON form of a checked answer under `policy` (`check --format json`):
/// `{"correct", "score", "interpreted", "feedback": [..], "mistakes": [..],
/// "checks": [{"name", "passed", "detail"}], "feedback_policy"}`.
pub fn outcome(o: &crate::check::Outcome, policy: crate::check::FeedbackPolicy) -> Value {
    use super::prose::feedback::{checks, finding, lines};
    let feedback: Vec<String> = lines(&o.feedback, o.correct, policy)
        .iter()
        .map(super::text::markup)
        .collect();
    let mistakes: Vec<&str> = if policy == crate::check::FeedbackPolicy::Verdict {
        Vec::new()
    } else {
        o.mistakes().map(|m| m.kind()).collect()
    };
    let checks: Vec<Value> = checks(&o.checks, policy)
        .into_iter()
        .map(|c| {
            json!({
                "name": c.kind.name(),
                "passed": c.passed,
                "detail": finding(c, policy),
            })
        })
        .collect();
    let mut out = json!({
        "correct": o.correct,
        "score": o.score,
        "interpreted": o.interpreted,
        "feedback": feedback,
        "mistakes": mistakes,
        "checks": checks,
        "feedback_policy": policy.name(),
    });
    // Why an answer was refused as too complex, as data, when it was.
    if let (Some(reason), Some(map)) = (&o.too_complex, out.as_object_mut()) {
        map.insert("too_complex".to_string(), json!(reason));
    }
    out
}
