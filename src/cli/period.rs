//! `oscillate period`: the pendulum's small-angle and exact periods.

use super::numbers::{list, real};
use super::output::{ExitCode, Format, Output};
use oscillate::numeric::period::period_report;
use oscillate::ode::steps::significant;

/// The default acceleration of gravity, m/s² (the section's value).
pub const DEFAULT_G: f64 = 9.8;

/// Arguments of `oscillate period`.
#[derive(clap::Args, Debug)]
#[command(
    after_help = "T = 2π√(l/g) for small angles; the exact period is 4√(l/g)·K(sin(α/2)) (Problem 2), computed with the complementary modulus cos(α/2) so that it stays accurate up to α → π.\n\nExamples:\n  oscillate period --length 0.5 --amplitude pi/4\n  oscillate period --length 0.5 --amplitude \"pi/4, pi/6, pi/50, pi/100\" --format json"
)]
pub struct PeriodArgs {
    /// The pendulum's length l (metres, or any unit consistent with g).
    #[arg(long, allow_hyphen_values = true, value_name = "EXPR")]
    length: String,
    /// The release angle α in radians: an expression (`pi/4`) or a
    /// comma-separated list. A negative angle gives the period of |α|.
    #[arg(long, allow_hyphen_values = true, value_name = "EXPR[,EXPR…]")]
    amplitude: String,
    /// The acceleration of gravity (default 9.8 m/s²).
    #[arg(long, allow_hyphen_values = true, value_name = "EXPR")]
    g: Option<String>,
    /// Output format.
    #[arg(long, value_enum, default_value_t = Format::Text)]
    format: Format,
}

/// Runs `oscillate period`.
pub fn run(args: PeriodArgs, out: &mut Output) -> ExitCode {
    let length = match real("--length", &args.length) {
        Ok(v) => v,
        Err(m) => return out.failure(&m, args.format),
    };
    let g = match args.g.as_deref().map(|g| real("--g", g)).transpose() {
        Ok(v) => v,
        Err(m) => return out.failure(&m, args.format),
    };
    let amplitudes = match list("--amplitude", &args.amplitude) {
        Ok(v) if !v.is_empty() => v,
        Ok(_) => return out.failure("--amplitude needs at least one angle", args.format),
        Err(m) => return out.failure(&m, args.format),
    };
    let mut reports = Vec::new();
    for a in &amplitudes {
        match period_report(length, g.unwrap_or(DEFAULT_G), *a) {
            Ok(r) => reports.push(r),
            Err(e) => return out.failure(&e.to_string(), args.format),
        }
    }
    match args.format {
        Format::Json => {
            let value = if reports.len() == 1 {
                serde_json::to_value(&reports[0])
            } else {
                serde_json::to_value(&reports)
            };
            out.json(&value.unwrap_or_default());
        }
        Format::Text => {
            let g_note = if g.is_none() {
                " (default; set it with --g)"
            } else {
                ""
            };
            let mut text = format!("l = {length}, g = {}{g_note}\n", g.unwrap_or(DEFAULT_G));
            text.push_str(&format!(
                "{:>14}  {:>16}  {:>16}  {:>12}\n",
                "amplitude α", "small-angle T", "exact T", "difference"
            ));
            for r in &reports {
                text.push_str(&format!(
                    "{:>14}  {:>16}  {:>16}  {:>11.6}%\n",
                    significant(r.amplitude),
                    significant(r.small_angle),
                    significant(r.exact),
                    r.relative_difference * 100.0
                ));
            }
            out.print(&text);
        }
    }
    ExitCode::Success
}
