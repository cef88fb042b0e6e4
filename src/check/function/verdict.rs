//! Judging a prepared answer at a student's points: the checks of x(0),
//! x'(0), the ODE residual and the agreement, the diagnosis, and the score.
//!
//! An answer is right only when every check passes: it agrees with the
//! reference at every point, meets both initial values and satisfies the
//! equation, each judged on the motion's own scales. (Agreement at the
//! points alone would pass `cos(t) + 9e-4·sin(100000t)` for x'' + x = 0,
//! whose x'(0) is 90.)
//!
//! Partial credit, where a part allows it, pays only for an answer that
//! solves the equation without being trivial (see [`score`]); the rules are
//! in exercises/README.md.

use super::rounding::{explained_by_digits, Digits, RightToItsDigits};
use super::{AnswerFacts, Draw, PreparedAnswer, PreparedFunction, POINTS};
use crate::check::feedback::{Check, CheckKind, Compared, Feedback, Finding, Secret, Values};
use crate::check::points::sample_times;
use crate::check::{read_as, Outcome};
use crate::numeric::random::{seed_of, Rng};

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
        outcome.warn(&answer.warnings);
        outcome
    }

    fn values_of(&self, draw: &Draw) -> Values {
        self.symbols
            .iter()
            .zip(&draw.values)
            .map(|(n, v)| (n.clone(), *v))
            .collect()
    }

    /// One draw's verdict: the checks, the diagnosis and the score.
    fn check_draw(
        &self,
        answer: &PreparedAnswer,
        draw: &Draw,
        facts: &AnswerFacts,
        rng: &mut Rng,
    ) -> Outcome {
        let tol = self.tolerance;
        let sample = Sample::take(answer, draw, rng);
        let scale = draw.size;
        let drawn = self.values_of(draw);
        let dependent = self.dependent.clone();
        let mut checks = vec![read_as(&answer.interpreted)];

        // x(0), and x'(0) from the answer's symbolic derivative, each on the
        // motion's own scale.
        let position = Compared {
            yours: sample.values[0],
            expected: Secret(draw.x0),
        };
        let x0_ok = (position.yours - draw.x0).abs() <= tol * scale;
        checks.push(Check {
            kind: CheckKind::Position {
                dependent: dependent.clone(),
            },
            passed: x0_ok,
            finding: Finding::Compared(rounding_free(position, scale)),
        });
        let velocity = Compared {
            yours: facts.v0,
            expected: Secret(draw.v0),
        };
        let v0_ok = (velocity.yours - draw.v0).abs() <= tol * draw.velocity_size;
        checks.push(Check {
            kind: CheckKind::Velocity {
                dependent: dependent.clone(),
            },
            passed: v0_ok,
            finding: Finding::Compared(rounding_free(velocity, draw.velocity_size)),
        });
        // The ODE residual m y'' + c y' + k y, relative to its terms' size.
        let mut ode_ok = true;
        if let Some((relative, worst_t)) = facts.ode {
            ode_ok = relative <= tol;
            checks.push(Check {
                kind: CheckKind::Equation {
                    linearised: self.linearised,
                },
                passed: ode_ok,
                finding: Finding::Residual {
                    relative,
                    at: (!ode_ok).then_some(worst_t),
                    general: false,
                },
            });
        }
        let (matches, agreement) = sample.agreement(scale, tol, &drawn);
        checks.push(Check {
            kind: CheckKind::Matches,
            passed: matches,
            finding: agreement,
        });

        // An answer every check passes is also looked at past the horizon
        // (once per answer and draw: see `residual_far_out`), where a term
        // too small to see over it but growing shows as a residual.
        if matches && x0_ok && v0_ok && ode_ok {
            let far = facts
                .far
                .get_or_init(|| self.residual_far_out(answer, draw, facts.terms));
            if let Some((relative, at)) = *far {
                ode_ok = false;
                if let Some(check) = checks
                    .iter_mut()
                    .find(|c| matches!(c.kind, CheckKind::Equation { .. }))
                {
                    check.passed = false;
                    check.finding = Finding::Residual {
                        relative,
                        at: Some(at),
                        general: false,
                    };
                }
            }
        }
        let correct = matches && x0_ok && v0_ok && ode_ok;
        let mut feedback = Vec::new();
        if let Some((t, nan)) = sample.undefined() {
            // An infinity of the doubles may be a pole (`1/(t − 1)` at 1) or
            // a finite value too large for them (`e^(t²)` at 30): the
            // extended range tells which.
            let too_large = if nan {
                None
            } else {
                let mut args = vec![t];
                args.extend_from_slice(&draw.values);
                args.extend_from_slice(&answer.numbers);
                let value = &answer.programs.value;
                value.log10_beyond_double(&args, &mut value.new_stack())
            };
            feedback.push(Feedback::Undefined {
                at: t,
                nan,
                too_large,
                values: drawn.clone(),
            });
        }
        if correct {
            feedback.insert(0, Feedback::Correct);
        } else {
            let diagnosis = (!matches)
                .then(|| diagnose(draw, &sample, scale, tol))
                .flatten();
            // Whether the digits typed explain the miss, for an answer that
            // solves the equation (only then can right constants be what
            // rounding moved); looked at once, and only where it is said.
            let digits =
                || explained_by_digits(answer, draw, &sample.times, &sample.reference, tol);
            // A factor that is the decimals' rounding (`0.33cos(2t)` for
            // cos(2t)/3) is no mistake of the constants.
            let rounded_factor = match diagnosis {
                Some(crate::check::Mistake::ConstantFactor { .. }) if ode_ok => match digits() {
                    Digits::Explain(right) => Some(right),
                    _ => None,
                },
                _ => None,
            };
            match diagnosis {
                Some(_) if rounded_factor.is_some() => {
                    feedback.extend(rounded_factor.map(RightToItsDigits::feedback));
                }
                Some(mistake) => feedback.push(Feedback::Mistake {
                    mistake,
                    values: drawn,
                }),
                // The undefined values already explain the failure; a list of
                // mismatches with NaN in it would only add noise.
                None if sample.undefined().is_some() => {}
                // The solution's size everywhere, but its sign flipped where it
                // is negative: |x(t)| or sqrt(x(t)²). Each piece solves the
                // equation between the zeros, where the checks look, but the
                // corners at the zeros do not.
                None if x0_ok && v0_ok && sample.sign_flips(scale, tol) => {
                    feedback.push(Feedback::SignFlips {
                        from: sample.first_off(scale, tol),
                        values: drawn,
                    });
                }
                // Right at the start and a solution of the equation to the
                // tolerance, yet off later: rounded numbers whose small error
                // grows with time (a frequency's error turns into phase).
                None if x0_ok && v0_ok && ode_ok && draw.ode.is_some() => {
                    feedback.push(Feedback::Drifts {
                        from: sample.first_off(scale, tol),
                        values: drawn,
                    });
                    feedback.push(match digits() {
                        Digits::Explain(right) => right.feedback(),
                        Digits::DoNotExplain => Feedback::SlightlyOff { checked: true },
                        Digits::Unchecked => Feedback::SlightlyOff { checked: false },
                    });
                }
                None => {
                    feedback.push(Feedback::NotTheSolution {
                        values: drawn,
                        position: (!x0_ok).then_some(position),
                        velocity: (!v0_ok).then_some(velocity),
                        equation_fails: !ode_ok,
                        dependent,
                    });
                    // x = 0 solves every such equation, but it is no general
                    // solution whose constants could be fixed.
                    let zero = position.yours == 0.0
                        && velocity.yours == 0.0
                        && sample.values.iter().all(|&v| v == 0.0);
                    if ode_ok && zero && !(x0_ok && v0_ok) {
                        feedback.push(Feedback::ZeroMotion);
                    } else if ode_ok && !(x0_ok && v0_ok) {
                        // Right constants rounded too far are no constants
                        // to fix from the initial values.
                        feedback.push(match digits() {
                            Digits::Explain(right) => right.feedback(),
                            _ => Feedback::FixConstants,
                        });
                    } else if !ode_ok && x0_ok && v0_ok && draw.ode.is_some() {
                        feedback.push(Feedback::CheckRoots);
                    }
                }
            }
        }
        let score = if correct {
            1.0
        } else if self.partial_credit {
            let trivial = is_trivial(&sample.values, scale, tol);
            score(ode_ok && draw.ode.is_some(), x0_ok, v0_ok, trivial)
        } else {
            0.0
        };
        Outcome {
            correct,
            score,
            interpreted: Some(answer.interpreted.clone()),
            feedback,
            checks,
            too_complex: None,
        }
    }
}

/// The answer and the reference at one student's points.
struct Sample {
    times: Vec<f64>,
    values: Vec<f64>,
    reference: Vec<f64>,
}

impl Sample {
    fn take(answer: &PreparedAnswer, draw: &Draw, rng: &mut Rng) -> Sample {
        let times = sample_times(&draw.scales, draw.end, POINTS, rng);
        let value = &answer.programs.value;
        let mut stack = value.new_stack();
        let mut args = Vec::with_capacity(1 + draw.values.len() + answer.numbers.len());
        let reference: Vec<f64> = times
            .iter()
            .map(|&t| draw.reference.eval_with(&[t], &mut stack))
            .collect();
        let values: Vec<f64> = times
            .iter()
            .map(|&t| {
                args.clear();
                args.push(t);
                args.extend_from_slice(&draw.values);
                args.extend_from_slice(&answer.numbers);
                value.eval_with(&args, &mut stack)
            })
            .collect();
        Sample {
            times,
            values,
            reference,
        }
    }

    /// The first point where the answer is NaN or infinite while the motion
    /// is finite: (t, NaN?).
    fn undefined(&self) -> Option<(f64, bool)> {
        self.times
            .iter()
            .zip(self.values.iter().zip(&self.reference))
            .find(|(_, (y, r))| !y.is_finite() && r.is_finite())
            .map(|(t, (y, _))| (*t, y.is_nan()))
    }

    /// The earliest sampled time at which the answer is off the reference by
    /// more than `tol` of the motion's size (the end of the samples if none).
    fn first_off(&self, scale: f64, tol: f64) -> f64 {
        self.times
            .iter()
            .zip(self.values.iter().zip(&self.reference))
            .filter(|(_, (y, r))| {
                // NaN is off too.
                let off = (*y - *r).abs();
                off.is_nan() || off > tol * scale
            })
            .map(|(t, _)| *t)
            .fold(f64::INFINITY, f64::min)
            .min(self.times.iter().copied().fold(0.0, f64::max))
    }

    /// Whether the answer is the reference up to sign at every point, to
    /// `tol` of the motion's size, and is off it (of the other sign) at some
    /// where the reference is not small: |x(t)| for x(t).
    fn sign_flips(&self, scale: f64, tol: f64) -> bool {
        let mut flipped = false;
        for (y, r) in self.values.iter().zip(&self.reference) {
            // (NaN is not up to sign.)
            let size_off = (y.abs() - r.abs()).abs();
            if size_off.is_nan() || size_off > tol * scale {
                return false;
            }
            flipped |= (y - r).abs() > tol * scale;
        }
        flipped
    }

    /// Whether the answer agrees with the reference at every point, to
    /// `tol` of the motion's size, and the largest disagreement.
    fn agreement(&self, scale: f64, tol: f64, drawn: &Values) -> (bool, Finding) {
        let mut worst = (0.0f64, 0usize);
        for (i, (y, r)) in self.values.iter().zip(&self.reference).enumerate() {
            let e = if y.is_finite() {
                (y - r).abs() / scale
            } else {
                f64::INFINITY
            };
            if e > worst.0 || (e.is_nan() && !worst.0.is_nan()) {
                worst = (e, i);
            }
        }
        if worst.0 <= tol {
            return (
                true,
                Finding::Agrees {
                    points: self.times.len(),
                    error: worst.0.max(0.0),
                },
            );
        }
        let i = worst.1;
        (
            false,
            Finding::Differs {
                at: self.times[i],
                values: drawn.clone(),
                yours: self.values[i],
                expected: Secret(self.reference[i]),
                scale,
            },
        )
    }
}

/// The partial credit of a wrong answer (the rules of exercises/README.md):
/// half for a non-trivial solution of the equation (its roots are right),
/// and a quarter more for each initial value it then meets, at most three
/// quarters. An answer that does not solve the equation earns nothing, even
/// when an initial value happens to be right (`3` for x(0) = 3), and a
/// trivial answer (constant in t, or negligibly small, such as `0`) earns
/// nothing even though 0 solves every homogeneous equation.
pub fn score(solves: bool, x0_ok: bool, v0_ok: bool, trivial: bool) -> f64 {
    if trivial || !solves {
        return 0.0;
    }
    let quarters = 2 + u8::from(x0_ok) + u8::from(v0_ok);
    (f64::from(quarters) / 4.0).min(0.75)
}

/// Whether an answer is trivial: constant over the sample points, or
/// everywhere negligible next to the size of the motion.
fn is_trivial(values: &[f64], scale: f64, tol: f64) -> bool {
    let Some(&first) = values.first() else {
        return true;
    };
    let constant = values
        .iter()
        .all(|v| v.is_finite() && (v - first).abs() <= tol * scale);
    let negligible = values.iter().all(|v| v.abs() <= tol * scale);
    constant || negligible
}

fn diagnose(draw: &Draw, sample: &Sample, scale: f64, tol: f64) -> Option<crate::check::Mistake> {
    for wrong in draw.mistakes.get() {
        let agrees = sample
            .times
            .iter()
            .zip(&sample.values)
            .all(|(&t, &y)| y.is_finite() && ((wrong.formula)(t) - y).abs() <= tol * scale);
        if agrees {
            return Some(wrong.mistake.clone());
        }
    }
    crate::check::diagnose::constant_factor(&sample.values, &sample.reference, scale, tol)
}

/// A comparison with rounding noise next to the size of what it is compared
/// with shown as 0 (`expected 1.8e-15` helps nobody).
fn rounding_free(c: Compared, scale: f64) -> Compared {
    let clean = |v: f64| {
        if v.is_finite() && v.abs() <= 1e-12 * scale {
            0.0
        } else {
            v
        }
    };
    Compared {
        yours: clean(c.yours),
        expected: Secret(clean(c.expected.0)),
    }
}
