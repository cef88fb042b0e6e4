//! Benchmarks of the numeric module: one exact pendulum period (target ≤ 50 ns) and one
//! simulated period of the π/4 pendulum at tight tolerances.

use std::f64::consts::FRAC_PI_4;
use std::hint::black_box;

use criterion::{criterion_group, criterion_main, Criterion};
use oscillate::numeric::identities::check_random;
use oscillate::numeric::integrate::{integrate, state_at, Tolerances};
use oscillate::numeric::period::exact_period;

/// l = 50 cm, g = 9.8 m/s² (Problem 2 of Section 8.5).
const LENGTH: f64 = 0.5;
const G: f64 = 9.8;

fn periods(c: &mut Criterion) {
    c.bench_function("exact_period pi/4", |b| {
        b.iter(|| exact_period(black_box(LENGTH), black_box(G), black_box(FRAC_PI_4)))
    });
    // Near the top the AGM needs a few more iterations.
    c.bench_function("exact_period pi - 1e-6", |b| {
        b.iter(|| {
            exact_period(
                black_box(LENGTH),
                black_box(G),
                black_box(std::f64::consts::PI - 1e-6),
            )
        })
    });
}

fn simulation(c: &mut Criterion) {
    let period = exact_period(LENGTH, G, FRAC_PI_4).expect("valid pendulum");
    let pendulum = |_t: f64, x: f64, _v: f64| -(G / LENGTH) * x.sin();
    // Only the end state: the cost of the solver itself.
    c.bench_function("simulate one period, end state only (TIGHT)", |b| {
        b.iter(|| {
            state_at(
                pendulum,
                black_box(FRAC_PI_4),
                0.0,
                &[black_box(period)],
                Tolerances::TIGHT,
            )
        })
    });
    // A plot's worth of rows: 101 samples over the period.
    c.bench_function("simulate one period, 101 rows (TIGHT)", |b| {
        b.iter(|| {
            integrate(
                pendulum,
                black_box(FRAC_PI_4),
                0.0,
                black_box(period),
                period / 100.0,
                Tolerances::TIGHT,
            )
        })
    });
}

/// Problem 5's identities on random underdamped systems, as `oscillate
/// identities --cases N` checks them (the README's per-system figure): 20
/// systems a run, seed 1 (the command's default).
fn identities(c: &mut Criterion) {
    c.bench_function("identities, 20 random systems", |b| {
        b.iter(|| black_box(check_random(black_box(20), 1).expect("checks")))
    });
}

criterion_group!(benches, periods, simulation, identities);
criterion_main!(benches);
