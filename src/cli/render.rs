//! `rotorsim render`: one off-screen frame of the helicopter in trim over a course.

use std::path::PathBuf;
use std::str::FromStr;

use anyhow::Context;
use rotorsim::course::Course;
use rotorsim::dynamics::Environment;
use rotorsim::guidance::trim_at_point;
use rotorsim::render::{
    AdapterChoice, CameraKind, Gpu, SceneSnapshot, helicopter_pose, render_to_image, save_png,
};
use rotorsim::units::MPS_PER_KT;

use super::ModelArgs;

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
    let t = trim_at_point(&heli, a.speed * MPS_PER_KT, ground, wheel_h, heading, &env)?;
    let state = t.state;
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
