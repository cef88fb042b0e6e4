//! Feedback on answers in English, under a [`FeedbackPolicy`]:
//!
//! - `verdict`: right or wrong, and why an answer could not be read;
//! - `hint` (the default): the mistake named, without the reference's values
//!   (every [`Secret`] is left out);
//! - `full`: the same with the values.
//!
//! The words follow the section's notation: b = c/(2m), a² = k/m,
//! α = √(a² − b²), roots −b ± iα.

use crate::check::feedback::{
    Check, CheckKind, Compared, EquationForm, Feedback, FeedbackPolicy, Finding, Mistake,
    NumberHint, Range, Restriction, Secret, Values,
};
use crate::ode::Regime;
use crate::render::markup::Markup;

/// A double for feedback: 6 significant digits. The values shown are
/// evaluated in doubles, so ±∞ is a value too large for one (an overflowing
/// exponential) as often as a pole: it reads "too large to evaluate", never
/// "inf", which would call a finite value infinite.
pub fn short(v: f64) -> String {
    if v == 0.0 {
        return "0".to_string();
    }
    if v.is_infinite() {
        return if v > 0.0 {
            "too large to evaluate"
        } else {
            "too large (negative) to evaluate"
        }
        .to_string();
    }
    if v.is_nan() {
        return "undefined (NaN)".to_string();
    }
    let a = v.abs();
    if (1e-4..1e6).contains(&a) {
        let digits = (5 - a.log10().floor() as i32).max(0) as usize;
        let s = format!("{v:.digits$}");
        if s.contains('.') {
            s.trim_end_matches('0').trim_end_matches('.').to_string()
        } else {
            s
        }
    } else {
        format!("{v:.5e}")
    }
}

/// An error size: rounding-level values (below 1e-12) read `< 1e-12`, so
/// reports do not change with the last bits of a double.
pub fn error_size(v: f64) -> String {
    if v < 1e-12 {
        "< 1e-12".to_string()
    } else {
        short(v)
    }
}

/// `e^(−bt)` as a student writes it: `e^(−t)` for b = 1, `e^(−0.25t)`
/// otherwise (never `e^(−1t)`).
fn decay(b: f64) -> String {
    if (b - 1.0).abs() < 1e-12 {
        "e^(−t)".to_string()
    } else {
        format!("e^(−{}t)", short(b))
    }
}

/// ` ≈ value` under `full`, nothing otherwise.
fn about(policy: FeedbackPolicy, v: Secret<f64>) -> String {
    if policy.shows_values() {
        format!(" ≈ {}", short(v.0))
    } else {
        String::new()
    }
}

/// ` = value` under `full`, nothing otherwise.
fn equal(policy: FeedbackPolicy, text: String) -> String {
    if policy.shows_values() {
        format!(" = {text}")
    } else {
        String::new()
    }
}

/// ` (with m = 2.5, k = 40)` for drawn values, or nothing.
fn with_values(values: &Values, word: &str) -> String {
    if values.is_empty() {
        return String::new();
    }
    let listed: Vec<String> = values
        .iter()
        .map(|(n, v)| format!("{n} = {}", short(*v)))
        .collect();
    format!(" ({word} {})", listed.join(", "))
}

/// The feedback lines of an outcome under `policy`: under `verdict` only
/// whether it is right (and why it could not be read); otherwise every item
/// the policy shows.
pub fn lines(feedback: &[Feedback], correct: bool, policy: FeedbackPolicy) -> Vec<Markup> {
    if policy == FeedbackPolicy::Verdict {
        let mut out = Vec::new();
        for f in feedback {
            if matches!(
                f,
                Feedback::Unreadable { .. }
                    | Feedback::TooComplex { .. }
                    | Feedback::Empty
                    | Feedback::NotSubmitted
                    | Feedback::RowError { .. }
                    | Feedback::Replaced { .. }
                    | Feedback::NotCounted { .. }
                    | Feedback::Linearised { .. }
            ) {
                out.extend(item(f, policy));
            }
        }
        // A replaced answer still gets its verdict: only a row that was
        // never checked has nothing more to say.
        let checked = feedback.iter().all(|f| {
            !matches!(
                f,
                Feedback::Unreadable { .. }
                    | Feedback::TooComplex { .. }
                    | Feedback::Empty
                    | Feedback::NotSubmitted
                    | Feedback::RowError { .. }
            )
        });
        if checked {
            out.push(Markup::words(if correct {
                "correct"
            } else {
                "not correct"
            }));
        }
        return out;
    }
    feedback.iter().filter_map(|f| item(f, policy)).collect()
}

/// One feedback item under `policy` (`None` when the policy hides it).
pub fn item(f: &Feedback, policy: FeedbackPolicy) -> Option<Markup> {
    let full = policy.shows_values();
    let text = match f {
        Feedback::Correct => "correct".to_string(),
        Feedback::CorrectGeneral => "correct: a general solution".to_string(),
        Feedback::Wrong => "not correct".to_string(),
        Feedback::Empty => "no answer was given".to_string(),
        Feedback::TooComplex { reason } => {
            format!("your answer is too complex to check ({reason}); write it in a simpler form")
        }
        Feedback::NotSubmitted => "no answer was submitted for this part".to_string(),
        Feedback::RowError { reason } => reason.clone(),
        Feedback::Replaced { line } => format!(
            "not counted: your answer to this part on line {line} replaces this one"
        ),
        Feedback::NotCounted { line } => format!(
            "not counted: an answer that cannot be read replaces nothing, so your answer to this part on line {line} counts"
        ),
        Feedback::Unreadable { source, error, .. } => format!(
            "your answer could not be read:\n{}",
            crate::syntax::diagnostic::render(source, error)
        ),
        Feedback::Warning { message, .. } => format!("note: {message}"),
        Feedback::Undefined {
            at,
            nan,
            too_large,
            values,
        } => format!(
            "your answer is {} at t = {}{}, where the motion is finite; look for a division by zero, a square root or logarithm of a negative number, or an overflowing exponential",
            match (nan, too_large) {
                (true, _) => "undefined (NaN)".to_string(),
                (false, Some(log10)) => format!(
                    "too large to evaluate (about {}, beyond the range of a double)",
                    crate::render::eval::power_of_ten(*log10)
                ),
                (false, None) => "infinite".to_string(),
            },
            short(*at),
            with_values(values, "with")
        ),
        Feedback::Mistake { mistake, values } => format!(
            "{}{}",
            mistake_text(mistake, policy),
            with_values(values, "checked with")
        ),
        Feedback::NotTheSolution {
            values,
            position,
            velocity,
            equation_fails,
            dependent,
        } => {
            let mut parts = Vec::new();
            let compared = |what: String, c: &Compared| {
                if full {
                    format!("{what} should be {}, yours is {}", short(c.expected.0), short(c.yours))
                } else {
                    format!("{what} is not right (yours is {})", short(c.yours))
                }
            };
            if let Some(c) = position {
                parts.push(compared(format!("{dependent}(0)"), c));
            }
            if let Some(c) = velocity {
                parts.push(compared(format!("{dependent}'(0)"), c));
            }
            if *equation_fails {
                parts.push("it does not satisfy the differential equation".to_string());
            }
            if parts.is_empty() {
                parts.push("it does not match the solution at every time".to_string());
            }
            format!(
                "not the solution{}: {}",
                with_values(values, "with"),
                parts.join("; ")
            )
        }
        Feedback::ZeroMotion => "x = 0 solves the equation, but it is the motion only of a mass that starts at rest at equilibrium; this one does not: start from the general solution and fix its constants C1, C2 from the initial values".to_string(),
        Feedback::Drifts { from, values } => format!(
            "close, but not the solution{}: it starts right and satisfies the equation to within the tolerance, yet drifts away from the solution from about t = {}",
            with_values(values, "with"),
            short(*from)
        ),
        Feedback::RoundedConstants { digits, needed } => format!(
            "your numbers are right to the digits you typed, but {digits} significant digit{} {} too few for this question's tolerance: {}, or write exact values (fractions, square roots, pi)",
            if *digits == 1 { "" } else { "s" },
            if *digits == 1 { "is" } else { "are" },
            match needed {
                Some(n) => format!("keep at least {n} in each (and round only at the end)"),
                None => "keep more digits (and round only at the end)".to_string(),
            }
        ),
        Feedback::SlightlyOff { checked: true } => "it is off by more than rounding explains (no values the digits you typed stand for make it right): look for a frequency, a decay rate or a term that is slightly off, whose error grows with time".to_string(),
        Feedback::SlightlyOff { checked: false } => "a frequency, a decay rate or a term in it is slightly off, or a number is rounded too far, and the error grows with time: recompute it, keep more digits, or write exact values (fractions, square roots, pi)".to_string(),
        Feedback::FixConstants => "your function solves the equation, so the general solution is right; fix the constants C1, C2 from the initial values".to_string(),
        Feedback::CheckRoots => "the initial values are right; each term must have a form the roots s = −b ± √(b² − a²) of s² + 2bs + a² = 0 give (b = c/(2m), a² = k/m), so look at the exponents and the frequency, and at any term of another form".to_string(),
        Feedback::FormulaFactor { factor } => format!(
            "your formula is {} times the right one everywhere: the dependence on the variables is right, a constant factor is not",
            named_factor(*factor)
        ),
        Feedback::FormulaDiffers { at, yours, expected } => {
            let point: Vec<String> = at.iter().map(|(n, v)| format!("{n} = {}", short(*v))).collect();
            if full {
                format!(
                    "differs at {}: yours {}, expected {}",
                    point.join(", "),
                    short(*yours),
                    short(expected.0)
                )
            } else {
                format!("differs at {}: yours is {}", point.join(", "), short(*yours))
            }
        }
        Feedback::NotFinite { interpreted } => {
            format!("`{interpreted}` is not a finite real number")
        }
        Feedback::NumberOff {
            value,
            error,
            allowed,
            hint,
            converted,
        } => {
            // The number as the student typed it, then in the part's unit.
            let value = match converted {
                Some((typed, unit)) => format!("{typed} ({} {unit})", short(*value)),
                None => short(*value),
            };
            let hint = match hint {
                Some(NumberHint::Units) => " — check the units (a factor of 100 or 1000 is off)",
                Some(NumberHint::Sign) => " — the sign is wrong",
                Some(NumberHint::TimeUnits) => {
                    " — check the time units (seconds, minutes, hours)"
                }
                Some(NumberHint::Degrees) => " — that is the angle in degrees; give it in radians",
                None => "",
            };
            if full {
                format!(
                    "{value} is off by {:.2}% (allowed {}%){hint}",
                    error * 100.0,
                    short(allowed * 100.0)
                )
            } else {
                format!(
                    "{value} is not within {}% of the answer{hint}",
                    short(allowed * 100.0)
                )
            }
        }
        Feedback::UnitNote { unit } => {
            format!("note: the unit is {unit} (you may write it after the number)")
        }
        Feedback::OtherUnit {
            value,
            written,
            wanted,
            number_right,
        } => {
            let wanted = match wanted {
                Some(u) => format!("the unit here is {u}"),
                None => "this answer has no unit; give the number alone".to_string(),
            };
            if *number_right {
                format!("the number {} is right, but {wanted}, not {written}", short(*value))
            } else {
                format!("`{written}` is not the unit of this answer: {wanted}")
            }
        }
        Feedback::UnknownUnit {
            word,
            suggestion,
            wanted,
            dimension,
            spellings,
            ..
        } => {
            let mean = suggestion
                .as_ref()
                .map(|s| format!(" (did you mean `{s}`?)"))
                .unwrap_or_default();
            let known = match (wanted, dimension.and_then(|d| d.name())) {
                (None, _) => "this answer has no unit; give the number alone".to_string(),
                (Some(u), Some(name)) if !spellings.is_empty() => format!(
                    "the units of {name} it knows are {} (the unit here is {u})",
                    spellings.join(", ")
                ),
                (Some(u), _) => format!(
                    "give the answer in {u} (units are written like m/s^2, N/m, km/h or rad/s)"
                ),
            };
            format!("`{word}` is not a unit this program knows{mean}; {known}")
        }
        Feedback::TooLarge { interpreted } => format!(
            "the number is too large to be a measurement (read as `{interpreted}`); check the exponent"
        ),
        Feedback::TypeANumber { unit } => {
            format!("type a number or an expression, optionally followed by the unit {unit}")
        }
        Feedback::RegimeAmongWords { read } => format!(
            "note: read as {} (the one regime your answer names; the other words are not graded)",
            read.words()
        ),
        Feedback::NotARegime { typed, suggestion } => format!(
            "`{typed}` is not a regime{}; answer one of: undamped, underdamped, critically damped, overdamped",
            suggestion
                .map(|s| format!(" (did you mean `{}`?)", s.words()))
                .unwrap_or_default()
        ),
        Feedback::WrongRegime { given, sides } => {
            let here = match sides {
                Some(Secret((c2, mk))) if full => format!(" (here c² = {c2} and 4mk = {mk})"),
                _ => String::new(),
            };
            format!(
                "not {}: compare c² with 4mk{here}: c² > 4mk is overdamped, c² = 4mk critically damped, 0 < c² < 4mk underdamped, and c = 0 undamped",
                given.words()
            )
        }
        Feedback::BoundaryAccepted { given, decided } => format!(
            "note: the numbers sit on the boundary: to the precision of the input the system is {}, and exactly as typed it is {}; both are accepted",
            decided.words(),
            given.words()
        ),
        Feedback::ComplexGeneral => "write the general solution in real form: with complex roots −b ± iα, Euler's formula e^(iαt) = cos(αt) + i·sin(αt) turns C1·e^((−b+iα)t) + C2·e^((−b−iα)t) into e^(−bt)·(C1·cos(αt) + C2·sin(αt)) (8.5.45), with real constants".to_string(),
        Feedback::NotAGeneralSolution { roots } => {
            let listed = if full {
                let shown: Vec<String> = roots
                    .0
                    .iter()
                    .map(|(re, im)| {
                        if *im == 0.0 {
                            short(*re)
                        } else {
                            format!("{} ± {}i", short(*re), short(*im))
                        }
                    })
                    .collect();
                let mut unique: Vec<String> = Vec::new();
                for r in shown {
                    if !unique.contains(&r) {
                        unique.push(r);
                    }
                }
                format!(" (here {})", unique.join(", "))
            } else {
                String::new()
            };
            format!("it does not solve the equation for every value of its constants: the exponents and frequencies come from the roots of s² + 2bs + a² = 0{listed}")
        }
        Feedback::TooFewConstants { found, letters } => {
            let mut text = format!(
                "a general solution of a second-order equation has two arbitrary constants (such as C1 and C2); yours has {found}"
            );
            if !letters.is_empty() {
                let named: Vec<String> = letters.iter().map(|l| format!("`{l}`")).collect();
                text.push_str(&format!(
                    " ({} {} a number of this exercise, not an arbitrary constant: name the constants C1 and C2)",
                    named.join(", "),
                    if letters.len() == 1 { "is" } else { "are" }
                ));
            }
            text
        }
        Feedback::DecimalComma { typed, read } => format!(
            "note: {typed} is read with its comma as a decimal point, {read}; write decimals with a point, since a comma also separates thousands (5,059 is 5059)"
        ),
        Feedback::RoundedTooFar { digits, needed } => format!(
            "your number is the answer rounded to {digits} significant digit{}, too few for this question's tolerance: give at least {needed} (and round only at the end)",
            if *digits == 1 { "" } else { "s" }
        ),
        Feedback::QuantityName { typed, asked } => format!(
            "note: the question asks for {asked}; your answer names it {typed} (read as the same quantity)"
        ),
        Feedback::Converted {
            value,
            written,
            converted,
            unit,
        } => format!(
            "{} is {} {unit}",
            crate::check::units::with_unit(&short(*value), written),
            short(*converted)
        ),
        Feedback::UnitMissing { unit } => format!(
            "give the unit: this answer is a number followed by its unit, such as {unit}"
        ),
        Feedback::WrongDimension {
            value,
            written,
            given,
            wanted,
            unit,
            number_right,
        } => {
            let gave = given
                .name()
                .map(|n| format!("{n} ({written})"))
                .unwrap_or_else(|| format!("a quantity in {written}"));
            // An empty unit: the part asks for a pure number.
            let asks = match wanted.name() {
                Some(n) if unit.is_empty() => format!("{n}, without a unit"),
                Some(n) => format!("{n}, in {unit}"),
                None => format!("a quantity in {unit}"),
            };
            let angular = matches!(
                (given.name(), wanted.name()),
                (Some("an angular frequency"), Some("a frequency"))
                    | (Some("a frequency"), Some("an angular frequency"))
            );
            let mut text = format!("you gave {gave}; the question asks for {asks}");
            if angular {
                text.push_str(" (the frequency f in Hz and the angular frequency ω in rad/s are related by ω = 2πf)");
            }
            // `ms^-1` for metres per second reads as per millisecond.
            let per_millisecond = given.name() == Some("a frequency")
                && wanted.name() == Some("a speed")
                && written.trim_start().starts_with("ms");
            if per_millisecond {
                text.push_str(" (ms is the millisecond, so ms^-1 is per millisecond: write metres per second as m/s or m s^-1, with a space)");
            }
            if *number_right {
                let with = if unit.is_empty() {
                    "without the unit".to_string()
                } else {
                    format!("with the unit {unit}")
                };
                text.push_str(&format!("; the number {} is right, {with}", short(*value)));
            }
            text
        }
        Feedback::DoubleRootOnce => {
            "note: this is a double root: it counts twice, as s1 = s2".to_string()
        }
        Feedback::MissingConjugate { given } => format!(
            "complex roots of a real equation come in conjugate pairs: with {} the other root is its conjugate, {}",
            complex(given.0, given.1),
            complex(given.0, -given.1)
        ),
        Feedback::RootsSignSlip => "the signs are flipped: these are the roots of s² − 2bs + a² = 0; the roots of s² + 2bs + a² = 0 are −b ± √(b² − a²)".to_string(),
        Feedback::RootsPartOff { real_right: true } => "the real part −b = −c/(2m) is right; the imaginary part ±α = ±√(a² − b²) is not".to_string(),
        Feedback::RootsPartOff { real_right: false } => "the imaginary part ±α = ±√(a² − b²) is right; the real part −b = −c/(2m) is not".to_string(),
        Feedback::RootsPlusMinusTwice { item } => format!(
            "`{item}` has more than one ±; one ± stands for a pair of roots (−2 ± √2): write the two roots that way, or as a list"
        ),
        // A list longer than the checker reads is counted only that far.
        Feedback::RootsCount { given } if *given > crate::check::roots::MAX_ITEMS => format!(
            "a second-order equation has two roots (a double root may be given once); you gave more than {}",
            crate::check::roots::MAX_ITEMS
        ),
        Feedback::RootsCount { given } => format!(
            "a second-order equation has two roots (a double root may be given once); you gave {given}"
        ),
        Feedback::RootsWrong { right, expected } => {
            let mut text = match right {
                0 => "these are not the roots of the characteristic equation s² + 2bs + a² = 0".to_string(),
                _ => "one of your roots is right, the other is not".to_string(),
            };
            if full {
                let listed: Vec<String> =
                    expected.0.iter().map(|(re, im)| complex(*re, *im)).collect();
                text.push_str(&format!(" (the roots are {})", listed.join(", ")));
            }
            text
        }
        Feedback::RootNotANumber { item } => format!(
            "`{item}` is not a number; write each root as a number or an expression in numbers, with i for the imaginary unit"
        ),
        Feedback::NotAnEquation => {
            "write an equation, with one `=`, such as s^2 + 4s + 2 = 0".to_string()
        }
        Feedback::EquationNotEquivalent { expected } => {
            if full {
                format!(
                    "not the asked equation, nor a multiple of it: it is {}",
                    expected.0
                )
            } else {
                "not the asked equation, nor a multiple of it: check each coefficient".to_string()
            }
        }
        Feedback::EquationTrivial => {
            "this equation holds for every value, so it says nothing: write the equation the unknown satisfies".to_string()
        }
        Feedback::EquationOtherForm { asked } => match asked {
            EquationForm::Characteristic => "this is the differential equation; the question asks for its characteristic equation: trying x = e^(st) turns x'' into s², x' into s and x into 1".to_string(),
            EquationForm::Differential => "this is the characteristic equation; the question asks for the differential equation itself, in x, x' and x''".to_string(),
        },
        Feedback::EquationVariable { yours, expected } => format!(
            "note: read with {yours} in place of {expected}"
        ),
        Feedback::DrawnValues { values } => {
            if !full {
                return None;
            }
            let listed: Vec<String> = values.iter().map(|(n, v)| format!("{n} = {v}")).collect();
            format!("your numbers: {}", listed.join(", "))
        }
        Feedback::SignFlips { from, values } => format!(
            "not the solution{}: your answer has the solution's size everywhere but the opposite sign on some stretches (from about t = {}), as |x|, −|x| or sqrt(x²) of it would; such a function has corners where the solution crosses 0 and solves the equation only between them: drop the absolute value or the square root of a square",
            with_values(values, "with"),
            short(*from)
        ),
        Feedback::Linearised { large_start } => {
            let mut text = "the equation is nonlinear: your answer was checked against its linearisation near 0 (sin x ≈ x, as in (8.5.12)), whose solution is close to the motion only for small amplitudes".to_string();
            if let Some(x0) = large_start {
                text.push_str(&format!(
                    "; x(0) = {} is not small, so the true motion differs: `oscillate simulate` integrates the equation as typed",
                    short(*x0)
                ));
            }
            text
        }
        Feedback::DependentTerms { regime, roots } => dependent_terms(*regime, roots, full),
        Feedback::Unreachable {
            constants,
            dependent,
            missed,
            restricted,
        } => unreachable(constants, dependent, *missed, restricted),
        Feedback::FailingTerm { constant, term } => match term {
            Some(term) => format!(
                "the term `{term}` does not solve the equation on its own (with the other constants 0): every term of a general solution must"
            ),
            None => format!(
                "with the other constants 0, the part with {constant} does not solve the equation: every term of a general solution must solve it on its own"
            ),
        },
    };
    Some(Markup::words(text))
}

/// The terms of a general solution that solves the equation but whose
/// constants do not reach every initial state: they are multiples of one
/// another. Under `full` the independent pair named is the one of the
/// equation's roots, with its numbers. Under `hint` the three pairs are
/// listed side by side: naming the one that fits would tell the student the
/// regime, which a regime part of the same exercise asks for.
fn dependent_terms(regime: Option<Regime>, roots: &Secret<Vec<(f64, f64)>>, full: bool) -> String {
    let mut text = "your terms are multiples of one another, so the constants do not reach every initial state x(0), x'(0): a general solution is a combination of two independent solutions".to_string();
    if !full {
        text.push_str("; the pair depends on the roots of s² + 2bs + a² = 0: C1·e^(s1·t) + C2·e^(s2·t) for two real roots, C1·e^(st) + C2·t·e^(st) for a double root, e^(−bt)·(C1·cos(αt) + C2·sin(αt)) for complex roots −b ± iα (a cosine and a sine of the same frequency)");
        return text;
    }
    let roots = &roots.0;
    let here = |values: String| {
        if full {
            format!(" (here {values})")
        } else {
            String::new()
        }
    };
    let pair = match (regime, roots.as_slice()) {
        (Some(Regime::Undamped), [(_, im), ..]) => format!(
            "; for the roots ±ia use C1·cos(at) + C2·sin(at), a cosine and a sine of the same frequency{}",
            here(format!("a = {}", short(*im)))
        ),
        (Some(Regime::Underdamped), [(re, im), ..]) => format!(
            "; for the roots −b ± iα use e^(−bt)·(C1·cos(αt) + C2·sin(αt)), a cosine and a sine of the same frequency with the same decay{}",
            here(format!("b = {}, α = {}", short(-re), short(*im)))
        ),
        (Some(Regime::Overdamped), [(s1, _), (s2, _)]) => format!(
            "; for the two real roots s1 and s2 use C1·e^(s1·t) + C2·e^(s2·t), two different exponentials{}",
            here(format!("s1 = {}, s2 = {}", short(*s1), short(*s2)))
        ),
        (Some(Regime::CriticallyDamped), [(s, _), ..]) => format!(
            "; for the double root s use C1·e^(st) + C2·t·e^(st), the exponential and t times it{}",
            here(format!("s = {}", short(*s)))
        ),
        _ => String::new(),
    };
    text.push_str(&pair);
    text
}

/// A general solution whose constants miss an initial state: the state, and
/// the restricted form that explains it when one is known for certain. The
/// same under `hint` and `full`: the state is one of a fixed set, not the
/// reference's, and the forms are the student's own.
fn unreachable(
    constants: &[String],
    dependent: &str,
    (x0, v0): (f64, f64),
    restricted: &[Restriction],
) -> String {
    // A long list of constants says less than their number.
    let which = if constants.len() > 4 {
        format!("its {} constants", constants.len())
    } else {
        constants.join(", ")
    };
    let mut text = format!(
        "your constants do not reach every initial state: no values of {which} were found that give {dependent}(0) = {}, {dependent}'(0) = {}",
        short(x0),
        short(v0)
    );
    if !restricted.is_empty() {
        let why: Vec<String> = restricted
            .iter()
            .map(|r| {
                let range = match r.range {
                    Range::NonNegative => "never negative",
                    Range::Positive => "always positive",
                    Range::AtLeastOne => "never below 1",
                    Range::UnitInterval => "always between −1 and 1",
                    Range::HalfPi => "always between −π/2 and π/2",
                };
                format!(
                    "{} enters only as `{}`, which is {range}",
                    r.constant, r.form
                )
            })
            .collect();
        text.push_str(&format!(" ({})", why.join("; ")));
    }
    text.push_str(
        "; a general solution gives every initial state for some values of its constants, as C1·y1(t) + C2·y2(t) does for two independent solutions y1, y2",
    );
    text
}

/// A complex number as a student writes it: `-0.5 + 1.32288i`, `-2`, `3i`.
fn complex(re: f64, im: f64) -> String {
    if im == 0.0 {
        return short(re);
    }
    let imaginary = if (im.abs() - 1.0).abs() < 1e-12 {
        "i".to_string()
    } else {
        format!("{}i", short(im.abs()))
    };
    if re == 0.0 {
        return if im < 0.0 {
            format!("−{imaginary}")
        } else {
            imaginary
        };
    }
    format!(
        "{} {} {imaginary}",
        short(re),
        if im < 0.0 { "−" } else { "+" }
    )
}

/// −1, 2, 1/2, π, 1/π, 2π, 1/(2π) by name, any other factor as a number.
fn named_factor(factor: f64) -> String {
    use std::f64::consts::{PI, TAU};
    [
        (-1.0, "−1 (the sign is wrong)"),
        (2.0, "2"),
        (0.5, "1/2"),
        (PI, "π"),
        (1.0 / PI, "1/π"),
        (TAU, "2π"),
        (1.0 / TAU, "1/(2π)"),
    ]
    .into_iter()
    .find(|(k, _)| (factor - k).abs() <= 1e-9 * k.abs())
    .map(|(_, name)| name.to_string())
    .unwrap_or_else(|| short(factor))
}

/// A mistake in words.
pub fn mistake_text(m: &Mistake, policy: FeedbackPolicy) -> String {
    let full = policy.shows_values();
    match m {
        Mistake::DampingIgnored {
            natural,
            decay: rate,
            regime,
            damped,
        } => {
            let instead = match regime {
                Regime::Underdamped | Regime::Undamped => format!(
                    "and oscillates at α = √(a² − b²) = √(k/m − c²/(4m²)){}, not at a",
                    damped.map(|d| about(policy, d)).unwrap_or_default()
                ),
                Regime::CriticallyDamped => {
                    "and does not oscillate at all: this system is critically damped".to_string()
                }
                Regime::Overdamped => {
                    "and does not oscillate at all: this system is overdamped".to_string()
                }
            };
            format!(
                "this is the undamped motion x0·cos(at) + (v0/a)·sin(at) with a = √(k/m){}: the damping term c·x' was ignored. With damping the motion decays with the factor e^(−bt) = e^(−ct/(2m)){} {instead}",
                about(policy, *natural),
                equal(policy, decay(rate.0))
            )
        }
        Mistake::VelocityIgnored { v0 } => format!(
            "this is the motion released from rest; x'(0) = {} was left out of the constants",
            short(*v0)
        ),
        Mistake::NaturalFrequency { used, right } => format!(
            "your answer oscillates at the natural frequency a = √(k/m){}; damped motion oscillates at α = √(a² − b²) = √(k/m − c²/(4m²)){}",
            about(policy, *used),
            about(policy, *right)
        ),
        Mistake::FullRateExponent { right, regime } => {
            let (fast, slow) = (decay(2.0 * right.0), decay(right.0));
            let values = if full {
                format!(" = {slow}, not e^(−ct/m) = {fast}")
            } else {
                ", not e^(−ct/m)".to_string()
            };
            match regime {
                Regime::CriticallyDamped => format!(
                    "the exponent decays twice as fast as it should: the double root is −b = −c/(2m){}, so the factor is e^(−bt) = e^(−ct/(2m)){values}",
                    if full { format!(" = −{}", short(right.0)) } else { String::new() }
                ),
                _ => format!(
                    "the exponent decays twice as fast as it should: the factor is e^(−bt) = e^(−ct/(2m)){values} (the roots are −b ± iα)"
                ),
            }
        }
        Mistake::PhaseSign { c2 } => format!(
            "the sine term (the phase) has the wrong sign: C2 = (v0 + b·x0)/α{} here, and in the amplitude–phase form the argument is αt − θ, not αt + θ",
            about(policy, *c2)
        ),
        Mistake::SineMissing { v0, c2 } => format!(
            "the sine term is missing: x'(0) = {} needs C2·sin(αt) with C2 = (v0 + b·x0)/α{}",
            short(*v0),
            about(policy, *c2)
        ),
        Mistake::CoefficientsSwapped { c1, s1, c2, s2 } => {
            if full {
                format!(
                    "the two exponentials' coefficients are swapped: C1 = (x0·s2 − v0)/(s2 − s1) ≈ {} goes with e^(s1·t), s1 ≈ {}, and C2 ≈ {} with e^(s2·t), s2 ≈ {}",
                    short(c1.0),
                    short(s1.0),
                    short(c2.0),
                    short(s2.0)
                )
            } else {
                "the two exponentials' coefficients are swapped: C1 = (x0·s2 − v0)/(s2 − s1) goes with e^(s1·t) and C2 = (v0 − x0·s1)/(s2 − s1) with e^(s2·t), where s1 < s2".to_string()
            }
        }
        Mistake::CriticalFormula => "this is the critically damped formula e^(−bt)(x0 + (v0 + b·x0)t), but c² > 4mk here: the system is overdamped, with two distinct real roots s1 and s2".to_string(),
        Mistake::MassIgnored { m } => format!(
            "this solves x'' + c·x' + k·x = 0: divide the equation by m = {} first, so that 2b = c/m and a² = k/m (8.5.29–30)",
            short(*m)
        ),
        // The factor itself only under `full`: dividing by it gives the
        // reference, which `hint` never shows.
        Mistake::ConstantFactor { factor } if full => format!(
            "your answer is {} times the solution: the shape is right, but a constant factor is off (check x0 and the constants C1, C2)",
            short(*factor)
        ),
        Mistake::ConstantFactor { .. } => "your answer is a constant multiple of the solution: the shape is right, but a constant factor is off (check x0 and the constants C1, C2)".to_string(),
        Mistake::WrongSign => "your answer has the wrong sign everywhere: check the sign of x0 and of each constant".to_string(),
    }
}

/// What a check found, under `policy` (the reference's values only under
/// `full`).
pub fn finding(c: &Check, policy: FeedbackPolicy) -> String {
    let full = policy.shows_values();
    match &c.finding {
        Finding::ReadAs { reading } => format!("read as {reading}"),
        Finding::Unreadable { message } => message.clone(),
        Finding::TooComplex { reason } => reason.to_string(),
        Finding::Compared(Compared { yours, expected }) => {
            if full {
                format!("yours {}, expected {}", short(*yours), short(expected.0))
            } else {
                format!("yours {}", short(*yours))
            }
        }
        Finding::Residual {
            relative,
            at,
            general,
        } => {
            // A residual that is no finite number (the checks keep it as ∞)
            // may be an overflow of the doubles (`e^(t³)`: ∞ − ∞ is NaN) as
            // well as a pole: neither word alone would be true.
            let size = |v: f64, small: fn(f64) -> String| {
                if v.is_finite() {
                    small(v)
                } else {
                    "too large to evaluate, or undefined".to_string()
                }
            };
            match (general, at) {
                (true, _) => format!(
                    "largest relative residual of m·x'' + c·x' + k·x: {}",
                    size(*relative, error_size)
                ),
                (false, None) => format!(
                    "m·x'' + c·x' + k·x ≈ 0 (largest relative residual {})",
                    size(*relative, error_size)
                ),
                (false, Some(t)) => format!(
                    "m·x'' + c·x' + k·x is not 0: relative residual {} at t = {}",
                    size(*relative, short),
                    short(*t)
                ),
            }
        }
        Finding::Agrees { points, error } => format!(
            "agrees with the solution at {points} points to {}",
            error_size(*error)
        ),
        Finding::Differs {
            at,
            values,
            yours,
            expected,
            scale,
        } => {
            if full {
                format!(
                    "differs at t = {}{}: yours {}, expected {} (relative to the motion's size {})",
                    short(*at),
                    with_values(values, "with"),
                    short(*yours),
                    short(expected.0),
                    short(*scale)
                )
            } else {
                format!(
                    "differs at t = {}{}: yours {}",
                    short(*at),
                    with_values(values, "with"),
                    short(*yours)
                )
            }
        }
        Finding::FormulaError { error, points } => format!(
            "largest relative error {} at {points} points",
            error_size(*error)
        ),
        Finding::Constants { names } => {
            if names.is_empty() {
                "no arbitrary constants".to_string()
            } else {
                format!("arbitrary constants: {}", names.join(", "))
            }
        }
        Finding::Reach {
            reached: true,
            tried: None,
            ..
        } => "the constants reach every x(0), x'(0)".to_string(),
        Finding::Reach {
            reached: true,
            tried: Some(tried),
            ..
        } => format!(
            "the constants reach every x(0), x'(0) searched for: rank 2, and constants found for each of {tried} initial states"
        ),
        Finding::Reach {
            missed: Some((x0, v0)),
            ..
        } => format!(
            "the constants do not reach every pair x(0), x'(0): none were found for x(0) = {}, x'(0) = {}",
            short(*x0),
            short(*v0)
        ),
        Finding::Reach { .. } => "the constants do not reach every pair x(0), x'(0)".to_string(),
        Finding::RelativeError { error } => {
            if full {
                format!("relative error {}", short(*error))
            } else if c.passed {
                "within the tolerance".to_string()
            } else {
                "outside the tolerance".to_string()
            }
        }
        Finding::ExpectedUnit { unit } => match unit {
            Some(u) => format!("expected {u}"),
            None => "expected no unit".to_string(),
        },
        Finding::ReadWithUnit { value, unit } => {
            format!("read as the number {} with the unit {unit}", short(*value))
        }
        Finding::NotARegimeName => "not a regime name".to_string(),
        Finding::RootsMatched { matched, of } => format!("{matched} of {of} roots right"),
        Finding::Proportional { residual } => format!(
            "largest relative difference from a multiple of the asked equation: {}",
            error_size(*residual)
        ),
        Finding::ExpectedRegime { expected } => {
            if full {
                format!("expected {}", expected.0.words())
            } else if c.passed {
                "right".to_string()
            } else {
                "not this regime".to_string()
            }
        }
    }
}

/// The checks shown under `policy`: none under `verdict` but whether the
/// answer reads, all of them otherwise.
pub fn checks(checks: &[Check], policy: FeedbackPolicy) -> Vec<&Check> {
    checks
        .iter()
        .filter(|c| policy != FeedbackPolicy::Verdict || c.kind == CheckKind::Parses)
        .collect()
}
