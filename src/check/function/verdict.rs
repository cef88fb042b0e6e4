//! Judging a prepared answer at a student's points: the checks of x(0),
//! x'(0), the ODE residual and the agreement, the feedback, and the score.

use super::{AnswerFacts, Draw, PreparedAnswer, PreparedFunction, POINTS};
use crate::check::points::{sample_times, seed_of, Rng};
use crate::check::{error_size, short, Check, Outcome};
use crate::symbolic::compile::Program;

impl PreparedFunction {
    /// Checks a prepared answer at the points of `student_seed`.
    pub fn check(&self, answer: &PreparedAnswer, student_seed: &[&str]) -> Outcome {
        let mut rng = Rng::new(seed_of(student_seed));
        let mut result: Option<Outcome> = None;
        for (draw, facts) in self.draws.iter().zip(&answer.facts) {
            let outcome = self.check_draw(answer, draw, facts, &mut rng);
            let failed = !outcome.correct;
            if result.is_none() || failed {
                result = Some(outcome);
            }
            if failed {
                break;
            }
        }
        let mut outcome = result.unwrap_or_else(Outcome::empty);
        for w in &answer.warnings {
            outcome.feedback.push(format!("note: {}", w.kind));
        }
        outcome
    }

    fn check_draw(
        &self,
        answer: &PreparedAnswer,
        draw: &Draw,
        facts: &AnswerFacts,
        rng: &mut Rng,
    ) -> Outcome {
        let tol = self.tolerance;
        let times = sample_times(&draw.scales, draw.end, POINTS, rng);
        let mut stack = answer.value.new_stack();
        let mut args = Vec::with_capacity(1 + draw.values.len());
        let mut at = |p: &Program, t: f64, stack: &mut Vec<_>| {
            args.clear();
            args.push(t);
            args.extend_from_slice(&draw.values);
            p.eval_with(&args, stack)
        };
        let reference: Vec<f64> = times
            .iter()
            .map(|&t| draw.reference.eval_with(&[t], &mut stack))
            .collect();
        let values: Vec<f64> = times
            .iter()
            .map(|&t| at(&answer.value, t, &mut stack))
            .collect();
        let scale = draw.size;
        let mut checks = vec![Check {
            name: "parses".to_string(),
            passed: true,
            detail: format!("read as {}", answer.interpreted),
        }];
        let mut feedback = Vec::new();
        let params_note = if self.symbols.is_empty() {
            String::new()
        } else {
            let listed: Vec<String> = self
                .symbols
                .iter()
                .zip(&draw.values)
                .map(|(n, v)| format!("{n} = {}", short(*v)))
                .collect();
            format!(" (with {})", listed.join(", "))
        };

        // Undefined or infinite values where the motion is finite.
        let bad = times
            .iter()
            .zip(values.iter().zip(&reference))
            .find(|(_, (y, r))| !y.is_finite() && r.is_finite());
        let undefined = bad.is_some();
        if let Some((t, (y, _))) = bad {
            let what = if y.is_nan() {
                "undefined (NaN)"
            } else {
                "infinite"
            };
            feedback.push(format!(
                "your answer is {what} at t = {}{params_note}, where the motion is finite; look for a division by zero, a square root or logarithm of a negative number, or an overflowing exponential",
                short(*t)
            ));
        }

        // x(0)
        let y0 = values[0];
        let x0_ok = (y0 - draw.x0).abs() <= tol * scale;
        checks.push(Check {
            name: format!("{}(0)", self.dependent),
            passed: x0_ok,
            detail: format!(
                "yours {}, expected {}",
                shown(y0, scale),
                shown(draw.x0, scale)
            ),
        });
        // x'(0), from the answer's symbolic derivative.
        let velocity_scale = draw.velocity_size;
        let yv0 = facts.v0;
        let v0_ok = (yv0 - draw.v0).abs() <= tol * velocity_scale;
        checks.push(Check {
            name: format!("{}'(0)", self.dependent),
            passed: v0_ok,
            detail: format!(
                "yours {}, expected {}",
                shown(yv0, velocity_scale),
                shown(draw.v0, velocity_scale)
            ),
        });
        // The ODE residual m y'' + c y' + k y, relative to its terms' size.
        let mut ode_ok = true;
        if let Some((relative, worst_t)) = facts.ode {
            ode_ok = relative <= tol;
            checks.push(Check {
                name: "ode".to_string(),
                passed: ode_ok,
                detail: if ode_ok {
                    format!(
                        "m·x'' + c·x' + k·x ≈ 0 (largest relative residual {})",
                        error_size(relative)
                    )
                } else {
                    format!(
                        "m·x'' + c·x' + k·x is not 0: relative residual {} at t = {}",
                        short(relative),
                        short(worst_t)
                    )
                },
            });
        }
        // The verdict: agreement with the reference at every point.
        let mut worst = (0.0f64, 0usize);
        for (i, (y, r)) in values.iter().zip(&reference).enumerate() {
            let e = if y.is_finite() {
                (y - r).abs() / scale
            } else {
                f64::INFINITY
            };
            if e > worst.0 || (e.is_nan() && !worst.0.is_nan()) {
                worst = (e, i);
            }
        }
        let matches = worst.0 <= tol;
        checks.push(Check {
            name: "matches".to_string(),
            passed: matches,
            detail: if matches {
                format!("agrees with the solution at {} points to {}", times.len(), error_size(worst.0.max(0.0)))
            } else {
                let i = worst.1;
                format!(
                    "differs at t = {}{params_note}: yours {}, expected {} (relative to the motion's size {})",
                    short(times[i]),
                    short(values[i]),
                    short(reference[i]),
                    short(scale)
                )
            },
        });
        if matches {
            feedback.insert(0, "correct".to_string());
        } else {
            let diagnosis = diagnose_with(draw, &times, &values, &reference, scale, tol);
            match diagnosis {
                // With drawn symbols, say for which values it was found.
                Some(text) if !params_note.is_empty() => feedback.push(format!(
                    "{text}{}",
                    params_note.replacen("(with", "(checked with", 1)
                )),
                Some(text) => feedback.push(text),
                // The undefined values already explain the failure; a list of
                // mismatches with NaN in it would only add noise.
                None if undefined => {}
                None => {
                    let mut parts = Vec::new();
                    let x = &self.dependent;
                    if !x0_ok {
                        parts.push(format!(
                            "{x}(0) should be {}, yours is {}",
                            shown(draw.x0, scale),
                            shown(y0, scale)
                        ));
                    }
                    if !v0_ok {
                        parts.push(format!(
                            "{x}'(0) should be {}, yours is {}",
                            shown(draw.v0, velocity_scale),
                            shown(yv0, velocity_scale)
                        ));
                    }
                    if !ode_ok {
                        parts.push("it does not satisfy the differential equation".to_string());
                    }
                    if parts.is_empty() {
                        parts.push("it does not match the solution at every time".to_string());
                    }
                    feedback.push(format!(
                        "not the solution{params_note}: {}",
                        parts.join("; ")
                    ));
                    if ode_ok && !(x0_ok && v0_ok) {
                        feedback.push("your function solves the equation, so the general solution is right; fix the constants C1, C2 from the initial values".to_string());
                    } else if !ode_ok && x0_ok && v0_ok && draw.ode.is_some() {
                        // Right initial values on a wrong curve: the roots
                        // (the exponents or the frequency) are what is off.
                        feedback.push("the initial values are right, so look at the exponents and the frequency: they come from the roots s = −b/2 ± √(b²/4 − a²) of s² + bs + a² = 0, with b = c/m and a² = k/m".to_string());
                    }
                }
            }
        }
        let score = if matches {
            1.0
        } else if self.partial_credit {
            // Partial credit: half for satisfying the equation, a quarter for
            // each initial value (documented in exercises/README.md).
            0.5 * f64::from(u8::from(ode_ok && draw.ode.is_some()))
                + 0.25 * f64::from(u8::from(x0_ok))
                + 0.25 * f64::from(u8::from(v0_ok))
        } else {
            0.0
        };
        Outcome {
            correct: matches,
            score: if matches { 1.0 } else { score.min(0.75) },
            interpreted: Some(answer.interpreted.clone()),
            feedback,
            checks,
            too_complex: None,
        }
    }
}

fn diagnose_with(
    draw: &Draw,
    times: &[f64],
    values: &[f64],
    reference: &[f64],
    scale: f64,
    tol: f64,
) -> Option<String> {
    for mistake in &draw.mistakes {
        let agrees = times
            .iter()
            .zip(values)
            .all(|(&t, &y)| y.is_finite() && ((mistake.formula)(t) - y).abs() <= tol * scale);
        if agrees {
            return Some(mistake.feedback.clone());
        }
    }
    crate::check::diagnose::constant_factor(values, reference, scale, tol)
}

/// A value for feedback, shown as 0 when it is rounding noise next to the
/// size of what it is compared with (`expected 1.8e-15` helps nobody).
fn shown(v: f64, scale: f64) -> String {
    if v.is_finite() && v.abs() <= 1e-12 * scale {
        "0".to_string()
    } else {
        short(v)
    }
}
