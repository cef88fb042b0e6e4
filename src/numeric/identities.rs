//! Problem 5's claims, checked numerically: for underdamped motion released
//! from rest, (5a) the maxima of x(t) are at t = 0, T, 2T, … with
//! T = 2π/√(k/m − c²/(4m²)), and (5b) successive maxima have the ratio
//! x1/x2 = e^{cT/(2m)}.
//!
//! Maxima are located twice, independently: as bracketed roots (Brent) of
//! x'(t), the symbolic derivative of the closed form that `solve` derives;
//! and as roots of the velocity of a numerical integration (DOP853 at
//! [`Tolerances::TIGHT`]). Both are compared with nT and e^{cT/(2m)}.

use super::integrate::{state_at, IntegrateError, Tolerances};
use super::roots::{brent, local_maxima};
use crate::numeric::random::Rng;
use crate::ode::solve::{solve, SolveOptions};
use crate::ode::Regime;
use crate::symbolic::compile::Program;
use crate::symbolic::diff::differentiate;
use crate::symbolic::{Expr, Number};
use crate::syntax::{read_equation, Context, Mode};

/// The worst relative error below which an identity is said to hold.
pub const TOLERANCE: f64 = 1e-9;
/// How many maxima are located per system (after t = 0).
pub const MAXIMA: usize = 4;

/// The ranges random systems are drawn from. c is drawn through the
/// damping ratio ζ = c/(2√(mk)), uniform in [0.02, 0.5], so every system is
/// underdamped and keeps its fourth maximum above ~1e-6 of x0 (heavier
/// damping makes later maxima so small that no double-precision method
/// locates them to 1e-9).
pub const RANGES: [(&str, f64, f64); 4] = [
    ("m", 0.5, 10.0),
    ("k", 0.5, 50.0),
    ("zeta", 0.02, 0.5),
    ("x0", 0.1, 10.0),
];

/// A maximum of x(t).
#[derive(Clone, Copy, Debug, PartialEq, serde::Serialize)]
pub struct Maximum {
    /// When.
    pub t: f64,
    /// x there.
    pub x: f64,
}

/// One system's maxima and the section's predictions.
#[derive(Clone, Debug, PartialEq, serde::Serialize)]
pub struct SystemReport {
    /// m, c, k, x0, v0.
    pub m: f64,
    /// Damping.
    pub c: f64,
    /// Stiffness.
    pub k: f64,
    /// x(0).
    pub x0: f64,
    /// x'(0).
    pub v0: f64,
    /// T = 2π/√(k/m − c²/(4m²)).
    pub period: f64,
    /// e^{cT/(2m)}.
    pub ratio: f64,
    /// Maxima from the closed form.
    pub maxima: Vec<Maximum>,
    /// Maxima from the numerical integration.
    pub maxima_integrated: Vec<Maximum>,
    /// Worst |t_{n+1} − t_n − T|/T (and |t_0|/T when v0 = 0) over both methods.
    pub spacing_error: f64,
    /// Worst |x_n/x_{n+1} − ratio|/ratio over both methods.
    pub ratio_error: f64,
}

/// Why a system cannot be checked.
#[derive(Clone, Debug, PartialEq, thiserror::Error)]
pub enum IdentityError {
    /// Problem 5 is about underdamped motion.
    #[error("Problem 5 is about underdamped motion; this system is {0}")]
    NotUnderdamped(&'static str),
    /// The equation could not be read or solved.
    #[error("{0}")]
    Solve(String),
    /// Integration failed.
    #[error("the numerical integration failed: {0}")]
    Integrate(#[from] IntegrateError),
    /// Too few maxima were found.
    #[error("found only {0} maxima; expected at least 3")]
    TooFewMaxima(usize),
    /// Released at rest at equilibrium: x ≡ 0 has no maxima.
    #[error("x0 = 0 and v0 = 0: the mass stays at rest at equilibrium (x(t) = 0), which has no maxima to check; give a nonzero x0")]
    AtRest,
}

fn number(v: f64) -> Expr {
    // Exact rationals with 12 significant digits keep the solve exact.
    let scale = 1e12;
    let n = (v * scale).round();
    Expr::Num(Number::fraction(n as i64, scale as i64).unwrap_or_else(Number::zero))
}

/// Checks one system m x'' + c x' + k x = 0, x(0) = x0, x'(0) = v0.
pub fn check_system(
    m: f64,
    c: f64,
    k: f64,
    x0: f64,
    v0: f64,
) -> Result<SystemReport, IdentityError> {
    // Work with exactly the values the exact solve sees.
    let [m, c, k, x0, v0] = [m, c, k, x0, v0].map(|v| (v * 1e12).round() / 1e12);
    if x0 == 0.0 && v0 == 0.0 {
        return Err(IdentityError::AtRest);
    }
    let equation = read_equation("m*x'' + c*x' + k*x = 0", &Context::open(Mode::Equation))
        .map_err(|e| IdentityError::Solve(e.to_string()))?
        .value;
    let params = [("m", m), ("c", c), ("k", k)]
        .into_iter()
        .map(|(n, v)| (n.to_string(), number(v)))
        .collect();
    let options = SolveOptions {
        x0: Some(number(x0)),
        v0: Some(number(v0)),
        params,
    };
    let solution = solve(&equation, &options).map_err(|e| IdentityError::Solve(e.to_string()))?;
    match (solution.damping_regime(), solution.motion) {
        (Some(Regime::Underdamped) | Some(Regime::Undamped), _) => {}
        (_, Some(motion)) => return Err(IdentityError::NotUnderdamped(motion.words())),
        (_, None) => {
            return Err(IdentityError::Solve(
                "the regime depends on symbols".to_string(),
            ))
        }
    }
    let x_expr = solution
        .particular
        .clone()
        .ok_or_else(|| IdentityError::Solve("no particular solution".to_string()))?;
    let v_expr = differentiate(&x_expr, "t", "t");
    let compile =
        |e: &Expr| Program::compile(e, &["t"]).map_err(|e| IdentityError::Solve(e.to_string()));
    let x_program = compile(&x_expr)?;
    let v_program = compile(&v_expr)?;
    let omega = (k / m - c * c / (4.0 * m * m)).sqrt();
    let period = 2.0 * std::f64::consts::PI / omega;
    let ratio = (c * period / (2.0 * m)).exp();
    let end = period * (MAXIMA as f64 + 0.5);

    // From the closed form: maxima of x as sign changes of x' (and t = 0
    // itself when released from rest, where x'(0) = 0 exactly).
    let x = |t: f64| x_program.eval(&[t]);
    let v = |t: f64| v_program.eval(&[t]);
    let start = if v0 == 0.0 { period / 4.0 } else { 0.0 };
    let mut maxima: Vec<Maximum> = Vec::new();
    if v0 == 0.0 && x0 > 0.0 {
        maxima.push(Maximum { t: 0.0, x: x0 });
    }
    maxima.extend(
        local_maxima(x, v, start, end, 64 * (MAXIMA + 1))
            .into_iter()
            .map(|(t, x)| Maximum { t, x }),
    );

    // From the numerical integration, independently of the closed form.
    let f = |_t: f64, x: f64, v: f64| -(c * v + k * x) / m;
    // The absolute tolerance follows the size of the smallest maximum
    // sought, so that late, small maxima are located to full relative
    // precision too.
    let smallest = x0.abs().max(v0.abs() / omega) * (-(c / (2.0 * m)) * end).exp();
    let tol = Tolerances {
        rtol: Tolerances::TIGHT.rtol,
        atol: (Tolerances::TIGHT.atol * smallest).max(1e-300),
    };
    let grid: Vec<f64> = (0..=64 * (MAXIMA + 1))
        .map(|i| end * i as f64 / (64 * (MAXIMA + 1)) as f64)
        .collect();
    let samples = state_at(f, x0, v0, &grid, tol)?;
    let mut maxima_integrated: Vec<Maximum> = Vec::new();
    if v0 == 0.0 && x0 > 0.0 {
        maxima_integrated.push(Maximum { t: 0.0, x: x0 });
    }
    for pair in samples.windows(2).skip(usize::from(v0 == 0.0)) {
        if pair[0].v > 0.0 && pair[1].v <= 0.0 {
            // The equation is autonomous, so the root can be refined by
            // integrating from the sample before it rather than from 0.
            let (ta, xa, va) = (pair[0].t, pair[0].x, pair[0].v);
            let from_a = |t: f64| state_at(f, xa, va, &[t - ta], tol);
            let velocity = |t: f64| from_a(t).map(|s| s[0].v).unwrap_or(f64::NAN);
            if let Ok(t) = brent(velocity, ta, pair[1].t, 0.0, 200) {
                let x = from_a(t)?[0].x;
                maxima_integrated.push(Maximum { t, x });
            }
        }
    }
    for found in [&maxima, &maxima_integrated] {
        if found.len() < 3 {
            return Err(IdentityError::TooFewMaxima(found.len()));
        }
    }
    let mut spacing_error: f64 = 0.0;
    let mut ratio_error: f64 = 0.0;
    for found in [&maxima, &maxima_integrated] {
        if v0 == 0.0 {
            spacing_error = spacing_error.max(found[0].t.abs() / period);
        }
        for pair in found.windows(2) {
            spacing_error = spacing_error.max(((pair[1].t - pair[0].t) - period).abs() / period);
            ratio_error = ratio_error.max((pair[0].x / pair[1].x - ratio).abs() / ratio);
        }
    }
    Ok(SystemReport {
        m,
        c,
        k,
        x0,
        v0,
        period,
        ratio,
        maxima,
        maxima_integrated,
        spacing_error,
        ratio_error,
    })
}

/// One identity's verdict over many systems.
#[derive(Clone, Debug, PartialEq, serde::Serialize)]
pub struct IdentityReport {
    /// `5a` or `5b`.
    pub id: &'static str,
    /// What it claims.
    pub statement: &'static str,
    /// How many systems.
    pub cases: usize,
    /// The worst relative error.
    pub max_relative_error: f64,
    /// Whether the worst error is below [`TOLERANCE`].
    pub holds: bool,
}

/// Checks both identities over `cases` random systems drawn with `seed`.
pub fn check_random(cases: usize, seed: u64) -> Result<Vec<IdentityReport>, IdentityError> {
    let mut rng = Rng::new(seed);
    let mut spacing: f64 = 0.0;
    let mut ratio: f64 = 0.0;
    for _ in 0..cases {
        let m = rng.range(RANGES[0].1, RANGES[0].2);
        let k = rng.range(RANGES[1].1, RANGES[1].2);
        let zeta = rng.range(RANGES[2].1, RANGES[2].2);
        let x0 = rng.range(RANGES[3].1, RANGES[3].2);
        let c = 2.0 * zeta * (m * k).sqrt();
        let report = check_system(m, c, k, x0, 0.0)?;
        spacing = spacing.max(report.spacing_error);
        ratio = ratio.max(report.ratio_error);
    }
    Ok(vec![
        IdentityReport {
            id: "5a",
            statement: "the maxima of x(t) occur at t = 0, T, 2T, … with T = 2π/√(k/m − c²/(4m²))",
            cases,
            max_relative_error: spacing,
            holds: spacing <= TOLERANCE,
        },
        IdentityReport {
            id: "5b",
            statement: "successive maxima x1, x2 satisfy x1/x2 = e^(cT/(2m))",
            cases,
            max_relative_error: ratio,
            holds: ratio <= TOLERANCE,
        },
    ])
}
