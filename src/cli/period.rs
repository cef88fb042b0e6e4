//! `oscillate period`: the pendulum's small-angle and exact periods.

use super::numbers::{list, real};
use super::output::{ExitCode, Format, Output};
use oscillate::numeric::period::{period_report, PeriodReport};
use oscillate::render::error::InputError;
use oscillate::render::period as render_period;
use oscillate::render::text::significant;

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
    /// Read the amplitudes in degrees (`--amplitude 45 --degrees`); an angle
    /// may also be typed with its own sign, `45°`.
    #[arg(long)]
    degrees: bool,
    /// The acceleration of gravity (default 9.8 m/s²).
    #[arg(long, allow_hyphen_values = true, value_name = "EXPR")]
    g: Option<String>,
    /// Output format.
    #[arg(long, value_enum, default_value_t = Format::Text)]
    format: Format,
}

/// A percentage to 4 significant digits (`3.997%`, `0.0000152%`), so a tiny
/// difference does not print as 0.000000%.
fn percent(v: f64) -> String {
    if v == 0.0 {
        return "0".to_string();
    }
    let rounded: f64 = format!("{v:.3e}").parse().unwrap_or(v);
    oscillate::symbolic::print::float(rounded)
}

/// The reports for a request as typed (`length`; `amplitude` a
/// comma-separated list, in degrees with `degrees`; `g`, default
/// [`DEFAULT_G`]): what the CLI and `/api/period` both compute. Returns the
/// length, g as given, and one report per amplitude.
pub fn reports(
    length: &str,
    amplitude: &str,
    g: Option<&str>,
    degrees: bool,
) -> Result<(f64, Option<f64>, Vec<PeriodReport>), InputError> {
    let length = real("--length", length).map_err(InputError::Invalid)?;
    let g = g
        .map(|g| real("--g", g))
        .transpose()
        .map_err(InputError::Invalid)?;
    // `3°` is already an angle in degrees (the grammar's π/180): with
    // --degrees too it would be converted twice, to 0.0009 rad.
    if degrees && amplitude.contains(oscillate::check::units::is_degree_sign) {
        return Err(InputError::invalid(format!(
            "--amplitude `{amplitude}` has a degree sign and --degrees is given too: use one of them (`--amplitude 3 --degrees` or `--amplitude 3°`), not both"
        )));
    }
    let amplitudes = list("--amplitude", amplitude).map_err(InputError::Invalid)?;
    if amplitudes.is_empty() {
        return Err(InputError::invalid("--amplitude needs at least one angle"));
    }
    let amplitudes: Vec<f64> = if degrees {
        amplitudes.iter().map(|a| a.to_radians()).collect()
    } else {
        amplitudes
    };
    // An angle of a few dozen "radians" is almost always degrees typed
    // without their sign: say so rather than "reduce by 2π".
    if let Some(a) = amplitudes
        .iter()
        .find(|a| a.abs() >= std::f64::consts::PI && a.abs() < 360.0)
        .filter(|_| !degrees)
    {
        return Err(InputError::invalid(format!(
            "the amplitude {} rad is not below π in size, so the pendulum has no period; if you meant {}°, type `{}°` or add --degrees (angles are in radians otherwise)",
            significant(*a),
            significant(*a),
            significant(*a)
        )));
    }
    let reports = amplitudes
        .iter()
        .map(|a| period_report(length, g.unwrap_or(DEFAULT_G), *a).map_err(InputError::invalid))
        .collect::<Result<Vec<_>, _>>()?;
    Ok((length, g, reports))
}

/// Runs `oscillate period`.
pub fn run(args: PeriodArgs, out: &mut Output) -> ExitCode {
    let (length, g, reports) = match reports(
        &args.length,
        &args.amplitude,
        args.g.as_deref(),
        args.degrees,
    ) {
        Ok(r) => r,
        Err(e) => return out.input_failure(&e, args.format),
    };
    match args.format {
        Format::Json => out.json(&render_period::json(&reports)),
        Format::Text => {
            let g_note = if g.is_none() {
                " (default; set it with --g)"
            } else {
                ""
            };
            let mut text = format!("l = {length}, g = {}{g_note}\n", g.unwrap_or(DEFAULT_G));
            // Every column as wide as its widest cell, so the table lines up
            // for any α (π/100 prints 15 characters).
            let header = ["amplitude α", "small-angle T", "exact T", "difference"];
            let rows: Vec<[String; 4]> = reports
                .iter()
                .map(|r| {
                    [
                        significant(r.amplitude),
                        significant(r.small_angle),
                        significant(r.exact),
                        format!("{}%", percent(r.relative_difference * 100.0)),
                    ]
                })
                .collect();
            let mut widths = header.map(|h| h.chars().count());
            for row in &rows {
                for (w, cell) in widths.iter_mut().zip(row) {
                    *w = (*w).max(cell.chars().count());
                }
            }
            let line = |cells: [&str; 4]| {
                let padded: Vec<String> = cells
                    .iter()
                    .zip(widths)
                    .map(|(c, w)| format!("{}{c}", " ".repeat(w - c.chars().count())))
                    .collect();
                padded.join("  ")
            };
            text.push_str(&line(header));
            text.push('\n');
            for row in &rows {
                text.push_str(&line([&row[0], &row[1], &row[2], &row[3]]));
                text.push('\n');
            }
            out.print(&text);
        }
    }
    ExitCode::Success
}
