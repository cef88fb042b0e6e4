//! The one integration-test binary; each module has a one-line purpose.

/// Exercise files: every file in exercises/ parses; bad files give file:line:key errors.
mod exercise_format;
/// SVG figures: structure, legend, determinism, hostile data.
mod plot_svg;
