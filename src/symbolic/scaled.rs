//! Extended-range real numbers: `m · e^s`.
//!
//! Right answers to stiff problems contain products such as
//! `exp(-5000t)·cosh(5000t)`, whose factors overflow a double at t = 1 while
//! the product is 0.5. Evaluating with a separate natural-log scale `s`
//! keeps such intermediates finite: `exp(u)` is just `1·e^u`, `cosh(u)` for
//! large |u| is `(1 + e^(−2|u|))/2 · e^|u|`, and a product adds scales. Only
//! the final value (or an argument of sin, cos, …) is converted to a double,
//! and a value that really is too large becomes ±∞ only then.

/// A real number `m · e^s` with a double mantissa and a double log-scale.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Scaled {
    /// The mantissa.
    pub m: f64,
    /// The natural-log scale.
    pub s: f64,
}

/// Mantissas beyond this (or below its inverse) are renormalised into the
/// scale so that products of many factors cannot overflow the mantissa.
const RENORMALISE_ABOVE: f64 = 1e150;

impl Scaled {
    /// An ordinary double.
    #[inline]
    pub fn new(v: f64) -> Scaled {
        Scaled { m: v, s: 0.0 }
    }

    /// e^u.
    #[inline]
    pub fn exp(u: f64) -> Scaled {
        if u.is_nan() {
            return Scaled::new(f64::NAN);
        }
        Scaled { m: 1.0, s: u }
    }

    /// The value as a double (overflowing to ±∞, underflowing to 0).
    #[inline]
    pub fn to_f64(self) -> f64 {
        if self.s == 0.0 {
            self.m
        } else if self.m == 0.0 {
            // 0·e^s is 0 for any finite scale (and for s = −∞); with s = +∞
            // or NaN it is 0·∞, which is undefined.
            if self.s.is_nan() || self.s == f64::INFINITY {
                f64::NAN
            } else {
                0.0
            }
        } else {
            self.m * self.s.exp()
        }
    }

    /// log10 of |value| when the value is a finite number too large for a
    /// double (`e^1000` is m = 1, s = 1000: about 1.97×10^434), else `None`
    /// (a double, a true infinity, or undefined).
    pub fn log10_beyond_double(self) -> Option<f64> {
        if !self.to_f64().is_infinite() {
            return None;
        }
        if !(self.m.is_finite() && self.m != 0.0 && self.s.is_finite()) {
            return None;
        }
        Some((self.m.abs().ln() + self.s) / std::f64::consts::LN_10).filter(|l| l.is_finite())
    }

    #[inline]
    fn renormalise(self) -> Scaled {
        let a = self.m.abs();
        if a > RENORMALISE_ABOVE || (a < 1.0 / RENORMALISE_ABOVE && a != 0.0) {
            if !a.is_finite() {
                return self;
            }
            let l = a.ln();
            Scaled {
                m: self.m.signum(),
                s: self.s + l,
            }
        } else {
            self
        }
    }

    /// `self + other`.
    #[inline]
    // A named constructor used across the crate, not an operator overload.
    #[allow(clippy::should_implement_trait)]
    pub fn add(self, other: Scaled) -> Scaled {
        if self.s == other.s {
            return Scaled {
                m: self.m + other.m,
                s: self.s,
            }
            .renormalise();
        }
        if self.m == 0.0 {
            return other;
        }
        if other.m == 0.0 {
            return self;
        }
        let (big, small) = if self.s > other.s {
            (self, other)
        } else {
            (other, self)
        };
        if !big.s.is_finite() {
            // One side is ±∞-scaled: the sum is that side, unless both are
            // infinite with opposite signs (then it is undefined).
            if small.s == big.s {
                return Scaled::new(big.m + small.m).mul(Scaled::exp(big.s));
            }
            return big;
        }
        let m = big.m + small.m * (small.s - big.s).exp();
        Scaled { m, s: big.s }.renormalise()
    }

    /// `self · other`.
    #[inline]
    // A named constructor used across the crate, not an operator overload.
    #[allow(clippy::should_implement_trait)]
    pub fn mul(self, other: Scaled) -> Scaled {
        // 0 times anything finite (however large its scale) is 0; 0 times a
        // true infinity (an infinite mantissa or scale) is undefined.
        let infinite = |v: Scaled| v.m.is_infinite() || v.s == f64::INFINITY;
        if (self.m == 0.0 && infinite(other)) || (other.m == 0.0 && infinite(self)) {
            return Scaled::new(f64::NAN);
        }
        if (self.m == 0.0 && other.s.is_finite()) || (other.m == 0.0 && self.s.is_finite()) {
            return Scaled::new(self.m * other.m);
        }
        Scaled {
            m: self.m * other.m,
            s: self.s + other.s,
        }
        .renormalise()
    }

    /// `−self`.
    #[inline]
    // A named constructor used across the crate, not an operator overload.
    #[allow(clippy::should_implement_trait)]
    pub fn neg(self) -> Scaled {
        Scaled {
            m: -self.m,
            s: self.s,
        }
    }

    /// `1/self`.
    #[inline]
    pub fn recip(self) -> Scaled {
        Scaled {
            m: 1.0 / self.m,
            s: -self.s,
        }
        .renormalise()
    }

    /// `self^n` for an integer n.
    #[inline]
    pub fn powi(self, n: i32) -> Scaled {
        // An undefined base stays undefined, even to the power 0 (f64 says
        // NaN⁰ = 1, which made `ln(t)^0` defined at t < 0).
        if self.m.is_nan() || self.s.is_nan() {
            return Scaled::new(f64::NAN);
        }
        if self.s == 0.0 {
            let v = self.m.powi(n);
            if v.is_finite() && v != 0.0 || self.m == 0.0 || !self.m.is_finite() {
                return Scaled::new(v);
            }
        }
        if self.m == 0.0 {
            return Scaled::new(0f64.powi(n));
        }
        // Raise the mantissa directly when that stays in range: going
        // through ln and exp (below) loses about 1e-13 relative, which made
        // the tree evaluator's `sinh(t)^-1` differ from the compiled `Recip`.
        let direct = self.m.powi(n);
        if direct.is_finite() && direct != 0.0 && self.s.is_finite() {
            return Scaled {
                m: direct,
                s: f64::from(n) * self.s,
            }
            .renormalise();
        }
        let sign = if self.m < 0.0 && n % 2 != 0 {
            -1.0
        } else {
            1.0
        };
        Scaled {
            m: sign,
            s: f64::from(n) * (self.m.abs().ln() + self.s),
        }
    }

    /// `self^y` for a real exponent (NaN for a negative base and a
    /// non-integer exponent: the real power is undefined there).
    #[inline]
    pub fn powf(self, y: f64) -> Scaled {
        // Undefined in, undefined out (f64 says 1^NaN = 1).
        if y.is_nan() || self.m.is_nan() || self.s.is_nan() {
            return Scaled::new(f64::NAN);
        }
        if y.fract() == 0.0 && y.abs() < 2_147_483_647.0 {
            return self.powi(y as i32);
        }
        if self.m < 0.0 {
            return Scaled::new(f64::NAN);
        }
        if self.m == 0.0 {
            return Scaled::new(0f64.powf(y));
        }
        if self.s == 0.0 {
            let v = self.m.powf(y);
            if v.is_finite() && v != 0.0 {
                return Scaled::new(v);
            }
        }
        Scaled {
            m: 1.0,
            s: y * (self.m.ln() + self.s),
        }
    }

    /// `√self`.
    #[inline]
    pub fn sqrt(self) -> Scaled {
        if self.s == 0.0 {
            return Scaled::new(self.m.sqrt());
        }
        if self.m < 0.0 {
            return Scaled::new(f64::NAN);
        }
        Scaled {
            m: self.m.sqrt(),
            s: self.s / 2.0,
        }
    }

    /// ln(self) (NaN for negative values, −∞ at 0).
    #[inline]
    pub fn ln(self) -> Scaled {
        Scaled::new(self.m.ln() + self.s)
    }

    /// cosh, extended beyond the double range.
    #[inline]
    pub fn cosh(u: f64) -> Scaled {
        let a = u.abs();
        if a < 700.0 {
            Scaled::new(u.cosh())
        } else {
            Scaled {
                m: 0.5 * (1.0 + (-2.0 * a).exp()),
                s: a,
            }
        }
    }

    /// sinh, extended beyond the double range.
    #[inline]
    pub fn sinh(u: f64) -> Scaled {
        let a = u.abs();
        if a < 700.0 {
            Scaled::new(u.sinh())
        } else {
            Scaled {
                m: u.signum() * 0.5 * (1.0 - (-2.0 * a).exp()),
                s: a,
            }
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn stiff_product_stays_finite() {
        let t = 1.0;
        let v = Scaled::exp(-5000.0 * t).mul(Scaled::cosh(5000.0 * t));
        assert!((v.to_f64() - 0.5).abs() < 1e-15);
    }

    #[test]
    fn really_infinite_is_infinite() {
        let v = Scaled::exp(1e6);
        assert_eq!(v.to_f64(), f64::INFINITY);
    }
}
