//! `rotorsim replay`: re-simulate a recording, verify it bit for bit, render PNG frames.

use std::path::PathBuf;
use std::str::FromStr;

use anyhow::Context;
use clap::ValueEnum;
use rotorsim::course::Course;
use rotorsim::dynamics::{ContactWorld, Environment, Helicopter, State};
use rotorsim::hud::{HudFrame, MteStatus, draw};
use rotorsim::plot::Canvas;
use rotorsim::record::{Recording, config_hash};
use rotorsim::render::offscreen::Msaa;
use rotorsim::render::sequence::{FrameWriter, Overlay};
use rotorsim::render::{AdapterChoice, CameraKind, Gpu, Offscreen, SceneSnapshot, helicopter_pose};
use rotorsim::scoring::{Sample, Score};

use super::ModelArgs;
use super::mte::read_recording;

/// Anti-aliasing choice for replays.
#[derive(Debug, Clone, Copy, PartialEq, Eq, ValueEnum)]
pub enum MsaaArg {
    /// No MSAA: fastest on the software adapter (≥ 30 frames/s at 640×480).
    Off,
    /// 4× MSAA: smoother edges, about half the speed on the software adapter.
    X4,
}

/// Arguments of `rotorsim replay`.
#[derive(Debug, clap::Args)]
pub struct ReplayArgs {
    /// The recording (from `autopilot`, `simulate` or `fly`).
    pub run: PathBuf,
    /// Output directory for `frame_00000.png`, ... (created if missing).
    #[arg(long)]
    pub out: PathBuf,
    /// Frames per second of simulated time.
    #[arg(long, default_value_t = 30.0)]
    pub fps: f64,
    /// Camera: chase, cockpit or ground.
    #[arg(long, default_value = "chase")]
    pub camera: String,
    /// Frame width (px).
    #[arg(long, default_value_t = 640)]
    pub width: u32,
    /// Frame height (px).
    #[arg(long, default_value_t = 480)]
    pub height: u32,
    /// First frame time (s); default: the first recorded time.
    #[arg(long)]
    pub start: Option<f64>,
    /// Last frame time (s, exclusive); default: the last recorded time.
    #[arg(long)]
    pub end: Option<f64>,
    /// Render the recorded states as they are, without re-simulating and verifying.
    #[arg(long)]
    pub from_states: bool,
    /// Draw the per-component force arrows.
    #[arg(long)]
    pub forces: bool,
    /// Leave the HUD (flight data, controls, MTE timer and tolerance status) out of the frames.
    #[arg(long)]
    pub no_hud: bool,
    /// Anti-aliasing.
    #[arg(long, value_enum, default_value_t = MsaaArg::Off)]
    pub msaa: MsaaArg,
    /// GPU adapter: auto, gpu or software (default: ROTORSIM_ADAPTER or auto).
    #[arg(long)]
    pub adapter: Option<String>,
    #[command(flatten)]
    pub model: ModelArgs,
}

fn bits(s: &State) -> Vec<u64> {
    s.to_vector()
        .iter()
        .chain([s.lambda0_main, s.lambda0_tail, s.time].iter())
        .map(|v| v.to_bits())
        .collect()
}

const FIELD_NAMES: [&str; 21] = [
    "north_m",
    "east_m",
    "down_m",
    "u_m_s",
    "v_m_s",
    "w_m_s",
    "qw",
    "qx",
    "qy",
    "qz",
    "p_rad_s",
    "q_rad_s",
    "r_rad_s",
    "theta0_rad",
    "theta1s_rad",
    "theta1c_rad",
    "theta0t_rad",
    "pitch_bias_pct",
    "lambda0_main",
    "lambda0_tail",
    "time_s",
];

/// The solid airfield a recording was flown in: its course's (none: the bare airfield).
pub fn world_of(rec: &Recording) -> ContactWorld {
    let course = Course::builtin(&rec.meta.course).ok();
    rotorsim::airfield::contact_world(course.as_ref())
}

/// Re-simulates `rec` from its first state with its inputs and wind; returns the states, or
/// the first divergence.
pub fn resimulate(heli: &Helicopter, rec: &Recording) -> anyhow::Result<Vec<State>> {
    let dt = rec.meta.dt_s;
    let world = world_of(rec);
    let mut states = Vec::with_capacity(rec.rows.len());
    let mut s = rec.rows[0].state;
    states.push(s);
    for (k, pair) in rec.rows.windows(2).enumerate() {
        let env = Environment {
            ground: &world,
            wind_ned: pair[0].wind_ned,
            field_elevation: 0.0,
            wheel_brake: pair[0].wheel_brake,
        };
        s = heli
            .step(&s, &pair[0].inputs, &env, dt)
            .with_context(|| format!("re-simulating step {k}"))?
            .state;
        let (a, b) = (bits(&s), bits(&pair[1].state));
        if let Some(i) = (0..a.len()).find(|&i| a[i] != b[i]) {
            anyhow::bail!(
                "replay diverges from the recording at t = {} s (row {}): {} recorded {} but re-simulated {}; \
                 the model, its parameters or rotorsim's version differ from the run's (use --from-states to render the recorded states)",
                pair[1].state.time,
                k + 2,
                FIELD_NAMES[i],
                f64::from_bits(b[i]),
                f64::from_bits(a[i])
            );
        }
        states.push(s);
    }
    Ok(states)
}

/// The HUD for one frame: flight data, controls and, with a scored course, the MTE timer and
/// the live status of each plus/minus criterion that applies at `t`.
fn hud_frame(
    row: &rotorsim::record::Row,
    state: &State,
    eval: &rotorsim::dynamics::Evaluation,
    course: Option<&Course>,
    score: Option<&Score>,
    alerts: &[String],
) -> HudFrame {
    let mut hud = HudFrame::flight(state, eval, row.wheel_height_m, &row.inputs);
    let sample = Sample::from_state(state, row.wheel_height_m);
    hud.mte = course.map(|c| {
        MteStatus::live(
            c,
            &row.phase,
            score.map(|s| s.start_s).filter(|t0| sample.time_s >= *t0),
            score.and_then(|s| s.end_s),
            &sample,
        )
    });
    hud.alerts = alerts.to_vec();
    hud
}

/// How long a hard landing or rotor strike stays on the HUD (s).
const ALERT_S: f64 = 3.0;

/// HUD text of a recorded event cell (`hard_landing:4.87;rotor_strike`), alerts only.
pub fn event_alerts(event: &str) -> Vec<String> {
    event
        .split(';')
        .filter_map(|e| {
            if let Some(v) = e.strip_prefix("hard_landing:") {
                Some(format!("HARD LANDING {v} M/S"))
            } else if e == "rotor_strike" {
                Some("ROTOR STRIKE".to_string())
            } else {
                None
            }
        })
        .collect()
}

/// The alerts raised in the last [`ALERT_S`] before `t`.
fn recent_alerts(events: &[(f64, String)], t: f64) -> Vec<String> {
    events
        .iter()
        .filter(|(at, _)| *at <= t + 1e-9 && t - at < ALERT_S)
        .map(|(_, a)| a.clone())
        .collect()
}

/// Draws `hud` over a read-back frame.
fn burn_in(hud: HudFrame) -> Overlay {
    Box::new(move |img: &mut image::RgbaImage| {
        let (w, h) = img.dimensions();
        let mut c = Canvas {
            width: w,
            height: h,
            pixels: std::mem::take(img).into_raw(),
        };
        draw(&mut c, &hud);
        // `draw` keeps the canvas size, so the buffer always fits.
        if let Some(out) = image::RgbaImage::from_raw(w, h, c.pixels) {
            *img = out;
        }
    })
}

/// Runs the subcommand.
pub fn run(a: &ReplayArgs) -> anyhow::Result<()> {
    anyhow::ensure!(
        a.fps.is_finite() && a.fps > 0.0 && a.fps <= 1000.0,
        "--fps must be within (0, 1000]"
    );
    let camera = CameraKind::from_str(&a.camera)?;
    let rec = read_recording(&a.run)?;
    let heli = a.model.helicopter()?;
    let states = if a.from_states {
        rec.rows.iter().map(|r| r.state).collect()
    } else {
        let (_, text) = a.model.config_source()?;
        let hash = config_hash(&text);
        anyhow::ensure!(
            rec.meta.model_config_hash.is_empty() || rec.meta.model_config_hash == hash,
            "{} was recorded with model config {} ({}), this model is {hash}: pass the same --config, or --from-states",
            a.run.display(),
            rec.meta.model_config_hash,
            rec.meta.model_config
        );
        let s = resimulate(&heli, &rec)?;
        eprintln!("verified: {} steps re-simulate bit for bit", s.len() - 1);
        s
    };
    let course = Course::builtin(&rec.meta.course).ok();
    let world = world_of(&rec);
    let alert_events: Vec<(f64, String)> = rec
        .rows
        .iter()
        .flat_map(|r| {
            event_alerts(&r.event)
                .into_iter()
                .map(move |a| (r.state.time, a))
        })
        .collect();
    let samples = rec.samples();
    let score = course
        .as_ref()
        .and_then(|c| rotorsim::scoring::score(c, &samples).ok());
    let (first, last) = (
        rec.rows[0].state.time,
        rec.rows[rec.rows.len() - 1].state.time,
    );
    let t0 = a.start.unwrap_or(first).max(first);
    let t1 = a.end.unwrap_or(last).min(last);
    anyhow::ensure!(
        t1 > t0,
        "nothing to render: --start {t0} s is not before --end {t1} s (the run spans {first}..{last} s)"
    );
    let n = ((t1 - t0) * a.fps + 1e-9).floor() as usize;
    anyhow::ensure!(
        n > 0,
        "the span {t0}..{t1} s holds no frame at {} fps",
        a.fps
    );
    std::fs::create_dir_all(&a.out)
        .with_context(|| format!("cannot create {}", a.out.display()))?;
    let adapter = match &a.adapter {
        Some(s) => AdapterChoice::from_str(s)?,
        None => AdapterChoice::Auto.resolve_env()?,
    };
    let gpu = Gpu::new(adapter)?;
    let msaa = match a.msaa {
        MsaaArg::Off => Msaa::Off,
        MsaaArg::X4 => Msaa::X4,
    };
    let mut renderer = Offscreen::renderer_with_msaa(&gpu, msaa);
    let mut writer = FrameWriter::new(&gpu, a.width, a.height)?;
    let mut row = 0usize;
    let mut shown = 0usize;
    for k in 0..n {
        let t = t0 + k as f64 / a.fps;
        while row + 1 < states.len() && states[row + 1].time <= t + 1e-9 {
            row += 1;
        }
        let r = &rec.rows[row];
        let env = Environment {
            ground: &world,
            wind_ned: r.wind_ned,
            field_elevation: 0.0,
            wheel_brake: r.wheel_brake,
        };
        let eval = heli.evaluate(&states[row], &r.inputs.clamped()?, &env);
        let mut scene = SceneSnapshot::new(helicopter_pose(&heli, &states[row], &eval));
        scene.course = course.clone();
        scene.camera = camera;
        scene.show_forces = a.forces;
        scene.time_s = t;
        let overlay = (!a.no_hud).then(|| {
            burn_in(hud_frame(
                r,
                &states[row],
                &eval,
                course.as_ref(),
                score.as_ref(),
                &recent_alerts(&alert_events, t),
            ))
        });
        writer.push_with_overlay(
            &gpu,
            &mut renderer,
            &scene,
            a.out.join(format!("frame_{k:05}.png")),
            overlay,
        )?;
        let pct = (k + 1) * 100 / n;
        if pct >= shown + 5 || k + 1 == n {
            shown = pct;
            let bar = "#".repeat(pct / 5);
            eprint!("\r[{bar:<20}] {:>3}% {}/{n} frames", pct, k + 1);
        }
    }
    let stats = writer.finish(&gpu)?;
    eprintln!();
    println!(
        "rendered {} frames ({}x{}, {} fps of sim time, {:.1} frames/s wall) -> {}",
        stats.frames,
        a.width,
        a.height,
        a.fps,
        stats.frames_per_second(),
        a.out.display()
    );
    Ok(())
}
