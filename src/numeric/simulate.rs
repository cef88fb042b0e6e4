//! From a typed second-order equation (linear or not) to its acceleration
//! x'' = f(t, x, x'), compiled for the integrator.

use crate::symbolic::compile::Program;
use crate::symbolic::diff::differentiate;
use crate::symbolic::print::ascii;
use crate::symbolic::simplify::simplify;
use crate::symbolic::{Expr, Number};
use crate::syntax::Equation;
use std::collections::BTreeMap;

/// The placeholder x'' stands for while the equation is solved for it.
const ACCELERATION: &str = "\u{1}a";

/// Why an equation cannot be integrated.
#[derive(Clone, Debug, PartialEq, Eq, thiserror::Error)]
pub enum SimulateError {
    /// The equation has no unknown function.
    #[error("the equation has no unknown function; write one such as `x'' = -(9.8/0.5)*sin(x)`")]
    NoUnknown,
    /// More than one unknown function.
    #[error("the equation has more than one unknown function ({0})")]
    TwoUnknowns(String),
    /// Not second order.
    #[error("the equation must be of second order in {name}; it has order {order}")]
    Order {
        /// The unknown.
        name: String,
        /// Its highest order.
        order: u32,
    },
    /// x'' appears nonlinearly, so the equation cannot be solved for it.
    #[error(
        "`{name}''` must appear linearly (as a·{name}'' + …) to be solved for; here it does not"
    )]
    NotSolvable {
        /// The unknown.
        name: String,
    },
    /// A symbol without a value.
    #[error("`{0}` has no value; give it one with --param {0}=…")]
    Unbound(String),
}

/// x'' = f(t, x, x') compiled, with the unknown's name.
pub struct Acceleration {
    /// The unknown function's name.
    pub dependent: String,
    /// f as an expression (ASCII), for display.
    pub text: String,
    program: Program,
}

impl Acceleration {
    /// Solves `equation` (after substituting `params`) for x''.
    pub fn from_equation(
        equation: &Equation,
        params: &BTreeMap<String, Expr>,
    ) -> Result<Acceleration, SimulateError> {
        let moved = Expr::minus(
            equation.lhs.substitute(params),
            equation.rhs.substitute(params),
        );
        let mut names = std::collections::BTreeSet::new();
        let mut order = 0;
        moved.visit(&mut |e| {
            if let Expr::Deriv(n, k) = e {
                names.insert(n.clone());
                order = order.max(*k);
            }
        });
        let dependent = match names.len() {
            0 => return Err(SimulateError::NoUnknown),
            1 => names.into_iter().next().unwrap_or_default(),
            _ => {
                return Err(SimulateError::TwoUnknowns(
                    names.into_iter().collect::<Vec<_>>().join(", "),
                ))
            }
        };
        if order != 2 {
            return Err(SimulateError::Order {
                name: dependent,
                order,
            });
        }
        let with_placeholder = moved.map_bottom_up(&mut |e| match e {
            Expr::Deriv(ref n, 2) if *n == dependent => Expr::sym(ACCELERATION),
            other => other,
        });
        // E = A·x'' + B with A and B free of x''.
        let a = differentiate(&with_placeholder, ACCELERATION, "t");
        if a.contains_sym(ACCELERATION) || a.is_zero() {
            return Err(SimulateError::NotSolvable { name: dependent });
        }
        let b =
            simplify(&with_placeholder.substitute_one(ACCELERATION, &Expr::Num(Number::zero())));
        let f = simplify(&Expr::neg(Expr::div(b, a)));
        if let Some(name) = f.symbols().into_iter().find(|s| s != "t") {
            return Err(SimulateError::Unbound(name));
        }
        let x = crate::symbolic::eval::deriv_key(&dependent, 0);
        let v = crate::symbolic::eval::deriv_key(&dependent, 1);
        let program = Program::compile(&f, &["t", &x, &v])
            .map_err(|e| SimulateError::Unbound(e.to_string()))?;
        Ok(Acceleration {
            dependent,
            text: ascii(&f),
            program,
        })
    }

    /// f(t, x, v).
    pub fn eval(&self, t: f64, x: f64, v: f64) -> f64 {
        self.program.eval(&[t, x, v])
    }

    /// f as a closure for [`super::integrate::integrate`], with a reusable
    /// stack per call site.
    pub fn function(&self) -> impl Fn(f64, f64, f64) -> f64 + '_ {
        let stack = std::cell::RefCell::new(self.program.new_stack());
        move |t, x, v| self.program.eval_with(&[t, x, v], &mut stack.borrow_mut())
    }
}
