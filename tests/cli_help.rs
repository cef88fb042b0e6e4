//! Every command has `--help` (the README promises it), and an unknown
//! option is bad input (exit 2).

use std::process::Command;

fn run(args: &[&str]) -> (Option<i32>, String) {
    let out = Command::new(env!("CARGO_BIN_EXE_oscillate"))
        .args(args)
        .output()
        .unwrap();
    (
        out.status.code(),
        String::from_utf8_lossy(&out.stdout).into_owned(),
    )
}

#[test]
fn every_command_has_help() {
    for command in [
        "eval",
        "solve",
        "check",
        "grade",
        "exercises",
        "period",
        "simulate",
        "identities",
        "plot",
    ] {
        let (code, out) = run(&[command, "--help"]);
        assert_eq!(code, Some(0), "{command} --help");
        assert!(out.contains("Usage: oscillate"), "{command}: {out}");
    }
    for nested in [
        ["plot", "period"],
        ["plot", "pendulum"],
        ["exercises", "key"],
    ] {
        let (code, out) = run(&[nested[0], nested[1], "--help"]);
        assert_eq!(code, Some(0), "{nested:?}");
        assert!(out.contains("Usage:"), "{nested:?}: {out}");
    }
}

#[test]
fn unknown_options_are_bad_input() {
    let (code, _) = run(&["solve", "--no-such-option"]);
    assert_eq!(code, Some(2));
}
