//! Diagnosing common mistakes: each is the wrong solution it produces; an
//! answer that agrees with one of them gets the feedback that explains it.

use super::short;
use crate::ode::Regime;

/// A wrong solution a typical mistake produces, with what to tell the student.
pub struct Mistake {
    /// A short name (`damping_ignored`).
    pub name: &'static str,
    /// Feedback that explains the mistake.
    pub feedback: String,
    /// The wrong solution x(t).
    pub formula: Box<dyn Fn(f64) -> f64 + Send + Sync>,
}

/// `e^(−βt)` as a student writes it: `e^(−t)` for β = 1, `e^(−0.25t)`
/// otherwise (never `e^(−1t)`).
fn decay(beta: f64) -> String {
    if (beta - 1.0).abs() < 1e-12 {
        "e^(−t)".to_string()
    } else {
        format!("e^(−{}t)", short(beta))
    }
}

fn mistake(
    name: &'static str,
    feedback: String,
    formula: impl Fn(f64) -> f64 + Send + Sync + 'static,
) -> Mistake {
    Mistake {
        name,
        feedback,
        formula: Box::new(formula),
    }
}

/// The wrong solutions for x'' + b x' + a² x = 0, x(0) = x0, x'(0) = v0 in
/// `regime`. Only mistakes whose wrong solution differs from the right one
/// are listed (with no damping, "damping ignored" is no mistake).
pub fn mistakes(regime: Regime, b: f64, a2: f64, x0: f64, v0: f64) -> Vec<Mistake> {
    let mut out = Vec::new();
    let beta = b / 2.0;
    let a = a2.abs().sqrt();
    let lift = v0 + beta * x0;
    if b != 0.0 && a2 > 0.0 {
        // What the damped motion does instead depends on the regime: only an
        // underdamped one still oscillates (at its own frequency ω).
        let instead = match regime {
            Regime::Underdamped | Regime::Undamped => format!(
                "and oscillates at ω = √(k/m − c²/(4m²)) ≈ {}, not at a",
                short((a2 - beta * beta).max(0.0).sqrt())
            ),
            Regime::CriticallyDamped => {
                "and does not oscillate at all: this system is critically damped".to_string()
            }
            Regime::Overdamped => {
                "and does not oscillate at all: this system is overdamped".to_string()
            }
        };
        out.push(mistake(
            "damping_ignored",
            format!(
                "this is the undamped motion x0·cos(at) + (v0/a)·sin(at) with a = √(k/m) ≈ {}: the damping term c·x' was ignored. With damping the motion decays with the factor e^(−ct/(2m)) = {} {instead}",
                short(a),
                decay(beta)
            ),
            move |t| x0 * (a * t).cos() + v0 / a * (a * t).sin(),
        ));
    }
    if v0 != 0.0 {
        let without = solution(regime, beta, a2, x0, 0.0);
        out.push(mistake(
            "velocity_ignored",
            format!(
                "this is the motion released from rest; x'(0) = {} was left out of the constants",
                short(v0)
            ),
            without,
        ));
    }
    match regime {
        Regime::Underdamped | Regime::Undamped => {
            let omega = (a2 - beta * beta).max(0.0).sqrt();
            let c2 = lift / omega;
            if beta != 0.0 {
                let natural_c2 = lift / a;
                out.push(mistake(
                    "natural_frequency",
                    format!(
                        "your answer oscillates at the natural frequency a = √(k/m) ≈ {}; damped motion oscillates at ω = √(k/m − c²/(4m²)) ≈ {}",
                        short(a),
                        short(omega)
                    ),
                    move |t| (-beta * t).exp() * (x0 * (a * t).cos() + natural_c2 * (a * t).sin()),
                ));
                out.push(mistake(
                    "full_rate_exponent",
                    format!(
                        "the exponent decays twice as fast as it should: the factor is e^(−ct/(2m)) = {}, not e^(−ct/m) = {} (the roots are −b/2 ± iω)",
                        decay(beta),
                        decay(2.0 * beta)
                    ),
                    move |t| (-2.0 * beta * t).exp() * (x0 * (omega * t).cos() + c2 * (omega * t).sin()),
                ));
            }
            if c2 != 0.0 {
                out.push(mistake(
                    "phase_sign",
                    format!(
                        "the sine term (the phase) has the wrong sign: C2 = (v0 + (b/2)·x0)/ω ≈ {} here, and in the amplitude–phase form the argument is ωt − θ, not ωt + θ",
                        short(c2)
                    ),
                    move |t| (-beta * t).exp() * (x0 * (omega * t).cos() - c2 * (omega * t).sin()),
                ));
                out.push(mistake(
                    "sine_missing",
                    format!(
                        "the sine term is missing: x'(0) = {} needs C2·sin(ωt) with C2 = (v0 + (b/2)·x0)/ω ≈ {}",
                        short(v0),
                        short(c2)
                    ),
                    move |t| (-beta * t).exp() * x0 * (omega * t).cos(),
                ));
            }
        }
        Regime::CriticallyDamped => {
            let feedback = format!(
                "the exponent decays twice as fast as it should: the double root is −b/2 = −c/(2m) = −{}, so the factor is e^(−ct/(2m)) = {}, not e^(−ct/m) = {}",
                short(beta),
                decay(beta),
                decay(2.0 * beta)
            );
            // Two ways to make it: only the exponent doubled, or b used for
            // b/2 throughout (which also doubles the t coefficient).
            out.push(mistake("full_rate_exponent", feedback.clone(), move |t| {
                (-2.0 * beta * t).exp() * (x0 + lift * t)
            }));
            let doubled_lift = v0 + 2.0 * beta * x0;
            out.push(mistake("full_rate_exponent", feedback, move |t| {
                (-2.0 * beta * t).exp() * (x0 + doubled_lift * t)
            }));
        }
        Regime::Overdamped => {
            let gamma = (beta * beta - a2).max(0.0).sqrt();
            let s1 = -beta - gamma;
            // −β + γ without cancellation.
            let s2 = if beta + gamma != 0.0 {
                -a2 / (beta + gamma)
            } else {
                0.0
            };
            let k1 = (x0 * s2 - v0) / (s2 - s1);
            let k2 = (v0 - x0 * s1) / (s2 - s1);
            out.push(mistake(
                "coefficients_swapped",
                format!(
                    "the two exponentials' coefficients are swapped: C1 = (x0·s2 − v0)/(s2 − s1) ≈ {} goes with e^(s1·t), s1 ≈ {}, and C2 ≈ {} with e^(s2·t), s2 ≈ {}",
                    short(k1),
                    short(s1),
                    short(k2),
                    short(s2)
                ),
                move |t| k2 * (s1 * t).exp() + k1 * (s2 * t).exp(),
            ));
            out.push(mistake(
                "critical_formula",
                "this is the critically damped formula e^(−bt/2)(x0 + (v0 + (b/2)x0)t), but c² > 4mk here: the system is overdamped, with two distinct real roots s1 and s2".to_string(),
                move |t| (-beta * t).exp() * (x0 + lift * t),
            ));
        }
    }
    out
}

/// The solution of the regime in closed form (plain doubles; used only to
/// build wrong variants, never as the reference).
fn solution(
    regime: Regime,
    beta: f64,
    a2: f64,
    x0: f64,
    v0: f64,
) -> impl Fn(f64) -> f64 + Send + Sync {
    let lift = v0 + beta * x0;
    move |t| match regime {
        Regime::Underdamped | Regime::Undamped => {
            let omega = (a2 - beta * beta).max(0.0).sqrt();
            (-beta * t).exp() * (x0 * (omega * t).cos() + lift / omega * (omega * t).sin())
        }
        Regime::CriticallyDamped => (-beta * t).exp() * (x0 + lift * t),
        Regime::Overdamped => {
            let gamma = (beta * beta - a2).max(0.0).sqrt();
            (-beta * t).exp() * (x0 * (gamma * t).cosh() + lift / gamma * (gamma * t).sinh())
        }
    }
}

/// "Forgot to divide by m": the solution of x'' + c x' + k x = 0 for a
/// system with m ≠ 1, i.e. with b·m and a²·m in place of b and a².
pub fn mass_ignored(m: f64, b: f64, a2: f64, x0: f64, v0: f64) -> Option<Mistake> {
    if !(m.is_finite() && m > 0.0) || (m - 1.0).abs() < 1e-12 {
        return None;
    }
    let (b_wrong, a2_wrong) = (b * m, a2 * m);
    let beta = b_wrong / 2.0;
    let discriminant = beta * beta - a2_wrong;
    let regime = if b_wrong == 0.0 && a2_wrong > 0.0 {
        Regime::Undamped
    } else if discriminant.abs() <= 1e-12 * (beta * beta).max(a2_wrong.abs()) {
        Regime::CriticallyDamped
    } else if discriminant < 0.0 {
        Regime::Underdamped
    } else {
        Regime::Overdamped
    };
    Some(mistake(
        "mass_ignored",
        format!(
            "this solves x'' + c·x' + k·x = 0: divide the equation by m = {} first, so that b = c/m and a² = k/m (8.5.29)",
            short(m)
        ),
        solution(regime, beta, a2_wrong, x0, v0),
    ))
}

/// "Off by a constant factor": the ratio of answer to reference is the same
/// at every point where the reference is not small.
pub fn constant_factor(values: &[f64], reference: &[f64], scale: f64, tol: f64) -> Option<String> {
    let ratios: Vec<f64> = values
        .iter()
        .zip(reference)
        .filter(|(_, r)| r.abs() > 0.05 * scale)
        .map(|(y, r)| y / r)
        .collect();
    let first = *ratios.first()?;
    if ratios.len() < 3 || !first.is_finite() || (first - 1.0).abs() <= tol {
        return None;
    }
    if ratios
        .iter()
        .all(|r| (r - first).abs() <= tol * first.abs().max(1.0))
    {
        if (first + 1.0).abs() <= tol {
            return Some("your answer has the wrong sign everywhere: check the sign of x0 and of each constant".to_string());
        }
        return Some(format!(
            "your answer is {} times the solution: the shape is right, but a constant factor is off (check x0 and the constants C1, C2)",
            short(first)
        ));
    }
    None
}
