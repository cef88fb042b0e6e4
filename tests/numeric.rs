//! Numeric module: pendulum periods against a 50-digit reference, integration against
//! closed forms, root finding and maxima.

use std::f64::consts::{FRAC_PI_2, FRAC_PI_4, PI, TAU};

use approx::{assert_abs_diff_eq, assert_relative_eq};
use oscillate::numeric::integrate::{
    integrate, state_at, IntegrateError, Sample, Tolerances, MAX_ROWS,
};
use oscillate::numeric::period::{exact_period, period_report, small_angle_period, PeriodError};
use oscillate::numeric::roots::{brent, local_maxima, RootError};
use proptest::prelude::*;

/// The largest f64 below π (`f64::next_down` needs Rust 1.86; the crate supports 1.80).
const BELOW_PI: f64 = 3.141_592_653_589_792_7;

/// The reference periods, generated offline by `tests/data/periods.py` (mpmath, 50 digits,
/// on the exact binary values of the f64 inputs).
const PERIODS_CSV: &str = include_str!("data/periods.csv");

/// The largest relative error of `exact_period` over the reference table, measured, is
/// 3.3e-16 (1.5 ulp; at α = 2 and α = π − 1e-3). The bound is six times that, leaving room
/// for another platform's `cos` and `sqrt`. For comparison, `ellip::ellipk(sin²(α/2))`
/// reaches 2.8e-6 at α = π − 1e-6.
const PERIOD_RTOL: f64 = 2e-15;

/// One parsed row of the reference table.
struct Reference {
    length: f64,
    g: f64,
    amplitude: f64,
    exact: f64,
}

fn reference_rows() -> Vec<Reference> {
    let mut lines = PERIODS_CSV.lines();
    assert_eq!(lines.next(), Some("length,g,amplitude,exact"));
    lines
        .map(|line| {
            let fields: Vec<f64> = line
                .split(',')
                .map(|field| field.parse().expect("reference table holds numbers"))
                .collect();
            assert_eq!(fields.len(), 4, "row {line:?}");
            Reference {
                length: fields[0],
                g: fields[1],
                amplitude: fields[2],
                exact: fields[3],
            }
        })
        .collect()
}

/// Asserts that `exact_period` matches the reference within [`PERIOD_RTOL`].
#[track_caller]
fn check_period(length: f64, g: f64, amplitude: f64, expected: f64) {
    let got = exact_period(length, g, amplitude).expect("valid pendulum");
    assert_relative_eq!(got, expected, max_relative = PERIOD_RTOL, epsilon = 0.0);
}

#[test]
fn exact_period_matches_mpmath_table() {
    let rows = reference_rows();
    assert_eq!(rows.len(), 3 * 2 * 13);
    for row in &rows {
        check_period(row.length, row.g, row.amplitude, row.exact);
        // T is even in α.
        check_period(row.length, row.g, -row.amplitude, row.exact);
    }
}

#[test]
fn exact_period_at_179_degrees() {
    let alpha = 179f64.to_radians();
    let expected = reference_rows()
        .into_iter()
        .find(|row| row.length == 0.5 && row.g == 9.8 && row.amplitude == alpha)
        .expect("179° is in the table")
        .exact;
    check_period(0.5, 9.8, alpha, expected);
    let report = period_report(0.5, 9.8, alpha).unwrap();
    assert_eq!(report.exact, exact_period(0.5, 9.8, alpha).unwrap());
    // Near the top the swing takes almost four small-angle periods.
    assert_relative_eq!(
        report.exact / report.small_angle,
        3.901,
        max_relative = 1e-3
    );
}

#[test]
fn exact_period_just_below_pi_stays_finite() {
    // The largest f64 amplitude accepted: π − 4.4e-16, where K ≈ ln(8/(π − α)) ≈ 37.
    let alpha = BELOW_PI;
    let t = exact_period(1.0, 9.8, alpha).unwrap();
    let k = t / (4.0 * (1.0_f64 / 9.8).sqrt());
    // mpmath: K(sin²(α/2)) for this α, 50 digits.
    assert_relative_eq!(k, 37.186_401_012_065_3, max_relative = PERIOD_RTOL);
}

#[test]
fn exact_period_at_the_double_nearest_pi() {
    // `PI` is π − 1.2246e-16 (which is sin(PI)), an angle below π with a finite
    // period: K(k) with complementary modulus kc = cos(PI/2) = sin((π − PI)/2),
    // where K = ln(4/kc) + O(kc²).
    let t = exact_period(1.0, 9.8, PI).unwrap();
    let k = t / (4.0 * (1.0_f64 / 9.8).sqrt());
    let kc = PI.sin() / 2.0;
    assert_relative_eq!(k, (4.0 / kc).ln(), max_relative = 1e-14);
    assert_eq!(exact_period(1.0, 9.8, -PI), Ok(t));
}

#[test]
fn exact_period_problem_2a_against_small_angle() {
    // Problem 2(a): l = 50 cm. The relative differences are K(sin(α/2))/(π/2) − 1 (mpmath).
    for (alpha, difference) in [
        (FRAC_PI_4, 0.039_973_343_196_803_86),
        (PI / 6.0, 0.017_408_797_595_956_005),
        (PI / 50.0, 0.000_246_795_931_760_718_1),
        (PI / 100.0, 0.000_061_688_515_688_144_99),
    ] {
        let report = period_report(0.5, 9.8, alpha).unwrap();
        assert_eq!(report.small_angle, small_angle_period(0.5, 9.8));
        assert_relative_eq!(report.relative_difference, difference, max_relative = 1e-9);
    }
}

#[test]
fn zero_amplitude_gives_small_angle_period() {
    assert_eq!(
        exact_period(0.5, 9.8, 0.0).unwrap(),
        small_angle_period(0.5, 9.8)
    );
    assert_eq!(
        exact_period(0.5, 9.8, -0.0).unwrap(),
        small_angle_period(0.5, 9.8)
    );
    assert_relative_eq!(
        small_angle_period(1.0, 9.8),
        TAU / 9.8f64.sqrt(),
        max_relative = 1e-15
    );
    let report = period_report(1.0, 9.8, 0.0).unwrap();
    assert_eq!(report.relative_difference, 0.0);
}

#[test]
fn period_errors_are_typed() {
    use PeriodError::*;
    assert_eq!(
        exact_period(0.0, 9.8, 0.1),
        Err(InvalidLength { length: 0.0 })
    );
    assert_eq!(
        exact_period(-1.0, 9.8, 0.1),
        Err(InvalidLength { length: -1.0 })
    );
    assert!(matches!(
        exact_period(f64::NAN, 9.8, 0.1),
        Err(InvalidLength { .. })
    ));
    assert_eq!(
        exact_period(f64::INFINITY, 9.8, 0.1),
        Err(InvalidLength {
            length: f64::INFINITY
        })
    );
    assert_eq!(exact_period(1.0, 0.0, 0.1), Err(InvalidGravity { g: 0.0 }));
    assert_eq!(
        exact_period(1.0, -9.8, 0.1),
        Err(InvalidGravity { g: -9.8 })
    );
    assert!(matches!(
        exact_period(1.0, f64::NAN, 0.1),
        Err(InvalidGravity { .. })
    ));
    assert!(matches!(
        exact_period(1.0, 9.8, f64::NAN),
        Err(NonFiniteAmplitude { .. })
    ));
    assert_eq!(
        exact_period(1.0, 9.8, f64::NEG_INFINITY),
        Err(NonFiniteAmplitude {
            amplitude: f64::NEG_INFINITY
        })
    );
    // Every double above `PI` is above π; `PI` itself is below it (see
    // `exact_period_at_the_double_nearest_pi`).
    let above_pi = f64::from_bits(PI.to_bits() + 1);
    for amplitude in [above_pi, -above_pi, 3.5, -4.0, 100.0] {
        assert_eq!(
            exact_period(1.0, 9.8, amplitude),
            Err(AmplitudeTooLarge { amplitude })
        );
    }
    assert_eq!(
        exact_period(1e308, 1e-308, 0.1),
        Err(OutOfRange {
            length: 1e308,
            g: 1e-308
        })
    );
    assert!(matches!(
        period_report(1.0, 9.8, above_pi),
        Err(AmplitudeTooLarge { .. })
    ));
    assert!(small_angle_period(-1.0, -9.8).is_nan());
    // Messages are lowercase and say what to do.
    let message = exact_period(1.0, 9.8, 3.5).unwrap_err().to_string();
    assert!(message.starts_with("the amplitude"), "{message}");
    assert!(message.contains("|α| < π"), "{message}");
}

#[test]
fn extreme_but_valid_scales_still_work() {
    // l/g underflows, but √l/√g does not.
    let t = exact_period(1e-300, 1e300, 0.5).unwrap();
    let expected = exact_period(1.0, 1.0, 0.5).unwrap() * 1e-300;
    assert_relative_eq!(t, expected, max_relative = 1e-14);
}

#[test]
fn period_report_serializes_named_fields() {
    // Serialize is derived; check the field set through the Debug form rather than adding a
    // JSON dependency to this module's tests.
    let report = period_report(0.5, 9.8, FRAC_PI_4).unwrap();
    let debug = format!("{report:?}");
    for field in [
        "length",
        "g",
        "amplitude",
        "small_angle",
        "exact",
        "relative_difference",
    ] {
        assert!(debug.contains(field), "{debug}");
    }
}

proptest! {
    #![proptest_config(ProptestConfig { cases: 256, rng_seed: proptest::test_runner::RngSeed::Fixed(0x05c1_11a7e), ..ProptestConfig::default() })]

    #[test]
    fn period_is_even_and_above_small_angle(
        length in 0.01f64..100.0,
        g in 0.1f64..100.0,
        alpha in -BELOW_PI..PI,
    ) {
        let t = exact_period(length, g, alpha).unwrap();
        prop_assert_eq!(t, exact_period(length, g, -alpha).unwrap());
        prop_assert!(t >= small_angle_period(length, g));
    }

    #[test]
    fn period_grows_with_amplitude(alpha in 0.0f64..PI, delta in 1e-3f64..1e-2) {
        let lower = exact_period(1.0, 9.8, alpha).unwrap();
        let upper = exact_period(1.0, 9.8, (alpha + delta).min(BELOW_PI)).unwrap();
        prop_assert!(upper >= lower);
    }
}

// ---------------------------------------------------------------------------------------
// Integration
// ---------------------------------------------------------------------------------------

/// Asserts every sample matches the closed form `exact(t) = (x, v)` to 1e-9.
#[track_caller]
fn check_against(samples: &[Sample], exact: impl Fn(f64) -> (f64, f64)) {
    for sample in samples {
        let (x, v) = exact(sample.t);
        assert_abs_diff_eq!(sample.x, x, epsilon = 1e-9);
        assert_abs_diff_eq!(sample.v, v, epsilon = 1e-9);
    }
}

#[test]
fn undamped_spring_matches_closed_form() {
    // Section figure: k = 10, m = 5, x0 = 2, so x = 2 cos(√2 t) (8.5.25).
    let (k, m, x0) = (10.0, 5.0, 2.0);
    let a = f64::sqrt(k / m);
    let rows = integrate(
        |_, x, _| -(k / m) * x,
        x0,
        0.0,
        30.0,
        0.1,
        Tolerances::TIGHT,
    )
    .unwrap();
    assert_eq!(rows.len(), 301);
    check_against(&rows, |t| (x0 * (a * t).cos(), -x0 * a * (a * t).sin()));
}

#[test]
fn underdamped_spring_with_initial_velocity_matches_closed_form() {
    // k = 10, m = 5, c = 5: b = 1, β = 1/2, ω = √(2 − 1/4); x0 = 2, v0 = 1.
    let (k, m, c, x0, v0) = (10.0, 5.0, 5.0, 2.0, 1.0);
    let beta = c / (2.0 * m);
    let omega = f64::sqrt(k / m - beta * beta);
    let b = (v0 + beta * x0) / omega;
    let exact = |t: f64| {
        let (s, co) = (omega * t).sin_cos();
        let decay = (-beta * t).exp();
        let x = decay * (x0 * co + b * s);
        let v = decay * (-beta * (x0 * co + b * s) + omega * (-x0 * s + b * co));
        (x, v)
    };
    let rows = integrate(
        |_, x, v| -(k / m) * x - (c / m) * v,
        x0,
        v0,
        20.0,
        0.05,
        Tolerances::TIGHT,
    )
    .unwrap();
    assert_eq!(rows.len(), 401);
    check_against(&rows, exact);
}

#[test]
fn pendulum_returns_after_one_exact_period() {
    let (length, g, alpha) = (0.5, 9.8, FRAC_PI_4);
    let period = exact_period(length, g, alpha).unwrap();
    let rows = integrate(
        |_, x, _| -(g / length) * x.sin(),
        alpha,
        0.0,
        period,
        period / 50.0,
        Tolerances::TIGHT,
    )
    .unwrap();
    let last = rows.last().unwrap();
    assert_eq!(last.t, period);
    assert_abs_diff_eq!(last.x, alpha, epsilon = 1e-9);
    assert_abs_diff_eq!(last.v, 0.0, epsilon = 1e-9);
    // Half a period later it is at −α (the swing is symmetric).
    let half = state_at(
        |_, x, _| -(g / length) * x.sin(),
        alpha,
        0.0,
        &[period / 2.0],
        Tolerances::TIGHT,
    )
    .unwrap();
    assert_abs_diff_eq!(half[0].x, -alpha, epsilon = 1e-9);
}

#[test]
fn pendulum_at_179_degrees_swings_back() {
    // With tight tolerances the nearly-inverted pendulum comes back to +179° after one
    // exact period instead of going over the top.
    let (length, g, alpha) = (0.5, 9.8, 179f64.to_radians());
    let period = exact_period(length, g, alpha).unwrap();
    let f = |_: f64, x: f64, _: f64| -(g / length) * x.sin();
    let end = state_at(f, alpha, 0.0, &[period / 2.0, period], Tolerances::TIGHT).unwrap();
    assert_abs_diff_eq!(end[0].x, -alpha, epsilon = 1e-6);
    assert_abs_diff_eq!(end[1].x, alpha, epsilon = 1e-6);
}

#[test]
fn rows_are_on_the_grid_with_until_last() {
    let f = |_: f64, x: f64, _: f64| -x;
    let times = |until: f64, step: f64| -> Vec<f64> {
        integrate(f, 1.0, 0.0, until, step, Tolerances::TIGHT)
            .unwrap()
            .iter()
            .map(|sample| sample.t)
            .collect()
    };
    assert_eq!(
        times(1.0, 0.3),
        vec![0.0, 0.3, 0.6, 0.8999999999999999, 1.0]
    );
    // 3 × 0.1 rounds to 0.30000000000000004: no near-duplicate last row.
    assert_eq!(times(0.3, 0.1), vec![0.0, 0.1, 0.2, 0.3]);
    assert_eq!(times(1.0, 0.1).len(), 11);
    assert_eq!(times(0.05, 0.1), vec![0.0, 0.05]);
    assert_eq!(times(2.0, 5.0), vec![0.0, 2.0]);
    let period = exact_period(1.0, 9.8, 1.0).unwrap();
    let t = times(period, period / 10.0);
    assert_eq!(t.len(), 11);
    assert_eq!(t[0], 0.0);
    assert_eq!(t[10], period);
    for (k, &time) in t.iter().enumerate().take(10) {
        assert_eq!(time, k as f64 * (period / 10.0));
    }
    // The first row is the initial state exactly.
    let rows = integrate(f, 0.25, -0.5, 1.0, 0.5, Tolerances::TIGHT).unwrap();
    assert_eq!(
        rows[0],
        Sample {
            t: 0.0,
            x: 0.25,
            v: -0.5
        }
    );
}

#[test]
fn state_at_matches_integrate_and_repeats_times() {
    let f = |_: f64, x: f64, v: f64| -4.0 * x - 0.1 * v;
    let grid = integrate(f, 1.0, 0.0, 2.0, 0.5, Tolerances::TIGHT).unwrap();
    let times: Vec<f64> = grid.iter().map(|s| s.t).collect();
    let direct = state_at(f, 1.0, 0.0, &times, Tolerances::TIGHT).unwrap();
    assert_eq!(grid, direct);
    let repeated = state_at(f, 1.0, 0.0, &[0.0, 0.0, 1.5, 1.5], Tolerances::TIGHT).unwrap();
    assert_eq!(repeated[0], repeated[1]);
    assert_eq!(repeated[2], repeated[3]);
    // Different segmentation, same answer to the tolerance.
    assert_abs_diff_eq!(repeated[2].x, grid[3].x, epsilon = 1e-12);
    assert!(state_at(f, 1.0, 0.0, &[], Tolerances::TIGHT)
        .unwrap()
        .is_empty());
}

#[test]
fn integrate_rejects_bad_arguments() {
    use IntegrateError::*;
    let f = |_: f64, x: f64, _: f64| -x;
    let tight = Tolerances::TIGHT;
    assert_eq!(
        integrate(f, 1.0, 0.0, 0.0, 0.1, tight),
        Err(InvalidUntil { until: 0.0 })
    );
    assert_eq!(
        integrate(f, 1.0, 0.0, -1.0, 0.1, tight),
        Err(InvalidUntil { until: -1.0 })
    );
    assert!(matches!(
        integrate(f, 1.0, 0.0, f64::NAN, 0.1, tight),
        Err(InvalidUntil { .. })
    ));
    assert!(matches!(
        integrate(f, 1.0, 0.0, f64::INFINITY, 0.1, tight),
        Err(InvalidUntil { .. })
    ));
    assert_eq!(
        integrate(f, 1.0, 0.0, 1.0, 0.0, tight),
        Err(InvalidStep { step: 0.0 })
    );
    assert_eq!(
        integrate(f, 1.0, 0.0, 1.0, -0.1, tight),
        Err(InvalidStep { step: -0.1 })
    );
    assert!(matches!(
        integrate(f, 1.0, 0.0, 1.0, f64::NAN, tight),
        Err(InvalidStep { .. })
    ));
    assert!(matches!(
        integrate(f, 1.0, 0.0, 10.0, 1e-6, tight),
        Err(TooManyRows { max: MAX_ROWS, .. })
    ));
    assert!(matches!(
        integrate(f, 1.0, 0.0, 1.0, f64::MIN_POSITIVE / 4.0, tight),
        Err(TooManyRows { .. })
    ));
    assert!(matches!(
        integrate(f, f64::NAN, 0.0, 1.0, 0.1, tight),
        Err(InvalidInitialState { .. })
    ));
    for (rtol, atol) in [
        (0.0, 1e-10),
        (1e-16, 1e-10),
        (1e-6, 0.0),
        (f64::NAN, 1e-6),
        (1e-6, -1.0),
    ] {
        assert_eq!(
            integrate(f, 1.0, 0.0, 1.0, 0.1, Tolerances { rtol, atol })
                .map_err(|e| matches!(e, InvalidTolerances { .. })),
            Err(true),
            "rtol {rtol}, atol {atol}"
        );
    }
    assert_eq!(
        state_at(f, 1.0, 0.0, &[0.5, 0.25], tight),
        Err(InvalidTime {
            index: 1,
            time: 0.25
        })
    );
    assert_eq!(
        state_at(f, 1.0, 0.0, &[-1.0], tight),
        Err(InvalidTime {
            index: 0,
            time: -1.0
        })
    );
    assert!(matches!(
        state_at(f, 1.0, 0.0, &[0.5, f64::NAN], tight),
        Err(InvalidTime { index: 1, .. })
    ));
}

#[test]
fn nan_from_f_is_reported_with_its_time() {
    use IntegrateError::*;
    // Undefined from the start.
    assert_eq!(
        integrate(|_, _, _| f64::NAN, 1.0, 0.0, 1.0, 0.1, Tolerances::TIGHT)
            .map_err(|e| matches!(e, NonFiniteAcceleration { t, .. } if t == 0.0)),
        Err(true)
    );
    // Defined only for t < 1 (√(1 − t) in a student's answer).
    let err = integrate(
        |t, _, _| (1.0 - t).sqrt(),
        0.0,
        0.0,
        2.0,
        0.25,
        Tolerances::TIGHT,
    )
    .unwrap_err();
    match err {
        NonFiniteAcceleration { t, a, .. } => {
            assert!(a.is_nan());
            assert!((1.0..1.0 + 1e-6).contains(&t), "t = {t}");
        }
        other => panic!("expected NonFiniteAcceleration, got {other:?}"),
    }
}

#[test]
fn blow_up_is_reported_with_its_time() {
    // x'' = x², x(0) = 1, x'(0) = 0 blows up at t* = ∫₁^∞ dx/√((2/3)(x³ − 1)) ≈ 2.97.
    let err = integrate(|_, x, _| x * x, 1.0, 0.0, 10.0, 0.5, Tolerances::TIGHT).unwrap_err();
    let t = match err {
        IntegrateError::StepSizeUnderflow { t }
        | IntegrateError::StepLimit { t, .. }
        | IntegrateError::NonFiniteState { t }
        | IntegrateError::NonFiniteAcceleration { t, .. } => t,
        other => panic!("unexpected error {other:?}"),
    };
    assert!((2.9..3.0).contains(&t), "t = {t}");
}

/// A span that needs more solver steps than a run may take in all (1.6
/// million periods of x'' = −10⁶x, once 29 s of work) stops at the budget
/// with an error that says so, in bounded time; a long span that needs few
/// steps is integrated.
#[test]
fn a_run_takes_at_most_the_total_step_budget() {
    use oscillate::numeric::integrate::MAX_TOTAL_STEPS;
    let started = std::time::Instant::now();
    let err = integrate(
        |_, x, _| -1e6 * x,
        1.0,
        0.0,
        10_000.0,
        10.0,
        Tolerances::TIGHT,
    )
    .unwrap_err();
    match err {
        IntegrateError::TotalStepLimit { t, steps } => {
            assert_eq!(steps, MAX_TOTAL_STEPS);
            assert!(t > 10.0 && t < 10_000.0, "t = {t}");
        }
        other => panic!("expected TotalStepLimit, got {other:?}"),
    }
    // The budget itself is the step count above; the clock only catches a
    // run that ignores it (the whole span is about eight times the budget's
    // steps), with room for a debug build on a busy 2-core machine (26 s
    // once, while four other builds ran).
    assert!(started.elapsed().as_secs() < 60, "{:?}", started.elapsed());
    // The library names no option: each command says what it can change.
    assert!(!err.to_string().contains("--"), "{err}");
    let slow = integrate(|_, x, _| -x, 1.0, 0.0, 10_000.0, 10.0, Tolerances::TIGHT).unwrap();
    assert_eq!(slow.len(), 1001);
}

// ---------------------------------------------------------------------------------------
// Roots and maxima
// ---------------------------------------------------------------------------------------

#[test]
fn brent_finds_roots_to_full_precision() {
    assert_eq!(brent(f64::cos, 0.0, 2.0, 0.0, 100), Ok(FRAC_PI_2));
    assert_eq!(brent(f64::cos, 2.0, 0.0, 0.0, 100), Ok(FRAC_PI_2));
    // Brent's own test function: x³ − 2x − 5 has its real root at 2.0945514815423265...
    let root = brent(|x| x * x * x - 2.0 * x - 5.0, 2.0, 3.0, 0.0, 100).unwrap();
    assert_relative_eq!(
        root,
        2.094_551_481_542_326_5,
        max_relative = 2.0 * f64::EPSILON
    );
    // A root at an end is returned as is.
    assert_eq!(brent(|x| x - 1.0, 1.0, 5.0, 0.0, 100), Ok(1.0));
    // A coarse tolerance stops early but stays within it.
    let coarse = brent(|x| x * x - 2.0, 0.0, 2.0, 1e-3, 100).unwrap();
    assert_abs_diff_eq!(coarse, 2f64.sqrt(), epsilon = 1e-3);
    // A steep, flat-then-sudden function still converges, within the iteration bound.
    let steep = brent(|x| (x - 0.3).powi(9), -1.0, 2.0, 0.0, 400).unwrap();
    assert_abs_diff_eq!(steep, 0.3, epsilon = 1e-2);
}

#[test]
fn brent_errors_are_typed() {
    use RootError::*;
    assert_eq!(
        brent(|x| x * x + 1.0, -1.0, 1.0, 0.0, 100),
        Err(NotBracketed {
            a: -1.0,
            b: 1.0,
            fa: 2.0,
            fb: 2.0
        })
    );
    assert!(matches!(
        brent(|x| x, f64::NAN, 1.0, 0.0, 100),
        Err(InvalidInterval { .. })
    ));
    assert!(matches!(
        brent(|x| x, -1.0, 1.0, -1.0, 100),
        Err(InvalidTolerance { .. })
    ));
    assert!(matches!(
        brent(|x| if x > 0.5 { f64::NAN } else { x - 0.7 }, 0.0, 1.0, 0.0, 100),
        Err(NonFiniteValue { x, .. }) if x == 1.0
    ));
    assert!(matches!(
        brent(|x| x - 0.3, 0.0, 1.0, 0.0, 1),
        Err(NoConvergence { iterations: 1, .. })
    ));
}

#[test]
fn maxima_of_decaying_cosine() {
    // x = e^{−t/10} cos t has maxima where tan t = −1/10, i.e. t = 2πn − atan(1/10).
    let x = |t: f64| (-0.1 * t).exp() * t.cos();
    let dx = |t: f64| -(-0.1 * t).exp() * (0.1 * t.cos() + t.sin());
    let maxima = local_maxima(x, dx, 0.0, 20.0, 200);
    let expected: Vec<f64> = (1..=3).map(|n| TAU * n as f64 - 0.1f64.atan()).collect();
    assert_eq!(maxima.len(), expected.len(), "{maxima:?}");
    for ((t, value), t_expected) in maxima.iter().zip(&expected) {
        assert_relative_eq!(*t, *t_expected, max_relative = 4.0 * f64::EPSILON);
        assert_relative_eq!(*value, x(*t_expected), max_relative = 1e-15);
    }
}

#[test]
fn maxima_of_underdamped_motion_from_rest_include_zero() {
    // Problem 5: x0 = 10 at rest, k = 10, m = 10, c = 5: maxima at t = 0, T, 2T, … with
    // T = 2π/√(k/m − c²/4m²), and successive maxima in the ratio e^{cT/2m}.
    let (k, m, c, x0) = (10.0, 10.0, 5.0, 10.0);
    let beta = c / (2.0 * m);
    let omega = f64::sqrt(k / m - beta * beta);
    let period = TAU / omega;
    let x =
        |t: f64| x0 * (-beta * t).exp() * ((omega * t).cos() + beta / omega * (omega * t).sin());
    let dx = |t: f64| -x0 * (k / m) / omega * (-beta * t).exp() * (omega * t).sin();
    assert_eq!(dx(0.0), 0.0);
    let maxima = local_maxima(x, dx, 0.0, 3.5 * period, 100);
    assert_eq!(maxima.len(), 4, "{maxima:?}");
    assert_eq!(maxima[0], (0.0, x0));
    for (n, (t, _)) in maxima.iter().enumerate() {
        assert_abs_diff_eq!(*t, n as f64 * period, epsilon = 1e-12);
    }
    for pair in maxima.windows(2) {
        assert_relative_eq!(
            pair[0].1 / pair[1].1,
            (c * period / (2.0 * m)).exp(),
            max_relative = 1e-12
        );
    }
}

#[test]
fn maxima_of_numerical_pendulum_are_exact_periods_apart() {
    // The integrator, the root finder and the elliptic period agree.
    let (length, g, alpha) = (0.5, 9.8, FRAC_PI_4);
    let f = |_: f64, x: f64, _: f64| -(g / length) * x.sin();
    let at = |t: f64| {
        state_at(f, alpha, 0.0, &[t], Tolerances::TIGHT)
            .map(|s| s[0])
            .unwrap_or(Sample {
                t,
                x: f64::NAN,
                v: f64::NAN,
            })
    };
    let period = exact_period(length, g, alpha).unwrap();
    let maxima = local_maxima(|t| at(t).x, |t| at(t).v, 0.0, 2.5 * period, 40);
    assert_eq!(maxima.len(), 3, "{maxima:?}");
    for (n, (t, x)) in maxima.iter().enumerate() {
        assert_abs_diff_eq!(*t, n as f64 * period, epsilon = 1e-9);
        assert_abs_diff_eq!(*x, alpha, epsilon = 1e-9);
    }
}

#[test]
fn local_maxima_edge_cases() {
    // Exactly zero derivative at an interior scan point.
    let maxima = local_maxima(
        |t| -(t - 1.0) * (t - 1.0),
        |t| -2.0 * (t - 1.0),
        0.0,
        2.0,
        3,
    );
    assert_eq!(maxima, vec![(1.0, 0.0)]);
    // At the end of the range.
    let maxima = local_maxima(
        |t| -(t - 2.0) * (t - 2.0),
        |t| -2.0 * (t - 2.0),
        0.0,
        2.0,
        5,
    );
    assert_eq!(maxima, vec![(2.0, 0.0)]);
    // Constant functions and bad ranges have none, and nothing panics.
    assert!(local_maxima(|_| 1.0, |_| 0.0, 0.0, 1.0, 10).is_empty());
    assert!(local_maxima(|t| t, |_| 1.0, 1.0, 0.0, 10).is_empty());
    assert!(local_maxima(|t| t, |_| 1.0, f64::NAN, 1.0, 10).is_empty());
    assert!(local_maxima(|t| t, |_| f64::NAN, 0.0, 1.0, 0).is_empty());
}

#[test]
fn time_dependent_forcing_matches_closed_form() {
    // x'' = −x + cos 2t from rest at 0: x = (cos t − cos 2t)/3. This exercises the time
    // argument, which ode_solvers' DOP853 gets wrong at one stage (see integrate.rs).
    let rows = integrate(
        |t, x, _| -x + (2.0 * t).cos(),
        0.0,
        0.0,
        30.0,
        0.1,
        Tolerances::TIGHT,
    )
    .unwrap();
    check_against(&rows, |t| {
        (
            (t.cos() - (2.0 * t).cos()) / 3.0,
            (-t.sin() + 2.0 * (2.0 * t).sin()) / 3.0,
        )
    });
}

#[test]
fn output_times_a_few_ulps_apart_are_fine() {
    // Closer than DOP853's smallest step at t = 1; answered by a Taylor step.
    let f = |_: f64, x: f64, _: f64| -x;
    let t = 1.0;
    let times = [t, t + 4.0 * f64::EPSILON, t + 8.0 * f64::EPSILON];
    let samples = state_at(f, 1.0, 0.0, &times, Tolerances::TIGHT).unwrap();
    for sample in &samples {
        assert_abs_diff_eq!(sample.x, sample.t.cos(), epsilon = 1e-12);
        assert_abs_diff_eq!(sample.v, -sample.t.sin(), epsilon = 1e-12);
    }
    // A grid whose last interval is just over the merge threshold, far from t = 0.
    let step = 1.0;
    let until = 900_000.0 + 2e-9;
    let rows = integrate(|_, _, _| 0.0, 1.0, 0.0, until, step, Tolerances::TIGHT).unwrap();
    assert_eq!(rows.len(), 900_002);
    assert_eq!(rows.last().unwrap().t, until);
}
