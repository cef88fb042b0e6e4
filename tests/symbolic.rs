//! The symbolic core: derivatives against central finite differences,
//! simplification that is sound and reads well, evaluation that survives
//! intermediate overflow, the compiled evaluator against the tree walk, and
//! print → parse round-trips of random expression trees.

use approx::assert_relative_eq;
use oscillate::symbolic::compile::Program;
use oscillate::symbolic::diff::differentiate;
use oscillate::symbolic::eval::{eval_complex, eval_real, evaluate, Bindings, Value};
use oscillate::symbolic::print::{ascii, latex, unicode};
use oscillate::symbolic::simplify::{simplify, simplify_with_reason, Assumptions};
use oscillate::symbolic::{Constant, Expr, Func, Number};
use oscillate::syntax::{read_expression, Context, Mode};
use proptest::prelude::*;

fn parse(input: &str) -> Expr {
    let ctx = Context::new(Mode::Expression, &["a"]);
    read_expression(input, &ctx)
        .unwrap_or_else(|e| panic!("{input:?}: {e}"))
        .value
}

fn at(t: f64) -> Bindings {
    Bindings::from([("t".to_string(), t), ("a".to_string(), 0.7)])
}

fn real(e: &Expr, t: f64) -> f64 {
    eval_real(e, &at(t)).expect("all symbols are bound")
}

/// A small deterministic generator (SplitMix64), so that the random points
/// are the same on every run.
struct Points(u64);

impl Points {
    fn next(&mut self, lo: f64, hi: f64) -> f64 {
        self.0 = self.0.wrapping_add(0x9E37_79B9_7F4A_7C15);
        let mut z = self.0;
        z = (z ^ (z >> 30)).wrapping_mul(0xBF58_476D_1CE4_E5B9);
        z = (z ^ (z >> 27)).wrapping_mul(0x94D0_49BB_1331_11EB);
        z ^= z >> 31;
        lo + (hi - lo) * (z >> 11) as f64 / (1u64 << 53) as f64
    }
}

/// d/dt of `input` agrees with a central difference at 20 points of
/// [lo, hi].
#[track_caller]
fn derivative_matches(input: &str, lo: f64, hi: f64) {
    let e = parse(input);
    let d = differentiate(&e, "t", "t");
    let mut points = Points(input.len() as u64);
    for _ in 0..20 {
        let t = points.next(lo, hi);
        let h = 1e-5 * (1.0 + t.abs());
        let numeric = (real(&e, t + h) - real(&e, t - h)) / (2.0 * h);
        let symbolic = real(&d, t);
        assert!(
            (numeric - symbolic).abs() <= 1e-6 * (1.0 + symbolic.abs()),
            "d/dt {input} at t = {t}: {} gives {symbolic}, finite difference {numeric}",
            ascii(&d)
        );
    }
}

#[test]
fn derivatives_match_finite_differences() {
    derivative_matches("sin(3t) e^(-t/2)", -3.0, 3.0);
    derivative_matches("cos(t^2) + tan(t/2)", -2.0, 2.0);
    derivative_matches("sinh(t) cosh(2t) - tanh(t)", -2.0, 2.0);
    derivative_matches("ln(1 + t^2)/sqrt(t + 1)", 0.0, 4.0);
    derivative_matches("asin(t/2) + acos(t/3) + atan(2t)", -1.5, 1.5);
    derivative_matches("abs(t - 3) t", 3.5, 6.0);
    derivative_matches("abs(t - 3) t", -2.0, 2.5);
    derivative_matches("t^t", 0.2, 3.0);
    derivative_matches("2^t t^3", -2.0, 2.0);
    derivative_matches(
        "10 exp(-t/4)(cos(sqrt(15) t/4) + sin(sqrt(15) t/4)/sqrt(15))",
        0.0,
        10.0,
    );
    derivative_matches("sqrt(1 + sin(t)^2)", -3.0, 3.0);
    derivative_matches("1/(1 + t) + (t + 1)^(-2)", 0.0, 3.0);
    derivative_matches("log(t) t^(3/2)", 0.1, 3.0);
    derivative_matches("e^(2t) - √t + π t²", 0.1, 2.0);
    derivative_matches("a t^2 + sin(a t)", -2.0, 2.0);
}

#[test]
fn derivatives_with_respect_to_other_variables() {
    let e = parse("a t^2 + sin(a t)");
    let d = differentiate(&e, "a", "t");
    for t in [-1.3, 0.4, 2.0] {
        let expected = t * t + t * (0.7f64 * t).cos();
        assert_relative_eq!(real(&d, t), expected, max_relative = 1e-14);
    }
    // Unknown functions depend on the independent variable only.
    let x = Expr::Deriv("x".to_string(), 1);
    assert_eq!(differentiate(&x, "t", "t"), Expr::Deriv("x".to_string(), 2));
    assert_eq!(differentiate(&x, "a", "t"), Expr::int(0));
    assert_eq!(ascii(&differentiate(&parse("t^3"), "t", "t")), "3*t^2");
    assert_eq!(
        ascii(&differentiate(&parse("sin(2t)"), "t", "t")),
        "2*cos(2*t)"
    );
}

// ---- simplification -----------------------------------------------------

#[track_caller]
fn simplifies(input: &str, expected: &str) {
    assert_eq!(
        ascii(&simplify(&parse(input))),
        expected,
        "simplify({input})"
    );
}

#[test]
fn simplify_reads_well() {
    simplifies("sqrt(200)", "10*sqrt(2)");
    simplifies("(-20 + sqrt(400-200))/10", "-2 + sqrt(2)");
    simplifies("(-20 - sqrt(400-200))/10", "-2 - sqrt(2)");
    simplifies("sqrt(2) sqrt(2)", "2");
    simplifies("sqrt(8)/2", "sqrt(2)");
    simplifies("sqrt(4/9)", "2/3");
    simplifies("sqrt(12/5)", "2*sqrt(15)/5");
    // 7·99991²: the square of a prime above the trial bound is found too.
    simplifies("sqrt(69987400567)", "99991*sqrt(7)");
    simplifies("sqrt(1000000000039)", "sqrt(1000000000039)");
    simplifies("1/sqrt(2)", "sqrt(2)/2");
    simplifies("t t", "t^2");
    simplifies("2t - 2t", "0");
    simplifies("-2^2", "-4");
    simplifies("0.1 + 0.2", "0.3");
    simplifies("ln(e^t)", "t");
    simplifies("exp(t) exp(-t)", "1");
    simplifies("cosh(-5000t)", "cosh(5000*t)");
    // Symbolic sums keep the shape that was typed.
    simplifies("(t + 1)/2", "(t + 1)/2");
    assert_eq!(
        unicode(&simplify(&parse("(-20 + √(400 - 200))/10"))),
        "−2 + √2"
    );
    assert_eq!(latex(&simplify(&parse("sqrt(200)"))), "10 \\sqrt{2}");
}

/// The LaTeX of the symbol `name`.
#[track_caller]
fn latex_name(name: &str, expected: &str) {
    assert_eq!(latex(&Expr::sym(name)), expected, "the LaTeX of {name:?}");
}

#[test]
fn latex_names_are_commands_and_ascii() {
    latex_name("x0", "x_{0}");
    latex_name("v_0", "v_{0}");
    latex_name("C1", "C_{1}");
    latex_name("ab", "\\mathrm{ab}");
    latex_name("omega", "\\omega");
    latex_name("omega0", "\\omega_{0}");
    latex_name("ω", "\\omega");
    // Issue 10 §6: `ω_0` printed raw as `ω_{0}`, which breaks pdflatex.
    latex_name("ω_0", "\\omega_{0}");
    latex_name("θ", "\\theta");
    latex_name("ϑ", "\\vartheta");
    latex_name("φ", "\\phi");
    latex_name("Ω", "\\Omega");
    latex_name("Delta", "\\Delta");
    latex_name("Α", "\\mathrm{A}");
    latex_name("αβ", "\\alpha\\beta");
    latex_name("βx", "\\beta x");
    latex_name("x_ω", "x_{\\omega}");
    // A letter LaTeX has no command for: its code point, never raw.
    latex_name("é", "\\text{U+00E9}");
    latex_name("ж1", "\\text{U+0436}_{1}");
    // Every Greek letter the grammar reads prints as ASCII.
    for c in ('\u{0391}'..='\u{03A9}')
        .chain('\u{03B1}'..='\u{03C9}')
        .chain(['\u{03D1}', '\u{03D5}'])
    {
        let printed = latex(&Expr::sym(&c.to_string()));
        assert!(printed.is_ascii(), "{c} prints as {printed}");
    }
    let e = Expr::add(vec![
        Expr::mul(vec![Expr::sym("omega"), Expr::sym("x0")]),
        Expr::Deriv("θ".to_string(), 2),
    ]);
    assert_eq!(latex(&e), "\\omega x_{0} + \\theta^{\\prime\\prime}");
}

/// A product nested in a product (built only by a display form: `Expr::mul` flattens)
/// keeps its brackets in every printer, also after a leading minus: the pendulum's
/// −(g/l)·sin(x), not −g·sin(x)/l.
#[test]
fn a_nested_product_is_bracketed() {
    let g_over_l = Expr::div(Expr::sym("g"), Expr::sym("l"));
    let x = Expr::sym("x");
    let minus = Expr::Mul(vec![
        Expr::int(-1),
        g_over_l.clone(),
        Expr::call(Func::Sin, x.clone()),
    ]);
    assert_eq!(unicode(&minus), "−(g/l)·sin(x)");
    assert_eq!(ascii(&minus), "-(g/l)*sin(x)");
    assert_eq!(
        latex(&minus),
        "-\\left(\\frac{g}{l}\\right) \\sin\\left(x\\right)"
    );
    let plus = Expr::Mul(vec![g_over_l.clone(), x.clone()]);
    assert_eq!(unicode(&plus), "(g/l)·x");
    let mathml = oscillate::render::mathml::inner(&minus);
    assert!(
        mathml.starts_with("<mo>−</mo><mrow><mo>(</mo><mfrac>"),
        "{mathml}"
    );
    // The ASCII form reads back to the same value; flat products print as before.
    let read = read_expression(&ascii(&minus), &Context::open(Mode::Expression))
        .unwrap()
        .value;
    assert_eq!(simplify(&read), simplify(&minus));
    assert_eq!(unicode(&Expr::times(g_over_l, x)), "g·x/l");
}

#[test]
fn simplify_keeps_what_is_undefined() {
    // t/t is undefined at t = 0, so it is not 1.
    let s = simplify(&parse("t/t"));
    assert_ne!(s, Expr::int(1));
    assert_eq!(evaluate(&s, &at(0.0)), Ok(Value::Undefined));
    for input in ["1/t - 1/t", "0*ln(t)", "t^2/t^2"] {
        let s = simplify(&parse(input));
        assert!(
            real(&s, 0.0).is_nan(),
            "simplify({input}) = {} is defined at 0",
            ascii(&s)
        );
    }
    // u^0 and 1^x keep the domain of u and x: ln(t)^0 is not 1 at t < 0,
    // nor is (√t)² equal to t there.
    for input in ["ln(t)^0", "1^ln(t)", "sqrt(t)^2", "(t^(1/2))^4"] {
        let s = simplify(&parse(input));
        assert!(
            real(&s, -1.0).is_nan(),
            "simplify({input}) = {} is defined at -1",
            ascii(&s)
        );
        assert_relative_eq!(real(&s, 4.0), real(&parse(input), 4.0));
    }
    // (f64 says (1/0)^0 = 1, 1^(1/0) = 1 and 1/(1/0) = 0; the expressions
    // keep their division by zero.)
    for (input, not) in [("(1/t)^0", "1"), ("1^(1/t)", "1"), ("(1/t)^(-1)", "t")] {
        assert_ne!(ascii(&simplify(&parse(input))), not, "{input}");
    }
    assert_eq!(simplify(&parse("cos(t)^0")), Expr::int(1));
    assert_eq!(simplify(&parse("1^sin(t)")), Expr::int(1));
    // √(t²) is |t|, not t.
    assert_relative_eq!(real(&simplify(&parse("sqrt(t^2)")), -2.0), 2.0);
}

#[test]
fn simplify_is_sound_at_random_points() {
    let inputs = [
        "(t+1)(t-1) - t^2",
        "sqrt(200) t + sqrt(8) t",
        "exp(2t) exp(-t)^2 + ln(exp(3t))",
        "(2t)^3/(4t)",
        "sin(-t) + cos(-t) + tanh(-2t)",
        "abs(-3t) + (t^2)^(3/2)",
        "2^(1/2) 2^(3/2) t^(1/2) t^(1/2)",
        "(-20 + sqrt(400 - 4*5*10))/10 t",
        "1/(t+1) + 1/(t+1) - 2/(t+1)",
        "sqrt(t^2 + 1)/sqrt(t^2 + 1)",
    ];
    let mut points = Points(7);
    for input in inputs {
        let e = parse(input);
        let (s, _) = simplify_with_reason(&e, &Assumptions::default());
        for _ in 0..20 {
            let t = points.next(-3.0, 3.0);
            let (x, y) = (real(&e, t), real(&s, t));
            if x.is_finite() {
                assert!(
                    (x - y).abs() <= 1e-12 * (1.0 + x.abs()),
                    "{input} = {x} but simplified {} = {y} at t = {t}",
                    ascii(&s)
                );
            }
        }
    }
}

// ---- robust evaluation --------------------------------------------------

#[test]
fn intermediate_overflow_is_harmless() {
    let e = parse("exp(-5000t)*cosh(5000t)");
    assert_eq!(real(&e, 1.0), 0.5);
    let compiled = Program::compile(&e, &["t"]).unwrap();
    assert_eq!(compiled.eval(&[1.0]), 0.5);
    assert_relative_eq!(real(&parse("exp(1000)/exp(999)"), 0.0), std::f64::consts::E);
    // A literal beyond the double range keeps its size exactly.
    assert_relative_eq!(real(&parse("1e400*1e-400"), 0.0), 1.0);
    assert_relative_eq!(real(&parse("exp(1000000)*exp(-1000000)"), 0.0), 1.0);
}

#[test]
fn stiff_answer_matches_the_two_exponential_solution() {
    // x'' + 10000x' + x = 0, x(0) = 1, x'(0) = 0: roots r₁,₂ = −5000 ± √24999999.
    let e = parse(
        "(5000*sqrt(24999999)*sinh(sqrt(24999999)*t)/24999999 + cosh(sqrt(24999999)*t))*exp(-5000*t)",
    );
    let root = 24_999_999f64.sqrt();
    let r2 = -5000.0 - root;
    let r1 = 1.0 / r2; // r₁r₂ = 1, without the cancellation of −5000 + √…
    let exact = |t: f64| (r2 * (r1 * t).exp() - r1 * (r2 * t).exp()) / (r2 - r1);
    let compiled = Program::compile(&e, &["t"]).unwrap();
    for t in [1e-4, 1.0, 1e4] {
        let v = real(&e, t);
        assert!(v.is_finite(), "x({t}) = {v}");
        // At t = 1e4 the scales ±5·10⁷ cancel, leaving ~1e-8 relative.
        assert_relative_eq!(v, exact(t), max_relative = 1e-7);
        assert_relative_eq!(compiled.eval(&[t]), v, max_relative = 1e-12);
        assert_relative_eq!(real(&simplify(&e), t), v, max_relative = 1e-9);
    }
}

#[test]
fn infinite_undefined_and_complex_values() {
    let none = Bindings::new();
    assert_eq!(
        evaluate(&parse("1/0"), &none),
        Ok(Value::Infinite { negative: false })
    );
    assert_eq!(
        evaluate(&parse("-1/0"), &none),
        Ok(Value::Infinite { negative: true })
    );
    assert_eq!(evaluate(&parse("0/0"), &none), Ok(Value::Undefined));
    assert_eq!(
        evaluate(&parse("ln(0)"), &none),
        Ok(Value::Infinite { negative: true })
    );
    // A double overflows; the extended range does not, and the value is
    // finite: e^1000 = 10^434.29…
    match evaluate(&parse("exp(1000)"), &none) {
        Ok(Value::OutOfRange { negative, log10 }) => {
            assert!(!negative);
            approx::assert_relative_eq!(
                log10,
                1000.0 / std::f64::consts::LN_10,
                max_relative = 1e-14
            );
        }
        other => panic!("{other:?}"),
    }
    assert!(matches!(
        evaluate(&parse("-1e400"), &none),
        Ok(Value::OutOfRange { negative: true, log10 }) if (log10 - 400.0).abs() < 1e-12
    ));
    // A pole stays infinite, and so does e^(1/0).
    assert_eq!(
        evaluate(&parse("exp(1/0)"), &none),
        Ok(Value::Infinite { negative: false })
    );
    let z = eval_complex(&parse("sqrt(-4)"), &none).unwrap();
    assert_eq!((z.re, z.im), (0.0, 2.0));
    assert_eq!(
        evaluate(&parse("sqrt(-4)"), &none),
        Ok(Value::Complex { re: 0.0, im: 2.0 })
    );
    assert_eq!(
        evaluate(&parse("(-2)^3"), &none),
        Ok(Value::Real { value: -8.0 })
    );
    assert!(eval_real(&parse("sqrt(-4)"), &none).unwrap().is_nan());
    assert!(eval_real(&parse("t"), &none).is_err());
}

// ---- random expression trees ------------------------------------------

fn leaf() -> impl Strategy<Value = Expr> {
    prop_oneof![
        3 => Just(Expr::sym("t")),
        2 => (-12i64..12).prop_map(Expr::int),
        1 => (1i64..9, 2i64..9).prop_map(|(p, q)| Expr::frac(p, q)),
        1 => Just(Expr::Num(Number::parse_literal("2.5").unwrap())),
        1 => Just(Expr::pi()),
        1 => Just(Expr::Const(Constant::E)),
    ]
}

const FUNCS: [Func; 12] = [
    Func::Exp,
    Func::Ln,
    Func::Sin,
    Func::Cos,
    Func::Tan,
    Func::Sinh,
    Func::Cosh,
    Func::Tanh,
    Func::Asin,
    Func::Acos,
    Func::Atan,
    Func::Abs,
];

/// Expression trees built from the grammar's pieces: sums, products,
/// quotients, negation, powers (integer, half-integer and symbolic), calls.
fn tree() -> impl Strategy<Value = Expr> {
    leaf().prop_recursive(4, 40, 4, |inner| {
        prop_oneof![
            prop::collection::vec(inner.clone(), 2..4).prop_map(Expr::add),
            prop::collection::vec(inner.clone(), 2..4).prop_map(Expr::mul),
            (inner.clone(), inner.clone()).prop_map(|(a, b)| Expr::div(a, b)),
            inner.clone().prop_map(Expr::neg),
            (
                inner.clone(),
                prop::sample::select(vec![
                    (2, 1),
                    (3, 1),
                    (-1, 1),
                    (-2, 1),
                    (1, 2),
                    (-1, 2),
                    (3, 2)
                ])
            )
                .prop_map(|(b, (p, q))| Expr::pow(b, Expr::frac(p, q))),
            (inner.clone(), inner.clone()).prop_map(|(b, x)| Expr::pow(b, x)),
            (prop::sample::select(FUNCS.to_vec()), inner).prop_map(|(f, a)| Expr::call(f, a)),
        ]
    })
}

/// Both values finite and within `rel` of each other, or both the same
/// non-finite value.
fn same_value(x: f64, y: f64, rel: f64) -> bool {
    if x.is_finite() || y.is_finite() {
        (x - y).abs() <= rel * x.abs().max(y.abs()) || (x - y).abs() < 1e-300
    } else {
        x.is_nan() && y.is_nan() || x == y
    }
}

const POINTS: [f64; 4] = [0.3, 1.7, -2.2, 0.0];

/// Whether `e` is undefined at `t` in the sense simplification must keep:
/// some subexpression is NaN or ±∞ (a logarithm of 0, the root of a
/// negative number, a division by zero) while its operands are finite and
/// small (|v| < 100), so that no overflow is involved. Evaluation in f64 can
/// hide this (exp(−1/0) = 0), so the test looks inside.
fn undefined_at(e: &Expr, t: f64) -> bool {
    let operands: Vec<&Expr> = match e {
        Expr::Add(xs) | Expr::Mul(xs) => xs.iter().collect(),
        Expr::Pow(a, b) => vec![&**a, &**b],
        Expr::Call(_, a) => vec![&**a],
        _ => Vec::new(),
    };
    if operands.iter().any(|x| undefined_at(x, t)) {
        return true;
    }
    let tame = operands.iter().all(|x| {
        let v = real(x, t);
        v.is_finite() && v.abs() < 100.0
    });
    !operands.is_empty() && tame && !real(e, t).is_finite()
}

proptest! {
    #![proptest_config(ProptestConfig { cases: 300, rng_seed: proptest::test_runner::RngSeed::Fixed(0x05c1_11a7e), ..ProptestConfig::default() })]

    #[test]
    fn ascii_round_trips(e in tree()) {
        let printed = ascii(&e);
        let ctx = Context::new(Mode::Expression, &[]);
        let back = read_expression(&printed, &ctx)
            .map_err(|err| TestCaseError::fail(format!("{printed:?} does not re-parse: {err}")))?
            .value;
        for t in POINTS {
            let (x, y) = (real(&e, t), real(&back, t));
            // Printing may regroup an operation (e^7 as exp(1)^7), which
            // can move the last bits; sin of a large argument amplifies that.
            prop_assert!(same_value(x, y, 1e-9), "{printed} at t = {t}: {x} vs re-parsed {y}");
        }
    }

    #[test]
    fn unicode_round_trips(e in tree()) {
        let printed = unicode(&e);
        let ctx = Context::new(Mode::Expression, &[]);
        let back = read_expression(&printed, &ctx)
            .map_err(|err| TestCaseError::fail(format!("{printed:?} does not re-parse: {err}")))?
            .value;
        for t in POINTS {
            let (x, y) = (real(&e, t), real(&back, t));
            // Printing may regroup an operation (e^7 as exp(1)^7), which
            // can move the last bits; sin of a large argument amplifies that.
            prop_assert!(same_value(x, y, 1e-9), "{printed} at t = {t}: {x} vs re-parsed {y}");
        }
        prop_assert!(!latex(&e).is_empty());
    }

    #[test]
    fn latex_round_trips(e in tree()) {
        // The LaTeX a student copies from the program's output reads back.
        let printed = latex(&e);
        let ctx = Context::new(Mode::Expression, &[]);
        let back = read_expression(&printed, &ctx)
            .map_err(|err| TestCaseError::fail(format!("{printed:?} does not re-parse: {err}")))?
            .value;
        for t in POINTS {
            let (x, y) = (real(&e, t), real(&back, t));
            prop_assert!(same_value(x, y, 1e-9), "{printed} at t = {t}: {x} vs re-parsed {y}");
        }
    }

    #[test]
    fn compiled_agrees_with_the_tree(e in tree()) {
        let program = Program::compile(&e, &["t"]).unwrap();
        let mut stack = program.new_stack();
        for t in POINTS {
            let (x, y) = (real(&e, t), program.eval_with(&[t], &mut stack));
            prop_assert!(same_value(x, y, 1e-12), "{} at t = {t}: tree {x}, compiled {y}", ascii(&e));
        }
    }

    #[test]
    fn simplify_is_sound(e in tree()) {
        let (s, _) = simplify_with_reason(&e, &Assumptions::default());
        // Both ways. Where the original is undefined, so is the result:
        // `ln(t)^0` is not 1 at t < 0, nor `1/t - 1/t` 0 at t = 0.
        for t in POINTS {
            if undefined_at(&e, t) {
                prop_assert!(
                    undefined_at(&s, t) || !real(&s, t).is_finite(),
                    "{} is undefined at t = {t} but simplified {} = {}", ascii(&e), ascii(&s), real(&s, t)
                );
            }
        }
        // Where it is finite, the values agree. Not at t = 0: there f64
        // makes undefined forms finite, as (2^0)^(1/0) = 1^∞ = 1, while the
        // simplified 2^(t/t) is rightly NaN (the check above covers t = 0).
        for t in [0.3, 1.7, -2.2] {
            let (x, y) = (real(&e, t), real(&s, t));
            if x.is_finite() && x.abs() < 1e12 {
                prop_assert!(
                    (x - y).abs() <= 1e-9 * (1.0 + x.abs()),
                    "{} = {x} but simplified {} = {y} at t = {t}", ascii(&e), ascii(&s)
                );
            }
        }
    }

    #[test]
    fn derivatives_of_random_trees_match(e in tree()) {
        let d = differentiate(&e, "t", "t");
        for t in [0.3, 1.7, -2.2] {
            let h = 1e-6;
            let (lo, mid, hi) = (real(&e, t - h), real(&e, t), real(&e, t + h));
            let exact = real(&d, t);
            let numeric = (hi - lo) / (2.0 * h);
            // Only where the function is smooth and tame around t.
            let tame = [lo, mid, hi, exact].iter().all(|v| v.is_finite() && v.abs() < 1e4);
            let second = (hi - 2.0 * mid + lo) / (h * h);
            if tame && second.abs() < 1e4 {
                prop_assert!(
                    (numeric - exact).abs() <= 1e-4 * (1.0 + exact.abs()),
                    "d/dt {} at {t}: {} = {exact}, finite difference {numeric}", ascii(&e), ascii(&d)
                );
            }
        }
    }
}

/// Exact numbers far from 1 print as a mantissa times a power of ten outside
/// float's 1e-5 ≤ |v| < 1e16, in every style: ASCII as typed (`6.674e-11`,
/// which reads back to the same exact number), Unicode `6.674·10⁻¹¹`,
/// LaTeX `6.674 \times 10^{-11}`; a number of more than 17 significant
/// digits (2¹⁰⁰ written out) stays as it is.
#[test]
fn numbers_far_from_one_print_in_scientific_notation() {
    for (typed, text, pretty, tex) in [
        (
            "6.674e-11",
            "6.674e-11",
            "6.674·10⁻¹¹",
            "6.674 \\times 10^{-11}",
        ),
        (
            "-6.022e23",
            "-6.022e23",
            "−6.022·10²³",
            "-6.022 \\times 10^{23}",
        ),
        ("1e300", "1e300", "10³⁰⁰", "10^{300}"),
        ("0.000001", "1e-6", "10⁻⁶", "10^{-6}"),
        ("0.00001", "0.00001", "0.00001", "0.00001"),
        (
            "1e15",
            "1000000000000000",
            "1000000000000000",
            "1000000000000000",
        ),
        ("1e16", "1e16", "10¹⁶", "10^{16}"),
        (
            "1267650600228229401496703205376",
            "1267650600228229401496703205376",
            "1267650600228229401496703205376",
            "1267650600228229401496703205376",
        ),
        (
            "(1.6e-19)^2",
            "1.6e-19^2",
            "(1.6·10⁻¹⁹)²",
            "\\left(1.6 \\times 10^{-19}\\right)^{2}",
        ),
        ("x/1e300", "x/1e300", "x/10³⁰⁰", "\\frac{x}{10^{300}}"),
        ("2*3e20", "2*3e20", "2·3·10²⁰", "2 \\cdot 3 \\times 10^{20}"),
    ] {
        let ctx = Context::new(Mode::Expression, &["x"]);
        let e = read_expression(typed, &ctx).unwrap().value;
        assert_eq!(ascii(&e), text, "{typed}");
        assert_eq!(unicode(&e), pretty, "{typed}");
        assert_eq!(latex(&e), tex, "{typed}");
        // The ASCII form reads back to the same exact expression.
        let back = read_expression(text, &ctx).unwrap().value;
        assert_eq!(ascii(&back), text, "{typed}");
        assert_eq!(
            eval_real(&back, &Bindings::from([("x".to_string(), 2.0)])).ok(),
            eval_real(&e, &Bindings::from([("x".to_string(), 2.0)])).ok(),
            "{typed}"
        );
    }
    // A fraction whose denominator is far from 1.
    let e = simplify(&parse("1/3e20"));
    assert_eq!(unicode(&e), "1/(3·10²⁰)");
    assert_eq!(ascii(&e), "1/3e20");
    assert_eq!(latex(&e), "\\frac{1}{3 \\times 10^{20}}");
}
