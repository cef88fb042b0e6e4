//! A compiled evaluator for grading: an expression becomes a flat postfix
//! instruction list over extended-range reals ([`Scaled`]), with constant
//! subexpressions folded at compile time. Evaluating it at a point touches no
//! allocator: the value stack is a caller-owned, reusable buffer.

use super::eval::{apply_func, apply_pow, deriv_key, eval_scaled, Bindings, EvalError};
use super::expr::{Expr, Func};
use super::scaled::Scaled;

#[derive(Clone, Copy, Debug, PartialEq)]
enum Instr {
    Push(Scaled),
    Load(usize),
    /// Pops n values, pushes their sum.
    Add(usize),
    /// Pops n values, pushes their product.
    Mul(usize),
    /// Pops one value, pushes its n-th power.
    Powi(i32),
    /// Pops exponent and base, pushes base^exponent.
    Pow,
    /// Pops one, pushes its square root.
    Sqrt,
    /// Pops one, pushes its reciprocal.
    Recip,
    /// Pops one, applies the function.
    Call(Func),
    /// Multiplies the top by a constant.
    MulConst(Scaled),
    /// Adds a constant to the top.
    AddConst(Scaled),
    /// Pushes a variable times a constant (`ω·t`).
    LoadMul(usize, Scaled),
}

/// A compiled expression of named variables.
#[derive(Clone, Debug)]
pub struct Program {
    code: Vec<Instr>,
    variables: Vec<String>,
    max_stack: usize,
}

impl Program {
    /// Compiles `e` for evaluation at values of `variables` (in that order).
    /// Fails when `e` has a symbol that is not among them.
    pub fn compile(e: &Expr, variables: &[&str]) -> Result<Program, EvalError> {
        let mut program = Program {
            code: Vec::new(),
            variables: variables.iter().map(|v| v.to_string()).collect(),
            max_stack: 0,
        };
        let mut depth = 0usize;
        program.emit(e, &mut depth)?;
        Ok(program)
    }

    /// The variables, in the order [`Program::eval`] takes their values.
    pub fn variables(&self) -> &[String] {
        &self.variables
    }

    fn push(&mut self, instr: Instr, depth: &mut usize, pops: usize) {
        *depth = *depth + 1 - pops;
        self.max_stack = self.max_stack.max(*depth);
        self.code.push(instr);
    }

    fn emit(&mut self, e: &Expr, depth: &mut usize) -> Result<(), EvalError> {
        if e.is_constant() {
            let value = eval_scaled(e, &Bindings::new())?;
            self.push(Instr::Push(value), depth, 0);
            return Ok(());
        }
        match e {
            Expr::Sym(name) => {
                let index = self.slot(name)?;
                self.push(Instr::Load(index), depth, 0);
            }
            Expr::Deriv(name, order) => {
                let index = self.slot(&deriv_key(name, *order))?;
                self.push(Instr::Load(index), depth, 0);
            }
            Expr::Add(xs) | Expr::Mul(xs) => {
                // Constant terms or factors are folded into one constant and
                // applied with a single fused instruction, and `c·t` becomes
                // one load: fewer instructions per point.
                let is_sum = matches!(e, Expr::Add(_));
                let (constants, varying): (Vec<&Expr>, Vec<&Expr>) =
                    xs.iter().partition(|x| x.is_constant());
                let folded = if constants.is_empty() {
                    None
                } else {
                    let c: Vec<Expr> = constants.into_iter().cloned().collect();
                    let c = if is_sum { Expr::Add(c) } else { Expr::Mul(c) };
                    Some(eval_scaled(&c, &Bindings::new())?)
                };
                let neutral = Scaled::new(if is_sum { 0.0 } else { 1.0 });
                let folded = folded.filter(|c| *c != neutral);
                if let ([Expr::Sym(name)], Some(c), false) = (varying.as_slice(), folded, is_sum) {
                    let index = self.slot(name)?;
                    self.push(Instr::LoadMul(index, c), depth, 0);
                    return Ok(());
                }
                for x in &varying {
                    self.emit(x, depth)?;
                }
                if varying.len() > 1 {
                    let instr = if is_sum {
                        Instr::Add(varying.len())
                    } else {
                        Instr::Mul(varying.len())
                    };
                    self.push(instr, depth, varying.len());
                }
                if let Some(c) = folded {
                    let instr = if is_sum {
                        Instr::AddConst(c)
                    } else {
                        Instr::MulConst(c)
                    };
                    self.push(instr, depth, 1);
                }
            }
            Expr::Pow(b, x) => {
                self.emit(b, depth)?;
                match x.as_num().map(|n| n.to_f64()) {
                    Some(v) if v.fract() == 0.0 && v.abs() <= 1024.0 => {
                        if v == -1.0 {
                            self.push(Instr::Recip, depth, 1);
                        } else {
                            self.push(Instr::Powi(v as i32), depth, 1);
                        }
                    }
                    Some(0.5) => self.push(Instr::Sqrt, depth, 1),
                    _ => {
                        self.emit(x, depth)?;
                        self.push(Instr::Pow, depth, 2);
                    }
                }
            }
            Expr::Call(f, a) => {
                self.emit(a, depth)?;
                self.push(Instr::Call(*f), depth, 1);
            }
            Expr::Num(_) | Expr::Const(_) => unreachable_constant(),
        }
        Ok(())
    }

    fn slot(&self, name: &str) -> Result<usize, EvalError> {
        self.variables
            .iter()
            .position(|v| v == name)
            .ok_or_else(|| EvalError::Unbound {
                name: name.to_string(),
            })
    }

    /// A value stack large enough for this program, to pass to
    /// [`Program::eval_with`] again and again.
    pub fn new_stack(&self) -> Vec<Scaled> {
        Vec::with_capacity(self.max_stack)
    }

    /// Evaluates at `values` (one per variable, in order); allocates a stack.
    pub fn eval(&self, values: &[f64]) -> f64 {
        let mut stack = self.new_stack();
        self.eval_with(values, &mut stack)
    }

    /// Evaluates at `values` using `stack` as scratch space (no allocation
    /// once the stack has the capacity of [`Program::new_stack`]).
    pub fn eval_with(&self, values: &[f64], stack: &mut Vec<Scaled>) -> f64 {
        // Almost every point of almost every answer stays well inside the
        // double range: evaluate in plain doubles first, and only when an
        // intermediate leaves the safe range (an exponential of more than
        // 700, a product that overflows or underflows, a NaN) evaluate again
        // with the extended range, which is exact about such cases.
        if let Some(v) = self.eval_plain(values, stack) {
            return v;
        }
        self.eval_scaled(values, stack)
    }

    /// Plain-double evaluation; `None` as soon as an intermediate is not a
    /// safely representable double. The value stack is a fixed array on the
    /// machine stack (programs deeper than it take the extended path).
    fn eval_plain(&self, values: &[f64], _stack: &mut Vec<Scaled>) -> Option<f64> {
        #[inline(always)]
        fn safe(v: f64) -> Option<f64> {
            // Finite, and either zero or comfortably normal.
            let a = v.abs();
            if a < 1e300 && (a > 1e-300 || v == 0.0) {
                Some(v)
            } else {
                None
            }
        }
        const DEPTH: usize = 32;
        if self.max_stack > DEPTH {
            return None;
        }
        let mut st = [0.0f64; DEPTH];
        let mut sp = 0usize;
        for instr in &self.code {
            match *instr {
                Instr::Push(v) => {
                    if v.s != 0.0 {
                        return None;
                    }
                    st[sp] = safe(v.m)?;
                    sp += 1;
                }
                Instr::Load(i) => {
                    st[sp] = safe(*values.get(i)?)?;
                    sp += 1;
                }
                Instr::LoadMul(i, c) => {
                    if c.s != 0.0 {
                        return None;
                    }
                    let x = *values.get(i)?;
                    let r = x * c.m;
                    if r == 0.0 && x != 0.0 {
                        return None;
                    }
                    st[sp] = safe(r)?;
                    sp += 1;
                }
                Instr::Add(n) => {
                    let start = sp.checked_sub(n)?;
                    let sum: f64 = st[start..sp].iter().sum();
                    st[start] = safe(sum)?;
                    sp = start + 1;
                }
                Instr::AddConst(c) => {
                    if c.s != 0.0 {
                        return None;
                    }
                    let top = st.get_mut(sp.checked_sub(1)?)?;
                    *top = safe(*top + c.m)?;
                }
                Instr::Mul(n) => {
                    let start = sp.checked_sub(n)?;
                    let mut product: f64 = 1.0;
                    for &v in &st[start..sp] {
                        let before = product;
                        product *= v;
                        // An underflow to zero from non-zero factors is a
                        // lost value, not a zero.
                        if product == 0.0 && before != 0.0 && v != 0.0 {
                            return None;
                        }
                    }
                    st[start] = safe(product)?;
                    sp = start + 1;
                }
                Instr::MulConst(c) => {
                    if c.s != 0.0 {
                        return None;
                    }
                    let top = st.get_mut(sp.checked_sub(1)?)?;
                    let r = *top * c.m;
                    if r == 0.0 && *top != 0.0 {
                        return None;
                    }
                    *top = safe(r)?;
                }
                Instr::Powi(k) => {
                    let top = st.get_mut(sp.checked_sub(1)?)?;
                    let r = top.powi(k);
                    if r == 0.0 && *top != 0.0 {
                        return None;
                    }
                    *top = safe(r)?;
                }
                Instr::Sqrt => {
                    let top = st.get_mut(sp.checked_sub(1)?)?;
                    *top = safe(top.sqrt())?;
                }
                Instr::Recip => {
                    let top = st.get_mut(sp.checked_sub(1)?)?;
                    *top = safe(1.0 / *top)?;
                }
                Instr::Pow => {
                    sp = sp.checked_sub(1)?;
                    let exponent = st[sp];
                    let top = st.get_mut(sp.checked_sub(1)?)?;
                    let r = top.powf(exponent);
                    if r == 0.0 && *top != 0.0 {
                        return None;
                    }
                    *top = safe(r)?;
                }
                Instr::Call(f) => {
                    let top = st.get_mut(sp.checked_sub(1)?)?;
                    let x = *top;
                    let r = match f {
                        Func::Exp | Func::Cosh | Func::Sinh if x.abs() > 700.0 => return None,
                        Func::Exp => x.exp(),
                        Func::Cosh => x.cosh(),
                        Func::Sinh => x.sinh(),
                        Func::Ln => x.ln(),
                        Func::Sin => x.sin(),
                        Func::Cos => x.cos(),
                        Func::Tan => x.tan(),
                        Func::Tanh => x.tanh(),
                        Func::Asin => x.asin(),
                        Func::Acos => x.acos(),
                        Func::Atan => x.atan(),
                        Func::Abs => x.abs(),
                    };
                    *top = safe(r)?;
                }
            }
        }
        if sp == 1 {
            Some(st[0])
        } else {
            None
        }
    }

    /// Extended-range evaluation (see [`Scaled`]).
    fn eval_scaled(&self, values: &[f64], stack: &mut Vec<Scaled>) -> f64 {
        stack.clear();
        for instr in &self.code {
            match *instr {
                Instr::Push(v) => stack.push(v),
                Instr::Load(i) => {
                    stack.push(Scaled::new(values.get(i).copied().unwrap_or(f64::NAN)))
                }
                Instr::Add(n) => {
                    let start = stack.len() - n;
                    let mut acc = stack[start];
                    for v in &stack[start + 1..] {
                        acc = acc.add(*v);
                    }
                    stack.truncate(start);
                    stack.push(acc);
                }
                Instr::Mul(n) => {
                    let start = stack.len() - n;
                    let mut acc = stack[start];
                    for v in &stack[start + 1..] {
                        acc = acc.mul(*v);
                    }
                    stack.truncate(start);
                    stack.push(acc);
                }
                Instr::Powi(n) => {
                    if let Some(top) = stack.last_mut() {
                        *top = top.powi(n);
                    }
                }
                Instr::Sqrt => {
                    if let Some(top) = stack.last_mut() {
                        *top = top.sqrt();
                    }
                }
                Instr::Recip => {
                    if let Some(top) = stack.last_mut() {
                        *top = top.recip();
                    }
                }
                Instr::Pow => {
                    let exponent = stack.pop().map(Scaled::to_f64).unwrap_or(f64::NAN);
                    if let Some(top) = stack.last_mut() {
                        *top = apply_pow(*top, exponent);
                    }
                }
                Instr::Call(f) => {
                    if let Some(top) = stack.last_mut() {
                        *top = apply_func(f, *top);
                    }
                }
                Instr::MulConst(c) => {
                    if let Some(top) = stack.last_mut() {
                        *top = top.mul(c);
                    }
                }
                Instr::AddConst(c) => {
                    if let Some(top) = stack.last_mut() {
                        *top = top.add(c);
                    }
                }
                Instr::LoadMul(i, c) => {
                    stack.push(Scaled::new(values.get(i).copied().unwrap_or(f64::NAN)).mul(c));
                }
            }
        }
        stack.pop().map(Scaled::to_f64).unwrap_or(f64::NAN)
    }
}

/// Constant leaves are folded by `emit` before the match; this arm is never
/// taken, and is written as a function so the intent is named.
fn unreachable_constant() {}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::syntax::{read_answer, Context, Mode};

    fn program(text: &str) -> Program {
        let e = read_answer(text, &Context::new(Mode::Answer, &[]))
            .unwrap()
            .value;
        Program::compile(&crate::symbolic::simplify::simplify(&e), &["t"]).unwrap()
    }

    #[test]
    fn ordinary_values_take_the_plain_path() {
        let p = program("10*exp(-t/4)*(cos(sqrt(15)*t/4) + sin(sqrt(15)*t/4)/sqrt(15))");
        let mut stack = p.new_stack();
        for t in [0.0, 0.5, 3.0, 10.0] {
            assert!(p.eval_plain(&[t], &mut stack).is_some(), "t = {t}");
        }
    }

    #[test]
    fn overflowing_intermediates_fall_back_to_the_extended_range() {
        let p = program("exp(-5000t)*cosh(5000t)");
        let mut stack = p.new_stack();
        assert!(p.eval_plain(&[1.0], &mut stack).is_none());
        assert!((p.eval_with(&[1.0], &mut stack) - 0.5).abs() < 1e-15);
    }
}
