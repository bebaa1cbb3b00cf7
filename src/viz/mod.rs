//! Pictures drawn on the CPU: the raster plot kit ([`plot`]: canvas, bitmap font, axes), the
//! heads-up display ([`hud`]) and the report figures ([`figures`]: score, Bode, bandwidth
//! chart, quickness).

pub mod figures;
pub mod hud;
pub mod plot;
