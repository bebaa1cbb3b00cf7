//! Batch studies (`rotorsim batch STUDY.toml`): one course flown many times by the scripted
//! pilot, with the turbulence, the flight condition and the pilot varied across runs; runs in
//! parallel on every core (rayon), each recorded (`run-NNN.csv`), scored live, and summarised
//! in `summary.csv` (one row per run) and `summary.png` (each criterion's worst values against
//! its desired and adequate limits).
//!
//! A run's variations come from its own generator, seeded by the study's base seed and the
//! run's number, so a run is the same whichever thread flies it and whatever `--jobs` is:
//! `summary.csv` is the same bytes for any number of jobs. A run that fails (the model leaves
//! its envelope, a condition cannot be trimmed) is a row with its error, never an aborted study.

use std::path::{Path, PathBuf};
use std::sync::{Arc, Mutex};

use serde::Deserialize;

use crate::io::config::{Conditions, ConfigSource, SasSwitch};
use crate::io::files::{read_text_limited, write_whole};
use crate::pilot::autopilot::AutopilotGains;
use crate::record::{Meta, RecordingFile};
use crate::scoring::{Rating, Sample, Score, score};
use crate::session::{
    DEFAULT_DT, Scenario, ScriptedPilot, Session, Sink, SinkError, StartCondition, StepData,
};
use crate::world::course::Course;
use crate::world::turbulence::{Dryden, Intensity, Rng};

mod command;
mod figure;

pub use command::BatchArgs;
pub use figure::summary_figure;

/// The bundled study (`assets/studies/remask-monte-carlo.toml`).
pub const BUNDLED: &str = "assets/studies/remask-monte-carlo.toml";
/// Most runs one study may ask for.
pub const MAX_RUNS: usize = 10_000;

/// A study file.
#[derive(Debug, Clone, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct StudyFile {
    /// What is flown.
    pub study: StudySection,
    /// What varies from run to run (nothing: every run is the same flight).
    #[serde(default)]
    pub vary: Vary,
}

/// `[study]`: the course, the pilot, the run count and the base seed.
#[derive(Debug, Clone, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct StudySection {
    /// Name (for the figure and the recordings).
    pub name: String,
    /// Course: a bundled name or a course file (relative to the study file).
    pub course: String,
    /// Runs (`--runs` overrides).
    pub runs: usize,
    /// Base seed: run i draws its variations from a generator seeded by (seed, i).
    pub seed: u64,
    /// Seconds of stabilised hover before the manoeuvre.
    #[serde(default = "default_start_hover")]
    pub start_hover_s: f64,
    /// Longest run (s) if the route is never completed.
    #[serde(default = "default_max_duration")]
    pub max_duration_s: f64,
    /// Free text: what the study is for.
    #[serde(default)]
    pub description: String,
    /// The UH-60A SAS in every run, `"on"` or `"off"` (`--sas` overrides); absent: the
    /// parameter file's `[sas] enabled`.
    pub sas: Option<SasSwitch>,
}

fn default_start_hover() -> f64 {
    3.0
}

fn default_max_duration() -> f64 {
    120.0
}

/// A range drawn uniformly per run.
#[derive(Debug, Clone, Copy, Deserialize, PartialEq)]
#[serde(deny_unknown_fields)]
pub struct Range {
    /// Lowest value.
    pub min: f64,
    /// Highest value.
    pub max: f64,
}

/// `[vary]`: every key optional; an absent key keeps the bundled model's value.
#[derive(Debug, Clone, Default, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Vary {
    /// Turbulence severities, one drawn per run (`none`, `light`, `moderate`, `severe`); each
    /// turbulent run has its own seed.
    #[serde(default)]
    pub turbulence: Vec<String>,
    /// Gross mass (kg).
    pub weight_kg: Option<Range>,
    /// Density altitude (ft).
    pub density_altitude_ft: Option<Range>,
    /// CG fuselage station (in).
    pub cg_fs_in: Option<Range>,
    /// CG waterline (in).
    pub cg_wl_in: Option<Range>,
    /// The scripted pilot's route speeds and climb rates, times this.
    pub pilot_speed_scale: Option<Range>,
    /// The scripted pilot's loop gains, times this.
    pub pilot_gain_scale: Option<Range>,
    /// The UH-60A SAS, one setting drawn per run (`["on", "off"]`: an A/B study). Not with
    /// `[study] sas`; `batch --sas` overrides it.
    #[serde(default)]
    pub sas: Vec<SasSwitch>,
}

/// A study that cannot be run, naming the file and field.
#[derive(Debug, thiserror::Error)]
#[error("{file}: {reason}")]
pub struct StudyError {
    /// The study file.
    pub file: String,
    /// What is wrong and what to do.
    pub reason: String,
}

/// A loaded, checked study.
#[derive(Debug, Clone)]
pub struct Study {
    /// The file's contents.
    pub file: StudyFile,
    /// The course flown.
    pub course: Course,
    /// Where it was loaded from.
    pub path: String,
    /// The SAS setting every run flies with: the file's `[study] sas`, or what
    /// [`Study::with_sas`] set; `None`: drawn per run from `[vary] sas`, else the parameter
    /// file's.
    pub sas: Option<SasSwitch>,
    turbulence: Vec<Option<Intensity>>,
}

impl Study {
    /// Reads and checks a study file.
    pub fn load(path: &Path) -> Result<Self, StudyError> {
        let name = path.display().to_string();
        let text = read_text_limited(path, "a study file", crate::io::files::TEXT_FILE_LIMIT)
            .map_err(|e| {
                // The file error names the path already: once is enough.
                let reason = e.to_string();
                let prefix = format!("{name}: ");
                StudyError {
                    reason: reason.strip_prefix(&prefix).unwrap_or(&reason).to_string(),
                    file: name.clone(),
                }
            })?;
        Self::parse(&text, &name, path.parent())
    }

    /// Parses and checks study text (`dir`: where relative course files are).
    pub fn parse(text: &str, name: &str, dir: Option<&Path>) -> Result<Self, StudyError> {
        let err = |reason: String| StudyError {
            file: name.to_string(),
            reason,
        };
        let file: StudyFile = toml::from_str(text).map_err(|e| {
            let hint = if e.to_string().contains("expected a sequence") {
                " (a [vary] key is a list: turbulence = [\"light\"], sas = [\"on\", \"off\"]; a setting for every run goes in [study], e.g. sas = \"on\")"
            } else {
                ""
            };
            err(format!("not a valid study file: {e}{hint}"))
        })?;
        let s = &file.study;
        if s.runs == 0 || s.runs > MAX_RUNS {
            return Err(err(format!(
                "[study] runs must be 1..={MAX_RUNS}, got {}",
                s.runs
            )));
        }
        for (key, v, lo, hi) in [
            ("start_hover_s", s.start_hover_s, 0.0, 600.0),
            // 3000 s: a run's recording at the default step (with its 30 s of margin) stays
            // within the size rotorsim reads back (`record::check_size`: 3402 s would be the
            // edge); 3600 s passed here and was refused by that check.
            ("max_duration_s", s.max_duration_s, 1.0, 3000.0),
        ] {
            if !(v.is_finite() && (lo..=hi).contains(&v)) {
                return Err(err(format!(
                    "[study] {key} must be within {lo}..{hi} s, got {v}"
                )));
            }
        }
        let v = &file.vary;
        let ordered = |key: &str, r: Range| {
            if r.min.is_finite() && r.max.is_finite() && r.min <= r.max {
                Ok(())
            } else {
                Err(err(format!(
                    "[vary] {key} = {{ min = {}, max = {} }}: needs finite min <= max",
                    r.min, r.max
                )))
            }
        };
        // The condition ranges are the model's own (`Conditions::validate`): both ends must
        // be conditions the command line would take.
        for (key, r, set) in [
            (
                "weight_kg",
                v.weight_kg,
                set_weight as fn(&mut Conditions, f64),
            ),
            (
                "density_altitude_ft",
                v.density_altitude_ft,
                set_density_altitude,
            ),
            ("cg_fs_in", v.cg_fs_in, set_cg_fs),
            ("cg_wl_in", v.cg_wl_in, set_cg_wl),
        ] {
            let Some(r) = r else { continue };
            ordered(key, r)?;
            for end in [r.min, r.max] {
                let mut c = Conditions::default();
                set(&mut c, end);
                c.validate()
                    .map_err(|e| err(format!("[vary] {key}: {e}")))?;
            }
        }
        for (key, r) in [
            ("pilot_speed_scale", v.pilot_speed_scale),
            ("pilot_gain_scale", v.pilot_gain_scale),
        ] {
            let Some(r) = r else { continue };
            ordered(key, r)?;
            if !(0.1 <= r.min && r.max <= 3.0) {
                return Err(err(format!(
                    "[vary] {key} = {{ min = {}, max = {} }}: needs 0.1 <= min <= max <= 3",
                    r.min, r.max
                )));
            }
        }
        if s.sas.is_some() && !v.sas.is_empty() {
            return Err(err(
                "[study] sas and [vary] sas both set: keep one (a fixed setting, or one drawn per run)"
                    .into(),
            ));
        }
        let mut turbulence = Vec::new();
        for t in &v.turbulence {
            turbulence.push(match t.as_str() {
                "none" => None,
                other => Some(
                    <Intensity as clap::ValueEnum>::from_str(other, false).map_err(|_| {
                        err(format!(
                            "[vary] turbulence: '{other}' is not one of none, light, moderate, severe"
                        ))
                    })?,
                ),
            });
        }
        let course = match dir.map(|d| d.join(&s.course)).filter(|p| p.is_file()) {
            Some(p) => Course::by_name_or_file(&p.display().to_string()),
            None => Course::by_name_or_file(&s.course),
        }
        .map_err(|e| err(format!("[study] course: {e}")))?;
        if course.route.is_empty() {
            return Err(err(format!(
                "[study] course '{}' has no [[route]]: the scripted pilot cannot fly it",
                course.name
            )));
        }
        if course.detection.is_none() {
            return Err(err(format!(
                "[study] course '{}' has no [detection]: its runs cannot be scored",
                course.name
            )));
        }
        Ok(Self {
            sas: file.study.sas,
            file,
            course,
            path: name.to_string(),
            turbulence,
        })
    }

    /// The study with every run's SAS set to `sas` (`batch --sas`; `None` keeps the study's).
    pub fn with_sas(mut self, sas: Option<SasSwitch>) -> Self {
        self.sas = sas.or(self.sas);
        self
    }

    /// The conditions and pilot of run `index` (0-based): drawn from a generator seeded by the
    /// base seed and the index alone.
    pub fn run_spec(&self, index: usize) -> RunSpec {
        // Both numbers mixed before they meet, so neighbouring seeds share no draws.
        let mut rng = Rng::new(splitmix64(self.file.study.seed) ^ splitmix64(!(index as u64)));
        let v = &self.file.vary;
        let mut draw = |r: Option<Range>| {
            // Always draw, so adding a key to [vary] leaves the other keys' draws unchanged.
            let u = rng.uniform();
            r.map(|r| r.min + u * (r.max - r.min))
        };
        let mut conditions = Conditions {
            weight_kg: draw(v.weight_kg),
            density_altitude_ft: draw(v.density_altitude_ft),
            cg_fs_in: draw(v.cg_fs_in),
            cg_wl_in: draw(v.cg_wl_in),
            sas: self.sas,
            ..Conditions::default()
        };
        let pilot_speed_scale = draw(v.pilot_speed_scale).unwrap_or(1.0);
        let pilot_gain_scale = draw(v.pilot_gain_scale).unwrap_or(1.0);
        let u = rng.uniform();
        let turbulence = if self.turbulence.is_empty() {
            None
        } else {
            let k = ((u * self.turbulence.len() as f64) as usize).min(self.turbulence.len() - 1);
            self.turbulence[k]
        };
        let turbulence_seed = rng.next_u64() >> 1;
        // Drawn after the others (so a study without the key draws as before), and always.
        let u = rng.uniform();
        if self.sas.is_none() && !v.sas.is_empty() {
            let k = ((u * v.sas.len() as f64) as usize).min(v.sas.len() - 1);
            conditions.sas = Some(v.sas[k]);
        }
        RunSpec {
            index,
            turbulence,
            turbulence_seed,
            conditions,
            pilot_speed_scale,
            pilot_gain_scale,
        }
    }
}

fn set_weight(c: &mut Conditions, v: f64) {
    c.weight_kg = Some(v);
}
fn set_density_altitude(c: &mut Conditions, v: f64) {
    c.density_altitude_ft = Some(v);
}
fn set_cg_fs(c: &mut Conditions, v: f64) {
    c.cg_fs_in = Some(v);
}
fn set_cg_wl(c: &mut Conditions, v: f64) {
    c.cg_wl_in = Some(v);
}

/// SplitMix64's finaliser (Steele, Lea & Flood 2014): a bijective 64-bit mix.
fn splitmix64(x: u64) -> u64 {
    let mut z = x.wrapping_add(0x9E37_79B9_7F4A_7C15);
    z = (z ^ (z >> 30)).wrapping_mul(0xBF58_476D_1CE4_E5B9);
    z = (z ^ (z >> 27)).wrapping_mul(0x94D0_49BB_1331_11EB);
    z ^ (z >> 31)
}

/// What one run flies.
#[derive(Debug, Clone)]
pub struct RunSpec {
    /// 0-based run number (`run-NNN.csv`).
    pub index: usize,
    /// Turbulence, if any.
    pub turbulence: Option<Intensity>,
    /// Its seed.
    pub turbulence_seed: u64,
    /// Weight, CG, density altitude.
    pub conditions: Conditions,
    /// Route speed scaling.
    pub pilot_speed_scale: f64,
    /// Loop gain scaling.
    pub pilot_gain_scale: f64,
}

/// What one run gave.
#[derive(Debug, Clone)]
pub struct RunResult {
    /// What was flown.
    pub spec: RunSpec,
    /// The recording (none when the run never started, e.g. its start could not be trimmed).
    pub recording: Option<PathBuf>,
    /// The score, or why the run has none.
    pub outcome: Result<RunOutcome, String>,
}

/// A run that flew and was scored.
#[derive(Debug, Clone)]
pub struct RunOutcome {
    /// Its score.
    pub score: Score,
    /// When the route was finished (s), if it was.
    pub route_finished_s: Option<f64>,
    /// Simulated time (s).
    pub duration_s: f64,
}

/// The scorer's samples, collected as the run goes (the recorded rows' own values, so the
/// score is `rotorsim score run-NNN.csv`'s).
struct Samples(Arc<Mutex<Vec<Sample>>>);

impl Sink for Samples {
    fn name(&self) -> &str {
        "study samples"
    }

    fn on_step(&mut self, d: &StepData<'_>) -> Result<(), SinkError> {
        let wheels = d.model.wheel_height(d.state);
        self.0
            .lock()
            .map_err(|_| "the sample buffer was poisoned")?
            .push(Sample::from_state(d.state, wheels));
        Ok(())
    }
}

/// Flies, records and scores run `spec` of `study` into `dir`.
pub fn fly_run(
    study: &Study,
    config: &ConfigSource,
    spec: &RunSpec,
    dir: &Path,
    force: bool,
) -> RunResult {
    let path = dir.join(format!("run-{:03}.csv", spec.index));
    // Set once this run's recording is in place (not a file an earlier study left there).
    let mut recording = None;
    let outcome = std::panic::catch_unwind(std::panic::AssertUnwindSafe(|| {
        fly(study, config, spec, &path, force, &mut recording)
    }))
    .unwrap_or_else(|p| {
        let why = p
            .downcast_ref::<&str>()
            .map(|s| s.to_string())
            .or_else(|| p.downcast_ref::<String>().cloned())
            .unwrap_or_default();
        Err(anyhow::anyhow!("the run panicked: {why}"))
    })
    .map_err(|e| {
        // The cause chain, each cause once (an error that wraps its source repeats it).
        let mut why = e.to_string();
        for cause in e.chain().skip(1).map(|c| c.to_string()) {
            if !why.contains(&cause) {
                why = format!("{why}: {cause}");
            }
        }
        why
    });
    RunResult {
        spec: spec.clone(),
        recording,
        outcome,
    }
}

fn fly(
    study: &Study,
    config: &ConfigSource,
    spec: &RunSpec,
    path: &Path,
    force: bool,
    recording: &mut Option<PathBuf>,
) -> anyhow::Result<RunOutcome> {
    let s = &study.file.study;
    let course = &study.course;
    let heli = spec.conditions.helicopter(config)?;
    let field = spec
        .conditions
        .field_elevation_m(course.start.wheel_height_m)?;
    let start = format!(
        "trimmed hover over the course start, {} m wheel height",
        course.start.wheel_height_m
    );
    let mut meta = Meta::for_run(config, DEFAULT_DT, "none", &start, "batch");
    spec.conditions.record(&mut meta, field);
    if let Some(i) = spec.turbulence {
        meta.seed = spec.turbulence_seed;
        meta.extra.push(("turbulence".into(), i.as_str().into()));
    }
    for (k, v) in [
        ("study", s.name.clone()),
        ("study_run", spec.index.to_string()),
        ("pilot_speed_scale", spec.pilot_speed_scale.to_string()),
        ("pilot_gain_scale", spec.pilot_gain_scale.to_string()),
    ] {
        meta.extra.push((k.into(), v.replace(['\n', '\r'], " ")));
    }
    let mut scenario = Scenario::new(Some(course.clone()));
    scenario.field_elevation_m = field;
    let mut session = Session::new(heli, scenario, StartCondition::Hover)?;
    let pilot = ScriptedPilot::route_with(
        course,
        s.start_hover_s,
        session.model(),
        session.start().reference,
        AutopilotGains::uh60a().scaled(spec.pilot_gain_scale),
        spec.pilot_speed_scale,
    );
    session = session.with_pilot(pilot).with_turbulence(
        spec.turbulence
            .map(|i| Dryden::new(i, spec.turbulence_seed)),
    );
    let samples = Arc::new(Mutex::new(Vec::new()));
    // Runs are the parallelism here: each records on its own thread, no writer thread more.
    let target = RecordingFile::attach_with(path, force, meta, &mut session, false)?;
    session.attach(Box::new(Samples(samples.clone())));
    let run = session.fly_route(s.max_duration_s);
    *recording = Some(path.to_path_buf()); // from here on the file holds this run
    let route_finished_s = target.end_run(&mut session, run)?;
    let samples = samples
        .lock()
        .map_err(|_| anyhow::anyhow!("the sample buffer was poisoned"))?;
    let score = score(course, &samples)?;
    Ok(RunOutcome {
        score,
        route_finished_s,
        duration_s: session.time(),
    })
}

/// Flies every run of `study` (`runs` of them) into `dir` on `jobs` threads (0: one per
/// core), in any order, and returns the results in run order; `progress` is told of each
/// finished run (done, total).
pub fn run_study(
    study: &Study,
    config: &ConfigSource,
    runs: usize,
    dir: &Path,
    jobs: usize,
    force: bool,
    progress: &(dyn Fn(usize, usize) + Sync),
) -> anyhow::Result<Vec<RunResult>> {
    use rayon::prelude::*;
    let pool = rayon::ThreadPoolBuilder::new()
        .num_threads(jobs)
        .thread_name(|i| format!("study-{i}"))
        .build()?;
    let done = std::sync::atomic::AtomicUsize::new(0);
    Ok(pool.install(|| {
        (0..runs)
            .into_par_iter()
            .map(|i| {
                let r = fly_run(study, config, &study.run_spec(i), dir, force);
                let n = done.fetch_add(1, std::sync::atomic::Ordering::Relaxed) + 1;
                progress(n, runs);
                r
            })
            .collect()
    }))
}

/// `summary.csv`: one row per run (conditions, result, the route and run times, the
/// scorer's manoeuvre start and end, each criterion's worst value and result, the
/// recording, the error). Numbers in shortest round-trip form; no timings, so the
/// file does not depend on how many jobs flew it.
pub fn summary_csv(study: &Study, results: &[RunResult]) -> Result<String, csv::Error> {
    use crate::io::csvfile::Table;
    let criteria: Vec<&str> = study
        .course
        .tolerances
        .iter()
        .map(|t| t.quantity.as_str())
        .collect();
    let mut header: Vec<String> = [
        "run",
        "turbulence",
        "turbulence_seed",
        "weight_kg",
        "density_altitude_ft",
        "cg_fs_in",
        "cg_wl_in",
        "pilot_speed_scale",
        "pilot_gain_scale",
        "sas",
        "status",
        "overall",
        "route_finished_s",
        "duration_s",
        "maneuver_start_s",
        "maneuver_end_s",
    ]
    .map(String::from)
    .into();
    for c in &criteria {
        header.extend([format!("{c}_worst"), format!("{c}_result")]);
    }
    header.extend(["recording".into(), "error".into()]);
    // A failed run's row is empty from its status to the last two columns (recording, error).
    let before_recording = header.len() - 2;
    let mut t = Table::new(header);
    for r in results {
        let s = &r.spec;
        let c = &s.conditions;
        let mut row = vec![
            s.index.to_string(),
            s.turbulence.map_or("none", |i| i.as_str()).to_string(),
            if s.turbulence.is_some() {
                s.turbulence_seed.to_string()
            } else {
                String::new()
            },
            Table::num(c.weight_kg),
            Table::num(c.density_altitude_ft),
            Table::num(c.cg_fs_in),
            Table::num(c.cg_wl_in),
            Table::num(s.pilot_speed_scale),
            Table::num(s.pilot_gain_scale),
            // Empty: the parameter file's setting (`batch` always resolves it).
            c.sas.map_or("", SasSwitch::name).to_string(),
        ];
        let file = r
            .recording
            .as_ref()
            .and_then(|p| p.file_name())
            .map(|f| f.to_string_lossy().into_owned())
            .unwrap_or_default();
        match &r.outcome {
            Ok(o) => {
                row.extend([
                    "ok".to_string(),
                    o.score.overall.to_string(),
                    Table::num(o.route_finished_s),
                    Table::num(o.duration_s),
                    Table::num(o.score.start_s),
                    // Empty where the end hover was never reached: there the final-hover
                    // criteria are rated not adequate whatever their worst value reads.
                    Table::num(o.score.end_s),
                ]);
                for name in &criteria {
                    match o.score.criteria.iter().find(|x| x.name == *name) {
                        Some(x) => row.extend([Table::num(x.worst), x.result.to_string()]),
                        None => row.extend([String::new(), String::new()]),
                    }
                }
                row.extend([file, String::new()]);
            }
            Err(e) => {
                row.push("error".to_string());
                row.resize(before_recording, String::new());
                // The error in full (quoted by the writer: it may hold commas).
                row.extend([file, e.replace(['\n', '\r'], " ")]);
            }
        }
        t.push(row);
    }
    t.to_csv()
}

/// Counts of desired / adequate / not adequate / failed runs.
pub fn tally<'a>(results: impl IntoIterator<Item = &'a RunResult>) -> [usize; 4] {
    let mut n = [0; 4];
    for r in results {
        let k = match &r.outcome {
            Ok(o) => match o.score.overall {
                Rating::Desired => 0,
                Rating::Adequate => 1,
                Rating::NotAdequate => 2,
            },
            Err(_) => 3,
        };
        n[k] += 1;
    }
    n
}

/// The file stem of a study's summary table and figure.
const SUMMARY_STEM: &str = "summary";

/// A study's summary files in `dir`: the table, then the figure in each format.
pub fn summary_files(dir: &Path) -> [PathBuf; 3] {
    use crate::viz::figure::FigureFormat::{Png, Svg};
    [
        dir.join(format!("{SUMMARY_STEM}.csv")),
        dir.join(format!("{SUMMARY_STEM}.{}", Png.extension())),
        dir.join(format!("{SUMMARY_STEM}.{}", Svg.extension())),
    ]
}

/// Writes `summary.csv` and the figure `summary.png` (or `.svg`) into `dir`; returns their
/// paths.
pub fn write_summary(
    study: &Study,
    results: &[RunResult],
    dir: &Path,
    figure: crate::viz::figure::FigureFormat,
) -> anyhow::Result<[PathBuf; 2]> {
    let [csv, ..] = summary_files(dir);
    write_whole(&csv, summary_csv(study, results)?.as_bytes())?;
    let fig = summary_figure(study, results).save(dir, SUMMARY_STEM, figure)?;
    Ok([csv, fig])
}
