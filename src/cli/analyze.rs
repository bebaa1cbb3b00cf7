//! `rotorsim analyze`: the ADS-33 virtual flight test — sweeps (or a recording), frequency
//! response, bandwidth / phase delay, attitude quickness. The report is the library's
//! [`HqReport`]; this file writes its Markdown, JSON, figures and records.

use std::path::PathBuf;

use rotorsim::analysis::boundaries::MteCategory;
use rotorsim::analysis::history::TimeHistory;
use rotorsim::analysis::hq::HqAxis;
use rotorsim::analysis::report::{HqReport, HqRequest, HqTests};
use rotorsim::analysis::sweep::SweepConfig;
use rotorsim::session::DEFAULT_DT;

use super::{ModelArgs, Progress, ReportFormat};

/// Arguments of `rotorsim analyze`.
#[derive(Debug, clap::Args)]
pub struct AnalyzeArgs {
    /// Axis.
    #[arg(long, value_enum)]
    pub axis: HqAxis,
    /// True airspeed of the level trim (kt).
    #[arg(long, default_value_t = 0.0)]
    pub speed: f64,
    /// Tests to run.
    #[arg(long, value_enum, default_value_t = HqTests::Sweep)]
    pub test: HqTests,
    /// Analyse this recording (from `simulate`, `autopilot` or `fly`) instead of flying sweeps.
    #[arg(long)]
    pub input: Option<PathBuf>,
    /// Output directory: report.md, results.json, figures and records/ (created; an earlier
    /// run's files there are replaced).
    #[arg(long)]
    pub out: PathBuf,
    /// Summary on stdout: the text table (table) or the JSON (json, the same as results.json).
    #[arg(long, value_enum, default_value_t = ReportFormat::Table)]
    pub format: ReportFormat,
    /// Lowest sweep / analysis frequency (rad/s).
    #[arg(long, default_value_t = 0.3)]
    pub w_min: f64,
    /// Highest sweep / analysis frequency (rad/s). Default 24: the UH-60A roll ω180 is near
    /// 10 rad/s and 2ω180 must lie inside the band.
    #[arg(long, default_value_t = 24.0)]
    pub w_max: f64,
    /// Sweep amplitude (% of travel).
    #[arg(long, default_value_t = 1.0)]
    pub amplitude_pct: f64,
    /// Sweep records.
    #[arg(long, default_value_t = 3)]
    pub records: usize,
    /// Sweep length without the trim segments (s).
    #[arg(long, default_value_t = 90.0)]
    pub sweep_s: f64,
    /// MTE category for the Level.
    #[arg(long, value_enum, default_value_t = MteCategory::AllOther)]
    pub mte: MteCategory,
    /// Report the least-squares phase delay instead of the two-point one.
    #[arg(long)]
    pub least_squares: bool,
    /// Attitude-command response type (ωBW = ωBW,phase); default: rate (the bare UH-60A).
    #[arg(long)]
    pub attitude_command: bool,
    #[command(flatten)]
    pub model: ModelArgs,
    #[command(flatten)]
    pub figures: rotorsim::viz::figure::FigureArgs,
}

/// Runs the subcommand.
pub fn run(a: &AnalyzeArgs) -> anyhow::Result<()> {
    anyhow::ensure!(
        a.speed.is_finite() && (0.0..=150.0).contains(&a.speed),
        "--speed must be within 0..150 kt"
    );
    anyhow::ensure!(a.records >= 1 && a.records <= 10, "--records must be 1..10");
    let input = match &a.input {
        Some(p) => Some(TimeHistory::from_flight(&super::mte::read_recording(p)?)),
        None => None,
    };
    let req = HqRequest {
        axis: a.axis,
        airspeed_kt: a.speed,
        tests: a.test,
        input,
        sweep: SweepConfig {
            w_min_rad_s: a.w_min,
            w_max_rad_s: a.w_max,
            sweep_s: a.sweep_s,
            amplitude_pct: a.amplitude_pct,
            ..SweepConfig::default()
        },
        records: a.records,
        mte: a.mte,
        least_squares: a.least_squares,
        attitude_command: a.attitude_command,
        dt: DEFAULT_DT,
        field_elevation_m: a.model.conditions.trim_field_elevation_m()?,
    };
    let rep = HqReport::run(&a.model.helicopter()?, &req, &mut Progress::labelled())?;
    // The input recording must not be one of the report's files (it was rewritten as a
    // sweep record).
    let json = rep.write_to(&a.out, a.figures.figure_format, a.input.as_deref())?;
    match a.format {
        ReportFormat::Json => rotorsim::outln!("{json}")?,
        ReportFormat::Table => {
            rotorsim::out!("{}", rep.to_table())?;
            rotorsim::outln!("report: {}", a.out.join("report.md").display())?;
        }
    }
    Ok(())
}
