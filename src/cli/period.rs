//! `oscillate period`: the pendulum's small-angle and exact periods.

use super::numbers::{items, real};
use super::output::{ExitCode, Format, Output};
use oscillate::numeric::period::{period_report, PeriodReport};
use oscillate::render::error::InputError;
use oscillate::render::period as render_period;
use oscillate::render::text::significant;
use oscillate::syntax::{read_expression, Context, Mode};
use std::f64::consts::PI;

/// The default acceleration of gravity, m/s² (the section's value).
pub const DEFAULT_G: f64 = 9.8;

/// Arguments of `oscillate period`.
#[derive(clap::Args, Debug)]
#[command(
    after_help = "T = 2π√(l/g) for small angles; the exact period is 4√(l/g)·K(sin(α/2)) (Problem 2), computed with the complementary modulus cos(α/2) so that it stays accurate up to α → π. Every number strictly below π is an angle (3.141592653589793 too); π itself (pi, 180°, 180 with --degrees) is the inverted pendulum, which never swings, and is refused, as is anything larger.\n\nExamples:\n  oscillate period --length 0.5 --amplitude pi/4\n  oscillate period --length 0.5 --amplitude \"pi/4, pi/6, pi/50, pi/100\" --format json"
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
    let amplitudes = items("--amplitude", amplitude)
        .map_err(InputError::Invalid)?
        .into_iter()
        .map(|item| release_angle("--amplitude", item, degrees))
        .collect::<Result<Vec<f64>, String>>()
        .map_err(InputError::Invalid)?;
    if amplitudes.is_empty() {
        return Err(InputError::invalid("--amplitude needs at least one angle"));
    }
    let reports = amplitudes
        .iter()
        .map(|a| period_report(length, g.unwrap_or(DEFAULT_G), *a).map_err(InputError::invalid))
        .collect::<Result<Vec<_>, _>>()?;
    Ok((length, g, reports))
}

/// π to 40 digits, below and above: a rational amplitude is compared with
/// these, exactly, so that `3.141592653589793` (below π, though it is also
/// the double nearest π) is an angle and `3.1415926535897933` is not.
const PI_BELOW: &str = "3.141592653589793238462643383279502884197";
const PI_ABOVE: &str = "3.141592653589793238462643383279502884198";

/// Where an angle is against π in size.
enum AgainstPi {
    Below,
    /// Exactly π in size; `false` when only its double says so.
    Equal(bool),
    Above,
}

/// A release angle as typed (`pi/4`, `45°`, or in degrees with `degrees`),
/// in radians, refused unless it is strictly below π in size. Whether it
/// is π is decided exactly where the text allows: a rational multiple of π
/// (`pi`, `180°`, `180` with --degrees) or a rational number
/// (`3.141592653589793`, below π and accepted); anything else (`acos(-1)`)
/// by its double, which is refused as π when it is the double nearest π.
pub fn release_angle(what: &str, text: &str, degrees: bool) -> Result<f64, String> {
    use oscillate::symbolic::simplify::simplify;
    use oscillate::symbolic::{Expr, Number};
    let value = real(what, text)?;
    let radians = if degrees { value.to_radians() } else { value };
    let e = read_expression(text, &Context::new(Mode::Expression, &[]))
        .map_err(|err| format!("{what}: {err}"))?
        .value;
    let sign = |n: &Number| {
        if n.is_negative() {
            std::cmp::Ordering::Less
        } else if n.is_zero() {
            std::cmp::Ordering::Equal
        } else {
            std::cmp::Ordering::Greater
        }
    };
    let against =
        |n: &Number, bound: &str| Number::parse_literal(bound).map(|b| sign(&n.abs().sub(&b)));
    // The angle over π, exactly, when it is a rational number.
    let over_pi = simplify(&if degrees {
        Expr::div(e.clone(), Expr::int(180))
    } else {
        Expr::div(e.clone(), Expr::pi())
    });
    let place = match (&over_pi, simplify(&e)) {
        (Expr::Num(q), _) => match against(q, "1") {
            Some(std::cmp::Ordering::Less) => AgainstPi::Below,
            Some(std::cmp::Ordering::Equal) => AgainstPi::Equal(true),
            _ => AgainstPi::Above,
        },
        (_, Expr::Num(r)) if !degrees => {
            match (against(&r, PI_BELOW), against(&r, PI_ABOVE)) {
                (Some(std::cmp::Ordering::Less), _) => AgainstPi::Below,
                (_, Some(std::cmp::Ordering::Greater)) => AgainstPi::Above,
                // Within 1e-39 of π: as good as π.
                _ => AgainstPi::Equal(true),
            }
        }
        _ if radians.abs() < PI => AgainstPi::Below,
        _ if radians.abs() == PI => AgainstPi::Equal(false),
        _ => AgainstPi::Above,
    };
    let typed = if degrees {
        format!("{what} `{text}` (degrees)")
    } else {
        format!("{what} `{text}`")
    };
    match place {
        AgainstPi::Below => Ok(radians),
        AgainstPi::Equal(exactly) => Err(format!(
            "{typed} is π in size (180°){}: released from rest there, the pendulum stands upright at its unstable equilibrium (the inverted pendulum) and never swings, so it has no period; use an angle with |α| < π",
            if exactly { "" } else { " to double precision" }
        )),
        AgainstPi::Above => {
            let mut message = format!(
                "{typed} is {} rad, more than π (180°) in size: the pendulum would start past upright, the position of |α| − 2π, so it has no period as given; use an angle with |α| < π",
                significant(radians)
            );
            // An angle of a few dozen "radians" is almost always degrees
            // typed without their sign: say so, when as degrees it is one.
            let sign_typed = text.contains(oscillate::check::units::is_degree_sign);
            let dozens = value.abs() >= 2.0 * PI;
            if !degrees && !sign_typed && dozens && value.abs() < 180.0 {
                message.push_str(&format!(
                    "; if you meant {}°, type `{}°` or add --degrees (angles are in radians otherwise)",
                    significant(value),
                    significant(value)
                ));
            } else if !degrees && !sign_typed && value.abs() == 180.0 {
                message.push_str(
                    "; read as degrees it would be 180°, which is π: the inverted pendulum, which never swings either",
                );
            }
            Err(message)
        }
    }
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
