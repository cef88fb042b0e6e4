//! `oscillate plot` run as a real binary: SVG structure (curves, legend,
//! axis range), determinism, and clear errors.

use std::path::PathBuf;
use std::process::Command;

fn temp(name: &str) -> PathBuf {
    let dir = std::env::temp_dir().join(format!("oscillate-plot-{}-{name}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    dir.join(format!("{name}.svg"))
}

fn plot(args: &[&str]) -> (i32, String) {
    let out = Command::new(env!("CARGO_BIN_EXE_oscillate"))
        .arg("plot")
        .args(args)
        .output()
        .unwrap();
    (
        out.status.code().unwrap_or(-1),
        String::from_utf8_lossy(&out.stderr).into_owned(),
    )
}

fn curves(svg: &str) -> usize {
    let mut ids: Vec<&str> = svg
        .match_indices("data-curve=\"")
        .map(|(i, m)| {
            let rest = &svg[i + m.len()..];
            &rest[..rest.find('"').unwrap()]
        })
        .collect();
    ids.sort();
    ids.dedup();
    ids.len()
}

fn texts(svg: &str, class: &str) -> Vec<String> {
    let open = format!("class=\"{class}\"");
    svg.match_indices(&open)
        .map(|(i, _)| {
            let rest = &svg[i..];
            let start = rest.find('>').unwrap() + 1;
            let end = rest.find("</text>").unwrap();
            rest[start..end].to_string()
        })
        .collect()
}

#[test]
fn problem_3_in_one_command() {
    let out = temp("p3");
    let args = [
        "10x'' + c*x' + 10x = 0",
        "--x0",
        "10",
        "--v0",
        "0",
        "--vary",
        "c=0,5,10,20,25,30",
        "--out",
        out.to_str().unwrap(),
    ];
    let (code, stderr) = plot(&args);
    assert_eq!(code, 0, "{stderr}");
    let svg = std::fs::read_to_string(&out).unwrap();
    assert_eq!(curves(&svg), 6);
    assert_eq!(
        texts(&svg, "legend-label"),
        [
            "c = 0: undamped",
            "c = 5: underdamped",
            "c = 10: underdamped",
            "c = 20: critically damped",
            "c = 25: overdamped",
            "c = 30: overdamped"
        ]
    );
    assert!(texts(&svg, "x-label")[0].contains('t'));
    assert!(texts(&svg, "y-label")[0].contains("x(t)"));
    assert!(
        texts(&svg, "title")[0].contains("10x&apos;&apos; + c*x&apos;"),
        "the equation is the title"
    );
    // The time axis starts at 0 and runs several periods of the undamped curve (2π).
    let ticks: Vec<f64> = texts(&svg, "x-tick")
        .iter()
        .filter_map(|t| t.parse().ok())
        .collect();
    assert_eq!(ticks.first(), Some(&0.0));
    assert!(
        *ticks.last().unwrap() >= 3.0 * std::f64::consts::TAU * 0.8,
        "{ticks:?}"
    );
    // Deterministic: the same command writes the same bytes.
    let (code, _) = plot(&args);
    assert_eq!(code, 0);
    assert_eq!(std::fs::read_to_string(&out).unwrap(), svg);
}

#[test]
fn problem_4_with_envelopes() {
    let out = temp("p4");
    let (code, stderr) = plot(&[
        "10x'' + 20x' + k*x = 0",
        "--x0",
        "10",
        "--v0",
        "0",
        "--vary",
        "k=2,5,10,15",
        "--envelope",
        "--out",
        out.to_str().unwrap(),
    ]);
    assert_eq!(code, 0, "{stderr}");
    let svg = std::fs::read_to_string(&out).unwrap();
    let labels = texts(&svg, "legend-label");
    assert!(
        labels.contains(&"k = 15: underdamped".to_string()),
        "{labels:?}"
    );
    assert!(labels.contains(&"k = 10: critically damped".to_string()));
    assert!(labels.iter().any(|l| l.starts_with("envelope")));
    assert!(svg.contains("stroke-dasharray"), "the envelope is dashed");
}

#[test]
fn period_and_pendulum_figures() {
    let out = temp("period");
    let (code, stderr) = plot(&["period", "--length", "0.5", "--out", out.to_str().unwrap()]);
    assert_eq!(code, 0, "{stderr}");
    let svg = std::fs::read_to_string(&out).unwrap();
    assert_eq!(curves(&svg), 2);
    let ticks: Vec<f64> = texts(&svg, "x-tick")
        .iter()
        .filter_map(|t| t.parse().ok())
        .collect();
    assert!(
        ticks.iter().any(|t| *t < 0.0),
        "negative amplitudes are drawn: {ticks:?}"
    );
    assert!(texts(&svg, "legend-label")
        .iter()
        .any(|l| l.contains("small-angle")));

    let out = temp("pendulum");
    let (code, stderr) = plot(&[
        "pendulum",
        "--length",
        "1",
        "--amplitude",
        "2.5",
        "--out",
        out.to_str().unwrap(),
    ]);
    assert_eq!(code, 0, "{stderr}");
    let svg = std::fs::read_to_string(&out).unwrap();
    assert_eq!(curves(&svg), 2);
    assert!(texts(&svg, "legend-label")
        .iter()
        .any(|l| l.contains("linearised")));
}

#[test]
fn bad_vary_and_unwritable_out_exit_2() {
    let out = temp("bad");
    // 32 curves are drawn; 33 are refused before any is solved.
    let vary = |n: usize| {
        let values: Vec<String> = (0..n).map(|i| i.to_string()).collect();
        let vary = format!("c={}", values.join(","));
        let args = [
            "x'' + c*x' + x = 0",
            "--x0",
            "1",
            "--v0",
            "0",
            "--vary",
            &vary,
        ];
        plot(&[&args[..], &["--out", out.to_str().unwrap()]].concat())
    };
    let (code, stderr) = vary(32);
    assert_eq!(code, 0, "{stderr}");
    assert_eq!(curves(&std::fs::read_to_string(&out).unwrap()), 32);
    let (code, stderr) = vary(33);
    assert_eq!(code, 2, "{stderr}");
    assert!(stderr.contains("at most 32 curves"), "{stderr}");
    for (args, reason) in [
        (
            vec![
                "x'' + c*x = 0",
                "--x0",
                "1",
                "--v0",
                "0",
                "--vary",
                "c",
                "--out",
                out.to_str().unwrap(),
            ],
            "NAME=V1,V2",
        ),
        (
            vec![
                "x'' + c*x = 0",
                "--x0",
                "1",
                "--v0",
                "0",
                "--vary",
                "c=1,a",
                "--out",
                out.to_str().unwrap(),
            ],
            "unknown name",
        ),
        (
            vec![
                "x'' + x = 0",
                "--x0",
                "1",
                "--v0",
                "0",
                "--out",
                "/nonexistent-dir/x.svg",
            ],
            "cannot write",
        ),
        (
            vec![
                "x'' + c*x = 0",
                "--x0",
                "1",
                "--v0",
                "0",
                "--out",
                out.to_str().unwrap(),
            ],
            "`c` has no value",
        ),
        (
            vec![
                "period",
                "--length",
                "0.5",
                "--from",
                "1",
                "--to",
                "0",
                "--out",
                out.to_str().unwrap(),
            ],
            "from < to",
        ),
        (
            vec![
                "x'' + x = 0",
                "--x0",
                "1",
                "--v0",
                "0",
                "--vary",
                "c=1,2",
                "--out",
                out.to_str().unwrap(),
            ],
            "no symbol `c`",
        ),
    ] {
        let (code, stderr) = plot(&args);
        assert_eq!(code, 2, "{args:?}: {stderr}");
        assert!(stderr.contains(reason), "{args:?}: {stderr}");
    }
}

/// The initial values may follow the equation, as for `solve`: the same figure as
/// with `--x0` and `--v0`, and a clear error without them.
#[test]
fn initial_values_typed_after_the_equation() {
    let typed = temp("typed");
    let flags = temp("flags");
    let (code, err) = plot(&[
        "10x'' + 2x' + 10x = 0, x(0) = 10, x'(0) = 0",
        "--out",
        typed.to_str().unwrap(),
    ]);
    assert_eq!(code, 0, "{err}");
    let (code, err) = plot(&[
        "10x'' + 2x' + 10x = 0",
        "--x0",
        "10",
        "--v0",
        "0",
        "--out",
        flags.to_str().unwrap(),
    ]);
    assert_eq!(code, 0, "{err}");
    let svg = std::fs::read_to_string(&typed).unwrap();
    assert_eq!(svg, std::fs::read_to_string(&flags).unwrap());
    assert_eq!(curves(&svg), 1);
    let (code, err) = plot(&["10x'' + 2x' + 10x = 0", "--out", typed.to_str().unwrap()]);
    assert_eq!(code, 2);
    assert!(err.contains("give both initial values"), "{err}");
}
