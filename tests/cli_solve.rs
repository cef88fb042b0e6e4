//! `oscillate solve` as a real binary: the default example, negative values as typed,
//! the JSON keys of the issue, LaTeX fragment and standalone document, Markdown, and
//! exit code 2 with a clear message for equations it cannot solve.

use std::process::{Command, Output};

use approx::assert_relative_eq;
use serde_json::Value;

fn run(args: &[&str]) -> Output {
    Command::new(env!("CARGO_BIN_EXE_oscillate"))
        .arg("solve")
        .args(args)
        .output()
        .expect("the binary runs")
}

/// Runs successfully and returns stdout.
#[track_caller]
fn stdout(args: &[&str]) -> String {
    let out = run(args);
    assert_eq!(
        out.status.code(),
        Some(0),
        "{args:?}: {}",
        String::from_utf8_lossy(&out.stderr)
    );
    String::from_utf8(out.stdout).expect("UTF-8 output")
}

/// Runs with `--format json` and parses stdout.
#[track_caller]
fn json(args: &[&str]) -> Value {
    let mut all = args.to_vec();
    all.extend(["--format", "json"]);
    serde_json::from_str(&stdout(&all)).expect("JSON output")
}

/// Exits with 2 and a message on stderr containing every one of `needles`.
#[track_caller]
fn fails(args: &[&str], needles: &[&str]) {
    let out = run(args);
    assert_eq!(out.status.code(), Some(2), "{args:?}");
    let stderr = String::from_utf8_lossy(&out.stderr);
    for needle in needles {
        assert!(stderr.contains(needle), "{args:?}: {stderr}");
    }
}

#[test]
fn default_solves_the_overdamped_example() {
    let text = stdout(&[]);
    assert!(text.contains("overdamped"), "{text}");
    assert!(text.contains("5·x′′ + 20·x′ + 10·x = 0"), "{text}");
    let j = json(&[]);
    assert_eq!(j["equation"], "5*x'' + 20*x' + 10*x = 0");
    assert_eq!(j["regime"], "overdamped");
    assert_eq!(
        j["solution"],
        "(1 - sqrt(2))*exp((-2 - sqrt(2))*t) + (1 + sqrt(2))*exp((-2 + sqrt(2))*t)"
    );
}

#[test]
fn negative_values_as_typed() {
    let eq = "x'' + 4x = 0";
    for args in [
        vec![eq, "--x0", "1", "--v0", "-2"],
        vec![eq, "--x0", "1", "--v0=-2"],
    ] {
        assert_eq!(json(&args)["solution"], "cos(2*t) - sin(2*t)");
    }
    assert_eq!(
        json(&[eq, "--x0", "-1/2", "--v0", "0"])["solution"],
        "-cos(2*t)/2"
    );
    let j = json(&["x'' + c*x' + x = 0", "--param", "c=-1"]);
    // The section's b = c/(2m).
    assert_eq!(j["b"], "-1/2");
    assert_eq!(j["regime"], "growing_oscillation");
    assert_eq!(j["oscillator"], false);
    let j = json(&[
        "m*x'' + c*x' + k*x = 0",
        "--param",
        "m=5",
        "--param=c=20",
        "--param",
        "k=10",
    ]);
    assert_eq!(j["regime"], "overdamped");
}

#[test]
fn json_has_the_keys_of_the_issue() {
    let j = json(&["d^2x/dt^2 + 4 dx/dt + 2x = 0"]);
    assert_eq!(j["equation"], "x'' + 4*x' + 2*x = 0");
    // The section's notation: 2b = c/m, so b = 2.
    assert_eq!(j["b"], "2");
    assert_eq!(j["a2"], "2");
    assert_eq!(j["characteristic"], "s^2 + 4*s + 2 = 0");
    let roots = j["roots"].as_array().unwrap();
    assert_eq!(roots.len(), 2);
    assert_eq!(roots[0]["exact"], "-2 - sqrt(2)");
    assert_eq!(roots[1]["exact"], "-2 + sqrt(2)");
    assert_relative_eq!(roots[0]["re"].as_f64().unwrap(), -2.0 - 2f64.sqrt());
    assert_relative_eq!(roots[1]["re"].as_f64().unwrap(), -2.0 + 2f64.sqrt());
    assert_eq!(roots[0]["im"], 0.0);
    assert_eq!(j["regime"], "overdamped");
    assert_eq!(j["solution"], Value::Null, "no initial values, no solution");
    assert_eq!(
        j["general_solution"],
        "C1*exp((-2 - sqrt(2))*t) + C2*exp((-2 + sqrt(2))*t)"
    );
    let steps = j["steps"].as_array().unwrap();
    assert!(steps.len() >= 6);
    for st in steps {
        for key in ["title", "text", "latex"] {
            assert!(st[key].as_str().is_some_and(|s| !s.is_empty()), "{st}");
        }
    }
    assert!(j.get("cases").is_none());
}

#[test]
fn json_double_root_twice_and_complex_roots() {
    let j = json(&[
        "m*x'' + c*x' + k*x = 0",
        "--param",
        "m=5",
        "--param",
        "c=sqrt(200)",
        "--param",
        "k=10",
    ]);
    assert_eq!(j["regime"], "critically_damped");
    let roots = j["roots"].as_array().unwrap();
    assert_eq!(roots.len(), 2);
    assert_eq!(roots[0], roots[1]);
    assert_eq!(roots[0]["exact"], "-sqrt(2)");
    let j = json(&["5x'' + 5x' + 10x = 0", "--x0", "2", "--v0", "0"]);
    assert_eq!(j["regime"], "underdamped");
    assert_eq!(j["roots"][0]["exact"], "-1/2 - (sqrt(7)/2)*i");
    assert_relative_eq!(j["roots"][1]["im"].as_f64().unwrap(), 7f64.sqrt() / 2.0);
    assert!(j["solution"].is_string());
    assert!(j["amplitude_phase"].is_string());
    let j = json(&["x'' + 4x = 0"]);
    assert_eq!(j["regime"], "undamped");
    assert_eq!(j["characteristic"], "s^2 + 4 = 0");
}

#[test]
fn json_depends_with_cases() {
    let j = json(&["m*x'' + c*x' + k*x = 0", "--x0", "x0", "--v0", "0"]);
    assert_eq!(j["regime"], "depends");
    assert_eq!(j["roots"], Value::Null);
    let cases = j["cases"].as_array().unwrap();
    let summary: Vec<(&str, &str)> = cases
        .iter()
        .map(|c| {
            (
                c["condition"].as_str().unwrap(),
                c["regime"].as_str().unwrap(),
            )
        })
        .collect();
    assert_eq!(
        summary,
        [
            ("c^2 > 4*k*m", "overdamped"),
            ("c^2 = 4*k*m", "critically_damped"),
            ("0 < c^2 < 4*k*m", "underdamped"),
            ("c = 0", "undamped"),
        ]
    );
    for c in cases {
        assert!(
            c["solution"].as_str().is_some_and(|s| s.contains("x0")),
            "{c}"
        );
    }
    // Without initial values the cases have no particular solution.
    let j = json(&["m*x'' + c*x' + k*x = 0"]);
    assert!(j["cases"]
        .as_array()
        .unwrap()
        .iter()
        .all(|c| c["solution"].is_null()));
}

#[test]
fn latex_fragment_and_standalone_document() {
    let eq = "5x'' + 5x' + 10x = 0";
    let fragment = stdout(&[eq, "--x0", "2", "--v0", "0", "--format", "latex"]);
    assert!(fragment.starts_with("\\begin{align*}\n"), "{fragment}");
    assert!(fragment.trim_end().ends_with("\\end{align*}"), "{fragment}");
    assert!(!fragment.contains("\\documentclass"));
    assert!(fragment.contains("\\frac{\\sqrt{7}}{2}"), "{fragment}");
    // Every row but the last ends with `\\`; each has the two alignment points.
    let rows: Vec<&str> = fragment.lines().filter(|l| l.starts_with('&')).collect();
    assert!(rows.len() >= 8);
    for (i, row) in rows.iter().enumerate() {
        assert!(
            row.starts_with("&\\text{") && row.contains(":} && "),
            "{row}"
        );
        assert_eq!(row.ends_with(" \\\\"), i + 1 < rows.len(), "{row}");
    }
    for args in [
        vec![eq, "--x0", "2", "--v0", "0"],
        vec!["m*x'' + c*x' + k*x = 0"],
        vec![
            "x'' = -(g/l)*sin(x)",
            "--param",
            "g=9.8",
            "--param",
            "l=1",
            "--x0",
            "0.1",
            "--v0",
            "0",
        ],
    ] {
        let mut all = args.clone();
        all.extend(["--format", "latex", "--standalone"]);
        let doc = stdout(&all);
        check_document(&doc);
    }
}

/// A compilable document: preamble, balanced braces and environments, ASCII only (so
/// any engine and input encoding reads it). `pdflatex` is used when installed.
#[track_caller]
fn check_document(doc: &str) {
    assert!(doc.starts_with("\\documentclass{article}\n"), "{doc}");
    assert!(doc.contains("\\usepackage{amsmath}"));
    assert!(doc.contains("\\begin{document}"));
    assert!(doc.trim_end().ends_with("\\end{document}"));
    assert!(doc.is_ascii(), "non-ASCII in {doc}");
    let mut depth = 0i64;
    let mut previous = ' ';
    for ch in doc.chars() {
        if previous != '\\' {
            match ch {
                '{' => depth += 1,
                '}' => depth -= 1,
                _ => {}
            }
            assert!(depth >= 0, "unbalanced braces in {doc}");
        }
        previous = if previous == '\\' && ch == '\\' {
            ' '
        } else {
            ch
        };
    }
    assert_eq!(depth, 0, "unbalanced braces in {doc}");
    for env in ["document", "align*", "cases"] {
        assert_eq!(
            doc.matches(&format!("\\begin{{{env}}}")).count(),
            doc.matches(&format!("\\end{{{env}}}")).count(),
            "{env} in {doc}"
        );
    }
    assert_eq!(
        doc.matches("\\left").count(),
        doc.matches("\\right").count()
    );
    if let Ok(status) = Command::new("pdflatex").arg("--version").output() {
        if status.status.success() {
            let dir = tempfile::tempdir().unwrap();
            std::fs::write(dir.path().join("solve.tex"), doc).unwrap();
            let out = Command::new("pdflatex")
                .args(["-interaction=nonstopmode", "-halt-on-error", "solve.tex"])
                .current_dir(dir.path())
                .output()
                .unwrap();
            assert!(
                out.status.success(),
                "{}",
                String::from_utf8_lossy(&out.stdout)
            );
        }
    }
}

#[test]
fn markdown_has_dollar_math() {
    let md = stdout(&[
        "5x'' + 20x' + 10x = 0",
        "--x0",
        "2",
        "--v0",
        "0",
        "--format",
        "markdown",
    ]);
    assert!(
        md.starts_with("## Solving $5 x^{\\prime\\prime} + 20 x^{\\prime} + 10 x = 0$"),
        "{md}"
    );
    assert!(md.contains("**Regime:** overdamped"), "{md}");
    // Every `$` opens or closes inline math, and no `$$` display blocks appear.
    for line in md.lines() {
        assert_eq!(line.matches('$').count() % 2, 0, "{line}");
    }
    assert!(!md.contains("$$"));
    assert!(md.contains("$s^{2} + 2 b s + a^{2} = 0$ (8.5.31)"), "{md}");
    assert!(md.contains("1. **The equation.**"), "{md}");
}

#[test]
fn unsolvable_equations_exit_2_naming_the_term() {
    fails(&["x'' + x^2 = 0"], &["x^2", "nonlinear"]);
    fails(&["x'' + x*x' + x = 0"], &["x*x'", "nonlinear"]);
    fails(&["x'' + t*x' + x = 0"], &["`t`", "depends on t"]);
    fails(&["x''' + x = 0"], &["x'''", "order 3"]);
    fails(&["x' + x = 0"], &["no second derivative"]);
    fails(&["x'' + x = sin(t)"], &["sin(t)", "forced"]);
    fails(&["x'' + y' + x = 0"], &["more than one unknown", "x, y"]);
    fails(&["x'' + = 0"], &["the equation"]);
    fails(&["x'' + x = 0", "--x0", "(2"], &["--x0"]);
    fails(&["x'' + c x = 0", "--param", "c"], &["NAME=EXPR"]);
    // JSON errors are JSON on stdout.
    let out = run(&["x'' + x^2 = 0", "--format", "json"]);
    assert_eq!(out.status.code(), Some(2));
    let j: Value = serde_json::from_slice(&out.stdout).unwrap();
    assert!(j["error"]["message"].as_str().unwrap().contains("x^2"));
}

#[test]
fn batch_solves_every_line_in_order_and_drops_none() {
    let dir = tempfile::tempdir().expect("temp dir");
    let path = dir.path().join("variants.jsonl");
    let mut lines = vec![
        r#"{"equation": "x'' + 3x' + 2x = 0", "x0": 1, "v0": 0}"#.to_string(),
        String::new(),
        "not json".to_string(),
        r#"{"equation": "m x'' + c x' + k x = 0", "params": {"m": 5, "c": "20", "k": 10}, "x0": "2", "v0": "0"}"#.to_string(),
        r#"{"equation": "x'' + (1/0) x = 0"}"#.to_string(),
        r#"{"eqn": "x'' = 0"}"#.to_string(),
        r#"["x'' = 0"]"#.to_string(),
    ];
    // Enough lines to span several parallel chunks, each its own variant.
    for k in 1..=600 {
        lines.push(format!(
            r#"{{"equation": "x'' + 2x' + {k}x = 0", "x0": "1", "v0": "0"}}"#
        ));
    }
    std::fs::write(&path, lines.join("\n") + "\n").expect("write");
    let out = run(&["--batch", path.to_str().unwrap()]);
    assert_eq!(out.status.code(), Some(0));
    let answers: Vec<Value> = String::from_utf8(out.stdout)
        .unwrap()
        .lines()
        .map(|l| serde_json::from_str(l).expect("one JSON object per line"))
        .collect();
    assert_eq!(answers.len(), lines.len());
    for (i, a) in answers.iter().enumerate() {
        assert_eq!(a["line"], i + 1);
    }
    assert_eq!(answers[0]["solution"], "2*exp(-t) - exp(-2*t)");
    for i in [1, 2, 4, 5, 6] {
        assert!(answers[i]["error"]["message"].is_string(), "{}", answers[i]);
    }
    assert!(answers[5]["error"]["message"]
        .as_str()
        .unwrap()
        .contains("unknown key `eqn`"));
    assert_eq!(answers[3]["regime"], "overdamped");
    // k = 1 is critical, k > 1 underdamped: each line its own system.
    assert_eq!(answers[7]["regime"], "critically_damped");
    assert_eq!(answers[8]["regime"], "underdamped");
    assert_eq!(answers[7 + 599]["a2"], "600");
    // A key given twice with different values is an error line naming it,
    // at any depth (serde_json alone keeps the last); given twice alike it
    // is harmless.
    let twice = dir.path().join("twice.jsonl");
    std::fs::write(
        &twice,
        concat!(
            r#"{"equation": "x'' + x = 0", "equation": "x'' + 4x = 0", "x0": 1, "v0": 0}"#,
            "
",
            r#"{"equation": "m x'' + x = 0", "params": {"m": 1, "m": 2}}"#,
            "
",
            r#"{"equation": "x'' + 4x = 0", "equation": "x'' + 4x = 0", "x0": 1, "v0": 0}"#,
            "
",
        ),
    )
    .expect("write");
    let out = run(&["--batch", twice.to_str().unwrap()]);
    assert_eq!(out.status.code(), Some(0));
    let answers: Vec<Value> = String::from_utf8(out.stdout)
        .unwrap()
        .lines()
        .map(|l| serde_json::from_str(l).unwrap())
        .collect();
    assert_eq!(answers.len(), 3);
    for (answer, key) in answers.iter().zip(["equation", "params.m"]) {
        let message = answer["error"]["message"].as_str().unwrap();
        assert!(
            message.contains(&format!("the key `{key}` is given twice")),
            "{message}"
        );
    }
    assert_eq!(answers[2]["solution"], "cos(2*t)");
    // A file that cannot be read is the command's error.
    let out = run(&["--batch", "/no/such/file.jsonl"]);
    assert_eq!(out.status.code(), Some(2));
    // Per-line values go on the lines.
    let out = run(&["--batch", path.to_str().unwrap(), "--x0", "1"]);
    assert_eq!(out.status.code(), Some(2));
}

/// An initial value problem typed as the book writes it, the values after the
/// equation, is solved exactly as with `--x0` and `--v0`; a value given twice, for
/// another function, or alone is a clear error, and a decimal comma is still the
/// grammar's error.
#[test]
fn initial_values_typed_after_the_equation() {
    let flags = json(&["5x'' + 20x' + 10x = 0", "--x0", "2", "--v0", "0"]);
    for typed in [
        "5x'' + 20x' + 10x = 0, x(0) = 2, x'(0) = 0",
        "5x'' + 20x' + 10x = 0; x'(0) = 0; x(0) = 2",
        "5x'' + 20x' + 10x = 0, x(0)=2, dx/dt(0)=0",
        "5x'' + 20x' + 10x = 0, x(0) = 2, ẋ(0) = 0",
    ] {
        assert_eq!(json(&[typed]), flags, "{typed}");
    }
    // A `--batch` line reads them too, with the same JSON but for its line number.
    let dir = tempfile::tempdir().expect("temp dir");
    let path = dir.path().join("typed.jsonl");
    std::fs::write(
        &path,
        r#"{"equation": "5x'' + 20x' + 10x = 0, x(0) = 2, x'(0) = 0"}"#.to_string() + "\n",
    )
    .expect("write");
    let out = run(&["--batch", path.to_str().unwrap()]);
    let mut line: Value = serde_json::from_slice(&out.stdout).expect("one JSON line");
    assert_eq!(line["line"], 1);
    line.as_object_mut().unwrap().remove("line");
    assert_eq!(line, flags);
    // One typed and one given as a flag count together.
    assert_eq!(
        json(&["5x'' + 20x' + 10x = 0, x(0) = 2", "--v0", "0"]),
        flags
    );
    // The pendulum's unknown is θ, and so are its values.
    let theta = json(&["θ'' + 4θ = 0, θ(0) = pi/4, θ'(0) = 0"]);
    assert_eq!(theta["solution"], "pi*cos(2*t)/4");
    assert_eq!(theta["dependent"], "θ");
    fails(
        &["x'' + x = 0, x(0) = 1", "--x0", "3", "--v0", "0"],
        &["x(0) is given twice", "--x0"],
    );
    fails(
        &["x'' + x = 0, y(0) = 1, y'(0) = 0"],
        &["`y(0)`", "whose unknown is x"],
    );
    fails(&["x'' + x = 0, x(0) = 1"], &["x(0) is given but not x'(0)"]);
    fails(
        &["x'' + x = 0, x(0) = 0, x'(0) = 1 +"],
        &["x'(0) after the equation"],
    );
    fails(&["x'' + 0,5x = 0"], &["decimals use `.`"]);
}

/// `check` reads the same typed initial values (one shared reading,
/// `ode::initial_value_problem`): the same verdict as with the flags, a general
/// solution when none are typed, and the same errors.
#[test]
fn check_reads_initial_values_typed_after_the_equation() {
    let check = |args: &[&str]| {
        let out = Command::new(env!("CARGO_BIN_EXE_oscillate"))
            .arg("check")
            .args(args)
            .args(["--format", "json"])
            .output()
            .expect("the binary runs");
        let v: Value = serde_json::from_slice(&out.stdout).unwrap_or(Value::Null);
        (
            out.status.code(),
            v,
            String::from_utf8_lossy(&out.stderr).into_owned(),
        )
    };
    for (answer, right) in [("cos(2t) + sin(2t)/2", true), ("cos(2t)", false)] {
        let typed = check(&["x'' + 4x = 0, x(0) = 1, x'(0) = 1", "--answer", answer]);
        let flags = check(&["x'' + 4x = 0", "--x0", "1", "--v0", "1", "--answer", answer]);
        // `check` exits 0 for a right answer and 1 for a wrong one.
        assert_eq!(typed.0, Some(if right { 0 } else { 1 }), "{}", typed.2);
        assert_eq!(typed.0, flags.0, "{answer}");
        assert_eq!(typed.1["correct"], right, "{answer}");
        assert_eq!(typed.1["correct"], flags.1["correct"], "{answer}");
        assert_eq!(typed.1["score"], flags.1["score"], "{answer}");
    }
    let twice = check(&[
        "x'' + 4x = 0, x(0) = 1",
        "--x0",
        "1",
        "--v0",
        "0",
        "--answer",
        "cos(2t)",
    ]);
    assert_eq!(twice.0, Some(2));
    assert!(twice.2.contains("x(0) is given twice"), "{}", twice.2);
    let alone = check(&["x'' + 4x = 0, x'(0) = 1", "--answer", "sin(2t)/2"]);
    assert_eq!(alone.0, Some(2));
    assert!(
        alone.2.contains("x'(0) is given but not x(0)"),
        "{}",
        alone.2
    );
}

#[test]
fn a_root_is_approximated_only_when_that_says_more() {
    // ±3i and ±i print as their values: no `≈` after them.
    let text = stdout(&["x'' + 9x = 0"]);
    assert!(text.contains("Root s1:   −3i\n"), "{text}");
    let text = stdout(&["x'' + 2x' + 2x = 0"]);
    assert!(text.contains("Root s2:   −1 + i\n"), "{text}");
    // A surd still gets its decimal value, and a value far from 1 a power of ten.
    let text = stdout(&["x'' + 2x = 0"]);
    assert!(
        text.contains("Root s1:   −√2·i ≈ −1.41421356237i\n"),
        "{text}"
    );
    let text = stdout(&["x'' + 2e25*x' + 1e40*x = 0"]);
    assert!(text.contains("≈ −1.99999999995·10²⁵\n"), "{text}");
}

#[test]
fn a_coefficient_of_unknown_sign_exits_2_naming_the_flag() {
    fails(
        &["(m-1)x'' + x = 0"],
        &["coefficient of x'' (`m - 1`)", "--param m=VALUE"],
    );
    // Given a number, it solves; `--format json` names each case's motion.
    let j = json(&["m x'' - c x' + k x = 0"]);
    assert_eq!(j["regime"], "depends");
    assert_eq!(j["cases"][2]["regime"], "growing_oscillation");
    assert_eq!(j["oscillator"], false);
    assert_eq!(
        json(&["(m-1)x'' + x = 0", "--param", "m=3"])["regime"],
        "undamped"
    );
}

#[test]
fn model_pendulum_words_a_linear_equation_as_the_pendulum() {
    let spring = stdout(&["x'' + 9.8*x = 0", "--x0", "0.1", "--v0", "0"]);
    let pendulum = stdout(&[
        "x'' + 9.8*x = 0",
        "--x0",
        "0.1",
        "--v0",
        "0",
        "--model",
        "pendulum",
    ]);
    assert!(
        spring.contains("(8.5.24)") && spring.contains("(8.5.26)"),
        "{spring}"
    );
    for cited in ["(8.5.12)", "(8.5.18)", "(8.5.19)"] {
        assert!(pendulum.contains(cited), "{cited}: {pendulum}");
    }
    for spring_only in ["(8.5.24)", "(8.5.25)", "(8.5.26)", "k/m", "c = 0"] {
        assert!(!pendulum.contains(spring_only), "{spring_only}: {pendulum}");
    }
    // The solution itself is the same.
    let solution = |out: &str| {
        out.lines()
            .find(|l| l.starts_with("Solution:"))
            .map(str::to_string)
    };
    assert_eq!(solution(&spring), solution(&pendulum));
    assert_eq!(
        stdout(&["x'' + 9.8*x = 0", "--model", "spring"]),
        stdout(&["x'' + 9.8*x = 0"])
    );
    fails(
        &["x'' + x' + 9.8*x = 0", "--model", "pendulum"],
        &["`x'' + x' + 9.8*x = 0` is not the linearised pendulum x'' = -(g/l)*x (8.5.12): it has a damping term (x')"],
    );
    fails(
        &["x'' - x = 0", "--model", "pendulum"],
        &["the coefficient of x is not positive"],
    );
    fails(&["x'' + x = 0", "--model", "pendulm"], &["pendulum"]);
}

/// A `--batch` line's `"model"` is `--model`: the same names, the same JSON
/// (but for the line number), the same refusals, and an unknown name is an
/// error line that lists the models.
#[test]
fn batch_lines_say_what_they_model_as_the_flag_does() {
    let dir = tempfile::tempdir().expect("temp dir");
    let path = dir.path().join("models.jsonl");
    let lines = [
        r#"{"equation": "x'' + 9.8*x = 0", "x0": "0.1", "v0": 0, "model": "pendulum"}"#,
        r#"{"equation": "x'' + 9.8*x = 0", "x0": "0.1", "v0": 0, "model": "spring"}"#,
        r#"{"equation": "x'' + x' + 9.8*x = 0", "model": "pendulum"}"#,
        r#"{"equation": "x'' + x = 0", "model": "pendulm"}"#,
        r#"{"equation": "x'' + x = 0", "model": 1}"#,
    ];
    std::fs::write(&path, lines.join("\n") + "\n").expect("write");
    let out = run(&["--batch", path.to_str().unwrap()]);
    assert_eq!(out.status.code(), Some(0));
    let mut answers: Vec<Value> = String::from_utf8(out.stdout)
        .unwrap()
        .lines()
        .map(|l| serde_json::from_str(l).expect("one JSON object per line"))
        .collect();
    assert_eq!(answers.len(), lines.len());
    for (i, a) in answers.iter_mut().enumerate() {
        assert_eq!(a["line"], i + 1);
        a.as_object_mut().unwrap().remove("line");
    }
    let flags = |model: &str| {
        json(&[
            "x'' + 9.8*x = 0",
            "--x0",
            "0.1",
            "--v0",
            "0",
            "--model",
            model,
        ])
    };
    assert_eq!(answers[0], flags("pendulum"));
    assert_eq!(answers[1], flags("spring"));
    assert_ne!(answers[0], answers[1], "the pendulum's steps are its own");
    assert_eq!(
        answers[2]["error"]["message"],
        "`x'' + x' + 9.8*x = 0` is not the linearised pendulum x'' = -(g/l)*x (8.5.12): it has a damping term (x'), which the pendulum's equation does not"
    );
    assert_eq!(
        answers[3]["error"]["message"],
        "unknown model `pendulm`: use spring or pendulum"
    );
    assert_eq!(
        answers[4]["error"]["message"],
        "`model` must be a string: spring or pendulum"
    );
    // The flag itself stays for single equations: with --batch each line
    // says its own model.
    let out = run(&["--batch", path.to_str().unwrap(), "--model", "pendulum"]);
    assert_eq!(out.status.code(), Some(2));
}
