//! Pendulum periods: the small-angle approximation and the exact period (Problem 2 of
//! Section 8.5).
//!
//! A pendulum of length l released from rest at angle α swings with period
//!
//! ```text
//! T = 4 √(l/g) K(k),   k = sin(α/2),   0 < |α| < π,
//! ```
//!
//! where K is the complete elliptic integral of the first kind. For small α, K(k) → π/2 and T
//! tends to the small-angle period 2π√(l/g) (8.5.19) of the linearised equation (8.5.12).
//!
//! # Example
//!
//! ```
//! use oscillate::numeric::period::{exact_period, small_angle_period};
//!
//! let small = small_angle_period(0.5, 9.8);
//! let exact = exact_period(0.5, 9.8, std::f64::consts::FRAC_PI_4).unwrap();
//! assert!(exact > small); // a wider swing takes longer
//! assert!((exact / small - 1.0 - 0.03997).abs() < 1e-4);
//! ```

use std::f64::consts::{PI, TAU};

/// Why a period could not be computed.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum PeriodError {
    /// The rod length is zero, negative or not a finite number.
    #[error("the length must be a finite positive number, got {length}; give the rod length (e.g. 0.5 for 50 cm)")]
    InvalidLength {
        /// The length that was given.
        length: f64,
    },
    /// The gravitational acceleration is zero, negative or not a finite number.
    #[error("g must be a finite positive number, got {g}; use e.g. 9.8 (m/s²) or 32.17 (ft/s²)")]
    InvalidGravity {
        /// The value of g that was given.
        g: f64,
    },
    /// The release angle is NaN or infinite.
    #[error("the amplitude must be a finite angle in radians, got {amplitude}")]
    NonFiniteAmplitude {
        /// The amplitude that was given.
        amplitude: f64,
    },
    /// The release angle is past the upright position, where the motion is not a swing
    /// from α: |α| > π is the same position as |α| − 2π. (No double is π itself: see
    /// [`exact_period`].)
    #[error("the amplitude {amplitude} rad is more than π in size, past upright, so the pendulum has no period from it; use an angle with |α| < π (reduce larger angles by 2π first)")]
    AmplitudeTooLarge {
        /// The amplitude that was given.
        amplitude: f64,
    },
    /// l/g is so large or so small that the period does not fit in an `f64`.
    #[error(
        "the period for length {length} and g {g} is outside the range of f64; rescale the units"
    )]
    OutOfRange {
        /// The length that was given.
        length: f64,
        /// The value of g that was given.
        g: f64,
    },
    /// The elliptic integral routine reported a failure (not expected for valid input).
    #[error("the elliptic integral K failed for amplitude {amplitude}: {reason}")]
    EllipticIntegral {
        /// The amplitude that was given.
        amplitude: f64,
        /// The message of the `ellip` crate.
        reason: &'static str,
    },
}

/// The small-angle period T = 2π√(l/g) (8.5.19) of a pendulum of length `length` under
/// gravity `g`, the period of the linearised equation x'' = −(g/l) x (8.5.12), which is also
/// the period of the mass–spring system with m/k in place of l/g.
///
/// It is independent of the amplitude: that is the approximation sin x ≈ x at work.
/// Returns NaN unless both arguments are finite and positive; use [`exact_period`] with
/// amplitude 0 for a checked value.
pub fn small_angle_period(length: f64, g: f64) -> f64 {
    if !(valid_positive(length) && valid_positive(g)) {
        return f64::NAN;
    }
    TAU * sqrt_ratio(length, g)
}

/// The exact period T = 4√(l/g)·K(sin(α/2)) of a pendulum released from rest at
/// `amplitude` α radians.
///
/// The period is even in α, so a negative amplitude uses |α|; α = 0 gives the small-angle
/// period exactly. The relative error is about 1e-15 (a few units in the last place) for
/// every 0 < |α| < π, including α within 1e-15 of π where K grows like ln(8/(π − α)).
///
/// # Errors
///
/// [`PeriodError::InvalidLength`] / [`PeriodError::InvalidGravity`] unless l and g are
/// finite and positive, [`PeriodError::NonFiniteAmplitude`] for NaN or ±∞,
/// [`PeriodError::AmplitudeTooLarge`] for |α| > π (every double above `PI`; `PI` itself,
/// 1.2e-16 below π, has a period like any angle below π), and [`PeriodError::OutOfRange`] if the
/// result overflows or underflows.
pub fn exact_period(length: f64, g: f64, amplitude: f64) -> Result<f64, PeriodError> {
    check_inputs(length, g, amplitude)?;
    let alpha = amplitude.abs();
    let scale = sqrt_ratio(length, g);
    let k = if alpha == 0.0 {
        // K(0) = π/2, so this is the small-angle period; returning it directly keeps
        // `exact_period(l, g, 0.0) == small_angle_period(l, g)` bit for bit.
        PI / 2.0
    } else {
        // ellip's `ellipk` takes the parameter m = k² = sin²(α/2). Near α = π, forming
        // m in f64 and handing it over means K is evaluated at 1 − m, which has lost
        // most of its digits to cancellation (at α = π − 1e-6 only ~4 digits of 1 − m
        // survive). Bulirsch's cel1 takes the complementary modulus kc = √(1 − m) =
        // cos(α/2) instead, and cos(α/2) is computed to full relative precision even as
        // α/2 → π/2 because the argument reduction in `cos` uses π to far more digits
        // than f64 holds. cel1 is the arithmetic–geometric mean K = π / (2 AGM(1, kc)),
        // which is accurate over the whole range, so it is used for every α.
        ellip::cel1(cos_half(alpha))
            .map_err(|reason| PeriodError::EllipticIntegral { amplitude, reason })?
    };
    let period = 4.0 * scale * k;
    if period.is_normal() {
        Ok(period)
    } else {
        Err(PeriodError::OutOfRange { length, g })
    }
}

/// The small-angle and exact periods side by side (Problem 2(a) of Section 8.5).
#[derive(Debug, Clone, serde::Serialize)]
pub struct PeriodReport {
    /// Rod length l.
    pub length: f64,
    /// Gravitational acceleration g.
    pub g: f64,
    /// Release angle α in radians, as given (its sign is kept; the periods use |α|).
    pub amplitude: f64,
    /// The small-angle period 2π√(l/g).
    pub small_angle: f64,
    /// The exact period 4√(l/g)·K(sin(α/2)).
    pub exact: f64,
    /// (exact − small_angle) / small_angle, the relative error of the approximation; it is
    /// never negative since K(k) ≥ π/2.
    pub relative_difference: f64,
}

/// Computes both periods for one pendulum and how far apart they are.
///
/// # Errors
///
/// The same as [`exact_period`].
pub fn period_report(length: f64, g: f64, amplitude: f64) -> Result<PeriodReport, PeriodError> {
    let exact = exact_period(length, g, amplitude)?;
    let small_angle = small_angle_period(length, g);
    // exact/small − 1 = K/(π/2) − 1 would be the same in exact arithmetic; computing it from
    // the two reported numbers keeps the report self-consistent for a reader who checks it.
    let relative_difference = (exact - small_angle) / small_angle;
    Ok(PeriodReport {
        length,
        g,
        amplitude,
        small_angle,
        exact,
        relative_difference,
    })
}

/// Validates the arguments of [`exact_period`].
fn check_inputs(length: f64, g: f64, amplitude: f64) -> Result<(), PeriodError> {
    if !valid_positive(length) {
        return Err(PeriodError::InvalidLength { length });
    }
    if !valid_positive(g) {
        return Err(PeriodError::InvalidGravity { g });
    }
    if !amplitude.is_finite() {
        return Err(PeriodError::NonFiniteAmplitude { amplitude });
    }
    // `PI` is the f64 just below π, an angle 1.2e-16 rad short of upright with a long,
    // finite period, which is computed like any other: every double up to it is strictly
    // below π. Telling the symbol π (upright, no period) from a number that rounds to
    // `PI` needs the text as typed, so it is the caller's to refuse (the CLI's
    // `release_angle` does). Every double above `PI` is above π.
    if amplitude.abs() > PI {
        return Err(PeriodError::AmplitudeTooLarge { amplitude });
    }
    Ok(())
}

/// True for a finite, strictly positive number.
fn valid_positive(value: f64) -> bool {
    value.is_finite() && value > 0.0
}

/// √(l/g), accurate to about one ulp.
///
/// Dividing first and taking one square root rounds twice, and the square root halves the
/// first error, so this is the accurate form; when l/g itself overflows or underflows
/// (l and g of wildly different magnitude) the slower √l/√g still gives a representable
/// answer.
fn sqrt_ratio(length: f64, g: f64) -> f64 {
    let ratio = length / g;
    if ratio.is_normal() {
        ratio.sqrt()
    } else {
        length.sqrt() / g.sqrt()
    }
}

/// cos(α/2) for 0 < α < π: the complementary modulus kc of the period integral.
fn cos_half(alpha: f64) -> f64 {
    // α/2 is exact (a power-of-two scaling), so the only rounding is in `cos` itself.
    (alpha / 2.0).cos()
}
