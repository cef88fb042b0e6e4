//! Benchmarks of the expression engine: reading a typical 60-character
//! answer (target ≤ 5 µs) to a syntax tree and to an expression, and the
//! compiled answer evaluated at 32 points against a hand-written closure of
//! the same formula (target ≤ 3×; the ratio is printed at the end).
//!
//! Run: `cargo bench --bench engine -- --warm-up-time 1 --measurement-time 3`

use criterion::{criterion_group, Criterion};
use oscillate::symbolic::compile::Program;
use oscillate::symbolic::simplify::simplify;
use oscillate::syntax::{parser, read_answer, Context, Mode};
use std::hint::black_box;
use std::time::Instant;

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
    ratio();
}
