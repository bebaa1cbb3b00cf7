//! rotorsim: a real-time nonlinear UH-60A flight simulator for research.
//!
//! Architecture, by layer (everything but `render` and `pilot::joystick` builds with
//! `--no-default-features`):
//! - [`model`]: the thesis's 6-DoF model — main rotor (with the optional compressibility drag
//!   of [`model::compressibility`] and dynamic twist, [`model::DynamicTwist`]), tail rotor,
//!   fuselage, empennage, controls (with the optional UH-60A SAS of [`model::sas`]) — with RK4
//!   stepping ([`model::Helicopter::step`]), trim ([`model::trim`]) and, in [`model::ground`],
//!   terrain, obstacles and landing gear through parry3d queries.
//!   Pure and deterministic: no files, clocks, GPU or window.
//! - [`world`]: the solid airfield ([`world::airfield`]) and the ADS-33 courses
//!   ([`world::course`], data from `assets/courses`).
//! - [`pilot`]: the PID holds ([`pilot::autopilot`]), the scripted MTE pilot
//!   ([`pilot::guidance`]), test inputs ([`pilot::signals`]) and joystick/keyboard input
//!   shaping ([`pilot::input`]).
//! - [`session`]: **the executive**. [`session::Session`] owns the model, the scenario, the
//!   state, the inputs, the fixed-step clock, the scripted pilot, the live MTE detector and
//!   the step events; per-step outputs attach as [`session::Sink`]s (the recorder is one).
//!   Every front end — `fly`, `autopilot`, `simulate`, `replay`'s verification, the benches
//!   and any host — drives it.
//! - [`record`]: flight recordings — the writer (a sink; [`record::RecordingFile`] writes
//!   beside the target and renames it into place, with an end marker, formatting on a thread
//!   of its own through [`record::BackgroundRecorder`]), the one reader
//!   ([`record::Recording::read`]), metadata, ratings and bit-for-bit verification
//!   ([`record::Recording::verify`]).
//! - [`scoring`]: automatic ADS-33 MTE scoring (phase detection, desired/adequate), driven by
//!   the course files only.
//! - [`study`]: batch studies (`rotorsim batch`) — one course flown many times with the
//!   turbulence, weight, CG, density altitude and scripted pilot varied, in parallel (rayon),
//!   each run recorded and scored, summarised in `summary.csv` and a figure.
//! - [`motion`]: motion cues at the pilot station, the classical washout onto a hexapod or a
//!   Cartesian platform (`assets/motion/`), and the RSMO / FlightGear UDP sinks.
//! - [`analysis`]: linearisation, modes, and the ADS-33 handling-qualities pipeline (sweeps,
//!   FRF, bandwidth / phase delay, quickness) ending in a serializable
//!   [`analysis::report::HqReport`], and the model against UH-60A flight test
//!   ([`analysis::validation`], `rotorsim validate`).
//! - [`viz`]: CPU pictures — report figures on plotters, PNG or SVG ([`viz::figure`],
//!   [`viz::figures`]), the RGBA canvas ([`viz::plot`]) with the HUD ([`viz::hud`]) and the
//!   cockpit gauge atlas ([`viz::instruments`]).
//! - `render` (feature `render`): the wgpu renderer; one entry point
//!   (`render::Renderer::render`) draws a `render::SceneSnapshot` into any texture view, used
//!   by the off-screen PNG path and the window.
//! - [`io`]: parameter files with errors naming the file and key, bounded reads and outputs
//!   that never replace an earlier file unasked ([`io::files`]), every CSV read or written
//!   (one dialect on the `csv` crate, columns by name, `#` comments: [`io::csvfile`]), and
//!   unit conversions.
//!
//! The `rotorsim` binary (`src/main.rs`, `src/cli/`) parses arguments, calls these and
//! writes files; `fly` adds only the winit window and the gilrs/keyboard adapters.
//!
//! A host in ten lines (see `tests/examples/host_loop.rs` for a fuller one):
//!
//! ```
//! use rotorsim::model::Helicopter;
//! use rotorsim::session::{Scenario, Session, StartCondition, StepCounter};
//! let mut s = Session::new(Helicopter::uh60a(), Scenario::new(None), StartCondition::Hover)?;
//! let counter = StepCounter::default();
//! s.attach(Box::new(counter.clone()));
//! for _ in 0..64 {
//!     s.advance(1.0 / 64.0)?; // one 64 Hz host frame of wall time: 4 steps of 1/256 s
//! }
//! assert_eq!(counter.count(), 256);
//! assert!(s.state().altitude() > 3.0);
//! # Ok::<(), rotorsim::session::SessionError>(())
//! ```

/// `println!` that returns the write's error (a closed pipe: `rotorsim trim | head -1`)
/// instead of panicking, as an [`io::table::StdoutError`] that says it was stdout.
#[macro_export]
macro_rules! outln {
    ($($t:tt)*) => {{
        use std::io::Write as _;
        writeln!(std::io::stdout().lock(), $($t)*).map_err($crate::io::table::StdoutError)
    }};
}

/// `print!` that returns the write's error instead of panicking (see [`outln!`]), and flushes:
/// text after the last newline would otherwise wait in stdout's buffer for the exit, whose
/// flush drops its error.
#[macro_export]
macro_rules! out {
    ($($t:tt)*) => {{
        use std::io::Write as _;
        let mut stdout = std::io::stdout().lock();
        write!(stdout, $($t)*)
            .and_then(|()| stdout.flush())
            .map_err($crate::io::table::StdoutError)
    }};
}

pub mod analysis;
pub mod io;
pub mod model;
pub mod motion;
pub mod pilot;
pub mod record;
#[cfg(feature = "render")]
pub mod render;
pub mod scoring;
pub mod session;
pub mod study;
pub mod viz;
pub mod world;
