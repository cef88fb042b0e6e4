//! Square-root surds a + b√d (a, b rational, d a square-free integer > 1):
//! the field Q(√d), in which the roots of a characteristic equation with
//! rational (or one-surd) coefficients are exact.
//!
//! `(-20 ± √(400 − 200))/10` is `-2 ± √2`; `√200` is `10√2`; the sign of
//! a + b√d is decided exactly (compare a² with b²d), which is what lets the
//! damping regime be decided on the exact discriminant.

use super::expr::Expr;
use super::number::{Number, MAX_EXACT_BITS};
use std::cmp::Ordering;

/// a + b√d.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct Surd {
    /// Rational part.
    pub a: Number,
    /// Coefficient of the root.
    pub b: Number,
    /// Square-free radicand, an integer (1 when the value is rational). A
    /// `Number` rather than a `BigInt` so that the usual small radicands
    /// live in machine words: surd arithmetic runs for every constant of a
    /// solve, and a `BigInt` allocates on every copy.
    pub d: Number,
}

impl Surd {
    /// A rational number.
    pub fn rational(a: Number) -> Surd {
        Surd {
            a,
            b: Number::zero(),
            d: Number::one(),
        }
    }

    /// √r for a rational r ≥ 0 (`None` for r < 0).
    pub fn sqrt_of(r: &Number) -> Option<Surd> {
        let (c, d) = r.square_split()?;
        if d.is_one() || d.is_zero() {
            let value = if d.is_zero() { Number::zero() } else { c };
            return Some(Surd::rational(value));
        }
        Some(Surd {
            a: Number::zero(),
            b: c,
            d,
        })
    }

    /// Whether the value is rational.
    pub fn is_rational(&self) -> bool {
        self.b.is_zero() || self.d.is_one()
    }

    fn normalised(mut self) -> Surd {
        if self.b.is_zero() {
            self.d = Number::one();
        }
        if self.d.is_one() && !self.b.is_zero() {
            self.a = self.a.add(&self.b);
            self.b = Number::zero();
        }
        self
    }

    /// Whether every part is at most [`MAX_EXACT_BITS`] in size. Arithmetic
    /// on a larger surd gives `None`, as for different radicands, so that
    /// the cost of each operation is bounded (solve's coefficients may have
    /// a thousand digits, and a product of them twice as many).
    fn exact_sized(&self) -> bool {
        self.a.bits() <= MAX_EXACT_BITS
            && self.b.bits() <= MAX_EXACT_BITS
            && self.d.bits() <= MAX_EXACT_BITS
    }

    fn common_d(&self, other: &Surd) -> Option<Number> {
        if !(self.exact_sized() && other.exact_sized()) {
            return None;
        }
        match (self.is_rational(), other.is_rational()) {
            (true, true) => Some(Number::one()),
            (true, false) => Some(other.d.clone()),
            (false, true) => Some(self.d.clone()),
            (false, false) if self.d == other.d => Some(self.d.clone()),
            _ => None,
        }
    }

    /// Whether both are rationals with no part typed as a decimal: then the
    /// general formula for a sum reduces to rational arithmetic on `a`
    /// (their `b` parts are exact zeros, and no flag can come from them), so
    /// sums take that short cut with identical results. (Products have a
    /// wider one, [`Surd::mul`].)
    fn plain_rationals(&self, other: &Surd) -> bool {
        let plain = |s: &Surd| s.b.is_zero() && !s.a.is_decimal() && !s.b.is_decimal();
        plain(self) && plain(other) && self.exact_sized() && other.exact_sized()
    }

    /// Sum; `None` when the radicands differ (the result is not in one Q(√d))
    /// or a part is larger than [`MAX_EXACT_BITS`].
    pub fn add(&self, other: &Surd) -> Option<Surd> {
        if self.plain_rationals(other) {
            return Some(Surd::rational(self.a.add(&other.a)));
        }
        let d = self.common_d(other)?;
        Some(
            Surd {
                a: self.a.add(&other.a),
                b: self.b.add(&other.b),
                d,
            }
            .normalised(),
        )
    }

    /// Negation.
    pub fn neg(&self) -> Surd {
        Surd {
            a: self.a.neg(),
            b: self.b.neg(),
            d: self.d.clone(),
        }
    }

    /// Difference.
    pub fn sub(&self, other: &Surd) -> Option<Surd> {
        self.add(&other.neg())
    }

    /// Product; `None` as for [`Surd::add`].
    pub fn mul(&self, other: &Surd) -> Option<Surd> {
        // A surd times a plain rational r (two rationals among them), neither
        // with a decimal part:
        // (a + b√d)·r = ar + br√d. The general formula adds exact zeros
        // (b·0·d, a·0), which change neither a value nor a flag here.
        let plain = |s: &Surd| !s.a.is_decimal() && !s.b.is_decimal() && s.exact_sized();
        if plain(self) && plain(other) {
            let scaled = |s: &Surd, r: &Number| {
                Surd {
                    a: s.a.mul(r),
                    b: s.b.mul(r),
                    d: s.d.clone(),
                }
                .normalised()
            };
            if other.b.is_zero() {
                return Some(scaled(self, &other.a));
            }
            if self.b.is_zero() {
                return Some(scaled(other, &self.a));
            }
        }
        let d = self.common_d(other)?;
        // (a + b√d)(c + e√d) = ac + bed + (ae + bc)√d
        let a = self.a.mul(&other.a).add(&self.b.mul(&other.b).mul(&d));
        let b = self.a.mul(&other.b).add(&self.b.mul(&other.a));
        Some(Surd { a, b, d }.normalised())
    }

    /// Quotient, rationalising the denominator; `None` for division by zero,
    /// differing radicands or parts larger than [`MAX_EXACT_BITS`].
    pub fn div(&self, other: &Surd) -> Option<Surd> {
        if !(self.exact_sized() && other.exact_sized()) {
            return None;
        }
        // 1/(c + e√d) = (c − e√d)/(c² − e²d)
        let norm = other
            .a
            .mul(&other.a)
            .sub(&other.b.mul(&other.b).mul(&other.d));
        if norm.is_zero() {
            return None;
        }
        let conjugate = Surd {
            a: other.a.div(&norm)?,
            b: other.b.neg().div(&norm)?,
            d: other.d.clone(),
        };
        self.mul(&conjugate.normalised())
    }

    /// The exact sign.
    pub fn signum(&self) -> Ordering {
        let zero = Number::zero();
        let sa = self.a.cmp(&zero);
        let sb = self.b.cmp(&zero);
        if self.is_rational() {
            return sa;
        }
        match (sa, sb) {
            (Ordering::Equal, s) | (s, Ordering::Equal) => s,
            (x, y) if x == y => x,
            // Opposite signs: compare a² with b²d.
            (sa, _) => {
                let a2 = self.a.mul(&self.a);
                let b2d = self.b.mul(&self.b).mul(&self.d);
                match a2.cmp(&b2d) {
                    Ordering::Greater => sa,
                    Ordering::Less => sa.reverse(),
                    Ordering::Equal => Ordering::Equal,
                }
            }
        }
    }

    /// The nearest double.
    pub fn to_f64(&self) -> f64 {
        self.a.to_f64() + self.b.to_f64() * self.d.to_f64().sqrt()
    }

    /// √self when self is rational and non-negative.
    pub fn sqrt(&self) -> Option<Surd> {
        if self.is_rational() {
            Surd::sqrt_of(&self.a)
        } else {
            None
        }
    }

    /// The surd as an expression (`a + b*sqrt(d)`).
    pub fn to_expr(&self) -> Expr {
        let root = if self.is_rational() {
            Expr::int(0)
        } else {
            let d = Expr::Num(self.d.clone());
            if self.b.is_one() {
                Expr::sqrt(d)
            } else {
                Expr::mul(vec![Expr::Num(self.b.clone()), Expr::sqrt(d)])
            }
        };
        match (self.a.is_zero(), self.is_rational()) {
            (_, true) => Expr::Num(self.a.clone()),
            (true, false) => root,
            (false, false) => Expr::Add(vec![Expr::Num(self.a.clone()), root]),
        }
    }

    /// Converts an expression built of rationals, + − · /, integer powers and
    /// square roots of rationals into a surd, if it lies in one Q(√d).
    pub fn from_expr(e: &Expr) -> Option<Surd> {
        match e {
            Expr::Num(n) => Some(Surd::rational(n.clone())),
            // Sums start from their first operand rather than from 0: the
            // same parts with the same decimal flags, one operation fewer.
            Expr::Add(xs) => {
                let (first, rest) = xs.split_first()?;
                let mut acc = Surd::from_expr(first)?;
                for x in rest {
                    acc = acc.add(&Surd::from_expr(x)?)?;
                }
                Some(acc)
            }
            Expr::Mul(xs) => {
                // Products start from their first operand when it has no
                // decimal part. (1·x spreads a decimal flag of one part to
                // both, and keeps that as before.)
                let (first, rest) = xs.split_first()?;
                let first = Surd::from_expr(first)?;
                let mut acc = if first.a.is_decimal() || first.b.is_decimal() {
                    Surd::rational(Number::one()).mul(&first)?
                } else {
                    first
                };
                for x in rest {
                    acc = acc.mul(&Surd::from_expr(x)?)?;
                }
                Some(acc)
            }
            Expr::Pow(b, x) => {
                let exponent = x.as_num()?;
                if exponent.is_half() {
                    let base = Surd::from_expr(b)?;
                    return base.sqrt();
                }
                if exponent.is_minus_half() {
                    let base = Surd::from_expr(b)?;
                    return Surd::rational(Number::one()).div(&base.sqrt()?);
                }
                let n = exponent.to_i64()?;
                if n.abs() > 64 {
                    return None;
                }
                let base = Surd::from_expr(b)?;
                let mut acc = Surd::rational(Number::one());
                for _ in 0..n.abs() {
                    acc = acc.mul(&base)?;
                }
                if n < 0 {
                    acc = Surd::rational(Number::one()).div(&acc)?;
                }
                Some(acc)
            }
            _ => None,
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn roots_of_the_overdamped_example() {
        // (-20 ± √(400 − 200))/10 = -2 ± √2
        let root = Surd::sqrt_of(&Number::integer(200)).unwrap();
        let ten = Surd::rational(Number::integer(10));
        let s = Surd::rational(Number::integer(-20))
            .add(&root)
            .unwrap()
            .div(&ten)
            .unwrap();
        assert_eq!(s.a, Number::integer(-2));
        assert_eq!(s.b, Number::integer(1));
        assert_eq!(s.d, Number::integer(2));
    }

    #[test]
    fn arithmetic_past_the_exact_limit_is_refused() {
        // 10^2500 has 8,305 bits, past MAX_EXACT_BITS: no exact result, as
        // for different radicands, however many times it is multiplied.
        let huge = Surd::rational(Number::parse_literal("1e2500").unwrap());
        let two = Surd::sqrt_of(&Number::integer(2)).unwrap();
        assert_eq!(huge.mul(&two), None);
        assert_eq!(two.add(&huge), None);
        assert_eq!(two.div(&huge), None);
        // Within it, exact as ever: (10^1000)·√2.
        let big = Surd::rational(Number::parse_literal("1e1000").unwrap());
        let product = big.mul(&two).unwrap();
        assert_eq!(
            (product.b.digits(), product.d.clone()),
            (1001, Number::integer(2))
        );
        // A power of a large surd stops at the limit instead of growing.
        let e = Expr::pow(big.to_expr(), Expr::int(64));
        assert_eq!(Surd::from_expr(&e), None);
    }

    /// The short cut for plain rationals gives what the general formulas
    /// give (forced here by a zero `b` marked decimal, which takes the
    /// general route), and nothing is marked decimal that was not.
    #[test]
    fn plain_rationals_take_the_short_cut_with_the_same_result() {
        let values = [(3, 2), (-7, 5), (0, 1), (12, 1), (-1, 9)];
        for &(p, q) in &values {
            for &(r, s) in &values {
                let x = Surd::rational(Number::fraction(p, q).unwrap());
                let y = Surd::rational(Number::fraction(r, s).unwrap());
                let mut general = y.clone();
                general.b = Number::zero().with_decimal(true);
                for (short, long) in [
                    (x.add(&y).unwrap(), x.add(&general).unwrap()),
                    (x.mul(&y).unwrap(), x.mul(&general).unwrap()),
                ] {
                    assert_eq!(short.a, long.a, "{p}/{q} with {r}/{s}");
                    assert!(short.b.is_zero() && short.d.is_one());
                    assert!(!short.a.is_decimal());
                }
            }
        }
    }

    #[test]
    fn exact_sign() {
        // 3 - 2√2 > 0 (≈ 0.17), 1 - √2 < 0
        let s = Surd {
            a: Number::integer(3),
            b: Number::integer(-2),
            d: Number::integer(2),
        };
        assert_eq!(s.signum(), Ordering::Greater);
        let s = Surd {
            a: Number::integer(1),
            b: Number::integer(-1),
            d: Number::integer(2),
        };
        assert_eq!(s.signum(), Ordering::Less);
    }
}
