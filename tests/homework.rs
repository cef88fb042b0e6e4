//! Per-student variants: the `[draw]` format and its errors, deterministic draws (across
//! runs and thread counts), their distribution over a 1,000-student roster, `require`,
//! templates, and the homework set graded against each student's own numbers.

use oscillate::check::Feedback;
use oscillate::grade::batch::{grade, Graded, Status};
use oscillate::grade::exercise::{parse_exercise, Exercise, ExerciseError, PartSpec, Scope};
use oscillate::grade::prepare::{prepare, PreparedExercise, TemplatePool};
use oscillate::grade::submission::{Row, Submission};
use oscillate::grade::variant::{params_with, sheet, Drawer, Draws};
use oscillate::ode::solve_text;
use oscillate::symbolic::print::ascii;
use std::collections::{BTreeMap, BTreeSet};

/// Every file of the homework set, parsed, in name order; each is named
/// after its id.
pub fn homework() -> Vec<Exercise> {
    crate::exercise_files::toml_files("exercises/homework")
        .iter()
        .map(|(name, text)| {
            let e = parse_exercise(name, text).unwrap_or_else(|e| panic!("{e}"));
            assert_eq!(
                format!("{}.toml", e.id),
                *name,
                "a file is named after its id"
            );
            e
        })
        .collect()
}

fn load(id: &str) -> Exercise {
    homework().into_iter().find(|e| e.id == id).unwrap()
}

fn value(e: &Exercise, student: &str, name: &str) -> String {
    let d = Drawer::new(e).unwrap();
    d.draw(student)
        .texts()
        .into_iter()
        .find(|(n, _)| n == name)
        .unwrap()
        .1
}

const HEADER: &str = "id = \"d\"\ntitle = \"Drawn\"\nseed = \"s\"\n";
const PART: &str =
    "\n[[part]]\nid = \"T\"\nkind = \"number\"\nanswer = \"2*pi*sqrt(m/k)\"\nunit = \"s\"\n";

#[track_caller]
fn bad(draw: &str) -> (ExerciseError, String) {
    let text = format!("{HEADER}\n[draw]\n{draw}\n{PART}");
    match parse_exercise("bad.toml", &text) {
        Ok(_) => panic!("expected an error for {draw}"),
        Err(e) => {
            let m = e.to_string();
            (e, m)
        }
    }
}

// ---- the format ---------------------------------------------------------------------------

#[test]
fn every_homework_file_loads_and_prepares() {
    let all = homework();
    let ids: Vec<&str> = all.iter().map(|e| e.id.as_str()).collect();
    assert_eq!(
        ids,
        [
            "hw-critical",
            "hw-overdamped",
            "hw-p3",
            "hw-p4",
            "hw-p5",
            "hw-p6",
            "hw-pendulum",
            "hw-undamped",
            "hw-underdamped"
        ]
    );
    for e in &all {
        assert!(e.draw.is_some(), "{} draws", e.id);
        let p = prepare(e).unwrap_or_else(|err| panic!("{err}"));
        assert!(p.variants.is_some());
        // Every student's version prepares, for a few students.
        let v = p.variants.as_ref().unwrap();
        for s in ["s001", "s002", "alice", ""] {
            let variant = v.draw(s);
            for i in 0..e.parts.len() {
                v.prepare_part(i, &variant)
                    .unwrap_or_else(|err| panic!("{} {s}: {err}", e.id));
            }
        }
    }
    // The set has every part kind the issue asks for.
    let kinds: BTreeSet<&str> = all
        .iter()
        .flat_map(|e| e.parts.iter().map(|p| p.kind().name()))
        .collect();
    for kind in [
        "function", "regime", "roots", "general", "number", "equation",
    ] {
        assert!(kinds.contains(kind), "{kind}");
    }
}

#[test]
fn the_draw_table_reads_exactly() {
    let e = load("hw-undamped");
    let draw = e.draw.as_ref().unwrap();
    let names: Vec<&str> = draw.entries.iter().map(|d| d.name.as_str()).collect();
    assert_eq!(names, ["m", "k", "x0"]);
    assert_eq!(draw.entries[0].source.count(), Some(19));
    assert_eq!(draw.entries[1].source.count(), Some(39));
    // 0.5 steps are exact decimals, not doubles.
    let values: BTreeSet<String> = (0..19)
        .map(|i| {
            ascii(&oscillate::symbolic::Expr::Num(
                draw.entries[0].source.value(i).unwrap(),
            ))
        })
        .collect();
    assert!(values.contains("9.5") && values.contains("1") && values.contains("10"));
    assert_eq!(e.seed.as_deref(), Some("oscillate-homework"));
    // A step of 0.1 gives tenths exactly.
    let text = format!("{HEADER}\n[draw]\nm = {{ range = [0.1, 0.3], step = 0.1 }}\nk = {{ range = [1, 2] }}\n{PART}");
    let e = parse_exercise("ok.toml", &text).unwrap();
    let source = &e.draw.as_ref().unwrap().entries[0].source;
    assert_eq!(source.count(), Some(3));
    let third = ascii(&oscillate::symbolic::Expr::Num(source.value(2).unwrap()));
    assert_eq!(third, "0.3");
    // Fractions as strings.
    let text = format!("{HEADER}\n[draw]\nm = {{ range = [\"1/3\", 1], step = \"1/3\" }}\nk = {{ choose = [\"1/2\", 2] }}\n{PART}");
    let e = parse_exercise("ok.toml", &text).unwrap();
    assert_eq!(e.draw.as_ref().unwrap().entries[0].source.count(), Some(3));
}

#[test]
fn draw_errors_name_the_line_and_key() {
    let (e, m) = bad("m = { rnage = [1, 10], step = 1 }\nk = { range = [1, 2] }");
    assert!(
        matches!(e, ExerciseError::UnknownKey { line: 6, ref key, suggestion: Some(ref s), .. } if key == "draw.m.rnage" && s == "range"),
        "{m}"
    );
    assert_eq!(
        m,
        "bad.toml:6: draw: unknown key `draw.m.rnage` (did you mean `range`?)"
    );
    let (e, m) = bad("m = { range = [1, 10], step = 0 }\nk = { range = [1, 2] }");
    assert!(matches!(e, ExerciseError::BadStep { line: 6, .. }), "{m}");
    assert!(m.contains("a step must be greater than 0"), "{m}");
    let (e, m) = bad("m = { range = [1, 10], step = \"big\" }\nk = { range = [1, 2] }");
    assert!(matches!(e, ExerciseError::WrongType { line: 6, .. }), "{m}");
    let (e, _) = bad("m = { range = [10, 1] }\nk = { range = [1, 2] }");
    assert!(matches!(e, ExerciseError::BadRange { line: 6, .. }));
    let (e, m) = bad("m = { range = [0.5, 2] }\nk = { range = [1, 2] }");
    assert!(
        matches!(e, ExerciseError::MissingKey { ref key, .. } if key == "draw.m.step"),
        "{m}"
    );
    let (e, _) = bad("m = { range = [1, 2], choose = [1, 2] }\nk = { range = [1, 2] }");
    assert!(matches!(e, ExerciseError::ConflictingKeys { .. }));
    let (e, _) = bad("m = 5\nk = { range = [1, 2] }");
    assert!(matches!(e, ExerciseError::WrongType { line: 6, .. }));
    let (e, _) = bad("m = { choose = [] }\nk = { range = [1, 2] }");
    assert!(matches!(e, ExerciseError::EmptyValue { .. }));
    let (e, _) = bad("t = { range = [1, 2] }\nm = 1");
    assert!(matches!(e, ExerciseError::BadName { ref key, .. } if key == "draw.t"));
    let (e, m) = bad("m = { range = [1, 2], step = 1e-12 }\nk = { range = [1, 2] }");
    assert!(matches!(e, ExerciseError::BadStep { .. }), "{m}");
    let (e, _) = bad("m = { value = \"k +\" }\nk = { range = [1, 2] }");
    assert!(matches!(
        e,
        ExerciseError::BadExpression {
            scope: Scope::Draw,
            line: 6,
            ..
        }
    ));
    // A computed value may use only the names above it.
    let (e, m) = bad("m = { value = \"2*k\" }\nk = { range = [1, 2] }");
    assert!(matches!(e, ExerciseError::BadExpression { .. }), "{m}");
    // Only computed values: nothing is drawn, and the error says so.
    let (e, m) = bad("m = { value = \"2\" }\nk = { value = \"3*m\" }");
    assert!(matches!(e, ExerciseError::InfeasibleDraw { .. }), "{m}");
    assert!(m.contains("every name of the table is computed"), "{m}");
    let (e, m) = bad("m = { range = [1, 2] }\nk = { range = [1, 2] }\nrequire = \"m + k\"");
    assert!(
        matches!(e, ExerciseError::BadExpression { line: 8, ref key, .. } if key == "require"),
        "{m}"
    );
    let (e, _) = bad("m = { range = [1, 2] }\nk = { range = [1, 2] }\nrequire = 3");
    assert!(matches!(e, ExerciseError::WrongType { .. }));
    // Templates: an unknown name, an unclosed brace, a bad format, with the line.
    for (statement, why) in [
        ("m = {q}", "does not read"),
        ("m = {m", "no closing"),
        ("m = {m:.x}", "format"),
        ("m = }", "without its"),
    ] {
        let text = format!("id = \"d\"\ntitle = \"D\"\nstatement = \"{statement}\"\n\n[draw]\nm = {{ range = [1, 2] }}\nk = {{ range = [1, 2] }}\n{PART}");
        match parse_exercise("bad.toml", &text) {
            Err(ExerciseError::BadTemplate {
                line: 3,
                key,
                why: w,
                ..
            }) => {
                assert_eq!(key, "statement");
                assert!(w.contains(why), "{w}");
            }
            other => panic!("{statement}: {other:?}"),
        }
    }
    // A drawn name fixed again by a part.
    let text = format!("{HEADER}\n[draw]\nm = {{ range = [1, 2] }}\n\n[[part]]\nid = \"r\"\nkind = \"regime\"\nequation = \"m*x'' + x = 0\"\nparams = {{ m = \"2\" }}\n");
    let e = parse_exercise("bad.toml", &text).unwrap_err();
    assert!(
        matches!(e, ExerciseError::ConflictingKeys { ref key, .. } if key == "params.m"),
        "{e}"
    );
    // A name of several letters in an equation would read as a product.
    let text = format!("{HEADER}\n[draw]\nRm = {{ range = [1, 2] }}\n\n[[part]]\nid = \"r\"\nkind = \"regime\"\nequation = \"x'' + Rm*x = 0\"\n");
    let e = parse_exercise("bad.toml", &text).unwrap_err();
    assert!(
        matches!(e, ExerciseError::BadName { line: 6, ref key, .. } if key == "draw.Rm"),
        "{e}"
    );
    // Units and the missing-unit policy are checked when the file loads.
    let text = format!(
        "{HEADER}\n[[part]]\nid = \"T\"\nkind = \"number\"\nanswer = \"1\"\nunit = \"secnds\"\n"
    );
    let e = parse_exercise("bad.toml", &text).unwrap_err();
    assert!(
        matches!(e, ExerciseError::UnknownUnit { line: 9, .. }),
        "{e}"
    );
    assert!(e.to_string().contains("did you mean `s`?"), "{e}");
    let text = format!("{HEADER}\n[[part]]\nid = \"T\"\nkind = \"number\"\nanswer = \"1\"\nunit = \"s\"\nmissing_unit = \"rejct\"\n");
    let e = parse_exercise("bad.toml", &text).unwrap_err();
    assert_eq!(e.to_string(), "bad.toml:10: part \"T\": `missing_unit = \"rejct\"` (did you mean `reject`?) is not allowed here; use accept, reject");
    // New kinds' keys.
    let text = format!("{HEADER}\n[[part]]\nid = \"r\"\nkind = \"roots\"\n");
    assert!(
        matches!(parse_exercise("bad.toml", &text), Err(ExerciseError::MissingKey { ref key, .. }) if key == "equation")
    );
    let text =
        format!("{HEADER}\n[[part]]\nid = \"e\"\nkind = \"equation\"\nanswer = \"s^2 + 1\"\n");
    assert!(matches!(
        parse_exercise("bad.toml", &text),
        Err(ExerciseError::BadChoice { .. })
    ));
    let text = format!("{HEADER}\n[[part]]\nid = \"g\"\nkind = \"general\"\nequation = \"x'' + x = 0\"\nunit = \"s\"\n");
    assert!(matches!(
        parse_exercise("bad.toml", &text),
        Err(ExerciseError::KeyNotForKind { .. })
    ));
}

// ---- require ------------------------------------------------------------------------------

#[test]
fn an_infeasible_require_is_a_load_error() {
    // Small grid: every combination is tried.
    let (e, m) = bad("m = { range = [1, 10] }\nk = { range = [1, 10] }\nrequire = \"m*k > 100\"");
    assert!(
        matches!(e, ExerciseError::InfeasibleDraw { line: 8, .. }),
        "{m}"
    );
    assert!(
        m.contains("satisfies `require` (all 100 were tried)"),
        "{m}"
    );
    // Large grid: random draws, bounded.
    let (e, m) =
        bad("m = { range = [1, 1000000] }\nk = { range = [1, 1000000] }\nrequire = \"m + k < 0\"");
    assert!(matches!(e, ExerciseError::InfeasibleDraw { .. }), "{m}");
    assert!(m.contains("none of 20000 random draws"), "{m}");
    // A rare but possible condition on a small grid is met by every student.
    let text = format!("{HEADER}\n[draw]\nm = {{ range = [1, 300] }}\nk = {{ range = [1, 300] }}\nrequire = \"m*k = 299*300\"\n{PART}");
    let e = parse_exercise("ok.toml", &text).unwrap();
    let d = Drawer::new(&e).unwrap();
    for s in 0..20 {
        let m = d.draw(&format!("s{s}")).map();
        let product = oscillate::symbolic::simplify::simplify(&oscillate::symbolic::Expr::times(
            m["m"].clone(),
            m["k"].clone(),
        ));
        assert_eq!(ascii(&product), "89700");
    }
}

#[test]
fn a_require_on_its_boundary_is_decided_exactly_within_a_bound() {
    // Found by fuzzing the exercise loader: a condition that floating point cannot
    // decide anywhere (its sides differ by 10^-30) was decided exactly for each of the
    // 2,000,000 combinations of the grid, one simplification each: 11 s. Decisions
    // are now kept per value of the names the condition reads (m alone here: 1,000),
    // and bounded in work.
    let started = std::time::Instant::now();
    let (e, m) =
        bad("m = { range = [1, 1000] }\nk = { range = [1, 2000] }\nrequire = \"m = m + 10^-30\"");
    assert!(
        matches!(e, ExerciseError::InfeasibleDraw { line: 8, .. }),
        "{m}"
    );
    assert!(m.contains("(all 2000000 were tried)"), "{m}");
    // One that reads every name is refused once its work runs out, with a reason.
    let (e, m) = bad(
        "m = { range = [1, 1000] }\nk = { range = [1, 2000] }\nrequire = \"m*k = m*k + 10^-30\"",
    );
    assert!(
        matches!(e, ExerciseError::InfeasibleDraw { line: 8, .. }),
        "{m}"
    );
    assert!(
        m.contains("too many combinations to decide each exactly"),
        "{m}"
    );
    // A pinned value on its boundary for a twelfth of a grid searched whole is
    // decided once, and the rare condition after it still met by every student.
    let text = format!("{HEADER}\n[draw]\nc = {{ range = [1, 12] }}\nm = {{ range = [1, 400] }}\nk = {{ range = [1, 400] }}\nrequire = [\"c = 12\", \"m*k = 399*400\"]\n{PART}");
    let e = parse_exercise("ok.toml", &text).expect("a pinned value is not a hard condition");
    let d = Drawer::new(&e).unwrap();
    for s in 0..20 {
        let v = d.draw(&format!("s{s}")).map();
        assert_eq!(ascii(&v["c"]), "12");
        assert!(["399", "400"].contains(&ascii(&v["m"]).as_str()), "{v:?}");
    }
    // Students' draws on a grid too large to search whole are bounded too: each
    // draw's attempts that fall on the boundary end with a fallback.
    let text = format!("{HEADER}\n[draw]\nm = {{ range = [1, 100000] }}\nk = {{ range = [1, 300] }}\nrequire = \"m*0 = (k - 7)*10^-30\"\n{PART}");
    let e = parse_exercise("ok.toml", &text).expect("k = 7 is met by some draws");
    let d = Drawer::new(&e).unwrap();
    for s in 0..20 {
        assert_eq!(ascii(&d.draw(&format!("s{s}")).map()["k"]), "7");
    }
    // Unoptimised builds are slower; the 11 s were a release build's.
    assert!(
        started.elapsed() < std::time::Duration::from_secs(20),
        "{:?}",
        started.elapsed()
    );
}

#[test]
fn a_rarely_met_require_on_a_larger_grid_is_searched_whole_and_drawn_evenly() {
    // 160,000 combinations (more than are enumerated at once), 2 of which meet
    // `require`: random probes find them rarely, so the grid is searched whole.
    let text = format!("{HEADER}\n[draw]\nm = {{ range = [1, 400] }}\nk = {{ range = [1, 400] }}\nrequire = \"m*k = 399*400\"\n{PART}");
    let e = parse_exercise("ok.toml", &text).expect("a rare condition is not an impossible one");
    let d = Drawer::new(&e).unwrap();
    let mut seen: BTreeMap<String, usize> = BTreeMap::new();
    for s in 0..400 {
        let m = d.draw(&format!("s{s}")).map();
        *seen.entry(ascii(&m["m"])).or_default() += 1;
    }
    assert_eq!(seen.keys().cloned().collect::<Vec<_>>(), ["399", "400"]);
    // Evenly: each of the two about half the time (400 students, 5 sigma).
    assert!(seen.values().all(|&n| (150..=250).contains(&n)), "{seen:?}");
    // 19 of 104,880 combinations (the hw-underdamped grid with three names
    // fixed): every student gets one of the 19, each about equally often.
    let text = format!("{HEADER}\n[draw]\nm = {{ range = [1, 10], step = 0.5 }}\nk = {{ range = [5, 50] }}\nc = {{ range = [1, 12] }}\nx0 = {{ range = [0.5, 5], step = 0.5 }}\nrequire = [\"c = 12\", \"k = 50\", \"x0 = 5\"]\n{PART}");
    let e = parse_exercise("ok.toml", &text).unwrap();
    let d = Drawer::new(&e).unwrap();
    let mut counts: BTreeMap<String, usize> = BTreeMap::new();
    for s in 0..3800 {
        let m = d.draw(&format!("s{s}")).map();
        assert_eq!(
            (ascii(&m["c"]), ascii(&m["k"]), ascii(&m["x0"])),
            ("12".into(), "50".into(), "5".into())
        );
        *counts.entry(ascii(&m["m"])).or_default() += 1;
    }
    assert_eq!(counts.len(), 19, "{counts:?}");
    // 200 expected each; chi-squared on 18 degrees of freedom stays under 45
    // (p < 0.001) for an even draw; the fallbacks' skew gave 592.
    let chi2: f64 = counts
        .values()
        .map(|&n| (n as f64 - 200.0).powi(2) / 200.0)
        .sum();
    assert!(chi2 < 45.0, "chi-squared {chi2}: {counts:?}");
}

#[test]
fn computed_values_that_are_never_finite_or_grow_without_bound_are_load_errors() {
    // Never finite: the computed value is blamed, not `require` (there is none).
    let (e, m) =
        bad("m = { range = [1, 10] }\nk = { range = [1, 10] }\nb = { value = \"1/(k-k)\" }");
    assert!(matches!(e, ExerciseError::InfeasibleDraw { .. }), "{m}");
    assert!(m.contains("computed value `b` a finite value"), "{m}");
    assert!(!m.contains("satisfies"), "{m}");
    let (_, m) = bad("m = { range = [1, 10] }\nb = { value = \"10^(10^9)\" }\nrequire = \"m > 0\"");
    assert!(m.contains("computed value `b` a finite value"), "{m}");
    // A chain that doubles with every step is refused at once, with its line.
    let mut draw = String::from("m = { range = [1, 10] }\nv0 = { value = \"m*m\" }\n");
    for i in 1..40 {
        draw.push_str(&format!("v{i} = {{ value = \"v{}*v{}\" }}\n", i - 1, i - 1));
    }
    let start = std::time::Instant::now();
    let (e, m) = bad(&draw);
    assert!(start.elapsed() < std::time::Duration::from_secs(2), "{m}");
    assert!(matches!(e, ExerciseError::BadExpression { .. }), "{m}");
    assert!(
        m.contains("too large once the values it uses are written in"),
        "{m}"
    );
    assert!(m.starts_with("bad.toml:"), "{m}");
}

#[test]
fn a_placeholder_without_a_value_is_a_load_error() {
    for (placeholder, comes_to) in [("{1/(k-k)}", "1/0"), ("{sqrt(m - 20)}", "sqrt(-")] {
        let text = format!(
            "{HEADER}statement = \"m = {{m}}, and {placeholder}\"\n[draw]\nm = {{ range = [1, 10] }}\nk = {{ range = [1, 10] }}\n{PART}"
        );
        let e = parse_exercise("bad.toml", &text).expect_err(placeholder);
        let m = e.to_string();
        assert!(
            matches!(e, ExerciseError::BadTemplate { line: 4, .. }),
            "{m}"
        );
        assert!(m.contains("has no value"), "{m}");
        assert!(m.contains(comes_to), "{m}");
        assert!(m.contains("(with m = "), "{m}");
    }
    // A value that exists for every draw is fine, exact or rounded.
    let text = format!("{HEADER}statement = \"{{sqrt(m + k)}} and {{sqrt(m*k):.3}}\"\n[draw]\nm = {{ range = [1, 10] }}\nk = {{ range = [1, 10] }}\n{PART}");
    parse_exercise("ok.toml", &text).expect("loads");
}

#[test]
fn names_that_mean_something_in_answers_cannot_be_drawn() {
    for (name, why) in [
        ("e", "constant"),
        ("E", "constant"),
        ("pi", "constant"),
        ("i", "imaginary unit"),
        ("j", "imaginary unit"),
        ("sin", "function"),
        ("exp", "function"),
        ("t", "reserved"),
    ] {
        let (_, m) = bad(&format!(
            "m = {{ range = [1, 10] }}\nk = {{ range = [1, 10] }}\n{name} = {{ range = [1, 2] }}"
        ));
        assert!(
            m.contains(&format!("`{name}`")) || m.contains(name),
            "{name}: {m}"
        );
        assert!(m.contains(why), "{name}: {m}");
    }
}

#[test]
fn require_is_exact_on_the_boundary() {
    // c^2 = 4mk exactly on a decimal grid (a double would miss some of these).
    let text = format!("{HEADER}\n[draw]\nm = {{ range = [0.1, 2], step = 0.1 }}\nk = {{ range = [0.1, 2], step = 0.1 }}\nc = {{ range = [0.1, 4], step = 0.1 }}\nrequire = \"c^2 = 4*m*k\"\n{PART}");
    let e = parse_exercise("ok.toml", &text).unwrap();
    let d = Drawer::new(&e).unwrap();
    for s in 0..200 {
        let v = d.draw(&format!("s{s}")).map();
        let difference =
            oscillate::symbolic::simplify::simplify(&oscillate::symbolic::Expr::minus(
                oscillate::symbolic::Expr::pow(v["c"].clone(), oscillate::symbolic::Expr::int(2)),
                oscillate::symbolic::Expr::mul(vec![
                    oscillate::symbolic::Expr::int(4),
                    v["m"].clone(),
                    v["k"].clone(),
                ]),
            ));
        assert!(difference.is_zero(), "{v:?}");
    }
    // Every homework draw of the underdamped example is underdamped, for 1,000 students.
    let e = load("hw-underdamped");
    let d = Drawer::new(&e).unwrap();
    for s in 0..1000 {
        let v = d.draw(&format!("s{s:04}")).map();
        let f = |n: &str| oscillate::symbolic::eval::eval_real(&v[n], &Default::default()).unwrap();
        assert!(f("c") * f("c") < 4.0 * f("m") * f("k"));
    }
}

// ---- determinism and distribution ---------------------------------------------------------

#[test]
fn the_same_student_gets_the_same_numbers() {
    let e = load("hw-underdamped");
    // Golden values: the same on every platform and run (SplitMix64 over FNV-1a).
    let a = Drawer::new(&e).unwrap().draw("s001").texts();
    let b = Drawer::new(&e).unwrap().draw("s001").texts();
    assert_eq!(a, b);
    insta::assert_debug_snapshot!(a);
    // Another student, another draw; another seed, other numbers.
    assert_ne!(a, Drawer::new(&e).unwrap().draw("s002").texts());
    let mut other = e.clone();
    other.seed = Some("spring-2028".to_string());
    assert_ne!(a, Drawer::new(&other).unwrap().draw("s001").texts());
    // Computed values follow the drawn ones exactly.
    let c = load("hw-critical");
    for s in ["s001", "s002", "s003"] {
        let v = Drawer::new(&c).unwrap().draw(s).map();
        let ok = oscillate::symbolic::simplify::simplify(&oscillate::symbolic::Expr::minus(
            oscillate::symbolic::Expr::pow(v["c"].clone(), oscillate::symbolic::Expr::int(2)),
            oscillate::symbolic::Expr::mul(vec![
                oscillate::symbolic::Expr::int(4),
                v["m"].clone(),
                v["k"].clone(),
            ]),
        ));
        assert!(ok.is_zero(), "c^2 = 4mk for {s}: {v:?}");
    }
    assert_eq!(value(&c, "s001", "c"), value(&c, "s001", "c"));
}

#[test]
fn draws_do_not_depend_on_the_thread_count() {
    let prepared: Vec<PreparedExercise> = homework().iter().map(|e| prepare(e).unwrap()).collect();
    let students: Vec<String> = (0..200).map(|i| format!("s{i:03}")).collect();
    let names: Vec<&str> = students.iter().map(String::as_str).collect();
    let snapshot = |threads: usize| {
        let pool = rayon::ThreadPoolBuilder::new()
            .num_threads(threads)
            .build()
            .unwrap();
        pool.install(|| {
            let class = Draws::new(&prepared, &names, &[]);
            let mut out = Vec::new();
            for (e, ex) in prepared.iter().enumerate() {
                for s in &names {
                    out.push(format!("{} {s} {:?}", ex.id, class.drawn(e, s)));
                }
            }
            out
        })
    };
    assert_eq!(snapshot(1), snapshot(2));
    assert_eq!(snapshot(1), snapshot(4));
}

#[test]
fn a_roster_of_1000_spreads_over_the_grid() {
    let e = load("hw-undamped");
    let d = Drawer::new(&e).unwrap();
    let mut counts: BTreeMap<String, usize> = BTreeMap::new();
    let mut distinct = BTreeSet::new();
    for s in 0..1000 {
        let v = d.draw(&format!("student-{s}")).texts();
        *counts.entry(v[0].1.clone()).or_default() += 1;
        distinct.insert(v);
    }
    // m takes its 19 values about equally: expected 52.6 each, σ ≈ 7.1.
    assert_eq!(counts.len(), 19, "{counts:?}");
    for (m, n) in &counts {
        assert!((20..=90).contains(n), "m = {m} drawn {n} times: {counts:?}");
    }
    let chi2: f64 = counts
        .values()
        .map(|&n| (n as f64 - 1000.0 / 19.0).powi(2) / (1000.0 / 19.0))
        .sum();
    // 18 degrees of freedom: the 99.9% point is 42.3.
    assert!(chi2 < 42.3, "chi-square {chi2}");
    // 19 × 39 × 10 = 7,410 combinations: 1,000 students nearly all differ.
    assert!(distinct.len() > 920, "{} distinct draws", distinct.len());
}

// ---- grading against each student's numbers ---------------------------------------------

/// The right answer to `part` for `student`, typed as a student would.
fn key_answer(e: &Exercise, part: usize, student: &str) -> String {
    let d = Drawer::new(e).unwrap();
    let values = d.draw(student).map();
    let p = &e.parts[part];
    match &p.spec {
        PartSpec::Function {
            equation: Some(eq),
            x0,
            v0,
            params,
            ..
        } => {
            let s = solve_text(
                eq,
                x0.as_deref(),
                v0.as_deref(),
                &params_with(params, &values),
            )
            .unwrap();
            ascii(&s.particular.unwrap())
        }
        PartSpec::Regime {
            equation: Some(eq),
            params,
            ..
        } => {
            let s = solve_text(eq, None, None, &params_with(params, &values)).unwrap();
            s.damping_regime().unwrap().words().to_string()
        }
        PartSpec::General { equation, params } => {
            let s = solve_text(equation, None, None, &params_with(params, &values)).unwrap();
            ascii(&s.general)
        }
        PartSpec::Roots {
            equation: Some(eq),
            params,
            ..
        } => {
            let s = solve_text(eq, None, None, &params_with(params, &values)).unwrap();
            let [a, b] = s.roots.unwrap();
            let z = |r: &oscillate::ode::Root| {
                let v = r.value.unwrap();
                format!("{:.9} + ({:.9})i", v.re, v.im)
            };
            format!("{}, {}", z(&a), z(&b))
        }
        PartSpec::Number { answer, unit, .. } => {
            let v = oscillate::grade::prepare::number_value_with(answer, &values).unwrap();
            match unit {
                Some(u) => format!("{v:.9} {u}"),
                None => format!("{v:.9}"),
            }
        }
        PartSpec::Equation { answer } => {
            let read = oscillate::syntax::read_equation(
                answer,
                &oscillate::syntax::Context::open(oscillate::syntax::Mode::Equation),
            )
            .unwrap();
            format!(
                "{} = {}",
                ascii(&read.value.lhs.substitute(&values)),
                ascii(&read.value.rhs.substitute(&values))
            )
        }
        other => panic!("no key for {other:?}"),
    }
}

fn rows(list: &[(String, String, String, String)]) -> Vec<Row> {
    list.iter()
        .enumerate()
        .map(|(i, (s, e, p, a))| Row {
            line: i + 2,
            content: Ok(Submission {
                student: s.clone(),
                exercise: e.clone(),
                part: p.clone(),
                answer: a.clone(),
            }),
        })
        .collect()
}

#[test]
fn each_student_is_graded_against_their_own_numbers() {
    let exercises = homework();
    let prepared: Vec<PreparedExercise> = exercises.iter().map(|e| prepare(e).unwrap()).collect();
    let students = ["s001", "s002", "s003"];
    let mut submitted = Vec::new();
    let mut swapped = Vec::new();
    for e in &exercises {
        for (i, p) in e.parts.iter().enumerate() {
            for (k, s) in students.iter().enumerate() {
                let own = key_answer(e, i, s);
                submitted.push((s.to_string(), e.id.clone(), p.id.clone(), own));
                // Another student's right answer, typed by this one.
                let neighbour = students[(k + 1) % students.len()];
                swapped.push((
                    s.to_string(),
                    e.id.clone(),
                    p.id.clone(),
                    key_answer(e, i, neighbour),
                ));
            }
        }
    }
    let graded = grade(&prepared, &rows(&submitted), &|_| {});
    for g in &graded {
        assert!(
            g.correct,
            "{} {} {}: {:?} {:?}",
            g.student, g.exercise, g.part, g.answer, g.feedback
        );
        assert!(g.draw.is_some());
        assert!(g
            .feedback
            .iter()
            .any(|f| matches!(f, Feedback::DrawnValues { .. })));
        // The student's numbers are said under `full`, not under `hint`.
        let said = |policy| {
            oscillate::render::prose::feedback::lines(&g.feedback, g.correct, policy)
                .iter()
                .map(oscillate::render::text::markup)
                .collect::<Vec<_>>()
                .join(" | ")
        };
        assert!(said(oscillate::check::FeedbackPolicy::Full).contains("your numbers: "));
        assert!(!said(oscillate::check::FeedbackPolicy::Hint).contains("your numbers"));
    }
    // The neighbour's answers are wrong wherever the part's numbers differ.
    let graded: Vec<Graded> = grade(&prepared, &rows(&swapped), &|_| {});
    let wrong = graded.iter().filter(|g| !g.correct).count();
    let numeric = graded
        .iter()
        .filter(|g| {
            !matches!(
                g.part.as_str(),
                "motion"
                    | "c0-motion"
                    | "c1-motion"
                    | "c2-motion"
                    | "c3-motion"
                    | "k1-motion"
                    | "k2-motion"
                    | "k3-motion"
            )
        })
        .count();
    assert!(
        wrong * 10 >= numeric * 9,
        "{wrong} of {numeric} copied answers were caught"
    );
    assert!(graded.iter().all(|g| g.status == Status::Graded));
}

/// The decimal numbers written in `text` (`0.0873`, `9.8`, `120`).
fn numbers_in(text: &str) -> Vec<String> {
    let mut out = Vec::new();
    let mut current = String::new();
    for c in text.chars().chain([' ']) {
        if c.is_ascii_digit() || (c == '.' && !current.is_empty() && !current.contains('.')) {
            current.push(c);
        } else if !current.is_empty() {
            out.push(current.trim_end_matches('.').to_string());
            current.clear();
        }
    }
    out
}

#[test]
fn no_sheet_gives_a_number_answer_away() {
    // A number part asks for something the sheet must not print: for each
    // student, every number on their sheet is graded as their answer to
    // each number part (in the part's unit), and none may be right.
    let exercises = homework();
    let prepared: Vec<PreparedExercise> = exercises.iter().map(|e| prepare(e).unwrap()).collect();
    let mut submitted = Vec::new();
    for e in &exercises {
        for s in (1..=20).map(|i| format!("s{i:03}")) {
            let text = oscillate::render::sheet::text(&sheet(e, &s).unwrap());
            for p in &e.parts {
                let PartSpec::Number { unit, .. } = &p.spec else {
                    continue;
                };
                for n in numbers_in(&text) {
                    let answer = match unit {
                        Some(u) => format!("{n} {u}"),
                        None => n,
                    };
                    submitted.push((s.clone(), e.id.clone(), p.id.clone(), answer));
                }
            }
        }
    }
    assert!(submitted.len() > 1000, "{}", submitted.len());
    // (Each number is a row of its own, so most rows are replaced by the
    // next; each is still judged.)
    let graded = grade(&prepared, &rows(&submitted), &|_| {});
    let answered: Vec<&Graded> = graded.iter().filter(|g| g.line.is_some()).collect();
    assert_eq!(answered.len(), submitted.len());
    assert!(answered
        .iter()
        .all(|g| matches!(g.status, Status::Graded | Status::Replaced)));
    // A whole number can coincide with a number of the statement for some
    // student (ω = 2 rad/s where the equation has a 2); a statement that
    // prints the answer does so for every student.
    let mut given: BTreeMap<(&str, &str), BTreeSet<&str>> = BTreeMap::new();
    for g in answered.iter().filter(|g| g.correct) {
        given
            .entry((&g.exercise, &g.part))
            .or_default()
            .insert(&g.student);
    }
    let away: Vec<_> = given.iter().filter(|(_, s)| s.len() > 3).collect();
    assert!(away.is_empty(), "answers printed on the sheets: {away:#?}");
}

#[test]
fn parts_share_references_when_their_numbers_agree() {
    let e = load("hw-pendulum");
    let p = prepare(&e).unwrap();
    let v = p.variants.as_ref().unwrap();
    // T depends on the length alone; the release angle on the angle alone.
    let t = e.parts.iter().position(|p| p.id == "T").unwrap();
    let alpha = e.parts.iter().position(|p| p.id == "alpha").unwrap();
    let students: Vec<String> = (0..300).map(|i| format!("s{i}")).collect();
    let names: Vec<&str> = students.iter().map(String::as_str).collect();
    let class = Draws::new(std::slice::from_ref(&p), &names, &[]);
    // 37 lengths and 9 angles: at most that many references, however many students.
    assert!(class.slots(0, t) <= 37, "{}", class.slots(0, t));
    assert!(class.slots(0, alpha) <= 9, "{}", class.slots(0, alpha));
    let texts = v.draw("s1").texts();
    let key = v.key(t, &texts);
    assert_eq!(key.len(), 2, "L and l: {key:?}");
}

#[test]
fn sheets_fill_in_every_placeholder() {
    for e in homework() {
        for s in ["s001", "s002"] {
            let sheet = sheet(&e, s).unwrap();
            let text = oscillate::render::sheet::text(&sheet);
            assert!(
                !text.contains('{') && !text.contains('}'),
                "{}: {text}",
                e.id
            );
        }
    }
    // Without a draw, a sheet is the file's text.
    let text =
        std::fs::read_to_string(concat!(env!("CARGO_MANIFEST_DIR"), "/exercises/p3.toml")).unwrap();
    let p3 = parse_exercise("p3.toml", &text).unwrap();
    assert_eq!(sheet(&p3, "anyone").unwrap().statement, p3.statement);
}

#[test]
fn the_readme_example_of_every_new_key_loads() {
    let readme =
        std::fs::read_to_string(concat!(env!("CARGO_MANIFEST_DIR"), "/exercises/README.md"))
            .unwrap();
    let start = readme
        .find("A complete example, with every key:")
        .expect("the example");
    let block = &readme[start..];
    let open = block.find("```toml\n").unwrap() + "```toml\n".len();
    let close = block[open..].find("```").unwrap();
    let text = &block[open..open + close];
    let e = parse_exercise("README.md", text).unwrap_or_else(|e| panic!("{e}"));
    let draw = e.draw.as_ref().unwrap();
    assert_eq!(draw.require.len(), 1);
    assert_eq!(draw.entries.len(), 5);
    let p = prepare(&e).unwrap_or_else(|e| panic!("{e}"));
    let s = sheet(&e, "s001").unwrap();
    let statement = s.statement.unwrap();
    assert!(statement.contains("{like this}"), "{statement}");
    assert!(!statement.contains("{m}"), "{statement}");
    // The right answers for s001 are right.
    let rows = rows(&[
        (
            "s001".to_string(),
            e.id.clone(),
            "x".to_string(),
            key_answer(&e, 0, "s001"),
        ),
        (
            "s001".to_string(),
            e.id.clone(),
            "T".to_string(),
            key_answer(&e, 1, "s001"),
        ),
    ]);
    for g in grade(&[p], &rows, &|_| {}) {
        assert!(g.correct, "{g:?}");
    }
}

/// References share their answer templates (`PreparedPart::share_templates`,
/// one pool for the parts of every exercise and every draw): a shape met in
/// one student's draw, or in another exercise's part, is derived once. The
/// verdicts stay those of separate caches, for right, wrong and
/// too-few-constants answers, typed for either draw, and in either order.
#[test]
fn sharing_templates_across_draws_keeps_every_verdict() {
    // One pool for all three exercises, as a class's references have.
    let mut pool = TemplatePool::default();
    for id in ["hw-underdamped", "hw-critical", "hw-overdamped"] {
        let e = load(id);
        let p = prepare(&e).unwrap();
        let v = p.variants.as_ref().unwrap();
        for kind in ["function", "general"] {
            let part = e
                .parts
                .iter()
                .position(|p| p.kind().to_string() == kind)
                .unwrap();
            let (a, b) = ("s-first", "s-second");
            assert_ne!(key_answer(&e, part, a), key_answer(&e, part, b), "{id}");
            let mut answers = Vec::new();
            for s in [a, b] {
                let right = key_answer(&e, part, s);
                answers.push(right.replacen('-', "+", 1));
                answers.push(format!("2*({right})"));
                answers.push(right.replace("C2", "C1"));
                answers.push(right);
            }
            let own = |s: &str| v.prepare_part(part, &v.draw(s)).unwrap();
            let mut first = own(a);
            first.share_templates(&mut pool);
            // b's reference, alone and sharing a's templates: a's answers first
            // fill the shared cache with their shapes.
            let alone = own(b);
            let mut shared = own(b);
            shared.share_templates(&mut pool);
            for answer in &answers {
                let _ = first.check(&e.id, a, answer);
            }
            let mut wrong = 0;
            for answer in answers.iter().rev() {
                let separate = alone.check(&e.id, b, answer);
                assert_eq!(
                    shared.check(&e.id, b, answer),
                    separate,
                    "{id} {kind} {answer}"
                );
                wrong += usize::from(!separate.correct);
            }
            assert!(wrong >= 3, "{id} {kind}: the wrong answers are wrong");
            // b's own right answer is right against b, shared or not.
            assert!(
                shared.check(&e.id, b, &key_answer(&e, part, b)).correct,
                "{id} {kind}"
            );
        }
    }
}

// ---- bounded loading, and no draw narrowed without a word -------------------------------

#[test]
fn a_require_of_huge_exact_powers_is_decided_quickly() {
    // Floating point overflows on both sides (50^600 has 1,020 digits), so every
    // combination is decided exactly. Each power used to be a power of a ratio,
    // reduced by two gcds of numbers of thousands of bits at every multiplication:
    // about 3 s for this 200-byte condition on a 50 × 50 grid; the numerator and
    // denominator are now raised apart.
    let started = std::time::Instant::now();
    let (e, m) =
        bad("m = { range = [1, 50] }\nk = { range = [1, 50] }\nrequire = \"m^600 = 2*k^600\"");
    assert!(
        matches!(e, ExerciseError::InfeasibleDraw { line: 8, .. }),
        "{m}"
    );
    assert!(m.contains("(all 2500 were tried)"), "{m}");
    // One that holds, exactly where m = k.
    let text = format!("{HEADER}\n[draw]\nm = {{ range = [1, 50] }}\nk = {{ range = [1, 50] }}\nrequire = \"m^600 = k^600\"\n{PART}");
    let e = parse_exercise("ok.toml", &text).unwrap();
    let d = Drawer::new(&e).unwrap();
    for s in 0..10 {
        let v = d.draw(&format!("s{s}")).map();
        assert_eq!(v["m"], v["k"]);
    }
    let elapsed = started.elapsed();
    assert!(elapsed < std::time::Duration::from_secs(2), "{elapsed:?}");
}

#[test]
fn a_computed_value_that_overflows_for_part_of_the_range_is_a_load_error() {
    // 10^m is finite exactly but not in double precision from m = 309 on: those
    // draws were refused without a word, narrowing m to 1..308.
    let (e, m) = bad("m = { range = [1, 400] }\nk = { range = [1, 2] }\nb = { value = \"10^m\" }");
    assert!(
        matches!(e, ExerciseError::NarrowedDraw { line: 8, ref key, .. } if key == "draw.b.value"),
        "{m}"
    );
    assert_eq!(
        m,
        "bad.toml:8: draw: `draw.b.value` narrows the draw: `b = 10^m` is not a finite number in double precision for 184 of the 800 combinations tried (23%; the first is m = 309, k = 1), and such draws are refused: keep its value within about ±1.8e308 over the ranges (narrow them), or exclude those combinations with a `require` on the drawn names"
    );
    // A `require` on the drawn names that excludes them says it is meant.
    let text = format!("{HEADER}\n[draw]\nm = {{ range = [1, 400] }}\nk = {{ range = [1, 2] }}\nb = {{ value = \"10^m\" }}\nrequire = \"m <= 300\"\n{PART}");
    let e = parse_exercise("ok.toml", &text).unwrap();
    let d = Drawer::new(&e).unwrap();
    for s in 0..20 {
        let v = d.draw(&format!("s{s}")).map();
        assert!(
            oscillate::symbolic::eval::eval_real(&v["m"], &Default::default()).unwrap() <= 300.0
        );
    }
    // A share within the tolerance (22 of 330, under a tenth) loads.
    let text = format!("{HEADER}\n[draw]\nm = {{ range = [1, 330] }}\nk = {{ range = [1, 2] }}\nb = {{ value = \"10^m\" }}\n{PART}");
    assert!(parse_exercise("ok.toml", &text).is_ok());
    // On a grid too large to search whole, the random probes count the same way.
    let (e, m) =
        bad("m = { range = [1, 400] }\nk = { range = [1, 1000] }\nb = { value = \"10^m\" }");
    assert!(
        matches!(e, ExerciseError::NarrowedDraw { line: 8, .. }),
        "{m}"
    );
}

#[test]
fn a_require_that_cannot_be_decided_for_part_of_the_range_is_a_load_error() {
    // sqrt(2)*m^200 - k^200 is not a rational, so it is evaluated, and overflows
    // where k^200 passes 1.8e308: those combinations were refused as if the
    // condition were false.
    let (e, m) = bad(
        "m = { range = [1, 50] }\nk = { range = [1, 50] }\nrequire = \"sqrt(2)*m^200 > k^200\"",
    );
    assert!(
        matches!(e, ExerciseError::NarrowedDraw { line: 8, ref key, .. } if key == "require"),
        "{m}"
    );
    assert!(
        m.contains("`sqrt(2)*m^200 > k^200` cannot be decided for 1344 of the 2500 combinations tried (54%; the first is m = 1, k = 35)"),
        "{m}"
    );
}

#[test]
fn the_pendulum_keys_derive_the_pendulum_not_a_spring() {
    let text = std::fs::read_to_string(concat!(
        env!("CARGO_MANIFEST_DIR"),
        "/exercises/ex-pendulum.toml"
    ))
    .unwrap();
    let worked = parse_exercise("ex-pendulum.toml", &text).unwrap();
    for (e, student) in [(worked, None), (load("hw-pendulum"), Some("ann"))] {
        let key = oscillate::render::key::key(&e, student).unwrap();
        for cited in ["(8.5.12)", "(8.5.13)", "(8.5.18)", "(8.5.19)"] {
            assert!(key.contains(cited), "{}: no {cited} in\n{key}", e.id);
        }
        // The spring's equations and letters are not the pendulum's.
        for spring in ["(8.5.24)", "(8.5.25)", "(8.5.26)", "m·x′′", "k/m", "m = 1"] {
            assert!(!key.contains(spring), "{}: {spring} in\n{key}", e.id);
        }
        // In the section's notation: g/l kept whole, no a².
        assert!(
            key.contains(
                "is the linearised pendulum equation x′′ = −(g/l)·x (8.5.12), with g/l = "
            ),
            "{key}"
        );
        assert!(key.contains("T = 2·π·√(l/g) ≈ "), "{key}");
        assert!(!key.contains("a²"), "{key}");
    }
}
