//! Exercise sheets, one per student: the exercises with the student's own numbers, as
//! plain text (`exercises show`), Markdown or a LaTeX document (`exercises sheets`).

use crate::grade::variant::Sheet;
use crate::render::formula::escape_text;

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
pub fn markdown(student: &str, sheets: &[Sheet]) -> String {
    let mut out = format!("# Homework for {student}\n");
    for sheet in sheets {
        out.push_str(&format!("\n## {} — {}\n\n", sheet.id, sheet.title));
        if let Some(s) = &sheet.source {
            out.push_str(&format!("*{s}*\n\n"));
        }
        if let Some(s) = &sheet.statement {
            // Hard line breaks keep the statement's lines ((a), (b), …) apart.
            for line in s.trim().lines() {
                if line.trim().is_empty() {
                    out.push('\n');
                } else {
                    out.push_str(line.trim_end());
                    out.push_str("  \n");
                }
            }
            out.push('\n');
        }
        for (i, p) in sheet.parts.iter().enumerate() {
            out.push_str(&format!(
                "{}. {} — part `{}`, {}\n",
                i + 1,
                p.prompt.as_deref().unwrap_or("").trim(),
                p.id,
                points(p.points)
            ));
        }
    }
    out
}

/// A student's sheet as a LaTeX document (plain ASCII; any TeX engine).
pub fn latex(student: &str, sheets: &[Sheet]) -> String {
    let mut out = String::from("\\documentclass{article}\n\\begin{document}\n");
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
            // Indented lines (a displayed equation) are set apart in typewriter type;
            // the other lines keep their breaks.
            let lines: Vec<String> = s
                .trim()
                .lines()
                .map(|l| {
                    if l.starts_with("    ") {
                        format!(
                            "\n\\begin{{quote}}\\texttt{{{}}}\\end{{quote}}\n",
                            escape_text(l.trim())
                        )
                    } else {
                        escape_text(l.trim_end())
                    }
                })
                .collect();
            out.push_str(&lines.join("\\\\\n").replace("\\\\\n\\\\\n", "\n\n"));
            out.push_str("\n\n");
        }
        out.push_str("\\begin{enumerate}\n");
        for p in &sheet.parts {
            out.push_str(&format!(
                "\\item {} (part \\texttt{{{}}}, {})\n",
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
