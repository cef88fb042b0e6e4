//! Printers: ASCII (re-parseable by this crate's grammar and, after `^` →
//! `**`, by ordinary CAS syntax), Unicode text for people, and LaTeX.
//!
//! All three share one walk; they differ only in the tokens they emit.
//! Sums print negative terms as subtraction, products print negative powers
//! as a denominator, and `u^(1/2)` prints as a square root.

use super::expr::{Constant, Expr, Func};
use super::number::Number;
use num_bigint::BigInt;
use num_traits::{One, Signed, ToPrimitive, Zero};
use std::borrow::{Borrow, Cow};

/// Which notation to print in.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Style {
    /// `2*t*exp(-t) - sqrt(2)/3`
    Ascii,
    /// `2·t·e^(−t) − √2/3`
    Unicode,
    /// `2 t e^{-t} - \frac{\sqrt{2}}{3}`
    Latex,
}

/// ASCII form.
pub fn ascii(e: &Expr) -> String {
    print(e, Style::Ascii)
}
/// Unicode text form.
pub fn unicode(e: &Expr) -> String {
    print(e, Style::Unicode)
}
/// LaTeX form (math mode, without delimiters).
pub fn latex(e: &Expr) -> String {
    print(e, Style::Latex)
}

/// Prints `e` in `style`.
pub fn print(e: &Expr, style: Style) -> String {
    let mut out = String::new();
    Printer { style }.expr(e, &mut out, Prec::Lowest);
    out
}

/// Prints a number on its own.
pub fn number(n: &Number, style: Style) -> String {
    print(&Expr::Num(n.clone()), style)
}

#[derive(Clone, Copy, Debug, PartialEq, Eq, PartialOrd, Ord)]
enum Prec {
    Lowest,
    Sum,
    Product,
    Unary,
    Power,
    Atom,
}

struct Printer {
    style: Style,
}

/// A term that prints with a leading minus: a negative number, or a product
/// whose numeric coefficient is negative. Shared by every printer (text,
/// MathML) and by the code that orders a sum for reading.
pub fn is_negative_term(e: &Expr) -> bool {
    match e {
        Expr::Num(n) => n.is_negative(),
        Expr::Mul(xs) => matches!(xs.first(), Some(Expr::Num(n)) if n.is_negative()),
        _ => false,
    }
}

/// The term with its leading sign flipped (`−2·t` → `2·t`), as a printer
/// writes `a − b` for `a + (−b)`.
pub fn negate_term(e: &Expr) -> Expr {
    match e {
        Expr::Num(n) => Expr::Num(n.neg()),
        Expr::Mul(xs) => {
            let mut xs = xs.clone();
            if let Some(Expr::Num(n)) = xs.first() {
                let n = n.neg();
                if n.is_one() {
                    xs.remove(0);
                } else {
                    xs[0] = Expr::Num(n);
                }
            }
            // The factors as they are: a product nested among them is a
            // display form's bracketed coefficient, −(g/l)·x, which
            // `Expr::mul` would splice back into g·x/l.
            match <[Expr; 1]>::try_from(xs) {
                Ok([one]) => one,
                Err(xs) if xs.is_empty() => Expr::int(1),
                Err(xs) => Expr::Mul(xs),
            }
        }
        other => other.clone(),
    }
}

/// Whether a typed decimal prints as one ([`decimal_string`] is `Some`),
/// decided without printing it when the value is held in machine words.
fn prints_as_decimal(n: &Number) -> bool {
    if !n.is_decimal() {
        return false;
    }
    match n.as_i64_fraction() {
        Some((_, q)) => decimal_places(q).is_some(),
        None => decimal_string(n).is_some(),
    }
}

/// The number of decimal places of 1/q when q = 2^a·5^b with both at most
/// 30 (max(a, b)); `None` otherwise.
fn decimal_places(q: i64) -> Option<u32> {
    let twos = q.trailing_zeros();
    let mut d = q >> twos;
    let mut fives = 0u32;
    while fives <= 30 && d != 0 && d % 5 == 0 {
        d /= 5;
        fives += 1;
    }
    (d == 1 && twos <= 30 && fives <= 30).then_some(twos.max(fives))
}

/// A decimal rendering of a rational whose denominator is 2^a·5^b, when it
/// is short enough to be what a person typed.
fn decimal_string(n: &Number) -> Option<String> {
    // Fast path: a value held in machine words, with at most 18 decimals so
    // that scaling it stays inside 128 bits (a 12-digit calculator decimal
    // is one; printing it through big integers was ~7% of grading it).
    if let Some((p, q)) = n.as_i64_fraction() {
        let digits = decimal_places(q)?;
        if digits <= 18 {
            let scaled = i128::from(p) * 10i128.pow(digits) / i128::from(q);
            return Some(place_point(
                scaled.unsigned_abs().to_string(),
                digits,
                scaled < 0,
            ));
        }
    }
    let v = n.value();
    let mut d = v.denom().clone();
    // More than 30 factors of 2 or of 5 means more than 30 decimals, which
    // are not printed: stop counting there. (Dividing out each factor of a
    // denominator 10⁴⁰⁰⁰ one at a time made printing it quadratic.)
    let twos = d.trailing_zeros().unwrap_or(0);
    if twos > 30 {
        return None;
    }
    d >>= twos;
    let mut fives = 0u32;
    let five = BigInt::from(5);
    while fives <= 30 && (&d % &five).is_zero() {
        d /= &five;
        fives += 1;
    }
    if !d.is_one() {
        return None;
    }
    let digits = (twos as u32).max(fives);
    if digits > 30 {
        return None;
    }
    let scale = num_traits::pow(BigInt::from(10), digits as usize);
    let scaled = v.numer() * &scale / v.denom();
    Some(place_point(
        scaled.abs().to_string(),
        digits,
        scaled.is_negative(),
    ))
}

/// The digits of |n|·10^digits with the decimal point put back.
fn place_point(s: String, digits: u32, negative: bool) -> String {
    let digits = digits as usize;
    let mut out = String::with_capacity(s.len() + digits + 3);
    if negative {
        out.push('-');
    }
    if digits == 0 {
        out.push_str(&s);
        return out;
    }
    // Zeros in front so that there is a digit before the point, then the
    // point `digits` places from the end.
    let zeros = (digits + 1).saturating_sub(s.len());
    let total = s.len() + zeros;
    let bytes = s.as_bytes();
    for i in 0..total {
        if i == total - digits {
            out.push('.');
        }
        out.push(if i < zeros {
            '0'
        } else {
            char::from(bytes[i - zeros])
        });
    }
    out
}

impl Printer {
    fn minus(&self) -> &'static str {
        match self.style {
            Style::Unicode => "−",
            _ => "-",
        }
    }

    fn open(&self, out: &mut String) {
        out.push_str(if self.style == Style::Latex {
            "\\left("
        } else {
            "("
        });
    }
    fn close(&self, out: &mut String) {
        out.push_str(if self.style == Style::Latex {
            "\\right)"
        } else {
            ")"
        });
    }

    fn wrapped(&self, e: &Expr, out: &mut String, at: Prec, needed: Prec) {
        if at > needed {
            self.open(out);
            self.expr(e, out, Prec::Lowest);
            self.close(out);
        } else {
            self.expr(e, out, at);
        }
    }

    fn expr(&self, e: &Expr, out: &mut String, at: Prec) {
        match e {
            Expr::Num(n) => self.num(n, out, at),
            Expr::Const(Constant::Pi) => out.push_str(match self.style {
                Style::Ascii => "pi",
                Style::Unicode => "π",
                Style::Latex => "\\pi",
            }),
            Expr::Const(Constant::E) => out.push_str(match self.style {
                Style::Ascii => "exp(1)",
                _ => "e",
            }),
            Expr::Sym(s) => self.symbol(s, out),
            Expr::Deriv(name, order) => self.deriv(name, *order, out),
            Expr::Add(xs) => self.wrap_if(at > Prec::Sum, out, |p, out| p.sum(xs, out)),
            Expr::Mul(xs) => {
                if is_negative_term(e) {
                    // `-2*t` reads as (−2)·t, which equals −(2t): no brackets.
                    self.wrap_if(at > Prec::Unary, out, |p, out| {
                        out.push_str(p.minus());
                        p.negated(e, out, Prec::Product);
                    });
                } else {
                    self.wrap_if(at > Prec::Product, out, |p, out| p.product_factors(xs, out));
                }
            }
            Expr::Pow(b, x) => self.power(b, x, out, at),
            Expr::Call(f, a) => self.call(*f, a, out),
        }
    }

    fn wrap_if(&self, wrap: bool, out: &mut String, body: impl FnOnce(&Printer, &mut String)) {
        if wrap {
            self.open(out);
            body(self, out);
            self.close(out);
        } else {
            body(self, out);
        }
    }

    fn symbol(&self, s: &str, out: &mut String) {
        if self.style == Style::Latex {
            out.push_str(&latex_symbol(s));
        } else {
            out.push_str(s);
        }
    }

    fn deriv(&self, name: &str, order: u32, out: &mut String) {
        self.symbol(name, out);
        match self.style {
            Style::Latex => {
                if order > 0 {
                    out.push('^');
                    out.push('{');
                    for _ in 0..order {
                        out.push_str("\\prime");
                    }
                    out.push('}');
                }
            }
            Style::Unicode => {
                for _ in 0..order {
                    out.push('′');
                }
            }
            Style::Ascii => {
                for _ in 0..order {
                    out.push('\'');
                }
            }
        }
    }

    fn num(&self, n: &Number, out: &mut String, at: Prec) {
        let negative = n.is_negative();
        if let Some(text) = plain_digits(n) {
            let scientific = scientific(&text).filter(|_| self.style != Style::Ascii);
            // `6.674·10⁻¹¹` is a product and `10⁻⁶` a power: bracketed
            // where those would be.
            let wrap = match (negative, &scientific) {
                (true, _) => at > Prec::Unary,
                (false, Some((mantissa, _))) if mantissa == "1" => at > Prec::Power,
                (false, Some(_)) => at > Prec::Product,
                (false, None) => false,
            };
            self.wrap_if(wrap, out, |p, out| {
                if negative {
                    out.push_str(p.minus());
                }
                p.magnitude(&text, out);
            });
            return;
        }
        let (numer, denom) = n.magnitude_strings();
        let body = |p: &Printer, out: &mut String| {
            if negative {
                out.push_str(p.minus());
            }
            if p.style == Style::Latex {
                out.push_str("\\frac{");
                p.magnitude(&numer, out);
                out.push_str("}{");
                p.magnitude(&denom, out);
                out.push('}');
            } else {
                p.magnitude(&numer, out);
                out.push('/');
                let bracket = p.style == Style::Unicode
                    && scientific(&denom).is_some_and(|(mantissa, _)| mantissa != "1");
                p.wrap_if(bracket, out, |p, out| p.magnitude(&denom, out));
            }
        };
        let wrap = if self.style == Style::Latex {
            negative && at > Prec::Unary
        } else {
            at > Prec::Product || (negative && at > Prec::Unary)
        };
        self.wrap_if(wrap, out, body);
    }

    /// The digits of a number's magnitude (`602200000000000000000000`,
    /// `0.00000000006674`), in scientific notation when [`scientific`] says
    /// so: `6.022e23` (which reads back as typed), `6.022·10²³`,
    /// `6.022 \times 10^{23}`.
    fn magnitude(&self, plain: &str, out: &mut String) {
        let Some((mantissa, exponent)) = scientific(plain) else {
            out.push_str(plain);
            return;
        };
        match self.style {
            Style::Ascii => out.push_str(&format!("{mantissa}e{exponent}")),
            Style::Unicode => {
                if mantissa != "1" {
                    out.push_str(&mantissa);
                    out.push('·');
                }
                out.push_str("10");
                for c in exponent.to_string().chars() {
                    out.push(if c == '-' {
                        '⁻'
                    } else {
                        superscript_digit(c)
                    });
                }
            }
            Style::Latex => {
                if mantissa != "1" {
                    out.push_str(&mantissa);
                    out.push_str(" \\times ");
                }
                out.push_str(&format!("10^{{{exponent}}}"));
            }
        }
    }

    fn sum(&self, xs: &[Expr], out: &mut String) {
        for (i, x) in xs.iter().enumerate() {
            if i == 0 {
                self.expr(x, out, Prec::Sum);
                continue;
            }
            if is_negative_term(x) {
                out.push(' ');
                out.push_str(self.minus());
                out.push(' ');
                self.negated(x, out, Prec::Product);
            } else {
                out.push_str(" + ");
                self.expr(x, out, Prec::Product);
            }
        }
    }

    /// Prints [`negate_term`]`(e)` at `at` without building it (a product's
    /// factors are borrowed, not copied: printing copied every subtree at
    /// every level of a nested answer).
    fn negated(&self, e: &Expr, out: &mut String, at: Prec) {
        let Expr::Mul(xs) = e else {
            return self.expr(&negate_term(e), out, at);
        };
        let mut factors: Vec<Cow<Expr>> = Vec::with_capacity(xs.len());
        for (i, x) in xs.iter().enumerate() {
            match x {
                Expr::Num(n) if i == 0 => {
                    let n = n.neg();
                    if !n.is_one() {
                        factors.push(Cow::Owned(Expr::Num(n)));
                    }
                }
                other => factors.push(Cow::Borrowed(other)),
            }
        }
        match factors.as_slice() {
            [] => self.expr(&Expr::int(1), out, at),
            [one] => self.expr(one, out, at),
            _ => self.wrap_if(at > Prec::Product, out, |p, out| {
                p.product_factors(&factors, out)
            }),
        }
    }

    fn product_factors<E: Borrow<Expr>>(&self, xs: &[E], out: &mut String) {
        let mut numer: Vec<Cow<Expr>> = Vec::new();
        let mut denom: Vec<Cow<Expr>> = Vec::new();
        for x in xs {
            match x.borrow() {
                Expr::Num(n) if !(n.is_integer() || prints_as_decimal(n)) => {
                    let (p, q) = n.numerator_denominator();
                    if !p.is_one() {
                        numer.push(Cow::Owned(Expr::Num(p)));
                    }
                    denom.push(Cow::Owned(Expr::Num(q)));
                }
                Expr::Pow(b, e) if matches!(&**e, Expr::Num(n) if n.is_negative()) => {
                    let positive = match &**e {
                        Expr::Num(n) => n.neg(),
                        _ => Number::one(),
                    };
                    if positive.is_one() {
                        denom.push(Cow::Borrowed(&**b));
                    } else {
                        denom.push(Cow::Owned(Expr::pow((**b).clone(), Expr::Num(positive))));
                    }
                }
                other => numer.push(Cow::Borrowed(other)),
            }
        }
        if denom.is_empty() {
            self.factors(&numer, out);
            return;
        }
        if self.style == Style::Latex {
            out.push_str("\\frac{");
            if numer.is_empty() {
                out.push('1');
            } else if numer.len() == 1 {
                self.expr(&numer[0], out, Prec::Lowest);
            } else {
                self.factors(&numer, out);
            }
            out.push_str("}{");
            if denom.len() == 1 {
                self.expr(&denom[0], out, Prec::Lowest);
            } else {
                self.factors(&denom, out);
            }
            out.push('}');
            return;
        }
        if numer.is_empty() {
            out.push('1');
        } else if numer.len() == 1 {
            self.expr(&numer[0], out, Prec::Product);
        } else {
            self.factors(&numer, out);
        }
        out.push('/');
        if denom.len() == 1 {
            self.expr(&denom[0], out, Prec::Power);
        } else {
            self.open(out);
            self.factors(&denom, out);
            self.close(out);
        }
    }

    fn factors(&self, xs: &[Cow<Expr>], out: &mut String) {
        for (i, x) in xs.iter().enumerate() {
            let x: &Expr = x;
            if i > 0 {
                out.push_str(match self.style {
                    Style::Ascii => "*",
                    Style::Unicode => "·",
                    Style::Latex => {
                        if matches!(x, Expr::Num(_)) {
                            " \\cdot "
                        } else {
                            " "
                        }
                    }
                });
            }
            // A negative factor after the first needs brackets: 2*(-3). So
            // does a product nested in the product, which `Expr::mul` never
            // builds (it flattens): only a display form does, to keep a
            // coefficient whole, the pendulum's (g/l)·x (8.5.12).
            let at = if i > 0 && is_negative_term(x) || matches!(x, Expr::Mul(_)) {
                Prec::Atom
            } else {
                Prec::Product
            };
            // Sums inside products need brackets; so do fractions in ASCII
            // (2*(1/3)) to keep left-to-right reading unambiguous.
            self.wrapped(x, out, at, Prec::Product);
        }
    }

    fn power(&self, b: &Expr, x: &Expr, out: &mut String, at: Prec) {
        if let Expr::Num(n) = x {
            if n.is_half() {
                self.sqrt(b, out);
                return;
            }
            if n.is_negative() {
                // A lone reciprocal: print as a fraction.
                self.wrap_if(at > Prec::Product, out, |p, out| {
                    p.product_factors(&[Expr::pow(b.clone(), x.clone())], out)
                });
                return;
            }
        }
        self.wrap_if(at > Prec::Power, out, |p, out| {
            // The base binds tighter than `^` needs: atoms only, and a
            // negative number or a power in brackets (`^` is right-assoc).
            let base_atomic = match b {
                Expr::Num(n) => {
                    n.is_integer() && !n.is_negative()
                        || (!n.is_negative() && prints_as_decimal(n))
                }
                Expr::Sym(_) | Expr::Const(Constant::Pi) | Expr::Deriv(..) => true,
                // exp prints as `e^(u)` outside ASCII, itself a power: without
                // brackets exp(t)^t printed `e^(t)^t`, which reads e^(t^t)
                // (and `e^{t}^{t}` is a LaTeX error).
                Expr::Call(Func::Exp, _) => p.style == Style::Ascii,
                Expr::Call(..) => true,
                _ => false,
            };
            if base_atomic {
                p.expr(b, out, Prec::Atom);
            } else {
                p.open(out);
                p.expr(b, out, Prec::Lowest);
                p.close(out);
            }
            match p.style {
                Style::Latex => {
                    out.push_str("^{");
                    p.expr(x, out, Prec::Lowest);
                    out.push('}');
                }
                Style::Unicode if matches!(x, Expr::Num(n) if n.is_integer() && !n.is_negative() && n.to_i64().is_some_and(|v| v < 1000)) => {
                    // Small powers as superscripts: t², s³.
                    let digits = match x {
                        Expr::Num(n) => n.to_i64().unwrap_or(0).to_string(),
                        _ => String::new(),
                    };
                    out.extend(digits.chars().map(superscript_digit));
                }
                _ => {
                    out.push('^');
                    let exponent_atomic = match x {
                        Expr::Num(n) => n.is_integer() && !n.is_negative(),
                        Expr::Sym(_) | Expr::Const(Constant::Pi) => true,
                        _ => false,
                    };
                    if exponent_atomic {
                        p.expr(x, out, Prec::Atom);
                    } else {
                        p.open(out);
                        p.expr(x, out, Prec::Lowest);
                        p.close(out);
                    }
                }
            }
        });
    }

    fn sqrt(&self, b: &Expr, out: &mut String) {
        match self.style {
            Style::Ascii => {
                out.push_str("sqrt(");
                self.expr(b, out, Prec::Lowest);
                out.push(')');
            }
            Style::Unicode => {
                out.push('√');
                let simple = matches!(b, Expr::Num(n) if n.is_integer() && !n.is_negative())
                    || matches!(b, Expr::Sym(_) | Expr::Const(_));
                if simple {
                    self.expr(b, out, Prec::Atom);
                } else {
                    out.push('(');
                    self.expr(b, out, Prec::Lowest);
                    out.push(')');
                }
            }
            Style::Latex => {
                out.push_str("\\sqrt{");
                self.expr(b, out, Prec::Lowest);
                out.push('}');
            }
        }
    }

    fn call(&self, f: Func, a: &Expr, out: &mut String) {
        match (self.style, f) {
            (Style::Unicode, Func::Exp) => {
                out.push_str("e^(");
                self.expr(a, out, Prec::Lowest);
                out.push(')');
            }
            (Style::Latex, Func::Exp) => {
                out.push_str("e^{");
                self.expr(a, out, Prec::Lowest);
                out.push('}');
            }
            (Style::Latex, Func::Abs) => {
                out.push_str("\\left|");
                self.expr(a, out, Prec::Lowest);
                out.push_str("\\right|");
            }
            (Style::Latex, _) => {
                let name = match f {
                    Func::Ln => "\\ln",
                    Func::Sin => "\\sin",
                    Func::Cos => "\\cos",
                    Func::Tan => "\\tan",
                    Func::Sinh => "\\sinh",
                    Func::Cosh => "\\cosh",
                    Func::Tanh => "\\tanh",
                    Func::Asin => "\\arcsin",
                    Func::Acos => "\\arccos",
                    Func::Atan => "\\arctan",
                    Func::Exp | Func::Abs => "",
                };
                out.push_str(name);
                out.push_str("\\left(");
                self.expr(a, out, Prec::Lowest);
                out.push_str("\\right)");
            }
            (_, _) => {
                let name = if self.style == Style::Unicode && f == Func::Ln {
                    "ln"
                } else {
                    f.name()
                };
                out.push_str(name);
                out.push('(');
                self.expr(a, out, Prec::Lowest);
                out.push(')');
            }
        }
    }
}

/// The digits of |n| when it prints without a fraction bar: an integer, or
/// a decimal as typed (when short enough, see `decimal_string`); `None` for
/// a fraction. Shared by every printer (text, MathML), so that all agree on
/// when a rational is shown as a decimal.
pub fn plain_digits(n: &Number) -> Option<String> {
    if let Some((p, 1)) = n.as_i64_fraction() {
        Some(p.unsigned_abs().to_string())
    } else if n.is_integer() {
        Some(n.magnitude_strings().0)
    } else if n.is_decimal() {
        decimal_string(&n.abs()).or_else(|| long_decimal(&n.abs()))
    } else {
        None
    }
}

/// The digits of a decimal of more than 30 places (`1.80925139433e-75`, a
/// rounded value far from 1) when they print in scientific notation, which
/// is short; `None` for any other (a fraction is printed instead, as for a
/// decimal of 31 places and 20 significant digits). At most 400 places:
/// beyond, no double's value is meant.
fn long_decimal(n: &Number) -> Option<String> {
    let v = n.value();
    let mut d = v.denom().clone();
    let twos = d.trailing_zeros().unwrap_or(0);
    if twos > 400 {
        return None;
    }
    d >>= twos;
    let mut fives = 0u64;
    let five = BigInt::from(5);
    while fives <= 400 && (&d % &five).is_zero() {
        d /= &five;
        fives += 1;
    }
    let digits = twos.max(fives);
    if !d.is_one() || digits > 400 {
        return None;
    }
    let scaled = v.numer() * num_traits::pow(BigInt::from(10), digits as usize) / v.denom();
    let plain = place_point(scaled.abs().to_string(), digits as u32, false);
    scientific(&plain).map(|_| plain)
}

/// The digits of a number printed without a fraction bar (`602200000000000000000000`,
/// `0.00000000006674`, no sign) as a mantissa and a power of ten (`6.022`,
/// 23), when they are outside 1e-5 ≤ |v| < 1e16, where [`float`] switches
/// to scientific notation too, and have at most 17 significant digits, as
/// a person types them (`6.674e-11`, a physical constant): a number of more
/// digits (2¹⁰⁰ exactly) is printed as it is, since no shorter exact form
/// exists. `None` for zero and for everything else.
pub fn scientific(plain: &str) -> Option<(String, i64)> {
    let (whole, fraction) = plain.split_once('.').unwrap_or((plain, ""));
    // Every number a report prints comes here: most are short, and are
    // decided without looking at their digits.
    if whole.len() < 17 && !plain.starts_with("0.00000") {
        return None;
    }
    let digits: Vec<u8> = whole.bytes().chain(fraction.bytes()).collect();
    if !digits.iter().all(u8::is_ascii_digit) {
        return None;
    }
    let first = digits.iter().position(|&d| d != b'0')?;
    let last = digits.iter().rposition(|&d| d != b'0')?;
    let exponent = whole.len() as i64 - 1 - first as i64;
    let significant = &digits[first..=last];
    if (-5..16).contains(&exponent) || significant.len() > 17 {
        return None;
    }
    let mut mantissa = String::with_capacity(significant.len() + 1);
    mantissa.push(char::from(significant[0]));
    if significant.len() > 1 {
        mantissa.push('.');
        mantissa.extend(significant[1..].iter().map(|&d| char::from(d)));
    }
    Some((mantissa, exponent))
}

/// A double in the shortest form that reads back to the same value
/// (scientific notation outside 1e-5 ≤ |v| < 1e16).
pub fn float(v: f64) -> String {
    if v.is_nan() {
        return "NaN".to_string();
    }
    if v.is_infinite() {
        return if v > 0.0 { "inf" } else { "-inf" }.to_string();
    }
    let a = v.abs();
    if a != 0.0 && !(1e-5..1e16).contains(&a) {
        return format!("{v:e}");
    }
    if v == v.trunc() {
        return format!("{}", v.to_i64().unwrap_or(0));
    }
    format!("{v}")
}

fn superscript_digit(c: char) -> char {
    match c {
        '0' => '⁰',
        '1' => '¹',
        '2' => '²',
        '3' => '³',
        '4' => '⁴',
        '5' => '⁵',
        '6' => '⁶',
        '7' => '⁷',
        '8' => '⁸',
        _ => '⁹',
    }
}

/// The Greek letters and their LaTeX commands: the
/// one table the LaTeX printer writes Greek with and the parser reads
/// `\omega` by. A letter may have several rows (φ is `\phi` and `\varphi`)
/// and a command several letters (`\phi` prints φ and ϕ): the first row of
/// a letter is how it prints, the first row of a command how it reads.
/// Capitals that look Latin (Α, Β, …) have no command; see
/// [`latex_symbol`].
pub const GREEK: [(char, &str); 40] = [
    ('α', "\\alpha"),
    ('β', "\\beta"),
    ('γ', "\\gamma"),
    ('δ', "\\delta"),
    ('ε', "\\epsilon"),
    ('ε', "\\varepsilon"),
    ('ζ', "\\zeta"),
    ('η', "\\eta"),
    ('θ', "\\theta"),
    ('ϑ', "\\vartheta"),
    ('ι', "\\iota"),
    ('κ', "\\kappa"),
    ('λ', "\\lambda"),
    ('μ', "\\mu"),
    ('ν', "\\nu"),
    ('ξ', "\\xi"),
    ('π', "\\pi"),
    ('ρ', "\\rho"),
    ('σ', "\\sigma"),
    ('ς', "\\varsigma"),
    ('τ', "\\tau"),
    ('υ', "\\upsilon"),
    ('φ', "\\phi"),
    ('φ', "\\varphi"),
    ('ϕ', "\\phi"),
    ('χ', "\\chi"),
    ('ψ', "\\psi"),
    ('ω', "\\omega"),
    ('Γ', "\\Gamma"),
    ('Δ', "\\Delta"),
    ('Θ', "\\Theta"),
    ('Λ', "\\Lambda"),
    ('Ξ', "\\Xi"),
    ('Π', "\\Pi"),
    ('Σ', "\\Sigma"),
    ('Υ', "\\Upsilon"),
    ('ϒ', "\\Upsilon"),
    ('Φ', "\\Phi"),
    ('Ψ', "\\Psi"),
    ('Ω', "\\Omega"),
];

/// Greek letters that LaTeX writes as the (upright) Latin letter they look
/// like.
const GREEK_AS_LATIN: [(char, &str); 14] = [
    ('Α', "\\mathrm{A}"),
    ('Β', "\\mathrm{B}"),
    ('Ε', "\\mathrm{E}"),
    ('Ζ', "\\mathrm{Z}"),
    ('Η', "\\mathrm{H}"),
    ('Ι', "\\mathrm{I}"),
    ('Κ', "\\mathrm{K}"),
    ('Μ', "\\mathrm{M}"),
    ('Ν', "\\mathrm{N}"),
    ('Ο', "\\mathrm{O}"),
    ('Ρ', "\\mathrm{P}"),
    ('Τ', "\\mathrm{T}"),
    ('Χ', "\\mathrm{X}"),
    ('ο', "\\mathrm{o}"),
];

/// The Greek letter LaTeX's `\command` stands for (`omega` → ω), from
/// [`GREEK`].
pub fn greek_letter(command: &str) -> Option<char> {
    GREEK
        .iter()
        .find(|(_, c)| c.strip_prefix('\\') == Some(command))
        .map(|&(g, _)| g)
}

/// The LaTeX of a symbol's name, always ASCII, so that it compiles under
/// pdflatex and KaTeX's strict mode whatever the name: `x0` → `x_{0}`,
/// `v_0` → `v_{0}`, `ω` and `omega` → `\omega`, `ω_0` → `\omega_{0}`,
/// `ab` → `\mathrm{ab}`. The subscript starts at the first digit or `_`
/// after the first character. A letter LaTeX has no command for becomes its
/// code point in text (`é` → `\text{U+00E9}`, and so does any character
/// LaTeX treats specially): visible, never an error.
pub fn latex_symbol(name: &str) -> String {
    let split = name
        .char_indices()
        .skip(1)
        .find(|(_, c)| c.is_ascii_digit() || *c == '_')
        .map(|(i, _)| i);
    let (head, tail) = match split {
        Some(i) => name.split_at(i),
        None => (name, ""),
    };
    let mut out = latex_head(head);
    let tail = tail.trim_start_matches('_');
    if !tail.is_empty() {
        out.push_str("_{");
        out.push_str(&latex_letters(tail));
        out.push('}');
    }
    out
}

/// The head of a name: a spelled-out Greek letter (`omega`, `Delta`) is its
/// command, one letter is itself, several ASCII letters are upright.
fn latex_head(head: &str) -> String {
    if let Some(&(_, command)) = GREEK
        .iter()
        .find(|(_, c)| c.strip_prefix('\\') == Some(head))
    {
        return command.to_string();
    }
    if head.chars().count() > 1 && head.is_ascii() {
        return format!("\\mathrm{{{head}}}");
    }
    latex_letters(head)
}

/// Each character in its LaTeX form, a space after each command so that a
/// letter after it does not extend the command's name (`\alpha b`).
fn latex_letters(text: &str) -> String {
    let mut out = String::new();
    let mut after_command = false;
    for c in text.chars() {
        let piece = latex_char(c);
        if after_command && piece.starts_with(|l: char| l.is_ascii_alphanumeric()) {
            out.push(' ');
        }
        after_command =
            piece.starts_with('\\') && piece.ends_with(|l: char| l.is_ascii_alphabetic());
        out.push_str(&piece);
    }
    out
}

/// One character of a name in LaTeX.
fn latex_char(c: char) -> String {
    if c.is_ascii_alphanumeric() {
        return c.to_string();
    }
    if c == '_' {
        return "\\_".to_string();
    }
    match latex_letter(c) {
        Some(command) => command.to_string(),
        None => format!("\\text{{U+{:04X}}}", u32::from(c)),
    }
}

/// The LaTeX for a Greek letter typed as itself (`θ` → `\theta`, `Α` →
/// `\mathrm{A}`), from [`GREEK`], for writers that put letters into LaTeX
/// text.
pub fn latex_letter(c: char) -> Option<&'static str> {
    GREEK
        .iter()
        .chain(&GREEK_AS_LATIN)
        .find(|(g, _)| *g == c)
        .map(|&(_, command)| command)
}
