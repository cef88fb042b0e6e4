//! Plain Unicode text: markup for a terminal, and the text form of a
//! solution (`oscillate solve`).

use super::formula::{complex, formula};
use super::markup::{citation_text, Fragment, Markup};
use super::prose::notes::note_in;
use super::prose::steps::paragraph;
use crate::ode::Solution;
use crate::symbolic::print::{unicode, Style};

/// Markup as Unicode text.
pub fn markup(m: &Markup) -> String {
    render(m, Style::Unicode)
}

/// Markup as ASCII-only text where the mathematics allows (for CSV cells
/// and other places that want plain characters in formulas).
pub fn markup_ascii(m: &Markup) -> String {
    render(m, Style::Ascii)
}

fn render(m: &Markup, style: Style) -> String {
    let mut out = String::new();
    for f in &m.0 {
        match f {
            Fragment::Text(t) => out.push_str(t),
            Fragment::Math(math) => out.push_str(&formula(math, style)),
            Fragment::Cite(c) => out.push_str(&citation_text(c)),
        }
    }
    out
}

/// The text form of a solution, for a person in a terminal.
pub fn solution(s: &Solution) -> String {
    let x = &s.form.dependent;
    let shown = s.display();
    let unicode = |e: &crate::symbolic::Expr| unicode(&shown(e));
    let mut out = String::new();
    out.push_str(&format!(
        "Equation:  {} = {}\n",
        unicode(&s.equation.lhs),
        unicode(&s.equation.rhs)
    ));
    out.push_str(&format!(
        "Regime:    {}\n",
        s.motion
            .map(|m| m.words())
            .unwrap_or("depends on the coefficients")
    ));
    if let Some(roots) = &s.roots {
        for (i, r) in roots.iter().enumerate() {
            // The exact root, then its value when that says more.
            let plain = r.im.is_zero() && matches!(r.re, crate::symbolic::Expr::Num(_));
            let approx = r.value.filter(|_| !plain).map(|z| {
                let re = crate::ode::model::rounded(z.re).unwrap_or_else(|| r.re.clone());
                let im = crate::ode::model::rounded(z.im).unwrap_or_else(|| r.im.clone());
                complex(&re, &im, false, Style::Unicode)
            });
            let exact = complex(&shown(&r.re), &shown(&r.im), false, Style::Unicode);
            // A value that prints as the exact root (`i`, `−3i`) says nothing more.
            let approx = approx
                .filter(|a| *a != exact)
                .map(|a| format!(" ≈ {a}"))
                .unwrap_or_default();
            out.push_str(&format!("Root s{}:   {exact}{approx}\n", i + 1));
        }
    }
    match &s.particular {
        Some(p) => out.push_str(&format!("Solution:  {x}(t) = {}\n", unicode(p))),
        None => out.push_str(&format!("General:   {x}(t) = {}\n", unicode(&s.general))),
    }
    if let Some(ap) = &s.amplitude_phase {
        out.push_str(&format!("           {x}(t) = {}\n", unicode(&ap.form)));
    }
    for case in &s.cases {
        let shown = case.particular.as_ref().unwrap_or(&case.general);
        out.push_str(&format!(
            "  if {}: {}, {x}(t) = {}\n",
            formula(&case.condition, Style::Unicode),
            case.motion.words(),
            unicode(shown)
        ));
    }
    let notation = crate::ode::steps::notation(s);
    for n in &s.notes {
        out.push_str(&format!("Note:      {}\n", markup(&note_in(n, &notation))));
    }
    out.push_str("\nSteps:\n");
    for (i, st) in s.steps().iter().enumerate() {
        let p = paragraph(st);
        out.push_str(&format!(
            "{:>2}. {}\n    {}\n",
            i + 1,
            markup(&p.title),
            markup(&p.body)
        ));
    }
    out
}

/// A double rounded to 12 significant digits, without trailing zeros
/// (`0.585786437627`).
pub fn significant(v: f64) -> String {
    match crate::ode::model::rounded(v) {
        Some(e) => crate::symbolic::print::ascii(&e),
        None => crate::symbolic::print::float(v),
    }
}

/// A checked answer for a terminal, under `policy`.
pub fn outcome(o: &crate::check::Outcome, policy: crate::check::FeedbackPolicy) -> String {
    use super::prose::feedback::{checks, finding, lines};
    let mut out = String::new();
    if let Some(i) = &o.interpreted {
        out.push_str(&format!("read as:  {i}\n"));
    }
    out.push_str(&format!(
        "verdict:  {} (score {})\n",
        if o.correct { "correct" } else { "wrong" },
        o.score
    ));
    let shown = checks(&o.checks, policy);
    if !shown.is_empty() {
        out.push_str("checks:\n");
        for c in shown {
            out.push_str(&format!(
                "  [{}] {}: {}\n",
                if c.passed { "ok" } else { "no" },
                c.kind.name(),
                finding(c, policy)
            ));
        }
    }
    let feedback = lines(&o.feedback, o.correct, policy);
    if !feedback.is_empty() {
        out.push_str("feedback:\n");
        for f in feedback {
            out.push_str(&format!("  - {}\n", markup(&f).replace('\n', "\n    ")));
        }
    }
    out
}
