//! SVG figures.

pub mod figure;
pub mod svg;
