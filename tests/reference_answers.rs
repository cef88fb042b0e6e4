//! Every exercise in exercises/ graded against its own reference answers:
//! the solver's particular solution (and its amplitude–phase form) for each
//! function part, the closed forms written in the files' comments, each
//! number's and formula's own expression, each regime's name; and the whole
//! key graded as one student's submission through the batch.

use super::feedback::{exercises, prepared};
use approx::assert_relative_eq;
use oscillate::grade::batch::{grade, Assignment, Class, Status};
use oscillate::grade::exercise::{Exercise, PartSpec};
use oscillate::grade::prepare::{number_value, regime_of};
use oscillate::grade::report::Tally;
use oscillate::grade::submission::{Row, Submission};
use oscillate::ode::solve_text;
use oscillate::symbolic::print::ascii;

/// The reference answers of every part, as a student would type them:
/// (exercise, part, answer, where it came from).
fn key(exercise: &Exercise) -> Vec<(String, String, String, &'static str)> {
    let mut out = Vec::new();
    for part in &exercise.parts {
        let mut add = |answer: String, from: &'static str| {
            out.push((exercise.id.clone(), part.id.clone(), answer, from));
        };
        match &part.spec {
            PartSpec::Function {
                equation: Some(equation),
                x0,
                v0,
                params,
                ..
            } => {
                let params: Vec<(String, String)> =
                    params.iter().map(|(k, v)| (k.clone(), v.clone())).collect();
                let solution = solve_text(equation, x0.as_deref(), v0.as_deref(), &params)
                    .unwrap_or_else(|e| panic!("{} {}: {e}", exercise.id, part.id));
                let particular = solution.particular.expect("a particular solution");
                add(ascii(&particular), "solver");
                if let Some(form) = &solution.amplitude_phase {
                    add(ascii(&form.form), "solver, amplitude-phase");
                }
            }
            PartSpec::Function {
                answer: Some(answer),
                ..
            } => add(answer.clone(), "answer"),
            PartSpec::Function { .. } => panic!("{} {}: no reference", exercise.id, part.id),
            PartSpec::Formula { answer, .. } => add(answer.clone(), "answer"),
            PartSpec::Number { answer, unit, .. } => {
                add(answer.clone(), "answer");
                let value = number_value(answer).expect("reference number");
                add(format!("{value:.12}"), "value");
                if let Some(u) = unit {
                    add(format!("{value:.12} {u}"), "value with unit");
                }
            }
            PartSpec::Regime {
                answer: Some(name), ..
            } => add(name.clone(), "answer"),
            PartSpec::Regime {
                equation: Some(equation),
                params,
                ..
            } => {
                let (accepted, _) = regime_of(equation, params).expect("regime");
                for regime in accepted {
                    add(regime.words().to_string(), "regime");
                }
            }
            PartSpec::Regime { .. } => panic!("{} {}: no reference", exercise.id, part.id),
            // The section's own files have none of the homework kinds; the homework
            // set is graded against its keys in tests/homework.rs.
            other => panic!("{} {}: no key for {:?}", exercise.id, part.id, other.kind()),
        }
    }
    out
}

/// The closed forms in an exercise file's comments, per part: a comment
/// line inside a `[[part]]` block that writes `x = …` and ends with a full
/// stop. Of a chain `x = general = particular.`, the last member is taken
/// (`x = x0*cos(sqrt(k/m)*t) = 2*cos(sqrt(2)*t).`).
fn closed_forms(text: &str) -> Vec<(String, String)> {
    let mut out = Vec::new();
    let mut part: Option<String> = None;
    let mut in_part = false;
    let mut pending: Vec<String> = Vec::new();
    let mut flush = |part: &Option<String>, pending: &mut Vec<String>| {
        if let Some(id) = part {
            for form in pending.drain(..) {
                out.push((id.clone(), form));
            }
        }
        pending.clear();
    };
    for line in text.lines() {
        let line = line.trim();
        if line == "[[part]]" {
            flush(&part, &mut pending);
            part = None;
            in_part = true;
            // Comments above the first part (the file's header) are dropped.
            pending.clear();
        } else if let Some(id) = line.strip_prefix("id = \"").filter(|_| in_part) {
            part = Some(id.trim_end_matches('"').to_string());
        } else if let Some(comment) = line.strip_prefix('#') {
            let comment = comment.trim();
            if let (Some(at), true) = (comment.find("x = "), comment.ends_with('.')) {
                let chain = &comment[at + 4..comment.len() - 1];
                let last = chain.rsplit(" = ").next().unwrap_or(chain).trim();
                pending.push(last.to_string());
            }
        }
    }
    flush(&part, &mut pending);
    out
}

#[test]
fn every_exercise_is_right_against_its_own_references() {
    let exercises_ = exercises();
    let prepared = prepared();
    let mut checked = 0;
    for (exercise, ready) in exercises_.iter().zip(&prepared) {
        for (e, p, answer, from) in key(exercise) {
            let part = ready.part(&p).expect("part");
            let o = part.check(&e, "key", &answer);
            assert!(o.correct, "{e} {p} ({from}): {answer}\n{o:#?}");
            assert_relative_eq!(o.score, 1.0);
            checked += 1;
        }
    }
    // Six problems and five worked examples, 45 parts, some with two forms.
    let parts: usize = exercises_.iter().map(|e| e.parts.len()).sum();
    assert_eq!(parts, 45);
    assert!(checked > parts, "{checked}");
}

#[test]
fn the_closed_forms_in_the_comments_are_right() {
    let dir = concat!(env!("CARGO_MANIFEST_DIR"), "/exercises");
    let prepared = prepared();
    let mut found = 0;
    for exercise in exercises() {
        let text = std::fs::read_to_string(format!("{dir}/{}", exercise.file))
            .or_else(|_| std::fs::read_to_string(format!("{dir}/{}.toml", exercise.id)))
            .expect("exercise file");
        let ready = prepared
            .iter()
            .find(|e| e.id == exercise.id)
            .expect("prepared");
        for (part, form) in closed_forms(&text) {
            let p = ready
                .part(&part)
                .unwrap_or_else(|| panic!("{}: no part {part}", exercise.id));
            let o = p.check(&exercise.id, "comment", &form);
            assert!(
                o.correct,
                "{} {part}: the comment's {form}\n{o:#?}",
                exercise.id
            );
            found += 1;
        }
    }
    // Every function part of Problems 3 and 4 and of the worked examples
    // has one (the underdamped example two).
    assert!(
        found >= 15,
        "only {found} closed forms found in the comments"
    );
}

#[test]
fn the_whole_key_graded_as_one_submission_scores_full_marks() {
    let prepared = prepared();
    let mut rows = Vec::new();
    for exercise in exercises() {
        // The first form of each part's reference.
        let mut seen = std::collections::BTreeSet::new();
        for (e, p, answer, _) in key(&exercise) {
            if seen.insert(p.clone()) {
                rows.push(Row {
                    line: rows.len() + 2,
                    content: Ok(Submission {
                        student: "key".to_string(),
                        exercise: e,
                        part: p,
                        answer,
                    }),
                });
            }
        }
    }
    let graded = grade(&prepared, &rows, &|_| {});
    assert_eq!(graded.len(), rows.len(), "no missing parts");
    for g in &graded {
        assert_eq!(g.status, Status::Graded);
        assert!(g.correct, "{} {}: {:?}", g.exercise, g.part, g.feedback);
        assert_relative_eq!(g.score, g.max_score);
        assert_relative_eq!(g.fraction, 1.0);
    }
    let mut class = Class::new(&prepared);
    for row in rows {
        class.push(row);
    }
    let plan = class.plan(&Assignment::Appearing).unwrap();
    let mut tally = Tally::new(&plan, false);
    plan.grade(&|_| {}, &mut |chunk| {
        tally.add(&chunk);
        std::ops::ControlFlow::Continue(())
    });
    let totals = tally.finish().totals;
    assert_eq!(totals.len(), 1);
    assert_relative_eq!(totals[0].fraction, 1.0);
    assert_relative_eq!(totals[0].score, plan.possible());
}
