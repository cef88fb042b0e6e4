//! SVG figures: the data ([`figure`]), a small SVG writer ([`svg`]), and
//! the figures a student would draw ([`motion`]).
//!
//! Depends on `ode` (solutions, their time scales and regimes), `numeric`
//! (periods, integration), `symbolic` and `syntax`.
//!
//! The SVG is written directly rather than through plotters' chart API;
//! [`figure`]'s documentation says why (pixel-rounded coordinates, one
//! element per dash, NaN drawn at pixel 0, untaggable elements).

/// The most curves one figure draws (`plot --vary`, an exercise's
/// `figure.values`): a legend of more cannot be read, and each curve is a
/// solve and a polyline (5,000 values made a 28 MB figure in 2.6 s of a
/// server's time; 100,000 in an exercise file, a 550 MB one in 86 s).
pub const MOST_CURVES: usize = 32;

pub mod figure;
pub mod motion;
pub mod svg;
