//! `oscillate solve`, per equation: reading, linear form, regime, roots and
//! closed forms (`solve_text`), and, separately, the same with every
//! derivation step rendered in Unicode and LaTeX and the whole JSON built
//! (what `oscillate solve --format json` prints). Targets: ≤ 20 µs for
//! numeric coefficients, ≤ 100 µs for letters (SymPy's `dsolve` takes
//! 60–150 ms here).

use criterion::{criterion_group, criterion_main, Criterion};
use oscillate::ode::solve_text;
use oscillate::render::json::solution as json;
use std::hint::black_box;

/// The allocator `oscillate` itself uses (src/main.rs), so that the bench
/// times what the command does.
#[global_allocator]
static ALLOCATOR: mimalloc::MiMalloc = mimalloc::MiMalloc;

const CASES: [(&str, &str, Option<&str>, Option<&str>); 4] = [
    ("overdamped", "5x'' + 20x' + 10x = 0", Some("2"), Some("0")),
    ("underdamped", "5x'' + 5x' + 10x = 0", Some("2"), Some("-3")),
    ("symbolic", "m*x'' + c*x' + k*x = 0", Some("x0"), Some("0")),
    ("pendulum", "x'' = -(g/l)*sin(x)", Some("0.1"), Some("0")),
];

fn solve(c: &mut Criterion) {
    let mut group = c.benchmark_group("solve");
    for (name, equation, x0, v0) in CASES {
        group.bench_function(name, |b| {
            b.iter(|| solve_text(black_box(equation), x0, v0, &[]).unwrap())
        });
    }
    group.finish();
    let mut group = c.benchmark_group("solve with steps as JSON");
    for (name, equation, x0, v0) in CASES {
        group.bench_function(name, |b| {
            b.iter(|| json(&solve_text(black_box(equation), x0, v0, &[]).unwrap()))
        });
    }
    group.finish();
}

criterion_group!(benches, solve);
criterion_main!(benches);
