//! Numerical integration of second-order equations x'' = f(t, x, v), v = x'.
//!
//! The pendulum equation x'' = −(g/l) sin x (8.5.10) has no elementary closed form, so the
//! toolkit integrates it; the same code integrates a student's mass–spring answer's ODE to
//! check a closed form against. The work is done by the DOP853 method of Hairer, Nørsett
//! and Wanner (an explicit Runge–Kutta method of order 8 with step-size control) from the
//! `ode_solvers` crate, on the first-order system (x, v)' = (v, f(t, x, v)).
//!
//! # Why time is carried as a third state component
//!
//! `ode_solvers` 0.6.2 evaluates the twelfth stage of DOP853 at t = x instead of t = x + h
//! (its node table has c₁₂ = 0 where Hairer's code has 1). For an autonomous equation, such
//! as the pendulum or a free spring, the time argument is never read and nothing changes;
//! for an f that depends on t (forcing, or a student's answer with t in it) the method loses
//! its order and the step size collapses to ~1e-6 until the stiffness test fires. So the
//! system is made autonomous: the state is (x, v, τ) with τ' = 1, f is called with τ, and
//! the stage values of τ are then exactly the correct nodes. The error norm divides by the
//! dimension, so the tolerances are scaled by √(2/3) to keep the control identical to that
//! of the two-component system (τ itself contributes no error).
//!
//! # Example
//!
//! ```
//! use oscillate::numeric::integrate::{integrate, Tolerances};
//!
//! // x'' = −x from x = 1 at rest: x = cos t.
//! let rows = integrate(|_t, x, _v| -x, 1.0, 0.0, 1.0, 0.25, Tolerances::TIGHT).unwrap();
//! assert_eq!(rows.len(), 5);
//! assert!((rows[4].x - 1.0_f64.cos()).abs() < 1e-12);
//! ```

use std::cell::Cell;

use ode_solvers::dop853::Dop853;
use ode_solvers::dop_shared::IntegrationError;
use ode_solvers::{OutputType, System, Vector3};

/// The most rows [`integrate`] will produce (and the most times [`state_at`] accepts).
///
/// A million samples is far more than any plot or check needs (about 40 MB of output), and
/// the cap turns a mistyped step such as `1e-9` into an error instead of an allocation
/// that exhausts memory.
pub const MAX_ROWS: usize = 1_000_000;

/// The most solver steps allowed between two consecutive output times.
///
/// A bounded problem at sane tolerances needs a few hundred steps per period; hitting this
/// limit means the solution is blowing up or the interval is absurdly long, and the error
/// says where.
pub const MAX_STEPS_PER_SEGMENT: u32 = 100_000;

/// The most solver steps one run of [`state_at`] (or [`integrate`]) takes in
/// all: one to three seconds of work. Without it the time was bounded only by
/// [`MAX_ROWS`] × [`MAX_STEPS_PER_SEGMENT`], 10¹¹ steps: `simulate
/// "x''=-1e6*x" --until 10000` (1.6 million periods) took 29 s, and a plot
/// or a server request as long. A span that needs more is an error that
/// says so ([`IntegrateError::TotalStepLimit`]).
pub const MAX_TOTAL_STEPS: u32 = 4_000_000;

/// Error tolerances of the step-size control: each step's estimated local error in x and
/// in v must stay below `atol + rtol·|value|`.
///
/// There are deliberately no defaults beyond [`Tolerances::TIGHT`]: loose tolerances give
/// qualitatively wrong answers near the unstable upright position. SciPy's `solve_ivp`
/// defaults (rtol = 1e-3, atol = 1e-6) are the cautionary example, reported to send a
/// pendulum released at 179° over the top. Measured here with `ode_solvers` at those
/// tolerances (l = 0.5, g = 9.8): DOP853 gains energy and goes over the top after 5.4
/// periods; Dopri5, the Dormand–Prince pair behind SciPy's RK45, instead loses energy and
/// the swing decays (from 179° to 107° within 50 periods). Either way the motion is wrong,
/// while at [`Tolerances::TIGHT`] it returns to 179° after each exact period.
#[derive(Debug, Clone, Copy, PartialEq, serde::Serialize)]
pub struct Tolerances {
    /// Relative tolerance; must exceed 10 ε ≈ 2.2e-15 (the floor Hairer's DOP853 enforces,
    /// below which rounding dominates the error estimate).
    pub rtol: f64,
    /// Absolute tolerance, which matters where x or v pass through zero; must be positive.
    pub atol: f64,
}

impl Tolerances {
    /// rtol = 1e-12, atol = 1e-14: close to the limit of double precision for DOP853.
    ///
    /// Measured (pendulum l = 0.5, g = 9.8 from π/4 at rest, one exact period from
    /// [`crate::numeric::period`]): the state returns with |Δx| ≈ 1.4e-14 and
    /// |Δv| ≈ 3.7e-13 after one period and |Δx| ≈ 1.6e-13 after ten; one period takes 48
    /// steps (580 evaluations of f). Against the closed forms of the undamped and damped
    /// springs and of a forced oscillator (f depending on t) the error stays below 4e-14
    /// over 30 s. Going to rtol = 1e-13 gains one digit for a third more steps; below
    /// ~1e-14 rounding in the stages dominates.
    pub const TIGHT: Tolerances = Tolerances {
        rtol: 1e-12,
        atol: 1e-14,
    };
}

/// The state (t, x, v) at one output time.
#[derive(Debug, Clone, Copy, PartialEq, serde::Serialize)]
pub struct Sample {
    /// Time.
    pub t: f64,
    /// Position (an angle for the pendulum, a displacement for the spring).
    pub x: f64,
    /// Velocity x'(t).
    pub v: f64,
}

/// Why an integration did not produce its samples.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum IntegrateError {
    /// The end time is zero, negative or not finite.
    #[error("the end time must be a finite positive number, got {until}")]
    InvalidUntil {
        /// The end time that was given.
        until: f64,
    },
    /// The output step is zero, negative or not finite.
    #[error("the output step must be a finite positive number, got {step}")]
    InvalidStep {
        /// The step that was given.
        step: f64,
    },
    /// The initial position or velocity is NaN or infinite.
    #[error("the initial state must be finite, got x0 = {x0}, v0 = {v0}")]
    InvalidInitialState {
        /// Initial position.
        x0: f64,
        /// Initial velocity.
        v0: f64,
    },
    /// The tolerances are outside what the method can honour.
    #[error("tolerances rtol = {rtol}, atol = {atol} are invalid; rtol must be finite and above 2.2e-15 and atol finite and positive (e.g. Tolerances::TIGHT)")]
    InvalidTolerances {
        /// Relative tolerance given.
        rtol: f64,
        /// Absolute tolerance given.
        atol: f64,
    },
    /// An output time passed to [`state_at`] is negative, not finite, or smaller than the
    /// one before it.
    #[error("output time #{index} = {time} is invalid; times must be finite, at least 0 and non-decreasing")]
    InvalidTime {
        /// Position of the offending time in the slice.
        index: usize,
        /// The offending time.
        time: f64,
    },
    /// The output grid would exceed [`MAX_ROWS`].
    #[error("the output would have about {rows} rows, more than the limit of {max}; use a larger step or a shorter time span")]
    TooManyRows {
        /// The number of rows requested (approximate when huge).
        rows: f64,
        /// The limit, [`MAX_ROWS`].
        max: usize,
    },
    /// f returned NaN or ±∞ where the solver needed it, and the solver could not get past.
    #[error("the acceleration f(t, x, v) is {a} at t = {t} (x = {x}, v = {v}); the equation is not defined there")]
    NonFiniteAcceleration {
        /// Time of the evaluation.
        t: f64,
        /// Position passed to f.
        x: f64,
        /// Velocity passed to f.
        v: f64,
        /// What f returned.
        a: f64,
    },
    /// The solution left the range of f64 (it blew up).
    #[error("the solution stopped being finite at t = {t}; it blows up there")]
    NonFiniteState {
        /// Time at which the state was no longer finite.
        t: f64,
    },
    /// The solver needed more than [`MAX_STEPS_PER_SEGMENT`] steps between two outputs.
    /// (The messages name no option: what can be changed is the calling
    /// command's to say.)
    #[error("the solver needed more than {steps} steps between two outputs and stopped at t = {t}: the outputs are too far apart for the steps the solution needs, or it changes too fast there (it may be blowing up)")]
    StepLimit {
        /// Time reached.
        t: f64,
        /// The step limit.
        steps: u32,
    },
    /// The whole run needed more than [`MAX_TOTAL_STEPS`] steps.
    #[error("the solution needs more than {steps} solver steps in all and stopped at t = {t}: the span asked for is too long for how fast it changes")]
    TotalStepLimit {
        /// Time reached.
        t: f64,
        /// The step budget.
        steps: u32,
    },
    /// The step size shrank below the resolution of t.
    #[error("the step size became too small for t = {t}; the solution is probably singular there")]
    StepSizeUnderflow {
        /// Time reached.
        t: f64,
    },
    /// The solver's stiffness test fired repeatedly.
    #[error("the equation became stiff at t = {t}; an explicit method cannot integrate it efficiently (check the damping and spring constants)")]
    Stiff {
        /// Time reached.
        t: f64,
    },
}

/// Integrates x'' = f(t, x, v) from x(0) = `x0`, x'(0) = `v0` and samples it at
/// t = 0, H, 2H, … with H = `step`, and at `until` last.
///
/// A grid point within 1e-9·H of `until` is dropped in favour of `until` itself, so a span
/// that is a whole number of steps up to rounding (0.3 with H = 0.1) gives no near-duplicate
/// last row. The first row is the initial state exactly, the last has `t == until` exactly.
///
/// The solver is restarted at each output time and stops exactly on it, so every sample is
/// a solver state under full error control rather than an interpolated value; the step size
/// reached in one segment seeds the next, so the restarts cost little.
///
/// # Errors
///
/// Invalid arguments ([`IntegrateError::InvalidUntil`], [`IntegrateError::InvalidStep`],
/// [`IntegrateError::InvalidInitialState`], [`IntegrateError::InvalidTolerances`]), more
/// than [`MAX_ROWS`] rows ([`IntegrateError::TooManyRows`]), and the failures of
/// [`state_at`].
pub fn integrate<F: Fn(f64, f64, f64) -> f64>(
    f: F,
    x0: f64,
    v0: f64,
    until: f64,
    step: f64,
    tol: Tolerances,
) -> Result<Vec<Sample>, IntegrateError> {
    if !(until.is_finite() && until > 0.0) {
        return Err(IntegrateError::InvalidUntil { until });
    }
    if !(step.is_finite() && step > 0.0) {
        return Err(IntegrateError::InvalidStep { step });
    }
    let times = output_grid(until, step)?;
    state_at(f, x0, v0, &times, tol)
}

/// Integrates x'' = f(t, x, v) from x(0) = `x0`, x'(0) = `v0` and returns the state at each
/// of `times`, which must be finite, at least 0 and non-decreasing (a repeated time repeats
/// its sample; t = 0 gives the initial state exactly).
///
/// Used to evaluate a numerical solution at arbitrary points, for example inside a root
/// finder locating maxima. Each call integrates from t = 0, so for many scattered queries
/// pass them all in one sorted slice.
///
/// # Errors
///
/// [`IntegrateError::InvalidInitialState`], [`IntegrateError::InvalidTolerances`],
/// [`IntegrateError::InvalidTime`], [`IntegrateError::TooManyRows`] for more than
/// [`MAX_ROWS`] times; while integrating, [`IntegrateError::NonFiniteAcceleration`] when f
/// returns NaN or ±∞ and the solver cannot step around it,
/// [`IntegrateError::NonFiniteState`] when the state overflows, and the solver's own
/// failures [`IntegrateError::StepLimit`], [`IntegrateError::StepSizeUnderflow`] and
/// [`IntegrateError::Stiff`], each with the time reached.
pub fn state_at<F: Fn(f64, f64, f64) -> f64>(
    f: F,
    x0: f64,
    v0: f64,
    times: &[f64],
    tol: Tolerances,
) -> Result<Vec<Sample>, IntegrateError> {
    if !(x0.is_finite() && v0.is_finite()) {
        return Err(IntegrateError::InvalidInitialState { x0, v0 });
    }
    check_tolerances(tol)?;
    if times.len() > MAX_ROWS {
        return Err(IntegrateError::TooManyRows {
            rows: times.len() as f64,
            max: MAX_ROWS,
        });
    }
    let mut previous = 0.0;
    for (index, &time) in times.iter().enumerate() {
        if !(time.is_finite() && time >= previous) {
            return Err(IntegrateError::InvalidTime { index, time });
        }
        previous = time;
    }

    let bad = Cell::new(None);
    let system = Oscillator { f: &f, bad: &bad };
    // Checking f at the start gives a clear error at once instead of after the solver has
    // shrunk its step hundreds of times trying to avoid the NaN.
    let a0 = f(0.0, x0, v0);
    if !a0.is_finite() {
        return Err(IntegrateError::NonFiniteAcceleration {
            t: 0.0,
            x: x0,
            v: v0,
            a: a0,
        });
    }

    let mut samples = Vec::with_capacity(times.len());
    let mut t = 0.0;
    let mut y = Vector3::new(x0, v0, 0.0);
    // 0 asks ode_solvers to choose the first step itself (Hairer's `hinit`).
    let mut h_guess = 0.0;
    let mut budget = MAX_TOTAL_STEPS;
    for &target in times {
        if target > t {
            let limit = budget.min(MAX_STEPS_PER_SEGMENT);
            let (y_next, h_next, steps) = match advance(&system, t, target, y, h_guess, tol, limit)
            {
                Err(IntegrateError::StepLimit { t, .. }) if limit < MAX_STEPS_PER_SEGMENT => {
                    return Err(IntegrateError::TotalStepLimit {
                        t,
                        steps: MAX_TOTAL_STEPS,
                    })
                }
                other => other?,
            };
            budget = budget.saturating_sub(steps);
            y = y_next;
            h_guess = h_next;
            t = target;
        }
        samples.push(Sample {
            t: target,
            x: y[0],
            v: y[1],
        });
    }
    Ok(samples)
}

/// The output times 0, H, 2H, …, `until` for [`integrate`]; `until` and `step` are already
/// known to be finite and positive.
fn output_grid(until: f64, step: f64) -> Result<Vec<f64>, IntegrateError> {
    // At most ceil(until/H) + 1 rows; the test in f64 also catches until/H = ∞ (a
    // subnormal step) before any allocation.
    let rows = (until / step).ceil() + 1.0;
    if rows.is_nan() || rows > MAX_ROWS as f64 {
        return Err(IntegrateError::TooManyRows {
            rows,
            max: MAX_ROWS,
        });
    }
    // Points closer than this to `until` are rounding artefacts of k·H ≈ until.
    let merge = 1e-9 * step;
    let mut times = Vec::with_capacity(rows as usize);
    times.push(0.0);
    // Each time is k·H from its index, not a running sum, so it carries one rounding
    // instead of k of them; the bound on `rows` bounds this loop.
    let mut k: u32 = 1;
    loop {
        let t = f64::from(k) * step;
        if t >= until - merge {
            break;
        }
        times.push(t);
        k += 1;
    }
    times.push(until);
    Ok(times)
}

/// Rejects tolerances DOP853 cannot honour, following the checks of Hairer's Fortran code.
fn check_tolerances(tol: Tolerances) -> Result<(), IntegrateError> {
    let Tolerances { rtol, atol } = tol;
    if rtol.is_finite() && rtol > 10.0 * f64::EPSILON && atol.is_finite() && atol > 0.0 {
        Ok(())
    } else {
        Err(IntegrateError::InvalidTolerances { rtol, atol })
    }
}

/// Advances the state `y` from `t0` to `t1` with one DOP853 run that ends exactly at `t1`.
/// Returns the new state, a step-size guess for the next segment and the
/// steps taken; at most `max_steps` are.
fn advance<F: Fn(f64, f64, f64) -> f64>(
    system: &Oscillator<'_, F>,
    t0: f64,
    t1: f64,
    y: Vector3<f64>,
    h_guess: f64,
    tol: Tolerances,
    max_steps: u32,
) -> Result<(Vector3<f64>, f64, u32), IntegrateError> {
    system.bad.set(None);
    let span = t1 - t0;
    if span <= TINY_SPAN * t1.abs() {
        return taylor_step(system.f, t0, span, y).map(|state| (state, h_guess, 1));
    }
    // Restart the clock component at the exact segment start, so rounding in τ cannot
    // accumulate over many segments.
    let y = Vector3::new(y[0], y[1], t0);
    // See the module docs: with three components, √(2/3) restores the two-component norm.
    let scale = (2.0f64 / 3.0).sqrt();
    // Hairer's default controller settings (safety 0.9, β = 0, step ratio within
    // [0.333, 6]); the maximum step is the segment itself. Sparse output records only
    // the accepted steps, of which we keep the last, which is at t1.
    let mut solver = Dop853::from_param(
        system.clone(),
        t0,
        t1,
        span,
        y,
        tol.rtol * scale,
        tol.atol * scale,
        0.9,
        0.0,
        0.333,
        6.0,
        span,
        h_guess.min(span),
        max_steps.max(1),
        1000,
        OutputType::Sparse,
    );
    let outcome = solver.integrate();
    // A NaN from f in a rejected trial step is harmless (the solver shrinks the step and
    // avoids it), so it is reported only when the solver then failed.
    let failure = match outcome {
        Ok(stats) => {
            let state = solver.y_out().last().copied();
            return match state {
                Some(state) if state[0].is_finite() && state[1].is_finite() => Ok((
                    state,
                    next_step_guess(solver.x_out(), stats.rejected_steps),
                    stats.accepted_steps + stats.rejected_steps,
                )),
                _ => Err(IntegrateError::NonFiniteState { t: t1 }),
            };
        }
        Err(failure) => failure,
    };
    if let Some((t, x, v, a)) = system.bad.get() {
        return Err(IntegrateError::NonFiniteAcceleration { t, x, v, a });
    }
    Err(match failure {
        IntegrationError::MaxNumStepReached { x, n_step } => IntegrateError::StepLimit {
            t: x,
            steps: n_step,
        },
        IntegrationError::StepSizeUnderflow { x } => IntegrateError::StepSizeUnderflow { t: x },
        IntegrationError::StiffnessDetected { x } => IntegrateError::Stiff { t: x },
    })
}

/// Segments shorter than this multiple of |t| are taken by [`taylor_step`].
///
/// DOP853 reports a step-size underflow for steps below 10ε|t| (Hairer's test), so two
/// output times a few ulps apart would otherwise be an error rather than a question with
/// an obvious answer.
const TINY_SPAN: f64 = 100.0 * f64::EPSILON;

/// Advances over a span of at most ~2e-14·|t| by the second-order Taylor step
/// x + hv + h²a/2, v + ha. The neglected terms are O(h³), below 1e-40·|t|³ relative to the
/// derivatives: far under the integrator's own error.
fn taylor_step<F: Fn(f64, f64, f64) -> f64>(
    f: &F,
    t0: f64,
    span: f64,
    y: Vector3<f64>,
) -> Result<Vector3<f64>, IntegrateError> {
    let (x, v) = (y[0], y[1]);
    let a = f(t0, x, v);
    if !a.is_finite() {
        return Err(IntegrateError::NonFiniteAcceleration { t: t0, x, v, a });
    }
    let x1 = x + span * v + 0.5 * span * span * a;
    let v1 = v + span * a;
    if x1.is_finite() && v1.is_finite() {
        Ok(Vector3::new(x1, v1, t0 + span))
    } else {
        Err(IntegrateError::NonFiniteState { t: t0 + span })
    }
}

/// A first step size for the next segment, from the accepted step times `times` of this
/// one (its start, then the end of each step).
///
/// ode_solvers does not expose the step size its controller proposed last, and restarting
/// every segment from Hairer's initial-step heuristic would cost two extra evaluations and
/// several tiny steps per output row. The largest step taken, excluding the last, which is
/// cut short to land on the output time, is a safe estimate of what the controller will
/// accept; doubling it after a segment without rejections lets the step grow back to the
/// natural size (with output rows closer than the natural step, each row then costs one
/// step). After a rejection the estimate is used as is, so a too-bold guess costs at most
/// one rejected step every other segment.
fn next_step_guess(times: &[f64], rejected_steps: u32) -> f64 {
    let estimate = match times {
        [] | [_] => return 0.0,
        [start, end] => end - start,
        [full @ .., _last] => full
            .windows(2)
            .map(|pair| pair[1] - pair[0])
            .fold(0.0, f64::max),
    };
    if rejected_steps == 0 {
        2.0 * estimate
    } else {
        estimate
    }
}

/// The first-order system (x, v, τ)' = (v, f(τ, x, v), 1) in the form ode_solvers wants.
struct Oscillator<'a, F> {
    f: &'a F,
    /// The last evaluation at which f (or the state handed to it) was not finite, as
    /// (t, x, v, f). ode_solvers' `system` cannot return an error, so it is recorded here.
    bad: &'a Cell<Option<(f64, f64, f64, f64)>>,
}

// A derived Clone would require F: Clone; only references are copied.
impl<F> Clone for Oscillator<'_, F> {
    fn clone(&self) -> Self {
        Oscillator {
            f: self.f,
            bad: self.bad,
        }
    }
}

impl<F: Fn(f64, f64, f64) -> f64> System<f64, Vector3<f64>> for Oscillator<'_, F> {
    fn system(&self, _t: f64, y: &Vector3<f64>, dy: &mut Vector3<f64>) {
        // The solver's own time argument is wrong at one stage (module docs); τ is right.
        let (x, v, t) = (y[0], y[1], y[2]);
        let a = (self.f)(t, x, v);
        if !(a.is_finite() && x.is_finite() && v.is_finite()) {
            self.bad.set(Some((t, x, v, a)));
        }
        dy[0] = v;
        dy[1] = a;
        dy[2] = 1.0;
    }
}
