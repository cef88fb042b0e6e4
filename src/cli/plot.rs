//! `oscillate plot` (figures) — exercise figures for `exercises key --plots`.

use oscillate::grade::exercise::Exercise;
use std::path::Path;

/// Writes the figures of an exercise into `dir`.
pub fn exercise_figures(_exercise: &Exercise, _dir: &Path) -> Result<(), String> {
    Err("figures are not available yet".to_string())
}
