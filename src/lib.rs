//! rotorsim: a real-time nonlinear UH-60A flight simulator for research.

pub mod course;
#[cfg(feature = "render")]
pub mod render;
