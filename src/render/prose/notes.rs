//! Notes `solve` makes about its result, and what a non-oscillator's motion
//! is, in English.

use crate::ode::steps::Notation;
use crate::ode::{Motion, Note};
use crate::render::markup::Markup;
use crate::symbolic::formula::{Formula, Rel};
use crate::symbolic::Expr;

/// A double for a note: 3 significant digits in exponent form (`1.8e-10`).
fn small(v: f64) -> Expr {
    let text = format!("{v:.2e}");
    crate::ode::model::rounded(text.parse().unwrap_or(v)).unwrap_or_else(|| Expr::int(0))
}

fn b2_minus_a2(n: &Notation) -> Expr {
    Expr::minus(Expr::pow(n.b(), Expr::int(2)), n.a2())
}

/// A note in English, in the section's notation.
pub fn note(n: &Note) -> Markup {
    note_in(n, &Notation::book())
}

/// A note in English, in a solution's notation (see
/// [`crate::ode::steps::notation`]), so that it never gives one of the
/// equation's own letters a second meaning.
pub fn note_in(n: &Note, notation: &Notation) -> Markup {
    match n {
        Note::Linearised => Markup::words(
            "the equation is nonlinear; it was linearised near 0 (sin x ≈ x), which is accurate only for small amplitudes",
        ),
        Note::NearCritical {
            discriminant,
            tolerance,
            exact,
        } => {
            let mut m = Markup::new()
                .math(Formula::rel(b2_minus_a2(notation), Rel::Approx, small(*discriminant)))
                .text(" is within a relative ")
                .math(small(*tolerance))
                .text(" of zero; decimal input this close to the boundary is taken as critically damped");
            if let Some(r) = exact {
                m = m
                    .text(" (exactly as typed the numbers are ")
                    .text(r.words())
                    .text(" by a hair, and either name is accepted)");
            }
            m
        }
        Note::FloatingPoint { discriminant } => Markup::words("the sign of ")
            .math(Formula::rel(b2_minus_a2(notation), Rel::Approx, small(*discriminant)))
            .text(" was decided in floating point"),
        Note::NotAnOscillator(m) => motion_sentence_in(*m, notation),
        Note::CompanionDisagrees { relative } => Markup::words(
            "the roots differ from the companion matrix's eigenvalues by ",
        )
        .math(small(*relative))
        .text(" (relative), more than rounding explains"),
    }
}

/// What a motion that is not a damped oscillator does.
pub fn motion_sentence(m: Motion) -> Markup {
    let words = match m {
        Motion::Damped(r) => return Markup::words(format!("the motion is {}", r.words())),
        Motion::GrowingOscillation => "b < 0: the term 2bx′ feeds energy in instead of taking it out, so the roots −b ± iα have a positive real part and the motion is a growing oscillation; this is not a damped oscillator",
        Motion::ExponentialGrowth => "b < 0 with real roots: the term 2bx′ feeds energy in and the motion grows exponentially without oscillating; this is not a damped oscillator",
        Motion::Divergence => "a² = k/m < 0: the force pushes away from equilibrium instead of back, so the roots are real with opposite signs and the motion runs away exponentially (divergence); this is not an oscillator",
        Motion::ComesToRest => "a² = 0: there is no restoring force, so the roots are 0 and −2b and friction brings the motion to rest at a new position; this is not an oscillator",
        Motion::Uniform => "a² = 0 and b = 0: the equation is x″ = 0, uniform motion x = x0 + v0·t; this is not an oscillator",
    };
    Markup::words(words)
}

/// [`motion_sentence`] in a solution's notation: the section's b, a, α
/// replaced by the notation's letters, and a² = k/m written as a² alone
/// when the equation uses k or m in another role.
pub fn motion_sentence_in(m: Motion, n: &Notation) -> Markup {
    if n.is_book() {
        return motion_sentence(m);
    }
    let (b, a, alpha) = (&n.b, &n.a, &n.alpha);
    let a2 = if n.coefficients {
        format!("{a}² = k/m")
    } else {
        format!("{a}²")
    };
    let words = match m {
        Motion::Damped(r) => return Markup::words(format!("the motion is {}", r.words())),
        Motion::GrowingOscillation => format!("{b} < 0: the term 2{b}x′ feeds energy in instead of taking it out, so the roots −{b} ± i{alpha} have a positive real part and the motion is a growing oscillation; this is not a damped oscillator"),
        Motion::ExponentialGrowth => format!("{b} < 0 with real roots: the term 2{b}x′ feeds energy in and the motion grows exponentially without oscillating; this is not a damped oscillator"),
        Motion::Divergence => format!("{a2} < 0: the force pushes away from equilibrium instead of back, so the roots are real with opposite signs and the motion runs away exponentially (divergence); this is not an oscillator"),
        Motion::ComesToRest => format!("{a}² = 0: there is no restoring force, so the roots are 0 and −2{b} and friction brings the motion to rest at a new position; this is not an oscillator"),
        Motion::Uniform => format!("{a}² = 0 and {b} = 0: the equation is x″ = 0, uniform motion x = x0 + v0·t; this is not an oscillator"),
    };
    Markup::words(words)
}
