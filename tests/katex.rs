//! Every LaTeX fragment the project can emit renders under KaTeX's strict
//! mode: whole derivations (`solve --format latex`), each step's display, the
//! inline mathematics of the Markdown, and the LaTeX reading of every answer
//! in the feedback corpus. A test target of its own, run by `.ci/run` as
//! `cargo test --test katex` after it has installed Node's `katex` into
//! target/katex (or where `KATEX_DIR` says).

use oscillate::ode::{solve_text, Solution};
use oscillate::render::prose::steps::paragraph;
use oscillate::render::{latex, markdown};
use oscillate::syntax::{read_answer, Context, Mode};
use std::path::PathBuf;
use std::process::Command;

/// Equations covering every kind of step: each regime, symbolic cases in
/// the user's and the section's letters, the pendulum, non-oscillators, the
/// decimal boundary, stiff and near-critical rewrites.
const EQUATIONS: &[(&str, Option<(&str, &str)>, &[(&str, &str)])] = &[
    ("5x'' + 20x' + 10x = 0", Some(("2", "0")), &[]),
    ("5x'' + 10*sqrt(2)*x' + 10x = 0", Some(("2", "0")), &[]),
    ("5x'' + 5x' + 10x = 0", Some(("2", "0")), &[]),
    ("5x'' + 5x' + 10x = 0", Some(("2", "-3")), &[]),
    ("5x'' + 10x = 0", Some(("2", "0")), &[]),
    ("x'' + 4x = 0", Some(("0", "-2")), &[]),
    (
        "x'' = -(g/l)*sin(x)",
        Some(("0.1", "0")),
        &[("g", "9.8"), ("l", "1")],
    ),
    ("θ'' + (g/l) sin θ = 0", Some(("α", "0")), &[]),
    ("m*x'' + c*x' + k*x = 0", Some(("x0", "v0")), &[]),
    ("x'' + 2b x' + a^2 x = 0", Some(("x0", "0")), &[]),
    ("x'' + b x' + a x = 0", None, &[]),
    ("L q'' + R q' + q/C = 0", None, &[]),
    ("x'' + (g/R)*x = 0", Some(("R", "0")), &[]),
    ("x'' - x = 0", Some(("1", "0")), &[]),
    ("x'' - 2x' + 5x = 0", Some(("1", "0")), &[]),
    ("x'' = 0", Some(("1", "2")), &[]),
    ("x'' + x' = 0", Some(("1", "1")), &[]),
    ("5x'' + 14.14213563x' + 10x = 0", Some(("2", "0")), &[]),
    ("x'' + 10000x' + x = 0", Some(("1", "0")), &[]),
    ("x'' + 2x' + (1 - 10^-8)x = 0", Some(("1", "0")), &[]),
    ("x'' + 3x' + 2x = 0", Some(("1", "0")), &[]),
    ("2.5x'' + 0.1x' + 10x = 0", Some(("1.5", "0")), &[]),
    ("x'' + e^x - 1 = 0", Some(("0.1", "0")), &[]),
    ("10x'' + c*x' + 10x = 0", Some(("10", "0")), &[("c", "25")]),
    // Numbers in scientific notation (`6.674 \times 10^{-11}`).
    (
        "x'' + 6.674e-6 x' + 3.2e17 x = 0",
        Some(("1.5e-7", "0")),
        &[],
    ),
    // b² − a² a number in letters, with and without a case c = 0.
    ("x'' + 2c x' + (c^2+1) x = 0", Some(("x0", "v0")), &[]),
    ("m x'' + 2 sqrt(m k) x' + k x = 0", None, &[]),
    // The pendulum with g/l kept whole: (g/l)·x, √(g/l), 2π√(l/g).
    ("x'' = -(g/l)*sin(x)", Some(("alpha", "v0")), &[]),
    ("x'' = -(9.8/2)*sin(x)", Some(("0.1", "0")), &[]),
];

#[derive(serde::Serialize)]
struct Fragment {
    label: String,
    latex: String,
    display: bool,
}

fn solved(equation: &str, initial: Option<(&str, &str)>, params: &[(&str, &str)]) -> Solution {
    let params: Vec<(String, String)> = params
        .iter()
        .map(|(n, v)| (n.to_string(), v.to_string()))
        .collect();
    let (x0, v0) = match initial {
        Some((a, b)) => (Some(a), Some(b)),
        None => (None, None),
    };
    solve_text(equation, x0, v0, &params).unwrap_or_else(|e| panic!("{equation}: {e}"))
}

/// The `$…$` pieces of a Markdown text.
fn inline_math(md: &str) -> Vec<String> {
    let mut out = Vec::new();
    let mut rest = md;
    while let Some(start) = rest.find('$') {
        let after = &rest[start + 1..];
        let Some(end) = after.find('$') else { break };
        out.push(after[..end].to_string());
        rest = &after[end + 1..];
    }
    out
}

fn fragments() -> Vec<Fragment> {
    let mut out = Vec::new();
    for (equation, initial, params) in EQUATIONS {
        let s = solved(equation, *initial, params);
        out.push(Fragment {
            label: format!("solve {equation}"),
            latex: latex::solution(&s, false),
            display: true,
        });
        for (i, step) in s.steps().iter().enumerate() {
            let p = paragraph(step);
            out.push(Fragment {
                label: format!("{equation}, step {}", i + 1),
                latex: latex::display(&p.display),
                display: true,
            });
        }
        for (i, m) in inline_math(&markdown::solution(&s)).into_iter().enumerate() {
            out.push(Fragment {
                label: format!("{equation}, markdown math {}", i + 1),
                latex: m,
                display: false,
            });
        }
    }
    // How every answer of the feedback corpus is read, in LaTeX.
    let dir = concat!(env!("CARGO_MANIFEST_DIR"), "/tests/data/answers");
    let ctx = Context::open(Mode::Answer);
    for entry in std::fs::read_dir(dir).expect("answers") {
        let path = entry.expect("entry").path();
        let text = std::fs::read_to_string(&path).expect("readable");
        let rows = oscillate::grade::submission::read_submissions(
            &text,
            oscillate::grade::submission::SubmissionFormat::Csv,
        )
        .expect("corpus");
        for row in rows {
            let Ok(s) = row.content else { continue };
            if let Ok(r) = read_answer(&s.answer, &ctx) {
                out.push(Fragment {
                    label: format!("answer {}", s.answer),
                    latex: oscillate::symbolic::print::latex(&r.value),
                    display: false,
                });
            }
        }
    }
    out
}

#[test]
fn every_latex_fragment_renders_under_katex_strict_mode() {
    let fragments = fragments();
    assert!(fragments.len() > 300, "{} fragments", fragments.len());
    // KaTeX accepts θ and ω as themselves; pdflatex does not. The LaTeX is
    // plain ASCII, every letter written as its command.
    let unicode: Vec<&Fragment> = fragments.iter().filter(|f| !f.latex.is_ascii()).collect();
    assert!(
        unicode.is_empty(),
        "{}",
        unicode
            .iter()
            .map(|f| format!("{}: {}", f.label, f.latex))
            .collect::<Vec<_>>()
            .join("\n")
    );
    let dir = tempfile::tempdir().expect("temp dir");
    let list = dir.path().join("fragments.json");
    std::fs::write(&list, serde_json::to_vec(&fragments).expect("json")).expect("write");
    let katex = std::env::var_os("KATEX_DIR")
        .map(PathBuf::from)
        .unwrap_or_else(|| PathBuf::from(concat!(env!("CARGO_MANIFEST_DIR"), "/target/katex")));
    let out = Command::new("node")
        .arg(concat!(
            env!("CARGO_MANIFEST_DIR"),
            "/tests/katex/check.cjs"
        ))
        .arg(&list)
        .env("NODE_PATH", katex.join("node_modules"))
        .output()
        .expect("node runs (install Node.js; .ci/run installs katex)");
    let report = String::from_utf8_lossy(&out.stdout);
    assert!(
        out.status.success(),
        "{report}{}",
        String::from_utf8_lossy(&out.stderr)
    );
}
