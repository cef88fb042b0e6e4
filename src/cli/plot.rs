//! `oscillate plot`: x(t) curves, T(α), and the nonlinear pendulum, to SVG.

use super::args::parse_params;
use super::files::write_atomically;
use super::numbers::{list, real};
use super::output::{ExitCode, Output};
use oscillate::grade::exercise::Exercise;
use oscillate::numeric::integrate::IntegrateError;
use oscillate::ode::both_initial_values;
use oscillate::plot::figure::{render_svg, Figure};
use oscillate::plot::motion::{
    motion_figure, pendulum_figure, period_figure, FigureError, MotionPlot,
};
use std::path::{Path, PathBuf};

/// Arguments of `oscillate plot`.
#[derive(clap::Args, Debug)]
#[command(
    args_conflicts_with_subcommands = true,
    subcommand_negates_reqs = true,
    after_help = "Examples:\n  oscillate plot \"10x'' + c*x' + 10x = 0\" --x0 10 --v0 0 --vary c=0,5,10,20,25,30 --out p3.svg\n  oscillate plot \"10x'' + 20x' + k*x = 0\" --x0 10 --v0 0 --vary k=2,5,10,15 --out p4.svg\n  oscillate plot period --length 0.5 --out period.svg\n  oscillate plot pendulum --length 1 --amplitude 2.5 --out pendulum.svg"
)]
pub struct PlotArgs {
    #[command(subcommand)]
    kind: Option<Kind>,
    /// The equation whose solution x(t) is drawn.
    #[arg(allow_hyphen_values = true, required = true)]
    equation: Option<String>,
    /// x(0) (or typed after the equation: `x'' + 4x = 0, x(0) = 1, x'(0) = 0`).
    #[arg(long, allow_hyphen_values = true, value_name = "EXPR")]
    x0: Option<String>,
    /// x'(0).
    #[arg(long, allow_hyphen_values = true, value_name = "EXPR")]
    v0: Option<String>,
    /// A value for a symbol: NAME=EXPR (repeatable).
    #[arg(long = "param", value_name = "NAME=EXPR", allow_hyphen_values = true)]
    params: Vec<String>,
    /// One curve per value of a symbol: NAME=V1,V2,... (at most 32 values).
    #[arg(long, value_name = "NAME=V1,V2,...", allow_hyphen_values = true)]
    vary: Option<String>,
    /// The end of the time axis (default: long enough for the slowest mode
    /// to settle, or three periods).
    #[arg(long, allow_hyphen_values = true, value_name = "EXPR")]
    until: Option<String>,
    /// Draw the envelope ±R·e^(−bt) of underdamped curves, dashed (b = c/(2m)).
    #[arg(long)]
    envelope: bool,
    /// The SVG file to write (`-`: standard output).
    #[arg(long, value_name = "FILE.svg", required = true)]
    out: Option<PathBuf>,
}

#[derive(clap::Subcommand, Debug)]
enum Kind {
    /// The period T against the amplitude α, with the small-angle line.
    Period {
        /// The length l.
        #[arg(long, allow_hyphen_values = true, value_name = "EXPR")]
        length: String,
        /// The acceleration of gravity (default 9.8).
        #[arg(long, allow_hyphen_values = true, value_name = "EXPR")]
        g: Option<String>,
        /// The smallest amplitude (default −π/4).
        #[arg(long, allow_hyphen_values = true, value_name = "EXPR")]
        from: Option<String>,
        /// The largest amplitude (default π/4).
        #[arg(long, allow_hyphen_values = true, value_name = "EXPR")]
        to: Option<String>,
        /// The SVG file to write (`-`: standard output).
        #[arg(long, value_name = "FILE.svg")]
        out: PathBuf,
    },
    /// The nonlinear pendulum θ(t) against its linearisation.
    Pendulum {
        /// The length l.
        #[arg(long, allow_hyphen_values = true, value_name = "EXPR")]
        length: String,
        /// The release angle α (radians).
        #[arg(long, allow_hyphen_values = true, value_name = "EXPR")]
        amplitude: String,
        /// The acceleration of gravity (default 9.8).
        #[arg(long, allow_hyphen_values = true, value_name = "EXPR")]
        g: Option<String>,
        /// The end of the time axis (default five small-angle periods).
        #[arg(long, allow_hyphen_values = true, value_name = "EXPR")]
        until: Option<String>,
        /// The SVG file to write (`-`: standard output).
        #[arg(long, value_name = "FILE.svg")]
        out: PathBuf,
    },
}

/// An optional expression argument as a number.
pub fn optional(what: &str, text: Option<&str>) -> Result<Option<f64>, String> {
    text.map(|t| real(what, t)).transpose()
}

/// The most values `--vary` takes ([`oscillate::plot::MOST_CURVES`]).
pub const MOST_VARIED: usize = oscillate::plot::MOST_CURVES;

/// Parses `NAME=V1,V2,...`.
pub fn parse_vary(text: &str) -> Result<(String, Vec<f64>), String> {
    let (name, values) = text.split_once('=').ok_or_else(|| {
        format!("--vary {text} needs the form NAME=V1,V2,..., as in --vary c=0,5,10")
    })?;
    let name = name.trim();
    if name.is_empty() || !name.chars().all(|c| c.is_alphanumeric() || c == '_') {
        return Err(format!("--vary: `{name}` is not a symbol name"));
    }
    let values = list(&format!("--vary {name}"), values)?;
    if values.is_empty() {
        return Err(format!("--vary {name}= needs at least one value"));
    }
    if values.len() > MOST_VARIED {
        return Err(format!(
            "--vary {name}= has {} values; at most {MOST_VARIED} curves are drawn in one figure",
            values.len()
        ));
    }
    Ok((name.to_string(), values))
}

/// Writes the figure to `path`, or to standard output for `-`.
fn write(figure: &Figure, path: &Path, out: &mut Output) -> Result<(), String> {
    let svg = render_svg(figure).map_err(|e| e.to_string())?;
    if path.as_os_str() == "-" {
        out.print(&svg);
        return Ok(());
    }
    write_atomically(path, svg.as_bytes())?;
    out.note(&format!(
        "wrote {} ({} curves)",
        path.display(),
        figure.curves.len()
    ));
    Ok(())
}

/// Runs `oscillate plot`.
pub fn run(args: PlotArgs, out: &mut Output) -> ExitCode {
    match plot(args, out) {
        Ok(()) => ExitCode::Success,
        Err(message) => {
            out.error(&message);
            ExitCode::BadInput
        }
    }
}

/// One x(t) figure request, as typed: what `plot EQUATION` and
/// `/api/plot` both draw.
pub struct MotionRequest<'a> {
    /// The equation, perhaps with its initial values typed after it.
    pub equation: &'a str,
    /// x(0), unless typed after the equation.
    pub x0: Option<&'a str>,
    /// x'(0), unless typed after the equation.
    pub v0: Option<&'a str>,
    /// `(name, value)` parameter values.
    pub params: &'a [(String, String)],
    /// `NAME=V1,V2,...`: one curve per value.
    pub vary: Option<&'a str>,
    /// The end of the time axis.
    pub until: Option<&'a str>,
    /// Whether to draw the envelopes of underdamped curves.
    pub envelope: bool,
}

/// The x(t) figure of a request.
pub fn motion(r: &MotionRequest<'_>) -> Result<Figure, String> {
    let (equation, x0, v0) =
        both_initial_values(r.equation, r.x0, r.v0).map_err(|e| e.to_string())?;
    let vary = r.vary.map(parse_vary).transpose()?;
    let until = optional("--until", r.until)?;
    motion_figure(&MotionPlot {
        equation,
        x0: x0.text,
        v0: v0.text,
        params: r.params,
        vary: vary.as_ref().map(|(n, v)| (n.as_str(), v.as_slice())),
        until,
        envelope: r.envelope,
        title: None,
    })
    .map_err(|e| e.to_string())
}

/// The T(α) figure: `length`, `g` (default 9.8), amplitudes from `from`
/// to `to` (default ±π/4), all as typed.
pub fn period(
    length: &str,
    g: Option<&str>,
    from: Option<&str>,
    to: Option<&str>,
) -> Result<Figure, String> {
    let length = real("--length", length)?;
    let g = optional("--g", g)?.unwrap_or(super::period::DEFAULT_G);
    let from = optional("--from", from)?.unwrap_or(-std::f64::consts::FRAC_PI_4);
    let to = optional("--to", to)?.unwrap_or(std::f64::consts::FRAC_PI_4);
    period_figure(length, g, from, to).map_err(|e| e.to_string())
}

/// The nonlinear pendulum against its linearisation, all as typed.
pub fn pendulum(
    length: &str,
    amplitude: &str,
    g: Option<&str>,
    until: Option<&str>,
) -> Result<Figure, String> {
    let length = real("--length", length)?;
    let amplitude = super::period::release_angle("--amplitude", amplitude, false)?;
    let g = optional("--g", g)?.unwrap_or(super::period::DEFAULT_G);
    let until = optional("--until", until)?;
    pendulum_figure(length, g, amplitude, until).map_err(|e| match e {
        // The figure has 2000 rows over --until and no --step: a shorter
        // span is what helps (or a longer, slower pendulum).
        FigureError::Integrate(
            e @ (IntegrateError::StepLimit { .. } | IntegrateError::TotalStepLimit { .. }),
        ) => format!(
            "{e}; ask for a shorter --until (or a longer --length: a short pendulum swings fast)"
        ),
        e => e.to_string(),
    })
}

fn plot(args: PlotArgs, sink: &mut Output) -> Result<(), String> {
    match args.kind {
        Some(Kind::Period {
            length,
            g,
            from,
            to,
            out,
        }) => write(
            &period(&length, g.as_deref(), from.as_deref(), to.as_deref())?,
            &out,
            sink,
        ),
        Some(Kind::Pendulum {
            length,
            amplitude,
            g,
            until,
            out,
        }) => write(
            &pendulum(&length, &amplitude, g.as_deref(), until.as_deref())?,
            &out,
            sink,
        ),
        None => {
            let (Some(equation), Some(out)) = (args.equation, args.out) else {
                return Err("give the equation and --out".to_string());
            };
            let params = parse_params(&args.params)?;
            super::args::refuse_unknown_params(
                &params,
                &equation,
                args.x0.as_deref(),
                args.v0.as_deref(),
                &[args.until.as_deref().unwrap_or("0")],
            )?;
            let figure = motion(&MotionRequest {
                equation: &equation,
                x0: args.x0.as_deref(),
                v0: args.v0.as_deref(),
                params: &params,
                vary: args.vary.as_deref(),
                until: args.until.as_deref(),
                envelope: args.envelope,
            })?;
            write(&figure, &out, sink)
        }
    }
}

/// Writes the figure of an exercise (its `figure` table) into `dir` as
/// `<id>.svg`.
pub fn exercise_figures(exercise: &Exercise, dir: &Path, out: &mut Output) -> Result<(), String> {
    let Some(spec) = &exercise.figure else {
        return Err(format!("exercise `{}` has no figure", exercise.id));
    };
    let (Some(equation), Some(x0), Some(v0)) = (&spec.equation, &spec.x0, &spec.v0) else {
        return Err(format!(
            "the figure of `{}` needs equation, x0 and v0",
            exercise.id
        ));
    };
    std::fs::create_dir_all(dir).map_err(|e| format!("{}: cannot create: {e}", dir.display()))?;
    let params: Vec<(String, String)> = spec
        .params
        .iter()
        .map(|(k, v)| (k.clone(), v.clone()))
        .collect();
    let figure = motion_figure(&MotionPlot {
        equation,
        x0,
        v0,
        params: &params,
        vary: spec.vary.as_deref().map(|n| (n, spec.values.as_slice())),
        until: spec.until,
        envelope: false,
        title: spec.title.as_deref(),
    })
    .map_err(|e| e.to_string())?;
    write(&figure, &dir.join(format!("{}.svg", exercise.id)), out)
}
