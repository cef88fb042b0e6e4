//! MathML Core for expressions, beside the ASCII, Unicode and LaTeX
//! printers of [`crate::symbolic::print`]: browsers render it natively
//! (Chromium since 109, Firefox, Safari), with no script or font fetched,
//! and screen readers can read its structure.
//!
//! The walk mirrors the LaTeX printer's choices, so the page shows what a
//! LaTeX document would: negative terms as subtraction, negative powers and
//! fractions as `<mfrac>`, `u^(1/2)` as `<msqrt>`, `exp(u)` as e to the u,
//! invisible times between factors (a `·` before a number), and Greek names
//! (`omega`) as their letters. Every piece of text is escaped, although
//! names reaching here come from the grammar and hold no markup.
//!
//! ```
//! use oscillate::render::mathml;
//! use oscillate::syntax::{read_expression, Context, Mode};
//!
//! let e = read_expression("2t e^(-t)", &Context::new(Mode::Expression, &[])).unwrap().value;
//! assert_eq!(
//!     mathml::inner(&e),
//!     "<mn>2</mn><mo>&#x2062;</mo><mi>t</mi><mo>&#x2062;</mo>\
//!      <msup><mi>e</mi><mrow><mo>−</mo><mi>t</mi></mrow></msup>"
//! );
//! ```

use super::markup::{citation_text, Fragment, Markup};
use crate::symbolic::formula::{Formula, Rel};
use crate::symbolic::print::{is_negative_term, negate_term, plain_digits, scientific};
use crate::symbolic::{Constant, Expr, Func, Number};

/// Markup (words, mathematics, citations) as HTML: words and citations
/// escaped, each piece of mathematics an inline `<math>`. This is the web
/// page's renderer of derivation steps, notes and feedback, beside
/// `text.rs`, `latex.rs` and `markdown.rs`.
pub fn markup(m: &Markup) -> String {
    let mut out = String::new();
    for f in &m.0 {
        match f {
            Fragment::Text(t) => out.push_str(&escape(t)),
            Fragment::Math(formula) => out.push_str(&wrap(&formula_inner(formula), false)),
            Fragment::Cite(c) => out.push_str(&escape(&citation_text(c))),
        }
    }
    out
}

/// A formula as one inline `<math>`.
pub fn formula(f: &Formula) -> String {
    wrap(&formula_inner(f), false)
}

/// A formula as `<math display="block">`.
pub fn formula_block(f: &Formula) -> String {
    wrap(&formula_inner(f), true)
}

fn relation(rel: Rel) -> &'static str {
    match rel {
        Rel::Eq => "=",
        Rel::Approx => "≈",
        Rel::Lt => "&lt;",
        Rel::Gt => "&gt;",
        Rel::Le => "≤",
        Rel::Ge => "≥",
        Rel::Ne => "≠",
        Rel::Implies => "⇒",
    }
}

/// The MathML of a formula without the `<math>` element.
pub fn formula_inner(f: &Formula) -> String {
    let mut out = String::new();
    write_formula(f, &mut out);
    out
}

fn write_formula(f: &Formula, out: &mut String) {
    match f {
        Formula::Expr(e) => out.push_str(&inner(e)),
        Formula::Chain(first, rest) => {
            write_formula(first, out);
            for (rel, next) in rest {
                out.push_str(&format!("<mo>{}</mo>", relation(*rel)));
                write_formula(next, out);
            }
        }
        Formula::PlusMinus(a, b) => {
            if let Some(a) = a {
                write_formula(a, out);
            }
            out.push_str("<mo>±</mo>");
            write_formula(b, out);
        }
        Formula::Complex { re, im, plus_minus } => {
            out.push_str(&complex_inner(re, im, *plus_minus));
        }
        Formula::Seq(items) => {
            for (i, item) in items.iter().enumerate() {
                if i > 0 {
                    out.push_str("<mspace width=\"0.5em\"></mspace>");
                }
                write_formula(item, out);
            }
        }
        Formula::Sum(items) => {
            for (i, item) in items.iter().enumerate() {
                if i > 0 {
                    out.push_str("<mo>+</mo>");
                }
                write_formula(item, out);
            }
        }
        Formula::List(items) => {
            for (i, item) in items.iter().enumerate() {
                if i > 0 {
                    out.push_str("<mo separator=\"true\">,</mo>");
                }
                write_formula(item, out);
            }
        }
        Formula::System(lines) => {
            // One row per equation, braced on the left, as `cases` is.
            out.push_str("<mrow><mo stretchy=\"true\">{</mo><mtable columnalign=\"left\">");
            for line in lines {
                out.push_str("<mtr><mtd>");
                write_formula(line, out);
                out.push_str("</mtd></mtr>");
            }
            out.push_str("</mtable></mrow>");
        }
        Formula::Words(w) => out.push_str(&format!("<mtext>{}</mtext>", escape(w))),
        Formula::Apply { name, primes, arg } => {
            out.push_str("<mrow>");
            let mut head = String::new();
            Printer.deriv(name, *primes, &mut head);
            out.push_str(&head);
            out.push_str("<mo>&#x2061;</mo><mrow><mo>(</mo>");
            write_formula(arg, out);
            out.push_str("<mo>)</mo></mrow></mrow>");
        }
    }
}

/// `<math>` around `e`, inline.
pub fn math(e: &Expr) -> String {
    wrap(&inner(e), false)
}

/// `<math display="block">` around `e`.
pub fn math_block(e: &Expr) -> String {
    wrap(&inner(e), true)
}

/// `lhs = rhs` as one inline `<math>`.
pub fn equation(lhs: &Expr, rhs: &Expr) -> String {
    wrap(&format!("{}<mo>=</mo>{}", inner(lhs), inner(rhs)), false)
}

/// `name(t) = e` as one inline `<math>`, for a solution x(t).
pub fn function_of_t(name: &str, e: &Expr) -> String {
    wrap(
        &format!(
            "{}<mo>&#x2061;</mo><mrow><mo>(</mo><mi>t</mi><mo>)</mo></mrow><mo>=</mo>{}",
            symbol(name),
            inner(e)
        ),
        false,
    )
}

/// `re ± im·i` (a root of the characteristic equation) as one inline
/// `<math>`; a zero imaginary part prints the real part alone, a zero real
/// part the imaginary one alone.
pub fn complex(re: &Expr, im: &Expr) -> String {
    wrap(&complex_inner(re, im, false), false)
}

/// `re ± im·i` without the `<math>` element; with `plus_minus`, `±` in place
/// of the imaginary part's sign.
fn complex_inner(re: &Expr, im: &Expr, plus_minus: bool) -> String {
    if im.is_zero() {
        return inner(re);
    }
    let negative = is_negative_term(im);
    let magnitude = if negative {
        negate_term(im)
    } else {
        im.clone()
    };
    let imaginary = if magnitude.is_one() {
        "<mi>i</mi>".to_string()
    } else {
        let mut out = String::new();
        Printer.expr(&magnitude, &mut out, Prec::Product);
        out.push_str("<mo>&#x2062;</mo><mi>i</mi>");
        out
    };
    let sign = if plus_minus {
        "±"
    } else if negative {
        "−"
    } else {
        "+"
    };
    if re.is_zero() {
        if plus_minus || negative {
            format!("<mo>{sign}</mo>{imaginary}")
        } else {
            imaginary
        }
    } else {
        format!("{}<mo>{sign}</mo>{imaginary}", inner(re))
    }
}

/// The MathML of `e` without the `<math>` element, for composing.
pub fn inner(e: &Expr) -> String {
    let mut out = String::new();
    Printer.expr(e, &mut out, Prec::Lowest);
    out
}

fn wrap(body: &str, block: bool) -> String {
    let display = if block { " display=\"block\"" } else { "" };
    format!("<math{display}><mrow>{body}</mrow></math>")
}

/// Escapes text for an element's content or an attribute value.
pub fn escape(text: &str) -> String {
    let mut out = String::with_capacity(text.len());
    for ch in text.chars() {
        match ch {
            '&' => out.push_str("&amp;"),
            '<' => out.push_str("&lt;"),
            '>' => out.push_str("&gt;"),
            '"' => out.push_str("&quot;"),
            '\'' => out.push_str("&#39;"),
            c => out.push(c),
        }
    }
    out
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

/// A number's digits as `<mn>`, in scientific notation (`6.674×10⁻¹¹`)
/// where the text printers use it ([`scientific`]).
fn magnitude(digits: &str, out: &mut String) {
    let Some((mantissa, exponent)) = scientific(digits) else {
        out.push_str(&format!("<mn>{digits}</mn>"));
        return;
    };
    if mantissa != "1" {
        out.push_str(&format!("<mn>{mantissa}</mn><mo>×</mo>"));
    }
    let power = if exponent < 0 {
        format!("<mrow><mo>−</mo><mn>{}</mn></mrow>", -exponent)
    } else {
        format!("<mn>{exponent}</mn>")
    };
    out.push_str(&format!("<msup><mn>10</mn>{power}</msup>"));
}

/// A Greek letter for a name spelled out (`omega` → ω), as the LaTeX
/// printer turns it into its command.
fn greek(name: &str) -> Option<&'static str> {
    Some(match name {
        "alpha" => "α",
        "beta" => "β",
        "gamma" => "γ",
        "delta" => "δ",
        "epsilon" => "ε",
        "zeta" => "ζ",
        "eta" => "η",
        "theta" => "θ",
        "kappa" => "κ",
        "lambda" => "λ",
        "mu" => "μ",
        "nu" => "ν",
        "xi" => "ξ",
        "rho" => "ρ",
        "sigma" => "σ",
        "tau" => "τ",
        "phi" => "φ",
        "chi" => "χ",
        "psi" => "ψ",
        "omega" => "ω",
        _ => return None,
    })
}

/// A symbol: `x0` and `v_0` as subscripts, Greek names as letters.
fn symbol(name: &str) -> String {
    if let Some(letter) = greek(name) {
        return format!("<mi>{letter}</mi>");
    }
    let split = name
        .char_indices()
        .find(|(_, c)| c.is_ascii_digit() || *c == '_')
        .map(|(i, _)| i)
        .filter(|i| *i > 0);
    if let Some(i) = split {
        let (head, tail) = name.split_at(i);
        let tail = tail.trim_start_matches('_');
        if !tail.is_empty() {
            let head = greek(head).map_or_else(|| escape(head), str::to_string);
            let sub = if tail.chars().all(|c| c.is_ascii_digit()) {
                format!("<mn>{}</mn>", escape(tail))
            } else {
                format!("<mi>{}</mi>", escape(tail))
            };
            return format!("<msub><mi>{head}</mi>{sub}</msub>");
        }
    }
    format!("<mi>{}</mi>", escape(name))
}

struct Printer;

impl Printer {
    fn open(&self, out: &mut String) {
        out.push_str("<mrow><mo>(</mo>");
    }
    fn close(&self, out: &mut String) {
        out.push_str("<mo>)</mo></mrow>");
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

    fn expr(&self, e: &Expr, out: &mut String, at: Prec) {
        match e {
            Expr::Num(n) => self.num(n, out, at),
            Expr::Const(Constant::Pi) => out.push_str("<mi>π</mi>"),
            Expr::Const(Constant::E) => out.push_str("<mi>e</mi>"),
            Expr::Sym(s) => out.push_str(&symbol(s)),
            Expr::Deriv(name, order) => self.deriv(name, *order, out),
            Expr::Add(xs) => self.wrap_if(at > Prec::Sum, out, |p, out| p.sum(xs, out)),
            Expr::Mul(xs) => {
                if is_negative_term(e) {
                    self.wrap_if(at > Prec::Unary, out, |p, out| {
                        out.push_str("<mo>−</mo>");
                        p.product(&negate_term(e), out, Prec::Product);
                    });
                } else {
                    self.wrap_if(at > Prec::Product, out, |p, out| p.product_factors(xs, out));
                }
            }
            Expr::Pow(b, x) => self.power(b, x, out, at),
            Expr::Call(f, a) => self.call(*f, a, out),
        }
    }

    fn deriv(&self, name: &str, order: u32, out: &mut String) {
        let primes = match order {
            0 => {
                out.push_str(&symbol(name));
                return;
            }
            1 => "′".to_string(),
            2 => "″".to_string(),
            3 => "‴".to_string(),
            n => "′".repeat(n as usize),
        };
        // The prime glyphs are raised already: as a superscript (`<msup>`)
        // Chromium shrinks them to a speck above the letter, so they follow
        // it at full size, without the spacing of an operator.
        out.push_str(&format!(
            "<mrow>{}<mo lspace=\"0\" rspace=\"0\">{primes}</mo></mrow>",
            symbol(name)
        ));
    }

    fn num(&self, n: &Number, out: &mut String, at: Prec) {
        let negative = n.is_negative();
        if let Some(digits) = plain_digits(n) {
            // `6.674×10⁻¹¹` is a product and `10⁻⁶` a power: bracketed where
            // those would be.
            let wrap = match scientific(&digits) {
                _ if negative => at > Prec::Unary,
                Some((mantissa, _)) if mantissa == "1" => at > Prec::Power,
                Some(_) => at > Prec::Product,
                None => false,
            };
            self.wrap_if(wrap, out, |_, out| {
                if negative {
                    out.push_str("<mo>−</mo>");
                }
                magnitude(&digits, out);
            });
            return;
        }
        let (numer, denom) = n.magnitude_strings();
        self.wrap_if(negative && at > Prec::Unary, out, |_, out| {
            if negative {
                out.push_str("<mo>−</mo>");
            }
            // Each of a fraction's two children is one element.
            out.push_str("<mfrac>");
            for digits in [&numer, &denom] {
                let several = scientific(digits).is_some();
                if several {
                    out.push_str("<mrow>");
                }
                magnitude(digits, out);
                if several {
                    out.push_str("</mrow>");
                }
            }
            out.push_str("</mfrac>");
        });
    }

    fn sum(&self, xs: &[Expr], out: &mut String) {
        for (i, x) in xs.iter().enumerate() {
            if i == 0 {
                self.expr(x, out, Prec::Sum);
            } else if is_negative_term(x) {
                out.push_str("<mo>−</mo>");
                self.expr(&negate_term(x), out, Prec::Product);
            } else {
                out.push_str("<mo>+</mo>");
                self.expr(x, out, Prec::Product);
            }
        }
    }

    fn product(&self, e: &Expr, out: &mut String, at: Prec) {
        match e {
            Expr::Mul(xs) => {
                self.wrap_if(at > Prec::Product, out, |p, out| p.product_factors(xs, out))
            }
            other => self.expr(other, out, at),
        }
    }

    fn product_factors(&self, xs: &[Expr], out: &mut String) {
        let mut numer: Vec<Expr> = Vec::new();
        let mut denom: Vec<Expr> = Vec::new();
        for x in xs {
            match x {
                Expr::Num(n) if plain_digits(n).is_none() => {
                    let (p, q) = n.numerator_denominator();
                    if !p.is_one() {
                        numer.push(Expr::Num(p));
                    }
                    denom.push(Expr::Num(q));
                }
                Expr::Pow(b, e) if matches!(&**e, Expr::Num(n) if n.is_negative()) => {
                    let positive = match &**e {
                        Expr::Num(n) => n.neg(),
                        _ => Number::one(),
                    };
                    if positive.is_one() {
                        denom.push((**b).clone());
                    } else {
                        denom.push(Expr::pow((**b).clone(), Expr::Num(positive)));
                    }
                }
                other => numer.push(other.clone()),
            }
        }
        if denom.is_empty() {
            self.factors(&numer, out);
            return;
        }
        out.push_str("<mfrac><mrow>");
        match numer.len() {
            0 => out.push_str("<mn>1</mn>"),
            1 => self.expr(&numer[0], out, Prec::Lowest),
            _ => self.factors(&numer, out),
        }
        out.push_str("</mrow><mrow>");
        if denom.len() == 1 {
            self.expr(&denom[0], out, Prec::Lowest);
        } else {
            self.factors(&denom, out);
        }
        out.push_str("</mrow></mfrac>");
    }

    fn factors(&self, xs: &[Expr], out: &mut String) {
        for (i, x) in xs.iter().enumerate() {
            if i > 0 {
                // A visible dot before a number (2·3 is not 23); elsewhere
                // invisible times, which screen readers say as "times".
                out.push_str(if matches!(x, Expr::Num(_)) {
                    "<mo>·</mo>"
                } else {
                    "<mo>&#x2062;</mo>"
                });
            }
            // As the text printer brackets them: a negative factor after the
            // first, and a product nested in the product, (g/l)·x.
            let at = if i > 0 && is_negative_term(x) || matches!(x, Expr::Mul(_)) {
                Prec::Atom
            } else {
                Prec::Product
            };
            if at > Prec::Product {
                self.open(out);
                self.expr(x, out, Prec::Lowest);
                self.close(out);
            } else {
                self.expr(x, out, at);
            }
        }
    }

    fn power(&self, b: &Expr, x: &Expr, out: &mut String, at: Prec) {
        if let Expr::Num(n) = x {
            if n.is_half() {
                out.push_str("<msqrt>");
                self.expr(b, out, Prec::Lowest);
                out.push_str("</msqrt>");
                return;
            }
            if n.is_negative() {
                self.wrap_if(at > Prec::Product, out, |p, out| {
                    p.product_factors(&[Expr::pow(b.clone(), x.clone())], out)
                });
                return;
            }
        }
        self.wrap_if(at > Prec::Power, out, |p, out| {
            let base_atomic = match b {
                Expr::Num(n) => !n.is_negative() && plain_digits(n).is_some(),
                Expr::Sym(_) | Expr::Const(_) | Expr::Deriv(..) => true,
                // e^u is itself a superscript: (e^t)^2 keeps its brackets.
                Expr::Call(Func::Exp, _) => false,
                Expr::Call(..) => true,
                _ => false,
            };
            out.push_str("<msup>");
            if base_atomic {
                p.expr(b, out, Prec::Atom);
            } else {
                p.open(out);
                p.expr(b, out, Prec::Lowest);
                p.close(out);
            }
            out.push_str("<mrow>");
            p.expr(x, out, Prec::Lowest);
            out.push_str("</mrow></msup>");
        });
    }

    fn call(&self, f: Func, a: &Expr, out: &mut String) {
        match f {
            Func::Exp => {
                out.push_str("<msup><mi>e</mi><mrow>");
                self.expr(a, out, Prec::Lowest);
                out.push_str("</mrow></msup>");
            }
            Func::Abs => {
                out.push_str("<mrow><mo>|</mo>");
                self.expr(a, out, Prec::Lowest);
                out.push_str("<mo>|</mo></mrow>");
            }
            _ => {
                let name = match f {
                    Func::Ln => "ln",
                    Func::Sin => "sin",
                    Func::Cos => "cos",
                    Func::Tan => "tan",
                    Func::Sinh => "sinh",
                    Func::Cosh => "cosh",
                    Func::Tanh => "tanh",
                    Func::Asin => "arcsin",
                    Func::Acos => "arccos",
                    Func::Atan => "arctan",
                    Func::Exp | Func::Abs => "",
                };
                out.push_str(&format!("<mi>{name}</mi><mo>&#x2061;</mo>"));
                self.open(out);
                self.expr(a, out, Prec::Lowest);
                self.close(out);
            }
        }
    }
}
