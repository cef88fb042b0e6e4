//! `oscillate solve`, per equation: reading, linear form, regime, roots and
//! closed forms (`solve_text`), and, separately, the same with every
//! derivation step rendered in Unicode and LaTeX and the whole JSON built
//! (what `oscillate solve --format json` prints). Targets: ≤ 20 µs for
//! numeric coefficients, ≤ 100 µs for letters (SymPy's `dsolve` takes
//! 60–150 ms here).
//!
//! `SOLVE_CASE=overdamped SOLVE_CALLS=200` runs that case's `solve_text`
//! 200 times and nothing else, for counting instructions (the README's
//! figures): `valgrind --tool=callgrind --toggle-collect='*solve_text*'`
//! on the bench binary, divided by the calls.

use criterion::{criterion_group, Criterion};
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

fn main() {
    if let Ok(name) = std::env::var("SOLVE_CASE") {
        let calls: usize = std::env::var("SOLVE_CALLS")
            .ok()
            .and_then(|n| n.parse().ok())
            .unwrap_or(200);
        let Some((_, equation, x0, v0)) = CASES.iter().find(|c| c.0 == name) else {
            eprintln!("SOLVE_CASE is one of overdamped, underdamped, symbolic, pendulum");
            std::process::exit(2);
        };
        for _ in 0..calls {
            black_box(solve_text(black_box(equation), *x0, *v0, &[]).unwrap());
        }
        eprintln!("{name}: {calls} solves");
        return;
    }
    benches();
    Criterion::default().configure_from_args().final_summary();
}
