//! The page: four tools (Solve, Practice, Pendulum, Grade), each a form
//! that works without JavaScript (a GET the server answers with the whole
//! page, result included), and fragments of the same HTML that the page's
//! script fetches to update a result in place. One renderer per result, in
//! Rust, so the page and the no-script form cannot disagree.
//!
//! Everything shown comes from the library's renderers: MathML from
//! `render::mathml`, words such as regime names, notes, steps and feedback
//! from the results themselves. What is written here is layout and the
//! labels of the page's own controls.

use super::api::{self, computed, Failure};
use super::html::{diagnostic as diag_block, esc, input, input_with};
use super::limits::Busy;
use super::query::Query;
use super::{typed, Peer, Shared};
use crate::cli;
use axum::extract::{RawQuery, Request, State};
use axum::response::Response;
use axum::Extension;
use oscillate::check::{FeedbackPolicy, Outcome};
use oscillate::grade::batch::{Graded, Status};
use oscillate::grade::report::{self, Tallied};
use oscillate::ode::Solution;
use oscillate::render::eval::EvalReport;
use oscillate::render::prose::feedback::{checks as shown_checks, finding, lines};
use oscillate::render::prose::notes::note_in;
use oscillate::render::prose::steps::paragraph;
use oscillate::render::text::significant;
use oscillate::render::{
    json as render_json, latex as render_latex, markdown as render_markdown, mathml,
};
use oscillate::syntax::{diagnostic, read_equation, Context, Mode};
use std::fmt::Write as _;
use std::sync::Arc;

const CSS: &str = include_str!("assets/app.css");
const JS: &str = include_str!("assets/app.js");
const ICON: &str = include_str!("assets/icon.svg");

/// Assets are linked with the program's version in their URL
/// (`?v=0.1.0`), so a browser may keep them for a day: a new build links
/// new URLs.
fn asset(content_type: &'static str, body: &'static str) -> Response {
    let mut response = typed(content_type, body);
    response.headers_mut().insert(
        axum::http::header::CACHE_CONTROL,
        axum::http::HeaderValue::from_static("public, max-age=86400"),
    );
    response
}

const VERSION: &str = env!("CARGO_PKG_VERSION");

/// `GET /assets/app.css`.
pub async fn css() -> Response {
    asset("text/css; charset=utf-8", CSS)
}
/// `GET /assets/app.js`.
pub async fn js() -> Response {
    asset("text/javascript; charset=utf-8", JS)
}
/// `GET /assets/icon.svg`.
pub async fn icon() -> Response {
    asset("image/svg+xml", ICON)
}

fn html(body: String) -> Response {
    typed("text/html; charset=utf-8", body)
}

const TOOLS: [(&str, &str); 4] = [
    ("/", "Solve"),
    ("/practice", "Practice"),
    ("/pendulum", "Pendulum"),
    ("/grade", "Grade"),
];

/// The whole page around a tool's content.
fn layout(title: &str, active: &str, content: &str) -> String {
    let mut nav = String::new();
    for (href, name) in TOOLS {
        let current = if href == active {
            " aria-current=\"page\""
        } else {
            ""
        };
        let _ = write!(nav, "<a href=\"{href}\"{current}>{name}</a>");
    }
    format!(
        "<!doctype html>\n<html lang=\"en\"><head><meta charset=\"utf-8\">\
<meta name=\"viewport\" content=\"width=device-width, initial-scale=1\">\
<title>{} · oscillate</title><link rel=\"icon\" href=\"/assets/icon.svg?v={VERSION}\">\
<link rel=\"stylesheet\" href=\"/assets/app.css?v={VERSION}\"><script src=\"/assets/app.js?v={VERSION}\" defer></script></head>\
<body><a class=\"skip\" href=\"#main\">Skip to content</a>\
<header><p class=\"brand\"><a href=\"/\">oscillate</a> <span>pendulums and mass–spring systems, Sloughter §8.5</span></p>\
<nav aria-label=\"Tools\">{nav}</nav></header>\
<main id=\"main\">{content}</main>\
<footer><p>Runs on this machine; nothing is sent elsewhere. JSON API under <a href=\"/api/exercises\">/api/</a>.</p></footer>\
</body></html>\n",
        esc(title)
    )
}

/// A live-reading area for an input: the script fills it as the person
/// types; without script it stays empty.
fn reading_slot(for_id: &str, mode: &str) -> String {
    format!("<div class=\"reading\" id=\"{for_id}-reading\" data-for=\"{for_id}\" data-mode=\"{mode}\" aria-live=\"polite\"></div>")
}

fn failure_html(failure: &Failure) -> String {
    match failure {
        Failure::Input(e) => format!(
            "<div class=\"error\" role=\"alert\">{}</div>",
            diag_block(&e.text(), "err", "")
        ),
        Failure::NotFound(m) => format!(
            "<div class=\"error\" role=\"alert\"><p>{}</p></div>",
            esc(m)
        ),
    }
}

/// The result area's HTML for a computed result or its failure.
fn result_html(r: Result<String, Failure>) -> String {
    r.unwrap_or_else(|f| failure_html(&f))
}

/// A message as the result area shows an error.
fn error_html(message: &str) -> String {
    format!(
        "<div class=\"error\" role=\"alert\"><p>{}</p></div>",
        esc(message)
    )
}

/// A 503's message as the result area shows it.
fn busy_html() -> String {
    "<div class=\"error\" role=\"alert\"><p>The server is busy or the input takes too long to compute; try again, or simplify the input.</p></div>".to_string()
}

/// Computes a result section under the limits, as HTML either way.
async fn section(
    state: &Shared,
    peer: Peer,
    job: impl FnOnce() -> Result<String, Failure> + Send + 'static,
) -> String {
    let response = computed(state, peer, move || Ok(result_html(job())), html).await;
    if response.status().is_success() {
        body_text(response).await
    } else if response.status() == axum::http::StatusCode::INTERNAL_SERVER_ERROR {
        error_html(Busy::Panicked.message())
    } else {
        busy_html()
    }
}

async fn body_text(response: Response) -> String {
    let bytes = axum::body::to_bytes(response.into_body(), usize::MAX)
        .await
        .unwrap_or_default();
    String::from_utf8_lossy(&bytes).into_owned()
}

// ----- Solve -----

const SOLVE_KEYS: [&str; 8] = [
    "equation", "x0", "v0", "param", "model", "vary", "until", "envelope",
];

/// The Model field: `solve --model`'s names as values, each option saying
/// what it means; the query's choice is selected (an unknown one leaves the
/// default selected, and the result says why it was refused).
fn model_select(q: &Query) -> String {
    let chosen = q.get("model").map(str::trim);
    let mut options = String::new();
    for (value, label) in [
        ("spring", "Mass–spring system (or as the equation says)"),
        ("pendulum", "Linearised pendulum x″ = −(g/l)·x"),
    ] {
        let selected = if chosen == Some(value) {
            " selected"
        } else {
            ""
        };
        let _ = write!(
            options,
            "<option value=\"{value}\"{selected}>{label}</option>"
        );
    }
    format!(
        "<div class=\"field\"><label for=\"model\">Model</label><select id=\"model\" name=\"model\" aria-describedby=\"model-help\">{options}</select>\
<p class=\"help\" id=\"model-help\">What the equation models, for the steps' wording and citations; the solution is the same.</p></div>"
    )
}

fn solve_form(q: &Query) -> String {
    let equation = q.get("equation").unwrap_or(cli::solve::DEFAULT_EQUATION);
    let (x0, v0) = if q.get("equation").is_some() {
        (q.get("x0").unwrap_or(""), q.get("v0").unwrap_or(""))
    } else {
        (q.get("x0").unwrap_or("2"), q.get("v0").unwrap_or("0"))
    };
    let params = q.all("param").join(", ");
    let checked = if q.flag("envelope") { " checked" } else { "" };
    format!(
        "<form class=\"tool\" id=\"solve-form\" method=\"get\" action=\"/\" data-fragment=\"/fragment/solve\" data-result=\"result\">\
<div class=\"field wide\"><label for=\"equation\">Equation</label>\
<input id=\"equation\" name=\"equation\" value=\"{}\" autocomplete=\"off\" autocapitalize=\"off\" spellcheck=\"false\" aria-describedby=\"equation-reading equation-help\" data-read=\"equation\">\
<p class=\"help\" id=\"equation-help\">As you would write it: <code>5x'' + 20x' + 10x = 0</code>, <code>ẍ + 2bẋ + a²x = 0</code>, <code>θ'' + (g/l) sin θ = 0</code>.</p>{}</div>\
<div class=\"row\">{}{}</div><div class=\"row\">{}{}</div>\
<div class=\"row\">{}{}<div class=\"field check\"><input type=\"checkbox\" id=\"envelope\" name=\"envelope\" value=\"1\"{checked}><label for=\"envelope\">Envelope</label></div></div>\
<div class=\"actions\"><button type=\"submit\">Solve</button></div></form>",
        esc(equation),
        reading_slot("equation", "equation"),
        input_with("x0", "x(0)", x0, "data-read=\"expression\" aria-describedby=\"x0-reading\"", &reading_slot("x0", "expression")),
        input_with("v0", "x′(0)", v0, "data-read=\"expression\" aria-describedby=\"v0-reading\"", &reading_slot("v0", "expression")),
        input("param", "Parameters (NAME=VALUE, comma-separated)", &params, "placeholder=\"m=5, k=10\""),
        model_select(q),
        input("vary", "One curve per value", q.get("vary").unwrap_or(""), "placeholder=\"c=0,5,10,20\""),
        input("until", "Plot until t =", q.get("until").unwrap_or(""), "inputmode=\"decimal\""),
    )
}

/// `GET /`: the Solve tool; with an equation in the query, its result.
pub async fn solve(
    State(state): State<Shared>,
    Extension(peer): Extension<Peer>,
    RawQuery(raw): RawQuery,
) -> Response {
    let q = Query::parse(raw.as_deref());
    let result = if q.get("equation").is_some() {
        solve_section(&state, peer, q.clone()).await
    } else {
        String::new()
    };
    html(layout(
        "Solve",
        "/",
        &format!(
            "<h1>Solve an equation</h1>{}<section id=\"result\" class=\"result\" aria-live=\"polite\" aria-label=\"Result\">{result}</section>",
            solve_form(&q)
        ),
    ))
}

/// `GET /fragment/solve`: the result section alone.
pub async fn solve_fragment(
    State(state): State<Shared>,
    Extension(peer): Extension<Peer>,
    RawQuery(raw): RawQuery,
) -> Response {
    let q = Query::parse(raw.as_deref());
    html(solve_section(&state, peer, q).await)
}

async fn solve_section(state: &Shared, peer: Peer, q: Query) -> String {
    section(state, peer, move || {
        let params = api::params(&q)?;
        let s = cli::solve::solution(
            q.get("equation"),
            q.get("x0"),
            q.get("v0"),
            &params,
            api::model(&q)?,
        )?;
        Ok(solution_html(&s, &q))
    })
    .await
}

fn root_value(z: num_complex::Complex64) -> String {
    let real = |v: f64| significant(v).replacen('-', "−", 1);
    if z.im == 0.0 {
        real(z.re)
    } else {
        format!(
            "{} {} {}i",
            real(z.re),
            if z.im < 0.0 { "−" } else { "+" },
            significant(z.im.abs())
        )
    }
}

fn solution_html(s: &Solution, q: &Query) -> String {
    let x = &s.form.dependent;
    // A pendulum's in the section's notation, as the steps and `solve` show it.
    let shown = s.display();
    let mut out = String::from("<h2>Solution</h2><dl class=\"summary\">");
    let _ = write!(
        out,
        "<dt>Equation</dt><dd>{}</dd>",
        mathml::equation(&shown(&s.equation.lhs), &shown(&s.equation.rhs))
    );
    let characteristic = shown(&s.characteristic());
    let _ = write!(
        out,
        "<dt>Characteristic equation</dt><dd>{}</dd>",
        mathml::equation(&characteristic, &oscillate::symbolic::Expr::int(0))
    );
    if let Some(roots) = &s.roots {
        out.push_str("<dt>Roots</dt><dd><ul class=\"roots\">");
        for (i, r) in roots.iter().enumerate() {
            let approx = r
                .value
                .map(|z| format!(" <span class=\"approx\">≈ {}</span>", esc(&root_value(z))))
                .unwrap_or_default();
            let _ = write!(
                out,
                "<li><span class=\"name\">s<sub>{}</sub> =</span> {}{approx}</li>",
                i + 1,
                mathml::complex(&shown(&r.re), &shown(&r.im))
            );
        }
        out.push_str("</ul></dd>");
    }
    let (regime, code) = match s.motion {
        Some(m) => (m.words(), m.code()),
        None => ("depends on the coefficients", "depends"),
    };
    let _ = write!(
        out,
        "<dt>Regime</dt><dd><span class=\"regime {code}\" id=\"regime\">{}</span></dd>",
        esc(regime)
    );
    match &s.particular {
        Some(p) => {
            let _ = write!(
                out,
                "<dt>Solution</dt><dd class=\"closed\">{}</dd>",
                mathml::function_of_t(x, &shown(p))
            );
        }
        None => {
            let _ = write!(
                out,
                "<dt>General solution</dt><dd class=\"closed\">{}</dd>",
                mathml::function_of_t(x, &shown(&s.general))
            );
        }
    }
    if let Some(ap) = &s.amplitude_phase {
        let _ = write!(
            out,
            "<dt>Amplitude–phase form</dt><dd>{}</dd>",
            mathml::function_of_t(x, &shown(&ap.form))
        );
    }
    if s.particular.is_some() {
        let _ = write!(
            out,
            "<dt>General solution</dt><dd>{}</dd>",
            mathml::function_of_t(x, &shown(&s.general))
        );
    }
    out.push_str("</dl>");
    if !s.cases.is_empty() {
        out.push_str("<h3>Cases</h3><ul class=\"cases\">");
        for c in &s.cases {
            let shown = c.particular.as_ref().unwrap_or(&c.general);
            let _ = write!(
                out,
                "<li><span class=\"condition\">{}</span>: {}, {}</li>",
                mathml::formula(&c.condition),
                esc(c.motion.words()),
                mathml::function_of_t(x, shown)
            );
        }
        out.push_str("</ul>");
    }
    let equation_text = q.get("equation").unwrap_or(cli::solve::DEFAULT_EQUATION);
    if !s.notes.is_empty() || !s.warnings.is_empty() {
        out.push_str("<ul class=\"notes\">");
        for n in &s.notes {
            let _ = write!(
                out,
                "<li>{}</li>",
                mathml::markup(&note_in(n, &oscillate::ode::steps::notation(s)))
            );
        }
        for w in &s.warnings {
            let _ = write!(
                out,
                "<li>{}</li>",
                diag_block(&diagnostic::render_warning(equation_text, w), "warn", "")
            );
        }
        out.push_str("</ul>");
    }
    if s.particular.is_some() {
        let plot_query = q.encode(&["equation", "x0", "v0", "param", "vary", "until", "envelope"]);
        let alt = match q.get("vary") {
            Some(v) => format!("Plot of {x}(t) against t, one curve for each of {v}"),
            None => format!("Plot of {x}(t) against t for the solution above"),
        };
        let _ = write!(
            out,
            "<figure class=\"plot\"><img id=\"plot\" src=\"/api/plot?{}\" alt=\"{}\" width=\"720\" height=\"450\"><figcaption><a href=\"/api/plot?{}\" download=\"x.svg\">Download the SVG</a></figcaption></figure>",
            esc(&plot_query),
            esc(&alt),
            esc(&plot_query)
        );
    }
    out.push_str(&steps_html(s));
    let link = q.encode(&SOLVE_KEYS);
    let latex = render_latex::solution(s, false);
    let markdown = render_markdown::solution(s);
    let json = serde_json::to_string_pretty(&render_json::solution(s)).unwrap_or_default();
    let _ = write!(
        out,
        "<h3>Take it with you</h3><div class=\"exports\">\
<details><summary>LaTeX</summary><textarea id=\"latex\" readonly rows=\"8\" aria-label=\"LaTeX\">{}</textarea><button type=\"button\" data-copy=\"latex\">Copy LaTeX</button></details>\
<details><summary>Markdown</summary><textarea id=\"markdown\" readonly rows=\"8\" aria-label=\"Markdown\">{}</textarea><button type=\"button\" data-copy=\"markdown\">Copy Markdown</button></details>\
<details><summary>JSON</summary><pre class=\"json\">{}</pre><p><a href=\"/api/solve?{}\">/api/solve</a></p></details></div>\
<p class=\"permalink\">Link to this result: <a href=\"/?{}\">{}</a></p>",
        esc(&latex),
        esc(&markdown),
        esc(&json),
        esc(&link),
        esc(&link),
        esc(&format!("/?{link}"))
    );
    out
}

/// The derivation, one list item per step: its title and its words with
/// inline MathML, from the typed steps (`Solution::steps`) through
/// `render::mathml`, as the text and Markdown renderers write the same
/// paragraphs. (The step's display formula repeats the body's mathematics,
/// so the page, like the text form, leaves it out.)
fn steps_html(s: &Solution) -> String {
    let mut out = String::from("<h3>Steps</h3><ol class=\"steps\" id=\"steps\">");
    for step in s.steps() {
        let p = paragraph(&step);
        let _ = write!(
            out,
            "<li><p class=\"step-title\">{}</p><p class=\"step-text\">{}</p></li>",
            mathml::markup(&p.title),
            mathml::markup(&p.body)
        );
    }
    out.push_str("</ol>");
    out
}

// ----- Live reading -----

/// `GET /fragment/reading?mode=equation|answer|expression&text=…`: how the
/// text is read, its warnings, or the error with its caret.
pub async fn reading_fragment(
    State(state): State<Shared>,
    Extension(peer): Extension<Peer>,
    RawQuery(raw): RawQuery,
) -> Response {
    let q = Query::parse(raw.as_deref());
    html(
        section(&state, peer, move || {
            let text = q.get("text").unwrap_or("").to_string();
            Ok(reading_html(q.get("mode").unwrap_or("expression"), &text))
        })
        .await,
    )
}

fn reading_html(mode: &str, text: &str) -> String {
    if text.trim().is_empty() {
        return String::new();
    }
    let (math, warnings) = match mode {
        "equation" => match read_equation(text, &Context::open(Mode::Equation)) {
            Ok(r) => (mathml::equation(&r.value.lhs, &r.value.rhs), r.warnings),
            Err(e) => return diag_html(&diagnostic::render(text, &e), e.span.start, e.span.end),
        },
        // An answer or an expression: read as `eval` reads it.
        _ => match EvalReport::new(text, &[]) {
            Ok(r) => (mathml::math(&r.expr), r.warnings.clone()),
            Err(oscillate::render::error::InputError::Parse { error, .. }) => {
                return diag_html(
                    &diagnostic::render(text, &error),
                    error.span.start,
                    error.span.end,
                )
            }
            Err(e) => return diag_block(&format!("error: {e}"), "err", "role=\"alert\""),
        },
    };
    let mut out = format!("<p class=\"read-as\"><span class=\"label\">Read as</span> {math}</p>");
    for w in &warnings {
        out.push_str(&diag_block(
            &diagnostic::render_warning(text, w),
            "warn",
            "",
        ));
    }
    out
}

/// A parse error: the caret diagnostic, and the span for the script to mark
/// in the input.
fn diag_html(rendered: &str, start: usize, end: usize) -> String {
    diag_block(
        rendered,
        "err",
        &format!("data-start=\"{start}\" data-end=\"{end}\" role=\"alert\""),
    )
}

// ----- Practice -----

fn practice_form(state: &Shared, q: &Query) -> (String, Option<(String, String)>) {
    let exercises = &state.exercises;
    let chosen = q
        .get("exercise")
        .and_then(|id| exercises.iter().find(|e| e.id == id))
        .or_else(|| exercises.iter().find(|e| e.id == "p3"))
        .or(exercises.first());
    let Some(exercise) = chosen else {
        return ("<p>The server has no exercises.</p>".to_string(), None);
    };
    let part = q
        .get("part")
        .and_then(|id| exercise.parts.iter().find(|p| p.id == id))
        .or(exercise.parts.first());
    let mut options = String::new();
    for e in exercises {
        let selected = if e.id == exercise.id { " selected" } else { "" };
        let _ = write!(
            options,
            "<option value=\"{}\"{selected}>{} — {}</option>",
            esc(&e.id),
            esc(&e.id),
            esc(&e.title)
        );
    }
    let mut parts = String::new();
    for p in &exercise.parts {
        let selected = if part.is_some_and(|x| x.id == p.id) {
            " selected"
        } else {
            ""
        };
        let _ = write!(
            parts,
            "<option value=\"{}\"{selected}>{} ({})</option>",
            esc(&p.id),
            esc(&p.id),
            esc(p.kind().name())
        );
    }
    let statement = exercise
        .statement
        .as_deref()
        .map(|s| format!("<div class=\"statement\">{}</div>", esc(s.trim())))
        .unwrap_or_default();
    let (prompt, mode) = match part {
        Some(p) => (
            p.prompt.clone().unwrap_or_default(),
            match p.kind().name() {
                "function" => "answer",
                _ => "expression",
            },
        ),
        None => (String::new(), "expression"),
    };
    let form = format!(
        "<form class=\"tool\" id=\"practice-form\" method=\"get\" action=\"/practice\" data-fragment=\"/fragment/practice\" data-result=\"result\">\
<div class=\"row\"><div class=\"field\"><label for=\"exercise\">Exercise</label><select id=\"exercise\" name=\"exercise\" data-reload>{options}</select></div>\
<div class=\"field\"><label for=\"part\">Part</label><select id=\"part\" name=\"part\" data-reload>{parts}</select></div>\
<noscript><div class=\"actions\"><button type=\"submit\" name=\"pick\" value=\"1\">Show</button></div></noscript></div>\
<h2 class=\"exercise-title\">{}</h2>{statement}<p class=\"prompt\" id=\"prompt\">{}</p>\
<div class=\"field wide\"><label for=\"answer\">Your answer</label><input id=\"answer\" name=\"answer\" value=\"{}\" autocomplete=\"off\" autocapitalize=\"off\" spellcheck=\"false\" data-read=\"{mode}\" aria-describedby=\"prompt answer-reading\">{}</div>\
<div class=\"row\">{}</div>\
<div class=\"actions\"><button type=\"submit\">Check</button></div></form>",
        esc(&exercise.title),
        esc(&prompt),
        esc(q.get("answer").unwrap_or("")),
        reading_slot("answer", mode),
        input("student", "Student id (optional)", q.get("student").unwrap_or(""), ""),
    );
    (form, part.map(|p| (exercise.id.clone(), p.id.clone())))
}

/// `GET /practice`: pick an exercise and part, answer, get the verdict.
pub async fn practice(
    State(state): State<Shared>,
    Extension(peer): Extension<Peer>,
    RawQuery(raw): RawQuery,
) -> Response {
    let q = Query::parse(raw.as_deref());
    let (form, chosen) = practice_form(&state, &q);
    let result = match (&chosen, q.get("answer")) {
        (Some((e, p)), Some(_)) => {
            practice_section(&state, peer, q.clone(), e.clone(), p.clone()).await
        }
        _ => String::new(),
    };
    html(layout(
        "Practice",
        "/practice",
        &format!("<h1>Practice</h1>{form}<section id=\"result\" class=\"result\" aria-live=\"polite\" aria-label=\"Verdict\">{result}</section>"),
    ))
}

/// `GET /fragment/practice`: the verdict alone.
pub async fn practice_fragment(
    State(state): State<Shared>,
    Extension(peer): Extension<Peer>,
    RawQuery(raw): RawQuery,
) -> Response {
    let q = Query::parse(raw.as_deref());
    let exercise = q.get("exercise").unwrap_or("").to_string();
    let part = q.get("part").unwrap_or("").to_string();
    html(practice_section(&state, peer, q, exercise, part).await)
}

async fn practice_section(
    state: &Shared,
    peer: Peer,
    q: Query,
    exercise: String,
    part: String,
) -> String {
    let shared = Arc::clone(state);
    section(state, peer, move || {
        let (e, p) = api::find_part(&shared.prepared, &exercise, &part)?;
        let answer = q.get("answer").unwrap_or("");
        let outcome = p.check(
            &e.id,
            &oscillate::grade::submission::trim_name(q.get("student").unwrap_or("")),
            answer,
        );
        let policy = p.policy;
        let link = q.encode(&["exercise", "part", "answer", "student"]);
        Ok(outcome_html(&outcome, policy)
            + &format!(
                "<p class=\"permalink\">Link to this answer: <a href=\"/practice?{}\">{}</a></p>",
                esc(&link),
                esc(&format!("/practice?{link}"))
            ))
    })
    .await
}

fn outcome_html(o: &Outcome, policy: FeedbackPolicy) -> String {
    let verdict = if o.correct { "correct" } else { "wrong" };
    let mut out = format!(
        "<p class=\"verdict {verdict}\" id=\"verdict\"><strong>{}</strong> <span class=\"score\">score {}</span></p>",
        esc(verdict),
        esc(&oscillate::render::prose::feedback::short(o.score))
    );
    if let Some(read) = &o.interpreted {
        let _ = write!(
            out,
            "<p class=\"read-as\"><span class=\"label\">Read as</span> <code>{}</code></p>",
            esc(read)
        );
    }
    let feedback = lines(&o.feedback, o.correct, policy);
    if !feedback.is_empty() {
        out.push_str("<ul class=\"feedback\" id=\"feedback\">");
        for f in &feedback {
            // A caret diagnostic (an answer that could not be read) keeps
            // its lines; other feedback is words and mathematics.
            let text = oscillate::render::text::markup(f);
            if text.contains('\n') {
                let _ = write!(out, "<li>{}</li>", diag_block(&text, "err", ""));
            } else {
                let _ = write!(out, "<li>{}</li>", mathml::markup(f));
            }
        }
        out.push_str("</ul>");
    }
    out.push_str("<details><summary>Checks</summary><table class=\"checks\"><thead><tr><th scope=\"col\">Check</th><th scope=\"col\">Passed</th><th scope=\"col\">Found</th></tr></thead><tbody>");
    for c in shown_checks(&o.checks, policy) {
        let _ = write!(
            out,
            "<tr><td>{}</td><td>{}</td><td>{}</td></tr>",
            esc(&c.kind.name()),
            if c.passed { "yes" } else { "no" },
            esc(&finding(c, policy))
        );
    }
    out.push_str("</tbody></table></details>");
    out
}

// ----- Pendulum -----

/// `GET /pendulum`: exact against small-angle periods, T(α), and the
/// nonlinear motion against the linear one.
pub async fn pendulum(
    State(state): State<Shared>,
    Extension(peer): Extension<Peer>,
    RawQuery(raw): RawQuery,
) -> Response {
    let q = Query::parse(raw.as_deref());
    let result = if q.get("length").is_some() {
        pendulum_section(&state, peer, q.clone()).await
    } else {
        String::new()
    };
    let form = format!(
        "<form class=\"tool\" id=\"pendulum-form\" method=\"get\" action=\"/pendulum\" data-fragment=\"/fragment/pendulum\" data-result=\"result\">\
<div class=\"row\">{}{}{}</div><div class=\"actions\"><button type=\"submit\">Compare</button></div></form>",
        input("length", "Length l", q.get("length").unwrap_or("0.5"), ""),
        input("amplitude", "Angles α (radians, comma-separated)", q.get("amplitude").unwrap_or("pi/4, pi/6, pi/50, pi/100"), ""),
        input("g", "g (default 9.8)", q.get("g").unwrap_or(""), "inputmode=\"decimal\""),
    );
    html(layout(
        "Pendulum",
        "/pendulum",
        &format!("<h1>The pendulum's period</h1>{form}<section id=\"result\" class=\"result\" aria-live=\"polite\" aria-label=\"Periods\">{result}</section>"),
    ))
}

/// `GET /fragment/pendulum`: the periods and plots alone.
pub async fn pendulum_fragment(
    State(state): State<Shared>,
    Extension(peer): Extension<Peer>,
    RawQuery(raw): RawQuery,
) -> Response {
    let q = Query::parse(raw.as_deref());
    html(pendulum_section(&state, peer, q).await)
}

async fn pendulum_section(state: &Shared, peer: Peer, q: Query) -> String {
    section(state, peer, move || {
        let (length, g, reports) = api::period_reports(&q)?;
        let mut out = format!(
            "<h2>Periods</h2><p>l = {}, g = {}</p><table class=\"periods\" id=\"periods\"><thead><tr><th scope=\"col\">α</th><th scope=\"col\">small-angle T</th><th scope=\"col\">exact T</th><th scope=\"col\">difference</th></tr></thead><tbody>",
            esc(&significant(length)),
            esc(&significant(g))
        );
        for r in &reports {
            let _ = write!(
                out,
                "<tr><td>{}</td><td>{}</td><td>{}</td><td>{:.6}%</td></tr>",
                esc(&significant(r.amplitude)),
                esc(&significant(r.small_angle)),
                esc(&significant(r.exact)),
                r.relative_difference * 100.0
            );
        }
        out.push_str("</tbody></table>");
        let period_query = format!("kind=period&{}", q.encode(&["length", "g"]));
        let motion_query = format!("kind=pendulum&{}", q.encode(&["length", "amplitude", "g"]));
        let _ = write!(
            out,
            "<figure class=\"plot\"><img id=\"period-plot\" src=\"/api/plot?{}\" alt=\"The exact period T against the release angle α, with the small-angle period as a horizontal line\" width=\"720\" height=\"450\"></figure>\
<figure class=\"plot\"><img id=\"pendulum-plot\" src=\"/api/plot?{}\" alt=\"The nonlinear pendulum's angle against time, beside the small-angle solution α cos(√(g/l) t), for the first release angle\" width=\"720\" height=\"450\"></figure>",
            esc(&period_query),
            esc(&motion_query)
        );
        let link = q.encode(&["length", "amplitude", "g"]);
        let _ = write!(out, "<p class=\"permalink\">Link to this result: <a href=\"/pendulum?{}\">{}</a></p>", esc(&link), esc(&format!("/pendulum?{link}")));
        Ok(out)
    })
    .await
}

// ----- Grade -----

/// `GET /grade`: upload exercises and submissions (the script sends them
/// as JSON; nothing is stored).
pub async fn grade() -> Response {
    let content = "<h1>Grade a class</h1>\
<noscript><p class=\"error\">Grading reads your files in the browser and needs JavaScript; without it, use <code>oscillate grade</code>.</p></noscript>\
<form class=\"tool\" id=\"grade-form\" data-grade>\
<div class=\"field wide\"><label for=\"exercise-files\">Exercise files (.toml; none: the section's exercises)</label><input type=\"file\" id=\"exercise-files\" accept=\".toml\" multiple></div>\
<div class=\"field wide\"><label for=\"submissions-file\">Submissions (CSV with student,exercise,part,answer, or JSON Lines)</label><input type=\"file\" id=\"submissions-file\" accept=\".csv,.jsonl,.json,.ndjson,text/csv\" required></div>\
<div class=\"actions\"><button type=\"submit\">Grade</button></div>\
<p class=\"help\">Files are read in this page and sent to this server only; they are graded in memory and never stored.</p></form>\
<section id=\"result\" class=\"result\" aria-live=\"polite\" aria-label=\"Report\"></section>";
    html(layout("Grade", "/grade", content))
}

/// `POST /fragment/grade`: the report as a sortable table, the class
/// summary, and the download buttons.
pub async fn grade_fragment(
    State(state): State<Shared>,
    Extension(peer): Extension<Peer>,
    request: Request,
) -> Response {
    let (body, _upload) = match api::grade_upload(&state, request).await {
        Ok(b) => b,
        Err(response) => return response,
    };
    let shared = Arc::clone(&state);
    let graded = api::run_grading(&state, peer, move |stop| {
        result_html(
            api::graded_class(&shared, &body, report::Format::Json, true, stop)
                .map(|class| report_html(&class.rows, &class.tallied, &class.warnings)),
        )
    })
    .await;
    html(match graded {
        Ok(text) => text,
        Err(Busy::TooLong) => error_html(&api::grade_too_long_message(state.grade_time)),
        Err(Busy::Panicked) => error_html(api::GRADE_INTERNAL_ERROR),
        Err(_) => busy_html(),
    })
}

fn report_html(rows: &[Graded], tallied: &Tallied, warnings: &[String]) -> String {
    let mut out = String::new();
    // Before the summary, where they are read first: they say why the
    // numbers below may not be what was meant.
    if !warnings.is_empty() {
        out.push_str("<ul class=\"notes\" id=\"grade-warnings\" aria-label=\"Warnings\">");
        for w in warnings {
            let _ = write!(
                out,
                "<li>{}</li>",
                diag_block(&format!("warning: {w}"), "warn", "")
            );
        }
        out.push_str("</ul>");
    }
    out.push_str("<h2>Class summary</h2>");
    let _ = write!(
        out,
        "<p id=\"class-summary\">{} students, {} rows; mean score {:.1}%</p>",
        tallied.totals.len(),
        rows.len(),
        tallied.mean * 100.0
    );
    out.push_str("<div class=\"table-wrap\"><table class=\"parts\"><caption>Per part</caption><thead><tr><th scope=\"col\">Exercise</th><th scope=\"col\">Part</th><th scope=\"col\">Submitted</th><th scope=\"col\">Success rate</th><th scope=\"col\">Most common wrong answers</th></tr></thead><tbody>");
    for p in tallied.parts.iter().filter(|p| p.submitted > 0) {
        let wrong: Vec<String> = p
            .common_wrong_answers
            .iter()
            .map(|w| match w.answer.as_str() {
                "" => format!("(empty) ×{}", w.count),
                answer => format!("<code>{}</code> ×{}", esc(answer), w.count),
            })
            .collect();
        let _ = write!(
            out,
            "<tr><td>{}</td><td>{}</td><td>{}</td><td>{:.0}%</td><td>{}</td></tr>",
            esc(&p.exercise),
            esc(&p.part),
            p.submitted,
            p.success_rate * 100.0,
            wrong.join(", ")
        );
    }
    out.push_str("</tbody></table></div>");
    out.push_str("<h2>Report</h2><div class=\"downloads\" id=\"downloads\"><button type=\"button\" data-download=\"csv\">Download CSV</button><button type=\"button\" data-download=\"json\">Download JSON</button><button type=\"button\" data-download=\"gradebook\">Download gradebook (Canvas, Moodle)</button></div>");
    out.push_str("<div class=\"table-wrap\"><table class=\"report sortable\" id=\"report\"><caption>One row per answer; click a column's heading to sort</caption><thead><tr>");
    for (i, name) in [
        "Student", "Exercise", "Part", "Score", "Of", "Correct", "Status", "Feedback",
    ]
    .iter()
    .enumerate()
    {
        let numeric = if matches!(i, 3 | 4) {
            " data-numeric"
        } else {
            ""
        };
        let _ = write!(
            out,
            "<th scope=\"col\" aria-sort=\"none\"><button type=\"button\" data-sort=\"{i}\"{numeric}>{name}</button></th>"
        );
    }
    out.push_str("</tr></thead><tbody>");
    for r in rows {
        let class = match r.status {
            Status::Graded => "",
            Status::Missing | Status::Replaced | Status::NotCounted => " class=\"missing\"",
            Status::Error => " class=\"bad\"",
        };
        // The feedback as the CSV report writes it: how the answer was
        // read, then what its part's policy shows.
        let _ = write!(
            out,
            "<tr{class}><td>{}</td><td>{}</td><td>{}</td><td>{}</td><td>{}</td><td>{}</td><td>{}</td><td>{}</td></tr>",
            esc(&r.student),
            esc(&r.exercise),
            esc(&r.part),
            esc(&report::number(r.score)),
            esc(&report::number(r.max_score)),
            if r.correct { "yes" } else { "no" },
            esc(r.status.name()),
            esc(&report::feedback_text(r, " | "))
        );
    }
    out.push_str("</tbody></table></div>");
    out
}
