//! Report figures on the CPU canvas: the MTE score figure ([`score`]) and the
//! handling-qualities figures ([`hq`]: Bode, ADS-33 bandwidth chart, quickness) and the
//! flight-test validation figures ([`validation`]).

pub mod hq;
pub mod motion;
pub mod score;
pub mod validation;

pub use hq::{bandwidth_chart, bode, quickness};
pub use score::score_figure;
pub use validation::{validation_bode, validation_trims};
