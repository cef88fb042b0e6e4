//! `oscillate solve`, per equation: reading, linear form, regime, roots, closed forms and
//! steps, as `solve_text` does them. Target: ≤ 50 µs per equation (SymPy's `dsolve`
//! takes 60–150 ms here).

use criterion::{criterion_group, criterion_main, Criterion};
use oscillate::ode::solve_text;
use std::hint::black_box;

fn solve(c: &mut Criterion) {
    let cases: [(&str, &str, Option<&str>, Option<&str>); 4] = [
        ("overdamped", "5x'' + 20x' + 10x = 0", Some("2"), Some("0")),
        ("underdamped", "5x'' + 5x' + 10x = 0", Some("2"), Some("-3")),
        ("symbolic", "m*x'' + c*x' + k*x = 0", Some("x0"), Some("0")),
        ("pendulum", "x'' = -(g/l)*sin(x)", Some("0.1"), Some("0")),
    ];
    let mut group = c.benchmark_group("solve");
    for (name, equation, x0, v0) in cases {
        group.bench_function(name, |b| {
            b.iter(|| solve_text(black_box(equation), x0, v0, &[]).unwrap())
        });
    }
    group.finish();
}

criterion_group!(benches, solve);
criterion_main!(benches);
