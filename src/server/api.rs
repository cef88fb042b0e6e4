//! The JSON API. Each body is what the CLI prints with `--format json`
//! (the same renderer in `oscillate::render`), byte for byte, but that a
//! JSON grade report also carries, in `warnings`, what the command warns of
//! on standard error; bad input is a 400 with the CLI's `{"error": …}`; a
//! busy server a 503 with `Retry-After`; a computation that panicked a 500. Parameters are the CLI's flags as query keys (README,
//! "Web page and API").

use super::limits::{self, Busy};
use super::query::Query;
use super::{typed, Peer, Shared};
use crate::cli;
use axum::body::Bytes;
use axum::extract::{RawQuery, Request, State};
use axum::http::{header, HeaderValue, StatusCode};
use axum::response::{IntoResponse, Response};
use axum::Extension;
use oscillate::check::FeedbackPolicy;
use oscillate::grade::batch::{Assignment, Class, Graded};
use oscillate::grade::exercise::{check_unique_ids, parse_exercise, Exercise};
use oscillate::grade::prepare::{prepare, PreparedExercise};
use oscillate::grade::report::{self, GradescopeStyle, ReportWriter, Tallied};
use oscillate::grade::submission::{self, detect_format, ExerciseParts, ReadOptions};
use oscillate::plot::figure::{render_svg, Figure};
use oscillate::render::error::InputError;
use oscillate::render::{eval as render_eval, period as render_period};
use serde_json::Value;
use std::sync::atomic::AtomicBool;
use std::sync::Arc;

/// What a handler's work ends in, before it becomes a response.
pub enum Failure {
    /// Bad input: 400 with the error's JSON.
    Input(InputError),
    /// Something named that does not exist: 404.
    NotFound(String),
}

impl From<InputError> for Failure {
    fn from(e: InputError) -> Failure {
        Failure::Input(e)
    }
}

impl From<String> for Failure {
    fn from(message: String) -> Failure {
        Failure::Input(InputError::Invalid(message))
    }
}

/// `{"error": {"message"}}` with a status.
pub fn error(status: StatusCode, message: &str) -> Response {
    let body = serde_json::json!({ "error": { "message": message } });
    (status, json_body(&body)).into_response()
}

/// The 503 of a busy server, with `Retry-After`; for a computation that
/// panicked, a 500 without it (sending the request again would panic again).
pub fn busy(why: Busy) -> Response {
    if why == Busy::Panicked {
        return error(StatusCode::INTERNAL_SERVER_ERROR, why.message());
    }
    let mut response = error(StatusCode::SERVICE_UNAVAILABLE, why.message());
    response
        .headers_mut()
        .insert(header::RETRY_AFTER, HeaderValue::from_static("1"));
    response
}

impl Failure {
    /// The response of a failure.
    pub fn response(&self) -> Response {
        match self {
            Failure::Input(e) => (StatusCode::BAD_REQUEST, json_body(&e.json())).into_response(),
            Failure::NotFound(message) => error(StatusCode::NOT_FOUND, message),
        }
    }
}

/// JSON as the CLI prints it: pretty, every string escaped as
/// `safe_json` does, with a trailing newline.
fn json_body(value: &Value) -> Response {
    let text = oscillate::render::safe_json::pretty(value) + "\n";
    typed("application/json", text)
}

/// Runs `job` under the compute limits and turns its result into a
/// response.
pub async fn computed<T: Send + 'static>(
    state: &Shared,
    peer: Peer,
    job: impl FnOnce() -> Result<T, Failure> + Send + 'static,
    respond: impl FnOnce(T) -> Response,
) -> Response {
    match limits::run(&state.compute, peer.0, job).await {
        Ok(Ok(value)) => respond(value),
        Ok(Err(failure)) => failure.response(),
        Err(why) => busy(why),
    }
}

/// `param` values (repeatable, and each may list several separated by
/// commas, as the page's one field does) as `(name, value)` pairs.
pub fn params(q: &Query) -> Result<Vec<(String, String)>, String> {
    let mut out = Vec::new();
    for item in q.all("param") {
        for piece in item.split([',', ';']).filter(|p| !p.trim().is_empty()) {
            match piece.split_once('=') {
                Some((name, value)) if !name.trim().is_empty() && !value.trim().is_empty() => {
                    out.push((name.trim().to_string(), value.trim().to_string()))
                }
                _ => {
                    return Err(format!(
                        "the parameter `{}` needs the form NAME=EXPR, as in c=20",
                        piece.trim()
                    ))
                }
            }
        }
    }
    Ok(out)
}

/// The `model` of a solve request (`solve --model`'s names; none:
/// `spring`, read from the equation).
pub fn model(q: &Query) -> Result<oscillate::ode::Model, Failure> {
    Ok(match q.get("model") {
        Some(name) => cli::solve::parse_model(name)?,
        None => oscillate::ode::Model::FromEquation,
    })
}

/// `GET /api/eval?expression=…&at=t=1`: `oscillate eval --format json`.
pub async fn eval(
    State(state): State<Shared>,
    Extension(peer): Extension<Peer>,
    RawQuery(raw): RawQuery,
) -> Response {
    let q = Query::parse(raw.as_deref());
    computed(&state, peer, move || eval_json(&q), |v| json_body(&v)).await
}

fn eval_json(q: &Query) -> Result<Value, Failure> {
    let expression = q
        .get("expression")
        .ok_or_else(|| Failure::from("give the expression: `expression=2t e^(-t)`".to_string()))?;
    let at = q.named("at")?;
    let report = render_eval::EvalReport::new(expression, &at)?;
    Ok(render_eval::json(&report))
}

/// `GET /api/solve?equation=…&x0=…&v0=…&param=…&model=…`: `oscillate solve
/// --format json` (no equation: the section's overdamped example).
pub async fn solve(
    State(state): State<Shared>,
    Extension(peer): Extension<Peer>,
    RawQuery(raw): RawQuery,
) -> Response {
    let q = Query::parse(raw.as_deref());
    computed(
        &state,
        peer,
        move || {
            let params = params(&q)?;
            let s = cli::solve::solution(
                q.get("equation"),
                q.get("x0"),
                q.get("v0"),
                &params,
                model(&q)?,
            )?;
            Ok(oscillate::render::json::solution(&s))
        },
        |v| json_body(&v),
    )
    .await
}

/// `GET /api/check?…`: with `equation`, `answer`, `x0`, `v0`, `param`,
/// `tolerance`, `oscillate check --format json`; with `exercise`, `part`,
/// `answer` (and `student`), the answer checked against that part of one
/// of the server's exercises, as `grade` would check it.
pub async fn check(
    State(state): State<Shared>,
    Extension(peer): Extension<Peer>,
    RawQuery(raw): RawQuery,
) -> Response {
    let q = Query::parse(raw.as_deref());
    let shared = Arc::clone(&state);
    computed(
        &state,
        peer,
        move || check_json(&shared, &q),
        |v| json_body(&v),
    )
    .await
}

fn check_json(state: &Shared, q: &Query) -> Result<Value, Failure> {
    let (outcome, policy) = check_outcome(state, q)?;
    Ok(cli::check::outcome_json(&outcome, policy))
}

/// The outcome of a check request and the feedback policy it is shown
/// under: an exercise part's own policy, or `feedback` (default `hint`, as
/// `check --feedback`) for an equation.
pub fn check_outcome(
    state: &Shared,
    q: &Query,
) -> Result<(oscillate::check::Outcome, FeedbackPolicy), Failure> {
    let answer = q.get("answer").unwrap_or("");
    if let Some(exercise) = q.get("exercise") {
        let part = q.get("part").unwrap_or("");
        let (e, p) = find_part(&state.prepared, exercise, part)?;
        return Ok((
            p.check(
                &e.id,
                &oscillate::grade::submission::trim_name(q.get("student").unwrap_or("")),
                answer,
            ),
            p.policy,
        ));
    }
    let policy = match q.get("feedback") {
        Some(text) => cli::check::parse_policy(text)?,
        None => FeedbackPolicy::default(),
    };
    let equation = q
        .get("equation")
        .ok_or_else(|| Failure::from("give the equation, or an exercise and part".to_string()))?;
    let tolerance = match q.get("tolerance") {
        Some(t) => t
            .trim()
            .parse::<f64>()
            .map_err(|_| format!("tolerance `{t}` is not a number"))?,
        None => oscillate::check::function::DEFAULT_TOLERANCE,
    };
    let params = params(q)?;
    let outcome = cli::check::outcome(&cli::check::CheckRequest {
        equation,
        answer,
        x0: q.get("x0"),
        v0: q.get("v0"),
        params: &params,
        tolerance,
    })?;
    Ok((outcome, policy))
}

/// An exercise and one of its parts, or a 404 that lists what there is.
pub fn find_part<'a>(
    prepared: &'a [PreparedExercise],
    exercise: &str,
    part: &str,
) -> Result<
    (
        &'a PreparedExercise,
        &'a oscillate::grade::prepare::PreparedPart,
    ),
    Failure,
> {
    let e = prepared.iter().find(|e| e.id == exercise).ok_or_else(|| {
        let ids: Vec<&str> = prepared.iter().map(|e| e.id.as_str()).collect();
        Failure::NotFound(format!(
            "no exercise `{exercise}`; the exercises are {}",
            ids.join(", ")
        ))
    })?;
    let p = e.part(part).ok_or_else(|| {
        let ids: Vec<&str> = e.parts.iter().map(|p| p.id.as_str()).collect();
        Failure::NotFound(format!(
            "no part `{part}` in `{exercise}`; its parts are {}",
            ids.join(", ")
        ))
    })?;
    Ok((e, p))
}

/// `GET /api/period?length=…&amplitude=…&g=…`: `oscillate period --format
/// json`.
pub async fn period(
    State(state): State<Shared>,
    Extension(peer): Extension<Peer>,
    RawQuery(raw): RawQuery,
) -> Response {
    let q = Query::parse(raw.as_deref());
    computed(
        &state,
        peer,
        move || {
            let (_, _, reports) = period_reports(&q)?;
            Ok(render_period::json(&reports))
        },
        |v| json_body(&v),
    )
    .await
}

/// The period reports of a request.
pub fn period_reports(
    q: &Query,
) -> Result<(f64, f64, Vec<oscillate::numeric::period::PeriodReport>), Failure> {
    let length = q
        .get("length")
        .ok_or_else(|| Failure::from("give the length: `length=0.5`".to_string()))?;
    let amplitude = q
        .get("amplitude")
        .ok_or_else(|| Failure::from("give the amplitude: `amplitude=pi/4`".to_string()))?;
    let (length, g, reports) =
        cli::period::reports(length, amplitude, q.get("g"), q.flag("degrees"))?;
    Ok((length, g.unwrap_or(cli::period::DEFAULT_G), reports))
}

/// `GET /api/plot?…`: the SVG `oscillate plot` writes. x(t) with
/// `equation`, `x0`, `v0`, `param`, `vary`, `until`, `envelope`;
/// `kind=period` with `length`, `g`, `from`, `to`; `kind=pendulum` with
/// `length`, `amplitude`, `g`, `until`.
pub async fn plot(
    State(state): State<Shared>,
    Extension(peer): Extension<Peer>,
    RawQuery(raw): RawQuery,
) -> Response {
    let q = Query::parse(raw.as_deref());
    computed(
        &state,
        peer,
        move || {
            let figure = figure(&q)?;
            render_svg(&figure).map_err(|e| Failure::from(e.to_string()))
        },
        |svg| {
            let mut response = typed("image/svg+xml", svg);
            // An SVG opened on its own is a document: it may style itself,
            // and nothing else.
            response.headers_mut().insert(
                header::CONTENT_SECURITY_POLICY,
                HeaderValue::from_static("default-src 'none'; style-src 'unsafe-inline'"),
            );
            response
        },
    )
    .await
}

/// The figure a plot request asks for.
pub fn figure(q: &Query) -> Result<Figure, Failure> {
    let need = |key: &str| -> Result<String, Failure> {
        q.get(key)
            .map(str::to_string)
            .ok_or_else(|| Failure::from(format!("give `{key}`")))
    };
    Ok(match q.get("kind") {
        Some("period") => {
            cli::plot::period(&need("length")?, q.get("g"), q.get("from"), q.get("to"))?
        }
        Some("pendulum") => {
            // The first of a list of amplitudes (the pendulum page's field).
            let amplitude = need("amplitude")?;
            let first = amplitude.split(',').next().unwrap_or("").trim().to_string();
            cli::plot::pendulum(&need("length")?, &first, q.get("g"), q.get("until"))?
        }
        None | Some("motion") => {
            let params = params(q)?;
            // With an equation, x0 and v0 come from their fields or after the
            // equation (`x'' + 4x = 0, x(0) = 1, x'(0) = 0`), as on the CLI.
            let (equation, x0, v0) = match q.get("equation") {
                Some(e) => (e, q.get("x0"), q.get("v0")),
                None => (
                    cli::solve::DEFAULT_EQUATION,
                    Some(q.get("x0").unwrap_or("2")),
                    Some(q.get("v0").unwrap_or("0")),
                ),
            };
            cli::plot::motion(&cli::plot::MotionRequest {
                equation,
                x0,
                v0,
                params: &params,
                vary: q.get("vary"),
                until: q.get("until"),
                envelope: q.flag("envelope"),
            })?
        }
        Some(other) => {
            return Err(Failure::from(format!(
                "kind `{other}` is not a plot; use motion, period or pendulum"
            )))
        }
    })
}

/// `GET /api/exercises`: the server's exercises as a student sees them
/// (statements and prompts, no references).
pub async fn exercises(State(state): State<Shared>) -> Response {
    let list: Vec<Value> = state
        .exercises
        .iter()
        .map(oscillate::render::exercise::student_json)
        .collect();
    json_body(&Value::Array(list))
}

/// The body of `POST /api/grade` and `/fragment/grade`.
#[derive(serde::Deserialize)]
pub struct GradeRequest {
    /// Exercise files (name and text); none means the server's exercises.
    #[serde(default)]
    pub exercises: Vec<Upload>,
    /// The submissions file.
    pub submissions: Upload,
    /// `csv`, `json` (the default), `gradebook` or `gradescope`.
    #[serde(default)]
    pub format: Option<String>,
    /// The exercises assigned (`grade --assignment`); none: those the
    /// submissions name (with `gradescope`, every exercise).
    #[serde(default)]
    pub assignment: Vec<String>,
    /// One student's submission (`grade --student`).
    #[serde(default)]
    pub student: Option<String>,
    /// The feedback policy for this run, overriding the exercise files'
    /// (`grade --feedback`): `verdict`, `hint` or `full`.
    #[serde(default)]
    pub feedback: Option<String>,
}

/// A graded class: its rows (when asked for), the report's text and what
/// the rows add up to.
pub struct GradedClass {
    /// Every report row, in report order (empty unless kept).
    pub rows: Vec<Graded>,
    /// The report in the asked format.
    pub report: String,
    /// Totals, mean and (for JSON) the per-part summary.
    pub tallied: Tallied,
    /// What `oscillate grade` would warn of on standard error (columns of a
    /// row-per-student file that were not read, look-alike student ids, no
    /// row naming a loaded exercise), in that order; the JSON report has
    /// them as its `warnings`.
    pub warnings: Vec<String>,
}

/// A report format by name.
pub fn report_format(name: &str) -> Result<report::Format, Failure> {
    Ok(match name {
        "csv" => report::Format::Csv,
        "json" => report::Format::Json,
        "gradebook" => report::Format::Gradebook,
        "gradescope" => report::Format::Gradescope,
        other => {
            return Err(Failure::from(format!(
                "format `{other}` is not a report format; use csv, json, gradebook or gradescope"
            )))
        }
    })
}

/// An uploaded file, held in memory only.
#[derive(serde::Deserialize)]
pub struct Upload {
    /// Its name (decides CSV or JSON Lines by extension).
    pub name: String,
    /// Its text.
    pub text: String,
}

/// What a class upload is told when its grading outlives the server's time
/// for it: the limit, and what to do instead.
pub fn grade_too_long_message(limit: std::time::Duration) -> String {
    format!(
        "grading this class takes longer than the {} s this server gives one upload, so it was stopped; grade a class this large with the command, which has no time limit (oscillate grade --exercises DIR --submissions FILE), or upload it in smaller parts",
        limit.as_secs()
    )
}

/// The 413 of an upload whose grading was stopped at the server's time for
/// it (413: the upload is more than the server will process; sending it
/// again would not help, so there is no `Retry-After`).
pub fn grade_too_long(limit: std::time::Duration) -> Response {
    error(
        StatusCode::PAYLOAD_TOO_LARGE,
        &grade_too_long_message(limit),
    )
}

/// What a class upload is told when its grading panicked (a bug; the panic's
/// message is on the server's standard error, not in the answer).
pub const GRADE_INTERNAL_ERROR: &str =
    "an internal error occurred while grading this class; please report it";

/// The response of a grading that did not finish: a 413 past the server's
/// time for an upload ([`grade_too_long`]), a 500 for a panic, else the
/// 503 of a busy server.
pub fn grading_failed(why: Busy, limit: std::time::Duration) -> Response {
    match why {
        Busy::TooLong => grade_too_long(limit),
        Busy::Panicked => error(StatusCode::INTERNAL_SERVER_ERROR, GRADE_INTERNAL_ERROR),
        why => busy(why),
    }
}

/// Runs a grading `job` under the compute limits, within the server's time
/// for an upload, telling it to stop (through the flag it is given) when
/// that time is up; `Busy::TooLong` then means the class took too long
/// ([`grading_failed`] answers each way it can end).
pub async fn run_grading<T: Send + 'static>(
    state: &Shared,
    peer: Peer,
    job: impl FnOnce(Arc<AtomicBool>) -> T + Send + 'static,
) -> Result<T, Busy> {
    let stop = Arc::new(AtomicBool::new(false));
    let flag = Arc::clone(&stop);
    limits::run_within(
        &state.compute,
        peer.0,
        state.grade_time,
        Some(stop),
        move || job(flag),
    )
    .await
}

/// Reads a grade request's body within the time and size limits, holding one
/// of the [`limits::MAX_UPLOADS`] upload places (released when the returned
/// permit is dropped, after grading).
pub async fn grade_upload(
    state: &Shared,
    request: Request,
) -> Result<(GradeRequest, tokio::sync::OwnedSemaphorePermit), Response> {
    let Ok(permit) = Arc::clone(&state.uploads).try_acquire_owned() else {
        return Err(busy(Busy::Full));
    };
    Ok((grade_body(request).await?, permit))
}

/// Reads a grade request's body within the time and size limits.
pub async fn grade_body(request: Request) -> Result<GradeRequest, Response> {
    let body = tokio::time::timeout(
        limits::BODY_TIMEOUT,
        axum::body::to_bytes(request.into_body(), limits::MAX_UPLOAD),
    )
    .await;
    let bytes: Bytes = match body {
        Err(_) => {
            return Err(error(
                StatusCode::REQUEST_TIMEOUT,
                "the upload took too long",
            ))
        }
        Ok(Err(_)) => {
            return Err(error(
                StatusCode::PAYLOAD_TOO_LARGE,
                &format!(
                    "the upload is larger than the {} MiB this server accepts; grade a class this large with the command (oscillate grade --exercises DIR --submissions FILE), or upload it in smaller parts",
                    limits::MAX_UPLOAD >> 20
                ),
            ))
        }
        Ok(Ok(b)) => b,
    };
    serde_json::from_slice(&bytes).map_err(|e| {
        error(
            StatusCode::BAD_REQUEST,
            &format!("the body must be {{\"exercises\": [{{\"name\", \"text\"}}], \"submissions\": {{\"name\", \"text\"}}, \"format\"}}: {e}"),
        )
    })
}

/// Grades a request as `oscillate grade` does (the same library steps:
/// prepare, read the submissions into a `Class`, plan, grade, write the
/// report), on the server's grading pool, from text held in memory. Grading
/// stops early once `stop` is set (the report is then incomplete, and the
/// request has been answered already).
pub fn graded_class(
    state: &Shared,
    request: &GradeRequest,
    format: report::Format,
    keep_rows: bool,
    stop: Arc<AtomicBool>,
) -> Result<GradedClass, Failure> {
    let policy = request
        .feedback
        .as_deref()
        .map(cli::check::parse_policy)
        .transpose()?;
    let mut uploaded = if request.exercises.is_empty() {
        // The server's own, prepared at start; prepared again only when
        // this run overrides their policies.
        match policy {
            Some(_) => Some(
                state
                    .exercises
                    .iter()
                    .map(|e| prepare(e).map_err(|e| Failure::from(e.to_string())))
                    .collect::<Result<Vec<_>, _>>()?,
            ),
            None => None,
        }
    } else {
        let mut parsed: Vec<Exercise> = Vec::new();
        for upload in &request.exercises {
            parsed.push(
                parse_exercise(&upload.name, &upload.text)
                    .map_err(|e| Failure::from(e.to_string()))?,
            );
        }
        check_unique_ids(&parsed).map_err(|e| Failure::from(e.to_string()))?;
        Some(
            parsed
                .iter()
                .map(|e| prepare(e).map_err(|e| Failure::from(e.to_string())))
                .collect::<Result<Vec<_>, _>>()?,
        )
    };
    if let (Some(policy), Some(prepared)) = (policy, uploaded.as_mut()) {
        for part in prepared.iter_mut().flat_map(|e| e.parts.iter_mut()) {
            part.policy = policy;
        }
    }
    let exercises: &[PreparedExercise] = uploaded.as_deref().unwrap_or(&state.prepared);
    let gradescope = format == report::Format::Gradescope;
    let mut class = Class::new(exercises);
    // The one student's id as `grade --student` reads it (trimmed, NFC), so
    // the page and the command draw the same numbers.
    let student = request
        .student
        .as_deref()
        .map(|s| submission::trim_name(s).into_owned());
    if let Some(name) = &student {
        class.add_student(name);
    }
    let text = &request.submissions.text;
    let options = ReadOptions {
        student: student.clone(),
        exercises: ExerciseParts::of(exercises),
    };
    let mut rows = submission::rows(
        text.lines().map(str::to_string),
        detect_format(&request.submissions.name, text),
        &options,
    )
    .map_err(|m| Failure::from(format!("{}: {m}", request.submissions.name)))?;
    // What the command would warn of on its standard error.
    let mut warnings: Vec<String> =
        cli::grade::ignored_columns_warning(&request.submissions.name, rows.ignored_columns())
            .into_iter()
            .collect();
    for row in rows.by_ref() {
        class.push(row);
    }
    // One student's grading refuses a class's file, as the command does.
    if let Some(name) = &student {
        let named = rows.students_named();
        warnings.extend(cli::grade::one_students_file(
            &request.submissions.name,
            name,
            named,
        )?);
    }
    warnings.extend(cli::grade::class_warnings(&class, exercises));
    if gradescope && class.students() == 0 {
        class.add_student("submission");
    }
    let assignment = if !request.assignment.is_empty() {
        Assignment::Exercises(request.assignment.clone())
    } else if gradescope {
        Assignment::Exercises(exercises.iter().map(|e| e.id.clone()).collect())
    } else {
        Assignment::Appearing
    };
    let plan = class.plan(&assignment)?.stopping_when(stop);
    let mut writer = ReportWriter::new(format, &plan, GradescopeStyle::default())?;
    for warning in &warnings {
        writer.warn(warning);
    }
    let mut report = writer.start();
    let mut kept = Vec::new();
    state.grade_pool.install(|| {
        plan.grade(&|_| {}, &mut |rows| {
            if keep_rows {
                kept.extend(rows.iter().cloned());
            }
            report.push_str(&writer.rows(rows));
            std::ops::ControlFlow::Continue(())
        })
    });
    let (end, tallied) = writer.finish();
    report.push_str(&end);
    Ok(GradedClass {
        rows: kept,
        report,
        tallied,
        warnings,
    })
}

/// `POST /api/grade`: the report `oscillate grade --format F` writes.
pub async fn grade(
    State(state): State<Shared>,
    Extension(peer): Extension<Peer>,
    request: Request,
) -> Response {
    let (body, _upload) = match grade_upload(&state, request).await {
        Ok(b) => b,
        Err(response) => return response,
    };
    let shared = Arc::clone(&state);
    let graded = run_grading(&state, peer, move |stop| -> Result<_, Failure> {
        let format = report_format(body.format.as_deref().unwrap_or("json"))?;
        let class = graded_class(&shared, &body, format, false, stop)?;
        let content_type = match format {
            report::Format::Csv | report::Format::Gradebook => "text/csv; charset=utf-8",
            report::Format::Json | report::Format::Gradescope => "application/json",
        };
        Ok((content_type, class.report))
    })
    .await;
    match graded {
        Ok(Ok((content_type, text))) => typed(content_type, text),
        Ok(Err(failure)) => failure.response(),
        Err(why) => grading_failed(why, state.grade_time),
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    async fn message(response: Response) -> String {
        let bytes = axum::body::to_bytes(response.into_body(), usize::MAX)
            .await
            .expect("body");
        let v: Value = serde_json::from_slice(&bytes).expect("JSON");
        v["error"]["message"]
            .as_str()
            .expect("a message")
            .to_string()
    }

    #[tokio::test(flavor = "current_thread")]
    async fn a_panic_is_a_500_that_says_so_and_asks_for_a_report() {
        let limit = std::time::Duration::from_secs(60);
        let r = busy(Busy::Panicked);
        assert_eq!(r.status(), StatusCode::INTERNAL_SERVER_ERROR);
        // Sending it again would panic again: no Retry-After.
        assert_eq!(r.headers().get(header::RETRY_AFTER), None);
        assert_eq!(
            message(r).await,
            "an internal error occurred while computing this; please report it"
        );
        let r = grading_failed(Busy::Panicked, limit);
        assert_eq!(r.status(), StatusCode::INTERNAL_SERVER_ERROR);
        assert_eq!(r.headers().get(header::RETRY_AFTER), None);
        assert_eq!(message(r).await, GRADE_INTERNAL_ERROR);
        // The other ways a grading ends keep their answers.
        let r = grading_failed(Busy::TooLong, limit);
        assert_eq!(r.status(), StatusCode::PAYLOAD_TOO_LARGE);
        assert_eq!(message(r).await, grade_too_long_message(limit));
        let r = grading_failed(Busy::Full, limit);
        assert_eq!(r.status(), StatusCode::SERVICE_UNAVAILABLE);
        assert_eq!(
            r.headers().get(header::RETRY_AFTER).map(|v| v.as_bytes()),
            Some(&b"1"[..])
        );
    }
}
