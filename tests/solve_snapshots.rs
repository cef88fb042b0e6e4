//! Snapshots of `solve` for the section's worked examples and problems, in every
//! renderer: text, LaTeX and Markdown. Read every change line by line against the
//! section (`../shared/section-8.5.md`) before accepting it.

use oscillate::ode::{solve_text, Solution};
use oscillate::render::{latex, markdown, text};

fn solved(equation: &str, x0: &str, v0: &str, params: &[(&str, &str)]) -> Solution {
    let params: Vec<(String, String)> = params
        .iter()
        .map(|(n, v)| (n.to_string(), v.to_string()))
        .collect();
    solve_text(equation, Some(x0), Some(v0), &params)
        .unwrap_or_else(|e| panic!("`{equation}`: {e}"))
}

/// Snapshots the text, the LaTeX and the Markdown of one example under `name`.
#[track_caller]
fn snapshot(name: &str, s: &Solution) {
    insta::assert_snapshot!(format!("{name}_text"), text::solution(s));
    insta::assert_snapshot!(format!("{name}_latex"), latex::solution(s, false));
    insta::assert_snapshot!(format!("{name}_markdown"), markdown::solution(s));
}

#[test]
fn undamped_k10_m5_x0_2() {
    snapshot("undamped", &solved("5x'' + 10x = 0", "2", "0", &[]));
}

#[test]
fn overdamped_c20() {
    snapshot(
        "overdamped",
        &solved("5x'' + 20x' + 10x = 0", "2", "0", &[]),
    );
}

#[test]
fn critically_damped_c_10_sqrt2() {
    snapshot(
        "critical",
        &solved("5x'' + 10*sqrt(2)*x' + 10x = 0", "2", "0", &[]),
    );
}

#[test]
fn underdamped_c5() {
    snapshot(
        "underdamped",
        &solved("5x'' + 5x' + 10x = 0", "2", "0", &[]),
    );
}

#[test]
fn pendulum_l1_alpha_0_1() {
    snapshot(
        "pendulum",
        &solved(
            "x'' = -(g/l)*sin(x)",
            "0.1",
            "0",
            &[("g", "9.8"), ("l", "1")],
        ),
    );
}

/// The pendulum in letters, in the section's notation (8.5.10)–(8.5.19): g/l kept
/// whole, no a², the roots ±√(g/l)·i, x = α·cos(√(g/l)·t) and T = 2π√(l/g).
#[test]
fn pendulum_in_the_sections_letters() {
    let s = solved("x'' = -(g/l)*sin(x)", "alpha", "0", &[]);
    snapshot("pendulum_letters", &s);
    let out = text::solution(&s);
    for line in [
        "Equation:  x′′ = −(g/l)·sin(x)",
        "Root s1:   −√(g/l)·i",
        "Root s2:   √(g/l)·i",
        "Solution:  x(t) = alpha·cos(√(g/l)·t)",
        "giving x′′ + (g/l)·x = 0 (8.5.12)",
        "gives s² + g/l = 0 (8.5.13)\n",
        "s² = −g/l gives s = ±√(g/l)·i\n",
        "with period T = 2·π·√(l/g) (8.5.19)",
        "Released from rest, x = x0·cos(√(g/l)·t) (8.5.18): x = alpha·cos(√(g/l)·t)",
    ] {
        assert!(out.contains(line), "{line}\n{out}");
    }
    for simplified in ["√g", "a²", "2·π/", "g·sin(x)/l"] {
        assert!(!out.contains(simplified), "{simplified}\n{out}");
    }
    // The same statements in LaTeX, with the constructs the other steps use.
    let tex = latex::solution(&s, false);
    for piece in [
        "x^{\\prime\\prime} = -\\left(\\frac{g}{l}\\right) \\sin\\left(x\\right)",
        "s = \\pm \\sqrt{\\frac{g}{l}}\\,i",
        "T = 2 \\pi \\sqrt{\\frac{l}{g}}",
    ] {
        assert!(tex.contains(piece), "{piece}\n{tex}");
    }
    // Typed linear, told it is the pendulum: the same notation.
    let linear = oscillate::ode::solve_text_as(
        "x'' + (g/l)*x = 0",
        Some("alpha"),
        Some("0"),
        &[],
        oscillate::ode::Model::Pendulum,
    )
    .unwrap();
    let out = text::solution(&linear);
    assert!(out.starts_with("Equation:  x′′ + (g/l)·x = 0\n"), "{out}");
    assert!(out.contains("with period T = 2·π·√(l/g) (8.5.19)"), "{out}");
}

/// The pendulum with numbers keeps them, after the section's g/l forms: g/l = 4.9,
/// T = 2π√(l/g) ≈ 2.838….
#[test]
fn pendulum_with_numbers() {
    let s = solved("x'' = -(9.8/2)*sin(x)", "0.1", "0", &[]);
    snapshot("pendulum_numbers", &s);
    let out = text::solution(&s);
    for line in [
        "Equation:  x′′ = −4.9·sin(x)",
        "is the linearised pendulum equation x′′ = −(g/l)·x, with g/l = 4.9",
        "gives s² + g/l = 0 (8.5.13): s² + 4.9 = 0",
        "with period T = 2·π·√(l/g) ≈ 2.83845379023 (8.5.19)",
    ] {
        assert!(out.contains(line), "{line}\n{out}");
    }
    // An exact g/l, an exact period.
    let out = text::solution(&solved("x'' + 4 sin(x) = 0", "1", "0", &[]));
    assert!(out.contains("T = 2·π·√(l/g) = π (8.5.19)"), "{out}");
}

#[test]
fn symbolic_mass_spring() {
    snapshot(
        "symbolic",
        &solved("m*x'' + c*x' + k*x = 0", "x0", "0", &[]),
    );
}

#[test]
fn underdamped_with_initial_velocity() {
    snapshot(
        "underdamped_v0",
        &solved("5x'' + 5x' + 10x = 0", "2", "-3", &[]),
    );
}
