//! The section's equation numbers, (8.5.N), as the derivation cites them.
//!
//! One constant per equation the toolkit cites, named for what the equation
//! says, so a step cites `citation::REDUCED_FORM` rather than a number typed
//! in a string; `tests/citations.rs` holds every step's citations against
//! the section's table (`../shared/section-8.5.md`).

/// An equation of Section 8.5, or a range of consecutive ones.
#[derive(Clone, Copy, Debug, PartialEq, Eq, PartialOrd, Ord, Hash, serde::Serialize)]
pub struct Citation {
    /// The first equation number N of (8.5.N).
    pub first: u8,
    /// The last one, for a range such as (8.5.32–33).
    pub last: Option<u8>,
}

const fn one(n: u8) -> Citation {
    Citation {
        first: n,
        last: None,
    }
}

const fn range(first: u8, last: u8) -> Citation {
    Citation {
        first,
        last: Some(last),
    }
}

/// x'' = −(g/l) sin x, the pendulum.
pub const PENDULUM: Citation = one(10);
/// sin x = x + o(x).
pub const SMALL_ANGLE: Citation = one(11);
/// x'' = −(g/l) x, the linearised pendulum.
pub const LINEARISED_PENDULUM: Citation = one(12);
/// s² + g/l = 0, its characteristic equation.
pub const PENDULUM_CHARACTERISTIC: Citation = one(13);
/// x = α cos(√(g/l) t), its solution released from rest.
pub const PENDULUM_SOLUTION: Citation = one(18);
/// T = 2π√(l/g), its period.
pub const PENDULUM_PERIOD: Citation = one(19);
/// x'' = −(k/m) x, the undamped spring.
pub const SPRING: Citation = one(24);
/// x = x0 cos(√(k/m) t), its solution released from rest.
pub const SPRING_SOLUTION: Citation = one(25);
/// T = 2π√(m/k), its period.
pub const SPRING_PERIOD: Citation = one(26);
/// m x'' = −k x − c x', the damped spring.
pub const DAMPED: Citation = one(28);
/// x'' + (c/m) x' + (k/m) x = 0.
pub const DIVIDED_BY_M: Citation = one(29);
/// x'' + 2b x' + a² x = 0, with 2b = c/m and a² = k/m.
pub const REDUCED_FORM: Citation = one(30);
/// s² + 2b s + a² = 0.
pub const CHARACTERISTIC: Citation = one(31);
/// s1 = −b − √(b² − a²), s2 = −b + √(b² − a²).
pub const ROOTS: Citation = range(32, 33);
/// x = c1 e^{s1 t} + c2 e^{s2 t}, overdamped.
pub const OVERDAMPED_GENERAL: Citation = one(34);
/// x = x0/(s2 − s1) (s2 e^{s1 t} − s1 e^{s2 t}).
pub const OVERDAMPED_SOLUTION: Citation = one(36);
/// x = x0 e^{−bt}(1 + bt) = x0 e^{−ct/(2m)}(1 + ct/(2m)).
pub const CRITICAL_SOLUTION: Citation = range(41, 42);
/// s = −b ± iα with α = √(a² − b²).
pub const COMPLEX_ROOTS: Citation = range(43, 44);
/// x = e^{−bt}(c1 cos αt + c2 sin αt).
pub const UNDERDAMPED_GENERAL: Citation = one(45);
/// x = (x0/α) e^{−bt}(α cos αt + b sin αt).
pub const UNDERDAMPED_SOLUTION: Citation = one(47);
/// θ = tan⁻¹(b/α).
pub const PHASE: Citation = one(48);
/// x = x0 (√(k/m)/α) e^{−bt} cos(αt − θ).
pub const AMPLITUDE_PHASE: Citation = one(50);
