//! `rotorsim fly`: the piloted window — winit, the renderer with the HUD overlay, gilrs
//! joysticks and the keyboard, the dynamics on a fixed-step clock, ground contact, recording.

use std::path::PathBuf;
use std::str::FromStr;
use std::sync::Arc;
use std::time::Instant;

use anyhow::Context;
use rotorsim::clock::FixedStepClock;
use rotorsim::course::Course;
use rotorsim::dynamics::{
    ContactWorld, Environment, Evaluation, Helicopter, PilotInputs, State, TrimRequest, trim,
};
use rotorsim::hud::{HudFrame, MteStatus};
use rotorsim::input::{InputMapping, InputShaper, Keys};
use rotorsim::plot::Canvas;
use rotorsim::record::Recorder;
use rotorsim::render::overlay::HudOverlay;
use rotorsim::render::{
    AdapterChoice, CameraKind, Gpu, Offscreen, Renderer, SceneSnapshot, helicopter_pose,
};
use rotorsim::scoring::{LiveDetector, Sample};
use winit::application::ApplicationHandler;
use winit::event::{ElementState, WindowEvent};
use winit::event_loop::{ActiveEventLoop, EventLoop};
use winit::keyboard::{KeyCode, PhysicalKey};
use winit::window::{Window, WindowId};

use super::ModelArgs;
use super::joystick::Joysticks;

/// The keyboard bindings (shown by `--help` and by H in the window).
pub const BINDINGS: &str = "\
Keys: arrows cyclic (centre-returning) | Z/X pedals | W/S or PgUp/PgDn collective
      T (hold) force-trim release: fly the stick, let go = new neutral | I/K/J/L beep trim
      B wheel brakes | P pause | R reset to start | C camera | F force arrows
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
    pub start: String,
    /// Input mapping file (default: assets/input/default.toml, built in).
    #[arg(long)]
    pub input: Option<PathBuf>,
    /// Record every physics step to this CSV (recording format of `autopilot`/`simulate`).
    #[arg(long)]
    pub record: Option<PathBuf>,
    /// Window width (px).
    #[arg(long, default_value_t = 1280)]
    pub width: u32,
    /// Window height (px).
    #[arg(long, default_value_t = 720)]
    pub height: u32,
    /// Camera: chase, cockpit or ground.
    #[arg(long, default_value = "chase")]
    pub camera: String,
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
    pub adapter: Option<String>,
    /// With --record: after the window closes, ask on the terminal for a pilot rating on
    /// this scale and attach it to the recording (as `rotorsim rate` does).
    #[arg(long, value_enum)]
    pub rate: Option<super::mte::Scale>,
    #[command(flatten)]
    pub model: ModelArgs,
}

/// Asks for a rating on the terminal and appends it to the recording.
fn ask_rating(scale: super::mte::Scale, run: &std::path::Path) -> anyhow::Result<()> {
    use std::io::BufRead;
    let name = match scale {
        super::mte::Scale::Iai => "IAI pilot rating (1-10)",
        super::mte::Scale::CooperHarper => "Cooper-Harper rating (1-10)",
    };
    let stdin = std::io::stdin();
    let mut lines = stdin.lock().lines();
    let value = loop {
        eprint!("{name}, Enter to skip: ");
        let Some(line) = lines.next().transpose()? else {
            return Ok(());
        };
        let line = line.trim();
        if line.is_empty() {
            return Ok(());
        }
        match line.parse::<u8>() {
            Ok(v) if (1..=10).contains(&v) => break v,
            _ => eprintln!("'{line}' is not a whole number from 1 to 10"),
        }
    };
    eprint!("comment (one line): ");
    let comment = lines.next().transpose()?.unwrap_or_default();
    super::mte::run_rate(&super::mte::RateArgs {
        run: run.to_path_buf(),
        scale,
        value,
        comment,
    })
}

/// Physics step (s).
const DT: f64 = 1.0 / 256.0;
/// Most simulated time one frame may catch up (s).
const MAX_CATCH_UP_S: f64 = 0.25;
/// How long an alert stays on the HUD (wall s).
const ALERT_S: f64 = 4.0;

/// The start condition.
fn start_state(
    heli: &Helicopter,
    course: Option<&Course>,
    start: &str,
    env: &Environment<'_>,
) -> anyhow::Result<(State, PilotInputs, PilotInputs)> {
    let (point, heading, wheel_h) = match course {
        Some(c) => (
            c.start.ground_ned_m,
            c.start.heading_deg.to_radians(),
            c.start.wheel_height_m,
        ),
        None => ([0.0, 0.0], 0.0, 3.0),
    };
    let cg = heli.params().gear.cg_above_wheels;
    // The hover trim near the ground: the autopilot's reference and the ground start's stick.
    let mut req = TrimRequest::level(0.0);
    req.altitude = cg + wheel_h;
    let hover = trim(heli, &req, env)?;
    match start {
        "ground" => {
            let mut u = hover.inputs;
            u.collective_pct = 0.0;
            let s = heli.on_ground(point, 0.0, heading, &u);
            Ok((s, u, hover.inputs))
        }
        "hover" => {
            let t = rotorsim::guidance::trim_at_point(heli, 0.0, point, wheel_h, heading, env)?;
            Ok((t.state, t.inputs, t.inputs))
        }
        kt => {
            let v: f64 = kt.parse().map_err(|_| {
                anyhow::anyhow!("--start must be ground, hover or a speed in knots, got '{kt}'")
            })?;
            anyhow::ensure!(
                v.is_finite() && (0.0..=150.0).contains(&v),
                "--start {v}: the speed must be 0..150 kt"
            );
            let t = rotorsim::guidance::trim_at_point(
                heli,
                v * rotorsim::units::MPS_PER_KT,
                point,
                30.0,
                heading,
                env,
            )?;
            Ok((t.state, t.inputs, t.inputs))
        }
    }
}

/// Everything the loop owns besides the window.
struct Sim {
    heli: Helicopter,
    world: ContactWorld,
    course: Option<Course>,
    start: State,
    start_inputs: PilotInputs,
    hover_inputs: PilotInputs,
    state: State,
    inputs: PilotInputs,
    eval: Evaluation,
    clock: FixedStepClock,
    shaper: InputShaper,
    keys: Keys,
    trim_key: bool,
    /// Beep-trim keys held: forward, aft, left, right.
    beep_keys: [bool; 4],
    brake: bool,
    camera: CameraKind,
    forces: bool,
    help: bool,
    alerts: Vec<(Instant, String)>,
    recorder: Option<Recorder<std::io::BufWriter<std::fs::File>>>,
    event: String,
    live: LiveDetector,
    scripted: Option<rotorsim::autopilot::Autopilot>,
    diverged: bool,
}

impl Sim {
    fn alert(&mut self, text: impl Into<String>) {
        let text = text.into();
        eprintln!("{text}");
        self.alerts.push((Instant::now(), text));
    }

    fn reset(&mut self) {
        self.state = self.start;
        self.inputs = self.start_inputs;
        self.shaper = InputShaper::new(self.shaper.mapping().clone(), &self.start_inputs);
        self.clock.reset();
        self.live = LiveDetector::default();
        self.diverged = false;
        self.alert("RESET TO START");
    }

    /// Runs `n` physics steps with the current inputs, recording each.
    fn steps(&mut self, n: usize) -> anyhow::Result<()> {
        let cg = self.heli.params().gear.cg_above_wheels;
        for _ in 0..n {
            if let Some(ap) = self.scripted.as_mut() {
                // Scripted pilot: lift off to and hold a 3 m hover over the start point.
                let t = rotorsim::autopilot::Targets {
                    forward_speed: Some(0.0),
                    lateral_speed: Some(0.0),
                    heading: Some(self.start.euler().2),
                    height: Some(self.start.altitude().max(cg + 3.0)),
                    ..Default::default()
                };
                self.inputs = ap.update(&self.state, &t, &self.hover_inputs, DT);
            }
            let env = Environment {
                ground: &self.world,
                wheel_brake: self.brake,
                ..Environment::default()
            };
            let out = match self.heli.step(&self.state, &self.inputs, &env, DT) {
                Ok(o) => o,
                Err(e) => {
                    if !self.diverged {
                        self.diverged = true;
                        let text = format!("MODEL STOPPED: {e} - PRESS R");
                        eprintln!("{text}");
                        self.alerts.push((Instant::now(), text));
                    }
                    return Ok(());
                }
            };
            let phase = self.phase();
            if let Some(r) = self.recorder.as_mut() {
                r.write(
                    &self.state,
                    &self.inputs,
                    &out.at_start,
                    &env,
                    phase,
                    &self.event,
                )
                .context("writing the recording")?;
            }
            self.event = out.events.describe();
            let mut alerts = Vec::new();
            if out.events.hard_landing {
                let v = out.events.touchdown_sink_rate.unwrap_or(0.0);
                alerts.push(format!("HARD LANDING {v:.1} M/S"));
            }
            if out.events.rotor_strike {
                alerts.push("ROTOR STRIKE".to_string());
            }
            for a in alerts {
                eprintln!("t = {:.2} s: {a}", self.state.time);
                self.alerts.push((Instant::now(), a));
            }
            self.eval = out.at_start;
            self.state = out.state;
            if let Some(d) = self.course.as_ref().and_then(|c| c.detection.as_ref()) {
                let wheels = self.state.altitude() - cg;
                self.live
                    .update(d, &Sample::from_state(&self.state, wheels));
            }
        }
        Ok(())
    }

    /// MTE phase for the recording and the HUD.
    fn phase(&self) -> &'static str {
        match (self.course.is_some(), self.live.start_s, self.live.end_s) {
            (false, _, _) => "",
            (true, _, Some(_)) => "stabilised",
            (true, Some(_), None) => "manoeuvre",
            (true, None, None) => "start",
        }
    }

    fn hud(&self, missing: &[bool; 4]) -> HudFrame {
        let s = &self.state;
        let wheels = s.altitude() - self.heli.params().gear.cg_above_wheels;
        let mut hud = HudFrame::flight(s, &self.eval, wheels, &self.inputs);
        let sample = Sample::from_state(s, wheels);
        hud.mte = self
            .course
            .as_ref()
            .map(|c| MteStatus::live(c, self.phase(), self.live.start_s, self.live.end_s, &sample));
        let mut alerts: Vec<String> = self
            .alerts
            .iter()
            .filter(|(t, _)| t.elapsed().as_secs_f64() < ALERT_S)
            .map(|(_, a)| a.clone())
            .collect();
        for (i, m) in missing.iter().enumerate() {
            if *m {
                alerts.push(format!(
                    "{} DEVICE DISCONNECTED - {}",
                    rotorsim::input::CONTROLS[i]
                        .to_uppercase()
                        .replace('_', " "),
                    match self.shaper.mapping().on_disconnect {
                        rotorsim::input::OnDisconnect::Hold => "HOLDING",
                        rotorsim::input::OnDisconnect::Centre => "CENTRED",
                    }
                ));
            }
        }
        if self.clock.paused() {
            alerts.push("PAUSED (P)".into());
        }
        if self.clock.time_scale() != 1.0 {
            alerts.push(format!("TIME x{:.3}", self.clock.time_scale()));
        }
        if self.brake && self.eval.gear.wheels.iter().any(|w| w.normal_force > 0.0) {
            alerts.push("BRAKES".into());
        }
        hud.alerts = alerts;
        if self.help {
            hud.help = BINDINGS.lines().map(str::to_string).collect();
        }
        hud
    }

    fn scene(&self) -> SceneSnapshot {
        let mut scene = SceneSnapshot::new(helicopter_pose(&self.heli, &self.state, &self.eval));
        scene.course = self.course.clone();
        scene.camera = self.camera;
        scene.show_forces = self.forces;
        scene.time_s = self.state.time;
        scene
    }
}

/// Window, surface and GPU state, created when the event loop resumes.
struct Graphics {
    window: Arc<Window>,
    surface: wgpu::Surface<'static>,
    config: wgpu::SurfaceConfiguration,
    gpu: Gpu,
    renderer: Renderer,
    overlay: HudOverlay,
    canvas: Canvas,
}

struct App {
    args: FlyArgs,
    /// The input mapping (the shaper holds the same).
    mapping: InputMapping,
    sim: Sim,
    joysticks: Joysticks,
    gfx: Option<Graphics>,
    last_frame: Option<Instant>,
    started: Option<Instant>,
    frames: u64,
    error: Option<anyhow::Error>,
}

fn next_camera(c: CameraKind) -> CameraKind {
    match c {
        CameraKind::Chase => CameraKind::Cockpit,
        CameraKind::Cockpit => CameraKind::Ground,
        CameraKind::Ground => CameraKind::Chase,
    }
}

impl App {
    fn init_graphics(&mut self, el: &ActiveEventLoop) -> anyhow::Result<()> {
        let attrs = Window::default_attributes()
            .with_title("rotorsim - UH-60A")
            .with_inner_size(winit::dpi::PhysicalSize::new(
                self.args.width,
                self.args.height,
            ));
        let window = Arc::new(el.create_window(attrs).context("creating the window")?);
        let instance =
            wgpu::Instance::new(wgpu::InstanceDescriptor::new_with_display_handle_from_env(
                Box::new(el.owned_display_handle()),
            ));
        let surface = instance
            .create_surface(window.clone())
            .context("creating the window's drawing surface")?;
        let choice = match &self.args.adapter {
            Some(s) => AdapterChoice::from_str(s)?,
            None => AdapterChoice::Auto.resolve_env()?,
        };
        let gpu = Gpu::with_instance(choice, instance, Some(&surface))?;
        let caps = surface.get_capabilities(&gpu.adapter);
        let format = caps
            .formats
            .iter()
            .copied()
            .find(wgpu::TextureFormat::is_srgb)
            .or_else(|| caps.formats.first().copied())
            .context("the surface offers no colour format")?;
        let size = window.inner_size();
        let config = wgpu::SurfaceConfiguration {
            usage: wgpu::TextureUsages::RENDER_ATTACHMENT,
            format,
            width: size.width.max(1),
            height: size.height.max(1),
            present_mode: if self.args.no_vsync {
                wgpu::PresentMode::AutoNoVsync
            } else {
                wgpu::PresentMode::AutoVsync
            },
            desired_maximum_frame_latency: 2,
            alpha_mode: caps
                .alpha_modes
                .first()
                .copied()
                .unwrap_or(wgpu::CompositeAlphaMode::Auto),
            view_formats: vec![],
            color_space: wgpu::SurfaceColorSpace::Auto,
        };
        surface.configure(&gpu.device, &config);
        // MSAA 4× on a real GPU; none on the software adapter (twice the frame rate).
        let samples = if gpu.is_software() { 1 } else { 4 };
        let renderer = Renderer::new(&gpu.device, &gpu.queue, format, samples);
        let overlay = HudOverlay::new(&gpu.device, format);
        eprintln!(
            "window {}x{} on {}",
            config.width,
            config.height,
            gpu.adapter_info()
        );
        self.gfx = Some(Graphics {
            window,
            surface,
            config,
            gpu,
            renderer,
            overlay,
            canvas: Canvas::new(1, 1, [0, 0, 0, 0]),
        });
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
                let p = !self.sim.clock.paused();
                self.sim.clock.set_paused(p);
            }
            KeyCode::KeyR => self.sim.reset(),
            KeyCode::KeyC => self.sim.camera = next_camera(self.sim.camera),
            KeyCode::KeyF => self.sim.forces = !self.sim.forces,
            KeyCode::KeyH | KeyCode::F1 => self.sim.help = !self.sim.help,
            KeyCode::KeyB => {
                self.sim.brake = !self.sim.brake;
                let on = if self.sim.brake { "ON" } else { "OFF" };
                self.sim.alert(format!("WHEEL BRAKES {on}"));
            }
            KeyCode::BracketLeft => {
                let s = self.sim.clock.time_scale() / 2.0;
                self.sim.clock.set_time_scale(s);
            }
            KeyCode::BracketRight => {
                let s = self.sim.clock.time_scale() * 2.0;
                self.sim.clock.set_time_scale(s);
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
            let p = !self.sim.clock.paused();
            self.sim.clock.set_paused(p);
        }
        if Joysticks::was_pressed(b.camera.as_ref(), &pressed) {
            self.sim.camera = next_camera(self.sim.camera);
        }
        let readings = self.joysticks.readings(mapping);
        let k = self.sim.beep_keys;
        let held = |btn: Option<&rotorsim::input::ButtonMapping>, key: bool| {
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
        if self.sim.scripted.is_none() {
            self.sim.inputs = u;
        }
        // Physics at its fixed rate, however long the frame took.
        let n = self.sim.clock.advance(wall);
        self.sim.steps(n)?;
        // Draw.
        let hud = self.sim.hud(&missing);
        let scene = self.sim.scene();
        let Some(g) = self.gfx.as_mut() else {
            return Ok(());
        };
        let frame = match g.surface.get_current_texture() {
            wgpu::CurrentSurfaceTexture::Success(f)
            | wgpu::CurrentSurfaceTexture::Suboptimal(f) => f,
            wgpu::CurrentSurfaceTexture::Timeout | wgpu::CurrentSurfaceTexture::Occluded => {
                return Ok(());
            }
            _ => {
                g.surface.configure(&g.gpu.device, &g.config);
                return Ok(());
            }
        };
        let view = frame
            .texture
            .create_view(&wgpu::TextureViewDescriptor::default());
        // One transparent HUD canvas, reused while the window keeps its size.
        if g.canvas.width != g.config.width || g.canvas.height != g.config.height {
            g.canvas = Canvas::new(g.config.width, g.config.height, [0, 0, 0, 0]);
        } else {
            g.canvas.pixels.fill(0);
        }
        rotorsim::hud::draw(&mut g.canvas, &hud);
        g.overlay.upload(&g.gpu.device, &g.gpu.queue, &g.canvas);
        let mut enc = g
            .gpu
            .device
            .create_command_encoder(&wgpu::CommandEncoderDescriptor {
                label: Some("window"),
            });
        g.renderer.encode(
            &g.gpu.device,
            &g.gpu.queue,
            &mut enc,
            &scene,
            &view,
            g.config.width,
            g.config.height,
        )?;
        g.overlay.encode(&mut enc, &view);
        g.gpu.queue.submit([enc.finish()]);
        g.window.pre_present_notify();
        g.gpu.queue.present(frame);
        self.frames += 1;
        if self.args.frames.is_some_and(|n| self.frames >= n) {
            if let Some(path) = self.args.screenshot.clone() {
                self.screenshot(&path, &scene, &hud)?;
            }
            el.exit();
        }
        Ok(())
    }

    /// The current frame through the off-screen path (same renderer entry point), HUD burned in.
    fn screenshot(
        &mut self,
        path: &std::path::Path,
        scene: &SceneSnapshot,
        hud: &HudFrame,
    ) -> anyhow::Result<()> {
        let Some(g) = self.gfx.as_ref() else {
            return Ok(());
        };
        let mut off = Offscreen::new(&g.gpu, g.config.width, g.config.height)?;
        let mut r = Offscreen::renderer_with_msaa(&g.gpu, rotorsim::render::Msaa::Off);
        let img = off.render_image(&g.gpu, &mut r, scene)?;
        let (w, h) = img.dimensions();
        let mut c = Canvas {
            width: w,
            height: h,
            pixels: img.into_raw(),
        };
        rotorsim::hud::draw(&mut c, hud);
        let img = image::RgbaImage::from_raw(w, h, c.pixels).context("screenshot buffer")?;
        rotorsim::render::save_png(&img, path)?;
        eprintln!("screenshot -> {}", path.display());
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
                if let Some(g) = self.gfx.as_mut()
                    && size.width > 0
                    && size.height > 0
                {
                    g.config.width = size.width;
                    g.config.height = size.height;
                    g.surface.configure(&g.gpu.device, &g.config);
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
    let camera = CameraKind::from_str(&a.camera)?;
    let mapping = match &a.input {
        Some(p) => {
            let m = InputMapping::load(p)?;
            super::joystick::validate_names(&m, &p.display().to_string())?;
            m
        }
        None => InputMapping::builtin(),
    };
    let heli = a.model.helicopter()?;
    let course = match a.course.as_str() {
        "none" => None,
        name => Some(Course::builtin(name)?),
    };
    let world = rotorsim::airfield::contact_world(course.as_ref());
    let env = Environment {
        ground: &world,
        ..Environment::default()
    };
    let (start, start_inputs, hover_inputs) = start_state(&heli, course.as_ref(), &a.start, &env)?;
    let eval = heli.evaluate(&start, &start_inputs, &env);
    // Open the recording before the window, so an unwritable path fails at once.
    let recorder = match &a.record {
        Some(p) => {
            let meta = a.model.recording_meta(
                DT,
                &course.as_ref().map_or("none".into(), |c| c.name.clone()),
                format!("fly --start {}", a.start),
                "fly",
            )?;
            let file = std::fs::File::create(p).with_context(|| {
                format!(
                    "cannot write the recording {}: check the directory exists and is writable",
                    p.display()
                )
            })?;
            Some(Recorder::new(std::io::BufWriter::new(file), &meta, &heli)?)
        }
        None => None,
    };
    let event_loop = EventLoop::new().map_err(|e| {
        anyhow::anyhow!(
            "cannot open a window ({e}): no display? Run it under a virtual display \
             (`xvfb-run -a rotorsim fly ...`), or render off-screen with `rotorsim render` / `rotorsim replay`"
        )
    })?;
    let (joysticks, joy_msg) = Joysticks::open();
    let shaper = InputShaper::new(mapping, &start_inputs);
    let mut clock = FixedStepClock::new(DT, MAX_CATCH_UP_S);
    clock.set_time_scale(a.time_scale);
    let scripted = a.frames.map(|_| {
        rotorsim::autopilot::Autopilot::new(
            rotorsim::autopilot::AutopilotGains::uh60a(),
            hover_inputs,
        )
    });
    let mut sim = Sim {
        heli,
        world: world.clone(),
        course,
        start,
        start_inputs,
        hover_inputs,
        state: start,
        inputs: start_inputs,
        eval,
        clock,
        shaper,
        keys: Keys::default(),
        trim_key: false,
        beep_keys: [false; 4],
        brake: true,
        camera,
        forces: false,
        help: false,
        alerts: Vec::new(),
        recorder,
        event: String::new(),
        live: LiveDetector::default(),
        scripted,
        diverged: false,
    };
    if let Some(m) = joy_msg {
        sim.alert(m);
    } else {
        let names = joysticks.names();
        if names.is_empty() {
            sim.alert("NO JOYSTICK - KEYBOARD (H FOR KEYS)");
        } else {
            for n in names {
                sim.alert(format!("JOYSTICK: {n}"));
            }
        }
        let names = joysticks.names();
        let missing: Vec<String> = sim
            .shaper
            .mapping()
            .axes
            .as_array()
            .iter()
            .enumerate()
            .filter_map(|(i, ax)| {
                let ax = (*ax)?;
                (!ax.device.is_empty()
                    && !names
                        .iter()
                        .any(|n| n.to_lowercase().contains(&ax.device.to_lowercase())))
                .then(|| {
                    format!(
                        "{}: DEVICE '{}' NOT FOUND - KEYBOARD",
                        rotorsim::input::CONTROLS[i].to_uppercase(),
                        ax.device
                    )
                })
            })
            .collect();
        for m in missing {
            sim.alert(m);
        }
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
    if let Some(r) = app.sim.recorder.take() {
        r.finish().context("flushing the recording")?;
        if let Some(p) = &app.args.record {
            eprintln!("recording -> {}", p.display());
        }
    }
    if let Some(e) = app.error {
        return Err(e);
    }
    if let (Some(scale), Some(p)) = (app.args.rate, &app.args.record) {
        ask_rating(scale, p)?;
    }
    run.context("the window's event loop failed")?;
    if app.args.bench
        && let Some(t0) = app.started
    {
        let wall = t0.elapsed().as_secs_f64();
        let steps = app.sim.clock.steps();
        println!(
            "fly: {} frames in {wall:.2} s = {:.1} frames/s; {steps} physics steps = {:.0} steps/s ({:.2}x real time at {} steps/s); {:.2} s of catch-up dropped",
            app.frames,
            app.frames as f64 / wall,
            steps as f64 / wall,
            steps as f64 * DT / wall,
            (1.0 / DT) as u32,
            app.sim.clock.dropped_s()
        );
    }
    Ok(())
}
