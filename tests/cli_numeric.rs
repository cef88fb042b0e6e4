//! `period`, `simulate` and `identities`, through the library and the real
//! binary.

// Reference values are quoted with all the digits mpmath gave.
#![allow(clippy::excessive_precision)]

use approx::assert_relative_eq;
use oscillate::numeric::identities::{check_random, check_system, TOLERANCE};
use oscillate::numeric::integrate::{integrate, Tolerances};
use oscillate::numeric::simulate::Acceleration;
use oscillate::ode::solve_text;
use oscillate::symbolic::compile::Program;
use oscillate::syntax::{read_equation, Context, Mode};
use proptest::prelude::*;
use std::collections::BTreeMap;
use std::process::Command;

fn run(args: &[&str]) -> (i32, String, String) {
    let out = Command::new(env!("CARGO_BIN_EXE_oscillate"))
        .args(args)
        .output()
        .expect("the binary runs");
    (
        out.status.code().unwrap_or(-1),
        String::from_utf8_lossy(&out.stdout).into_owned(),
        String::from_utf8_lossy(&out.stderr).into_owned(),
    )
}

fn json(args: &[&str]) -> serde_json::Value {
    let (code, stdout, stderr) = run(args);
    assert_eq!(code, 0, "{args:?} failed: {stderr}");
    serde_json::from_str(&stdout).expect("valid JSON")
}

#[test]
fn period_json_for_problem_2a_table() {
    let v = json(&[
        "period",
        "--length",
        "0.5",
        "--amplitude",
        "pi/4, pi/6, pi/50, pi/100",
        "--format",
        "json",
    ]);
    let rows = v.as_array().expect("an array for a list");
    assert_eq!(rows.len(), 4);
    // Reference values from mpmath (exercises/p2.toml).
    let expected = [
        1.4759581388662441826,
        1.4439339288735007393,
        1.4195771545376882114,
        1.4193144451143130083,
    ];
    for (row, want) in rows.iter().zip(expected) {
        assert_relative_eq!(row["exact"].as_f64().unwrap(), want, max_relative = 1e-14);
        assert_relative_eq!(
            row["small_angle"].as_f64().unwrap(),
            1.4192268951137287478,
            max_relative = 1e-14
        );
        assert_eq!(row["g"].as_f64(), Some(9.8));
        for key in ["length", "amplitude", "relative_difference"] {
            assert!(row.get(key).is_some(), "missing {key}");
        }
    }
}

#[test]
fn period_text_says_g_is_the_default() {
    let (code, stdout, _) = run(&["period", "--length", "1", "--amplitude", "0.1"]);
    assert_eq!(code, 0);
    assert!(stdout.contains("g = 9.8 (default"), "{stdout}");
}

#[test]
fn period_rejects_bad_input_with_reasons() {
    for (args, reason) in [
        (
            vec!["period", "--length", "0.5", "--amplitude", "pi"],
            "never swings",
        ),
        (
            vec!["period", "--length", "0.5", "--amplitude", "4"],
            "more than π",
        ),
        (
            vec!["period", "--length", "-1", "--amplitude", "0.5"],
            "length",
        ),
        (
            vec!["period", "--length", "0.5", "--amplitude", "pi/"],
            "needs something",
        ),
        // Degrees said twice would be converted twice (3° to 0.0009 rad).
        (
            vec!["period", "--length", "1", "--amplitude", "3°", "--degrees"],
            "not both",
        ),
        // An empty item of a list is a value lost in typing.
        (
            vec!["period", "--length", "1", "--amplitude", "0.1,,0.2"],
            "item 2 of the list is empty",
        ),
    ] {
        let (code, _, stderr) = run(&args);
        assert_eq!(code, 2, "{args:?}");
        assert!(stderr.contains(reason), "{args:?}: {stderr}");
    }
    // A negative angle has the period of its size.
    let a = json(&[
        "period",
        "--length",
        "0.5",
        "--amplitude",
        "-pi/4",
        "--format",
        "json",
    ]);
    let b = json(&[
        "period",
        "--length",
        "0.5",
        "--amplitude",
        "pi/4",
        "--format",
        "json",
    ]);
    assert_eq!(a["exact"], b["exact"]);
}

#[test]
fn problems_1_and_6_agree_with_the_commands() {
    // Problem 1: g = 4π²l/T² ≈ 10.07; the small-angle period with that g is 1.4 s.
    let g = 4.0 * std::f64::consts::PI.powi(2) * 0.5 / 1.4f64.powi(2);
    assert_relative_eq!(g, 10.0710248990707741, max_relative = 1e-15);
    let v = json(&[
        "period",
        "--length",
        "0.5",
        "--amplitude",
        "1e-9",
        "--g",
        &g.to_string(),
        "--format",
        "json",
    ]);
    assert_relative_eq!(
        v["small_angle"].as_f64().unwrap(),
        1.4,
        max_relative = 1e-12
    );
    // Problem 6: the earth tunnel is x'' = -(g/R) x; its period 2π√(R/g) in minutes ≈ 84.3.
    let r_feet = 3950.0 * 5280.0;
    let v = json(&[
        "period",
        "--length",
        &r_feet.to_string(),
        "--amplitude",
        "1e-9",
        "--g",
        "32.17",
        "--format",
        "json",
    ]);
    let minutes = v["small_angle"].as_f64().unwrap() / 60.0;
    assert!((minutes - 84.3).abs() < 0.05, "{minutes}");
    // The centre speed √(gR) ≈ 17,660 mph is the amplitude of x' in the solution.
    let s = solve_text(
        "x'' + (32.17/(3950*5280))*x = 0",
        Some("3950*5280"),
        Some("0"),
        &[],
    )
    .unwrap();
    let p = s.particular.unwrap();
    let v = oscillate::symbolic::diff::differentiate(&p, "t", "t");
    let quarter = minutes * 60.0 / 4.0;
    let speed = Program::compile(&v, &["t"]).unwrap().eval(&[quarter]).abs() * 3600.0 / 5280.0;
    assert!((speed - 17_660.0).abs() < 5.0, "{speed}");
}

#[track_caller]
fn simulated_matches_closed_form(equation: &str, x0: &str, v0: &str, until: f64) {
    let eq = read_equation(equation, &Context::open(Mode::Equation))
        .unwrap()
        .value;
    let f = Acceleration::from_equation(&eq, &BTreeMap::new()).unwrap();
    let rows = integrate(
        f.function(),
        x0.parse().unwrap(),
        v0.parse().unwrap(),
        until,
        until / 50.0,
        Tolerances::TIGHT,
    )
    .unwrap();
    let s = solve_text(equation, Some(x0), Some(v0), &[]).unwrap();
    let exact = Program::compile(&s.particular.unwrap(), &["t"]).unwrap();
    let size = rows.iter().map(|r| r.x.abs()).fold(0.0, f64::max);
    for r in &rows {
        let want = exact.eval(&[r.t]);
        assert!(
            (r.x - want).abs() <= 1e-9 * size,
            "{equation} at t = {}: {} vs {want}",
            r.t,
            r.x
        );
    }
    assert_eq!(rows.last().map(|r| r.t), Some(until));
}

#[test]
fn simulate_agrees_with_the_closed_form_for_linear_equations() {
    simulated_matches_closed_form("5x'' + 20x' + 10x = 0", "2", "0", 10.0);
    simulated_matches_closed_form("5x'' + 5x' + 10x = 0", "2", "1", 20.0);
    simulated_matches_closed_form("x'' + 4x' + 4x = 0", "-0.5", "-2", 8.0);
    simulated_matches_closed_form("x'' + 9x = 0", "1", "0", 10.0);
    simulated_matches_closed_form("5 x'' = -20 x' - 10 x", "2", "0", 10.0);
}

#[test]
fn simulate_pendulum_returns_after_one_exact_period() {
    let period =
        oscillate::numeric::period::exact_period(0.5, 9.8, std::f64::consts::FRAC_PI_4).unwrap();
    let (code, stdout, stderr) = run(&[
        "simulate",
        "x'' = -(9.8/0.5)*sin(x)",
        "--x0",
        "pi/4",
        "--v0",
        "0",
        "--until",
        &period.to_string(),
        "--format",
        "json",
    ]);
    assert_eq!(code, 0, "{stderr}");
    let v: serde_json::Value = serde_json::from_str(&stdout).unwrap();
    let rows = v["rows"].as_array().unwrap();
    let last = rows.last().unwrap();
    assert_eq!(last["t"].as_f64(), Some(period));
    assert!((last["x"].as_f64().unwrap() - std::f64::consts::FRAC_PI_4).abs() < 1e-9);
    assert_eq!(rows.len(), 101);
}

#[test]
fn simulate_csv_rows_and_linear_comparison() {
    let (code, stdout, stderr) = run(&[
        "simulate",
        "x'' = -(g/l)*sin(x)",
        "--param",
        "g=9.8",
        "--param",
        "l=1",
        "--x0",
        "0.1",
        "--v0",
        "0",
        "--until",
        "1",
        "--step",
        "0.3",
        "--compare",
        "linear",
    ]);
    assert_eq!(code, 0, "{stderr}");
    let lines: Vec<&str> = stdout.lines().collect();
    assert_eq!(lines[0], "t,x,v,linear");
    let times: Vec<f64> = lines[1..]
        .iter()
        .map(|l| l.split(',').next().unwrap().parse().unwrap())
        .collect();
    assert_eq!(times.len(), 5);
    assert_eq!(times[0], 0.0);
    assert_eq!(*times.last().unwrap(), 1.0);
    // At 0.1 rad the linearisation is close but not equal.
    for l in &lines[1..] {
        let cols: Vec<f64> = l.split(',').map(|c| c.parse().unwrap()).collect();
        assert!((cols[1] - cols[3]).abs() < 2e-3, "{l}");
    }
}

#[test]
fn simulate_errors_are_clear() {
    for (args, reason) in [
        (
            vec![
                "simulate",
                "x'' = -sin(x)",
                "--x0",
                "1",
                "--v0",
                "0",
                "--until",
                "-1",
            ],
            "the end time must be a finite positive number",
        ),
        (
            vec![
                "simulate",
                "x'' = -k*x",
                "--x0",
                "1",
                "--v0",
                "0",
                "--until",
                "1",
            ],
            "`k` has no value",
        ),
        (
            vec![
                "simulate",
                "x''' = -x",
                "--x0",
                "1",
                "--v0",
                "0",
                "--until",
                "1",
            ],
            "second order",
        ),
        (
            vec![
                "simulate",
                "(x'')^2 = -x",
                "--x0",
                "1",
                "--v0",
                "0",
                "--until",
                "1",
            ],
            "linearly",
        ),
        (
            vec![
                "simulate",
                "x'' = -x +",
                "--x0",
                "1",
                "--v0",
                "0",
                "--until",
                "1",
            ],
            "needs something",
        ),
    ] {
        let (code, _, stderr) = run(&args);
        assert_eq!(code, 2, "{args:?}");
        assert!(stderr.contains(reason), "{args:?}: {stderr}");
    }
}

#[test]
fn identities_hold_for_random_systems() {
    let v = json(&[
        "identities",
        "--cases",
        "10",
        "--seed",
        "3",
        "--format",
        "json",
    ]);
    let ids = v["identities"].as_array().unwrap();
    assert_eq!(ids.len(), 2);
    for (i, id) in ["5a", "5b"].iter().enumerate() {
        assert_eq!(ids[i]["id"], *id);
        assert_eq!(ids[i]["cases"], 10);
        assert_eq!(ids[i]["holds"], true);
        assert!(ids[i]["max_relative_error"].as_f64().unwrap() <= TOLERANCE);
    }
}

#[test]
fn identities_for_one_system_from_rest_and_with_v0() {
    let v = json(&[
        "identities",
        "--equation",
        "5x'' + 5x' + 10x = 0",
        "--x0",
        "2",
        "--format",
        "json",
    ]);
    let maxima = v["maxima"].as_array().unwrap();
    assert!(maxima.len() >= 3);
    assert_eq!(maxima[0]["t"].as_f64(), Some(0.0));
    let period = v["period"].as_f64().unwrap();
    assert_relative_eq!(
        period,
        2.0 * std::f64::consts::PI / (2.0f64 - 0.25).sqrt(),
        max_relative = 1e-14
    );
    assert_relative_eq!(
        maxima[1]["t"].as_f64().unwrap(),
        period,
        max_relative = 1e-9
    );
    assert!(v["note"].is_null());
    // With v0 ≠ 0 the maxima are still T apart (5b holds), but off t = 0:
    // 5a fails as stated, by how far they are off (exit 1).
    let (code, stdout, stderr) = run(&[
        "identities",
        "--equation",
        "5x'' + 5x' + 10x = 0",
        "--x0",
        "2",
        "--v0",
        "1",
        "--format",
        "json",
    ]);
    assert_eq!(code, 1, "{stderr}");
    let w: serde_json::Value = serde_json::from_str(&stdout).unwrap();
    let maxima = w["maxima"].as_array().unwrap();
    let first = maxima[0]["t"].as_f64().unwrap();
    assert!(first > 0.0, "the first maximum moves");
    assert_eq!(w["identities"][0]["holds"], false);
    assert_relative_eq!(
        w["identities"][0]["max_relative_error"].as_f64().unwrap(),
        first / period,
        max_relative = 1e-6
    );
    assert_eq!(w["identities"][1]["holds"], true);
    assert!(w["note"].as_str().unwrap().contains("still spaced by T"));
    // Released from rest below equilibrium, t = 0 is a minimum: 5a fails as
    // stated (exit 1, and the text says FAILS), 5b holds, and a note says why.
    let (code, stdout, _) = run(&[
        "identities",
        "--equation",
        "5x'' + 5x' + 10x = 0",
        "--x0",
        "-2",
    ]);
    assert_eq!(code, 1, "{stdout}");
    assert!(
        stdout.contains("5a (maxima at t = 0, T, 2T, …) FAILS"),
        "{stdout}"
    );
    assert!(
        stdout.contains("5b (x1/x2 = e^(cT/(2m))) holds"),
        "{stdout}"
    );
    assert!(stdout.contains("t = 0 is a minimum"), "{stdout}");
    let (code, stdout, _) = run(&[
        "identities",
        "--equation",
        "5x'' + 5x' + 10x = 0",
        "--x0",
        "2",
    ]);
    assert_eq!(code, 0);
    assert!(
        stdout.contains("5a (maxima at t = 0, T, 2T, …) holds"),
        "{stdout}"
    );
    let (code, _, stderr) = run(&[
        "identities",
        "--equation",
        "x'' + 2x' + 5x = 0",
        "--x0",
        "0",
        "--v0",
        "0",
    ]);
    assert_eq!(code, 2);
    assert!(stderr.contains("stays at rest"), "{stderr}");
    let (code, _, stderr) = run(&[
        "check",
        "x'' + x = 0",
        "--x0",
        "1",
        "--v0",
        "0",
        "--answer",
        "cos(t)",
        "--tolerance",
        "-1",
    ]);
    assert_eq!(code, 2);
    assert!(
        stderr.contains("--tolerance must be a positive number"),
        "{stderr}"
    );
    let (code, _, stderr) = run(&[
        "identities",
        "--equation",
        "5x'' + 20x' + 10x = 0",
        "--x0",
        "2",
    ]);
    assert_eq!(code, 2);
    assert!(stderr.contains("underdamped"), "{stderr}");
}

/// 5a's verdict follows what the claim needs (a maximum at t = 0), not
/// whether v0 is typed as exactly 0: it moves continuously with v0, holds
/// while the first maximum is within the tolerance of a multiple of T, and
/// fails past it, from either side.
#[test]
fn identities_5a_depends_on_where_the_maxima_are_not_on_v0_being_zero() {
    let verdict = |v0: &str| {
        let (code, stdout, stderr) = run(&[
            "identities",
            "--equation",
            "5x'' + 5x' + 10x = 0",
            "--x0",
            "2",
            "--v0",
            v0,
            "--format",
            "json",
        ]);
        let v: serde_json::Value = serde_json::from_str(&stdout).expect(&stderr);
        let error = v["identities"][0]["max_relative_error"].as_f64().unwrap();
        (code, v["identities"][0]["holds"].as_bool().unwrap(), error)
    };
    let (code, holds, at_rest) = verdict("0");
    assert!(code == 0 && holds && at_rest <= TOLERANCE);
    for v0 in ["1e-12", "-1e-12"] {
        let (code, holds, error) = verdict(v0);
        assert!(code == 0 && holds && error <= TOLERANCE, "{v0}: {error}");
    }
    for v0 in ["1e-6", "-1e-6", "1", "-1"] {
        let (code, holds, error) = verdict(v0);
        assert!(code == 1 && !holds && error > TOLERANCE, "{v0}: {error}");
    }
    // The error grows with |v0|: it measures how far the maxima moved.
    assert!(verdict("1e-6").2 < verdict("1e-3").2);
}

/// Near critical damping (m = 1, k = 4, critical at c = 4) each maximum is
/// 10^38 (c = 3.99) or 10^122 (c = 3.999) times the next. Both identities
/// are checked there, and each reported maximum is compared with the closed
/// form evaluated here in floating point, x(t) = e^(−bt)(cos ωt + (b/ω) sin
/// ωt), b = c/2, ω = √(4 − b²), as are the two sides of 5b. Past c = 4
/// (overdamped) the system is refused, however close.
#[test]
fn identities_near_critical_damping_from_both_sides() {
    for (c, shown) in [(3.99, 5), (3.999, 3)] {
        let equation = format!("x'' + {c} x' + 4x = 0");
        let v = json(&[
            "identities",
            "--equation",
            &equation,
            "--x0",
            "1",
            "--format",
            "json",
        ]);
        let b: f64 = c / 2.0;
        let omega = (4.0 - b * b).sqrt();
        let period = std::f64::consts::TAU / omega;
        assert_relative_eq!(v["period"].as_f64().unwrap(), period, max_relative = 1e-12);
        for id in v["identities"].as_array().unwrap() {
            assert_eq!(id["holds"], true, "c = {c}: {id}");
        }
        for list in ["maxima", "maxima_integrated"] {
            let maxima = v[list].as_array().unwrap();
            // Maxima below the smallest double are not listed.
            assert_eq!(maxima.len(), shown, "c = {c}: {list}");
            let x = |t: f64| (-b * t).exp() * ((omega * t).cos() + b / omega * (omega * t).sin());
            let points: Vec<(f64, f64)> = maxima
                .iter()
                .map(|m| (m["t"].as_f64().unwrap(), m["x"].as_f64().unwrap()))
                .collect();
            for (n, &(t, value)) in points.iter().enumerate() {
                assert!(
                    (t - n as f64 * period).abs() <= 1e-9 * period,
                    "{list} {n}: {t}"
                );
                assert!(value.is_normal());
                assert_relative_eq!(value, x(t), max_relative = 1e-6);
            }
            for pair in points.windows(2) {
                // 5b, both sides in floating point.
                assert_relative_eq!(
                    pair[0].1 / pair[1].1,
                    (c * period / 2.0).exp(),
                    max_relative = 1e-9
                );
            }
        }
    }
    for c in ["4.001", "4.01"] {
        let (code, _, stderr) = run(&[
            "identities",
            "--equation",
            &format!("x'' + {c} x' + 4x = 0"),
            "--x0",
            "1",
        ]);
        assert_eq!(code, 2, "{c}");
        assert!(
            stderr.contains("this system is overdamped"),
            "{c}: {stderr}"
        );
    }
    // Closer still, the second maximum is 10^-386 of the first: said, not
    // "step size too small".
    let (code, _, stderr) = run(&[
        "identities",
        "--equation",
        "x'' + 3.9999 x' + 4x = 0",
        "--x0",
        "1",
    ]);
    assert_eq!(code, 2);
    assert!(
        stderr.contains("ζ = 0.999975 is so close to critical damping")
            && stderr.contains("10^386"),
        "{stderr}"
    );
}

/// Every double below π is an angle with a period, the double nearest π
/// (3.141592653589793, 1.2e-16 below it) included; π itself, typed as a
/// symbol or as 180°, is the inverted pendulum and has none.
#[test]
fn period_accepts_every_number_below_pi_and_refuses_pi_itself() {
    let v = json(&[
        "period",
        "--length",
        "1",
        "--amplitude",
        "3.141592653589793",
        "--format",
        "json",
    ]);
    // K = ln(4/kc) + O(kc²) with kc = cos(α/2) = sin(π − α)/2.
    let alpha = std::f64::consts::PI;
    let k = (4.0 / (alpha.sin() / 2.0)).ln();
    assert_relative_eq!(
        v["exact"].as_f64().unwrap(),
        4.0 * (1.0_f64 / 9.8).sqrt() * k,
        max_relative = 1e-12
    );
    let upright = "never swings, so it has no period";
    for (args, reason) in [
        (vec!["--amplitude", "pi"], upright),
        (vec!["--amplitude", "-pi"], upright),
        (vec!["--amplitude", "180°"], upright),
        (vec!["--amplitude", "180", "--degrees"], upright),
        (
            vec!["--amplitude", "acos(-1)"],
            "π in size (180°) to double precision",
        ),
        // Just above π, though it rounds to the same double as π.
        (vec!["--amplitude", "3.1415926535897933"], "more than π"),
        (vec!["--amplitude", "200°"], "more than π"),
        // Degrees typed without their sign: the hint is true of 180.
        (
            vec!["--amplitude", "180"],
            "180°, which is π: the inverted pendulum",
        ),
        (vec!["--amplitude", "45"], "if you meant 45°, type `45°`"),
    ] {
        let all = [&["period", "--length", "1"][..], &args[..]].concat();
        let (code, _, stderr) = run(&all);
        assert_eq!(code, 2, "{args:?}");
        assert!(stderr.contains(reason), "{args:?}: {stderr}");
        assert!(!stderr.contains("if you meant 3.14"), "{args:?}: {stderr}");
    }
    let (code, _, stderr) = run(&["period", "--length", "1", "--amplitude", "200°"]);
    assert_eq!(code, 2);
    assert!(!stderr.contains("if you meant"), "{stderr}");
    // The pendulum figure reads its angle the same way.
    let (code, _, stderr) = run(&[
        "plot",
        "pendulum",
        "--length",
        "1",
        "--amplitude",
        "pi",
        "--out",
        "-",
    ]);
    assert_eq!(code, 2);
    assert!(stderr.contains(upright), "{stderr}");
}

/// The step budget's advice names options the command has: `simulate` has
/// --until and --step, `plot pendulum` only --until.
#[test]
fn the_step_budget_advice_names_the_commands_own_options() {
    let (code, _, stderr) = run(&[
        "plot",
        "pendulum",
        "--length",
        "1e-9",
        "--amplitude",
        "1",
        "--until",
        "20",
        "--out",
        "-",
    ]);
    assert_eq!(code, 2);
    assert!(
        stderr.contains("solver steps in all") && stderr.contains("shorter --until"),
        "{stderr}"
    );
    assert!(!stderr.contains("--step"), "{stderr}");
    let (code, _, stderr) = run(&[
        "simulate",
        "x'' = -1e6*x",
        "--x0",
        "1",
        "--v0",
        "0",
        "--until",
        "10000",
        "--step",
        "10",
    ]);
    assert_eq!(code, 2);
    assert!(
        stderr.contains("solver steps in all") && stderr.contains("shorter --until"),
        "{stderr}"
    );
}

proptest! {
    #![proptest_config(ProptestConfig { cases: 12, rng_seed: proptest::test_runner::RngSeed::Fixed(0x05c1_11a7e), ..ProptestConfig::default() })]

    /// Problem 5 as a property: for any underdamped system released from
    /// rest, the maxima are nT apart and shrink by e^(cT/(2m)).
    #[test]
    fn problem_5_holds(m in 0.5f64..10.0, k in 0.5f64..50.0, zeta in 0.02f64..0.5, x0 in 0.1f64..10.0) {
        let c = 2.0 * zeta * (m * k).sqrt();
        let report = check_system(m, c, k, x0, 0.0).unwrap();
        prop_assert!(report.spacing_error <= TOLERANCE, "spacing {}", report.spacing_error);
        prop_assert!(report.ratio_error <= TOLERANCE, "ratio {}", report.ratio_error);
        prop_assert_eq!(report.maxima[0].t, 0.0);
    }
}

#[test]
fn random_identities_are_deterministic() {
    assert_eq!(check_random(3, 9).unwrap(), check_random(3, 9).unwrap());
}

/// `simulate` reads initial values typed after the equation, as `solve` does: the
/// same rows as with `--x0` and `--v0` (the linear comparison too), the equation
/// echoed without them, and clear errors when one is missing or given twice.
#[test]
fn simulate_reads_initial_values_typed_after_the_equation() {
    let rest = ["--until", "2", "--compare", "linear", "--format", "json"];
    let typed = json(
        &[
            &["simulate", "x'' = -4 sin(x), x(0) = 0.2, x'(0) = 0"],
            &rest[..],
        ]
        .concat(),
    );
    let flags = json(
        &[
            &["simulate", "x'' = -4 sin(x)", "--x0", "0.2", "--v0", "0"],
            &rest[..],
        ]
        .concat(),
    );
    assert_eq!(typed["rows"], flags["rows"]);
    assert!(typed["rows"][1]["linear"].is_number());
    assert_eq!(typed["equation"], "x'' = -4 sin(x)");
    let (code, _, err) = run(&["simulate", "x'' = -4 sin(x), x(0) = 0.2", "--until", "1"]);
    assert_eq!(code, 2);
    assert!(err.contains("x(0) is given but not x'(0)"), "{err}");
    let (code, _, err) = run(&["simulate", "x'' = -4 sin(x)", "--until", "1"]);
    assert_eq!(code, 2);
    assert!(err.contains("give both initial values"), "{err}");
    let (code, _, err) = run(&[
        "simulate",
        "x'' = -4 sin(x), x'(0) = 0, x(0) = 1",
        "--x0",
        "1",
        "--until",
        "1",
    ]);
    assert_eq!(code, 2);
    assert!(err.contains("x(0) is given twice"), "{err}");
}

#[test]
fn a_value_for_no_symbol_of_the_equation_is_refused() {
    let fails = |args: &[&str], needles: &[&str]| {
        let (code, _, stderr) = run(args);
        assert_eq!(code, 2, "{args:?}");
        for needle in needles {
            assert!(stderr.contains(needle), "{args:?}: {stderr}");
        }
    };
    let stdout = |args: &[&str]| {
        let (code, stdout, stderr) = run(args);
        assert_eq!(code, 0, "{args:?}: {stderr}");
        stdout
    };
    // `K` for `k` would be ignored: check would draw k at random, solve would
    // keep the letter. Every command that takes --param refuses it, naming
    // the symbols there are and the likely one.
    let wanted = &[
        "a value is given for `K`",
        "did you mean `k`? names are case-sensitive",
        "the symbols there are k, m",
    ];
    fails(
        &[
            "solve",
            "m x'' + k x = 0",
            "--param",
            "K=10",
            "--param",
            "m=1",
        ],
        wanted,
    );
    fails(
        &[
            "check",
            "m x'' + k x = 0",
            "--param",
            "K=10",
            "--param",
            "m=1",
            "--x0",
            "1",
            "--v0",
            "0",
            "--answer",
            "cos(sqrt(10) t)",
        ],
        wanted,
    );
    fails(
        &[
            "plot",
            "m x'' + k x = 0",
            "--param",
            "K=10",
            "--param",
            "m=1",
            "--x0",
            "1",
            "--v0",
            "0",
            "--out",
            "/dev/null",
        ],
        wanted,
    );
    fails(
        &[
            "simulate",
            "m x'' + k x = 0",
            "--param",
            "K=10",
            "--param",
            "m=1",
            "--x0",
            "1",
            "--v0",
            "0",
            "--until",
            "1",
        ],
        wanted,
    );
    fails(
        &["solve", "x'' + 4x = 0", "--param", "q=3"],
        &["`q`", "it has no symbols to give values to"],
    );
    // A symbol of the initial values only, typed after the equation or as a
    // flag, is a symbol all the same.
    let text = stdout(&[
        "solve",
        "x'' + 4x = 0, x(0) = A, x'(0) = 0",
        "--param",
        "A=2",
    ]);
    assert!(text.contains("2·cos(2·t)"), "{text}");
    let text = stdout(&[
        "check",
        "x'' + 4x = 0",
        "--x0",
        "A",
        "--v0",
        "0",
        "--param",
        "A=1",
        "--answer",
        "cos(2t)",
    ]);
    assert!(text.contains("verdict:  correct"), "{text}");
    // A name that only the answer (check) or --until and --step (simulate)
    // read is used all the same.
    let text = stdout(&[
        "check",
        "x'' + 4x = 0",
        "--x0",
        "1",
        "--v0",
        "0",
        "--param",
        "A=1",
        "--answer",
        "x(t) = A cos(2t)",
    ]);
    assert!(text.contains("verdict:  correct"), "{text}");
    let text = stdout(&[
        "simulate", "x'' = -x", "--x0", "1", "--v0", "0", "--param", "T=3", "--param", "H=1",
        "--until", "T", "--step", "H",
    ]);
    assert!(text.lines().last().unwrap().starts_with("3,"), "{text}");
}
