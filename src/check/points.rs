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
