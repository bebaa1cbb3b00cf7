//! `rotorsim render`: one off-screen frame of the helicopter in trim over a course.

use std::path::PathBuf;
use std::str::FromStr;

use anyhow::Context;
use nalgebra::{UnitQuaternion, Vector3};
use rotorsim::course::Course;
use rotorsim::dynamics::{Environment, TrimRequest, trim};
use rotorsim::render::{
    AdapterChoice, CameraKind, Gpu, SceneSnapshot, helicopter_pose, render_to_image, save_png,
};
use rotorsim::units::MPS_PER_KT;

use super::ModelArgs;

/// Height of the CG above the wheel bottoms (m): static ground line WL 184.8 vs CG WL 247.2
/// (uh60a.md §1.2, TM 1-1520-237-10 drawings).
const CG_ABOVE_WHEELS_M: f64 = (247.2 - 184.8) * 0.0254;

/// Arguments of `rotorsim render`.
#[derive(Debug, clap::Args)]
pub struct RenderArgs {
    /// Course to draw: vertical-remask, accel-decel, hover, or none.
    #[arg(long, default_value = "vertical-remask")]
    pub course: String,
    /// Camera: chase, cockpit or ground.
    #[arg(long, default_value = "chase")]
    pub camera: String,
    /// Image width (pixels).
    #[arg(long, default_value_t = 1280)]
    pub width: u32,
    /// Image height (pixels).
    #[arg(long, default_value_t = 720)]
    pub height: u32,
    /// Trim airspeed (kt) of the helicopter drawn at the course's start point.
    #[arg(long, default_value_t = 0.0)]
    pub speed: f64,
    /// Draw the per-component force arrows.
    #[arg(long)]
    pub forces: bool,
    /// GPU adapter: auto (real GPU, else software), gpu, software. Overrides ROTORSIM_ADAPTER.
    #[arg(long)]
    pub adapter: Option<String>,
    /// Output PNG.
    #[arg(long)]
    pub out: PathBuf,
    #[command(flatten)]
    pub model: ModelArgs,
}

/// Runs the subcommand.
pub fn run(a: &RenderArgs) -> anyhow::Result<()> {
    let course = match a.course.as_str() {
        "none" => None,
        name => Some(Course::builtin(name)?),
    };
    let camera = CameraKind::from_str(&a.camera)?;
    anyhow::ensure!(
        a.speed.is_finite() && (0.0..=150.0).contains(&a.speed),
        "--speed must be within 0..150 kt"
    );
    let adapter = match &a.adapter {
        Some(s) => AdapterChoice::from_str(s)?,
        None => AdapterChoice::Auto.resolve_env()?,
    };
    let heli = a.model.helicopter()?;
    let env = Environment::default();
    let (ground, wheel_h, heading) = match &course {
        Some(c) => (
            c.start.ground_ned_m,
            c.start.wheel_height_m,
            c.start.heading_deg.to_radians(),
        ),
        None => ([0.0, 0.0], 15.0, 0.0),
    };
    let mut req = TrimRequest::level(a.speed * MPS_PER_KT);
    req.altitude = wheel_h + CG_ABOVE_WHEELS_M;
    let t = trim(&heli, &req, &env)?;
    // The trim flies north; turn it onto the course heading and put it over the start point.
    let mut state = t.state;
    state.world_from_body =
        UnitQuaternion::from_axis_angle(&Vector3::z_axis(), heading) * state.world_from_body;
    state.position_ned = Vector3::new(ground[0], ground[1], -req.altitude);
    let mut scene = SceneSnapshot::new(helicopter_pose(&heli, &state, &t.evaluation));
    scene.course = course;
    scene.camera = camera;
    scene.show_forces = a.forces;
    let gpu = Gpu::new(adapter)?;
    gpu.check_size(a.width, a.height)?;
    let img = render_to_image(&gpu, &scene, a.width, a.height).context("rendering")?;
    save_png(&img, &a.out)?;
    println!(
        "rendered {}x{} {} view on {} -> {}",
        a.width,
        a.height,
        camera,
        gpu.adapter_info(),
        a.out.display()
    );
    Ok(())
}
