//! Offline analysis on top of the dynamics (pure): linearisation and modes, and the ADS-33
//! handling-qualities pipeline — sweeps ([`sweep`]), frequency response ([`frf`]), metrics
//! ([`bandwidth`], [`quickness`]), Level boundaries from data ([`boundaries`]), the linear
//! cross-check ([`bode`]), recordings ([`record`]) and the virtual flight test ([`hq`]).

pub mod bandwidth;
pub mod bode;
pub mod boundaries;
pub mod frf;
pub mod hq;
mod linearize;
pub mod quickness;
pub mod record;
pub mod sweep;

pub use linearize::{INPUT_NAMES, LinearModel, Mode, N_INPUTS, N_STATES, STATE_NAMES, linearize};
