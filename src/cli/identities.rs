//! `oscillate identities`: Problem 5's claims checked numerically.

use super::args::{parse_params, SystemArgs};
use super::numbers::real;
use super::output::{ExitCode, Format, Output};
use oscillate::numeric::identities::{check_random, check_system, SystemReport, RANGES, TOLERANCE};
use oscillate::ode::solve_text;
use oscillate::symbolic::eval::eval_real;

/// Arguments of `oscillate identities`.
#[derive(clap::Args, Debug)]
#[command(
    after_help = "Random systems: m in [0.5, 10], k in [0.5, 50], damping ratio ζ = c/(2√(mk)) in [0.02, 0.5] (so c² < 4mk), x0 in [0.1, 10], released from rest. An identity holds when its worst relative error is at most 1e-9.\n\nThe section's claims are for release from rest above equilibrium (v0 = 0, x0 > 0). 5a claims maxima at t = 0, T, 2T, …, and its error is the worst distance of a maximum from a multiple of T (over T) or of a spacing from T: with --v0 ≠ 0, or x0 < 0, the maxima are still T apart, but off the multiples of T, so 5a FAILS by how far off they are (a v0 so small that the first maximum is within the tolerance of t = 0 still holds); 5b holds either way. A note says where the maxima are.\n\nNear critical damping (ζ → 1) each maximum is e^(cT/(2m)) times the next (10^38 at ζ = 0.9975): maxima below the range of doubles (1e-308) are not shown, and a system whose third maximum is below it is refused. Critically damped and overdamped systems are refused however close to ζ = 1.\n\nExamples:\n  oscillate identities --cases 100 --seed 7\n  oscillate identities --equation \"5x'' + 5x' + 10x = 0\" --x0 2 --format json"
)]
pub struct IdentitiesArgs {
    /// How many random systems.
    #[arg(long, default_value_t = 100)]
    cases: usize,
    /// The seed of the random systems.
    #[arg(long, default_value_t = 1)]
    seed: u64,
    /// One system instead of random ones.
    #[arg(long, allow_hyphen_values = true)]
    equation: Option<String>,
    /// x(0), x'(0) (default 0: released from rest) and parameters of that
    /// system.
    #[command(flatten)]
    system: SystemArgs,
    /// Output format.
    #[arg(long, value_enum, default_value_t = Format::Text)]
    format: Format,
}

/// Runs `oscillate identities`.
pub fn run(args: IdentitiesArgs, out: &mut Output) -> ExitCode {
    match &args.equation {
        Some(equation) => one_system(&args, equation, out),
        None => random(&args, out),
    }
}

fn random(args: &IdentitiesArgs, out: &mut Output) -> ExitCode {
    if args.cases == 0 || args.cases > 100_000 {
        return out.failure("--cases must be between 1 and 100000", args.format);
    }
    let reports = match check_random(args.cases, args.seed) {
        Ok(r) => r,
        Err(e) => return out.failure(&e.to_string(), args.format),
    };
    match args.format {
        Format::Json => {
            let ranges: serde_json::Map<String, serde_json::Value> = RANGES
                .iter()
                .map(|(n, lo, hi)| (n.to_string(), serde_json::json!([lo, hi])))
                .collect();
            out.json(
                &serde_json::json!({"identities": reports, "tolerance": TOLERANCE, "seed": args.seed, "ranges": ranges}),
            );
        }
        Format::Text => {
            for r in &reports {
                out.print(&format!(
                    "({}) {}: {} over {} systems (worst relative error {:.2e}, tolerance {TOLERANCE:e})\n",
                    r.id,
                    r.statement,
                    if r.holds { "holds" } else { "FAILS" },
                    r.cases,
                    r.max_relative_error
                ));
            }
        }
    }
    ExitCode::verdict(reports.iter().all(|r| r.holds))
}

fn one_system(args: &IdentitiesArgs, equation: &str, out: &mut Output) -> ExitCode {
    let Some(x0_text) = args.system.x0.as_deref() else {
        return out.failure("--equation needs --x0", args.format);
    };
    let params = match parse_params(&args.system.params).and_then(|p| {
        super::args::refuse_unknown_params(
            &p,
            equation,
            args.system.x0.as_deref(),
            args.system.v0.as_deref(),
            &[],
        )
        .map(|()| p)
    }) {
        Ok(p) => p,
        Err(m) => return out.failure(&m, args.format),
    };
    let v0_text = args.system.v0.as_deref().unwrap_or("0");
    let solution = match solve_text(equation, Some(x0_text), Some(v0_text), &params) {
        Ok(s) => s,
        Err(e) => return out.failure(&e.to_string(), args.format),
    };
    // Problem 5 is about the linear equation m x'' + c x' + k x = 0. Checking
    // it on the linearisation of a nonlinear equation would confirm the
    // small-angle period (2.00709 s for l = 1) while the pendulum's true
    // period differs (2.00835 s): refuse, and say where the true period is.
    if !solution.form.linearised.is_empty() {
        return out.failure(
            &format!(
                "`{equation}` is nonlinear; Problem 5's identities are about the linear equation m x'' + c x' + k x = 0, and checking them on its small-angle linearisation would confirm the approximate period, not the equation's. Give the linear equation, or use `oscillate period` (exact pendulum periods) or `oscillate simulate` (the nonlinear motion)"
            ),
            args.format,
        );
    }
    let value = |e: &oscillate::symbolic::Expr| {
        eval_real(e, &Default::default())
            .ok()
            .filter(|v| v.is_finite())
    };
    let (Some(m), Some(c), Some(k)) = (
        value(&solution.form.m),
        value(&solution.form.c),
        value(&solution.form.k),
    ) else {
        return out.failure(
            "the coefficients must be numbers; give symbols values with --param",
            args.format,
        );
    };
    let (x0, v0) = match (real("--x0", x0_text), real("--v0", v0_text)) {
        (Ok(a), Ok(b)) => (a, b),
        (Err(e), _) | (_, Err(e)) => return out.failure(&e, args.format),
    };
    let report = match check_system(m, c, k, x0, v0) {
        Ok(r) => r,
        Err(e) => return out.failure(&e.to_string(), args.format),
    };
    let note = v0_note(&report).or_else(|| negative_start_note(&report, x0));
    let (spacing_holds, ratio_holds) = (
        report.spacing_error <= TOLERANCE,
        report.ratio_error <= TOLERANCE,
    );
    match args.format {
        Format::Json => out.json(&serde_json::json!({
            "identities": [
                {"id": "5a", "statement": "maxima at t = 0, T, 2T, …", "cases": 1, "max_relative_error": report.spacing_error, "holds": spacing_holds},
                {"id": "5b", "statement": "x1/x2 = e^(cT/(2m))", "cases": 1, "max_relative_error": report.ratio_error, "holds": ratio_holds},
            ],
            "period": report.period,
            "ratio": report.ratio,
            "maxima": report.maxima,
            "maxima_integrated": report.maxima_integrated,
            "note": note,
        })),
        Format::Text => {
            let mut text = format!("T = 2π/√(k/m − c²/(4m²)) = {}\n", report.period);
            text.push_str(&format!("e^(cT/(2m)) = {}\n", shown(report.ratio)));
            text.push_str("maxima (closed form, then integration):\n");
            for (a, b) in report.maxima.iter().zip(&report.maxima_integrated) {
                text.push_str(&format!(
                    "  t = {:<22} x = {:<22} | t = {:<22} x = {}\n",
                    a.t,
                    shown(a.x),
                    b.t,
                    shown(b.x)
                ));
            }
            let verdict = |holds: bool| if holds { "holds" } else { "FAILS" };
            text.push_str(&format!(
                "5a (maxima at t = 0, T, 2T, …) {}: worst relative error {:.2e}\n5b (x1/x2 = e^(cT/(2m))) {}: worst relative error {:.2e}\n",
                verdict(spacing_holds),
                report.spacing_error,
                verdict(ratio_holds),
                report.ratio_error
            ));
            if let Some(n) = &note {
                text.push_str(&format!("note: {n}\n"));
            }
            out.print(&text);
        }
    }
    ExitCode::verdict(spacing_holds && ratio_holds)
}

/// A number as Rust prints it, except that one far from 1 (maxima near
/// critical damping reach 1e-244, the ratio 1e122) is in scientific
/// notation rather than hundreds of zeros.
fn shown(v: f64) -> String {
    if v != 0.0 && (v.abs() < 1e-6 || v.abs() >= 1e15) {
        format!("{v:e}")
    } else {
        format!("{v}")
    }
}

/// Released from rest below equilibrium, t = 0 is a minimum: the section's
/// "maxima at t = 0, T, 2T, …" (5a) does not hold as stated, though the
/// maxima are still spaced by T.
fn negative_start_note(report: &SystemReport, x0: f64) -> Option<String> {
    (x0 < 0.0).then(|| {
        let first = report.maxima.first().map(|m| m.t).unwrap_or(f64::NAN);
        format!(
            "x0 < 0: released from rest below equilibrium, t = 0 is a minimum, not a maximum, so 5a fails as stated; the maxima are at t = {first:.6} + nT (half a period later), still spaced by T, with the ratio of 5b. The section's claim assumes x0 > 0"
        )
    })
}

fn v0_note(report: &SystemReport) -> Option<String> {
    if report.v0 == 0.0 {
        return None;
    }
    let first = report.maxima.first().map(|m| m.t).unwrap_or(f64::NAN);
    Some(if report.spacing_error <= TOLERANCE {
        format!(
            "v0 ≠ 0, but so small that the maxima (the first at t = {}) are within the tolerance of the multiples of T: 5a holds to that tolerance, though strictly t = 0 is a maximum only when x'(0) = 0",
            shown(first)
        )
    } else {
        format!(
            "v0 ≠ 0: 5a assumes release from rest (x'(0) = 0 is what makes t = 0 a maximum), so it fails as stated: the first maximum is at t = {first:.6}, not at t = 0, and the maxima are at t1 + nT; they are still spaced by T, and successive maxima still have the ratio e^(cT/(2m)) of 5b"
        )
    })
}
