//! The committed figure exercises/figures/p3.svg is what the program draws
//! now, so the README's figure cannot go stale. Regenerate it with
//! `cargo run -- exercises key p3 --plots exercises/figures`.

use std::process::Command;

#[test]
fn problem_3_figure_is_current() {
    let dir = std::env::temp_dir().join(format!("oscillate-figures-{}", std::process::id()));
    let status = Command::new(env!("CARGO_BIN_EXE_oscillate"))
        .args(["exercises", "key", "p3", "--plots"])
        .arg(&dir)
        .output()
        .expect("the binary runs");
    assert!(
        status.status.success(),
        "{}",
        String::from_utf8_lossy(&status.stderr)
    );
    let fresh = std::fs::read_to_string(dir.join("p3.svg")).expect("the figure was written");
    let committed = std::fs::read_to_string(concat!(
        env!("CARGO_MANIFEST_DIR"),
        "/exercises/figures/p3.svg"
    ))
    .expect("exercises/figures/p3.svg is committed");
    let _ = std::fs::remove_dir_all(&dir);
    assert!(
        fresh == committed,
        "exercises/figures/p3.svg is stale: run `cargo run -- exercises key p3 --plots exercises/figures`"
    );
    // The figure is the one the README promises: six curves, each named
    // with its value of c and its regime.
    assert_eq!(fresh.matches("class=\"legend-label\"").count(), 6);
    for label in [
        "c = 0: undamped",
        "c = 5: underdamped",
        "c = 10: underdamped",
        "c = 20: critically damped",
        "c = 25: overdamped",
        "c = 30: overdamped",
    ] {
        assert!(fresh.contains(label), "missing legend entry {label}");
    }
}
