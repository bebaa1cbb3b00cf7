//! `rotorsim replay`: re-simulate a recording, verify it bit for bit, render PNG frames.

use std::path::PathBuf;

use rotorsim::render::offscreen::Msaa;
use rotorsim::render::sequence::{FrameWriter, Overlay};
use rotorsim::render::{AdapterChoice, CameraKind, Gpu, Offscreen, scene_of};
use rotorsim::session::Scenario;
use rotorsim::viz::hud::{HudFrame, burn_in, recent_alerts};

use super::mte::read_recording;
use super::{ModelArgs, Progress};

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
    pub camera: CameraKind,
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
    /// Delete the frames of an earlier run in `--out` first (else they are refused).
    #[arg(long)]
    pub force: bool,
    /// Draw the per-component force arrows.
    #[arg(long)]
    pub forces: bool,
    /// Leave the HUD (flight data, controls, MTE timer and tolerance status) out of the frames.
    #[arg(long)]
    pub no_hud: bool,
    /// Anti-aliasing. Off by default: with x4 the software rasteriser takes about 2.3× the
    /// CPU time per frame, and only off reaches 30 frames/s on 2 cores.
    #[arg(long, value_enum, default_value_t = Msaa::Off)]
    pub msaa: Msaa,
    /// GPU adapter: auto, gpu or software (default: ROTORSIM_ADAPTER or auto).
    #[arg(long)]
    pub adapter: Option<AdapterChoice>,
    #[command(flatten)]
    pub model: ModelArgs,
    #[command(flatten)]
    pub streams: rotorsim::motion::stream::StreamOptions,
}

/// Runs the subcommand.
pub fn run(a: &ReplayArgs) -> anyhow::Result<()> {
    rotorsim::io::units::check_range("--fps", a.fps, (0.0, 1000.0), true, "frames/s")
        .map_err(anyhow::Error::msg)?;
    let camera = a.camera;
    let rec = read_recording(&a.run)?;
    let model = a.model.or_recorded(&rec.meta);
    let heli = model.helicopter()?;
    let states = if a.from_states {
        rec.rows.iter().map(|r| r.state).collect()
    } else {
        if let Some(other) = model.other_than_recorded(&a.run, &rec.meta)? {
            anyhow::bail!("{other}: pass the same --config, or --from-states");
        }
        let v = rec
            .verify(&heli)
            .map_err(|e| anyhow::anyhow!("{}: {e}", a.run.display()))?;
        eprintln!(
            "verified: {} steps re-simulate bit for bit",
            v.states.len() - 1
        );
        v.states
    };
    a.streams.replay(&rec, &heli)?.report();
    let scenario = Scenario::new(rec.course()?);
    let course = scenario.course().cloned();
    let alert_events: Vec<(f64, String)> = rec
        .rows
        .iter()
        .flat_map(|r| {
            r.events
                .iter()
                .filter_map(|e| Some((r.state.time, e.alert()?)))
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
    // The frames at t0 + k/fps before t1 (a span of a whole number of frames keeps its
    // count; a partial last interval keeps its frame, which floor() dropped).
    let n = ((t1 - t0) * a.fps - 1e-9).ceil().max(0.0) as usize;
    anyhow::ensure!(
        n > 0,
        "the span {t0}..{t1} s holds no frame at {} fps",
        a.fps
    );
    // The adapter and the frame size first: a run that cannot render must not have deleted
    // the earlier frames (--force) on its way to the error.
    let adapter = AdapterChoice::or_env(a.adapter)?;
    let gpu = Gpu::new(adapter)?;
    let msaa = a.msaa;
    let mut renderer = Offscreen::renderer_with_msaa(&gpu, msaa);
    let mut writer = FrameWriter::new(&gpu, a.width, a.height)?;
    match rotorsim::io::files::prepare_frame_dir(&a.out, a.force)? {
        0 => {}
        n => eprintln!(
            "deleted {n} frames of an earlier run in {}",
            a.out.display()
        ),
    }
    let mut row = 0usize;
    let mut progress = Progress::new("replay");
    for k in 0..n {
        let t = t0 + k as f64 / a.fps;
        while row + 1 < states.len() && states[row + 1].time <= t + 1e-9 {
            row += 1;
        }
        let r = &rec.rows[row];
        let env = scenario.environment(r.wind_ned, r.wheel_brake, r.engines_failed);
        let eval = heli.evaluate(&states[row], &r.inputs.clamped()?, &env);
        let scene = scene_of(
            &heli,
            &states[row],
            &eval,
            course.as_ref(),
            camera,
            a.forces,
            t,
        );
        let overlay = (!a.no_hud).then(|| {
            let mut hud =
                HudFrame::replayed(r, &states[row], &eval, course.as_ref(), score.as_ref())
                    .with_sas(&heli, &states[row]);
            hud.alerts = recent_alerts(&alert_events, t);
            let burn: Overlay = Box::new(move |img: &mut image::RgbaImage| burn_in(img, &hud));
            burn
        });
        writer.push_with_overlay(
            &gpu,
            &mut renderer,
            &scene,
            a.out.join(format!("frame_{k:05}.png")),
            overlay,
        )?;
        progress.update((k + 1) as f64 / n as f64, &format!("{}/{n} frames", k + 1));
    }
    let stats = writer.finish(&gpu)?;
    rotorsim::outln!(
        "rendered {} frames ({}x{}, {} fps of sim time, {:.1} frames/s wall) -> {}",
        stats.frames,
        a.width,
        a.height,
        a.fps,
        stats.frames_per_second(),
        a.out.display()
    )?;
    Ok(())
}
