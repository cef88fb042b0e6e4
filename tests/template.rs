//! The template of an answer (src/symbolic/template.rs) evaluates like the
//! answer itself: its derivatives, taken with the numbers as parameters and
//! evaluated with the answer's numbers, agree with the derivatives of the
//! answer as typed to rounding, at every point, for answers made of the
//! pieces a class types (decimal coefficients, decays, frequencies,
//! polynomials in t, sums and products of them).

use oscillate::symbolic::budget::Budget;
use oscillate::symbolic::compile::Program;
use oscillate::symbolic::diff::differentiate;
use oscillate::symbolic::template::{slot_names, template};
use oscillate::syntax::{read_answer, Context, Mode};
use proptest::prelude::*;

/// x, x', x'' at `times`, compiled for `variables`, with `extra` after t.
fn motion(
    e: &oscillate::symbolic::Expr,
    variables: &[&str],
    extra: &[f64],
    times: &[f64],
) -> Vec<f64> {
    let v = differentiate(e, "t", "t");
    let a = differentiate(&v, "t", "t");
    let program =
        Program::compile_all(&[e, &v, &a], variables, &Budget::new(u64::MAX)).expect("compiles");
    let mut scratch = program.new_stack();
    let mut out = Vec::new();
    for &t in times {
        let mut args = vec![t];
        args.extend_from_slice(extra);
        let mut three = [f64::NAN; 3];
        program.eval_all_with(&args, &mut scratch, &mut three);
        out.extend(three);
    }
    out
}

fn decimal() -> impl Strategy<Value = String> {
    // Non-integer decimals of 1 to 12 significant digits, as calculators
    // show them.
    (1u64..999_999_999_999, 1u32..12).prop_map(|(digits, places)| {
        let text = digits.to_string();
        let places = (places as usize).min(text.len());
        let (int, frac) = text.split_at(text.len() - places);
        let int = if int.is_empty() { "0" } else { int };
        let frac = if frac.trim_end_matches('0').is_empty() {
            "5"
        } else {
            frac
        };
        format!("{int}.{frac}")
    })
}

fn term() -> impl Strategy<Value = String> {
    (decimal(), decimal(), decimal(), 0usize..6, 1u32..4).prop_map(
        |(c, r, w, kind, k)| match kind {
            0 => format!("{c}*exp(-{r}*t)*cos({w}*t)"),
            1 => format!("{c}*exp(-{r}*t)*sin({w}*t)"),
            2 => format!("{c}*exp(-{r}*t)"),
            3 => format!("{c}*t^{k}"),
            4 => format!("({c} + {r}*t)*exp(-{w}*t)"),
            _ => format!("{c}*cos({w}*t - {r})"),
        },
    )
}

proptest! {
    #![proptest_config(ProptestConfig { cases: 200, rng_seed: proptest::test_runner::RngSeed::Fixed(0x05c1_11a7e), ..ProptestConfig::default() })]

    #[test]
    fn a_template_evaluates_like_its_answer(
        terms in proptest::collection::vec(term(), 1..4),
        factor in proptest::option::of(decimal()),
        signs in proptest::collection::vec(any::<bool>(), 4),
    ) {
        let mut text = String::new();
        for (i, t) in terms.iter().enumerate() {
            if i > 0 {
                text.push_str(if signs[i] { " - " } else { " + " });
            }
            text.push_str(t);
        }
        if let Some(f) = factor {
            text = format!("{f}*({text})");
        }
        let e = read_answer(&text, &Context::new(Mode::Answer, &[])).expect("reads").value;
        let times = [0.0, 0.3, 1.7, 5.0, 11.0];
        let direct = motion(&e, &["t"], &[], &times);
        let shaped = template(&e);
        let names = slot_names(shaped.numbers.len());
        let mut variables = vec!["t"];
        variables.extend(names.iter().map(String::as_str));
        let through = motion(&shaped.expr, &variables, &shaped.numbers, &times);
        let scale = direct.iter().fold(0.0f64, |m, v| m.max(v.abs()));
        for (i, (a, b)) in direct.iter().zip(&through).enumerate() {
            prop_assert!(
                (a - b).abs() <= 1e-9 * scale.max(1e-300),
                "{text}: output {i}: {a} directly, {b} through the template"
            );
        }
    }
}
