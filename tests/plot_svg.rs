//! Structure tests for the SVG figure renderer: curve elements, legend, ticks, escaping,
//! determinism and hostile data. They read the SVG as text, relying on the renderer's
//! documented one-element-per-line output and its `class` attributes.

use oscillate::plot::figure::{render_svg, Axis, Curve, Figure, LineStyle, PlotError};

fn curve(label: Option<&str>, points: Vec<(f64, f64)>) -> Curve {
    Curve {
        label: label.map(str::to_owned),
        points,
        style: LineStyle::Solid,
        color: None,
    }
}

fn figure(curves: Vec<Curve>) -> Figure {
    Figure {
        title: "Damped oscillator".to_owned(),
        x_label: "t (s)".to_owned(),
        y_label: "x (m)".to_owned(),
        curves,
        x_range: None,
        y_range: None,
    }
}

/// `x0 e^(-t/4) cos t` sampled on [0, 10].
fn damped(x0: f64) -> Vec<(f64, f64)> {
    (0..=200)
        .map(|i| {
            let t = f64::from(i) * 0.05;
            (t, x0 * (-t / 4.0).exp() * t.cos())
        })
        .collect()
}

#[track_caller]
fn render(figure: &Figure) -> String {
    match render_svg(figure) {
        Ok(svg) => svg,
        Err(e) => panic!("render failed: {e}"),
    }
}

#[track_caller]
fn render_err(figure: &Figure) -> PlotError {
    match render_svg(figure) {
        Ok(_) => panic!("expected an error"),
        Err(e) => e,
    }
}

/// The lines (one element each) whose markup contains `class="CLASS"`.
fn elements<'a>(svg: &'a str, class: &str) -> Vec<&'a str> {
    let needle = format!("class=\"{class}\"");
    svg.lines().filter(|l| l.contains(&needle)).collect()
}

/// The value of attribute `name` in one element's markup.
#[track_caller]
fn attr<'a>(element: &'a str, name: &str) -> &'a str {
    let needle = format!(" {name}=\"");
    let start = element
        .find(&needle)
        .unwrap_or_else(|| panic!("no {name} in {element}"))
        + needle.len();
    let len = element[start..].find('"').expect("closing quote");
    &element[start..start + len]
}

/// The character content of a `<text>` element.
fn text_content(element: &str) -> &str {
    let start = element.find('>').map_or(0, |i| i + 1);
    let end = element.rfind("</text>").unwrap_or(element.len());
    &element[start..end]
}

fn texts(svg: &str, class: &str) -> Vec<String> {
    elements(svg, class)
        .into_iter()
        .map(|e| text_content(e).to_owned())
        .collect()
}

fn polyline_points(element: &str) -> Vec<(f64, f64)> {
    attr(element, "points")
        .split(' ')
        .map(|pair| {
            let (x, y) = pair.split_once(',').expect("x,y");
            (x.parse().expect("x"), y.parse().expect("y"))
        })
        .collect()
}

fn frame(svg: &str) -> (f64, f64, f64, f64) {
    let rect = elements(svg, "frame")[0];
    let num = |n| attr(rect, n).parse::<f64>().expect("number");
    let (x, y) = (num("x"), num("y"));
    (x, y, x + num("width"), y + num("height"))
}

#[track_caller]
fn assert_inside_frame(svg: &str) {
    let (x0, y0, x1, y1) = frame(svg);
    for line in elements(svg, "curve") {
        for (x, y) in polyline_points(line) {
            assert!(
                x >= x0 - 0.01 && x <= x1 + 0.01 && y >= y0 - 0.01 && y <= y1 + 0.01,
                "point ({x}, {y}) outside the frame in {line}"
            );
        }
    }
}

#[track_caller]
fn assert_well_formed(svg: &str) {
    assert!(svg.starts_with("<svg xmlns=\"http://www.w3.org/2000/svg\""));
    assert!(svg.ends_with("</svg>\n"));
    assert_eq!(svg.matches("<g").count(), svg.matches("</g>").count());
    for bad in ["NaN", "inf"] {
        assert!(!svg.contains(bad), "{bad} in output");
    }
}

#[test]
fn one_polyline_per_curve() {
    let svg = render(&figure(vec![
        curve(Some("a"), damped(2.0)),
        curve(Some("b"), damped(1.0)),
        curve(None, damped(0.5)),
    ]));
    let curves = elements(&svg, "curve");
    assert_eq!(curves.len(), 3);
    let indices: Vec<&str> = curves.iter().map(|c| attr(c, "data-curve")).collect();
    assert_eq!(indices, ["0", "1", "2"]);
    assert!(curves.iter().all(|c| c.starts_with("    <polyline")));
    assert_well_formed(&svg);
    assert_inside_frame(&svg);
}

#[test]
fn non_finite_points_break_the_line() {
    let mut points = damped(2.0);
    points[50].1 = f64::NAN;
    points[120].0 = f64::INFINITY;
    points[121].1 = f64::NEG_INFINITY;
    points.insert(0, (f64::NAN, f64::NAN));
    points.push((1.0, f64::NAN));
    let svg = render(&figure(vec![curve(Some("broken"), points)]));
    assert_eq!(elements(&svg, "curve").len(), 3);
    assert_well_formed(&svg);
    assert_inside_frame(&svg);
}

#[test]
fn empty_and_all_nan_curves_draw_nothing_but_keep_their_legend_entry() {
    let svg = render(&figure(vec![
        curve(Some("empty"), vec![]),
        curve(Some("all nan"), vec![(f64::NAN, 1.0), (2.0, f64::NAN)]),
        curve(Some("real"), damped(1.0)),
    ]));
    let curves = elements(&svg, "curve");
    assert_eq!(curves.len(), 1);
    assert_eq!(attr(curves[0], "data-curve"), "2");
    assert_eq!(texts(&svg, "legend-label"), ["empty", "all nan", "real"]);
}

#[test]
fn legend_lists_labelled_curves_in_order() {
    let svg = render(&figure(vec![
        curve(Some("c = 20: critically damped"), damped(2.0)),
        curve(None, damped(1.5)),
        curve(Some(""), damped(1.2)),
        curve(Some("c = 5: underdamped"), damped(1.0)),
    ]));
    assert_eq!(
        texts(&svg, "legend-label"),
        ["c = 20: critically damped", "c = 5: underdamped"]
    );
}

#[test]
fn no_labels_means_no_legend() {
    let svg = render(&figure(vec![curve(None, damped(1.0))]));
    assert!(!svg.contains("class=\"legend\""));
    assert!(texts(&svg, "legend-label").is_empty());
}

#[test]
fn all_text_is_xml_escaped() {
    let mut fig = figure(vec![curve(Some("x < 1 & y > \"2\" 'q'"), damped(1.0))]);
    fig.title = "A & B <title>".to_owned();
    fig.x_label = "t <s>".to_owned();
    fig.y_label = "x & y".to_owned();
    let svg = render(&fig);
    assert_eq!(
        texts(&svg, "legend-label"),
        ["x &lt; 1 &amp; y &gt; &quot;2&quot; &apos;q&apos;"]
    );
    assert_eq!(texts(&svg, "title"), ["A &amp; B &lt;title&gt;"]);
    assert_eq!(texts(&svg, "x-label"), ["t &lt;s&gt;"]);
    assert_eq!(texts(&svg, "y-label"), ["x &amp; y"]);
    assert!(!svg.contains("<title>"));
    assert_well_formed(&svg);
}

#[test]
fn control_characters_do_not_reach_the_svg() {
    let svg = render(&figure(vec![curve(Some("a\u{0}b\nc"), damped(1.0))]));
    assert_eq!(texts(&svg, "legend-label"), ["a\u{FFFD}b c"]);
}

#[track_caller]
fn tick_values(svg: &str, class: &str) -> Vec<f64> {
    texts(svg, class)
        .iter()
        .map(|t| t.parse::<f64>().unwrap_or_else(|_| panic!("tick {t:?}")))
        .collect()
}

#[track_caller]
fn assert_ticks_cover(svg: &str, class: &str, lo: f64, hi: f64) {
    let ticks = tick_values(svg, class);
    assert!(ticks.len() >= 3, "{class}: {ticks:?}");
    assert!(ticks.windows(2).all(|w| w[0] < w[1]), "{class}: {ticks:?}");
    let step = ticks[1] - ticks[0];
    // Ticks lie inside the range and leave less than a step uncovered at either end.
    assert!(
        ticks[0] >= lo - 1e-9 && ticks[0] < lo + step,
        "{class}: {ticks:?}"
    );
    let last = ticks[ticks.len() - 1];
    assert!(last <= hi + 1e-9 && last > hi - step, "{class}: {ticks:?}");
    // 1-2-5 steps.
    let mantissa = step / 10f64.powf(step.log10().floor());
    assert!(
        [1.0, 2.0, 5.0, 10.0]
            .iter()
            .any(|m| (mantissa - m).abs() < 1e-6),
        "{class} step {step}"
    );
}

#[test]
fn ticks_cover_the_data_range() {
    let points: Vec<(f64, f64)> = (0..=100)
        .map(|i| (f64::from(i) * 0.1, -2.0 + f64::from(i) * 0.04))
        .collect();
    let svg = render(&figure(vec![curve(None, points)]));
    assert_eq!(texts(&svg, "x-tick"), ["0", "2", "4", "6", "8", "10"]);
    // y is padded by 5% of its span: [-2.2, 2.2].
    assert_ticks_cover(&svg, "y-tick", -2.2, 2.2);
    assert!(texts(&svg, "y-tick").contains(&"0".to_owned()));
}

#[test]
fn ticks_cover_a_given_range() {
    let mut fig = figure(vec![curve(None, damped(1.0))]);
    fig.x_range = Some((-0.3, 0.45));
    fig.y_range = Some((1e6, 3.5e6));
    let svg = render(&fig);
    assert_ticks_cover(&svg, "x-tick", -0.3, 0.45);
    assert_ticks_cover(&svg, "y-tick", 1e6, 3.5e6);
    assert!(texts(&svg, "y-tick").contains(&"2e6".to_owned()));
}

#[test]
fn rendering_is_deterministic() {
    let mut fig = figure(vec![
        curve(Some("a"), damped(2.0)),
        Curve {
            style: LineStyle::Dashed,
            color: Some(0),
            ..curve(Some("envelope"), damped(1.0))
        },
    ]);
    let first = render(&fig);
    assert_eq!(first, render(&fig.clone()));
    fig.title.push('!');
    assert_ne!(first, render(&fig));
}

#[test]
fn dashed_curves_use_a_dash_array() {
    let svg = render(&figure(vec![
        curve(Some("solid"), damped(2.0)),
        Curve {
            style: LineStyle::Dashed,
            ..curve(Some("dashed"), damped(1.0))
        },
    ]));
    let curves = elements(&svg, "curve");
    assert!(!curves[0].contains("stroke-dasharray"));
    assert!(curves[1].contains("stroke-dasharray"));
    // The legend sample of the dashed curve is dashed too.
    let legend_lines: Vec<&str> = svg
        .lines()
        .skip_while(|l| !l.contains("class=\"legend\""))
        .filter(|l| l.contains("<line"))
        .collect();
    assert_eq!(legend_lines.len(), 2);
    assert!(!legend_lines[0].contains("stroke-dasharray"));
    assert!(legend_lines[1].contains("stroke-dasharray"));
}

#[test]
fn an_envelope_can_share_its_curves_colour() {
    let svg = render(&figure(vec![
        curve(Some("a"), damped(2.0)),
        curve(Some("b"), damped(1.0)),
        Curve {
            style: LineStyle::Dashed,
            color: Some(0),
            ..curve(Some("envelope of a"), damped(0.5))
        },
        curve(Some("c"), damped(0.2)),
    ]));
    let strokes: Vec<&str> = elements(&svg, "curve")
        .iter()
        .map(|c| attr(c, "stroke"))
        .collect();
    assert_eq!(strokes[0], strokes[2]);
    assert_ne!(strokes[0], strokes[1]);
    assert_ne!(strokes[1], strokes[3]);
    assert_ne!(strokes[0], strokes[3]);
}

#[test]
fn points_outside_a_given_range_are_clipped() {
    let mut fig = figure(vec![curve(Some("big"), damped(10.0))]);
    fig.y_range = Some((-2.0, 2.0));
    let svg = render(&fig);
    assert!(elements(&svg, "curve").len() > 1);
    assert_inside_frame(&svg);
}

#[test]
fn errors_name_the_problem() {
    assert_eq!(render_err(&figure(vec![])), PlotError::NoCurves);
    let nan = vec![curve(None, vec![(f64::NAN, 0.0), (0.0, f64::INFINITY)])];
    assert_eq!(render_err(&figure(nan)), PlotError::NoFinitePoints);
    assert_eq!(
        render_err(&figure(vec![curve(None, vec![])])),
        PlotError::NoFinitePoints
    );
    let mut fig = figure(vec![curve(None, damped(1.0))]);
    fig.x_range = Some((2.0, 1.0));
    assert!(matches!(
        render_err(&fig),
        PlotError::InvalidRange { axis: Axis::X, .. }
    ));
    fig.x_range = None;
    fig.y_range = Some((0.0, f64::NAN));
    assert!(matches!(
        render_err(&fig),
        PlotError::InvalidRange { axis: Axis::Y, .. }
    ));
    let wide = vec![curve(None, vec![(0.0, -f64::MAX), (1.0, f64::MAX)])];
    assert_eq!(
        render_err(&figure(wide)),
        PlotError::RangeTooWide { axis: Axis::Y }
    );
    let message = PlotError::NoCurves.to_string();
    assert!(message.starts_with(char::is_lowercase), "{message}");
}

#[test]
fn hostile_data_never_panics() {
    let cases: Vec<Vec<(f64, f64)>> = vec![
        vec![(1.0, 1.0)],
        vec![(0.0, 3.0), (1.0, 3.0), (2.0, 3.0)],
        vec![(5.0, 0.0), (5.0, 1.0)],
        vec![(0.0, 1e300), (1.0, -1e300)],
        vec![(0.0, f64::MAX), (1.0, f64::MAX)],
        vec![(0.0, 5e-324), (1.0, 1e-323)],
        vec![(1e15, 1.0), (1e15 + 1.0, 2.0)],
        vec![(0.0, 1.0), (f64::NAN, 2.0), (2.0, 3.0)],
        vec![(-1e-300, 0.0), (1e-300, 1.0)],
    ];
    for points in cases {
        let mut fig = figure(vec![curve(Some("hostile"), points.clone())]);
        let svg = render(&fig);
        assert_well_formed(&svg);
        assert_inside_frame(&svg);
        assert!(!elements(&svg, "curve").is_empty(), "{points:?}");
        // The same data seen through a narrow x window and a huge y window.
        fig.x_range = Some((0.25, 0.5));
        fig.y_range = Some((-8e307, 8e307));
        let svg = render(&fig);
        assert_well_formed(&svg);
        assert_inside_frame(&svg);
    }
}

#[test]
fn a_degenerate_given_range_is_widened() {
    let mut fig = figure(vec![curve(None, damped(1.0))]);
    fig.y_range = Some((0.5, 0.5));
    let svg = render(&fig);
    assert_ticks_cover(&svg, "y-tick", -0.5, 1.5);
}
