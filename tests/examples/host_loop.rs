//! An embedding host: the bundled UH-60A trimmed in hover, driven at 60 Hz host frames for
//! 10 s of simulated time with the host's own inputs (a small lateral-cyclic doublet), a sink
//! that counts the physics steps, and a line of time, position and attitude each second.
//!
//! `cargo run --release --no-default-features --example host_loop`

use std::process::ExitCode;

use rotorsim::model::Helicopter;
use rotorsim::session::{Scenario, Session, StartCondition, StepCounter};

/// Host frame rate (Hz).
const HOST_HZ: f64 = 60.0;
/// Simulated time to fly (s).
const DURATION_S: f64 = 10.0;

fn main() -> ExitCode {
    match run() {
        Ok(()) => ExitCode::SUCCESS,
        Err(e) => {
            eprintln!("error: {e}");
            ExitCode::FAILURE
        }
    }
}

fn run() -> Result<(), rotorsim::session::SessionError> {
    let mut session = Session::new(
        Helicopter::uh60a(),
        Scenario::new(None),
        StartCondition::Hover,
    )?;
    let counter = StepCounter::default();
    session.attach(Box::new(counter.clone()));
    let trim = session.start().inputs;
    println!("  time_s   north_m    east_m     alt_m  roll_deg pitch_deg  hdg_deg  steps");
    let frames = (DURATION_S * HOST_HZ).round() as usize;
    for frame in 1..=frames {
        // The host's own pilot: a 1 % lateral doublet from 2 s to 4 s.
        let t = session.time();
        let mut u = trim;
        u.lat_cyclic_pct += match t {
            t if (2.0..3.0).contains(&t) => 1.0,
            t if (3.0..4.0).contains(&t) => -1.0,
            _ => 0.0,
        };
        session.set_inputs(u);
        // One host frame of wall time: the session takes the fixed steps it owes.
        let report = session.advance(1.0 / HOST_HZ)?;
        if let Some(e) = report.stopped {
            return Err(e.into());
        }
        if frame % HOST_HZ as usize == 0 {
            let s = session.state();
            let (roll, pitch, yaw) = s.euler();
            println!(
                "{:8.3} {:9.3} {:9.3} {:9.3} {:9.3} {:9.3} {:8.2} {:6}",
                s.time,
                s.position_ned.x,
                s.position_ned.y,
                s.altitude(),
                roll.to_degrees(),
                pitch.to_degrees(),
                yaw.to_degrees(),
                counter.count()
            );
        }
    }
    session.finish()?;
    println!(
        "{} physics steps in {DURATION_S} s of host frames at {HOST_HZ} Hz",
        counter.count()
    );
    Ok(())
}
