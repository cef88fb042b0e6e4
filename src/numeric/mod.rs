//! The numeric core: pendulum periods, numerical integration of any
//! second-order equation, root finding, Problem 5's identities, and the
//! seeded generator the whole crate draws from ([`random`]).
//!
//! Depends on `ode` (Problem 5's systems are solved exactly), `symbolic` and
//! `syntax`.

pub mod identities;
pub mod integrate;
pub mod period;
pub mod random;
pub mod roots;
pub mod simulate;
