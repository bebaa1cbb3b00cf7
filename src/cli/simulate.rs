//! `rotorsim simulate`: headless batch flight from trim.

use std::io::Write;
use std::path::PathBuf;
use std::time::Instant;

use anyhow::Context;
use clap::ValueEnum;
use rotorsim::autopilot::{Autopilot, AutopilotGains, Targets};
use rotorsim::dynamics::{Environment, PilotInputs, TrimRequest, trim};
use rotorsim::record::Recorder;
use rotorsim::signals::{Axis, Shape, TestInput};
use rotorsim::units::MPS_PER_KT;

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

/// Test input shapes.
#[derive(Debug, Clone, Copy, PartialEq, Eq, ValueEnum)]
pub enum InputShape {
    /// No input.
    None,
    /// Step.
    Step,
    /// Doublet.
    Doublet,
}

/// Test input axes.
#[derive(Debug, Clone, Copy, PartialEq, Eq, ValueEnum)]
pub enum InputAxis {
    /// Lateral cyclic.
    Lat,
    /// Longitudinal cyclic.
    Lon,
    /// Collective.
    Coll,
    /// Pedals.
    Ped,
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
    /// Starting height of the CG above the ground (m).
    #[arg(long, default_value_t = 300.0)]
    pub altitude_m: f64,
    /// Integration step (s); default 1/256.
    #[arg(long, default_value_t = 1.0 / 256.0)]
    pub dt: f64,
    /// Autopilot.
    #[arg(long, value_enum, default_value_t = AutopilotMode::None)]
    pub autopilot: AutopilotMode,
    /// Test input shape.
    #[arg(long, value_enum, default_value_t = InputShape::None)]
    pub input: InputShape,
    /// Test input axis.
    #[arg(long, value_enum, default_value_t = InputAxis::Lat)]
    pub axis: InputAxis,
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
    #[command(flatten)]
    pub model: ModelArgs,
}

/// Runs the subcommand.
pub fn run(a: &SimulateArgs) -> anyhow::Result<()> {
    anyhow::ensure!(
        a.speed.is_finite() && (0.0..=150.0).contains(&a.speed),
        "--speed must be within 0..150 kt"
    );
    anyhow::ensure!(
        a.duration.is_finite() && a.duration > 0.0 && a.duration <= 1e5,
        "--duration must be within (0, 1e5] s"
    );
    anyhow::ensure!(
        a.dt.is_finite() && a.dt > 0.0 && a.dt <= 0.05,
        "--dt must be within (0, 0.05] s"
    );
    let heli = a.model.helicopter()?;
    let cg = heli.params().gear.cg_above_wheels;
    anyhow::ensure!(
        a.altitude_m.is_finite() && a.altitude_m > cg + 0.5,
        "--altitude-m is the CG height of the trimmed start: it must be above {:.2} m (wheels 0.5 m off the ground); to start on the ground use `fly --start ground`",
        cg + 0.5
    );
    let world = rotorsim::airfield::contact_world(None);
    let env = Environment {
        ground: &world,
        ..Environment::default()
    };
    let mut req = TrimRequest::level(a.speed * MPS_PER_KT);
    req.altitude = a.altitude_m;
    let t = trim(&heli, &req, &env)?;
    let mut meta = a.model.recording_meta(
        a.dt,
        "none",
        format!(
            "level trim at {} kt, {} m above the ground",
            a.speed, a.altitude_m
        ),
        &format!(
            "simulate (autopilot {:?}, input {:?} on {:?}, {} %)",
            a.autopilot, a.input, a.axis, a.amplitude_pct
        ),
    )?;
    meta.extra = a
        .model
        .weight_kg
        .map(|w| vec![("weight_kg".to_string(), w.to_string())])
        .unwrap_or_default();
    let file = std::fs::File::create(&a.out).with_context(|| {
        format!(
            "cannot create {} (check the directory exists and is writable)",
            a.out.display()
        )
    })?;
    let mut rec = Recorder::new(std::io::BufWriter::new(file), &meta, &heli)?;
    let input = TestInput {
        shape: match a.input {
            InputShape::None => Shape::None,
            InputShape::Step => Shape::Step,
            InputShape::Doublet => Shape::Doublet,
        },
        axis: match a.axis {
            InputAxis::Lat => Axis::Lateral,
            InputAxis::Lon => Axis::Longitudinal,
            InputAxis::Coll => Axis::Collective,
            InputAxis::Ped => Axis::Pedal,
        },
        amplitude_pct: a.amplitude_pct,
        start_s: a.input_start_s,
        width_s: a.input_width_s,
    };
    let (_, _, yaw0) = t.state.euler();
    let targets = match a.autopilot {
        AutopilotMode::None => None,
        AutopilotMode::Hover => Some(Targets {
            forward_speed: Some(0.0),
            lateral_speed: Some(0.0),
            heading: Some(yaw0),
            height: Some(a.altitude_m),
            ..Default::default()
        }),
        AutopilotMode::Hold => Some(Targets {
            forward_speed: Some(a.speed * MPS_PER_KT),
            lateral_speed: Some(0.0),
            heading: Some(yaw0),
            height: Some(a.altitude_m),
            ..Default::default()
        }),
    };
    let mut ap = Autopilot::new(AutopilotGains::uh60a(), t.inputs);
    let mut state = t.state;
    let n = (a.duration / a.dt).round() as u64;
    let started = Instant::now();
    let mut steps = 0u64;
    let mut event = String::new();
    for _ in 0..n {
        let mut u = match &targets {
            Some(tg) => ap.update(&state, tg, &t.inputs, a.dt),
            None => t.inputs,
        };
        let mut arr = u.to_array();
        arr[input.axis.index()] += input.value(state.time);
        u = PilotInputs::from_array(arr);
        let step = heli.step(&state, &u, &env, a.dt)?;
        rec.write(&state, &u, &step.at_start, &env, "", &event)?;
        event = step.events.describe();
        state = step.state;
        steps += 1;
        if !event.is_empty() {
            eprintln!("t = {:.2} s: {event}", state.time);
        }
    }
    rec.finish()?
        .flush()
        .with_context(|| format!("writing {}", a.out.display()))?;
    let wall = started.elapsed().as_secs_f64();
    println!(
        "simulated {:.2} s in {steps} steps ({} steps/s, real-time factor {:.1}) -> {}",
        steps as f64 * a.dt,
        (steps as f64 / wall).round(),
        steps as f64 * a.dt / wall,
        a.out.display()
    );
    Ok(())
}
