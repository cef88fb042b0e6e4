//! LaTeX: markup as LaTeX text (words in text mode, mathematics in `$…$`),
//! and a solution's derivation as an `align*` fragment or a whole document.

use super::formula::{escape_text, formula};
use super::markup::{citation_text, Fragment, Markup};
use super::prose::steps::paragraph;
use crate::ode::Solution;
use crate::symbolic::formula::Formula;
use crate::symbolic::print::{latex, Style};

/// Markup as LaTeX text: words escaped, mathematics in `$…$`.
pub fn markup(m: &Markup) -> String {
    let mut out = String::new();
    for f in &m.0 {
        match f {
            Fragment::Text(t) => out.push_str(&escape_text(t)),
            Fragment::Math(math) => {
                out.push('$');
                out.push_str(&formula(math, Style::Latex));
                out.push('$');
            }
            Fragment::Cite(c) => out.push_str(&escape_text(&citation_text(c))),
        }
    }
    out
}

/// Markup inside math mode: words as `\text{…}`, mathematics as is.
pub fn markup_in_math(m: &Markup) -> String {
    let mut out = String::new();
    for f in &m.0 {
        match f {
            Fragment::Text(t) => out.push_str(&formula(&Formula::Words(t.clone()), Style::Latex)),
            Fragment::Math(math) => out.push_str(&formula(math, Style::Latex)),
            Fragment::Cite(c) => {
                out.push_str(&formula(&Formula::Words(citation_text(c)), Style::Latex))
            }
        }
    }
    out
}

/// A display formula in LaTeX (math mode, without delimiters).
pub fn display(f: &Formula) -> String {
    formula(f, Style::Latex)
}

/// An `align*` fragment with one line per step (title, then the step's
/// mathematics); with `standalone`, a whole compilable document.
pub fn solution(s: &Solution, standalone: bool) -> String {
    let mut body = String::from("\\begin{align*}\n");
    let steps = s.steps();
    let n = steps.len();
    for (i, st) in steps.iter().enumerate() {
        let p = paragraph(st);
        let end = if i + 1 < n { " \\\\" } else { "" };
        let cites: String = st
            .cites
            .iter()
            .map(|c| format!("\\quad \\text{{{}}}", escape_text(&citation_text(c))))
            .collect();
        body.push_str(&format!(
            "&\\text{{{}:}} && {}{cites}{end}\n",
            markup_title(&p.title),
            display(&p.display)
        ));
    }
    body.push_str("\\end{align*}\n");
    if !standalone {
        return body;
    }
    format!(
        "\\documentclass{{article}}\n\\usepackage{{amsmath}}\n\\usepackage[margin=2cm]{{geometry}}\n\\begin{{document}}\n\\section*{{Solving ${} = {}$}}\n{body}\\end{{document}}\n",
        latex(&s.display()(&s.equation.lhs)),
        latex(&s.display()(&s.equation.rhs))
    )
}

/// A title inside `\text{}`: its mathematics in `$…$`.
fn markup_title(m: &Markup) -> String {
    markup(m)
}
