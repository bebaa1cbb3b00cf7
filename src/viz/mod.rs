//! Pictures drawn on the CPU: report figures on `plotters` ([`figure`]: PNG or SVG with the
//! embedded font; [`figures`]: score, Bode, bandwidth chart, quickness, validation, cues), the
//! RGBA canvas and its text ([`plot`]), the heads-up display drawn on it ([`hud`]) and the
//! cockpit's instrument panel ([`instruments`]).

pub mod figure;
pub mod figures;
pub mod hud;
pub mod instruments;
pub mod plot;
