//! Bracketed root finding (Brent's method) and the location of local maxima.
//!
//! Problem 5 of Section 8.5 asks where the maxima of an underdamped motion lie (at t = 0, T,
//! 2T, …); [`local_maxima`] finds them numerically as the zeros of the velocity where it
//! changes sign from + to −, so a closed-form or numerical answer can be checked against
//! them.

/// Why [`brent`] found no root.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum RootError {
    /// An end of the interval is NaN or infinite.
    #[error("the interval [{a}, {b}] must have finite ends")]
    InvalidInterval {
        /// Left end as given.
        a: f64,
        /// Right end as given.
        b: f64,
    },
    /// The tolerance is negative or NaN.
    #[error("the tolerance must be zero (full precision) or positive, got {xtol}")]
    InvalidTolerance {
        /// The tolerance that was given.
        xtol: f64,
    },
    /// f has the same sign at both ends, so the interval is not known to hold a root.
    #[error("f({a}) = {fa} and f({b}) = {fb} have the same sign; choose an interval where f changes sign")]
    NotBracketed {
        /// Left end.
        a: f64,
        /// Right end.
        b: f64,
        /// f at the left end.
        fa: f64,
        /// f at the right end.
        fb: f64,
    },
    /// f returned NaN or ±∞ at a point inside the search.
    #[error("f({x}) = {fx} is not a finite number; choose an interval where f is defined")]
    NonFiniteValue {
        /// Where f was evaluated.
        x: f64,
        /// What it returned.
        fx: f64,
    },
    /// The iteration limit was reached before the tolerance was met.
    #[error("no convergence after {iterations} iterations (best estimate {best}); allow more iterations or a larger tolerance")]
    NoConvergence {
        /// The limit that was reached.
        iterations: usize,
        /// The best point found, where |f| was smallest.
        best: f64,
    },
}

/// Finds a root of `f` in the interval between `a` and `b`, where f must change sign,
/// by Brent's method (inverse quadratic interpolation and secant steps, safeguarded by
/// bisection so the bracket always shrinks).
///
/// The result is within `xtol` of a root (plus about 2ε|x| for the spacing of floats);
/// `xtol = 0.0` asks for full precision, and then the bracket is polished by bisection
/// until its ends are adjacent floats, returning the end where |f| is smaller. `max_iter`
/// bounds the evaluations of the main iteration; Brent's method needs at most about
/// (log₂((b − a)/xtol))² of them and usually far fewer, so 100 is plenty. `a` and `b` may
/// be given in either order; an end where f is exactly zero is returned at once.
///
/// # Errors
///
/// [`RootError::InvalidInterval`] for non-finite ends, [`RootError::InvalidTolerance`],
/// [`RootError::NotBracketed`] when f(a) and f(b) have the same sign,
/// [`RootError::NonFiniteValue`] when f returns NaN or ±∞, and
/// [`RootError::NoConvergence`] when `max_iter` is exhausted.
pub fn brent<F: Fn(f64) -> f64>(
    f: F,
    a: f64,
    b: f64,
    xtol: f64,
    max_iter: usize,
) -> Result<f64, RootError> {
    if !(a.is_finite() && b.is_finite()) {
        return Err(RootError::InvalidInterval { a, b });
    }
    // An infinite tolerance is accepted and simply returns the first point.
    if xtol.is_nan() || xtol < 0.0 {
        return Err(RootError::InvalidTolerance { xtol });
    }
    let eval = |x: f64| -> Result<f64, RootError> {
        let fx = f(x);
        if fx.is_finite() {
            Ok(fx)
        } else {
            Err(RootError::NonFiniteValue { x, fx })
        }
    };
    let fa0 = eval(a)?;
    if fa0 == 0.0 {
        return Ok(a);
    }
    let fb0 = eval(b)?;
    if fb0 == 0.0 {
        return Ok(b);
    }
    if (fa0 > 0.0) == (fb0 > 0.0) {
        return Err(RootError::NotBracketed {
            a,
            b,
            fa: fa0,
            fb: fb0,
        });
    }

    // This follows Brent's ALGOL 60 procedure `zero` (Algorithms for Minimization without
    // Derivatives, 1973, ch. 4) as transcribed in netlib's zeroin.f. Invariants: b is the
    // best estimate, [b, c] brackets the root, a is the previous b, |f(b)| ≤ |f(c)|.
    let (mut a, mut fa, mut b, mut fb) = (a, fa0, b, fb0);
    let (mut c, mut fc) = (a, fa);
    let mut d = b - a;
    let mut e = d;
    let mut converged = false;
    for _ in 0..max_iter {
        if (fb > 0.0) == (fc > 0.0) {
            // The last step kept the sign of f(b): the bracket is now [a, b].
            c = a;
            fc = fa;
            d = b - a;
            e = d;
        }
        if fc.abs() < fb.abs() {
            a = b;
            b = c;
            c = a;
            fa = fb;
            fb = fc;
            fc = fa;
        }
        let tol1 = 2.0 * f64::EPSILON * b.abs() + 0.5 * xtol;
        let xm = 0.5 * (c - b);
        if xm.abs() <= tol1 || fb == 0.0 {
            converged = true;
            break;
        }
        if e.abs() >= tol1 && fa.abs() > fb.abs() {
            // Try interpolation: secant when only two distinct points are known, inverse
            // quadratic otherwise.
            let s = fb / fa;
            let (mut p, mut q);
            if a == c {
                p = 2.0 * xm * s;
                q = 1.0 - s;
            } else {
                let qq = fa / fc;
                let r = fb / fc;
                p = s * (2.0 * xm * qq * (qq - r) - (b - a) * (r - 1.0));
                q = (qq - 1.0) * (r - 1.0) * (s - 1.0);
            }
            if p > 0.0 {
                q = -q;
            }
            p = p.abs();
            // Accept the interpolated point only if it falls well inside the bracket and the
            // step is shrinking fast enough; otherwise bisect. This is what bounds the
            // iteration count even for nasty f.
            if 2.0 * p < 3.0 * xm * q - (tol1 * q).abs() && p < (0.5 * e * q).abs() {
                e = d;
                d = p / q;
            } else {
                d = xm;
                e = d;
            }
        } else {
            d = xm;
            e = d;
        }
        a = b;
        fa = fb;
        // Never step by less than tol1, or the iteration would stall on rounding.
        b += if d.abs() > tol1 { d } else { tol1.copysign(xm) };
        fb = eval(b)?;
    }
    if !converged {
        let best = if fb.abs() <= fc.abs() { b } else { c };
        return Err(RootError::NoConvergence {
            iterations: max_iter,
            best,
        });
    }
    if fb == 0.0 || xtol > 0.0 {
        return Ok(b);
    }
    // Full precision was asked for. The bracket [b, c] is now a few ulps wide; bisect it
    // down to adjacent floats. The number of floats between the ends at least halves on
    // every pass, so 64 passes always suffice.
    // The sign test at the top of the last iteration guarantees f(b) and f(c) differ in sign.
    for _ in 0..64 {
        let mid = b + 0.5 * (c - b);
        if mid == b || mid == c {
            break;
        }
        let fm = eval(mid)?;
        if fm == 0.0 {
            return Ok(mid);
        }
        if (fm > 0.0) == (fb > 0.0) {
            b = mid;
            fb = fm;
        } else {
            c = mid;
            fc = fm;
        }
    }
    Ok(if fb.abs() <= fc.abs() { b } else { c })
}

/// The largest number of scan points [`local_maxima`] uses; larger requests are clamped
/// so that a careless argument cannot loop for hours.
pub const MAX_SCAN_POINTS: usize = 10_000_000;

/// Locates the local maxima of `x` on `[t_start, t_end]` from its derivative `dx`.
///
/// `dx` is sampled at `scan_points` equally spaced points (both ends included; at least 2
/// are used, at most [`MAX_SCAN_POINTS`]). Every interval where dx goes from positive to
/// negative holds a maximum, which is refined to full precision with [`brent`] on `dx`.
/// A scan point where dx is exactly zero, positive before and negative after, is a maximum
/// itself. At `t_start`, dx = 0 with dx negative at the next point counts as a maximum: a
/// system released from rest has its first maximum at t = 0 (Problem 5(a)); likewise at
/// `t_end` when dx was positive before it.
///
/// Returns `(t, x(t))` pairs in increasing t. Maxima closer together than the scan spacing
/// can be missed (two sign changes inside one interval cancel), so choose `scan_points`
/// well above the number of expected oscillations. Intervals where dx is not finite, or
/// where Brent's method fails, are skipped, as is an empty or non-finite time range: the
/// result is then shorter, never a panic.
pub fn local_maxima<X: Fn(f64) -> f64, D: Fn(f64) -> f64>(
    x: X,
    dx: D,
    t_start: f64,
    t_end: f64,
    scan_points: usize,
) -> Vec<(f64, f64)> {
    let mut maxima = Vec::new();
    if !(t_start.is_finite() && t_end.is_finite() && t_end > t_start) {
        return maxima;
    }
    let n = scan_points.clamp(2, MAX_SCAN_POINTS);
    let intervals = (n - 1) as f64;
    let span = t_end - t_start;
    // Each point is computed from its index, not by repeated addition, so the grid does not
    // drift and the last point is t_end exactly.
    let point = |i: usize| {
        if i == n - 1 {
            t_end
        } else {
            t_start + span * (i as f64 / intervals)
        }
    };

    let mut t_prev = t_start;
    let mut d_prev = dx(t_start);
    // The sign of dx before the previous point, for the exact-zero case.
    let mut d_before = f64::NAN;
    for i in 1..n {
        let t = point(i);
        let d = dx(t);
        if d_prev > 0.0 && d < 0.0 {
            // Brent needs no more than ~(log₂ 2⁵³)² steps in the worst case; 200 is ample.
            if let Ok(root) = brent(&dx, t_prev, t, 0.0, 200) {
                maxima.push((root, x(root)));
            }
        } else if d_prev == 0.0 && d < 0.0 && (i == 1 || d_before > 0.0) {
            maxima.push((t_prev, x(t_prev)));
        }
        if i == n - 1 && d == 0.0 && d_prev > 0.0 {
            maxima.push((t, x(t)));
        }
        d_before = d_prev;
        t_prev = t;
        d_prev = d;
    }
    maxima
}
