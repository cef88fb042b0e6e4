//! The size of a reference motion and of its velocity: their largest
//! magnitudes on [0, end], which every answer's errors are measured against
//! (computed once per part, per draw, so every student's answer is judged
//! against the same size; a motion that is 0 everywhere has size 1).
//!
//! A solved reference solves m x'' + c x' + k x = 0, so its extrema are
//! known in closed form from its characteristic roots and initial values:
//! x(t) is A e^(r₁t) + B e^(r₂t), (A + Bt) e^(rt) or e^(−bt)(A cos αt +
//! B sin αt), and so is x'(t) with other constants, and each of these has its
//! turning points where one exponential or one shifted cosine says. Those
//! times, t = 0 and the end are all the candidates there are: the sizes are
//! the reference program's own values there ([`motion_sizes`]), a handful
//! of evaluations. A class with variants prepares a reference per student,
//! and the grid search that did this before (below) was two thirds of it.
//!
//! A reference given as an expression (`answer = …` without an equation)
//! has no roots to go by: its sizes come from a grid (t = 0, log-spaced
//! around every time scale, uniform over the horizon) refined by a
//! golden-section search between the grid neighbours of each largest value
//! ([`grid_sizes`]).

use crate::check::PrepareError;
use crate::symbolic::budget::Budget;
use crate::symbolic::compile::Program;
use crate::symbolic::Expr;
use num_complex::Complex64;
use std::f64::consts::PI;

/// The sizes of x(t) and x'(t), compiled here as one program of t with two
/// outputs (sharing their exponentials and sines): at the turning points
/// the `roots` give, or on the grid when they give none (see the module's
/// notes).
pub(super) fn motion_sizes(
    x: &Expr,
    velocity: &Expr,
    roots: &[Complex64],
    scales: &[f64],
    end: f64,
    [x0, v0]: [f64; 2],
) -> Result<(f64, f64), PrepareError> {
    let motion = Program::compile_all(&[x, velocity], &["t"], &Budget::new(u64::MAX))
        .map_err(|err| PrepareError::Invalid(err.to_string()))?;
    Ok(compiled_motion_sizes(&motion, roots, scales, end, [x0, v0]))
}

/// [`motion_sizes`] of x(t) and x'(t) already compiled as one program of t
/// with two outputs.
pub(super) fn compiled_motion_sizes(
    motion: &Program,
    roots: &[Complex64],
    scales: &[f64],
    end: f64,
    [x0, v0]: [f64; 2],
) -> (f64, f64) {
    let sizes = match turning_points(roots, x0, v0, end) {
        Some(times) => sizes_at(motion, &times, [x0, v0]),
        None => grid_sizes(motion, scales, end, [x0, v0]),
    };
    finished(sizes)
}

/// A size that is 0, NaN or infinite is no scale: the motion's is 1, its
/// velocity's that of the motion.
fn finished([size, velocity_size]: [f64; 2]) -> (f64, f64) {
    let size = if size > 0.0 && size.is_finite() {
        size
    } else {
        1.0
    };
    let velocity_size = if velocity_size > 0.0 && velocity_size.is_finite() {
        velocity_size
    } else {
        size
    };
    (size, velocity_size)
}

/// The largest |x| and |x'| of `motion` at `times` (those of x, then those
/// of x'), t = 0 and the given initial values included.
fn sizes_at(motion: &Program, times: &[Vec<f64>; 2], [x0, v0]: [f64; 2]) -> [f64; 2] {
    let mut stack = motion.new_stack();
    let mut at = [f64::NAN; 2];
    let mut sizes = [x0.abs(), v0.abs()];
    for (output, times) in times.iter().enumerate() {
        for &t in times {
            motion.eval_all_with(&[t], &mut stack, &mut at);
            if at[output].is_finite() {
                sizes[output] = sizes[output].max(at[output].abs());
            }
        }
    }
    sizes
}

/// Where x(t) and x'(t) of m x'' + c x' + k x = 0 with these two `roots`
/// and initial values can be largest on [0, end]: 0, `end`, and the turning
/// points between; `None` without two finite roots.
fn turning_points(roots: &[Complex64], x0: f64, v0: f64, end: f64) -> Option<[Vec<f64>; 2]> {
    let [r1, r2] = roots else { return None };
    let finite = |r: &Complex64| r.re.is_finite() && r.im.is_finite();
    if !(finite(r1) && finite(r2) && end.is_finite() && end > 0.0) {
        return None;
    }
    // x and x' are each one of three forms; the turning points of each are
    // the zeros of its derivative, which has the same form.
    let (x_turns, v_turns) = if r1.im != 0.0 || r2.im != 0.0 {
        // Complex pair −b ± iα: x = e^(−bt)(A cos αt + B sin αt).
        let (b, alpha) = (-r1.re, r1.im.abs());
        if alpha == 0.0 || (r1.re - r2.re).abs() > 1e-12 * r1.norm() {
            return None;
        }
        let oscillation = Oscillation {
            b,
            alpha,
            a: x0,
            b_sin: (v0 + b * x0) / alpha,
        };
        let velocity = oscillation.derivative();
        (velocity.zeros(end), velocity.derivative().zeros(end))
    } else if r1.re == r2.re {
        // A double root r: x = (A + Bt) e^(rt).
        let r = r1.re;
        let x = Ramp {
            r,
            a: x0,
            b: v0 - r * x0,
        };
        let velocity = x.derivative();
        (velocity.zero(), velocity.derivative().zero())
    } else {
        // Two real roots: x = A e^(r₁t) + B e^(r₂t).
        let (p, q) = (r1.re, r2.re);
        let a = (v0 - q * x0) / (p - q);
        let x = Exponentials { p, q, a, b: x0 - a };
        let velocity = x.derivative();
        (velocity.zero(), velocity.derivative().zero())
    };
    let within = |turns: Vec<f64>| -> Vec<f64> {
        let mut times = vec![0.0, end];
        times.extend(turns.into_iter().filter(|t| (0.0..=end).contains(t)));
        times
    };
    Some([within(x_turns), within(v_turns)])
}

/// e^(−bt)(a cos αt + b_sin sin αt).
struct Oscillation {
    b: f64,
    alpha: f64,
    a: f64,
    b_sin: f64,
}

impl Oscillation {
    fn derivative(&self) -> Oscillation {
        let Oscillation { b, alpha, a, b_sin } = *self;
        Oscillation {
            b,
            alpha,
            a: alpha * b_sin - b * a,
            b_sin: -(b * b_sin + alpha * a),
        }
    }

    /// Its zeros in [0, end] that can be its function's extrema: the first
    /// (the largest when it decays) and the last (when it grows); with
    /// b = 0 every extremum is as large as the first.
    fn zeros(&self, end: f64) -> Vec<f64> {
        // a cos θ + b_sin sin θ = R cos(θ − ψ), zero at θ = ψ + π/2 + nπ.
        if self.a == 0.0 && self.b_sin == 0.0 {
            return Vec::new();
        }
        let psi = self.b_sin.atan2(self.a);
        let at = |n: f64| (psi + PI / 2.0 + n * PI) / self.alpha;
        let first = ((-psi - PI / 2.0) / PI).ceil();
        let last = ((self.alpha * end - psi - PI / 2.0) / PI).floor();
        // Each neighbour too, against rounding at the ends of [0, end].
        [
            first - 1.0,
            first,
            first + 1.0,
            last - 1.0,
            last,
            last + 1.0,
        ]
        .into_iter()
        .map(at)
        .collect()
    }
}

/// (a + b t) e^(rt).
struct Ramp {
    r: f64,
    a: f64,
    b: f64,
}

impl Ramp {
    fn derivative(&self) -> Ramp {
        Ramp {
            r: self.r,
            a: self.b + self.r * self.a,
            b: self.r * self.b,
        }
    }

    fn zero(&self) -> Vec<f64> {
        if self.b == 0.0 {
            return Vec::new();
        }
        vec![-self.a / self.b]
    }
}

/// a e^(pt) + b e^(qt), p ≠ q.
struct Exponentials {
    p: f64,
    q: f64,
    a: f64,
    b: f64,
}

impl Exponentials {
    fn derivative(&self) -> Exponentials {
        Exponentials {
            p: self.p,
            q: self.q,
            a: self.a * self.p,
            b: self.b * self.q,
        }
    }

    /// e^((p−q)t) = −b/a, at most once.
    fn zero(&self) -> Vec<f64> {
        let ratio = -self.b / self.a;
        if !(ratio > 0.0 && ratio.is_finite()) {
            return Vec::new();
        }
        vec![ratio.ln() / (self.p - self.q)]
    }
}

/// Grid points per time scale, and a quarter of the points over the whole
/// horizon, for the sizes.
const SIZE_GRID: usize = 8;
/// Golden-section steps that refine the grid's largest |x| and |x'| (each
/// shrinks the bracket by 0.618: 12 steps to 0.3% of it).
const SIZE_REFINEMENTS: usize = 12;

/// The largest |x| and |x'| on a grid (t = 0, log-spaced around every time
/// scale, uniform over the horizon), each refined by a golden-section
/// search between the grid neighbours of its largest value, which bracket a
/// maximum of a smooth motion: for a reference without roots.
fn grid_sizes(motion: &Program, scales: &[f64], end: f64, [x0, v0]: [f64; 2]) -> [f64; 2] {
    let mut times = vec![0.0];
    for s in scales {
        let (lo, hi) = ((s / 10.0).ln(), (s * 3.0).min(end).max(s / 5.0).ln());
        times.extend((0..SIZE_GRID).map(|i| (lo + (hi - lo) * i as f64 / SIZE_GRID as f64).exp()));
    }
    times.extend((1..=SIZE_GRID * 4).map(|i| end * i as f64 / (SIZE_GRID * 4) as f64));
    times.retain(|t| (0.0..=end).contains(t));
    times.sort_by(f64::total_cmp);
    let mut stack = motion.new_stack();
    let mut at = [f64::NAN; 2];
    let mut magnitudes = |t: f64| {
        motion.eval_all_with(&[t], &mut stack, &mut at);
        at.map(|v| if v.is_finite() { v.abs() } else { 0.0 })
    };
    let grid: Vec<[f64; 2]> = times.iter().map(|&t| magnitudes(t)).collect();
    let mut sizes = [x0.abs(), v0.abs()];
    for (output, size) in sizes.iter_mut().enumerate() {
        let Some(best) =
            (0..grid.len()).max_by(|&i, &j| grid[i][output].total_cmp(&grid[j][output]))
        else {
            continue;
        };
        *size = size.max(grid[best][output]);
        let (mut lo, mut hi) = (
            times[best.saturating_sub(1)],
            times[(best + 1).min(times.len() - 1)],
        );
        const INVERSE_PHI: f64 = 0.618_033_988_749_894_8;
        let (mut a, mut b) = (hi - INVERSE_PHI * (hi - lo), lo + INVERSE_PHI * (hi - lo));
        let (mut fa, mut fb) = (magnitudes(a)[output], magnitudes(b)[output]);
        for _ in 0..SIZE_REFINEMENTS {
            *size = size.max(fa).max(fb);
            if fa >= fb {
                (hi, b, fb) = (b, a, fa);
                a = hi - INVERSE_PHI * (hi - lo);
                fa = magnitudes(a)[output];
            } else {
                (lo, a, fa) = (a, b, fb);
                b = lo + INVERSE_PHI * (hi - lo);
                fb = magnitudes(b)[output];
            }
        }
        *size = size.max(fa).max(fb);
    }
    sizes
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::ode::scales::motion_span;
    use crate::ode::solve_text;
    use crate::symbolic::diff::{derivative_for_evaluation, differentiate};
    use crate::symbolic::eval::eval_real;
    use crate::syntax::{read_expression, Context, Mode};
    use std::collections::BTreeMap;

    fn read(text: &str) -> Expr {
        read_expression(text, &Context::open(Mode::Expression))
            .expect("reads")
            .value
    }

    fn at(e: &Expr, t: f64) -> f64 {
        eval_real(e, &BTreeMap::from([("t".to_string(), t)])).expect("finite")
    }

    /// The grid's sizes of an expression (a reference without roots).
    fn sizes(x: &str, scales: &[f64], end: f64) -> (f64, f64) {
        let x = read(x);
        let v = differentiate(&x, "t", "t");
        motion_sizes(&x, &v, &[], scales, end, [at(&x, 0.0), at(&v, 0.0)]).expect("sizes")
    }

    #[test]
    fn the_grid_finds_a_maximum_between_its_points() {
        // Underdamped from rest at 0 with x'(0) = 1: x = e^(-bt) sin(αt)/α
        // peaks at t* = atan(α/b)/α, where no grid point falls.
        let (b, alpha) = (0.5f64, 3.0f64);
        let peak = (alpha / b).atan() / alpha;
        let largest = (-b * peak).exp() * (alpha * peak).sin() / alpha;
        let (size, velocity_size) = sizes("exp(-t/2)*sin(3*t)/3", &[2.0, 2.0944], 12.0);
        assert!(size <= largest * (1.0 + 1e-12), "{size} > {largest}");
        assert!(size >= largest * (1.0 - 1e-6), "{size} < {largest}");
        // The velocity is largest at t = 0, where it is 1.
        assert!((velocity_size - 1.0).abs() < 1e-12, "{velocity_size}");
    }

    #[test]
    fn the_grid_sizes_an_undamped_motion_by_its_amplitudes() {
        // 2cos(3t) + sin(3t) = √5 cos(3t - φ): amplitude √5, velocity 3√5.
        let (size, velocity_size) = sizes("2*cos(3*t) + sin(3*t)", &[2.0944], 10.0);
        let amplitude = 5f64.sqrt();
        assert!((size - amplitude).abs() < 1e-6 * amplitude, "{size}");
        assert!(
            (velocity_size - 3.0 * amplitude).abs() < 1e-6 * amplitude,
            "{velocity_size}"
        );
    }

    #[test]
    fn a_motion_that_is_zero_everywhere_has_size_one() {
        assert_eq!(sizes("0*t", &[1.0], 10.0), (1.0, 1.0));
        let x = read("0*t");
        let roots = [Complex64::new(-1.0, 2.0), Complex64::new(-1.0, -2.0)];
        assert_eq!(
            motion_sizes(&x, &x, &roots, &[1.0], 10.0, [0.0, 0.0]).expect("sizes"),
            (1.0, 1.0)
        );
    }

    /// For solved motions of every regime, growing ones and ones cut short
    /// by `until` among them, the turning points give the largest |x| and
    /// |x'| that 100,001 evenly spaced points and the grid find, or larger
    /// by no more than the points miss a peak by (second order in their
    /// spacing).
    #[test]
    fn turning_points_give_the_largest_values_of_every_regime() {
        let cases = [
            // m, c, k, x0, v0, until
            ("1", "0", "4", "1", "0", None),
            ("1", "0", "9", "0", "2", Some(0.3)),
            ("2", "1", "7", "1", "-3", None),
            ("1", "1/2", "9", "0", "1", None),
            ("3", "-1/2", "5", "1", "1", None),
            ("1", "4", "4", "1", "3", None),
            ("1", "4", "4", "-2", "9", None),
            ("1", "6", "5", "1", "-7", None),
            ("1", "6", "5", "1", "2", None),
            ("1", "26", "8", "5/2", "0", None),
            ("1", "1", "0", "1", "2", None),
            ("1/4", "13/10", "1/2", "0", "1", Some(40.0)),
        ];
        for (m, c, k, x0, v0, until) in cases {
            let params = [
                ("m".to_string(), m.to_string()),
                ("c".to_string(), c.to_string()),
                ("k".to_string(), k.to_string()),
            ];
            let s =
                solve_text("m*x'' + c*x' + k*x = 0", Some(x0), Some(v0), &params).expect("solves");
            let x = s.particular.clone().expect("particular");
            let v = derivative_for_evaluation(&x, "t", "t");
            let (roots, scales, horizon) = motion_span(&s);
            let end = until.unwrap_or(horizon);
            let start = [at(&x, 0.0), at(&v, 0.0)];
            assert!(
                turning_points(&roots, start[0], start[1], end).is_some(),
                "{roots:?}"
            );
            let (size, velocity_size) =
                motion_sizes(&x, &v, &roots, &scales, end, start).expect("sizes");
            let motion =
                Program::compile_all(&[&x, &v], &["t"], &Budget::new(u64::MAX)).expect("compiles");
            let grid = grid_sizes(&motion, &scales, end, start);
            let mut dense = [0.0f64; 2];
            let mut out = [0.0; 2];
            let mut stack = motion.new_stack();
            for i in 0..=100_000 {
                motion.eval_all_with(&[end * i as f64 / 1e5], &mut stack, &mut out);
                dense = [dense[0].max(out[0].abs()), dense[1].max(out[1].abs())];
            }
            let case = format!("m={m} c={c} k={k} x0={x0} v0={v0} until={until:?}");
            for (found, dense, grid, what) in [
                (size, dense[0], grid[0], "x"),
                (velocity_size, dense[1], grid[1], "x'"),
            ] {
                assert!(
                    found >= dense * (1.0 - 1e-12),
                    "{case}: {what} {found} < {dense}"
                );
                assert!(
                    found >= grid * (1.0 - 1e-12),
                    "{case}: {what} {found} < grid {grid}"
                );
                assert!(
                    found <= dense * (1.0 + 1e-6),
                    "{case}: {what} {found} ≫ {dense}"
                );
            }
        }
    }

    #[test]
    fn without_two_roots_there_are_no_turning_points() {
        let one = [Complex64::new(-1.0, 0.0)];
        assert!(turning_points(&one, 1.0, 0.0, 10.0).is_none());
        let nan = [Complex64::new(f64::NAN, 0.0), Complex64::new(-1.0, 0.0)];
        assert!(turning_points(&nan, 1.0, 0.0, 10.0).is_none());
        let pair = [Complex64::new(-1.0, 2.0), Complex64::new(-1.0, -2.0)];
        assert!(turning_points(&pair, 1.0, 0.0, f64::INFINITY).is_none());
    }
}
