//! Exact numbers: arbitrary-precision rationals that remember whether they
//! were typed as decimals.
//!
//! Every number a person types is read exactly (`0.1` is 1/10, not the
//! nearest double). A decimal is still a *measurement* in spirit, so the
//! number keeps a flag: printers show it as a decimal again, and decisions
//! that sit exactly on a boundary (c² = 4mk) treat decimal input with a
//! documented tolerance instead of demanding exact equality.

use num_bigint::{BigInt, Sign};
use num_integer::Integer;
use num_rational::BigRational;
use num_traits::{One, Signed, ToPrimitive, Zero};
use std::cmp::Ordering;
use std::hash::{Hash, Hasher};

/// Largest exponent for which `p^n` is computed exactly; beyond it a power is
/// left symbolic and evaluated in floating point (with an extended exponent).
pub const MAX_EXACT_EXPONENT: u32 = 1024;
/// Largest size, in bits, of an exact result of a power or of the checked
/// operations ([`Number::checked_add`], [`Number::checked_mul`],
/// [`Number::checked_div`]) the simplifier folds numbers with; beyond it the
/// expression is left unfolded and evaluated in extended-range floating point.
/// This bounds memory and time for inputs such as `9^9^9` or `1e999` typed
/// 1,000 times in one product: 8,192 bits is about 2,466 digits, and one
/// operation at the limit costs about 65,000 word operations (see
/// [`Number::work`]).
pub const MAX_EXACT_BITS: u64 = 8192;
// `Number::checked` skips the bound for two machine-word operands (at most
// 128 bits unreduced).
const _: () = assert!(MAX_EXACT_BITS >= 128);

/// An arithmetic operation whose size and cost are bounded (see
/// [`Number::checked`] and [`Number::work`]).
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Arith {
    /// `+`.
    Add,
    /// `·`.
    Mul,
    /// `/`.
    Div,
}

/// An exact rational number with a hint for how to print it.
///
/// Values that fit are held as a reduced `i64` fraction and computed with
/// 128-bit intermediates; only results that do not fit become big rationals.
/// The representation is canonical (a value that fits is always held small),
/// so equality, order and hashing can look at it directly.
#[derive(Clone, Debug)]
pub struct Number {
    value: Value,
    decimal: bool,
}

#[derive(Clone, Debug, PartialEq, Eq, Hash)]
enum Value {
    /// n/d, reduced, d > 0.
    Small(i64, i64),
    /// A value that does not fit `Small`, boxed: a `Number` is then 32
    /// bytes rather than 80, and so is every copy of one (expression trees
    /// hold numbers inline, and a solve copies its trees often; the big
    /// form is rare).
    Big(Box<BigRational>),
}

impl Value {
    fn big(&self) -> BigRational {
        match self {
            Value::Small(n, d) => BigRational::new_raw(BigInt::from(*n), BigInt::from(*d)),
            Value::Big(r) => (**r).clone(),
        }
    }

    /// The numerator and the denominator.
    fn parts(&self) -> (BigInt, BigInt) {
        match self {
            Value::Small(n, d) => (BigInt::from(*n), BigInt::from(*d)),
            Value::Big(r) => (r.numer().clone(), r.denom().clone()),
        }
    }

    /// The canonical form of n/d (d ≠ 0), reduced by [`gcd_big`].
    fn reduced(n: BigInt, d: BigInt) -> Value {
        let (n, d) = if d.is_negative() { (-n, -d) } else { (n, d) };
        let g = gcd_big(&n, &d);
        let (n, d) = if g.is_one() { (n, d) } else { (n / &g, d / &g) };
        Value::from_big(BigRational::new_raw(n, d))
    }

    /// The canonical form of a big rational.
    fn from_big(r: BigRational) -> Value {
        match (r.numer().to_i64(), r.denom().to_i64()) {
            (Some(n), Some(d)) => Value::Small(n, d),
            _ => Value::Big(Box::new(r)),
        }
    }

    /// The canonical form of n/d computed in 128 bits (d ≠ 0).
    fn from_i128(mut n: i128, mut d: i128) -> Value {
        // Most results fit machine words: reduce them with word-sized gcd
        // and division (128-bit division is a library call, ~10× slower).
        // Assumes d ≠ 0; i64::MIN is left to the general path, whose
        // negation cannot overflow.
        if let (Ok(n), Ok(d)) = (i64::try_from(n), i64::try_from(d)) {
            if n != i64::MIN && d != i64::MIN {
                // An integer is already reduced (most results in a solve).
                if d == 1 {
                    return Value::Small(n, 1);
                }
                let (n, d) = if d < 0 { (-n, -d) } else { (n, d) };
                let g = gcd_u64(n.unsigned_abs(), d as u64) as i64;
                return if g > 1 {
                    Value::Small(n / g, d / g)
                } else {
                    Value::Small(n, d)
                };
            }
        }
        if d < 0 {
            n = -n;
            d = -d;
        }
        let g = gcd_i128(n, d);
        if g > 1 {
            n /= g;
            d /= g;
        }
        match (i64::try_from(n), i64::try_from(d)) {
            (Ok(n), Ok(d)) => Value::Small(n, d),
            _ => Value::Big(Box::new(BigRational::new_raw(
                BigInt::from(n),
                BigInt::from(d),
            ))),
        }
    }
}

/// gcd(a, b) of big integers: Euclid's division steps while one operand is
/// more than a word longer than the other (each costs about the product of
/// their sizes and leaves a remainder shorter than the smaller), then the
/// binary gcd on operands of similar size. The binary gcd alone, which
/// `BigRational` uses, takes one pass over the words per bit of the larger
/// operand: reducing k/10⁴⁰⁰⁰ took ~13,000 passes where one division does.
fn gcd_big(a: &BigInt, b: &BigInt) -> BigInt {
    let (mut x, mut y) = (a.magnitude().clone(), b.magnitude().clone());
    if x < y {
        std::mem::swap(&mut x, &mut y);
    }
    while !y.is_zero() && x.bits() > y.bits() + 64 {
        let r = &x % &y;
        x = std::mem::replace(&mut y, r);
    }
    if y.is_zero() {
        return BigInt::from(x);
    }
    BigInt::from(x.gcd(&y))
}

fn gcd_i128(a: i128, b: i128) -> i128 {
    let (a, b) = (a.unsigned_abs(), b.unsigned_abs());
    if b == 1 || a == 1 {
        return 1;
    }
    match (u64::try_from(a), u64::try_from(b)) {
        (Ok(a), Ok(b)) => i128::from(gcd_u64(a, b)),
        _ => {
            let (mut a, mut b) = (a, b);
            while b != 0 {
                let r = a % b;
                a = b;
                b = r;
            }
            a as i128
        }
    }
}

/// Stein's binary gcd.
fn gcd_u64(mut a: u64, mut b: u64) -> u64 {
    if a == 0 {
        return b;
    }
    if b == 0 {
        return a;
    }
    let shift = (a | b).trailing_zeros();
    a >>= a.trailing_zeros();
    loop {
        b >>= b.trailing_zeros();
        if a > b {
            std::mem::swap(&mut a, &mut b);
        }
        b -= a;
        if b == 0 {
            return a << shift;
        }
    }
}

impl PartialEq for Number {
    fn eq(&self, other: &Self) -> bool {
        self.value == other.value
    }
}
impl Eq for Number {}
impl PartialOrd for Number {
    fn partial_cmp(&self, other: &Self) -> Option<Ordering> {
        Some(self.cmp(other))
    }
}
impl Ord for Number {
    fn cmp(&self, other: &Self) -> Ordering {
        match (&self.value, &other.value) {
            (Value::Small(a, b), Value::Small(c, d)) => {
                (i128::from(*a) * i128::from(*d)).cmp(&(i128::from(*c) * i128::from(*b)))
            }
            (x, y) => x.big().cmp(&y.big()),
        }
    }
}
impl Hash for Number {
    fn hash<H: Hasher>(&self, state: &mut H) {
        self.value.hash(state);
    }
}

impl From<i64> for Number {
    fn from(n: i64) -> Self {
        Number::integer(n)
    }
}

impl Number {
    /// The integer `n`.
    pub fn integer(n: i64) -> Self {
        Number {
            value: Value::Small(n, 1),
            decimal: false,
        }
    }

    /// The fraction `p/q`; `None` when `q` is zero.
    pub fn fraction(p: i64, q: i64) -> Option<Self> {
        if q == 0 {
            return None;
        }
        Some(Number {
            value: Value::from_i128(i128::from(p), i128::from(q)),
            decimal: false,
        })
    }

    /// Wraps an exact rational.
    pub fn from_rational(value: BigRational) -> Self {
        Number {
            value: Value::from_big(value),
            decimal: false,
        }
    }

    /// Reads a numeric literal of the grammar (`42`, `1.5`, `.5`, `2.5E-2`)
    /// exactly. Returns `None` for text that is not such a literal or whose
    /// decimal exponent is absurdly large (more than 4,000 digits).
    pub fn parse_literal(text: &str) -> Option<Self> {
        let (mantissa, exponent) = match text.find(['e', 'E']) {
            Some(i) => (&text[..i], text[i + 1..].parse::<i64>().ok()?),
            None => (text, 0),
        };
        let (int_part, frac_part) = match mantissa.find('.') {
            Some(i) => (&mantissa[..i], &mantissa[i + 1..]),
            None => (mantissa, ""),
        };
        if int_part.is_empty() && frac_part.is_empty() {
            return None;
        }
        let digits = format!("{int_part}{frac_part}");
        if !digits.bytes().all(|b| b.is_ascii_digit()) {
            return None;
        }
        // Checked and unsigned: an exponent near i64::MIN must not wrap
        // (`1e-9223372036854775808` once read as 1, and
        // `1.5e-9223372036854775807` as 15, because `scale.abs()` overflowed).
        let scale = exponent.checked_sub(i64::try_from(frac_part.len()).ok()?)?;
        let magnitude = scale.unsigned_abs();
        if magnitude > 4000 {
            return None;
        }
        let decimal = text.contains(['.', 'e', 'E']);
        // The common case, a short literal, without big integers.
        if let (Ok(m), true) = (digits.parse::<i64>(), magnitude <= 18) {
            // magnitude ≤ 18, so the conversion and 10^magnitude cannot fail.
            let ten = 10i128.pow(u32::try_from(magnitude).ok()?);
            let value = if scale >= 0 {
                Value::from_i128(i128::from(m) * ten, 1)
            } else {
                Value::from_i128(i128::from(m), ten)
            };
            return Some(Number { value, decimal });
        }
        let mantissa = digits.parse::<BigInt>().ok()?;
        let k = usize::try_from(magnitude).ok()?;
        let value = if scale >= 0 {
            BigRational::from_integer(mantissa * num_traits::pow(BigInt::from(10), k))
        } else if mantissa.is_zero() {
            BigRational::zero()
        } else {
            // m/10^k is reduced by the 2s and 5s m shares with 10^k, its only
            // prime factors. (`BigRational::new` reduces by a binary gcd,
            // one pass over the words per bit: 900 literals `1e-4000` took
            // a quarter of a second to read.)
            let twos = mantissa.trailing_zeros().unwrap_or(0).min(magnitude);
            let mut m = mantissa >> twos;
            let mut fives = 0;
            while fives < magnitude && (&m % 5u32).is_zero() {
                m /= 5u32;
                fives += 1;
            }
            let power = |base: u32, exponent: u64| -> Option<BigInt> {
                Some(num_traits::pow(
                    BigInt::from(base),
                    usize::try_from(exponent).ok()?,
                ))
            };
            let denominator = power(2, magnitude - twos)? * power(5, magnitude - fives)?;
            BigRational::new_raw(m, denominator)
        };
        Some(Number {
            value: Value::from_big(value),
            decimal,
        })
    }

    /// The exact value.
    pub fn value(&self) -> BigRational {
        self.value.big()
    }

    /// The numerator's magnitude and the denominator as decimal strings
    /// (without building big integers for small values).
    pub fn magnitude_strings(&self) -> (String, String) {
        match &self.value {
            Value::Small(n, d) => (n.unsigned_abs().to_string(), d.to_string()),
            Value::Big(r) => (r.numer().abs().to_string(), r.denom().to_string()),
        }
    }

    /// The numerator and the denominator as numbers (the denominator > 0).
    pub fn numerator_denominator(&self) -> (Number, Number) {
        match &self.value {
            Value::Small(n, d) => (Number::integer(*n), Number::integer(*d)),
            Value::Big(r) => (
                Number::from_rational(BigRational::from_integer(r.numer().clone())),
                Number::from_rational(BigRational::from_integer(r.denom().clone())),
            ),
        }
    }

    /// Whether the number was typed (or derived from one typed) as a decimal.
    pub fn is_decimal(&self) -> bool {
        self.decimal
    }

    /// The same value, marked as decimal (or not).
    pub fn with_decimal(mut self, decimal: bool) -> Self {
        self.decimal = decimal;
        self
    }

    /// Zero.
    pub fn zero() -> Self {
        Number::integer(0)
    }
    /// One.
    pub fn one() -> Self {
        Number::integer(1)
    }
    /// Whether this is 0.
    pub fn is_zero(&self) -> bool {
        matches!(self.value, Value::Small(0, _))
    }
    /// Whether this is 1.
    pub fn is_one(&self) -> bool {
        matches!(self.value, Value::Small(1, 1))
    }
    /// Whether this is 1/2 (either way it was typed), without building 1/2.
    pub fn is_half(&self) -> bool {
        matches!(self.value, Value::Small(1, 2))
    }
    /// Whether this is −1/2.
    pub fn is_minus_half(&self) -> bool {
        matches!(self.value, Value::Small(-1, 2))
    }
    /// Whether this is −1.
    pub fn is_minus_one(&self) -> bool {
        matches!(self.value, Value::Small(-1, 1))
    }
    /// Whether this is an integer.
    pub fn is_integer(&self) -> bool {
        match &self.value {
            Value::Small(_, d) => *d == 1,
            Value::Big(r) => r.is_integer(),
        }
    }
    /// Whether this is negative.
    pub fn is_negative(&self) -> bool {
        match &self.value {
            Value::Small(n, _) => *n < 0,
            Value::Big(r) => r.is_negative(),
        }
    }
    /// Whether this is positive.
    pub fn is_positive(&self) -> bool {
        match &self.value {
            Value::Small(n, _) => *n > 0,
            Value::Big(r) => r.is_positive(),
        }
    }

    /// The value as an `i64`, if it is an integer that fits.
    pub fn to_i64(&self) -> Option<i64> {
        match &self.value {
            Value::Small(n, 1) => Some(*n),
            Value::Small(..) => None,
            Value::Big(r) if r.is_integer() => r.to_integer().to_i64(),
            Value::Big(_) => None,
        }
    }

    /// The nearest double (±∞ when it is out of range).
    pub fn to_f64(&self) -> f64 {
        if self.is_machine_sized() {
            if let Value::Small(n, d) = self.value {
                // Both exactly representable: one correctly rounded division.
                return n as f64 / d as f64;
            }
        }
        self.to_f64_slow()
    }

    /// Whether numerator and denominator are both exactly representable as
    /// doubles (at most 2⁵³), so that [`Number::to_f64`] is one correctly
    /// rounded division: every decimal of up to 15 significant digits is.
    pub fn is_machine_sized(&self) -> bool {
        const EXACT: u64 = 1 << 53;
        match self.value {
            // (`unsigned_abs`: `abs` of i64::MIN overflows.)
            Value::Small(n, d) => n.unsigned_abs() <= EXACT && d.unsigned_abs() <= EXACT,
            Value::Big(_) => false,
        }
    }

    /// The reduced numerator and (positive) denominator, when the value is
    /// held in machine words.
    pub fn as_i64_fraction(&self) -> Option<(i64, i64)> {
        match self.value {
            Value::Small(n, d) => Some((n, d)),
            Value::Big(_) => None,
        }
    }

    fn to_f64_slow(&self) -> f64 {
        let convert = |r: &BigRational| match r.to_f64() {
            Some(v) => v,
            None if r.is_negative() => f64::NEG_INFINITY,
            None => f64::INFINITY,
        };
        // The big form is converted where it is, not copied first.
        match &self.value {
            Value::Big(r) => convert(r),
            small => convert(&small.big()),
        }
    }

    /// The exact value of the double `v` when it is held in machine words
    /// as n/2^k with n and 2^k at most 2⁵³ (every normal double from 2⁻⁵³
    /// to 2⁵³ whose last digits allow it, and every integer up to 2⁵³), so
    /// that [`Number::to_f64`] gives `v` back by one exact division; `None`
    /// otherwise (zero, a subnormal, infinite or NaN `v`, or one that needs
    /// more bits).
    pub fn of_double(v: f64) -> Option<Number> {
        if !v.is_normal() {
            return None;
        }
        const LIMIT: u64 = 1 << 53;
        let bits = v.to_bits();
        let biased = ((bits >> 52) & 0x7ff) as i64;
        let mantissa = (bits & ((1 << 52) - 1)) | (1 << 52);
        // v = ±mantissa · 2^exponent, reduced to an odd mantissa.
        let zeros = mantissa.trailing_zeros();
        let (mantissa, exponent) = (mantissa >> zeros, biased - 1075 + i64::from(zeros));
        let (n, d) = if exponent >= 0 {
            let n = u128::from(mantissa) << exponent.min(64);
            if exponent > 53 || n > u128::from(LIMIT) {
                return None;
            }
            (n as u64, 1u64)
        } else if -exponent <= 53 {
            (mantissa, 1u64 << -exponent)
        } else {
            return None;
        };
        let n = if v < 0.0 { -(n as i64) } else { n as i64 };
        Number::fraction(n, d as i64)
    }

    /// The natural logarithm of |self| as a double, accurate also when the
    /// value itself does not fit a double (used by the extended-range
    /// evaluator). −∞ for zero.
    pub fn ln_abs(&self) -> f64 {
        match &self.value {
            Value::Small(0, _) => f64::NEG_INFINITY,
            Value::Small(n, d) => (n.unsigned_abs() as f64).ln() - (*d as f64).ln(),
            Value::Big(r) => ln_abs_bigint(r.numer()) - ln_abs_bigint(r.denom()),
        }
    }

    fn combine(&self, other: &Number, value: Value) -> Number {
        Number {
            value,
            decimal: self.decimal || other.decimal,
        }
    }

    /// `self + other`.
    pub fn add(&self, other: &Number) -> Number {
        let value = match (&self.value, &other.value) {
            (Value::Small(a, b), Value::Small(c, d)) => {
                let (a, b, c, d) = (
                    i128::from(*a),
                    i128::from(*b),
                    i128::from(*c),
                    i128::from(*d),
                );
                if b == d {
                    Value::from_i128(a + c, b)
                } else {
                    Value::from_i128(a * d + c * b, b * d)
                }
            }
            (x, y) => {
                let ((a, b), (c, d)) = (x.parts(), y.parts());
                if b == d {
                    Value::reduced(a + c, b)
                } else {
                    Value::reduced(a * &d + c * &b, b * d)
                }
            }
        };
        self.combine(other, value)
    }
    /// `self − other`.
    pub fn sub(&self, other: &Number) -> Number {
        self.add(&other.neg())
    }
    /// `self · other`.
    pub fn mul(&self, other: &Number) -> Number {
        let value = match (&self.value, &other.value) {
            (Value::Small(a, b), Value::Small(c, d)) => Value::from_i128(
                i128::from(*a) * i128::from(*c),
                i128::from(*b) * i128::from(*d),
            ),
            (x, y) => {
                let ((a, b), (c, d)) = (x.parts(), y.parts());
                Value::reduced(a * c, b * d)
            }
        };
        self.combine(other, value)
    }
    /// `self / other`, `None` when `other` is zero.
    pub fn div(&self, other: &Number) -> Option<Number> {
        if other.is_zero() {
            return None;
        }
        let value = match (&self.value, &other.value) {
            (Value::Small(a, b), Value::Small(c, d)) => Value::from_i128(
                i128::from(*a) * i128::from(*d),
                i128::from(*b) * i128::from(*c),
            ),
            (x, y) => {
                let ((a, b), (c, d)) = (x.parts(), y.parts());
                Value::reduced(a * d, b * c)
            }
        };
        Some(self.combine(other, value))
    }
    /// `−self`.
    pub fn neg(&self) -> Number {
        let value = match &self.value {
            // −n/d of a reduced n/d is reduced; i64::MIN has no negation.
            Value::Small(n, d) if *n != i64::MIN => Value::Small(-n, *d),
            Value::Small(n, d) => Value::from_i128(-i128::from(*n), i128::from(*d)),
            Value::Big(r) => Value::from_big(-(**r).clone()),
        };
        Number {
            value,
            decimal: self.decimal,
        }
    }
    /// `|self|`.
    pub fn abs(&self) -> Number {
        if self.is_negative() {
            self.neg()
        } else {
            self.clone()
        }
    }

    /// The size in bits of the larger of |numerator| and denominator (0 for
    /// zero): what the cost of arithmetic on this number grows with.
    pub fn bits(&self) -> u64 {
        match &self.value {
            Value::Small(n, d) => {
                let larger = n.unsigned_abs().max(d.unsigned_abs());
                u64::from(u64::BITS - larger.leading_zeros())
            }
            Value::Big(r) => r.numer().bits().max(r.denom().bits()),
        }
    }

    /// The number of decimal digits of the larger of |numerator| and
    /// denominator: `1e-4000` (1/10⁴⁰⁰⁰) has 4,001. Exact; for big values it
    /// formats them, which costs about the square of their size in words, so
    /// callers measure each number of an input once.
    pub fn digits(&self) -> u64 {
        let count = |s: String| s.len() as u64;
        match &self.value {
            Value::Small(n, d) => count(n.unsigned_abs().max(d.unsigned_abs()).to_string()),
            Value::Big(r) => count(r.numer().magnitude().to_string())
                .max(count(r.denom().magnitude().to_string())),
        }
    }

    /// The sizes in bits of |numerator| and denominator.
    fn part_bits(&self) -> (u64, u64) {
        let bits = |v: u64| u64::from(u64::BITS - v.leading_zeros());
        match &self.value {
            Value::Small(n, d) => (bits(n.unsigned_abs()), bits(d.unsigned_abs())),
            Value::Big(r) => (r.numer().bits(), r.denom().bits()),
        }
    }

    /// Upper bounds on the bits of the numerator and denominator of
    /// `self ∘ other` before it is reduced: (a·d + c·b)/(b·d), or (a + c)/b
    /// over a common denominator; (a·c)/(b·d); (a·d)/(b·c).
    fn unreduced_bits(&self, other: &Number, op: Arith) -> (u64, u64) {
        let ((a, b), (c, d)) = (self.part_bits(), other.part_bits());
        match op {
            Arith::Add => {
                let same_denominator = match (&self.value, &other.value) {
                    (Value::Small(_, x), Value::Small(_, y)) => x == y,
                    (Value::Big(x), Value::Big(y)) => x.denom() == y.denom(),
                    _ => false,
                };
                if same_denominator {
                    (a.max(c) + 1, b)
                } else {
                    ((a + d).max(c + b) + 1, b + d)
                }
            }
            Arith::Mul => (a + c, b + d),
            Arith::Div => (a + d, b + c),
        }
    }

    /// The work, in budget units ([`super::budget`]), of `self ∘ other`
    /// and the reduction of its result: 1 for machine-size values;
    /// otherwise 1 + wₙ·w_d + wₙ + w_d for an unreduced result of wₙ over w_d
    /// 64-bit words. That bounds the cost from above: the gcd that reduces
    /// n/d takes Euclid's division steps while one is more than a word longer
    /// (about wₙ·w_d word operations for the first), then the binary gcd on
    /// similar sizes w (one pass over the words per bit, 64·w² word
    /// operations), and a unit is about 64 word operations (what visiting a
    /// node of a tree costs). The charge depends only on the sizes, never on
    /// the values.
    pub fn work(&self, other: &Number, op: Arith) -> u64 {
        if let (Value::Small(..), Value::Small(..)) = (&self.value, &other.value) {
            return 1;
        }
        let (n, d) = self.unreduced_bits(other, op);
        let (wn, wd) = (n.div_ceil(64), d.div_ceil(64));
        1 + wn * wd + wn + wd
    }

    /// The work of forming this number (a power, say), in the units of
    /// [`Number::work`]: as if it were reduced once.
    pub fn size_work(&self) -> u64 {
        self.work(&Number::one(), Arith::Mul)
    }

    /// Whether numerator and denominator bounds are both within
    /// [`MAX_EXACT_BITS`].
    fn fits((numerator, denominator): (u64, u64)) -> bool {
        numerator <= MAX_EXACT_BITS && denominator <= MAX_EXACT_BITS
    }

    /// `self ∘ other` when its unreduced result is within [`MAX_EXACT_BITS`]
    /// above and below; `None` otherwise, decided from the operands' sizes
    /// before any work (the caller keeps the expression unfolded), and for
    /// division by zero. A result is computed only within the bound, at a
    /// cost of [`Number::work`].
    pub fn checked(&self, other: &Number, op: Arith) -> Option<Number> {
        // Two machine-word values give at most 128 bits unreduced, far below
        // the limit, so the bound need not be computed.
        let small = matches!(
            (&self.value, &other.value),
            (Value::Small(..), Value::Small(..))
        );
        if !small && !Number::fits(self.unreduced_bits(other, op)) {
            return None;
        }
        match op {
            Arith::Add => Some(self.add(other)),
            Arith::Mul => Some(self.mul(other)),
            Arith::Div => self.div(other),
        }
    }

    /// [`Number::checked`] for `+`.
    pub fn checked_add(&self, other: &Number) -> Option<Number> {
        self.checked(other, Arith::Add)
    }

    /// [`Number::checked`] for `·`.
    pub fn checked_mul(&self, other: &Number) -> Option<Number> {
        self.checked(other, Arith::Mul)
    }

    /// [`Number::checked`] for `/`.
    pub fn checked_div(&self, other: &Number) -> Option<Number> {
        self.checked(other, Arith::Div)
    }

    /// `self^n` exactly, or `None` when the result would be too large (see
    /// [`MAX_EXACT_EXPONENT`], [`MAX_EXACT_BITS`]) or is undefined (0^−n).
    pub fn pow_int(&self, n: i64) -> Option<Number> {
        if n.unsigned_abs() > MAX_EXACT_EXPONENT as u64 {
            return None;
        }
        if n < 0 && self.is_zero() {
            return None;
        }
        if n == 1 {
            return Some(self.clone());
        }
        // Machine-word values whose power fits 128 bits: p^n/q^n is reduced
        // already, and stays exact without big integers.
        if let Value::Small(p, q) = self.value {
            let e = n.unsigned_abs() as u32;
            // (i128::MIN is excluded: its negation, when the signs are put
            // right, would overflow.)
            let power = |x: i64| i128::from(x).checked_pow(e).filter(|v| *v != i128::MIN);
            if let (Some(pn), Some(qn)) = (power(p), power(q)) {
                let (numerator, denominator) = if n < 0 { (qn, pn) } else { (pn, qn) };
                return Some(Number {
                    value: Value::from_i128(numerator, denominator),
                    decimal: self.decimal,
                });
            }
        }
        let big = self.value.big();
        let bits = big.numer().bits().max(big.denom().bits());
        if bits.saturating_mul(n.unsigned_abs()) > MAX_EXACT_BITS {
            return None;
        }
        // p/q is reduced, so p^n/q^n is too: the powers of numerator and
        // denominator are taken apart, as integers. A power of the ratio
        // (`num_traits::pow` of a BigRational) reduces every intermediate
        // product with two gcds of numbers of thousands of bits, which made
        // `m^600 = 2*k^600` over a 50 × 50 grid take seconds; this costs the
        // multiplications alone.
        let e = n.unsigned_abs() as usize;
        let (p, q) = (
            num_traits::pow(big.numer().clone(), e),
            num_traits::pow(big.denom().clone(), e),
        );
        let value = if n >= 0 {
            BigRational::new_raw(p, q)
        } else if p.is_negative() {
            BigRational::new_raw(-q, -p)
        } else {
            BigRational::new_raw(q, p)
        };
        Some(Number {
            value: Value::from_big(value),
            decimal: self.decimal,
        })
    }

    /// Splits a non-negative rational r into (c, d) with r = c²·d and `d` a
    /// square-free integer, as far as bounded trial division allows
    /// (exact when numerator·denominator ≤ 10¹²; not attempted when that
    /// product has more than [`MAX_EXACT_BITS`] bits, where `d` is the
    /// product itself). `√r = c·√d` then needs only `√d`; `d` is an integer
    /// held as a `Number` (machine words when it fits them). Returns `None`
    /// for negative input.
    pub fn square_split(&self) -> Option<(Number, Number)> {
        if self.is_negative() {
            return None;
        }
        // √(p/q) = √(p·q)/q, so only integers need splitting.
        // Small values are split in machine integers.
        if let Value::Small(n, d) = self.value {
            if let Some(product) = (n as u64).checked_mul(d as u64).filter(|p| *p < 1 << 62) {
                let (mut outside, mut inside, rest) = split_u64(product, 2);
                let root = (rest as f64).sqrt().round() as u64;
                if root * root == rest {
                    outside *= root;
                } else {
                    inside *= rest;
                }
                if product == 0 {
                    return Some((Number::zero(), Number::zero()));
                }
                let coefficient = Value::from_i128(i128::from(outside), i128::from(d));
                return Some((
                    Number {
                        value: coefficient,
                        decimal: self.decimal,
                    },
                    // inside ≤ product < 2⁶².
                    Number::integer(inside as i64),
                ));
            }
        }
        let big = self.value.big();
        let numer = big.numer().clone();
        let denom = big.denom().clone();
        let product = &numer * &denom;
        // Beyond the exact limit, trial division (thousands of divisions of
        // a number of thousands of words) and the integer square root are
        // not attempted: the radicand is returned whole, which is still
        // r = c²·d, only possibly with a square left inside d.
        if product.bits() > MAX_EXACT_BITS {
            return Some((
                Number {
                    value: Value::from_big(BigRational::new(BigInt::one(), denom)),
                    decimal: self.decimal,
                },
                Number::from_rational(BigRational::from_integer(product)),
            ));
        }
        let (outside, inside) = square_split_integer(&product);
        let coefficient = BigRational::new(outside, denom);
        Some((
            Number {
                value: Value::from_big(coefficient),
                decimal: self.decimal,
            },
            Number::from_rational(BigRational::from_integer(inside)),
        ))
    }

    /// The exact square root when the value is the square of a rational.
    pub fn exact_sqrt(&self) -> Option<Number> {
        let (c, d) = self.square_split()?;
        if d.is_one() {
            Some(c)
        } else if d.is_zero() {
            Some(Number::zero())
        } else {
            None
        }
    }
}

/// ln|n| for a big integer, without overflowing: uses the top 64 bits.
fn ln_abs_bigint(n: &BigInt) -> f64 {
    let bits = n.bits();
    if bits <= 1000 {
        return n.to_f64().map(|v| v.abs().ln()).unwrap_or(f64::INFINITY);
    }
    let shift = bits - 64;
    let top: BigInt = n.abs() >> shift;
    top.to_f64().unwrap_or(1.0).ln() + shift as f64 * std::f64::consts::LN_2
}

/// n = outside² · inside with `inside` square-free whenever the trial
/// division below is complete, which it is for every |n| ≤ 10¹² (and for
/// many larger n); otherwise `inside` may keep a square of a prime above
/// [`TRIAL_PRIMES_BELOW`], which only makes the printed form less tidy, never
/// wrong.
///
/// Each trial prime p is divided out completely, so the cofactor m keeps
/// only primes ≥ p; once p³ > m, m is 1, a prime, a product of two primes,
/// or the square of one, and a perfect-square test settles it. (The former
/// loop divided by p² only, so it had to try every p below 10⁶: ~0.1 s per
/// `sqrt(1000000000039)`, close to a minute for 400 of them in one input.)
///
/// Numbers of more than [`LONG_TRIAL_BITS`] bits, which trial division cannot
/// factor completely anyway, are tried with divisors below
/// [`SHORT_TRIAL_BELOW`] only: `solve` splits radicands of 300-digit
/// coefficients some sixty times, and the long trial took 0.2 s of it.
fn square_split_integer(n: &BigInt) -> (BigInt, BigInt) {
    // One solve splits the same few radicands again and again (the
    // discriminant, as the roots, the frequency and the closed form are
    // simplified: 56 splits of a handful of 150-bit numbers per system of
    // `oscillate identities`, which were ~40% of its time), so the last few
    // are remembered, per thread.
    thread_local! {
        static RECENT: std::cell::RefCell<Vec<(BigInt, (BigInt, BigInt))>> =
            const { std::cell::RefCell::new(Vec::new()) };
    }
    const REMEMBERED: usize = 8;
    if let Some(known) = RECENT.with_borrow(|recent| {
        recent
            .iter()
            .find(|(m, _)| m == n)
            .map(|(_, split)| split.clone())
    }) {
        return known;
    }
    let split = square_split_by_trial(n);
    RECENT.with_borrow_mut(|recent| {
        if recent.len() >= REMEMBERED {
            recent.pop();
        }
        recent.insert(0, (n.clone(), split.clone()));
    });
    split
}

/// [`square_split_integer`] by trial division, without the memory.
fn square_split_by_trial(n: &BigInt) -> (BigInt, BigInt) {
    if n.is_zero() {
        return (BigInt::zero(), BigInt::zero());
    }
    let mut m = n.abs();
    let mut outside = BigInt::one();
    let mut inside = BigInt::one();
    let mut p: u64 = 2;
    let bound = if m.bits() > LONG_TRIAL_BITS {
        SHORT_TRIAL_BELOW
    } else {
        TRIAL_PRIMES_BELOW
    };
    while p < bound {
        if let Some(small) = m.to_u64() {
            // The same loop in machine integers once the cofactor fits.
            let (o, i, rest) = split_u64(small, p);
            outside *= o;
            inside *= i;
            m = BigInt::from(rest);
            break;
        }
        // m does not fit 64 bits here, so p³ < 10¹² < m: no cube test. The
        // remainder is one pass over m's words without an allocation (a
        // big-integer remainder copied m every time: 0.35 s to solve an
        // equation with coefficients of 300 digits). Most candidates do not
        // divide m, so two are tried in one pass, by the remainder modulo
        // their product (below 10⁸ < 2³², as `rem_u64` needs), and passed
        // over together when neither divides it.
        let q = next_candidate(p);
        if q < bound {
            let r = rem_u64(m.magnitude(), p * q);
            if r % p != 0 && r % q != 0 {
                p = next_candidate(q);
                continue;
            }
        }
        let mut odd = false;
        while rem_u64(m.magnitude(), p) == 0 {
            m /= p;
            if odd {
                outside *= p;
            }
            odd = !odd;
        }
        if odd {
            inside *= p;
        }
        p = next_candidate(p);
    }
    let root = m.sqrt();
    if &root * &root == m {
        outside *= root;
    } else {
        inside *= m;
    }
    if n.sign() == Sign::Minus {
        inside = -inside;
    }
    (outside, inside)
}

/// Numbers longer than this get the short trial division in
/// [`Number::square_split`] (they cannot be factored completely anyway).
pub const LONG_TRIAL_BITS: u64 = 1024;
/// The short trial division's bound.
pub const SHORT_TRIAL_BELOW: u64 = 1_000;

/// The trial divisor after p: 2, 3, 5, then the numbers 6k ± 1, which
/// include every prime (a third of the work of trying every odd number).
fn next_candidate(p: u64) -> u64 {
    match p {
        2 => 3,
        3 => 5,
        _ if p % 6 == 5 => p + 2,
        _ => p + 4,
    }
}

/// m mod p for a trial divisor p < 2³², one pass over the 32-bit words of
/// m from the most significant (64-bit hardware division; 128-bit division
/// is a slow library call).
fn rem_u64(m: &num_bigint::BigUint, p: u64) -> u64 {
    m.iter_u32_digits()
        .rev()
        .fold(0u64, |r, digit| ((r << 32) | u64::from(digit)) % p)
}

/// Trial division for square factors stops at this bound (10⁴; complete
/// for every |n| ≤ 10¹² by the cube argument of [`square_split_integer`]).
const TRIAL_PRIMES_BELOW: u64 = 10_000;

/// [`square_split_integer`]'s loop on a `u64` cofactor `m`, from the trial
/// divisor `p` on: returns (outside, inside, the undivided rest of m).
fn split_u64(mut m: u64, mut p: u64) -> (u64, u64, u64) {
    let (mut outside, mut inside) = (1u64, 1u64);
    while p < TRIAL_PRIMES_BELOW && u128::from(p).pow(3) <= u128::from(m) {
        let mut odd = false;
        while m % p == 0 {
            m /= p;
            if odd {
                outside *= p;
            }
            odd = !odd;
        }
        if odd {
            inside *= p;
        }
        p = next_candidate(p);
    }
    (outside, inside, m)
}

/// Greatest common divisor of two integers held as numbers (for tidy output).
pub fn gcd(a: &BigInt, b: &BigInt) -> BigInt {
    a.gcd(b)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn literals_are_exact() {
        let n = Number::parse_literal("2.5E-2").unwrap();
        assert_eq!(n, Number::fraction(1, 40).unwrap());
        assert!(n.is_decimal());
        assert_eq!(
            Number::parse_literal(".5").unwrap(),
            Number::fraction(1, 2).unwrap()
        );
        assert_eq!(
            Number::parse_literal("1.5e3").unwrap(),
            Number::integer(1500)
        );
        assert!(!Number::parse_literal("12").unwrap().is_decimal());
        assert!(Number::parse_literal("1e99999").is_none());
    }

    #[test]
    fn doubles_in_machine_words_convert_back_exactly() {
        for v in [
            1.0,
            -3.0,
            0.5,
            0.75,
            2.5e-3,
            1234.5678,
            -0.1,
            9007199254740992.0,
            0.2,
        ] {
            match Number::of_double(v) {
                Some(n) => {
                    assert!(n.is_machine_sized(), "{v}");
                    assert_eq!(n.to_f64().to_bits(), v.to_bits(), "{v}");
                }
                // Only doubles that need more than 53 bits of denominator.
                None => assert!(v.abs() < 0.5, "{v}"),
            }
        }
        for v in [0.0, f64::NAN, f64::INFINITY, 1e-310, 1e300, 1e-300] {
            assert!(Number::of_double(v).is_none(), "{v}");
        }
        // And the split of a large radicand is the same through the memory.
        let big = Number::parse_literal("123456789012345678901234567890123456").unwrap();
        assert_eq!(big.square_split(), big.square_split());
    }

    #[test]
    fn square_split_extracts_squares() {
        let (c, d) = Number::integer(200).square_split().unwrap();
        assert_eq!(c, Number::integer(10));
        assert_eq!(d, Number::integer(2));
        let (c, d) = Number::fraction(7, 4).unwrap().square_split().unwrap();
        assert_eq!(c, Number::fraction(1, 2).unwrap());
        assert_eq!(d, Number::integer(7));
    }

    #[test]
    fn powers_are_bounded() {
        assert!(Number::integer(9).pow_int(1_000_000).is_none());
        assert_eq!(
            Number::integer(2).pow_int(-1).unwrap(),
            Number::fraction(1, 2).unwrap()
        );
        assert!(Number::zero().pow_int(-1).is_none());
    }

    #[test]
    fn big_powers_are_reduced_and_signed_like_repeated_products() {
        // Numerator and denominator are raised apart: the result must be the
        // reduced fraction, with its sign on the numerator, as a product of
        // the base with itself gives it.
        for (p, q) in [(-7, 3), (50, 1), (-3, 50), (49, 10)] {
            let base = Number::fraction(p, q).unwrap();
            for n in [37i64, -37, 200, -151] {
                let mut product = Number::one();
                for _ in 0..n.unsigned_abs() {
                    product = product.mul(&base);
                }
                if n < 0 {
                    product = Number::one().div(&product).unwrap();
                }
                assert_eq!(base.pow_int(n), Some(product), "({p}/{q})^{n}");
            }
        }
    }

    #[test]
    fn exponents_at_the_edges_of_i64_do_not_wrap() {
        // `scale.abs()` of i64::MIN used to wrap: these read as 1 and 15.
        assert!(Number::parse_literal("1e-9223372036854775808").is_none());
        assert!(Number::parse_literal("1.5e-9223372036854775807").is_none());
        assert!(Number::parse_literal("1.5e-9223372036854775808").is_none());
        assert!(Number::parse_literal("1e9223372036854775807").is_none());
        assert!(Number::parse_literal("1.5e9223372036854775807").is_none());
        // Within the limit, on both sides of it.
        let tiny = Number::parse_literal("1e-4000").unwrap();
        assert_eq!(tiny.digits(), 4001);
        assert!(Number::parse_literal("1e-4001").is_none());
        assert_eq!(
            Number::parse_literal("2.5e-3999").unwrap(),
            Number::parse_literal("25e-4000").unwrap()
        );
        // Reduced by the 2s and 5s the mantissa shares with the power of ten.
        let (n, d) = Number::parse_literal("2.50e-30")
            .unwrap()
            .numerator_denominator();
        assert_eq!((n, d.digits()), (Number::integer(1), 30));
        assert!(Number::parse_literal("0e-500").unwrap().is_zero());
    }

    #[test]
    fn i64_min_is_negated_and_converted_without_overflow() {
        let min = Number::integer(i64::MIN);
        assert_eq!(min.to_f64(), i64::MIN as f64);
        let negated = min.neg();
        assert!(negated.is_positive());
        assert_eq!(negated.to_i64(), None);
        assert_eq!(negated.neg(), min);
        assert_eq!(min.abs(), negated);
        assert_eq!(Number::fraction(i64::MIN, -1), Some(negated));
        assert_eq!(min.bits(), 64);
        assert!((min.ln_abs() - 63.0 * std::f64::consts::LN_2).abs() < 1e-12);
    }

    #[test]
    fn checked_folds_stop_at_the_exact_limit() {
        let ten = Number::integer(10);
        // 10^1233 has 4,096 bits: its square fits 8,192, its cube does not.
        let big = Number::parse_literal("1e1233").unwrap();
        assert_eq!(big.bits(), 4096);
        let square = big.checked_mul(&big).expect("8,192 bits fold");
        assert!(square.bits() <= MAX_EXACT_BITS);
        assert_eq!(square.checked_mul(&big), None);
        // Reciprocals cancel when the bound allows: 10^1233 · 10^−1233 = 1.
        let inverse = Number::one().div(&big).unwrap();
        assert_eq!(big.checked_mul(&inverse), Some(Number::one()));
        // Sums over one denominator grow only above it.
        assert!(inverse.checked_add(&inverse).is_some());
        assert_eq!(square.checked_div(&inverse), None);
        assert_eq!(ten.checked_div(&Number::zero()), None);
        // The work grows with the sizes, not the values: 1 + wₙ·w_d + wₙ + w_d
        // for the unreduced result, here 128 words over 1, and 65 over 65.
        assert_eq!(ten.work(&ten, Arith::Mul), 1);
        assert_eq!(big.work(&big, Arith::Mul), 1 + 128 + 128 + 1);
        let third = Number::fraction(1, 3).unwrap().pow_int(1024).unwrap();
        let balanced = big.work(&third.mul(&big), Arith::Mul);
        assert_eq!(third.mul(&big).part_bits(), (4096, 1624));
        assert_eq!(balanced, 1 + 128 * 26 + 128 + 26);
    }

    #[test]
    fn big_reductions_agree_with_big_rational() {
        let a = Number::parse_literal("123456789012345678901234567890.5").unwrap();
        let b = Number::parse_literal("3e-40").unwrap();
        let exact = |n: &Number| n.value();
        assert_eq!(exact(&a.add(&b)), exact(&a) + exact(&b));
        assert_eq!(exact(&a.mul(&b)), exact(&a) * exact(&b));
        assert_eq!(exact(&a.div(&b).unwrap()), exact(&a) / exact(&b));
        assert_eq!(exact(&b.sub(&b)), BigRational::zero());
    }

    #[test]
    fn square_splits_of_huge_values_are_not_attempted() {
        let huge = Number::parse_literal("1e2500").unwrap();
        let (c, d) = huge.square_split().unwrap();
        // Left whole (10^2500 is a square, but 8,305 bits are not split).
        assert_eq!(c, Number::one());
        assert_eq!(d.value().numer(), huge.value().numer());
    }

    #[test]
    fn ln_abs_of_huge_values() {
        let big = Number::integer(10).pow_int(500).unwrap();
        assert!((big.ln_abs() - 500.0 * 10f64.ln()).abs() < 1e-9);
    }
}
