//! Deciding the damping regime on the discriminant b² − a² (the section's
//! b = c/(2m), a² = k/m).
//!
//! Exact input is decided exactly (in Q(√d), see [`crate::symbolic::surd`]).
//! Input with decimals is a measurement: a discriminant within
//! [`BOUNDARY_TOLERANCE`] (relative to the larger of b² and |a²|) of zero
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
    /// b² < a²: complex roots −b ± iα.
    Underdamped,
    /// b² = a²: one double real root −b.
    CriticallyDamped,
    /// b² > a²: two distinct real roots.
    Overdamped,
}

impl Regime {
    /// The four regimes, from no damping to the most.
    pub const ALL: [Regime; 4] = [
        Regime::Undamped,
        Regime::Underdamped,
        Regime::CriticallyDamped,
        Regime::Overdamped,
    ];

    /// The name in prose: "critically damped".
    pub const fn words(self) -> &'static str {
        match self {
            Regime::Undamped => "undamped",
            Regime::Underdamped => "underdamped",
            Regime::CriticallyDamped => "critically damped",
            Regime::Overdamped => "overdamped",
        }
    }

    /// The JSON name: "critically_damped".
    pub const fn code(self) -> &'static str {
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
        // The letters and digits, lowercased, in a buffer on the stack (a
        // regime answer is read per student): every name below is ASCII and
        // shorter than it, so a longer text or one with another letter names
        // none.
        let mut key = [0u8; 24];
        let mut len = 0;
        for lower in text.chars().flat_map(char::to_lowercase) {
            if !lower.is_alphanumeric() {
                continue;
            }
            if !lower.is_ascii() || len == key.len() {
                return None;
            }
            key[len] = lower as u8;
            len += 1;
        }
        Regime::named(std::str::from_utf8(&key[..len]).ok()?)
    }

    /// The regime a squeezed, lowercased word (`criticallydamped`) names.
    fn named(key: &str) -> Option<Regime> {
        Some(match key {
            // `dampened` is how the word is often said: the same regime.
            "undamped" | "nodamping" | "notdamped" | "undamping" | "simpleharmonic"
            | "undampened" => Regime::Undamped,
            "underdamped" | "underdamping" | "underdampened" => Regime::Underdamped,
            "criticallydamped" | "critical" | "criticaldamping" | "criticallydamping"
            | "critically" | "criticallydampened" => Regime::CriticallyDamped,
            "overdamped" | "overdamping" | "overdampened" => Regime::Overdamped,
            _ => return None,
        })
    }
}

/// How the sign of the discriminant b² − a² was decided.
#[derive(Clone, Debug, PartialEq)]
pub enum Decision {
    /// Exactly.
    Exact(Ordering),
    /// Decimal input within [`BOUNDARY_TOLERANCE`] of zero: taken as zero
    /// (critically damped). `exact` is the sign of the numbers as typed,
    /// when it could be decided exactly.
    NearBoundary {
        /// b² − a² in floating point.
        value: f64,
        /// Its exact sign, when known.
        exact: Option<Ordering>,
    },
    /// In floating point (π or other transcendental numbers in the
    /// coefficients), with the same tolerance at the boundary.
    FloatingPoint {
        /// The sign taken.
        sign: Ordering,
        /// b² − a² in floating point.
        value: f64,
    },
    /// It depends on symbols.
    Depends,
}

impl Decision {
    /// The sign taken, when decided.
    pub fn sign(&self) -> Option<Ordering> {
        match self {
            Decision::Exact(s) | Decision::FloatingPoint { sign: s, .. } => Some(*s),
            Decision::NearBoundary { .. } => Some(Ordering::Equal),
            Decision::Depends => None,
        }
    }

    /// The regimes a student may name for a damped oscillator decided this
    /// way: the decided one, and for decimal input at the boundary also the
    /// regime of the numbers exactly as typed (c = 14.14213563 with m = 5,
    /// k = 10 is critically damped to the input's precision and, exactly,
    /// overdamped by a hair).
    pub fn accepted(&self, decided: Regime) -> Vec<Regime> {
        let mut out = vec![decided];
        if let Decision::NearBoundary {
            exact: Some(sign @ (Ordering::Less | Ordering::Greater)),
            ..
        } = self
        {
            out.push(if *sign == Ordering::Less {
                Regime::Underdamped
            } else {
                Regime::Overdamped
            });
        }
        out
    }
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

/// Decides the sign of `discriminant` = b² − a², given b² and a² for scale.
pub fn decide(discriminant: &Expr, b_squared: &Expr, a2: &Expr) -> Decision {
    if !discriminant.is_constant() {
        return Decision::Depends;
    }
    let empty = Default::default();
    let value = eval_real(discriminant, &empty).unwrap_or(f64::NAN);
    let scale = eval_real(b_squared, &empty)
        .unwrap_or(f64::NAN)
        .abs()
        .max(eval_real(a2, &empty).unwrap_or(f64::NAN).abs());
    // Only where b² − a² and its scale are finite doubles: when b² overflows
    // (b > 1.3e154, `x'' + 1e155x' + x = 0`) both are ∞ and the test would
    // call the most overdamped motion critical. The exact sign decides then.
    let near_boundary =
        value.is_finite() && scale.is_finite() && value.abs() <= BOUNDARY_TOLERANCE * scale;
    let exact = Surd::from_expr(discriminant).map(|s| s.signum());
    if (has_decimal(discriminant) || has_decimal(b_squared) || has_decimal(a2))
        && near_boundary
        && exact != Some(Ordering::Equal)
    {
        return Decision::NearBoundary { value, exact };
    }
    if let Some(sign) = exact {
        return Decision::Exact(sign);
    }
    let sign = if near_boundary {
        Ordering::Equal
    } else {
        value.partial_cmp(&0.0).unwrap_or(Ordering::Equal)
    };
    Decision::FloatingPoint { sign, value }
}

#[cfg(test)]
mod tests {
    use super::Regime;
    use proptest::prelude::*;

    /// The reading as first written: lowercase the whole text, keep its
    /// letters and digits, and look the word up.
    fn by_lowercased_copy(text: &str) -> Option<Regime> {
        let key: String = text
            .trim()
            .to_lowercase()
            .chars()
            .filter(|c| c.is_alphanumeric())
            .collect();
        Regime::named(&key)
    }

    #[test]
    fn names_read_through_case_spaces_dashes_and_other_signs() {
        for (text, regime) in [
            ("Critically-Damped", Some(Regime::CriticallyDamped)),
            ("  under–damped ", Some(Regime::Underdamped)),
            ("OVER DAMPED.", Some(Regime::Overdamped)),
            ("no damping", Some(Regime::Undamped)),
            ("undampéd", None),
            ("overdamped overdamped overdamped", None),
            // The Kelvin sign lowercases to an ASCII k; no name has one.
            ("\u{212A}", None),
            ("", None),
        ] {
            assert_eq!(Regime::parse(text), regime, "{text:?}");
        }
    }

    proptest! {
        /// The stack reading reads every text as the lowercased copy does.
        #[test]
        fn the_stack_reading_is_the_lowercased_copys(
            text in "[ \\-_.A-Za-z0-9éİ\u{212A}–²]{0,30}"
        ) {
            prop_assert_eq!(Regime::parse(&text), by_lowercased_copy(&text));
        }
    }
}
