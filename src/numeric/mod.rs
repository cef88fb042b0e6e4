//! The numeric core: pendulum periods, numerical integration of any
//! second-order equation, root finding, and Problem 5's identities.

pub mod identities;
pub mod integrate;
pub mod period;
pub mod random;
pub mod roots;
pub mod simulate;
