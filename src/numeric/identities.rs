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
use crate::symbolic::diff::differentiate;
use crate::symbolic::eval::{eval_scaled, with_doubles, Bindings};
use crate::symbolic::scaled::Scaled;
use crate::symbolic::{Expr, Number};
use crate::syntax::{read_equation, Context, Mode};

/// The worst relative error below which an identity is said to hold.
pub const TOLERANCE: f64 = 1e-9;
/// How many maxima are located per system (after t = 0).
pub const MAXIMA: usize = 4;

/// The ranges random systems are drawn from. c is drawn through the
/// damping ratio ζ = c/(2√(mk)), uniform in [0.02, 0.5], so every system is
/// underdamped, the light to moderate damping of the section's figures.
/// (Heavier damping, up to ζ a little below 1, is checked one system at a
/// time: see [`check_system`].)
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
    /// 5a's error over both methods: the worst of |t_{n+1} − t_n − T|/T and
    /// of each maximum's distance from the nearest multiple of T, over T. The
    /// second is what puts a maximum at t = 0: released with v0 ≠ 0 (or
    /// below equilibrium) the maxima are still T apart but off the multiples
    /// of T, and 5a fails as stated, by how far they are off.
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
    /// So close to critical damping that the maxima after the first are
    /// below the range of doubles.
    #[error("the damping ratio ζ = {zeta} is so close to critical damping (ζ = 1) that each maximum is about 10^{log10_ratio:.0} times the next (e^(cT/(2m))): the maxima after the first are below the range of double precision (about 1e-308) and cannot be located; check a system a little further from ζ = 1")]
    BeyondRange {
        /// c/(2√(mk)).
        zeta: f64,
        /// log₁₀ e^(cT/(2m)).
        log10_ratio: f64,
    },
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
///
/// Near critical damping (ζ → 1) the period T grows without bound and each
/// maximum is e^(cT/(2m)) times smaller than the one before (10^38 at
/// ζ = 0.9975, 10^122 at ζ = 0.99975), so later maxima fall below the
/// smallest double. Neither method evaluates x(t) itself there: the closed
/// form is evaluated in extended range ([`eval_scaled`]) and weighted by
/// e^(ct/(2m)), and the integration is restarted from its state rescaled to
/// size 1 at every sample (the equation is linear and autonomous, so the
/// rescaled state has the same maxima). Only maxima whose value is a normal
/// double are reported: fewer than [`MAXIMA`] when later ones are smaller.
///
/// # Errors
///
/// [`IdentityError::AtRest`], [`IdentityError::NotUnderdamped`] (critical
/// and overdamped systems are refused, however close to the boundary),
/// [`IdentityError::BeyondRange`] when fewer than three maxima are normal
/// doubles, and the failures of the solve and the integration.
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
        ..Default::default()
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
    // Evaluated some 700 times: the numbers as the doubles evaluation rounds
    // them to anyway (the same values, without big-integer arithmetic).
    let (x_expr, v_expr) = (with_doubles(&x_expr), with_doubles(&v_expr));
    let omega = (k / m - c * c / (4.0 * m * m)).sqrt();
    let period = 2.0 * std::f64::consts::PI / omega;
    // ln e^(cT/(2m)): the ratio itself may not be a double.
    let ln_ratio = c * period / (2.0 * m);
    let ratio = ln_ratio.exp();
    let end = period * (MAXIMA as f64 + 0.5);
    let scan = 64 * (MAXIMA + 1);

    // From the closed form: maxima of x as sign changes of x' (and t = 0
    // itself when released from rest, where x'(0) = 0 exactly). Both are
    // weighted by e^(bt), b = c/(2m), which keeps them near the size of x0
    // at any t and changes neither the sign of x' nor where it vanishes;
    // the weight is divided out of the values again (as logarithms).
    let b = c / (2.0 * m);
    // One binding of t, set at each point (a map built for every one of the
    // ~700 evaluations was an allocation each).
    let env = std::cell::RefCell::new(Bindings::from([("t".to_string(), 0.0)]));
    let weighted = |e: &Expr, t: f64| {
        let mut env = env.borrow_mut();
        if let Some(value) = env.get_mut("t") {
            *value = t;
        }
        eval_scaled(e, &env)
            .map(|v| v.mul(Scaled::exp(b * t)).to_f64())
            .unwrap_or(f64::NAN)
    };
    let start = if v0 == 0.0 { period / 4.0 } else { 0.0 };
    let mut closed: Vec<LogMaximum> = Vec::new();
    if v0 == 0.0 && x0 > 0.0 {
        closed.push(LogMaximum::new(0.0, x0, 0.0));
    }
    closed.extend(
        local_maxima(
            |t| weighted(&x_expr, t),
            |t| weighted(&v_expr, t),
            start,
            end,
            scan,
        )
        .into_iter()
        .map(|(t, x)| LogMaximum::new(t, x, -b * t)),
    );

    // From the numerical integration, independently of the closed form:
    // restarted at every sample from the state divided by its size, the
    // logarithm of the sizes carried along, so that the tolerances are
    // relative to the motion's size there however small it has become.
    let f = |_t: f64, x: f64, v: f64| -(c * v + k * x) / m;
    let size = |x: f64, v: f64| x.abs().max(v.abs() / (k / m).sqrt());
    let tol = Tolerances::TIGHT;
    let grid: Vec<f64> = (0..=scan).map(|i| end * i as f64 / scan as f64).collect();
    // (t, x, v, ln s): the state at t is s·(x, v).
    let mut samples: Vec<(f64, f64, f64, f64)> = Vec::with_capacity(grid.len());
    let s0 = size(x0, v0);
    samples.push((0.0, x0 / s0, v0 / s0, s0.ln()));
    for pair in grid.windows(2) {
        let (_, x, v, ln_s) = samples[samples.len() - 1];
        let next = state_at(f, x, v, &[pair[1] - pair[0]], tol)?[0];
        let s = size(next.x, next.v);
        samples.push((pair[1], next.x / s, next.v / s, ln_s + s.ln()));
    }
    let mut integrated: Vec<LogMaximum> = Vec::new();
    if v0 == 0.0 && x0 > 0.0 {
        integrated.push(LogMaximum::new(0.0, x0, 0.0));
    }
    for pair in samples.windows(2).skip(usize::from(v0 == 0.0)) {
        let ((ta, xa, va, ln_s), (tb, _, vb, _)) = (pair[0], pair[1]);
        if va > 0.0 && vb <= 0.0 {
            // The equation is autonomous, so the root can be refined by
            // integrating from the sample before it rather than from 0.
            let from_a = |t: f64| state_at(f, xa, va, &[t - ta], tol);
            let velocity = |t: f64| from_a(t).map(|s| s[0].v).unwrap_or(f64::NAN);
            if let Ok(t) = brent(velocity, ta, tb, 0.0, 200) {
                let x = from_a(t)?[0].x;
                integrated.push(LogMaximum::new(t, x, ln_s));
            }
        }
    }
    // Only maxima whose value is a normal double are reported.
    let normal = |found: &[LogMaximum]| found.iter().take_while(|m| m.x().is_normal()).count();
    for found in [&closed, &integrated] {
        if normal(found) < 3 {
            return Err(if found.len() >= 3 || !ratio.is_finite() {
                IdentityError::BeyondRange {
                    zeta: c / (2.0 * (m * k).sqrt()),
                    log10_ratio: ln_ratio / std::f64::consts::LN_10,
                }
            } else {
                IdentityError::TooFewMaxima(found.len())
            });
        }
    }
    closed.truncate(normal(&closed));
    integrated.truncate(normal(&integrated));
    let mut spacing_error: f64 = 0.0;
    let mut ratio_error: f64 = 0.0;
    for found in [&closed, &integrated] {
        // 5a: every maximum at a whole multiple of T (so one at t = 0,
        // which needs x'(0) = 0 and x0 > 0), and successive ones T apart.
        for m in found.iter() {
            let periods = m.t / period;
            spacing_error = spacing_error.max((periods - periods.round()).abs());
        }
        for pair in found.windows(2) {
            spacing_error = spacing_error.max(((pair[1].t - pair[0].t) - period).abs() / period);
            // x_n/x_{n+1} against e^(cT/(2m)), from their logarithms.
            let ln_observed = pair[0].ln_abs - pair[1].ln_abs;
            ratio_error = ratio_error.max((ln_observed - ln_ratio).exp_m1().abs());
        }
    }
    let report = |found: &[LogMaximum]| -> Vec<Maximum> {
        found.iter().map(|m| Maximum { t: m.t, x: m.x() }).collect()
    };
    Ok(SystemReport {
        m,
        c,
        k,
        x0,
        v0,
        period,
        ratio,
        maxima: report(&closed),
        maxima_integrated: report(&integrated),
        spacing_error,
        ratio_error,
    })
}

/// A maximum whose value is carried as sign and logarithm, so that one far
/// below the range of doubles is still compared exactly.
#[derive(Clone, Copy, Debug)]
struct LogMaximum {
    t: f64,
    /// The sign of x (a maximum of motion released below equilibrium may be
    /// negative).
    sign: f64,
    /// ln |x|.
    ln_abs: f64,
}

impl LogMaximum {
    /// The maximum at `t` whose value is `mantissa`·e^`ln_scale`.
    fn new(t: f64, mantissa: f64, ln_scale: f64) -> LogMaximum {
        LogMaximum {
            t,
            sign: mantissa.signum(),
            ln_abs: mantissa.abs().ln() + ln_scale,
        }
    }

    /// The value as a double (0 below the range).
    fn x(&self) -> f64 {
        self.sign * self.ln_abs.exp()
    }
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
