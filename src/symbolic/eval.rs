//! Evaluating an expression at given values of its symbols, in extended-range
//! reals ([`Scaled`]) and in `Complex<f64>`.

use super::expr::{Expr, Func};
use super::scaled::Scaled;
use num_complex::Complex64;
use std::collections::BTreeMap;

/// Values of the symbols (and of unknown functions and their derivatives,
/// keyed `x`, `x'`, `x''`).
pub type Bindings = BTreeMap<String, f64>;

/// Why an expression could not be evaluated at all.
#[derive(Clone, Debug, PartialEq, Eq, thiserror::Error)]
pub enum EvalError {
    /// A symbol has no value.
    #[error("`{name}` has no value; give it one (for example `--at {name}=1`)")]
    Unbound {
        /// The symbol.
        name: String,
    },
    /// The expression is too complex to compile or evaluate within its
    /// budget (see [`super::budget`]).
    #[error("too complex to check: {reason}")]
    TooComplex {
        /// Why.
        reason: super::budget::Complexity,
    },
}

impl From<super::budget::TooComplex> for EvalError {
    fn from(refused: super::budget::TooComplex) -> Self {
        EvalError::TooComplex {
            reason: refused.reason,
        }
    }
}

/// What an expression is worth at a point.
#[derive(Clone, Copy, Debug, PartialEq, serde::Serialize)]
#[serde(tag = "kind", rename_all = "snake_case")]
pub enum Value {
    /// A finite real number.
    Real {
        /// The value.
        value: f64,
    },
    /// A finite complex number with a non-negligible imaginary part.
    Complex {
        /// Real part.
        re: f64,
        /// Imaginary part.
        im: f64,
    },
    /// ±∞ (a pole, or a value beyond even the extended range).
    Infinite {
        /// Whether it is −∞.
        negative: bool,
    },
    /// A finite real number too large for a double (`1e400`, `exp(1000)`,
    /// `9^9^9`), known in the extended range as ±10^log10.
    OutOfRange {
        /// Whether it is negative.
        negative: bool,
        /// The base-10 logarithm of its size (above 308).
        log10: f64,
    },
    /// Not defined at this point (0/0, ln of a negative number in the reals
    /// and the complex plane alike, …).
    Undefined,
}

/// The name under which the `order`-th derivative of `name` is bound.
pub fn deriv_key(name: &str, order: u32) -> String {
    let mut key = name.to_string();
    for _ in 0..order {
        key.push('\'');
    }
    key
}

fn lookup(name: &str, env: &Bindings) -> Result<f64, EvalError> {
    env.get(name).copied().ok_or_else(|| EvalError::Unbound {
        name: name.to_string(),
    })
}

/// Evaluates in extended-range reals and converts the result to a double
/// (NaN where the real value is undefined, ±∞ where it is infinite).
pub fn eval_real(e: &Expr, env: &Bindings) -> Result<f64, EvalError> {
    Ok(eval_scaled(e, env)?.to_f64())
}

/// Evaluates in extended-range reals.
pub fn eval_scaled(e: &Expr, env: &Bindings) -> Result<Scaled, EvalError> {
    Ok(match e {
        Expr::Num(n) => scaled_number(n),
        Expr::Const(c) => Scaled::new(c.value()),
        Expr::Sym(s) => Scaled::new(lookup(s, env)?),
        Expr::Deriv(name, order) => Scaled::new(lookup(&deriv_key(name, *order), env)?),
        Expr::Add(xs) => {
            let mut acc = Scaled::new(0.0);
            for x in xs {
                acc = acc.add(eval_scaled(x, env)?);
            }
            acc
        }
        Expr::Mul(xs) => {
            let mut acc = Scaled::new(1.0);
            for x in xs {
                acc = acc.mul(eval_scaled(x, env)?);
            }
            acc
        }
        Expr::Pow(b, x) => {
            let base = eval_scaled(b, env)?;
            let exponent = eval_scaled(x, env)?.to_f64();
            apply_pow(base, exponent)
        }
        Expr::Call(f, a) => apply_func(*f, eval_scaled(a, env)?),
    })
}

/// `e` with each number replaced by its double's exact value held in
/// machine words ([`Number::of_double`]), or, for a double that needs more
/// bits than that (a radicand of 40 digits, a coefficient below 1/2 with a
/// full mantissa), by a product of such: the double scaled by powers of
/// 2⁵³ into machine words, times those powers, which doubles multiply
/// exactly. [`eval_scaled`] rounds every number to a double before it
/// computes with it, so the result evaluates to exactly the same values,
/// bit for bit, and each number then costs a few divisions and products
/// rather than big-integer arithmetic: for an exact expression evaluated at
/// many points (the closed form of a system with 12-digit coefficients, whose
/// numbers have 30 and more digits, spent most of its evaluation converting
/// them). Numbers beyond 1e±140 (near where the extended range renormalises
/// a product, 1e±150) are left as they are.
///
/// [`Number::of_double`]: super::number::Number::of_double
pub fn with_doubles(e: &Expr) -> Expr {
    use super::number::Number;
    match e {
        Expr::Num(n) => {
            let v = n.to_f64();
            if let Some(d) = Number::of_double(v) {
                return Expr::Num(d);
            }
            if !(1e-140..1e140).contains(&v.abs()) {
                return e.clone();
            }
            const STEP: f64 = 9_007_199_254_740_992.0; // 2⁵³
            let (up, down) = (Number::integer(1 << 53), Number::fraction(1, 1 << 53));
            let mut scaled = v;
            let mut factors = Vec::new();
            loop {
                if let Some(d) = Number::of_double(scaled) {
                    factors.insert(0, Expr::Num(d));
                    return Expr::Mul(factors);
                }
                // At most 1e140 / 2⁵³ⁿ: a few steps.
                if factors.len() > 8 {
                    return e.clone();
                }
                if scaled.abs() >= 1.0 {
                    scaled /= STEP;
                    factors.push(Expr::Num(up.clone()));
                } else {
                    scaled *= STEP;
                    match &down {
                        Some(d) => factors.push(Expr::Num(d.clone())),
                        None => return e.clone(),
                    }
                }
            }
        }
        Expr::Add(xs) => Expr::Add(xs.iter().map(with_doubles).collect()),
        Expr::Mul(xs) => Expr::Mul(xs.iter().map(with_doubles).collect()),
        Expr::Pow(b, x) => Expr::Pow(Box::new(with_doubles(b)), Box::new(with_doubles(x))),
        Expr::Call(f, a) => Expr::Call(*f, Box::new(with_doubles(a))),
        Expr::Const(_) | Expr::Sym(_) | Expr::Deriv(..) => e.clone(),
    }
}

/// An exact number in extended range. A literal beyond the double range
/// (`1e400`, `1e-400`) keeps its logarithm as the scale, so that
/// `1e400*1e-400` is 1 rather than ∞·0 = undefined.
fn scaled_number(n: &super::number::Number) -> Scaled {
    let v = n.to_f64();
    if v.is_finite() && (v != 0.0 || n.is_zero()) {
        return Scaled::new(v);
    }
    let sign = if n.is_negative() { -1.0 } else { 1.0 };
    Scaled {
        m: sign,
        s: n.ln_abs(),
    }
}

/// `base^exponent` in extended range (√ taken exactly for 1/2).
#[inline]
pub fn apply_pow(base: Scaled, exponent: f64) -> Scaled {
    if exponent == 0.5 {
        base.sqrt()
    } else if exponent == -0.5 {
        base.sqrt().recip()
    } else {
        base.powf(exponent)
    }
}

/// A known function in extended range.
#[inline]
pub fn apply_func(f: Func, a: Scaled) -> Scaled {
    match f {
        Func::Exp => Scaled::exp(a.to_f64()),
        Func::Ln => a.ln(),
        Func::Cosh => Scaled::cosh(a.to_f64()),
        Func::Sinh => Scaled::sinh(a.to_f64()),
        Func::Abs => Scaled {
            m: a.m.abs(),
            s: a.s,
        },
        other => {
            let v = a.to_f64();
            Scaled::new(match other {
                Func::Sin => v.sin(),
                Func::Cos => v.cos(),
                Func::Tan => v.tan(),
                Func::Tanh => v.tanh(),
                Func::Asin => v.asin(),
                Func::Acos => v.acos(),
                Func::Atan => v.atan(),
                _ => f64::NAN,
            })
        }
    }
}

/// Evaluates in the complex plane (principal branches).
pub fn eval_complex(e: &Expr, env: &Bindings) -> Result<Complex64, EvalError> {
    Ok(match e {
        Expr::Num(n) => Complex64::new(n.to_f64(), 0.0),
        Expr::Const(c) => Complex64::new(c.value(), 0.0),
        Expr::Sym(s) => Complex64::new(lookup(s, env)?, 0.0),
        Expr::Deriv(name, order) => Complex64::new(lookup(&deriv_key(name, *order), env)?, 0.0),
        Expr::Add(xs) => {
            let mut acc = Complex64::new(0.0, 0.0);
            for x in xs {
                acc += eval_complex(x, env)?;
            }
            acc
        }
        Expr::Mul(xs) => {
            let mut acc = Complex64::new(1.0, 0.0);
            for x in xs {
                acc *= eval_complex(x, env)?;
            }
            acc
        }
        Expr::Pow(b, x) => {
            let base = eval_complex(b, env)?;
            let exponent = eval_complex(x, env)?;
            complex_pow(base, exponent)
        }
        Expr::Call(f, a) => {
            let z = eval_complex(a, env)?;
            match f {
                Func::Exp => z.exp(),
                Func::Ln => z.ln(),
                Func::Sin => z.sin(),
                Func::Cos => z.cos(),
                Func::Tan => z.tan(),
                Func::Sinh => z.sinh(),
                Func::Cosh => z.cosh(),
                Func::Tanh => z.tanh(),
                Func::Asin => z.asin(),
                Func::Acos => z.acos(),
                Func::Atan => z.atan(),
                Func::Abs => Complex64::new(z.norm(), 0.0),
            }
        }
    })
}

/// z^w on the principal branch, with exact integer powers and 0^w handled.
fn complex_pow(z: Complex64, w: Complex64) -> Complex64 {
    if w.im == 0.0 && w.re.fract() == 0.0 && w.re.abs() <= 64.0 {
        return z.powi(w.re as i32);
    }
    if z == Complex64::new(0.0, 0.0) {
        return if w.re > 0.0 {
            z
        } else {
            Complex64::new(f64::NAN, f64::NAN)
        };
    }
    if w.im == 0.0 && w.re == 0.5 {
        return z.sqrt();
    }
    z.powc(w)
}

/// Evaluates and classifies: a real value where the real evaluation is
/// finite; otherwise the complex value when that is finite; otherwise ±∞ or
/// undefined.
pub fn evaluate(e: &Expr, env: &Bindings) -> Result<Value, EvalError> {
    let scaled = eval_scaled(e, env)?;
    let real = scaled.to_f64();
    if real.is_finite() {
        return Ok(Value::Real { value: real });
    }
    if real.is_infinite() {
        // An overflow of the double, not a pole, when the extended range
        // holds a finite mantissa and scale: e^1000 is m = 1, s = 1000.
        if let Some(log10) = scaled.log10_beyond_double() {
            return Ok(Value::OutOfRange {
                negative: scaled.m < 0.0,
                log10,
            });
        }
        return Ok(Value::Infinite {
            negative: real < 0.0,
        });
    }
    let z = eval_complex(e, env)?;
    if z.re.is_finite() && z.im.is_finite() {
        if z.im.abs() <= 1e-14 * z.re.abs() {
            return Ok(Value::Real { value: z.re });
        }
        return Ok(Value::Complex { re: z.re, im: z.im });
    }
    Ok(Value::Undefined)
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::syntax::{read_expression, Context, Mode};

    /// The closed form of a system with 12-digit coefficients evaluates to the
    /// same bits with its numbers as doubles.
    #[test]
    fn with_doubles_evaluates_to_the_same_bits() {
        let text = "exp(-123456789012/987654321098*t)*(1234567/7654321*cos(sqrt(98765432109876/12345678901)*t) + 0.1*sin(3/7*t)) + t^(1/2) + 1e-400 + 0.123456789012*t + 3.7e-20*t^2 - 1e20 + 12345678901234567890123456789012345^(1/2)";
        let e = read_expression(text, &Context::open(Mode::Expression))
            .unwrap()
            .value;
        let fast = with_doubles(&e);
        // Every number but the one below the doubles' range is in machine
        // words now.
        let mut slow = Vec::new();
        fast.visit(&mut |x| {
            if let Expr::Num(n) = x {
                if !n.is_machine_sized() {
                    slow.push(n.to_f64());
                }
            }
        });
        assert_eq!(slow, vec![0.0], "{fast:?}");
        for t in [0.0, 0.3, 1.7, 25.0, 1e3] {
            let env: Bindings = [("t".to_string(), t)].into_iter().collect();
            let (a, b) = (
                eval_scaled(&e, &env).unwrap(),
                eval_scaled(&fast, &env).unwrap(),
            );
            assert_eq!(
                (a.m.to_bits(), a.s.to_bits()),
                (b.m.to_bits(), b.s.to_bits()),
                "{t}"
            );
        }
    }
}
