//! The derivation, step by step, as the section does it, citing its
//! equation numbers. Each step has a title, Unicode text and LaTeX. Values
//! are exact where the input is exact, and marked ≈ where it had decimals.

use super::regime::{has_decimal, Regime};
use super::solve::{tidy, Solution};
use crate::symbolic::eval::eval_real;
use crate::symbolic::print::{latex, unicode};
use crate::symbolic::{Expr, Func};

/// One step of a derivation.
#[derive(Clone, Debug, PartialEq, Eq, serde::Serialize)]
pub struct Step {
    /// A short title.
    pub title: String,
    /// The step in Unicode text.
    pub text: String,
    /// The step in LaTeX (math mode, without delimiters, may use `\quad`
    /// and `\text{}`).
    pub latex: String,
}

fn step(title: &str, text: String, latex: String) -> Step {
    Step {
        title: title.to_string(),
        text,
        latex,
    }
}

/// ` = value` or ` ≈ value` (Unicode, LaTeX) for a derived value.
fn equals(e: &Expr) -> (String, String) {
    let e = tidy(e);
    if e.is_constant() && has_decimal(&e) && !matches!(e, Expr::Num(_)) {
        if let Ok(v) = eval_real(&e, &Default::default()) {
            let shown = significant(v);
            return (format!(" ≈ {shown}"), format!(" \\approx {shown}"));
        }
    }
    (format!(" = {}", unicode(&e)), format!(" = {}", latex(&e)))
}

/// A double rounded to 12 significant digits, without trailing zeros.
pub fn significant(v: f64) -> String {
    if v == 0.0 || !v.is_finite() {
        return crate::symbolic::print::float(v);
    }
    let rounded: f64 = format!("{v:.11e}").parse().unwrap_or(v);
    crate::symbolic::print::float(rounded)
}

fn show(e: &Expr) -> (String, String) {
    let (u, l) = equals(e);
    (
        u.trim_start_matches([' ', '=']).trim_start().to_string(),
        l.trim_start_matches([' ', '=']).trim_start().to_string(),
    )
}

fn deriv_names(name: &str) -> (String, String, String) {
    (format!("{name}′′"), format!("{name}′"), name.to_string())
}

/// Builds the steps for a solution. `beta` is b/2 and `discriminant`
/// b²/4 − a².
pub fn derive(
    solution: &Solution,
    beta: &Expr,
    discriminant: &Expr,
    x0: Option<&Expr>,
    v0: Option<&Expr>,
) -> Vec<Step> {
    let form = &solution.form;
    let x = &form.dependent;
    let (x2, x1, x0name) = deriv_names(x);
    // The unknown's name as LaTeX (θ is `\\theta` once the printer maps it).
    let xl = latex(&Expr::sym(x));
    let mut steps = Vec::new();

    // `m = m, c = c, k = k` says nothing: a coefficient that is its own
    // letter is left out.
    let mut named_u = Vec::new();
    let mut named_l = Vec::new();
    for (letter, value) in [("m", &form.m), ("c", &form.c), ("k", &form.k)] {
        if *value != Expr::sym(letter) {
            let (u, l) = show(value);
            named_u.push(format!("{letter} = {u}"));
            named_l.push(format!("{letter} = {l}"));
        }
    }
    let with_u = if named_u.is_empty() {
        String::new()
    } else {
        format!(" with {}", named_u.join(", "))
    };
    let with_l = if named_l.is_empty() {
        String::new()
    } else {
        format!(" \\quad {}", named_l.join(",\\; "))
    };
    steps.push(step(
        "The equation",
        format!(
            "{} = {}, of the form m{x2} + c{x1} + k{x0name} = 0 (8.5.28){with_u}",
            unicode(&solution.equation.lhs),
            unicode(&solution.equation.rhs),
        ),
        format!(
            "{} = {}{with_l}",
            latex(&solution.equation.lhs),
            latex(&solution.equation.rhs),
        ),
    ));

    for (term, coefficient) in &form.linearised {
        let linear = Expr::times(coefficient.clone(), Expr::Deriv(x.clone(), 0));
        steps.push(step(
            "Linearise near 0",
            format!(
                "{} is not linear. Near {x} = 0, sin {x} = {x} + o({x}): replace the term by its first-order Taylor term, {} ≈ {} (the small-angle approximation, (8.5.12))",
                unicode(term),
                unicode(term),
                unicode(&tidy(&linear)),
            ),
            format!(
                "{} \\approx {} \\quad \\text{{(8.5.12)}}",
                latex(term),
                latex(&tidy(&linear))
            ),
        ));
    }

    let (mut b_u, mut b_l) = equals(&solution.b);
    let (mut a_u, mut a_l) = equals(&solution.a2);
    // With the letters m, c, k themselves, `b = c/m = c/m` repeats itself.
    if b_u == " = c/m" {
        (b_u, b_l) = (String::new(), String::new());
    }
    if a_u == " = k/m" {
        (a_u, a_l) = (String::new(), String::new());
    }
    steps.push(step(
        "Divide by m",
        format!(
            "{x2} + b{x1} + a²{x0name} = 0 (8.5.29) with b = c/m{b_u} and a² = k/m{a_u}. (This derivation writes a² = k/m and ω for the damped frequency; the section writes a for k/m and α for the damped frequency.)"
        ),
        format!(
            "{xl}'' + b\\,{xl}' + a^2 {xl} = 0 \\quad b = \\frac{{c}}{{m}}{b_l},\\; a^2 = \\frac{{k}}{{m}}{a_l}"
        ),
    ));

    let characteristic = characteristic(solution);
    steps.push(step(
        "Characteristic equation",
        format!(
            "Trying {x} = e^(st) gives s² + bs + a² = 0: {} = 0",
            unicode(&characteristic)
        ),
        format!(
            "s^2 + b s + a^2 = 0 \\;\\Rightarrow\\; {} = 0",
            latex(&characteristic)
        ),
    ));

    let minus_half_b = tidy(&Expr::neg(beta.clone()));
    let (disc_u, disc_l) = if discriminant.is_constant() {
        equals(discriminant)
    } else {
        // (c² − 4mk)/(4m²) reads better than −k/m + c²/(4·m²).
        let shown = Expr::div(
            Expr::minus(
                tidy(&Expr::pow(form.c.clone(), Expr::int(2))),
                tidy(&Expr::mul(vec![
                    Expr::int(4),
                    form.m.clone(),
                    form.k.clone(),
                ])),
            ),
            tidy(&Expr::times(
                Expr::int(4),
                Expr::pow(form.m.clone(), Expr::int(2)),
            )),
        );
        (
            format!(" = {}", unicode(&shown)),
            format!(" = {}", latex(&shown)),
        )
    };
    let roots_text = roots_text(solution);
    steps.push(step(
        "Roots",
        format!(
            "s = −b/2 ± √(b²/4 − a²) with −b/2{} and b²/4 − a²{disc_u}: {}",
            equals(&minus_half_b).0,
            roots_text.0
        ),
        format!(
            "s = -\\frac{{b}}{{2}} \\pm \\sqrt{{\\frac{{b^2}}{{4}} - a^2}},\\quad \\frac{{b^2}}{{4}} - a^2{disc_l} \\;\\Rightarrow\\; {}",
            roots_text.1
        ),
    ));

    steps.push(regime_step(solution));

    let c1 = "C1";
    steps.push(step(
        "General solution",
        format!("{x} = {}", unicode(&solution.general)),
        format!("{xl}(t) = {}", latex(&solution.general)),
    ));

    if let (Some(x0), Some(v0), Some(regime)) = (x0, v0, solution.regime) {
        let (system_u, system_l) = initial_system(regime, x0, v0, solution);
        steps.push(step(
            "Initial values",
            format!(
                "{x}(0) = {}, {x}′(0) = {}: {system_u}",
                unicode(x0),
                unicode(v0)
            ),
            system_l,
        ));
        if let Some(p) = &solution.particular {
            steps.push(step(
                "Particular solution",
                format!("{x} = {}", unicode(p)),
                format!("{xl}(t) = {}", latex(p)),
            ));
        }
        if let Some(ap) = &solution.amplitude_phase {
            let omega = tidy(&Expr::sqrt(Expr::neg(discriminant.clone())));
            let (w_u, w_l) = equals(&omega);
            if v0.is_zero() {
                let theta = tidy(&Expr::call(
                    Func::Atan,
                    Expr::div(beta.clone(), omega.clone()),
                ));
                let (th_u, th_l) = equals(&theta);
                steps.push(step(
                    "Amplitude–phase form",
                    format!(
                        "With ω{w_u} and, for release from rest, θ = arctan(b/(2ω)){th_u}, the angle-subtraction formula gives {x} = {}",
                        unicode(ap)
                    ),
                    format!(
                        "\\omega{w_l},\\; \\theta = \\arctan\\frac{{b}}{{2\\omega}}{th_l} \\;\\Rightarrow\\; {xl}(t) = {}",
                        latex(ap)
                    ),
                ));
            } else if let Some((c1v, c2v)) = &solution.constants {
                // With an initial velocity θ is arctan(C2/C1) (plus π when
                // C1 < 0), not the section's arctan(b/(2ω)) for release from rest.
                let shift = match eval_real(c1v, &Default::default()) {
                    Ok(v) if v < 0.0 => " + π",
                    _ => "",
                };
                let shift_l = if shift.is_empty() { "" } else { " + \\pi" };
                let amplitude = tidy(&Expr::sqrt(Expr::plus(
                    Expr::pow(c1v.clone(), Expr::int(2)),
                    Expr::pow(c2v.clone(), Expr::int(2)),
                )));
                let (r_u, r_l) = equals(&amplitude);
                steps.push(step(
                    "Amplitude–phase form",
                    format!(
                        "With ω{w_u}, R = √(C1² + C2²){r_u} and θ = arctan(C2/C1){shift}, the angle-subtraction formula gives {x} = R·e^(−bt/2)·cos(ωt − θ) = {}",
                        unicode(ap)
                    ),
                    format!(
                        "\\omega{w_l},\\; R = \\sqrt{{C_1^2 + C_2^2}}{r_l},\\; \\theta = \\arctan\\frac{{C_2}}{{C_1}}{shift_l} \\;\\Rightarrow\\; {xl}(t) = {}",
                        latex(ap)
                    ),
                ));
            }
        }
    } else if solution.regime.is_some() {
        steps.push(step(
            "Initial values",
            format!("Give x(0) and x′(0) (--x0, --v0) to determine {c1} and C2."),
            "\\text{give } x(0),\\ x'(0) \\text{ to determine } C_1, C_2".to_string(),
        ));
    }

    for case in &solution.cases {
        let general = unicode(&case.general);
        let particular = case
            .particular
            .as_ref()
            .map(|p| format!("; with the initial values, {x} = {}", unicode(p)))
            .unwrap_or_default();
        steps.push(step(
            &format!("Case {}", case.condition[1]),
            format!("{}: {x} = {general}{particular}", case.regime.words()),
            format!(
                "{} \\;\\Rightarrow\\; \\text{{{}}}:\\; {xl}(t) = {}",
                case.condition[2],
                case.regime.words(),
                latex(case.particular.as_ref().unwrap_or(&case.general))
            ),
        ));
    }
    steps
}

/// s² + b s + a², in that order.
pub fn characteristic(solution: &Solution) -> Expr {
    let s = Expr::sym("s");
    let mut terms = vec![Expr::pow(s.clone(), Expr::int(2))];
    if !solution.b.is_zero() {
        terms.push(match &solution.b {
            // b = ±1 prints as `s` / `−s`, not `1·s`.
            Expr::Num(n) if n.is_one() => s.clone(),
            Expr::Num(n) if n.neg().is_one() => Expr::neg(s.clone()),
            Expr::Num(_) | Expr::Sym(_) => Expr::times(solution.b.clone(), s.clone()),
            Expr::Mul(xs) => {
                let mut xs = xs.clone();
                xs.push(s.clone());
                Expr::Mul(xs)
            }
            other => Expr::times(other.clone(), s.clone()),
        });
    }
    if !solution.a2.is_zero() {
        terms.push(solution.a2.clone());
    }
    Expr::Add(terms)
}

/// The roots as (Unicode, LaTeX): `s = −2 ± √2`.
fn roots_text(solution: &Solution) -> (String, String) {
    let Some(roots) = &solution.roots else {
        return (
            "the roots depend on the coefficients (see the cases below)".to_string(),
            "\\text{(see the cases)}".to_string(),
        );
    };
    let [r1, r2] = roots;
    let inexact = has_decimal(&r1.re) || has_decimal(&r1.im);
    let mark = if inexact { "≈" } else { "=" };
    let mark_l = if inexact { "\\approx" } else { "=" };
    let num = |e: &Expr| -> (String, String) {
        if inexact {
            let v = eval_real(e, &Default::default()).unwrap_or(f64::NAN);
            (significant(v).replace('-', "−"), significant(v))
        } else {
            (unicode(e), latex(e))
        }
    };
    if r1.im.is_zero() && r1.re == r2.re {
        let (u, l) = num(&r1.re);
        return (
            format!("one double root s {mark} {u}"),
            format!("s_1 = s_2 {mark_l} {l}"),
        );
    }
    if r1.im.is_zero() {
        let (u1, l1) = num(&r1.re);
        let (u2, l2) = num(&r2.re);
        return (
            format!("s1 {mark} {u1}, s2 {mark} {u2}"),
            format!("s_1 {mark_l} {l1},\\; s_2 {mark_l} {l2}"),
        );
    }
    let (re_u, re_l) = num(&r2.re);
    let (im_u, im_l) = num(&r2.im);
    let re_part_u = if r2.re.is_zero() {
        String::new()
    } else {
        format!("{re_u} ")
    };
    let re_part_l = if r2.re.is_zero() {
        String::new()
    } else {
        format!("{re_l} ")
    };
    // ±i, ±2i, ±√2·i, ±(√7/2)i: brackets only where the magnitude has an
    // operator that i would otherwise bind to.
    let (i_u, i_l) = if r2.im.is_one() {
        ("i".to_string(), "i".to_string())
    } else if im_u.contains(['/', ' ', '+']) {
        (format!("({im_u})i"), format!("\\left({im_l}\\right) i"))
    } else if im_u.chars().all(|c| c.is_ascii_digit() || c == '.') {
        (format!("{im_u}i"), format!("{im_l}\\,i"))
    } else {
        (format!("{im_u}·i"), format!("{im_l}\\,i"))
    };
    (
        format!(
            "s {mark} {re_part_u}{pm}{i_u}",
            pm = if r2.re.is_zero() { "±" } else { "± " }
        ),
        format!("s {mark_l} {re_part_l}\\pm {i_l}"),
    )
}

fn regime_step(solution: &Solution) -> Step {
    let form = &solution.form;
    let c2 = tidy(&Expr::pow(form.c.clone(), Expr::int(2)));
    let four_mk = tidy(&Expr::mul(vec![
        Expr::int(4),
        form.m.clone(),
        form.k.clone(),
    ]));
    let Some(regime) = solution.regime else {
        return step(
            "Regime",
            "The sign of b²/4 − a², that is of c² − 4mk, depends on the coefficients: see the cases.".to_string(),
            "\\operatorname{sign}\\left(c^2 - 4mk\\right) \\text{ decides}".to_string(),
        );
    };
    let (c2_u, c2_l) = show(&c2);
    let (mk_u, mk_l) = show(&four_mk);
    let (relation, relation_l, meaning) = match regime {
        Regime::Undamped => (
            "c = 0",
            "c = 0",
            "undamped: roots ±ia, x oscillates forever",
        ),
        Regime::Underdamped => (
            "c² < 4mk",
            "c^2 < 4mk",
            "underdamped: complex roots −b/2 ± iω, oscillation with decaying amplitude",
        ),
        Regime::CriticallyDamped => (
            "c² = 4mk",
            "c^2 = 4mk",
            "critically damped: one double root −b/2, no oscillation",
        ),
        Regime::Overdamped => (
            "c² > 4mk",
            "c^2 > 4mk",
            "overdamped: distinct real roots, no oscillation",
        ),
    };
    let mut text =
        format!("c² = {c2_u} against 4mk = {mk_u}: {relation}, so the motion is {meaning}");
    if regime == Regime::Undamped && solution.oscillator {
        // T = 2π/a (8.5.26), the section's period, as a value.
        let period = tidy(&Expr::div(
            Expr::times(Expr::int(2), Expr::pi()),
            Expr::sqrt(solution.a2.clone()),
        ));
        text.push_str(&format!(
            " with period T = 2π/a{} (8.5.26)",
            equals(&period).0
        ));
    }
    for note in &solution.notes {
        text.push_str(&format!(". Note: {note}"));
    }
    if !solution.oscillator {
        text.push_str(". This is not a damped oscillator");
    }
    step(
        "Regime",
        text,
        format!(
            "c^2 = {c2_l},\\; 4mk = {mk_l} \\;\\Rightarrow\\; {relation_l}: \\text{{{}}}",
            regime.words()
        ),
    )
}

fn initial_system(regime: Regime, x0: &Expr, v0: &Expr, solution: &Solution) -> (String, String) {
    let (x0u, x0l) = (unicode(x0), latex(x0));
    let (v0u, v0l) = (unicode(v0), latex(v0));
    let constants = constants_of(solution);
    let (k1u, k1l, k2u, k2l) = match &constants {
        Some((a, b)) => {
            // " = value" or " ≈ value", so approximate constants say so.
            let (au, al) = equals(a);
            let (bu, bl) = equals(b);
            (au, al, bu, bl)
        }
        None => Default::default(),
    };
    match regime {
        Regime::Overdamped => (
            format!("C1 + C2 = {x0u}, s1·C1 + s2·C2 = {v0u}, so C1 = (x0·s2 − v0)/(s2 − s1){k1u} and C2 = (v0 − x0·s1)/(s2 − s1){k2u}"),
            format!("\\begin{{cases}} C_1 + C_2 = {x0l} \\\\ s_1 C_1 + s_2 C_2 = {v0l} \\end{{cases}} \\Rightarrow C_1{k1l},\\; C_2{k2l}"),
        ),
        Regime::CriticallyDamped => (
            format!("C1 = {x0u}, −(b/2)·C1 + C2 = {v0u}, so C1{k1u} and C2 = v0 + (b/2)x0{k2u}"),
            format!("\\begin{{cases}} C_1 = {x0l} \\\\ -\\frac{{b}}{{2}} C_1 + C_2 = {v0l} \\end{{cases}} \\Rightarrow C_1{k1l},\\; C_2{k2l}"),
        ),
        Regime::Undamped => (
            format!("C1 = {x0u}, a·C2 = {v0u}, so C1{k1u} and C2 = v0/a{k2u}"),
            format!("\\begin{{cases}} C_1 = {x0l} \\\\ a C_2 = {v0l} \\end{{cases}} \\Rightarrow C_1{k1l},\\; C_2{k2l}"),
        ),
        Regime::Underdamped => (
            format!("C1 = {x0u}, −(b/2)·C1 + ω·C2 = {v0u}, so C1{k1u} and C2 = (v0 + (b/2)x0)/ω{k2u}"),
            format!("\\begin{{cases}} C_1 = {x0l} \\\\ -\\frac{{b}}{{2}} C_1 + \\omega C_2 = {v0l} \\end{{cases}} \\Rightarrow C_1{k1l},\\; C_2{k2l}"),
        ),
    }
}

/// C1 and C2 of the solution, recomputed from the particular solution's
/// defining formulas (kept here so the step can show them exactly).
fn constants_of(solution: &Solution) -> Option<(Expr, Expr)> {
    solution.constants.clone()
}
