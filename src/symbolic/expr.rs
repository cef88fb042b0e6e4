//! The expression tree every stage after parsing works on.
//!
//! The representation is the usual CAS one: sums and products are n-ary,
//! subtraction is addition of `−1·b`, division is multiplication by `b^−1`,
//! `sqrt(u)` is `u^(1/2)`, and `e^u` is `exp(u)`. Printers turn these back
//! into `a - b`, `a/b` and `sqrt(u)`.
//!
//! Trees are never deeper than the parser allows ([`crate::syntax::limits`])
//! plus a small constant per symbolic operation, so the recursive functions
//! over them (and the recursive `Drop`) are bounded.

use super::number::Number;

/// A symbol's name: a short name is held inline, so copying a tree does not
/// allocate for its names. Compares, orders and hashes as its text.
pub type Name = smol_str::SmolStr;
use std::collections::{BTreeMap, BTreeSet};

/// A known function of one argument.
#[derive(Clone, Copy, Debug, PartialEq, Eq, PartialOrd, Ord, Hash, serde::Serialize)]
#[serde(rename_all = "lowercase")]
pub enum Func {
    /// e^u
    Exp,
    /// natural logarithm (`ln`, `log`)
    Ln,
    /// sine
    Sin,
    /// cosine
    Cos,
    /// tangent
    Tan,
    /// hyperbolic sine
    Sinh,
    /// hyperbolic cosine
    Cosh,
    /// hyperbolic tangent
    Tanh,
    /// inverse sine (`asin`, `arcsin`)
    Asin,
    /// inverse cosine (`acos`, `arccos`)
    Acos,
    /// inverse tangent (`atan`, `arctan`)
    Atan,
    /// absolute value
    Abs,
}

impl Func {
    /// The function for a name of the grammar, read from [`Function::NAMES`]
    /// (`sqrt` is not a `Func`: it is a power). `log` is the natural logarithm.
    pub fn from_name(name: &str) -> Option<Func> {
        match Function::from_name(name)? {
            Function::Func(f) => Some(f),
            Function::Sqrt => None,
        }
    }

    /// The ASCII name printers use (re-parseable, and understood by ordinary
    /// CAS syntax).
    pub fn name(self) -> &'static str {
        match self {
            Func::Exp => "exp",
            Func::Ln => "log",
            Func::Sin => "sin",
            Func::Cos => "cos",
            Func::Tan => "tan",
            Func::Sinh => "sinh",
            Func::Cosh => "cosh",
            Func::Tanh => "tanh",
            Func::Asin => "asin",
            Func::Acos => "acos",
            Func::Atan => "atan",
            Func::Abs => "abs",
        }
    }
}

/// What a function name of the grammar means: one of the [`Func`]s, or the
/// square root, which the expression tree holds as the power u^(1/2) rather
/// than as a `Func`.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub enum Function {
    /// A function of the expression tree.
    Func(Func),
    /// `sqrt`, `√`, `\sqrt`.
    Sqrt,
}

impl Function {
    /// Every function name the grammar reads, with its meaning: the one table
    /// the parser, the lowering, its error messages and the README's list
    /// read. A name comes before every shorter name it begins with (`sinh`
    /// before `sin`), so that a scan for a name run into its argument
    /// (`sinht`, `cost`) finds the longest.
    pub const NAMES: [(&'static str, Function); 17] = [
        ("arcsin", Function::Func(Func::Asin)),
        ("arccos", Function::Func(Func::Acos)),
        ("arctan", Function::Func(Func::Atan)),
        ("asin", Function::Func(Func::Asin)),
        ("acos", Function::Func(Func::Acos)),
        ("atan", Function::Func(Func::Atan)),
        ("sinh", Function::Func(Func::Sinh)),
        ("cosh", Function::Func(Func::Cosh)),
        ("tanh", Function::Func(Func::Tanh)),
        ("sqrt", Function::Sqrt),
        ("sin", Function::Func(Func::Sin)),
        ("cos", Function::Func(Func::Cos)),
        ("tan", Function::Func(Func::Tan)),
        ("exp", Function::Func(Func::Exp)),
        ("abs", Function::Func(Func::Abs)),
        ("ln", Function::Func(Func::Ln)),
        ("log", Function::Func(Func::Ln)),
    ];

    /// The function named exactly `name` (`sin`, `arcsin`, `sqrt`).
    pub fn from_name(name: &str) -> Option<Function> {
        Function::entry(name).map(|(_, f)| f)
    }

    /// The table's entry for the name `name`: its spelling there (which
    /// lives as long as the program) and its meaning.
    pub fn entry(name: &str) -> Option<(&'static str, Function)> {
        Function::NAMES.iter().find(|(n, _)| *n == name).copied()
    }

    /// The function `name` names when case is ignored (`Cos`, `SIN`), with
    /// the name as the table spells it.
    pub fn from_name_ignoring_case(name: &str) -> Option<(&'static str, Function)> {
        Function::NAMES
            .iter()
            .find(|(n, _)| n.eq_ignore_ascii_case(name))
            .copied()
    }

    /// The longest function name `text` begins with (`sin` in `sin2t`,
    /// `sinh` in `sinht`), with its meaning.
    pub fn prefix_of(text: &str) -> Option<(&'static str, Function)> {
        Function::NAMES
            .iter()
            .find(|(n, _)| text.starts_with(n))
            .copied()
    }

    /// The name the table gives this function first (`sqrt`, `abs`;
    /// `arcsin` for the inverse sine).
    pub fn table_name(self) -> &'static str {
        Function::NAMES
            .iter()
            .find(|&&(_, f)| f == self)
            .map_or("", |&(name, _)| name)
    }

    /// The function applied to `arg`.
    pub fn apply(self, arg: Expr) -> Expr {
        match self {
            Function::Func(f) => Expr::call(f, arg),
            Function::Sqrt => Expr::sqrt(arg),
        }
    }
}

/// A named mathematical constant.
#[derive(Clone, Copy, Debug, PartialEq, Eq, PartialOrd, Ord, Hash)]
pub enum Constant {
    /// π
    Pi,
    /// Euler's number e
    E,
}

impl Constant {
    /// The double value.
    pub fn value(self) -> f64 {
        match self {
            Constant::Pi => std::f64::consts::PI,
            Constant::E => std::f64::consts::E,
        }
    }
}

/// An expression.
///
/// The derived ordering is the canonical order of terms and factors used by
/// the simplifier, which makes printing deterministic.
#[derive(Clone, Debug, PartialEq, Eq, PartialOrd, Ord, Hash)]
pub enum Expr {
    /// An exact number.
    Num(Number),
    /// A named constant (π, e).
    Const(Constant),
    /// A variable or parameter, by name (`t`, `m`, `x0`, `C1`).
    Sym(Name),
    /// The `order`-th derivative of an unknown function of the independent
    /// variable, as in an equation: `Deriv("x", 0)` is x(t), `Deriv("x", 2)`
    /// is x''(t).
    Deriv(String, u32),
    /// A sum of two or more terms.
    Add(Vec<Expr>),
    /// A product of two or more factors.
    Mul(Vec<Expr>),
    /// `base ^ exponent`.
    Pow(Box<Expr>, Box<Expr>),
    /// A function applied to an argument.
    Call(Func, Box<Expr>),
}

impl Expr {
    /// The integer `n`.
    pub fn int(n: i64) -> Expr {
        Expr::Num(Number::integer(n))
    }
    /// The fraction `p/q`. Callers pass constants with q ≠ 0; should one
    /// ever pass q = 0, the result is the expression p·0⁻¹, which evaluates
    /// as undefined (or infinite), never a made-up number (it used to be 0).
    /// Debug builds and tests stop there instead, so the mistake is found.
    pub fn frac(p: i64, q: i64) -> Expr {
        match Number::fraction(p, q) {
            Some(n) => Expr::Num(n),
            None => {
                super::never!(true, "Expr::frac({p}, 0)");
                Expr::div(Expr::int(p), Expr::int(0))
            }
        }
    }
    /// A symbol.
    pub fn sym(name: &str) -> Expr {
        Expr::Sym(Name::new(name))
    }
    /// π.
    pub fn pi() -> Expr {
        Expr::Const(Constant::Pi)
    }
    /// A sum; flattens nested sums, drops nothing else.
    pub fn add(terms: Vec<Expr>) -> Expr {
        n_ary(Operation::Sum, terms)
    }
    /// A product; flattens nested products.
    pub fn mul(factors: Vec<Expr>) -> Expr {
        n_ary(Operation::Product, factors)
    }
    /// `a + b`.
    pub fn plus(a: Expr, b: Expr) -> Expr {
        Expr::add(vec![a, b])
    }
    /// `a · b`.
    pub fn times(a: Expr, b: Expr) -> Expr {
        Expr::mul(vec![a, b])
    }
    /// `−a`: a negated number stays a number, and a product with a leading
    /// number negates that number.
    // A named constructor used across the crate, not an operator overload.
    #[allow(clippy::should_implement_trait)]
    pub fn neg(a: Expr) -> Expr {
        match a {
            Expr::Num(n) => Expr::Num(n.neg()),
            Expr::Mul(mut xs) if matches!(xs.first(), Some(Expr::Num(_))) => {
                if let Some(Expr::Num(n)) = xs.first() {
                    let negated = n.neg();
                    if negated.is_one() {
                        xs.remove(0);
                        return Expr::mul(xs);
                    }
                    xs[0] = Expr::Num(negated);
                }
                Expr::Mul(xs)
            }
            other => Expr::mul(vec![Expr::int(-1), other]),
        }
    }
    /// `a − b`.
    pub fn minus(a: Expr, b: Expr) -> Expr {
        Expr::add(vec![a, Expr::neg(b)])
    }
    /// `a / b` as `a · b^−1`.
    // A named constructor used across the crate, not an operator overload.
    #[allow(clippy::should_implement_trait)]
    pub fn div(a: Expr, b: Expr) -> Expr {
        Expr::mul(vec![a, Expr::recip(b)])
    }
    /// `1 / b` as `b^−1`.
    pub fn recip(b: Expr) -> Expr {
        Expr::pow(b, Expr::int(-1))
    }
    /// `base ^ exponent`.
    pub fn pow(base: Expr, exponent: Expr) -> Expr {
        Expr::Pow(Box::new(base), Box::new(exponent))
    }
    /// `√u` as `u^(1/2)`.
    pub fn sqrt(u: Expr) -> Expr {
        Expr::pow(u, Expr::frac(1, 2))
    }
    /// A function call.
    pub fn call(f: Func, u: Expr) -> Expr {
        Expr::Call(f, Box::new(u))
    }

    /// The number, if this is one.
    pub fn as_num(&self) -> Option<&Number> {
        match self {
            Expr::Num(n) => Some(n),
            _ => None,
        }
    }
    /// Whether this is the number 0.
    pub fn is_zero(&self) -> bool {
        matches!(self, Expr::Num(n) if n.is_zero())
    }
    /// Whether this is the number 1.
    pub fn is_one(&self) -> bool {
        matches!(self, Expr::Num(n) if n.is_one())
    }

    /// The names of all symbols in the expression, in order.
    pub fn symbols(&self) -> BTreeSet<String> {
        let mut out = BTreeSet::new();
        self.visit(&mut |e| {
            if let Expr::Sym(s) = e {
                out.insert(s.to_string());
            }
        });
        out
    }

    /// Whether the two trees are the same, decimal flags included (`==`
    /// compares numbers by value alone, so `8 == 8.0`). What a caller needs
    /// before it reuses what it knows about one tree for the other.
    pub fn identical(&self, other: &Expr) -> bool {
        let all = |xs: &[Expr], ys: &[Expr]| {
            xs.len() == ys.len() && xs.iter().zip(ys).all(|(x, y)| x.identical(y))
        };
        match (self, other) {
            (Expr::Num(a), Expr::Num(b)) => a == b && a.is_decimal() == b.is_decimal(),
            (Expr::Add(xs), Expr::Add(ys)) | (Expr::Mul(xs), Expr::Mul(ys)) => all(xs, ys),
            (Expr::Pow(a, x), Expr::Pow(b, y)) => a.identical(b) && x.identical(y),
            (Expr::Call(f, a), Expr::Call(g, b)) => f == g && a.identical(b),
            // Leaves without numbers, or two different kinds of node.
            (a, b) => a == b,
        }
    }

    /// Whether the symbol `name` occurs.
    pub fn contains_sym(&self, name: &str) -> bool {
        let mut found = false;
        self.visit(&mut |e| {
            if matches!(e, Expr::Sym(s) if s == name) {
                found = true;
            }
        });
        found
    }

    /// Whether any derivative (or the unknown function itself) occurs.
    pub fn contains_deriv(&self) -> bool {
        let mut found = false;
        self.visit(&mut |e| {
            if matches!(e, Expr::Deriv(..)) {
                found = true;
            }
        });
        found
    }

    /// Calls `f` on every node, parents before children.
    pub fn visit(&self, f: &mut dyn FnMut(&Expr)) {
        f(self);
        match self {
            Expr::Add(xs) | Expr::Mul(xs) => xs.iter().for_each(|x| x.visit(f)),
            Expr::Pow(a, b) => {
                a.visit(f);
                b.visit(f);
            }
            Expr::Call(_, a) => a.visit(f),
            Expr::Num(_) | Expr::Const(_) | Expr::Sym(_) | Expr::Deriv(..) => {}
        }
    }

    /// Rebuilds the tree bottom-up, replacing each node by `f(node)` after
    /// its children have been mapped.
    pub fn map_bottom_up(&self, f: &mut dyn FnMut(Expr) -> Expr) -> Expr {
        let rebuilt = match self {
            Expr::Add(xs) => Expr::Add(xs.iter().map(|x| x.map_bottom_up(f)).collect()),
            Expr::Mul(xs) => Expr::Mul(xs.iter().map(|x| x.map_bottom_up(f)).collect()),
            Expr::Pow(a, b) => Expr::pow(a.map_bottom_up(f), b.map_bottom_up(f)),
            Expr::Call(g, a) => Expr::call(*g, a.map_bottom_up(f)),
            leaf => leaf.clone(),
        };
        f(rebuilt)
    }

    /// Replaces symbols by expressions (all at once, not repeatedly).
    pub fn substitute(&self, values: &BTreeMap<String, Expr>) -> Expr {
        self.map_bottom_up(&mut |e| match e {
            Expr::Sym(ref s) => values.get(s.as_str()).cloned().unwrap_or(e),
            other => other,
        })
    }

    /// Replaces one symbol by an expression.
    pub fn substitute_one(&self, name: &str, value: &Expr) -> Expr {
        self.map_bottom_up(&mut |e| match e {
            Expr::Sym(ref s) if s == name => value.clone(),
            other => other,
        })
    }

    /// The depth of the tree (a leaf has depth 1).
    pub fn depth(&self) -> usize {
        match self {
            Expr::Add(xs) | Expr::Mul(xs) => 1 + xs.iter().map(Expr::depth).max().unwrap_or(0),
            Expr::Pow(a, b) => 1 + a.depth().max(b.depth()),
            Expr::Call(_, a) => 1 + a.depth(),
            _ => 1,
        }
    }

    /// The number of nodes.
    pub fn size(&self) -> usize {
        let mut n = 0;
        self.visit(&mut |_| n += 1);
        n
    }

    /// Whether the expression is affine in the symbols `names`: a sum of
    /// terms each free of them or one of them times a factor free of them
    /// (`(C1 + C2 t)·e^(−2t)`, `(C1 + 1)·e^(−t) + C2·e^(−2t)`), so that its
    /// value is c0 + Σ cᵢ·fᵢ with no `names` in c0 and the fᵢ. Decided on
    /// the tree as it stands, without expanding: `C1·C2`, `C1²`, `e^(C1)`,
    /// `1/C2` or `(C1 + C2)²` anywhere make it not affine, and so does a
    /// product that is affine only after expanding (`(C1 + t)·(C2 + t)` is
    /// not affine anyway). A general solution affine in its constants maps
    /// them to (x(0), x'(0)) affinely, so a rank of 2 at one point proves
    /// that they reach every initial state (see `check::general`).
    pub fn is_affine_in<S: AsRef<str>>(&self, names: &[S]) -> bool {
        let free = |e: &Expr| !names.iter().any(|n| e.contains_sym(n.as_ref()));
        match self {
            Expr::Num(_) | Expr::Const(_) | Expr::Sym(_) | Expr::Deriv(..) => true,
            Expr::Add(xs) => xs.iter().all(|x| x.is_affine_in(names)),
            Expr::Mul(xs) => {
                let mut holding = xs.iter().filter(|x| !free(x));
                match (holding.next(), holding.next()) {
                    (None, _) => true,
                    (Some(one), None) => one.is_affine_in(names),
                    (Some(_), Some(_)) => false,
                }
            }
            Expr::Pow(..) | Expr::Call(..) => free(self),
        }
    }

    /// Whether the value is a constant: no symbols and no unknown functions.
    /// Stops at the first symbol.
    pub fn is_constant(&self) -> bool {
        match self {
            Expr::Num(_) | Expr::Const(_) => true,
            Expr::Sym(_) | Expr::Deriv(..) => false,
            Expr::Add(xs) | Expr::Mul(xs) => xs.iter().all(Expr::is_constant),
            Expr::Pow(a, b) => a.is_constant() && b.is_constant(),
            Expr::Call(_, a) => a.is_constant(),
        }
    }
}

/// The two n-ary operations of the tree.
#[derive(Clone, Copy)]
enum Operation {
    Sum,
    Product,
}

/// The sum or product of `items`, with nested sums (products) spliced in:
/// one node, the one item itself, or 0 (1) for none. A vector without
/// nested nodes is kept as it is (no new allocation).
fn n_ary(operation: Operation, items: Vec<Expr>) -> Expr {
    let nested = |e: Expr| match (operation, e) {
        (Operation::Sum, Expr::Add(inner)) | (Operation::Product, Expr::Mul(inner)) => Ok(inner),
        (_, other) => Err(other),
    };
    let is_nested = |e: &Expr| {
        matches!(
            (operation, e),
            (Operation::Sum, Expr::Add(_)) | (Operation::Product, Expr::Mul(_))
        )
    };
    let flat = if items.iter().any(is_nested) {
        let mut flat = Vec::with_capacity(items.len());
        for item in items {
            match nested(item) {
                Ok(inner) => flat.extend(inner),
                Err(other) => flat.push(other),
            }
        }
        flat
    } else {
        items
    };
    match (<[Expr; 1]>::try_from(flat), operation) {
        (Ok([one]), _) => one,
        (Err(flat), Operation::Sum) if flat.is_empty() => Expr::int(0),
        (Err(flat), Operation::Product) if flat.is_empty() => Expr::int(1),
        (Err(flat), Operation::Sum) => Expr::Add(flat),
        (Err(flat), Operation::Product) => Expr::Mul(flat),
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn identical_trees_agree_in_their_decimal_flags_too() {
        let read = |text: &str| {
            crate::syntax::read_expression(
                text,
                &crate::syntax::Context::open(crate::syntax::Mode::Expression),
            )
            .unwrap()
            .value
        };
        let (exact, decimal) = (read("8*m + sqrt(k)"), read("8.0*m + sqrt(k)"));
        assert_eq!(exact, decimal, "== compares numbers by value");
        assert!(!exact.identical(&decimal));
        assert!(exact.identical(&exact.clone()));
        assert!(decimal.identical(&read("8.0*m + sqrt(k)")));
        assert!(!exact.identical(&read("8*m + sqrt(c)")));
        assert!(!read("sin(t)").identical(&read("cos(t)")));
        assert!(!read("t^2").identical(&read("t^2.0")));
        assert!(read("x0").identical(&read("x0")));
    }

    #[test]
    fn affine_in_the_constants_is_decided_on_the_tree() {
        let read = |text: &str| {
            crate::syntax::read_expression(
                text,
                &crate::syntax::Context::open(crate::syntax::Mode::Expression),
            )
            .unwrap()
            .value
        };
        let constants = ["C1".to_string(), "C2".to_string()];
        for affine in [
            "C1*exp(-t) + C2*exp(-2*t)",
            "(C1 + C2*t)*exp(-2*t)",
            "exp(-t)*(C1*cos(2*t) + C2*sin(2*t))",
            "(C1 + C2)*exp(-t) + (C1 - C2)*exp(-2*t)",
            "(C1 + 1)*exp(-t) + C2*exp(-2*t)/3",
            "-C1*sqrt(2)*cos(2*t) + C2",
            "cos(t)",
        ] {
            assert!(read(affine).is_affine_in(&constants), "{affine}");
        }
        for not in [
            "C1^2*exp(-t) + C2*exp(-2*t)",
            "C1^3*exp(-t) + C2*exp(-2*t)",
            "exp(C1)*exp(-t) + C2*exp(-2*t)",
            "exp(C1 - t) + C2*exp(-2*t)",
            "abs(C1)*exp(-t) + C2*exp(-2*t)",
            "C1*exp(-t) + C1*C2*exp(-2*t)",
            "C1*exp(-2*t) + t*exp(-2*t)/C2",
            "(C1 + C2)^2*exp(-t) + C2*exp(-2*t)",
            "C1*cos(2*t - C2)",
        ] {
            assert!(!read(not).is_affine_in(&constants), "{not}");
        }
    }

    #[test]
    fn a_fraction_over_zero_is_never_a_made_up_number() {
        assert_eq!(Expr::frac(3, 6), Expr::Num(Number::fraction(1, 2).unwrap()));
        // Debug builds (and so tests) stop at the impossible call; release
        // builds return p/0 itself, which evaluates as undefined, not 0.
        let made = std::panic::catch_unwind(|| Expr::frac(1, 0));
        if cfg!(debug_assertions) {
            assert!(made.is_err());
        } else {
            let e = made.unwrap();
            assert!(!crate::symbolic::eval::eval_real(&e, &Default::default())
                .unwrap()
                .is_finite());
        }
    }
}
