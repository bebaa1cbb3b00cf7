//! Report figures on `plotters` (PNG or SVG through [`crate::viz::figure::Figure`]): the MTE
//! score figure ([`score`]), the handling-qualities figures ([`hq`]: Bode, ADS-33 bandwidth
//! chart, quickness), the flight-test validation figures ([`validation`]), trim curves
//! ([`trim`]) and the motion-cueing figures ([`motion`]).

pub mod hq;
pub mod motion;
pub mod score;
pub mod trim;
pub mod validation;

pub use hq::{bandwidth_chart, bode, quickness};
pub use score::score_figure;
pub use validation::{validation_bode, validation_trims};
