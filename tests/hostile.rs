//! Hostile input: arbitrary strings, random soups of the grammar's own
//! tokens, and pathological nesting and chains, run through parse, simplify,
//! differentiate, evaluate, compile and print. Each input runs on a thread
//! with a 2 MiB stack (the library must fit in it) and must finish quickly:
//! a panic, a stack overflow (which aborts the whole test binary) or a slow
//! input fails the test.

use oscillate::check::roots::PreparedRoots;
use oscillate::symbolic::compile::Program;
use oscillate::symbolic::diff::differentiate;
use oscillate::symbolic::eval::{evaluate, Bindings};
use oscillate::symbolic::print::{ascii, latex, unicode};
use oscillate::symbolic::simplify::simplify;
use oscillate::symbolic::Expr;
use oscillate::syntax::{diagnostic, parser, read_answer, read_equation, read_expression};
use oscillate::syntax::{Context, Mode};
use proptest::prelude::*;
use std::time::{Duration, Instant};

/// Everything the engine does with one expression.
fn exercise(e: &Expr) {
    let s = simplify(e);
    let d = differentiate(e, "t", "t");
    let values: Bindings = e
        .symbols()
        .into_iter()
        .chain(["t".to_string()])
        .map(|name| (name, 0.7))
        .collect();
    let _ = evaluate(e, &values);
    let _ = evaluate(&s, &values);
    let _ = evaluate(&d, &values);
    let names: Vec<String> = values.keys().cloned().collect();
    let names: Vec<&str> = names.iter().map(String::as_str).collect();
    if let Ok(program) = Program::compile(&s, &names) {
        let _ = program.eval(&vec![0.7; names.len()]);
    }
    let _ = (ascii(e), unicode(&s), latex(&d));
}

/// Reads `input` every way there is and exercises what it reads to.
fn pipeline(input: &str) {
    let _ = parser::parse(input);
    for mode in [Mode::Expression, Mode::Answer] {
        let ctx = Context::open(mode);
        let read = if mode == Mode::Expression {
            read_expression(input, &ctx)
        } else {
            read_answer(input, &ctx)
        };
        match read {
            Ok(r) => exercise(&r.value),
            Err(e) => {
                let _ = diagnostic::render(input, &e);
            }
        }
    }
    match read_equation(input, &Context::open(Mode::Equation)) {
        Ok(r) => {
            exercise(&r.value.lhs);
            exercise(&r.value.rhs);
        }
        Err(e) => {
            let _ = diagnostic::render(input, &e);
        }
    }
    let closed = Context::new(Mode::Expression, &["a", "w"]);
    if let Ok(r) = read_expression(input, &closed) {
        exercise(&r.value);
    }
}

/// Runs the pipeline on a 2 MiB thread; fails on a panic or when it takes
/// longer than `limit`.
#[track_caller]
fn survives(input: &str, limit: Duration) {
    let owned = input.to_string();
    let started = Instant::now();
    let outcome = std::thread::Builder::new()
        .stack_size(2 << 20)
        .spawn(move || pipeline(&owned))
        .expect("a thread can be spawned")
        .join();
    let elapsed = started.elapsed();
    let shown: String = input.chars().take(300).collect();
    assert!(
        outcome.is_ok(),
        "panicked on {shown:?} ({} bytes)",
        input.len()
    );
    assert!(
        elapsed < limit,
        "{shown:?} ({} bytes) took {elapsed:?}",
        input.len()
    );
}

const QUICK: Duration = Duration::from_secs(2);

#[test]
fn deep_nesting_and_long_chains() {
    let cases = [
        "-".repeat(10_000) + "t",
        "-".repeat(9_990) + "t",
        "-(".repeat(40) + "t" + &")".repeat(40),
        vec!["2"; 10_000].join("^"),
        vec!["t"; 4_999].join("^"),
        vec!["2"; 140].join("^"),
        "(".repeat(100_000),
        "(".repeat(100_000) + &")".repeat(100_000),
        "(".repeat(64) + "t" + &")".repeat(64),
        "(".repeat(64) + &")".repeat(64),
        "√".repeat(10_000) + "2",
        "√".repeat(64) + "t",
        "√(".repeat(32) + "t" + &")".repeat(32),
        vec!["t"; 5_000].join("+"),
        vec!["1"; 5_000].join("-"),
        vec!["t"; 5_000].join("*"),
        vec!["t"; 5_000].join("/"),
        vec!["x''"; 2_000].join("+") + "=0",
        "sin(t)*".repeat(1_400) + "t",
        "sin(".repeat(64) + "t" + &")".repeat(64),
        "exp(".repeat(64) + "t" + &")".repeat(64),
        "2^(".repeat(64) + "t" + &")".repeat(64),
        "t^(".repeat(60) + "t" + &")".repeat(60),
        "(t+1)".repeat(1_600),
        "2t".repeat(4_000),
        "9^9^9^9^9^9".to_string(),
        "(1/3)^(1/3)^(1/3)^99999".to_string(),
        "1e4000 * 1e-4000 ^ 1e4000".to_string(),
        "sqrt(".repeat(30) + "99999999999999999999999999" + &")".repeat(30),
        "sqrt(1000000000039) + ".repeat(400) + "0",
        "ẍ".repeat(3_000),
        "d^2x/dt^2".repeat(1_000),
        "x'''''''''''''''''''''''''''''''''''''''''''''".repeat(200),
        "=".repeat(5_000),
        "t=".repeat(4_000) + "t",
        "x(t)=".repeat(1_900) + "t",
        "\u{0}".repeat(1_000),
        "é".repeat(5_000),
        // LaTeX: nested structures, and nested ones that fail deep inside
        // (each level must be tried once, not twice: no exponential time).
        r"\frac{".repeat(40) + "1" + &"}{2}".repeat(40),
        r"\frac{".repeat(40) + "+" + &"}{2}".repeat(40),
        r"\frac{".repeat(100) + "1",
        r"\sqrt[".repeat(30) + "3" + &"]{t}".repeat(30),
        r"\sqrt[".repeat(30) + "+" + &"]{t}".repeat(30),
        r"\sqrt{".repeat(60) + "t" + &"}".repeat(60),
        r"\left|".repeat(60) + "t" + &r"\right|".repeat(60),
        r"\left|".repeat(60) + "+" + &r"\right|".repeat(60),
        r"\left|".repeat(100) + "t",
        r"\left(".repeat(60) + "t" + &r"\right)".repeat(60),
        r"\left(".repeat(60) + "-^" + &r"\right)".repeat(60),
        "(".repeat(60) + "-^" + &")".repeat(60),
        "sin(".repeat(60) + "-^" + &")".repeat(60),
        r"\dot{".repeat(60) + "x" + &"}".repeat(60),
        r"\frac{d^2x}{dt^2}".repeat(500),
        r"\,".repeat(4_000) + "t",
        r"\omega".repeat(1_500),
        "°".repeat(3_000),
        "2°".repeat(1_100),
        "²".repeat(3_000),
        "x\"".repeat(3_000),
        "9⁄4".repeat(1_000),
        "Cos(".repeat(60) + "t" + &")".repeat(60),
        // Long names where any name may be a constant, which are tried as a
        // constant run into a function at every letter (`Bsin2t`).
        "a".repeat(9_999),
        "Bsin".repeat(2_499),
    ];
    for case in &cases {
        survives(case, QUICK);
    }
}

/// A roots answer is split into roots before any is parsed, so the parser's
/// limit of 10,000 bytes does not bound what the split reads: it must be
/// linear however long the runs of spaces between roots are (one root, a
/// run of 100,000 spaces and another took 26 s; a line break or a root's
/// own name after a space looked at the whole run again for each space).
#[test]
fn a_roots_list_with_long_runs_of_spaces_is_split_quickly() {
    let spaces = " ".repeat(100_000);
    let cases = [
        // One root with spaces in it (too long to read), then lists.
        (format!("-3.4142{spaces}-0.5858"), false),
        (format!("-3.4142\n{spaces}\n-0.5858"), true),
        (format!("s1 = -3.4142{spaces}s2 = -0.5858"), true),
        (format!("{spaces}-3.4142 and -0.5858{spaces}"), true),
        (format!("-3.4142{}-0.5858", " \n".repeat(50_000)), true),
    ];
    for (answer, right) in cases {
        let shown: String = answer.chars().filter(|c| !c.is_whitespace()).collect();
        let started = Instant::now();
        let correct = std::thread::Builder::new()
            .stack_size(2 << 20)
            .spawn(move || {
                PreparedRoots::from_equation("x'' + 4x' + 2x = 0", &[], 1e-3)
                    .expect("the roots prepare")
                    .check(&answer)
                    .correct
            })
            .expect("a thread can be spawned")
            .join()
            .expect("no panic");
        let elapsed = started.elapsed();
        assert_eq!(correct, right, "{shown:?} with its spaces");
        assert!(
            elapsed < QUICK,
            "{shown:?} with its spaces took {elapsed:?}"
        );
    }
}

/// The grammar's own tokens, to make soups of.
const TOKENS: &[&str] = &[
    "(",
    ")",
    "[",
    "]",
    "-",
    "+",
    "*",
    "/",
    "^",
    "**",
    "2",
    "0",
    "1.5",
    ".5",
    "1e3",
    "t",
    "x",
    "e",
    "pi",
    "π",
    "sin",
    "exp",
    "sqrt",
    "ln",
    "abs",
    "√",
    "'",
    "''",
    "=",
    ".",
    "ẍ",
    "ẋ",
    "θ",
    "²",
    "⁻",
    "·",
    "×",
    "−",
    " ",
    "d",
    "dt",
    "d^2x/dt^2",
    "dx/dt",
    "(t)",
    "x0",
    "√(",
    "sin(",
    r"\frac{",
    "{",
    "}",
    r"\sqrt",
    r"\sqrt[",
    r"\left|",
    r"\right|",
    r"\left(",
    r"\right)",
    r"\cdot",
    r"\omega",
    r"\sin",
    r"\dot",
    r"\,",
    "°",
    "⁄",
    "\"",
    "x_{0}",
    "Cos",
];

proptest! {
    #![proptest_config(ProptestConfig { cases: 200, rng_seed: proptest::test_runner::RngSeed::Fixed(0x05c1_11a7e), ..ProptestConfig::default() })]

    #[test]
    fn arbitrary_strings(input in "\\PC{0,80}") {
        survives(&input, QUICK);
    }

    #[test]
    fn token_soups(tokens in prop::collection::vec(prop::sample::select(TOKENS), 0..60)) {
        survives(&tokens.concat(), QUICK);
    }

    #[test]
    fn long_token_soups(tokens in prop::collection::vec(prop::sample::select(TOKENS), 500..2_000)) {
        survives(&tokens.concat(), QUICK);
    }

    #[test]
    fn nested_soups(
        openers in prop::collection::vec(prop::sample::select(&["(", "√", "-", "sin(", "2^", "e^(", "√(", r"\frac{", r"\left|", r"\sqrt["][..]), 0..200),
        core in prop::sample::select(TOKENS),
    ) {
        let closers: String = openers
            .iter()
            .rev()
            .map(|o| match o.chars().last() {
                Some('(') => ")",
                Some('{') => "}{2}",
                Some('|') => r"\right|",
                Some('[') => "]{t}",
                _ => "",
            })
            .collect();
        survives(&format!("{}{core}{closers}", openers.concat()), QUICK);
    }
}
