//! The corpus libFuzzer grew on the library (tests/data/fuzz_corpus.jsonl):
//! the inputs that reached new code in the grader's and the solver's paths,
//! minimised, replayed here so that what coverage-guided fuzzing found
//! keeps being tried by CI. Each line names the path its input goes down
//! (`tests/support/fuzz_paths.rs`): 0-5 an x(t) answer, a general
//! solution, an equation to solve, CSV and JSON Lines submissions, a number
//! with a unit; 6-9 a roots answer, an equation answer, a regime name and a
//! whole exercise file (loaded, one student's sheet shown and keyed). Every
//! path must be covered, and every input must finish on a 2 MiB stack
//! without a panic, quickly.
//!
//! To grow the corpus again: `RUSTC_BOOTSTRAP=1 cargo install cargo-fuzz`,
//! then `RUSTC_BOOTSTRAP=1 cargo fuzz run paths` (the target is in `fuzz/`,
//! its own workspace, which CI does not build), and export the minimised
//! corpus with `fuzz/export.py`.

#[path = "support/fuzz_paths.rs"]
mod fuzz_paths;

use fuzz_paths::{equations, overdamped, replay, roots, PATHS};
use std::sync::Arc;
use std::time::{Duration, Instant};

#[test]
fn the_fuzzers_corpus_replays_without_a_panic() {
    let corpus = include_str!("data/fuzz_corpus.jsonl");
    let cases: Vec<(u64, String)> = corpus
        .lines()
        .map(|line| {
            let v: serde_json::Value = serde_json::from_str(line).expect("a JSON line");
            let path = v["path"].as_u64().expect("path");
            let input = v["input"].as_str().expect("input").to_string();
            (path, input)
        })
        .collect();
    assert!(cases.len() > 1000, "{} cases", cases.len());
    for path in 0..PATHS {
        assert!(
            cases.iter().any(|(p, _)| *p == path),
            "path {path} is covered"
        );
    }
    // The references, prepared once, outside the timed replays.
    overdamped();
    roots();
    equations();
    let cases = Arc::new(cases);
    // Two threads, each with the 2 MiB stack the library must fit in.
    let workers: Vec<_> = (0..2)
        .map(|w| {
            let cases = Arc::clone(&cases);
            std::thread::Builder::new()
                .stack_size(2 << 20)
                .spawn(move || {
                    let mut slowest = (Duration::ZERO, String::new());
                    for (path, input) in cases.iter().skip(w).step_by(2) {
                        let started = Instant::now();
                        replay(*path, input);
                        let took = started.elapsed();
                        if took > slowest.0 {
                            slowest = (took, format!("path {path}: {input:?}"));
                        }
                    }
                    slowest
                })
                .expect("a thread")
        })
        .collect();
    for worker in workers {
        let (took, input) = worker.join().expect("no input panics");
        let shown: String = input.chars().take(200).collect();
        // Bounded time per input, in a debug build: under a second when the
        // machine is idle; 5 s leaves room for a busy shared machine (the
        // slowest input took 2.1 s once while other builds ran).
        assert!(took < Duration::from_secs(5), "{shown} took {took:?}");
    }
}
