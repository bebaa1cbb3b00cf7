//! `rotorsim linearize`.

use rotorsim::analysis::linearize;
use rotorsim::io::units::MPS_PER_KT;
use rotorsim::model::{Environment, TrimRequest, trim};

use super::{ModelArgs, ReportFormat};

/// Arguments of `rotorsim linearize`.
#[derive(Debug, clap::Args)]
pub struct LinearizeArgs {
    /// True airspeed of the level trim (kt).
    #[arg(long, default_value_t = 0.0)]
    pub speed: f64,
    /// Output format: the text tables (table) or JSON.
    #[arg(long, value_enum, default_value_t = ReportFormat::Table)]
    pub format: ReportFormat,
    #[command(flatten)]
    pub model: ModelArgs,
}

/// Runs the subcommand.
pub fn run(a: &LinearizeArgs) -> anyhow::Result<()> {
    anyhow::ensure!(
        a.speed.is_finite() && (0.0..=150.0).contains(&a.speed),
        "--speed must be within 0..150 kt"
    );
    let heli = a.model.helicopter()?;
    let env = Environment {
        field_elevation: a.model.conditions.trim_field_elevation_m()?,
        ..Environment::default()
    };
    let t = trim(&heli, &TrimRequest::level(a.speed * MPS_PER_KT), &env)?;
    let lin = linearize(&heli, &t, &env);
    lin.check()
        .map_err(|e| anyhow::anyhow!("linear model at {} kt: {e}", a.speed))?;
    match a.format {
        ReportFormat::Json => {
            rotorsim::outln!("{}", serde_json::to_string_pretty(&lin.to_json(a.speed))?)?
        }
        ReportFormat::Table => rotorsim::out!("{}", lin.to_table(a.speed))?,
    }
    Ok(())
}
