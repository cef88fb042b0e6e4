//! `oscillate period`: the pendulum's small-angle and exact periods.

use super::numbers::{list, real};
use super::output::{input_failure, print_json, Format};
use oscillate::numeric::period::{period_report, PeriodReport};
use oscillate::render::error::InputError;
use oscillate::render::period as render;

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

/// The reports for a request as typed (`length`, `amplitude` a
/// comma-separated list, `g` defaulting to [`DEFAULT_G`]): what the CLI and
/// `/api/period` both compute.
pub fn reports(
    length: &str,
    amplitude: &str,
    g: Option<&str>,
) -> Result<(f64, f64, Vec<PeriodReport>), InputError> {
    let length = real("--length", length).map_err(InputError::Invalid)?;
    let g = g
        .map(|g| real("--g", g))
        .transpose()
        .map_err(InputError::Invalid)?
        .unwrap_or(DEFAULT_G);
    let amplitudes = list("--amplitude", amplitude).map_err(InputError::Invalid)?;
    if amplitudes.is_empty() {
        return Err(InputError::invalid("--amplitude needs at least one angle"));
    }
    let reports = amplitudes
        .iter()
        .map(|a| period_report(length, g, *a).map_err(InputError::invalid))
        .collect::<Result<Vec<_>, _>>()?;
    Ok((length, g, reports))
}

/// Runs `oscillate period`.
pub fn run(args: PeriodArgs) -> i32 {
    let (length, g, reports) = match reports(&args.length, &args.amplitude, args.g.as_deref()) {
        Ok(r) => r,
        Err(e) => return input_failure(&e, args.format),
    };
    match args.format {
        Format::Json => print_json(&render::json(&reports)),
        Format::Text => print!("{}", render::text(&reports, length, g, args.g.is_none())),
    }
    0
}
