//! rotorsim: a real-time nonlinear UH-60A flight simulator for research.
//!
//! Architecture (pure modules build with `--no-default-features`):
//! - [`dynamics`]: the thesis's 6-DoF model — main rotor, tail rotor, fuselage, empennage,
//!   controls — with RK4 stepping ([`dynamics::Helicopter::step`]) and trim
//!   ([`dynamics::trim`]), landing gear and obstacles through parry3d queries
//!   ([`dynamics::ContactWorld`]). Pure and deterministic: no files, clocks, GPU or window.
//! - [`airfield`]: the solid airfield (reference shapes, standing course markers) shared by
//!   the renderer and the contact world.
//! - [`analysis`]: linearisation about a trim, eigenvalues with mode names, and the ADS-33
//!   handling-qualities pipeline (sweeps, composite-window FRF, bandwidth / phase delay,
//!   attitude quickness, Level boundaries from `assets/ads33`, the linear cross-check).
//! - [`plot`]: a pure-CPU raster plot kit (canvas, bitmap font, log axes) for report PNGs.
//! - [`autopilot`]: the thesis's PID holds (velocity, heading, height) used by batch runs.
//! - [`course`]: ADS-33 course data (geometry, tolerances, provenance) from `assets/courses`.
//! - [`guidance`]: the scripted MTE pilot (route from the course file → autopilot targets).
//! - [`clock`]: the piloted loop's fixed-step clock (accumulator, catch-up limit, pause,
//!   time scale), pure: the window passes the wall time in.
//! - [`input`]: joystick axis shaping from `assets/input` (dead zones, expo, calibration),
//!   force/beep trim, the keyboard pilot and the hot-plug policy, with no device code.
//! - [`hud`]: the heads-up display (flight data, controls, MTE status) drawn on a plot canvas.
//! - [`record`]: flight recordings (CSV with a metadata header) and their strict reader.
//! - [`scoring`]: automatic ADS-33 MTE scoring (phase detection, desired/adequate), driven by
//!   the course files only.
//! - [`signals`]: open-loop test inputs (steps, doublets).
//! - [`config`]: reading parameter files with errors that name the file and key.
//! - [`units`]: unit conversions at the I/O boundaries.
//! - `render` (feature `render`): the wgpu renderer; one entry point
//!   (`render::Renderer::render`) draws a `render::SceneSnapshot` into any texture view, used
//!   by the off-screen PNG path and the window; `render::overlay` blends a [`hud`] canvas
//!   over the window's frame.
//!
//! The `rotorsim` binary (`src/main.rs`, `src/cli/`) is a thin clap front end over these; its
//! `fly` and `input` subcommands (feature `window`: winit, gilrs) are the only code that opens
//! a window or reads a device.

pub mod airfield;
pub mod analysis;
pub mod autopilot;
pub mod clock;
pub mod config;
pub mod course;
pub mod dynamics;
pub mod guidance;
pub mod hud;
pub mod input;
pub mod plot;
pub mod record;
#[cfg(feature = "render")]
pub mod render;
pub mod scoring;
pub mod signals;
pub mod units;
