//! The project's exercise files, read as the tests and benches need them (the
//! library does no IO; `src/cli/files.rs` reads them for the commands).

use oscillate::grade::exercise::{parse_exercise, Exercise};
use std::path::PathBuf;

/// Every `*.toml` file directly in `dir` (relative to the crate), sorted by
/// name, with its file name: what `--exercises DIR` reads.
pub fn toml_files(dir: &str) -> Vec<(String, String)> {
    let dir = PathBuf::from(env!("CARGO_MANIFEST_DIR")).join(dir);
    let mut paths: Vec<_> = std::fs::read_dir(&dir)
        .unwrap_or_else(|e| panic!("{}: {e}", dir.display()))
        .map(|entry| entry.expect("directory entry").path())
        .filter(|path| path.extension().is_some_and(|ext| ext == "toml"))
        .collect();
    paths.sort();
    paths
        .iter()
        .map(|path| {
            let name = path.file_name().unwrap().to_string_lossy().to_string();
            let text = std::fs::read_to_string(path).expect("readable");
            (name, text)
        })
        .collect()
}

/// [`toml_files`] of `dir`, each parsed (a file that does not parse
/// panics with its error).
pub fn parse_dir(dir: &str) -> Vec<Exercise> {
    toml_files(dir)
        .iter()
        .map(|(name, text)| parse_exercise(name, text).unwrap_or_else(|e| panic!("{e}")))
        .collect()
}
