//! `oscillate eval` run as the real binary: a leading `-` in the expression,
//! `--` ending the options, the JSON shape, and exit code 2 with a
//! diagnostic for input that does not parse; the reading alone (value null)
//! when names are left without values.

use serde_json::Value as Json;
use std::process::{Command, Output};

fn oscillate(args: &[&str]) -> Output {
    Command::new(env!("CARGO_BIN_EXE_oscillate"))
        .args(args)
        .output()
        .expect("the binary runs")
}

fn stdout(o: &Output) -> String {
    String::from_utf8_lossy(&o.stdout).into_owned()
}

fn stderr(o: &Output) -> String {
    String::from_utf8_lossy(&o.stderr).into_owned()
}

/// Runs with `--format json` and parses stdout.
#[track_caller]
fn json(args: &[&str]) -> (i32, Json, String) {
    let mut all = args.to_vec();
    all.extend(["--format", "json"]);
    let o = oscillate(&all);
    let parsed = serde_json::from_str(&stdout(&o))
        .unwrap_or_else(|e| panic!("stdout of {args:?} is not JSON ({e}): {}", stdout(&o)));
    (o.status.code().unwrap_or(-1), parsed, stderr(&o))
}

#[test]
fn leading_minus_is_the_expression() {
    let o = oscillate(&["eval", "-t^2", "--at", "t=3"]);
    assert_eq!(o.status.code(), Some(0), "stderr: {}", stderr(&o));
    let out = stdout(&o);
    assert!(out.contains("ascii:   -t^2"), "{out}");
    assert!(out.contains("value:   -9"), "{out}");
}

#[test]
fn double_dash_ends_the_options() {
    let o = oscillate(&["eval", "--at", "t=3", "--", "-t^2"]);
    assert_eq!(o.status.code(), Some(0), "stderr: {}", stderr(&o));
    assert!(stdout(&o).contains("value:   -9"), "{}", stdout(&o));
    // After `--`, `--t` is the expression (t with two signs), not an option.
    let o = oscillate(&["eval", "--at", "t=2", "--", "--t"]);
    assert_eq!(o.status.code(), Some(0), "stderr: {}", stderr(&o));
    assert!(stdout(&o).contains("value:   2"), "{}", stdout(&o));
}

#[test]
fn json_shape() {
    let (code, v, _) = json(&["eval", "2t e^(-t)", "--at", "t=1"]);
    assert_eq!(code, 0);
    assert_eq!(v["interpreted"], "2*t*exp(-t)");
    assert_eq!(v["latex"], "2 t e^{-t}");
    let value = v["value"].as_f64().expect("a number");
    approx::assert_relative_eq!(value, 2.0 / std::f64::consts::E, max_relative = 1e-15);
    // A value given as an expression.
    let (code, v, _) = json(&["eval", "sin(t)", "--at", "t=pi/2"]);
    assert_eq!(code, 0);
    assert_eq!(v["value"], 1.0);
}

#[test]
fn complex_values() {
    let (code, v, _) = json(&["eval", "sqrt(-4)"]);
    assert_eq!(code, 0);
    assert_eq!(v["value"]["re"], 0.0);
    assert_eq!(v["value"]["im"], 2.0);
    let o = oscillate(&["eval", "sqrt(-4)"]);
    assert!(stdout(&o).contains("value:   0 + 2i"), "{}", stdout(&o));
}

#[test]
fn values_beyond_a_double_are_finite_with_their_size() {
    // 1e400 and e^1000 are finite numbers, not ∞: their size is shown.
    let o = oscillate(&["eval", "1e400"]);
    assert!(
        stdout(&o).contains("value:   ≈ 1.00000×10^400 (finite, but too large for a double)"),
        "{}",
        stdout(&o)
    );
    let (code, v, _) = json(&["eval", "exp(1000)"]);
    assert_eq!(code, 0);
    assert_eq!(v["status"], "out_of_range");
    assert_eq!(v["value"]["negative"], false);
    let log10 = v["value"]["log10"].as_f64().expect("a number");
    approx::assert_relative_eq!(log10, 434.294_481_903_251_8, max_relative = 1e-14);
    // Rounding that carries the mantissa to 10 moves the exponent; an
    // exponent of millions shows the power alone (its mantissa's digits
    // are lost to the logarithm's precision).
    let o = oscillate(&["eval", "9.999999999e400"]);
    assert!(stdout(&o).contains("≈ 1.00000×10^401 ("), "{}", stdout(&o));
    let o = oscillate(&["eval", "9^9^9"]);
    assert!(
        stdout(&o).contains("value:   ≈ 10^369693099 ("),
        "{}",
        stdout(&o)
    );
    // A pole is still infinite.
    let (_, v, _) = json(&["eval", "1/0"]);
    assert_eq!(v["status"], "infinite");
    assert!(v["value"].is_null());
}

#[test]
fn stiff_products_evaluate() {
    let (code, v, _) = json(&["eval", "exp(-5000t)*cosh(5000t)", "--at", "t=1"]);
    assert_eq!(code, 0);
    assert_eq!(v["value"], 0.5);
}

#[test]
fn parse_errors_exit_2_with_a_diagnostic() {
    let (code, v, err) = json(&["eval", "2*sin(3t"]);
    assert_eq!(code, 2);
    assert_eq!(v["error"]["message"], "missing `)` for the `(` at column 6");
    assert_eq!(v["error"]["start"], 5);
    assert_eq!(v["error"]["end"], 6);
    assert!(
        err.contains("error: missing `)` for the `(` at column 6"),
        "{err}"
    );
    assert!(err.contains("  | 2*sin(3t\n  |      ^"), "{err}");
    // Text output: the same diagnostic, nothing on stdout.
    let o = oscillate(&["eval", "2*"]);
    assert_eq!(o.status.code(), Some(2));
    assert!(stdout(&o).is_empty());
    assert!(
        stderr(&o).contains("`*` needs something on both sides"),
        "{}",
        stderr(&o)
    );
}

#[test]
fn names_without_values_show_the_reading() {
    // Issue 10 §4: a reading is worth showing before values are given.
    let (code, v, _) = json(&["eval", "-t^2"]);
    assert_eq!(code, 0);
    assert_eq!(v["interpreted"], "-t^2");
    assert_eq!(v["unicode"], "−t²");
    assert_eq!(v["latex"], "-t^{2}");
    assert!(v["value"].is_null());
    assert_eq!(v["status"], "unevaluated");
    assert_eq!(v["unbound"], serde_json::json!(["t"]));
    assert!(v["mathml"].as_str().unwrap().starts_with("<math>"));
    // Some names bound, others not: still the reading, with the rest listed.
    let (code, v, _) = json(&["eval", "x0 cos(w t)", "--at", "t=1"]);
    assert_eq!(code, 0);
    assert_eq!(v["interpreted"], "x0*cos(w*t)");
    assert_eq!(v["unbound"], serde_json::json!(["w", "x0"]));
    assert!(v["value"].is_null());
    let o = oscillate(&["eval", "t^2"]);
    assert_eq!(o.status.code(), Some(0), "{}", stderr(&o));
    let out = stdout(&o);
    assert!(out.contains("read as: t²"), "{out}");
    assert!(out.contains("latex:   t^{2}"), "{out}");
    assert!(
        out.contains("value:   none: `t` left without a value (give values with --at t=1)"),
        "{out}"
    );
}

#[test]
fn an_answer_prefix_is_read_as_on_answers() {
    let (code, v, _) = json(&["eval", "x(t) = 2cos(t)"]);
    assert_eq!(code, 0);
    assert_eq!(v["interpreted"], "2*cos(t)");
    let (code, v, _) = json(&["eval", "x = 2cos(t)", "--at", "t=0"]);
    assert_eq!(code, 0);
    assert_eq!(v["value"], 2.0);
    // Any other equation is still an error, exit 2, with its caret.
    let (code, v, err) = json(&["eval", "2 = t"]);
    assert_eq!(code, 2);
    assert!(v["error"]["message"].is_string());
    assert!(err.contains('^'), "{err}");
}

#[test]
fn bad_values_exit_2() {
    let (code, v, _) = json(&["eval", "t", "--at", "t=(1"]);
    assert_eq!(code, 2);
    assert!(v["error"]["message"].is_string());
    let (code, _, _) = json(&["eval", "t", "--at", "t"]);
    assert_eq!(code, 2);
}

#[test]
fn warnings_go_to_stderr() {
    let o = oscillate(&["eval", "1/2t", "--at", "t=4"]);
    assert_eq!(o.status.code(), Some(0));
    assert!(stdout(&o).contains("value:   2"), "{}", stdout(&o));
    assert!(
        stderr(&o).contains("warning: `1/2t` is read as (1/2)·t"),
        "{}",
        stderr(&o)
    );
}

#[test]
fn help_exists() {
    let o = oscillate(&["eval", "--help"]);
    assert_eq!(o.status.code(), Some(0));
    let out = stdout(&o);
    assert!(out.contains("--at <NAME=VALUE>"), "{out}");
    assert!(out.contains("--format"), "{out}");
    let o = oscillate(&["eval"]);
    assert_eq!(
        o.status.code(),
        Some(2),
        "a missing expression is a usage error"
    );
}

/// eval evaluates at one point: a name given twice is refused, naming both
/// values, not silently the last.
#[test]
fn a_name_given_twice_with_at_is_refused() {
    let o = oscillate(&["eval", "2t", "--at", "t=1", "--at", "t=2"]);
    assert_eq!(o.status.code(), Some(2));
    assert!(
        stderr(&o).contains("--at t is given twice (`t=1` and `t=2`)"),
        "{}",
        stderr(&o)
    );
    assert!(stdout(&o).is_empty());
    // Distinct names are fine.
    let o = oscillate(&["eval", "a t", "--at", "t=2", "--at", "a=3"]);
    assert_eq!(o.status.code(), Some(0), "{}", stderr(&o));
}
