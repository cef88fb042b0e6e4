//! The figures a student would draw, as [`Figure`] data: x(t) for one or
//! several values of a parameter (Problems 3 and 4), the period against the
//! amplitude (Problem 2(b)), and the nonlinear pendulum against its
//! linearisation.

use super::figure::{Curve, Figure, LineStyle};
use crate::numeric::integrate::{integrate, Tolerances};
use crate::numeric::period::{exact_period, small_angle_period};
use crate::ode::{solve_text, Regime, Solution};
use crate::symbolic::compile::Program;
use crate::symbolic::eval::eval_real;
use crate::symbolic::print::{float, unicode};
use crate::symbolic::Expr;

/// Why a figure could not be built.
#[derive(Clone, Debug, PartialEq, thiserror::Error)]
pub enum FigureError {
    /// The equation or a value did not parse or solve.
    #[error("{0}")]
    Solve(String),
    /// A value is out of range.
    #[error("{0}")]
    Invalid(String),
    /// The numerical integration stopped.
    #[error("{0}")]
    Integrate(#[from] crate::numeric::integrate::IntegrateError),
}

/// Samples taken uniformly before refinement.
const BASE_SAMPLES: usize = 400;
/// How many times an interval may be halved where the curve bends.
const MAX_REFINE: usize = 6;
/// The most points one curve may have.
const MAX_POINTS: usize = 6000;

/// Samples `f` on [a, b]: uniformly, then halving intervals whose midpoint
/// is off the chord by more than 0.1% of the curve's range, so curves are
/// smooth where they bend without wasting points where they are straight.
pub fn sample(f: &dyn Fn(f64) -> f64, a: f64, b: f64) -> Vec<(f64, f64)> {
    let mut points: Vec<(f64, f64)> = (0..=BASE_SAMPLES)
        .map(|i| {
            let t = a + (b - a) * i as f64 / BASE_SAMPLES as f64;
            (t, f(t))
        })
        .collect();
    let range = points
        .iter()
        .filter(|p| p.1.is_finite())
        .fold((f64::INFINITY, f64::NEG_INFINITY), |(lo, hi), p| {
            (lo.min(p.1), hi.max(p.1))
        });
    let span = (range.1 - range.0).abs().max(f64::MIN_POSITIVE);
    for _ in 0..MAX_REFINE {
        if points.len() >= MAX_POINTS {
            break;
        }
        let mut refined = Vec::with_capacity(points.len() * 2);
        let mut changed = false;
        for pair in points.windows(2) {
            refined.push(pair[0]);
            let tm = 0.5 * (pair[0].0 + pair[1].0);
            let ym = f(tm);
            let chord = 0.5 * (pair[0].1 + pair[1].1);
            if (ym - chord).abs() > 1e-3 * span && refined.len() + points.len() < MAX_POINTS {
                refined.push((tm, ym));
                changed = true;
            }
        }
        if let Some(last) = points.last() {
            refined.push(*last);
        }
        points = refined;
        if !changed {
            break;
        }
    }
    points
}

/// One curve of a parameter sweep.
struct Motion {
    label: String,
    program: Program,
    regime: Option<Regime>,
    /// b and the amplitude R of R·e^{−bt}, for an underdamped envelope.
    envelope: Option<(f64, f64)>,
    end: f64,
}

fn value(e: &Expr) -> Option<f64> {
    eval_real(e, &Default::default())
        .ok()
        .filter(|v| v.is_finite())
}

fn motion(solution: &Solution, label: String) -> Result<Motion, FigureError> {
    let particular = solution.particular.as_ref().ok_or_else(|| {
        FigureError::Solve(
            "the motion depends on symbols without values; give them with --param".to_string(),
        )
    })?;
    if let Some(name) = particular.symbols().into_iter().find(|s| s != "t") {
        return Err(FigureError::Solve(format!(
            "`{name}` has no value; give it one with --param {name}=…"
        )));
    }
    let program =
        Program::compile(particular, &["t"]).map_err(|e| FigureError::Solve(e.to_string()))?;
    let (_, _, end) = crate::ode::scales::motion_span(solution);
    let envelope = match (
        solution.damping_regime(),
        &solution.constants,
        value(&solution.q.b),
    ) {
        (Some(Regime::Underdamped), Some((c1, c2)), Some(b)) => match (value(c1), value(c2)) {
            (Some(a), Some(c)) => Some((b, (a * a + c * c).sqrt())),
            _ => None,
        },
        _ => None,
    };
    Ok(Motion {
        label,
        program,
        regime: solution.damping_regime(),
        envelope,
        end,
    })
}

/// What to draw in a [`motion_figure`].
#[derive(Clone, Copy, Debug)]
pub struct MotionPlot<'a> {
    /// The equation (`10x'' + c*x' + 10x = 0`).
    pub equation: &'a str,
    /// x(0).
    pub x0: &'a str,
    /// x'(0).
    pub v0: &'a str,
    /// Fixed values of symbols.
    pub params: &'a [(String, String)],
    /// A symbol and its values, one curve each.
    pub vary: Option<(&'a str, &'a [f64])>,
    /// The end of the time axis (default: long enough for the slowest mode
    /// to settle, or three periods).
    pub until: Option<f64>,
    /// Whether to draw ±R·e^{−bt} for underdamped curves.
    pub envelope: bool,
    /// A title instead of the equation.
    pub title: Option<&'a str>,
}

/// x(t) for an initial value problem, once or for each value of `vary`.
/// Curves are labelled `c = 20: critically damped`; with `envelope`,
/// underdamped curves get ±R·e^{−bt} dashed in their colour.
pub fn motion_figure(plot: &MotionPlot<'_>) -> Result<Figure, FigureError> {
    let MotionPlot {
        equation,
        x0,
        v0,
        params,
        vary,
        until,
        envelope,
        title,
    } = *plot;
    let mut motions = Vec::new();
    let mut dependent = "x".to_string();
    let mut shown_equation = equation.to_string();
    if let Some((name, _)) = vary {
        let eq = crate::syntax::read_equation(
            equation,
            &crate::syntax::Context::open(crate::syntax::Mode::Equation),
        )
        .map_err(|e| FigureError::Solve(e.to_string()))?;
        let mut names = eq.value.lhs.symbols();
        names.extend(eq.value.rhs.symbols());
        for text in [x0, v0] {
            if let Ok(r) = crate::syntax::read_expression(
                text,
                &crate::syntax::Context::open(crate::syntax::Mode::Expression),
            ) {
                names.extend(r.value.symbols());
            }
        }
        if !names.contains(name) {
            let known: Vec<String> = names.into_iter().filter(|n| n != "t").collect();
            return Err(FigureError::Invalid(format!(
                "--vary {name}: the equation has no symbol `{name}`{}",
                if known.is_empty() {
                    String::new()
                } else {
                    format!(" (its symbols: {})", known.join(", "))
                }
            )));
        }
    }
    let cases: Vec<Option<f64>> = match vary {
        Some((_, values)) if !values.is_empty() => values.iter().map(|v| Some(*v)).collect(),
        Some((name, _)) => {
            return Err(FigureError::Invalid(format!(
                "--vary {name}= needs at least one value"
            )))
        }
        None => vec![None],
    };
    for case in cases {
        let mut all = params.to_vec();
        let mut label_value = String::new();
        if let (Some((name, _)), Some(v)) = (vary, case) {
            all.push((name.to_string(), float(v)));
            label_value = format!("{name} = {}", float(v));
        }
        let solution = solve_text(equation, Some(x0), Some(v0), &all)
            .map_err(|e| FigureError::Solve(e.to_string()))?;
        dependent = solution.form.dependent.clone();
        if vary.is_none() {
            shown_equation = format!(
                "{} = {}",
                unicode(&solution.equation.lhs),
                unicode(&solution.equation.rhs)
            );
        }
        let regime = solution.motion.map(|m| m.words()).unwrap_or("depends");
        let label = if label_value.is_empty() {
            regime.to_string()
        } else {
            format!("{label_value}: {regime}")
        };
        motions.push(motion(&solution, label)?);
    }
    let end = match until {
        Some(t) if t > 0.0 && t.is_finite() => t,
        Some(t) => {
            return Err(FigureError::Invalid(format!(
                "--until must be a positive time, not {t}"
            )))
        }
        None => motions.iter().map(|m| m.end).fold(0.0, f64::max).min(1e6),
    };
    let mut curves = Vec::new();
    for (i, m) in motions.iter().enumerate() {
        let f = |t: f64| m.program.eval(&[t]);
        curves.push(Curve {
            label: Some(m.label.clone()),
            points: sample(&f, 0.0, end),
            style: LineStyle::Solid,
            color: Some(i),
        });
    }
    if envelope {
        for (i, m) in motions.iter().enumerate() {
            if let (Some((beta, r)), Some(Regime::Underdamped)) = (m.envelope, m.regime) {
                for sign in [1.0, -1.0] {
                    let f = move |t: f64| sign * r * (-beta * t).exp();
                    curves.push(Curve {
                        label: if sign > 0.0 {
                            Some(format!("envelope ±{}·e^(−{}t)", short(r), rate(beta)))
                        } else {
                            None
                        },
                        points: sample(&f, 0.0, end),
                        style: LineStyle::Dashed,
                        color: Some(i),
                    });
                }
            }
        }
    }
    let title = title.map(str::to_string).unwrap_or_else(|| {
        format!("{shown_equation}, {dependent}(0) = {x0}, {dependent}′(0) = {v0}")
    });
    Ok(Figure {
        title,
        x_label: "t".to_string(),
        y_label: format!("{dependent}(t)"),
        curves,
        x_range: Some((0.0, end)),
        y_range: None,
    })
}

/// `2t`, or `t` for a rate of 1.
fn rate(beta: f64) -> String {
    if beta == 1.0 {
        String::new()
    } else {
        short(beta)
    }
}

fn short(v: f64) -> String {
    crate::symbolic::print::float((v * 1e4).round() / 1e4)
}

/// T against the amplitude α on [from, to], with the small-angle line
/// T = 2π√(l/g) (Problem 2(b)). T is even in α.
pub fn period_figure(length: f64, g: f64, from: f64, to: f64) -> Result<Figure, FigureError> {
    if from.is_nan()
        || to.is_nan()
        || from >= to
        || from <= -std::f64::consts::PI
        || to >= std::f64::consts::PI
    {
        return Err(FigureError::Invalid(format!(
            "the amplitude range must satisfy −π < from < to < π; got [{from}, {to}]"
        )));
    }
    exact_period(length, g, 0.0).map_err(|e| FigureError::Invalid(e.to_string()))?;
    let f = |a: f64| exact_period(length, g, a).unwrap_or(f64::NAN);
    let small = small_angle_period(length, g);
    Ok(Figure {
        title: format!(
            "Period of a pendulum, l = {}, g = {}",
            float(length),
            float(g)
        ),
        x_label: "amplitude α (rad)".to_string(),
        y_label: "period T (s)".to_string(),
        curves: vec![
            Curve {
                label: Some("exact T = 4√(l/g)·K(sin(α/2))".to_string()),
                points: sample(&f, from, to),
                style: LineStyle::Solid,
                color: Some(0),
            },
            Curve {
                label: Some(format!("small-angle T = 2π√(l/g) ≈ {}", short(small))),
                points: vec![(from, small), (to, small)],
                style: LineStyle::Dashed,
                color: Some(1),
            },
        ],
        x_range: Some((from, to)),
        y_range: None,
    })
}

/// The nonlinear pendulum θ'' = −(g/l) sin θ from θ(0) = α at rest,
/// integrated, against the linearisation α cos(√(g/l) t).
pub fn pendulum_figure(
    length: f64,
    g: f64,
    amplitude: f64,
    until: Option<f64>,
) -> Result<Figure, FigureError> {
    let exact =
        exact_period(length, g, amplitude).map_err(|e| FigureError::Invalid(e.to_string()))?;
    let small = small_angle_period(length, g);
    let end = until.unwrap_or(5.0 * small);
    if !(end > 0.0 && end.is_finite()) {
        return Err(FigureError::Invalid(format!(
            "--until must be a positive time, not {end}"
        )));
    }
    let w2 = g / length;
    let step = end / 2000.0;
    let rows = integrate(
        |_, x, _| -w2 * x.sin(),
        amplitude,
        0.0,
        end,
        step,
        Tolerances::TIGHT,
    )?;
    let linear = |t: f64| amplitude * (w2.sqrt() * t).cos();
    Ok(Figure {
        title: format!(
            "Pendulum l = {}, α = {}: period {} (exact) vs {} (small-angle)",
            float(length),
            short(amplitude),
            short(exact),
            short(small)
        ),
        x_label: "t (s)".to_string(),
        y_label: "θ(t) (rad)".to_string(),
        curves: vec![
            Curve {
                label: Some("nonlinear θ'' = −(g/l) sin θ (integrated)".to_string()),
                points: rows.iter().map(|r| (r.t, r.x)).collect(),
                style: LineStyle::Solid,
                color: Some(0),
            },
            Curve {
                label: Some("linearised α cos(√(g/l) t)".to_string()),
                points: sample(&linear, 0.0, end),
                style: LineStyle::Dashed,
                color: Some(1),
            },
        ],
        x_range: Some((0.0, end)),
        y_range: None,
    })
}
