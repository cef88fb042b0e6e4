//! SVG figures: the data ([`figure`]), a small SVG writer ([`svg`]), and
//! the figures a student would draw ([`motion`]).
//!
//! Depends on `ode` (solutions, their time scales and regimes), `numeric`
//! (periods, integration), `symbolic` and `syntax`.
//!
//! The SVG is written directly rather than through plotters' chart API;
//! [`figure`]'s documentation says why (pixel-rounded coordinates, one
//! element per dash, NaN drawn at pixel 0, untaggable elements).

pub mod figure;
pub mod motion;
pub mod svg;
