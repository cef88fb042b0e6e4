//! From a typed ODE to its linear form, characteristic equation, regime,
//! closed forms and derivation steps, in the section's notation.
//!
//! Depends on `symbolic` (exact arithmetic, simplification) and `syntax`
//! (reading the equation). The data it produces is in [`model`]; the steps
//! are typed values ([`steps`]) that `render/` writes out.
//!
//! ```
//! use oscillate::ode::{solve_text, Regime};
//!
//! let s = solve_text("5x'' + 20x' + 10x = 0", Some("2"), Some("0"), &[]).unwrap();
//! assert_eq!(s.damping_regime(), Some(Regime::Overdamped));
//! ```

pub mod citation;
mod closed_form;
pub mod companion;
pub mod linear;
pub mod model;
pub mod pendulum;
pub mod recent;
pub mod regime;
pub mod scales;
pub mod solve;
pub mod steps;

pub use citation::Citation;
pub use closed_form::numeric_roots;
pub use linear::{linear_form, LinearForm};
pub use model::{
    AmplitudePhase, Case, Model, Motion, Note, Quantities, Quantity, Rewrite, RewriteReason, Root,
    Solution, SolveOptions,
};
pub use recent::RecentSolves;
pub use regime::Regime;
pub use solve::solve;
pub use steps::Step;

use crate::symbolic::Expr;
use crate::syntax::initial_values::{self, Which};
use crate::syntax::{read_equation, read_expression, Context, Equation, Mode, ParseError, Reading};
use std::borrow::Cow;
use std::collections::BTreeMap;

/// Why an equation cannot be solved here. Messages name the offending term.
#[derive(Clone, Debug, PartialEq, Eq, thiserror::Error, serde::Serialize)]
#[serde(tag = "kind", rename_all = "snake_case")]
pub enum OdeError {
    /// Told that the equation is the linearised pendulum (`model =
    /// "pendulum"`), but it has damping or no positive stiffness.
    #[error("`{equation}` is not the linearised pendulum x'' = -(g/l)*x (8.5.12): {why}")]
    NotAPendulum {
        /// The equation, as read.
        equation: String,
        /// What is wrong with it.
        why: String,
    },
    /// A nonlinear term (x², x·x', sin x'), other than a function of x that
    /// can be linearised.
    #[error("the term `{term}` is nonlinear; only linear equations (and functions of x that vanish at 0, such as sin x) are solved")]
    Nonlinear {
        /// The term.
        term: String,
    },
    /// A function of x that does not vanish at x = 0.
    #[error("the term `{term}` is not zero at x = 0 (it is {value}), so it cannot be linearised about equilibrium")]
    NotLinearisable {
        /// The term.
        term: String,
        /// Its value at x = 0.
        value: String,
    },
    /// A coefficient that depends on t.
    #[error(
        "the coefficient `{term}` of {of} depends on t; only constant coefficients are solved"
    )]
    TimeDependentCoefficient {
        /// The coefficient.
        term: String,
        /// What it multiplies.
        of: String,
    },
    /// x''' or higher.
    #[error("`{term}` is a derivative of order {order}; only second-order equations are solved")]
    HigherDerivative {
        /// The order.
        order: u32,
        /// The term.
        term: String,
        /// The unknown function.
        name: String,
    },
    /// No x'' term.
    #[error("there is no second derivative of {name}; write an equation such as `{name}'' + 4{name} = 0`")]
    NoSecondDerivative {
        /// The unknown function.
        name: String,
    },
    /// A term without x: forcing.
    #[error("the term `{term}` does not involve the unknown function; forced (non-homogeneous) equations have no closed form here (the right side must be 0 once the x terms are moved left), but `oscillate simulate` integrates them numerically")]
    Forcing {
        /// The term.
        term: String,
    },
    /// A coefficient that is a number but not a finite real one:
    /// `(0/0)x''`, `(1/0)x''`, `ln(0)x`, `sqrt(-1)x'`.
    #[error("the coefficient of {of} ({letter} = `{term}`) is not a finite real number; an equation with an undefined coefficient has no solution to derive")]
    UndefinedCoefficient {
        /// m, c or k.
        letter: String,
        /// What it multiplies.
        of: String,
        /// The coefficient as read.
        term: String,
    },
    /// An initial value that is not a finite number.
    #[error("{which} = {value} is not a finite real number")]
    InvalidInitialValue {
        /// `x(0)` or `x'(0)`.
        which: String,
        /// The value as read.
        value: String,
    },
    /// An initial value that names the time or the unknown: x(0) is the
    /// state at t = 0, a number or constant letters, and `--x0 t` would make
    /// `t·cos(t)`, no solution.
    #[error("{which} = {value} names `{name}`: an initial value is the state at t = 0, a number or letters for constants, not a function of t or of {dependent}")]
    InitialValueNotConstant {
        /// `x(0)` or `x'(0)`.
        which: String,
        /// The value as read.
        value: String,
        /// The name it must not use.
        name: String,
        /// The unknown.
        dependent: String,
    },
    /// The equation (or an initial value) is too complex to solve within the
    /// limits of [`crate::symbolic::budget`].
    #[error("too complex to solve: {reason}")]
    TooComplex {
        /// Why.
        reason: crate::symbolic::budget::Complexity,
    },
    /// An initial value typed after the equation and given again (as
    /// `--x0`, or twice in the text).
    #[error("{which} is given twice ({first}, and again after the equation); give it once")]
    InitialValueTwice {
        /// `x(0)` or `x'(0)`.
        which: String,
        /// Where it was given first: `as --x0`, `after the equation`.
        first: String,
    },
    /// One initial value without the other, with a value typed after the
    /// equation (`x'' + x = 0, x(0) = 1`).
    #[error("{given} is given but not {missing}: give both initial values (or, for a general solution with constants C1, C2, neither)")]
    OneInitialValue {
        /// The one given: `x(0)`.
        given: String,
        /// The one missing: `x'(0)`.
        missing: String,
    },
    /// Neither initial value, where both are needed (a figure or a
    /// simulation of x(t)).
    #[error("give both initial values: --x0 and --v0, or after the equation (`x'' + 4x = 0, x(0) = 1, x'(0) = 0`)")]
    NoInitialValues,
    /// An initial value typed after the equation for another function
    /// than the equation's unknown (`y(0) = 1` for an equation in x).
    #[error("`{given}` is not an initial value of this equation, whose unknown is {name}: write {name}(0) and {name}'(0)")]
    InitialValueOfAnother {
        /// The value's left side as typed (`y(0)`).
        given: String,
        /// The equation's unknown.
        name: String,
    },
    /// A coefficient whose sign the solver's assumption (letters are
    /// positive) does not decide, where the kind of motion turns on it:
    /// `(m-1)x'' + x = 0`, `x'' + (k-2)x = 0`.
    #[error("the sign of the coefficient of {of} (`{term}`) depends on the value of {names}: letters are taken to be positive, which does not decide it, and the kind of motion changes with it; give {names} {numbers} with {params}")]
    UnknownSign {
        /// What it multiplies: `x''`, `x'` or `x`.
        of: String,
        /// The coefficient as read.
        term: String,
        /// Its letters, joined for the message (`m`, `c and k`).
        names: String,
        /// `a value` or `values`.
        numbers: String,
        /// The flags that would decide it (`--param m=VALUE`).
        params: String,
    },
    /// More than one unknown function.
    #[error("the equation has more than one unknown function ({}); solve for one at a time", names.join(", "))]
    TwoUnknowns {
        /// Their names.
        names: Vec<String>,
    },
}

/// A failure of [`solve_text`]: which input did not parse, or why the
/// equation cannot be solved.
#[derive(Clone, Debug, PartialEq, thiserror::Error)]
pub enum SolveError {
    /// An input did not parse.
    #[error("{what}: {error}")]
    Parse {
        /// Which input (`the equation`, `--x0`, `--param c`).
        what: String,
        /// Its text.
        text: String,
        /// The error.
        error: ParseError,
    },
    /// The equation parsed but cannot be solved.
    #[error(transparent)]
    Ode(#[from] OdeError),
}

/// Reads an initial value or parameter: an expression in any names.
pub fn read_value(what: &str, text: &str) -> Result<Expr, SolveError> {
    read_expression(text, &Context::open(Mode::Expression))
        .map(|r| r.value)
        .map_err(|error| SolveError::Parse {
            what: what.to_string(),
            text: text.to_string(),
            error,
        })
}

/// An initial value as a request gives it: its text, and where it was
/// given, `--x0` or after the equation.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct GivenValue<'a> {
    /// The value's text.
    pub text: &'a str,
    /// Whether it was typed after the equation (else it came from a flag).
    pub typed: bool,
    /// Where it was given, for errors: `--x0`, `--v0`, `θ(0) after the
    /// equation`. (Borrowed for the flags: `solve_text` prepares every
    /// reference of a graded class, and the common case allocates nothing.)
    pub what: Cow<'static, str>,
}

/// The initial value problem of a request: the equation's own text, and
/// x(0) and x'(0) from the flags (`x0`, `v0`) or typed after the equation
/// as the book writes a problem, `x'' + 4x = 0, x(0) = 1, x'(0) = 0`
/// ([`initial_values`]). What `solve`, `check`, `plot` and `simulate`
/// read, so that all take the same forms and give the same errors: a value
/// given twice, a value of another function than the equation's unknown,
/// and (when any value is typed) one value without the other. Without
/// typed values the flags are returned as they are.
pub fn initial_value_problem<'a>(
    equation: &'a str,
    x0: Option<&'a str>,
    v0: Option<&'a str>,
) -> Result<(&'a str, [Option<GivenValue<'a>>; 2]), SolveError> {
    read_problem(equation, x0, v0).map(|(equation, given, _)| (equation, given))
}

/// [`initial_value_problem`] where both values are needed (`plot`,
/// `simulate`): neither is [`OdeError::NoInitialValues`].
pub fn both_initial_values<'a>(
    equation: &'a str,
    x0: Option<&'a str>,
    v0: Option<&'a str>,
) -> Result<(&'a str, GivenValue<'a>, GivenValue<'a>), SolveError> {
    match initial_value_problem(equation, x0, v0)? {
        (equation, [Some(x0), Some(v0)]) => Ok((equation, x0, v0)),
        // One alone was refused above only when typed; from flags it is
        // as good as none here.
        _ => Err(OdeError::NoInitialValues.into()),
    }
}

/// The equation as read, its failure named "the equation".
fn read_the_equation(text: &str) -> Result<Reading<Equation>, SolveError> {
    // Preparing a homework set's references solves the same few equation
    // texts once per student's draw; the reader keeps their readings.
    read_equation(text, &Context::open(Mode::Equation)).map_err(|error| SolveError::Parse {
        what: "the equation".to_string(),
        text: text.to_string(),
        error,
    })
}

/// The equation's text, x(0) and x'(0), and the equation's reading when
/// [`read_problem`] made one.
type Problem<'a> = (
    &'a str,
    [Option<GivenValue<'a>>; 2],
    Option<Reading<Equation>>,
);

/// [`initial_value_problem`], with the equation's reading when typed
/// values made it read the equation (to learn its unknown), so that
/// `solve_text` does not read it again.
fn read_problem<'a>(
    equation: &'a str,
    x0: Option<&'a str>,
    v0: Option<&'a str>,
) -> Result<Problem<'a>, SolveError> {
    let flag = |text: Option<&'a str>, what: &'static str| {
        text.map(|text| GivenValue {
            text,
            typed: false,
            what: Cow::Borrowed(what),
        })
    };
    let mut given = [flag(x0, "--x0"), flag(v0, "--v0")];
    let Some((equation, typed)) = initial_values::split(equation) else {
        return Ok((equation, given, None));
    };
    let reading = read_the_equation(equation)?;
    let unknown = reading.value.dependent.as_deref().unwrap_or("x");
    for value in &typed {
        if value.name != unknown {
            return Err(OdeError::InitialValueOfAnother {
                given: value.which.written(value.name),
                name: unknown.to_string(),
            }
            .into());
        }
        let slot = &mut given[match value.which {
            Which::Position => 0,
            Which::Velocity => 1,
        }];
        if let Some(first) = slot {
            return Err(OdeError::InitialValueTwice {
                which: value.which.written(unknown),
                first: if first.typed {
                    "after the equation".to_string()
                } else {
                    format!("as {}", first.what)
                },
            }
            .into());
        }
        *slot = Some(GivenValue {
            text: value.value,
            typed: true,
            what: Cow::Owned(format!(
                "{} after the equation",
                value.which.written(unknown)
            )),
        });
    }
    if given[0].is_some() != given[1].is_some() {
        let (present, missing) = if given[0].is_some() {
            (Which::Position, Which::Velocity)
        } else {
            (Which::Velocity, Which::Position)
        };
        return Err(OdeError::OneInitialValue {
            given: present.written(unknown),
            missing: missing.written(unknown),
        }
        .into());
    }
    Ok((equation, given, Some(reading)))
}

/// Reads and solves an equation with optional initial values and
/// `(name, value)` parameters, all as typed. The equation may carry its
/// initial values as the book writes them, `x'' + 4x = 0, x(0) = 1,
/// x'(0) = 0` ([`initial_value_problem`]); a value given both there and as
/// `x0`/`v0` is an error, not a choice.
pub fn solve_text(
    equation: &str,
    x0: Option<&str>,
    v0: Option<&str>,
    params: &[(String, String)],
) -> Result<Solution, SolveError> {
    solve_text_as(equation, x0, v0, params, Model::FromEquation)
}

/// [`solve_text`], told what the equation models (`model = "pendulum"` in
/// an exercise, `solve --model pendulum`).
pub fn solve_text_as(
    equation: &str,
    x0: Option<&str>,
    v0: Option<&str>,
    params: &[(String, String)],
    model: Model,
) -> Result<Solution, SolveError> {
    let (equation, [x0, v0], reading) = read_problem(equation, x0, v0)?;
    let reading = match reading {
        Some(reading) => reading,
        None => read_the_equation(equation)?,
    };
    let mut values = BTreeMap::new();
    for (name, text) in params {
        values.insert(name.clone(), read_value(&format!("--param {name}"), text)?);
    }
    let read = |given: Option<GivenValue>| given.map(|g| read_value(&g.what, g.text)).transpose();
    let options = SolveOptions {
        x0: read(x0)?,
        v0: read(v0)?,
        params: values,
        model,
    };
    let mut solution = solve(&reading.value, &options)?;
    solution.warnings = reading.warnings;
    Ok(solution)
}

/// Solves m x'' + c x' + k x = 0 with x(0) = `x0`, x'(0) = `v0`, for
/// coefficients already at hand (a wrong variant of a reference, a drawn
/// system) rather than typed.
pub fn solve_form(m: Expr, c: Expr, k: Expr, x0: Expr, v0: Expr) -> Result<Solution, OdeError> {
    let x = |order| Expr::Deriv("x".to_string(), order);
    let equation = crate::syntax::Equation {
        lhs: Expr::add(vec![
            Expr::times(m, x(2)),
            Expr::times(c, x(1)),
            Expr::times(k, x(0)),
        ]),
        rhs: Expr::int(0),
        dependent: Some("x".to_string()),
    };
    solve(
        &equation,
        &SolveOptions {
            x0: Some(x0),
            v0: Some(v0),
            params: BTreeMap::new(),
            model: Model::FromEquation,
        },
    )
}
