//! Offline analysis on top of the dynamics (pure): linearisation and modes, and the ADS-33
//! handling-qualities pipeline — sweeps ([`sweep`]), frequency response ([`frf`]), metrics
//! ([`bandwidth`], [`quickness`]), Level boundaries from data ([`boundaries`]), the linear
//! cross-check ([`bode`]), time histories ([`history`]), the virtual flight test ([`hq`]) and
//! its report ([`report`]), trim tables ([`trim_table`]) and the model against flight test ([`validation`]).

pub mod bandwidth;
pub mod bode;
pub mod boundaries;
pub mod frf;
pub mod history;
pub mod hq;
mod linearize;
pub mod quickness;
pub mod report;
pub mod sweep;
pub mod trim_table;
pub mod validation;

pub use linearize::{
    INPUT_NAMES, LinearModel, Mode, N_BODY, N_INPUTS, N_RIGID, ROTOR_STATE_NAMES, STATE_NAMES,
    linearize, rotor_states_of,
};
