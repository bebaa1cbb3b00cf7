//! `rotorsim cue`: wash a recording out onto a motion platform, offline.

use std::path::PathBuf;

use rotorsim::motion::platform::Platform;
use rotorsim::motion::report::{wash_recording, write_outputs};

use super::mte::read_recording;
use super::{Format, ModelArgs};

/// Arguments of `rotorsim cue`.
#[derive(Debug, clap::Args)]
pub struct CueArgs {
    /// The recording (from `autopilot`, `simulate` or `fly`).
    pub run: PathBuf,
    /// Platform: hexapod, cms (assets/motion/) or a platform file (TOML).
    #[arg(long, default_value = "hexapod")]
    pub platform: String,
    /// Output directory: cues.csv, cue_force, cue_rate and workspace figures, summary.json
    /// (created; an earlier run's files there are replaced).
    #[arg(long)]
    pub out: PathBuf,
    /// Summary on stdout: per-axis cue errors and false cues, workspace use, within_limits.
    #[arg(long, value_enum, default_value_t = Format::Table)]
    pub format: Format,
    #[command(flatten)]
    pub model: ModelArgs,
    #[command(flatten)]
    pub figures: rotorsim::viz::figure::FigureArgs,
}

/// Runs `cue`.
pub fn run(a: &CueArgs) -> anyhow::Result<()> {
    // The recording must not be one of the files written into --out.
    let figures = ["cue_force", "cue_rate", "workspace"]
        .into_iter()
        .flat_map(|f| [format!("{f}.png"), format!("{f}.svg")]);
    let names = ["cues.csv".to_string(), "summary.json".to_string()]
        .into_iter()
        .chain(figures);
    rotorsim::io::files::refuse_output_over_input(&a.run, names.map(|n| a.out.join(n)), "cue")?;
    let rec = read_recording(&a.run)?;
    let model = a.model.or_recorded(&rec.meta);
    let heli = model.helicopter()?;
    // The cues re-evaluate the model at each recorded state (its loads give the specific
    // force): another model gives other cues. Allowed (a what-if), but said.
    if let Some(other) = model.other_than_recorded(&a.run, &rec.meta)? {
        eprintln!("note: {other}: the cues use this model");
    }
    let platform = Platform::by_name_or_file(&a.platform)?;
    let (rows, report) = wash_recording(&rec, &heli, &platform)?;
    if let Some(k) = rows.iter().position(|r| !r.is_finite()) {
        anyhow::bail!(
            "the washout of {} became non-finite at row {} (t = {} s): a value of the recording or of the platform file is out of any physical range; nothing was written",
            a.run.display(),
            k + 1,
            rec.rows.get(k).map_or(f64::NAN, |r| r.state.time)
        );
    }
    write_outputs(&a.out, &rows, &report, a.figures.figure_format)?;
    Ok(rotorsim::out!("{}", report.render(a.format)?)?)
}
