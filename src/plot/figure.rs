//! Line figures (x(t) curves, T(α) graphs) as plain data, and their rendering to SVG.
//!
//! A [`Figure`] is plain `Serialize` data: the numeric layers fill it in and
//! [`render_svg`] turns it into a self-contained SVG document. Rendering does no IO and is
//! deterministic: the same figure always gives the same bytes.
//!
//! # Why the SVG is written by hand rather than through plotters' chart API
//!
//! With `default-features = false` (no `ttf`, so no font libraries), plotters falls back to
//! a naive text layout (0.7 em per *byte*) and its chart-level text does work: captions,
//! tick labels, axis descriptions and the series legend all come out as escaped `<text>`
//! elements. What does not fit this crate is the rest of its SVG output: coordinates are
//! rounded to whole pixels, `DashedLineSeries` emits one `<line>` element per dash instead
//! of a `stroke-dasharray`, NaN coordinates are cast to pixel 0 instead of breaking the
//! line, and there is no way to tag elements so that tests can find a curve or a legend
//! entry. The figure here is simple (one plotting area, lines, ticks, text), so it is drawn
//! directly with the small writer in [`super::svg`], which keeps full control over those
//! points and needs only `std`.
//!
//! # Output structure
//!
//! Each unbroken run of a curve is one `<polyline class="curve" data-curve="I">`, where `I`
//! is the curve's index in [`Figure::curves`]; dashed curves carry `stroke-dasharray`.
//! Tick labels are `<text class="x-tick">` / `<text class="y-tick">`, legend labels
//! `<text class="legend-label">`, the title `<text class="title">` and the axis labels
//! `<text class="x-label">` / `<text class="y-label">`.
//!
//! # Example
//!
//! ```
//! use oscillate::plot::figure::{render_svg, Curve, Figure, LineStyle};
//!
//! let points: Vec<(f64, f64)> = (0..=100)
//!     .map(|i| {
//!         let t = i as f64 * 0.1;
//!         (t, 2.0 * (-0.5 * t).exp() * (1.3 * t).cos())
//!     })
//!     .collect();
//! let figure = Figure {
//!     title: "Damped spring".to_owned(),
//!     x_label: "t (s)".to_owned(),
//!     y_label: "x (m)".to_owned(),
//!     curves: vec![Curve {
//!         label: Some("c = 5: underdamped".to_owned()),
//!         points,
//!         style: LineStyle::Solid,
//!         color: None,
//!     }],
//!     x_range: None,
//!     y_range: None,
//! };
//! let svg = render_svg(&figure)?;
//! assert!(svg.contains("c = 5: underdamped"));
//! # Ok::<(), oscillate::plot::figure::PlotError>(())
//! ```

use std::fmt;

use super::svg::{
    clip_polyline, estimate_text_width, fmt_num, hidden_length, points_attr, Rect, SvgDoc, Ticks,
};

/// Width of every rendered figure, in pixels.
pub const WIDTH: u32 = 900;

/// Height of every rendered figure, in pixels.
pub const HEIGHT: u32 = 560;

/// The line colours, in the order they are handed out.
///
/// These are the eight colours of the Okabe–Ito palette, chosen because they stay
/// distinguishable for the common forms of colour blindness. They are reordered so that the
/// strongest colours on a white background come first and yellow, the weakest, comes last.
pub const PALETTE: [&str; 8] = [
    "#0072B2", // blue
    "#D55E00", // vermillion
    "#009E73", // bluish green
    "#CC79A7", // reddish purple
    "#E69F00", // orange
    "#56B4E9", // sky blue
    "#000000", // black
    "#F0E442", // yellow
];

/// How a curve's line is stroked.
#[derive(Debug, Clone, Copy, PartialEq, Eq, serde::Serialize)]
pub enum LineStyle {
    /// A continuous line, for the quantity being plotted.
    Solid,
    /// A dashed line, for guides such as an amplitude envelope or a reference period.
    Dashed,
}

/// One line of a figure: a polyline through `points`, in data coordinates.
#[derive(Debug, Clone, PartialEq, serde::Serialize)]
pub struct Curve {
    /// The legend text; `None` (or an empty string) means the curve has no legend entry.
    pub label: Option<String>,
    /// The points in drawing order. A point with a non-finite coordinate is not drawn and
    /// breaks the line there, so a curve may come out as several separate runs.
    pub points: Vec<(f64, f64)>,
    /// Solid or dashed.
    pub style: LineStyle,
    /// Index into [`PALETTE`] (taken modulo its length), so that related curves, such as a
    /// curve and its dashed envelope, can share a colour.
    ///
    /// `None` takes the next colour: the one after the highest index used by any earlier
    /// curve, explicit or automatic. So `[a: None, b: None, envelope of a: Some(0)]` and
    /// `[a: None, envelope of a: Some(0), b: None]` both give `b` the second colour.
    pub color: Option<usize>,
}

/// A line figure: a title, axis labels, curves and optional fixed axis ranges.
#[derive(Debug, Clone, PartialEq, serde::Serialize)]
pub struct Figure {
    /// Text centred above the plotting area; empty for none.
    pub title: String,
    /// Text below the x axis, e.g. `t (s)`; empty for none.
    pub x_label: String,
    /// Text beside the y axis, e.g. `x (m)`; empty for none.
    pub y_label: String,
    /// The curves, drawn in order (later curves paint over earlier ones).
    pub curves: Vec<Curve>,
    /// Fixed x range `(min, max)`; `None` fits the x values of all finite points exactly.
    pub x_range: Option<(f64, f64)>,
    /// Fixed y range `(min, max)`; `None` fits the y values of the finite points that fall
    /// inside the x range, with 5% padding above and below.
    pub y_range: Option<(f64, f64)>,
}

/// One of the two axes of a figure, as named in a [`PlotError`].
#[derive(Debug, Clone, Copy, PartialEq, Eq, serde::Serialize)]
pub enum Axis {
    /// The horizontal axis.
    X,
    /// The vertical axis.
    Y,
}

impl fmt::Display for Axis {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(match self {
            Axis::X => "x",
            Axis::Y => "y",
        })
    }
}

/// Why a figure could not be rendered.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum PlotError {
    /// [`Figure::curves`] is empty.
    #[error("the figure has no curves; add at least one curve to plot")]
    NoCurves,
    /// Every point of every curve has a NaN or infinite coordinate (or there are no points).
    #[error("no curve has a point with finite x and y; check the data for NaN or infinity")]
    NoFinitePoints,
    /// A given axis range is not two finite numbers with `min <= max`.
    #[error(
        "the {axis} range {min}..{max} is not usable; give two finite numbers with min <= max"
    )]
    InvalidRange {
        /// The axis whose range is wrong.
        axis: Axis,
        /// The given lower end.
        min: f64,
        /// The given upper end.
        max: f64,
    },
    /// The range (given or from the data) is wider than an `f64` can hold.
    #[error(
        "the {axis} values span more than a 64-bit float can hold; give a narrower {axis} range"
    )]
    RangeTooWide {
        /// The axis whose range overflows.
        axis: Axis,
    },
}

// Layout constants, in pixels. Font sizes are chosen so that the figure stays readable
// when shrunk to half size in a document.
const TITLE_SIZE: f64 = 18.0;
const LABEL_SIZE: f64 = 14.0;
const TICK_SIZE: f64 = 12.0;
const LEGEND_SIZE: f64 = 13.0;
const TICK_LENGTH: f64 = 5.0;
const LEGEND_ROW: f64 = 20.0;
const LEGEND_SAMPLE: f64 = 28.0;
const LEGEND_PAD: f64 = 10.0;

/// Fraction of the y data span added above and below when the y range is computed.
const Y_PADDING: f64 = 0.05;

/// Normalised coordinates are clamped to this magnitude before clipping: a point that is
/// absurdly far outside the plot (or overflowed to infinity) then still gives finite
/// clipping arithmetic, and the visible part of its segment changes by far less than a
/// pixel.
const FAR_AWAY: f64 = 1e300;

/// Renders `figure` as a standalone SVG document of [`WIDTH`] × [`HEIGHT`] pixels.
///
/// Never panics: NaN and infinite coordinates break a curve into separate runs, points
/// outside a given range are clipped at the frame, and a range of zero width (a single
/// point, a constant curve, or `min == max` given) is widened around its centre.
///
/// # Errors
///
/// [`PlotError::NoCurves`] if there are no curves, [`PlotError::NoFinitePoints`] if no
/// point is finite, [`PlotError::InvalidRange`] for a given range that is not finite or is
/// reversed, and [`PlotError::RangeTooWide`] when a range's width overflows `f64`.
pub fn render_svg(figure: &Figure) -> Result<String, PlotError> {
    if figure.curves.is_empty() {
        return Err(PlotError::NoCurves);
    }
    let runs: Vec<Vec<Vec<(f64, f64)>>> = figure
        .curves
        .iter()
        .map(|c| finite_runs(&c.points))
        .collect();
    let all_points = || runs.iter().flatten().flatten().copied();

    let x_data = min_max(all_points().map(|p| p.0)).ok_or(PlotError::NoFinitePoints)?;
    let (x_lo, x_hi) = resolve_range(Axis::X, figure.x_range, x_data, 0.0)?;
    // The y range fits what is visible inside the x range, so that zooming in on x also
    // zooms in on y; if nothing is visible, it falls back to all points.
    let y_data = min_max(
        all_points()
            .filter(|p| p.0 >= x_lo && p.0 <= x_hi)
            .map(|p| p.1),
    )
    .or_else(|| min_max(all_points().map(|p| p.1)))
    .ok_or(PlotError::NoFinitePoints)?;
    let (y_lo, y_hi) = resolve_range(Axis::Y, figure.y_range, y_data, Y_PADDING)?;

    let y_ticks = Ticks::new(y_lo, y_hi, 6);
    let y_tick_width = y_ticks
        .labels
        .iter()
        .map(|l| estimate_text_width(l, TICK_SIZE))
        .fold(0.0, f64::max);

    // Margins grow with what they must hold, so long tick labels never run off the canvas.
    let top = if figure.title.is_empty() { 20.0 } else { 50.0 };
    let bottom = if figure.x_label.is_empty() {
        36.0
    } else {
        62.0
    };
    let y_label_room = if figure.y_label.is_empty() { 0.0 } else { 26.0 };
    let left = 16.0 + y_label_room + y_tick_width + TICK_LENGTH + 6.0;
    let width = f64::from(WIDTH);
    let height = f64::from(HEIGHT);

    // x ticks: as many as fit without their labels touching, at most about eight.
    let plot_right_guess = width - 30.0;
    let mut x_ticks = Ticks::new(x_lo, x_hi, 8);
    for target in [6, 4, 3, 2] {
        if x_ticks.fits(plot_right_guess - left, x_hi - x_lo, TICK_SIZE) {
            break;
        }
        x_ticks = Ticks::new(x_lo, x_hi, target);
    }
    let last_x_half = x_ticks
        .labels
        .last()
        .map_or(0.0, |l| estimate_text_width(l, TICK_SIZE) / 2.0);
    let right = f64::max(24.0, last_x_half + 8.0);

    let plot = Rect {
        x0: left,
        y0: top,
        x1: width - right,
        y1: height - bottom,
    };
    let to_px = |u: f64, v: f64| (plot.x0 + u * plot.w(), plot.y1 - v * plot.h());

    let mut doc = SvgDoc::new(WIDTH, HEIGHT);

    // Grid first, so that everything else paints over it.
    doc.open_group(&[
        ("class", "grid".into()),
        ("stroke", "#e0e0e0".into()),
        ("stroke-width", "1".into()),
    ]);
    for &t in &x_ticks.values {
        let (px, _) = to_px((t - x_lo) / (x_hi - x_lo), 0.0);
        doc.element("line", &line_attrs(px, plot.y0, px, plot.y1));
    }
    for &t in &y_ticks.values {
        let (_, py) = to_px(0.0, (t - y_lo) / (y_hi - y_lo));
        doc.element("line", &line_attrs(plot.x0, py, plot.x1, py));
    }
    doc.close_group();

    // Curves: map to the unit square, clip to it, then map to pixels.
    let colors = assign_colors(&figure.curves);
    let unit = Rect {
        x0: 0.0,
        y0: 0.0,
        x1: 1.0,
        y1: 1.0,
    };
    let mut drawn: Vec<Vec<(f64, f64)>> = Vec::new();
    doc.open_group(&[("class", "curves".into()), ("fill", "none".into())]);
    for (index, (curve, curve_runs)) in figure.curves.iter().zip(&runs).enumerate() {
        for run in curve_runs {
            let normalised: Vec<(f64, f64)> = run
                .iter()
                .map(|&(x, y)| {
                    (
                        clamp_far((x - x_lo) / (x_hi - x_lo)),
                        clamp_far((y - y_lo) / (y_hi - y_lo)),
                    )
                })
                .collect();
            for visible in clip_polyline(&normalised, &unit) {
                let pixels: Vec<(f64, f64)> = visible.iter().map(|&(u, v)| to_px(u, v)).collect();
                let mut attrs = vec![
                    ("class", "curve".to_owned()),
                    ("data-curve", index.to_string()),
                    ("stroke", colors[index].to_owned()),
                ];
                attrs.extend(stroke_attrs(curve.style));
                attrs.push(("points", points_attr(&pixels)));
                doc.element("polyline", &attrs);
                drawn.push(pixels);
            }
        }
    }
    doc.close_group();

    // Frame, ticks and tick labels.
    doc.element(
        "rect",
        &[
            ("class", "frame".into()),
            ("x", fmt_num(plot.x0)),
            ("y", fmt_num(plot.y0)),
            ("width", fmt_num(plot.w())),
            ("height", fmt_num(plot.h())),
            ("fill", "none".into()),
            ("stroke", "#000000".into()),
            ("stroke-width", "1".into()),
        ],
    );
    doc.open_group(&[
        ("class", "ticks".into()),
        ("stroke", "#000000".into()),
        ("stroke-width", "1".into()),
    ]);
    for &t in &x_ticks.values {
        let (px, _) = to_px((t - x_lo) / (x_hi - x_lo), 0.0);
        doc.element("line", &line_attrs(px, plot.y1, px, plot.y1 + TICK_LENGTH));
    }
    for &t in &y_ticks.values {
        let (_, py) = to_px(0.0, (t - y_lo) / (y_hi - y_lo));
        doc.element("line", &line_attrs(plot.x0 - TICK_LENGTH, py, plot.x0, py));
    }
    doc.close_group();
    for (&t, label) in x_ticks.values.iter().zip(&x_ticks.labels) {
        let (px, _) = to_px((t - x_lo) / (x_hi - x_lo), 0.0);
        let y = plot.y1 + TICK_LENGTH + 4.0 + TICK_SIZE;
        doc.text(label, &text_attrs("x-tick", px, y, "middle", TICK_SIZE));
    }
    for (&t, label) in y_ticks.values.iter().zip(&y_ticks.labels) {
        let (_, py) = to_px(0.0, (t - y_lo) / (y_hi - y_lo));
        // 0.35 em below the tick centres the digits' x-height on it.
        let x = plot.x0 - TICK_LENGTH - 4.0;
        doc.text(
            label,
            &text_attrs("y-tick", x, py + 0.35 * TICK_SIZE, "end", TICK_SIZE),
        );
    }

    // Title and axis labels.
    if !figure.title.is_empty() {
        let mut attrs = text_attrs("title", width / 2.0, 32.0, "middle", TITLE_SIZE);
        attrs.push(("font-weight", "bold".into()));
        doc.text(&figure.title, &attrs);
    }
    if !figure.x_label.is_empty() {
        let x = (plot.x0 + plot.x1) / 2.0;
        doc.text(
            &figure.x_label,
            &text_attrs("x-label", x, height - 16.0, "middle", LABEL_SIZE),
        );
    }
    if !figure.y_label.is_empty() {
        let (x, y) = (22.0, (plot.y0 + plot.y1) / 2.0);
        let mut attrs = text_attrs("y-label", x, y, "middle", LABEL_SIZE);
        attrs.push((
            "transform",
            format!("rotate(-90 {} {})", fmt_num(x), fmt_num(y)),
        ));
        doc.text(&figure.y_label, &attrs);
    }

    draw_legend(&mut doc, figure, &colors, &plot, &drawn);
    Ok(doc.finish())
}

/// Draws the legend where it hides the least of the curves (inside the plotting area, so
/// that the plot keeps its full width), on a translucent background so that whatever it
/// does cover stays faintly visible.
fn draw_legend(
    doc: &mut SvgDoc,
    figure: &Figure,
    colors: &[&'static str],
    plot: &Rect,
    drawn: &[Vec<(f64, f64)>],
) {
    let entries: Vec<(usize, &str)> = figure
        .curves
        .iter()
        .enumerate()
        .filter_map(|(i, c)| match c.label.as_deref() {
            Some(label) if !label.is_empty() => Some((i, label)),
            _ => None,
        })
        .collect();
    if entries.is_empty() {
        return;
    }
    let text_width = entries
        .iter()
        .map(|(_, l)| estimate_text_width(l, LEGEND_SIZE))
        .fold(0.0, f64::max);
    let box_w = LEGEND_PAD + LEGEND_SAMPLE + 8.0 + text_width + LEGEND_PAD;
    let box_h = entries.len() as f64 * LEGEND_ROW + LEGEND_PAD;
    let inset = 10.0;
    let (left_x, right_x) = (plot.x0 + inset, plot.x1 - inset - box_w);
    let (top_y, bottom_y) = (plot.y0 + inset, plot.y1 - inset - box_h);
    // Candidate places, in order of preference on ties: the four corners first (upper
    // right is where readers look, and decaying curves leave it empty), then the edge
    // middles and the centre. The winner hides the least curve length.
    let (centre_x, middle_y) = ((left_x + right_x) / 2.0, (top_y + bottom_y) / 2.0);
    let candidates = [
        (right_x, top_y),
        (left_x, top_y),
        (right_x, bottom_y),
        (left_x, bottom_y),
        (centre_x, top_y),
        (centre_x, bottom_y),
        (right_x, middle_y),
        (left_x, middle_y),
        (centre_x, middle_y),
    ];
    let mut best = candidates[0];
    let mut best_cost = f64::INFINITY;
    for &(x, y) in &candidates {
        let area = Rect {
            x0: x,
            y0: y,
            x1: x + box_w,
            y1: y + box_h,
        };
        let cost: f64 = drawn.iter().map(|run| hidden_length(run, &area)).sum();
        // Half a pixel of slack so that rounding noise never beats the preference order.
        if cost < best_cost - 0.5 {
            best_cost = cost;
            best = (x, y);
        }
    }
    let (bx, by) = best;

    doc.open_group(&[("class", "legend".into())]);
    doc.element(
        "rect",
        &[
            ("x", fmt_num(bx)),
            ("y", fmt_num(by)),
            ("width", fmt_num(box_w)),
            ("height", fmt_num(box_h)),
            ("fill", "#ffffff".into()),
            ("fill-opacity", "0.85".into()),
            ("stroke", "#999999".into()),
            ("stroke-width", "1".into()),
        ],
    );
    for (row, &(index, label)) in entries.iter().enumerate() {
        let cy = by + LEGEND_PAD / 2.0 + (row as f64 + 0.5) * LEGEND_ROW;
        let sx = bx + LEGEND_PAD;
        let mut attrs = line_attrs(sx, cy, sx + LEGEND_SAMPLE, cy);
        attrs.push(("stroke", colors[index].to_owned()));
        attrs.extend(stroke_attrs(figure.curves[index].style));
        doc.element("line", &attrs);
        let tx = sx + LEGEND_SAMPLE + 8.0;
        doc.text(
            label,
            &text_attrs(
                "legend-label",
                tx,
                cy + 0.35 * LEGEND_SIZE,
                "start",
                LEGEND_SIZE,
            ),
        );
    }
    doc.close_group();
}

/// Attributes shared by every curve of a style (also used for its legend sample).
fn stroke_attrs(style: LineStyle) -> Vec<(&'static str, String)> {
    let mut attrs = vec![
        ("stroke-linejoin", "round".to_owned()),
        ("stroke-linecap", "round".to_owned()),
    ];
    match style {
        LineStyle::Solid => attrs.push(("stroke-width", "2".to_owned())),
        LineStyle::Dashed => {
            attrs.push(("stroke-width", "1.5".to_owned()));
            // Round caps lengthen each dash by the stroke width, hence the long gap.
            attrs.push(("stroke-dasharray", "7 6".to_owned()));
        }
    }
    attrs
}

fn line_attrs(x1: f64, y1: f64, x2: f64, y2: f64) -> Vec<(&'static str, String)> {
    vec![
        ("x1", fmt_num(x1)),
        ("y1", fmt_num(y1)),
        ("x2", fmt_num(x2)),
        ("y2", fmt_num(y2)),
    ]
}

fn text_attrs(class: &str, x: f64, y: f64, anchor: &str, size: f64) -> Vec<(&'static str, String)> {
    vec![
        ("class", class.to_owned()),
        ("x", fmt_num(x)),
        ("y", fmt_num(y)),
        ("text-anchor", anchor.to_owned()),
        ("font-size", fmt_num(size)),
        ("fill", "#000000".to_owned()),
    ]
}

/// Gives each curve its palette colour; see [`Curve::color`] for the rule.
fn assign_colors(curves: &[Curve]) -> Vec<&'static str> {
    let mut next = 0usize;
    curves
        .iter()
        .map(|c| {
            let index = match c.color {
                Some(i) => i,
                None => next,
            };
            next = next.max(index.saturating_add(1));
            PALETTE[index % PALETTE.len()]
        })
        .collect()
}

/// Splits `points` into maximal runs of consecutive points whose coordinates are finite.
fn finite_runs(points: &[(f64, f64)]) -> Vec<Vec<(f64, f64)>> {
    let mut runs = Vec::new();
    let mut current = Vec::new();
    for &(x, y) in points {
        if x.is_finite() && y.is_finite() {
            current.push((x, y));
        } else if !current.is_empty() {
            runs.push(std::mem::take(&mut current));
        }
    }
    if !current.is_empty() {
        runs.push(current);
    }
    runs
}

fn min_max(values: impl Iterator<Item = f64>) -> Option<(f64, f64)> {
    values.fold(None, |acc, v| match acc {
        None => Some((v, v)),
        Some((lo, hi)) => Some((lo.min(v), hi.max(v))),
    })
}

/// Decides an axis range from the given one or from the data's `(min, max)`.
fn resolve_range(
    axis: Axis,
    given: Option<(f64, f64)>,
    data: (f64, f64),
    padding: f64,
) -> Result<(f64, f64), PlotError> {
    let (lo, hi) = match given {
        Some((min, max)) => {
            if !(min.is_finite() && max.is_finite() && min <= max) {
                return Err(PlotError::InvalidRange { axis, min, max });
            }
            (min, max)
        }
        None => {
            let (min, max) = data;
            let pad = (max - min) * padding;
            let (lo, hi) = (min - pad, max + pad);
            // Near the ends of f64, padding could overflow; the unpadded range still works.
            if (hi - lo).is_finite() {
                (lo, hi)
            } else {
                (min, max)
            }
        }
    };
    if !(hi - lo).is_finite() {
        return Err(PlotError::RangeTooWide { axis });
    }
    Ok(widen_if_degenerate(lo, hi))
}

/// Widens a range too narrow to draw: zero width, or so narrow relative to its magnitude
/// (or in absolute terms) that tick steps would be lost in rounding.
fn widen_if_degenerate(lo: f64, hi: f64) -> (f64, f64) {
    let magnitude = lo.abs().max(hi.abs());
    let span = hi - lo;
    if span > magnitude * 1e-9 && span > f64::MIN_POSITIVE * 1e10 {
        return (lo, hi);
    }
    let centre = lo / 2.0 + hi / 2.0;
    let half = (centre.abs() * 0.05).max(1.0);
    let clamp = |v: f64| v.clamp(-f64::MAX, f64::MAX);
    (clamp(centre - half), clamp(centre + half))
}

fn clamp_far(v: f64) -> f64 {
    // `(x - lo) / span` cannot be NaN (both operands are finite or the numerator is an
    // overflowed infinity over a positive span), so clamping covers every case.
    v.clamp(-FAR_AWAY, FAR_AWAY)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn colours_follow_explicit_indices() {
        let c = |color| Curve {
            label: None,
            points: vec![],
            style: LineStyle::Solid,
            color,
        };
        let got = assign_colors(&[c(None), c(Some(0)), c(None), c(Some(9))]);
        assert_eq!(got, [PALETTE[0], PALETTE[0], PALETTE[1], PALETTE[1]]);
    }

    #[test]
    fn degenerate_ranges_widen() {
        assert_eq!(widen_if_degenerate(3.0, 3.0), (2.0, 4.0));
        let (lo, hi) = widen_if_degenerate(f64::MAX, f64::MAX);
        assert!(lo < hi && hi.is_finite());
    }
}
