//! The first-order form of x'' + p x' + a² x = 0 (p = 2b in the section's
//! notation): the state (x, x') moves by the companion matrix
//! A = [[0, 1], [−a², −p]], whose eigenvalues are the roots of the
//! characteristic equation. `solve` uses it as an independent cross-check of
//! the roots it derives from the quadratic formula.

use nalgebra::{Matrix2, Vector2};
use num_complex::Complex64;

/// A = [[0, 1], [−a², −b]], with b the coefficient of x' (the section's 2b).
pub fn companion(b: f64, a2: f64) -> Matrix2<f64> {
    Matrix2::new(0.0, 1.0, -a2, -b)
}

/// The state derivative (x', x'') = A (x, x').
pub fn state_derivative(b: f64, a2: f64, state: Vector2<f64>) -> Vector2<f64> {
    companion(b, a2) * state
}

/// The eigenvalues of A, sorted by real part, then imaginary part.
pub fn eigenvalues(b: f64, a2: f64) -> [Complex64; 2] {
    let eigen = companion(b, a2).complex_eigenvalues();
    let mut roots = [eigen[0], eigen[1]];
    roots.sort_by(|p, q| p.re.total_cmp(&q.re).then(p.im.total_cmp(&q.im)));
    roots
}

/// The largest distance between `roots` and the eigenvalues of A, relative
/// to the roots' size.
pub fn disagreement(b: f64, a2: f64, roots: &[Complex64; 2]) -> f64 {
    let mut ours = *roots;
    ours.sort_by(|p, q| p.re.total_cmp(&q.re).then(p.im.total_cmp(&q.im)));
    let theirs = eigenvalues(b, a2);
    let scale = ours
        .iter()
        .map(|z| z.norm())
        .fold(f64::MIN_POSITIVE, f64::max);
    ours.iter()
        .zip(&theirs)
        .map(|(p, q)| (p - q).norm() / scale)
        .fold(0.0, f64::max)
}

/// How far the eigenvalues may honestly be from exact roots, relative to
/// the roots' size. Well separated roots are eigenvalues to ~ε·‖A‖, but a
/// double root's eigenvalues are only √ε-accurate: a perturbation δ of A
/// moves them by ~√(δ·‖A‖) (measured: 3e-5 relative for a critically damped
/// system with b = 2000). The bound is that √ε·‖A‖ with a wide margin;
/// a derivation bug shows as a disagreement of order 1.
pub fn tolerance(b: f64, a2: f64) -> f64 {
    let norm = 1f64.max(b.abs()).max(a2.abs());
    let roots = eigenvalues(b, a2);
    let scale = roots
        .iter()
        .map(|z| z.norm())
        .fold(f64::MIN_POSITIVE, f64::max);
    1e-6 + 64.0 * f64::EPSILON.sqrt() * norm / scale
}
