//! The rendered diagnostics of every line of the bad-input corpus
//! (tests/data/bad_inputs.txt), in one snapshot: the message, the line and the
//! caret for each. Read the snapshot when it changes: every diagnostic must
//! point at the mistake and say what to do.

use oscillate::symbolic::print::ascii;
use oscillate::syntax::diagnostic::{render, render_warning};
use oscillate::syntax::{read_answer, read_equation, Context, Mode, Warning};

const KNOWN: &[&str] = &["w", "c", "k", "m", "g", "l", "x0", "v_0"];

/// The input, then its diagnostic, or how it was read and its warnings.
fn render_line(line: &str) -> String {
    let warnings_of = |source: &str, warnings: &[Warning]| -> String {
        warnings
            .iter()
            .map(|w| format!("\n{}", render_warning(source, w)))
            .collect()
    };
    let (source, result) = match line.strip_prefix("eq: ") {
        Some(source) => {
            let ctx = Context::open(Mode::Equation);
            let result = read_equation(source, &ctx).map(|r| {
                let read = format!("{} = {}", ascii(&r.value.lhs), ascii(&r.value.rhs));
                format!("read as: {read}{}", warnings_of(source, &r.warnings))
            });
            (source, result)
        }
        None => {
            let ctx = Context::new(Mode::Answer, KNOWN);
            let result = read_answer(line, &ctx).map(|r| {
                let read = ascii(&r.value);
                format!("read as: {read}{}", warnings_of(line, &r.warnings))
            });
            (line, result)
        }
    };
    let body = match result {
        Ok(text) => text,
        Err(e) => render(source, &e),
    };
    format!("> {line}\n{body}\n")
}

#[test]
fn bad_inputs_corpus() {
    let corpus = include_str!("data/bad_inputs.txt");
    let lines: Vec<&str> = corpus
        .lines()
        .filter(|l| !l.starts_with('#') && !l.trim().is_empty())
        .collect();
    assert!(lines.len() >= 40, "the corpus has {} inputs", lines.len());
    let rendered: Vec<String> = lines.iter().map(|l| render_line(l)).collect();
    insta::assert_snapshot!(rendered.join("\n"));
}
