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
                for x in xs {
                    self.emit(x, depth)?;
                }
                let instr = if matches!(e, Expr::Add(_)) {
                    Instr::Add(xs.len())
                } else {
                    Instr::Mul(xs.len())
                };
                self.push(instr, depth, xs.len());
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
            }
        }
        stack.pop().map(Scaled::to_f64).unwrap_or(f64::NAN)
    }
}

/// Constant leaves are folded by `emit` before the match; this arm is never
/// taken, and is written as a function so the intent is named.
fn unreachable_constant() {}
