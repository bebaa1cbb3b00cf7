//! `rotorsim render`: one off-screen frame of the helicopter in trim over a course.

use std::path::PathBuf;

use anyhow::Context;
use rotorsim::io::units::MPS_PER_KT;
use rotorsim::model::Environment;
use rotorsim::pilot::guidance::trim_at_point;
use rotorsim::render::{AdapterChoice, CameraKind, Gpu, render_to_image, save_png, scene_of};
use rotorsim::world::course::Course;

use super::ModelArgs;

/// Arguments of `rotorsim render`.
#[derive(Debug, clap::Args)]
pub struct RenderArgs {
    /// Course to draw: vertical-remask, accel-decel, hover, or none.
    #[arg(long, default_value = "vertical-remask")]
    pub course: String,
    /// Camera: chase, cockpit or ground.
    #[arg(long, default_value = "chase")]
    pub camera: CameraKind,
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
    pub adapter: Option<AdapterChoice>,
    /// Output PNG.
    #[arg(long)]
    pub out: PathBuf,
    /// Replace an existing output file.
    #[arg(long)]
    pub force: bool,
    #[command(flatten)]
    pub model: ModelArgs,
}

/// Runs the subcommand.
pub fn run(a: &RenderArgs) -> anyhow::Result<()> {
    let course = match a.course.as_str() {
        "none" => None,
        name => Some(Course::builtin(name)?),
    };
    // Before any work: an existing file (a recording given by mistake) is kept unless forced.
    rotorsim::io::files::Output::check(&a.out, a.force)?;
    let camera = a.camera;
    anyhow::ensure!(
        a.speed.is_finite() && (0.0..=150.0).contains(&a.speed),
        "--speed must be within 0..150 kt"
    );
    let adapter = AdapterChoice::or_env(a.adapter)?;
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
    let (c, f) = (course.as_ref(), a.forces);
    let scene = scene_of(&heli, &t.state, &t.evaluation, c, camera, f, 0.0);
    let gpu = Gpu::new(adapter)?;
    gpu.check_size(a.width, a.height)?;
    let img = render_to_image(&gpu, &scene, a.width, a.height).context("rendering")?;
    save_png(&img, &a.out)?;
    rotorsim::outln!(
        "rendered {}x{} {} view on {} -> {}",
        a.width,
        a.height,
        camera,
        gpu.adapter_info(),
        a.out.display()
    )?;
    Ok(())
}
