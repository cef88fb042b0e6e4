//! Deterministic sample points for grading: t = 0, points around every time
//! scale of the motion (see [`crate::ode::scales`]), and points over the
//! whole horizon, drawn from a generator seeded by the exercise, part and
//! student ([`crate::numeric::random`]).

use crate::numeric::random::Rng;

/// Sample times: t = 0, then for every time scale a few points around it
/// (log-uniform within a decade either side), then points uniform over the
/// whole horizon. `count` is the number after t = 0 (at least 8); t = 1 and
/// t = 2 are always among them when they are within the horizon.
pub fn sample_times(scales: &[f64], end: f64, count: usize, rng: &mut Rng) -> Vec<f64> {
    let count = count.max(8);
    let mut times = vec![0.0];
    // t = 1 and t = 2 always: a typed pole or branch point (`1/(t-1)`,
    // `log(t-2)`) sits on a round number, and random points would step over
    // it, finding large but finite values instead of the infinity.
    times.extend([1.0, 2.0].into_iter().filter(|&t| t <= end));
    let per_scale = if scales.is_empty() {
        0
    } else {
        (count / 2) / scales.len().max(1)
    };
    for s in scales {
        for _ in 0..per_scale.max(2) {
            let lo = (s / 10.0).ln();
            let hi = (s * 3.0).min(end).max(s / 5.0).ln();
            let t = rng.range(lo, hi).exp();
            if t.is_finite() && t > 0.0 && t <= end {
                times.push(t);
            }
        }
    }
    while times.len() < count + 1 {
        times.push(rng.range(0.0, end));
    }
    times
}

/// How many times beyond the horizon the equation's residual is also
/// evaluated at (see [`beyond_horizon`]).
pub const BEYOND: usize = 10;

/// Times past the horizon `end` where an answer's ODE residual is also
/// evaluated, when the motion stays bounded ([`stays_bounded`]): 2, 4, 8, …
/// 1024 times `end`. A term that is too small to see over the horizon but
/// grows, `10 cos(t) + e^(t − 60)` for x'' + x = 0, shows there as a
/// residual as large as the answer; a right answer's residual stays as
/// small, relative to the motion's size, as it is within the horizon
/// (rounded decimals keep the same relative error, and a damped answer's
/// residual decays with it). Doubling leaves no gap a growing exponential
/// of up to ~700 time units' delay can hide in before a double overflows;
/// the caller stops at the first point where the answer leaves the range
/// of plain doubles (`e^(−3t)·cosh(√5 t)` is 0·∞ there), which it does not
/// judge.
pub fn beyond_horizon(end: f64) -> impl Iterator<Item = f64> {
    (1..=BEYOND as i32).map(move |k| end * 2f64.powi(k))
}

/// Whether every motion of m x'' + c x' + k x = 0 stays bounded for all
/// time (no characteristic root with a positive real part): m, c and k of
/// one sign, c or k possibly 0 but not both (x'' = 0's line grows). Only then is a right answer free of growing terms whose
/// rounding, far out, could pass for a residual (`cosh(t) − sinh(t)` for
/// x'' − x = 0 is e^(−t) computed as a difference of two huge numbers), so
/// only then are the times [`beyond_horizon`] used.
pub fn stays_bounded(m: f64, c: f64, k: f64) -> bool {
    let s = m.signum();
    m != 0.0 && c * s >= 0.0 && k * s >= 0.0 && (c != 0.0 || k != 0.0)
}

/// The relative residual of m x'' + c x' + k x past the horizon `end`
/// ([`beyond_horizon`]) and where, at the first time it exceeds
/// `tolerance`; `None` when the motion may grow ([`stays_bounded`]), or
/// when the answer stays a solution as far as it can be judged: `motion(t)`
/// gives x, x', x'' in plain doubles, or `None` where they no longer
/// suffice (a damped answer's exponentials underflow), and there, as at a
/// value that is not finite, the look stops. The residual is measured
/// against the terms' size over the horizon, `size`, or their size there
/// when larger. Shared by x(t) answers and general solutions.
pub fn residual_past_horizon(
    [m, c, k]: [f64; 3],
    end: f64,
    size: f64,
    tolerance: f64,
    mut motion: impl FnMut(f64) -> Option<[f64; 3]>,
) -> Option<(f64, f64)> {
    if !stays_bounded(m, c, k) {
        return None;
    }
    let mut size = size;
    for t in beyond_horizon(end) {
        let [y, yd, ydd] = motion(t)?;
        let residual = m * ydd + c * yd + k * y;
        let terms = (m * ydd).abs() + (c * yd).abs() + (k * y).abs();
        if !residual.is_finite() || !terms.is_finite() {
            return None;
        }
        size = size.max(terms);
        let relative = residual.abs() / size;
        if relative > tolerance {
            return Some((relative, t));
        }
    }
    None
}
