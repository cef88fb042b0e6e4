//! Table tests for the grammar (`grammar/expr.pest`) and the lowering to
//! expressions: one line per case, over `#[track_caller]` helpers. Every
//! grammar rule's `Accepted:` example appears here, as do the precedence and
//! implicit-multiplication rules of the issue and every kind of parse error.

use oscillate::symbolic::eval::{evaluate, Bindings, Value};
use oscillate::symbolic::print::ascii;
use oscillate::symbolic::{Func, Function};
use oscillate::syntax::ParseErrorKind::*;
use oscillate::syntax::{
    read_answer, read_equation, read_expression, Context, Mode, ParseErrorKind, WarningKind,
};

/// Parameters a typical exercise declares.
const KNOWN: &[&str] = &["a", "b", "c", "g", "k", "l", "m", "w", "x0", "C1", "v_0"];

fn ctx() -> Context {
    Context::new(Mode::Expression, KNOWN)
}

/// `input` reads (as an expression, no warnings) to the ASCII `expected`.
#[track_caller]
fn read(input: &str, expected: &str) {
    match read_expression(input, &ctx()) {
        Ok(r) => {
            assert_eq!(ascii(&r.value), expected, "reading {input:?}");
            assert!(r.warnings.is_empty(), "{input:?} warned: {:?}", r.warnings);
        }
        Err(e) => panic!("{input:?} was rejected: {e}"),
    }
}

/// `input` reads as an answer (an `x(t) =` prefix allowed) to `expected`.
#[track_caller]
fn answer(input: &str, expected: &str) {
    match read_answer(input, &ctx()) {
        Ok(r) => assert_eq!(ascii(&r.value), expected, "reading {input:?}"),
        Err(e) => panic!("{input:?} was rejected: {e}"),
    }
}

/// `input` reads to `expected` with exactly one warning, whose message is
/// `message`.
#[track_caller]
fn warns(input: &str, expected: &str, message: &str) {
    let r = read_expression(input, &ctx()).unwrap_or_else(|e| panic!("{input:?}: {e}"));
    assert_eq!(ascii(&r.value), expected, "reading {input:?}");
    let messages: Vec<String> = r.warnings.iter().map(|w| w.kind.to_string()).collect();
    assert_eq!(messages, [message], "warnings of {input:?}");
}

/// The constant expression `input` is worth `expected` (relative 1e-15).
#[track_caller]
fn value(input: &str, expected: f64) {
    let e = read_expression(input, &ctx())
        .unwrap_or_else(|e| panic!("{input:?}: {e}"))
        .value;
    match evaluate(&e, &Bindings::new()) {
        Ok(Value::Real { value }) => {
            approx::assert_relative_eq!(value, expected, max_relative = 1e-15)
        }
        other => panic!("{input:?} is worth {other:?}, not {expected}"),
    }
}

/// `input` (an equation) reads to `lhs = rhs` with unknown function
/// `dependent`; every name is a symbol, as for equations with parameters.
#[track_caller]
fn equation(input: &str, lhs: &str, rhs: &str, dependent: &str) {
    let r = read_equation(input, &Context::open(Mode::Equation))
        .unwrap_or_else(|e| panic!("{input:?} was rejected: {e}"));
    assert_eq!(ascii(&r.value.lhs), lhs, "left side of {input:?}");
    assert_eq!(ascii(&r.value.rhs), rhs, "right side of {input:?}");
    assert_eq!(r.value.dependent.as_deref(), Some(dependent), "{input:?}");
}

/// The error kind of reading `input` in `mode` (with the [`KNOWN`] names).
#[track_caller]
fn error_of(input: &str, mode: Mode) -> ParseErrorKind {
    let ctx = Context::new(mode, KNOWN);
    let result = match mode {
        Mode::Expression => read_expression(input, &ctx).map(|_| ()),
        Mode::Answer => read_answer(input, &ctx).map(|_| ()),
        Mode::Equation => read_equation(input, &ctx).map(|_| ()),
    };
    match result {
        Ok(()) => panic!("{input:?} was accepted"),
        Err(e) => e.kind,
    }
}

/// `rejects!(input, Pattern)`: reading `input` as an expression fails with
/// an error kind matching the pattern. `rejects!(mode; input, Pattern)`
/// reads in another mode.
macro_rules! rejects {
    ($mode:expr; $input:expr, $($pattern:tt)+) => {{
        let kind = error_of($input, $mode);
        assert!(matches!(kind, $($pattern)+), "{:?} gave {kind:?}", $input);
    }};
    ($input:expr, $($pattern:tt)+) => {
        rejects!(Mode::Expression; $input, $($pattern)+)
    };
}

/// The message of the error of reading `input` as an expression.
#[track_caller]
fn message(input: &str) -> String {
    match read_expression(input, &ctx()) {
        Ok(_) => panic!("{input:?} was accepted"),
        Err(e) => e.to_string(),
    }
}

// ---- grammar rules, each with its `Accepted:` examples --------------------

#[test]
fn whitespace() {
    read("3 t exp(-2 t)", "3*t*exp(-2*t)");
    read(" \t2\u{A0}t\n", "2*t");
}

#[test]
fn input_and_equals() {
    answer("x(t) = e^(-t)", "exp(-t)");
    equation("5x'' + 20x' + 10x = 0", "5*x'' + 20*x' + 10*x", "0", "x");
    read("t^2", "t^2");
}

#[test]
fn expr_and_operand() {
    read("2t + 3", "2*t + 3");
    read("-t^2", "-t^2");
    read("2^-1", "1/2");
    read("(t+1)(t-1)", "(t + 1)*(t - 1)");
    read("-2t", "-2*t");
    read("--t", "t");
    read("+t", "t");
    read("-+-t", "t");
}

#[test]
fn prefix_and_infix_operators() {
    read("\u{2212}t", "-t");
    read("2 + t", "2 + t");
    read("2 - t", "2 - t");
    read("2 * t", "2*t");
    read("t / 2", "t/2");
    read("t ^ 2", "t^2");
    read("t ** 2", "t^2");
    read("2·t", "2*t");
    read("2×t", "2*t");
    read("2⋅t", "2*t");
    read("t÷2", "t/2");
    read("2−t", "2 - t");
}

#[test]
fn factor_superscript_and_sup_digit() {
    read("t²", "t^2");
    read("a²", "a^2");
    read("(t+1)³", "(t + 1)^3");
    read("t⁻¹", "1/t");
    read("2t⁻²", "2/t^2");
    read("t¹⁰", "t^10");
    value("2⁰", 1.0);
    value("2¹", 2.0);
    value("2⁴⁵", 2f64.powi(45));
    value("10⁸", 1e8);
    value("2⁻³", 0.125);
    read("t⁶⁷⁹", "t^679");
}

#[test]
fn primary_and_number() {
    value("42", 42.0);
    value("1.5", 1.5);
    value(".5", 0.5);
    value("3.", 3.0);
    value("1.5e3", 1500.0);
    value("2.5E-2", 0.025);
    value("2e-3", 0.002);
    value("1e+2", 100.0);
    // Exact: 0.1 + 0.2 is 3/10, and the decimal prints back as a decimal.
    read("0.1+0.2", "0.1 + 0.2");
    // An exponent needs digits, so these are products with Euler's e.
    read("2e^t", "2*exp(t)");
    read("2exp(t)", "2*exp(t)");
    read("2.5", "2.5");
    rejects!("1e99999", NumberTooLarge { .. });
}

#[test]
fn group_and_call() {
    read("(t + 1)", "t + 1");
    read("[t + 1]", "t + 1");
    read("sin(t)", "sin(t)");
    read("exp(-2t)", "exp(-2*t)");
    read("sqrt(200)", "sqrt(200)");
    read("atan(b/(2w))", "atan(b/(2*w))");
    // A name that is not a function before `(` is a product.
    read("c(t+1)", "c*(t + 1)");
    read("c(t)", "c*t");
    read("-c(t)", "-c*t");
    read("a + c(t)", "a + c*t");
}

#[test]
fn bare_function() {
    read("sin θ".replace('θ', "t").as_str(), "sin(t)");
    read("sin 2t", "sin(2*t)");
    read("ln t", "log(t)");
    read("sin t cos t", "sin(t)*cos(t)");
    read("(g/l) sin t", "g*sin(t)/l");
    rejects!("sin", MissingArgument { ref function } if function == "sin");
    rejects!("2 + cos", MissingArgument { ref function } if function == "cos");
}

#[test]
fn function_names() {
    for (typed, printed) in [
        ("exp", "exp"),
        ("ln", "log"),
        ("log", "log"),
        ("sin", "sin"),
        ("cos", "cos"),
        ("tan", "tan"),
        ("sinh", "sinh"),
        ("cosh", "cosh"),
        ("tanh", "tanh"),
        ("asin", "asin"),
        ("arcsin", "asin"),
        ("acos", "acos"),
        ("arccos", "acos"),
        ("atan", "atan"),
        ("arctan", "atan"),
        ("abs", "abs"),
    ] {
        read(&format!("{typed}(t)"), &format!("{printed}(t)"));
    }
    read("sqrt(t)", "sqrt(t)");
    value("ln(e)", 1.0);
    value("log(e^2)", 2.0);
    value("abs(-3)", 3.0);
    value("arccos(0)", std::f64::consts::FRAC_PI_2);
    value("atan(1)*4", std::f64::consts::PI);
}

#[test]
fn constants() {
    value("pi", std::f64::consts::PI);
    value("π", std::f64::consts::PI);
    value("e", std::f64::consts::E);
    read("2pi", "2*pi");
    read("2π", "2*pi");
    read("e", "exp(1)");
    read("e^(-t)", "exp(-t)");
    // A context that declares `e` a parameter reads it as a symbol.
    let with_e = Context::new(Mode::Expression, &["e"]);
    let r = read_expression("e^2", &with_e).unwrap();
    assert_eq!(ascii(&r.value), "e^2");
}

#[test]
fn sqrt_sign() {
    read("√2", "sqrt(2)");
    read("√(t+1)", "sqrt(t + 1)");
    read("√c", "sqrt(c)");
    // The root takes the factor right after it: √2t is √2·t.
    read("√2t", "sqrt(2)*t");
    read("√t²", "sqrt(t^2)");
    value("√9", 3.0);
}

#[test]
fn names() {
    read("t", "t");
    read("x0", "x0");
    read("C1", "C1");
    read("v_0", "v_0");
    let greek = Context::new(Mode::Expression, &["omega", "θ", "Z", "α", "ω"]);
    for name in ["omega", "θ", "Z", "α", "ω"] {
        assert_eq!(ascii(&read_expression(name, &greek).unwrap().value), name);
    }
    // An unknown run of known letters is their product, with a warning.
    warns("ct", "c*t", "`ct` is read as the product c·t");
}

// ---- precedence (the Pratt table) -----------------------------------------

#[test]
fn precedence() {
    read("-t^2", "-t^2");
    value("-2^2", -4.0);
    value("-2**2", -4.0);
    value("(-2)^2", 4.0);
    value("2^-1", 0.5);
    value("2^3^2", 512.0);
    value("2**3**2", 512.0);
    value("2**3", 8.0);
    value("(2^3)^2", 64.0);
    value("1 - 2 - 3", -4.0);
    value("12/3/2", 2.0);
    value("2 + 3*4", 14.0);
    value("2*3^2", 18.0);
    value("-3^2 + 1", -8.0);
    value("2^-2^2", 0.0625);
    read("-2t", "-2*t");
    read("t^-1", "1/t");
}

#[test]
fn implicit_multiplication() {
    read("2t", "2*t");
    read("2pi", "2*pi");
    read("3t^2", "3*t^2");
    read("2(t+1)", "2*(t + 1)");
    read("(t+1)(t-1)", "(t + 1)*(t - 1)");
    read("sqrt(2)t", "sqrt(2)*t");
    read(
        "(1-sqrt(2))e^(-(2+sqrt(2))t)",
        "(1 - sqrt(2))*exp(-(2 + sqrt(2))*t)",
    );
    read("3 t exp(-2 t)", "3*t*exp(-2*t)");
    read("2t e^(-t)", "2*t*exp(-t)");
    read("t(t+1)", "t*(t + 1)");
    read("2 sin(t)cos(t)", "2*sin(t)*cos(t)");
    rejects!("2 3", AdjacentNumbers { ref left, ref right } if left == "2" && right == "3");
}

#[test]
fn ambiguous_readings_warn() {
    warns(
        "1/2t",
        "t/2",
        "`1/2t` is read as (1/2)·t; write `1/(2t)` if you meant that",
    );
    warns(
        "e^-2t",
        "exp(-2)*t",
        "`e^-2t` is read as e^(-2)·t; write `e^(-2t)` if you meant that",
    );
    // Written out, nothing is ambiguous.
    read("1/(2t)", "1/(2*t)");
    read("t/2", "t/2");
}

#[test]
fn unicode_input() {
    read("π", "pi");
    read("√2", "sqrt(2)");
    read("√(t+1)", "sqrt(t + 1)");
    read("2·t", "2*t");
    read("2×t", "2*t");
    read("2 − t", "2 - t");
    read("−t", "-t");
    read("t²", "t^2");
    read("2πt", "2*pi*t");
    equation("ẍ + ẋ = 0", "x'' + x'", "0", "x");
}

// ---- answers ---------------------------------------------------------------

#[test]
fn answer_prefixes() {
    answer("x(t) = 2e^(-t)", "2*exp(-t)");
    answer("x = 2e^(-t)", "2*exp(-t)");
    answer("x(t)=t", "t");
    answer("2e^(-t)", "2*exp(-t)");
    answer("y = 3t", "3*t");
    rejects!(Mode::Answer; "x(t) = 2 = 3", EqualsInAnswer);
    rejects!(Mode::Answer; "2 = 3", EqualsInAnswer);
    rejects!(Mode::Answer; "x'' + x", DerivativeNotAllowed { ref text } if text == "x''");
    rejects!("x = 2", EqualsInExpression);
}

// ---- equations -----------------------------------------------------------

#[test]
fn derivative_notations() {
    for (x, dep) in [
        ("x", "x"),
        ("y", "y"),
        ("q", "q"),
        ("theta", "theta"),
        ("θ", "θ"),
    ] {
        let both = |s: &str| s.replace('X', x);
        equation(&both("X'' + X' + X = 0"), &both("X'' + X' + X"), "0", dep);
        equation(
            &both("X''(t) + X'(t) + X(t) = 0"),
            &both("X'' + X' + X"),
            "0",
            dep,
        );
        equation(&both("d^2X/dt^2 + dX/dt = 0"), &both("X'' + X'"), "0", dep);
        equation(&both("d²X/dt² = -X"), &both("X''"), &both("-X"), dep);
        equation(&both("d2X/dt2 = 0"), &both("X''"), "0", dep);
    }
    equation("ẍ + ẋ + x = 0", "x'' + x' + x", "0", "x");
    equation("ÿ + ẏ + y = 0", "y'' + y' + y", "0", "y");
    equation("θ̈ + θ̇ + θ = 0", "θ'' + θ' + θ", "0", "θ");
    equation("x′′ + x′ = 0", "x'' + x'", "0", "x");
    equation("x″ + x = 0", "x'' + x", "0", "x");
    equation("x’’ + x = 0", "x'' + x", "0", "x");
    equation("x''( t ) = 0", "x''", "0", "x");
    equation(
        "d^2 theta/dt^2 + theta = 0",
        "theta'' + theta",
        "0",
        "theta",
    );
}

#[test]
fn equations_with_coefficients() {
    equation("5x'' + 20x' + 10x = 0", "5*x'' + 20*x' + 10*x", "0", "x");
    equation("m x'' + c x' + k x = 0", "m*x'' + c*x' + k*x", "0", "x");
    // Typed without spaces, the coefficients are split off the function.
    equation("mx'' + cx' + kx = 0", "m*x'' + c*x' + k*x", "0", "x");
    equation(
        "theta'' + (g/l) sin theta = 0",
        "theta'' + g*sin(theta)/l",
        "0",
        "theta",
    );
    equation("θ'' + (g/l) sin θ = 0", "θ'' + g*sin(θ)/l", "0", "θ");
    equation("L q'' + R q' + q/C = 0", "L*q'' + R*q' + q/C", "0", "q");
    equation("-x'' = x(t)", "-x''", "x", "x");
}

#[test]
fn equation_errors() {
    rejects!(Mode::Equation; "x'' + x", MissingEquals);
    rejects!(Mode::Equation; "x'' = x = 0", TooManyEquals { count: 2 });
    rejects!(Mode::Equation; "d^2x/dt + x = 0", MismatchedLeibniz { .. });
    rejects!(Mode::Equation; "d^2x/ds^2 + x = 0",
        WrongIndependentVariable { ref found, .. } if found == "s");
}

// ---- errors ----------------------------------------------------------------

#[test]
fn unknown_names_suggest() {
    let only_w = Context::new(Mode::Expression, &["w"]);
    let e = read_expression("2 omega t", &only_w).unwrap_err();
    assert_eq!(
        e.kind.to_string(),
        "unknown name `omega`; did you mean `w`?"
    );
    assert_eq!((e.span.start, e.span.end), (2, 7));
    let spelled = Context::new(Mode::Expression, &["omega"]);
    let e = read_expression("omga*t", &spelled).unwrap_err();
    assert_eq!(
        e.kind.to_string(),
        "unknown name `omga`; did you mean `omega`?"
    );
    let e = read_expression("zeta", &only_w).unwrap_err();
    assert_eq!(e.kind.to_string(), "unknown name `zeta`; known here: t, w");
    rejects!("C2", UnknownName { ref suggestion, .. } if suggestion.as_deref() == Some("C1"));
}

#[test]
fn bracket_errors() {
    assert_eq!(message("(2"), "missing `)` for the `(` at column 1");
    assert_eq!(message("x0*sin(2t"), "missing `)` for the `(` at column 7");
    assert_eq!(message("2*(3 + (t)"), "missing `)` for the `(` at column 3");
    rejects!(
        "[t + 1",
        MissingClosingParen {
            open: '[',
            close: ']',
            column: 1
        }
    );
    rejects!(
        "2)",
        UnmatchedClosingParen {
            close: ')',
            open: '('
        }
    );
    rejects!(
        "(2]",
        MismatchedBracket {
            found: ']',
            expected: ')',
            open: '(',
            column: 1
        }
    );
}

#[test]
fn operator_and_character_errors() {
    rejects!("2*", MissingOperand { ref operator } if operator == "*");
    rejects!("2 +", MissingOperand { ref operator } if operator == "+");
    rejects!("*2", MissingOperand { ref operator } if operator == "*");
    rejects!("2 ^ ", MissingOperand { ref operator } if operator == "^");
    rejects!("2 */ 3", MissingOperand { .. });
    rejects!("-", MissingOperand { .. } | UnexpectedEnd { .. });
    rejects!("|t|", UnexpectedChar { ref found, .. } if found == "|");
    rejects!("t!", UnexpectedChar { ref found, .. } if found == "!");
    rejects!("2,5", UnexpectedChar { ref found, .. } if found == ",");
    rejects!("2 $ 3", UnexpectedChar { ref found, .. } if found == "$");
    rejects!("sin()", UnexpectedChar { .. } | MissingArgument { .. });
    rejects!(Mode::Answer; "x'' + x", DerivativeNotAllowed { .. });
}

#[test]
fn limits() {
    rejects!("", Empty);
    rejects!("   \t", Empty);
    let long = "t+".repeat(5_000) + "t";
    rejects!(
        &long,
        TooLong {
            len: 10_001,
            max: 10_000
        }
    );
    let deep = "(".repeat(100) + "t" + &")".repeat(100);
    rejects!(&deep, TooDeep { .. });
    let tower = vec!["2"; 500].join("^");
    rejects!(&tower, TooDeep { .. });
    let roots = "√".repeat(100) + "2";
    rejects!(&roots, TooDeep { .. });
    // Just under the limits is fine.
    let nested = "(".repeat(60) + "t" + &")".repeat(60);
    read(&nested, "t");
    let sum = vec!["t"; 4_000].join("+");
    assert!(read_expression(&sum, &ctx()).is_ok());
}

#[test]
fn spans_point_at_the_mistake() {
    let e = read_expression("2*t + sin(", &ctx()).unwrap_err();
    assert_eq!((e.span.start, e.span.end), (9, 10));
    let e = read_expression("3 + 4*", &ctx()).unwrap_err();
    assert_eq!((e.span.start, e.span.end), (5, 6));
    let r = read_expression("3 + 1/2t", &ctx()).unwrap();
    assert!(matches!(
        r.warnings[0].kind,
        WarningKind::AmbiguousDivision { .. }
    ));
    assert_eq!((r.warnings[0].span.start, r.warnings[0].span.end), (4, 8));
}

#[test]
fn typing_slips() {
    // A split name binds like implicit multiplication: the power is on t.
    warns("ct^2", "c*t^2", "`ct` is read as the product c·t");
    warns("ct²", "c*t^2", "`ct` is read as the product c·t");
    warns(
        "x0e^(-t)",
        "x0*exp(-t)",
        "`x0e` is read as the product x0·e",
    );
    rejects!("sin^-1(t)", PowerOfFunction { ref function, ref power } if function == "sin" && power == "-1");
    rejects!("sin()", MissingArgument { ref function } if function == "sin");
    rejects!("2()", UnexpectedChar { ref found, .. } if found == "()");
    rejects!("2.3.4", UnexpectedChar { ref found, .. } if found == ".");
    rejects!("2 ** ** 3", MissingOperand { ref operator } if operator == "**");
    rejects!("tsin(t)", UnknownName { ref suggestion, .. } if suggestion.as_deref() == Some("t*sin"));
    // One-letter names get no edit-distance guess (`x` is not a typo of `t`).
    rejects!("2 x 3", UnknownName { ref suggestion, .. } if suggestion.is_none());
}

#[test]
fn latex_habits_and_capital_e() {
    // Braces group like brackets, as in LaTeX: `e^{-t}`.
    read("e^{-t}", "exp(-t)");
    read("2{t + 1}", "2*(t + 1)");
    // `E` is Euler's number too (as some CAS write it), unless declared.
    read("E^(-t)", "exp(-t)");
    rejects!("{t + 1]", ParseErrorKind::MismatchedBracket { .. });
}

#[test]
fn function_names_run_into_their_argument() {
    warns(
        "sin2t",
        "sin(2*t)",
        "`sin2t` is read as sin(2·t); write it with brackets to say so",
    );
    warns(
        "e^(-t)cos3t",
        "exp(-t)*cos(3*t)",
        "`cos3t` is read as cos(3·t); write it with brackets to say so",
    );
    warns(
        "cost",
        "cos(t)",
        "`cost` is read as cos(t); write it with brackets to say so",
    );
    answer("x(t) = 10e^(-t/4)sint", "10*exp(-t/4)*sin(t)");
}

#[test]
fn powers_of_functions_as_textbooks_write_them() {
    warns("sin^2(t)", "sin(t)^2", "`sin^2(t)` is read as sin(t)^2");
    warns("cos^2 t", "cos(t)^2", "`cos^2 t` is read as cos(t)^2");
    value("sin^2(0.7) + cos^2(0.7)", 1.0);
    // A negative power is ambiguous (inverse or reciprocal): an error that says both.
    rejects!("sin^-1(t)", ParseErrorKind::PowerOfFunction { .. });
}

#[test]
fn powers_of_functions_stand_wherever_a_call_may() {
    // After a coefficient, implicit or explicit.
    warns("2sin^2(t)", "2*sin(t)^2", "`sin^2(t)` is read as sin(t)^2");
    warns("2*sin^2(t)", "2*sin(t)^2", "`sin^2(t)` is read as sin(t)^2");
    warns("3cos^2(t)", "3*cos(t)^2", "`cos^2(t)` is read as cos(t)^2");
    warns("2 sin^2 t", "2*sin(t)^2", "`sin^2 t` is read as sin(t)^2");
    warns(
        "e^(-t)sin^2(t)",
        "exp(-t)*sin(t)^2",
        "`sin^2(t)` is read as sin(t)^2",
    );
    warns(
        "cos(t)sin^2(t)",
        "cos(t)*sin(t)^2",
        "`sin^2(t)` is read as sin(t)^2",
    );
    // In sums, inside brackets and after a minus.
    warns(
        "10(1 - 2sin^2(t/2))",
        "10*(1 - 2*sin(t/2)^2)",
        "`sin^2(t/2)` is read as sin(t/2)^2",
    );
    warns("-sin^2(t)", "-sin(t)^2", "`sin^2(t)` is read as sin(t)^2");
    warns(
        "1 - sin^2(t)",
        "1 - sin(t)^2",
        "`sin^2(t)` is read as sin(t)^2",
    );
    warns("t/sin^2(t)", "t/sin(t)^2", "`sin^2(t)` is read as sin(t)^2");
    // The power as `^(2)`, `^{2}` and a superscript; the message writes its digits.
    warns(
        "2sin^(2)(t)",
        "2*sin(t)^2",
        "`sin^(2)(t)` is read as sin(t)^2",
    );
    warns(
        "2sin^{2}(t)",
        "2*sin(t)^2",
        "`sin^{2}(t)` is read as sin(t)^2",
    );
    warns("sin²t", "sin(t)^2", "`sin²t` is read as sin(t)^2");
    warns("2sin²t", "2*sin(t)^2", "`sin²t` is read as sin(t)^2");
    warns("2sin²(t)", "2*sin(t)^2", "`sin²(t)` is read as sin(t)^2");
    warns(
        "1 - 2cos³(t)",
        "1 - 2*cos(t)^3",
        "`cos³(t)` is read as cos(t)^3",
    );
    // Every function, not only sin and cos.
    warns("2tan^2(t)", "2*tan(t)^2", "`tan^2(t)` is read as tan(t)^2");
    warns(
        "2cosh^2(t)",
        "2*cosh(t)^2",
        "`cosh^2(t)` is read as cosh(t)^2",
    );
    warns("3ln^2(t)", "3*log(t)^2", "`ln^2(t)` is read as ln(t)^2");
    // A bracket-less function's argument ends where the power of another begins.
    warns(
        "sin t sin²t",
        "sin(t)*sin(t)^2",
        "`sin²t` is read as sin(t)^2",
    );
    value("2sin^2(0.7) + 2cos^2(0.7)", 2.0);
    value("1 - 2sin^2(0.35) - cos(0.7)", 0.0);
    // Still refused, with the message written in plain digits.
    rejects!("2sin^-1(t)", PowerOfFunction { ref function, ref power } if function == "sin" && power == "-1");
    rejects!("-sin^-1(t)", PowerOfFunction { ref function, ref power } if function == "sin" && power == "-1");
    rejects!("sin⁻¹(t)", PowerOfFunction { ref function, ref power } if function == "sin" && power == "-1");
    rejects!("2sin⁻¹t", PowerOfFunction { ref function, ref power } if function == "sin" && power == "-1");
    let e = read_expression("2sin⁻¹(t)", &ctx()).unwrap_err();
    assert!(e.to_string().contains("`sin(…)^-1`"), "{e}");
}

// ---- the grammar documents itself ----------------------------------------

#[test]
fn every_grammar_rule_has_a_doc_with_an_accepted_example() {
    let grammar = include_str!("../grammar/expr.pest");
    let mut doc = String::new();
    let mut undocumented = Vec::new();
    for line in grammar.lines() {
        if let Some(text) = line.strip_prefix("///") {
            doc.push_str(text);
            continue;
        }
        if let Some((name, _)) = line.split_once(" = ") {
            if !name.starts_with(' ') && !name.starts_with("//") && !doc.contains("Accepted:") {
                undocumented.push(name.to_string());
            }
        }
        if !line.starts_with(' ') {
            doc.clear();
        }
    }
    assert!(
        undocumented.is_empty(),
        "rules without an accepted example: {undocumented:?}"
    );
}

#[test]
fn the_function_table_puts_longer_names_first() {
    // `sinh` must be found before `sin` in `sinht`, `arcsin` before `asin`.
    let names: Vec<&str> = Function::NAMES.iter().map(|(n, _)| *n).collect();
    for (i, short) in names.iter().enumerate() {
        for long in &names[i + 1..] {
            assert!(
                !long.starts_with(short),
                "`{long}` comes after `{short}`, which it begins with"
            );
        }
    }
    assert_eq!(
        Function::from_name("arcsin"),
        Some(Function::Func(Func::Asin))
    );
    assert_eq!(Function::from_name("sqrt"), Some(Function::Sqrt));
    assert_eq!(Function::from_name("Sin"), None);
    assert_eq!(
        Function::from_name_ignoring_case("SIN").map(|(n, _)| n),
        Some("sin")
    );
    // Every function has a name in the table, and it names that function.
    for f in [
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
    ] {
        let name = Function::Func(f).table_name();
        assert_eq!(
            Function::from_name(name),
            Some(Function::Func(f)),
            "{f:?} is {name:?}"
        );
    }
    assert_eq!(Function::Sqrt.table_name(), "sqrt");
}

// ---- LaTeX as students paste it (issue 10 §5) -----------------------------

#[test]
fn latex_fractions() {
    read(r"\frac{1}{2}", "1/2");
    read(r"\frac{t}{2}", "t/2");
    read(r"\dfrac{a}{b}", "a/b");
    read(r"\tfrac{a}{b}", "a/b");
    read(r"\frac{\pi}{4}", "pi/4");
    read(r"\frac12", "1/2");
    read(r"\frac 1 2", "1/2");
    read(r"\frac{a+b}{2c}", "(a + b)/(2*c)");
    // A fraction is one factor: nothing ambiguous about `\frac{1}{2}t`.
    read(r"\frac{1}{2}t", "t/2");
    read(r"\frac{1}{2t}", "1/(2*t)");
    read(r"x0 e^{-\frac{t}{2}}", "x0*exp(-t/2)");
    read(r"\sin\frac{\pi}{2}", "sin(pi/2)");
    rejects!(r"\frac{1}", LatexMissingArgument { ref command, .. } if command == "frac");
    rejects!(r"\frac", LatexMissingArgument { .. });
    rejects!(
        r"\frac{1}{+}",
        MissingOperand { .. } | UnexpectedChar { .. } | LatexMissingArgument { .. }
    );
}

#[test]
fn latex_roots_functions_and_operators() {
    read(r"\sqrt{2}", "sqrt(2)");
    read(r"\sqrt{t+1}", "sqrt(t + 1)");
    // TeX takes one token without braces: `\sqrt2t` is √2·t.
    read(r"\sqrt2 t", "sqrt(2)*t");
    read(r"\sqrt[3]{t}", "t^(1/3)");
    read(r"\sin(t)", "sin(t)");
    read(r"\sin t", "sin(t)");
    read(r"\sin{t}", "sin(t)");
    read(r"\cos\left(3t\right)", "cos(3*t)");
    read(r"\exp(-t)", "exp(-t)");
    read(r"\ln t", "log(t)");
    read(r"\arctan(t)", "atan(t)");
    read(r"2 \cdot t", "2*t");
    read(r"2\cdot t", "2*t");
    read(r"2\times t", "2*t");
    read(r"t \div 2", "t/2");
    read(r"\left(t+1\right)^{2}", "(t + 1)^2");
    read(r"\left[t+1\right]", "t + 1");
    read(r"\left|t - 3\right|", "abs(t - 3)");
    read(r"2\,t", "2*t");
    read(r"2\; t \quad + 1", "2*t + 1");
    read(r"\mathrm{e}^{-t}", "exp(-t)");
    read(r"\operatorname{sinh}(t)", "sinh(t)");
    rejects!(r"\sqrt", LatexMissingArgument { ref command, .. } if command == "sqrt");
    rejects!(r"\cdot t", MissingOperand { ref operator } if operator == r"\cdot");
}

#[test]
fn latex_greek_letters_and_pi() {
    value(r"\pi", std::f64::consts::PI);
    read(r"2\pi t", "2*pi*t");
    let greek = Context::new(Mode::Expression, &["ω", "θ", "ω_0"]);
    let reads = |input: &str| ascii(&read_expression(input, &greek).unwrap().value);
    assert_eq!(reads(r"\omega t"), "ω*t");
    assert_eq!(reads(r"\cos(\omega t)"), "cos(ω*t)");
    assert_eq!(reads(r"\omega_0 t"), "ω_0*t");
    assert_eq!(reads(r"\omega_{0} t"), "ω_0*t");
    assert_eq!(reads(r"\sin\theta"), "sin(θ)");
    // A spelled-out `\omega` is the letter, so it suggests what is known.
    let only_w = Context::new(Mode::Expression, &["w"]);
    let e = read_expression(r"\omega t", &only_w).unwrap_err();
    assert_eq!(e.kind.to_string(), "unknown name `ω`; did you mean `w`?");
}

#[test]
fn latex_commands_that_are_not_read_say_what_to_type() {
    let hint_of = |input: &str| match error_of(input, Mode::Expression) {
        UnknownLatexCommand { command, hint } => (command, hint),
        other => panic!("{input:?} gave {other:?}"),
    };
    assert_eq!(
        hint_of(r"\omegat"),
        (
            "omegat".to_string(),
            r"put a space after `\omega`, as in `\omega t`".to_string()
        )
    );
    assert_eq!(hint_of(r"\omgea").1, r"did you mean `\omega`?");
    assert!(
        hint_of(r"\int t").1.contains(r"`\frac`"),
        "{:?}",
        hint_of(r"\int t")
    );
    rejects!(r"2\prime", UnknownLatexCommand { ref command, .. } if command == "prime");
    assert_eq!(
        message(r"\int t"),
        r"`\int` is not read here; this program reads `\frac`, `\sqrt`, `\dot`, `\ddot`, `\cdot`, `\times`, `\left(…\right)`, `\left|…\right|`, Greek letters such as `\omega` and functions such as `\sin`; type anything else without LaTeX"
    );
}

#[test]
fn latex_derivatives_in_equations() {
    equation(
        r"\frac{d^2x}{dt^2} + 4\frac{dx}{dt} + 2x = 0",
        "x'' + 4*x' + 2*x",
        "0",
        "x",
    );
    equation(r"\dfrac{d^{2} x}{d t^{2}} = -x", "x''", "-x", "x");
    equation(r"\ddot{x} + \dot{x} + x = 0", "x'' + x' + x", "0", "x");
    equation(r"\ddot x + 5\dot x = 0", "x'' + 5*x'", "0", "x");
    equation(
        r"\ddot{\theta} + \frac{g}{l}\sin\theta = 0",
        "θ'' + g*sin(θ)/l",
        "0",
        "θ",
    );
    equation(r"\frac{d^2\theta}{dt^2} = 0", "θ''", "0", "θ");
    equation(
        r"x^{\prime\prime} + x^\prime + x = 0",
        "x'' + x' + x",
        "0",
        "x",
    );
    equation(
        r"m\ddot{x} + c\,\dot{x} + kx = 0",
        "m*x'' + c*x' + k*x",
        "0",
        "x",
    );
    rejects!(Mode::Equation; r"\frac{d}{dt}x = 0", DerivativeOperator { .. });
    rejects!(Mode::Equation; r"\frac{d^2x}{dt} = 0", MismatchedLeibniz { .. });
    rejects!(Mode::Equation; r"\frac{dx}{ds} = 0",
        WrongIndependentVariable { ref found, .. } if found == "s");
    rejects!(Mode::Equation; r"\dot = 0", LatexMissingArgument { ref command, .. } if command == "dot");
}

// ---- other input a student really types (issue 10 §5) ---------------------

#[test]
fn a_double_quote_is_two_primes() {
    equation("x\" + 4x' + 2x = 0", "x'' + 4*x' + 2*x", "0", "x");
    equation("x\"(t) = -x", "x''", "-x", "x");
    equation("x'\" = 0", "x'''", "0", "x");
}

#[test]
fn the_fraction_slash_is_a_typeset_fraction() {
    read("9⁄4", "9/4");
    // One number, so `9⁄4t` is (9/4)·t without the warning `9/4t` gets.
    read("9⁄4t", "9*t/4");
    read("9⁄4 sin(4t)", "9*sin(4*t)/4");
    // Between other things it divides.
    read("t⁄2", "t/2");
    read("(t+1)⁄2", "(t + 1)/2");
}

#[test]
fn degrees_are_read_as_radians_with_a_warning() {
    warns("45°", "pi/4", "`45°` is read as 45·π/180 (in radians)");
    warns(
        "sin(30°)",
        "sin(pi/6)",
        "`30°` is read as 30·π/180 (in radians)",
    );
    warns(
        "sin 90°",
        "sin(pi/2)",
        "`90°` is read as 90·π/180 (in radians)",
    );
    warns("a°", "a*pi/180", "`a°` is read as a·π/180 (in radians)");
    value("cos(60°)", 0.5000000000000001);
    rejects!("°", UnexpectedChar { ref found, .. } if found == "°");
    rejects!("²t", UnexpectedChar { ref found, .. } if found == "²");
}

#[test]
fn capitalised_functions_are_read_with_a_warning() {
    warns("Cos(3t)", "cos(3*t)", "`Cos` is read as the function `cos`");
    warns("SIN t", "sin(t)", "`SIN` is read as the function `sin`");
    warns("Exp(-t)", "exp(-t)", "`Exp` is read as the function `exp`");
    warns(
        "Sqrt(2)",
        "sqrt(2)",
        "`Sqrt` is read as the function `sqrt`",
    );
    // A LaTeX command's case is its meaning: `\Sin` is not `\sin`.
    rejects!(r"\Sin t", UnknownLatexCommand { .. });
}

#[test]
fn logarithms_to_a_base_are_refused_with_the_way_to_write_them() {
    rejects!("log10(t)", LogarithmBase { ref text } if text == "log10");
    rejects!("log_10(t)", LogarithmBase { .. });
    rejects!("log_{10} t", LogarithmBase { .. });
    rejects!(r"\log_{10} t", LogarithmBase { .. });
    rejects!("ln_2(t)", LogarithmBase { .. });
    // `ln2` is ln(2), as `sin2t` is sin(2t).
    value("ln(2)", std::f64::consts::LN_2);
}

#[test]
fn subscripts_written_the_latex_way() {
    // `x_{0}` and `x_0` are the known `x0`; `v0` is the known `v_0`.
    read("x_{0} t", "x0*t");
    read("x_0 t", "x0*t");
    read("v0", "v_0");
    read("C_1", "C1");
}

// ---- warnings the student must see (issue 9 §4) ----------------------------

#[test]
fn an_exponent_that_ends_early_warns() {
    warns(
        "e^-t/2",
        "exp(-t)/2",
        "`e^-t/2` is read as e^(-t)/2; write `e^(-t/2)` if you meant that",
    );
    warns(
        "e^-t*2",
        "exp(-t)*2",
        "`e^-t*2` is read as e^(-t)·2; write `e^(-t*2)` if you meant that",
    );
    warns(
        "3e^-2t",
        "3*exp(-2)*t",
        "`e^-2t` is read as e^(-2)·t; write `e^(-2t)` if you meant that",
    );
    // Written out, nothing is ambiguous.
    read("e^(-t)/2", "exp(-t)/2");
    read("e^(-t/2)", "exp(-t/2)");
    read("e^-t", "exp(-t)");
}

#[test]
fn a_division_followed_by_a_factor_warns() {
    warns(
        "1/2pi",
        "pi/2",
        "`1/2pi` is read as (1/2)·pi; write `1/(2pi)` if you meant that",
    );
    warns(
        "sqrt(4*k*m-c^2)/2m",
        "sqrt(4*k*m - c^2)*m/2",
        "`sqrt(4*k*m-c^2)/2m` is read as (sqrt(4*k*m-c^2)/2)·m; write `sqrt(4*k*m-c^2)/(2m)` if you meant that",
    );
    read("sqrt(4*k*m-c^2)/(2m)", "sqrt(4*k*m - c^2)/(2*m)");
}

/// `read_expression` reads a plain number (`6.5`, `-3`, `13/2`: what a drawn
/// value or a parameter prints as) without the grammar. The same text in
/// brackets always goes through the grammar; both must give the same number,
/// decimal flag included (`Debug` shows it; `==` on expressions ignores it),
/// and no warning.
fn same_as_the_grammar(text: &str) {
    let open = Context::open(Mode::Expression);
    let direct = read_expression(text, &open);
    let bracketed = read_expression(&format!("({text})"), &open);
    match (direct, bracketed) {
        (Ok(d), Ok(b)) => {
            assert_eq!(format!("{:?}", d.value), format!("{:?}", b.value), "{text}");
            assert_eq!(d.warnings.len(), b.warnings.len(), "{text}");
        }
        (Err(_), Err(_)) => {}
        (d, b) => panic!("{text}: {d:?} against {b:?}"),
    }
}

#[test]
fn plain_numbers_read_as_the_grammar_reads_them() {
    for text in [
        "0",
        "-0",
        "3",
        "-3",
        "6.5",
        "-0.5",
        "0.10",
        "007",
        "13/2",
        "-1/2",
        "4/2",
        "0/5",
        "1/0",
        "0/0",
        "1.5/2",
        "1.",
        ".5",
        "-",
        "--3",
        "3-",
        "1e3",
        "1/2/3",
        "12345678901234567890.5",
        "123456789012345678901234567",
        "9223372036854775807",
        "-9223372036854775808",
        "18446744073709551616/3",
    ] {
        same_as_the_grammar(text);
    }
}

proptest::proptest! {
    #![proptest_config(proptest::prelude::ProptestConfig::with_cases(2000))]
    #[test]
    fn plain_numbers_of_every_shape_read_as_the_grammar_reads_them(
        text in "-?[0-9]{1,12}(\\.[0-9]{1,12})?|-?[0-9]{1,12}/[0-9]{1,12}|[-0-9./]{1,26}"
    ) {
        same_as_the_grammar(&text);
    }
}

/// Mathematics pasted with its LaTeX or Markdown delimiters around the whole
/// text reads as without them, and spans still point into the text as typed.
#[test]
fn math_delimiters_around_the_whole_text_are_read_through() {
    read("$2t + 1$", "2*t + 1");
    read(" $$ \\frac{1}{2} t $$ ", "t/2");
    read("\\(2t\\)", "2*t");
    read("\\[ 2t \\]", "2*t");
    answer("$x(t) = 5(1+t)e^{-t}$", "5*(1 + t)*exp(-t)");
    equation("\\( \\ddot{x} + 4x = 0 \\)", "x'' + 4*x", "0", "x");
    // Only around the whole text, and only a matching pair.
    rejects!("$2t$ + $1$", _);
    rejects!("$2t", _);
    // An error inside points at the character typed.
    let e = read_expression("$2t + q$", &ctx()).expect_err("q is unknown");
    assert_eq!((e.span.start, e.span.end), (6, 7));
    // A blank text is still the empty-input error.
    rejects!("   ", Empty);
}

/// `input` read as an answer where any name may be a constant, printed.
#[track_caller]
fn read_open(input: &str) -> String {
    let open = Context::open(Mode::Answer);
    let reading = read_answer(input, &open).unwrap_or_else(|e| panic!("{input:?}: {e}"));
    ascii(&reading.value)
}

/// [`read_open`] of an input that must be read with a warning.
#[track_caller]
fn read_open_warned(input: &str) -> String {
    let open = Context::open(Mode::Answer);
    let reading = read_answer(input, &open).unwrap_or_else(|e| panic!("{input:?}: {e}"));
    assert!(!reading.warnings.is_empty(), "{input:?} warns");
    ascii(&reading.value)
}

/// Where any name may be a constant (a general solution's), a subscripted
/// name run into letters is the constant times them, as students type
/// C₁·e^(−t): `C1e^(-t)` is C1·e^(−t), not a constant `C1e` to a power.
#[test]
fn a_subscripted_constant_run_into_letters_is_split() {
    assert_eq!(read_open("C1e^(-t)"), "C1*exp(-t)");
    assert_eq!(
        read_open("c_1e^{-t} + c_2te^{-t}"),
        "c_1*exp(-t) + c_2*t*exp(-t)"
    );
    assert_eq!(read_open("C2te^(-t)"), "C2*t*exp(-t)");
    // Subscripts of digits, or of letters after an underscore, stay one name.
    for name in ["C12", "x0", "v_0", "v_max", "omega0", "C_12"] {
        assert_eq!(read_open(name), name);
    }
}

/// Where any name may be a constant, a name run into a function before its
/// argument is the name times the function (`C2sin(3t)` is C2·sin(3t)), with
/// a warning.
#[test]
fn a_name_run_into_a_function_is_the_name_times_the_function() {
    let open = Context::open(Mode::Answer);
    let read_open = read_open_warned;
    assert_eq!(read_open("C2sin(3t)"), "C2*sin(3*t)");
    assert_eq!(read_open("C2sin(t)"), "C2*sin(t)");
    assert_eq!(
        read_open("C1exp(-4t) + C2exp(-2t)"),
        "C1*exp(-4*t) + C2*exp(-2*t)"
    );
    assert_eq!(read_open("1/C2exp(t)"), "1/(C2*exp(t))");
    // With known names, an unknown name that suggests the product (see
    // `typing_slips`).
    let known = Context::new(Mode::Answer, &["k"]);
    assert!(read_answer("kcos(2t)", &known).is_err());
    // A whole name that ends like a function stays the name.
    let beta = read_answer("beta(t)", &open).expect("reads");
    assert_eq!(ascii(&beta.value), "beta*t");
}

/// Where any name may be a constant, `Acos(2t)` is the constant A times
/// cos(2t), as students type a general solution (`Acos(2t) + Bsin(2t)`),
/// not the inverse cosine its letters spell in other case; the parser's
/// note that the case differs gives way to the note of the product. With
/// known names it stays the inverse function, with that note, and lower
/// case `acos` is the inverse function everywhere.
#[test]
fn a_capital_a_before_a_function_is_a_constant_among_open_names() {
    let open = Context::open(Mode::Answer);
    let read = |input: &str, ctx: &Context| {
        let r = read_answer(input, ctx).unwrap_or_else(|e| panic!("{input:?}: {e}"));
        let notes: Vec<String> = r.warnings.iter().map(|w| w.kind.to_string()).collect();
        (ascii(&r.value), notes)
    };
    let (value, notes) = read("Acos(2t) + Bsin(2t)", &open);
    assert_eq!(value, "A*cos(2*t) + B*sin(2*t)");
    assert_eq!(notes.len(), 2, "{notes:?}");
    assert!(notes[0].contains("A·cos"), "{notes:?}");
    for (typed, read_as) in [
        ("Asin(3t)", "A*sin(3*t)"),
        ("Atan(t)", "A*tan(t)"),
        ("2Acos(t)", "2*A*cos(t)"),
        ("exp(-t)*Acos(2t)", "exp(-t)*A*cos(2*t)"),
    ] {
        let (value, notes) = read(typed, &open);
        assert_eq!(value, read_as, "{typed:?}");
        assert_eq!(notes.len(), 1, "{typed:?}: {notes:?}");
    }
    // Lower case is the inverse function, and so are other capitals.
    assert_eq!(read("acos(t/2)", &open).0, "acos(t/2)");
    assert_eq!(read("ACOS(t/2)", &open).0, "acos(t/2)");
    assert_eq!(read("Arccos(t/2)", &open).0, "acos(t/2)");
    // With known names A is no name: the inverse function, with the note
    // that its case differs.
    let known = Context::new(Mode::Answer, &[]);
    let (value, notes) = read("Acos(t/2)", &known);
    assert_eq!(value, "acos(t/2)");
    assert_eq!(notes.len(), 1, "{notes:?}");
    assert!(notes[0].contains("acos"), "{notes:?}");
}

/// Where any name may be a constant, a constant run into a function without
/// brackets is the constant times the function of what follows, as of a
/// function without brackets (`sin 2t` is sin(2t)): `C1cos 2t`, `Bsin2t`,
/// `Acost`. Split into single letters (B·s·i·n·2·t) they meant nothing.
#[test]
fn a_constant_run_into_a_function_without_brackets_takes_its_argument() {
    let read_open = read_open_warned;
    for (typed, read_as) in [
        ("C1cos 2t + C2sin 2t", "C1*cos(2*t) + C2*sin(2*t)"),
        ("Acos 2t + Bsin 2t", "A*cos(2*t) + B*sin(2*t)"),
        ("Acos2t + Bsin2t", "A*cos(2*t) + B*sin(2*t)"),
        ("Bsint + Acost", "B*sin(t) + A*cos(t)"),
        ("C1cos 2t/3", "C1*cos(2*t)/3"),
        (
            "e^(-t)(C1cos 3t + C2sin 3t)",
            "exp(-t)*(C1*cos(3*t) + C2*sin(3*t))",
        ),
        // Another function ends the argument, as in `sin x cos x`.
        ("C1cos t sin t", "C1*cos(t)*sin(t)"),
        ("Bcosh2t", "B*cosh(2*t)"),
    ] {
        assert_eq!(read_open(typed), read_as, "{typed:?}");
    }
    // With known names, these stay what they were: an unknown name.
    let known = Context::new(Mode::Answer, &[]);
    assert!(read_answer("Bsin2t", &known).is_err());
    assert!(read_answer("C1cos 2t", &known).is_err());
}

/// Subscript digits, as text copied from a typeset page has them, are a
/// name's subscript: `C₁` is `C1`, `x₀` the known `x0`. A caret under such
/// a name covers all of it as typed.
#[test]
fn subscript_digits_are_a_names_subscript() {
    assert_eq!(
        read_open("C₁e^(-t) + C₂e^(-2t)"),
        "C1*exp(-t) + C2*exp(-2*t)"
    );
    assert_eq!(read_open("C₁₂ t"), "C12*t");
    let known = Context::new(Mode::Answer, &["x0"]);
    let read = read_answer("x₀cos(t)", &known);
    assert!(read.is_err(), "x0cos is an unknown name with known names");
    let x0 = read_answer("x₀*cos(t)", &known).expect("reads");
    assert_eq!(ascii(&x0.value), "x0*cos(t)");
    // The unknown name `x0cos` is underlined whole: `x₀cos`, 7 bytes.
    let error = read_answer("x₀cos(t)", &known).expect_err("unknown");
    assert_eq!((error.span.start, error.span.end), (0, "x₀cos".len()));
}

/// The imaginary unit run into names that mean something (`2it` for 2i·t,
/// `jkt`), where only real quantities are read, is told as the imaginary
/// unit, pointing at the `i`, not as an unknown name `it` ("did you mean
/// `t`?"); a run whose rest means nothing stays an unknown name.
#[test]
fn the_imaginary_unit_run_into_a_name_is_the_imaginary_unit() {
    rejects!(Mode::Answer; "e^(2it)", ImaginaryUnit { ref name } if name == "i");
    rejects!(Mode::Answer; "cos(jkt)", ImaginaryUnit { ref name } if name == "j");
    rejects!(Mode::Answer; "cos(2t) + iz", UnknownName { ref name, .. } if name == "iz");
    rejects!(Mode::Answer; "cos(2t) + it2", UnknownName { .. });
    let err = read_answer("e^(2it)", &ctx()).expect_err("rejected");
    assert_eq!((err.span.start, err.span.end), (4, 5));
    // A name of its own that starts with i is no imaginary unit.
    let ctx = Context::new(Mode::Answer, &["it"]);
    assert!(read_answer("2*it", &ctx).is_ok());
}
