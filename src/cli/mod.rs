//! Command-line interface (clap derive); doc comments are the `--help` text.

mod analyze;
mod cue;
#[cfg(feature = "window")]
mod fly;
#[cfg(feature = "window")]
mod input_cmd;
mod linearize;
mod mte;
#[cfg(feature = "render")]
mod render;
#[cfg(feature = "render")]
mod replay;
mod simulate;
mod trim;
mod validate;

use clap::{Parser, Subcommand};
pub use rotorsim::io::table::{Format, Progress, ReportFormat, print_table};
use rotorsim::{io::config::Conditions, io::config::ConfigSource, model::Helicopter, record::Meta};
use std::path::PathBuf;

/// rotorsim: nonlinear UH-60A flight simulator for flight-dynamics research.
#[derive(Debug, Parser)]
#[command(name = "rotorsim", version, about)]
pub struct Cli {
    /// What to do.
    #[command(subcommand)]
    pub command: Command,
}

/// Subcommands.
#[derive(Debug, Subcommand)]
pub enum Command {
    /// Trim the helicopter at a list of airspeeds and print the controls, blade angles, attitude and power.
    Trim(trim::TrimArgs),
    /// Linearise about a level trim: A, B and the eigenvalues with mode names.
    Linearize(linearize::LinearizeArgs),
    /// Fly a headless batch simulation from trim and write a CSV of the whole state.
    Simulate(simulate::SimulateArgs),
    /// Fly an ADS-33 MTE with the scripted pilot (PID holds + route guidance) and record it.
    Autopilot(mte::AutopilotArgs),
    /// Score a recorded MTE run: per criterion limit, worst value, time and result.
    Score(mte::ScoreArgs),
    /// Attach a pilot rating (IAI or Cooper-Harper) to a recording.
    Rate(mte::RateArgs),
    /// Re-simulate a recording, verify it bit for bit, and render it to numbered PNG frames.
    #[cfg(feature = "render")]
    Replay(replay::ReplayArgs),
    /// The model against UH-60A flight test: hover frequency responses, trims, climbs.
    Validate(validate::ValidateArgs),
    /// Wash a recording out onto a motion platform (hexapod, cms): cues, figures, workspace use.
    Cue(cue::CueArgs),
    /// ADS-33 handling-qualities analysis: sweeps, bandwidth / phase delay, quickness, report.
    Analyze(analyze::AnalyzeArgs),
    /// Render the helicopter in trim over a course to a PNG, off-screen (GPU or software adapter).
    #[cfg(feature = "render")]
    Render(render::RenderArgs),
    /// Fly it: the piloted window with joystick or keyboard, HUD, ground contact, recording.
    #[cfg(feature = "window")]
    Fly(fly::FlyArgs),
    /// List joysticks and show their live raw and mapped axis values (to write a mapping).
    #[cfg(feature = "window")]
    Input(input_cmd::InputArgs),
    /// Fly a study: one course many times (turbulence, weight, CG, pilot varied) on every core, with summary.csv and a figure.
    Batch(rotorsim::study::BatchArgs),
}

/// Options shared by the model-driven subcommands: the model and the flight condition.
#[derive(Debug, Clone, clap::Args)]
pub struct ModelArgs {
    /// Helicopter parameter file (TOML); default: the bundled UH-60A (assets/helicopters/uh60a.toml).
    #[arg(long)]
    pub config: Option<PathBuf>,
    /// Weight, CG and density altitude.
    #[command(flatten)]
    pub conditions: Conditions,
    /// The parameter text already in hand, used instead of reading `--config` (again): a
    /// recording's ([`ModelArgs::or_recorded`], only without `--config`), or the file read
    /// once for a run ([`ModelArgs::loaded`]) so that the model flown and the text recorded
    /// are the same even if the file changes meanwhile.
    #[arg(skip)]
    pub loaded_config: Option<ConfigSource>,
}

impl ModelArgs {
    /// The parameter file (the bundled UH-60A when none is given).
    pub fn config_source(&self) -> anyhow::Result<ConfigSource> {
        match &self.loaded_config {
            Some(c) => Ok(c.clone()),
            None => Ok(ConfigSource::load(self.config.as_deref())?),
        }
    }

    /// The same options with the parameter file read now, once: the run's model and its
    /// recording's text then come from one reading.
    pub fn loaded(&self) -> anyhow::Result<Self> {
        Ok(Self {
            loaded_config: Some(self.config_source()?),
            ..self.clone()
        })
    }

    /// Builds the model at the condition's weight and CG.
    pub fn helicopter(&self) -> anyhow::Result<Helicopter> {
        Ok(self.conditions.helicopter(&self.config_source()?)?)
    }

    /// Recording metadata for a run of this model ([`Meta::for_run`]) with the condition.
    pub fn recording_meta(
        &self,
        dt_s: f64,
        course: &str,
        start: &str,
        source: &str,
        field_elevation_m: f64,
    ) -> anyhow::Result<Meta> {
        let mut meta = Meta::for_run(&self.config_source()?, dt_s, course, start, source);
        self.conditions.record(&mut meta, field_elevation_m);
        Ok(meta)
    }

    /// What differs when this model's parameter text is not the one the recording `run` (with
    /// `meta`) was flown with, by hash; `None` when it is (or the recording names none).
    pub fn other_than_recorded(
        &self,
        run: &std::path::Path,
        meta: &Meta,
    ) -> anyhow::Result<Option<String>> {
        let hash = rotorsim::record::config_hash(&self.config_source()?.text);
        Ok(
            (!meta.model_config_hash.is_empty() && meta.model_config_hash != hash).then(|| {
                format!(
                    "{} was recorded with model config {} ({}), this model is {hash}",
                    run.display(),
                    meta.model_config_hash,
                    meta.model_config
                )
            }),
        )
    }

    /// Fills the options not given from a recording's metadata (replay rebuilds the run):
    /// the condition, and without `--config` the parameter text the recording carries (a
    /// recording from before rotorsim kept it falls back to the bundled file, or the one
    /// `--config` names).
    pub fn or_recorded(&self, meta: &Meta) -> Self {
        let recorded = Conditions::from_meta(meta);
        for d in self.conditions.differences(&recorded) {
            eprintln!("note: {d}: the replay re-simulates another flight and will diverge");
        }
        let loaded_config =
            (self.config.is_none() && !meta.model_config_toml.is_empty()).then(|| ConfigSource {
                name: format!("{} (as recorded)", meta.model_config),
                text: meta.model_config_toml.clone(),
            });
        Self {
            config: self.config.clone(),
            conditions: self.conditions.or(&recorded),
            loaded_config,
        }
    }
}

/// Runs a parsed command line.
pub fn run(cli: Cli) -> anyhow::Result<()> {
    match cli.command {
        Command::Trim(a) => trim::run(&a),
        Command::Linearize(a) => linearize::run(&a),
        Command::Simulate(a) => simulate::run(&a),
        Command::Autopilot(a) => mte::run_autopilot(&a),
        Command::Score(a) => mte::run_score(&a),
        Command::Rate(a) => mte::run_rate(&a),
        #[cfg(feature = "render")]
        Command::Replay(a) => replay::run(&a),
        Command::Analyze(a) => analyze::run(&a),
        Command::Validate(a) => validate::run(&a),
        Command::Cue(a) => cue::run(&a),
        Command::Batch(a) => a.run(),
        #[cfg(feature = "render")]
        Command::Render(a) => render::run(&a),
        #[cfg(feature = "window")]
        Command::Fly(a) => fly::run(a),
        #[cfg(feature = "window")]
        Command::Input(a) => input_cmd::run(&a),
    }
}
