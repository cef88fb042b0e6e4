//! The MathML printer: structure per construct, escaping, and that every
//! printed expression is well-formed (balanced tags).

use oscillate::render::mathml::{self, inner};
use oscillate::syntax::{read_expression, Context, Mode};

fn read(text: &str) -> oscillate::symbolic::Expr {
    read_expression(text, &Context::open(Mode::Expression))
        .unwrap_or_else(|e| panic!("{text}: {e}"))
        .value
}

#[track_caller]
fn check(text: &str, expected: &str) {
    assert_eq!(inner(&read(text)), expected, "{text}");
}

/// Every opening tag has its closing tag, in order.
#[track_caller]
fn balanced(markup: &str) {
    let mut stack: Vec<String> = Vec::new();
    let mut rest = markup;
    while let Some(i) = rest.find('<') {
        rest = &rest[i + 1..];
        let end = rest.find('>').expect("a tag ends");
        let tag = &rest[..end];
        rest = &rest[end + 1..];
        if let Some(name) = tag.strip_prefix('/') {
            assert_eq!(stack.pop().as_deref(), Some(name), "{markup}");
        } else {
            stack.push(tag.split(' ').next().unwrap_or("").to_string());
        }
    }
    assert!(stack.is_empty(), "{markup}");
}

#[test]
fn tokens() {
    check("2", "<mn>2</mn>");
    check("1.5", "<mn>1.5</mn>");
    check("-3", "<mo>−</mo><mn>3</mn>");
    check("pi", "<mi>π</mi>");
    check("omega", "<mi>ω</mi>");
    check("x0", "<msub><mi>x</mi><mn>0</mn></msub>");
    check("C2", "<msub><mi>C</mi><mn>2</mn></msub>");
}

#[test]
fn sums_products_and_fractions() {
    check("t - 1", "<mi>t</mi><mo>−</mo><mn>1</mn>");
    check("2t", "<mn>2</mn><mo>&#x2062;</mo><mi>t</mi>");
    check("1/3", "<mfrac><mn>1</mn><mn>3</mn></mfrac>");
    check(
        "t/(t+1)",
        "<mfrac><mrow><mi>t</mi></mrow><mrow><mi>t</mi><mo>+</mo><mn>1</mn></mrow></mfrac>",
    );
    check(
        "2(t+1)",
        "<mn>2</mn><mo>&#x2062;</mo><mrow><mo>(</mo><mi>t</mi><mo>+</mo><mn>1</mn><mo>)</mo></mrow>",
    );
}

#[test]
fn powers_roots_and_calls() {
    check("t^2", "<msup><mi>t</mi><mrow><mn>2</mn></mrow></msup>");
    check("sqrt(2)", "<msqrt><mn>2</mn></msqrt>");
    check(
        "e^(-2t)",
        "<msup><mi>e</mi><mrow><mo>−</mo><mn>2</mn><mo>&#x2062;</mo><mi>t</mi></mrow></msup>",
    );
    check(
        "sin(3t)",
        "<mi>sin</mi><mo>&#x2061;</mo><mrow><mo>(</mo><mn>3</mn><mo>&#x2062;</mo><mi>t</mi><mo>)</mo></mrow>",
    );
    check("abs(t)", "<mrow><mo>|</mo><mi>t</mi><mo>|</mo></mrow>");
    // (e^t)^2 keeps its brackets: e^t is itself a superscript.
    assert!(inner(&read("exp(t)^t")).starts_with("<msup><mrow><mo>(</mo><msup>"));
}

#[test]
fn equations_roots_and_solutions() {
    let lhs = read("s^2 + 4s + 2");
    let zero = read("0");
    let eq = mathml::equation(&lhs, &zero);
    assert!(eq.starts_with("<math><mrow>") && eq.ends_with("<mo>=</mo><mn>0</mn></mrow></math>"));
    let root = mathml::complex(&read("-1/2"), &read("-sqrt(7)/2"));
    assert!(
        root.contains("<mo>−</mo><mfrac><mrow><msqrt><mn>7</mn></msqrt></mrow>"),
        "{root}"
    );
    assert!(
        root.ends_with("<mo>&#x2062;</mo><mi>i</mi></mrow></math>"),
        "{root}"
    );
    assert_eq!(
        mathml::complex(&read("0"), &read("1")),
        "<math><mrow><mi>i</mi></mrow></math>"
    );
    let x = mathml::function_of_t("x", &read("2cos(t)"));
    assert!(
        x.starts_with("<math><mrow><mi>x</mi><mo>&#x2061;</mo>"),
        "{x}"
    );
}

#[test]
fn escaping() {
    assert_eq!(
        mathml::escape("<script>\"'&"),
        "&lt;script&gt;&quot;&#39;&amp;"
    );
}

#[test]
fn every_form_is_balanced() {
    for text in [
        "2t e^(-t)",
        "(1-sqrt(2))e^(-(2+sqrt(2))t) + (1+sqrt(2))e^(-(2-sqrt(2))t)",
        "x0 e^(-b t) (1 + b t)",
        "-t^2/(3 omega) + abs(sin(t))^(-2)",
        "(t+1)^(1/3) - ln(2)/pi",
        "-(1/2) cosh(t) + 1.25 sinh(-t)",
    ] {
        balanced(&mathml::math_block(&read(text)));
    }
}

/// Numbers far from 1 (`6.674e-11`, a physical constant) are a mantissa
/// times a power of ten, as the text printers write them, bracketed where
/// a product (or, for `10⁻⁶`, a power) would be, and one element in a
/// fraction.
#[test]
fn numbers_far_from_one_in_scientific_notation() {
    check(
        "6.674e-11",
        "<mn>6.674</mn><mo>×</mo><msup><mn>10</mn><mrow><mo>−</mo><mn>11</mn></mrow></msup>",
    );
    check("1e20", "<msup><mn>10</mn><mn>20</mn></msup>");
    check(
        "-6.022e23",
        "<mo>−</mo><mn>6.022</mn><mo>×</mo><msup><mn>10</mn><mn>23</mn></msup>",
    );
    // The boundaries are float's: 1e-5 and 1e15 stay plain.
    check("0.00001", "<mn>0.00001</mn>");
    check("1e15", "<mn>1000000000000000</mn>");
    assert!(inner(&read("(1.6e-19)^2")).starts_with("<msup><mrow><mo>(</mo><mn>1.6</mn>"));
    let fraction = inner(&oscillate::symbolic::simplify::simplify(&read("1/3e20")));
    assert!(
        fraction.starts_with("<mfrac><mn>1</mn><mrow><mn>3</mn><mo>×</mo>"),
        "{fraction}"
    );
    balanced(&fraction);
}

/// A derivative's primes follow the letter at full size (a superscript
/// `<msup>` shrinks the already raised prime glyphs to a speck in Chromium).
#[test]
fn primes_follow_the_letter() {
    use oscillate::symbolic::Expr;
    assert_eq!(
        inner(&Expr::Deriv("x".into(), 2)),
        "<mrow><mi>x</mi><mo lspace=\"0\" rspace=\"0\">″</mo></mrow>"
    );
    let three = Expr::mul(vec![Expr::int(3), Expr::Deriv("x".into(), 1)]);
    assert_eq!(
        inner(&three),
        "<mn>3</mn><mo>&#x2062;</mo><mrow><mi>x</mi><mo lspace=\"0\" rspace=\"0\">′</mo></mrow>"
    );
    balanced(&inner(&Expr::Deriv("θ".into(), 3)));
}
