//! Report figures on the CPU canvas: the MTE score figure ([`score`]) and the
//! handling-qualities figures ([`hq`]: Bode, ADS-33 bandwidth chart, quickness).

pub mod hq;
pub mod score;

pub use hq::{bandwidth_chart, bode, quickness};
pub use score::score_figure;
