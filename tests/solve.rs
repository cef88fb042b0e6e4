//! `oscillate::ode`: reading equations, errors, linearisation, exact roots against the
//! companion matrix, regimes, accuracy against a 60-digit table, and the closed form
//! against its ODE and a numerical integration (proptest).

use std::collections::BTreeMap;

use approx::{assert_abs_diff_eq, assert_relative_eq};
use nalgebra::Matrix2;
use oscillate::numeric::integrate::{integrate, Tolerances};
use oscillate::ode::steps::StepKind;
use oscillate::ode::{citation, solve_text, Motion, Note, OdeError, Regime, Solution, SolveError};
use oscillate::render::json::solution as json;
use oscillate::symbolic::diff::differentiate;
use oscillate::symbolic::eval::eval_real;
use oscillate::symbolic::print::ascii;
use oscillate::symbolic::Expr;
use proptest::prelude::*;

// ---------------------------------------------------------------------------------------
// Helpers
// ---------------------------------------------------------------------------------------

fn params(items: &[(&str, &str)]) -> Vec<(String, String)> {
    items
        .iter()
        .map(|(n, v)| (n.to_string(), v.to_string()))
        .collect()
}

/// Solves, failing the test with the error if it does not.
#[track_caller]
fn solved(equation: &str, x0: Option<&str>, v0: Option<&str>, ps: &[(&str, &str)]) -> Solution {
    match solve_text(equation, x0, v0, &params(ps)) {
        Ok(s) => s,
        Err(e) => panic!("`{equation}` did not solve: {e}"),
    }
}

/// The equation reads as m x'' + c x' + k x = 0 with these coefficients (ASCII).
#[track_caller]
fn check_form(equation: &str, m: &str, c: &str, k: &str) {
    check_form_with(equation, &[], m, c, k);
}

#[track_caller]
fn check_form_with(equation: &str, ps: &[(&str, &str)], m: &str, c: &str, k: &str) {
    let s = solved(equation, None, None, ps);
    assert_eq!(
        [ascii(&s.form.m), ascii(&s.form.c), ascii(&s.form.k)],
        [m, c, k],
        "coefficients of `{equation}`"
    );
}

/// The equation is solved for the named unknown function with this characteristic equation.
#[track_caller]
fn check_characteristic(equation: &str, dependent: &str, characteristic: &str) {
    let s = solved(equation, None, None, &[]);
    assert_eq!(s.form.dependent, dependent, "unknown of `{equation}`");
    assert_eq!(json(&s)["characteristic"], characteristic, "`{equation}`");
}

/// The equation fails with an [`OdeError`], returned for matching.
#[track_caller]
fn ode_error(equation: &str) -> OdeError {
    match solve_text(equation, None, None, &[]) {
        Err(SolveError::Ode(e)) => e,
        Err(other) => panic!("`{equation}` failed to parse instead: {other}"),
        Ok(s) => panic!("`{equation}` solved, as {:?}", s.regime),
    }
}

/// The exact roots as printed in JSON (`-2 - sqrt(2)`).
#[track_caller]
fn check_roots(equation: &str, ps: &[(&str, &str)], expected: [&str; 2]) {
    let s = solved(equation, None, None, ps);
    let j = json(&s);
    let roots = j["roots"].as_array().expect("decided roots");
    assert_eq!(roots.len(), 2);
    let exact: Vec<&str> = roots.iter().map(|r| r["exact"].as_str().unwrap()).collect();
    assert_eq!(exact, expected, "roots of `{equation}`");
    check_against_companion(&s);
}

/// The roots' numeric values (and the values of their exact forms) equal the eigenvalues
/// of the companion matrix [[0, 1], [−a², −2b]] of x'' + 2b x' + a² x = 0.
#[track_caller]
fn check_against_companion(s: &Solution) {
    let b = eval_real(&s.q.b, &BTreeMap::new()).unwrap();
    let a2 = eval_real(&s.q.a2, &BTreeMap::new()).unwrap();
    let companion = Matrix2::new(0.0, 1.0, -a2, -2.0 * b);
    let mut eigen: Vec<(f64, f64)> = companion
        .complex_eigenvalues()
        .iter()
        .map(|z| (z.re, z.im))
        .collect();
    eigen.sort_by(|p, q| p.partial_cmp(q).unwrap());
    let roots = s.roots.as_ref().expect("decided roots");
    let mut values: Vec<(f64, f64)> = roots
        .iter()
        .map(|r| {
            let z = r.value.expect("numeric root");
            (z.re, z.im)
        })
        .collect();
    values.sort_by(|p, q| p.partial_cmp(q).unwrap());
    let size = (2.0 * b).abs().max(a2.abs().sqrt()).max(1.0);
    for ((re, im), (ere, eim)) in values.iter().zip(&eigen) {
        // A double root is ill-conditioned for an eigenvalue solver (error ~ √ε).
        assert_abs_diff_eq!(*re, *ere, epsilon = 1e-7 * size);
        assert_abs_diff_eq!(*im, *eim, epsilon = 1e-7 * size);
    }
    // The characteristic polynomial vanishes at each root, as evaluated from its exact form.
    for r in roots {
        let re = eval_real(&r.re, &BTreeMap::new()).unwrap();
        let im = eval_real(&r.im, &BTreeMap::new()).unwrap();
        let z = num_complex::Complex64::new(re, im);
        let p = z * z + 2.0 * b * z + a2;
        assert_abs_diff_eq!(p.norm(), 0.0, epsilon = 1e-12 * size * size);
        let v = r.value.unwrap();
        assert_relative_eq!(v.re, re, max_relative = 1e-14, epsilon = 1e-15 * size);
        assert_relative_eq!(v.im, im, max_relative = 1e-14, epsilon = 1e-15 * size);
    }
}

#[track_caller]
fn check_regime(equation: &str, ps: &[(&str, &str)], regime: Regime) {
    let s = solved(equation, None, None, ps);
    assert_eq!(s.regime, Some(regime), "regime of `{equation}` with {ps:?}");
}

fn bindings(t: f64) -> BTreeMap<String, f64> {
    BTreeMap::from([("t".to_string(), t)])
}

fn at(e: &Expr, t: f64) -> f64 {
    eval_real(e, &bindings(t)).unwrap_or_else(|err| panic!("{} at t = {t}: {err}", ascii(e)))
}

// ---------------------------------------------------------------------------------------
// Reading every spelling of the issue
// ---------------------------------------------------------------------------------------

#[test]
fn spellings_read_as_m_c_k() {
    check_form("5x'' + 20x' + 10x = 0", "5", "20", "10");
    check_form("5*x'' + 20*x' + 10*x = 0", "5", "20", "10");
    check_form("5ẍ + 20ẋ + 10x = 0", "5", "20", "10");
    check_form("ẍ + bẋ + a²x = 0", "1", "b", "a^2");
    check_form("m*x'' + c*x' + k*x = 0", "m", "c", "k");
    check_form("5 x'' = -20 x' - 10 x", "5", "20", "10");
    check_form("L q'' + R q' + q/C = 0", "L", "R", "1/C");
    check_form("d^2x/dt^2 + 4 dx/dt + 2x = 0", "1", "4", "2");
    check_form("1*x'' + 4*x' + 4*x = 0", "1", "4", "4");
    check_form("x'' + 4x = 0", "1", "0", "4");
    check_form("3x'' + 12x = 0", "3", "0", "12");
    check_form("x'' + x' + x = x' - 2x", "1", "0", "3");
    // With x'' on the right, the sides are read the other way round: m, c, k
    // are the physical constants, not their negatives.
    check_form("0 = 2x'' + x", "2", "0", "1");
    check_form("0 = x'' + 4x' + 3x", "1", "4", "3");
    check_form("-x'' - 4x' - 3x = 0", "1", "4", "3");
    check_form("0 = -2x'' + x", "2", "0", "-1");
    check_form("-m*x'' = c*x' + k*x", "m", "c", "k");
}

#[test]
fn spellings_have_their_characteristic_equation() {
    check_characteristic("d^2x/dt^2 + 4 dx/dt + 2x = 0", "x", "s^2 + 4*s + 2 = 0");
    check_characteristic("5x'' + 20x' + 10x = 0", "x", "s^2 + 4*s + 2 = 0");
    check_characteristic("5 x'' = -20 x' - 10 x", "x", "s^2 + 4*s + 2 = 0");
    check_characteristic("1*x'' + 4*x' + 4*x = 0", "x", "s^2 + 4*s + 4 = 0");
    check_characteristic("x'' + 4x = 0", "x", "s^2 + 4 = 0");
    check_characteristic("L q'' + R q' + q/C = 0", "q", "s^2 + R*s/L + 1/(C*L) = 0");
    check_characteristic("ẍ + bẋ + a²x = 0", "x", "s^2 + b*s + a^2 = 0");
}

#[test]
fn unit_coefficients_are_not_printed() {
    // b = 1 and b = −1 give `s` and `-s`, not `1*s`.
    check_characteristic("5x'' + 5x' + 10x = 0", "x", "s^2 + s + 2 = 0");
    check_characteristic("x'' - x' + x = 0", "x", "s^2 - s + 1 = 0");
    check_characteristic("2x'' - 6x' + 4x = 0", "x", "s^2 - 3*s + 2 = 0");
}

#[test]
fn coefficients_decimal_fraction_and_surd() {
    check_form("2.5x'' + 0.1x' + 10x = 0", "2.5", "0.1", "10");
    check_form("(1/2)x'' + (3/4)x' + 2x = 0", "1/2", "3/4", "2");
    check_form("5x'' + sqrt(200)x' + 10x = 0", "5", "10*sqrt(2)", "10");
    // The section's b = c/(2m), half the coefficient of x' once divided by m.
    let s = solved("(1/2)x'' + (3/4)x' + 2x = 0", None, None, &[]);
    assert_eq!(
        [ascii(&s.q.two_b), ascii(&s.q.b), ascii(&s.q.a2)],
        ["3/2", "3/4", "4"]
    );
    let s = solved("2.5x'' + 0.1x' + 10x = 0", None, None, &[]);
    assert_eq!([ascii(&s.q.b), ascii(&s.q.a2)], ["0.02", "4"]);
}

#[test]
fn params_substitute_values_for_letters() {
    check_form_with(
        "m*x'' + c*x' + k*x = 0",
        &[("m", "5"), ("c", "20"), ("k", "10")],
        "5",
        "20",
        "10",
    );
    check_form_with(
        "m*x'' + c*x' + k*x = 0",
        &[("m", "5"), ("k", "10")],
        "5",
        "c",
        "10",
    );
    check_form_with(
        "m*x'' + c*x' + k*x = 0",
        &[("c", "sqrt(200)"), ("m", "5"), ("k", "10")],
        "5",
        "10*sqrt(2)",
        "10",
    );
    check_form_with("x'' + c*x' + x = 0", &[("c", "-1")], "1", "-1", "1");
    // A parameter may itself be an expression in other letters.
    check_form_with("x'' + c*x' + k*x = 0", &[("c", "2*w")], "1", "2*w", "k");
    let s = solved(
        "m*x'' + c*x' + k*x = 0",
        Some("2"),
        Some("0"),
        &[("m", "5"), ("c", "20"), ("k", "10")],
    );
    assert_eq!(s.regime, Some(Regime::Overdamped));
    assert!(s.particular.is_some());
}

// ---------------------------------------------------------------------------------------
// Errors, matched by variant with the offending term
// ---------------------------------------------------------------------------------------

#[test]
fn nonlinear_terms_are_named() {
    assert_eq!(
        ode_error("x'' + x^2 = 0"),
        OdeError::Nonlinear { term: "x^2".into() }
    );
    assert_eq!(
        ode_error("x'' + x*x' + x = 0"),
        OdeError::Nonlinear {
            term: "x*x'".into()
        }
    );
    assert_eq!(
        ode_error("x'' + sin(x') + x = 0"),
        OdeError::Nonlinear {
            term: "sin(x')".into()
        }
    );
    assert_eq!(
        ode_error("x'' + x*sin(x) = 0"),
        OdeError::Nonlinear {
            term: "x*sin(x)".into()
        }
    );
    assert_eq!(
        ode_error("x'' + cos(x) = 0"),
        OdeError::NotLinearisable {
            term: "cos(x)".into(),
            value: "1".into()
        }
    );
}

#[test]
fn time_dependent_coefficients_are_named() {
    assert_eq!(
        ode_error("x'' + t*x' + x = 0"),
        OdeError::TimeDependentCoefficient {
            term: "t".into(),
            of: "x'".into()
        }
    );
    assert_eq!(
        ode_error("x'' + t^2 x = 0"),
        OdeError::TimeDependentCoefficient {
            term: "t^2".into(),
            of: "x".into()
        }
    );
    assert_eq!(
        ode_error("t q'' + q = 0"),
        OdeError::TimeDependentCoefficient {
            term: "t".into(),
            of: "q''".into()
        }
    );
}

#[test]
fn orders_other_than_two_are_refused() {
    assert_eq!(
        ode_error("x''' + x = 0"),
        OdeError::HigherDerivative {
            order: 3,
            term: "x'''".into(),
            name: "x".into()
        }
    );
    assert!(matches!(
        ode_error("x'''' + x'' + x = 0"),
        OdeError::HigherDerivative { order: 4, ref term, .. } if term == "x''''"
    ));
    assert_eq!(
        ode_error("x' + x = 0"),
        OdeError::NoSecondDerivative { name: "x".into() }
    );
    // x'' cancelling between the sides leaves no second derivative either.
    assert_eq!(
        ode_error("x'' + x' = x'' - x"),
        OdeError::NoSecondDerivative { name: "x".into() }
    );
}

#[test]
fn forcing_is_refused_naming_the_term() {
    assert!(matches!(
        ode_error("x'' + x = sin(t)"),
        OdeError::Forcing { ref term } if term.contains("sin(t)")
    ));
    assert!(matches!(
        ode_error("x'' + x = 1"),
        OdeError::Forcing { ref term } if term.contains('1')
    ));
    assert!(matches!(
        ode_error("x'' + x + 3 = 0"),
        OdeError::Forcing { ref term } if term == "3"
    ));
}

#[test]
fn two_unknowns_are_refused() {
    assert_eq!(
        ode_error("x'' + y' + x = 0"),
        OdeError::TwoUnknowns {
            names: vec!["x".into(), "y".into()]
        }
    );
    assert_eq!(
        ode_error("x'' = y''"),
        OdeError::TwoUnknowns {
            names: vec!["x".into(), "y".into()]
        }
    );
}

#[test]
fn parse_errors_say_which_input() {
    for (eq, x0, what) in [
        ("x'' + = 0", None, "the equation"),
        ("x'' + x = 0", Some("2 +"), "--x0"),
    ] {
        match solve_text(eq, x0, Some("0"), &[]) {
            Err(SolveError::Parse { what: w, .. }) => assert_eq!(w, what),
            other => panic!("{eq}: {other:?}"),
        }
    }
    match solve_text("x'' + c x = 0", None, None, &params(&[("c", "(")])) {
        Err(SolveError::Parse { what, .. }) => assert_eq!(what, "--param c"),
        other => panic!("{other:?}"),
    }
}

// ---------------------------------------------------------------------------------------
// The pendulum: linearised, citing (8.5.12)
// ---------------------------------------------------------------------------------------

#[track_caller]
fn check_pendulum(equation: &str, dependent: &str) {
    let s = solved(equation, None, None, &[]);
    assert_eq!(s.form.dependent, dependent);
    assert_eq!(s.form.linearised.len(), 1, "one term linearised");
    assert_eq!(ascii(&s.q.a2), "g/l");
    assert!(s.q.b.is_zero());
    assert_eq!(s.damping_regime(), Some(Regime::Undamped));
    let steps = s.steps();
    // The derivation starts from the pendulum equation (8.5.10), linearises
    // with sin x = x + o(x) (8.5.11) to reach (8.5.12), and only then names
    // m, c and k.
    assert!(matches!(steps[0].kind, StepKind::Nonlinear { .. }));
    assert_eq!(steps[0].cites, [citation::PENDULUM]);
    assert!(matches!(steps[1].kind, StepKind::Linearise { .. }));
    assert_eq!(
        steps[1].cites,
        [citation::SMALL_ANGLE, citation::LINEARISED_PENDULUM]
    );
    assert!(matches!(steps[2].kind, StepKind::Equation { .. }));
    assert!(s.notes.contains(&Note::Linearised));
}

#[test]
fn pendulum_is_linearised() {
    check_pendulum("x'' = -(g/l)*sin(x)", "x");
    check_pendulum("θ'' + (g/l) sin θ = 0", "θ");
    check_pendulum("x'' + (g/l)*sin(x) = 0", "x");
}

#[test]
fn pendulum_with_values_is_the_small_angle_cosine() {
    let s = solved(
        "x'' = -(g/l)*sin(x)",
        Some("0.1"),
        Some("0"),
        &[("g", "9.8"), ("l", "1")],
    );
    assert_eq!(s.damping_regime(), Some(Regime::Undamped));
    let p = s.particular.as_ref().unwrap();
    for t in [0.0, 0.5, 2.0, 10.0] {
        assert_relative_eq!(
            at(p, t),
            0.1 * (9.8f64.sqrt() * t).cos(),
            epsilon = 1e-14,
            max_relative = 1e-13
        );
    }
    // The equation as shown carries no `/1` left over from l = 1.
    assert!(!json(&s)["equation"].as_str().unwrap().contains("/1"));
}

#[test]
fn other_functions_vanishing_at_zero_are_linearised() {
    // tan x ≈ x, sinh(2x) ≈ 2x.
    let s = solved("x'' + 4 tan(x) = 0", None, None, &[]);
    assert_eq!(ascii(&s.q.a2), "4");
    let s = solved("x'' + x' + sinh(2x) = 0", None, None, &[]);
    assert_eq!(ascii(&s.q.a2), "2");
    assert_eq!(s.damping_regime(), Some(Regime::Underdamped));
    // e^x − 1 vanishes at 0 as a whole: its terms are linearised together.
    let s = solved("x'' + e^x - 1 = 0", None, None, &[]);
    assert_eq!(ascii(&s.q.a2), "1");
}

// ---------------------------------------------------------------------------------------
// Exact roots against the companion matrix
// ---------------------------------------------------------------------------------------

#[test]
fn exact_roots() {
    check_roots(
        "5x'' + 20x' + 10x = 0",
        &[],
        ["-2 - sqrt(2)", "-2 + sqrt(2)"],
    );
    check_roots(
        "d^2x/dt^2 + 4 dx/dt + 2x = 0",
        &[],
        ["-2 - sqrt(2)", "-2 + sqrt(2)"],
    );
    check_roots(
        "5x'' + 5x' + 10x = 0",
        &[],
        ["-1/2 - (sqrt(7)/2)*i", "-1/2 + (sqrt(7)/2)*i"],
    );
    check_roots(
        "m*x'' + c*x' + k*x = 0",
        &[("m", "5"), ("c", "sqrt(200)"), ("k", "10")],
        ["-sqrt(2)", "-sqrt(2)"],
    );
    check_roots("5x'' + 10x = 0", &[], ["-sqrt(2)*i", "sqrt(2)*i"]);
    check_roots("x'' + 4x = 0", &[], ["-2*i", "2*i"]);
    check_roots("x'' + x = 0", &[], ["-i", "i"]);
    check_roots("1*x'' + 4*x' + 4*x = 0", &[], ["-2", "-2"]);
    check_roots("x'' + 3x' + 2x = 0", &[], ["-2", "-1"]);
    check_roots("x'' - 2x' + 5x = 0", &[], ["1 - 2*i", "1 + 2*i"]);
    check_roots("x'' + 2x' - 3x = 0", &[], ["-3", "1"]);
    check_roots(
        "(1/2)x'' + (3/4)x' + 2x = 0",
        &[],
        ["-3/4 - (sqrt(55)/4)*i", "-3/4 + (sqrt(55)/4)*i"],
    );
}

#[test]
fn stiff_roots_are_accurate() {
    // s² + 10000 s + 1: the slow root −5000 + √(25·10⁶ − 1) cancels in the textbook
    // formula; the value must still be right to full precision.
    let s = solved("x'' + 10000x' + x = 0", None, None, &[]);
    check_against_companion(&s);
    let [slow, fast] = {
        let r = s.roots.as_ref().unwrap();
        let mut v = [r[0].value.unwrap().re, r[1].value.unwrap().re];
        v.sort_by(|a, b| b.partial_cmp(a).unwrap());
        v
    };
    // Product of the roots is a² = 1, sum is −b.
    assert_relative_eq!(slow * fast, 1.0, max_relative = 1e-15);
    assert_relative_eq!(slow, -1.000_000_010_000_000_2e-4, max_relative = 1e-15);
}

// ---------------------------------------------------------------------------------------
// Regimes
// ---------------------------------------------------------------------------------------

#[test]
fn regimes_of_the_section() {
    check_regime("5x'' + 10x = 0", &[], Regime::Undamped);
    // b² past the doubles (b > 1.3e154): decided exactly, not taken for the
    // boundary because b² − a² and b² both overflow to ∞.
    check_regime("x'' + 1e155x' + x = 0", &[], Regime::Overdamped);
    check_regime("1e-155x'' + x' + x = 0", &[], Regime::Overdamped);
    // And its roots in floating point are −1e155 and −1e−155, not ∞ and 0.
    let s = solved("x'' + 1e155x' + x = 0", None, None, &[]);
    let [r1, r2] = s.roots.unwrap().map(|r| r.value.unwrap());
    assert_relative_eq!(r1.re, -1e155, max_relative = 1e-12);
    assert_relative_eq!(r2.re, -1e-155, max_relative = 1e-12);
    check_regime("1e-155x'' + x' + 1e155x = 0", &[], Regime::Underdamped);
    check_regime(
        "1e-155x'' + 2x' + 1e155x = 0",
        &[],
        Regime::CriticallyDamped,
    );
    check_regime("5x'' + 20x' + 10x = 0", &[], Regime::Overdamped);
    check_regime(
        "5x'' + sqrt(200)x' + 10x = 0",
        &[],
        Regime::CriticallyDamped,
    );
    check_regime(
        "5x'' + 10*sqrt(2)x' + 10x = 0",
        &[],
        Regime::CriticallyDamped,
    );
    check_regime("5x'' + 5x' + 10x = 0", &[], Regime::Underdamped);
    // Problem 3: k = 10, m = 10, c = 0, 5, 10, 20, 25, 30.
    let eq = "10x'' + c x' + 10x = 0";
    check_regime(eq, &[("c", "0")], Regime::Undamped);
    check_regime(eq, &[("c", "5")], Regime::Underdamped);
    check_regime(eq, &[("c", "10")], Regime::Underdamped);
    check_regime(eq, &[("c", "20")], Regime::CriticallyDamped);
    check_regime(eq, &[("c", "25")], Regime::Overdamped);
    check_regime(eq, &[("c", "30")], Regime::Overdamped);
    // Problem 4: m = 10, c = 20, k = 2, 5, 10, 15.
    let eq = "10x'' + 20x' + k x = 0";
    check_regime(eq, &[("k", "2")], Regime::Overdamped);
    check_regime(eq, &[("k", "5")], Regime::Overdamped);
    check_regime(eq, &[("k", "10")], Regime::CriticallyDamped);
    check_regime(eq, &[("k", "15")], Regime::Underdamped);
}

#[test]
fn decimal_at_the_boundary_is_critical_with_a_note() {
    let s = solved("5x'' + 14.142135623730951x' + 10x = 0", None, None, &[]);
    assert_eq!(s.damping_regime(), Some(Regime::CriticallyDamped));
    assert!(
        s.notes
            .iter()
            .any(|n| matches!(n, Note::NearCritical { .. })),
        "{:?}",
        s.notes
    );
    let roots = s.roots.as_ref().unwrap();
    assert_eq!(roots[0], roots[1], "a double root, twice");
    // The regime step does not claim an equality the numbers as typed miss.
    let text = oscillate::render::text::solution(&s);
    assert!(text.contains("c² ≈ 4·m·k"), "{text}");
    assert!(!text.contains("c² = 4·m·k"), "{text}");
    // Just off the tolerance, decimals are decided as they are.
    check_regime("5x'' + 14.1421x' + 10x = 0", &[], Regime::Underdamped);
    check_regime("5x'' + 14.1422x' + 10x = 0", &[], Regime::Overdamped);
    // An exact near-miss is never rounded to critical.
    check_regime(
        "5x'' + (14142135623730951/10^15)x' + 10x = 0",
        &[],
        Regime::Overdamped,
    );
    let exact = solved("5x'' + sqrt(200)x' + 10x = 0", None, None, &[]);
    assert!(exact.notes.is_empty(), "{:?}", exact.notes);
}

#[test]
fn symbolic_regime_depends_with_conditions_in_the_users_letters() {
    let s = solved("m*x'' + c*x' + k*x = 0", None, None, &[]);
    assert_eq!(s.regime, None);
    assert!(s.roots.is_none());
    let j = json(&s);
    assert_eq!(j["regime"], "depends");
    let cases: Vec<(String, String)> = j["cases"]
        .as_array()
        .unwrap()
        .iter()
        .map(|c| {
            (
                c["condition"].as_str().unwrap().to_string(),
                c["regime"].as_str().unwrap().to_string(),
            )
        })
        .collect();
    assert_eq!(
        cases,
        [
            ("c^2 > 4*k*m", "overdamped"),
            ("c^2 = 4*k*m", "critically_damped"),
            // c = 0 is its own case, so underdamped is 0 < c² < 4km: no overlap.
            ("0 < c^2 < 4*k*m", "underdamped"),
            ("c = 0", "undamped"),
        ]
        .map(|(a, b)| (a.to_string(), b.to_string()))
    );
    // Typed in the section's own letters, the conditions are the section's.
    let j = json(&solved("x'' + 2b x' + a^2 x = 0", None, None, &[]));
    let conditions: Vec<&str> = j["cases"]
        .as_array()
        .unwrap()
        .iter()
        .map(|c| c["condition"].as_str().unwrap())
        .collect();
    assert_eq!(conditions, ["b^2 > a^2", "b = a", "0 < b^2 < a^2", "b = 0"]);
    // Other letters: the condition is in them.
    let j = json(&solved("L q'' + R q' + q/C = 0", None, None, &[]));
    assert_eq!(j["cases"][0]["condition"], "R^2 > 4*L/C");
    // Only c symbolic: c² against the number 4mk.
    let j = json(&solved(
        "m*x'' + c*x' + k*x = 0",
        None,
        None,
        &[("m", "5"), ("k", "10")],
    ));
    assert_eq!(j["cases"][0]["condition"], "c^2 > 200");
    // Symbolic spring, fixed damping: no `c = 0` case.
    let s = solved("x'' + 2x' + k x = 0", None, None, &[]);
    assert_eq!(s.cases.len(), 3);
}

#[test]
fn symbolic_cases_have_solutions_that_satisfy_the_equation() {
    // Each case's particular solution, with values for the letters that satisfy its
    // condition, solves the ODE with the initial values.
    let s = solved("m*x'' + c*x' + k*x = 0", Some("x0"), Some("v0"), &[]);
    for (case, c) in s.cases.iter().zip([30.0, 20.0, 5.0, 0.0]) {
        let p = case.particular.as_ref().expect("particular solution");
        let env = |t: f64| {
            BTreeMap::from([
                ("t".to_string(), t),
                ("m".to_string(), 5.0),
                ("k".to_string(), 20.0),
                ("c".to_string(), c),
                ("x0".to_string(), 2.0),
                ("v0".to_string(), -1.0),
            ])
        };
        let v = differentiate(p, "t", "t");
        let a = differentiate(&v, "t", "t");
        let ev = |e: &Expr, t: f64| eval_real(e, &env(t)).unwrap();
        assert_relative_eq!(ev(p, 0.0), 2.0, max_relative = 1e-12);
        assert_relative_eq!(ev(&v, 0.0), -1.0, max_relative = 1e-12);
        for t in [0.3, 1.0, 2.0] {
            let terms = [5.0 * ev(&a, t), c * ev(&v, t), 20.0 * ev(p, t)];
            let residual: f64 = terms.iter().sum();
            let size: f64 = terms.iter().map(|x| x.abs()).sum();
            assert!(
                residual.abs() <= 1e-9 * size,
                "{:?}: residual {residual} of {size}",
                case.regime
            );
        }
    }
}

#[test]
fn not_a_damped_oscillator_is_said_and_still_solved() {
    let s = solved("x'' - 2x' + 5x = 0", Some("1"), Some("0"), &[]);
    assert!(!s.oscillator);
    assert_eq!(s.motion, Some(Motion::GrowingOscillation));
    assert_eq!(s.damping_regime(), None);
    assert!(s
        .notes
        .contains(&Note::NotAnOscillator(Motion::GrowingOscillation)));
    assert!(s.particular.is_some());
    let s = solved("x'' + 2x' - 3x = 0", Some("1"), Some("0"), &[]);
    assert!(!s.oscillator);
    assert_eq!(s.motion, Some(Motion::Divergence));
    let p = s.particular.unwrap();
    assert_relative_eq!(
        at(&p, 1.0),
        (-3.0f64).exp() / 4.0 + 3.0 * 1.0f64.exp() / 4.0,
        max_relative = 1e-14
    );
    // a² = 0: s² + s = 0, a drift to a constant.
    let s = solved("x'' + x' = 0", Some("1"), Some("1"), &[]);
    assert!(!s.oscillator);
    assert_eq!(s.motion, Some(Motion::ComesToRest));
    let p = s.particular.unwrap();
    assert_relative_eq!(at(&p, 3.0), 2.0 - (-3.0f64).exp(), max_relative = 1e-14);
    let s = solved("x'' + 4x' + 4x = 0", None, None, &[]);
    assert!(s.oscillator);
}

#[test]
fn general_solution_without_initial_values() {
    let s = solved("5x'' + 20x' + 10x = 0", None, None, &[]);
    assert!(s.particular.is_none());
    assert!(s.constants.is_none());
    let general = ascii(&s.general);
    assert!(
        general.contains("C1") && general.contains("C2"),
        "{general}"
    );
    // Only one initial value: still the general solution.
    let s = solved("5x'' + 20x' + 10x = 0", Some("2"), None, &[]);
    assert!(s.particular.is_none());
}

#[test]
fn symbolic_initial_values() {
    let s = solved("x'' + 4x = 0", Some("A"), Some("w"), &[]);
    let p = s.particular.unwrap();
    assert_eq!(ascii(&p), "A*cos(2*t) + w*sin(2*t)/2");
}

#[test]
fn amplitude_phase_form_equals_the_solution() {
    for (eq, x0, v0) in [
        ("5x'' + 5x' + 10x = 0", "2", "0"),
        ("5x'' + 5x' + 10x = 0", "2", "3"),
        ("5x'' + 5x' + 10x = 0", "-1", "3"),
        ("x'' + x = 0", "1", "1"),
        ("x'' + x = 0", "0", "-2"),
        ("x'' + 2x' + 10x = 0", "-1/2", "0"),
    ] {
        let s = solved(eq, Some(x0), Some(v0), &[]);
        let p = s.particular.as_ref().unwrap();
        let ap = s.amplitude_phase.as_ref().expect("amplitude–phase form");
        for t in [0.0, 0.7, 2.0, 5.0] {
            assert_abs_diff_eq!(at(&ap.form, t), at(p, t), epsilon = 1e-13);
        }
    }
    // The section's form for release from rest: x0 (a/ω) e^{−bt/2} cos(ωt − θ).
    let s = solved("5x'' + 5x' + 10x = 0", Some("2"), Some("0"), &[]);
    let (omega, a) = (7f64.sqrt() / 2.0, 2f64.sqrt());
    let theta = (0.5 / omega).atan();
    for t in [0.0, 1.0, 3.0] {
        assert_abs_diff_eq!(
            at(&s.amplitude_phase.as_ref().unwrap().form, t),
            2.0 * a / omega * (-t / 2.0).exp() * (omega * t - theta).cos(),
            epsilon = 1e-14
        );
    }
}

// ---------------------------------------------------------------------------------------
// Accuracy near critical damping and for a stiff system
// ---------------------------------------------------------------------------------------

/// The 60-digit table generated by `tests/data/solve_reference.py` (mpmath).
const REFERENCE_CSV: &str = include_str!("data/solve_reference.csv");

#[test]
fn closed_form_matches_the_60_digit_table() {
    let mut lines = REFERENCE_CSV.lines();
    assert_eq!(lines.next(), Some("m,c,k,x0,v0,t,x"));
    let rows: Vec<Vec<&str>> = lines.map(|l| l.split(',').collect()).collect();
    assert!(rows.len() >= 30);
    let mut systems: BTreeMap<[&str; 5], Vec<(f64, f64)>> = BTreeMap::new();
    for r in &rows {
        systems
            .entry([r[0], r[1], r[2], r[3], r[4]])
            .or_default()
            .push((r[5].parse().unwrap(), r[6].parse().unwrap()));
    }
    for ([m, c, k, x0, v0], points) in systems {
        let eq = format!("{m}x'' + {c}x' + {k}x = 0");
        let s = solved(&eq, Some(x0), Some(v0), &[]);
        let p = s.particular.as_ref().expect("particular solution");
        let x0v: f64 = eval_real(
            &oscillate::ode::read_value("x0", x0).unwrap(),
            &BTreeMap::new(),
        )
        .unwrap();
        let size = points
            .iter()
            .fold(x0v.abs(), |acc, (_, x)| acc.max(x.abs()));
        for (t, expected) in points {
            let got = at(p, t);
            assert!(
                (got - expected).abs() <= 1e-12 * size,
                "{eq}, x0 = {x0}, v0 = {v0}, t = {t}: got {got:e}, expected {expected:e} (size {size:e}); x = {}",
                ascii(p)
            );
        }
    }
}

#[test]
fn exact_critical_damping_is_exact() {
    // c = 10√2: x = e^{−√2 t}(x0 + (v0 + √2 x0) t).
    let s = solved("5x'' + 10*sqrt(2)x' + 10x = 0", Some("2"), Some("-1"), &[]);
    let p = s.particular.unwrap();
    let r2 = 2f64.sqrt();
    for t in [0.0, 1e-3, 1.0, 10.0, 100.0] {
        let expected = (-r2 * t).exp() * (2.0 + (-1.0 + 2.0 * r2) * t);
        assert_relative_eq!(at(&p, t), expected, max_relative = 1e-14, epsilon = 1e-300);
    }
}

// ---------------------------------------------------------------------------------------
// Property: the closed form satisfies its ODE and agrees with a numerical integration
// ---------------------------------------------------------------------------------------

/// A small integer or a simple fraction, as typed and as a value.
fn simple_number(lo: i64, hi: i64) -> impl Strategy<Value = (String, f64)> {
    (lo..=hi, prop_oneof![Just(1i64), Just(2), Just(3), Just(4)])
        .prop_map(|(p, q)| (format!("({p}/{q})"), p as f64 / q as f64))
}

proptest! {
    #![proptest_config(ProptestConfig { cases: 64, rng_seed: proptest::test_runner::RngSeed::Fixed(0x05c1_11a7e), ..ProptestConfig::default() })]

    #[test]
    fn closed_form_solves_the_ode(
        (m, mv) in simple_number(1, 8),
        (c, cv) in simple_number(0, 16),
        (k, kv) in simple_number(1, 12),
        (x0, x0v) in simple_number(-6, 6),
        (v0, v0v) in simple_number(-6, 6),
    ) {
        let eq = format!("{m}*x'' + {c}*x' + {k}*x = 0");
        let s = solve_text(&eq, Some(&x0), Some(&v0), &[]).unwrap();
        let p = s.particular.clone().unwrap();
        let v = differentiate(&p, "t", "t");
        let a = differentiate(&v, "t", "t");
        let size0 = x0v.abs().max(v0v.abs()).max(1e-300);
        prop_assert!((at(&p, 0.0) - x0v).abs() <= 1e-12 * size0, "x(0) of {}", ascii(&p));
        prop_assert!((at(&v, 0.0) - v0v).abs() <= 1e-12 * size0, "x'(0) of {}", ascii(&v));
        for t in [0.25, 1.0, 3.0, 7.5] {
            let terms = [mv * at(&a, t), cv * at(&v, t), kv * at(&p, t)];
            let residual: f64 = terms.iter().sum();
            let size: f64 = terms.iter().map(|x| x.abs()).sum();
            prop_assert!(
                residual.abs() <= 1e-9 * size + f64::MIN_POSITIVE,
                "{eq}, x0 = {x0}, v0 = {v0}, t = {t}: residual {residual:e} of {size:e}; x = {}",
                ascii(&p)
            );
        }
        let rows = integrate(
            |_t, x, xv| -(cv * xv + kv * x) / mv,
            x0v,
            v0v,
            8.0,
            0.5,
            Tolerances::TIGHT,
        )
        .unwrap();
        let size = rows.iter().fold(size0, |acc, r| acc.max(r.x.abs()));
        for r in rows {
            let got = at(&p, r.t);
            prop_assert!(
                (got - r.x).abs() <= 1e-9 * size,
                "{eq}, x0 = {x0}, v0 = {v0}, t = {}: closed {got:e}, numeric {:e}",
                r.t,
                r.x
            );
        }
    }
}

#[test]
fn no_damping_without_a_restoring_force_is_not_undamped() {
    // b = 0 with a² < 0: real roots ±1, decided by the discriminant.
    let s = solve_text("x'' - x = 0", Some("1"), Some("0"), &[]).unwrap();
    assert_eq!(s.regime, Some(Regime::Overdamped));
    assert!(!s.oscillator);
    // b = 0, a² = 0: the free particle x = x0 + v0 t, one double root 0.
    let s = solve_text("x'' = 0", Some("1"), Some("2"), &[]).unwrap();
    assert_eq!(s.regime, Some(Regime::CriticallyDamped));
    assert_eq!(
        oscillate::symbolic::print::ascii(s.particular.as_ref().unwrap()),
        "1 + 2*t"
    );
}

#[test]
fn infinite_initial_values_are_errors() {
    let e = solve_text("x'' + x = 0", Some("1/0"), Some("0"), &[]).unwrap_err();
    assert!(
        matches!(e, oscillate::ode::SolveError::Ode(oscillate::ode::OdeError::InvalidInitialValue { ref which, .. }) if which == "x(0)"),
        "{e:?}"
    );
}

#[test]
fn edge_systems_read_cleanly() {
    // No restoring force: a root at 0 gives a constant term, not e^(0·t).
    let s = solve_text("2x'' + 3x' = 0", Some("1"), Some("1"), &[]).unwrap();
    assert_eq!(
        ascii(s.particular.as_ref().unwrap()),
        "5/3 - 2*exp(-3*t/2)/3"
    );
    // Released at equilibrium: one term, its coefficient first; the
    // amplitude–phase form has no factor 1.
    let s = solve_text("x'' + 4x = 0", Some("0"), Some("-2"), &[]).unwrap();
    assert_eq!(ascii(s.particular.as_ref().unwrap()), "-sin(2*t)");
    assert_eq!(
        ascii(&s.amplitude_phase.as_ref().unwrap().form),
        "cos(2*t + pi/2)"
    );
}

/// Constants as a solve builds them: rationals, square roots of rationals,
/// and sums, products, quotients and small powers of those.
fn constant() -> impl Strategy<Value = Expr> {
    let leaf = prop_oneof![
        (-20i64..20).prop_map(Expr::int),
        (-30i64..30, 1i64..13).prop_map(|(p, q)| Expr::frac(p, q)),
        (0i64..60, 1i64..9).prop_map(|(p, q)| Expr::sqrt(Expr::frac(p, q))),
    ];
    leaf.prop_recursive(4, 24, 3, |inner| {
        prop_oneof![
            (inner.clone(), inner.clone()).prop_map(|(a, b)| Expr::plus(a, b)),
            (inner.clone(), inner.clone()).prop_map(|(a, b)| Expr::minus(a, b)),
            (inner.clone(), inner.clone()).prop_map(|(a, b)| Expr::times(a, b)),
            (inner.clone(), inner.clone()).prop_map(|(a, b)| Expr::div(a, b)),
            inner.clone().prop_map(Expr::neg),
            (inner.clone(), -3i64..4).prop_map(|(a, n)| Expr::pow(a, Expr::int(n))),
            inner.prop_map(|a| Expr::sqrt(Expr::times(a.clone(), a))),
        ]
    })
}

proptest! {
    #![proptest_config(ProptestConfig { cases: 2000, rng_seed: proptest::test_runner::RngSeed::Fixed(0x7_1d7), ..ProptestConfig::default() })]

    /// `tidy` writes an exact constant of one Q(√d) as a + b√d directly; the
    /// simplifier followed by the same conversion gives the same tree.
    #[test]
    fn exact_constants_tidy_the_same_either_way(e in constant()) {
        use oscillate::ode::model::{tidy_assuming, tidy_by_simplifying};
        use oscillate::symbolic::simplify::Assumptions;
        let asm = Assumptions::default();
        let direct = tidy_assuming(&e, &asm);
        let simplified = tidy_by_simplifying(&e, &asm);
        prop_assert_eq!(ascii(&direct), ascii(&simplified), "{}", ascii(&e));
        prop_assert_eq!(direct, simplified);
    }
}

/// a + b√d with small rationals a, b (0 and 1 among them) and a
/// square-free d: the roots, rates and constants of a numeric solve.
fn surd_constant() -> impl Strategy<Value = Expr> {
    (
        prop_oneof![Just((0i64, 1i64)), Just((1, 1)), (-30i64..30, 1i64..13)],
        prop_oneof![
            Just((0i64, 1i64)),
            Just((1, 1)),
            Just((-1, 1)),
            (-30i64..30, 1i64..13)
        ],
        prop::sample::select(vec![2i64, 3, 5, 6, 7, 10, 11, 13, 15, 30, 1001]),
    )
        .prop_map(|((p, q), (r, s), d)| {
            Expr::plus(
                Expr::frac(p, q),
                Expr::times(Expr::frac(r, s), Expr::sqrt(Expr::int(d))),
            )
        })
}

proptest! {
    #![proptest_config(ProptestConfig { cases: 2000, rng_seed: proptest::test_runner::RngSeed::Fixed(0x7e57), ..ProptestConfig::default() })]

    /// A closed form's term k·f (an exact constant times t, e^(s·t),
    /// cos(α·t), …) is written without the simplifier; the simplifier gives
    /// the same tree.
    #[test]
    fn exact_terms_simplify_the_same_either_way(
        k in prop_oneof![surd_constant(), constant()],
        s in surd_constant(),
        which in 0usize..6,
    ) {
        use oscillate::ode::model::{simplified_exact_term, tidy_assuming};
        use oscillate::symbolic::simplify::{simplify, Assumptions};
        use oscillate::symbolic::Func;
        let asm = Assumptions::default();
        let (k, s) = (tidy_assuming(&k, &asm), tidy_assuming(&s, &asm));
        let Some(sv) = oscillate::ode::model::value(&s) else { return Ok(()) };
        let t = Expr::sym("t");
        // The argument as the closed forms build it: simplified, and
        // positive for the even and odd functions.
        let rate = if which >= 2 && sv < 0.0 { tidy_assuming(&Expr::neg(s), &asm) } else { s };
        let u = simplify(&Expr::times(rate, t.clone()));
        let f = match which {
            0 => t,
            1 => Expr::call(Func::Exp, u),
            2 => Expr::call(Func::Cos, u),
            3 => Expr::call(Func::Sin, u),
            4 => Expr::call(Func::Cosh, u),
            _ => Expr::call(Func::Sinh, u),
        };
        let term = Expr::times(k.clone(), f);
        let simplified = simplify(&term);
        match simplified_exact_term(&term) {
            Some(direct) => prop_assert_eq!(direct, simplified, "{}", ascii(&term)),
            // The direct route declines only a zero constant, one that is
            // not in one Q(√d) (√2·√3) or a call that the simplifier
            // changes (an argument 0).
            None => prop_assert!(
                k.is_zero()
                    || oscillate::symbolic::surd::Surd::from_expr(&k).is_none()
                    || sv == 0.0,
                "{}",
                ascii(&term)
            ),
        }
    }
}

/// q or q√d with a small rational q ≠ 0: a constant C1 or C2 of an
/// underdamped solve with rational initial values.
fn rational_or_root() -> impl Strategy<Value = Expr> {
    (
        (-30i64..30, 1i64..13).prop_filter("not zero", |(p, _)| *p != 0),
        prop::sample::select(vec![1i64, 2, 3, 7, 15]),
    )
        .prop_map(|((p, q), d)| {
            if d == 1 {
                Expr::frac(p, q)
            } else {
                Expr::times(Expr::frac(p, q), Expr::sqrt(Expr::int(d)))
            }
        })
}

proptest! {
    #![proptest_config(ProptestConfig { cases: 2000, rng_seed: proptest::test_runner::RngSeed::Fixed(0xa7a9), ..ProptestConfig::default() })]

    /// The amplitude–phase form's θ = tan⁻¹(C2/C1) is written without the
    /// simplifier when C2/C1 is q or q√d; the simplifier gives the same
    /// tree, and for other quotients the direct route declines.
    #[test]
    fn exact_phases_simplify_the_same_either_way(
        c2 in prop_oneof![rational_or_root(), surd_constant()],
        c1 in prop_oneof![rational_or_root(), surd_constant()],
    ) {
        use oscillate::ode::model::{simplified_exact_atan, tidy_assuming};
        use oscillate::symbolic::simplify::Assumptions;
        use oscillate::symbolic::Func;
        let asm = Assumptions::default();
        let (c2, c1) = (tidy_assuming(&c2, &asm), tidy_assuming(&c1, &asm));
        if c1.is_zero() {
            return Ok(());
        }
        let quotient = Expr::div(c2.clone(), c1.clone());
        let by_simplifier = tidy_assuming(&Expr::call(Func::Atan, quotient.clone()), &asm);
        match simplified_exact_atan(&quotient) {
            Some(direct) => prop_assert_eq!(direct, by_simplifier, "{}", ascii(&quotient)),
            // Two rationals always take the direct route.
            None => prop_assert!(
                !(matches!(c2, Expr::Num(ref n) if !n.is_zero()) && matches!(c1, Expr::Num(_))),
                "{}",
                ascii(&quotient)
            ),
        }
    }
}

/// Expressions in the letters of an equation (positive m, c, k, g, l),
/// with integers, fractions and decimals: what a symbolic solve's
/// constants and rates are built of.
fn letter_expression() -> impl Strategy<Value = Expr> {
    let leaf = prop_oneof![
        prop::sample::select(vec!["m", "c", "k", "g", "l"]).prop_map(Expr::sym),
        (-9i64..10).prop_map(Expr::int),
        (-30i64..30, 1i64..13).prop_map(|(p, q)| Expr::frac(p, q)),
        prop::sample::select(vec!["0.1", "2.5", "9.8", "0.25"]).prop_map(|d| {
            Expr::Num(oscillate::symbolic::number::Number::parse_literal(d).unwrap())
        }),
    ];
    leaf.prop_recursive(3, 16, 3, |inner| {
        prop_oneof![
            (inner.clone(), inner.clone()).prop_map(|(a, b)| Expr::plus(a, b)),
            (inner.clone(), inner.clone()).prop_map(|(a, b)| Expr::minus(a, b)),
            (inner.clone(), inner.clone()).prop_map(|(a, b)| Expr::times(a, b)),
            (inner.clone(), inner.clone()).prop_map(|(a, b)| Expr::div(a, b)),
            (inner.clone(), -2i64..3).prop_map(|(a, n)| Expr::pow(a, Expr::int(n))),
            inner.prop_map(Expr::sqrt),
        ]
    })
}

proptest! {
    #![proptest_config(ProptestConfig { cases: 2000, rng_seed: proptest::test_runner::RngSeed::Fixed(0x1e77e4), ..ProptestConfig::default() })]

    /// A term k·f with a simplified k in letters (or with decimals) is
    /// written without the simplifier when `simplified_term` takes it; the
    /// simplifier gives the same tree.
    #[test]
    fn letter_terms_simplify_the_same_either_way(
        k in letter_expression(),
        s in letter_expression(),
        which in 0usize..5,
    ) {
        use oscillate::ode::model::simplified_term;
        use oscillate::symbolic::simplify::{simplify_assuming, Assumptions};
        use oscillate::symbolic::Func;
        let asm = Assumptions::positive(["m", "c", "k", "g", "l"]);
        let k = simplify_assuming(&k, &asm);
        let u = simplify_assuming(&Expr::times(s, Expr::sym("t")), &asm);
        let f = match which {
            0 => Expr::sym("t"),
            1 => Expr::call(Func::Exp, u),
            2 => Expr::call(Func::Cos, u),
            3 => Expr::call(Func::Sin, u),
            // A letter of k's own: the direct route must decline it.
            _ => Expr::sym("m"),
        };
        let term = Expr::times(k, f);
        if let Some(direct) = simplified_term(&term, &asm) {
            prop_assert_eq!(direct, simplify_assuming(&term, &asm), "{}", ascii(&term));
        }
    }
}

/// The letters route applies to the terms a symbolic solve builds (and so
/// the property test above is not vacuous).
#[test]
fn letter_terms_take_the_direct_route() {
    use oscillate::ode::model::simplified_term;
    use oscillate::symbolic::simplify::{simplify_assuming, Assumptions};
    use oscillate::symbolic::Func;
    use oscillate::syntax::{read_expression, Context, Mode};
    let asm = Assumptions::positive(["m", "c", "k"]);
    let names = ["m", "c", "k", "t", "x0", "v0"];
    let read = |s: &str| {
        let e = read_expression(s, &Context::new(Mode::Expression, &names))
            .unwrap()
            .value;
        simplify_assuming(&e, &asm)
    };
    let t = Expr::sym("t");
    for (k, f) in [
        ("-c/(2*m)", t.clone()),
        ("x0", Expr::call(Func::Cos, read("sqrt(k/m)*t"))),
        (
            "(v0 + c*x0/(2*m))/sqrt(k/m - c^2/(4*m^2))",
            Expr::call(Func::Sin, read("sqrt(k)*t/sqrt(m)")),
        ),
        ("0.1", Expr::call(Func::Exp, read("-c*t/(2*m)"))),
    ] {
        let term = Expr::times(read(k), f);
        let direct = simplified_term(&term, &asm);
        assert_eq!(
            direct,
            Some(simplify_assuming(&term, &asm)),
            "{}",
            ascii(&term)
        );
    }
}

/// An initial value is the state at t = 0: one that names t or the unknown
/// (`--x0 t` made `t·cos(t)`, no solution) is refused, in either place it
/// can be given, with the name it must not use.
#[test]
fn initial_values_that_name_t_or_the_unknown_are_refused() {
    for (equation, x0, v0, name) in [
        ("x'' + x = 0", Some("t"), Some("0"), "t"),
        ("x'' + x = 0", Some("exp(t)"), Some("0"), "t"),
        ("x'' + x = 0", Some("x"), Some("0"), "x"),
        ("x'' + x = 0", Some("1"), Some("x"), "x"),
        ("y'' + 4y = 0", Some("2y"), Some("0"), "y"),
        ("x'' + x = 0, x(0) = t, x'(0) = 0", None, None, "t"),
        ("x'' + x = 0, x(0) = x(0), x'(0) = 0", None, None, "x"),
    ] {
        match solve_text(equation, x0, v0, &[]) {
            Err(SolveError::Ode(OdeError::InitialValueNotConstant { name: found, .. })) => {
                assert_eq!(found, name, "{equation} {x0:?} {v0:?}")
            }
            other => panic!("{equation} {x0:?} {v0:?}: {other:?}"),
        }
    }
    // Letters for constants are initial values; so is a y in x's equation.
    assert!(solve_text("x'' + x = 0", Some("A"), Some("0"), &[]).is_ok());
    assert!(solve_text("x'' + x = 0", Some("y"), Some("0"), &[]).is_ok());
}
