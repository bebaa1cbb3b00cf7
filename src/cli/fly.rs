//! `rotorsim fly`: the piloted window — winit, the renderer with the HUD overlay, gilrs
//! joysticks and the keyboard, the dynamics on a fixed-step clock, ground contact, recording.

use std::path::PathBuf;
use std::time::Instant;

use anyhow::Context;
use rotorsim::pilot::autopilot::Targets;
use rotorsim::pilot::input::{InputMapping, InputShaper, Keys};
use rotorsim::pilot::joystick::{Joysticks, validate_names};
use rotorsim::record::{RatingScale, RecordingFile, append_rating, prompt_rating};
use rotorsim::render::window::WindowGraphics;
use rotorsim::render::{AdapterChoice, CameraKind, SceneSnapshot, scene_of};
use rotorsim::session::{DEFAULT_DT, Outputs, Scenario, ScriptedPilot, Session, StartCondition};
use rotorsim::viz::hud::{ALERT_S, HudFrame};
use rotorsim::world::course::Course;
use rotorsim::world::turbulence::TurbulenceOptions;
use winit::application::ApplicationHandler;
use winit::event::{ElementState, WindowEvent};
use winit::event_loop::{ActiveEventLoop, EventLoop};
use winit::keyboard::{KeyCode, PhysicalKey};
use winit::window::WindowId;

use super::ModelArgs;

/// The keyboard bindings (shown by `--help` and by H in the window).
pub const BINDINGS: &str = "\
Keys: arrows cyclic (centre-returning) | Z/X pedals | W/S or PgUp/PgDn collective
      T (hold) force-trim release: fly the stick, let go = new neutral | I/K/J/L beep trim
      B wheel brakes | E engine failure (engine 1, both, restored) | P pause
      R reset to start (engines restored) | C camera | F force arrows
      [ / ] time scale slower / faster | H help | Esc quit";

/// Arguments of `rotorsim fly`.
#[derive(Debug, clap::Args)]
#[command(after_help = BINDINGS)]
pub struct FlyArgs {
    /// Course: vertical-remask, accel-decel, hover or none.
    #[arg(long, default_value = "none")]
    pub course: String,
    /// Start: ground (on the wheels, rotor turning, collective down), hover (trimmed at the
    /// course start) or a forward speed in knots (trimmed level flight).
    #[arg(long, default_value = "ground")]
    pub start: StartCondition,
    /// Input mapping file (default: assets/input/default.toml, built in).
    #[arg(long)]
    pub input: Option<PathBuf>,
    /// Record every physics step to this CSV (recording format of `autopilot`/`simulate`).
    #[arg(long)]
    pub record: Option<PathBuf>,
    /// Replace an existing recording (`--record`) or screenshot (`--screenshot`).
    #[arg(long)]
    pub force: bool,
    /// Window width (px).
    #[arg(long, default_value_t = 1280)]
    pub width: u32,
    /// Window height (px).
    #[arg(long, default_value_t = 720)]
    pub height: u32,
    /// Camera: chase, cockpit or ground.
    #[arg(long, default_value = "chase")]
    pub camera: CameraKind,
    /// Fly this many frames with scripted inputs (the hover hold: a takeoff to 3 m from the
    /// ground, or holding the start height) and quit: for smoke tests and the benchmark.
    #[arg(long)]
    pub frames: Option<u64>,
    /// With --frames: write the last frame (scene + HUD) to this PNG.
    #[arg(long)]
    pub screenshot: Option<PathBuf>,
    /// Print frames/s and physics steps/s at the end.
    #[arg(long)]
    pub bench: bool,
    /// Don't wait for vertical sync (measure the frame rate).
    #[arg(long)]
    pub no_vsync: bool,
    /// Simulated seconds per wall second at the start (1/16 .. 4).
    #[arg(long, default_value_t = 1.0)]
    pub time_scale: f64,
    /// GPU adapter: auto, gpu or software (default: ROTORSIM_ADAPTER or auto).
    #[arg(long)]
    pub adapter: Option<AdapterChoice>,
    /// With --record: after the window closes, ask on the terminal for a pilot rating on
    /// this scale and attach it to the recording (as `rotorsim rate` does).
    #[arg(long, value_enum)]
    pub rate: Option<RatingScale>,
    #[command(flatten)]
    pub turbulence: TurbulenceOptions,
    #[command(flatten)]
    pub streams: rotorsim::motion::stream::StreamOptions,
    #[command(flatten)]
    pub model: ModelArgs,
}

/// The session plus what only the piloted window has: input shaping, keys, view toggles and
/// the alerts on screen.
struct Sim {
    session: Session,
    shaper: InputShaper,
    keys: Keys,
    trim_key: bool,
    /// Beep-trim keys held: forward, aft, left, right.
    beep_keys: [bool; 4],
    camera: CameraKind,
    forces: bool,
    help: bool,
    alerts: Vec<(Instant, String)>,
}

impl Sim {
    fn alert(&mut self, text: impl Into<String>) {
        let text = text.into();
        eprintln!("{text}");
        self.alerts.push((Instant::now(), text));
    }

    fn reset(&mut self) {
        if let Err(e) = self.session.reset() {
            self.alert(format!("RESET: {e}"));
        }
        let u = self.session.start().inputs;
        self.shaper = InputShaper::new(self.shaper.mapping().clone(), &u);
        self.alert("RESET TO START");
    }

    /// Physics at its fixed rate for `wall` seconds of wall time; alerts for its events.
    fn advance(&mut self, wall: f64) -> anyhow::Result<()> {
        let report = self.session.advance(wall)?;
        for (t, e) in &report.events {
            if let Some(a) = e.alert() {
                eprintln!("t = {t:.2} s: {a}");
                self.alerts.push((Instant::now(), a));
            }
        }
        if let Some(e) = report.stopped {
            self.alert(format!("MODEL STOPPED: {e} - PRESS R"));
        }
        Ok(())
    }

    fn hud(&self, o: &Outputs<'_>, missing: &[bool; 4]) -> HudFrame {
        let recent = self
            .alerts
            .iter()
            .filter(|(t, _)| t.elapsed().as_secs_f64() < ALERT_S);
        let mut alerts: Vec<String> = recent.map(|(_, a)| a.clone()).collect();
        alerts.extend(self.shaper.mapping().disconnect_alerts(missing));
        let help = self.help.then_some(BINDINGS);
        HudFrame::for_window(o, alerts, self.session.clock(), help)
    }

    fn scene(&self, o: &Outputs<'_>) -> SceneSnapshot {
        let (c, f) = (self.camera, self.forces);
        scene_of(o.model, o.state, &o.eval, o.course, c, f, o.state.time)
    }
}

struct App {
    args: FlyArgs,
    /// The input mapping (the shaper holds the same).
    mapping: InputMapping,
    sim: Sim,
    joysticks: Joysticks,
    gfx: Option<WindowGraphics>,
    last_frame: Option<Instant>,
    started: Option<Instant>,
    frames: u64,
    error: Option<anyhow::Error>,
}

impl App {
    fn init_graphics(&mut self, el: &ActiveEventLoop) -> anyhow::Result<()> {
        let choice = AdapterChoice::or_env(self.args.adapter)?;
        let (w, h, vsync) = (self.args.width, self.args.height, !self.args.no_vsync);
        let g = WindowGraphics::new(el, w, h, choice, vsync)?;
        eprintln!("{}", g.describe());
        self.gfx = Some(g);
        Ok(())
    }

    fn key(&mut self, code: KeyCode, pressed: bool, el: &ActiveEventLoop) {
        let k = &mut self.sim.keys;
        match code {
            KeyCode::ArrowUp => k.forward = pressed,
            KeyCode::ArrowDown => k.aft = pressed,
            KeyCode::ArrowLeft => k.left = pressed,
            KeyCode::ArrowRight => k.right = pressed,
            KeyCode::KeyZ => k.pedal_left = pressed,
            KeyCode::KeyX => k.pedal_right = pressed,
            KeyCode::KeyW | KeyCode::PageUp => k.collective_up = pressed,
            KeyCode::KeyS | KeyCode::PageDown => k.collective_down = pressed,
            KeyCode::KeyT => self.sim.trim_key = pressed,
            KeyCode::KeyI => self.sim.beep_keys[0] = pressed,
            KeyCode::KeyK => self.sim.beep_keys[1] = pressed,
            KeyCode::KeyJ => self.sim.beep_keys[2] = pressed,
            KeyCode::KeyL => self.sim.beep_keys[3] = pressed,
            _ if !pressed => {}
            KeyCode::Escape => el.exit(),
            KeyCode::KeyP => {
                let c = self.sim.session.clock_mut();
                c.set_paused(!c.paused());
            }
            KeyCode::KeyR => self.sim.reset(),
            KeyCode::KeyC => self.sim.camera = self.sim.camera.next(),
            KeyCode::KeyF => self.sim.forces = !self.sim.forces,
            KeyCode::KeyH | KeyCode::F1 => self.sim.help = !self.sim.help,
            KeyCode::KeyE => {
                let words = self.sim.session.cycle_engine_failure();
                self.sim.alert(words);
            }
            KeyCode::KeyB => {
                let on = !self.sim.session.wheel_brake();
                self.sim.session.set_wheel_brake(on);
                self.sim
                    .alert(format!("WHEEL BRAKES {}", if on { "ON" } else { "OFF" }));
            }
            KeyCode::BracketLeft | KeyCode::BracketRight => {
                let c = self.sim.session.clock_mut();
                let f = if code == KeyCode::BracketLeft {
                    0.5
                } else {
                    2.0
                };
                c.set_time_scale(c.time_scale() * f);
            }
            _ => {}
        }
    }

    fn frame(&mut self, el: &ActiveEventLoop) -> anyhow::Result<()> {
        let now = Instant::now();
        let wall = self.last_frame.map_or(0.0, |t| (now - t).as_secs_f64());
        self.last_frame = Some(now);
        self.started.get_or_insert(now);
        // Devices and buttons.
        let (msgs, pressed) = self.joysticks.poll();
        for m in msgs {
            self.sim.alert(m.to_uppercase());
        }
        let mapping = &self.mapping;
        let b = &mapping.buttons;
        if Joysticks::was_pressed(b.reset.as_ref(), &pressed) {
            self.sim.reset();
        }
        if Joysticks::was_pressed(b.pause.as_ref(), &pressed) {
            let c = self.sim.session.clock_mut();
            c.set_paused(!c.paused());
        }
        if Joysticks::was_pressed(b.camera.as_ref(), &pressed) {
            self.sim.camera = self.sim.camera.next();
        }
        let readings = self.joysticks.readings(mapping);
        let k = self.sim.beep_keys;
        let held = |btn: Option<&rotorsim::pilot::input::ButtonMapping>, key: bool| {
            f64::from(u8::from(key || self.joysticks.held(btn)))
        };
        let beep = [
            held(b.beep_forward.as_ref(), k[0]) - held(b.beep_aft.as_ref(), k[1]),
            held(b.beep_right.as_ref(), k[3]) - held(b.beep_left.as_ref(), k[2]),
        ];
        let trim = self.sim.trim_key || self.joysticks.held(b.trim_release.as_ref());
        let keys = self.sim.keys;
        self.sim.shaper.keyboard.update(&keys, wall.min(0.1));
        let (u, missing) = self.sim.shaper.update(readings, trim, beep, wall.min(0.1));
        self.sim.session.set_inputs(u);
        // Physics at its fixed rate, however long the frame took.
        self.sim.advance(wall)?;
        // Draw.
        let o = self.sim.session.outputs();
        let hud = self.sim.hud(&o, &missing);
        let scene = self.sim.scene(&o);
        let Some(g) = self.gfx.as_mut() else {
            return Ok(());
        };
        if !g.present(&scene, &hud)? {
            return Ok(());
        }
        self.frames += 1;
        if self.args.frames.is_some_and(|n| self.frames >= n) {
            if let Some(path) = &self.args.screenshot {
                g.screenshot(path, &scene, &hud)?;
                eprintln!("screenshot -> {}", path.display());
            }
            el.exit();
        }
        Ok(())
    }
}

impl ApplicationHandler for App {
    fn resumed(&mut self, el: &ActiveEventLoop) {
        if self.gfx.is_none()
            && let Err(e) = self.init_graphics(el)
        {
            self.error = Some(e);
            el.exit();
        }
    }

    fn window_event(&mut self, el: &ActiveEventLoop, _id: WindowId, event: WindowEvent) {
        match event {
            WindowEvent::CloseRequested => el.exit(),
            WindowEvent::Resized(size) => {
                if let Some(g) = self.gfx.as_mut() {
                    g.resize(size.width, size.height);
                }
            }
            WindowEvent::KeyboardInput { event, .. } => {
                if let PhysicalKey::Code(code) = event.physical_key {
                    self.key(code, event.state == ElementState::Pressed, el);
                }
            }
            WindowEvent::RedrawRequested => {
                if let Err(e) = self.frame(el) {
                    self.error = Some(e);
                    el.exit();
                }
            }
            _ => {}
        }
    }

    fn about_to_wait(&mut self, _el: &ActiveEventLoop) {
        if let Some(g) = &self.gfx {
            g.window.request_redraw();
        }
    }
}

/// Runs the subcommand.
pub fn run(a: FlyArgs) -> anyhow::Result<()> {
    anyhow::ensure!(
        (64..=7680).contains(&a.width) && (64..=4320).contains(&a.height),
        "--width/--height must be 64..7680 x 64..4320 px"
    );
    anyhow::ensure!(
        a.screenshot.is_none() || a.frames.is_some(),
        "--screenshot needs --frames N (the screenshot is the last of N scripted frames)"
    );
    rotorsim::io::units::check_range(
        "--time-scale",
        a.time_scale,
        rotorsim::session::clock::TIME_SCALE_RANGE,
        false,
        "simulated seconds per wall second",
    )
    .map_err(anyhow::Error::msg)?;
    anyhow::ensure!(
        a.rate.is_none() || a.record.is_some(),
        "--rate attaches the rating to the recording: it needs --record FILE"
    );
    let mapping = match &a.input {
        Some(p) => {
            let m = InputMapping::load(p)?;
            validate_names(&m, &p.display().to_string())?;
            m
        }
        None => InputMapping::builtin(),
    };
    // One reading of the parameter file for the model and the recording's text.
    let model = a.model.loaded()?;
    let heli = model.helicopter()?;
    let course = match a.course.as_str() {
        "none" => None,
        name => Some(Course::builtin(name)?),
    };
    let mut scenario = Scenario::new(course);
    scenario.field_elevation_m = a.model.conditions.field_elevation_m(0.0)?;
    let mut session = Session::new(heli, scenario, a.start.clone())?;
    if a.frames.is_some() {
        // Scripted pilot: lift off to and hold a 3 m hover over the start point.
        let cg = session.model().params().gear.cg_above_wheels;
        let t = Targets::hover_over(&session.start().state, cg + 3.0);
        let reference = session.start().reference;
        session = session.with_pilot(ScriptedPilot::hold(t, reference));
    }
    session = session.with_turbulence(a.turbulence.dryden());
    session.clock_mut().set_time_scale(a.time_scale);
    // Refuse an existing recording or screenshot before the window (a screenshot over a
    // recording would destroy it); open the recording only once the window can be.
    let check = |p: &PathBuf| rotorsim::io::files::Output::check(p, a.force);
    a.record.as_ref().map(check).transpose()?;
    a.screenshot.as_ref().map(check).transpose()?;
    if let (Some(r), Some(s)) = (&a.record, &a.screenshot) {
        // The same file by another spelling (`run.csv`, `./run.csv`) too: the folders as the
        // OS resolves them, and the names.
        let place = |p: &PathBuf| {
            let dir = p
                .parent()
                .filter(|d| !d.as_os_str().is_empty())
                .unwrap_or(std::path::Path::new("."));
            (
                dir.canonicalize().unwrap_or_else(|_| dir.to_path_buf()),
                p.file_name().map(|n| n.to_owned()),
            )
        };
        anyhow::ensure!(
            place(r) != place(s),
            "--record {} and --screenshot {} are the same file: choose two files",
            r.display(),
            s.display()
        );
    }
    let event_loop = EventLoop::new().map_err(|e| {
        anyhow::anyhow!(
            "cannot open a window ({e}): no display? Run it under a virtual display \
             (`xvfb-run -a rotorsim fly ...`), or render off-screen with `rotorsim render` / `rotorsim replay`"
        )
    })?;
    // Streams first: a bad URL must fail before the recording is reserved.
    let streams = a.streams.attach(&mut session)?;
    let mut target = None;
    if let Some(p) = &a.record {
        let start = format!("fly --start {}", a.start);
        let field = session.scenario().field_elevation_m;
        let mut meta = model.recording_meta(DEFAULT_DT, "none", &start, "fly", field)?;
        a.turbulence.record(&mut meta);
        target = Some(RecordingFile::attach(p, a.force, meta, &mut session)?);
    }
    let (joysticks, joy_msg) = Joysticks::open();
    let shaper = InputShaper::new(mapping, &session.start().inputs);
    let mut sim = Sim {
        session,
        shaper,
        keys: Keys::default(),
        trim_key: false,
        beep_keys: [false; 4],
        camera: a.camera,
        forces: false,
        help: false,
        alerts: Vec::new(),
    };
    for m in joy_msg
        .into_iter()
        .chain(joysticks.startup_messages(sim.shaper.mapping()))
    {
        sim.alert(m);
    }
    let mut app = App {
        mapping: sim.shaper.mapping().clone(),
        args: a,
        sim,
        joysticks,
        gfx: None,
        last_frame: None,
        started: None,
        frames: 0,
        error: None,
    };
    let run = event_loop.run_app(&mut app);
    // Whatever happened, keep the recorded data.
    let finished = app.sim.session.finish().context("flushing the recording");
    if let Some(t) = target {
        eprintln!("recording -> {}", t.commit()?.display());
    }
    streams.report();
    finished?;
    if let Some(e) = app.error {
        return Err(e);
    }
    if let (Some(scale), Some(p)) = (app.args.rate, &app.args.record) {
        let stdin = std::io::stdin();
        if let Some((v, comment)) = prompt_rating(scale, &mut stdin.lock(), &mut std::io::stderr())?
        {
            append_rating(p, scale, v, &comment)?;
            rotorsim::outln!("rated {}: {} {v}", p.display(), scale.as_str())?;
        }
    }
    run.context("the window's event loop failed")?;
    if app.args.bench
        && let Some(t0) = app.started
    {
        let wall = t0.elapsed().as_secs_f64();
        let summary = app
            .sim
            .session
            .clock()
            .bench_summary(app.frames as u64, wall);
        rotorsim::outln!("{summary}")?;
    }
    Ok(())
}
