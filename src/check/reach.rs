//! Whether a general solution's constants reach every initial state, for an
//! answer whose constants enter it nonlinearly.
//!
//! An answer that solves the equation for every value of its constants is
//! x(t) = a1(C)·y1(t) + a2(C)·y2(t) for two independent solutions y1, y2,
//! and its constants reach every initial state exactly when the map
//! C → (x(0), x'(0)) is onto R². For an answer affine in two constants
//! ([`crate::symbolic::Expr::is_affine_in`]) that map, with the other
//! constants held, is affine, and a rank of 2 in those two at one point
//! proves it onto: `check::general` stops there, so the common answers
//! (`C1 e^(-t) + C2 e^(-2t)`, `(A + B t) e^(-2t)`,
//! `e^(-t)(A cos 2t + B sin 2t)`) never come here. A rank of 2 at one point
//! says nothing of the image of a nonlinear map: `C1²·e^(−t) + C2·e^(−2t)`
//! has it and never gives a negative multiple of e^(−t).
//!
//! Here such an answer is asked for a fixed set of initial states
//! ([`targets`]): the eight directions of the axes and diagonals of
//! (x(0), x'(0)/ω), where a constant whose values are one-sided
//! (C1², e^(C1), |C1|) fails, and each root's own state (1, s), where a
//! coefficient that cannot be 0 fails (`t·e^(−2t)/C2` never leaves the
//! e^(−2t) mode alone; `C1·e^(−t) + C1·C2·e^(−2t)` reaches e^(−2t) alone only
//! as C1 → 0 and C2 → ∞), each at three magnitudes, 1, 10⁻³ and 10² (a
//! bounded function of a constant, sin(C1), fails the large ones; one
//! bounded away from 0, C1² + 1, the small ones). For each state a damped
//! Gauss–Newton (Levenberg–Marquardt) search, from the constants found for
//! its direction at magnitude 1 and then from a few starting constants
//! ([`starts`]), looks for constants that give it to 10⁻⁸ of its size, with the
//! constants kept below 10⁶ times it: a state approached only as a constant
//! grows without bound is not reached. The answer reaches every initial
//! state when every state of the set is found.
//!
//! It is a test on a finite set, deterministic and of bounded work (at most
//! [`MAX_EVALUATIONS`] evaluations of the answer at t = 0, each charged to
//! the answer's work budget): every answer it fails misses the state it
//! names, up to the search's reach (the feedback says "were found", not
//! "exist"); an answer that misses only states away from the set (a line
//! in another direction than a root's) passes; and an onto map that needs
//! constants beyond 10⁶ (log(C1)·e^(−t) at large states) fails. The zero
//! state is not searched for: an amplitude that is never 0,
//! `exp(A)·cos(2t − φ)`, comes within 10⁻⁸ of it at A = −19, so no bound on
//! the constants tells it from `A³·cos(2t − φ)`, which reaches it; such an
//! answer misses the zero state alone, and passes.

use super::feedback::{Range, Restriction};
use crate::symbolic::print::ascii;
use crate::symbolic::{Expr, Func};
use nalgebra::DMatrix;
use num_complex::Complex64;

/// The magnitudes of the searched states, in the order they are tried.
const MAGNITUDES: [f64; 3] = [1.0, 1e-3, 1e2];
/// A state is found when the constants give it to this much of its size.
const HIT: f64 = 1e-8;
/// The largest constant a search may use, relative to the state's size
/// (and at least this): beyond it the constants are escaping to infinity.
const ESCAPE: f64 = 1e6;
/// Steps of one search from one start.
const ITERATIONS: usize = 50;
/// Increases of the damping within one step before the start is given up
/// (see [`damper`]: from 10⁻¹² to 10⁴ at most).
const RETRIES: usize = 16;
/// The evaluations (of x(0), x'(0), or of their derivatives by the
/// constants) all the searches of one answer may use. An answer that reaches
/// every state needs a few hundred; past the cap, the state being searched
/// counts as missed.
pub(crate) const MAX_EVALUATIONS: usize = 6000;

/// The answer at t = 0 as a function of its constants.
pub(crate) trait StateMap {
    /// (x(0), x'(0)) at the constants `c`; `None` when the work budget ran
    /// out.
    fn state(&mut self, c: &[f64]) -> Option<[f64; 2]>;
    /// For each constant, (∂x(0)/∂cᵢ, ∂x'(0)/∂cᵢ) at `c`, into `out`;
    /// `None` when the work budget ran out.
    fn columns(&mut self, c: &[f64], out: &mut Vec<[f64; 2]>) -> Option<()>;
}

/// What the search found.
#[derive(Clone, Debug, PartialEq)]
pub(crate) enum Searched {
    /// Every state was found.
    Reached {
        /// How many states were searched for.
        tried: usize,
    },
    /// No constants were found for the state (x(0), x'(0)).
    Missed {
        /// The state.
        state: (f64, f64),
        /// How many states were searched for, this one included.
        tried: usize,
    },
    /// The answer's work budget ran out.
    OutOfWork,
}

/// The unit of x'(0) against x(0): the power of ten nearest to the
/// equation's own rate √|k/m| (the roots' geometric mean), so that the
/// searched states read as round numbers (x(0) = −1, x'(0) = 1) and the
/// diagonals mix position and velocity on the motion's own scale.
pub(crate) fn rate(k_over_m: f64) -> f64 {
    let omega = k_over_m.abs().sqrt();
    if omega.is_finite() && omega > 0.0 {
        10f64.powi(omega.log10().round() as i32)
    } else {
        1.0
    }
}

/// The initial states searched for, (x(0), x'(0)), in order: at each
/// magnitude, the axes and diagonals of (x(0), x'(0)/`rate`), then each
/// root's own state ±(1, s) (the real part for complex roots), when it is in
/// no direction already listed.
pub(crate) fn targets(roots: &[Complex64], rate: f64) -> Vec<(f64, f64)> {
    let mut directions: Vec<(f64, f64)> = vec![
        (1.0, 0.0),
        (-1.0, 0.0),
        (0.0, 1.0),
        (0.0, -1.0),
        (1.0, 1.0),
        (-1.0, -1.0),
        (1.0, -1.0),
        (-1.0, 1.0),
    ];
    for root in roots {
        for sign in [1.0, -1.0] {
            let d = (sign, sign * root.re / rate);
            if !d.1.is_finite() {
                continue;
            }
            let listed = directions.iter().any(|e| {
                let cross = e.0 * d.1 - e.1 * d.0;
                let dot = e.0 * d.0 + e.1 * d.1;
                dot > 0.0 && cross.abs() <= 1e-9 * e.0.hypot(e.1) * d.0.hypot(d.1)
            });
            if !listed {
                directions.push(d);
            }
        }
    }
    MAGNITUDES
        .iter()
        .flat_map(|&m| directions.iter().map(move |&(p, q)| (m * p, m * q * rate)))
        .collect()
}

/// The starting constants of each search: `first` (a point where the rank
/// is 2), a fixed spread of values of both signs, and the negatives of both,
/// so that every constant starts on each side of 0 (Newton's steps for
/// C1⁹ = 2 from a negative C1 must cross 0, where its derivative vanishes).
pub(crate) fn starts(first: &[f64]) -> Vec<Vec<f64>> {
    const VALUES: [f64; 8] = [0.9, -0.6, 1.3, -1.1, 0.4, 0.7, -1.6, 0.25];
    let spread: Vec<f64> = (0..first.len()).map(|i| VALUES[i % VALUES.len()]).collect();
    let negative = |c: &[f64]| c.iter().map(|v| -v).collect::<Vec<f64>>();
    vec![
        first.to_vec(),
        negative(first),
        spread.clone(),
        negative(&spread),
    ]
}

/// Searches for constants that give each of `targets` (in real units, as
/// [`targets`] lists them: its directions at each magnitude in turn), and
/// stops at the first state none of the searches finds. A state is searched
/// for first from the constants found for its direction at the first
/// magnitude, then from each of `starts`: from R = 1 at the right phase,
/// the state 100 times as large is a step in R alone, where from R ≈ 1 at
/// another phase the search zigzags between R and φ.
pub(crate) fn search<M: StateMap>(
    map: &mut M,
    starts: &[Vec<f64>],
    targets: &[(f64, f64)],
    rate: f64,
) -> Searched {
    let mut left = MAX_EVALUATIONS;
    let directions = targets.len() / MAGNITUDES.len();
    let mut found: Vec<Vec<f64>> = Vec::with_capacity(directions);
    for (i, &(x0, v0)) in targets.iter().enumerate() {
        let target = [x0, v0 / rate];
        let earlier = i
            .checked_rem(directions)
            .and_then(|d| found.get(d))
            .cloned();
        let mut hit = None;
        for start in earlier.iter().chain(starts) {
            match solve(map, start, target, rate, &mut left) {
                None => return Searched::OutOfWork,
                Some(Some(c)) => {
                    hit = Some(c);
                    break;
                }
                Some(None) => {}
            }
        }
        let Some(c) = hit else {
            return Searched::Missed {
                state: (x0, v0),
                tried: i + 1,
            };
        };
        if found.len() < directions {
            found.push(c);
        }
    }
    Searched::Reached {
        tried: targets.len(),
    }
}

/// The damping after a rejected step: tenfold, and from at least 10⁻¹²,
/// so that the retries of a step taken with almost none (as Newton's, after
/// many good steps) still reach a damping that shortens it (a cube's Newton
/// step past 0 overshoots).
fn damper(lambda: f64) -> f64 {
    (lambda * 10.0).max(1e-12)
}

/// One damped Gauss–Newton search from `start` for constants whose state,
/// scaled as (x(0), x'(0)/`rate`), is `target`: `Some(Some(c))` when
/// found (c, the constants), `Some(None)` when not (a step that is no number, no step that lowers the
/// miss, constants escaping past the bound, the steps or `left` spent),
/// `None` when the work budget ran out. The step is
/// δ = −Jᵀ(JJᵀ + μI)⁻¹F, taken from J's singular values (the least-norm
/// step when there are more than two constants; Newton's when there are two
/// and μ = 0).
fn solve<M: StateMap>(
    map: &mut M,
    start: &[f64],
    target: [f64; 2],
    rate: f64,
    left: &mut usize,
) -> Option<Option<Vec<f64>>> {
    let size = target[0].hypot(target[1]);
    let goal = HIT * size;
    let bound = ESCAPE * size.max(1.0);
    let miss = |s: [f64; 2]| [s[0] - target[0], s[1] / rate - target[1]];
    let norm = |f: [f64; 2]| f[0].hypot(f[1]);
    let mut spend = || {
        let had = *left > 0;
        *left = left.saturating_sub(1);
        had
    };
    if !spend() {
        return Some(None);
    }
    let mut c = start.to_vec();
    let mut f = miss(map.state(&c)?);
    let mut r = norm(f);
    if !r.is_finite() {
        return Some(None);
    }
    let mut lambda = 1e-3;
    let mut columns = Vec::with_capacity(c.len());
    let mut trial = vec![0.0; c.len()];
    for _ in 0..ITERATIONS {
        if r <= goal {
            return Some(Some(c));
        }
        if !spend() {
            return Some(None);
        }
        map.columns(&c, &mut columns)?;
        if columns.len() != c.len() || columns.iter().flatten().any(|v| !v.is_finite()) {
            return Some(None);
        }
        // J (2 × n, its rows scaled as the state) by its singular values:
        // the step is −Σ σᵢ/(σᵢ² + μ)·(uᵢ·F)·vᵢ, without forming JJᵀ, whose
        // condition is J's squared (10¹⁶ for C1⁹ near 0 beside C2: its
        // steps were noise).
        let jacobian = DMatrix::from_fn(2, c.len(), |row, i| {
            columns[i][row] / if row == 0 { 1.0 } else { rate }
        });
        let Some(svd) = jacobian.try_svd(true, true, f64::EPSILON, 200) else {
            return Some(None);
        };
        let (Some(u), Some(v_t)) = (&svd.u, &svd.v_t) else {
            return Some(None);
        };
        let largest = svd.singular_values.max();
        if !(largest.is_finite() && largest > 0.0) {
            return Some(None);
        }
        let along: Vec<f64> = (0..svd.singular_values.len())
            .map(|k| u[(0, k)] * f[0] + u[(1, k)] * f[1])
            .collect();
        let mut accepted = None;
        for _ in 0..RETRIES {
            let mu = lambda * largest * largest;
            for (i, (t, ci)) in trial.iter_mut().zip(&c).enumerate() {
                let step: f64 = svd
                    .singular_values
                    .iter()
                    .zip(&along)
                    .enumerate()
                    .map(|(k, (&sigma, &a))| sigma / (sigma * sigma + mu) * a * v_t[(k, i)])
                    .sum();
                *t = ci - step;
            }
            if trial.iter().any(|v| v.is_nan() || v.abs() > bound) {
                lambda = damper(lambda);
                continue;
            }
            if !spend() {
                return Some(None);
            }
            let g = miss(map.state(&trial)?);
            let rg = norm(g);
            if rg.is_finite() && rg < r {
                accepted = Some((g, rg));
                break;
            }
            lambda = damper(lambda);
        }
        let Some((g, rg)) = accepted else {
            return Some(None);
        };
        // No real progress: a miss the constants cannot make smaller.
        let stalled = rg > r * (1.0 - 1e-6) && rg > goal;
        c.copy_from_slice(&trial);
        (f, r) = (g, rg);
        // Back towards Newton's step at once: the damping is relative to
        // J's larger singular value, and a map whose directions differ in size
        // by 10⁹ (C1³ beside a fast mode) moves in the small one only when μ
        // is that much smaller.
        lambda = (lambda / 10.0).max(f64::MIN_POSITIVE);
        if stalled {
            return Some(None);
        }
    }
    Some((r <= goal).then_some(c))
}

/// The constants of `constants` that enter `answer` only through one
/// function of themselves with restricted values (every occurrence of C1 is
/// in `C1^2`), for the feedback to name: then the answer depends on C1 only
/// through a value that is, for certain, never negative (or always
/// positive, or bounded). Only the exact forms `C^n` (n even), `|C|`,
/// `e^C`, `cosh C`, `sin C`, `cos C`, `tanh C` and `atan C` are named; any
/// other way in (`e^(C1 − t)`, `(C1 + C2)²`) is not.
pub(crate) fn restrictions(answer: &Expr, constants: &[String]) -> Vec<Restriction> {
    constants
        .iter()
        .filter_map(|name| {
            let mut found: Vec<(&Expr, Range)> = Vec::new();
            let mut bare = false;
            occurrences(answer, name, &mut found, &mut bare);
            let (first, range) = *found.first()?;
            (!bare && found.iter().all(|(e, _)| *e == first)).then(|| Restriction {
                constant: name.clone(),
                form: ascii(first),
                range,
            })
        })
        .collect()
}

/// The restricted forms of `name` in `e` (see [`restrictions`]) into
/// `found`; `bare` when `name` occurs outside them too.
fn occurrences<'a>(e: &'a Expr, name: &str, found: &mut Vec<(&'a Expr, Range)>, bare: &mut bool) {
    if let Some(range) = range_of(e, name) {
        found.push((e, range));
        return;
    }
    match e {
        Expr::Sym(s) if s == name => *bare = true,
        Expr::Add(xs) | Expr::Mul(xs) => xs.iter().for_each(|x| occurrences(x, name, found, bare)),
        Expr::Pow(a, b) => {
            occurrences(a, name, found, bare);
            occurrences(b, name, found, bare);
        }
        Expr::Call(_, a) => occurrences(a, name, found, bare),
        Expr::Num(_) | Expr::Const(_) | Expr::Sym(_) | Expr::Deriv(..) => {}
    }
}

/// The values of `e` when it is a restricted function of the symbol `name`
/// alone.
fn range_of(e: &Expr, name: &str) -> Option<Range> {
    let is_name = |x: &Expr| matches!(x, Expr::Sym(s) if s == name);
    match e {
        Expr::Pow(base, exponent) if is_name(base) => {
            let n = exponent.as_num()?.to_i64()?;
            if n == 0 || n % 2 != 0 {
                return None;
            }
            Some(if n > 0 {
                Range::NonNegative
            } else {
                Range::Positive
            })
        }
        Expr::Call(f, arg) if is_name(arg) => match f {
            Func::Abs => Some(Range::NonNegative),
            Func::Exp => Some(Range::Positive),
            Func::Cosh => Some(Range::AtLeastOne),
            Func::Sin | Func::Cos | Func::Tanh => Some(Range::UnitInterval),
            Func::Atan => Some(Range::HalfPi),
            _ => None,
        },
        _ => None,
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// A state map given by a closure of the constants, with its Jacobian
    /// by central differences (exact enough for these smooth maps).
    struct Analytic<F: Fn(&[f64]) -> [f64; 2]> {
        f: F,
        evaluations: usize,
    }

    impl<F: Fn(&[f64]) -> [f64; 2]> StateMap for Analytic<F> {
        fn state(&mut self, c: &[f64]) -> Option<[f64; 2]> {
            self.evaluations += 1;
            Some((self.f)(c))
        }
        fn columns(&mut self, c: &[f64], out: &mut Vec<[f64; 2]>) -> Option<()> {
            self.evaluations += 1;
            out.clear();
            for (i, ci) in c.iter().enumerate() {
                let h = 1e-7 * ci.abs().max(1.0);
                let (mut up, mut down) = (c.to_vec(), c.to_vec());
                up[i] += h;
                down[i] -= h;
                let (u, d) = ((self.f)(&up), (self.f)(&down));
                out.push([(u[0] - d[0]) / (2.0 * h), (u[1] - d[1]) / (2.0 * h)]);
            }
            Some(())
        }
    }

    /// x'' + 3x' + 2x = 0: the state of a1·e^(−t) + a2·e^(−2t).
    fn state(a1: f64, a2: f64) -> [f64; 2] {
        [a1 + a2, -a1 - 2.0 * a2]
    }

    fn searched(f: impl Fn(&[f64]) -> [f64; 2], n: usize) -> Searched {
        let roots = [Complex64::new(-1.0, 0.0), Complex64::new(-2.0, 0.0)];
        let rate = rate(2.0);
        let first: Vec<f64> = (0..n).map(|i| 0.8 - 0.55 * i as f64).collect();
        let mut map = Analytic { f, evaluations: 0 };
        let found = search(&mut map, &starts(&first), &targets(&roots, rate), rate);
        assert!(map.evaluations <= MAX_EVALUATIONS + 1);
        found
    }

    #[test]
    fn the_searched_states_are_the_axes_the_diagonals_and_the_roots_own() {
        let roots = [Complex64::new(-1.0, 0.0), Complex64::new(-2.0, 0.0)];
        let t = targets(&roots, 1.0);
        // 8 directions, 4 of the roots ((1, −1) and (−1, 1) are diagonals).
        assert_eq!(t.len(), 3 * 10);
        assert_eq!(&t[..2], &[(1.0, 0.0), (-1.0, 0.0)]);
        assert!(t.contains(&(1.0, -2.0)) && t.contains(&(-1.0, 2.0)));
        assert!(t.contains(&(1e-3, -2e-3)) && t.contains(&(100.0, -200.0)));
        assert_eq!(rate(2.0), 1.0);
        assert_eq!(rate(1e6), 1000.0);
        assert_eq!(rate(0.0), 1.0);
        assert_eq!(rate(f64::NAN), 1.0);
    }

    #[test]
    fn onto_maps_reach_every_state() {
        for (name, found) in [
            ("cube", searched(|c| state(c[0].powi(3), c[1]), 2)),
            (
                "amplitude and phase",
                searched(
                    |c| {
                        let (a, p) = (c[0], c[1]);
                        // A e^(−t)cos(t + φ) for x'' + 2x' + 2x = 0 (roots −1 ± i).
                        [a * p.cos(), a * (-p.cos() - p.sin())]
                    },
                    2,
                ),
            ),
            ("sinh", searched(|c| state(c[0].sinh(), c[1]), 2)),
            (
                "three constants",
                searched(|c| state(c[0] * c[0] - c[2], c[1]), 3),
            ),
        ] {
            assert!(
                matches!(found, Searched::Reached { tried: 30 }),
                "{name}: {found:?}"
            );
        }
    }

    #[test]
    fn restricted_maps_miss_a_state() {
        for (name, found, missed) in [
            (
                "square",
                searched(|c| state(c[0] * c[0], c[1]), 2),
                (-1.0, 0.0),
            ),
            ("exp", searched(|c| state(c[0].exp(), c[1]), 2), (-1.0, 0.0)),
            (
                "square plus one",
                searched(|c| state(c[0] * c[0] + 1.0, c[1]), 2),
                (-1.0, 0.0),
            ),
            ("sin", searched(|c| state(c[0].sin(), c[1]), 2), (1.0, 0.0)),
            // 1/C2 is never 0: e^(−t) alone is approached only as C2 → ∞.
            (
                "reciprocal",
                searched(|c| state(c[0], 1.0 / c[1]), 2),
                (1.0, -1.0),
            ),
            // C1·e^(−t) + C1·C2·e^(−2t): e^(−2t) alone only as C1 → 0, C2 → ∞.
            (
                "product",
                searched(|c| state(c[0], c[0] * c[1]), 2),
                (1.0, -2.0),
            ),
        ] {
            match found {
                Searched::Missed { state, .. } => assert_eq!(state, missed, "{name}"),
                other => panic!("{name}: {other:?}"),
            }
        }
    }

    #[test]
    fn undefined_states_are_missed_without_panicking() {
        let found = searched(|_| [f64::NAN, f64::INFINITY], 2);
        assert!(
            matches!(found, Searched::Missed { tried: 1, .. }),
            "{found:?}"
        );
        let found = searched(|c| state(c[0].ln(), 1.0 / (c[1] - c[1])), 2);
        assert!(
            matches!(found, Searched::Missed { tried: 1, .. }),
            "{found:?}"
        );
    }

    #[test]
    fn the_restricted_forms_are_named_only_when_they_are_the_only_way_in() {
        let read = |text: &str| {
            crate::syntax::read_expression(
                text,
                &crate::syntax::Context::open(crate::syntax::Mode::Expression),
            )
            .unwrap()
            .value
        };
        let constants = ["C1".to_string(), "C2".to_string()];
        let named = |text: &str| -> Vec<(String, String, Range)> {
            restrictions(&read(text), &constants)
                .into_iter()
                .map(|r| (r.constant, r.form, r.range))
                .collect()
        };
        let one = |c: &str, f: &str, r| vec![(c.to_string(), f.to_string(), r)];
        assert_eq!(
            named("C1^2*exp(-t) + C2*exp(-2*t)"),
            one("C1", "C1^2", Range::NonNegative)
        );
        assert_eq!(
            named("(C1^2 + 1)*exp(-t) + C2*exp(-2*t)"),
            one("C1", "C1^2", Range::NonNegative)
        );
        assert_eq!(
            named("exp(C1)*exp(-t) + C2*exp(-2*t)"),
            one("C1", "exp(C1)", Range::Positive)
        );
        assert_eq!(
            named("abs(C1)*exp(-t) + C2*exp(-2*t)"),
            one("C1", "abs(C1)", Range::NonNegative)
        );
        assert_eq!(
            named("sin(C1)*exp(-t) + C2*exp(-2*t)"),
            one("C1", "sin(C1)", Range::UnitInterval)
        );
        assert_eq!(named("C1^2*exp(-t) + C2^2*exp(-2*t)").len(), 2);
        for none in [
            "C1^3*exp(-t) + C2*exp(-2*t)",
            "(C1 + C2)^2*exp(-t) + C2*exp(-2*t)",
            "exp(C1 - t) + C2*exp(-2*t)",
            "C1^2*exp(-t) + C1*exp(-2*t)",
            "C1^2*exp(-t) + exp(C1)*exp(-2*t)",
            "C1*exp(-t) + C2*exp(-2*t)",
        ] {
            assert!(
                !named(none).iter().any(|(c, ..)| c == "C1"),
                "{none}: {:?}",
                named(none)
            );
        }
    }
}
