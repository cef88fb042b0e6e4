//! Every equation number a derivation cites, held against the section's own
//! numbering (`../shared/section-8.5.md`): which step of which example cites
//! what, and that the rendered text cites exactly those.

use oscillate::ode::citation::{self, Citation};
use oscillate::ode::steps::StepKind;
use oscillate::ode::{solve_text, Solution};
use oscillate::render::markup::citation_text;
use oscillate::render::prose::steps::paragraph;
use oscillate::render::text::markup;

fn solved(equation: &str, x0: &str, v0: &str, params: &[(&str, &str)]) -> Solution {
    let params: Vec<(String, String)> = params
        .iter()
        .map(|(n, v)| (n.to_string(), v.to_string()))
        .collect();
    solve_text(equation, Some(x0), Some(v0), &params).expect("solves")
}

fn name(kind: &StepKind) -> &'static str {
    match kind {
        StepKind::Nonlinear { .. } => "nonlinear",
        StepKind::Negate { .. } => "negate",
        StepKind::Linearise { .. } => "linearise",
        StepKind::Equation { .. } => "equation",
        StepKind::Reduce { .. } => "reduce",
        StepKind::Characteristic { .. } => "characteristic",
        StepKind::Roots { .. } => "roots",
        StepKind::Regime { .. } => "regime",
        StepKind::General { .. } => "general",
        StepKind::Constants { .. } => "constants",
        StepKind::Particular { .. } => "particular",
        StepKind::Rewritten { .. } => "rewritten",
        StepKind::AmplitudePhase { .. } => "amplitude_phase",
        StepKind::NeedInitialValues => "need_initial_values",
        StepKind::Case { .. } => "case",
    }
}

/// The steps of `s` cite exactly `table` (step name, citations), in order,
/// and each step's text shows its citations and no others.
#[track_caller]
fn cites(s: &Solution, table: &[(&str, &[Citation])]) {
    let steps = s.steps();
    let found: Vec<(&str, Vec<Citation>)> = steps
        .iter()
        .map(|st| (name(&st.kind), st.cites.clone()))
        .collect();
    let expected: Vec<(&str, Vec<Citation>)> =
        table.iter().map(|(n, c)| (*n, c.to_vec())).collect();
    assert_eq!(found, expected);
    for st in &steps {
        let text = markup(&paragraph(st).body);
        let shown = text.matches("(8.5.").count();
        assert_eq!(shown, st.cites.len(), "{text}");
        for c in &st.cites {
            assert!(text.contains(&citation_text(c)), "{text}");
        }
    }
}

#[test]
fn the_overdamped_example_cites_the_damped_equations() {
    use citation::*;
    let s = solved("5x'' + 20x' + 10x = 0", "2", "0", &[]);
    cites(
        &s,
        &[
            ("equation", &[DAMPED]),
            ("reduce", &[DIVIDED_BY_M, REDUCED_FORM]),
            ("characteristic", &[CHARACTERISTIC]),
            ("roots", &[ROOTS]),
            ("regime", &[]),
            ("general", &[OVERDAMPED_GENERAL]),
            ("constants", &[]),
            ("particular", &[OVERDAMPED_SOLUTION]),
        ],
    );
}

#[test]
fn the_critical_and_underdamped_examples_cite_their_closed_forms() {
    use citation::*;
    let s = solved("5x'' + 10*sqrt(2)*x' + 10x = 0", "2", "0", &[]);
    cites(
        &s,
        &[
            ("equation", &[DAMPED]),
            ("reduce", &[DIVIDED_BY_M, REDUCED_FORM]),
            ("characteristic", &[CHARACTERISTIC]),
            ("roots", &[ROOTS]),
            ("regime", &[]),
            ("general", &[]),
            ("constants", &[]),
            ("particular", &[CRITICAL_SOLUTION]),
        ],
    );
    let s = solved("5x'' + 5x' + 10x = 0", "2", "0", &[]);
    cites(
        &s,
        &[
            ("equation", &[DAMPED]),
            ("reduce", &[DIVIDED_BY_M, REDUCED_FORM]),
            ("characteristic", &[CHARACTERISTIC]),
            ("roots", &[ROOTS, COMPLEX_ROOTS]),
            ("regime", &[]),
            ("general", &[UNDERDAMPED_GENERAL]),
            ("constants", &[]),
            ("particular", &[UNDERDAMPED_SOLUTION]),
            ("amplitude_phase", &[PHASE, AMPLITUDE_PHASE]),
        ],
    );
}

#[test]
fn the_spring_cites_its_own_period_and_the_pendulum_its_own() {
    use citation::*;
    let s = solved("5x'' + 10x = 0", "2", "0", &[]);
    cites(
        &s,
        &[
            ("equation", &[]),
            ("reduce", &[SPRING]),
            ("characteristic", &[]),
            ("roots", &[]),
            ("regime", &[SPRING_PERIOD]),
            ("general", &[]),
            ("constants", &[]),
            ("particular", &[SPRING_SOLUTION]),
        ],
    );
    // The pendulum starts from (8.5.10), linearises with sin x = x + o(x)
    // (8.5.11) to reach (8.5.12), writes g/l as the section does (no a², no
    // reduce step), and its period is (8.5.19), not the spring's (8.5.26).
    let s = solved(
        "x'' = -(g/l)*sin(x)",
        "0.1",
        "0",
        &[("g", "9.8"), ("l", "1")],
    );
    cites(
        &s,
        &[
            ("nonlinear", &[PENDULUM]),
            ("linearise", &[SMALL_ANGLE, LINEARISED_PENDULUM]),
            ("equation", &[]),
            ("characteristic", &[PENDULUM_CHARACTERISTIC]),
            ("roots", &[]),
            ("regime", &[PENDULUM_PERIOD]),
            ("general", &[]),
            ("constants", &[]),
            ("particular", &[PENDULUM_SOLUTION]),
        ],
    );
}

#[test]
fn citations_are_the_sections_numbers() {
    // The table of ../shared/section-8.5.md.
    use citation::*;
    let table: &[(Citation, &str)] = &[
        (PENDULUM, "(8.5.10)"),
        (SMALL_ANGLE, "(8.5.11)"),
        (LINEARISED_PENDULUM, "(8.5.12)"),
        (PENDULUM_CHARACTERISTIC, "(8.5.13)"),
        (PENDULUM_SOLUTION, "(8.5.18)"),
        (PENDULUM_PERIOD, "(8.5.19)"),
        (SPRING, "(8.5.24)"),
        (SPRING_SOLUTION, "(8.5.25)"),
        (SPRING_PERIOD, "(8.5.26)"),
        (DAMPED, "(8.5.28)"),
        (DIVIDED_BY_M, "(8.5.29)"),
        (REDUCED_FORM, "(8.5.30)"),
        (CHARACTERISTIC, "(8.5.31)"),
        (ROOTS, "(8.5.32–33)"),
        (OVERDAMPED_GENERAL, "(8.5.34)"),
        (OVERDAMPED_SOLUTION, "(8.5.36)"),
        (CRITICAL_SOLUTION, "(8.5.41–42)"),
        (COMPLEX_ROOTS, "(8.5.43–44)"),
        (UNDERDAMPED_GENERAL, "(8.5.45)"),
        (UNDERDAMPED_SOLUTION, "(8.5.47)"),
        (PHASE, "(8.5.48)"),
        (AMPLITUDE_PHASE, "(8.5.50)"),
    ];
    for (c, text) in table {
        assert_eq!(citation_text(c), *text);
    }
}
