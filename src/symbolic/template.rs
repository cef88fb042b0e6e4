//! An expression with its numbers taken out: the *template* of an answer.
//!
//! A class types calculator decimals, so almost no two answers are alike as
//! text, yet they share few shapes: `2*exp(-1.41421355881*t)` and
//! `2*exp(-1.41421356426*t)` differ only in their numbers. [`template`]
//! replaces each fraction of machine size by a slot symbol (`#0`, `#1`, … in
//! order of first appearance; equal numbers share a slot) and returns the
//! numbers beside it, so that the expensive work on an answer
//! (differentiating, simplifying, compiling) is done once per template, with
//! the slots as parameters, and each answer only supplies its numbers at
//! evaluation time.
//!
//! A product's factors that read no name are one slot, first, whatever
//! they are (`-3*t/4`, `sqrt(5)*exp(…)`, `exp(-t)`, `cos(t)*5`), and so are
//! a sum's terms that read no name when there are two or more or one is not
//! a plain number (`cos(2t - atan(3/4))`): their value, computed here. Which
//! of these a right answer has follows from a student's numbers (a
//! coefficient of 1 is not written, a root is a surd for one student and an
//! integer for the next), so without it a class with per-student numbers
//! had several times the templates of one without (586 against 126 in the
//! homework bench's controlled pair, 2026-12-21).
//!
//! What stays in the template, because the rules treat it by its value:
//!
//! * 0, 1 and −1 (outside a product's constant factors): the simplifier
//!   folds `0·u`, `1·u` and `u^1` by them; a constant part worth 0, or not
//!   finite, stays as typed too;
//! * an integer inside the base of a power other than a reciprocal or a
//!   square root (`(t/30)^480`, `2^t`): it is raised exactly, as a big
//!   integer, where a double would overflow. (Until 2026-12-20 every integer
//!   stayed; with per-student numbers the integers, and the surds `sqrt(15)`
//!   of a closed form, differ from student to student, and each student's
//!   answer then had a template of its own. A slot's square root squared is
//!   no longer folded back to the integer, so such a derivative may differ
//!   from the exact one in its last bit.)
//! * every number inside an exponent (`t^2`, `t^(1/2)`, `t^0.5`: integer and
//!   half exponents compile to their own instructions and decide the
//!   simplifier's side conditions about where a power is defined);
//! * numbers too large for one correctly rounded division of two doubles
//!   ([`Number::is_machine_sized`](super::Number::is_machine_sized)): they
//!   are evaluated in extended range, exactly, and may be what makes an
//!   answer too complex.
//!
//! Equal numbers sharing a slot keeps equal subtrees equal, so that the
//! simplifier still merges `sin(1.5t)·… + sin(1.5t)·…` as it would the
//! answer itself.
//!
//! Everything the simplifier does is sound for every value of a symbol, so
//! an answer evaluated through its template agrees with the answer itself
//! up to rounding (the order of a few floating-point operations), which is
//! far below any tolerance the checks use.

use super::expr::Expr;

/// An expression with its machine-sized numbers replaced by slots.
#[derive(Clone, Debug, PartialEq)]
pub struct Template {
    /// The expression with slot symbols ([`slot_name`]) for the numbers.
    pub expr: Expr,
    /// The numbers, slot by slot.
    pub numbers: Vec<f64>,
}

/// The prefix of a slot symbol. No name the grammar reads contains it, so a
/// slot never meets a name a person typed.
pub const SLOT_PREFIX: char = '#';

/// The name of slot `i`.
pub fn slot_name(i: usize) -> String {
    // The first slots' names are spelled out: formatting one cost more than
    // the rest of taking the number out.
    const NAMES: [&str; 16] = [
        "#0", "#1", "#2", "#3", "#4", "#5", "#6", "#7", "#8", "#9", "#10", "#11", "#12", "#13",
        "#14", "#15",
    ];
    match NAMES.get(i) {
        Some(name) => (*name).to_string(),
        None => format!("{SLOT_PREFIX}{i}"),
    }
}

/// The template of `e` (see the module documentation for what stays).
pub fn template(e: &Expr) -> Template {
    let mut numbers = Vec::new();
    let expr = take(e, &mut numbers, false);
    Template { expr, numbers }
}

/// Whether `n` becomes a slot; `in_base` says whether it sits inside the base
/// of a power.
fn slotted(n: &crate::symbolic::Number, in_base: bool) -> bool {
    if !n.is_machine_sized() {
        return false;
    }
    if !n.is_integer() {
        return true;
    }
    // 0, 1 and -1 decide what the simplifier folds; an integer inside a
    // power's base (`(t/30)^480`) is raised exactly, as a big integer, where
    // a double would overflow.
    !(in_base || n.is_zero() || n.is_one() || n.is_minus_one())
}

fn take(e: &Expr, numbers: &mut Vec<f64>, in_base: bool) -> Expr {
    match e {
        // Distinct machine-sized fractions are distinct doubles: the
        // conversion is one correctly rounded division, and two fractions
        // with numerators and denominators below 2^53 that round to the same
        // double are equal.
        Expr::Num(n) if slotted(n, in_base) => slot_of(n.to_f64(), numbers),
        Expr::Num(_) | Expr::Const(_) | Expr::Sym(_) | Expr::Deriv(..) => e.clone(),
        Expr::Add(xs) | Expr::Mul(xs) => {
            let sum = matches!(e, Expr::Add(_));
            let rebuilt = |xs: Vec<Expr>| if sum { Expr::Add(xs) } else { Expr::Mul(xs) };
            if let Some((value, rest)) = constant_part(xs, sum, in_base) {
                let slot = slot_of(value, numbers);
                let mut out = Vec::with_capacity(rest.len() + 1);
                out.push(slot);
                out.extend(rest.iter().map(|x| take(x, numbers, in_base)));
                return rebuilt(out);
            }
            rebuilt(xs.iter().map(|x| take(x, numbers, in_base)).collect())
        }
        // The exponent is kept whole (see above).
        Expr::Pow(b, x) => {
            // A reciprocal or a square root of a slot cannot leave the range of
            // doubles; any other power is left to exact arithmetic.
            let safe = matches!(&**x, Expr::Num(n)
                if n.is_minus_one() || n.to_f64().abs() == 0.5);
            Expr::Pow(Box::new(take(b, numbers, in_base || !safe)), x.clone())
        }
        Expr::Call(f, a) => Expr::Call(*f, Box::new(take(a, numbers, in_base))),
    }
}

/// The slot holding `value` (equal doubles share one), added when new.
fn slot_of(value: f64, numbers: &mut Vec<f64>) -> Expr {
    let i = match numbers.iter().position(|&x| x.to_bits() == value.to_bits()) {
        Some(i) => i,
        None => {
            numbers.push(value);
            numbers.len() - 1
        }
    };
    Expr::Sym(slot_name(i).into())
}

/// The terms (`sum`) or factors of a sum or product that read no name, as
/// one value, and the others, when taking them together as one slot changes
/// the template: for a product, any (`-t/8` is −1, t and 1/8; `sqrt(15)·t`;
/// `exp(-t)`; `cos(t)·5`, the slot going first); for a sum, two or more, or
/// one that is not a plain number (`atan(3/4)`; a lone `1` term stays). A
/// student's numbers decide which of these a right answer has (a
/// coefficient of 1 is not written, a root may be a surd or an integer), so
/// without this each draw's answers had templates of their own.
/// Not inside the base of a power raised exactly (see the module
/// documentation), and not when every one is constant (the whole is then
/// its parent's), or when their value is 0 or not finite, where the
/// simplifier's folding decides.
fn constant_part(xs: &[Expr], sum: bool, in_base: bool) -> Option<(f64, Vec<&Expr>)> {
    if in_base {
        return None;
    }
    let (constant, rest): (Vec<&Expr>, Vec<&Expr>) = xs.iter().partition(|x| reads_no_name(x));
    let plain = |x: &Expr| x.as_num().is_some();
    // A product's constant factor goes first, wherever it was typed.
    let changes = if sum {
        constant.len() >= 2 || constant.iter().any(|x| !plain(x))
    } else {
        !constant.is_empty()
    };
    if !changes || rest.is_empty() {
        return None;
    }
    let mut value = if sum { 0.0 } else { 1.0 };
    for x in &constant {
        let v = crate::symbolic::eval::eval_real(x, &Default::default()).ok()?;
        value = if sum { value + v } else { value * v };
    }
    (value.is_finite() && value != 0.0).then_some((value, rest))
}

/// Whether `e` reads no name and has only numbers of machine size (so that
/// its value in doubles is its value to rounding).
fn reads_no_name(e: &Expr) -> bool {
    match e {
        Expr::Num(n) => n.is_machine_sized(),
        Expr::Const(_) => true,
        Expr::Sym(_) | Expr::Deriv(..) => false,
        Expr::Add(xs) | Expr::Mul(xs) => xs.iter().all(reads_no_name),
        Expr::Pow(b, x) => reads_no_name(b) && reads_no_name(x),
        Expr::Call(_, a) => reads_no_name(a),
    }
}

/// The names of the first `count` slots, in order: the variables a compiled
/// template takes after the caller's own.
pub fn slot_names(count: usize) -> Vec<String> {
    (0..count).map(slot_name).collect()
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::symbolic::print::ascii;
    use crate::syntax::{read_answer, Context, Mode};

    fn read(text: &str) -> Expr {
        read_answer(text, &Context::new(Mode::Answer, &[]))
            .expect("reads")
            .value
    }

    #[test]
    fn answers_that_differ_in_their_numbers_share_a_template() {
        let a = template(&read("2*exp(-1.41421355881*t)*(1 + 1.41421356426*t)"));
        let b = template(&read("3*exp(-1.41421356*t)*(1 + 1.414*t)"));
        assert_eq!(a.expr, b.expr);
        assert_eq!(a.numbers, vec![2.0, -1.41421355881, 1.41421356426]);
        assert_ne!(a.numbers, b.numbers);
        assert_eq!(ascii(&a.expr), "#0*exp(#1*t)*(1 + #2*t)");
        // Integers too, as a student with other drawn numbers types them; a
        // coefficient made of several numbers (−1 and 1/8) is one slot; a
        // lone 0, 1 or −1 term is not.
        let c = template(&read("5*exp(-t/8)*(1 + t/8) - 1"));
        let d = template(&read("7*exp(-t/4)*(1 + t/4) - 1"));
        assert_eq!(c.expr, d.expr);
        assert_eq!(ascii(&c.expr), "#0*exp(#1*t)*(1 + #2*t) - 1");
        assert_eq!(c.numbers, vec![5.0, -0.125, 0.125]);
        assert_eq!(d.numbers, vec![7.0, -0.25, 0.25]);
    }

    /// A right answer's shape follows a student's numbers: a coefficient of 1
    /// is not written, a root is a surd for one and an integer for another,
    /// a rate is −t/2 for one and −3t/4 for another. Each coefficient is one
    /// slot, so all of them share a template, and the template's values are
    /// the answer's.
    #[test]
    fn coefficients_a_draw_writes_differently_share_a_template() {
        let answers = [
            "sqrt(2)*exp(-t/2)*cos(sqrt(7)*t/2 - atan(sqrt(7)/7))",
            "3*sqrt(5)*exp(-3*t/4)*cos(sqrt(11)*t - atan(2/3))/4",
            "2*exp(-t)*cos(3*t/5 - atan(sqrt(3)))",
            "exp(-2*t)*cos(2*t - pi/4)*5",
        ];
        let shaped: Vec<Template> = answers.iter().map(|a| template(&read(a))).collect();
        for (t, text) in shaped.iter().zip(answers) {
            assert_eq!(t.expr, shaped[0].expr, "{text}: {}", ascii(&t.expr));
        }
        assert_eq!(ascii(&shaped[0].expr), "#0*exp(#1*t)*cos(#2 + #3*t)");
        let second = &shaped[1].numbers;
        let want = [
            3.0 * 5f64.sqrt() / 4.0,
            -0.75,
            -(2.0f64 / 3.0).atan(),
            11f64.sqrt(),
        ];
        for (got, want) in second.iter().zip(want) {
            assert!((got - want).abs() <= 1e-15 * want.abs(), "{second:?}");
        }
        // The template evaluates to the answer.
        let answer = read(answers[1]);
        let mut env = crate::symbolic::eval::Bindings::new();
        for (i, v) in second.iter().enumerate() {
            env.insert(slot_name(i), *v);
        }
        for t in [0.0, 0.7, 3.1] {
            env.insert("t".to_string(), t);
            let direct = crate::symbolic::eval::eval_real(&answer, &env).unwrap();
            let through = crate::symbolic::eval::eval_real(&shaped[1].expr, &env).unwrap();
            assert!((direct - through).abs() <= 1e-14, "{direct} {through}");
        }
    }

    /// A constant that is 0, or whose value is not finite, is left to the
    /// simplifier as before: its numbers stay what they were.
    #[test]
    fn a_zero_or_undefined_constant_is_not_one_slot() {
        let zero = template(&read("(2 - 2)*t + 3*t"));
        assert!(ascii(&zero.expr).contains("2"), "{}", ascii(&zero.expr));
        let undefined = template(&read("(1/0)*t"));
        assert!(
            !ascii(&undefined.expr).starts_with("#0*t"),
            "{}",
            ascii(&undefined.expr)
        );
    }

    #[test]
    fn equal_numbers_share_a_slot() {
        let t = template(&read("0.5*sin(1.5*t) + 0.5*sin(1.5*t) - 0.25*t"));
        assert_eq!(t.numbers, vec![0.5, 1.5, -0.25]);
        assert_eq!(ascii(&t.expr), "#0*sin(#1*t) + #0*sin(#1*t) + #2*t");
    }

    #[test]
    fn exponents_and_huge_numbers_stay() {
        let t = template(&read("3.5*t^2 + 1e400*t^(1/2) + 7*t^0.5"));
        assert_eq!(t.numbers, vec![3.5, 7.0]);
        // An integer in a power's base stays, raised exactly, unless the power
        // is a reciprocal or a square root.
        let p = template(&read("2*(t/30)^480 + 4*sqrt(15)*t + 3^t"));
        assert_eq!(p.numbers, vec![2.0, 4.0 * 15f64.sqrt()]);
        let text = ascii(&p.expr);
        assert!(text.contains("30") && text.contains("3^t"), "{text}");
        let text = ascii(&t.expr);
        assert!(text.contains("t^2") && text.contains("sqrt(t)"), "{text}");
        assert!(text.contains("1e400"), "the huge number stays: {text}");
    }
}
