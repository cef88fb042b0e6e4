//! The time scales of a motion, from its characteristic roots, and how far
//! to look at it: used to place grading points, to size plots and to judge
//! answers on the motion's own scales.

use super::Solution;

/// The time scales of a motion from its characteristic roots: 1/|Re s| for
/// each decaying or growing mode and 2π/|Im s| for an oscillation.
pub fn time_scales(roots: &[num_complex::Complex64]) -> Vec<f64> {
    let mut scales = Vec::new();
    for r in roots {
        if r.re.abs() > 0.0 && r.re.is_finite() {
            scales.push(1.0 / r.re.abs());
        }
        if r.im.abs() > 0.0 && r.im.is_finite() {
            scales.push(2.0 * std::f64::consts::PI / r.im.abs());
        }
    }
    scales.retain(|s| s.is_finite() && *s > 0.0);
    scales.sort_by(f64::total_cmp);
    scales.dedup();
    scales
}

/// How far to look: several periods of the slowest oscillation and long
/// enough for the slowest mode to decay (5 time constants), or `until`.
pub fn horizon(scales: &[f64], roots: &[num_complex::Complex64]) -> f64 {
    let mut end: f64 = 0.0;
    for r in roots {
        if r.im.abs() > 0.0 {
            end = end.max(3.0 * 2.0 * std::f64::consts::PI / r.im.abs());
        }
        if r.re < 0.0 {
            end = end.max(5.0 / r.re.abs());
        } else if r.re > 0.0 {
            // A growing mode: a few of its time constants, no more (the
            // values would overflow long before "the motion settles").
            end = end.max(3.0 / r.re);
        }
    }
    if end == 0.0 {
        end = scales.last().copied().unwrap_or(10.0) * 3.0;
    }
    if !end.is_finite() || end <= 0.0 {
        10.0
    } else {
        end
    }
}

/// The roots (as numbers, when the coefficients are), the time scales and
/// how far to look, for a solved motion (see [`time_scales`], [`horizon`]).
pub fn motion_span(solution: &Solution) -> (Vec<num_complex::Complex64>, Vec<f64>, f64) {
    let roots: Vec<num_complex::Complex64> = solution
        .roots
        .iter()
        .flatten()
        .filter_map(|r| r.value)
        .collect();
    let scales = time_scales(&roots);
    let end = horizon(&scales, &roots);
    (roots, scales, end)
}
