//! `oscillate` teaches and checks the mathematics of pendulums and
//! mass–spring systems: m x'' + c x' + k x = 0 and x'' = −(g/l) sin x.
//!
//! The pipeline, one module per stage:
//! [`syntax`] reads typed text, [`symbolic`] derives exactly, [`ode`] solves
//! the linear equation with every step, [`numeric`] integrates and measures,
//! [`check`] and [`grade`] mark answers, [`render`] and [`plot`] present.
//! The library does no IO: no files, no clock, no global randomness.
//!
//! ```
//! use oscillate::syntax::{read_expression, Context, Mode};
//! use oscillate::symbolic::{eval::eval_real, print::ascii};
//! use std::collections::BTreeMap;
//!
//! let ctx = Context::new(Mode::Expression, &[]);
//! let e = read_expression("exp(-5000t)*cosh(5000t)", &ctx).unwrap().value;
//! assert_eq!(ascii(&e), "exp(-5000*t)*cosh(5000*t)");
//! let at_one = BTreeMap::from([("t".to_string(), 1.0)]);
//! assert!((eval_real(&e, &at_one).unwrap() - 0.5).abs() < 1e-15);
//! ```

#![warn(missing_docs)]
// Errors here carry what a person needs to fix their input (spans, names,
// suggestions), so some are a few hundred bytes. They occur once per input
// on a cold path; boxing them would only make matching on them clumsier.
#![allow(clippy::result_large_err)]

pub mod check;
pub mod grade;
pub mod numeric;
pub mod ode;
pub mod plot;
pub mod render;
pub mod suggest;
pub mod symbolic;
pub mod syntax;
