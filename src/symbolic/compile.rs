//! A compiled evaluator for grading: an expression becomes a flat postfix
//! instruction list over extended-range reals ([`Scaled`]), with constant
//! subexpressions folded at compile time. Evaluating it at a point touches no
//! allocator: the value stack is a caller-owned, reusable buffer.

use super::budget::{Budget, OutOfWork, Stage};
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
    /// Fails when `e` has a symbol that is not among them. Not metered: for
    /// expressions of bounded size; see [`Program::compile_within`].
    pub fn compile(e: &Expr, variables: &[&str]) -> Result<Program, EvalError> {
        Program::compile_within(e, variables, &Budget::new(u64::MAX))
    }

    /// [`Program::compile`], charging `budget` one unit per node visited,
    /// per instruction emitted and per node of a constant subexpression
    /// evaluated; too complex when it runs out. Compiling is linear in the
    /// size of `e`.
    pub fn compile_within(
        e: &Expr,
        variables: &[&str],
        budget: &Budget,
    ) -> Result<Program, EvalError> {
        let mut program = Program {
            code: Vec::new(),
            variables: variables.iter().map(|v| v.to_string()).collect(),
            max_stack: 0,
        };
        let mut facts = Vec::new();
        collect_facts(e, &mut facts, budget);
        let out_of_work = |OutOfWork| EvalError::from(budget.exhausted(Stage::Compiling));
        budget.check().map_err(out_of_work)?;
        let mut emitter = Emitter {
            program: &mut program,
            facts: &facts,
            budget,
            depth: 0,
        };
        match emitter.emit(e, 0) {
            Ok(()) => Ok(program),
            Err(Failure::Eval(error)) => Err(error),
            Err(Failure::OutOfWork) => Err(out_of_work(OutOfWork)),
        }
    }

    /// The number of instructions: the cost of one evaluation, in budget
    /// units.
    pub fn len(&self) -> usize {
        self.code.len()
    }

    /// Whether there are no instructions (never, for a compiled expression).
    pub fn is_empty(&self) -> bool {
        self.code.is_empty()
    }

    /// The variables, in the order [`Program::eval`] takes their values.
    pub fn variables(&self) -> &[String] {
        &self.variables
    }
}

/// Per node of the tree, in pre-order: whether it is constant and the size
/// of its subtree (so the emitter can step over it). Computed once, so that
/// compiling is linear; asking [`Expr::is_constant`] at every node made it
/// quadratic in the depth.
#[derive(Clone, Copy)]
struct Fact {
    constant: bool,
    size: usize,
}

fn collect_facts(e: &Expr, facts: &mut Vec<Fact>, budget: &Budget) -> Fact {
    budget.spend(1);
    let at = facts.len();
    facts.push(Fact {
        constant: false,
        size: 1,
    });
    let mut children = |xs: &mut dyn Iterator<Item = &Expr>| {
        let mut fact = Fact {
            constant: true,
            size: 1,
        };
        for x in xs {
            let child = collect_facts(x, facts, budget);
            fact.constant &= child.constant;
            fact.size += child.size;
        }
        fact
    };
    let fact = match e {
        Expr::Num(_) | Expr::Const(_) => Fact {
            constant: true,
            size: 1,
        },
        Expr::Sym(_) | Expr::Deriv(..) => Fact {
            constant: false,
            size: 1,
        },
        Expr::Add(xs) | Expr::Mul(xs) => children(&mut xs.iter()),
        Expr::Pow(a, b) => children(&mut [&**a, &**b].into_iter()),
        Expr::Call(_, a) => children(&mut std::iter::once(&**a)),
    };
    facts[at] = fact;
    fact
}

/// Why emitting stopped.
enum Failure {
    Eval(EvalError),
    OutOfWork,
}

impl From<EvalError> for Failure {
    fn from(e: EvalError) -> Self {
        Failure::Eval(e)
    }
}

impl From<OutOfWork> for Failure {
    fn from(_: OutOfWork) -> Self {
        Failure::OutOfWork
    }
}

struct Emitter<'a> {
    program: &'a mut Program,
    facts: &'a [Fact],
    budget: &'a Budget,
    depth: usize,
}

impl Emitter<'_> {
    fn push(&mut self, instr: Instr, pops: usize) -> Result<(), Failure> {
        self.budget.charge(1)?;
        self.depth = self.depth + 1 - pops;
        self.program.max_stack = self.program.max_stack.max(self.depth);
        self.program.code.push(instr);
        Ok(())
    }

    /// The value of the constant subtree `e` at pre-order index `at`.
    fn constant(&self, e: &Expr, at: usize) -> Result<Scaled, Failure> {
        self.budget.charge(self.facts[at].size as u64)?;
        Ok(eval_scaled(e, &Bindings::new())?)
    }

    /// The pre-order indices of the first `count` children of the node at
    /// `at`.
    fn children(&self, at: usize, count: usize) -> Vec<usize> {
        let mut next = at + 1;
        (0..count)
            .map(|_| {
                let here = next;
                next += self.facts[here].size;
                here
            })
            .collect()
    }

    fn emit(&mut self, e: &Expr, at: usize) -> Result<(), Failure> {
        if self.facts[at].constant {
            let value = self.constant(e, at)?;
            return self.push(Instr::Push(value), 0);
        }
        match e {
            Expr::Sym(name) => {
                let index = self.program.slot(name)?;
                self.push(Instr::Load(index), 0)?;
            }
            Expr::Deriv(name, order) => {
                let index = self.program.slot(&deriv_key(name, *order))?;
                self.push(Instr::Load(index), 0)?;
            }
            Expr::Add(xs) | Expr::Mul(xs) => {
                // Constant terms or factors are folded into one constant and
                // applied with a single fused instruction, and `c·t` becomes
                // one load: fewer instructions per point. The fold adds (or
                // multiplies) them in order from 0 (or 1), exactly as
                // evaluating their sum (or product) would.
                let is_sum = matches!(e, Expr::Add(_));
                let neutral = Scaled::new(if is_sum { 0.0 } else { 1.0 });
                let mut folded: Option<Scaled> = None;
                let mut varying: Vec<(&Expr, usize)> = Vec::new();
                for (x, i) in xs.iter().zip(self.children(at, xs.len())) {
                    if self.facts[i].constant {
                        let v = self.constant(x, i)?;
                        let acc = folded.unwrap_or(neutral);
                        folded = Some(if is_sum { acc.add(v) } else { acc.mul(v) });
                    } else {
                        varying.push((x, i));
                    }
                }
                let folded = folded.filter(|c| *c != neutral);
                if let ([(Expr::Sym(name), _)], Some(c), false) =
                    (varying.as_slice(), folded, is_sum)
                {
                    let index = self.program.slot(name)?;
                    return self.push(Instr::LoadMul(index, c), 0);
                }
                for &(x, i) in &varying {
                    self.emit(x, i)?;
                }
                if varying.len() > 1 {
                    let instr = if is_sum {
                        Instr::Add(varying.len())
                    } else {
                        Instr::Mul(varying.len())
                    };
                    self.push(instr, varying.len())?;
                }
                if let Some(c) = folded {
                    let instr = if is_sum {
                        Instr::AddConst(c)
                    } else {
                        Instr::MulConst(c)
                    };
                    self.push(instr, 1)?;
                }
            }
            Expr::Pow(b, x) => {
                let children = self.children(at, 2);
                self.emit(b, children[0])?;
                match x.as_num().map(|n| n.to_f64()) {
                    Some(v) if v.fract() == 0.0 && v.abs() <= 1024.0 => {
                        if v == -1.0 {
                            self.push(Instr::Recip, 1)?;
                        } else {
                            self.push(Instr::Powi(v as i32), 1)?;
                        }
                    }
                    Some(0.5) => self.push(Instr::Sqrt, 1)?,
                    _ => {
                        self.emit(x, children[1])?;
                        self.push(Instr::Pow, 2)?;
                    }
                }
            }
            Expr::Call(f, a) => {
                self.emit(a, at + 1)?;
                self.push(Instr::Call(*f), 1)?;
            }
            // Constant leaves were folded above (their fact says constant).
            Expr::Num(_) | Expr::Const(_) => {
                if super::never!(true, "a constant leaf reached the emitter") {
                    let value = self.constant(e, at)?;
                    self.push(Instr::Push(value), 0)?;
                }
            }
        }
        Ok(())
    }
}

impl Program {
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
        if let Some(v) = self.eval_plain(values) {
            return v;
        }
        self.eval_scaled(values, stack)
    }

    /// Plain-double evaluation; `None` as soon as an intermediate is not a
    /// safely representable double. The value stack is a fixed array on the
    /// machine stack (programs deeper than it take the extended path).
    fn eval_plain(&self, values: &[f64]) -> Option<f64> {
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
        for t in [0.0, 0.5, 3.0, 10.0] {
            assert!(p.eval_plain(&[t]).is_some(), "t = {t}");
        }
    }

    #[test]
    fn overflowing_intermediates_fall_back_to_the_extended_range() {
        let p = program("exp(-5000t)*cosh(5000t)");
        let mut stack = p.new_stack();
        assert!(p.eval_plain(&[1.0]).is_none());
        assert!((p.eval_with(&[1.0], &mut stack) - 0.5).abs() < 1e-15);
    }
}
