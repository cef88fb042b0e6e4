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
