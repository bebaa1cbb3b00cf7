//! `rotorsim autopilot`, `score` and `rate`: fly, score and rate ADS-33 MTE runs.

use std::io::Write;
use std::path::{Path, PathBuf};

use anyhow::Context;
use clap::ValueEnum;
use rotorsim::autopilot::{Autopilot, AutopilotGains};
use rotorsim::course::Course;
use rotorsim::dynamics::Environment;
use rotorsim::guidance::{RoutePilot, start_hover};
use rotorsim::record::{Recorder, Recording};
use rotorsim::scoring::{Score, score};

use super::{Format, ModelArgs};

/// Arguments of `rotorsim autopilot`.
#[derive(Debug, clap::Args)]
pub struct AutopilotArgs {
    /// Course to fly (vertical-remask, accel-decel, hover) or a course file.
    #[arg(long, default_value = "vertical-remask")]
    pub course: String,
    /// Seconds of stabilised hover at the start point before the manoeuvre.
    #[arg(long, default_value_t = 3.0)]
    pub start_hover_s: f64,
    /// Longest run (s) if the route is never completed.
    #[arg(long, default_value_t = 120.0)]
    pub max_duration_s: f64,
    /// Output recording (CSV).
    #[arg(long)]
    pub out: PathBuf,
    #[command(flatten)]
    pub model: ModelArgs,
}

/// Loads a course by built-in name or file path.
pub fn course(name: &str) -> anyhow::Result<Course> {
    if name.ends_with(".toml") || Path::new(name).exists() {
        Ok(Course::load(Path::new(name))?)
    } else {
        Ok(Course::builtin(name)?)
    }
}

/// Integration step of recorded runs (s).
pub const DT: f64 = 1.0 / 256.0;

/// Runs `autopilot`.
pub fn run_autopilot(a: &AutopilotArgs) -> anyhow::Result<()> {
    let course = course(&a.course)?;
    anyhow::ensure!(
        !course.route.is_empty(),
        "course '{}' has no [[route]]: the scripted pilot cannot fly it",
        course.name
    );
    anyhow::ensure!(
        a.start_hover_s.is_finite() && a.start_hover_s >= 0.0,
        "--start-hover-s must be >= 0"
    );
    anyhow::ensure!(
        a.max_duration_s.is_finite() && a.max_duration_s > 0.0,
        "--max-duration-s must be > 0"
    );
    let heli = a.model.helicopter()?;
    // Flown in the solid airfield: ground contact, the mask and poles, ground effect over them.
    let world = rotorsim::airfield::contact_world(Some(&course));
    let env = Environment {
        ground: &world,
        ..Environment::default()
    };
    let t = start_hover(&heli, &course, &env)?;
    let mut meta = a.model.recording_meta(
        DT,
        &course.name,
        format!(
            "trimmed hover over the course start, {} m wheel height",
            course.start.wheel_height_m
        ),
        "autopilot",
    )?;
    meta.extra = a
        .model
        .weight_kg
        .map(|w| vec![("weight_kg".to_string(), w.to_string())])
        .unwrap_or_default();
    let file = std::fs::File::create(&a.out).with_context(|| {
        format!(
            "cannot create {} (check the directory exists and is writable)",
            a.out.display()
        )
    })?;
    let mut rec = Recorder::new(std::io::BufWriter::new(file), &meta, &heli)?;
    let mut pilot = RoutePilot::new(&course, a.start_hover_s, heli.params().gear.cg_above_wheels);
    let mut ap = Autopilot::new(AutopilotGains::uh60a(), t.inputs);
    // Keep recording long enough for the scorer to find a stabilised end and a full final hover.
    let hold_after = course
        .detection
        .as_ref()
        .map_or(5.0, |d| d.stabilized_for_s + d.final_hover_s)
        + 15.0;
    let mut finished_at = None;
    let mut state = t.state;
    let mut event = String::new();
    while state.time < a.max_duration_s {
        let targets = pilot.targets(&state);
        let u = ap.update(&state, &targets, &t.inputs, DT);
        let step = heli.step(&state, &u, &env, DT)?;
        rec.write(
            &state,
            &u,
            &step.at_start,
            &env,
            pilot.phase(state.time),
            &event,
        )?;
        event = step.events.describe();
        state = step.state;
        if pilot.finished() {
            let f = *finished_at.get_or_insert(state.time);
            if state.time - f >= hold_after {
                break;
            }
        }
    }
    rec.finish()?.flush()?;
    println!(
        "recorded {:.2} s of '{}' -> {}",
        state.time,
        course.name,
        a.out.display()
    );
    if finished_at.is_none() {
        println!("the route was not completed within {} s", a.max_duration_s);
    }
    if course.detection.is_some() {
        let r = read_recording(&a.out)?;
        print_score(&score(&course, &r.samples())?, &r, Format::Table)?;
    }
    Ok(())
}

/// Reads a recording file with errors naming it.
pub fn read_recording(path: &Path) -> anyhow::Result<Recording> {
    let text =
        std::fs::read_to_string(path).with_context(|| format!("cannot read {}", path.display()))?;
    let r = rotorsim::record::parse(&text, &path.display().to_string())?;
    if r.truncated {
        eprintln!(
            "note: {} ends with an incomplete line (recording cut off); it was ignored",
            path.display()
        );
    }
    Ok(r)
}

/// Arguments of `rotorsim score`.
#[derive(Debug, clap::Args)]
pub struct ScoreArgs {
    /// The recording.
    pub run: PathBuf,
    /// Course (default: the one named in the recording).
    #[arg(long)]
    pub course: Option<String>,
    /// Output format.
    #[arg(long, value_enum, default_value_t = Format::Table)]
    pub format: Format,
    /// Write `score.png` (ground track, height, heading and speed with the tolerance bands) here.
    #[arg(long)]
    pub plot: Option<PathBuf>,
}

/// Runs `score`.
pub fn run_score(a: &ScoreArgs) -> anyhow::Result<()> {
    let r = read_recording(&a.run)?;
    let name = a.course.clone().unwrap_or_else(|| r.meta.course.clone());
    anyhow::ensure!(
        !name.is_empty() && name != "none",
        "{}: no course recorded; pass --course",
        a.run.display()
    );
    let c = course(&name)?;
    let samples = r.samples();
    let s = score(&c, &samples).with_context(|| format!("scoring {}", a.run.display()))?;
    if let Some(dir) = &a.plot {
        std::fs::create_dir_all(dir).with_context(|| format!("cannot create {}", dir.display()))?;
        let path = dir.join("score.png");
        let png = rotorsim::scoring::score_figure(&c, &samples, &s).to_png()?;
        std::fs::write(&path, png)
            .with_context(|| format!("cannot write {} (check it is writable)", path.display()))?;
        eprintln!("plot -> {}", path.display());
    }
    print_score(&s, &r, a.format)
}

fn ratings(r: &Recording) -> Vec<&str> {
    r.meta
        .extra
        .iter()
        .filter(|(k, _)| k == "rating")
        .map(|(_, v)| v.as_str())
        .collect()
}

fn print_score(s: &Score, r: &Recording, format: Format) -> anyhow::Result<()> {
    match format {
        Format::Json => {
            let mut v = serde_json::to_value(s)?;
            v["pilot_ratings"] = serde_json::json!(ratings(r));
            println!("{}", serde_json::to_string_pretty(&v)?);
        }
        Format::Table | Format::Csv => {
            println!("course: {}  (values: {})", s.course, s.provenance);
            match s.end_s {
                Some(e) => println!(
                    "manoeuvre: start {:.2} s, end {:.2} s ({:.2} s)",
                    s.start_s,
                    e,
                    e - s.start_s
                ),
                None => println!("manoeuvre: start {:.2} s, end not reached", s.start_s),
            }
            println!(
                "{:<24} {:>10} {:>10} {:>12} {:>8}  result",
                "criterion", "desired", "adequate", "worst", "at (s)"
            );
            for c in &s.criteria {
                println!(
                    "{:<24} {:>10.2} {:>10.2} {:>12.2} {:>8.2}  {}   [{}]",
                    c.name, c.limit_desired, c.limit_adequate, c.worst, c.at_s, c.result, c.unit
                );
            }
            for n in &s.notes {
                println!("note: {n}");
            }
            for rt in ratings(r) {
                println!("pilot rating: {rt}");
            }
            println!("overall: {}", s.overall);
        }
    }
    Ok(())
}

/// Pilot rating scales.
#[derive(Debug, Clone, Copy, PartialEq, Eq, ValueEnum)]
pub enum Scale {
    /// The IAI pilot rating scale used in the thesis for simulators without motion (1–10).
    Iai,
    /// Cooper–Harper handling-qualities rating (1–10).
    CooperHarper,
}

/// Arguments of `rotorsim rate`.
#[derive(Debug, clap::Args)]
pub struct RateArgs {
    /// The recording to attach the rating to (appended as a `# rating = ...` line).
    pub run: PathBuf,
    /// Rating scale.
    #[arg(long, value_enum)]
    pub scale: Scale,
    /// Rating value (integer 1..=10).
    #[arg(long)]
    pub value: u8,
    /// Free-text pilot comment.
    #[arg(long, default_value = "")]
    pub comment: String,
}

/// Runs `rate`: appends, never rewrites, so no recorded data can be lost.
pub fn run_rate(a: &RateArgs) -> anyhow::Result<()> {
    anyhow::ensure!(
        (1..=10).contains(&a.value),
        "--value must be an integer from 1 to 10, got {}",
        a.value
    );
    let text = std::fs::read_to_string(&a.run)
        .with_context(|| format!("cannot read {}", a.run.display()))?;
    rotorsim::record::parse(&text, &a.run.display().to_string())?;
    let scale = match a.scale {
        Scale::Iai => "iai",
        Scale::CooperHarper => "cooper-harper",
    };
    let comment = a.comment.replace(['\n', '\r'], " ");
    let mut f = std::fs::OpenOptions::new()
        .append(true)
        .open(&a.run)
        .with_context(|| format!("cannot open {} for appending", a.run.display()))?;
    let sep = if text.ends_with('\n') { "" } else { "\n" };
    writeln!(
        f,
        "{sep}# rating = scale={scale} value={} comment={comment}",
        a.value
    )?;
    println!("rated {}: {scale} {}", a.run.display(), a.value);
    Ok(())
}
