//! The numeric core: pendulum periods, numerical integration, root finding.

pub mod integrate;
pub mod period;
pub mod roots;
