//! The answer kinds a course asks for, each with right, wrong and malformed answers:
//! roots lists, equations up to a factor, general solutions, numbers with units and
//! names, and regime near-misses. Assertions are on the typed feedback.

use oscillate::check::equation::PreparedEquation;
use oscillate::check::feedback::EquationForm;
use oscillate::check::general::check_general;
use oscillate::check::number::{check_number, check_number_spec, MissingUnit, NumberSpec};
use oscillate::check::regime::check_regime;
use oscillate::check::roots::PreparedRoots;
use oscillate::check::units::{Dimension, Unit, UnitError};
use oscillate::check::{Feedback, FeedbackPolicy, Outcome};
use oscillate::grade::exercise::parse_exercise;
use oscillate::grade::prepare::prepare;
use oscillate::ode::Regime;
use oscillate::render::prose::feedback::lines;
use oscillate::render::text::markup;
use std::collections::BTreeMap;

fn words(o: &Outcome, policy: FeedbackPolicy) -> String {
    lines(&o.feedback, o.correct, policy)
        .iter()
        .map(markup)
        .collect::<Vec<_>>()
        .join(" | ")
}

fn has(o: &Outcome, pred: impl Fn(&Feedback) -> bool) -> bool {
    o.feedback.iter().any(pred)
}

// ---- roots ------------------------------------------------------------------------------

fn roots(equation: &str) -> PreparedRoots {
    PreparedRoots::from_equation(equation, &[], 1e-3).expect("roots")
}

#[track_caller]
fn roots_right(equation: &str, answer: &str) {
    let o = roots(equation).check(answer);
    assert!(o.correct, "{answer}: {o:#?}");
}

#[track_caller]
fn roots_wrong(equation: &str, answer: &str, expected: impl Fn(&Feedback) -> bool) -> Outcome {
    let o = roots(equation).check(answer);
    assert!(!o.correct, "{answer} should be wrong");
    assert!(has(&o, expected), "{answer}: {:#?}", o.feedback);
    o
}

#[test]
fn roots_in_any_order_and_form() {
    // s^2 + 4s + 2 = 0: -2 ± √2.
    let eq = "x'' + 4x' + 2x = 0";
    for answer in [
        "-2 ± √2",
        "-2 ± sqrt(2)",
        "-2 +- sqrt(2)",
        "-2 - sqrt(2), -2 + sqrt(2)",
        "{-0.5858, -3.4142}",
        "s = -3.41421, -0.585786",
        "s1 = -2 + sqrt(2); s2 = -2 - sqrt(2)",
        "(-4 ± sqrt(8))/2",
        "[-2+√2, -2-√2]",
        // A list as it is said.
        "-3.4142 and -0.5858",
        "s = -2 + sqrt(2) or s = -2 - sqrt(2)",
        "-2 + √2 AND -2 - √2",
        // One per line, and each after its own name without a comma.
        "-3.4142\n-0.5858",
        "s1 = -3.4142\r\ns2 = -0.5858\n",
        "-3.4142,\n-0.5858",
        "s=-3.4142 s=-0.5858",
        "s₁ = -2 + √2 s₂ = -2 - √2",
    ] {
        roots_right(eq, answer);
    }
    // A line break inside a root's brackets, or a space inside a root, is
    // not a separator.
    roots_right(eq, "-2 + (\n√2), -2 - √2");
    assert!(!roots(eq).check("-3.4142 -0.5858").correct);
    // `and` inside a word or without spaces is not a separator.
    assert!(!roots(eq).check("-3.4142and-0.5858").correct);
    // s^2 + s + 2 = 0: -1/2 ± (√7/2)i.
    let eq = "x'' + x' + 2x = 0";
    for answer in [
        "-1/2 + (√7/2)i, -1/2 - (√7/2)i",
        "-1/2 ± i√7/2",
        "-0.5 ± 1.3229j",
        "-1/2 - sqrt(7)/2*i, -1/2 + sqrt(7)/2*i",
        "(-1 ± sqrt(-7))/2",
    ] {
        roots_right(eq, answer);
    }
    // A double root, once or twice: s^2 + 6s + 9 = 0.
    let eq = "x'' + 6x' + 9x = 0";
    roots_right(eq, "-3, -3");
    let o = roots(eq).check("-3");
    assert!(o.correct && has(&o, |f| *f == Feedback::DoubleRootOnce));
    // Marked as counted twice, as it is often written.
    for answer in [
        "-3 (double)",
        "s = -3 (double root)",
        "-3 (Repeated)",
        "-3 twice",
        "-3 (multiplicity 2)",
        "-3 (x2)",
    ] {
        let o = roots(eq).check(answer);
        assert!(o.correct, "{answer}: {:#?}", o.feedback);
        assert!(!has(&o, |f| *f == Feedback::DoubleRootOnce), "{answer}");
        assert_eq!(o.interpreted.as_deref(), Some("-3, -3"), "{answer}");
    }
    // A mark on a root that is not double: two equal roots, one of them wrong.
    assert!(
        !roots("x'' + 4x' + 2x = 0")
            .check("-0.5858 (double)")
            .correct
    );
    // Undamped: ±2i.
    roots_right("x'' + 4x = 0", "±2i");
    roots_right("x'' + 4x = 0", "2i, -2i");
}

/// Each root is checked on its own scale: a slow root far from the fast one
/// is not hidden by the fast one's size (the tolerance was of the largest
/// root's size, and `-28.545, -0.43` passed for −28.5446, −0.455428).
#[test]
fn each_root_is_checked_to_its_own_size() {
    // s^2 + 29s + 13 = 0: (-29 ± √789)/2 = -28.5446, -0.455428.
    let eq = "x'' + 29x' + 13x = 0";
    for answer in [
        "(-29 ± sqrt(789))/2",
        "-28.5446, -0.455428",
        "-28.54, -0.4554",
        "-0.4554, -28.54",
    ] {
        roots_right(eq, answer);
    }
    for answer in ["-28.545, -0.43", "-0.43, -28.545", "-28.545, -0.45"] {
        roots_wrong(eq, answer, |f| {
            matches!(f, Feedback::RootsWrong { right: 1, .. })
        });
    }
    // 3s^2 + 25s + 3 = 0: -8.21155, -0.121781.
    let eq = "3x'' + 25x' + 3x = 0";
    roots_right(eq, "-8.212, -0.1218");
    roots_right(eq, "-8.2116, -0.12178");
    roots_wrong(eq, "-8.212, -0.115", |f| {
        matches!(f, Feedback::RootsWrong { right: 1, .. })
    });
    // Three orders of magnitude apart: -999.999, -0.001000001.
    let eq = "x'' + 1000x' + x = 0";
    roots_right(eq, "-999.999, -0.001");
    roots_right(eq, "-1000, -0.001");
    roots_wrong(eq, "-1000, -0.0011", |f| {
        matches!(f, Feedback::RootsWrong { right: 1, .. })
    });
    // A root at 0 has no size of its own: it is measured against 1e-9 of the
    // largest root's size, so 0 is right and a small number is not.
    let eq = "x'' + 5x' = 0";
    roots_right(eq, "0, -5");
    roots_right(eq, "-5, -0.0");
    for answer in ["-5, 0.001", "-5, -1e-6"] {
        roots_wrong(eq, answer, |f| {
            matches!(f, Feedback::RootsWrong { right: 1, .. })
        });
    }
    // A double root given once, to the digits asked for.
    roots_right("x'' + 6x' + 9x = 0", "-3.000");
    // A complex pair: each root's size is |p ± qi|.
    roots_right("x'' + x' + 2x = 0", "-0.5 ± 1.3229i");
    roots_wrong("x'' + x' + 2x = 0", "-0.5 ± 1.34i", |f| {
        *f == Feedback::RootsPartOff { real_right: true }
    });
}

#[test]
fn roots_mistakes_are_named() {
    let eq = "x'' + x' + 2x = 0";
    // One of a conjugate pair, or the same root twice.
    roots_wrong(eq, "-1/2 + (√7/2)i", |f| {
        matches!(f, Feedback::MissingConjugate { .. })
    });
    roots_wrong(eq, "-1/2 + (√7/2)i, -1/2 + (√7/2)i", |f| {
        matches!(f, Feedback::MissingConjugate { .. })
    });
    // A sign slip: the roots of s^2 - s + 2.
    roots_wrong(eq, "1/2 ± (√7/2)i", |f| *f == Feedback::RootsSignSlip);
    roots_wrong("x'' + 4x' + 2x = 0", "2 ± √2", |f| {
        *f == Feedback::RootsSignSlip
    });
    // The natural frequency for the imaginary part: real part right.
    roots_wrong(eq, "-1/2 ± √2 i", |f| {
        *f == Feedback::RootsPartOff { real_right: true }
    });
    // One right, one wrong; too many.
    let o = roots_wrong("x'' + 3x' + 2x = 0", "-1, -3", |f| {
        matches!(f, Feedback::RootsWrong { right: 1, .. })
    });
    // The roots are secret under `hint`, shown under `full`.
    assert!(!words(&o, FeedbackPolicy::Hint).contains("the roots are"));
    let full = words(&o, FeedbackPolicy::Full);
    assert!(
        full.contains("the roots are -2, -1") || full.contains("the roots are -1, -2"),
        "{full}"
    );
    let o = roots_wrong("x'' + 3x' + 2x = 0", "-1, -2, -3", |f| {
        matches!(f, Feedback::RootsCount { given: 3 })
    });
    assert!(words(&o, FeedbackPolicy::Hint).contains("you gave 3"));
    // A list longer than the checker reads is not counted as 17.
    let long = vec!["-1"; 100].join(", ");
    let o = roots_wrong("x'' + 3x' + 2x = 0", &long, |f| {
        matches!(f, Feedback::RootsCount { .. })
    });
    let said = words(&o, FeedbackPolicy::Hint);
    assert!(said.contains("you gave more than 16"), "{said}");
    // Malformed: a name, a bracket, two ±.
    roots_wrong("x'' + 3x' + 2x = 0", "-1, k", |f| {
        matches!(f, Feedback::Unreadable { .. })
    });
    roots_wrong("x'' + 3x' + 2x = 0", "-1, (-2", |f| {
        matches!(f, Feedback::Unreadable { .. })
    });
    for twice in ["1 ± 2 ± 3", "-3 ± ± √17/2", "1 +- 2 +/- 3"] {
        let o = roots_wrong("x'' + 3x' + 2x = 0", twice, |f| {
            matches!(f, Feedback::RootsPlusMinusTwice { .. })
        });
        let text = words(&o, FeedbackPolicy::Hint);
        assert!(text.contains("more than one ±"), "{text}");
        assert!(!text.contains("you gave 17"), "{text}");
    }
    // An unknown name lists the names known, with no empty one among them.
    let o = roots("x'' + 3x' + 2x = 0").check("-1 (simple)");
    let text = words(&o, FeedbackPolicy::Hint);
    assert!(text.contains("known here: i, j"), "{text}");
    assert!(has(&roots("x'' + 3x' + 2x = 0").check("  "), |f| *f
        == Feedback::Empty));
    // Written out as the reference.
    let r = PreparedRoots::from_answer("-2 ± sqrt(2)", 1e-3).unwrap();
    assert!(r.check("-0.5858, -3.4142").correct);
    assert!(PreparedRoots::from_answer("-1, -2, -3", 1e-3).is_err());
    // A reference's roots are those of a real equation: two reals or a
    // conjugate pair (to the tolerance, for typed decimals).
    for bad in ["1 + i", "1 + i, 2 - i", "i, i", "1, 2i"] {
        let e = PreparedRoots::from_answer(bad, 1e-3).unwrap_err();
        assert!(
            e.to_string().contains("not those of a real equation"),
            "{bad}: {e}"
        );
    }
    for good in [
        "1 ± i",
        "-0.5 + 1.32288i, -0.5 - 1.32289i",
        "2",
        "1, 3",
        "±2i",
    ] {
        PreparedRoots::from_answer(good, 1e-3).unwrap_or_else(|e| panic!("{good}: {e}"));
    }
}

// ---- equations ----------------------------------------------------------------------------

fn equation(reference: &str) -> PreparedEquation {
    PreparedEquation::prepare(reference, &BTreeMap::new(), 1e-3, &["test", "eq"]).unwrap()
}

#[test]
fn equations_up_to_a_factor_and_rearrangement() {
    let e = equation("s^2 + 4*s + 2 = 0");
    for answer in [
        "s^2 + 4s + 2 = 0",
        "2s^2 + 8s + 4 = 0",
        "s^2 = -4s - 2",
        "-s² - 4s - 2 = 0",
        "0.5s^2 + 2s + 1 = 0",
        "s(s + 4) + 2 = 0",
    ] {
        assert!(e.check(answer).correct, "{answer}");
    }
    // Another letter is read as the asked one's, with a note.
    let o = e.check("r^2 + 4r + 2 = 0");
    assert!(o.correct);
    assert!(has(
        &o,
        |f| matches!(f, Feedback::EquationVariable { yours, expected } if yours == "r" && expected == "s")
    ));
    for answer in [
        "s^2 + 4s - 2 = 0",
        "s^2 + 2s + 4 = 0",
        "s^2 + 4s = 0",
        "s^2 + 4.1s + 2 = 0",
    ] {
        let o = e.check(answer);
        assert!(!o.correct, "{answer}");
        assert!(has(&o, |f| matches!(
            f,
            Feedback::EquationNotEquivalent { .. }
        )));
        assert!(!words(&o, FeedbackPolicy::Hint).contains("s² + 4·s + 2"));
    }
    assert!(has(&e.check("s = s"), |f| *f == Feedback::EquationTrivial));
    // Malformed: no `=`, two, a bracket.
    assert!(has(&e.check("s^2 + 4s + 2"), |f| *f == Feedback::NotAnEquation));
    assert!(has(&e.check("s^2 = 4s = 2"), |f| *f == Feedback::NotAnEquation));
    assert!(has(&e.check("s^2 + (4s = 2"), |f| matches!(
        f,
        Feedback::Unreadable { .. }
    )));
    // The reduced ODE, with drawn values substituted into the reference.
    let values = BTreeMap::from([
        ("m".to_string(), oscillate::symbolic::Expr::int(5)),
        ("c".to_string(), oscillate::symbolic::Expr::int(20)),
        ("k".to_string(), oscillate::symbolic::Expr::int(10)),
    ]);
    let ode = PreparedEquation::prepare("m*x'' + c*x' + k*x = 0", &values, 1e-3, &["t"]).unwrap();
    assert!(ode.check("x'' + 4x' + 2x = 0").correct);
    assert!(ode.check("x'' = -4x' - 2x").correct);
    assert!(!ode.check("x'' + 20x' + 10x = 0").correct);

    // The asked equation in its other form is named as such, in any letters;
    // a wrong one in the other form is only wrong.
    let other = |o: &Outcome| {
        o.feedback.iter().find_map(|f| match f {
            Feedback::EquationOtherForm { asked } => Some(*asked),
            _ => None,
        })
    };
    for answer in ["x'' + 4x' + 2x = 0", "2y'' = -8y' - 4y"] {
        let o = e.check(answer);
        assert!(!o.correct, "{answer}");
        assert_eq!(other(&o), Some(EquationForm::Characteristic), "{answer}");
        assert!(words(&o, FeedbackPolicy::Hint).contains("characteristic equation"));
    }
    for answer in ["s^2 + 4s + 2 = 0", "r^2 = -4r - 2"] {
        let o = ode.check(answer);
        assert!(!o.correct, "{answer}");
        assert_eq!(other(&o), Some(EquationForm::Differential), "{answer}");
    }
    for o in [e.check("x'' + 4x' + 3x = 0"), ode.check("s^2 + 4s = 0")] {
        assert_eq!(other(&o), None);
        assert!(has(&o, |f| matches!(
            f,
            Feedback::EquationNotEquivalent { .. }
        )));
    }
}

// ---- general solutions --------------------------------------------------------------------

#[test]
fn general_solutions_right_wrong_and_malformed() {
    let check = |answer: &str| {
        check_general("x'' + 4x' + 4x = 0", &[], answer, 1e-3, &["hw", "g"]).unwrap()
    };
    assert!(check("C1 e^(-2t) + C2 t e^(-2t)").correct);
    assert!(check("(A + B*t)*exp(-2*t)").correct);
    let o = check("C1 e^(-2t) + C2 e^(-2t)");
    assert!(!o.correct && has(&o, |f| matches!(f, Feedback::DependentTerms { .. })));
    let o = check("C1 e^(-2t)");
    assert!(has(&o, |f| matches!(
        f,
        Feedback::TooFewConstants { found: 1, .. }
    )));
    let o = check("C1 e^(2t) + C2 t e^(2t)");
    assert!(has(&o, |f| matches!(
        f,
        Feedback::NotAGeneralSolution { .. }
    )));
    let o = check("C1 e^(-2t) + ");
    assert!(has(&o, |f| matches!(f, Feedback::Unreadable { .. })));
    // A letter of the exercise is a number there, not a constant: said so.
    let o = check_general(
        "m*x'' + 4*m*x' + 4*m*x = 0",
        &[("m".to_string(), "2".to_string())],
        "(a + m t) e^(-2t)",
        1e-3,
        &["hw", "g"],
    )
    .unwrap();
    assert!(has(&o, |f| *f
        == Feedback::TooFewConstants {
            found: 1,
            letters: vec!["m".to_string()]
        }));
    // The complex form is pointed to the real one, not told it does not solve
    // the equation (nor that `i` is a third constant).
    let under = |answer: &str| {
        check_general("x'' + 2x' + 5x = 0", &[], answer, 1e-3, &["hw", "g"]).unwrap()
    };
    assert!(under("e^(-t)(C1 cos(2t) + C2 sin(2t))").correct);
    for complex in [
        "C1 e^((-1+2i)t) + C2 e^((-1-2i)t)",
        "A*exp((-1 + 2*j)*t) + B*exp((-1 - 2*j)*t)",
    ] {
        let o = under(complex);
        assert!(!o.correct, "{complex}");
        assert_eq!(o.feedback, vec![Feedback::ComplexGeneral], "{complex}");
    }
}

// ---- numbers, units and names -------------------------------------------------------------

fn p6() -> oscillate::grade::prepare::PreparedExercise {
    let text =
        std::fs::read_to_string(concat!(env!("CARGO_MANIFEST_DIR"), "/exercises/p6.toml")).unwrap();
    prepare(&parse_exercise("p6.toml", &text).unwrap()).unwrap()
}

#[test]
fn problem_6_in_any_unit() {
    let p6 = p6();
    let trip = p6.part("b").unwrap();
    let speed = p6.part("c").unwrap();
    for answer in [
        "84.3 min",
        "84.32",
        "5,059 s",
        "5059 s",
        "5059 seconds",
        "1.4053 h",
        "T = 84.3 min",
        "84.3min",
    ] {
        let o = trip.check("p6", "s", answer);
        assert!(o.correct, "{answer}: {:#?}", o.feedback);
    }
    let o = trip.check("p6", "s", "5,059 s");
    assert!(has(
        &o,
        |f| matches!(f, Feedback::Converted { unit, .. } if unit == "min")
    ));
    for answer in [
        "17,660 mph",
        "7,895 m/s",
        "17660 mi/h",
        "28,421 km/h",
        "17660 miles per hour",
        "v = 7895 m/s",
    ] {
        let o = speed.check("p6", "s", answer);
        assert!(o.correct, "{answer}: {:#?}", o.feedback);
    }
    // A length for a time says so.
    let o = trip.check("p6", "s", "5059 m");
    assert!(!o.correct);
    let dim = |u: &str| Unit::parse(u).unwrap().dimension;
    assert!(has(
        &o,
        |f| matches!(f, Feedback::WrongDimension { given, wanted, .. } if *given == dim("m") && *wanted == dim("s"))
    ));
    assert!(words(&o, FeedbackPolicy::Hint)
        .contains("you gave a length (m); the question asks for a time, in min"));
    // `ms^-1` for m/s is per millisecond, and the feedback says how to write it.
    let o = speed.check("p6", "s", "7895 ms^-1");
    assert!(!o.correct);
    let said = words(&o, FeedbackPolicy::Hint);
    assert!(said.contains("ms is the millisecond"), "{said}");
    assert!(speed.check("p6", "s", "7895 m s^-1").correct);
    // 32 ft/s^2 instead of 32.17 misses the default 0.1% tolerance of p6 (b).
    assert!(!trip.check("p6", "s", "84.54 min").correct);
}

#[test]
fn number_units_names_and_the_missing_unit_policy() {
    let spec = |unit: Option<&'static str>, symbol: Option<&'static str>, missing: MissingUnit| {
        NumberSpec {
            expected: std::f64::consts::FRAC_PI_2,
            tolerance: 1e-3,
            unit,
            symbol,
            missing_unit: missing,
        }
    };
    let s = spec(Some("s"), Some("T"), MissingUnit::Accept);
    for answer in [
        "1.57 s",
        "1.57 sec",
        "1.57 seconds",
        "1570 ms",
        "0.02618 min",
        "T = 1.5708 s",
        "pi/2 s",
        "1.5708",
        // A measured value as it is often written, and scientific notation
        // with a letter x for the times sign.
        "T ≈ 1.5708 s",
        "≈ 1.57 s",
        "T ~ 1.57 s",
        "~1.57s",
        "1.5708 x 10^3 ms",
        "1.5708x10^3 ms",
        "15.708 X 10^-1 s",
    ] {
        assert!(check_number_spec(answer, &s).correct, "{answer}");
    }
    // A decimal comma: read so when nothing else reads, or when only it is
    // right, with a note; thousands separators still come first.
    let decimal = |o: &Outcome| {
        o.feedback
            .iter()
            .any(|f| matches!(f, Feedback::DecimalComma { .. }))
    };
    for answer in ["1,5708 s", "T = 1,5708 s", "1,571 s", "1570,8 ms"] {
        let o = check_number_spec(answer, &s);
        assert!(o.correct && decimal(&o), "{answer}: {:#?}", o.feedback);
        assert!(words(&o, FeedbackPolicy::Hint).contains("read with its comma as a decimal point"));
    }
    let o = check_number_spec("1,4 s", &s);
    assert!(!o.correct && decimal(&o) && o.interpreted.as_deref() == Some("1.4 s"));
    let o = check_number_spec("1,571 ms", &number_spec(1570.8, Some("ms")));
    assert!(o.correct && !decimal(&o), "{:#?}", o.feedback);
    assert!(!decimal(&check_number_spec("1,2,3 s", &s)));
    // A unit is not joined across a space between letters: `m in` is metres
    // times inches, a wrong dimension, not minutes; spaces beside signs are
    // only spaces.
    let minutes = number_spec(84.32, Some("min"));
    for answer in ["84.32 m in", "84.32 mi n", "84.32 h r"] {
        assert!(!check_number_spec(answer, &minutes).correct, "{answer}");
    }
    assert!(check_number_spec("84.32  min", &minutes).correct);
    let g = number_spec(10.07, Some("m/s^2"));
    for answer in ["10.07 m / s ^ 2", "10.07 m/s ^2", "10.07 m /s^2"] {
        assert!(check_number_spec(answer, &g).correct, "{answer}");
    }
    // The x of scientific notation needs a number before it and a power of ten
    // after it.
    for answer in ["1.57 x s", "x 10^3 ms", "1.5708 x 100 ms"] {
        assert!(!check_number_spec(answer, &s).correct, "{answer}");
    }
    // Another name: right, with a warning; Greek spelled out is the same name.
    let o = check_number_spec("t = 1.57 s", &s);
    assert!(
        o.correct
            && has(
                &o,
                |f| matches!(f, Feedback::QuantityName { typed, asked } if typed == "t" && asked == "T")
            )
    );
    let w = spec(Some("rad/s"), Some("ω"), MissingUnit::Accept);
    let o = check_number_spec("omega = 1.5708 rad/s", &w);
    assert!(o.correct && !has(&o, |f| matches!(f, Feedback::QuantityName { .. })));
    let o = check_number_spec("ω = 1.5708 rad/s", &w);
    assert!(o.correct && o.feedback.len() == 1, "{:#?}", o.feedback);
    // rad/s is not Hz: the angular frequency for the frequency is named.
    let hz = spec(Some("Hz"), None, MissingUnit::Accept);
    let o = check_number_spec("1.5708 rad/s", &hz);
    assert!(!o.correct);
    assert!(words(&o, FeedbackPolicy::Hint).contains("ω = 2πf"));
    assert!(check_number_spec("1.5708 1/s", &hz).correct);
    // The missing-unit policy.
    let strict = spec(Some("s"), None, MissingUnit::Reject);
    let o = check_number_spec("1.5708", &strict);
    assert!(
        !o.correct
            && has(
                &o,
                |f| matches!(f, Feedback::UnitMissing { unit } if unit == "s")
            )
    );
    assert!(check_number_spec("1.5708 s", &strict).correct);
    let o = check_number_spec("1.5708", &spec(Some("s"), None, MissingUnit::Accept));
    assert!(o.correct && has(&o, |f| matches!(f, Feedback::UnitNote { .. })));
    // Degrees for an angle in radians are converted.
    let rad = NumberSpec {
        expected: std::f64::consts::FRAC_PI_4,
        ..spec(Some("rad"), None, MissingUnit::Accept)
    };
    for answer in ["45°", "45 deg", "45 degrees", "0.7854 rad", "0.7854"] {
        assert!(check_number_spec(answer, &rad).correct, "{answer}");
    }
    // Malformed: an unknown unit, a stray word, a bad number.
    let o = check_number("1.57 parsecs", std::f64::consts::FRAC_PI_2, 1e-3, Some("s"));
    assert!(
        has(&o, |f| matches!(f, Feedback::UnknownUnit { .. })),
        "{:#?}",
        o.feedback
    );
    assert!(!check_number("1.57 s s s", std::f64::consts::FRAC_PI_2, 1e-3, Some("s")).correct);
    assert!(!check_number("1..57 s", std::f64::consts::FRAC_PI_2, 1e-3, Some("s")).correct);
    // Units of every dimension the course uses.
    let table = [
        ("2.5 kg", "g", 2500.0),
        ("3 N/m", "kg/s^2", 3.0),
        ("10 N", "kg*m/s^2", 10.0),
        ("1 ft/s^2", "m/s²", 0.3048),
        ("1 km", "m", 1000.0),
        ("12 in", "ft", 1.0),
        ("1 mi", "ft", 5280.0),
        ("100 cm", "mm", 1000.0),
        ("36 km/h", "m/s", 10.0),
        ("1 h", "s", 3600.0),
    ];
    for (answer, unit, expected) in table {
        assert!(
            check_number(answer, expected, 1e-9, Some(unit)).correct,
            "{answer} in {unit}"
        );
    }
}

#[test]
fn unit_errors_are_data() {
    assert!(matches!(
        Unit::parse("furlongs"),
        Err(UnitError::Unknown { .. })
    ));
    assert!(matches!(
        Unit::parse("meterz"),
        Err(UnitError::Unknown {
            suggestion: Some("m"),
            ..
        })
    ));
    assert_eq!(Unit::parse("N").unwrap().dimension.name(), Some("a force"));
    assert_eq!(Dimension::NONE.name(), Some("a pure number"));
    assert!(UnitError::Unknown {
        word: "x".into(),
        suggestion: None
    }
    .to_string()
    .contains("the units are s, ms, µs, min"));
}

fn number_spec(expected: f64, unit: Option<&'static str>) -> NumberSpec<'static> {
    NumberSpec {
        expected,
        tolerance: 1e-3,
        unit,
        symbol: None,
        missing_unit: MissingUnit::Accept,
    }
}

#[test]
fn a_degree_sign_after_a_number_is_the_degree_unit() {
    // 173.47° is 3.0277 in radians, the period asked: it must not pass as a time.
    let time = number_spec(3.0277, Some("s"));
    let dim = |u: &str| Unit::parse(u).unwrap().dimension;
    for answer in ["173.47°", "173.47 °", "173.47º", "173.47˚", "T = 173.47°"] {
        let o = check_number_spec(answer, &time);
        assert!(!o.correct, "{answer}: {:#?}", o.feedback);
        assert!(
            has(
                &o,
                |f| matches!(f, Feedback::WrongDimension { given, wanted, .. } if *given == dim("deg") && *wanted == dim("s"))
            ),
            "{answer}: {:#?}",
            o.feedback
        );
        assert!(
            words(&o, FeedbackPolicy::Hint).contains("you gave an angle"),
            "{answer}"
        );
        assert!(!words(&o, FeedbackPolicy::Hint).contains("note: the unit is"));
    }
    // A pure number: an angle is the wrong dimension there too.
    let ratio = number_spec(5.8095, None);
    for answer in ["332.86°", "332.86 deg", "332.86 º"] {
        let o = check_number_spec(answer, &ratio);
        assert!(!o.correct, "{answer}: {:#?}", o.feedback);
        assert!(
            has(
                &o,
                |f| matches!(f, Feedback::WrongDimension { given, wanted, .. } if *given == dim("deg") && *wanted == Dimension::NONE)
            ),
            "{answer}: {:#?}",
            o.feedback
        );
        let said = words(&o, FeedbackPolicy::Hint);
        assert!(
            said.contains("you gave an angle (") && said.contains("asks for a pure number"),
            "{said}"
        );
    }
    // An angle in radians: converted, as `deg` is, without the missing-unit note.
    let angle = number_spec(5.0 * std::f64::consts::PI / 180.0, Some("rad"));
    for answer in ["5°", "5 °", "5º", "5˚", "5 deg"] {
        let o = check_number_spec(answer, &angle);
        assert!(o.correct, "{answer}: {:#?}", o.feedback);
        assert!(
            has(
                &o,
                |f| matches!(f, Feedback::Converted { unit, .. } if unit == "rad")
            ),
            "{answer}: {:#?}",
            o.feedback
        );
        assert!(
            !has(&o, |f| matches!(f, Feedback::UnitNote { .. })),
            "{answer}"
        );
    }
    assert_eq!(
        words(&check_number_spec("5°", &angle), FeedbackPolicy::Hint),
        "correct | 5° is 0.0872665 rad"
    );
    // Degrees inside the expression are still the grammar's radians.
    let sine = number_spec(0.5, None);
    assert!(check_number_spec("sin(30°)", &sine).correct);
    let sum = number_spec(std::f64::consts::FRAC_PI_4, Some("rad"));
    assert!(check_number_spec("30° + 15°", &sum).correct);
}

#[test]
fn cycles_and_revolutions_per_time_are_frequencies() {
    let f = 0.25663;
    let hz = number_spec(f, Some("Hz"));
    for answer in [
        "0.25663 Hz",
        "0.25663 cycles/s",
        "0.25663 cycle/s",
        "0.25663 rev/s",
        "0.25663 revolutions/s",
        "0.25663 revolutions per second",
        "0.25663 cycles per second",
        "0.25663 cps",
        "0.25663 oscillations/s",
        "0.25663 rps",
        "15.398 rpm",
        "15.398 rev/min",
        "15.398 RPM",
    ] {
        let o = check_number_spec(answer, &hz);
        assert!(o.correct, "{answer}: {:#?}", o.feedback);
    }
    // Named as a frequency when it is the wrong dimension.
    let o = check_number_spec("0.25663 rev/s", &number_spec(3.9, Some("s")));
    assert!(
        words(&o, FeedbackPolicy::Hint).contains("you gave a frequency (rev/s)"),
        "{}",
        words(&o, FeedbackPolicy::Hint)
    );
    // The unit names the cycle, so it converts to an angular frequency too
    // (1 rev/s = 2π rad/s); rad/s and Hz still do not convert into each other.
    let omega = number_spec(f * std::f64::consts::TAU, Some("rad/s"));
    for answer in ["0.25663 rev/s", "15.398 rpm", "1.61245 rad/s"] {
        assert!(check_number_spec(answer, &omega).correct, "{answer}");
    }
    assert!(!check_number_spec("0.25663 Hz", &omega).correct);
    assert!(!check_number_spec("1.61245 rad/s", &hz).correct);
    // A number of cycles is an angle (2π each).
    let turn = number_spec(std::f64::consts::PI, Some("rad"));
    assert!(check_number_spec("0.5 rev", &turn).correct);
    assert!(check_number_spec("0.5 cycles", &turn).correct);
}

#[test]
fn an_unknown_unit_is_named_and_the_number_is_not_praised() {
    let time = number_spec(3.0277, Some("s"));
    // Micro: the micro sign, the Greek mu and `u`.
    for answer in ["3027700 µs", "3027700 μs", "3027700 us", "3027700µs"] {
        assert!(
            check_number_spec(answer, &time).correct,
            "{answer}: {:#?}",
            check_number_spec(answer, &time).feedback
        );
    }
    for (answer, word) in [
        ("3.0277 Ms", "Ms"),
        ("3.0277 fortnights", "fortnights"),
        ("3.0277 parsecs", "parsecs"),
    ] {
        let o = check_number_spec(answer, &time);
        assert!(!o.correct, "{answer}");
        assert!(
            has(
                &o,
                |f| matches!(f, Feedback::UnknownUnit { word: w, .. } if w == word)
            ),
            "{answer}: {:#?}",
            o.feedback
        );
        let said = words(&o, FeedbackPolicy::Full);
        assert!(!said.contains("is right"), "{answer}: {said}");
        assert!(
            said.contains(&format!("`{word}` is not a unit this program knows")),
            "{said}"
        );
        assert!(
            said.contains("units of a time") && said.contains("min"),
            "{said}"
        );
    }
    // A part with a compound unit hints at its own spelling.
    let o = check_number_spec("9.8 m/sec/furlong", &number_spec(9.8, Some("m/s^2")));
    let said = words(&o, FeedbackPolicy::Hint);
    assert!(
        said.contains("`furlong` is not a unit this program knows") && said.contains("m/s^2"),
        "{said}"
    );
    assert!(!said.contains("is right"), "{said}");
    // A part without a unit says so.
    let o = check_number_spec("5 bananas", &number_spec(5.0, None));
    let said = words(&o, FeedbackPolicy::Hint);
    assert!(
        said.contains("`bananas` is not a unit this program knows") && !said.contains("is right"),
        "{said}"
    );
}

#[test]
fn a_number_too_large_to_be_a_measurement_is_said_briefly() {
    let time = number_spec(3.0277, Some("s"));
    for answer in ["1e400 s", "1e400", "10^10^10 s", "-1e400 s", "1e308 day"] {
        let o = check_number_spec(answer, &time);
        assert!(!o.correct, "{answer}");
        assert!(
            has(&o, |f| matches!(f, Feedback::TooLarge { .. })),
            "{answer}: {:#?}",
            o.feedback
        );
        let said = words(&o, FeedbackPolicy::Full);
        assert!(said.contains("too large to be a measurement"), "{said}");
        assert!(said.chars().count() < 200, "{answer}: {said}");
        assert!(
            o.interpreted.as_ref().unwrap().chars().count() < 200,
            "{answer}: {:?}",
            o.interpreted
        );
    }
    // Not a number at all is still not finite.
    let o = check_number_spec("sqrt(-1) s", &time);
    assert!(has(&o, |f| matches!(f, Feedback::NotFinite { .. })));
}

// ---- regimes ------------------------------------------------------------------------------

#[test]
fn regime_near_misses_list_the_four_names() {
    for typed in ["damped", "Damped", "damping", "critically"] {
        let o = check_regime(typed, &[Regime::Underdamped], None);
        assert!(!o.correct || typed == "critically", "{typed}");
        if typed == "critically" {
            continue;
        }
        assert!(
            has(&o, |f| matches!(
                f,
                Feedback::NotARegime {
                    suggestion: None,
                    ..
                }
            )),
            "{typed}: {:#?}",
            o.feedback
        );
        let said = words(&o, FeedbackPolicy::Hint);
        assert!(
            said.contains("undamped, underdamped, critically damped, overdamped"),
            "{said}"
        );
        assert!(!said.contains("did you mean"), "{said}");
    }
    // A real typo still gets its suggestion.
    let o = check_regime("overdampd", &[Regime::Overdamped], None);
    assert!(has(&o, |f| matches!(
        f,
        Feedback::NotARegime {
            suggestion: Some(Regime::Overdamped),
            ..
        }
    )));
}

#[test]
fn a_regime_named_in_a_sentence_is_read_with_a_note() {
    let among = |o: &Outcome| {
        o.feedback.iter().find_map(|f| match f {
            Feedback::RegimeAmongWords { read } => Some(*read),
            _ => None,
        })
    };
    for (typed, read, right) in [
        ("It is overdamped.", Regime::Overdamped, true),
        ("Underdamped (c^2 < 4mk)", Regime::Underdamped, false),
        ("c^2 > 4mk, so overdamped", Regime::Overdamped, true),
        (
            "critically damped, since c^2 = 4mk",
            Regime::CriticallyDamped,
            false,
        ),
        ("over damped motion", Regime::Overdamped, true),
        // Hedge words and signs elsewhere than just before the name are
        // other words of an explanation, or mathematics.
        ("Overdamped (non-oscillatory)", Regime::Overdamped, true),
        (
            "overdamped: it returns to equilibrium without oscillating",
            Regime::Overdamped,
            true,
        ),
        (
            "overdamped, the amplitude decays but it creeps back",
            Regime::Overdamped,
            true,
        ),
        (
            "overdamped (c^2 != 4mk, in fact larger)",
            Regime::Overdamped,
            true,
        ),
        ("overdamped since c ~ 25 is large", Regime::Overdamped, true),
        (
            "overdamped (the motion is almost at rest soon)",
            Regime::Overdamped,
            true,
        ),
        ("there is no damping at all", Regime::Undamped, false),
    ] {
        let o = check_regime(typed, &[Regime::Overdamped], None);
        assert_eq!(o.correct, right, "{typed}");
        assert_eq!(among(&o), Some(read), "{typed}");
        assert_eq!(o.interpreted.as_deref(), Some(read.words()));
    }
    // A name that is there but denied or hedged is no typo: nothing is
    // suggested; a misspelt name still gets its suggestion.
    let suggested = |typed: &str| {
        check_regime(typed, &[Regime::Overdamped], None)
            .feedback
            .iter()
            .find_map(|f| match f {
                Feedback::NotARegime { suggestion, .. } => Some(*suggestion),
                _ => None,
            })
            .unwrap()
    };
    assert_eq!(suggested("non-overdamped"), None);
    assert_eq!(suggested("almost critically damped"), None);
    assert_eq!(
        suggested("critically dampd"),
        Some(Regime::CriticallyDamped)
    );
    // An exclamation mark after the name is punctuation.
    assert!(check_regime("Overdamped!", &[Regime::Overdamped], None).correct);
    // The name alone has no note.
    assert_eq!(
        among(&check_regime("overdamped", &[Regime::Overdamped], None)),
        None
    );
    // Two regimes, a negation or none: not a regime, and nothing is guessed.
    for typed in [
        "not underdamped",
        "It is not overdamped",
        "either underdamped or overdamped",
        "neither undamped nor overdamped",
        "the motion is damped",
        // A typo of a name's word is a typo of the name, not another word.
        "critically dampd",
        "critically damed",
        "overdamped, not underdampd",
        // Other ways of saying "not overdamped", in words and in signs.
        "non-overdamped",
        "non overdamped",
        "un-overdamped",
        "anything but overdamped",
        "opposite of overdamped",
        "without overdamping",
        "hardly overdamped",
        "almost overdamped",
        "it isn't overdamped",
        "it isn’t overdamped",
        "it doesn't overdamp: overdamped is wrong",
        "!overdamped",
        "¬overdamped",
        "~overdamped",
        "≠ overdamped",
    ] {
        let o = check_regime(typed, &[Regime::Overdamped], None);
        assert!(!o.correct, "{typed}");
        assert!(
            has(&o, |f| matches!(f, Feedback::NotARegime { .. })),
            "{typed}"
        );
    }
}

#[test]
fn a_regime_negation_denies_only_a_name_after_it_in_its_clause() {
    // Right answers whose explanation, after the name, has a word of
    // negation: the program's own steps, the textbook's wording, and others.
    for (typed, regime) in [
        (
            "overdamped: distinct real roots s1 < s2 < 0, no oscillation",
            Regime::Overdamped,
        ),
        (
            "critically damped: one double root −b = −c/(2m), no oscillation",
            Regime::CriticallyDamped,
        ),
        (
            "underdamped: complex roots −b ± iα, an oscillation whose amplitude decays",
            Regime::Underdamped,
        ),
        (
            "undamped: roots ±ia, the motion oscillates forever",
            Regime::Undamped,
        ),
        (
            "critically damped, never crossing equilibrium",
            Regime::CriticallyDamped,
        ),
        ("Overdamped (not oscillating)", Regime::Overdamped),
        ("overdamped, no oscillation", Regime::Overdamped),
        (
            "Overdamped (it never crosses equilibrium)",
            Regime::Overdamped,
        ),
        ("overdamped; it isn't oscillating", Regime::Overdamped),
        // A denied name is not named: the other one is the answer.
        ("overdamped, not underdamped", Regime::Overdamped),
        ("not underdamped but overdamped", Regime::Overdamped),
        (
            "the motion (not underdamped) is overdamped",
            Regime::Overdamped,
        ),
        // A negation in an earlier clause does not reach the name.
        ("no oscillation, so overdamped", Regime::Overdamped),
        (
            "it does not oscillate because it is overdamped",
            Regime::Overdamped,
        ),
        (
            "not oscillating. Critically damped",
            Regime::CriticallyDamped,
        ),
        // As they were: a hedge after the name, a sign that is punctuation
        // or mathematics, and `no damping`, a name of undamped.
        ("Overdamped (non-oscillatory)", Regime::Overdamped),
        ("Underdamped!", Regime::Underdamped),
        ("c^2 != 4mk ... underdamped", Regime::Underdamped),
        ("undamped (no damping)", Regime::Undamped),
    ] {
        let o = check_regime(typed, &[regime], None);
        assert!(o.correct, "{typed}: {:#?}", o.feedback);
        assert_eq!(o.score, 1.0, "{typed}");
        assert_eq!(o.interpreted.as_deref(), Some(regime.words()), "{typed}");
    }
    // A negation before the name in its clause, a hedge just before it, or
    // a sign: no regime is named, whichever was expected.
    for typed in [
        "not overdamped",
        "it is not underdamped",
        "neither underdamped nor overdamped",
        "isn't overdamped",
        "non-overdamped",
        "un-overdamped",
        "hardly overdamped",
        "not underdamped or overdamped",
        "not (overdamped)",
        "anything but overdamped",
        "instead of overdamped",
        "the motion is never critically damped",
    ] {
        for regime in Regime::ALL {
            let o = check_regime(typed, &[regime], None);
            assert!(!o.correct, "{typed}");
            assert_eq!(o.interpreted, None, "{typed}");
            assert!(
                has(&o, |f| matches!(f, Feedback::NotARegime { .. })),
                "{typed}"
            );
        }
    }
}

// ---- hostile input ------------------------------------------------------------------------

proptest::proptest! {
    #![proptest_config(proptest::prelude::ProptestConfig::with_cases(200))]
    /// No answer makes the new checkers panic: arbitrary text, and soups of the
    /// characters they split on.
    #[test]
    fn the_new_checkers_never_panic(
        text in "\\PC{0,60}",
        soup in proptest::collection::vec(proptest::sample::select(vec![
            "±", "+-", ",", ";", "{", "}", "(", ")", "=", "i", "j", "s", "2", ".5", "-", "√", "°",
            " ", "m/s", "min", "1/s", "^", "²", "⁻¹", "5,059", "T", "ω", "per", "rad",
        ]), 0..24),
    ) {
        let soup: String = soup.concat();
        let r = roots("x'' + x' + 2x = 0");
        let e = equation("s^2 + 4*s + 2 = 0");
        for input in [text.as_str(), soup.as_str()] {
            let _ = r.check(input);
            let _ = e.check(input);
            let _ = check_number(input, 84.3, 1e-3, Some("min"));
            let _ = check_number(input, 84.3, 1e-3, None);
            let _ = Unit::parse(input);
            let _ = oscillate::grade::variant::Template::parse(input, &["m", "k"])
                .map(|t| t.render(&BTreeMap::new()));
        }
    }
}

#[test]
fn a_root_sign_before_a_superscript_is_an_error_not_a_panic() {
    // Found by `the_new_checkers_never_panic`: `√²` reached the parser's
    // "impossible" case (a debug assertion) instead of a typed error.
    for input in ["√²", "√°", "-1, √²"] {
        let e = oscillate::syntax::read_expression(
            input,
            &oscillate::syntax::Context::open(oscillate::syntax::Mode::Expression),
        );
        if input.contains(',') {
            assert!(!roots("x'' + x = 0").check(input).correct);
        } else {
            assert!(
                matches!(e, Err(ref err) if matches!(err.kind, oscillate::syntax::ParseErrorKind::UnexpectedChar { .. })),
                "{input}: {e:?}"
            );
        }
    }
}

/// A number answer as students write it beyond the grammar: `about`, a full
/// stop after the unit, the unit in brackets, and a quantity in two units
/// (`1 h 57 min`, the sum in the first).
#[test]
fn numbers_written_loosely_are_read_as_meant() {
    // 7044 s = 117.4 min = 1.9567 h.
    let spec = number_spec(117.4, Some("min"));
    for answer in [
        "about 7044 s",
        "Approximately 117.4 min",
        "approx. 7044 s",
        "7044 sec.",
        "117.4 min.",
        "7044 (s)",
        "7044 [s]",
        "117.4 [min]",
        "117 min 24 s",
        "1 h 57 min 24 s",
        "1 hr 57.4 min",
        "T = about 7044 s",
    ] {
        let o = check_number_spec(answer, &spec);
        assert!(o.correct, "{answer}: {:?}", o.feedback);
    }
    // A compound that is off is judged as its sum: 1 h 57 min is 117 min.
    assert!(!check_number_spec("1 h 57 min", &spec).correct);
    // Units out of order, of two dimensions, or a number in brackets are no
    // compound or bracketed unit.
    for answer in ["24 s 117 min", "117 min 24 m", "7044 (2)", "aboutt 7044 s"] {
        assert!(!check_number_spec(answer, &spec).correct, "{answer}");
    }
    // 5 ft 3 in = 1.6002 m.
    assert!(check_number_spec("5 ft 3 in", &number_spec(1.6002, Some("m"))).correct);
}

/// A wrong number that is the answer rounded to the digits it has says so,
/// and how many digits the tolerance needs; a number off otherwise does not.
#[test]
fn a_number_rounded_too_far_is_told_how_many_digits_to_give() {
    let spec = number_spec(1.5547, Some("s"));
    let rounded = |o: &Outcome| {
        o.feedback.iter().find_map(|f| match f {
            Feedback::RoundedTooFar { digits, needed } => Some((*digits, *needed)),
            _ => None,
        })
    };
    for (answer, digits) in [("1.55 s", 3), ("1.6 s", 2), ("2 s", 1), ("1.55e3 ms", 3)] {
        let o = check_number_spec(answer, &spec);
        assert!(!o.correct, "{answer}");
        assert_eq!(rounded(&o), Some((digits, 4)), "{answer}: {:?}", o.feedback);
    }
    // Off by more than its own rounding, or not a plain decimal: no such note.
    for answer in ["1.56 s", "1.54 s", "pi/2 s", "1.5 s"] {
        let o = check_number_spec(answer, &spec);
        assert!(!o.correct, "{answer}");
        assert_eq!(rounded(&o), None, "{answer}: {:?}", o.feedback);
    }
    let prose = words(&check_number_spec("1.55 s", &spec), FeedbackPolicy::Hint);
    assert!(
        prose.contains("3 significant digits") && prose.contains("at least 4"),
        "{prose}"
    );
}

/// A wrong number typed in another unit than the part's is shown as typed,
/// then converted: `1.96 hours (117.6 min)`, not a bare 117.6.
#[test]
fn a_wrong_number_in_another_unit_is_shown_as_typed_and_converted() {
    let spec = number_spec(117.4, Some("min"));
    let said = words(&check_number_spec("1.9 hours", &spec), FeedbackPolicy::Hint);
    assert!(
        said.contains("1.9 hours (114 min) is not within 0.1%"),
        "{said}"
    );
    // In the part's unit, or its unit spelled otherwise: the number alone.
    let said = words(
        &check_number_spec("114 minutes", &spec),
        FeedbackPolicy::Hint,
    );
    assert!(said.contains("114 is not within 0.1%"), "{said}");
}
