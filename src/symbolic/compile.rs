//! A compiled evaluator for grading: expressions become a flat list of
//! operations over extended-range reals ([`Scaled`]), one register per
//! operation, with constant subexpressions folded at compile time and equal
//! subexpressions computed once. Evaluating touches no allocator once the
//! caller's reusable [`Scratch`] has grown to the program's size.
//!
//! Several expressions compile into one program ([`Program::compile_all`])
//! whose outputs share their common parts: an answer, its velocity and its
//! acceleration share every exponential, sine and cosine, so the three cost
//! little more than the acceleration alone (the grader evaluates all three at
//! each point where it checks the equation).
//!
//! A program of several variables can have some of them bound to values
//! ([`Program::bind`]): what reads only those is computed once, and what is
//! left is a program of the others. A class with per-student numbers compiles
//! a part's solution in letters once and binds it to each student's draw.

use super::budget::{Budget, OutOfWork, Stage};
use super::eval::{apply_func, apply_pow, deriv_key, eval_scaled, Bindings, EvalError};
use super::expr::{Expr, Func};
use super::hash::FxHasher;
use super::scaled::Scaled;
use std::collections::HashMap;
use std::hash::{Hash, Hasher};

/// A register: the index of the operation that wrote it.
type Reg = u32;

#[derive(Clone, Copy, Debug, PartialEq)]
enum Op {
    Const(Scaled),
    Load(u32),
    /// A variable times a constant (`ω·t`).
    LoadMul(u32, Scaled),
    /// The sum of the registers `operands[from..to]`, in order.
    Add(u32, u32),
    /// Their product, in order.
    Mul(u32, u32),
    /// The sum of two registers (the commonest sum, without the operand
    /// list).
    Add2(Reg, Reg),
    /// The product of two registers.
    Mul2(Reg, Reg),
    /// A register to an integer power.
    Powi(Reg, i32),
    /// Base to exponent.
    Pow(Reg, Reg),
    Sqrt(Reg),
    Recip(Reg),
    Call(Func, Reg),
    /// A register times a constant.
    MulConst(Reg, Scaled),
    /// A register plus a constant.
    AddConst(Reg, Scaled),
}

/// Compiled expressions of named variables.
#[derive(Clone, Debug)]
pub struct Program {
    code: Vec<Op>,
    /// The operands of the n-ary operations.
    operands: Vec<Reg>,
    /// The register of each compiled expression.
    outputs: Vec<Reg>,
    variables: Vec<String>,
}

/// Registers for evaluating programs, reused from one evaluation to the
/// next (and between programs).
#[derive(Clone, Debug, Default)]
pub struct Scratch {
    plain: Vec<f64>,
    scaled: Vec<Scaled>,
}

impl Program {
    /// The bytes the program holds on the heap (its code, operands, outputs
    /// and variable names): what a cache of programs counts to bound its
    /// memory.
    pub fn heap_bytes(&self) -> usize {
        use std::mem::size_of;
        self.code.capacity() * size_of::<Op>()
            + (self.operands.capacity() + self.outputs.capacity()) * size_of::<Reg>()
            + self.variables.capacity() * size_of::<String>()
            + self.variables.iter().map(String::capacity).sum::<usize>()
    }

    /// Compiles `e` for evaluation at values of `variables` (in that order).
    /// Fails when `e` has a symbol that is not among them. Not metered: for
    /// expressions of bounded size; see [`Program::compile_within`].
    pub fn compile(e: &Expr, variables: &[&str]) -> Result<Program, EvalError> {
        Program::compile_within(e, variables, &Budget::new(u64::MAX))
    }

    /// [`Program::compile`], charging `budget` one unit per node visited,
    /// per operation emitted and per node of a constant subexpression
    /// evaluated; too complex when it runs out. Compiling is linear in the
    /// size of `e`.
    pub fn compile_within(
        e: &Expr,
        variables: &[&str],
        budget: &Budget,
    ) -> Result<Program, EvalError> {
        Program::compile_all(&[e], variables, budget)
    }

    /// Compiles several expressions into one program with an output each
    /// (in order), sharing their common subexpressions; charged as
    /// [`Program::compile_within`].
    pub fn compile_all(
        exprs: &[&Expr],
        variables: &[&str],
        budget: &Budget,
    ) -> Result<Program, EvalError> {
        let mut program = Program {
            code: Vec::new(),
            operands: Vec::new(),
            outputs: Vec::with_capacity(exprs.len()),
            variables: variables.iter().map(|v| v.to_string()).collect(),
        };
        let out_of_work = |OutOfWork| EvalError::from(budget.exhausted(Stage::Compiling));
        let mut memo: HashMap<u64, Vec<(&Expr, Reg)>> = HashMap::new();
        for e in exprs {
            let mut facts = Vec::new();
            collect_facts(e, &mut facts, budget);
            budget.check().map_err(out_of_work)?;
            let mut emitter = Emitter {
                program: &mut program,
                facts: &facts,
                budget,
                memo: &mut memo,
            };
            match emitter.emit(e, 0) {
                Ok(reg) => program.outputs.push(reg),
                Err(Failure::Eval(error)) => return Err(error),
                Err(Failure::OutOfWork) => return Err(out_of_work(OutOfWork)),
            }
        }
        Ok(program)
    }

    /// The number of operations: the cost of one evaluation, in budget
    /// units.
    pub fn len(&self) -> usize {
        self.code.len()
    }

    /// Whether there are no operations (never, for a compiled expression).
    pub fn is_empty(&self) -> bool {
        self.code.is_empty()
    }

    /// The variables, in the order [`Program::eval`] takes their values.
    pub fn variables(&self) -> &[String] {
        &self.variables
    }

    /// How many expressions were compiled (the values
    /// [`Program::eval_all_with`] writes).
    pub fn outputs(&self) -> usize {
        self.outputs.len()
    }
}

/// Per node of the tree, in pre-order: whether it is constant, the size of
/// its subtree (so the emitter can step over it) and a hash of it (so equal
/// subtrees are found without comparing every pair). Computed once, so
/// that compiling is linear; asking [`Expr::is_constant`] at every node made
/// it quadratic in the depth.
#[derive(Clone, Copy)]
struct Fact {
    constant: bool,
    size: usize,
    hash: u64,
}

/// A hash of one node from its kind and its children's hashes (mixed in as
/// they come, without a list).
fn node_hash(kind: &impl Hash, children: impl IntoIterator<Item = u64>) -> u64 {
    let mut h = FxHasher::default();
    kind.hash(&mut h);
    for child in children {
        h.add(child);
    }
    h.finish()
}

/// What identifies a node apart from its children.
#[derive(Hash)]
enum Kind<'a> {
    Leaf(&'a Expr),
    Add,
    Mul,
    Pow,
    Call(Func),
}

fn collect_facts(e: &Expr, facts: &mut Vec<Fact>, budget: &Budget) -> Fact {
    budget.spend(1);
    let at = facts.len();
    facts.push(Fact {
        constant: false,
        size: 1,
        hash: 0,
    });
    let mut children = |kind: Kind, xs: &mut dyn Iterator<Item = &Expr>| {
        let mut fact = Fact {
            constant: true,
            size: 1,
            hash: 0,
        };
        let mut h = FxHasher::default();
        kind.hash(&mut h);
        for x in xs {
            let child = collect_facts(x, facts, budget);
            fact.constant &= child.constant;
            fact.size += child.size;
            h.add(child.hash);
        }
        fact.hash = h.finish();
        fact
    };
    let fact = match e {
        Expr::Num(_) | Expr::Const(_) => Fact {
            constant: true,
            size: 1,
            hash: node_hash(&Kind::Leaf(e), []),
        },
        Expr::Sym(_) | Expr::Deriv(..) => Fact {
            constant: false,
            size: 1,
            hash: node_hash(&Kind::Leaf(e), []),
        },
        Expr::Add(xs) => children(Kind::Add, &mut xs.iter()),
        Expr::Mul(xs) => children(Kind::Mul, &mut xs.iter()),
        Expr::Pow(a, b) => children(Kind::Pow, &mut [&**a, &**b].into_iter()),
        Expr::Call(f, a) => children(Kind::Call(*f), &mut std::iter::once(&**a)),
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

struct Emitter<'a, 'e> {
    program: &'a mut Program,
    facts: &'a [Fact],
    budget: &'a Budget,
    /// Subtrees already emitted, by hash: equal ones share a register.
    memo: &'a mut HashMap<u64, Vec<(&'e Expr, Reg)>>,
}

impl<'e> Emitter<'_, 'e> {
    fn push(&mut self, op: Op) -> Result<Reg, Failure> {
        self.budget.charge(1)?;
        let reg = Reg::try_from(self.program.code.len()).map_err(|_| Failure::OutOfWork)?;
        self.program.code.push(op);
        Ok(reg)
    }

    fn operands(&mut self, regs: &[Reg]) -> Result<(u32, u32), Failure> {
        let from = u32::try_from(self.program.operands.len()).map_err(|_| Failure::OutOfWork)?;
        self.program.operands.extend_from_slice(regs);
        let to = u32::try_from(self.program.operands.len()).map_err(|_| Failure::OutOfWork)?;
        Ok((from, to))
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

    fn variable(&self, name: &str) -> Result<u32, Failure> {
        let index = self.program.slot(name)?;
        u32::try_from(index).map_err(|_| Failure::OutOfWork)
    }

    /// Emits `e` (at pre-order index `at`), or finds the register of an
    /// equal subtree emitted before.
    fn emit(&mut self, e: &'e Expr, at: usize) -> Result<Reg, Failure> {
        let hash = self.facts[at].hash;
        if let Some(bucket) = self.memo.get(&hash) {
            // Comparing costs at most the size of the subtree.
            self.budget.charge(self.facts[at].size as u64)?;
            if let Some(&(_, reg)) = bucket.iter().find(|(x, _)| *x == e) {
                return Ok(reg);
            }
        }
        let reg = self.emit_new(e, at)?;
        self.memo.entry(hash).or_default().push((e, reg));
        Ok(reg)
    }

    fn emit_new(&mut self, e: &'e Expr, at: usize) -> Result<Reg, Failure> {
        if self.facts[at].constant {
            let value = self.constant(e, at)?;
            return self.push(Op::Const(value));
        }
        match e {
            Expr::Sym(name) => {
                let index = self.variable(name)?;
                self.push(Op::Load(index))
            }
            Expr::Deriv(name, order) => {
                let index = self.variable(&deriv_key(name, *order))?;
                self.push(Op::Load(index))
            }
            Expr::Add(xs) | Expr::Mul(xs) => {
                // Constant terms or factors are folded into one constant and
                // applied with a single fused operation, and `c·t` becomes
                // one load. The fold adds (or multiplies) them in order from
                // 0 (or 1), exactly as evaluating their sum (or product)
                // would.
                let is_sum = matches!(e, Expr::Add(_));
                let neutral = Scaled::new(if is_sum { 0.0 } else { 1.0 });
                let mut folded: Option<Scaled> = None;
                let mut varying: Vec<(&'e Expr, usize)> = Vec::new();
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
                    let index = self.variable(name)?;
                    return self.push(Op::LoadMul(index, c));
                }
                let mut regs = Vec::with_capacity(varying.len());
                for &(x, i) in &varying {
                    regs.push(self.emit(x, i)?);
                }
                let mut reg = match regs.as_slice() {
                    [one] => *one,
                    &[a, b] => self.push(if is_sum {
                        Op::Add2(a, b)
                    } else {
                        Op::Mul2(a, b)
                    })?,
                    _ => {
                        let (from, to) = self.operands(&regs)?;
                        self.push(if is_sum {
                            Op::Add(from, to)
                        } else {
                            Op::Mul(from, to)
                        })?
                    }
                };
                if let Some(c) = folded {
                    reg = self.push(if is_sum {
                        Op::AddConst(reg, c)
                    } else {
                        Op::MulConst(reg, c)
                    })?;
                }
                Ok(reg)
            }
            Expr::Pow(b, x) => {
                let children = self.children(at, 2);
                let base = self.emit(b, children[0])?;
                match x.as_num().map(|n| n.to_f64()) {
                    Some(v) if v.fract() == 0.0 && v.abs() <= 1024.0 => {
                        if v == -1.0 {
                            self.push(Op::Recip(base))
                        } else {
                            self.push(Op::Powi(base, v as i32))
                        }
                    }
                    Some(0.5) => self.push(Op::Sqrt(base)),
                    _ => {
                        let exponent = self.emit(x, children[1])?;
                        self.push(Op::Pow(base, exponent))
                    }
                }
            }
            Expr::Call(f, a) => {
                let arg = self.emit(a, at + 1)?;
                self.push(Op::Call(*f, arg))
            }
            // Constant leaves were folded above (their fact says constant).
            Expr::Num(_) | Expr::Const(_) => {
                let value = if super::never!(true, "a constant leaf reached the emitter") {
                    self.constant(e, at)?
                } else {
                    Scaled::new(f64::NAN)
                };
                self.push(Op::Const(value))
            }
        }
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

    /// Registers for evaluating this program (or any other), to pass to
    /// [`Program::eval_with`] again and again.
    pub fn new_stack(&self) -> Scratch {
        Scratch {
            plain: Vec::with_capacity(self.code.len()),
            scaled: Vec::new(),
        }
    }

    /// Evaluates the (first) expression at `values` (one per variable, in
    /// order); allocates its registers.
    pub fn eval(&self, values: &[f64]) -> f64 {
        let mut scratch = self.new_stack();
        self.eval_with(values, &mut scratch)
    }

    /// Evaluates the (first) expression at `values`, using `scratch` for the
    /// registers (no allocation once it has grown to the program's size).
    pub fn eval_with(&self, values: &[f64], scratch: &mut Scratch) -> f64 {
        let mut out = [f64::NAN];
        self.eval_all_with(values, scratch, &mut out);
        out[0]
    }

    /// Evaluates every expression at `values` into `out` (one value per
    /// output, in order; extra places are left alone).
    pub fn eval_all_with(&self, values: &[f64], scratch: &mut Scratch, out: &mut [f64]) {
        // Almost every point of almost every answer stays well inside the
        // double range: evaluate in plain doubles first, and only when an
        // intermediate leaves the safe range (an exponential of more than
        // 700, a product that overflows or underflows, a NaN) evaluate again
        // with the extended range, which is exact about such cases.
        if self.eval_plain(values, &mut scratch.plain).is_some() {
            for (o, &r) in out.iter_mut().zip(&self.outputs) {
                *o = scratch.plain.get(r as usize).copied().unwrap_or(f64::NAN);
            }
            return;
        }
        self.eval_scaled(values, &mut scratch.scaled);
        for (o, &r) in out.iter_mut().zip(&self.outputs) {
            *o = scratch
                .scaled
                .get(r as usize)
                .map_or(f64::NAN, |v| v.to_f64());
        }
    }

    /// log10 of the (first) expression's size at `values` when it is a finite
    /// number too large for a double (`e^(t²)` at t = 30), which
    /// [`Program::eval_with`] gives as ±∞; `None` otherwise (a double, a
    /// true infinity such as a pole, or undefined). Evaluates in the extended
    /// range: for a caller that met an infinite value and must say which.
    pub fn log10_beyond_double(&self, values: &[f64], scratch: &mut Scratch) -> Option<f64> {
        self.eval_scaled(values, &mut scratch.scaled);
        let &first = self.outputs.first()?;
        scratch.scaled.get(first as usize)?.log10_beyond_double()
    }

    /// [`Program::eval_all_with`] in plain doubles only: `false`, with `out`
    /// left alone, when an intermediate leaves the safe range, where the
    /// extended range (several times slower) would be needed. For a caller
    /// that may skip such a point (the residual far past the horizon, where
    /// a damped answer's exponentials underflow).
    pub fn eval_all_plain(&self, values: &[f64], scratch: &mut Scratch, out: &mut [f64]) -> bool {
        if self.eval_plain(values, &mut scratch.plain).is_none() {
            return false;
        }
        for (o, &r) in out.iter_mut().zip(&self.outputs) {
            *o = scratch.plain.get(r as usize).copied().unwrap_or(f64::NAN);
        }
        true
    }

    /// Plain-double evaluation into `regs`; `None` as soon as an
    /// intermediate is not a safely representable double.
    fn eval_plain(&self, values: &[f64], regs: &mut Vec<f64>) -> Option<()> {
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
        regs.clear();
        for op in &self.code {
            let r = |i: Reg| regs.get(i as usize).copied();
            let v = match *op {
                Op::Const(c) => {
                    if c.s != 0.0 {
                        return None;
                    }
                    c.m
                }
                Op::Load(i) => *values.get(i as usize)?,
                Op::LoadMul(i, c) => {
                    if c.s != 0.0 {
                        return None;
                    }
                    let x = *values.get(i as usize)?;
                    let v = x * c.m;
                    if v == 0.0 && x != 0.0 {
                        return None;
                    }
                    v
                }
                Op::Add(from, to) => {
                    let operands = self.operands.get(from as usize..to as usize)?;
                    let mut terms = operands.iter().map(|&i| regs.get(i as usize).copied());
                    let first = terms.next()??;
                    let mut sum = first;
                    for term in terms {
                        sum += term?;
                    }
                    sum
                }
                Op::Add2(a, b) => r(a)? + r(b)?,
                Op::Mul2(a, b) => {
                    let (x, y) = (r(a)?, r(b)?);
                    let v = x * y;
                    // An underflow to zero from non-zero factors is a lost
                    // value, not a zero (as in `Mul`, which starts from 1).
                    if v == 0.0 && x != 0.0 && y != 0.0 {
                        return None;
                    }
                    v
                }
                Op::Mul(from, to) => {
                    let operands = self.operands.get(from as usize..to as usize)?;
                    let mut product: f64 = 1.0;
                    for &i in operands {
                        let v = *regs.get(i as usize)?;
                        let before = product;
                        product *= v;
                        // An underflow to zero from non-zero factors is a
                        // lost value, not a zero.
                        if product == 0.0 && before != 0.0 && v != 0.0 {
                            return None;
                        }
                    }
                    product
                }
                Op::MulConst(a, c) => {
                    if c.s != 0.0 {
                        return None;
                    }
                    let x = r(a)?;
                    let v = x * c.m;
                    if v == 0.0 && x != 0.0 {
                        return None;
                    }
                    v
                }
                Op::AddConst(a, c) => {
                    if c.s != 0.0 {
                        return None;
                    }
                    r(a)? + c.m
                }
                Op::Powi(a, k) => {
                    let x = r(a)?;
                    let v = x.powi(k);
                    if v == 0.0 && x != 0.0 {
                        return None;
                    }
                    v
                }
                Op::Sqrt(a) => r(a)?.sqrt(),
                Op::Recip(a) => 1.0 / r(a)?,
                Op::Pow(a, b) => {
                    let (x, y) = (r(a)?, r(b)?);
                    let v = x.powf(y);
                    if v == 0.0 && x != 0.0 {
                        return None;
                    }
                    v
                }
                Op::Call(f, a) => {
                    let x = r(a)?;
                    match f {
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
                    }
                }
            };
            regs.push(safe(v)?);
        }
        Some(())
    }

    /// Extended-range evaluation (see [`Scaled`]) into `regs`.
    fn eval_scaled(&self, values: &[f64], regs: &mut Vec<Scaled>) {
        regs.clear();
        let nan = Scaled::new(f64::NAN);
        for op in &self.code {
            let r = |i: Reg| regs.get(i as usize).copied().unwrap_or(nan);
            let fold = |from: u32, to: u32, combine: fn(Scaled, Scaled) -> Scaled| {
                let operands = self.operands.get(from as usize..to as usize).unwrap_or(&[]);
                let mut values = operands.iter().map(|&i| r(i));
                let first = values.next().unwrap_or(nan);
                values.fold(first, combine)
            };
            let v = match *op {
                Op::Const(c) => c,
                Op::Load(i) => Scaled::new(values.get(i as usize).copied().unwrap_or(f64::NAN)),
                Op::LoadMul(i, c) => {
                    Scaled::new(values.get(i as usize).copied().unwrap_or(f64::NAN)).mul(c)
                }
                Op::Add(from, to) => fold(from, to, Scaled::add),
                Op::Mul(from, to) => fold(from, to, Scaled::mul),
                Op::Add2(a, b) => r(a).add(r(b)),
                Op::Mul2(a, b) => r(a).mul(r(b)),
                Op::Powi(a, n) => r(a).powi(n),
                Op::Sqrt(a) => r(a).sqrt(),
                Op::Recip(a) => r(a).recip(),
                Op::Pow(a, b) => apply_pow(r(a), r(b).to_f64()),
                Op::Call(f, a) => apply_func(f, r(a)),
                Op::MulConst(a, c) => r(a).mul(c),
                Op::AddConst(a, c) => r(a).add(c),
            };
            regs.push(v);
        }
    }
}

/// The value of a register of a program being bound: a constant (not yet
/// given a register of the bound program) or a register of it.
#[derive(Clone, Copy)]
enum Bound {
    Constant(Scaled),
    Register(Reg),
}

/// Writes a bound program: the operations that still depend on a free
/// variable, over registers renumbered as they are emitted.
struct Binder {
    bound: Program,
    /// For each register of `program`, once reached.
    values: Vec<Option<Bound>>,
    /// The new index of each free variable of `program`.
    free: Vec<Option<u32>>,
    /// The operations emitted, for sharing equal ones.
    emitted: HashMap<OpKey, Reg, std::hash::BuildHasherDefault<FxHasher>>,
    /// Reused lists of an n-ary operation's operands.
    varying: Vec<Reg>,
    regs: Vec<Reg>,
}

/// What identifies an operation of a bound program, for finding an equal
/// one emitted before: its kind, its registers or variable, and its
/// constant's bits (an n-ary operation's operands are compared as a list).
type OpKey = (u8, u64, u64, u64);

fn op_key(op: &Op, operands: &[Reg]) -> OpKey {
    let bits = |c: Scaled| (c.m.to_bits(), c.s.to_bits());
    let list = |from: u32, to: u32| {
        let mut h = FxHasher::default();
        for &r in operands.get(from as usize..to as usize).unwrap_or(&[]) {
            h.add(u64::from(r));
        }
        h.finish()
    };
    match *op {
        Op::Const(c) => (0, 0, bits(c).0, bits(c).1),
        Op::Load(i) => (1, u64::from(i), 0, 0),
        Op::LoadMul(i, c) => (2, u64::from(i), bits(c).0, bits(c).1),
        Op::Add(from, to) => (3, list(from, to), u64::from(to - from), 0),
        Op::Mul(from, to) => (4, list(from, to), u64::from(to - from), 0),
        Op::Add2(a, b) => (5, u64::from(a), u64::from(b), 0),
        Op::Mul2(a, b) => (6, u64::from(a), u64::from(b), 0),
        Op::Powi(a, n) => (7, u64::from(a), n as u64, 0),
        Op::Pow(a, b) => (8, u64::from(a), u64::from(b), 0),
        Op::Sqrt(a) => (9, u64::from(a), 0, 0),
        Op::Recip(a) => (10, u64::from(a), 0, 0),
        Op::Call(f, a) => (11, u64::from(a), f as u64, 0),
        Op::MulConst(a, c) => (12, u64::from(a), bits(c).0, bits(c).1),
        Op::AddConst(a, c) => (13, u64::from(a), bits(c).0, bits(c).1),
    }
}

impl Binder {
    /// Emits `op`, or returns the register of an equal operation emitted
    /// before (binding makes equal operations of different letters: the
    /// derivative's `√(4km − c²)·t/(2m)` and the motion's are one `3.95·t`).
    fn push(&mut self, op: Op) -> Reg {
        let key = op_key(&op, &self.bound.operands);
        // Operations with an operand list compare equal by hash only when
        // the lists are equal too.
        let same = |found: Reg, bound: &Program| match (bound.code[found as usize], op) {
            (Op::Add(f1, t1), Op::Add(f2, t2)) | (Op::Mul(f1, t1), Op::Mul(f2, t2)) => {
                bound.operands[f1 as usize..t1 as usize] == bound.operands[f2 as usize..t2 as usize]
            }
            _ => true,
        };
        if let Some(&found) = self.emitted.get(&key) {
            if same(found, &self.bound) {
                return found;
            }
        }
        self.bound.code.push(op);
        let reg = (self.bound.code.len() - 1) as Reg;
        self.emitted.insert(key, reg);
        reg
    }

    /// A register holding `old`'s value, emitting a constant's the first
    /// time it is needed as one.
    fn register(&mut self, old: Reg) -> Reg {
        match self.values[old as usize] {
            Some(Bound::Register(r)) => r,
            Some(Bound::Constant(c)) => {
                let r = self.push(Op::Const(c));
                self.values[old as usize] = Some(Bound::Register(r));
                r
            }
            None => self.push(Op::Const(Scaled::new(f64::NAN))),
        }
    }

    fn constant(&self, old: Reg) -> Option<Scaled> {
        match self.values[old as usize] {
            Some(Bound::Constant(c)) => Some(c),
            _ => None,
        }
    }

    /// A sum or product of `operands`: its constant operands folded into
    /// one, applied with a single fused operation, as the compiler does.
    fn n_ary(&mut self, operands: &[Reg], is_sum: bool) -> Reg {
        let neutral = Scaled::new(if is_sum { 0.0 } else { 1.0 });
        let mut folded: Option<Scaled> = None;
        let mut varying = std::mem::take(&mut self.varying);
        varying.clear();
        for &old in operands {
            match self.constant(old) {
                Some(c) => {
                    let acc = folded.unwrap_or(neutral);
                    folded = Some(if is_sum { acc.add(c) } else { acc.mul(c) });
                }
                None => varying.push(old),
            }
        }
        let folded = folded.filter(|c| *c != neutral);
        let mut regs = std::mem::take(&mut self.regs);
        regs.clear();
        for &old in &varying {
            let r = self.register(old);
            regs.push(r);
        }
        self.varying = varying;
        let reg = self.n_ary_of(&regs, folded, is_sum, neutral);
        self.regs = regs;
        reg
    }

    /// The sum or product of the registers `regs` and the constant `folded`.
    fn n_ary_of(
        &mut self,
        regs: &[Reg],
        folded: Option<Scaled>,
        is_sum: bool,
        neutral: Scaled,
    ) -> Reg {
        if let (&[one], Some(c), false) = (regs, folded, is_sum) {
            return self.scale(one, c);
        }
        let mut reg = match regs {
            [] => self.push(Op::Const(neutral)),
            [one] => *one,
            &[a, b] => self.push(if is_sum {
                Op::Add2(a, b)
            } else {
                Op::Mul2(a, b)
            }),
            _ => {
                let from = self.bound.operands.len() as u32;
                self.bound.operands.extend_from_slice(regs);
                let to = self.bound.operands.len() as u32;
                self.push(if is_sum {
                    Op::Add(from, to)
                } else {
                    Op::Mul(from, to)
                })
            }
        };
        if let Some(c) = folded {
            reg = if is_sum {
                self.push(Op::AddConst(reg, c))
            } else {
                self.scale(reg, c)
            };
        }
        reg
    }

    /// `reg` times the constant `c`, folded into the load or the scaling
    /// that wrote `reg` (`(x·c1)·c` is one operation, as the compiler makes
    /// `c·t` from numbers); what is left unread is dropped at the end.
    fn scale(&mut self, reg: Reg, c: Scaled) -> Reg {
        match self.bound.code[reg as usize] {
            Op::LoadMul(i, c1) => self.push(Op::LoadMul(i, c1.mul(c))),
            Op::Load(i) => self.push(Op::LoadMul(i, c)),
            Op::MulConst(x, c1) => self.push(Op::MulConst(x, c1.mul(c))),
            _ => self.push(Op::MulConst(reg, c)),
        }
    }
}

impl Program {
    /// The program of output `index` alone (its operations, none of the
    /// others'); `None` when there is no such output.
    pub fn output(&self, index: usize) -> Option<Program> {
        let reg = *self.outputs.get(index)?;
        Some(
            Program {
                code: self.code.clone(),
                operands: self.operands.clone(),
                outputs: vec![reg],
                variables: self.variables.clone(),
            }
            .without_dead_code(),
        )
    }

    /// This program without the operations no output reads, its registers
    /// renumbered.
    fn without_dead_code(self) -> Program {
        let n = self.code.len();
        let mut live = vec![false; n];
        for &r in &self.outputs {
            live[r as usize] = true;
        }
        for i in (0..n).rev() {
            if live[i] {
                self.each_operand(i, |r| live[r as usize] = true);
            }
        }
        let mut renumbered = vec![0 as Reg; n];
        let mut out = Program {
            code: Vec::with_capacity(n),
            operands: Vec::new(),
            outputs: Vec::with_capacity(self.outputs.len()),
            variables: self.variables.clone(),
        };
        for (i, op) in self.code.iter().enumerate() {
            if !live[i] {
                continue;
            }
            let r = |x: Reg| renumbered[x as usize];
            let op = match *op {
                Op::Add(from, to) | Op::Mul(from, to) => {
                    let start = out.operands.len() as u32;
                    for &x in &self.operands[from as usize..to as usize] {
                        out.operands.push(r(x));
                    }
                    let end = out.operands.len() as u32;
                    if matches!(op, Op::Add(..)) {
                        Op::Add(start, end)
                    } else {
                        Op::Mul(start, end)
                    }
                }
                Op::Add2(a, b) => Op::Add2(r(a), r(b)),
                Op::Mul2(a, b) => Op::Mul2(r(a), r(b)),
                Op::Pow(a, b) => Op::Pow(r(a), r(b)),
                Op::Powi(a, k) => Op::Powi(r(a), k),
                Op::Sqrt(a) => Op::Sqrt(r(a)),
                Op::Recip(a) => Op::Recip(r(a)),
                Op::Call(f, a) => Op::Call(f, r(a)),
                Op::MulConst(a, c) => Op::MulConst(r(a), c),
                Op::AddConst(a, c) => Op::AddConst(r(a), c),
                other @ (Op::Const(_) | Op::Load(_) | Op::LoadMul(..)) => other,
            };
            renumbered[i] = out.code.len() as Reg;
            out.code.push(op);
        }
        out.outputs = self
            .outputs
            .iter()
            .map(|&x| renumbered[x as usize])
            .collect();
        out
    }

    /// Calls `f` with each register operation `i` reads.
    fn each_operand(&self, i: usize, mut f: impl FnMut(Reg)) {
        match self.code[i] {
            Op::Const(_) | Op::Load(_) | Op::LoadMul(..) => {}
            Op::Add(from, to) | Op::Mul(from, to) => {
                for &r in self.operands.get(from as usize..to as usize).unwrap_or(&[]) {
                    f(r);
                }
            }
            Op::Add2(a, b) | Op::Mul2(a, b) | Op::Pow(a, b) => {
                f(a);
                f(b);
            }
            Op::Powi(a, _)
            | Op::Sqrt(a)
            | Op::Recip(a)
            | Op::Call(_, a)
            | Op::MulConst(a, _)
            | Op::AddConst(a, _) => f(a),
        }
    }
}

impl Program {
    /// This program with some of its variables given values (`values`, one
    /// per variable, `None` for one that stays free): every operation that
    /// reads only bound variables is computed once, here, in the extended
    /// range, and what is left reads the free variables, in their order.
    ///
    /// This is how a class with per-student numbers evaluates one
    /// reference: the part's solution in letters is compiled once, and each
    /// student's draw binds the letters to that student's numbers, leaving a
    /// program of t as cheap to evaluate as one compiled from numbers (no
    /// solve, simplification or compilation per student).
    pub fn bind(&self, values: &[Option<f64>]) -> Program {
        let mut free = Vec::with_capacity(self.variables.len());
        let mut variables = Vec::new();
        for (i, name) in self.variables.iter().enumerate() {
            if values.get(i).copied().flatten().is_none() {
                free.push(Some(variables.len() as u32));
                variables.push(name.clone());
            } else {
                free.push(None);
            }
        }
        // The bound values everywhere (the free variables NaN: what depends
        // on them is not read).
        let given: Vec<f64> = (0..self.variables.len())
            .map(|i| values.get(i).copied().flatten().unwrap_or(f64::NAN))
            .collect();
        let mut computed = Vec::with_capacity(self.code.len());
        self.eval_scaled(&given, &mut computed);
        // Which registers depend on a free variable.
        let mut varies = vec![false; self.code.len()];
        for i in 0..self.code.len() {
            let depends = match self.code[i] {
                Op::Load(v) | Op::LoadMul(v, _) => {
                    free.get(v as usize).is_some_and(Option::is_some)
                }
                _ => {
                    let mut any = false;
                    self.each_operand(i, |r| any |= varies[r as usize]);
                    any
                }
            };
            varies[i] = depends;
        }
        let mut binder = Binder {
            bound: Program {
                code: Vec::new(),
                operands: Vec::new(),
                outputs: Vec::with_capacity(self.outputs.len()),
                variables,
            },
            values: vec![None; self.code.len()],
            free,
            emitted: HashMap::with_capacity_and_hasher(self.code.len(), Default::default()),
            varying: Vec::new(),
            regs: Vec::new(),
        };
        // Operations no output reads are emitted and dropped at the end
        // (`without_dead_code`), with those the folding leaves unread.
        for (i, op) in self.code.iter().enumerate() {
            if !varies[i] {
                binder.values[i] = Some(Bound::Constant(computed[i]));
                continue;
            }
            let free_index = |v: u32| binder.free[v as usize].unwrap_or(0);
            let reg = match *op {
                Op::Const(c) => binder.push(Op::Const(c)),
                Op::Load(v) => {
                    let index = free_index(v);
                    binder.push(Op::Load(index))
                }
                Op::LoadMul(v, c) => {
                    let index = free_index(v);
                    binder.push(Op::LoadMul(index, c))
                }
                Op::Add(from, to) | Op::Mul(from, to) => {
                    let operands = self.operands[from as usize..to as usize].to_vec();
                    binder.n_ary(&operands, matches!(op, Op::Add(..)))
                }
                Op::Add2(a, b) => binder.n_ary(&[a, b], true),
                Op::Mul2(a, b) => binder.n_ary(&[a, b], false),
                Op::MulConst(a, c) => {
                    let a = binder.register(a);
                    binder.scale(a, c)
                }
                Op::AddConst(a, c) => {
                    let a = binder.register(a);
                    binder.push(Op::AddConst(a, c))
                }
                Op::Powi(a, n) => {
                    let a = binder.register(a);
                    binder.push(Op::Powi(a, n))
                }
                Op::Sqrt(a) => {
                    let a = binder.register(a);
                    binder.push(Op::Sqrt(a))
                }
                Op::Recip(a) => {
                    let a = binder.register(a);
                    binder.push(Op::Recip(a))
                }
                Op::Call(f, a) => {
                    let a = binder.register(a);
                    binder.push(Op::Call(f, a))
                }
                Op::Pow(a, b) => {
                    let (a, b) = (binder.register(a), binder.register(b));
                    binder.push(Op::Pow(a, b))
                }
            };
            binder.values[i] = Some(Bound::Register(reg));
        }
        for &r in &self.outputs {
            let reg = binder.register(r);
            binder.bound.outputs.push(reg);
        }
        binder.bound.without_dead_code()
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::syntax::{read_answer, Context, Mode};
    use std::collections::BTreeMap;

    fn program(text: &str) -> Program {
        let e = read_answer(text, &Context::new(Mode::Answer, &[]))
            .unwrap()
            .value;
        Program::compile(&crate::symbolic::simplify::simplify(&e), &["t"]).unwrap()
    }

    #[test]
    fn several_outputs_share_their_parts_and_keep_their_values() {
        use crate::symbolic::diff::differentiate;
        let e = read_answer(
            "exp(-t/4)*(10*cos(sqrt(15)*t/4) + 2.58198889747*sin(sqrt(15)*t/4))",
            &Context::new(Mode::Answer, &[]),
        )
        .unwrap()
        .value;
        let v = differentiate(&e, "t", "t");
        let a = differentiate(&v, "t", "t");
        let budget = Budget::new(u64::MAX);
        let all = Program::compile_all(&[&e, &v, &a], &["t"], &budget).unwrap();
        let alone: Vec<Program> = [&e, &v, &a]
            .iter()
            .map(|x| Program::compile(x, &["t"]).unwrap())
            .collect();
        assert_eq!(all.outputs(), 3);
        let separate: usize = alone.iter().map(Program::len).sum();
        assert!(all.len() < separate, "{} of {separate}", all.len());
        let mut scratch = all.new_stack();
        // 3000 overflows the plain path (exp(-750)): both paths agree too.
        for t in [0.0, 0.3, 2.0, 17.5, 3000.0] {
            let mut out = [f64::NAN; 3];
            all.eval_all_with(&[t], &mut scratch, &mut out);
            for (p, shared) in alone.iter().zip(out) {
                let own = p.eval(&[t]);
                assert!(
                    own.to_bits() == shared.to_bits() || (own - shared).abs() <= 1e-15 * own.abs(),
                    "t = {t}: {own} vs {shared}"
                );
            }
        }
    }

    #[test]
    fn a_bound_program_computes_what_the_whole_program_does() {
        use crate::symbolic::diff::differentiate;
        // The underdamped case of m x'' + c x' + k x = 0 in letters, with
        // its velocity, as a class with variants compiles it once.
        let e = read_answer(
            "exp(-c*t/(2*m))*(x0*cos(sqrt(4*k*m - c^2)*t/(2*m)) + c*x0*sin(sqrt(4*k*m - c^2)*t/(2*m))/sqrt(4*k*m - c^2))",
            &Context::new(Mode::Answer, &["c", "m", "k", "x0"]),
        )
        .unwrap()
        .value;
        let v = differentiate(&e, "t", "t");
        let names = ["t", "m", "c", "k", "x0"];
        let all = Program::compile_all(&[&e, &v], &names, &Budget::new(u64::MAX)).unwrap();
        let (m, c, k, x0) = (2.5, 3.0, 40.0, -1.5);
        let exact = [
            ("m", Expr::frac(5, 2)),
            ("c", Expr::int(3)),
            ("k", Expr::int(40)),
            ("x0", Expr::frac(-3, 2)),
        ];
        let bound = all.bind(&[None, Some(m), Some(c), Some(k), Some(x0)]);
        assert_eq!(bound.variables(), ["t".to_string()]);
        assert_eq!(bound.outputs(), 2);
        // Only the operations of t are left (the letters' values, α and the
        // constants are computed once).
        let numbers: BTreeMap<String, Expr> =
            exact.into_iter().map(|(n, v)| (n.to_string(), v)).collect();
        let (en, vn) = (e.substitute(&numbers), v.substitute(&numbers));
        let from_numbers =
            Program::compile_all(&[&en, &vn], &["t"], &Budget::new(u64::MAX)).unwrap();
        assert!(
            bound.len() <= from_numbers.len(),
            "bound {} ops, compiled from the numbers {}, in letters {}",
            bound.len(),
            from_numbers.len(),
            all.len()
        );
        let mut whole = all.new_stack();
        let mut scratch = bound.new_stack();
        for t in [0.0, 0.1, 1.7, 12.0, 2000.0] {
            let (mut want, mut got) = ([f64::NAN; 2], [f64::NAN; 2]);
            all.eval_all_with(&[t, m, c, k, x0], &mut whole, &mut want);
            bound.eval_all_with(&[t], &mut scratch, &mut got);
            // Relative to the envelope e^(−bt) (b = c/2m): a velocity of 0
            // at t = 0 is 1e-16 one way or the other.
            let envelope = (-c / (2.0 * m) * t).exp();
            for (w, g) in want.iter().zip(got) {
                assert!(
                    (w - g).abs() <= 1e-13 * w.abs() + 1e-15 * envelope,
                    "t = {t}: {w} vs {g}"
                );
            }
        }
        // Its first output alone is the motion without its velocity.
        let position = bound.output(0).unwrap();
        assert!(position.len() < bound.len());
        for t in [0.0, 0.7, 5.0] {
            let mut both = [f64::NAN; 2];
            bound.eval_all_with(&[t], &mut scratch, &mut both);
            assert_eq!(position.eval(&[t]).to_bits(), both[0].to_bits(), "t = {t}");
        }
        assert!(bound.output(2).is_none());
        // Nothing bound: the same values.
        let unbound = all.bind(&[None; 5]);
        let mut out = [f64::NAN; 2];
        unbound.eval_all_with(&[0.3, m, c, k, x0], &mut unbound.new_stack(), &mut out);
        let mut want = [f64::NAN; 2];
        all.eval_all_with(&[0.3, m, c, k, x0], &mut whole, &mut want);
        assert_eq!(out, want);
    }

    #[test]
    fn a_bound_constant_keeps_the_extended_range() {
        // e^(800·a) overflows a double; bound, it stays a constant of the
        // extended range and e^(800·a)·e^(−800·t) is exact at t = a.
        let e = read_answer(
            "exp(800*a)*exp(-800*t)",
            &Context::new(Mode::Answer, &["a"]),
        )
        .unwrap()
        .value;
        let p = Program::compile(&e, &["t", "a"]).unwrap();
        let bound = p.bind(&[None, Some(1.0)]);
        let at = bound.eval(&[1.0]);
        assert!((at - 1.0).abs() < 1e-12, "{at}");
        // Everything bound: a constant program of no variables.
        let constant = p.bind(&[Some(1.0), Some(1.0)]);
        assert!(constant.variables().is_empty());
        assert!((constant.eval(&[]) - 1.0).abs() < 1e-12);
    }

    #[test]
    fn ordinary_values_take_the_plain_path() {
        let p = program("10*exp(-t/4)*(cos(sqrt(15)*t/4) + sin(sqrt(15)*t/4)/sqrt(15))");
        for t in [0.0, 0.5, 3.0, 10.0] {
            assert!(p.eval_plain(&[t], &mut Vec::new()).is_some(), "t = {t}");
        }
    }

    #[test]
    fn overflowing_intermediates_fall_back_to_the_extended_range() {
        let p = program("exp(-5000t)*cosh(5000t)");
        let mut stack = p.new_stack();
        assert!(p.eval_plain(&[1.0], &mut Vec::new()).is_none());
        assert!((p.eval_with(&[1.0], &mut stack) - 0.5).abs() < 1e-15);
    }
}
