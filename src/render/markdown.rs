//! Markdown with `$…$` mathematics (which GitHub renders): markup, and a
//! solution's derivation as a numbered list.

use super::formula::formula;
use super::markup::{citation_text, Fragment, Markup};
use super::prose::steps::paragraph;
use crate::ode::Solution;
use crate::symbolic::print::{latex, Style};

/// Markup as Markdown: words as they are (with Markdown's special
/// characters escaped), mathematics in `$…$`.
pub fn markup(m: &Markup) -> String {
    let mut out = String::new();
    for f in &m.0 {
        match f {
            Fragment::Text(t) => out.push_str(&escape(t)),
            Fragment::Math(math) => {
                out.push('$');
                out.push_str(&formula(math, Style::Latex));
                out.push('$');
            }
            Fragment::Cite(c) => out.push_str(&citation_text(c)),
        }
    }
    out
}

/// Escapes the characters Markdown would read as markup.
fn escape(t: &str) -> String {
    let mut out = String::with_capacity(t.len());
    for ch in t.chars() {
        if matches!(
            ch,
            '*' | '_' | '`' | '[' | ']' | '<' | '>' | '#' | '|' | '\\' | '$'
        ) {
            out.push('\\');
        }
        out.push(ch);
    }
    out
}

/// A solution's derivation: a heading, the regime, and one numbered item
/// per step.
pub fn solution(s: &Solution) -> String {
    let mut out = format!(
        "## Solving ${} = {}$\n\n",
        latex(&s.equation.lhs),
        latex(&s.equation.rhs)
    );
    out.push_str(&format!(
        "**Regime:** {}\n\n",
        s.motion
            .map(|m| m.words())
            .unwrap_or("depends on the coefficients")
    ));
    for (i, st) in s.steps().iter().enumerate() {
        let p = paragraph(st);
        out.push_str(&format!(
            "{}. **{}.** {}\n\n",
            i + 1,
            markup(&p.title),
            markup(&p.body)
        ));
    }
    out
}
