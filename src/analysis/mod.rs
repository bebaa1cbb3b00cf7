//! Offline analysis on top of the dynamics (pure): linearisation and modes.

mod linearize;

pub use linearize::{INPUT_NAMES, LinearModel, Mode, N_INPUTS, N_STATES, STATE_NAMES, linearize};
