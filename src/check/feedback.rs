//! What a check says about an answer, as typed values: the verdict, the
//! diagnosed mistake, the checks and their findings. Words are written in
//! `render/prose/feedback.rs`, under a [`FeedbackPolicy`].
//!
//! A value of the reference (the expected x(0), the right frequency, C2) is
//! wrapped in [`Secret`]: the `hint` policy names a mistake without it, the
//! `full` policy shows it. A student's own values and the problem's givens
//! are plain.

use crate::ode::Regime;
use crate::symbolic::budget::Complexity;
use crate::syntax::{ParseError, Warning};

/// How much feedback a student sees.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, PartialOrd, Ord, Hash, serde::Serialize)]
#[serde(rename_all = "snake_case")]
pub enum FeedbackPolicy {
    /// Only right or wrong (and why an answer could not be read).
    Verdict,
    /// The mistake named (damping ignored, wrong frequency, x'(0) wrong, off
    /// by a factor) without the reference's values: the default.
    #[default]
    Hint,
    /// Everything, the reference's values included (for after the due date).
    Full,
}

impl FeedbackPolicy {
    /// Reads `verdict`, `hint` or `full`.
    pub fn parse(text: &str) -> Option<FeedbackPolicy> {
        match text.trim().to_ascii_lowercase().as_str() {
            "verdict" => Some(FeedbackPolicy::Verdict),
            "hint" => Some(FeedbackPolicy::Hint),
            "full" => Some(FeedbackPolicy::Full),
            _ => None,
        }
    }

    /// The name in files and on the command line.
    pub fn name(self) -> &'static str {
        match self {
            FeedbackPolicy::Verdict => "verdict",
            FeedbackPolicy::Hint => "hint",
            FeedbackPolicy::Full => "full",
        }
    }

    /// Whether the reference's values may be shown.
    pub fn shows_values(self) -> bool {
        self == FeedbackPolicy::Full
    }
}

/// A value of the reference solution, shown only under
/// [`FeedbackPolicy::Full`].
#[derive(Clone, Copy, Debug, PartialEq, serde::Serialize)]
pub struct Secret<T>(pub T);

/// A value of the answer against the reference's.
#[derive(Clone, Copy, Debug, PartialEq, serde::Serialize)]
pub struct Compared {
    /// The answer's value.
    pub yours: f64,
    /// The reference's value.
    pub expected: Secret<f64>,
}

/// Drawn values of the part's symbols at which something was found
/// (`m = 2.5, k = 40`).
pub type Values = Vec<(String, f64)>;

/// A common mistake, recognised because the answer equals the wrong
/// solution the mistake produces.
#[derive(Clone, Debug, PartialEq, serde::Serialize)]
#[serde(tag = "kind", rename_all = "snake_case")]
pub enum Mistake {
    /// The damping term c x' left out: the undamped motion at a = √(k/m).
    DampingIgnored {
        /// a = √(k/m).
        natural: Secret<f64>,
        /// b = c/(2m), the decay rate the answer lacks.
        decay: Secret<f64>,
        /// What the damped motion does instead.
        regime: Regime,
        /// α, when the damped motion oscillates.
        damped: Option<Secret<f64>>,
    },
    /// The initial velocity left out of the constants.
    VelocityIgnored {
        /// x'(0), a given of the problem.
        v0: f64,
    },
    /// Oscillating at the natural frequency a instead of the damped α.
    NaturalFrequency {
        /// a.
        used: Secret<f64>,
        /// α.
        right: Secret<f64>,
    },
    /// The decay e^{−2bt} (c/m in the exponent) instead of e^{−bt}.
    FullRateExponent {
        /// b.
        right: Secret<f64>,
        /// The regime (the double root is named when critically damped).
        regime: Regime,
    },
    /// The sine term's sign (the phase) flipped.
    PhaseSign {
        /// C2.
        c2: Secret<f64>,
    },
    /// The sine term left out.
    SineMissing {
        /// x'(0), a given.
        v0: f64,
        /// C2.
        c2: Secret<f64>,
    },
    /// The two exponentials' coefficients swapped.
    CoefficientsSwapped {
        /// C1.
        c1: Secret<f64>,
        /// s1.
        s1: Secret<f64>,
        /// C2.
        c2: Secret<f64>,
        /// s2.
        s2: Secret<f64>,
    },
    /// The critically damped formula used for an overdamped system.
    CriticalFormula,
    /// The equation not divided by m: x'' + c x' + k x = 0 solved.
    MassIgnored {
        /// m, a given.
        m: f64,
    },
    /// The answer is a constant multiple of the solution.
    ConstantFactor {
        /// The factor.
        factor: f64,
    },
    /// The answer is the solution with the wrong sign.
    WrongSign,
}

impl Mistake {
    /// The mistake's name, for counting mistakes across a class
    /// (`damping_ignored`).
    pub fn kind(&self) -> &'static str {
        match self {
            Mistake::DampingIgnored { .. } => "damping_ignored",
            Mistake::VelocityIgnored { .. } => "velocity_ignored",
            Mistake::NaturalFrequency { .. } => "natural_frequency",
            Mistake::FullRateExponent { .. } => "full_rate_exponent",
            Mistake::PhaseSign { .. } => "phase_sign",
            Mistake::SineMissing { .. } => "sine_missing",
            Mistake::CoefficientsSwapped { .. } => "coefficients_swapped",
            Mistake::CriticalFormula => "critical_formula",
            Mistake::MassIgnored { .. } => "mass_ignored",
            Mistake::ConstantFactor { .. } => "constant_factor",
            Mistake::WrongSign => "wrong_sign",
        }
    }
}

/// What a number answer's error suggests.
#[derive(Clone, Copy, Debug, PartialEq, Eq, serde::Serialize)]
#[serde(rename_all = "snake_case")]
pub enum NumberHint {
    /// Off by a factor of 100 or 1000.
    Units,
    /// The sign is wrong.
    Sign,
    /// Off by 60 or 3600.
    TimeUnits,
    /// Degrees where radians were asked for.
    Degrees,
}

/// The two forms of the section's equation.
#[derive(Clone, Copy, Debug, PartialEq, Eq, serde::Serialize)]
#[serde(rename_all = "snake_case")]
pub enum EquationForm {
    /// In the roots' letter: `s² + 2bs + a² = 0` (8.5.31).
    Characteristic,
    /// In the unknown and its derivatives: `x'' + 2bx' + a²x = 0` (8.5.30).
    Differential,
}

/// One thing a check tells the student.
#[derive(Clone, Debug, PartialEq, serde::Serialize)]
#[serde(tag = "kind", rename_all = "snake_case")]
pub enum Feedback {
    /// The answer is right.
    Correct,
    /// The answer is a right general solution.
    CorrectGeneral,
    /// The answer is wrong (what `verdict` says in place of the details).
    Wrong,
    /// Nothing was typed.
    Empty,
    /// The answer could not be read.
    Unreadable {
        /// The answer as typed (for the caret).
        source: String,
        /// Why.
        #[serde(skip)]
        error: ParseError,
        /// The error's message.
        message: String,
    },
    /// A reading that may not be what was meant (`1/2t` as (1/2)·t).
    Warning {
        /// The warning.
        #[serde(skip)]
        warning: Warning,
        /// Its message.
        message: String,
    },
    /// The answer is NaN, infinite, or too large for a double where the
    /// motion is finite.
    Undefined {
        /// Where.
        at: f64,
        /// NaN (else infinite, or too large to evaluate).
        nan: bool,
        /// log10 of the answer's size there when it is a finite number too
        /// large for a double (`e^(t²)` at t = 30), not a true infinity.
        #[serde(skip_serializing_if = "Option::is_none")]
        too_large: Option<f64>,
        /// The drawn values, if any.
        values: Values,
    },
    /// A recognised mistake.
    Mistake {
        /// Which.
        mistake: Mistake,
        /// The drawn values it was found with, if any.
        values: Values,
    },
    /// Not the solution, with what is off.
    NotTheSolution {
        /// The drawn values, if any.
        values: Values,
        /// x(0), when wrong.
        position: Option<Compared>,
        /// x'(0), when wrong.
        velocity: Option<Compared>,
        /// Whether the answer fails the differential equation.
        equation_fails: bool,
        /// The unknown's name.
        dependent: String,
    },
    /// The answer starts right and satisfies the equation to the tolerance
    /// but drifts away from the solution over time: a number in it is a
    /// little off, or rounded too far (`0.0873*cos(2.919*t)` for a frequency
    /// of 2.91920…, whose phase is off by 0.4% of a radian after ten
    /// periods); [`Feedback::RoundedConstants`] or [`Feedback::SlightlyOff`]
    /// follows and says which.
    Drifts {
        /// The first sampled time at which it is off by more than the
        /// tolerance.
        from: f64,
        /// The drawn values, if any.
        values: Values,
    },
    /// The answer solves the equation: fix the constants from the initial
    /// values.
    FixConstants,
    /// The answer is right to the digits it was typed with: values within
    /// half a unit of each decimal's last digit make it pass every check,
    /// but the decimals as typed are too coarse for the tolerance
    /// (`0.810 e^(-t) - 0.476 e^(-2t)` for 17/21 e^(−t) − 10/21 e^(−2t)).
    RoundedConstants {
        /// The fewest significant digits among its decimals.
        digits: usize,
        /// The fewest significant digits that meet the tolerance, when
        /// found.
        needed: Option<usize>,
    },
    /// An answer that drifts away from the solution (see
    /// [`Feedback::Drifts`]) that no rounding of its decimals explains: a
    /// number in it is off.
    SlightlyOff {
        /// Whether its decimals were checked and no values they stand for
        /// make it right (`false`: not looked at, so it may be rounded too
        /// far as well).
        checked: bool,
    },
    /// The answer is x = 0, which solves the equation but is the motion only
    /// when the mass starts at rest at equilibrium.
    ZeroMotion,
    /// The initial values are right but the curve is not: its exponents,
    /// its frequency or a term of another form.
    CheckRoots,
    /// A formula that is a constant multiple of the right one.
    FormulaFactor {
        /// The factor.
        factor: f64,
    },
    /// A formula that differs at a point.
    FormulaDiffers {
        /// The point.
        at: Values,
        /// The answer's value.
        yours: f64,
        /// The reference's.
        expected: Secret<f64>,
    },
    /// A number answer that is not a finite real number.
    NotFinite {
        /// How it was read.
        interpreted: String,
    },
    /// A number off by more than the tolerance.
    NumberOff {
        /// The value.
        value: f64,
        /// The relative error.
        error: f64,
        /// The relative tolerance.
        allowed: f64,
        /// What the error suggests.
        hint: Option<NumberHint>,
        /// The number as typed, with its unit, when `value` is it converted
        /// to the part's unit (`1.96 hours`), and that unit (`min`).
        #[serde(skip_serializing_if = "Option::is_none")]
        converted: Option<(String, String)>,
    },
    /// A right number given without its unit.
    UnitNote {
        /// The unit.
        unit: String,
    },
    /// A number followed by another unit than the part's.
    OtherUnit {
        /// The number.
        value: f64,
        /// The unit as written.
        written: String,
        /// The part's unit (none: a bare number is asked for).
        wanted: Option<String>,
        /// Whether the number itself is right.
        number_right: bool,
    },
    /// A number followed by a word that is not a unit of the table (`3.0277 fortnights`):
    /// wrong, and the feedback names the word and the units the part could be given in,
    /// never whether the number is right (nothing says what the word means).
    UnknownUnit {
        /// The unit as written (`m/sec/furlong`).
        written: String,
        /// The word that is not a unit (`furlong`).
        word: String,
        /// A known unit it may be a typo of.
        suggestion: Option<String>,
        /// The part's unit (none: a bare number is asked for).
        wanted: Option<String>,
        /// The dimension of the part's unit, when it has one.
        dimension: Option<crate::check::units::Dimension>,
        /// The table's units of that dimension (`s, ms, µs, min, h, day`); empty when it
        /// has no single unit of it (an acceleration).
        spellings: Vec<String>,
    },
    /// A number too large for any measurement (`1e400 s`, `10^10^10`): it overflows a
    /// floating-point number.
    TooLarge {
        /// How it was read, abbreviated.
        interpreted: String,
    },
    /// How to type a number with a unit.
    TypeANumber {
        /// The unit.
        unit: String,
    },
    /// A regime named among other words (`Underdamped, since c^2 < 4mk`),
    /// read as that regime.
    RegimeAmongWords {
        /// The regime read.
        read: Regime,
    },
    /// Text that is not a regime name.
    NotARegime {
        /// As typed.
        typed: String,
        /// A regime it is a misspelling of.
        suggestion: Option<Regime>,
    },
    /// The wrong regime.
    WrongRegime {
        /// The regime given.
        given: Regime,
        /// c² and 4mk of the part, as text.
        sides: Option<Secret<(String, String)>>,
    },
    /// A regime name accepted because decimal input sits on the boundary.
    BoundaryAccepted {
        /// The name given.
        given: Regime,
        /// The decided regime.
        decided: Regime,
    },
    /// A general solution that does not solve the equation.
    NotAGeneralSolution {
        /// The characteristic roots, as (re, |im|).
        roots: Secret<Vec<(f64, f64)>>,
    },
    /// A general solution written with the imaginary unit (complex
    /// exponentials), where the real form is asked for.
    ComplexGeneral,
    /// A general solution with fewer than two arbitrary constants.
    TooFewConstants {
        /// How many it has.
        found: usize,
        /// Names the answer used that are numbers of the exercise (its letters:
        /// `m`, or a drawn `b`), which are not arbitrary constants there.
        letters: Vec<String>,
    },
    /// A general solution that solves the equation but whose terms are
    /// multiples of one another, so that its constants do not reach every
    /// initial state.
    DependentTerms {
        /// The form of the equation's roots (what an independent pair looks
        /// like: cos and sin, two exponentials, e^(st) and t·e^(st)); `None`
        /// when undecided.
        regime: Option<Regime>,
        /// The characteristic roots, as (re, |im|).
        roots: Secret<Vec<(f64, f64)>>,
    },
    /// A general solution that solves the equation, with constants that
    /// enter it nonlinearly (`C1²·e^(−t) + C2·e^(−2t)`), for which a search
    /// found no values of the constants that give one initial state: the
    /// constants do not reach every x(0), x'(0).
    Unreachable {
        /// The arbitrary constants.
        constants: Vec<String>,
        /// The unknown's name.
        dependent: String,
        /// The initial state missed: x(0) and x'(0). The searched states are
        /// the same for every answer to the equation, none of them the
        /// reference's: no secret.
        missed: (f64, f64),
        /// The constants that enter only through one function whose values
        /// are restricted (C1 only as C1², never negative), when there are.
        restricted: Vec<Restriction>,
    },
    /// A term of a general solution that does not solve the equation on its
    /// own, found by drawing its constant alone (the others 0).
    FailingTerm {
        /// The term's constant.
        constant: String,
        /// The term as the answer has it (ASCII), when it is a term of a sum
        /// with no other constant.
        term: Option<String>,
    },
    /// A comma between digits read as a decimal point (`2,15 s`, or `2,152 s`
    /// where 2152 s is wrong and 2.152 s right), as where the comma is the
    /// decimal separator.
    DecimalComma {
        /// The number as typed.
        typed: String,
        /// As read.
        read: String,
    },
    /// A number off by more than the tolerance that is the answer rounded to
    /// the significant digits it has (`1.55 s` for 1.5547 s where 0.1% is
    /// allowed): rounded too far, or too early.
    RoundedTooFar {
        /// Its significant digits.
        digits: usize,
        /// The fewest that meet the tolerance.
        needed: usize,
    },
    /// A number typed under another name than the asked quantity's (`w = 4`
    /// where ω is asked): read anyway, with a warning.
    QuantityName {
        /// The name typed.
        typed: String,
        /// The asked quantity's name.
        asked: String,
    },
    /// A right number in another unit of the same dimension, converted to the
    /// part's (`5059 s` is 84.3167 min).
    Converted {
        /// The number as typed.
        value: f64,
        /// Its unit as typed.
        written: String,
        /// The number in the part's unit.
        converted: f64,
        /// The part's unit.
        unit: String,
    },
    /// A number given without the unit the part requires
    /// (`missing_unit = "reject"`).
    UnitMissing {
        /// The part's unit.
        unit: String,
    },
    /// A unit of another dimension than the part's (a length for a time).
    WrongDimension {
        /// The number as typed.
        value: f64,
        /// Its unit as typed.
        written: String,
        /// The dimension given.
        given: crate::check::units::Dimension,
        /// The dimension asked for.
        wanted: crate::check::units::Dimension,
        /// The part's unit.
        unit: String,
        /// Whether the number would be right in the part's unit.
        number_right: bool,
    },
    /// A double root given once: right, and noted.
    DoubleRootOnce,
    /// Only one of a pair of complex conjugate roots (or the same complex
    /// root twice).
    MissingConjugate {
        /// The root given, (re, im).
        given: (f64, f64),
    },
    /// The roots with their signs flipped (s instead of −s: the roots of
    /// s² − 2bs + a² = 0).
    RootsSignSlip,
    /// The real part right but the imaginary part's sign or size wrong, or the
    /// reverse: which part of −b ± √(b² − a²) is off.
    RootsPartOff {
        /// Whether the real parts (−b) are right.
        real_right: bool,
    },
    /// An item of a list of roots with more than one `±` (`1 ± 2 ± 3`), which
    /// stands for no pair of roots.
    RootsPlusMinusTwice {
        /// The item, abbreviated.
        item: String,
    },
    /// Not as many roots as a second-order equation has.
    RootsCount {
        /// How many were given.
        given: usize,
    },
    /// Roots that are not the characteristic roots.
    RootsWrong {
        /// How many of the given roots are right.
        right: usize,
        /// The roots, (re, im).
        expected: Secret<Vec<(f64, f64)>>,
    },
    /// An item of a roots list that is not a number.
    RootNotANumber {
        /// The item as typed.
        item: String,
    },
    /// An answer with no `=` (or more than one) where an equation is asked.
    NotAnEquation,
    /// An equation that is not the asked one up to a nonzero factor.
    EquationNotEquivalent {
        /// The asked equation (Unicode).
        expected: Secret<String>,
    },
    /// An equation that holds for every value (`0 = 0`, or both sides the
    /// same).
    EquationTrivial,
    /// The asked equation in its other form: the differential equation
    /// (`4x'' + 24x' + 19x = 0`) where its characteristic equation is asked,
    /// or the characteristic equation where the differential equation is.
    EquationOtherForm {
        /// The form the question asks for.
        asked: EquationForm,
    },
    /// An equation written in another letter than the asked one's (`r` for
    /// `s`), read with the letters matched.
    EquationVariable {
        /// The letter typed.
        yours: String,
        /// The letter of the asked equation.
        expected: String,
    },
    /// The student's own drawn values, shown with the feedback under the
    /// `full` policy.
    DrawnValues {
        /// (name, value) in draw order, values as exact text.
        values: Vec<(String, String)>,
    },
    /// The answer is too complex to check within the work budget (see
    /// [`crate::symbolic::budget`]).
    TooComplex {
        /// Why.
        reason: Complexity,
    },
    /// The student submitted nothing for this part.
    NotSubmitted,
    /// A row of the submissions that could not be graded, and why.
    RowError {
        /// Why.
        reason: String,
    },
    /// The answer is the solution up to sign (|x(t)|, −|x(t)|, sqrt(x(t)²)):
    /// right in size, of the wrong sign on some stretches, with corners at
    /// the solution's zeros.
    SignFlips {
        /// The first sampled time it is off.
        from: f64,
        /// The drawn values, if any.
        values: Values,
    },
    /// The equation is nonlinear (the pendulum's sin x): the answer was
    /// checked against its linearisation near 0, (8.5.12).
    Linearised {
        /// x(0), when it is a number far enough from 0 (|x(0)| ≥ 0.5) that
        /// the linearisation is no longer close to the motion.
        large_start: Option<f64>,
    },
    /// The student answered this part again later: the last such answer,
    /// on submissions line `line`, counts instead of this one.
    Replaced {
        /// The line of the answer that counts.
        line: usize,
    },
    /// This later answer to the part could not be read (or was empty), so
    /// it is no attempt and replaces nothing: the answer on submissions line
    /// `line` counts instead.
    NotCounted {
        /// The line of the answer that counts.
        line: usize,
    },
}

/// A constant of a general solution that enters it only through one
/// function of itself whose values are restricted: `C1^2` (never negative),
/// `exp(C1)` (always positive), `sin(C1)` (between −1 and 1).
#[derive(Clone, Debug, PartialEq, serde::Serialize)]
pub struct Restriction {
    /// The constant.
    pub constant: String,
    /// The function of it, as the answer has it (ASCII: `C1^2`, `exp(C1)`).
    pub form: String,
    /// The values the function takes.
    pub range: Range,
}

/// The values a function of a constant takes (see [`Restriction`]).
#[derive(Clone, Copy, Debug, PartialEq, Eq, serde::Serialize)]
#[serde(rename_all = "snake_case")]
pub enum Range {
    /// Never negative: an even power, an absolute value.
    NonNegative,
    /// Always positive: an exponential, a negative even power.
    Positive,
    /// Never below 1: cosh.
    AtLeastOne,
    /// Between −1 and 1: sin, cos, tanh.
    UnitInterval,
    /// Between −π/2 and π/2: atan.
    HalfPi,
}

/// What an independent check looked at.
#[derive(Clone, Debug, PartialEq, Eq, serde::Serialize)]
#[serde(tag = "kind", rename_all = "snake_case")]
pub enum CheckKind {
    /// The answer reads.
    Parses,
    /// x(0).
    Position {
        /// The unknown's name.
        dependent: String,
    },
    /// x'(0).
    Velocity {
        /// The unknown's name.
        dependent: String,
    },
    /// The differential equation's residual: of its linearisation near 0
    /// when `linearised` (a nonlinear equation, the pendulum's sin x, is
    /// checked against its small-angle form, (8.5.12)).
    Equation {
        /// Whether the equation was linearised.
        linearised: bool,
    },
    /// Agreement with the reference at every point.
    Matches,
    /// A general solution's arbitrary constants.
    Constants,
    /// A general solution's constants reach every initial state.
    General,
    /// A number's value.
    Value,
    /// A number's unit.
    Unit,
    /// A regime.
    Regime,
    /// The answer is within the limits of what can be checked.
    Complexity,
}

impl CheckKind {
    /// The check's name in reports: `parses`, `x(0)`, `x'(0)`, `ode` (`ode
    /// (linearised near 0)` for a linearised equation), `matches`,
    /// `constants`, `general`, `value`, `unit`, `regime`.
    pub fn name(&self) -> String {
        match self {
            CheckKind::Parses => "parses".to_string(),
            CheckKind::Position { dependent } => format!("{dependent}(0)"),
            CheckKind::Velocity { dependent } => format!("{dependent}'(0)"),
            CheckKind::Equation { linearised: false } => "ode".to_string(),
            CheckKind::Equation { linearised: true } => "ode (linearised near 0)".to_string(),
            CheckKind::Matches => "matches".to_string(),
            CheckKind::Constants => "constants".to_string(),
            CheckKind::General => "general".to_string(),
            CheckKind::Value => "value".to_string(),
            CheckKind::Unit => "unit".to_string(),
            CheckKind::Regime => "regime".to_string(),
            CheckKind::Complexity => "complexity".to_string(),
        }
    }
}

/// What a check found.
#[derive(Clone, Debug, PartialEq, serde::Serialize)]
#[serde(tag = "kind", rename_all = "snake_case")]
pub enum Finding {
    /// How the answer was read.
    ReadAs {
        /// The reading (ASCII).
        reading: String,
    },
    /// Why the answer does not read.
    Unreadable {
        /// The message.
        message: String,
    },
    /// Why the answer is too complex to check.
    TooComplex {
        /// Why.
        reason: Complexity,
    },
    /// The answer's value against the reference's.
    Compared(Compared),
    /// The equation's largest relative residual (and where, when it fails).
    Residual {
        /// The largest relative residual.
        relative: f64,
        /// Where, when it fails.
        at: Option<f64>,
        /// Whether it is the section's m x'' + c x' + k x residual for a
        /// general solution.
        general: bool,
    },
    /// Agreement at every point.
    Agrees {
        /// How many points.
        points: usize,
        /// The largest error relative to the motion's size.
        error: f64,
    },
    /// The largest disagreement.
    Differs {
        /// Where.
        at: f64,
        /// The drawn values, if any.
        values: Values,
        /// The answer's value there.
        yours: f64,
        /// The reference's.
        expected: Secret<f64>,
        /// The motion's size.
        scale: f64,
    },
    /// A formula's largest relative error at its points.
    FormulaError {
        /// The error.
        error: f64,
        /// How many points.
        points: usize,
    },
    /// The arbitrary constants found.
    Constants {
        /// Their names.
        names: Vec<String>,
    },
    /// Whether the constants reach every initial state.
    Reach {
        /// Whether they do.
        reached: bool,
        /// How many initial states were searched for, when the answer is not
        /// affine in its constants and so was searched (see
        /// `check::general`); `None` when the rank decided alone.
        #[serde(skip_serializing_if = "Option::is_none")]
        tried: Option<usize>,
        /// The initial state (x(0), x'(0)) no values of the constants were
        /// found for, when the search missed one.
        #[serde(skip_serializing_if = "Option::is_none")]
        missed: Option<(f64, f64)>,
    },
    /// A number's relative error.
    RelativeError {
        /// The error.
        error: f64,
    },
    /// The unit expected (none: a bare number).
    ExpectedUnit {
        /// The unit.
        unit: Option<String>,
    },
    /// A number read with a unit.
    ReadWithUnit {
        /// The number.
        value: f64,
        /// The unit.
        unit: String,
    },
    /// A text that names no regime.
    NotARegimeName,
    /// How many of the characteristic roots an answer matched.
    RootsMatched {
        /// Matched.
        matched: usize,
        /// Of how many.
        of: usize,
    },
    /// How far an equation is from a multiple of the asked one: the largest
    /// relative residual at the sampled points.
    Proportional {
        /// The residual.
        residual: f64,
    },
    /// The regime expected.
    ExpectedRegime {
        /// The regime.
        expected: Secret<Regime>,
    },
}

/// One independent check and whether it passed.
#[derive(Clone, Debug, PartialEq, serde::Serialize)]
pub struct Check {
    /// What was checked.
    pub kind: CheckKind,
    /// Whether it passed.
    pub passed: bool,
    /// What was found.
    pub finding: Finding,
}
