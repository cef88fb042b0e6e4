//! `solve` in letters whose sign matters: negative damping (growth), no stiffness
//! (coming to rest, uniform motion), negative stiffness (divergence), a negative
//! leading coefficient (multiplied by −1), coefficients of unknown sign (refused),
//! and the section's letters kept apart from the equation's own. Snapshots of the
//! text and of the JSON cases, and a property: every case's general solution solves
//! the equation under its condition, and exactly one condition holds at each point.
//! A b² − a² that is a number though the coefficients have letters (c² − (c² + 1))
//! is said so, and still leaves damping that may be 0 its own case.

use std::collections::BTreeMap;

use oscillate::ode::{read_value, solve_text, Motion, OdeError, Regime, Solution, SolveError};
use oscillate::render::{json, latex, markdown, text};
use oscillate::symbolic::diff::differentiate;
use oscillate::symbolic::eval::eval_real;
use oscillate::symbolic::formula::{Formula, Rel};
use oscillate::symbolic::print::ascii;
use oscillate::symbolic::Expr;
use proptest::prelude::*;

fn params(items: &[(&str, &str)]) -> Vec<(String, String)> {
    items
        .iter()
        .map(|(n, v)| (n.to_string(), v.to_string()))
        .collect()
}

#[track_caller]
fn solved(equation: &str, ps: &[(&str, &str)]) -> Solution {
    solve_text(equation, None, None, &params(ps))
        .unwrap_or_else(|e| panic!("`{equation}` did not solve: {e}"))
}

/// The cases as (condition, regime name) in JSON, as programs read them.
fn json_cases(s: &Solution) -> Vec<(String, String)> {
    json::solution(s)["cases"]
        .as_array()
        .map(|cases| {
            cases
                .iter()
                .map(|c| {
                    (
                        c["condition"].as_str().unwrap_or_default().to_string(),
                        c["regime"].as_str().unwrap_or_default().to_string(),
                    )
                })
                .collect()
        })
        .unwrap_or_default()
}

#[track_caller]
fn check_cases(equation: &str, expected: &[(&str, &str)]) {
    let s = solved(equation, &[]);
    assert_eq!(s.regime, None, "{equation}");
    let expected: Vec<(String, String)> = expected
        .iter()
        .map(|(c, r)| (c.to_string(), r.to_string()))
        .collect();
    assert_eq!(json_cases(&s), expected, "{equation}");
}

#[test]
fn negative_damping_grows_in_every_case_but_c_zero() {
    check_cases(
        "m x'' - c x' + k x = 0",
        &[
            ("c^2 > 4*k*m", "exponential_growth"),
            ("c^2 = 4*k*m", "exponential_growth"),
            ("0 < c^2 < 4*k*m", "growing_oscillation"),
            ("c = 0", "undamped"),
        ],
    );
    let s = solved("m x'' - c x' + k x = 0", &[]);
    assert!(!s.oscillator);
    assert_eq!(
        json::solution(&s)["oscillator"],
        serde_json::Value::Bool(false)
    );
    // A number for the damping, letters elsewhere: no c = 0 case, and the
    // condition needs no `0 <`.
    check_cases(
        "m x'' - 2x' + 3x = 0",
        &[
            ("1 > 3*m", "exponential_growth"),
            ("1 = 3*m", "exponential_growth"),
            ("1 < 3*m", "growing_oscillation"),
        ],
    );
}

#[test]
fn no_stiffness_comes_to_rest_or_moves_uniformly() {
    check_cases(
        "x'' + c x' = 0",
        &[("c > 0", "comes_to_rest"), ("c = 0", "uniform_motion")],
    );
    check_cases(
        "x'' - c x' = 0",
        &[("c > 0", "exponential_growth"), ("c = 0", "uniform_motion")],
    );
    let s = solved("x'' + c x' = 0", &[]);
    assert_eq!(ascii(&s.cases[1].general), "C1 + C2*t");
    assert_eq!(s.cases[0].regime, Regime::Overdamped);
    // The zero root's e^(0·t) = 1 leaves its constant alone, not `C2*1`.
    assert_eq!(ascii(&s.cases[0].general), "C1*exp(-c*t) + C2");
    assert_eq!(ascii(&s.general), "C1*exp(-c*t) + C2");
    // In numbers, whichever root is the zero one.
    assert_eq!(
        ascii(&solved("x'' + 2x' = 0", &[]).general),
        "C1*exp(-2*t) + C2"
    );
    assert_eq!(
        ascii(&solved("x'' - 3x' = 0", &[]).general),
        "C1 + C2*exp(3*t)"
    );
    // Damping that cannot vanish: decided, no cases.
    let s = solved("x'' + (c + 1) x' = 0", &[]);
    assert!(s.cases.is_empty());
    assert_eq!(s.motion, Some(Motion::ComesToRest));
}

#[test]
fn negative_stiffness_is_divergence_whatever_the_damping() {
    for equation in [
        "x'' + c x' - k x = 0",
        "x'' - k x = 0",
        "x'' - c x' - k x = 0",
        // The damping's sign is unknown, and does not matter: a² < 0.
        "x'' + (c - 1) x' - k x = 0",
    ] {
        let s = solved(equation, &[]);
        assert!(s.cases.is_empty(), "{equation}");
        assert_eq!(s.motion, Some(Motion::Divergence), "{equation}");
        assert_eq!(s.regime, Some(Regime::Overdamped), "{equation}");
        assert!(!s.oscillator, "{equation}");
    }
}

#[test]
fn a_negative_leading_coefficient_is_multiplied_by_minus_one() {
    let s = solved("-m x'' - c x' - k x = 0", &[]);
    assert!(s.form.negated);
    assert_eq!(
        [&s.form.m, &s.form.c, &s.form.k].map(ascii),
        ["m", "c", "k"]
    );
    assert_eq!(
        json_cases(&s),
        json_cases(&solved("m x'' + c x' + k x = 0", &[]))
    );
    let out = text::solution(&s);
    assert!(out.contains("Multiply by −1"), "{out}");
    // Not syntactically negative, provably so: the solver negates it.
    let s = solved("(-m - 1) x'' - k x = 0", &[]);
    assert!(s.form.negated);
    assert_eq!(ascii(&s.form.m), "m + 1");
    // The pendulum typed negated: the step linearises sin x, not −(−sin x).
    let out = text::solution(&solved("-x'' - sin(x) = 0", &[]));
    assert!(out.contains("replace sin(x) by"), "{out}");
    assert!(!out.contains("−−"), "{out}");
    // Moving a term across `=` is no negation.
    for equation in ["0 = x'' + x", "k x = -m x''", "m x'' + c x' + k x = 0"] {
        assert!(!solved(equation, &[]).form.negated, "{equation}");
    }
}

#[track_caller]
fn refused(equation: &str) -> OdeError {
    match solve_text(equation, None, None, &[]) {
        Err(SolveError::Ode(e)) => e,
        other => panic!("`{equation}`: {other:?}"),
    }
}

#[test]
fn coefficients_of_unknown_sign_are_refused_naming_them() {
    for (equation, of, term, flag) in [
        ("(m-1)x'' + x = 0", "x''", "m - 1", "--param m=VALUE"),
        ("x'' + (c-1) x' + k x = 0", "x'", "c - 1", "--param c=VALUE"),
        ("x'' + (k-2) x = 0", "x", "k - 2", "--param k=VALUE"),
        ("x'' + (c-1) x' = 0", "x'", "c - 1", "--param c=VALUE"),
    ] {
        let e = refused(equation);
        let message = e.to_string();
        assert!(
            matches!(&e, OdeError::UnknownSign { of: o, term: t, .. } if o == of && t == term),
            "{equation}: {e:?}"
        );
        assert!(message.contains(flag), "{message}");
    }
    let message = refused("(m - k) x'' + x = 0").to_string();
    assert!(
        message.contains("k and m") && message.contains("--param k=VALUE --param m=VALUE"),
        "{message}"
    );
    // With numbers the same equations solve.
    let s = solve_text("(m-1)x'' + x = 0", None, None, &params(&[("m", "3")])).unwrap();
    assert_eq!(s.motion, Some(Motion::Damped(Regime::Undamped)));
    let s = solve_text("(m-1)x'' + x = 0", None, None, &params(&[("m", "1/2")])).unwrap();
    assert!(s.form.negated);
    assert_eq!(s.motion, Some(Motion::Divergence));
}

// ---------------------------------------------------------------------------------------
// Notation: no letter with two meanings
// ---------------------------------------------------------------------------------------

/// The steps' text, one line per step.
fn steps_text(s: &Solution) -> String {
    let out = text::solution(s);
    out.split("\nSteps:\n")
        .nth(1)
        .unwrap_or_default()
        .to_string()
}

#[test]
fn the_equations_letters_m_c_k_in_other_roles_are_named_in_words() {
    let steps = steps_text(&solved("m x'' - c x' + k x = 0", &[]));
    assert!(!steps.contains("c = −c"), "{steps}");
    assert!(!steps.contains("c/(2·m) = −c/(2·m)"), "{steps}");
    assert!(steps.contains("the damping coefficient −c"), "{steps}");
    // A --param k for the damping: the section's k (5) is not printed as k.
    let steps = steps_text(&solved("x'' + k x' + 5x = 0", &[("k", "2")]));
    assert!(!steps.contains("k = 5"), "{steps}");
    assert!(steps.contains("the stiffness coefficient 5"), "{steps}");
    // The equation's own letters in their own roles: the section's words.
    let steps = steps_text(&solved("m x'' + c x' + k x = 0", &[("c", "3")]));
    assert!(steps.contains("with c = 3"), "{steps}");
}

#[test]
fn a_and_b_given_by_param_keep_the_sections_letters_apart() {
    let steps = steps_text(&solved("x'' + a x' + b x = 0", &[("a", "3"), ("b", "2")]));
    assert!(
        !steps.contains("b = 3/2") && !steps.contains("a² = 2"),
        "{steps}"
    );
    assert!(steps.contains("β = c/(2·m) = 3/2"), "{steps}");
    // The same quantities as the section's: its letters.
    let steps = steps_text(&solved(
        "x'' + 2b x' + a^2 x = 0",
        &[("a", "2"), ("b", "1")],
    ));
    assert!(steps.contains("b = c/(2·m) = 1"), "{steps}");
    assert!(!steps.contains('β'), "{steps}");
}

#[test]
fn snapshots() {
    for (name, equation, ps) in [
        ("negative_damping", "m x'' - c x' + k x = 0", &[][..]),
        ("no_stiffness", "x'' + c x' = 0", &[]),
        ("negative_stiffness", "x'' + c x' - k x = 0", &[]),
        ("negated", "-m x'' - c x' - k x = 0", &[]),
        (
            "params_a_b",
            "x'' + a x' + b x = 0",
            &[("a", "3"), ("b", "2")],
        ),
        ("damping_in_stiffness", "x'' + c x' + c x = 0", &[]),
        // b² − a² a number though the coefficients have letters.
        ("constant_underdamped", "x'' + 2c x' + (c^2+1) x = 0", &[]),
        ("constant_underdamped_4", "x'' + 2c x' + (c^2+4) x = 0", &[]),
        ("constant_critical", "x'' + 2a x' + a^2 x = 0", &[]),
        ("constant_critical_half", "x'' + c x' + (c^2/4) x = 0", &[]),
        (
            "constant_critical_root",
            "m x'' + 2 sqrt(m k) x' + k x = 0",
            &[],
        ),
    ] {
        let s = solved(equation, ps);
        insta::assert_snapshot!(format!("{name}_text"), text::solution(&s));
        insta::assert_snapshot!(format!("{name}_latex"), latex::solution(&s, false));
        insta::assert_snapshot!(format!("{name}_markdown"), markdown::solution(&s));
    }
    let refusals: Vec<String> = [
        "(m-1)x'' + x = 0",
        "x'' + (c-1) x' + k x = 0",
        "x'' + (k-2) x = 0",
    ]
    .iter()
    .map(|e| format!("{e}\n  {}", refused(e)))
    .collect();
    insta::assert_snapshot!("unknown_sign_refusals", refusals.join("\n"));
}

// ---------------------------------------------------------------------------------------
// Property: each case solves the equation under its condition
// ---------------------------------------------------------------------------------------

/// An equation with its own coefficients of x'', x', x (as typed, for the residual),
/// and how to draw its letters from three positive numbers and a choice: the choice
/// puts the point on an equality condition or at damping 0, so every case is met.
struct Symbolic {
    equation: &'static str,
    coefficients: [&'static str; 3],
    draw: Draw,
}

/// Letters' values from three positive numbers and a choice in 0..3.
type Draw = fn([f64; 3], usize) -> Vec<(&'static str, f64)>;

const SYMBOLIC: &[Symbolic] = &[
    Symbolic {
        equation: "m x'' + c x' + k x = 0",
        coefficients: ["m", "c", "k"],
        draw: |[m, k, c], pick| {
            vec![
                ("m", m),
                ("k", k),
                ("c", [c, 2.0 * (m * k).sqrt(), 0.0][pick]),
            ]
        },
    },
    Symbolic {
        equation: "m x'' - c x' + k x = 0",
        coefficients: ["m", "-c", "k"],
        draw: |[m, k, c], pick| {
            vec![
                ("m", m),
                ("k", k),
                ("c", [c, 2.0 * (m * k).sqrt(), 0.0][pick]),
            ]
        },
    },
    Symbolic {
        equation: "-m x'' - c x' - k x = 0",
        coefficients: ["-m", "-c", "-k"],
        draw: |[m, k, c], pick| {
            vec![
                ("m", m),
                ("k", k),
                ("c", [c, 2.0 * (m * k).sqrt(), 0.0][pick]),
            ]
        },
    },
    Symbolic {
        equation: "x'' + c x' = 0",
        coefficients: ["1", "c", "0"],
        draw: |[c, _, _], pick| vec![("c", [c, 0.0, c][pick])],
    },
    Symbolic {
        equation: "x'' - c x' = 0",
        coefficients: ["1", "-c", "0"],
        draw: |[c, _, _], pick| vec![("c", [c, 0.0, c][pick])],
    },
    Symbolic {
        equation: "x'' + c x' + c x = 0",
        coefficients: ["1", "c", "c"],
        draw: |[c, _, _], pick| vec![("c", [2.0 * c, 4.0, 0.0][pick])],
    },
    Symbolic {
        equation: "x'' + 2b x' + a^2 x = 0",
        coefficients: ["1", "2*b", "a^2"],
        draw: |[a, b, _], pick| vec![("a", a), ("b", [b, a, 0.0][pick])],
    },
    Symbolic {
        equation: "L q'' + R q' + q/C = 0",
        coefficients: ["L", "R", "1/C"],
        draw: |[l, c, r], pick| {
            vec![
                ("L", l),
                ("C", c),
                ("R", [r, 2.0 * (l / c).sqrt(), 0.0][pick]),
            ]
        },
    },
    Symbolic {
        equation: "m x'' - 2x' + 3x = 0",
        coefficients: ["m", "-2", "3"],
        draw: |[m, _, _], pick| vec![("m", [m / 3.0, 1.0 / 3.0, m][pick])],
    },
    Symbolic {
        equation: "x'' + c x' - k x = 0",
        coefficients: ["1", "c", "-k"],
        draw: |[c, k, _], pick| vec![("k", k), ("c", [c, 0.0, c][pick])],
    },
    Symbolic {
        equation: "x'' + (c + 1) x' = 0",
        coefficients: ["1", "c + 1", "0"],
        draw: |[c, _, _], _| vec![("c", c)],
    },
    // b² − a² a number in letters: the damping letter > 0, or 0.
    Symbolic {
        equation: "x'' + 2c x' + (c^2+1) x = 0",
        coefficients: ["1", "2*c", "c^2 + 1"],
        draw: |[c, _, _], pick| vec![("c", [c, 0.0, c][pick])],
    },
    Symbolic {
        equation: "x'' + 2c x' + (c^2+4) x = 0",
        coefficients: ["1", "2*c", "c^2 + 4"],
        draw: |[c, _, _], pick| vec![("c", [c, 0.0, c][pick])],
    },
    Symbolic {
        equation: "x'' - 2c x' + (c^2+4) x = 0",
        coefficients: ["1", "-2*c", "c^2 + 4"],
        draw: |[c, _, _], pick| vec![("c", [c, 0.0, c][pick])],
    },
    Symbolic {
        equation: "x'' + 2a x' + a^2 x = 0",
        coefficients: ["1", "2*a", "a^2"],
        draw: |[a, _, _], pick| vec![("a", [a, 0.0, a][pick])],
    },
    Symbolic {
        equation: "x'' + c x' + (c^2/4) x = 0",
        coefficients: ["1", "c", "c^2/4"],
        draw: |[c, _, _], pick| vec![("c", [c, 0.0, c][pick])],
    },
    Symbolic {
        equation: "m x'' + 2 sqrt(m k) x' + k x = 0",
        coefficients: ["m", "2*sqrt(m*k)", "k"],
        draw: |[m, k, _], _| vec![("m", m), ("k", k)],
    },
];

/// The value of `e` with `values` and t.
fn at(e: &Expr, values: &BTreeMap<String, f64>) -> f64 {
    eval_real(e, values).unwrap_or(f64::NAN)
}

/// Whether a chain of (in)equalities holds, equalities to a relative 1e-9.
fn holds(condition: &Formula, values: &BTreeMap<String, f64>) -> bool {
    let Formula::Chain(first, rest) = condition else {
        panic!("a condition is a chain: {condition:?}");
    };
    let value = |f: &Formula| match f {
        Formula::Expr(e) => at(e, values),
        other => panic!("a condition's side is an expression: {other:?}"),
    };
    let mut left = value(first);
    for (rel, next) in rest {
        let right = value(next);
        let close = (left - right).abs() <= 1e-9 * left.abs().max(right.abs()).max(1.0);
        let ok = match rel {
            Rel::Eq => close,
            Rel::Lt => left < right && !close,
            Rel::Gt => left > right && !close,
            other => panic!("unexpected relation {other:?}"),
        };
        if !ok {
            return false;
        }
        left = right;
    }
    true
}

/// The cases of `s` that hold at `values`, as the conditions' indices; a decided
/// solution is its own one case.
fn holding(s: &Solution, values: &BTreeMap<String, f64>) -> Vec<usize> {
    if s.cases.is_empty() {
        return vec![0];
    }
    (0..s.cases.len())
        .filter(|&i| holds(&s.cases[i].condition, values))
        .collect()
}

/// Checks at `values` that one case holds and that its general solution solves the
/// equation for every C1, C2 and reaches every initial state; the case's index.
fn check_point(
    system: &Symbolic,
    s: &Solution,
    values: &BTreeMap<String, f64>,
) -> Result<usize, String> {
    let which = holding(s, values);
    let [i] = which.as_slice() else {
        return Err(format!(
            "{}: cases {which:?} hold at {values:?}",
            system.equation
        ));
    };
    let general = s.cases.get(*i).map_or(&s.general, |c| &c.general);
    let velocity = differentiate(general, "t", "t");
    let acceleration = differentiate(&velocity, "t", "t");
    let coefficients: Vec<f64> = system
        .coefficients
        .iter()
        .map(|c| at(&read_value("coefficient", c).unwrap(), values))
        .collect();
    let with = |c1: f64, c2: f64, t: f64| {
        let mut v = values.clone();
        v.extend([
            ("C1".to_string(), c1),
            ("C2".to_string(), c2),
            ("t".to_string(), t),
        ]);
        v
    };
    for (c1, c2) in [(1.0, 0.0), (0.0, 1.0), (0.7, -1.3)] {
        for t in [0.0, 0.3, 1.1] {
            let v = with(c1, c2, t);
            let terms = [
                coefficients[0] * at(&acceleration, &v),
                coefficients[1] * at(&velocity, &v),
                coefficients[2] * at(general, &v),
            ];
            let residual: f64 = terms.iter().sum();
            let size: f64 = terms.iter().map(|x| x.abs()).sum::<f64>().max(1e-300);
            // NaN fails too.
            if residual.abs().is_nan() || residual.abs() > 1e-8 * size {
                return Err(format!(
                    "{} at {values:?}, C1 = {c1}, C2 = {c2}, t = {t}: residual {residual:e} of {size:e}; x = {}",
                    system.equation,
                    ascii(general)
                ));
            }
        }
    }
    // (C1, C2) → (x(0), x'(0)) has rank 2: `C1 cos(0) + C2 sin(0)` is no general
    // solution.
    let start = |c1, c2| {
        let v = with(c1, c2, 0.0);
        (at(general, &v), at(&velocity, &v))
    };
    let ((x1, v1), (x2, v2)) = (start(1.0, 0.0), start(0.0, 1.0));
    let det = x1 * v2 - x2 * v1;
    let scale = (x1.abs() + x2.abs()) * (v1.abs() + v2.abs());
    if det.is_nan() || det.abs() <= 1e-9 * scale.max(1e-300) {
        return Err(format!(
            "{} at {values:?}: not general, x = {}",
            system.equation,
            ascii(general)
        ));
    }
    // The particular solution of the same case, for x(0) = x0, x'(0) = v0 in
    // letters, starts there and solves the equation too.
    let given = solve_text(system.equation, Some("x0"), Some("v0"), &[])
        .map_err(|e| format!("{}: {e}", system.equation))?;
    let particular = match given.cases.get(*i) {
        Some(case) => case.particular.clone(),
        None => given.particular.clone(),
    }
    .ok_or_else(|| format!("{}: no particular solution", system.equation))?;
    let velocity = differentiate(&particular, "t", "t");
    let acceleration = differentiate(&velocity, "t", "t");
    let mut v = values.clone();
    v.extend([("x0".to_string(), 1.5), ("v0".to_string(), -0.5)]);
    for t in [0.0, 0.4, 1.3] {
        v.insert("t".to_string(), t);
        if t == 0.0 {
            let start = (at(&particular, &v), at(&velocity, &v));
            if (start.0 - 1.5).abs() > 1e-9 || (start.1 + 0.5).abs() > 1e-9 {
                return Err(format!(
                    "{} at {values:?}: starts at {start:?}, x = {}",
                    system.equation,
                    ascii(&particular)
                ));
            }
        }
        let terms = [
            coefficients[0] * at(&acceleration, &v),
            coefficients[1] * at(&velocity, &v),
            coefficients[2] * at(&particular, &v),
        ];
        let residual: f64 = terms.iter().sum();
        let size: f64 = terms.iter().map(|x| x.abs()).sum::<f64>().max(1e-300);
        if residual.is_nan() || residual.abs() > 1e-8 * size {
            return Err(format!(
                "{} at {values:?}, t = {t}: residual {residual:e} of {size:e}; x = {}",
                system.equation,
                ascii(&particular)
            ));
        }
    }
    Ok(*i)
}

fn values_of(drawn: Vec<(&'static str, f64)>) -> BTreeMap<String, f64> {
    drawn.into_iter().map(|(n, v)| (n.to_string(), v)).collect()
}

#[test]
fn every_case_is_met_and_solves_the_equation() {
    for system in SYMBOLIC {
        let s = solved(system.equation, &[]);
        let mut met = vec![false; s.cases.len().max(1)];
        for u in [
            [0.5, 2.0, 0.3],
            [2.0, 0.5, 9.0],
            [1.0, 1.0, 1.0],
            [3.0, 0.7, 2.5],
        ] {
            for pick in 0..3 {
                let i = check_point(system, &s, &values_of((system.draw)(u, pick)))
                    .unwrap_or_else(|e| panic!("{e}"));
                met[i] = true;
            }
        }
        // No case whose condition is never met ("0 < c² < 0").
        assert!(
            met.iter().all(|&m| m),
            "{}: cases met {met:?}",
            system.equation
        );
    }
}

proptest! {
    #![proptest_config(ProptestConfig { cases: 48, rng_seed: proptest::test_runner::RngSeed::Fixed(0x5160_5160), ..ProptestConfig::default() })]

    #[test]
    fn a_case_holds_and_solves_at_random_positive_values(
        system in 0..SYMBOLIC.len(),
        u in [0.1f64..6.0, 0.1f64..6.0, 0.1f64..6.0],
        pick in 0usize..3,
    ) {
        let system = &SYMBOLIC[system];
        let s = solved(system.equation, &[]);
        let checked = check_point(system, &s, &values_of((system.draw)(u, pick)));
        prop_assert!(checked.is_ok(), "{}", checked.unwrap_err());
    }
}

/// The line after the `Regime` step's title in the text rendering.
#[track_caller]
fn regime_step(equation: &str, format: fn(&Solution) -> String) -> String {
    let out = format(&solved(equation, &[]));
    let mut lines = out.lines();
    lines
        .find(|l| l.trim_end().ends_with(". Regime") || l.contains("text{Regime:}"))
        .and_then(|l| {
            if l.contains("text{Regime:}") {
                Some(l.to_string())
            } else {
                lines.next().map(str::to_string)
            }
        })
        .unwrap_or_else(|| panic!("no regime step for `{equation}`:\n{out}"))
}

#[test]
fn a_regime_decided_whatever_the_letters_says_so() {
    let text = |s: &Solution| text::solution(s);
    let latex = |s: &Solution| latex::solution(s, false);
    // b² − a² is a number though the coefficients have letters: said so, with b² and a²
    // side by side (the simplifier does not expand 4·c² − 4·(c² + 1)).
    for (equation, sentence, display) in [
        (
            "m x'' + 2 sqrt(m k) x' + k x = 0",
            "b² − a² = c²/(4·m²) − k/m = k/m − k/m = 0 whatever k and m are, so the motion is critically damped: one double root −b = −c/(2m), no oscillation",
            "= 0 \\;\\Rightarrow\\; \\text{critically damped}",
        ),
        (
            "x'' + 2(c+1) x' + ((c+1)^2+1) x = 0",
            "b² − a² = (c + 1)² − ((c + 1)² + 1) = −1 < 0 whatever c is, so the motion is underdamped",
            "= -1 < 0 \\;\\Rightarrow\\; \\text{underdamped}",
        ),
        // The damping may still be 0: the cases say what each value is.
        (
            "x'' + 2c x' + (c^2+1) x = 0",
            "b² − a² = c² − (c² + 1) = −1 < 0 whatever c is, but the damping may be 0: underdamped for c > 0, undamped for c = 0 (see the cases)",
            "= -1 < 0 \\;\\Rightarrow\\; \\text{underdamped for} \\; c > 0,\\; \\text{undamped for} \\; c = 0",
        ),
        (
            "x'' + 2c x' + c^2 x = 0",
            "b² − a² = c² − c² = 0 whatever c is, but the damping may be 0: critically damped for c > 0, uniform motion for c = 0 (see the cases)",
            "= 0 \\;\\Rightarrow\\; \\text{critically damped for} \\; c > 0",
        ),
        (
            "m x'' + 2k x' + (k^2/m) x = 0",
            "b² − a² = k²/m² − k²/m² = 0 whatever k and m are, but the damping may be 0: critically damped for k > 0, uniform motion for k = 0",
            "\\text{uniform motion for} \\; k = 0",
        ),
        // The section's letters: b² − a² named in m, c, k first.
        (
            "x'' + 2a x' + a^2 x = 0",
            "b² − a² = c²/(4·m²) − k/m = a² − a² = 0 whatever a is, but the damping may be 0: critically damped for a > 0, uniform motion for a = 0",
            "b^{2} - a^{2} = \\frac{c^{2}}{4 m^{2}} - \\frac{k}{m} = a^{2} - a^{2} = 0",
        ),
    ] {
        let step = regime_step(equation, text);
        assert!(step.contains(sentence), "{equation}: {step}");
        let shown = regime_step(equation, latex);
        assert!(shown.contains(display), "{equation}: {shown}");
    }
    // Numbers keep their two values side by side.
    let step = regime_step("5x'' + 20x' + 20x = 0", text);
    assert!(step.contains("c² = 400, 4·m·k = 400: c² = 4·m·k"), "{step}");
}

#[test]
fn a_number_for_b2_minus_a2_still_leaves_damping_zero_its_own_case() {
    // The roots' form holds for every value of the letter (−c ± i is ±i at c = 0), but
    // the regime does not: c > 0 is the regime b² − a² decides, c = 0 the equation
    // without its damping, as for m x'' + c x' + k x = 0.
    for (equation, cases, roots) in [
        (
            "x'' + 2c x' + (c^2+1) x = 0",
            &[("c > 0", "underdamped"), ("c = 0", "undamped")],
            ["-c - i", "-c + i"],
        ),
        (
            "x'' + 2c x' + (c^2+4) x = 0",
            &[("c > 0", "underdamped"), ("c = 0", "undamped")],
            ["-c - 2*i", "-c + 2*i"],
        ),
        (
            "x'' - 2c x' + (c^2+4) x = 0",
            &[("c > 0", "growing_oscillation"), ("c = 0", "undamped")],
            ["c - 2*i", "c + 2*i"],
        ),
        // Critical for every a > 0; a = 0 is x'' = 0.
        (
            "x'' + 2a x' + a^2 x = 0",
            &[("a > 0", "critically_damped"), ("a = 0", "uniform_motion")],
            ["-a", "-a"],
        ),
        (
            "x'' + c x' + (c^2/4) x = 0",
            &[("c > 0", "critically_damped"), ("c = 0", "uniform_motion")],
            ["-c/2", "-c/2"],
        ),
    ] {
        check_cases(equation, cases);
        let s = solved(equation, &[]);
        let json = json::solution(&s);
        let exact: Vec<&str> = json["roots"]
            .as_array()
            .map(|r| r.iter().filter_map(|r| r["exact"].as_str()).collect())
            .unwrap_or_default();
        assert_eq!(exact, roots, "{equation}");
        assert!(s.cases[1].damping_zero, "{equation}");
        assert!(!s.cases[0].damping_zero, "{equation}");
    }
    let s = solved("x'' + 2c x' + (c^2+1) x = 0", &[]);
    assert_eq!(ascii(&s.cases[1].general), "C1*cos(t) + C2*sin(t)");
    assert_eq!(ascii(&s.general), ascii(&s.cases[0].general));
    assert_eq!(json::solution(&s)["regime"], "depends");
    let out = text::solution(&s);
    assert!(
        out.contains("Regime:    depends on the coefficients"),
        "{out}"
    );
    // Damping that cannot vanish, a² < 0, or numbers: decided, no cases.
    for (equation, motion) in [
        (
            "m x'' + 2 sqrt(m k) x' + k x = 0",
            Motion::Damped(Regime::CriticallyDamped),
        ),
        (
            "x'' + 2(c+1) x' + ((c+1)^2+1) x = 0",
            Motion::Damped(Regime::Underdamped),
        ),
        ("x'' + c x' - k x = 0", Motion::Divergence),
    ] {
        let s = solved(equation, &[]);
        assert!(s.cases.is_empty(), "{equation}");
        assert_eq!(s.motion, Some(motion), "{equation}");
    }
    let s = solved("x'' + 2c x' + (c^2+1) x = 0", &[("c", "0")]);
    assert_eq!(s.motion, Some(Motion::Damped(Regime::Undamped)));
    let s = solved("x'' + 2c x' + (c^2+1) x = 0", &[("c", "1/2")]);
    assert_eq!(s.motion, Some(Motion::Damped(Regime::Underdamped)));
}
