//! Exercise sheets, one per student: the exercises with the student's own numbers, as
//! plain text (`exercises show`), Markdown or a LaTeX document (`exercises sheets`).

use crate::grade::variant::Sheet;
use crate::render::formula::escape_text;
use crate::render::markdown::{escape_inline, escape_line};

fn points(p: f64) -> String {
    let n = crate::symbolic::print::float(p);
    format!("{n} point{}", if p == 1.0 { "" } else { "s" })
}

/// One exercise as text, for a terminal.
pub fn text(sheet: &Sheet) -> String {
    let mut out = format!("{} — {}\n", sheet.id, sheet.title);
    if let Some(s) = &sheet.source {
        out.push_str(&format!("({s})\n"));
    }
    if let Some(s) = &sheet.statement {
        out.push_str(&format!("\n{}\n", s.trim()));
    }
    out.push('\n');
    for p in &sheet.parts {
        out.push_str(&format!(
            "  {} [{}, {}]: {}\n",
            p.id,
            p.kind,
            points(p.points),
            p.prompt.as_deref().unwrap_or("")
        ));
    }
    out
}

/// A student's sheet in Markdown: a heading for the student, then each exercise with
/// its statement and numbered parts (each naming the part id a submission uses).
///
/// The text of the file (student, title, source, statement, prompts) is escaped
/// ([`escape_line`]), so `m*x'' = -k*x` shows as typed rather than in italics; a
/// statement line indented by four spaces after a blank line (a displayed
/// equation) is a code block in Markdown, and is written as typed.
pub fn markdown(student: &str, sheets: &[Sheet]) -> String {
    let mut out = format!("# Homework for {}\n", escape_inline(student));
    for sheet in sheets {
        out.push_str(&format!(
            "\n## {} — {}\n\n",
            escape_inline(&sheet.id),
            escape_inline(&sheet.title)
        ));
        if let Some(s) = &sheet.source {
            out.push_str(&format!("*{}*\n\n", escape_inline(s.trim())));
        }
        if let Some(s) = &sheet.statement {
            // Hard line breaks keep the statement's lines ((a), (b), …) apart.
            let mut code_may_start = true;
            let mut in_code = false;
            for line in s.trim().lines() {
                if line.trim().is_empty() {
                    out.push('\n');
                    code_may_start = true;
                    continue;
                }
                // An indented line is a code block only where a paragraph does
                // not continue onto it: after a blank line, or another code line.
                in_code = (code_may_start || in_code) && is_indented(line);
                code_may_start = false;
                if in_code {
                    out.push_str(line.trim_end());
                } else {
                    out.push_str(&escape_line(line.trim_end()));
                }
                out.push_str("  \n");
            }
            out.push('\n');
        }
        for (i, p) in sheet.parts.iter().enumerate() {
            // A prompt over several lines is one item: its lines joined, as
            // Markdown would join them, so none of them can open a block.
            let prompt: Vec<&str> = p
                .prompt
                .as_deref()
                .unwrap_or("")
                .split_whitespace()
                .collect();
            out.push_str(&format!(
                "{}. {} — part `{}`, {}\n",
                i + 1,
                escape_inline(&prompt.join(" ")),
                p.id,
                points(p.points)
            ));
        }
    }
    out
}

/// Whether a line starts with four spaces or a tab (an indented code block,
/// where one may start).
fn is_indented(line: &str) -> bool {
    line.starts_with("    ") || line.starts_with('\t')
}

/// A student's sheet as a LaTeX document, in plain ASCII ([`escape_text`]). The
/// preamble loads `\usepackage[T1]{fontenc}`, without which pdflatex's default
/// OT1 encoding prints `<` and `>` as `¡` and `¿` and has no glyphs for some
/// accented letters, and `\usepackage[utf8]{inputenc}` (the default since
/// LaTeX 2018, and harmless) for whoever edits the file; Latin Modern when it is
/// installed.
pub fn latex(student: &str, sheets: &[Sheet]) -> String {
    let mut out = String::from(
        "\\documentclass{article}\n\\usepackage[T1]{fontenc}\n\\usepackage[utf8]{inputenc}\n\\IfFileExists{lmodern.sty}{\\usepackage{lmodern}}{}\n\\begin{document}\n",
    );
    out.push_str(&format!(
        "\\section*{{Homework for {}}}\n",
        escape_text(student)
    ));
    for sheet in sheets {
        out.push_str(&format!(
            "\n\\subsection*{{{} --- {}}}\n",
            escape_text(&sheet.id),
            escape_text(&sheet.title)
        ));
        if let Some(s) = &sheet.source {
            out.push_str(&format!("\\emph{{{}}}\n\n", escape_text(s)));
        }
        if let Some(s) = &sheet.statement {
            // Indented lines (a displayed equation) are set apart in typewriter
            // type; the other lines keep their breaks, written `\\{}` so that a
            // line starting with `*` or `[` is not read as `\\*` or `\\[…]`.
            let mut text = String::new();
            let mut open = false;
            for line in s.trim().lines() {
                if line.starts_with("    ") {
                    text.push_str(&format!(
                        "\n\\begin{{quote}}\\texttt{{{}}}\\end{{quote}}\n",
                        escape_text(line.trim())
                    ));
                    open = false;
                } else if line.trim().is_empty() {
                    text.push_str("\n\n");
                    open = false;
                } else {
                    if open {
                        text.push_str("\\\\{}\n");
                    }
                    text.push_str(&escape_text(line.trim_end()));
                    open = true;
                }
            }
            out.push_str(text.trim_end());
            out.push_str("\n\n");
        }
        out.push_str("\\begin{enumerate}\n");
        for p in &sheet.parts {
            // `\item{}`: a prompt that starts with `[` is not its label.
            out.push_str(&format!(
                "\\item{{}} {} (part \\texttt{{{}}}, {})\n",
                escape_text(p.prompt.as_deref().unwrap_or("").trim()),
                escape_text(&p.id),
                points(p.points)
            ));
        }
        out.push_str("\\end{enumerate}\n");
    }
    out.push_str("\\end{document}\n");
    out
}
