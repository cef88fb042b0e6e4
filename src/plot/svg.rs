//! The drawing toolkit under [`super::figure`]: XML escaping, fixed number formatting, an
//! SVG element builder, line clipping and "nice" axis ticks.
//!
//! These pieces know nothing about curves or legends; they are kept apart from the figure
//! layout so that each can be tested on its own and reused by other SVG output.
//!
//! Everything here is deterministic on purpose: numbers are printed with a fixed number of
//! decimals, attributes are written in the order the caller gives them, and nothing is
//! looked up in a hash map, so the same drawing calls always give the same bytes.

use std::fmt::Write as _;

/// Escapes `text` for use in SVG character data or in a double-quoted attribute value.
///
/// The five XML special characters become entities. Characters that XML 1.0 forbids
/// outright (C0 controls other than whitespace, U+FFFE, U+FFFF) become U+FFFD, and tab,
/// newline and carriage return become spaces, because a figure label is a single line and
/// a stray control character from user data must not make the whole document unreadable.
pub fn escape_xml(text: &str) -> String {
    let mut out = String::with_capacity(text.len());
    for c in text.chars() {
        match c {
            '&' => out.push_str("&amp;"),
            '<' => out.push_str("&lt;"),
            '>' => out.push_str("&gt;"),
            '"' => out.push_str("&quot;"),
            '\'' => out.push_str("&apos;"),
            '\t' | '\n' | '\r' => out.push(' '),
            c if (c as u32) < 0x20 || c == '\u{FFFE}' || c == '\u{FFFF}' => out.push('\u{FFFD}'),
            c => out.push(c),
        }
    }
    out
}

/// Formats a coordinate or length with at most two decimals and no trailing zeros.
///
/// Two decimals is a hundredth of a pixel, far below what any viewer can show, and a fixed
/// precision keeps the output byte-for-byte reproducible. Non-finite values (which callers
/// should never pass) print as `0` rather than as `NaN`, which would be invalid SVG.
pub fn fmt_num(value: f64) -> String {
    if !value.is_finite() {
        return "0".to_owned();
    }
    let mut s = format!("{value:.2}");
    if s.contains('.') {
        while s.ends_with('0') {
            s.pop();
        }
        if s.ends_with('.') {
            s.pop();
        }
    }
    // Rounding a tiny negative number gives "-0", which is correct but noisy.
    if s == "-0" {
        s = "0".to_owned();
    }
    s
}

/// Estimated width in pixels of `text` set in a sans-serif font of `font_size` pixels.
///
/// There is no font library here (a hard requirement of the crate), so this is a crude
/// average of 0.6 em per character, counted in `char`s rather than bytes so that Greek
/// letters and other non-ASCII labels are not over-estimated. It only feeds layout
/// decisions (margins, legend box size) where a generous estimate is harmless.
pub fn estimate_text_width(text: &str, font_size: f64) -> f64 {
    text.chars().count() as f64 * font_size * 0.6
}

/// An SVG document under construction.
///
/// Elements are appended in drawing order (later elements paint over earlier ones), one
/// element per line, so that tests and people reading a diff can count and find them.
#[derive(Debug)]
pub struct SvgDoc {
    buf: String,
    depth: usize,
}

impl SvgDoc {
    /// Starts a document of `width` × `height` pixels with a white background.
    ///
    /// The background is an explicit rectangle because a transparent SVG turned into a PNG
    /// (or shown in a dark-themed viewer) would hide black axes and text.
    pub fn new(width: u32, height: u32) -> Self {
        let mut doc = SvgDoc {
            buf: String::new(),
            depth: 0,
        };
        // `write!` into a String cannot fail, so its result is ignored throughout.
        let _ = writeln!(
            doc.buf,
            "<svg xmlns=\"http://www.w3.org/2000/svg\" width=\"{width}\" height=\"{height}\" \
             viewBox=\"0 0 {width} {height}\" font-family=\"sans-serif\">"
        );
        doc.depth = 1;
        doc.element(
            "rect",
            &[
                ("width", width.to_string()),
                ("height", height.to_string()),
                ("fill", "#ffffff".to_owned()),
            ],
        );
        doc
    }

    fn indent(&mut self) {
        for _ in 0..self.depth {
            self.buf.push_str("  ");
        }
    }

    fn push_attrs(&mut self, attrs: &[(&str, String)]) {
        for (name, value) in attrs {
            let _ = write!(self.buf, " {name}=\"{}\"", escape_xml(value));
        }
    }

    /// Appends an empty element `<name a="v" .../>`; attribute values are escaped.
    pub fn element(&mut self, name: &str, attrs: &[(&str, String)]) {
        self.indent();
        self.buf.push('<');
        self.buf.push_str(name);
        self.push_attrs(attrs);
        self.buf.push_str("/>\n");
    }

    /// Appends a `<text>` element whose content is `content`, escaped.
    pub fn text(&mut self, content: &str, attrs: &[(&str, String)]) {
        self.indent();
        self.buf.push_str("<text");
        self.push_attrs(attrs);
        self.buf.push('>');
        self.buf.push_str(&escape_xml(content));
        self.buf.push_str("</text>\n");
    }

    /// Opens a `<g>` group; every call must be matched by [`SvgDoc::close_group`].
    pub fn open_group(&mut self, attrs: &[(&str, String)]) {
        self.indent();
        self.buf.push_str("<g");
        self.push_attrs(attrs);
        self.buf.push_str(">\n");
        self.depth += 1;
    }

    /// Closes the innermost open `<g>` group.
    pub fn close_group(&mut self) {
        self.depth = self.depth.saturating_sub(1);
        self.indent();
        self.buf.push_str("</g>\n");
    }

    /// Closes any groups left open and the `<svg>` element, and returns the document.
    pub fn finish(mut self) -> String {
        while self.depth > 1 {
            self.close_group();
        }
        self.buf.push_str("</svg>\n");
        self.buf
    }
}

/// Formats a list of pixel points as the value of a `points` attribute: `x,y x,y ...`.
///
/// Consecutive points that format identically are written once: a dense curve often maps
/// many samples to the same hundredth of a pixel, and repeating them only bloats the file.
/// A single point is written twice so that the polyline still has a (zero-length) segment
/// that round line caps render as a dot.
pub fn points_attr(points: &[(f64, f64)]) -> String {
    let mut out = String::new();
    let mut last: Option<String> = None;
    let mut count = 0usize;
    for &(x, y) in points {
        let pair = format!("{},{}", fmt_num(x), fmt_num(y));
        if last.as_deref() == Some(pair.as_str()) {
            continue;
        }
        if !out.is_empty() {
            out.push(' ');
        }
        out.push_str(&pair);
        last = Some(pair);
        count += 1;
    }
    if count == 1 {
        if let Some(pair) = last {
            out.push(' ');
            out.push_str(&pair);
        }
    }
    out
}

/// An axis-aligned rectangle; `y` grows downwards in pixel space and upwards in the unit
/// square, which does not matter for clipping.
#[derive(Debug, Clone, Copy)]
pub(crate) struct Rect {
    pub(crate) x0: f64,
    pub(crate) y0: f64,
    pub(crate) x1: f64,
    pub(crate) y1: f64,
}

impl Rect {
    pub(crate) fn w(&self) -> f64 {
        self.x1 - self.x0
    }
    pub(crate) fn h(&self) -> f64 {
        self.y1 - self.y0
    }
    pub(crate) fn contains(&self, (x, y): (f64, f64)) -> bool {
        x >= self.x0 && x <= self.x1 && y >= self.y0 && y <= self.y1
    }
}

/// Liang–Barsky: the parameter interval `[t0, t1]` of the segment `p + t (q - p)` that lies
/// inside `rect`, or `None` if the segment misses it. Inputs must be finite.
pub(crate) fn clip_segment(p: (f64, f64), q: (f64, f64), rect: &Rect) -> Option<(f64, f64)> {
    let (dx, dy) = (q.0 - p.0, q.1 - p.1);
    let mut t0: f64 = 0.0;
    let mut t1: f64 = 1.0;
    for (pk, qk) in [
        (-dx, p.0 - rect.x0),
        (dx, rect.x1 - p.0),
        (-dy, p.1 - rect.y0),
        (dy, rect.y1 - p.1),
    ] {
        if pk == 0.0 {
            if qk < 0.0 {
                return None;
            }
        } else {
            let r = qk / pk;
            if pk < 0.0 {
                if r > t1 {
                    return None;
                }
                t0 = t0.max(r);
            } else {
                if r < t0 {
                    return None;
                }
                t1 = t1.min(r);
            }
        }
    }
    Some((t0, t1))
}

/// Clips a polyline to `rect`, returning its visible runs; a run ends where the line leaves
/// the rectangle and a new one starts where it comes back.
pub(crate) fn clip_polyline(points: &[(f64, f64)], rect: &Rect) -> Vec<Vec<(f64, f64)>> {
    let mut runs = Vec::new();
    if let [only] = points {
        if rect.contains(*only) {
            runs.push(vec![*only]);
        }
        return runs;
    }
    let mut current: Vec<(f64, f64)> = Vec::new();
    for pair in points.windows(2) {
        let (p, q) = (pair[0], pair[1]);
        let Some((t0, t1)) = clip_segment(p, q, rect) else {
            if !current.is_empty() {
                runs.push(std::mem::take(&mut current));
            }
            continue;
        };
        let at = |t: f64| (p.0 + t * (q.0 - p.0), p.1 + t * (q.1 - p.1));
        // Endpoints inside the rectangle are kept exactly rather than recomputed.
        let start = if t0 == 0.0 { p } else { at(t0) };
        let end = if t1 == 1.0 { q } else { at(t1) };
        if t0 > 0.0 && !current.is_empty() {
            runs.push(std::mem::take(&mut current));
        }
        if current.is_empty() {
            current.push(start);
        }
        current.push(end);
        if t1 < 1.0 {
            runs.push(std::mem::take(&mut current));
        }
    }
    if !current.is_empty() {
        runs.push(current);
    }
    runs
}

/// The length of a drawn run that lies inside `area`, in the run's units; a lone point
/// (drawn as a dot) counts as one unit.
pub(crate) fn hidden_length(run: &[(f64, f64)], area: &Rect) -> f64 {
    match run {
        [] => 0.0,
        [only] => f64::from(u8::from(area.contains(*only))),
        _ => run
            .windows(2)
            .filter_map(|w| {
                let (t0, t1) = clip_segment(w[0], w[1], area)?;
                let length = (w[1].0 - w[0].0).hypot(w[1].1 - w[0].1);
                Some((t1 - t0) * length)
            })
            .sum(),
    }
}

/// Tick positions at a "nice" step (1, 2 or 5 times a power of ten) and their labels.
#[derive(Debug)]
pub(crate) struct Ticks {
    pub(crate) step: f64,
    pub(crate) values: Vec<f64>,
    pub(crate) labels: Vec<String>,
}

impl Ticks {
    /// About `target` ticks inside `[lo, hi]`; none at all if the range is too extreme for
    /// a step to be represented, which leaves a frame without ticks rather than failing.
    pub(crate) fn new(lo: f64, hi: f64, target: u32) -> Ticks {
        let empty = Ticks {
            step: 0.0,
            values: Vec::new(),
            labels: Vec::new(),
        };
        let raw = (hi - lo) / f64::from(target.max(1));
        if !(raw.is_finite() && raw > 0.0) {
            return empty;
        }
        // Try the 1-2-5 steps around `raw` and keep the one whose tick count is closest to
        // `target` (the larger step on a tie). Always rounding `raw` up instead can leave
        // as few as 40% of the ticks asked for.
        let base = raw.log10().floor() as i32;
        let mut best: Option<(f64, i32, f64, f64)> = None;
        for exponent in [base + 1, base, base - 1] {
            for mantissa in [5.0, 2.0, 1.0] {
                let step = mantissa * 10f64.powi(exponent);
                if !step.is_normal() {
                    continue;
                }
                // A tiny tolerance admits ticks that sit on the range ends up to rounding.
                let k_lo = (lo / step - 1e-9).ceil();
                let k_hi = (hi / step + 1e-9).floor();
                if !(k_lo.is_finite() && k_hi.is_finite()) || k_hi < k_lo || k_hi - k_lo > 1000.0 {
                    continue;
                }
                let miss = (k_hi - k_lo + 1.0 - f64::from(target)).abs();
                if best.is_none_or(|(_, _, _, best_miss)| miss < best_miss) {
                    best = Some((step, exponent, k_lo, miss));
                }
            }
        }
        let Some((step, exponent, k_lo, _)) = best else {
            return empty;
        };
        let k_hi = (hi / step + 1e-9).floor();
        let values: Vec<f64> = (0..=(k_hi - k_lo) as i64)
            .map(|i| {
                let v = (k_lo + i as f64) * step;
                // Snap a rounding residue such as 1e-17 to an exact zero tick.
                if v.abs() < step * 1e-6 {
                    0.0
                } else {
                    v
                }
            })
            .collect();
        let magnitude = lo.abs().max(hi.abs());
        let scientific = !(1e-3..1e6).contains(&magnitude);
        let labels = values
            .iter()
            .map(|&v| format_tick(v, exponent, scientific))
            .collect();
        Ticks {
            step,
            values,
            labels,
        }
    }

    /// Whether the labels, set at `font_size`, fit side by side on an axis `axis_px`
    /// pixels long that shows a data span of `span`.
    pub(crate) fn fits(&self, axis_px: f64, span: f64, font_size: f64) -> bool {
        if self.values.len() < 2 {
            return true;
        }
        let spacing = self.step / span * axis_px;
        let widest = self
            .labels
            .iter()
            .map(|l| estimate_text_width(l, font_size))
            .fold(0.0, f64::max);
        widest + 12.0 <= spacing
    }
}

/// Formats a tick value with just the digits its step needs: `0.5`, `12`, `2.5e-7`.
///
/// In fixed notation every label of an axis has the same number of decimals (`0.0`, `0.5`,
/// `1.0`), as readers expect; in scientific notation each mantissa is trimmed instead.
pub(crate) fn format_tick(value: f64, step_exponent: i32, scientific: bool) -> String {
    if !scientific {
        let decimals = (-step_exponent).max(0) as usize;
        let s = format!("{value:.decimals$}");
        // A value that rounds to zero from below would print as `-0.0`.
        return match s.strip_prefix('-') {
            Some(rest) if rest.chars().all(|c| c == '0' || c == '.') => rest.to_owned(),
            _ => s,
        };
    }
    if value == 0.0 {
        return "0".to_owned();
    }
    let value_exponent = value.abs().log10().floor() as i32;
    let decimals = (value_exponent - step_exponent).clamp(0, 17) as usize;
    let s = format!("{value:.decimals$e}");
    // Rust writes `2.50e-7`; trailing zeros in the mantissa carry no information.
    match s.split_once('e') {
        Some((mantissa, exp)) if mantissa.contains('.') => {
            let mantissa = mantissa.trim_end_matches('0').trim_end_matches('.');
            format!("{mantissa}e{exp}")
        }
        _ => s,
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn escapes_specials_and_controls() {
        assert_eq!(
            escape_xml("a<b>&\"c'\n\u{1}"),
            "a&lt;b&gt;&amp;&quot;c&apos; \u{FFFD}"
        );
    }

    #[test]
    fn numbers_are_compact_and_finite() {
        assert_eq!(fmt_num(1.0), "1");
        assert_eq!(fmt_num(1.25), "1.25");
        assert_eq!(fmt_num(1.5), "1.5");
        assert_eq!(fmt_num(-0.001), "0");
        assert_eq!(fmt_num(f64::NAN), "0");
    }

    #[test]
    fn single_point_is_doubled() {
        assert_eq!(points_attr(&[(1.0, 2.0)]), "1,2 1,2");
        assert_eq!(
            points_attr(&[(1.0, 2.0), (1.001, 2.0), (3.0, 4.0)]),
            "1,2 3,4"
        );
    }

    #[test]
    fn ticks_use_nice_steps() {
        let t = Ticks::new(0.0, 10.0, 8);
        assert_eq!(t.labels, ["0", "2", "4", "6", "8", "10"]);
        let t = Ticks::new(-2.2, 2.2, 6);
        assert_eq!(t.labels, ["-2", "-1", "0", "1", "2"]);
        let t = Ticks::new(0.0, 1.0, 6);
        assert_eq!(t.labels, ["0.0", "0.2", "0.4", "0.6", "0.8", "1.0"]);
    }

    #[test]
    fn tick_labels_go_scientific_for_extremes() {
        let t = Ticks::new(0.0, 3e7, 6);
        assert_eq!(
            t.labels,
            ["0", "5e6", "1e7", "1.5e7", "2e7", "2.5e7", "3e7"]
        );
        let t = Ticks::new(0.0, 4e-4, 5);
        assert_eq!(t.labels, ["0", "1e-4", "2e-4", "3e-4", "4e-4"]);
    }

    #[test]
    fn clipping_splits_excursions() {
        let unit = Rect {
            x0: 0.0,
            y0: 0.0,
            x1: 1.0,
            y1: 1.0,
        };
        let runs = clip_polyline(&[(0.0, 0.5), (0.5, 2.0), (1.0, 0.5)], &unit);
        assert_eq!(runs.len(), 2);
        assert_eq!(runs[0][0], (0.0, 0.5));
        assert!((runs[0][1].1 - 1.0).abs() < 1e-12);
        assert!((runs[1][0].1 - 1.0).abs() < 1e-12);
    }
}
