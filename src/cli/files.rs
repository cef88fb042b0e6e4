//! Reading exercise files and directories, and writing reports atomically.

use oscillate::grade::exercise::{check_unique_ids, parse_exercise, Exercise};
use std::path::{Path, PathBuf};

/// The section's exercises, built into the binary so that `exercises` and
/// `grade` work without the repository at hand.
pub const EMBEDDED: [(&str, &str); 11] = [
    (
        "ex-critical.toml",
        include_str!("../../exercises/ex-critical.toml"),
    ),
    (
        "ex-overdamped.toml",
        include_str!("../../exercises/ex-overdamped.toml"),
    ),
    (
        "ex-pendulum.toml",
        include_str!("../../exercises/ex-pendulum.toml"),
    ),
    (
        "ex-undamped.toml",
        include_str!("../../exercises/ex-undamped.toml"),
    ),
    (
        "ex-underdamped.toml",
        include_str!("../../exercises/ex-underdamped.toml"),
    ),
    ("p1.toml", include_str!("../../exercises/p1.toml")),
    ("p2.toml", include_str!("../../exercises/p2.toml")),
    ("p3.toml", include_str!("../../exercises/p3.toml")),
    ("p4.toml", include_str!("../../exercises/p4.toml")),
    ("p5.toml", include_str!("../../exercises/p5.toml")),
    ("p6.toml", include_str!("../../exercises/p6.toml")),
];

/// The homework set (exercises/homework/): per-student versions of the
/// section's Problems 3-6 and worked examples. Built into the binary too,
/// as the set `@homework`, but not part of the default set, so that a
/// `grade` run without `--exercises` grades the section's exercises alone,
/// as it always has.
pub const HOMEWORK: [(&str, &str); 9] = [
    (
        "hw-critical.toml",
        include_str!("../../exercises/homework/hw-critical.toml"),
    ),
    (
        "hw-overdamped.toml",
        include_str!("../../exercises/homework/hw-overdamped.toml"),
    ),
    (
        "hw-p3.toml",
        include_str!("../../exercises/homework/hw-p3.toml"),
    ),
    (
        "hw-p4.toml",
        include_str!("../../exercises/homework/hw-p4.toml"),
    ),
    (
        "hw-p5.toml",
        include_str!("../../exercises/homework/hw-p5.toml"),
    ),
    (
        "hw-p6.toml",
        include_str!("../../exercises/homework/hw-p6.toml"),
    ),
    (
        "hw-pendulum.toml",
        include_str!("../../exercises/homework/hw-pendulum.toml"),
    ),
    (
        "hw-undamped.toml",
        include_str!("../../exercises/homework/hw-undamped.toml"),
    ),
    (
        "hw-underdamped.toml",
        include_str!("../../exercises/homework/hw-underdamped.toml"),
    ),
];

/// The built-in sets by name: `@section` (the default) and `@homework`.
fn builtin(name: &str) -> Option<Vec<(String, String)>> {
    let (folder, files): (&str, &[(&str, &str)]) = match name {
        "@section" => ("exercises", &EMBEDDED),
        "@homework" => ("exercises/homework", &HOMEWORK),
        _ => return None,
    };
    Some(
        files
            .iter()
            .map(|(n, t)| (format!("{folder}/{n}"), t.to_string()))
            .collect(),
    )
}

/// Loads exercises from files and directories (every `*.toml` in a
/// directory, in name order) and built-in sets (`@section`, `@homework`), or
/// the section's built-in exercises when `paths` is empty.
pub fn load_exercises(paths: &[PathBuf]) -> Result<Vec<Exercise>, String> {
    let mut sources: Vec<(String, String)> = Vec::new();
    if paths.is_empty() {
        sources.extend(builtin("@section").unwrap_or_default());
    }
    for path in paths {
        let text = path.to_string_lossy();
        if text.starts_with('@') {
            match builtin(&text) {
                Some(set) => sources.extend(set),
                None => {
                    return Err(format!(
                        "`{text}` is not a built-in set; the sets are @section and @homework (write ./{text} for a file of that name)"
                    ))
                }
            }
            continue;
        }
        if path.is_dir() {
            let mut files: Vec<PathBuf> = std::fs::read_dir(path)
                .map_err(|e| format!("{}: cannot read the directory: {e}", path.display()))?
                .filter_map(|entry| entry.ok().map(|e| e.path()))
                .filter(|p| p.extension().is_some_and(|x| x == "toml"))
                .collect();
            files.sort();
            if files.is_empty() {
                return Err(format!(
                    "{}: no .toml exercise files in this directory",
                    path.display()
                ));
            }
            for f in files {
                sources.push((f.display().to_string(), read(&f)?));
            }
        } else {
            sources.push((path.display().to_string(), read(path)?));
        }
    }
    let mut exercises = Vec::with_capacity(sources.len());
    for (name, text) in &sources {
        exercises.push(parse_exercise(name, text).map_err(|e| e.to_string())?);
    }
    check_unique_ids(&exercises).map_err(|e| e.to_string())?;
    Ok(exercises)
}

/// Reads a text file, with an error that names it.
pub fn read(path: &Path) -> Result<String, String> {
    std::fs::read_to_string(path).map_err(|e| format!("{}: cannot read: {e}", path.display()))
}

/// Reads a text file whose lines are graded one by one: bytes that are not
/// UTF-8 become U+FFFD in their line (which then fails to parse and becomes
/// an error row) instead of making the whole file unreadable.
pub fn read_lossy(path: &Path) -> Result<String, String> {
    let bytes = std::fs::read(path).map_err(|e| format!("{}: cannot read: {e}", path.display()))?;
    Ok(String::from_utf8_lossy(&bytes).into_owned())
}

/// Writes `contents` to `path` atomically: a temporary file in the same
/// directory, then a rename, so a reader never sees half a report.
pub fn write_atomically(path: &Path, contents: &[u8]) -> Result<(), String> {
    let dir = path
        .parent()
        .filter(|p| !p.as_os_str().is_empty())
        .unwrap_or(Path::new("."));
    let name = path
        .file_name()
        .map(|n| n.to_string_lossy().to_string())
        .unwrap_or_else(|| "out".to_string());
    let temp = dir.join(format!(".{name}.{}.tmp", std::process::id()));
    std::fs::write(&temp, contents)
        .map_err(|e| format!("{}: cannot write: {e}", path.display()))?;
    std::fs::rename(&temp, path).map_err(|e| {
        let _ = std::fs::remove_file(&temp);
        format!("{}: cannot write: {e}", path.display())
    })
}
