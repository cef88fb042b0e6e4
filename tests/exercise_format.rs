//! The exercise-file format: every file in `exercises/` loads, ids are unique, and each
//! kind of mistake gives its error with the right file, line and key.

use std::collections::BTreeSet;

use oscillate::grade::exercise::{
    check_unique_ids, parse_exercise, parse_regime, Exercise, ExerciseError, Kind, PartSpec, Scope,
};

const EXERCISES: &str = concat!(env!("CARGO_MANIFEST_DIR"), "/exercises");

/// Every `*.toml` file in `exercises/`, sorted by name, parsed.
fn load_all() -> Vec<Exercise> {
    crate::exercise_files::parse_dir("exercises")
}

fn load(id: &str) -> Exercise {
    load_all()
        .into_iter()
        .find(|e| e.id == id)
        .unwrap_or_else(|| panic!("no exercise {id}"))
}

/// Parses `text` as `bad.toml`, expecting an error; returns it with its rendered message.
#[track_caller]
fn error(text: &str) -> (ExerciseError, String) {
    match parse_exercise("bad.toml", text) {
        Ok(exercise) => panic!("expected an error, parsed {exercise:?}"),
        Err(e) => {
            let message = e.to_string();
            (e, message)
        }
    }
}

/// Asserts the rendered message of the error for `text`.
#[track_caller]
fn check_message(text: &str, expected: &str) {
    assert_eq!(error(text).1, expected);
}

fn part(index: usize, id: &str) -> Scope {
    Scope::Part {
        index,
        id: Some(id.to_string()),
    }
}

const HEADER: &str = "id = \"bad\"\ntitle = \"Bad\"\n";

// ---- the shipped files ------------------------------------------------------------------

#[test]
fn every_exercise_file_parses() {
    let all = load_all();
    let ids: BTreeSet<&str> = all.iter().map(|e| e.id.as_str()).collect();
    let expected: BTreeSet<&str> = [
        "p1",
        "p2",
        "p3",
        "p4",
        "p5",
        "p6",
        "ex-pendulum",
        "ex-undamped",
        "ex-overdamped",
        "ex-critical",
        "ex-underdamped",
    ]
    .into_iter()
    .collect();
    assert_eq!(ids, expected);
}

#[test]
fn exercise_ids_are_unique_and_match_file_names() {
    let all = load_all();
    check_unique_ids(&all).unwrap();
    for exercise in &all {
        assert_eq!(format!("{}.toml", exercise.id), exercise.file);
    }
}

#[test]
fn every_exercise_has_a_statement_and_every_part_a_prompt() {
    for exercise in load_all() {
        assert!(
            exercise
                .statement
                .as_deref()
                .is_some_and(|s| !s.trim().is_empty()),
            "{} has no statement",
            exercise.file
        );
        assert!(exercise.source.is_some(), "{} has no source", exercise.file);
        for part in &exercise.parts {
            assert!(
                part.prompt.as_deref().is_some_and(|s| !s.trim().is_empty()),
                "{}: part {} has no prompt",
                exercise.file,
                part.id
            );
        }
    }
}

#[test]
fn problem_3_has_six_curves_and_six_regimes() {
    let p3 = load("p3");
    let kinds: Vec<Kind> = p3.parts.iter().map(|p| p.kind()).collect();
    assert_eq!(kinds.iter().filter(|k| **k == Kind::Function).count(), 6);
    assert_eq!(kinds.iter().filter(|k| **k == Kind::Regime).count(), 6);
    let c5 = p3.part("c5").unwrap();
    assert_eq!(c5.points, 2.0);
    assert_eq!(c5.tolerance_or_default(), 1e-3);
    match &c5.spec {
        PartSpec::Function {
            equation, x0, v0, ..
        } => {
            assert_eq!(equation.as_deref(), Some("10x'' + 5x' + 10x = 0"));
            assert_eq!(x0.as_deref(), Some("10"));
            assert_eq!(v0.as_deref(), Some("0"));
        }
        other => panic!("c5 is {other:?}"),
    }
    let figure = p3.figure.unwrap();
    assert_eq!(figure.vary.as_deref(), Some("c"));
    assert_eq!(figure.values, [0.0, 5.0, 10.0, 20.0, 25.0, 30.0]);
}

#[test]
fn problem_4_has_four_curves_and_four_regimes() {
    let p4 = load("p4");
    assert_eq!(p4.parts.len(), 8);
    assert_eq!(p4.figure.unwrap().values, [2.0, 5.0, 10.0, 15.0]);
}

#[test]
fn number_and_formula_parts_carry_their_settings() {
    let p1 = load("p1");
    let g = &p1.parts[0];
    assert_eq!(g.tolerance, Some(0.005));
    assert_eq!(
        g.spec,
        PartSpec::Number {
            answer: "4*pi^2*0.5/1.4^2".to_string(),
            unit: Some("m/s^2".to_string()),
            symbol: None,
            missing_unit: oscillate::grade::exercise::MissingUnit::Accept,
        }
    );
    let p5 = load("p5");
    match &p5.part("a-period").unwrap().spec {
        PartSpec::Formula {
            variables, require, ..
        } => {
            assert_eq!(variables["c"], (0.0, 2.0));
            assert_eq!(require.as_deref(), Some("c^2 < 4*m*k"));
        }
        other => panic!("a-period is {other:?}"),
    }
    assert_eq!(p5.part("a-period").unwrap().tolerance_or_default(), 1e-6);
}

// ---- mistakes ---------------------------------------------------------------------------

#[test]
fn unknown_key_in_a_part_suggests_the_right_one() {
    let text = format!(
        "{HEADER}\n[[part]]\nid = \"c5\"\nkind = \"function\"\nequaton = \"10x'' + 10x = 0\"\nx0 = \"10\"\nv0 = \"0\"\n"
    );
    let (e, message) = error(&text);
    assert!(matches!(
        &e,
        ExerciseError::UnknownKey { file, line: 7, scope, key, suggestion: Some(s), .. }
            if file == "bad.toml" && key == "equaton" && s == "equation" && *scope == part(1, "c5")
    ));
    assert_eq!(
        message,
        "bad.toml:7: part \"c5\": unknown key `equaton` (did you mean `equation`?)"
    );
    assert_eq!(
        (e.file(), e.line(), e.key()),
        ("bad.toml", 7, Some("equaton"))
    );
}

#[test]
fn unknown_top_level_key() {
    check_message(
        "id = \"x\"\ntitel = \"X\"\n",
        "bad.toml:2: unknown key `titel` (did you mean `title`?)",
    );
    let (e, message) = error("id = \"x\"\ntitle = \"X\"\nzzzz = 1\n");
    assert!(matches!(
        e,
        ExerciseError::UnknownKey {
            line: 3,
            suggestion: None,
            ..
        }
    ));
    assert_eq!(
        message,
        "bad.toml:3: unknown key `zzzz` (known keys here: id, title, source, statement, feedback, part, figure, seed, draw)"
    );
}

#[test]
fn key_of_another_kind() {
    let text = format!(
        "{HEADER}[[part]]\nid = \"g\"\nkind = \"function\"\nanswer = \"t\"\nunit = \"m\"\n"
    );
    let (e, message) = error(&text);
    assert!(matches!(
        &e,
        ExerciseError::KeyNotForKind { line: 7, key, kind: Kind::Function, .. } if key == "unit"
    ));
    assert_eq!(
        message,
        "bad.toml:7: part \"g\": key `unit` does not apply to function parts (it belongs to number parts)"
    );
}

#[test]
fn missing_keys() {
    // A function part given by equation needs x0 and v0; the line is the part's header.
    let text = format!(
        "{HEADER}\n[[part]]\nid = \"c5\"\nkind = \"function\"\nequation = \"x'' + x = 0\"\nv0 = \"0\"\n"
    );
    let (e, message) = error(&text);
    assert!(matches!(
        &e,
        ExerciseError::MissingKey { line: 4, key, .. } if key == "x0"
    ));
    assert_eq!(
        message,
        "bad.toml:4: part \"c5\": missing key `x0`: a function part needs either `answer` or all of `equation`, `x0` and `v0`"
    );

    check_message(
        "id = \"x\"\n",
        "bad.toml:1: missing key `title`: every exercise needs a `title`",
    );
    let (e, _) = error(&format!(
        "{HEADER}[[part]]\nkind = \"number\"\nanswer = \"1\"\n"
    ));
    assert!(matches!(
        &e,
        ExerciseError::MissingKey { line: 3, scope: Scope::Part { index: 1, id: None }, key, .. }
            if key == "id"
    ));
    check_message(
        &format!("{HEADER}[[part]]\nid = \"r\"\nkind = \"regime\"\n"),
        "bad.toml:3: part \"r\": missing key `equation`: a regime part needs `equation` (the regime is computed from it) or `answer` (the regime named outright)",
    );
    check_message(
        &format!("{HEADER}[[part]]\nid = \"f\"\nkind = \"formula\"\nanswer = \"m*k\"\n"),
        "bad.toml:3: part \"f\": missing key `variables`: a formula part needs `variables`, each with a range [lo, hi] to sample",
    );
    check_message(
        HEADER,
        "bad.toml:1: missing key `part`: an exercise needs at least one [[part]] table",
    );
}

#[test]
fn wrong_types() {
    let text = format!(
        "{HEADER}[[part]]\nid = \"g\"\nkind = \"number\"\nanswer = \"1\"\npoints = \"two\"\n"
    );
    let (e, message) = error(&text);
    assert_eq!(
        e,
        ExerciseError::WrongType {
            file: "bad.toml".to_string(),
            line: 7,
            scope: part(1, "g"),
            key: "points".to_string(),
            expected: "a number",
            found: "a string",
        }
    );
    assert_eq!(
        message,
        "bad.toml:7: part \"g\": `points` should be a number, not a string"
    );
    check_message(
        &format!("{HEADER}[[part]]\nid = \"x\"\nkind = \"function\"\nequation = \"x'' + x = 0\"\nx0 = 10\nv0 = \"0\"\n"),
        "bad.toml:7: part \"x\": `x0` should be a string holding an expression (quote it: \"10\"), not an integer",
    );
    check_message(
        "id = \"x\"\ntitle = 3\n",
        "bad.toml:2: `title` should be a string, not an integer",
    );
    check_message(
        &format!("{HEADER}[part]\nid = \"x\"\n"),
        "bad.toml:3: `part` should be an array of tables ([[part]]), not a table",
    );
}

#[test]
fn unknown_kind_lists_every_kind() {
    let text = format!("{HEADER}\n\n[[part]]\nid = \"p\"\nkind = \"functon\"\n");
    let (e, message) = error(&text);
    assert!(matches!(
        &e,
        ExerciseError::UnknownKind { line: 7, key, kind, suggestion: Some(s), .. }
            if key == "kind" && kind == "functon" && s == "function"
    ));
    assert_eq!(
        message,
        "bad.toml:7: part \"p\": unknown kind `functon` (did you mean `function`?); use one of function, formula, number, regime, general, roots, equation"
    );
}

#[test]
fn duplicate_part_id() {
    let text = format!(
        "{HEADER}[[part]]\nid = \"a\"\nkind = \"number\"\nanswer = \"1\"\n\n[[part]]\nid = \"a\"\nkind = \"number\"\nanswer = \"2\"\n"
    );
    let (e, message) = error(&text);
    assert_eq!(
        e,
        ExerciseError::DuplicatePartId {
            file: "bad.toml".to_string(),
            line: 9,
            key: "id".to_string(),
            id: "a".to_string(),
            first_line: 4,
        }
    );
    assert_eq!(
        message,
        "bad.toml:9: duplicate part id `a` (first used on line 4); part ids must be unique within an exercise"
    );
}

#[test]
fn duplicate_exercise_id_across_files() {
    let text =
        "id = \"p1\"\ntitle = \"A\"\n[[part]]\nid = \"g\"\nkind = \"number\"\nanswer = \"1\"\n";
    let a = parse_exercise("a.toml", text).unwrap();
    let b = parse_exercise("b.toml", &format!("\n{text}")).unwrap();
    let e = check_unique_ids(&[a, b]).unwrap_err();
    assert!(matches!(
        &e,
        ExerciseError::DuplicateExerciseId { file, line: 2, id, first_file, first_line: 1, .. }
            if file == "b.toml" && id == "p1" && first_file == "a.toml"
    ));
    assert_eq!(
        e.to_string(),
        "b.toml:2: duplicate exercise id `p1` (also used at a.toml:1); exercise ids must be unique"
    );
}

#[test]
fn bad_ranges() {
    let formula = |variables: &str| {
        format!("{HEADER}[[part]]\nid = \"T\"\nkind = \"formula\"\nanswer = \"m\"\nvariables = {variables}\n")
    };
    let (e, message) = error(&formula("{ m = [10, 1] }"));
    assert_eq!(
        e,
        ExerciseError::BadRange {
            file: "bad.toml".to_string(),
            line: 7,
            scope: part(1, "T"),
            key: "variables.m".to_string(),
            lo: 10.0,
            hi: 1.0,
        }
    );
    assert_eq!(
        message,
        "bad.toml:7: part \"T\": range [10, 1] for `variables.m` has its lower end above its upper end; write [lo, hi] with lo <= hi"
    );
    check_message(
        &formula("{ m = [1, inf] }"),
        "bad.toml:7: part \"T\": range [1, inf] for `variables.m` is not finite; both ends must be finite numbers",
    );
    check_message(
        &formula("{ m = [1, 2, 3] }"),
        "bad.toml:7: part \"T\": `variables.m` should be a range [lo, hi] of two numbers, not an array that is not two numbers",
    );
    check_message(
        &formula("{}"),
        "bad.toml:7: part \"T\": `variables` is empty: a formula part needs at least one variable; an answer without variables is a number part",
    );
}

#[test]
fn bad_numbers() {
    let number = |extra: &str| {
        format!("{HEADER}[[part]]\nid = \"g\"\nkind = \"number\"\nanswer = \"1\"\n{extra}\n")
    };
    let (e, _) = error(&number("tolerance = 0"));
    assert!(matches!(e, ExerciseError::BadTolerance { line: 7, value, .. } if value == 0.0));
    check_message(
        &number("tolerance = -0.1"),
        "bad.toml:7: part \"g\": `tolerance` must be a finite number greater than 0 (it is relative), not -0.1",
    );
    check_message(
        &number("points = -1"),
        "bad.toml:7: part \"g\": `points` must be a number from 0 to 1000, not -1",
    );
    // Points are bounded, so totals stay finite: 1.7e308 summed to inf and
    // printed NaN totals once.
    for bad in ["nan", "inf", "1.7e308", "1000.5"] {
        let (e, _) = error(&number(&format!("points = {bad}")));
        assert!(
            matches!(e, ExerciseError::BadPoints { line: 7, .. }),
            "{bad}: {e}"
        );
    }
    check_message(
        &number("points = 1.7e308"),
        "bad.toml:7: part \"g\": `points` must be a number from 0 to 1000, not 1.7e308",
    );
    for good in ["0", "1000", "0.5"] {
        assert!(
            oscillate::grade::exercise::parse_exercise(
                "bad.toml",
                &number(&format!("points = {good}"))
            )
            .is_ok(),
            "{good}"
        );
    }
}

#[test]
fn regime_answers() {
    let regime = |answer: &str| {
        format!("{HEADER}[[part]]\nid = \"r\"\nkind = \"regime\"\nanswer = \"{answer}\"\n")
    };
    for (written, canonical) in [
        ("Critically-Damped", "critically damped"),
        ("critical", "critically damped"),
        ("no damping", "undamped"),
        ("OVER_DAMPED", "overdamped"),
        ("under damped", "underdamped"),
    ] {
        let exercise = parse_exercise("ok.toml", &regime(written)).unwrap();
        assert_eq!(
            exercise.parts[0].spec,
            PartSpec::Regime {
                equation: None,
                params: Default::default(),
                answer: Some(canonical.to_string()),
            }
        );
        assert_eq!(parse_regime(written), Some(canonical));
    }
    let (e, message) = error(&regime("overdampd"));
    assert!(matches!(
        &e,
        ExerciseError::UnknownRegime { line: 6, suggestion: Some(s), .. } if s == "overdamped"
    ));
    assert_eq!(
        message,
        "bad.toml:6: part \"r\": `overdampd` is not a regime (did you mean `overdamped`?); use one of undamped, underdamped, critically damped, overdamped"
    );
}

#[test]
fn reference_keys_exclude_each_other() {
    check_message(
        &format!("{HEADER}[[part]]\nid = \"x\"\nkind = \"function\"\nanswer = \"cos(t)\"\nx0 = \"1\"\n"),
        "bad.toml:7: part \"x\": `x0` cannot be given together with `answer`: `answer` gives the reference outright and replaces `equation`, `x0` and `v0`",
    );
    check_message(
        &format!("{HEADER}[[part]]\nid = \"x\"\nkind = \"function\"\nanswer = \"x0*cos(t)\"\nparams = {{ x0 = \"1\" }}\nvariables = {{ x0 = [1, 2] }}\n"),
        "bad.toml:8: part \"x\": `variables.x0` cannot be given together with `params.x0`: a symbol is either fixed (`params`) or sampled (`variables`), not both",
    );
}

#[test]
fn function_part_options() {
    let text = format!(
        "{HEADER}[[part]]\nid = \"x\"\nkind = \"function\"\nequation = \"m*x'' + k*x = 0\"\nx0 = \"x0\"\nv0 = \"0\"\nparams = {{ m = \"5\", k = \"10\" }}\nvariables = {{ x0 = [1, 5] }}\nuntil = 12\npartial_credit = true\ntolerance = 0.01\n"
    );
    let exercise = parse_exercise("ok.toml", &text).unwrap();
    let part = &exercise.parts[0];
    assert_eq!(part.tolerance_or_default(), 0.01);
    assert_eq!(part.line_of("until"), 11);
    match &part.spec {
        PartSpec::Function {
            params,
            variables,
            until,
            partial_credit,
            ..
        } => {
            assert_eq!(params["m"], "5");
            assert_eq!(variables["x0"], (1.0, 5.0));
            assert_eq!(*until, Some(12.0));
            assert!(*partial_credit);
        }
        other => panic!("{other:?}"),
    }
    check_message(
        &format!("{HEADER}[[part]]\nid = \"x\"\nkind = \"function\"\nanswer = \"t\"\nparams = {{ t = \"1\" }}\n"),
        "bad.toml:7: part \"x\": `params.t` names a symbol `t` that is reserved here: `t` is time and `x` the unknown function",
    );
    // A param the part never reads (a typo of `k`), in each kind with params.
    for (kind, keys) in [
        (
            "function",
            "equation = \"x'' + x' + k*x = 0\"\nx0 = \"1\"\nv0 = \"0\"",
        ),
        ("regime", "equation = \"x'' + x' + k*x = 0\""),
        ("roots", "equation = \"x'' + x' + k*x = 0\""),
        ("general", "equation = \"x'' + x' + k*x = 0\""),
    ] {
        let text = format!(
            "{HEADER}[[part]]\nid = \"x\"\nkind = \"{kind}\"\n{keys}\nparams = {{ K = \"3\" }}\n"
        );
        let (_, message) = error(&text);
        assert!(
            message.contains("`params.K` names a symbol `K` that the part never reads"),
            "{kind}: {message}"
        );
        // Spelt right, it loads; a param read only by another param's value too.
        let text = text.replace("K = \"3\"", "k = \"w^2\", w = \"3\"");
        parse_exercise("good.toml", &text).unwrap_or_else(|e| panic!("{kind}: {e}"));
    }
}

#[test]
fn figure_table() {
    let text = format!(
        "{HEADER}figure = {{ vary = \"c\", values = [0, 5], until = 20 }}\n[[part]]\nid = \"a\"\nkind = \"function\"\nanswer = \"cos(t)\"\n"
    );
    check_message(
        &text,
        "bad.toml:3: figure: `values` has 2 values but the exercise has 1 function parts; without `equation` the figure overlays the function parts, one value each",
    );
    check_message(
        &format!("{HEADER}figure = {{ vary = \"c\", valus = [0] }}\n[[part]]\nid = \"a\"\nkind = \"number\"\nanswer = \"1\"\n"),
        "bad.toml:3: figure: unknown key `valus` (did you mean `values`?)",
    );
    // As many curves as `plot --vary` draws, and no more (100,000 values
    // made a 550 MB figure in 86 s).
    let values = |n: usize| (0..n).map(|i| i.to_string()).collect::<Vec<_>>().join(", ");
    let figure = |n: usize| {
        format!(
            "{HEADER}figure = {{ vary = \"c\", values = [{}], until = 20, equation = \"x'' + c*x' + x = 0\", x0 = \"1\", v0 = \"0\" }}\n[[part]]\nid = \"a\"\nkind = \"number\"\nanswer = \"1\"\n",
            values(n)
        )
    };
    parse_exercise("good.toml", &figure(32)).expect("32 curves load");
    check_message(
        &figure(33),
        "bad.toml:3: figure: `values` lists 33 values, one curve each; a figure draws at most 32",
    );
}

#[test]
fn invalid_toml_and_ids() {
    let (e, _) = error("id = \"x\"\ntitle = \"unclosed\n");
    assert!(matches!(e, ExerciseError::Toml { line: 2, .. }));
    let (e, _) = error("id = \"x\"\nid = \"y\"\n");
    assert!(matches!(e, ExerciseError::Toml { line: 2, .. }));
    check_message(
        "id = \"x\"\ntitle = 1979-05-27\n",
        "bad.toml:2: `title` is a TOML date-time; write it as a quoted string",
    );
    check_message(
        "id = \"has space\"\n",
        "bad.toml:1: `has space` is not a usable id: use letters, digits, `-`, `_` and `.`, starting with a letter or digit",
    );
}

#[test]
fn expression_errors_point_at_the_key() {
    let p3 = load("p3");
    let e = p3.expression_error("c5", "equation", "unexpected `x`");
    let line = p3.part("c5").unwrap().line_of("equation");
    assert_eq!(
        e.to_string(),
        format!(
            "p3.toml:{line}: part \"c5\": `equation` is not a valid expression: unexpected `x`"
        )
    );
}

#[test]
fn an_unknown_name_in_an_initial_value_points_at_its_key() {
    for (key, text) in [
        ("x0", "x0 = \"q0\"\nv0 = \"0\""),
        ("v0", "x0 = \"1\"\nv0 = \"w0\""),
    ] {
        let file = format!(
            "id = \"u\"\ntitle = \"U\"\n\n[[part]]\nid = \"x\"\nkind = \"function\"\nequation = \"x'' + 4x = 0\"\n{text}\n"
        );
        let exercise = parse_exercise("u.toml", &file).expect("reads");
        let error = oscillate::grade::prepare::prepare(&exercise)
            .err()
            .expect("the name has no value");
        let line = exercise.parts[0].line_of(key);
        let message = error.to_string();
        assert!(message.starts_with(&format!("u.toml:{line}:")), "{message}");
        assert!(message.contains(&format!("{key} = ")), "{message}");
    }
}

#[test]
fn hostile_input_never_panics() {
    // Truncations and byte flips of a real file must give Ok or Err, never a panic.
    let text = std::fs::read_to_string(format!("{EXERCISES}/p3.toml")).unwrap();
    for end in (0..text.len()).step_by(7) {
        if let Some(prefix) = text.get(..end) {
            let _ = parse_exercise("cut.toml", prefix);
        }
    }
    let bytes = text.as_bytes();
    for i in (0..bytes.len()).step_by(13) {
        let mut copy = bytes.to_vec();
        copy[i] = b"=[]{}\"'#\n.x"[i % 11];
        if let Ok(flipped) = String::from_utf8(copy) {
            let _ = parse_exercise("flip.toml", &flipped);
        }
    }
    let deep = format!("id = {}1{}", "[".repeat(2000), "]".repeat(2000));
    let _ = parse_exercise("deep.toml", &deep);
}

#[test]
fn a_typo_in_a_shipped_file_is_reported_at_its_line() {
    let text = std::fs::read_to_string(format!("{EXERCISES}/p3.toml")).unwrap();
    let target = "equation = \"10x'' + 5x' + 10x = 0\"";
    let offset = text.find(target).expect("p3 has the c = 5 equation");
    let line = text[..offset].matches('\n').count() + 1;
    let typo = text.replacen(target, "equaton = \"10x'' + 5x' + 10x = 0\"", 1);
    let e = parse_exercise("p3.toml", &typo).expect_err("the typo is rejected");
    assert_eq!(e.line(), line);
    assert_eq!(e.key(), Some("equaton"));
    assert_eq!(
        e.to_string(),
        format!("p3.toml:{line}: part \"c5\": unknown key `equaton` (did you mean `equation`?)")
    );
}

#[test]
fn unknown_key_without_a_kind_lists_every_part_key_once() {
    let (e, message) = error(&format!("{HEADER}[[part]]\nid = \"q\"\nzzzz = 1\n"));
    assert!(matches!(
        e,
        ExerciseError::UnknownKey {
            line: 5,
            suggestion: None,
            ..
        }
    ));
    assert_eq!(
        message,
        "bad.toml:5: part \"q\": unknown key `zzzz` (known keys here: id, prompt, kind, points, tolerance, feedback, equation, x0, v0, answer, params, variables, until, partial_credit, model, require, unit, symbol, missing_unit)"
    );
}

#[test]
fn model_says_the_equation_is_the_linearised_pendulum() {
    use oscillate::ode::Model;
    let part = |extra: &str| {
        format!(
            "{HEADER}[[part]]\nid = \"x\"\nkind = \"function\"\nequation = \"x'' + 9.8*x = 0\"\nx0 = \"0.1\"\nv0 = \"0\"\n{extra}"
        )
    };
    let model_of = |text: &str| match &parse_exercise("ok.toml", text).unwrap().parts[0].spec {
        PartSpec::Function { model, .. } => *model,
        other => panic!("{other:?}"),
    };
    assert_eq!(model_of(&part("model = \"pendulum\"\n")), Model::Pendulum);
    assert_eq!(model_of(&part("model = \"spring\"\n")), Model::FromEquation);
    assert_eq!(model_of(&part("")), Model::FromEquation);
    // A misspelt model, at its line, with the closest name.
    check_message(
        &part("model = \"pendulm\"\n"),
        "bad.toml:9: part \"x\": `model = \"pendulm\"` (did you mean `pendulum`?) is not allowed here; use pendulum, spring",
    );
    check_message(
        &format!("{HEADER}[[part]]\nid = \"x\"\nkind = \"function\"\nanswer = \"cos(t)\"\nmodel = \"pendulum\"\n"),
        "bad.toml:7: part \"x\": `model` cannot be given together with `answer`: `model` says what `equation` models, and `answer` replaces the equation",
    );
    // On a number part, the key belongs to function parts.
    let (e, _) = error(&format!(
        "{HEADER}[[part]]\nid = \"n\"\nkind = \"number\"\nanswer = \"2\"\nmodel = \"pendulum\"\n"
    ));
    assert!(matches!(e, ExerciseError::KeyNotForKind { .. }), "{e:?}");
    // Read when the file is prepared: a damped equation, or one whose x
    // term is not a restoring one, is not the pendulum's.
    for (equation, why) in [
        ("x'' + x' + 9.8*x = 0", "it has a damping term (x')"),
        ("x'' - 9.8*x = 0", "the coefficient of x is not positive"),
    ] {
        let text = part("model = \"pendulum\"\n").replace("x'' + 9.8*x = 0", equation);
        let exercise = parse_exercise("p.toml", &text).expect("reads");
        let message = oscillate::grade::prepare::prepare(&exercise)
            .err()
            .expect("not a pendulum")
            .to_string();
        assert!(
            message.starts_with("p.toml:9: part \"x\": `model = \"pendulum\"`"),
            "{message}"
        );
        assert!(message.contains(why), "{message}");
    }
    let exercise = parse_exercise("p.toml", &part("model = \"pendulum\"\n")).unwrap();
    assert!(oscillate::grade::prepare::prepare(&exercise).is_ok());
    // The section's worked pendulum uses it.
    assert!(load("ex-pendulum").parts.iter().any(|p| matches!(
        p.spec,
        PartSpec::Function {
            model: Model::Pendulum,
            ..
        }
    )));
}

// ---- templates checked at every draw ----------------------------------------------------

/// A placeholder that has no value for one combination of a small grid is a load
/// error whoever draws it: every combination is checked, not a sample (m = 5 is one
/// of m's 19 values, and 17 random draws would miss it two times in five).
#[test]
fn a_placeholder_without_a_value_at_one_combination_is_a_load_error() {
    for (draw, placeholder) in [
        // No condition: the whole grid.
        (
            "m = { range = [1, 10], step = 0.5 }\nk = { range = [1, 10] }\n",
            "{1/(m-5)}",
        ),
        // With a condition: the combinations that satisfy it.
        (
            "m = { range = [1, 10], step = 0.5 }\nk = { range = [1, 10] }\nrequire = \"k > 1\"\n",
            "{1/(m-5)}",
        ),
        // Through a computed value.
        (
            "m = { range = [1, 10], step = 0.5 }\nk = { range = [1, 10] }\nd = { value = \"m - 5\" }\n",
            "{k/d}",
        ),
        // Zero only exactly: tenths, which doubles do not hold.
        (
            "m = { range = [0.1, 1], step = 0.1 }\nk = { range = [1, 3] }\n",
            "{1/(m - k/10 - k/5)}",
        ),
    ] {
        let text = format!(
            "{HEADER}seed = \"s\"\nstatement = \"k = {{k}}, and {placeholder}\"\n[draw]\n{draw}\n[[part]]\nid = \"T\"\nkind = \"number\"\nanswer = \"2*pi*sqrt(m/k)\"\n"
        );
        let e = parse_exercise("bad.toml", &text).expect_err(placeholder);
        let m = e.to_string();
        assert!(
            matches!(e, ExerciseError::BadTemplate { line: 4, .. }),
            "{m}"
        );
        assert!(m.contains("has no value"), "{m}");
        assert!(m.contains("is not a finite real number"), "{m}");
        assert!(m.contains("(with m = "), "{m}");
    }
    // Away from the pole every combination has a value, and the check says so.
    let text = format!(
        "{HEADER}seed = \"s\"\nstatement = \"{{1/(m-5)}}\"\n[draw]\nm = {{ range = [1, 10], step = 0.5 }}\nk = {{ range = [1, 10] }}\nrequire = \"m != 5\"\n[[part]]\nid = \"T\"\nkind = \"number\"\nanswer = \"2*pi*sqrt(m/k)\"\n"
    );
    let e = parse_exercise("ok.toml", &text).expect("loads");
    let drawer = oscillate::grade::variant::Drawer::new(&e).unwrap();
    assert!(drawer.templates_checked());
}

/// A grid of 160,000 combinations (past the 100,000 searched whole) whose one bad
/// combination (m = 7, k = 11) the loader's sample misses: the file loads, says it
/// did not check every draw, and the student who draws it gets an error naming
/// them, the exercise and the placeholder instead of a sheet.
pub const SAMPLED: &str = r#"id = "sampled"
title = "Sampled"
seed = "s"
statement = "m = {m}, k = {k}, and {1/((m-7)^2 + (k-11)^2)}"
[draw]
m = { range = [1, 400] }
k = { range = [1, 400] }
[[part]]
id = "T"
kind = "number"
answer = "2*pi*sqrt(m/k)"
"#;

/// The first student `s0`, `s1`, … of [`SAMPLED`] who draws m = 7, k = 11.
pub fn sampled_bad_student() -> String {
    let e = parse_exercise("sampled.toml", SAMPLED).expect("loads");
    let drawer = oscillate::grade::variant::Drawer::new(&e).unwrap();
    (0..2_000_000)
        .map(|i| format!("s{i}"))
        .find(|s| {
            let v = drawer.draw(s).texts();
            v[0].1 == "7" && v[1].1 == "11"
        })
        .expect("a student draws m = 7, k = 11")
}

#[test]
fn a_large_grid_is_sampled_and_each_students_draw_checked_where_it_is_used() {
    let e = parse_exercise("sampled.toml", SAMPLED).expect("loads");
    let drawer = oscillate::grade::variant::Drawer::new(&e).unwrap();
    assert!(!drawer.templates_checked());
    let bad = sampled_bad_student();
    let m = oscillate::grade::variant::sheet(&e, &bad).expect_err("no sheet");
    assert_eq!(
        m,
        format!("student `{bad}`'s version of exercise `sampled` cannot be filled in: sampled.toml:4: `statement`: the placeholder `{{1/((m - 7)^2 + (k - 11)^2)}}` has no value: it comes to `1/0`, which is not a finite real number (with m = 7, k = 11)")
    );
    // Another student's sheet is made as before.
    let good = oscillate::grade::variant::sheet(&e, "s0").expect("a sheet");
    let statement = good.statement.unwrap();
    assert!(!statement.contains("inf") && !statement.contains("NaN"));
}
