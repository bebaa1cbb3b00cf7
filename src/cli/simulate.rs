//! `rotorsim simulate`: headless batch flight from trim.

use clap::ValueEnum;
use rotorsim::io::units::{MPS_PER_KT, check_range};
use rotorsim::pilot::signals::{Axis, Shape, TestInput};
use rotorsim::record::{RecordingFile, check_size};
use rotorsim::session::{Scenario, ScriptedPilot, Session, StartCondition};
use rotorsim::world::turbulence::TurbulenceOptions;
use rotorsim::{io::table::title, model::TrimRequest, pilot::autopilot::Targets};
use std::{path::PathBuf, time::Instant};

use super::ModelArgs;

/// Autopilot modes for `simulate`.
#[derive(Debug, Clone, Copy, PartialEq, Eq, ValueEnum)]
pub enum AutopilotMode {
    /// No autopilot: the controls stay at trim plus the test input.
    None,
    /// Hold a hover over the start point: zero ground speed, heading and height.
    Hover,
    /// Hold the trim: speed, heading and height.
    Hold,
}

/// Arguments of `rotorsim simulate`.
#[derive(Debug, clap::Args)]
pub struct SimulateArgs {
    /// True airspeed of the starting level trim (kt).
    #[arg(long, default_value_t = 0.0)]
    pub speed: f64,
    /// Simulated duration (s).
    #[arg(long, default_value_t = 10.0)]
    pub duration: f64,
    /// Starting height of the CG above the ground (m, at most 6000).
    #[arg(long, default_value_t = 300.0)]
    pub altitude_m: f64,
    /// Integration step (s); default 1/256.
    #[arg(long, default_value_t = rotorsim::session::DEFAULT_DT)]
    pub dt: f64,
    /// Autopilot.
    #[arg(long, value_enum, default_value_t = AutopilotMode::None)]
    pub autopilot: AutopilotMode,
    /// Test input shape.
    #[arg(long, value_enum, default_value_t = Shape::None)]
    pub input: Shape,
    /// Test input axis.
    #[arg(long, value_enum, default_value_t = Axis::Lateral)]
    pub axis: Axis,
    /// Test input amplitude (% of travel).
    #[arg(long, default_value_t = 5.0, allow_negative_numbers = true)]
    pub amplitude_pct: f64,
    /// Test input start (s).
    #[arg(long, default_value_t = 1.0)]
    pub input_start_s: f64,
    /// Doublet half-width (s).
    #[arg(long, default_value_t = 1.0)]
    pub input_width_s: f64,
    /// Output CSV.
    #[arg(long)]
    pub out: PathBuf,
    /// Replace an existing output file.
    #[arg(long)]
    pub force: bool,
    /// Record every k-th step only, at this rate (Hz: the step rate over a whole k, e.g. 64); default every step. Replay re-simulates every step: it refuses a thinned recording.
    #[arg(long)]
    pub output_hz: Option<f64>,
    #[command(flatten)]
    pub turbulence: TurbulenceOptions,
    #[command(flatten)]
    pub streams: rotorsim::motion::stream::StreamOptions,
    #[command(flatten)]
    pub model: ModelArgs,
}

/// Runs the subcommand.
pub fn run(a: &SimulateArgs) -> anyhow::Result<()> {
    check_range("--speed", a.speed, (0.0, 150.0), false, "kt").map_err(anyhow::Error::msg)?;
    check_range("--duration", a.duration, (0.0, 1e5), true, "s").map_err(anyhow::Error::msg)?;
    check_range("--dt", a.dt, (0.0, 0.05), true, "s").map_err(anyhow::Error::msg)?;
    // The test input: within the control travel, a positive width, a start within 1e5 s (out
    // of range they were clamped or gave no input at all, silently).
    check_range(
        "--amplitude-pct",
        a.amplitude_pct,
        (-100.0, 100.0),
        false,
        "% of travel",
    )
    .map_err(anyhow::Error::msg)?;
    check_range("--input-width-s", a.input_width_s, (0.0, 1e5), true, "s")
        .map_err(anyhow::Error::msg)?;
    check_range("--input-start-s", a.input_start_s, (0.0, 1e5), false, "s")
        .map_err(anyhow::Error::msg)?;
    // One reading of the parameter file for the model and the recording's text.
    let model = a.model.loaded()?;
    let heli = model.helicopter()?;
    let cg = heli.params().gear.cg_above_wheels;
    anyhow::ensure!(
        a.altitude_m <= 6000.0,
        "--altitude-m must be at most 6000 m above the ground, got {}",
        rotorsim::io::units::readable(a.altitude_m)
    );
    anyhow::ensure!(
        a.altitude_m.is_finite() && a.altitude_m > cg + 0.5,
        "--altitude-m is the CG height of the trimmed start: it must be above {:.2} m (wheels 0.5 m off the ground); to start on the ground use `fly --start ground`",
        cg + 0.5
    );
    let mut req = TrimRequest::level(a.speed * MPS_PER_KT);
    req.altitude = a.altitude_m;
    let field = a.model.conditions.field_elevation_m(a.altitude_m)?;
    let mut meta = model.recording_meta(
        a.dt,
        "none",
        &format!(
            "level trim at {} kt, {} m above the ground",
            a.speed, a.altitude_m
        ),
        &format!(
            "simulate (autopilot {:?}, input {} on {}, {} %)",
            a.autopilot,
            title(a.input),
            title(a.axis),
            a.amplitude_pct
        ),
        field,
    )?;
    a.turbulence.record(&mut meta);
    let every = meta.set_output_hz(a.output_hz)?;
    check_size(
        a.duration / f64::from(every),
        a.dt,
        &heli,
        "--duration / --dt",
    )?;
    let mut scenario = Scenario::new(None);
    scenario.field_elevation_m = field;
    let mut session = Session::new(heli, scenario, StartCondition::Trim(req))?
        .with_dt(a.dt)?
        .with_test_input(TestInput {
            shape: a.input,
            axis: a.axis,
            amplitude_pct: a.amplitude_pct,
            start_s: a.input_start_s,
            width_s: a.input_width_s,
        });
    let start = *session.start();
    let yaw0 = start.state.euler().2;
    let hold = |speed: f64| Targets {
        forward_speed: Some(speed),
        lateral_speed: Some(0.0),
        heading: Some(yaw0),
        height: Some(a.altitude_m),
        ..Default::default()
    };
    let targets = match a.autopilot {
        AutopilotMode::None => None,
        AutopilotMode::Hover => Some(hold(0.0)),
        AutopilotMode::Hold => Some(hold(a.speed * MPS_PER_KT)),
    };
    if let Some(t) = targets {
        session = session.with_pilot(ScriptedPilot::hold(t, start.reference));
    }
    session = session.with_turbulence(a.turbulence.dryden());
    // Streams first: a bad URL must fail before the recording is reserved.
    let streams = a.streams.attach(&mut session)?;
    let target = RecordingFile::attach(&a.out, a.force, meta, &mut session)?;
    let n = (a.duration / a.dt).round() as u64;
    let started = Instant::now();
    let run = (0..n).try_for_each(|_| {
        let events = session.step()?;
        if !events.is_empty() {
            eprintln!("t = {:.2} s: {events}", session.time());
        }
        anyhow::Ok(())
    });
    target.end_run(&mut session, run)?;
    streams.report();
    let wall = started.elapsed().as_secs_f64();
    rotorsim::outln!(
        "simulated {:.2} s in {n} steps ({} steps/s, real-time factor {:.1}) -> {}",
        n as f64 * a.dt,
        (n as f64 / wall).round(),
        n as f64 * a.dt / wall,
        a.out.display()
    )?;
    Ok(())
}
