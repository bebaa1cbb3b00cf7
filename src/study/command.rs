//! `rotorsim batch`: the study front end (arguments, output folder, progress, summary).

use std::path::PathBuf;

use anyhow::Context;

use super::{Study, run_study, tally, write_summary};
use crate::io::config::ConfigSource;

/// Arguments of `rotorsim batch`.
#[derive(Debug, Clone, clap::Args)]
pub struct BatchArgs {
    /// Study file (TOML): course, scripted pilot, what varies, run count, base seed; default:
    /// the bundled remask Monte Carlo study (assets/studies/remask-monte-carlo.toml).
    pub study: Option<PathBuf>,
    /// Output folder: run-NNN.csv per run, summary.csv, summary.png.
    #[arg(long)]
    pub out: PathBuf,
    /// Parallel runs (default: one per core). The results do not depend on it.
    #[arg(long)]
    pub jobs: Option<usize>,
    /// Runs (default: the study file's).
    #[arg(long)]
    pub runs: Option<usize>,
    /// Helicopter parameter file (TOML); default: the bundled UH-60A.
    #[arg(long)]
    pub config: Option<PathBuf>,
    /// Replace the recordings and summary of an earlier study in the folder.
    #[arg(long)]
    pub force: bool,
    /// The figure's format.
    #[command(flatten)]
    pub figures: crate::viz::figure::FigureArgs,
}

impl BatchArgs {
    /// Runs the study and prints its tally.
    pub fn run(&self) -> anyhow::Result<()> {
        let study = match &self.study {
            Some(p) => Study::load(p)?,
            None => Study::parse(
                include_str!("../../assets/studies/remask-monte-carlo.toml"),
                super::BUNDLED,
                None,
            )?,
        };
        let runs = self.runs.unwrap_or(study.file.study.runs);
        anyhow::ensure!(
            (1..=super::MAX_RUNS).contains(&runs),
            "--runs must be 1..={}, got {runs}",
            super::MAX_RUNS
        );
        let jobs = self.jobs.unwrap_or(0);
        anyhow::ensure!(jobs <= 1024, "--jobs must be 0..=1024, got {jobs}");
        crate::record::check_size(
            study.file.study.max_duration_s + 30.0,
            crate::session::DEFAULT_DT,
            "[study] max_duration_s",
        )?;
        let config = ConfigSource::load(self.config.as_deref())?;
        std::fs::create_dir_all(&self.out)
            .with_context(|| format!("cannot create the output folder {}", self.out.display()))?;
        let summary = self.out.join("summary.csv");
        anyhow::ensure!(
            self.force || !summary.exists(),
            "{} holds an earlier study: pass --force to replace it, or choose another --out",
            self.out.display()
        );
        let progress = std::sync::Mutex::new(crate::io::table::Progress::new("batch"));
        let tell = |done: usize, total: usize| {
            if let Ok(mut p) = progress.lock() {
                p.update(done as f64 / total as f64, &format!("{done}/{total} runs"));
            }
        };
        let started = std::time::Instant::now();
        let results = run_study(&study, &config, runs, &self.out, jobs, self.force, &tell)?;
        let wall = started.elapsed().as_secs_f64();
        let [csv, png] = write_summary(&study, &results, &self.out, self.figures.figure_format)?;
        for r in &results {
            if let Err(e) = &r.outcome {
                eprintln!("run {:03}: {e}", r.spec.index);
            }
        }
        let [d, a, n, f] = tally(&results);
        crate::outln!(
            "{runs} runs of '{}' in {wall:.1} s: desired {d}, adequate {a}, not adequate {n}, failed {f} -> {}, {}",
            study.course.name,
            csv.display(),
            png.display()
        )?;
        Ok(())
    }
}
