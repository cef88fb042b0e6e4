//! Benchmarks of the expression engine: reading a typical 68-character
//! answer to a syntax tree and to an expression, against pest's own floor
//! (the same answer through a minimal pest grammar with pest's Pratt
//! parser, below; target: the parse within 1.5× of it, issue 11), and the
//! compiled answer evaluated at 32 points against a hand-written closure of
//! the same formula (target ≤ 3×). Both ratios are printed at the end.
//!
//! Run: `cargo bench --bench engine -- --warm-up-time 1 --measurement-time 3`
//!
//! On a busy machine wall-clock times move; instruction counts do not:
//! `valgrind --tool=callgrind` on a program that parses the answer N and
//! 2N times gives the cost per parse (the README quotes both).

use criterion::{criterion_group, Criterion};
use oscillate::symbolic::compile::Program;
use oscillate::symbolic::simplify::simplify;
use oscillate::syntax::{parser, read_answer, Context, Mode};
use std::hint::black_box;
use std::time::Instant;

/// pest's floor: the smallest grammar that reads the answer (numbers,
/// names, calls, brackets, `+ - * / ^`, prefix minus, `=`), and pest's own
/// Pratt parser folding it into a tree of boxed nodes with owned names, as
/// the pest book's calculator does. Nothing this program reads beyond that
/// (implicit multiplication, primes, Unicode, LaTeX, spans, warnings) is in
/// it, so the difference is the price of those readings.
mod floor {
    use pest::iterators::Pairs;
    use pest::pratt_parser::{Assoc, Op, PrattParser};
    use pest::Parser as _;

    #[derive(pest_derive::Parser)]
    #[grammar_inline = r#"
WHITESPACE = _{ " " }
input = { SOI ~ expr ~ ("=" ~ expr)? ~ EOI }
expr = { neg* ~ primary ~ (infix ~ neg* ~ primary)* }
infix = _{ add | sub | mul | div | pow }
add = { "+" }
sub = { "-" }
mul = { "*" }
div = { "/" }
pow = { "^" }
neg = { "-" }
primary = _{ call | name | number | "(" ~ expr ~ ")" }
call = { name ~ "(" ~ expr ~ ")" }
number = @{ ASCII_DIGIT+ ~ ("." ~ ASCII_DIGIT*)? }
name = @{ ASCII_ALPHA ~ ASCII_ALPHANUMERIC* }
"#]
    pub struct Floor;

    /// The tree the floor builds.
    #[allow(dead_code)] // Built to be measured, never read.
    pub enum Tree {
        Number(f64),
        Name(String),
        Call(String, Box<Tree>),
        Neg(Box<Tree>),
        Binary(Rule, Box<Tree>, Box<Tree>),
    }

    pub fn pratt() -> PrattParser<Rule> {
        PrattParser::new()
            .op(Op::infix(Rule::add, Assoc::Left) | Op::infix(Rule::sub, Assoc::Left))
            .op(Op::infix(Rule::mul, Assoc::Left) | Op::infix(Rule::div, Assoc::Left))
            .op(Op::prefix(Rule::neg))
            .op(Op::infix(Rule::pow, Assoc::Right))
    }

    fn fold(pairs: Pairs<'_, Rule>, pratt: &PrattParser<Rule>) -> Tree {
        pratt
            .map_primary(|p| match p.as_rule() {
                Rule::number => Tree::Number(p.as_str().parse().unwrap_or(f64::NAN)),
                Rule::name => Tree::Name(p.as_str().to_string()),
                Rule::call => {
                    let mut inner = p.into_inner();
                    let name = inner.next().map(|n| n.as_str().to_string());
                    let arg = inner.next().map(|e| fold(e.into_inner(), pratt));
                    match (name, arg) {
                        (Some(name), Some(arg)) => Tree::Call(name, Box::new(arg)),
                        _ => Tree::Number(f64::NAN),
                    }
                }
                _ => fold(p.into_inner(), pratt),
            })
            .map_prefix(|_, rhs| Tree::Neg(Box::new(rhs)))
            .map_infix(|lhs, op, rhs| Tree::Binary(op.as_rule(), Box::new(lhs), Box::new(rhs)))
            .parse(pairs)
    }

    /// The sides of `source`, or `None` when it does not parse.
    pub fn parse(source: &str, pratt: &PrattParser<Rule>) -> Option<Vec<Tree>> {
        let input = Floor::parse(Rule::input, source).ok()?.next()?;
        Some(
            input
                .into_inner()
                .filter(|p| p.as_rule() == Rule::expr)
                .map(|e| fold(e.into_inner(), pratt))
                .collect(),
        )
    }
}

/// The underdamped answer of the section: x(0) = 10, x'(0) = 0.
const ANSWER: &str = "x(t) = 10*exp(-t/4)*(cos(sqrt(15)*t/4) + sin(sqrt(15)*t/4)/sqrt(15))";

/// 32 sample times on [0, 10], as a grader uses.
fn points() -> Vec<f64> {
    (0..32).map(|i| f64::from(i) * 10.0 / 31.0).collect()
}

/// The same formula written by hand.
fn native(t: f64) -> f64 {
    let w = 15f64.sqrt();
    10.0 * (-t / 4.0).exp() * ((w * t / 4.0).cos() + (w * t / 4.0).sin() / w)
}

fn compiled() -> Program {
    let ctx = Context::new(Mode::Answer, &[]);
    let e = read_answer(ANSWER, &ctx).expect("the answer reads").value;
    Program::compile(&simplify(&e), &["t"]).expect("only t is free")
}

fn reading(c: &mut Criterion) {
    let ctx = Context::new(Mode::Answer, &[]);
    let pratt = floor::pratt();
    c.bench_function(
        "parse answer: pest floor (minimal grammar, pest's Pratt parser)",
        |b| b.iter(|| floor::parse(black_box(ANSWER), &pratt)),
    );
    c.bench_function("parse answer to syntax tree", |b| {
        b.iter(|| parser::parse(black_box(ANSWER)))
    });
    c.bench_function("read answer to expression", |b| {
        b.iter(|| read_answer(black_box(ANSWER), &ctx))
    });
}

fn evaluating(c: &mut Criterion) {
    let program = compiled();
    let ts = points();
    let mut stack = program.new_stack();
    c.bench_function("compiled answer at 32 points", |b| {
        b.iter(|| {
            let mut sum = 0.0;
            for &t in black_box(&ts) {
                sum += program.eval_with(&[t], &mut stack);
            }
            sum
        })
    });
    c.bench_function("native closure at 32 points", |b| {
        b.iter(|| {
            let mut sum = 0.0;
            for &t in black_box(&ts) {
                sum += native(black_box(t));
            }
            sum
        })
    });
}

/// Times `f` over `rounds` calls, in nanoseconds per call.
fn time_per_call<T>(rounds: u32, mut f: impl FnMut() -> T) -> f64 {
    let start = Instant::now();
    for _ in 0..rounds {
        black_box(f());
    }
    start.elapsed().as_secs_f64() * 1e9 / f64::from(rounds)
}

/// Times the parse and pest's floor directly, interleaved so that a busy
/// machine slows both alike, and prints the ratio (criterion does not hand
/// its estimates back).
fn parse_ratio() {
    let pratt = floor::pratt();
    assert!(
        floor::parse(ANSWER, &pratt).is_some(),
        "the floor reads the answer"
    );
    let ctx = Context::new(Mode::Answer, &[]);
    let (mut floor_ns, mut parse_ns, mut read_ns) = (f64::MAX, f64::MAX, f64::MAX);
    // The fastest of several rounds: other processes only ever add time.
    for _ in 0..7 {
        floor_ns = floor_ns.min(time_per_call(20_000, || {
            floor::parse(black_box(ANSWER), &pratt)
        }));
        parse_ns = parse_ns.min(time_per_call(20_000, || parser::parse(black_box(ANSWER))));
        read_ns = read_ns.min(time_per_call(20_000, || {
            read_answer(black_box(ANSWER), &ctx)
        }));
    }
    println!(
        "parse a 68-character answer: pest floor {:.2} µs, to the syntax tree {:.2} µs ({:.2}x the floor, target <= 1.5x), to an expression {:.2} µs ({:.2}x)",
        floor_ns / 1e3,
        parse_ns / 1e3,
        parse_ns / floor_ns,
        read_ns / 1e3,
        read_ns / floor_ns
    );
}

/// Times both evaluators directly (criterion does not hand its estimates
/// back) and prints the ratio.
fn ratio() {
    let program = compiled();
    let ts = points();
    let mut stack = program.new_stack();
    for &t in &ts {
        let (a, b) = (program.eval_with(&[t], &mut stack), native(t));
        assert!(
            (a - b).abs() <= 1e-12 * (1.0 + b.abs()),
            "x({t}): {a} vs {b}"
        );
    }
    let rounds = 200_000;
    let time = |f: &mut dyn FnMut() -> f64| {
        let start = Instant::now();
        let mut sum = 0.0;
        for _ in 0..rounds {
            sum += f();
        }
        black_box(sum);
        start.elapsed().as_secs_f64() * 1e9 / f64::from(rounds)
    };
    let compiled_ns = time(&mut || {
        ts.iter()
            .map(|&t| program.eval_with(&[black_box(t)], &mut stack))
            .sum()
    });
    let native_ns = time(&mut || ts.iter().map(|&t| native(black_box(t))).sum());
    println!(
        "32 points: compiled {compiled_ns:.0} ns, native {native_ns:.0} ns, ratio {:.2}x (target <= 3x)",
        compiled_ns / native_ns
    );
}

criterion_group!(benches, reading, evaluating);

fn main() {
    benches();
    Criterion::default().configure_from_args().final_summary();
    parse_ratio();
    ratio();
}
