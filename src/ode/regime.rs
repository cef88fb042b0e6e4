//! Deciding the damping regime on the discriminant b²/4 − a².
//!
//! Exact input is decided exactly (in Q(√d), see [`crate::symbolic::surd`]).
//! Input with decimals is a measurement: a discriminant within
//! [`BOUNDARY_TOLERANCE`] (relative to the larger of (b/2)² and |a²|) of zero
//! is called critically damped, with a note, because the decimal was most
//! likely typed for an exactly critical value (c = 14.142135623730951 for
//! c = 10√2). Coefficients with π or other transcendental constants are
//! decided in floating point with the same tolerance and a note.

use crate::symbolic::eval::eval_real;
use crate::symbolic::surd::Surd;
use crate::symbolic::Expr;
use std::cmp::Ordering;

/// Relative tolerance for calling inexact input critically damped.
pub const BOUNDARY_TOLERANCE: f64 = 1e-9;

/// The four kinds of motion.
#[derive(Clone, Copy, Debug, PartialEq, Eq, PartialOrd, Ord, serde::Serialize)]
#[serde(rename_all = "snake_case")]
pub enum Regime {
    /// b = 0: roots ±ia.
    Undamped,
    /// b²/4 < a²: complex roots −b/2 ± iω.
    Underdamped,
    /// b²/4 = a²: one double real root −b/2.
    CriticallyDamped,
    /// b²/4 > a²: two distinct real roots.
    Overdamped,
}

impl Regime {
    /// The name in prose: "critically damped".
    pub fn words(self) -> &'static str {
        match self {
            Regime::Undamped => "undamped",
            Regime::Underdamped => "underdamped",
            Regime::CriticallyDamped => "critically damped",
            Regime::Overdamped => "overdamped",
        }
    }

    /// The JSON name: "critically_damped".
    pub fn code(self) -> &'static str {
        match self {
            Regime::Undamped => "undamped",
            Regime::Underdamped => "underdamped",
            Regime::CriticallyDamped => "critically_damped",
            Regime::Overdamped => "overdamped",
        }
    }

    /// Reads a regime as a student may type it: any case, with spaces,
    /// hyphens or underscores, and the short forms `critical`, `no damping`.
    pub fn parse(text: &str) -> Option<Regime> {
        let key: String = text
            .trim()
            .to_lowercase()
            .chars()
            .filter(|c| c.is_alphanumeric())
            .collect();
        Some(match key.as_str() {
            "undamped" | "nodamping" | "notdamped" | "undamping" | "simpleharmonic" => {
                Regime::Undamped
            }
            "underdamped" | "underdamping" => Regime::Underdamped,
            "criticallydamped" | "critical" | "criticaldamping" | "criticallydamping"
            | "critically" => Regime::CriticallyDamped,
            "overdamped" | "overdamping" => Regime::Overdamped,
            _ => return None,
        })
    }
}

/// How the sign of the discriminant was decided.
#[derive(Clone, Debug, PartialEq)]
pub enum Decision {
    /// Exactly.
    Exact(Ordering),
    /// Within the tolerance of a boundary, or in floating point; the note
    /// says which.
    Approximate(Ordering, String),
    /// It depends on symbols.
    Depends,
}

/// Whether any number in `e` was typed as a decimal.
pub fn has_decimal(e: &Expr) -> bool {
    let mut found = false;
    e.visit(&mut |n| {
        if matches!(n, Expr::Num(x) if x.is_decimal()) {
            found = true;
        }
    });
    found
}

/// Decides the sign of `discriminant` = β² − a², given β² and a² for scale.
pub fn decide(discriminant: &Expr, beta_squared: &Expr, a2: &Expr) -> Decision {
    if !discriminant.is_constant() {
        return Decision::Depends;
    }
    let empty = Default::default();
    let value = eval_real(discriminant, &empty).unwrap_or(f64::NAN);
    let scale = eval_real(beta_squared, &empty)
        .unwrap_or(f64::NAN)
        .abs()
        .max(eval_real(a2, &empty).unwrap_or(f64::NAN).abs());
    let near_boundary = value.abs() <= BOUNDARY_TOLERANCE * scale;
    let exact = Surd::from_expr(discriminant);
    if (has_decimal(discriminant) || has_decimal(beta_squared) || has_decimal(a2))
        && near_boundary
        && exact.as_ref().map(|s| s.signum()) != Some(Ordering::Equal)
    {
        return Decision::Approximate(
            Ordering::Equal,
            format!(
                "b²/4 − a² ≈ {value:.3e} is within a relative {BOUNDARY_TOLERANCE:e} of zero; decimal input this close to the boundary is taken as critically damped"
            ),
        );
    }
    if let Some(surd) = exact {
        return Decision::Exact(surd.signum());
    }
    let sign = if near_boundary {
        Ordering::Equal
    } else {
        value.partial_cmp(&0.0).unwrap_or(Ordering::Equal)
    };
    Decision::Approximate(
        sign,
        format!("the discriminant b²/4 − a² ≈ {value:.6e} was decided in floating point"),
    )
}
