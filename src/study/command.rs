//! `rotorsim batch`: the study front end (arguments, output folder, progress, summary).

use std::path::PathBuf;

use anyhow::Context;

use super::{Study, run_study, tally, write_summary};
use crate::io::config::{Conditions, ConfigSource, SasSwitch};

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
    /// The UH-60A SAS in every run, `on` or `off`, overriding the study's `sas` and the
    /// parameter file's `[sas] enabled`.
    #[arg(long)]
    pub sas: Option<SasSwitch>,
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
        let config = ConfigSource::load(self.config.as_deref())?;
        // A bad file is bad input, not a failure of every run: refuse it before any run.
        let params = crate::model::HelicopterParams::from_toml_str(&config.text, &config.name)?;
        // Every run's SAS setting, resolved here so that summary.csv says which it was:
        // --sas, else the study's fixed one, else drawn per run from [vary] sas, else the
        // parameter file's.
        let file_sas = match params.sas.as_ref() {
            Some(s) if s.enabled => SasSwitch::On,
            _ => SasSwitch::Off,
        };
        let fixed = self.sas.or(study.sas);
        let varied = &study.file.vary.sas;
        let drawn = fixed.is_none() && !varied.is_empty();
        let sas = (!drawn).then(|| fixed.unwrap_or(file_sas));
        let may_be_on = sas == Some(SasSwitch::On) || (drawn && varied.contains(&SasSwitch::On));
        anyhow::ensure!(
            !may_be_on || params.sas.is_some(),
            "{}: {}, but it has no [sas] section with the SAS constants: copy the one of the bundled assets/helicopters/uh60a.toml, or fly the study with --sas off",
            config.name,
            if self.sas.is_some() {
                "the study flies with the SAS on (--sas on)".to_string()
            } else if drawn {
                format!(
                    "some of the study's runs may fly with the SAS on ([vary] sas in {}; or drop \"on\" from it)",
                    study.path
                )
            } else {
                format!(
                    "the study flies with the SAS on ([study] sas = \"on\" in {})",
                    study.path
                )
            }
        );
        let study = study.with_sas(sas);
        // The largest recording a run can write: with the SAS's columns if any run has them.
        let heli = Conditions {
            sas: Some(if may_be_on {
                SasSwitch::On
            } else {
                SasSwitch::Off
            }),
            ..Conditions::default()
        }
        .helicopter(&config)?;
        crate::record::check_size(
            study.file.study.max_duration_s + 30.0,
            crate::session::DEFAULT_DT,
            &heli,
            "[study] max_duration_s",
        )?;
        crate::io::files::create_output_dir(&self.out)?;
        // An earlier study is its summary or any of its runs (one cut short has no summary).
        let [summary, ..] = super::summary_files(&self.out);
        let earlier = earlier_runs(&self.out, ".csv")?;
        // A study killed mid-run leaves run-NNN.csv.partial files: its data, which a run of
        // the same number would refuse to write over (failing that run, not the study).
        let unfinished = earlier_runs(&self.out, ".csv.partial")?;
        anyhow::ensure!(
            self.force || (!summary.exists() && earlier.is_empty() && unfinished.is_empty()),
            "{} holds an earlier study ({}): pass --force to replace it, or choose another --out",
            self.out.display(),
            [
                summary.exists().then(|| summary
                    .file_name()
                    .unwrap_or_default()
                    .to_string_lossy()
                    .into_owned()),
                match earlier.len() {
                    0 => None,
                    1 => Some("1 run-NNN.csv recording".to_string()),
                    n => Some(format!("{n} run-NNN.csv recordings")),
                },
                match unfinished.len() {
                    0 => None,
                    1 => Some("1 unfinished run-NNN.csv.partial".to_string()),
                    n => Some(format!("{n} unfinished run-NNN.csv.partial files")),
                },
            ]
            .into_iter()
            .flatten()
            .collect::<Vec<_>>()
            .join(" and ")
        );
        // Replacing a study replaces all of it, but only as the new one comes: its summary
        // goes first (a replacement cut short must leave no summary of other runs), each run
        // replaces its file as it is written, and the earlier runs the new study did not
        // write (a smaller --runs, a run that never started) go once its summary is in place.
        if self.force {
            remove_earlier_summary(&self.out)?;
        }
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
        let written: Vec<&std::path::Path> = results
            .iter()
            .filter_map(|r| r.recording.as_deref())
            .collect();
        for (_, old) in earlier
            .iter()
            .filter(|(_, p)| !written.contains(&p.as_path()))
        {
            std::fs::remove_file(old)
                .with_context(|| format!("cannot remove the earlier study's {}", old.display()))?;
        }
        // The unfinished runs of the study replaced, beyond this study's runs (a run of the
        // same number wrote its own over it, or failed on it and keeps its data there), and
        // only one no other process is writing now.
        for (index, old) in &unfinished {
            let idle = std::fs::File::open(old).is_ok_and(|f| crate::io::files::lock_exclusive(&f));
            if *index >= runs && idle {
                std::fs::remove_file(old).with_context(|| {
                    format!("cannot remove the earlier study's {}", old.display())
                })?;
            }
        }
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

/// Removes an earlier study's summary table and figure from `dir`, where there are any.
fn remove_earlier_summary(dir: &std::path::Path) -> anyhow::Result<()> {
    for p in super::summary_files(dir) {
        if p.is_file() {
            std::fs::remove_file(&p)
                .with_context(|| format!("cannot remove the earlier study's {}", p.display()))?;
        }
    }
    Ok(())
}

/// The `run-NNN` files of an earlier study in `dir` ending in `suffix` (`.csv`: its
/// recordings, `.csv.partial`: its unfinished ones; only names of that exact form), with
/// their run numbers.
fn earlier_runs(
    dir: &std::path::Path,
    suffix: &str,
) -> anyhow::Result<Vec<(usize, std::path::PathBuf)>> {
    let mut old = Vec::new();
    for e in std::fs::read_dir(dir).with_context(|| format!("cannot list {}", dir.display()))? {
        let p = e
            .with_context(|| format!("cannot list {}", dir.display()))?
            .path();
        let name = p.file_name().and_then(|n| n.to_str()).unwrap_or("");
        let digits = name
            .strip_prefix("run-")
            .and_then(|n| n.strip_suffix(suffix))
            .unwrap_or("");
        if digits.len() >= 3 && digits.bytes().all(|b| b.is_ascii_digit()) && p.is_file() {
            // Too many digits for a run number: beyond any study's runs.
            old.push((digits.parse().unwrap_or(usize::MAX), p));
        }
    }
    Ok(old)
}
