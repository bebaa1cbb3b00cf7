//! `rotorsim trim`.

use rotorsim::analysis::trim_table::{COLUMNS, TrimRow, write_plot};
use rotorsim::io::units::{MPS_PER_FPM, MPS_PER_KT};
use rotorsim::model::{Environment, TrimRequest, trim_sequence};

use super::{Format, ModelArgs, print_table};

/// Arguments of `rotorsim trim`.
#[derive(Debug, clap::Args)]
pub struct TrimArgs {
    /// Comma-separated true airspeeds in knots (0 to 150).
    #[arg(
        long,
        value_delimiter = ',',
        default_value = "0,20,40,60,80,100,120,140"
    )]
    pub speeds: Vec<f64>,
    /// Climb rate in feet per minute (negative: descent).
    #[arg(long, default_value_t = 0.0, allow_negative_numbers = true)]
    pub climb_fpm: f64,
    /// Output format.
    #[arg(long, value_enum, default_value_t = Format::Table)]
    pub format: Format,
    #[command(flatten)]
    pub model: ModelArgs,
    /// Also draw the trims against GENHEL and flight test into this folder (trims.png; created,
    /// an earlier trims figure there is replaced).
    #[arg(long)]
    pub plot: Option<std::path::PathBuf>,
    #[command(flatten)]
    pub figures: rotorsim::viz::figure::FigureArgs,
}

/// Runs the subcommand; a trim that does not converge is an error with its report.
pub fn run(a: &TrimArgs) -> anyhow::Result<()> {
    let heli = a.model.helicopter()?;
    anyhow::ensure!(
        a.climb_fpm.is_finite() && a.climb_fpm.abs() <= 4000.0,
        "--climb-fpm must be within ±4000 ft/min"
    );
    let env = Environment {
        field_elevation: a.model.conditions.trim_field_elevation_m()?,
        ..Environment::default()
    };
    let twist = heli.params().main_rotor.twist;
    let mut requests = Vec::new();
    for &kt in &a.speeds {
        anyhow::ensure!(
            kt.is_finite() && (0.0..=150.0).contains(&kt),
            "--speeds: {kt} kt is outside 0..150 kt"
        );
        let mut req = TrimRequest::level(kt * MPS_PER_KT);
        req.climb_rate = a.climb_fpm * MPS_PER_FPM;
        req.airspeed = req.airspeed.max(req.climb_rate.abs());
        requests.push(req);
    }
    let trims = trim_sequence(&heli, &requests, &env)?;
    let rows: Vec<TrimRow> = a
        .speeds
        .iter()
        .zip(&trims)
        .map(|(&kt, t)| TrimRow::new(kt, twist, t))
        .collect();
    if let Some(dir) = &a.plot {
        let cond = (&a.model.conditions, heli.params().mass.mass);
        let path = write_plot(&rows, dir, a.figures.figure_format, cond)?;
        eprintln!("plot -> {}", path.display());
    }
    let cells: Vec<Vec<String>> = rows.iter().map(TrimRow::cells).collect();
    print_table(a.format, &COLUMNS, &cells, &rows)
}
