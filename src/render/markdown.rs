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

/// Escapes a line of prose (an exercise's statement or prompt, as typed in
/// its file) so that Markdown shows it as typed, while keeping it readable as
/// plain text: `*`, `_`, `` ` ``, `\`, `[`, `]`, `|`, `~` and `$` (GitHub's
/// mathematics) always, `<` where it could open a tag (`<b`, `</`, `<!`) and
/// `&` where it could open an entity (`&amp;`), but not `c^2 > 4mk` nor
/// `x < 5`; and at the start of the line whatever would open a block: `#`
/// (a heading), `>` (a quote), `-`, `+` and `=` (a list item, a rule, a setext
/// underline) and `1.` or `1)` (a numbered item). `#` is escaped anywhere,
/// since a heading's closing `#`s would vanish. So `m*x'' = -k*x` is written
/// `m\*x'' = -k\*x`, which every renderer shows as `m*x'' = -k*x`.
pub fn escape_line(line: &str) -> String {
    let body = line.trim_start();
    let indent = &line[..line.len() - body.len()];
    let mut out = String::with_capacity(line.len() + 8);
    out.push_str(indent);
    // A numbered item: up to nine digits, then `.` or `)` and a space (or the end).
    let digits = body.bytes().take_while(u8::is_ascii_digit).count();
    let numbered = (1..=9).contains(&digits)
        && matches!(body.as_bytes().get(digits), Some(b'.' | b')'))
        && matches!(body.as_bytes().get(digits + 1), None | Some(b' ' | b'\t'));
    if numbered {
        out.push_str(&body[..digits]);
        out.push('\\');
        out.push_str(&escape_inline(&body[digits..]));
        return out;
    }
    if body.starts_with(['>', '-', '+', '=']) {
        out.push('\\');
    }
    out.push_str(&escape_inline(body));
    out
}

/// [`escape_line`] for text inside a line (a title, a prompt after its
/// number): the same characters, but nothing opens a block here.
pub fn escape_inline(t: &str) -> String {
    let mut out = String::with_capacity(t.len() + 8);
    let mut chars = t.chars().peekable();
    while let Some(ch) = chars.next() {
        let next = chars.peek().copied();
        let special = match ch {
            '*' | '_' | '`' | '\\' | '[' | ']' | '|' | '~' | '$' | '#' => true,
            '<' => next.is_some_and(|n| n.is_ascii_alphabetic() || matches!(n, '/' | '!' | '?')),
            '&' => next.is_some_and(|n| n.is_ascii_alphanumeric() || n == '#'),
            _ => false,
        };
        if special {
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
        latex(&s.display()(&s.equation.lhs)),
        latex(&s.display()(&s.equation.rhs))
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

#[cfg(test)]
mod tests {
    use super::escape_line;

    #[test]
    fn prose_shows_as_typed_and_stays_readable() {
        for (line, md) in [
            ("m*x'' = -k*x", "m\\*x'' = -k\\*x"),
            ("c^2 > 4mk, x < 5, x<y", "c^2 > 4mk, x < 5, x\\<y"),
            ("# a", "\\# a"),
            ("> a", "\\> a"),
            ("- a", "\\- a"),
            ("12. a", "12\\. a"),
            ("12.5 m", "12.5 m"),
            ("[a](b) `c` x_1 a\\b", "\\[a\\](b) \\`c\\` x\\_1 a\\\\b"),
            ("&amp; & b", "\\&amp; & b"),
        ] {
            assert_eq!(escape_line(line), md, "{line}");
        }
    }
}
