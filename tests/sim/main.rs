//! Test binary for the pure core (no GPU): physics laws, trim validation, behaviour,
//! robustness, determinism, configuration. Each module's `//!` states its reference and why
//! its tolerances are what they are.

mod assets;
mod cli;
mod common;
mod determinism;
mod drive;
mod figures;
mod gear;
mod hostile;
mod hq;
mod laws;
mod linearize;
mod main_rotor;
mod motion;
mod record;
mod robustness;
mod sas;
mod scoring;
mod session;
mod stability;
mod study;
mod trim;
mod turbulence;
mod validation;
